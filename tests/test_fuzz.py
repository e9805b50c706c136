"""Fuzz tests: whatever text arrives, the preprocessor, the legacy converter, the ``--set``
parser and the project loader give a result or a ShaderworksError, never another exception,
and within a deadline (hypothesis reports a slow example as a failure)."""

from __future__ import annotations

import contextlib
import os
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from shaderworks.errors import ShaderworksError
from shaderworks.glsl import legacy
from shaderworks.glsl.source import ShaderSource, preprocess, stages_in
from shaderworks.uniform_values import coerce_uniform

FUZZ = settings(
    # more with SHADERWORKS_FUZZ_EXAMPLES=5000 (a longer hunt than the suite's)
    max_examples=int(os.environ.get("SHADERWORKS_FUZZ_EXAMPLES", "120")),
    deadline=2000,  # ms per example: a hang or a quadratic blow-up fails the test
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)

# Pieces of GLSL and of the preprocessor's language, glued in random order: far likelier to
# reach deep code paths than random characters alone.
_PIECES = [
    "#version 120\n",
    "#version 330 core\n",
    "#version 300 es\n",
    "#extension GL_EXT_geometry_shader4 : enable\n",
    "#if 0\n",
    "#if defined(X) && Y > 2\n",
    "#if __VERSION__ >= 130\n",
    "#ifdef FRAGMENT_SHADER\n",
    "#ifndef VERTEX_SHADER\n",
    "#elif 1\n",
    "#else\n",
    "#endif\n",
    "#define X 1\n",
    "#define F(a) (a + 1)\n",
    "#undef X\n",
    '#include "missing.glsl"\n',
    "#include <shaderworks/noise/perlin_noise.glsl>\n",
    '#include "x";\n',
    "#line 10\n",
    "#error stop\n",
    "#pragma optimize(off)\n",
    '// #include "in a comment"\n',
    "/* #if 0 */\n",
    "/* unterminated ",
    "\\\n",
    "attribute vec3 position;\n",
    "varying vec4 color;\n",
    "uniform sampler2D texture;\n",
    "uint u = 1u;\n",
    "void main() { gl_FragColor = vec4(noise1(1.0)); }\n",
    "void main() { gl_Position = gl_PositionIn[0]; EmitVertex(); EndPrimitive(); }\n",
    "gl_FrontColor = gl_Color;\n",
    "vec4 l = gl_LightSource[0].diffuse;\n",
    "texture2D(texture, gl_TexCoord[0].st);\n",
    "{",
    "}",
    "(",
    ")",
    ";",
    "\r\n",
    "\n",
]
glsl_text = st.lists(st.one_of(st.sampled_from(_PIECES), st.text(max_size=12)), max_size=30).map(
    "".join
)


@FUZZ
@given(text=glsl_text, stage=st.sampled_from(["vertex", "geometry", "fragment", None]))
def test_preprocess_answers_anything(text: str, stage: str | None, tmp_path_factory) -> None:
    folder = tmp_path_factory.mktemp("pp")
    (folder / "x.glsl").write_text("float x() { return 1.0; }\n")
    try:
        result = preprocess(
            ShaderSource(text=text, name="<fuzz>"), stage=stage, project_root=folder
        )  # type: ignore[arg-type]
    except ShaderworksError:
        return
    assert "#include" not in result.text  # moderngl would try to resolve it


@FUZZ
@given(text=glsl_text)
def test_stage_scan_answers_anything(text: str) -> None:
    with contextlib.suppress(ShaderworksError):
        stages_in(text)


@FUZZ
@given(
    vertex=glsl_text,
    fragment=glsl_text,
    geometry=st.one_of(st.none(), glsl_text),
    primitive=st.sampled_from(["points", "triangles", "lines_adjacency", "bogus", None]),
    max_vertices=st.one_of(st.none(), st.integers(-5, 2000)),
)
def test_legacy_conversion_answers_anything(
    vertex: str, fragment: str, geometry: str | None, primitive: str | None, max_vertices
) -> None:
    stages = {"vertex": vertex, "fragment": fragment}
    if geometry is not None:
        stages["geometry"] = geometry
    with contextlib.suppress(ShaderworksError):
        legacy.convert_program(
            stages,  # type: ignore[arg-type]
            input_primitive=primitive,
            output_primitive="triangle_strip",
            max_vertices=max_vertices,
        )


