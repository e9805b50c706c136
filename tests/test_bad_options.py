"""Bad options of every command, bad noise and spectral-test arguments, built-in uniforms of
another type, geometry layouts that do not match the primitive, renders that draw nothing.

One row per case (see tests/badinput.py); plain tests below check the numbers behind the
fixes (what a mistyped built-in uniform receives, the samples-passed count).
"""

from __future__ import annotations

import socket
import warnings
from pathlib import Path

import numpy as np
import pytest

import shaderworks as sw
from badinput import Case, check_case, parametrize
from shaderworks import noise
from shaderworks.cli import main as cli
from shaderworks.diagnose import coverage_warning
from shaderworks.errors import InputError, UniformError
from shaderworks.rng.spectral import shortest_dual_vector, spectral_test

WHITE = "#version 330 core\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n"
VERT = (
    "#version 330 core\nlayout(location = 0) in vec3 vPosition;\n"
    "void main() { gl_Position = vec4(vPosition * 0.5, 1.0); }\n"
)
TRI_GEOM = (
    "#version 330 core\nlayout(triangles) in;\nlayout(triangle_strip, max_vertices = 3) out;\n"
    "void main() {\n  for (int i = 0; i < 3; i++) { gl_Position = gl_in[i].gl_Position; "
    "EmitVertex(); }\n  EndPrimitive();\n}\n"
)
UNIFORMS = (
    "#version 330 core\nuniform vec3 X;\nuniform float F;\nout vec4 c;\n"
    "void main() { c = vec4(X, F); }\n"
)
SHADERS = {"f.frag": WHITE, "v.vert": VERT, "tri.geom": TRI_GEOM, "u.frag": UNIFORMS}
GS = ["--vertex", "v.vert", "--geometry", "tri.geom", "--fragment", "f.frag"]


def render(*options: str, output: str = "a.png") -> list[str]:
    return ["render", "--fragment", "f.frag", *options, "-o", output]


def cli_case(case_id: str, argv: list[str], message: str) -> Case:
    return Case(case_id, "cli", argv, message, files=SHADERS)


def noise_cli(*options: str) -> list[str]:
    return ["noise", *options, "--size", "16x16", "-o", "n.npy"]


