"""GLSL ES shaders (WebGL, glslViewer, phones) run unchanged (issue 11, part 2): ``#version
100`` and ``300/310/320 es`` fragment shaders alone, vertex+fragment pairs, precision
statements everywhere, and a clear error for stages of different versions."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import shaderworks as sw
from shaderworks.errors import GLSLError
from shaderworks.glsl.conventions import detect

W, H = 6, 4
ES3 = ["300 es", "310 es", "320 es"]


def _uv(width: int = W, height: int = H) -> tuple[np.ndarray, np.ndarray]:
    """The texture coordinates of the pixel centres, row 0 of the result at the top."""
    u = (np.arange(width) + 0.5) / width
    v = ((np.arange(height) + 0.5) / height)[::-1]
    return np.meshgrid(u, v)


def _expected(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """What the test shaders compute: (u, v, u*v, 1 - u)."""
    return np.stack([u, v, u * v, 1.0 - u], axis=-1)


FRAGMENT_100 = """\
#version 100
precision mediump float;
varying vec2 v_texcoord;
void main() {
    gl_FragColor = vec4(v_texcoord, v_texcoord.x * v_texcoord.y, 1.0 - v_texcoord.x);
}
"""

# ES 3 integer operations (bit shifts, uint) that ES 1.00 lacks
FRAGMENT_ES3 = """\
#version {version}
precision highp float;
precision highp int;
in vec2 uv;
out vec4 color;
void main() {{
    uint one = (2u >> 1) & 1u;
    color = vec4(uv, uv.x * uv.y, float(one) - uv.x);
}}
"""


def test_es100_fragment_alone(gl) -> None:
    image = sw.render(fragment=FRAGMENT_100, size=(W, H))
    np.testing.assert_allclose(image, _expected(*_uv()), atol=1e-6)


@pytest.mark.parametrize("version", ES3)
def test_es3_fragment_alone_gets_a_vertex_shader_of_its_version(gl, version: str) -> None:
    fragment = FRAGMENT_ES3.format(version=version)
    image = sw.render(fragment=fragment, size=(W, H))
    np.testing.assert_allclose(image, _expected(*_uv()), atol=1e-6)
    compiled = sw.check(fragment=fragment)
    assert compiled.stages["vertex"].text.startswith(f"#version {version}\n")


@pytest.mark.parametrize("version", ES3)
def test_es3_fragment_reading_v_texcoord(gl, version: str) -> None:
    """glslViewer's ES shaders read v_texcoord, declared mediump (precision need not match)."""
    fragment = (
        f"#version {version}\nprecision mediump float;\nin vec2 v_texcoord;\n"
        "out vec4 color;\nvoid main() { color = vec4(v_texcoord, 0.0, 1.0); }\n"
    )
    image = sw.render(fragment=fragment, size=(W, H))
    u, v = _uv()
    # mediump: Mesa computes it in 16-bit floats (3 decimal digits)
    np.testing.assert_allclose(image[..., 0], u, atol=1e-3)
    np.testing.assert_allclose(image[..., 1], v, atol=1e-3)


VERTEX_100 = """\
#version 100
attribute vec3 vPosition;
attribute vec2 vTexCoord;
varying vec2 v_texcoord;
void main() { v_texcoord = vTexCoord; gl_Position = vec4(vPosition.xy, 0.0, 1.0); }
"""

VERTEX_ES3 = """\
#version {version}
in vec3 vPosition;
in vec2 vTexCoord;
out vec2 uv;
void main() {{ uv = vTexCoord; gl_Position = vec4(vPosition.xy, 0.0, 1.0); }}
"""


@pytest.mark.parametrize("version", ["100", *ES3])
def test_es_vertex_and_fragment_pair(gl, version: str) -> None:
    if version == "100":
        vertex, fragment = VERTEX_100, FRAGMENT_100
    else:
        vertex, fragment = VERTEX_ES3.format(version=version), FRAGMENT_ES3.format(version=version)
    image = sw.render(vertex=vertex, fragment=fragment, mesh="quad", size=(W, H))
    np.testing.assert_allclose(image, _expected(*_uv()), atol=1e-6)


