"""Tests of the legacy GLSL up-converter: text checks without GL, then the real driver."""

from __future__ import annotations

import re
from pathlib import Path

import moderngl
import numpy as np
import pytest

from shaderworks.errors import GLSLError
from shaderworks.glsl.legacy import (
    LEGACY_ATTRIBUTE_TYPES,
    LEGACY_ATTRIBUTES,
    LEGACY_UNIFORMS,
    ConvertedStage,
    convert_program,
    count_emits,
    is_legacy,
    normalize_primitive,
)

LECTURE = Path(__file__).parent / "fixtures" / "lecture"


def slide78() -> dict[str, str]:
    return {
        "vertex": (LECTURE / "slide78.vert").read_text(),
        "geometry": (LECTURE / "slide78.geom").read_text(),
        "fragment": (LECTURE / "slide78.frag").read_text(),
    }


def code_lines(stage: ConvertedStage) -> list[str]:
    return [line.strip() for line in stage.text.split("\n")]


# --------------------------------------------------------------------------------------
# text only


@pytest.mark.parametrize(
    ("source", "legacy"),
    [
        ("void main() { gl_FragColor = vec4(1.0); }", True),
        ("#version 110\nvoid main() {}", True),
        ("#version 120\nvoid main() {}", True),
        ("#version 140\nout vec4 c; void main() { c = vec4(1.0); }", True),
        ("#version 150 compatibility\nvoid main() {}", True),
        ("#version 150\nout vec4 c; void main() { c = vec4(1.0); }", False),
        ("#version 330 core\nout vec4 c; void main() { c = vec4(1.0); }", False),
        ("#version 330 core\nvarying vec2 uv; void main() {}", True),
        ("#version 330\n// gl_FragColor in a comment only\nvoid main() {}", False),
        ("#version 150\n#extension GL_EXT_geometry_shader4 : enable\nvoid main() {}", True),
        ("  /* header */\n  #version 410 core\nvoid main() {}", False),
    ],
)
def test_is_legacy(source: str, legacy: bool) -> None:
    assert is_legacy(source) is legacy


def test_normalize_primitive() -> None:
    assert normalize_primitive("GL_TRIANGLES_ADJACENCY_EXT") == "triangles_adjacency"
    assert normalize_primitive("GL_LINE_STRIP", "input") == "lines"
    assert normalize_primitive("triangle_strip", "input") == "triangles"
    assert normalize_primitive("GL_LINE_STRIP_ADJACENCY_EXT", "input") == "lines_adjacency"
    assert normalize_primitive(moderngl.TRIANGLES, "input") == "triangles"
    assert normalize_primitive("GL_POINTS", "output") == "points"
    assert normalize_primitive("Triangle_Strip", "output") == "triangle_strip"
    with pytest.raises(GLSLError, match="triangle_strip"):
        normalize_primitive("GL_TRIANGLES", "output")
    with pytest.raises(GLSLError, match="did you mean"):
        normalize_primitive("triangels")


def test_slide78_text_and_origin() -> None:
    sources = slide78()
    out = convert_program(sources)
    gs = out["geometry"]
    lines = code_lines(gs)
    assert gs.converted
    assert lines[0] == "#version 330 core"
    assert "layout(points) in;" in lines
    assert "layout(triangle_strip, max_vertices = 3) out;" in lines
    assert not any(line.startswith("#extension") for line in lines)
    assert lines.count("gl_Position = gl_in[0].gl_Position + vec4(d, -d, 0.0, 0.0);") == 1
    assert "sw_out.FrontColor = vec4(1.0, 0.0, 0.0, 1.0);" in lines
    # `void` from the extension line joins `main(void)` after the injected declarations.
    void_at = lines.index("void")
    assert gs.origin[void_at] == 2
    assert lines[void_at + 2] == "main(void)" and gs.origin[void_at + 2] == 4
    assert all(o is None for o in gs.origin[lines.index("layout(points) in;") : void_at])
    # The fragment side reads the block the geometry shader writes.
    assert "in SW_LegacyVaryings {" in code_lines(out["fragment"])
    assert "out SW_LegacyVaryings {" in lines
    assert "SW_LegacyVaryings" not in out["vertex"].text  # writes no legacy varying
    assert out["vertex"].uniforms == ["sw_ModelViewProjectionMatrix"]
    assert out["vertex"].attributes == ["sw_Vertex"]