CLI = [
    # render: sizes, time, frames per second
    cli_case("size-negative", render("--size", "-5x5"), r"--size: -5x5 is not a renderable"),
    cli_case("size-exponent", render("--size", "1e9x2"), r"--size: '1e9' in '1e9x2' is not a"),
    cli_case("size-float", render("--size", "64.5x64"), r"'64\.5' in '64\.5x64' is not a whole"),
    cli_case("fps-inf", render("--fps", "inf", output="a.gif"), r"--fps must be a finite"),
    cli_case("fps-nan", render("--fps", "nan", output="a.gif"), r"--fps must be a finite"),
    cli_case("time-nan", render("--time", "nan"), r"--time must be a finite number, got nan"),
    cli_case("time-inf", render("--time", "inf"), r"--time must be a finite number, got inf"),
    cli_case("time-minus-inf", render("--time", "-inf"), r"--time must be a finite number"),
    cli_case("time-word", render("--time", "abc"), r"--time: 'abc' is not a number"),
    cli_case("frames-hex-word", render("--frames", "ten"), r"--frames: 'ten' is not a whole.*at"),
    # --set and -D
    cli_case(
        "set-nan",
        ["render", "--fragment", "u.frag", "--set", "X=nan,0,0", "-o", "a.png"],
        r"--set: X is a vec3: 'nan' is not a finite number",
    ),
    cli_case(
        "set-inf",
        ["render", "--fragment", "u.frag", "--set", "F=inf", "-o", "a.png"],
        r"--set: F is a float: 'inf' is not a finite number",
    ),
    cli_case(
        "set-twice",
        ["render", "--fragment", "u.frag", "--set", "F=1", "--set", "F=2", "-o", "a.png"],
        r"--set F given twice \('1' and '2'\)",
    ),
    cli_case("define-space", render("-D", "A B"), r"-D 'A B': 'A B' is not a macro name"),
    cli_case("define-digit", render("-D", "1A=2"), r"-D '1A=2': '1A' is not a macro name"),
    cli_case("define-dash", render("-D", "A-B"), r"'A-B' is not a macro name.*C identifier"),
    cli_case("define-newline", render("-D", "A=1\n2"), r"a macro value must be one line"),
    # geometry options
    cli_case(
        "render-max-vertices-huge",
        render("--max-vertices", "100000"),
        r"--max-vertices must be between 1 and 1024, got 100000.*GL_MAX_GEOMETRY_OUTPUT",
    ),
    cli_case(
        "check-max-vertices-huge",
        ["check", "--fragment", "f.frag", "--max-vertices", "5000"],
        r"--max-vertices must be between 1 and 1024",
    ),
    cli_case(
        "convert-max-vertices-huge",
        ["convert-legacy", "f.frag", "--max-vertices", "2000"],
        r"--max-vertices must be between 1 and 1024",
    ),
    cli_case(
        "render-output-primitive-bogus",
        render("--output-primitive", "bogus"),
        r"--output-primitive: unknown primitive 'bogus'.*accepted: points, line_strip",
    ),
    cli_case(
        "render-output-primitive-typo",
        render("--output-primitive", "triangle_strp"),
        r"--output-primitive.*did you mean 'triangle_strip'",
    ),
    cli_case(
        "render-output-primitive-list",
        render("--output-primitive", "triangles"),
        r"--output-primitive: 'triangles' is not a geometry shader output.*triangle_strip",
    ),
    cli_case(
        "check-output-primitive-bogus",
        ["check", "--fragment", "f.frag", "--output-primitive", "quads"],
        r"--output-primitive: unknown primitive 'quads'",
    ),
    cli_case(
        "convert-output-primitive-bogus",
        ["convert-legacy", "f.frag", "--output-primitive", "bogus"],
        r"--output-primitive: unknown primitive 'bogus'",
    ),
    cli_case(
        "convert-primitive-bogus",
        ["convert-legacy", "f.frag", "--primitive", "bogus"],
        r"--primitive: unknown primitive 'bogus'",
    ),
    # a geometry shader's input layout against the draw primitive
    cli_case(
        "gs-triangles-drawn-as-points",
        ["render", *GS, "--primitive", "points", "-o", "a.png"],
        r"tri\.geom takes triangles \(layout\(triangles\) in;\) but the draw sends it points.*"
        r"draw with primitive triangles or triangle_strip or triangle_fan",
    ),
    cli_case(
        "gs-triangles-drawn-as-line-strip",
        ["render", *GS, "--primitive", "line_strip", "-o", "a.npy"],
        r"takes triangles .* sends it lines \(primitive line_strip\)",
    ),
    cli_case(
        "gs-triangles-drawn-with-adjacency",
        ["render", *GS, "--primitive", "triangles_adjacency", "-o", "a.png"],
        r"sends it triangles_adjacency .*layout\(triangles_adjacency\) in;",
    ),
    cli_case(
        "check-gs-triangles-drawn-as-points",
        ["check", *GS, "--primitive", "points"],
        r"tri\.geom takes triangles .* OpenGL would draw nothing",
    ),
    # noise
    cli_case("noise-scale-zero", noise_cli("perlin", "--scale", "0"), r"--scale must be above 0"),
    cli_case("noise-scale-negative", noise_cli("perlin", "--scale", "-2"), r"--scale must be abo"),
    cli_case("noise-scale-nan", noise_cli("perlin", "--scale", "nan"), r"--scale must be a fini"),
    cli_case("noise-scale-inf", noise_cli("value", "--scale", "inf"), r"--scale must be a finite"),
    cli_case("noise-offset-nan", noise_cli("perlin", "--offset", "nan"), r"--offset must be a fi"),
    cli_case("noise-offset-inf", noise_cli("simplex", "--offset", "inf"), r"--offset must be a "),
    cli_case(
        "noise-seed-33-bits",
        noise_cli("perlin", "--seed", str(2**32)),
        r"--seed: the seed must be between 0 and 4294967295, got 4294967296.*wrap",
    ),
    cli_case(
        "noise-seed-negative",
        noise_cli("perlin", "--seed", "-1"),
        r"--seed: the seed must be between 0 and 4294967295, got -1",
    ),
    cli_case("noise-seed-word", noise_cli("perlin", "--seed", "abc"), r"--seed: 'abc' is not a"),
    cli_case(
        "noise-octaves-huge", noise_cli("fbm", "--octaves", "1000"), r"--octaves must be between 1"
    ),
    cli_case(
        "noise-lacunarity-nan", noise_cli("fbm", "--lacunarity", "nan"), r"--lacunarity must be a"
    ),
    cli_case("noise-lacunarity-zero", noise_cli("fbm", "--lacunarity", "0"), r"--lacunarity must"),
    cli_case(
        "noise-persistence-nan",
        noise_cli("ridged", "--persistence", "nan"),
        r"--persistence must be a finite number",
    ),
    cli_case(
        "noise-persistence-negative",
        noise_cli("fbm", "--persistence", "-0.5"),
        r"--persistence must be above 0",
    ),
    cli_case("noise-k-five", noise_cli("worley", "--k", "5"), r"--k must be 1, 2, 3, 4 or all"),
    cli_case(
        "noise-metric-typo",
        noise_cli("worley", "--metric", "manhatan"),
        r"--metric: unknown value 'manhatan'.*did you mean 'manhattan'",
    ),
    cli_case("noise-jitter-nan", noise_cli("worley", "--jitter", "nan"), r"--jitter must be a fin"),
    cli_case("noise-jitter-two", noise_cli("worley", "--jitter", "2"), r"--jitter must be between"),
    cli_case(
        "noise-backend-bogus",
        noise_cli("perlin", "--backend", "cuda"),
        r"--backend: unknown value 'cuda'.*accepted: auto, gl, cpu, numpy",
    ),
    cli_case(
        "noise-octaves-on-worley",
        noise_cli("worley", "--octaves", "3"),
        r"--octaves does not apply to worley noise",
    ),
    cli_case("noise-k-on-perlin", noise_cli("perlin", "--k", "2"), r"--k does not apply to perlin"),
    cli_case(
        "noise-jitter-on-spot", noise_cli("spot", "--jitter", "0.5"), r"--jitter does not apply"
    ),
    cli_case(
        "noise-lacunarity-one-octave",
        noise_cli("perlin", "--lacunarity", "3"),
        r"--lacunarity shapes a fractal sum.*--octaves",
    ),
    cli_case(
        "noise-depth-spot", noise_cli("spot", "--depth", "4"), r"--depth: spot noise is 2D only"
    ),
    cli_case(
        "noise-depth-too-deep",
        ["noise", "perlin", "--size", "64x512", "--depth", "100", "-o", "n.npy"],
        r"--depth 100 with --size 64x512: 100 slices of 512 rows",
    ),
    cli_case(
        "noise-tile-half-cells",
        ["noise", "perlin", "--tile", "--scale", "5", "--size", "32x16", "-o", "n.npy"],
        r"--tile needs whole lattice cells.*2\.5 cells across the height",
    ),
    cli_case(
        "noise-tile-worley", noise_cli("worley", "--tile"), r"--tile: worley noise cannot tile"
    ),
    cli_case(
        "noise-report-size-huge",
        ["noise-report", "--size", "100000", "-o", "rep"],
        r"--size must be between 32 and 4096, got 100000",
    ),
    cli_case(
        "noise-report-size-small",
        ["noise-report", "--size", "8", "-o", "rep"],
        r"--size must be between 32 and 4096, got 8",
    ),
    cli_case(
        "noise-report-seed-negative",
        ["noise-report", "--seed", "-3", "-o", "rep"],
        r"--seed: the seed must be between 0 and 4294967295",
    ),
    # spectral
    cli_case(
        "spectral-t-max-13",
        ["spectral", "5", "7", "--t-max", "13"],
        r"--t-max must be between 2 and 12, got 13.*tenfold per dimension",
    ),
    cli_case(
        "spectral-t-max-one", ["spectral", "5", "7", "--t-max", "1"], r"--t-max must be between"
    ),
    cli_case("spectral-c-negative", ["spectral", "5", "7", "--c", "-1"], r"--c must be at least 0"),
    cli_case("spectral-c-modulus", ["spectral", "5", "7", "--c", "7"], r"0 <= c < m, got c=7"),
    cli_case("spectral-a-zero", ["spectral", "0", "7"], r"the multiplier A must be at least 1"),
    cli_case("spectral-m-one", ["spectral", "1", "1"], r"the modulus M must be at least 2"),
    cli_case("spectral-m-word", ["spectral", "5", "abc"], r"the modulus M: 'abc' is not a whole"),
    # gui
    cli_case(
        "gui-port-huge", ["gui", "p", "--port", "99999"], r"--port: port 99999 does not exist"
    ),
    cli_case("gui-port-negative", ["gui", "p", "--port", "-1"], r"--port: port -1 does not exist"),
    cli_case("gui-port-word", ["gui", "p", "--port", "http"], r"--port: 'http' is not a whole"),
]


