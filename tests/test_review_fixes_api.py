"""Review findings of issue 10 on the API, project and engine side: one row per bad input.

Each row failed before its fix (a traceback from deep inside, a silent black render, a
message without the place, or a CLI flag named to an API caller).
"""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

import shaderworks as sw
from badinput import Case, check_case, parametrize
from shaderworks import noise
from shaderworks.api import OptionError
from shaderworks.gl.worker import ProcessGLWorker

SAMPLER_FRAG = """#version 330
uniform sampler2D T;
in vec2 uv;
out vec4 color;
void main() { color = texture(T, uv); }
"""

PLAIN_FRAG = """#version 330
out vec4 color;
void main() { color = vec4(1.0); }
"""

CAPTURE_VERT = """#version 330
in vec3 position;
out vec3 moved;
void main() { moved = position; gl_Position = vec4(position, 1.0); }
"""

MESH_VERT = """#version 330
in vec3 position;
void main() { gl_Position = vec4(position, 1.0); }
"""

TRIANGLE_GEOM = """#version 330
layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;
void main() {
    for (int i = 0; i < 3; i++) { gl_Position = gl_in[i].gl_Position; EmitVertex(); }
    EndPrimitive();
}
"""


def write_png(path: Path) -> None:
    from PIL import Image

    Image.new("RGB", (2, 2), (255, 0, 0)).save(path)


def project(passes: str, extra: str = "", **files: str | bytes) -> dict[str, str | bytes]:
    """A project folder ``p`` with one or more passes (TOML text) and its shader files."""
    toml = f'[project]\nname = "p"\nsize = [8, 8]\n{extra}\n{passes}'
    return {"p/shaderworks.toml": toml, **{f"p/{name}": text for name, text in files.items()}}


SAMPLER_PROJECT = project(
    '[[passes]]\nname = "a"\nfragment = "t.frag"\n', **{"t.frag": SAMPLER_FRAG}
)


def api(function: Callable[..., Any], *args: Any, **kwargs: Any) -> Callable[[Path], Any]:
    return lambda _folder: function(*args, **kwargs)


def with_env(name: str, value: str, call: Callable[[], Any]) -> Callable[[Path], Any]:
    def run(_folder: Path) -> Any:
        before = os.environ.get(name)
        os.environ[name] = value
        try:
            return call()
        finally:
            if before is None:
                del os.environ[name]
            else:
                os.environ[name] = before

    return run


def worker_call(timeout: object) -> Callable[[Path], Any]:
    def run(_folder: Path) -> Any:
        with ProcessGLWorker() as worker:
            return worker.call(os.getpid, timeout=timeout)  # type: ignore[arg-type]

    return run


class _DeadOnStart(ProcessGLWorker):
    """A worker whose child dies as soon as it starts (as one without a driver would)."""

    def _start(self) -> None:
        super()._start()
        self._process.kill()
        self._process.join(10)


def dead_worker(_folder: Path) -> Any:
    with _DeadOnStart() as worker:
        return worker.call(os.getpid)


def render_sampler(value: object) -> Callable[[Path], Any]:
    return api(sw.render, fragment=SAMPLER_FRAG, size=(4, 4), uniforms={"T": value})


XY = np.zeros((4, 4))

