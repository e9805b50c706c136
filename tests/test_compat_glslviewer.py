"""glslViewer's multipass convention from one fragment file: BUFFER_n, DOUBLE_BUFFER_n,
BACKGROUND and POSTPROCESSING (shaders written for this test, in glslViewer's style).

Buffers are sampled at texel centres (``gl_FragCoord.xy / u_resolution``), so what a pass
reads is exactly what the pass before it wrote; every image is compared with NumPy.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import shaderworks as sw
from shaderworks.errors import InputError, UniformError
from shaderworks.project.multipass import Multipass, scan

W, H = 8, 4

TWO_BUFFERS = """
#ifdef GL_ES
precision mediump float;
#endif
uniform vec2 u_resolution;
uniform sampler2D u_buffer0;
uniform sampler2D u_buffer1;

void main() {
    vec2 st = gl_FragCoord.xy / u_resolution;
#if defined(BUFFER_0)
    gl_FragColor = vec4(st.x, st.y, 0.0, 1.0);
#elif defined(BUFFER_1)
    // reads buffer 0 of this frame
    vec4 a = texture2D(u_buffer0, st);
    gl_FragColor = vec4(a.x * 0.5, 0.25, st.x * st.y, 1.0);
#else
    vec4 a = texture2D(u_buffer0, st);
    vec4 b = texture2D(u_buffer1, st);
    gl_FragColor = vec4(a.x + b.x, a.y * b.y, b.z, 1.0);
#endif
}
"""

TRAIL = """
uniform vec2 u_resolution;
uniform int u_frame;
uniform sampler2D u_doubleBuffer0;

void main() {
    vec2 st = gl_FragCoord.xy / u_resolution;
    ivec2 p = ivec2(gl_FragCoord.xy);
#ifdef DOUBLE_BUFFER_0
    // last frame, faded by half, and a dot at x = u_frame in row 1
    vec4 last = texture2D(u_doubleBuffer0, st) * 0.5;
    float dot = (p.x == u_frame && p.y == 1) ? 1.0 : 0.0;
    gl_FragColor = vec4(last.r + dot, last.g + 0.125, 0.0, 1.0);
#else
    gl_FragColor = texture2D(u_doubleBuffer0, st) * 2.0;
#endif
}
"""

MODEL_VERT = """#version 330 core
layout(location = 0) in vec3 vPosition;
layout(location = 1) in vec3 vNormal;
uniform mat4 u_modelViewProjectionMatrix;
out vec3 v_normal;
void main() {
    v_normal = vNormal;
    gl_Position = u_modelViewProjectionMatrix * vec4(vPosition, 1.0);
}
"""

MODEL_FRAG = """#version 330 core
uniform vec2 u_resolution;
uniform sampler2D u_scene;
uniform sampler2D u_sceneDepth;
in vec3 v_normal;
out vec4 color;
void main() {
#if defined(POSTPROCESSING)
    vec2 st = gl_FragCoord.xy / u_resolution;
    vec4 scene = texture(u_scene, st);
    float depth = texture(u_sceneDepth, st).r;
    color = vec4(1.0 - scene.r, scene.g * 0.5, depth, 1.0);
#elif defined(BACKGROUND)
    color = vec4(0.25, 0.5, 0.75, 1.0);
#else
    color = vec4(normalize(v_normal) * 0.5 + 0.5, 1.0);
#endif
}
"""


def _centres() -> tuple[np.ndarray, np.ndarray]:
    """st at each pixel centre, read-back rows (row 0 at the top)."""
    x = (np.arange(W, dtype=np.float32) + 0.5) / W
    y = (np.arange(H, dtype=np.float32)[::-1] + 0.5) / H
    return np.meshgrid(x, y)


def test_scan_counts_live_conditions_only() -> None:
    text = """