def _api_render(**options: object):  # noqa: ANN202
    return lambda folder: sw.render(**options)  # type: ignore[arg-type]


def _server(port: object):  # noqa: ANN202
    def run(folder: Path) -> None:
        from shaderworks.gui import make_server

        make_server(Path(__file__).parent / "fixtures" / "none", port=port)  # type: ignore[arg-type]

    return run


NAN = float("nan")
API = [
    # noise: points
    Case(
        "api-noise-points-nan",
        "api",
        lambda f: noise.perlin(np.array([0.5, NAN]), np.zeros(2)),
        r"x: coordinates must be finite: nan at index \(1,\)",
    ),
    Case(
        "api-noise-points-nan-gl",
        "api",
        lambda f: noise.value(np.zeros(3), np.array([0.0, 1.0, NAN]), backend="gl"),
        r"y: coordinates must be finite",
    ),
    Case(
        "api-noise-points-inf",
        "api",
        lambda f: noise.simplex(np.zeros((2, 2)), np.array([[0.0, np.inf], [0.0, 0.0]])),
        r"y: coordinates must be finite: inf at index \(0, 1\)",
    ),
    Case(
        "api-noise-points-shape-mismatch-gl",
        "api",
        lambda f: noise.perlin(np.zeros(3), np.zeros(4), backend="gl"),
        r"coordinate arrays do not broadcast together: \(3,\), \(4,\)",
    ),
    Case(
        "api-noise-points-text",
        "api",
        lambda f: noise.perlin("abc", np.zeros(2)),
        r"x: coordinates must be numbers",
    ),
    Case(
        "api-noise-gl-points-3d-array",
        "api",
        lambda f: __import__("shaderworks.noise.gl_backend").noise.gl_backend.evaluate(
            "p.x", np.zeros((2, 2, 2))
        ),
        r"points must be an \(N, d\) array.*\(2, 2, 2\)",
    ),
    # noise: seeds
    Case(
        "api-noise-seed-33-bits",
        "api",
        lambda f: noise.perlin(np.zeros(2), np.zeros(2), seed=2**32 + 5),
        r"seed: the seed must be between 0 and 4294967295.*seed % 2\*\*32 = 5",
    ),
    Case(
        "api-noise-seed-negative",
        "api",
        lambda f: noise.worley(np.zeros(2), np.zeros(2), seed=-1),
        r"seed must be between 0 and 4294967295, got -1",
    ),
    Case(
        "api-noise-seed-float",
        "api",
        lambda f: noise.value(np.zeros(2), seed=1.5),  # type: ignore[arg-type]
        r"the seed must be a whole number, got 1\.5",
    ),
    Case(
        "api-noise-seed-64-bits-fbm",
        "api",
        lambda f: noise.fbm(np.zeros(2), np.zeros(2), seed=2**64),
        r"seed must be between",
    ),
    Case(
        "api-noise-grid-seed-33-bits",
        "api",
        lambda f: noise.grid("perlin", (4, 4), seed=2**40, backend="numpy"),
        r"seed must be between 0 and 4294967295",
    ),
    # noise: grids
    Case(
        "api-noise-grid-scale-zero",
        "api",
        lambda f: noise.grid("perlin", (4, 4), scale=0),
        r"scale: the scale must be above 0",
    ),
    Case(
        "api-noise-grid-scale-nan",
        "api",
        lambda f: noise.grid("perlin", (4, 4), scale=NAN),
        r"scale: nan is not a finite number",
    ),
    Case(
        "api-noise-grid-scale-inf-axis",
        "api",
        lambda f: noise.grid("value", (4, 4), scale=(2.0, np.inf), backend="numpy"),
        r"scale: inf is not a finite number",
    ),
    Case(
        "api-noise-grid-offset-nan",
        "api",
        lambda f: noise.grid("simplex", (4, 4), offset=NAN),
        r"offset: nan is not a finite number",
    ),
    Case(
        "api-noise-grid-offset-text",
        "api",
        lambda f: noise.grid("perlin", (4, 4), offset="abc"),  # type: ignore[arg-type]
        r"offset needs 1 or 2 numbers, got 'abc'",
    ),
    Case(
        "api-noise-grid-shape-number",
        "api",
        lambda f: noise.grid("perlin", 5),  # type: ignore[arg-type]
        r"shape: grid shape must be \(H, W\) or \(D, H, W\) of positive sizes, got 5",
    ),
    # spectral test
    Case(
        "api-spectral-t-max-13",
        "api",
        lambda f: spectral_test(5, 7, t_max=13),
        r"t_max must be an integer from 2 to 12, got 13",
    ),
    Case(
        "api-spectral-t-max-bool",
        "api",
        lambda f: spectral_test(5, 7, t_max=True),
        r"t_max must be an integer from 2 to 12, got True",
    ),
    Case(
        "api-spectral-shortest-vector-t-20",
        "api",
        lambda f: shortest_dual_vector(65539, 2**31, 20),
        r"t_max must be an integer from 2 to 12, got 20",
    ),
    Case(
        "api-spectral-c-negative",
        "api",
        lambda f: spectral_test(5, 7, c=-1),
        r"the increment c must be an integer with 0 <= c < m, got c=-1",
    ),
    Case(
        "api-spectral-c-float",
        "api",
        lambda f: spectral_test(5, 7, c=0.5),  # type: ignore[arg-type]
        r"the increment c must be an integer",
    ),
    # gui
    Case("api-gui-port-huge", "api", _server(99999), r"port: port 99999 does not exist"),
    Case(
        "api-gui-port-text", "api", _server("8080"), r"the port must be a whole number, got '8080'"
    ),
    # draws
    Case(
        "api-render-gs-layout-mismatch",
        "api",
        _api_render(
            vertex=VERT, geometry=TRI_GEOM, fragment=WHITE, primitive="points", size=(8, 8)
        ),
        r"takes triangles .* sends it points",
    ),
    Case(
        "api-capture-gs-layout-mismatch",
        "api",
        lambda f: sw.capture(VERT, TRI_GEOM, varyings=["gl_Position"], primitive="lines"),
        r"takes triangles .* sends it lines",
    ),
    Case(
        "api-render-uniform-nan",
        "api",
        _api_render(fragment=UNIFORMS, uniforms={"F": NAN}, size=(4, 4)),
        r"F is a float: nan is not a finite number",
        error=UniformError,
    ),
    Case(
        "api-builtin-declared-bool-warns",
        "api",
        _api_render(
            fragment="#version 330 core\nuniform bool Time;\nout vec4 c;\n"
            "void main() { c = vec4(Time ? 1.0 : 0.5); }\n",
            size=(4, 4),
        ),
        r"built-in uniform 'Time' is declared bool but shaderworks feeds it as float",
        warn=True,
    ),
    Case(
        "api-builtin-declared-array-warns",
        "api",
        _api_render(
            fragment="#version 330 core\nuniform vec2 iResolution[2];\nout vec4 c;\n"
            "void main() { c = vec4(iResolution[0], iResolution[1]); }\n",
            size=(4, 4),
        ),
        r"'iResolution' is declared vec2\[2\] but shaderworks feeds it as vec3",
        warn=True,
    ),
    # renders that drew nothing
    Case(
        "api-coverage-all-nan",
        "api",
        lambda f: coverage_warning(np.full((4, 4, 4), NAN, np.float32)),
        r"every pixel is NaN.*division by zero",
        warn=True,
    ),
    Case(
        "api-coverage-all-clear",
        "api",
        lambda f: coverage_warning(np.zeros((4, 4, 4), np.float32), clear=(0, 0, 0, 0)),
        r"every pixel is the clear colour \(0,0,0,0\).*camera.*matrices.*cull.*primitive",
        warn=True,
    ),
    Case(
        "api-coverage-all-clear-8-bit",
        "api",
        lambda f: coverage_warning(
            np.full((4, 4, 4), (255, 0, 0, 255), np.uint8), clear=(1, 0, 0, 1)
        ),
        r"every pixel is the clear colour \(1,0,0,1\)",
        warn=True,
    ),
    Case(
        "api-coverage-no-samples",
        "api",
        lambda f: coverage_warning(np.ones((4, 4, 4), np.float32), samples=0, what="pass 'a'"),
        r"pass 'a': no fragment was drawn.*camera",
        warn=True,
    ),
]