@pytest.mark.parametrize("stage", ["vertex", "geometry", "fragment"])
def test_origin_keeps_every_line_in_order(stage: str) -> None:
    sources = slide78()
    converted = convert_program(sources)[stage]
    src_lines = sources[stage].split("\n")
    kept = [o for o in converted.origin if o is not None]
    assert kept == sorted(kept)
    assert set(kept) == set(range(len(src_lines)))
    assert len(converted.origin) == len(converted.text.split("\n"))
    # Lines with nothing legacy on them come through unchanged.
    for out_line, o in zip(converted.text.split("\n"), converted.origin, strict=True):
        if o is not None and "gl_" not in src_lines[o] and "#" not in src_lines[o]:
            assert out_line == src_lines[o]


def test_vertex_builtins() -> None:
    vs = """#version 120
attribute float weight;
varying vec3 normal;
varying vec2 uv;
void main() {
    normal = gl_NormalMatrix * gl_Normal;
    uv = gl_MultiTexCoord0.st * weight;
    gl_FrontColor = gl_Color;
    gl_TexCoord[1] = gl_ModelViewMatrixInverse * gl_Vertex;
    gl_ClipVertex = gl_ModelViewMatrix * gl_Vertex;
    gl_Position = ftransform();
}
"""
    out = convert_program({"vertex": vs})["vertex"]
    text = out.text
    assert "in float weight;" in text and "out vec3 normal;" in text
    assert "gl_Position = (sw_ModelViewProjectionMatrix * sw_Vertex);" in text
    assert "sw_out.TexCoord[1] = inverse(sw_ModelViewMatrix) * sw_Vertex;" in text
    assert "sw_out.FrontColor = sw_Color;" in text
    assert "vec4 TexCoord[2];" in text  # index 1 used -> 2 units, no more
    assert "vec4 BackColor" not in text
    assert "vec4 sw_ClipVertex;" in text
    assert out.attributes == ["sw_Vertex", "sw_Normal", "sw_Color", "sw_MultiTexCoord0"]
    assert set(out.uniforms) == {
        "sw_ModelViewMatrix",
        "sw_ModelViewProjectionMatrix",
        "sw_NormalMatrix",
    }
    for name in out.attributes:
        assert f"in {LEGACY_ATTRIBUTE_TYPES[name]} {name};" in text
        assert name in LEGACY_ATTRIBUTES
    for name in out.uniforms:
        assert f"uniform {LEGACY_UNIFORMS[name]} {name};" in text
    code = re.sub(r"//.*", "", text)
    assert "gl_" not in code.replace("gl_Position", "")


def test_fragment_builtins_and_texture_functions() -> None:
    fs = """#version 110
uniform sampler2D tex;
uniform sampler2DShadow depth;
uniform samplerCube sky;
varying vec4 shadowCoord;
void main() {
    vec4 a = texture2D(tex, gl_TexCoord[0].st) + texture2DProj(tex, shadowCoord);
    float s = shadow2D(depth, shadowCoord.xyz).r;  // a comment: texture2D(x)
    s += shadow2DProj
        (depth, shadowCoord).r;
    vec4 c = textureCube(sky, vec3(1.0)) * texture2DLod(tex, vec2(0.5), 0.0);
    gl_FragData[0] = a * s;
    gl_FragData[1] = c;
}
"""
    text = convert_program(
        {
            "fragment": fs,
            "vertex": "void main() { gl_TexCoord[0] = "
            "gl_MultiTexCoord0; gl_Position = ftransform(); }",
        }
    )["fragment"].text
    assert "texture(tex, sw_in.TexCoord[0].st) + textureProj(tex, shadowCoord)" in text
    assert "vec4(texture(depth, shadowCoord.xyz)).r;  // a comment: texture2D(x)" in text
    assert "s += vec4(textureProj\n        (depth, shadowCoord)).r;" in text
    assert "texture(sky, vec3(1.0)) * textureLod(tex, vec2(0.5), 0.0)" in text
    assert "layout(location = 0) out vec4 sw_FragData[2];" in text
    assert "sw_FragData[1] = c;" in text
    assert "in vec4 shadowCoord;" in text