// #ifdef BUFFER_7 in a comment does not count
#if 0
#ifdef DOUBLE_BUFFER_3
#endif
#endif
#ifdef BUFFER_0
#elif defined(BUFFER_2) || defined( POSTPROCESSING )
#endif
void main() {}
"""
    assert scan(text) == Multipass(buffers=3, double_buffers=0, postprocessing=True)
    assert not scan("void main() { float BUFFER_0 = 1.0; }")


def test_two_buffers_and_the_main_pass(tmp_path: Path, gl) -> None:
    shader = tmp_path / "two.frag"
    shader.write_text(TWO_BUFFERS)
    got = np.asarray(sw.render(fragment=str(shader), size=(W, H)))
    sx, sy = _centres()
    a = np.stack([sx, sy], -1)
    b = np.stack([a[..., 0] * 0.5, np.full_like(sx, 0.25), sx * sy], -1)
    expected = np.stack([a[..., 0] + b[..., 0], a[..., 1] * b[..., 1], b[..., 2]], -1)
    np.testing.assert_allclose(got[..., :3], expected, atol=1e-6)
    np.testing.assert_array_equal(got[..., 3], 1.0)
    # the same text, not a file, and forced: the same passes
    forced = np.asarray(sw.render(fragment=TWO_BUFFERS, size=(W, H), glslviewer=True))
    np.testing.assert_array_equal(forced, got)
    # glslviewer=False renders the file once as written: its main pass with empty buffers
    plain = np.asarray(sw.render(fragment=str(shader), size=(W, H), glslviewer=False))
    np.testing.assert_array_equal(plain[..., :3], 0.0)
    # both buffers declared on one line bind the same
    one_line = TWO_BUFFERS.replace(
        "uniform sampler2D u_buffer0;\nuniform sampler2D u_buffer1;",
        "uniform highp sampler2D u_buffer0, u_buffer1;",
    )
    assert one_line != TWO_BUFFERS
    np.testing.assert_array_equal(np.asarray(sw.render(fragment=one_line, size=(W, H))), got)


def test_double_buffer_feeds_back_over_frames(gl) -> None:
    frame = 5
    got = np.asarray(sw.render(fragment=TRAIL, size=(W, H), frame=frame))
    state = np.zeros((H, W, 4), np.float32)
    for f in range(frame + 1):
        last = state * np.float32(0.5)
        dot = np.zeros((H, W), np.float32)
        dot[H - 1 - 1, f] = 1.0  # gl_FragCoord.y = 1 is read-back row H - 2
        state = np.zeros_like(state)
        state[..., 0] = last[..., 0] + dot
        state[..., 1] = last[..., 1] + np.float32(0.125)
        state[..., 3] = 1.0
    np.testing.assert_array_equal(got, state * 2)
    assert got[H - 2, frame - 1, 0] == 1.0  # one frame ago: 2 * 0.5


def test_postprocessing_on_a_mesh_scene(gl) -> None:
    size = (32, 24)
    got = np.asarray(sw.render(MODEL_VERT, MODEL_FRAG, mesh="sphere", size=size))
    # the reference: the scene alone, rendered as a plain draw, post-processed in NumPy
    plain = np.asarray(
        sw.render(MODEL_VERT, MODEL_FRAG, mesh="sphere", size=size, glslviewer=False)
    )
    covered = plain[..., 3] == 1.0
    assert 0.2 < covered.mean() < 0.9
    # the scene is the BACKGROUND pass with the model over it
    scene = np.where(covered[..., None], plain, np.array([0.25, 0.5, 0.75, 1.0], np.float32))
    np.testing.assert_allclose(got[..., 0], 1.0 - scene[..., 0], atol=1e-6)
    np.testing.assert_allclose(got[..., 1], scene[..., 1] * 0.5, atol=1e-6)
    depth = got[..., 2]
    assert np.all(depth[~covered] == 1.0)  # the cleared depth where the model is not
    assert np.all((depth[covered] > 0.0) & (depth[covered] < 1.0))


def test_background_behind_the_model(gl) -> None:
    """BACKGROUND is drawn first; the model covers it where it is."""
    frag = MODEL_FRAG.replace("#if defined(POSTPROCESSING)", "#if defined(NOT_GLSLVIEWER)")
    size = (32, 24)
    got = np.asarray(sw.render(MODEL_VERT, frag, mesh="sphere", size=size))
    plain = np.asarray(sw.render(MODEL_VERT, frag, mesh="sphere", size=size, glslviewer=False))
    covered = plain[..., 3] == 1.0
    np.testing.assert_allclose(got[covered], plain[covered], atol=1e-6)
    background = np.array([0.25, 0.5, 0.75, 1.0], np.float32)
    np.testing.assert_array_equal(got[~covered], np.broadcast_to(background, got[~covered].shape))


def test_cli_detects_and_forces_glslviewer_mode(
    tmp_path: Path, gl, capsys: pytest.CaptureFixture[str]
) -> None:
    from shaderworks.cli.main import main

    shader = tmp_path / "two.frag"
    shader.write_text(TWO_BUFFERS)
    out = tmp_path / "out.npy"
    assert main(["render", "-f", str(shader), "--size", f"{W}x{H}", "-o", str(out)]) == 0
    expected = np.asarray(sw.render(fragment=str(shader), size=(W, H)))
    np.testing.assert_array_equal(np.load(out), expected)
    # a shader that tests no glslViewer name runs its main pass alone under --glslviewer
    plain = tmp_path / "plain.frag"
    plain.write_text("void main() { gl_FragColor = vec4(0.5); }")
    assert main(["render", "-f", str(plain), "--glslviewer", "--size", "2x2", "-o", str(out)]) == 0
    np.testing.assert_array_equal(np.load(out), np.full((2, 2, 4), 0.5, np.float32))
    # options glslViewer mode has no use for are refused, not ignored
    assert main(["render", "-f", str(shader), "--cull", "back", "-o", str(out)]) == 2
    assert "--cull: not used when rendering glslViewer's passes" in capsys.readouterr().err


def test_options_glslviewer_does_not_use_are_refused(gl) -> None:
    with pytest.raises(InputError, match="blend"):
        sw.render(fragment=TWO_BUFFERS, size=(W, H), blend="additive")


def test_a_texture_used_by_one_buffer_only(tmp_path: Path, gl, recwarn) -> None:
    """u_tex0 is declared for every variant but used by BUFFER_0 alone: bound there, and no
    "declared but not used" warning from the passes that do not use it."""
    from PIL import Image

    picture = np.zeros((H, W, 3), np.uint8)
    picture[..., 0] = np.arange(W, dtype=np.uint8)[None, :] * 16
    Image.fromarray(picture).save(tmp_path / "tex.png")
    shader = """
