"""The command line: every user error is one clear message and exit status 2; good paths work.

Most cases run ``shaderworks.cli.main.main(args)`` in-process (fast); a few run the real
``python -m shaderworks.cli.main`` to prove that no traceback reaches the terminal.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from shaderworks.cli.main import main

ROOT = Path(__file__).resolve().parents[1]
LECTURE = ROOT / "tests" / "fixtures" / "lecture"
EXAMPLES = ROOT / "examples"
ANSI = re.compile(r"\x1b\[[0-9;?]*[A-Za-z]")

# -- the workspace: every case runs in a tmp folder holding these files ----------------------

GOOD_FRAG = """\
#version 330 core
in vec2 uv;
out vec4 color;
uniform vec2 Offset;
uniform float Gain;
uniform vec3 Tint;
void main() { color = vec4(uv + Offset, Gain, 1.0) * vec4(Tint, 1.0); }
"""

# Constant blue, uv in red/green: pixel values are known exactly (row 0 is the top).
UV_FRAG = """\
#version 330 core
in vec2 uv;
out vec4 color;
void main() { color = vec4(uv, 0.25, 1.0); }
"""

# Changes with time, so the frames of an animation differ (GIF merges equal frames).
TIME_FRAG = """\
#version 330 core
in vec2 uv;
out vec4 color;
uniform float Time;
void main() { color = vec4(fract(Time * 10.0), uv, 1.0); }
"""

FILES: dict[str, str | bytes] = {
    "good.frag": GOOD_FRAG,
    "uv.frag": UV_FRAG,
    "time.frag": TIME_FRAG,
    # line 3: a missing ';'
    "bad.frag": "#version 330 core\nout vec4 color;\nvoid main() { color = vec4(1.0) }\n",
    # the error is on line 3 of the included file, not in main.frag
    "inc/lib.glsl": "// helper\nfloat helper(float x) {\n    return x * undefined_thing;\n}\n",
    "inc/main.frag": (
        '#version 330 core\n#include "lib.glsl"\nout vec4 color;\n'
        "void main() { color = vec4(helper(1.0)); }\n"
    ),
    "inc/missing_inc.frag": (
        '#version 330 core\n#include "nothere.glsl"\nout vec4 color;\n'
        "void main() { color = vec4(1.0); }\n"
    ),
    # an included file that is not UTF-8 (Latin-1 é in a comment)
    "inc/latin.glsl": b"// caf\xe9\nfloat latin_value = 1.0;\n",
    "inc/latin.frag": (
        '#version 330 core\n#include "latin.glsl"\nout vec4 color;\n'
        "void main() { color = vec4(latin_value); }\n"
    ),
    # compiles, but links against a function nobody defines
    "link.frag": (
        "#version 330 core\nout vec4 color;\nfloat helper(float x);\n"
        "void main() { color = vec4(helper(1.0)); }\n"
    ),
    "legacy.vert": "#version 120\nvoid main() { gl_Position = gl_Vertex; }\n",
    "legacy.frag": "void main() { gl_FragColor = vec4(1.0); }\n",
    "legacy_color.frag": "void main() { gl_FragColor = gl_Color; }\n",
    # EmitVertex() inside a loop (line 5) of 2000 turns: more than GL lets a shader emit
    "loop.geom": (
        "#version 120\n#extension GL_EXT_geometry_shader4 : enable\nvoid main()\n{\n"
        "    for (int i = 0; i < 2000; i++) { gl_Position = gl_PositionIn[0]; EmitVertex(); }\n"
        "    EndPrimitive();\n}\n"
    ),
    # straight-line, but it writes no gl_FrontColor for legacy_color.frag to read
    "nocolor.geom": (
        "#version 120\n#extension GL_EXT_geometry_shader4 : enable\nvoid main()\n{\n"
        "    gl_Position = gl_PositionIn[0];\n    EmitVertex();\n    EndPrimitive();\n}\n"
    ),
    "garbage.obj": "this is not an obj file\nv 1 2\nf a b c\n",
    "bad.ply": b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
    b"end_header\n\x00\x01",
    "shape.xyz": "0 0 0\n1 0 0\n0 1 0\n",
    "existing_file": "a file, not a folder\n",
    # projects
    "toml_syntax/shaderworks.toml": (
        '[project]\nname = "syntax"\nsize = [800 600]\n\n[[passes]]\nfragment = "main.frag"\n'
    ),
    "toml_syntax/main.frag": GOOD_FRAG,
    "unknown_key/shaderworks.toml": '[[passes]]\nfragment = "main.frag"\ndepthtest = false\n',
    "unknown_key/main.frag": GOOD_FRAG,
    "bad_cull/shaderworks.toml": '[[passes]]\nfragment = "main.frag"\ncull = "bak"\n',
    "bad_cull/main.frag": GOOD_FRAG,
    "own_target/shaderworks.toml": (
        '[targets.scene]\ncolors = { color = "rgba16f" }\n\n'
        '[[passes]]\nname = "first"\nfragment = "main.frag"\ntarget = "scene"\n\n'
        '[[passes]]\nname = "feedback"\nfragment = "main.frag"\ntarget = "scene"\n'
        'inputs = { previous = "scene.color" }\n'
    ),
    "own_target/main.frag": GOOD_FRAG,
    "broken_pass/shaderworks.toml": '[[passes]]\nfragment = "main.frag"\n',
    "broken_pass/main.frag": "#version 330 core\nout vec4 color;\nvoid main() { color = 1.0 }\n",
    "typo_uniform/shaderworks.toml": (
        "[project]\nsize = [16, 16]\n\n[uniforms]\nGian = 1.0\n\n"
        '[[passes]]\nfragment = "main.frag"\n'
    ),
    "typo_uniform/main.frag": GOOD_FRAG,
    "uniform_type/shaderworks.toml": (
        '[project]\nsize = [16, 16]\n\n[uniforms]\nGain = "loud"\n\n'
        '[[passes]]\nfragment = "main.frag"\n'
    ),
    "uniform_type/main.frag": GOOD_FRAG,
}


@pytest.fixture
def ws(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A tmp folder holding FILES, made the working directory (messages show relative names)."""
    for name, content in FILES.items():
        path = tmp_path / name
        path.parent.mkdir(parents=True, exist_ok=True)
        if isinstance(content, bytes):
            path.write_bytes(content)
        else:
            path.write_text(content, encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    return tmp_path


def run_cli(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    """Run the CLI in-process: (exit status, stdout, stderr without colour codes)."""
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, ANSI.sub("", out), ANSI.sub("", err)


def run_subprocess(cwd: Path, *args: str) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    env.pop("FORCE_COLOR", None)
    return subprocess.run(
        [sys.executable, "-m", "shaderworks.cli.main", *args],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=60,
    )


def snapshot(folder: Path) -> dict[str, bytes]:
    """Every file under ``folder`` (hidden ones too) -> its bytes."""
    return {
        p.relative_to(folder).as_posix(): p.read_bytes()
        for p in sorted(folder.rglob("*"))
        if p.is_file()
    }


def assert_user_error(code: int, out: str, err: str, expect: tuple[str, ...], absent=()) -> None:
    assert code == 2, f"exit status {code}, stderr:\n{err}"
    assert "Traceback" not in err, err
    error_lines = [line for line in err.splitlines() if line.startswith("error:")]
    assert len(error_lines) == 1, f"expected one 'error:' message, got:\n{err}"
    for text in expect:
        assert text in err, f"{text!r} not in stderr:\n{err}"
    for text in absent:
        assert text not in err, f"{text!r} should not be in stderr:\n{err}"
    assert out == "", f"nothing should go to stdout on error, got:\n{out}"


# -- bad inputs ---------------------------------------------------------------------------

R = ("render", "-o", "out.png")  # a render whose output, if any, goes to ./out.png
LEGACY_GS = ("-v", "legacy.vert", "--primitive", "points")


def case(id: str, args: tuple[str, ...], *expect: str, absent=(), bug: str | None = None):
    marks = [pytest.mark.xfail(reason="BUG: " + bug, strict=True)] if bug else []
    return pytest.param(args, expect, tuple(absent), id=id, marks=marks)


BAD_INPUTS = [
    # shader files
    case("missing-shader-file", (*R, "-f", "nope.frag"), "nope.frag", "not found"),
    case(
        "missing-shader-file-without-suffix",
        (*R, "-f", "shaders/brick"),
        "shaders/brick",
        "not found",
    ),
    case("glsl-syntax-error", (*R, "-f", "bad.frag"), "bad.frag:3", "syntax error"),
    case(
        "error-in-included-file",
        (*R, "-f", "inc/main.frag"),
        "inc/lib.glsl:3",
        "undefined_thing",
        absent=("main.frag:",),
    ),
    case(
        "missing-include",
        (*R, "-f", "inc/missing_inc.frag"),
        "inc/missing_inc.frag:2",
        "cannot find included file 'nothere.glsl'",
    ),
    case(
        "included-file-not-utf8",
        (*R, "-f", "inc/latin.frag"),
        "latin.glsl",
        "UTF-8",
    ),
    case("link-error", (*R, "-f", "link.frag"), "failed to link", "helper"),
    case(
        "link-error-no-log-noise",
        (*R, "-f", "link.frag"),
        "failed to link",
        absent=("=======", "error: Program"),
    ),
    case(
        "geometry-loop-without-max-vertices",
        (*R, *LEGACY_GS, "-g", "loop.geom", "-f", "legacy.frag"),
        "loop.geom:5",
        "--max-vertices",
    ),
    case(
        "geometry-without-vertex",
        (*R, "-g", "loop.geom", "-f", "good.frag"),
        "geometry shader needs a vertex shader",
        "--vertex",
    ),
    case(
        "legacy-interface-hint-names-user-file",
        (*R, *LEGACY_GS, "-g", "nocolor.geom", "-f", "legacy_color.frag"),
        "legacy_color.frag:1",
        "gl_FrontColor",
        absent=("@stage",),
    ),
    # --set and uniform values
    case(
        "set-undeclared-uniform",
        (*R, "-f", "good.frag", "--set", "Ofset=1,2"),
        "--set",
        "Ofset",
        "did you mean 'Offset'",
    ),
    case(
        "set-vec2-with-3-numbers",
        (*R, "-f", "good.frag", "--set", "Offset=1,2,3"),
        "--set",
        "Offset is a vec2",
        "expected 2 numbers, got 3",
    ),
    case(
        "set-float-not-a-number",
        (*R, "-f", "good.frag", "--set", "Gain=abc"),
        "Gain is a float",
        "'abc' is not a number",
    ),
    case(
        "set-bad-colour",
        (*R, "-f", "good.frag", "--set", "Tint=#12345"),
        "Tint",
        "'#12345' is not a colour",
    ),
    case("set-without-equals", (*R, "-f", "good.frag", "--set", "Gain"), "--set", "NAME=VALUE"),
    case("clear-bad-colour", (*R, "-f", "good.frag", "--clear", "abc"), "--clear", "'abc'"),
    # sizes, primitives, outputs, flags
    case(
        "size-zero",
        (*R, "-f", "good.frag", "--size", "0x10"),
        "0x10",
        "between 1 and 16384",
        "--size",
    ),
    case(
        "size-huge",
        (*R, "-f", "good.frag", "--size", "100000x10"),
        "100000x10",
        "between 1 and 16384",
    ),
    case("size-not-a-size", (*R, "-f", "good.frag", "--size", "abc"), "--size", "'abc'"),
    case(
        "unknown-primitive",
        (*R, "-f", "good.frag", "--primitive", "trianglez"),
        "'trianglez'",
        "triangle_strip",
    ),
    case(
        "unknown-primitive-did-you-mean",
        (*R, "-f", "good.frag", "--primitive", "trianglez"),
        "--primitive",
        "did you mean 'triangles'",
    ),
    case(
        "frames-negative",
        ("render", "-f", "time.frag", "--frames", "-2", "-o", "out.gif"),
        "--frames",
    ),
    case(
        "frames-zero",
        ("render", "-f", "time.frag", "--frames", "0", "-o", "out.gif"),
        "--frames",
    ),
    case(
        "bad-output-suffix",
        ("render", "-f", "good.frag", "-o", "out.bmp"),
        "out.bmp",
        "'.bmp'",
        ".png",
    ),
    case(
        "output-inside-a-file",
        ("render", "-f", "good.frag", "-o", "existing_file/x.png"),
        "existing_file",
    ),
    case(
        "png-for-an-animation",
        ("render", "-f", "time.frag", "--frames", "3", "-o", "out.png"),
        "out.png",
        "3 frames",
    ),
    case("nothing-to-render", ("render",), "nothing to render", "--fragment"),
    case(
        "max-vertices-not-an-int",
        (*R, "-f", "good.frag", "--max-vertices", "abc"),
        "--max-vertices",
        "'abc'",
    ),
    case("unknown-subcommand", ("frobnicate",), "'frobnicate'", "invalid choice", "render"),
    case("unknown-flag", ("render", "--frobnicate"), "--frobnicate", "--help"),
    # meshes
    case(
        "missing-mesh-file",
        (*R, "-v", "legacy.vert", "-f", "legacy.frag", "--mesh", "nomesh.obj"),
        "nomesh.obj",
        "not found",
    ),
    case(
        "corrupt-obj",
        (*R, "-v", "legacy.vert", "-f", "legacy.frag", "--mesh", "garbage.obj"),
        "garbage.obj",
        "cannot read mesh file",
    ),
    case(
        "corrupt-ply-header",
        (*R, "-v", "legacy.vert", "-f", "legacy.frag", "--mesh", "bad.ply"),
        "bad.ply",
        "cannot read mesh file",
    ),
    case(
        "unsupported-mesh-suffix",
        (*R, "-v", "legacy.vert", "-f", "legacy.frag", "--mesh", "shape.xyz"),
        "shape.xyz",
        "'.xyz'",
    ),
    case(
        "unknown-builtin-mesh",
        (*R, "-v", "legacy.vert", "-f", "legacy.frag", "--mesh", "sphre"),
        "'sphre'",
        "did you mean 'sphere'",
    ),
    # projects
    case("missing-project-folder", (*R, "no_such_project"), "no_such_project", "not found"),
    case(
        "project-toml-syntax-error",
        (*R, "toml_syntax"),
        "shaderworks.toml:3",
        "TOML syntax error",
        "size = [800 600]",
    ),
    case(
        "project-unknown-key",
        (*R, "unknown_key"),
        "passes[0].depthtest",
        "did you mean 'depth_test'",
    ),
    case("project-bad-enum", (*R, "bad_cull"), "passes[0].cull", '"bak"', "did you mean 'back'"),
    case(
        "project-input-samples-own-target",
        (*R, "own_target"),
        "passes[1].inputs.previous",
        "cannot read the target it renders into",
    ),
    case(
        "project-undeclared-uniform",
        (*R, "typo_uniform"),
        "shaderworks.toml",
        "Gian",
        "did you mean 'Gain'",
    ),
    case(
        "project-uniform-wrong-type",
        (*R, "uniform_type"),
        "shaderworks.toml",
        "uniforms.Gain",
        "'loud' is not a number",
    ),
    case("project-broken-shader", (*R, "broken_pass"), "broken_pass/main.frag:3"),
    # check
    case("check-broken-shader", ("check", "-f", "bad.frag"), "bad.frag:3", "syntax error"),
    case("check-broken-project", ("check", "broken_pass"), "broken_pass/main.frag:3"),
    case("convert-legacy-loop", ("convert-legacy", "loop.geom"), "loop.geom:5", "--max-vertices"),
    case("new-without-name", ("new",), "name", "--help"),
]


@pytest.mark.parametrize(("args", "expect", "absent"), BAD_INPUTS)
def test_user_error(ws: Path, capsys: pytest.CaptureFixture[str], args, expect, absent) -> None:
    before = snapshot(ws)
    code, out, err = run_cli(capsys, *args)
    assert_user_error(code, out, err, expect, absent)
    assert snapshot(ws) == before, "a failed command changed the user's files"


@pytest.mark.parametrize(
    ("args", "expect"),
    [
        pytest.param(("check", "-f", "bad.frag"), ("bad.frag:3",), id="syntax-error"),
        pytest.param(("render", "unknown_key"), ("passes[0].depthtest",), id="project-key"),
        pytest.param(
            ("render", "-f", "good.frag", "--set", "Offset=1,2,3", "-o", "o.png"),
            ("Offset is a vec2",),
            id="set-vec2",
        ),
    ],
)
def test_user_error_subprocess(ws: Path, args, expect) -> None:
    """The real interpreter: exit 2, the message, and no traceback."""
    result = run_subprocess(ws, *args)
    assert_user_error(result.returncode, result.stdout, ANSI.sub("", result.stderr), expect)


def test_debug_shows_traceback(ws: Path) -> None:
    result = run_subprocess(ws, "--debug", "check", "-f", "bad.frag")
    assert result.returncode not in (0, 2)
    assert "Traceback" in result.stderr
    assert "ShaderCompileError" in result.stderr
    assert "bad.frag:3" in result.stderr


# -- good paths ---------------------------------------------------------------------------


@pytest.mark.parametrize("suffix", [".png", ".npy", ".exr"])
def test_render_fragment_only(ws: Path, capsys, suffix: str) -> None:
    from shaderworks.io.writers import read_image

    output = ws / "sub" / f"out{suffix}"  # a missing parent folder is created
    code, out, err = run_cli(capsys, "render", "-f", "uv.frag", "--size", "8x4", "-o", str(output))
    assert code == 0, err
    assert str(output) in out
    image = read_image(output)
    assert image.shape == (4, 8, 4)
    assert image.dtype == np.float32
    tol = 1 / 255 if suffix == ".png" else 1e-5
    # row 0 is the top: uv.y is high there; pixel centres are at (i + 0.5) / size
    np.testing.assert_allclose(image[0, 0], [0.5 / 8, 3.5 / 4, 0.25, 1.0], atol=tol)
    np.testing.assert_allclose(image[3, 7], [7.5 / 8, 0.5 / 4, 0.25, 1.0], atol=tol)
    assert [p.name for p in output.parent.iterdir()] == [output.name], "temporary files left"


def test_render_gif(ws: Path, capsys) -> None:
    from PIL import Image

    code, out, err = run_cli(
        capsys, "render", "-f", "time.frag", "--size", "16x8", "--frames", "3", "-o", "x.gif"
    )
    assert code == 0, err
    with Image.open(ws / "x.gif") as gif:
        assert gif.size == (16, 8)
        assert gif.n_frames == 3


def test_render_sequence_folder(ws: Path, capsys) -> None:
    from shaderworks.io.writers import read_image

    code, out, err = run_cli(
        capsys, "render", "-f", "time.frag", "--size", "16x8", "--frames", "3", "-o", "frames"
    )
    assert code == 0, err
    names = sorted(p.name for p in (ws / "frames").iterdir() if not p.name.startswith("."))
    assert names == ["frame_0000.png", "frame_0001.png", "frame_0002.png"]
    reds = [read_image(ws / "frames" / n)[0, 0, 0] for n in names]
    np.testing.assert_allclose(reds, [0.0, 1 / 3, 2 / 3], atol=1 / 255)  # Time = i / 30


def test_check_ok(ws: Path, capsys) -> None:
    code, out, err = run_cli(capsys, "check", "-f", "good.frag")
    assert code == 0, err
    assert out.startswith("ok:")
    assert "vec2 Offset" in out


def test_check_project_ok(capsys) -> None:
    code, out, err = run_cli(capsys, "check", str(EXAMPLES / "brick-3"))
    assert code == 0, err
    assert "ok: pass plane" in out


def test_doctor(capsys) -> None:
    code, out, err = run_cli(capsys, "doctor")
    assert code == 0, err
    assert "renderer:" in out
    assert "GLSL:" in out


def test_convert_legacy_geometry(capsys) -> None:
    code, out, err = run_cli(capsys, "convert-legacy", str(LECTURE / "slide78.geom"))
    assert code == 0, err
    assert out.startswith("#version 330")
    assert "layout(points) in;" in out
    assert re.search(r"layout\(triangle_strip, max_vertices = 3\) out;", out)
    assert "gl_PositionIn" not in out
    # The extension line stays only as a comment (it keeps the line numbers).
    code_lines = [line.split("//")[0] for line in out.splitlines()]
    assert not any("GL_EXT_geometry_shader4" in line for line in code_lines)


def test_new_project_renders_and_is_never_overwritten(ws: Path, capsys) -> None:
    from shaderworks.io.writers import read_image

    code, out, err = run_cli(capsys, "new", "myproj")
    assert code == 0, err
    assert (ws / "myproj" / "shaderworks.toml").is_file()
    code, out, err = run_cli(capsys, "render", "myproj", "--size", "64x48", "-o", "myproj/out.png")
    assert code == 0, err
    assert read_image(ws / "myproj" / "out.png").shape == (48, 64, 4)

    (ws / "myproj" / "scene.frag").write_text("// my own edits\n", encoding="utf-8")
    before = snapshot(ws / "myproj")
    code, out, err = run_cli(capsys, "new", "myproj")
    assert_user_error(code, out, err, ("myproj", "not empty"))
    assert snapshot(ws / "myproj") == before


def test_render_brick_example(tmp_path: Path, capsys) -> None:
    from shaderworks.io.writers import read_image

    output = tmp_path / "brick.png"
    code, out, err = run_cli(capsys, "render", str(EXAMPLES / "brick-3"), "-o", str(output))
    assert code == 0, err
    image = read_image(output)
    assert image.shape == (320, 640, 4)
    corner, centre = image[0, 0], image[160, 480]  # the sphere sits right of centre
    np.testing.assert_allclose(corner, [0.08, 0.09, 0.11, 1.0], atol=1 / 255)  # the clear colour
    assert np.abs(centre[:3] - corner[:3]).max() > 0.1, "nothing drawn in the middle"


# -- atomic output ------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("name", "args"),
    [
        pytest.param("existing.png", ("-f", "bad.frag"), id="png-compile-error"),
        pytest.param("existing.png", ("broken_pass",), id="png-project-error"),
        pytest.param("existing.npy", ("-f", "good.frag", "--set", "Gain=abc"), id="npy-set-error"),
        pytest.param(
            "existing.gif",
            ("-f", "good.frag", "--frames", "3", "--set", "Gain=abc"),
            id="gif-error-at-first-frame",
        ),
        pytest.param(
            "seq", ("-f", "good.frag", "--frames", "3", "--set", "Gain=abc"), id="sequence-folder"
        ),
        pytest.param("good.frag", ("-f", "good.frag"), id="output-is-the-shader"),
    ],
)
def test_failed_render_keeps_existing_output(ws: Path, capsys, name: str, args) -> None:
    if name == "seq":
        (ws / "seq").mkdir()
        (ws / "seq" / "frame_0000.png").write_bytes(b"an older frame")
    elif not (ws / name).exists():
        (ws / name).write_bytes(b"an older render")
    before = snapshot(ws)
    code, out, err = run_cli(capsys, "render", *args, "-o", name)
    assert code == 2, err
    assert "Traceback" not in err
    assert snapshot(ws) == before, "a failed render changed or left files"