_TYPES = ["float", "int", "uint", "bool", "vec2", "vec3", "vec4", "ivec3", "bvec2", "mat2"]
_TYPES += ["mat3", "mat4", "sampler2D", "samplerCube", "double"]
set_values = st.one_of(
    st.text(max_size=40),
    st.lists(
        st.sampled_from(["1", "-2.5", "nan", "inf", "#ff0000", "#zz", "true", "", " ", "1e40"]),
        max_size=20,
    ).map(",".join),
    st.floats(allow_nan=True),
    st.integers(),
    st.lists(st.floats(), max_size=20),
    st.booleans(),
)


@FUZZ
@given(value=set_values, glsl_type=st.sampled_from(_TYPES), length=st.integers(1, 4))
def test_set_parser_answers_anything(value, glsl_type: str, length: int) -> None:
    with contextlib.suppress(ShaderworksError):
        coerce_uniform("U", value, glsl_type, length, place="--set")


# TOML made from random tables whose keys mix the project's real names with noise.
_KEYS = ["project", "passes", "targets", "textures", "camera", "light", "model", "size"]
_KEYS += ["vertex", "fragment", "geometry", "shader", "mesh", "target", "inputs", "clear"]
_KEYS += ["cull", "blend", "primitive", "output", "frames", "fps", "format", "name", "x"]
toml_scalars = st.one_of(
    st.integers(-(10**12), 10**12),
    st.floats(allow_nan=False, allow_infinity=False),
    st.booleans(),
    st.text(max_size=20),
    st.lists(st.integers(-5, 5000), max_size=4),
    st.sampled_from(["main.frag", "sphere", "none", "rgba32f", "back", "screen", "a.color"]),
)


def _toml(data: dict) -> str:
    import json

    lines: list[str] = []
    tables: list[tuple[str, dict]] = []
    for key, value in data.items():
        if isinstance(value, dict):
            tables.append((key, value))
        elif isinstance(value, list) and value and isinstance(value[0], dict):
            for item in value:
                lines.append(f"\n[[{key}]]")
                for sub, sub_value in item.items():
                    lines.append(f"{sub} = {json.dumps(sub_value)}")
        else:
            lines.append(f"{key} = {json.dumps(value)}")
    for key, table in tables:
        lines.append(f"\n[{key}]")
        for sub, sub_value in table.items():
            if not isinstance(sub_value, dict):
                lines.append(f"{sub} = {json.dumps(sub_value)}")
    return "\n".join(lines) + "\n"


project_data = st.dictionaries(
    st.sampled_from(_KEYS),
    st.one_of(
        toml_scalars,
        st.dictionaries(st.sampled_from(_KEYS), toml_scalars, max_size=6),
        st.lists(st.dictionaries(st.sampled_from(_KEYS), toml_scalars, max_size=6), max_size=3),
    ),
    max_size=6,
)


@FUZZ
@given(data=project_data, raw=st.one_of(st.none(), st.text(max_size=60)))
def test_project_loader_answers_anything(data: dict, raw: str | None, tmp_path_factory) -> None:
    from shaderworks.project.schema import load_project

    folder: Path = tmp_path_factory.mktemp("project")
    (folder / "main.frag").write_text("#version 330 core\nout vec4 c; void main() { c = vec4(1); }")
    text = raw if raw is not None else _toml(data)
    try:
        (folder / "shaderworks.toml").write_text(text, encoding="utf-8", errors="surrogatepass")
    except UnicodeEncodeError:
        return
    with contextlib.suppress(ShaderworksError):
        load_project(folder)
