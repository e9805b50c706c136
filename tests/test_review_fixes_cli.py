"""Fixes of the issue-10 review on the CLI side: frame rates a GIF cannot hold, options that
were accepted and ignored, noise written to an image, point sizes past the driver's range,
// @ui annotations, Mesa preprocessor errors, outputs over inputs or over a user's frames,
and SIGTERM during a render.

One row per case (see tests/badinput.py); the fault tests below send a real SIGTERM.
"""

from __future__ import annotations

import io
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from badinput import Case, check_case, parametrize, run_cli
from shaderworks.gallery import examples_root
from shaderworks.glsl.diagnostics import parse_log, reported_lines
from shaderworks.io.writers import MANIFEST_NAME, TEMP_PREFIX

WHITE = "#version 330 core\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n"
TEX = (
    "#version 330 core\nuniform sampler2D T;\nout vec4 c;\n"
    "void main() { c = texture(T, vec2(0.5)); }\n"
)
VERT = (
    "#version 330 core\nlayout(location = 0) in vec3 vPosition;\n"
    "void main() { gl_Position = vec4(vPosition * 0.5, 1.0); }\n"
)
GEOM = (
    "#version 330 core\nlayout(triangles) in;\nlayout(triangle_strip, max_vertices = 3) out;\n"
    "void main() {\n  for (int i = 0; i < 3; i++) { gl_Position = gl_in[i].gl_Position; "
    "EmitVertex(); }\n  EndPrimitive();\n}\n"
)
LEGACY_FRAG = "varying vec3 n;\nvoid main() { gl_FragColor = vec4(n, 1.0); }\n"
LEGACY_VERT = "void main() { gl_Position = ftransform(); }\n"


def _png(colour: tuple[int, int, int]) -> bytes:
    buffer = io.BytesIO()
    Image.new("RGB", (2, 2), colour).save(buffer, format="PNG")
    return buffer.getvalue()


SHADERS: dict[str, str | bytes] = {
    "f.frag": WHITE,
    "tex.frag": TEX,
    "v.vert": VERT,
    "g.geom": GEOM,
    "leg.frag": LEGACY_FRAG,
    "leg.vert": LEGACY_VERT,
    "red.png": _png((255, 0, 0)),
}
RENDER = ["render", "--fragment", "f.frag", "--size", "8"]
ANIM = [*RENDER, "--frames", "2"]
GS = ["--vertex", "v.vert", "--geometry", "g.geom", "--fragment", "f.frag"]
PROJECT = str(examples_root() / "brick-3")


def cli(
    id: str, argv: list[str], message: str, files: dict[str, str | bytes] | None = None
) -> Case:
    return Case(id, "cli", argv, message, files={**SHADERS, **(files or {})})


def ui(id: str, declaration: str, message: str) -> Case:
    """A fragment shader whose line 2 holds ``declaration`` (with its // @ui annotation)."""
    text = f"#version 330 core\n{declaration}\nout vec4 c;\nvoid main() {{ c = vec4(1.0); }}\n"
    return cli(
        id, ["render", "-f", "ui.frag", "-o", "x.png"], r"ui\.frag:2.*" + message, {"ui.frag": text}
    )


def _npy_bytes() -> bytes:
    buffer = io.BytesIO()
    np.save(buffer, np.ones((2, 2, 4), np.float32))
    return buffer.getvalue()


def _user_frame(name: str):  # noqa: ANN202
    def setup(folder: Path) -> None:
        path = folder / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(b"my own drawing")

    return setup


def _stale_manifest(folder: Path) -> None:
    """A manifest claiming one frame (index 0) of 'seq': frame 1 is still the user's."""
    (folder / "seq").mkdir()
    (folder / "seq" / "frame_0001.png").write_bytes(b"mine")
    (folder / "seq" / MANIFEST_NAME).write_text(
        '{"version": 1, "sequences": {"frame_%04d.png": {"frames": 1, "written_ns": 1}}}'
    )