def test_texcoord_redeclaration_sets_the_size() -> None:
    vs = """#version 120
varying vec4 gl_TexCoord[3];
void main() {
    for (int i = 0; i < 3; i++) gl_TexCoord[i] = gl_MultiTexCoord0 * float(i);
    gl_Position = ftransform();
}
"""
    fs = "void main() { gl_FragColor = gl_TexCoord[2]; }"
    out = convert_program({"vertex": vs, "fragment": fs})
    for stage in out.values():
        assert "vec4 TexCoord[3];" in stage.text
    assert "vec4 gl_TexCoord" not in out["vertex"].text
    # Without a redeclaration, a loop index gets 4 units.
    loop = vs.replace("varying vec4 gl_TexCoord[3];", "")
    assert "vec4 TexCoord[4];" in convert_program({"vertex": loop})["vertex"].text


def test_comments_on_directive_lines_survive() -> None:
    gs = """#version 120 /* a lecture listing,
    printed */
#extension GL_EXT_geometry_shader4 : enable /* the
  host sets the primitive */
void main() { gl_Position = gl_PositionIn[0]; EmitVertex(); }
"""
    out = convert_program({"geometry": gs})["geometry"]
    lines = out.text.split("\n")
    assert lines[0] == "#version 330 core /* a lecture listing,"
    assert lines[2].startswith("/* #extension GL_EXT_geometry_shader4 : enable  (")
    assert lines[2].endswith("*/ /* the") and lines[3] == "  host sets the primitive */"
    assert out.origin[:4] == [0, 1, 2, 3]
    assert out.origin[4] is None  # the injection comes after the comment closes
    assert lines[out.origin.index(4)].startswith("void main()")


def test_reserved_identifiers_are_renamed() -> None:
    fs = """#version 120
uniform sampler2D texture;
uniform float sample;
void main() { gl_FragColor = texture2D(texture, vec2(sample)); }
"""
    out = convert_program({"fragment": fs})["fragment"]
    assert "uniform sampler2D sw_texture;" in out.text
    assert "sw_FragColor = texture(sw_texture, vec2(sw_sample));" in out.text
    assert out.renamed == {"texture": "sw_texture", "sample": "sw_sample"}


def test_emit_counting_follows_helpers() -> None:
    gs = """
void corner(vec4 p) { gl_Position = p; EmitVertex(); }
void quad(vec4 c) {  // for each corner
    corner(c); corner(c + vec4(1.0)); corner(c - vec4(1.0)); corner(c * 2.0);
    EndPrimitive();
}
void main() { quad(gl_PositionIn[0]); quad(gl_PositionIn[0] * 0.5); EmitVertex(); }
"""
    assert count_emits(gs) == (9, False)
    assert count_emits("void main() { for (int i = 0; i < 3; ++i) EmitVertex(); }") == (3, False)
    uniform_bound = "uniform int n;\nvoid main() { for (int i = 0; i < n; ++i) EmitVertex(); }"
    assert count_emits(uniform_bound) == (1, True)
    # A loop in a function that never emits does not matter.
    assert count_emits(
        "float f() { float s; for (int i = 0; i < 3; ++i) s += 1.0; return s; }"
        "\nvoid main() { gl_Position = vec4(f()); EmitVertex(); }"
    ) == (1, False)
    out = convert_program(
        {"geometry": "#version 120\n#extension GL_EXT_geometry_shader4 : require\n" + gs}
    )
    assert "layout(triangle_strip, max_vertices = 9) out;" in out["geometry"].text


def test_geometry_loop_over_vertices_in_is_counted() -> None:
    gs = """#version 120
#extension GL_EXT_geometry_shader4 : enable
void main() {
    for (int i = 0; i < gl_VerticesIn; ++i) {
        gl_Position = gl_PositionIn[i];
        EmitVertex();
    }
}
"""
    counted = convert_program({"geometry": gs}, input_primitive="GL_TRIANGLES")["geometry"]
    assert "layout(triangle_strip, max_vertices = 3) out;" in counted.text
    assert counted.notes == []
    # No input primitive, and it reads past vertex 0.
    with pytest.raises(GLSLError, match="--primitive"):
        convert_program({"geometry": gs}, max_vertices=3)
    out = convert_program(
        {"geometry": gs},
        input_primitive="GL_TRIANGLE_STRIP",
        output_primitive="GL_LINE_STRIP",
        max_vertices=3,
    )["geometry"].text
    assert "layout(triangles) in;" in out
    assert "layout(line_strip, max_vertices = 3) out;" in out
    assert "const int sw_VerticesIn = 3;" in out
    assert "gl_Position = gl_in[i].gl_Position;" in out


