"""Tests for shaderworks.io.writers and shaderworks.io.images."""

from __future__ import annotations

from pathlib import Path

import imageio.v2 as iio2
import imageio.v3 as iio
import numpy as np
import OpenEXR
import pytest
from PIL import Image

from shaderworks.errors import InputError
from shaderworks.io import writers
from shaderworks.io.images import load_texture_image, load_texture_volume
from shaderworks.io.writers import FrameWriter, output_kind, read_image, write_image


def _image(height: int = 6, width: int = 5, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return rng.uniform(-0.2, 1.2, size=(height, width, 4)).astype(np.float32)


def _frames(count: int, height: int = 16, width: int = 16) -> list[np.ndarray]:
    # Distinct, smooth frames: GIF writers merge identical consecutive frames.
    out = []
    for i in range(count):
        frame = np.zeros((height, width, 4), dtype=np.float32)
        frame[..., 0] = i / max(1, count - 1)
        frame[..., 1] = np.linspace(0, 1, width)[None, :]
        frame[..., 3] = 1
        out.append(frame)
    return out


def _leftovers(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.rglob("*") if writers.TEMP_PREFIX in p.name)


# -- single images ---------------------------------------------------------------


def test_png_round_trip_is_exact_to_one_step(tmp_path: Path) -> None:
    data = _image()
    data[0, 0] = [np.nan, np.inf, -np.inf, 0.5]
    write_image(tmp_path / "a.png", data)
    back = read_image(tmp_path / "a.png")
    expected = np.rint(np.clip(np.nan_to_num(data, nan=0, posinf=1, neginf=0), 0, 1) * 255) / 255
    assert back.dtype == np.float32 and back.shape == data.shape
    np.testing.assert_allclose(back, expected, atol=1e-7)
    assert np.all(np.abs(back - np.clip(np.nan_to_num(data), 0, 1))[1:] <= 0.5 / 255 + 1e-7)


@pytest.mark.parametrize("suffix", [".exr", ".npy"])
def test_float_round_trip_is_exact(tmp_path: Path, suffix: str) -> None:
    data = _image(7, 3) * 100
    path = write_image(tmp_path / f"a{suffix}", data)
    assert path == tmp_path / f"a{suffix}"
    back = read_image(path)
    assert back.dtype == np.float32
    np.testing.assert_array_equal(back, data)


def test_npy_file_is_plain_float32_rgba(tmp_path: Path) -> None:
    write_image(tmp_path / "a.npy", _image(2, 3))
    raw = np.load(tmp_path / "a.npy")
    assert raw.dtype == np.float32 and raw.shape == (2, 3, 4)


def test_exr_has_rgba_float_channels(tmp_path: Path) -> None:
    write_image(tmp_path / "a.exr", _image(2, 3))
    channels = OpenEXR.File(str(tmp_path / "a.exr"), separate_channels=True).channels()
    assert sorted(channels) == ["A", "B", "G", "R"]
    assert channels["R"].pixels.dtype == np.float32


def test_row_zero_is_the_top_of_the_png(tmp_path: Path) -> None:
    data = np.zeros((4, 2, 4), dtype=np.float32)
    data[0, :, 0] = 1  # top row red
    data[..., 3] = 1
    write_image(tmp_path / "a.png", data)
    with Image.open(tmp_path / "a.png") as im:
        assert im.mode == "RGBA"
        assert im.getpixel((0, 0)) == (255, 0, 0, 255)
        assert im.getpixel((0, 3)) == (0, 0, 0, 255)


def test_rgb_input_gets_alpha_one_and_parents_are_created(tmp_path: Path) -> None:
    target = tmp_path / "deep" / "er" / "a.npy"
    write_image(target, np.zeros((2, 2, 3), dtype=np.float32))
    np.testing.assert_array_equal(read_image(target)[..., 3], 1)


def test_bad_array_shape_is_rejected(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match=r"\(H, W, 4\)"):
        write_image(tmp_path / "a.png", np.zeros((4, 4)))


# -- output kinds ------------------------------------------------------------------


@pytest.mark.parametrize(
    ("name", "kind"),
    [
        ("a.png", "image"),
        ("a.EXR", "image"),
        ("a.npy", "image"),
        ("a.gif", "video"),
        ("clip.MP4", "video"),
        ("frames", "sequence"),
        ("out/f_%04d.exr", "sequence"),
        ("out/f_%d.npy", "sequence"),
    ],
)
def test_output_kind(tmp_path: Path, name: str, kind: str) -> None:
    assert output_kind(tmp_path / name) == kind


def test_existing_folder_with_a_dot_is_a_sequence(tmp_path: Path) -> None:
    (tmp_path / "renders.v2").mkdir()
    assert output_kind(tmp_path / "renders.v2") == "sequence"


@pytest.mark.parametrize(
    ("name", "message"),
    [
        ("a.jpg", r"cannot write '\.jpg' files"),
        ("a.txt", r"cannot write '\.txt' files"),
        ("f_%d_%d.png", "exactly one %d-style field"),
        ("f_%s.png", "exactly one %d-style field"),
        ("f_%04d.gif", "must be images"),
        ("f_%04d", "must be images"),
    ],
)
def test_bad_output_paths(tmp_path: Path, name: str, message: str) -> None:
    with pytest.raises(InputError, match=message) as info:
        output_kind(tmp_path / name)
    assert str(tmp_path / name) in str(info.value)


def test_bad_suffix_lists_accepted_ones(tmp_path: Path) -> None:
    with pytest.raises(InputError) as info:
        write_image(tmp_path / "a.tiff", _image())
    text = str(info.value)
    for suffix in (".png", ".exr", ".npy", ".gif", ".mp4"):
        assert suffix in text


# -- animations ------------------------------------------------------------------


def test_gif_has_every_frame(tmp_path: Path) -> None:
    with FrameWriter(tmp_path / "a.gif", fps=20, count=5) as out:
        for frame in _frames(5):
            out.append(frame)
    frames = iio.imread(tmp_path / "a.gif", index=None)
    assert frames.shape[:3] == (5, 16, 16)
    assert iio.immeta(tmp_path / "a.gif")["duration"] == 50


def test_mp4_has_every_frame_and_pads_odd_sizes(tmp_path: Path) -> None:
    path = tmp_path / "a.mp4"
    with FrameWriter(path, fps=24) as out:
        for frame in _frames(7, height=17, width=33):
            out.append(frame)
    reader = iio2.get_reader(path, format="FFMPEG")
    try:
        assert reader.count_frames() == 7
        assert tuple(reader.get_meta_data()["size"]) == (34, 18)
        assert reader.get_meta_data()["fps"] == pytest.approx(24)
    finally:
        reader.close()


def test_sequence_folder(tmp_path: Path) -> None:
    folder = tmp_path / "frames"
    with FrameWriter(folder, count=6) as out:  # an older, longer render
        for frame in _frames(6):
            out.append(frame)
    (folder / "frame_0042.png").write_bytes(b"mine")  # the user's own, never written by us
    (folder / "notes.txt").write_text("keep me")
    with FrameWriter(folder, count=3) as out:
        for frame in _frames(3):
            out.append(frame)
    assert out.close() == folder
    names = sorted(p.name for p in folder.iterdir() if p.name != writers.MANIFEST_NAME)
    assert names == [
        "frame_0000.png",
        "frame_0001.png",
        "frame_0002.png",
        "frame_0042.png",
        "notes.txt",
    ]
    assert (folder / "frame_0042.png").read_bytes() == b"mine"
    np.testing.assert_allclose(read_image(folder / "frame_0002.png")[0, 0, 0], 1.0)


def test_sequence_pattern_and_wide_numbering(tmp_path: Path) -> None:
    with FrameWriter(tmp_path / "seq" / "beauty_%03d_lin.exr") as out:
        for frame in _frames(2):
            out.append(frame)
    assert sorted(p.name for p in (tmp_path / "seq").iterdir()) == [
        writers.MANIFEST_NAME,
        "beauty_000_lin.exr",
        "beauty_001_lin.exr",
    ]
    writer = FrameWriter(tmp_path / "many", count=12000)
    assert writer._frame_name(7) == "frame_00007.png"
    writer.abort()


def test_one_frame_to_an_image_path(tmp_path: Path) -> None:
    with FrameWriter(tmp_path / "still.png") as out:
        out.append(_frames(1)[0])
    assert read_image(tmp_path / "still.png").shape == (16, 16, 4)


def test_many_frames_to_an_image_path_is_an_error(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="holds one image"):
        FrameWriter(tmp_path / "still.png", count=3)
    with pytest.raises(InputError, match="holds one image"), FrameWriter(tmp_path / "x.png") as out:
        out.append(_frames(1)[0])
        out.append(_frames(1)[0])
    assert not (tmp_path / "x.png").exists()


def test_frame_size_must_not_change(tmp_path: Path) -> None:
    with (
        pytest.raises(ValueError, match="earlier frames are 16x16"),
        FrameWriter(tmp_path / "a.gif") as out,
    ):
        out.append(_frames(1)[0])
        out.append(_frames(1, height=8)[0])
    assert list(tmp_path.iterdir()) == []


def test_count_is_checked(tmp_path: Path) -> None:
    out = FrameWriter(tmp_path / "a.gif", count=3)
    out.append(_frames(1)[0])
    with pytest.raises(ValueError, match="expected 3 frames, got 1"):
        out.close()
    assert list(tmp_path.iterdir()) == []
    with pytest.raises(ValueError, match="no frames"):
        FrameWriter(tmp_path / "b.gif").close()


@pytest.mark.parametrize("fps", [0, -1, "fast", True])
def test_bad_fps(tmp_path: Path, fps: object) -> None:
    with pytest.raises(InputError, match="frames per second"):
        FrameWriter(tmp_path / "a.gif", fps=fps)  # type: ignore[arg-type]


# -- atomicity ---------------------------------------------------------------------


def test_failed_image_write_keeps_the_old_file(tmp_path: Path, monkeypatch) -> None:
    target = tmp_path / "out.png"
    target.write_bytes(b"old picture")

    def broken(path: Path, suffix: str, data: np.ndarray) -> None:
        path.write_bytes(b"half a pic")
        raise OSError("disk full")

    monkeypatch.setattr(writers, "_write_image_file", broken)
    with pytest.raises(OSError, match="disk full"):
        write_image(target, _image())
    assert target.read_bytes() == b"old picture"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.png"]


@pytest.mark.parametrize("name", ["out.gif", "out.mp4"])
def test_aborted_animation_keeps_the_old_file(tmp_path: Path, name: str) -> None:
    target = tmp_path / name
    target.write_bytes(b"old video")
    with pytest.raises(RuntimeError, match="shader crashed"), FrameWriter(target) as out:
        for frame in _frames(3):
            out.append(frame)
        raise RuntimeError("shader crashed")
    assert target.read_bytes() == b"old video"
    assert sorted(p.name for p in tmp_path.iterdir()) == [name]


def test_aborted_sequence_keeps_old_frames_and_leaves_no_stage(tmp_path: Path) -> None:
    folder = tmp_path / "seq"
    folder.mkdir()
    (folder / "frame_0000.png").write_bytes(b"old frame")
    with pytest.raises(KeyboardInterrupt), FrameWriter(folder) as out:
        out.append(_frames(1)[0])
        out.append(_frames(1)[0])
        raise KeyboardInterrupt
    assert sorted(p.name for p in folder.iterdir()) == ["frame_0000.png"]
    assert (folder / "frame_0000.png").read_bytes() == b"old frame"


def test_aborted_sequence_removes_the_folder_it_created(tmp_path: Path) -> None:
    with pytest.raises(RuntimeError), FrameWriter(tmp_path / "new") as out:
        out.append(_frames(1)[0])
        raise RuntimeError
    assert not (tmp_path / "new").exists()


def test_finished_outputs_leave_no_temporary_files(tmp_path: Path) -> None:
    for name in ("a.png", "a.exr", "a.npy"):
        write_image(tmp_path / name, _image())
    for name in ("b.gif", "b.mp4", "seq"):
        with FrameWriter(tmp_path / name) as out:
            for frame in _frames(2):
                out.append(frame)
    assert _leftovers(tmp_path) == []


# -- texture loading ---------------------------------------------------------------


def test_load_texture_image_modes(tmp_path: Path) -> None:
    Image.fromarray(np.full((3, 4), 51, dtype=np.uint8), "L").save(tmp_path / "g.png")
    grey = load_texture_image(tmp_path / "g.png")
    # grey is shown as grey: copied to R, G and B (one channel would sample as red)
    assert grey.shape == (3, 4, 3) and grey.dtype == np.float32
    np.testing.assert_allclose(grey, 0.2)
    Image.fromarray(np.zeros((3, 4, 3), dtype=np.uint8)).save(tmp_path / "c.jpg")
    assert load_texture_image(tmp_path / "c.jpg").shape == (3, 4, 3)
    Image.fromarray(np.full((2, 2), 65535, dtype=np.uint16)).save(tmp_path / "w.png")
    np.testing.assert_allclose(load_texture_image(tmp_path / "w.png"), 1.0)


def test_load_texture_npy_and_exr(tmp_path: Path) -> None:
    np.save(tmp_path / "h.npy", np.arange(6, dtype=np.float64).reshape(2, 3))
    height = load_texture_image(tmp_path / "h.npy")
    assert height.shape == (2, 3, 1) and height.dtype == np.float32
    assert height[1, 2, 0] == 5
    y = np.arange(6, dtype=np.float16).reshape(2, 3)
    OpenEXR.File({"type": OpenEXR.scanlineimage}, {"Y": y}).write(str(tmp_path / "y.exr"))
    lum = load_texture_image(tmp_path / "y.exr")
    assert lum.shape == (2, 3, 3) and lum.dtype == np.float32 and (lum[1, 2] == 5).all()


def test_load_texture_volume(tmp_path: Path) -> None:
    np.save(tmp_path / "v.npy", np.zeros((4, 3, 2), dtype=np.float32))
    assert load_texture_volume(tmp_path / "v.npy").shape == (4, 3, 2, 1)
    with pytest.raises(InputError, match="3D texture must be a .npy"):
        Image.new("RGB", (2, 2)).save(tmp_path / "v.png")
        load_texture_volume(tmp_path / "v.png")


@pytest.mark.parametrize(
    ("name", "content", "message"),
    [
        ("missing.png", None, "file not found"),
        ("bad.png", b"\x89PNG not really", "cannot read as an image"),
        ("bad.exr", b"garbage", "cannot read as EXR"),
        ("bad.npy", b"garbage", "cannot read as a NumPy"),
        ("five.npy", np.zeros((2, 2, 5)), "1 to 4 channels"),
        ("cube.npy", np.zeros((2, 2, 2, 2)), r"shape \(H, W\) or \(H, W, C\)"),
        ("words.npy", np.array([["a"]]), "numeric array"),
        ("a.psd", b"whatever", "unknown image suffix"),
    ],
)
def test_load_texture_errors(tmp_path: Path, name: str, content: object, message: str) -> None:
    path = tmp_path / name
    if isinstance(content, bytes):
        path.write_bytes(content)
    elif isinstance(content, np.ndarray):
        np.save(path, content)
    with pytest.raises(InputError, match=message) as info:
        load_texture_image(path)
    assert str(path) in str(info.value)


def test_pickled_npy_is_refused(tmp_path: Path) -> None:
    np.save(tmp_path / "obj.npy", np.array([{"a": 1}], dtype=object), allow_pickle=True)
    with pytest.raises(InputError, match="NumPy"):
        load_texture_image(tmp_path / "obj.npy")