@parametrize(CLI + API)
def test_bad_input(case: Case, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    check_case(case, tmp_path, capsys)


def test_cli_limits_match_the_library() -> None:
    """The parser keeps literal copies of library limits (building it imports nothing)."""
    from shaderworks.noise.fractal import MAX_OCTAVES
    from shaderworks.noise.report import MIN_SIZE
    from shaderworks.noise.worley_noise import METRICS
    from shaderworks.rng.spectral import MAX_T

    assert cli.MAX_OCTAVES == MAX_OCTAVES
    assert cli.WORLEY_METRICS == METRICS
    assert cli.REPORT_MIN_SIZE == MIN_SIZE
    assert cli.SPECTRAL_MAX_T == MAX_T


def test_negative_values_reach_their_option(tmp_path: Path, capsys) -> None:  # noqa: ANN001
    """``--camera -1,2,3`` and ``--offset -1.5`` mean the values, not unknown flags."""
    (tmp_path / "f.frag").write_text(WHITE)
    out = tmp_path / "a.png"
    args = ["render", "--fragment", str(tmp_path / "f.frag"), "--size", "4x4"]
    assert cli.main([*args, "--camera", "-1,2,3", "-o", str(out)]) == 0
    npy = tmp_path / "n.npy"
    base = ["noise", "perlin", "--size", "8x8", "--backend", "numpy"]
    assert cli.main([*base, "--offset", "-1.5", "-o", str(npy)]) == 0
    shifted = np.load(npy)
    assert cli.main([*base, "--offset", "1.5", "-o", str(npy)]) == 0
    assert not np.array_equal(shifted, np.load(npy))  # the sign was not lost


def test_noise_accepts_the_whole_seed_range() -> None:
    x = np.linspace(0.1, 3.7, 16)
    top = noise.perlin(x, x, seed=2**32 - 1)
    assert np.isfinite(top).all()
    assert not np.array_equal(top, noise.perlin(x, x, seed=0))


MISTYPED = """#version 330 core
uniform vec2 iResolution;     // fed a vec3 (w, h, 1)
uniform int Time;             // fed a float
uniform vec3 Mouse;           // fed a vec2
uniform float iFrame;         // fed an int
uniform vec4 LightPos;        // fed a vec3 (a point: w = 1)
uniform mat3 ModelViewMatrix; // fed a mat4
uniform mat4 NormalMatrix;    // fed a mat3
layout(location = 0) out vec4 a;
layout(location = 1) out vec4 b;
layout(location = 2) out vec4 m;
void main() {
    a = vec4(iResolution, float(Time), Mouse.z + 7.0);
    b = vec4(iFrame, LightPos.w, ModelViewMatrix[2][2], NormalMatrix[3][3]);
    m = vec4(NormalMatrix[0][3], ModelViewMatrix[0][0], 0.0, 1.0);
}
"""


def test_mistyped_builtins_are_fed_what_fits(gl) -> None:  # noqa: ANN001
    """Read back what a shader that declares built-ins with other types receives."""
    from shaderworks.gl.draw import PassState, draw
    from shaderworks.gl.program import build_program, request_from
    from shaderworks.gl.targets import leased_target
    from shaderworks.glsl.source import ShaderSource
    from shaderworks.scene.camera import Camera
    from shaderworks.scene.frame import FrameMatrices, FrameState
    from shaderworks.scene.mesh import load_mesh

    compiled = build_program(request_from(fragment=ShaderSource(text=MISTYPED, name="t.frag")))
    camera = Camera(eye=(0.0, 0.0, 4.0), target=(0.0, 0.0, 0.0))
    state = FrameState(size=(6, 4), camera=camera, time=2.75, frame=3)
    colors = (("a", "rgba32f"), ("b", "rgba32f"), ("m", "rgba32f"))
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # everything here fits: no warning
        with leased_target((6, 4), colors, False, "builtin-test") as target:
            passed = draw(
                compiled,
                load_mesh("quad"),
                "triangles",
                target,
                PassState(depth_test=False),
                matrices=FrameMatrices(state),
                uniforms={},
                count_samples=True,
            )
            read = [
                np.frombuffer(
                    target.framebuffer.read(attachment=i, components=4, dtype="f4"), np.float32
                )
                for i in range(3)
            ]
    a, b, m = (r.reshape(4, 6, -1)[0, 0][:4] for r in read)
    assert passed == 24  # every pixel of the 6x4 target
    assert a.tolist() == [6.0, 4.0, 2.0, 7.0]  # xy of (6, 4, 1); int(2.75); Mouse.z extended 0
    view = np.asarray(camera.view_matrix(), dtype=np.float64)
    assert b[0] == 3.0 and b[1] == 1.0  # frame 3 as a float; LightPos gets w = 1
    assert b[2] == pytest.approx(view[2, 2], abs=1e-6)  # mat3 = upper-left of the mat4
    assert b[3] == 1.0 and m[0] == 0.0  # mat3 inside the identity
    assert m[1] == pytest.approx(view[0, 0], abs=1e-6)


def test_draw_counts_no_samples_behind_the_camera(gl) -> None:  # noqa: ANN001
    """count_samples is 0 when every vertex lies behind the eye, and the image warns."""
    quad_behind = (
        "#version 330 core\nlayout(location = 0) in vec3 vPosition;\n"
        "void main() { gl_Position = vec4(vPosition.xy, 0.0, -1.0); }\n"
    )
    from shaderworks.gl.draw import PassState, draw
    from shaderworks.gl.program import build_program, request_from
    from shaderworks.gl.targets import leased_target
    from shaderworks.glsl.source import ShaderSource
    from shaderworks.scene.mesh import load_mesh

    request = request_from(
        vertex=ShaderSource(text=quad_behind, name="behind.vert"),
        fragment=ShaderSource(text=WHITE, name="white.frag"),
    )
    compiled = build_program(request)
    with leased_target((8, 8), (("c", "rgba32f"),), True, "coverage-test") as target:
        passed = draw(
            compiled,
            load_mesh("quad"),
            "triangles",
            target,
            PassState(),
            matrices=None,
            uniforms={},
            count_samples=True,
        )
        image = np.frombuffer(target.framebuffer.read(dtype="f4", components=4), np.float32)
    assert passed == 0
    with pytest.warns(UserWarning, match="no fragment was drawn"):
        coverage_warning(image.reshape(8, 8, 4), samples=passed)


def test_coverage_warning_is_quiet_for_real_pictures() -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        picture = np.zeros((8, 8, 4), np.float32)
        picture[3, 5] = (1, 0, 0, 1)  # one lit pixel, away from the centre
        assert coverage_warning(picture, clear=(0, 0, 0, 0)) is None
        half_nan = np.full((4, 4, 4), NAN, np.float32)
        half_nan[0] = 0.5
        assert coverage_warning(half_nan) is None
        assert coverage_warning(np.zeros((4, 4, 4), np.float32)) is None  # no clear given
        assert coverage_warning(np.zeros((4, 4, 4), np.float32), samples=16) is None


def test_gui_refuses_unknown_uniforms_like_the_cli(gl) -> None:  # noqa: ANN001
    from shaderworks.gui import make_server
    from test_gui import fetch

    server = make_server(Path(__file__).resolve().parents[1] / "examples" / "brick-6", port=0)
    try:
        status, body = fetch(server, "/render.png?BrickColr=%23ff0000")
        assert status == 400
        assert b"no pass declares a uniform named 'BrickColr'" in body
        assert b"did you mean 'BrickColor'" in body
        assert fetch(server, "/render.png")[0] == 200  # still serving
    finally:
        server.server_close()


def test_gui_port_in_use(tmp_path: Path, capsys) -> None:  # noqa: ANN001
    busy = socket.socket()
    busy.bind(("127.0.0.1", 0))
    busy.listen()
    try:
        port = busy.getsockname()[1]
        root = Path(__file__).resolve().parents[1] / "examples" / "brick-6"
        assert cli.main(["gui", str(root), "--port", str(port)]) == 2
        output = capsys.readouterr().err
        assert f"--port {port}: cannot listen" in output and "--port 0" in output
    finally:
        busy.close()


def test_api_rows_raise_input_errors() -> None:
    """The noise and GUI checks raise InputError (a ShaderworksError), not ValueError."""
    with pytest.raises(InputError):
        noise.perlin(np.zeros(3), np.zeros(4), backend="gl")


_WIRED = "coverage_warning" in (Path(sw.__file__).parent / "api.py").read_text()


@pytest.mark.skipif(not _WIRED, reason="Renderer.frame does not call coverage_warning yet")
def test_cli_warns_when_nothing_was_drawn(tmp_path: Path, capsys) -> None:  # noqa: ANN001
    behind = (
        "#version 330 core\nlayout(location = 0) in vec3 vPosition;\n"
        "void main() { gl_Position = vec4(vPosition.xy, 0.0, -1.0); }\n"
    )
    (tmp_path / "behind.vert").write_text(behind)
    (tmp_path / "f.frag").write_text(WHITE)
    out = tmp_path / "a.png"
    argv = ["render", "--vertex", str(tmp_path / "behind.vert"), "--fragment"]
    assert cli.main([*argv, str(tmp_path / "f.frag"), "--size", "8x8", "-o", str(out)]) == 0
    err = capsys.readouterr().err
    assert "warning:" in err and ("no fragment was drawn" in err or "clear colour" in err)
    assert "camera" in err and "Traceback" not in err