def test_geometry_budget() -> None:
    gs = """#version 120
#extension GL_EXT_geometry_shader4 : enable
void main() { gl_TexCoord[7] = gl_PositionIn[0]; gl_Position = gl_PositionIn[0]; EmitVertex(); }
"""
    assert (
        "vec4 TexCoord[8];" in convert_program({"geometry": gs}, max_vertices=28)["geometry"].text
    )
    with pytest.raises(GLSLError, match="36 components per vertex") as err:
        convert_program({"geometry": gs}, max_vertices=29)
    assert "emit at most 28 vertices" in str(err.value)


def test_errors_point_at_the_line() -> None:
    vs = "#version 120\nvoid main() {\n  gl_Position = gl_LightSource[0].position;\n}\n"
    with pytest.raises(GLSLError, match="gl_LightSource") as err:
        convert_program({"vertex": vs}, source_name={"vertex": "phong.vert"})
    assert err.value.place == "phong.vert:3"
    with pytest.raises(GLSLError, match="gl_MultiTexCoord1"):
        convert_program({"vertex": "void main() { gl_Position = gl_MultiTexCoord1; }"})
    with pytest.raises(GLSLError, match="both gl_FragColor and gl_FragData"):
        convert_program({"fragment": "void main() { gl_FragColor = gl_FragData[0] = vec4(1); }"})


def test_legacy_varying_without_writer() -> None:
    modern_vs = "#version 330 core\nin vec3 p;\nvoid main() { gl_Position = vec4(p, 1.0); }\n"
    legacy_fs = "#version 120\nvoid main() {\n  gl_FragColor = gl_Color;\n}\n"
    with pytest.raises(GLSLError, match="reads gl_Color") as err:
        convert_program(
            {"vertex": modern_vs, "fragment": legacy_fs}, source_name={"fragment": "flat.frag"}
        )
    assert err.value.place == "flat.frag:3"
    assert "core GLSL" in str(err.value)
    # With a geometry shader in between, the geometry shader must write it.
    legacy_vs = "void main() { gl_FrontColor = gl_Color; gl_Position = gl_Vertex; }"
    gs = "#extension GL_EXT_geometry_shader4 : enable\nvoid main() { EmitVertex(); }"
    with pytest.raises(GLSLError, match="geometry shader does not write gl_FrontColor"):
        convert_program({"vertex": legacy_vs, "geometry": gs, "fragment": legacy_fs})


def test_modern_stage_passes_through() -> None:
    fs = "#version 330 core\nout vec4 color;\nvoid main() { color = vec4(1.0); }\n"
    out = convert_program({"fragment": fs})["fragment"]
    assert not out.converted
    assert out.text == fs
    assert out.origin == [0, 1, 2, 3]


def test_target_version() -> None:
    vs = "#version 410 core\nout vec2 uv;\nvoid main() { uv = vec2(0.0); gl_Position = vec4(0); }"
    fs = "varying vec2 uv;\nvoid main() { gl_FragColor = vec4(uv, 0.0, 1.0); }"
    out = convert_program({"vertex": vs, "fragment": fs}, target_version=410)
    assert out["fragment"].text.startswith("#version 410 core\n")
    assert out["fragment"].origin[0] is None  # there was no #version line
    assert out["vertex"].text == vs


