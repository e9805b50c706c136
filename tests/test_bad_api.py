"""Bad input to the Python API and to the driver: one row per case (see tests/badinput.py)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import shaderworks as sw
from badinput import Case, check_case, parametrize
from shaderworks.errors import GLSLError, InputError, MeshError

VERT = "src/shaderworks/shaders/lecture/brick.vert"
ROOT = Path(__file__).resolve().parents[1]
WHITE = "#version 330 core\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n"
FLAT_VERT = (
    "#version 330 core\nlayout(location = 0) in vec3 vPosition;\n"
    "void main() { gl_Position = vec4(vPosition, 1.0); }\n"
)


def _render(**options: object):  # noqa: ANN202
    return lambda folder: sw.render(fragment=WHITE, **options)  # type: ignore[arg-type]


def _chain(terms: int) -> str:
    body = " + ".join(f"p.x * {i}.0" for i in range(terms))
    return (
        "#version 330 core\nout vec4 c;\nvoid main() {\n  vec2 p = gl_FragCoord.xy;\n"
        f"  float v = {body};\n  c = vec4(v);\n}}\n"
    )


def _empty_mesh() -> sw.Mesh:
    return sw.Mesh.from_arrays(np.zeros((0, 3)), np.zeros((0, 3)))


API = [
    Case("size-string", "api", _render(size="64x64"), r"expected \(width, height\).*'64x64'"),
    Case("size-float", "api", _render(size=(4.5, 4)), r"4\.5 is not a whole number"),
    Case("size-bool", "api", _render(size=(True, 4)), r"not a whole number"),
    Case("size-one", "api", _render(size=(4,)), r"got 1 values"),
    Case("size-three", "api", _render(size=(4, 4, 4)), r"got 3 values"),
    Case("size-none-list", "api", _render(size=[None, 4]), r"not a whole number"),
    Case("size-zero", "api", _render(size=(0, 0)), r"0x0 is not a renderable size"),
    Case("size-negative", "api", _render(size=(-4, 4)), r"-4x4 is not a renderable"),
    Case("size-huge", "api", _render(size=(100_000, 4)), r"between 1 and \d+"),
    Case(
        "size-driver-cannot-allocate",
        "api",
        _render(size=(16384, 8192)),
        r"cannot allocate target 'screen' of 16384x8192|needs .* GiB",
    ),
    Case(
        "project-size-zero",
        "api",
        lambda folder: sw.render_project(ROOT / "examples" / "outline", size=(0, 0)),
        r"size: 0x0 is not a renderable size",
    ),
    Case(
        "project-size-string",
        "api",
        lambda folder: sw.render_project(ROOT / "examples" / "outline", size="64x64"),
        r"expected \(width, height\)",
    ),
    Case(
        "model-3x3",
        "api",
        lambda folder: sw.render(vertex=VERT, fragment=WHITE, model=np.eye(3), size=(4, 4)),
        r"model: expected a 4x4 matrix, got shape \(3, 3\)",
    ),
    Case(
        "model-nan",
        "api",
        lambda folder: sw.render(
            vertex=VERT, fragment=WHITE, model=np.full((4, 4), np.nan), size=(4, 4)
        ),
        r"NaN or infinity",
    ),
    Case(
        "model-text",
        "api",
        lambda folder: sw.render(vertex=VERT, fragment=WHITE, model="identity", size=(4, 4)),
        r"model: expected a 4x4 matrix",
    ),
    Case("clear-bad-hex", "api", _render(clear="#zz", size=(4, 4)), r"'#zz' is not a colour"),
    Case("clear-two-numbers", "api", _render(clear=(1, 0), size=(4, 4)), r"3 or 4 numbers"),
    Case("clear-nan", "api", _render(clear=(np.nan, 0, 0, 1), size=(4, 4)), r"NaN or infinity"),
    Case("clear-object", "api", _render(clear=object(), size=(4, 4)), r"expected an RGBA colour"),
    Case("uniforms-list", "api", _render(uniforms=[1, 2], size=(4, 4)), r"uniforms: expected a"),
    Case("defines-list", "api", _render(defines=["X"], size=(4, 4)), r"defines: expected a"),
    Case(
        "time-nan",
        "api",
        _render(time=float("nan"), size=(4, 4)),
        r"time: nan must be a finite number",
    ),
    Case("time-text", "api", _render(time="now", size=(4, 4)), r"time: expected a number"),
    Case("frame-negative", "api", _render(frame=-1, size=(4, 4)), r"frame: -1 is below 0"),
    Case("frame-float", "api", _render(frame=1.5, size=(4, 4)), r"frame: expected a whole"),
    Case("point-size-negative", "api", _render(point_size=-1, size=(4, 4)), r"point_size"),
    Case("cull-unknown", "api", _render(cull="sideways", size=(4, 4)), r"cull: unknown value"),
    Case("cull-misspelt", "api", _render(cull="bakc", size=(4, 4)), r"did you mean 'back'"),
    Case("blend-unknown", "api", _render(blend="max", size=(4, 4)), r"blend: unknown value"),
    Case("depth-test-text", "api", _render(depth_test="yes", size=(4, 4)), r"depth_test"),
    Case("lights-number", "api", _render(lights=[1], size=(4, 4)), r"lights: 1 is not a Light"),
    Case("lights-text", "api", _render(lights="sun", size=(4, 4)), r"lights: expected a list"),
    Case("primitive-unknown", "api", _render(primitive="bogus"), r"unknown primitive 'bogus'"),
    Case("unknown-option", "api", _render(sizes=(4, 4)), r"unknown option 'sizes'.*'size'"),
    Case(
        "unknown-option-check",
        "api",
        lambda folder: sw.check(fragment=WHITE, unifroms={}),  # type: ignore[call-arg]
        r"unknown option 'unifroms'.*did you mean 'uniforms'",
    ),
    Case(
        "capture-varyings-string",
        "api",
        lambda folder: sw.capture(vertex=VERT, varyings="gl_Position"),
        r"varyings: expected a list.*varyings=\['gl_Position'\]",
    ),
    Case(
        "capture-varyings-empty",
        "api",
        lambda folder: sw.capture(vertex=VERT, varyings=[]),
        r"at least one varying",
    ),
    Case(
        "capture-instances-negative",
        "api",
        lambda folder: sw.capture(vertex=VERT, varyings=["gl_Position"], instances=-1),
        r"instances: -1 is below 1",
    ),
    Case(
        "capture-instances-zero",
        "api",
        lambda folder: sw.capture(vertex=VERT, varyings=["gl_Position"], instances=0),
        r"instances: 0 is below 1",
    ),
    Case(
        "capture-unknown-option",
        "api",
        lambda folder: sw.capture(vertex=VERT, varyings=["gl_Position"], mesh_="cube"),  # type: ignore[call-arg]
        r"unknown option 'mesh_'",
    ),
    Case(
        "empty-mesh",
        "api",
        lambda folder: sw.render(vertex=FLAT_VERT, fragment=WHITE, mesh=_empty_mesh()),
        r"the mesh has no vertices",
        error=MeshError,
    ),
    Case(
        "mesh-without-triangles",
        "api",
        lambda folder: sw.render(
            vertex=FLAT_VERT,
            fragment=WHITE,
            mesh=sw.Mesh.from_arrays(np.zeros((3, 3)), np.zeros((0, 3))),
        ),
        r"nothing to draw as triangles.*as points",
        error=MeshError,
    ),
    Case(
        "fragment-not-text",
        "api",
        lambda folder: sw.render(fragment=42),  # type: ignore[arg-type]
        r"must be a path or GLSL text, got int",
    ),
    Case(
        "define-bad-name",
        "api",
        _render(defines={"1X": 1}, size=(4, 4)),
        r"invalid define name '1X'",
    ),
]

GLSL = [
    Case(
        "expression-too-deep",
        "glsl",
        ["check", "--fragment", "deep.frag"],
        r"deep\.frag:5: one statement holds \d+ operators.*SHADERWORKS_MAX_EXPRESSION_OPERATORS",
        files={"deep.frag": _chain(9000)},
    ),
    Case(
        "expression-too-deep-api",
        "glsl",
        lambda folder: sw.check(fragment=_chain(9000)),
        r"<fragment shader>:5: one statement holds",
        error=GLSLError,
    ),
]


@parametrize(API + GLSL)
def test_bad_input(case: Case, tmp_path: Path, capsys: pytest.CaptureFixture[str], gl) -> None:
    check_case(case, tmp_path, capsys)


def test_a_long_but_safe_expression_still_compiles(gl) -> None:
    sw.check(fragment=_chain(3000))


def test_the_limits_can_be_raised(monkeypatch: pytest.MonkeyPatch, gl) -> None:
    monkeypatch.setenv("SHADERWORKS_MAX_EXPRESSION_OPERATORS", "100")
    with pytest.raises(GLSLError, match="SHADERWORKS_MAX_EXPRESSION_OPERATORS"):
        sw.check(fragment=_chain(300))
    monkeypatch.setenv("SHADERWORKS_MAX_EXPRESSION_OPERATORS", "1000")
    sw.check(fragment=_chain(300))


def test_a_shader_too_large_for_the_driver(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path, capsys: pytest.CaptureFixture[str], gl
) -> None:
    monkeypatch.setenv("SHADERWORKS_MAX_SHADER_BYTES", "20000")
    padding = "// padding the source past the limit\n" * 1000
    case = Case(
        "shader-too-large",
        "glsl",
        ["check", "--fragment", "big.frag"],
        r"big\.frag: the shader is 3\d,\d{3} bytes.*more than the 20,000 bytes.*"
        r"SHADERWORKS_MAX_SHADER_BYTES",
        files={"big.frag": WHITE.replace("out vec4 c;", "out vec4 c;\n" + padding)},
    )
    check_case(case, tmp_path, capsys)
    monkeypatch.setenv("SHADERWORKS_MAX_SHADER_BYTES", "200000")
    sw.check(fragment=tmp_path / "big.frag")


def test_a_driver_crash_names_the_shader_being_compiled(tmp_path: Path) -> None:
    """With the limit raised past what Mesa survives, the compiler really crashes; the CLI's
    fault handler still says which files it was compiling."""
    shader = tmp_path / "crash.frag"
    shader.write_text(_chain(20_000))
    env = {**os.environ, "SHADERWORKS_MAX_EXPRESSION_OPERATORS": "1000000"}
    result = subprocess.run(
        [sys.executable, "-m", "shaderworks", "check", "--fragment", str(shader)],
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
    )
    if result.returncode == 0:
        pytest.skip("this driver compiles a 20,000-term expression without crashing")
    assert result.returncode < 0 or result.returncode > 128  # killed by a signal
    assert "Segmentation fault" in result.stderr
    assert "crash.frag" in result.stderr
    assert "the OpenGL driver compiling these shaders" in result.stderr


def test_driver_allocation_failure_leaves_the_context_usable(gl) -> None:
    with pytest.raises(InputError):
        sw.render(fragment=WHITE, size=(16384, 8192))
    assert gl.error == "GL_NO_ERROR"
    assert sw.render(fragment=WHITE, size=(4, 4))[0, 0, 0] == 1.0


def test_unknown_options_are_also_type_errors() -> None:
    with pytest.raises(TypeError):
        sw.render(fragment=WHITE, sizes=(4, 4))  # type: ignore[call-arg]


def _big_include(folder: Path) -> None:
    (folder / "main.frag").write_text(
        '#version 330 core\n#include "big.glsl"\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n'
    )
    (folder / "big.glsl").write_text("// a large include\n" * 200)


def _fifo_texture(folder: Path) -> None:
    (folder / "t.frag").write_text(
        "#version 330 core\nuniform sampler2D tex;\nout vec4 c;\n"
        "void main() { c = texture(tex, vec2(0.5)); }\n"
    )
    os.mkfifo(folder / "pipe.png")


FILES = [
    Case(
        "include-too-large",
        "glsl",
        lambda folder: sw.check(fragment=folder / "main.frag"),
        r"main\.frag:2: included file .*big\.glsl is 3,800 bytes, more than the 1,000",
        setup=_big_include,
        error=GLSLError,
    ),
    Case(
        "texture-fifo-api",
        "api",
        lambda folder: sw.render(
            fragment=folder / "t.frag", uniforms={"tex": str(folder / "pipe.png")}, size=(2, 2)
        ),
        r"pipe\.png.*(FIFO|not a regular file)",
        setup=_fifo_texture,
    ),
]


@parametrize(FILES)
def test_bad_files(
    case: Case,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
    gl,
) -> None:
    monkeypatch.setenv("SHADERWORKS_MAX_SHADER_FILE_BYTES", "1000")
    check_case(case, tmp_path, capsys)


def test_a_panorama_file_feeds_a_cube_sampler_from_the_api(tmp_path: Path, gl) -> None:
    from PIL import Image

    panorama = np.zeros((8, 16, 3), np.uint8)
    panorama[:, :, 1] = 255  # green everywhere
    Image.fromarray(panorama).save(tmp_path / "sky.png")
    fragment = (
        "#version 330 core\nuniform samplerCube sky;\nout vec4 c;\n"
        "void main() { c = texture(sky, vec3(0.3, 0.5, -1.0)); }\n"
    )
    image = sw.render(fragment=fragment, uniforms={"sky": str(tmp_path / "sky.png")}, size=(2, 2))
    assert image[0, 0, :3] == pytest.approx((0, 1, 0), abs=1e-2)


GEOMETRY_ONLY = [
    Case(
        "max-vertices-without-geometry-api",
        "api",
        _render(max_vertices=4, size=(2, 2)),
        r"max_vertices \(--max-vertices\) applies to a geometry shader, and none is given",
    ),
    Case(
        "output-primitive-without-geometry-cli",
        "cli",
        ["render", "--fragment", "f.frag", "--output-primitive", "points", "-o", "x.png"],
        r"output_primitive \(--output-primitive\) applies to a geometry shader",
        files={"f.frag": WHITE},
    ),
    Case(
        "point-size-zero-cli",
        "cli",
        ["render", "--fragment", "f.frag", "--point-size", "0", "-o", "x.png"],
        r"--point-size must be above 0",
        files={"f.frag": WHITE},
    ),
    Case(
        "point-size-with-project-cli",
        "cli",
        ["render", str(ROOT / "examples" / "outline"), "--point-size", "3", "-o", "x.png"],
        r"--point-size does not apply to a project",
    ),
]


@parametrize(GEOMETRY_ONLY)
def test_geometry_options_need_a_geometry_shader(
    case: Case, tmp_path: Path, capsys: pytest.CaptureFixture[str], gl
) -> None:
    check_case(case, tmp_path, capsys)


def test_point_size_reaches_the_draw(tmp_path: Path, gl) -> None:
    from shaderworks.cli.main import main

    vertex = tmp_path / "p.vert"
    vertex.write_text(
        "#version 330 core\nlayout(location = 0) in vec3 vPosition;\n"
        "void main() { gl_Position = vec4(0.0, 0.0, 0.0, 1.0); }\n"
    )
    (tmp_path / "f.frag").write_text(WHITE)
    covered = []
    for size in ("1", "5"):
        out = tmp_path / f"p{size}.npy"
        argv = ["render", "--vertex", str(vertex), "--fragment", str(tmp_path / "f.frag")]
        argv += ["--mesh", "cube", "--primitive", "points", "--point-size", size]
        assert main([*argv, "--size", "16x16", "-o", str(out)]) == 0
        covered.append(int((np.load(out)[..., 3] > 0).sum()))
    assert covered == [1, 25]


@pytest.mark.parametrize("name", ["fbm", "turbulence", "ridged"])
def test_fractal_sums_name_unknown_options(name: str) -> None:
    from shaderworks import noise
    from shaderworks.errors import OptionError

    with pytest.raises(OptionError, match=rf"(?s){name}\(\): unknown option 'fadee'.*'fade'"):
        getattr(noise, name)(np.zeros(3), np.zeros(3), fadee="cubic")
    assert getattr(noise, name)(np.zeros(3), np.zeros(3), fade="cubic").shape == (3,)