CASES = [
    # -- T1 / S7: frame rates a GIF cannot store, and the CLI's cap matching the project's ----
    cli("gif-fps-0.001", [*ANIM, "--fps", "0.001", "-o", "x.gif"], r"GIF frame lasts at most"),
    cli("gif-fps-1e-6", [*ANIM, "--fps", "1e-6", "-o", "x.gif"], r"GIF frame lasts at most"),
    cli("gif-fps-60", [*ANIM, "--fps", "60", "-o", "x.gif"], r"GIF plays at most 50"),
    cli("gif-fps-1000", [*ANIM, "--fps", "1000", "-o", "x.gif"], r"GIF plays at most 50"),
    cli("mp4-fps-1001", [*ANIM, "--fps", "1001", "-o", "x.mp4"], r"--fps must be at most 1000"),
    cli("mp4-fps-1e300", [*ANIM, "--fps", "1e300", "-o", "x.mp4"], r"--fps must be at most 1000"),
    cli("seq-fps-5000", [*ANIM, "--fps", "5000", "-o", "seq"], r"--fps must be at most 1000"),
    cli(
        "project-fps-2000",
        ["render", PROJECT, "--frames", "2", "--fps", "2000", "-o", "x.mp4"],
        r"--fps must be at most 1000",
    ),
    cli(
        "project-gif-fps-100",
        ["render", PROJECT, "--size", "8", "--frames", "2", "--fps", "100", "-o", "x.gif"],
        r"GIF plays at most 50",
    ),
    # -- S3 / S4: noise that an image cannot show whole ---------------------------------
    cli("noise-worley-k-all-png", ["noise", "worley", "--k", "all", "-o", "x.png"], r"--k all"),
    cli("noise-worley-k-all-exr", ["noise", "worley", "--k", "ALL", "-o", "x.exr"], r"--k all"),
    cli(
        "noise-perlin-depth-png",
        ["noise", "perlin", "--depth", "4", "--size", "8x8", "-o", "x.png"],
        r"--depth 4 .*one 2D slice",
    ),
    cli(
        "noise-value-depth-exr",
        ["noise", "value", "--depth", "2", "--size", "8", "-o", "x.exr"],
        r"--depth 2 .*one 2D slice",
    ),
    cli(
        "noise-worley-depth-png",
        ["noise", "worley", "--depth", "2", "--size", "8", "-o", "x.png"],
        r"--depth 2",
    ),
    # -- S8: point sizes outside the driver's range -------------------------------------
    cli(
        "point-size-1e9",
        [*RENDER, "--primitive", "points", "--point-size", "1e9", "-o", "x.png"],
        r"--point-size 1e\+09 is outside .*GL_(ALIASED_)?POINT_SIZE_RANGE",
    ),
    cli(
        "point-size-256",
        [*RENDER, "--primitive", "points", "--point-size", "100000", "-o", "x.png"],
        r"--point-size 100000 is outside",
    ),
    cli(
        "point-size-below-1",
        [*RENDER, "--primitive", "points", "--point-size", "0.25", "-o", "x.png"],
        r"--point-size 0.25 is outside",
    ),
    # -- S10: options that were accepted and ignored ------------------------------------
    cli("check-project-fragment", ["check", PROJECT, "-f", "f.frag"], r"--fragment does not"),
    cli("check-project-vertex", ["check", PROJECT, "-v", "v.vert"], r"--vertex does not"),
    cli("check-project-shader", ["check", PROJECT, "--shader", "f.frag"], r"--shader does not"),
    cli("check-project-define", ["check", PROJECT, "-D", "A=1"], r"-D does not apply"),
    cli(
        "check-project-primitive",
        ["check", PROJECT, "--primitive", "points"],
        r"--primitive does not",
    ),
    cli(
        "check-project-max-vertices",
        ["check", PROJECT, "--max-vertices", "3"],
        r"--max-vertices does not",
    ),
    cli(
        "convert-frag-output-primitive",
        ["convert-legacy", "leg.frag", "--output-primitive", "points"],
        r"--output-primitive: leg\.frag is a fragment shader",
    ),
    cli(
        "convert-frag-max-vertices",
        ["convert-legacy", "leg.frag", "--max-vertices", "3"],
        r"--max-vertices: .*geometry shaders only",
    ),
    cli(
        "convert-vert-primitive",
        ["convert-legacy", "leg.vert", "--primitive", "triangles"],
        r"--primitive: leg\.vert is a vertex shader",
    ),
    cli(
        "convert-stage-fragment-two-flags",
        [
            "convert-legacy",
            "leg.vert",
            "--stage",
            "fragment",
            "--primitive",
            "lines",
            "--max-vertices",
            "2",
        ],
        r"--primitive, --max-vertices: .*fragment shader",
    ),
    cli(
        "render-modern-gs-max-vertices",
        ["render", *GS, "--size", "8", "--max-vertices", "3", "-o", "x.png"],
        r"max_vertices \(--max-vertices\) shape legacy geometry shaders only",
    ),
    cli(
        "render-modern-gs-output-primitive",
        ["render", *GS, "--size", "8", "--output-primitive", "points", "-o", "x.png"],
        r"output_primitive .*declares its own layout",
    ),
    cli(
        "check-modern-gs-max-vertices",
        ["check", *GS, "--max-vertices", "3"],
        r"g\.geom.*legacy geometry shaders only",
    ),
    cli("render-define-twice", [*RENDER, "-D", "A=1", "-D", "A=2", "-o", "x.png"], r"-D A given"),
    cli("check-define-twice", ["check", "-f", "f.frag", "-D", "A", "-D", "A=2"], r"-D A given"),
    # -- S12: gallery --only that names nothing -----------------------------------------
    cli("gallery-only-empty", ["gallery", "--only", "", "-o", "g"], r"--only .*empty example id"),
    cli("gallery-only-comma", ["gallery", "--only", ",", "-o", "g"], r"empty example id"),
    cli(
        "gallery-only-gap",
        ["gallery", "--only", "brick-3,,wood", "-o", "g"],
        r"empty example id",
    ),
    cli("gallery-only-blank", ["gallery", "--only", "  ", "-o", "g"], r"empty example id"),
    # -- S9: // @ui annotations checked on their line --------------------------------------
    ui("ui-min-nan", "uniform float x; // @ui min=nan max=1", r"min=nan: must be finite"),
    ui("ui-max-inf", "uniform float x; // @ui min=0 max=inf", r"max=inf: must be finite"),
    ui("ui-step-nan", "uniform float x; // @ui step=nan", r"step=nan: must be finite"),
    ui("ui-default-3-on-float", "uniform float x; // @ui default=1,2,3", r"default=1,2,3"),
    ui("ui-default-word", "uniform float x; // @ui default=big", r"default=big"),
    ui("ui-default-vec-count", "uniform vec3 v; // @ui default=1,2", r"default=1,2"),
    ui("ui-min-above-max", "uniform float x; // @ui min=2 max=1", r"min=2 is above max=1"),
    ui("ui-vec-min-above-max", "uniform vec2 v; // @ui min=0,5 max=1", r"min=0,5 is above"),
    ui("ui-step-zero", "uniform float x; // @ui step=0", r"step must be above 0"),
    ui("ui-step-negative", "uniform float x; // @ui step=-0.1", r"step must be above 0"),
    ui("ui-color-on-float", "uniform float x; // @ui color", r"float cannot be shown as a color"),
    ui("ui-color-on-vec2", "uniform vec2 x; // @ui color", r"vec2 cannot be shown as a color"),
    ui("ui-checkbox-on-float", "uniform float x; // @ui checkbox", r"cannot be shown as a check"),
    ui("ui-slider-on-bool", "uniform bool b; // @ui slider", r"bool cannot be shown as a slider"),
    ui("ui-file-on-vec3", "uniform vec3 v; // @ui file", r"vec3 cannot be shown as a file"),
    ui("ui-min-count", "uniform vec2 v; // @ui min=0,0,0", r"3 numbers for a vec2"),
    ui("ui-default-below-min", "uniform float x; // @ui min=0 max=1 default=-1", r"outside min"),
    ui("ui-default-above-max", "uniform vec2 v; // @ui max=1 default=0.5,2", r"outside max=1"),
    # -- M1: Mesa's preprocessor errors, at the user's file and line --------------------
    cli(
        "glsl-error-directive",
        ["check", "-f", "err.frag"],
        r"err\.frag:2:1: fragment shader error: #error stop here",
        {"err.frag": "#version 330\n#error stop here\nout vec4 c; void main(){ c=vec4(1); }\n"},
    ),
    cli(
        "glsl-version-not-first",
        ["check", "-f", "ver.frag"],
        r"ver\.frag:2:1: .*#version must appear on the first line",
        {"ver.frag": "out vec4 c;\n#version 330\nvoid main(){ c=vec4(1); }\n"},
    ),
    cli(
        "glsl-error-after-line-directive",
        ["check", "-f", "line.frag"],
        r"line\.frag:3:\d+: fragment shader error: syntax error",
        {"line.frag": "#version 330\n#line 100\nout vec4 c; void main(){ c=vec4(1) }\n"},
    ),
    cli(
        "glsl-error-after-line-directive-150",
        ["check", "-f", "line.frag"],
        r"line\.frag:3:\d+: fragment shader error: syntax error",
        {"line.frag": "#version 150\n#line 100\nout vec4 c; void main(){ c=vec4(1) }\n"},
    ),
    cli(
        "glsl-error-directive-in-include",
        ["check", "-f", "main.frag"],
        r"inc\.glsl:2:1: fragment shader error: #error inside",
        {
            "main.frag": '#version 330\n#include "inc.glsl"\n'
            "out vec4 c; void main(){ c=vec4(1); }\n",
            "inc.glsl": "// a library\n#error inside\n",
        },
    ),
    # -- F3: an output that is one of the inputs -----------------------------------------
    cli(
        "output-is-the-texture",
        ["render", "-f", "tex.frag", "--size", "8", "--set", "T=red.png", "-o", "red.png"],
        r"-o red\.png is the input given by --set T",
    ),
    cli(
        "output-is-the-texture-by-other-path",
        ["render", "-f", "tex.frag", "--size", "8", "--set", "T=./red.png", "-o", "sub/../red.png"],
        r"is the input given by --set T",
        {"sub/keep": "x"},
    ),
    cli(
        "output-npy-is-the-texture",
        ["render", "-f", "tex.frag", "--size", "8", "--set", "T=t.npy", "-o", "t.npy"],
        r"-o t\.npy is the input given by --set T",
        {"t.npy": _npy_bytes()},
    ),
    cli(
        "output-is-the-texture-with-options",
        ["render", "-f", "tex.frag", "--size", "8", "--set", "T=red.png:nearest", "-o", "red.png"],
        r"-o red\.png is the input given by --set T",
    ),
    cli(
        "output-is-a-texture-flag-image",
        ["render", "-f", "tex.frag", "--size", "8", "--texture", "red.png", "-o", "red.png"],
        r"-o red\.png is the input given by --texture",
    ),
    cli(
        "output-is-a-face-of-a-cube-folder",
        ["render", "-f", "cube.glsl", "--size", "8", "--channel0", "sky", "-o", "sky/px.png"],
        r"-o sky/px\.png is the input given by --channel0",
        {
            "cube.glsl": "uniform samplerCube iChannel0;\n"
            "void mainImage(out vec4 c, in vec2 p) { c = texture(iChannel0, vec3(1.0)); }\n",
            **{
                f"sky/{face}.png": _png((0, 0, 255))
                for face in ("px", "nx", "py", "ny", "pz", "nz")
            },
        },
    ),
    cli(
        "texture-flag-names-itself",
        ["render", "-f", "u0.frag", "--size", "8", "--texture", "nothere.png", "-o", "x.png"],
        r"--texture: image file for u_tex0 not found: 'nothere\.png'",
        {
            "u0.frag": TEX.replace("uniform sampler2D T;", "uniform sampler2D u_tex0;").replace(
                "texture(T,", "texture(u_tex0,"
            )
        },
    ),
    cli(
        "channel-flag-names-itself",
        ["render", "-f", "ch.glsl", "--size", "8", "--channel0", "red.png:bogus", "-o", "x.png"],
        r"--channel0: unknown sampler option 'bogus'",
        {"ch.glsl": "void mainImage(out vec4 c, in vec2 p) { c = texture(iChannel0, p); }\n"},
    ),
    # -- F2: a sequence never replaces a frame the manifest does not claim ---------------
    Case(
        "sequence-over-users-frame",
        "cli",
        [*ANIM, "-o", "seq"],
        r"seq/frame_0001\.png exists and was not written by an earlier render",
        files=SHADERS,
        setup=_user_frame("seq/frame_0001.png"),
    ),
    Case(
        "pattern-over-users-frame",
        "cli",
        [*ANIM, "-o", "shots/f_%02d.png"],
        r"shots/f_00\.png exists and was not written",
        files=SHADERS,
        setup=_user_frame("shots/f_00.png"),
    ),
    Case(
        "sequence-past-the-manifest",
        "cli",
        [*ANIM, "-o", "seq"],
        r"seq/frame_0001\.png exists",
        files=SHADERS,
        setup=_stale_manifest,
    ),
]