def test_noise_injection() -> None:
    fs = """#version 330 core
#extension GL_ARB_shading_language_420pack : enable
out vec4 color;
void main() { color = vec4(noise2(gl_FragCoord.xy), noise1 (1.0), 0.0); }  // noise3(x)
"""
    out = convert_program({"fragment": fs})["fragment"]
    text = out.text
    assert not out.converted
    assert "sw_noise2(gl_FragCoord.xy), sw_noise1 (1.0)" in text
    assert "// noise3(x)" in text  # comments untouched
    assert "vec2 sw_noise2(vec4 p)" in text and "float sw_noise1(float p)" in text
    assert "sw_noise3(" not in text.split("// noise3")[0] and "sw_noise4" not in text
    assert text.count("uint sw_hash(uint x)") == 1
    assert text.count("float sw_simplex(vec3 p, uint seed)") == 1
    lines = text.split("\n")
    assert lines[:2] == fs.split("\n")[:2]
    assert out.origin[2] is None and out.origin[-2:] == [3, 4]
    # A shader that defines its own noise1 keeps it.
    own = "#version 330 core\nfloat noise1(float x) { return x; }\nvoid main() { noise1(1.0); }"
    assert convert_program({"vertex": own})["vertex"].text == own


# --------------------------------------------------------------------------------------
# the real driver


@pytest.fixture(scope="module")
def ctx() -> moderngl.Context:
    # The process's one context: a second standalone context would become current and
    # break every later GL call made through shaderworks' own context.
    from shaderworks.gl.context import get_context

    return get_context()


@pytest.fixture(autouse=True)
def no_gl_error(request: pytest.FixtureRequest) -> None:
    yield
    if "ctx" in request.fixturenames:
        assert request.getfixturevalue("ctx").error == "GL_NO_ERROR"


IDENTITY = np.eye(4, dtype="f4")


def build(
    ctx: moderngl.Context, converted: dict[str, ConvertedStage], **kwargs: object
) -> moderngl.Program:
    """Link a converted program and feed identity into the injected matrices."""
    prog = ctx.program(
        vertex_shader=converted["vertex"].text,
        geometry_shader=converted["geometry"].text if "geometry" in converted else None,
        fragment_shader=converted["fragment"].text if "fragment" in converted else None,
        **kwargs,
    )
    for name, gl_type in LEGACY_UNIFORMS.items():
        if name in prog:
            prog[name].write(np.eye(3 if gl_type == "mat3" else 4, dtype="f4").tobytes())
    return prog


def float_target(ctx: moderngl.Context, size: int, count: int = 1) -> moderngl.Framebuffer:
    # A surfaceless EGL context has no default framebuffer: always render into our own.
    fbo = ctx.framebuffer([ctx.texture((size, size), 4, dtype="f4") for _ in range(count)])
    fbo.use()
    fbo.clear()
    return fbo


def read(fbo: moderngl.Framebuffer, size: int, attachment: int = 0) -> np.ndarray:
    data = fbo.read(components=4, dtype="f4", attachment=attachment)
    return np.frombuffer(data, dtype="f4").reshape(size, size, 4)  # row 0 = bottom


FULLSCREEN = np.array([-1, -1, 3, -1, -1, 3], dtype="f4")


def test_slide78_runs_as_printed(ctx: moderngl.Context) -> None:
    converted = convert_program(slide78())
    prog = build(ctx, converted, varyings=["gl_Position"])
    points = np.array([[-0.5, -0.5, 0], [0.5, 0.25, 0], [0.0, 0.0, 0], [-0.6, 0.7, 0]], "f4")
    n = len(points)
    vbo = ctx.buffer(points.tobytes())
    vao = ctx.vertex_array(prog, [(vbo, "3f", "sw_Vertex")])  # GL supplies w = 1

    size = 512
    fbo = float_target(ctx, size)
    captured = ctx.buffer(reserve=n * 3 * 16)
    vao.transform(captured, mode=moderngl.POINTS, vertices=n)
    got = np.frombuffer(captured.read(), dtype="f4").reshape(n, 3, 4)
    d = 0.04
    offsets = np.array([[0.0, d], [d, -d], [-d, -d]], dtype="f4")
    np.testing.assert_allclose(got[:, :, :2], points[:, None, :2] + offsets[None], atol=1e-6)
    np.testing.assert_allclose(got[:, :, 2:], np.broadcast_to([0.0, 1.0], (n, 3, 2)))

    vao.render(moderngl.POINTS)
    image = read(fbo, size)
    colours = np.eye(3)  # red, green, blue at the three corners
    for point in points[:, :2]:
        centroid = point + offsets.mean(axis=0)
        for corner, colour in zip(point + offsets, colours, strict=True):
            x, y = centroid + 0.7 * (corner - centroid)  # barycentric weight 0.8 there
            px = image[int((y + 1) / 2 * size), int((x + 1) / 2 * size)]
            assert px[3] == pytest.approx(1.0)
            expected = 0.8 * colour + 0.1 * (1.0 - colour)
            assert np.all(np.abs(px[:3] - expected) < 0.08), (point, colour, px)
    assert np.all(image[0, 0] == 0.0)  # nothing outside the triangles


