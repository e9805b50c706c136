"""The fast MP4 path: yuv420p converted on the GPU, read back one frame late, encoded as is.

The conversion is checked byte by byte against a NumPy BT.601 (limited range) conversion
written here, the one-frame-late order against the frames drawn, and the whole
``render --frames`` MP4 by decoding it and comparing every frame with the float render.
"""

from __future__ import annotations

from pathlib import Path

import imageio.v3 as iio
import moderngl
import numpy as np
import pytest

import shaderworks as sw
from shaderworks.cli.main import main
from shaderworks.gl.context import get_context
from shaderworks.gl.yuv import Yuv420Reader, supported, yuv420p_frames, yuv420p_size
from shaderworks.io.writers import FrameWriter

# A frame that changes with iFrame, with colour in both directions (a flip, swapped planes
# or a chroma plane off by a row show as large errors).
FRAG = """#version 330 core
uniform vec2 iResolution;
uniform int iFrame;
out vec4 color;
void main() {
    vec2 uv = gl_FragCoord.xy / iResolution;
    float f = float(iFrame) / 4.0;
    color = vec4(uv.x, 0.25 + 0.5 * uv.y * uv.y, abs(sin(3.0 * uv.x + 2.0 * uv.y + f)), 1.0);
}
"""


def yuv420p_reference(rgb: np.ndarray) -> np.ndarray:
    """8-bit RGB (H, W, 3), row 0 at the top, as yuv420p bytes (floats, not yet rounded):
    odd sizes padded by repeating the edge, chroma the mean of each 2x2 block."""
    height, width = rgb.shape[:2]
    c = np.pad(
        rgb.astype(np.float64) / 255.0, ((0, height % 2), (0, width % 2), (0, 0)), mode="edge"
    )
    y = 16.0 + 219.0 * (c @ [0.299, 0.587, 0.114])
    mean = (c[0::2, 0::2] + c[1::2, 0::2] + c[0::2, 1::2] + c[1::2, 1::2]) / 4.0
    u = 128.0 + 224.0 * (mean @ [-0.168736, -0.331264, 0.5])
    v = 128.0 + 224.0 * (mean @ [0.5, -0.418688, -0.081312])
    return np.concatenate([y.ravel(), u.ravel(), v.ravel()])


def _texture(rgba: np.ndarray) -> moderngl.Texture:
    """An 8-bit texture holding ``rgba`` (row 0 at the top) as GL stores a render."""
    height, width = rgba.shape[:2]
    return get_context().texture((width, height), 4, np.ascontiguousarray(rgba[::-1]).tobytes())


@pytest.mark.parametrize("size", [(16, 10), (15, 7), (32, 6)])
def test_conversion_matches_numpy(size: tuple[int, int]) -> None:
    rng = np.random.default_rng(sum(size))
    image = rng.integers(0, 256, (size[1], size[0], 4), dtype=np.uint8)
    texture = _texture(image)
    reader = Yuv420Reader(size)
    try:
        assert reader.push(texture) is None  # one frame late
        got = reader.flush()
    finally:
        reader.release()
        texture.release()
    assert got is not None
    want = yuv420p_reference(image[:, :, :3])
    assert got.shape == want.shape
    width, height = yuv420p_size(size)
    assert got.size == width * height * 3 // 2
    # the GPU rounds its float result to 8 bits: within half a step, plus float slack
    assert np.abs(got - want).max() <= 0.5 + 1e-3
    assert reader.flush() is None
    assert get_context().error == "GL_NO_ERROR"


def test_frames_come_back_in_order_one_late() -> None:
    rng = np.random.default_rng(7)
    images = [rng.integers(0, 256, (8, 24, 4), dtype=np.uint8) for _ in range(4)]
    target = get_context().texture((24, 8), 4)  # one texture redrawn, like a renderer's

    def drawn():  # noqa: ANN202
        for image in images:
            target.write(np.ascontiguousarray(image[::-1]).tobytes())
            yield target

    got = list(yuv420p_frames(drawn(), (24, 8)))
    target.release()
    assert len(got) == len(images)
    for frame, image in zip(got, images, strict=True):
        assert np.abs(frame - yuv420p_reference(image[:, :, :3])).max() <= 0.5 + 1e-3


def test_supported_sizes() -> None:
    assert supported((16, 9)) and supported((15, 9)) and supported((1280, 720))
    assert not supported((12, 8)) and not supported((18, 18))


def _decoded(path: Path) -> np.ndarray:
    return iio.imread(path, index=None).astype(np.float64) / 255.0