@parametrize(CASES)
def test_bad_input(case: Case, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    check_case(case, tmp_path, capsys)


# -- plain tests --------------------------------------------------------------------------


def test_odd_mp4_size_warns_why(tmp_path: Path, capsys, monkeypatch) -> None:
    """S6: 7x7 is stored as 8x8; the user is told, and why."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "f.frag").write_text(WHITE)
    status, output = run_cli([*ANIM[:-2], "--size", "7x7", "--frames", "2", "-o", "x.mp4"], capsys)
    assert status == 0, output
    assert "7x7 is stored as 8x8" in output and "yuv420p" in output


def test_even_mp4_size_does_not_warn(tmp_path: Path, capsys, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "f.frag").write_text(WHITE)
    status, output = run_cli([*ANIM, "-o", "x.mp4"], capsys)
    assert status == 0 and "warning" not in output, output


def test_slow_gif_splits_delays_past_16_bits(tmp_path: Path) -> None:
    """T1: identical frames at the slowest rate merge past 655.35 s: the file stays valid
    and plays the whole length."""
    from shaderworks.io.writers import GIF_MIN_FPS, FrameWriter

    frame = np.zeros((4, 4, 4), np.float32)
    with FrameWriter(tmp_path / "slow.gif", fps=GIF_MIN_FPS, count=3) as out:
        for _ in range(3):
            out.append(frame)
    with Image.open(tmp_path / "slow.gif") as gif:
        total = 0
        for index in range(gif.n_frames):
            gif.seek(index)
            total += gif.info["duration"]
    assert total == 3 * 655350


def test_a_sequence_may_replace_its_own_frames(tmp_path: Path, capsys, monkeypatch) -> None:
    """F2: frames the manifest claims are replaced by the next render, as before."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "f.frag").write_text(WHITE)
    assert run_cli([*ANIM, "-o", "seq"], capsys)[0] == 0
    status, output = run_cli([*RENDER, "--frames", "3", "-o", "seq"], capsys)
    assert status == 0, output
    assert sorted(p.name for p in (tmp_path / "seq").iterdir()) == [
        MANIFEST_NAME,
        "frame_0000.png",
        "frame_0001.png",
        "frame_0002.png",
    ]


def test_reported_lines_undo_line_directives() -> None:
    text = "#version 330\nfoo\n#line 100 2\nbar\nbaz\n"
    lines = reported_lines(text)
    assert lines(2, 100) == 4 and lines(2, 101) == 5 and lines(0, 2) == 2
    assert reported_lines("#version 120\n#line 7\nx\n")(0, 8) == 3  # 1.10-1.50: next is L+1
    diag = parse_log("0:3(1): preprocessor error: #error stop")[0]
    assert (diag.line, diag.column, diag.message) == (3, 1, "#error stop")


def _wait_for(predicate, seconds: float = 60.0) -> bool:  # noqa: ANN001
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        if predicate():
            return True
        time.sleep(0.05)
    return False


@pytest.mark.parametrize("output", ["x.gif", "x.mp4", "seq"])
def test_sigterm_during_a_render_leaves_no_temp(tmp_path: Path, output: str) -> None:
    """F1: SIGTERM by PID to a long render: the temp goes at once, exit 143 with a message."""
    (tmp_path / "f.frag").write_text(
        "#version 330 core\nuniform float iTime;\nout vec4 c;\n"
        "void main() { c = vec4(fract(gl_FragCoord.x * 0.37 + iTime)); }\n"
    )
    command = [sys.executable, "-m", "shaderworks", "render", "-f", "f.frag", "--size", "32"]
    process = subprocess.Popen(
        [*command, "--frames", "100000", "-o", output],
        cwd=tmp_path,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        temps = lambda: [  # noqa: E731
            p for p in tmp_path.rglob("*") if p.name.startswith(TEMP_PREFIX)
        ]
        assert _wait_for(lambda: bool(temps()) or process.poll() is not None)
        assert process.poll() is None, process.communicate()
        os.kill(process.pid, signal.SIGTERM)
        _out, err = process.communicate(timeout=120)
    finally:
        if process.poll() is None:
            process.kill()
            process.wait()
    assert process.returncode in (143, 130), err
    assert "terminated" in err and "Traceback" not in err
    assert temps() == []
    assert (
        not (tmp_path / output).exists()
        or output == "seq"
        and not any((tmp_path / output).iterdir())
    )