NOISE_FS = """#version 120
uniform vec2 origin;
uniform float spacing;
void main() {{
    vec2 p = origin + gl_FragCoord.xy * spacing;
    gl_FragData[0] = vec4(noise{n}(p.x){pad});
    gl_FragData[1] = vec4(noise{n}(p){pad});
    gl_FragData[2] = vec4(noise{n}(vec3(p, 0.5 * p.x - 0.3 * p.y)){pad});
    gl_FragData[3] = vec4(noise{n}(vec4(p, 0.3 * p.y + 0.7, -0.6 * p.x + 0.2)){pad});
}}
"""


@pytest.mark.parametrize("n", [1, 2, 3, 4])
def test_noise_after_conversion(ctx: moderngl.Context, n: int) -> None:
    pad = "".join(", 0.0" for _ in range(4 - n))
    converted = convert_program(
        {
            "vertex": "void main() { gl_Position = gl_Vertex; }",
            "fragment": NOISE_FS.format(n=n, pad=pad),
        }
    )
    assert "sw_noise" in converted["fragment"].text
    prog = build(ctx, converted)
    vao = ctx.vertex_array(prog, [(ctx.buffer(FULLSCREEN.tobytes()), "2f", "sw_Vertex")])
    size = 128
    fbo = float_target(ctx, size, count=4)

    def render(origin: tuple[float, float], spacing: float) -> list[np.ndarray]:
        prog["origin"].value = origin
        prog["spacing"].value = spacing
        vao.render(moderngl.TRIANGLES)
        return [read(fbo, size, k)[..., :n] for k in range(4)]

    # Coarse: about 30 noise cells across, for the statistics.
    for k, values in enumerate(render((3.7, -1.3), 0.23)):
        flat = values.reshape(-1, n)
        assert np.all(np.abs(flat) <= 1.0), k
        assert np.all(flat.std(axis=0) > 0.1), (k, flat.std(axis=0))
        assert np.all(np.abs(flat.mean(axis=0)) < 0.15), (k, flat.mean(axis=0))
        if n > 1:
            corr = np.corrcoef(flat.T)
            off_diagonal = corr[~np.eye(n, dtype=bool)]
            assert np.all(np.abs(off_diagonal) < 0.5), (k, corr)
    # Fine: neighbours differ little, and the differences change smoothly (C1).
    spacing = 0.004
    for k, values in enumerate(render((-20.1, 7.9), spacing)):
        first = np.abs(np.diff(values, axis=1))
        second = np.abs(np.diff(values, n=2, axis=1))
        assert first.max() < 10 * spacing, (k, first.max())
        assert second.max() < 100 * spacing**2, (k, second.max())
        assert first.max() > 0.1 * spacing  # not constant