uniform sampler2D u_tex0;
uniform sampler2D u_buffer0;
uniform vec2 u_resolution;
void main() {
    vec2 st = gl_FragCoord.xy / u_resolution;
#ifdef BUFFER_0
    gl_FragColor = texture2D(u_tex0, st);
#else
    gl_FragColor = texture2D(u_buffer0, st) * 2.0;
#endif
}
"""
    got = np.asarray(
        sw.render(fragment=shader, size=(W, H), uniforms={"u_tex0": str(tmp_path / "tex.png")})
    )
    np.testing.assert_allclose(got[..., 0], picture[..., 0] / 255.0 * 2, atol=1e-6)
    assert not [w for w in recwarn if "declared but not used" in str(w.message)]
    with pytest.raises(UniformError, match="u_tx0") as info:
        sw.render(fragment=shader, size=(W, H), uniforms={"u_tx0": "tex.png"})
    assert "u_tex0" in (info.value.hint or "")


def test_a_buffer_reading_a_later_one_gets_its_previous_frame(gl) -> None:
    """BUFFER_0 reads u_buffer1, drawn after it: last frame's (zeros on frame 0)."""
    shader = """
uniform vec2 u_resolution;
uniform sampler2D u_buffer0;
uniform sampler2D u_buffer1;
void main() {
    vec2 st = gl_FragCoord.xy / u_resolution;
#if defined(BUFFER_0)
    gl_FragColor = texture2D(u_buffer1, st) + vec4(0.125, 0.0, 0.0, 0.25);
#elif defined(BUFFER_1)
    gl_FragColor = texture2D(u_buffer0, st);
#else
    gl_FragColor = texture2D(u_buffer0, st);
#endif
}
"""
    for frame in range(4):
        got = np.asarray(sw.render(fragment=shader, size=(W, H), frame=frame))
        np.testing.assert_array_equal(got[..., 0], np.full((H, W), 0.125 * (frame + 1)))
        np.testing.assert_array_equal(got[..., 3], np.full((H, W), 0.25 * (frame + 1)))