@pytest.mark.parametrize("size", [(48, 32), (47, 31)])
def test_cli_mp4_matches_the_float_render(tmp_path: Path, size: tuple[int, int]) -> None:
    """The MP4 written through the GPU conversion shows the float render, frame by frame,
    within H.264's (CRF 18, 4:2:0) tolerance, and agrees with the RGB path's MP4."""
    frag = tmp_path / "f.frag"
    frag.write_text(FRAG)
    out = tmp_path / "a.mp4"
    size_text = f"{size[0]}x{size[1]}"
    argv = ["render", "-f", str(frag), "--frames", "4", "--size", size_text, "-o", str(out)]
    assert main(argv) == 0
    assert out.exists()
    renders = [
        sw.render(None, str(frag), size=size, frame=i, uniforms={"iResolution": size})
        for i in range(4)
    ]
    padded = yuv420p_size(size)
    # the RGB path: the same frames through FrameWriter.append (ffmpeg converts)
    rgb_out = tmp_path / "b.mp4"
    with (
        pytest.warns(UserWarning) if size[0] % 2 else _no_warning(),
        FrameWriter(rgb_out, fps=30) as writer,
    ):
        for image in renders:
            writer.append(image)
    video, rgb_video = _decoded(out), _decoded(rgb_out)
    assert video.shape == (4, padded[1], padded[0], 3)
    for i, image in enumerate(renders):
        want = np.pad(
            np.clip(image[:, :, :3], 0, 1),
            ((0, padded[1] - size[1]), (0, padded[0] - size[0]), (0, 0)),
            mode="edge",
        )
        error = np.abs(video[i] - want)
        rgb_error = np.abs(rgb_video[i] - want)
        # 4:2:0 and CRF 18 on a sharp pattern: about 0.015 mean either way
        assert error.mean() < 0.02, (i, error.mean())
        assert np.percentile(error, 99) < 0.1, (i, np.percentile(error, 99))
        assert error.mean() < rgb_error.mean() + 0.002
        assert np.abs(video[i] - rgb_video[i]).mean() < 0.012


class _no_warning:  # noqa: N801 - used like pytest.warns
    def __enter__(self) -> None:
        import warnings

        self._catch = warnings.catch_warnings()
        self._catch.__enter__()
        warnings.simplefilter("error")

    def __exit__(self, *exc: object) -> None:
        self._catch.__exit__(*exc)


def test_append_yuv420p_checks_its_input(tmp_path: Path) -> None:
    frame = np.zeros(16 * 8 * 3 // 2, np.uint8)
    with pytest.raises(ValueError, match=r"\.mp4"):
        FrameWriter(tmp_path / "a.gif").append_yuv420p(frame, (16, 8))
    writer = FrameWriter(tmp_path / "a.mp4", count=2)
    with pytest.raises(ValueError, match="192 bytes"):
        writer.append_yuv420p(frame[:-1], (16, 8))
    writer.append_yuv420p(frame, (16, 8))
    with pytest.raises(ValueError, match="yuv420p"):
        writer.append(np.zeros((8, 16, 4), np.float32))
    writer.abort()
    assert not (tmp_path / "a.mp4").exists()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".shaderworks.tmp")]


# -- the GL point path of noise: one coordinate texture per size, reused -----------------


def _texture_cache_misses() -> int:
    from shaderworks.gl.session import session

    return session().textures.stats().misses


@pytest.mark.parametrize(("count", "fewer"), [(16421, 16400), (40, 37)])
def test_noise_points_reuse_their_texture_and_match_numpy(count: int, fewer: int) -> None:
    """Points over several texel rows and a partial last row; a second, smaller call of the
    same texture size (whose last row holds stale coordinates) still gives exact values,
    and makes no new texture."""
    from shaderworks import noise

    rng = np.random.default_rng(count)
    xy = rng.uniform(-20, 20, (2, count)).astype(np.float32)
    first = noise.perlin(xy[0], xy[1], backend="gl")
    np.testing.assert_allclose(first, noise.perlin(xy[0], xy[1]), atol=1e-4)
    misses = _texture_cache_misses()
    # the same rows and texels of the coordinate texture: the same texture
    other = rng.uniform(-20, 20, (2, fewer)).astype(np.float32)
    second = noise.perlin(other[0], other[1], backend="gl")
    assert _texture_cache_misses() == misses
    np.testing.assert_allclose(second, noise.perlin(other[0], other[1]), atol=1e-4)
    np.testing.assert_allclose(first, noise.perlin(xy[0], xy[1]), atol=1e-4)  # not overwritten
    assert second.shape == (fewer,)
    assert get_context().error == "GL_NO_ERROR"


def test_noise_points_with_several_outputs() -> None:
    """Three outputs (a 2D simplex and its gradient) come back through the padded layout."""
    from shaderworks import noise

    rng = np.random.default_rng(3)
    xy = rng.uniform(-5, 5, (2, 3001)).astype(np.float32)
    value, grad = noise.simplex(xy[0], xy[1], grad=True, backend="gl")
    want_value, want_grad = noise.simplex(xy[0], xy[1], grad=True)
    np.testing.assert_allclose(value, want_value, atol=1e-4)
    np.testing.assert_allclose(grad, want_grad, atol=2e-3)


def test_cli_project_mp4_goes_through_the_conversion(tmp_path: Path) -> None:
    """A project's MP4 (examples/animated) shows its float frames within H.264's tolerance."""
    from shaderworks.project.runner import ProjectRunner

    project = Path(__file__).resolve().parents[1] / "examples" / "animated"
    out = tmp_path / "p.mp4"
    argv = ["render", str(project), "--frames", "3", "--fps", "10", "--size", "64x48"]
    assert main([*argv, "-o", str(out)]) == 0
    runner = ProjectRunner.open(project, size=(64, 48))
    runner.animation_frames = 3
    video = _decoded(out)
    assert video.shape == (3, 48, 64, 3)
    for i in range(3):
        want = np.clip(runner.render_frame(i, fps=10.0)[:, :, :3], 0, 1)
        error = np.abs(video[i] - want)
        assert error.mean() < 0.02, (i, error.mean())
        assert np.percentile(error, 99) < 0.1, (i, np.percentile(error, 99))