def test_modern_vertex_legacy_brick_fragment(ctx: moderngl.Context) -> None:
    vs = """#version 330 core
in vec2 in_position;
out vec2 MCposition;
out vec2 uv;
void main() {
    MCposition = in_position;
    uv = in_position * 0.5 + 0.5;
    gl_Position = vec4(in_position, 0.0, 1.0);
}
"""
    fs = """#version 120
// Brick pattern in the style of the Orange Book, with a grain texture.
uniform vec3 BrickColor, MortarColor;
uniform vec2 BrickSize, BrickPct;
uniform sampler2D grain;
varying vec2 MCposition;
varying vec2 uv;
void main() {
    vec2 position = MCposition / BrickSize;
    if (fract(position.y * 0.5) > 0.5)
        position.x += 0.5;
    position = fract(position);
    vec2 useBrick = step(position, BrickPct);
    vec3 color = mix(MortarColor, BrickColor, useBrick.x * useBrick.y);
    gl_FragColor = vec4(color * texture2D(grain, uv).r, 1.0);
}
"""
    converted = convert_program({"vertex": vs, "fragment": fs})
    assert not converted["vertex"].converted and converted["fragment"].converted
    prog = build(ctx, converted)
    prog["BrickColor"].value = (1.0, 0.3, 0.2)
    prog["MortarColor"].value = (0.85, 0.86, 0.84)
    prog["BrickSize"].value = (0.5, 0.25)
    prog["BrickPct"].value = (0.9, 0.85)
    grain = ctx.texture((1, 1), 1, np.array([0.5], "f4").tobytes(), dtype="f4")
    grain.use(0)
    prog["grain"].value = 0
    vao = ctx.vertex_array(prog, [(ctx.buffer(FULLSCREEN.tobytes()), "2f", "in_position")])
    size = 200
    fbo = float_target(ctx, size)
    vao.render(moderngl.TRIANGLES)
    image = read(fbo, size)

    def at(x: float, y: float) -> np.ndarray:
        return image[int((y + 1) / 2 * size), int((x + 1) / 2 * size), :3]

    np.testing.assert_allclose(at(0.1, 0.05), [0.5, 0.15, 0.1], atol=1e-3)  # brick
    np.testing.assert_allclose(at(0.47, 0.05), [0.425, 0.43, 0.42], atol=1e-3)  # mortar
    np.testing.assert_allclose(at(0.47, 0.3), [0.5, 0.15, 0.1], atol=1e-3)  # shifted row


def test_full_legacy_chain_with_texcoords(ctx: moderngl.Context) -> None:
    vs = """#version 120
void main() {
    gl_TexCoord[0] = gl_MultiTexCoord0;
    gl_FrontColor = gl_Color;
    gl_Position = ftransform();
}
"""
    gs = """#version 120
#extension GL_EXT_geometry_shader4 : require
void main() {
    for (int i = 0; i < gl_VerticesIn; ++i) {
        gl_Position = gl_PositionIn[i];
        gl_FrontColor = gl_FrontColorIn[i];
        gl_TexCoord[0] = gl_TexCoordIn[i][0];
        EmitVertex();
    }
    EndPrimitive();
}
"""
    fs = """#version 120
uniform sampler2D tex;
void main() { gl_FragColor = gl_Color * texture2D(tex, gl_TexCoord[0].st); }
"""
    converted = convert_program(
        {"vertex": vs, "geometry": gs, "fragment": fs},
        input_primitive=moderngl.TRIANGLES,
        max_vertices=3,
    )
    # Every interface block has the same members: what the writing stage writes.
    blocks = re.findall(
        r"SW_LegacyVaryings \{(.*?)\}", "".join(c.text for c in converted.values()), re.S
    )
    assert len(blocks) == 4 and len(set(blocks)) == 1
    prog = build(ctx, converted)
    tex = ctx.texture((2, 1), 4, np.array([1, 0, 0, 1, 0, 1, 0, 1], "f4").tobytes(), dtype="f4")
    tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
    tex.use(0)
    prog["tex"].value = 0
    data = np.array(
        # x, y, z, r, g, b, a, u, v: a big triangle, white, u from 0 (left) to 1 (right)
        [[-1, -1, 0, 1, 1, 1, 1, 0, 0], [3, -1, 0, 1, 1, 1, 1, 2, 0], [-1, 3, 0, 1, 1, 1, 1, 0, 0]],
        dtype="f4",
    )
    vao = ctx.vertex_array(
        prog,
        [(ctx.buffer(data.tobytes()), "3f 4f 2f", "sw_Vertex", "sw_Color", "sw_MultiTexCoord0")],
    )
    size = 32
    fbo = float_target(ctx, size)
    vao.render(moderngl.TRIANGLES)
    image = read(fbo, size)
    np.testing.assert_allclose(image[16, 2], [1, 0, 0, 1], atol=1e-5)  # left texel: red
    np.testing.assert_allclose(image[16, 29], [0, 1, 0, 1], atol=1e-5)  # right texel: green