@pytest.mark.parametrize("version", ["330 core", "450 core", "150"])
def test_precision_statements_on_the_desktop(gl, version: str) -> None:
    fragment = (
        f"#version {version}\nprecision highp float;\nprecision mediump int;\n"
        "precision lowp sampler2D;\nin vec2 uv;\nout vec4 color;\n"
        "void main() { highp vec2 p = uv; color = vec4(p, 0.0, 1.0); }\n"
    )
    image = sw.render(fragment=fragment, size=(W, H))
    u, v = _uv()
    np.testing.assert_allclose(image[..., 0], u, atol=1e-6)
    np.testing.assert_allclose(image[..., 1], v, atol=1e-6)


def test_precision_in_legacy_glsl(gl) -> None:
    """The Book of Shaders' idiom: no #version, precision behind #ifdef GL_ES or not."""
    fragment = (
        "#ifdef GL_ES\nprecision mediump float;\n#endif\nprecision highp float;\n"
        "uniform vec2 u_resolution;\n"
        "void main() { gl_FragColor = vec4(gl_FragCoord.xy / u_resolution, 0.0, 1.0); }\n"
    )
    image = sw.render(fragment=fragment, size=(W, H))
    u, v = _uv()
    np.testing.assert_allclose(image[..., 0], u, atol=1e-6)
    np.testing.assert_allclose(image[..., 1], v, atol=1e-6)


def test_version_mismatch_names_both_versions(gl) -> None:
    vertex = (
        "#version 330 core\nin vec3 vPosition;\n"
        "void main() { gl_Position = vec4(vPosition, 1.0); }\n"
    )
    with pytest.raises(GLSLError) as caught:
        sw.check(vertex=vertex, fragment=FRAGMENT_ES3.format(version="300 es"))
    message = str(caught.value)
    assert "the vertex shader <vertex shader> is #version 330 core" in message
    assert "the fragment shader <fragment shader> is #version 300 es" in message
    assert "write #version 300 es as the first line of every stage" in message
    assert "give the fragment shader alone" in message


def test_version_mismatch_between_es_versions(gl) -> None:
    with pytest.raises(GLSLError) as caught:
        sw.check(
            vertex=VERTEX_ES3.format(version="310 es"),
            fragment=FRAGMENT_ES3.format(version="300 es"),
        )
    message = str(caught.value)
    assert "#version 310 es" in message and "#version 300 es" in message


def test_version_mismatch_with_a_legacy_stage(gl) -> None:
    """A legacy vertex shader is up-converted to 330 core, which no ES stage links with."""
    vertex = "attribute vec3 vPosition;\nvoid main() { gl_Position = vec4(vPosition, 1.0); }\n"
    with pytest.raises(GLSLError) as caught:
        sw.check(vertex=vertex, fragment=FRAGMENT_ES3.format(version="300 es"))
    message = str(caught.value)
    assert "#version 330 core (up-converted from no #version (GLSL 1.10))" in message
    assert "#version 300 es" in message


def test_es100_pairs_with_a_desktop_stage(gl) -> None:
    """#version 100 stages are up-converted to core like legacy GLSL, so they mix."""
    vertex = VERTEX_ES3.format(version="330 core").replace("out vec2 uv", "out vec2 v_texcoord")
    vertex = vertex.replace("uv = vTexCoord", "v_texcoord = vTexCoord")
    image = sw.render(vertex=vertex, fragment=FRAGMENT_100, mesh="quad", size=(W, H))
    np.testing.assert_allclose(image, _expected(*_uv()), atol=1e-6)


@pytest.mark.parametrize(
    ("text", "evidence"),
    [
        (FRAGMENT_100, "#version 100"),
        (FRAGMENT_ES3.format(version="310 es"), "#version 310 es"),
    ],
)
def test_detect_es(text: str, evidence: str) -> None:
    found = detect(text)
    assert found.is_es and found.evidence_of("es") == (evidence,)
    assert "legacy" not in found  # varying / gl_FragColor are ES 1.00's own words


def test_detect_ignores_comments_and_inactive_code() -> None:
    text = """#version 330 core
// uniform mat4 gl_ModelViewMatrix; u_time
/* iTime */
#if 0
uniform float u_time;
#endif
#define UNUSED u_resolution
out vec4 color;
void main() { color = vec4(1.0); }
"""
    found = detect(text)
    assert found.found == () and not found.is_es


