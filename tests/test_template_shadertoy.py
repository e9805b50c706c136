"""``shaderworks new --template shadertoy``: Shadertoy's Buffer A-D and Image as passes.

The buffers are read back as float32 and compared with NumPy: Buffer A's feedback over
frames exactly, and the template's own B, C and Image passes against the same formulas
computed from the buffers they read (sampled at texel centres, so reads are exact).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from shaderworks.cli.main import main
from shaderworks.errors import InputError
from shaderworks.project.runner import ProjectRunner
from shaderworks.project.scaffold import new_project, template_files
from shaderworks.project.schema import load_project

BUFFERS = ("bufferA", "bufferB", "bufferC", "bufferD")
W, H = 16, 8

COUNTER = """// test Buffer A: +1/8 a frame in red; a dot at x = iFrame in row 2, halved each frame
void mainImage(out vec4 fragColor, in vec2 fragCoord)
{
    vec4 last = texelFetch(iChannel0, ivec2(fragCoord), 0);
    float spot = (int(fragCoord.x) == iFrame && int(fragCoord.y) == 2) ? 1.0 : 0.0;
    fragColor = vec4(last.r + 0.125, max(last.g * 0.5, spot), 0.0, 1.0);
}
"""


def test_new_template_shadertoy_maps_the_buffers(tmp_path: Path, capsys) -> None:
    folder = tmp_path / "toy"
    assert main(["new", "--template", "shadertoy", str(folder)]) == 0
    assert "created" in capsys.readouterr().out
    project = load_project(folder)
    for name in BUFFERS:
        target = project.targets[name]
        assert target.feedback and [a.format for a in target.colors] == ["rgba32f"]
        writer = next(p for p in project.passes if p.name == name)
        assert writer.target == name
        own = [ref for ref in writer.inputs.values() if ref.target == name]
        assert all(ref.previous for ref in own)  # its own channel: the last frame
    image = project.passes[-1]
    assert image.target == "screen"
    assert {s: (r.target, r.previous) for s, r in image.inputs.items()} == {
        f"iChannel{i}": (name, False) for i, name in enumerate(BUFFERS)
    }
    for name, text in template_files("shadertoy").items():
        if name.endswith(".frag"):
            assert "void mainImage(out vec4 fragColor, in vec2 fragCoord)" in text
            assert "void main(" not in text


def test_unknown_template_is_refused(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="unknown template 'shadertoys'") as info:
        new_project(tmp_path / "x", template="shadertoys")
    assert "shadertoy" in (info.value.hint or "")
    assert not (tmp_path / "x").exists()


def test_buffer_a_feedback_over_frames(tmp_path: Path, gl) -> None:
    folder = new_project(tmp_path / "toy", template="shadertoy")
    (folder / "bufferA.frag").write_text(COUNTER)
    runner = ProjectRunner.open(folder, size=(W, H))
    frames = 6
    runner.render_frame(frames - 1)
    expected = np.zeros((H, W, 4), np.float32)
    for frame in range(frames):
        spot = np.zeros((H, W), np.float32)
        spot[H - 1 - 2, frame] = 1.0
        expected[..., 0] += np.float32(0.125)
        expected[..., 1] = np.maximum(expected[..., 1] * np.float32(0.5), spot)
        expected[..., 3] = 1.0
    np.testing.assert_array_equal(np.asarray(runner.read("bufferA")), expected)


def _box_blur(a: np.ndarray) -> np.ndarray:
    """3x3 box of clamp-to-edge texels, as Buffer B reads Buffer A."""
    padded = np.pad(a, ((1, 1), (1, 1), (0, 0)), mode="edge")
    out = np.zeros_like(a)
    for dy in range(3):
        for dx in range(3):
            out += padded[dy : dy + a.shape[0], dx : dx + a.shape[1]]
    return out / 9.0


def test_the_template_passes_read_what_they_should(tmp_path: Path, gl) -> None:
    folder = new_project(tmp_path / "toy", template="shadertoy")
    runner = ProjectRunner.open(folder, size=(96, 48))  # large enough for the dot
    frame = 4
    runner.run_frame(frame - 1)
    last_c = np.asarray(runner.read("bufferC")).copy()
    image = np.asarray(runner.render_frame(frame))
    a, b, c, d = (np.asarray(runner.read(name)) for name in BUFFERS)
    assert a[..., :3].max() > 0.1  # the dot is drawn
    np.testing.assert_allclose(b[..., :3], _box_blur(a[..., :3]), atol=1e-6)
    np.testing.assert_allclose(c[..., :3], last_c[..., :3] * 0.95 + b[..., :3] * 0.05, atol=1e-6)
    colour = b[..., :3] + 0.5 * c[..., :3] + d[..., :1] * np.array([0.2, 0.4, 0.6], np.float32)
    np.testing.assert_allclose(image[..., :3], colour, atol=1e-6)
    np.testing.assert_array_equal(image[..., 3], 1.0)