def test_other_mixes_link(ctx: moderngl.Context) -> None:
    modern_vs = "#version 330 core\nin vec3 p;\nvoid main() { gl_Position = vec4(p, 1.0); }\n"
    legacy_vs = """#version 120
varying vec3 normal;
void main() { normal = gl_Normal; gl_FrontColor = gl_Color; gl_Position = ftransform(); }
"""
    modern_fs = (
        "#version 330 core\nin vec3 normal;\nout vec4 c;\nvoid main() { c = vec4(normal, 1); }"
    )
    # Modern vertex shader, lecture geometry and fragment shaders.
    lecture = slide78()
    build(ctx, convert_program({**lecture, "vertex": modern_vs})).release()
    # Legacy vertex shader (its colour goes nowhere), modern fragment shader.
    build(ctx, convert_program({"vertex": legacy_vs, "fragment": modern_fs})).release()
    # Legacy vertex shader, lecture geometry shader, modern fragment shader.
    converted = convert_program(
        {
            "vertex": legacy_vs,
            "geometry": lecture["geometry"],
            "fragment": modern_fs.replace("in vec3 normal;", "").replace("normal", "vec3(1)"),
        }
    )
    build(ctx, converted).release()
    # Geometry shader with its own layouts in a 150 compatibility listing.
    gs = """#version 150 compatibility
layout(triangles) in;
layout(line_strip, max_vertices = 4) out;
void main() {
    for (int i = 0; i < 4; ++i) {
        gl_Position = gl_in[i % 3].gl_Position;
        gl_FrontColor = gl_FrontColorIn[i % 3];
        EmitVertex();
    }
}
"""
    fs = "void main() { gl_FragColor = gl_Color; }"
    converted = convert_program({"vertex": legacy_vs, "geometry": gs, "fragment": fs})
    assert "layout(triangles) in;" in converted["geometry"].text
    assert converted["geometry"].text.count("max_vertices") == 1
    build(ctx, converted).release()


def test_texture_functions_and_fragdata_link(ctx: moderngl.Context) -> None:
    vs = """#version 120
varying vec4 shadowCoord;
void main() {
    for (int i = 0; i < 3; i++) gl_TexCoord[i] = gl_MultiTexCoord0 * float(i);
    shadowCoord = gl_Vertex;
    gl_Position = ftransform();
}
"""
    fs = """#version 120
uniform sampler2D tex;
uniform sampler2DShadow depth;
uniform samplerCube sky;
uniform sampler3D vol;
varying vec4 shadowCoord;
void main() {
    vec4 a = texture2D(tex, gl_TexCoord[0].st) + texture2DProj(tex, shadowCoord);
    float s = shadow2D(depth, shadowCoord.xyz).r + shadow2DProj(depth, shadowCoord).r;
    vec4 c = textureCube(sky, vec3(1.0)) * texture2DLod(tex, vec2(0.5), 0.0);
    c += texture3D(vol, gl_TexCoord[2].xyz);
    for (int i = 0; i < 2; i++)
        gl_FragData[i] = a * s + c;
}
"""
    converted = convert_program({"vertex": vs, "fragment": fs})
    assert "out vec4 sw_FragData[gl_MaxDrawBuffers];" in converted["fragment"].text
    build(ctx, converted).release()
    # GLSL ES 1.00 and no #version at all.
    converted = convert_program(
        {
            "vertex": "attribute vec3 pos; varying vec2 uv;\n"
            "void main() { uv = pos.xy; gl_Position = vec4(pos, 1.0); }",
            "fragment": "#version 100\nprecision mediump float;\nvarying vec2 uv;\n"
            "uniform sampler2D t;\n"
            "void main() { gl_FragColor = texture2D(t, uv) + vec4(noise3(uv), 1.0); }",
        }
    )
    build(ctx, converted).release()


def test_driver_errors_map_back(ctx: moderngl.Context) -> None:
    fs = """#version 120
varying vec2 uv;
void main() {
    vec4 c = texture2D(undeclared_sampler, uv);
    gl_FragColor = c;
}
"""
    converted = convert_program(
        {
            "vertex": "varying vec2 uv; void main() { uv = vec2(0); gl_Position = gl_Vertex; }",
            "fragment": fs,
        }
    )
    with pytest.raises(moderngl.Error) as err:
        build(ctx, converted)
    line = int(re.search(r"0:(\d+)\(\d+\): error", str(err.value)).group(1))
    assert converted["fragment"].source_line(line) == 4