def test_detect_conventions() -> None:
    glslviewer = """
uniform vec2 u_resolution;
uniform sampler2D u_tex0;
#ifdef BUFFER_0
void main() { gl_FragColor = texture2D(u_tex0, gl_FragCoord.xy / u_resolution); }
#else
uniform sampler2D u_buffer0;
void main() { gl_FragColor = texture2D(u_buffer0, gl_FragCoord.xy / u_resolution); }
#endif
"""
    found = detect(glslviewer)
    assert found.found == ("glslviewer", "legacy")
    assert found.evidence_of("glslviewer") == ("u_resolution", "u_tex0", "u_buffer0", "BUFFER_0")
    assert found.evidence_of("legacy") == ("gl_FragColor",)

    learnopengl = """#version 330 core
layout (location = 0) in vec3 aPos;
layout (std140) uniform Matrices { mat4 projection; mat4 view; };
uniform mat4 model;
void main() { vec4 view_ = vec4(aPos, 1.0); gl_Position = projection * view * model * view_; }
"""
    found = detect(learnopengl, stage="vertex")
    assert found.found == ("learnopengl",)
    assert set(found.evidence_of("learnopengl")) == {"aPos", "projection", "view", "model"}
    # a local variable called model is no LearnOpenGL uniform
    assert detect("void main() { float model = 1.0; gl_FragColor = vec4(model); }").found == (
        "legacy",
    )

    lecture = """#version 330 core
uniform mat4 ModelToWorldMatrix, CameraMatrix;
uniform mat4 ProjectionMatrix;
in vec3 vPosition;
void main() {
    gl_Position = ProjectionMatrix * CameraMatrix * ModelToWorldMatrix * vec4(vPosition, 1);
}
"""
    found = detect(lecture)
    assert found.found == ("lecture",)
    assert found.evidence_of("lecture") == ("ModelToWorldMatrix", "CameraMatrix", "vPosition")

    legacy = "void main() { gl_Position = gl_ModelViewProjectionMatrix * gl_Vertex; }"
    assert detect(legacy).evidence_of("legacy") == ("gl_ModelViewProjectionMatrix", "gl_Vertex")
    # the legacy stage's own words, and no Shadertoy main in a vertex shader
    assert not detect("void mainImage(out vec4 c, in vec2 p) {}", stage="vertex").found


@pytest.mark.parametrize("version", ["100", "300 es"])
def test_an_es_shaders_own_line_directive_maps_errors_to_its_lines(
    tmp_path: Path, version: str
) -> None:
    """Mesa numbers ES like GLSL 3.30 (after ``#line 20`` the next line is 20, not 21); the
    error is still shown at the file's own line of the mistake."""
    out = "" if version == "100" else "out vec4 c;\n"
    write = "gl_FragColor" if version == "100" else "c"
    shader = tmp_path / "lined.frag"
    shader.write_text(
        f"#version {version}\nprecision mediump float;\n{out}#line 20\n"
        f"void main() {{ {write} = vec4(undefined_name); }}\n",
        encoding="utf-8",
    )
    with pytest.raises(GLSLError) as info:
        sw.check(fragment=shader)
    line = 4 if version == "100" else 5  # the line of `void main`
    assert f"{shader.name}:{line}:" in str(info.value), str(info.value)


@pytest.mark.parametrize(
    ("body", "expected"),
    [
        ("gl_FragColor = texture(t, vec2(0.5));", 0.5),  # as Kodi's Shadertoy shaders write
        ("c = vec4(0.25) + 0.0 * vec4(noise1(0.5));", 0.25),  # GLSL's noise, replaced
    ],
)
def test_an_es_fragment_shader_with_legacy_calls_gets_a_matching_vertex_shader(
    body: str, expected: float
) -> None:
    """Legacy built-ins up-convert an ES fragment shader to core GLSL; the generated
    fullscreen vertex shader must follow it there, or the two do not link."""
    shader = (
        "#version 300 es\nprecision highp float;\nuniform highp sampler2D t;\n"
        f"{'' if 'gl_FragColor' in body else 'out vec4 c;'}\nvoid main() {{ {body} }}\n"
    )
    image = sw.render(fragment=shader, size=(2, 2), uniforms={"t": np.full((1, 1, 4), 0.5)})
    np.testing.assert_allclose(image, expected, atol=1e-3)