CASES = [
    # T2: a sampler given a number failed in moderngl (AttributeError: no 'use')
    Case("T2-sampler-int", "api", render_sampler(5), r"^uniforms: T is a sampler2D.*file path"),
    Case("T2-sampler-float", "api", render_sampler(1.5), r"sampler takes an image file path"),
    Case("T2-sampler-list", "api", render_sampler([1, 2]), r"got list \[1, 2\]"),
    Case("T2-sampler-bool", "api", render_sampler(True), r"got bool True"),
    # S1: the same in a project rendered black with exit 0
    Case(
        "S1-project-sampler-number",
        "cli",
        ["render", "p", "-o", "x.png"],
        r"shaderworks\.toml: uniforms\.T: T is a sampler2D: a sampler takes",
        files=project(
            '[[passes]]\nname = "a"\nfragment = "t.frag"\n',
            "[uniforms]\nT = 5\n",
            **{"t.frag": SAMPLER_FRAG},
        ),
    ),
    Case(
        "S1-render-project-sampler-number",
        "api",
        api(sw.render_project, "p", uniforms={"T": 2.0}),
        r"^uniforms: T is a sampler2D",
        files=SAMPLER_PROJECT,
    ),
    # S2: inputs naming a sampler no shader declares were ignored (the sampler read black)
    Case(
        "S2-inputs-unknown-sampler",
        "cli",
        ["render", "p", "-o", "x.png"],
        r"passes\[0\]\.inputs\.Tx: .*no sampler named 'Tx'.*did you mean 'T'",
        files=project(
            '[[passes]]\nname = "a"\nfragment = "t.frag"\ninputs = { Tx = "tex" }\n',
            '[textures.tex]\nfile = "red.png"\n',
            **{"t.frag": SAMPLER_FRAG},
        ),
        setup=lambda folder: write_png(folder / "p" / "red.png"),
    ),
    # T3, M5: camera
    Case(
        "T3-render-project-camera-int",
        "api",
        api(sw.render_project, "p", camera=5),
        r"^camera: expected a Camera or a camera string, got int 5",
        files=SAMPLER_PROJECT,
    ),
    Case(
        "T3-render-camera-int",
        "api",
        api(sw.render, fragment=PLAIN_FRAG, size=(4, 4), camera=5),
        r"^camera: expected a Camera",
    ),
    Case(
        "M5-render-camera-names-keyword",
        "api",
        api(sw.render, fragment=PLAIN_FRAG, size=(4, 4), camera="eye=1"),
        r"^camera: camera part 'eye=1'",
    ),
    Case(
        "M5-render-project-camera-names-keyword",
        "api",
        api(sw.render_project, "p", camera="eye=1"),
        r"^camera: camera part",
        files=SAMPLER_PROJECT,
    ),
    Case(
        "M5-render-project-uniforms-names-keyword",
        "api",
        api(sw.render_project, "p", uniforms={"Level": "abc"}),
        r"^uniforms: Level is a float",
        files=project(
            '[[passes]]\nname = "a"\nfragment = "u.frag"\n',
            **{
                "u.frag": "#version 330\nuniform float Level;\nout vec4 c;\n"
                "void main() { c = vec4(Level); }\n"
            },
        ),
    ),
    # T4, T7, S13: render_project's own arguments
    Case("T4-render-project-int", "api", api(sw.render_project, 42), r"got int 42"),
    Case("T4-render-project-none", "api", api(sw.render_project, None), r"got NoneType"),
    Case(
        "T7-render-project-unknown-option",
        "api",
        api(sw.render_project, "p", sise=(8, 8)),
        r"unknown option 'sise'.*did you mean 'size'",
        error=OptionError,
        files=SAMPLER_PROJECT,
    ),
    Case(
        "T7-perlin-unknown-option",
        "api",
        api(noise.perlin, XY, XY, fadee="cubic"),
        r"perlin\(\): unknown option 'fadee'.*did you mean 'fade'",
        error=OptionError,
    ),
    Case(
        "T7-grid-unknown-option",
        "api",
        api(noise.grid, "perlin", (8, 8), fadee="cubic"),
        r"grid\(\): unknown option 'fadee'",
        error=OptionError,
    ),
    Case(
        "T7-worley-unknown-option",
        "api",
        api(noise.worley, XY, XY, kk=1),
        r"did you mean 'k'",
        error=OptionError,
    ),
    Case(
        "S13-render-project-frame-negative",
        "api",
        api(sw.render_project, "p", frame=-1),
        r"frame: -1 is below 0",
        files=SAMPLER_PROJECT,
    ),
    Case(
        "S13-render-project-frame-float",
        "api",
        api(sw.render_project, "p", frame=1.5),
        r"frame: expected a whole number",
        files=SAMPLER_PROJECT,
    ),
    Case(
        "S13-render-project-turntable-string",
        "api",
        api(sw.render_project, "p", turntable="yes"),
        r"turntable: expected True, False or None, got 'yes'",
        files=SAMPLER_PROJECT,
    ),
    Case(
        "S13-render-project-uniforms-list",
        "api",
        api(sw.render_project, "p", uniforms=[("T", 1)]),
        r"^uniforms: expected a mapping",
        files=SAMPLER_PROJECT,
    ),
    # T5, S5: Mesh.from_arrays
    Case(
        "T5-mesh-strings",
        "api",
        api(sw.Mesh.from_arrays, "abc", "def"),
        r"positions are not numbers",
    ),
    Case(
        "T5-mesh-index-strings",
        "api",
        api(sw.Mesh.from_arrays, np.zeros((3, 3)), "def"),
        r"indices are not numbers",
    ),
    Case(
        "S5-mesh-2d-points-not-reshaped",
        "api",
        api(sw.Mesh.from_arrays, np.arange(12.0).reshape(6, 2), [[0, 1, 2]]),
        r"positions have shape \(6, 2\), expected \(N, 3\)",
    ),
    Case(
        "S5-mesh-negative-index",
        "api",
        api(sw.Mesh.from_arrays, np.zeros((3, 3)), [[0, 1, -5]]),
        r"negative index \(-5\)",
    ),
    Case(
        "S5-mesh-direct-negative-index",
        "api",
        api(sw.Mesh, np.zeros((3, 3)), np.zeros((3, 3)), np.zeros((3, 2)), [[0, -1, 2]]),
        r"negative index \(-1\)",
    ),
    # T6, M4: ProcessGLWorker
    Case("T6-timeout-nan", "api", worker_call(float("nan")), r"timeout: nan is not a finite"),
    Case("T6-timeout-zero", "api", worker_call(0), r"timeout: 0 is not .* above 0"),
    Case("T6-timeout-negative", "api", worker_call(-1), r"timeout: -1 is not"),
    Case("T6-timeout-string", "api", worker_call("5"), r"timeout: expected seconds"),
    Case(
        "M4-dead-worker-not-blamed-on-payload",
        "api",
        dead_worker,
        r"GL worker process was killed by SIGKILL before it got .*getpid.*could not start",
    ),
    # S11: limits from the environment
    Case(
        "S11-max-shader-bytes-word",
        "api",
        with_env("SHADERWORKS_MAX_SHADER_BYTES", "abc", lambda: sw.check(fragment=PLAIN_FRAG)),
        r"SHADERWORKS_MAX_SHADER_BYTES='abc' is not a whole number",
    ),
    Case(
        "S11-max-operators-word",
        "api",
        with_env(
            "SHADERWORKS_MAX_EXPRESSION_OPERATORS", "abc", lambda: sw.check(fragment=PLAIN_FRAG)
        ),
        r"SHADERWORKS_MAX_EXPRESSION_OPERATORS='abc'",
    ),
    Case(
        "S11-max-operators-negative",
        "api",
        with_env(
            "SHADERWORKS_MAX_EXPRESSION_OPERATORS", "-5", lambda: sw.check(fragment=PLAIN_FRAG)
        ),
        r"'-5' is not a whole number above 0",
    ),
    # M2, M3: the pass's key in capture and primitive errors
    Case(
        "M2-capture-unknown-varying",
        "cli",
        ["render", "p", "-o", "x.png"],
        r"passes\[0\]\.capture: .*nope.*hint: capture names outputs",
        files=project(
            '[[passes]]\nname = "a"\nvertex = "c.vert"\nmesh = "cube"\ncapture = ["nope"]\n'
            '[[passes]]\nname = "b"\nfragment = "f.frag"\n',
            **{"c.vert": CAPTURE_VERT, "f.frag": PLAIN_FRAG},
        ),
    ),
    Case(
        "M3-geometry-primitive-mismatch",
        "cli",
        ["render", "p", "-o", "x.png"],
        r"passes\[0\]\.primitive: .*takes triangles.*the pass's primitive key",
        files=project(
            '[[passes]]\nname = "a"\nvertex = "m.vert"\ngeometry = "t.geom"\n'
            'fragment = "f.frag"\nmesh = "cube"\nprimitive = "points"\n',
            **{"m.vert": MESH_VERT, "t.geom": TRIANGLE_GEOM, "f.frag": PLAIN_FRAG},
        ),
    ),
    # M6: an #include naming a folder
    Case(
        "M6-include-folder",
        "api",
        api(sw.check, fragment="i.frag"),
        r"i\.frag:2: #include \"ro\" names .*ro, which is a folder, not a file",
        files={
            "i.frag": '#version 330\n#include "ro"\nout vec4 c;\nvoid main() { c = vec4(1); }\n'
        },
        setup=lambda folder: (folder / "ro").mkdir(),
    ),
]


# Not a failure before the fix: it guards that the CLI still names its own flag.
GUARDS = [
    Case(
        "M5-cli-project-keeps-set-flag",
        "cli",
        ["render", "p", "-o", "x.png", "--camera", "eye=1"],
        r"--camera: camera part",
        files=SAMPLER_PROJECT,
    ),
]


@parametrize(CASES)
def test_bad_input(case: Case, tmp_path: Path, capsys: Any) -> None:
    check_case(case, tmp_path, capsys)


@parametrize(GUARDS)
def test_cli_keeps_its_flags(case: Case, tmp_path: Path, capsys: Any) -> None:
    check_case(case, tmp_path, capsys)


def test_option_error_is_a_type_error() -> None:
    """Unknown keywords stay TypeErrors, as Python raises them, for code that catches those."""
    for call in (
        lambda: noise.perlin(XY, XY, fadee=1),
        lambda: sw.render_project("nowhere", sise=(8, 8)),
    ):
        try:
            call()
        except TypeError as exc:
            assert isinstance(exc, sw.ShaderworksError)
        else:
            raise AssertionError("no error")
