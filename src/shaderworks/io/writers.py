"""Writing rendered images, animations and frame sequences.

Frames arrive as float32 arrays of shape ``(H, W, 4)`` (``(H, W, 3)`` is accepted and
gets alpha 1), row 0 at the **top**, holding linear values. There is no colour
management: 8-bit outputs store ``round(clamp(v, 0, 1) * 255)``; NaN is stored as 0.

Outputs, chosen by the path (see :func:`output_kind`):

* ``.png``: 8-bit RGBA (Pillow).  ``.exr``: float32 RGBA (OpenEXR, ZIP compressed).
  ``.npy``: the float32 ``(H, W, 4)`` array itself.
* ``.gif``: 8-bit palette animation that loops forever (Pillow; alpha is dropped; like
  every GIF writer, Pillow merges identical consecutive frames into one longer frame).
* ``.mp4``: H.264 (``libx264``, ``yuv420p``, CRF 18) through imageio-ffmpeg; alpha is
  dropped. yuv420p needs even sizes, so an odd width or height is padded by one
  column or row that repeats the edge pixels.
* a sequence: a folder (a path with no suffix, or an existing directory) receives
  ``frame_0000.png``, ``frame_0001.png``, ...; a pattern such as ``out/f_%04d.exr``
  picks the name and the image format (``.png``, ``.exr`` or ``.npy``).

Every write is atomic. Data goes to a hidden temporary file in the destination
folder and is moved over the destination with :func:`os.replace` only once it is
complete, so an interrupted render never leaves a half-written file and never
destroys the previous output. Sequences are staged in a hidden sub-folder and moved
into place frame by frame when the writer is closed; frames of the same pattern left
over from an earlier, longer run are then removed so the folder holds one sequence.
Missing parent folders are created.
"""

from __future__ import annotations

import contextlib
import os
import queue
import re
import secrets
import shutil
import threading
from collections.abc import Iterator
from pathlib import Path
from types import TracebackType
from typing import Any, Literal

import numpy as np
from PIL import Image

from shaderworks.errors import InputError
from shaderworks.io.images import load_texture_image

IMAGE_SUFFIXES = (".png", ".exr", ".npy")
VIDEO_SUFFIXES = (".gif", ".mp4")
DEFAULT_FRAME_PATTERN = "frame_%04d.png"

OutputKind = Literal["image", "video", "sequence"]

# One printf-style integer field such as %d or %04d in a sequence file name.
_FIELD = re.compile(r"%(0?[1-9]\d*)?d")
_TMP_MARK = ".tmp-"


def output_kind(path: str | Path) -> OutputKind:
    """Say what kind of output ``path`` names: one image, a video, or a frame sequence.

    Raises :class:`InputError` for a suffix nobody writes, listing the accepted ones.
    """
    path = Path(path)
    if "%" in path.name:
        _split_pattern(path)  # validates the pattern and its suffix
        return "sequence"
    if path.is_dir():
        return "sequence"
    suffix = path.suffix.lower()
    if suffix in IMAGE_SUFFIXES:
        return "image"
    if suffix in VIDEO_SUFFIXES:
        return "video"
    if suffix == "":
        return "sequence"
    raise InputError(
        f"cannot write {suffix!r} files",
        place=str(path),
        hint=(
            "accepted: images "
            + ", ".join(IMAGE_SUFFIXES)
            + "; animations "
            + ", ".join(VIDEO_SUFFIXES)
            + "; a folder, or a pattern like out/frame_%04d.png"
        ),
    )


def write_image(path: str | Path, rgba: np.ndarray) -> Path:
    """Write one float ``(H, W, 4)`` image to ``.png``, ``.exr`` or ``.npy``, atomically.

    Returns the path written.
    """
    path = Path(path)
    if output_kind(path) != "image":
        raise InputError(
            "is not a single-image path",
            place=str(path),
            hint="use a file ending in " + ", ".join(IMAGE_SUFFIXES),
        )
    data = _as_rgba(rgba)
    with atomic_path(path) as tmp:
        _write_image_file(tmp, path.suffix.lower(), data)
    return path


def read_image(path: str | Path) -> np.ndarray:
    """Read an image written by :func:`write_image` back as float32 ``(H, W, 4)``.

    PNG values come back divided by 255. Images with fewer channels are expanded:
    grey is copied to R, G and B, and a missing alpha is 1.
    """
    data = load_texture_image(path)
    channels = data.shape[2]
    if channels == 4:
        return data
    height, width = data.shape[:2]
    out = np.ones((height, width, 4), dtype=np.float32)
    if channels in (1, 2):
        out[:, :, :3] = data[:, :, :1]
        if channels == 2:
            out[:, :, 3] = data[:, :, 1]
    else:
        out[:, :, :3] = data
    return out


@contextlib.contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """Yield a temporary path next to ``path``; move it over ``path`` if the block succeeds.

    The temporary file keeps the destination's suffix (libraries pick the format from
    it). If the block raises, the temporary file is deleted and ``path`` is untouched.
    """
    path = Path(path)
    tmp = _temp_sibling(path)
    try:
        yield tmp
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


class FrameWriter:
    """Write an animation frame by frame to a ``.gif``, ``.mp4`` or a frame sequence.

    Use it as a context manager: leaving the block normally finishes the output,
    leaving it with an exception discards everything written so far (the previous
    output, if any, survives)::

        with FrameWriter("out/spin.mp4", fps=30, count=90) as out:
            for frame in frames:
                out.append(frame)

    A single-image path (``.png``, ``.exr``, ``.npy``) is accepted for a one-frame
    animation, so callers need one code path.

    Args:
        path: the output (see :func:`output_kind`).
        fps: frames per second of a video (ignored for sequences).
        count: the number of frames that will be appended, if known. It is checked
            (appending more, or closing after fewer, is an error) and it widens the
            sequence numbering past four digits when needed.
    """

    def __init__(self, path: str | Path, *, fps: float = 30, count: int | None = None) -> None:
        self.path = Path(path)
        self.kind: OutputKind = output_kind(self.path)
        if not (isinstance(fps, (int, float)) and not isinstance(fps, bool) and fps > 0):
            raise InputError(
                f"frames per second must be a number above 0, got {fps!r}",
                place="fps",
                hint="use e.g. fps = 30",
            )
        if count is not None and (isinstance(count, bool) or not isinstance(count, int)):
            raise TypeError(f"count must be an int or None, got {count!r}")
        if count is not None and count < 1:
            raise ValueError(f"count must be at least 1, got {count}")
        if self.kind == "image" and count is not None and count > 1:
            raise InputError(
                f"a {self.path.suffix} file holds one image, but the animation has {count} frames",
                place=str(self.path),
                hint="write a .gif or .mp4, a folder, or a pattern like out/frame_%04d.png",
            )
        self.fps = float(fps)
        self.count = count
        self.frames_written = 0
        self._shape: tuple[int, int] | None = None
        self._finished = False
        self._gif_frames: list[Image.Image] = []
        self._image: np.ndarray | None = None
        self._tmp: Path | None = None
        self._video: Any = None  # imageio's ffmpeg writer
        self._stage: Path | None = None
        self._made_folder: Path | None = None
        if self.kind == "sequence":
            self._folder, self._prefix, self._field, self._tail = self._sequence_layout()
            self._format = _suffix_of(self._tail)
        # Encoding (zlib, the pipe to ffmpeg) releases the GIL: do it on a worker thread so
        # that the next frame renders meanwhile.
        self._threaded = self.kind == "sequence" or self.path.suffix.lower() == ".mp4"
        self._queue: queue.Queue[tuple[int, np.ndarray] | None] = queue.Queue(maxsize=3)
        self._worker: threading.Thread | None = None
        self._worker_error: BaseException | None = None

    # -- public API --------------------------------------------------------------

    def append(self, rgba: np.ndarray) -> None:
        """Add the next frame: float ``(H, W, 4)``, all frames the same size."""
        if self._finished:
            raise ValueError(f"FrameWriter for {self.path} is already closed")
        if self.count is not None and self.frames_written >= self.count:
            raise ValueError(f"FrameWriter for {self.path} expected {self.count} frames, got more")
        data = _as_rgba(rgba)
        shape = (data.shape[0], data.shape[1])
        if self._shape is None:
            self._shape = shape
        elif shape != self._shape:
            raise ValueError(
                f"frame {self.frames_written} is {shape[1]}x{shape[0]}, "
                f"earlier frames are {self._shape[1]}x{self._shape[0]}"
            )
        if self._worker_error is not None:
            self._fail_from_worker()
        try:
            if self._threaded:
                self._enqueue(self.frames_written, data)
            else:
                self._append(data, self.frames_written)
        except BaseException:
            self.abort()
            raise
        self.frames_written += 1

    def close(self) -> Path:
        """Finish the output and move it into place; returns the path written.

        For a sequence this is the folder that holds the frames.
        """
        if self._finished:
            return self.path if self.kind != "sequence" else self._folder
        if self.frames_written == 0:
            self.abort()
            raise ValueError(f"no frames were appended to {self.path}")
        if self.count is not None and self.frames_written != self.count:
            got = self.frames_written
            self.abort()
            raise ValueError(f"FrameWriter for {self.path} expected {self.count} frames, got {got}")
        try:
            self._drain()
            result = self._finish()
        except BaseException:
            self.abort()
            raise
        self._finished = True
        return result

    def abort(self) -> None:
        """Discard everything written so far; the previous output stays as it was."""
        self._finished = True
        self._stop_worker()
        if self._video is not None:
            with contextlib.suppress(Exception):
                self._video.close()
            self._video = None
        if self._tmp is not None:
            self._tmp.unlink(missing_ok=True)
            self._tmp = None
        if self._stage is not None:
            shutil.rmtree(self._stage, ignore_errors=True)
            self._stage = None
        if self._made_folder is not None:
            # Only remove a folder we created ourselves, and only if still empty.
            with contextlib.suppress(OSError):
                self._made_folder.rmdir()
            self._made_folder = None
        self._gif_frames.clear()
        self._image = None

    def _enqueue(self, index: int, data: np.ndarray) -> None:
        if self._worker is None:
            self._worker = threading.Thread(target=self._work, name="frame-writer", daemon=True)
            self._worker.start()
        self._queue.put((index, data))

    def _work(self) -> None:
        while True:
            item = self._queue.get()
            if item is None:
                return
            if self._worker_error is not None:
                continue  # keep draining so the producer never blocks
            try:
                self._append(item[1], item[0])
            except BaseException as exc:  # re-raised in the caller's thread
                self._worker_error = exc

    def _drain(self) -> None:
        """Wait until every queued frame is written; re-raise a worker failure."""
        if self._worker is not None:
            self._queue.put(None)
            self._worker.join()
            self._worker = None
        if self._worker_error is not None:
            self._fail_from_worker()

    def _fail_from_worker(self) -> None:
        """Re-raise the worker's failure (once), if it had one."""
        error, self._worker_error = self._worker_error, None
        if error is not None:
            raise error

    def _stop_worker(self) -> None:
        if self._worker is not None:
            self._worker_error = self._worker_error or RuntimeError("aborted")
            self._queue.put(None)
            self._worker.join()
            self._worker = None
        self._worker_error = None

    def __enter__(self) -> FrameWriter:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        if exc_type is None:
            self.close()
        else:
            self.abort()

    # -- per-kind work ---------------------------------------------------------------

    def _append(self, data: np.ndarray, index: int) -> None:
        suffix = self.path.suffix.lower()
        if self.kind == "image":
            if index >= 1:
                raise InputError(
                    f"a {suffix} file holds one image, but the animation has more than one frame",
                    place=str(self.path),
                    hint="write a .gif or .mp4, a folder, or a pattern like out/frame_%04d.png",
                )
            self._image = data
        elif self.kind == "sequence":
            if self._stage is None:
                self._stage = self._make_stage()
            name = self._frame_name(index)
            _write_image_file(self._stage / name, self._format, data)
        elif suffix == ".gif":
            rgb = _to_uint8(data)[:, :, :3]
            self._gif_frames.append(Image.fromarray(np.ascontiguousarray(rgb)))
        else:
            self._append_mp4(data)

    def _append_mp4(self, data: np.ndarray) -> None:
        rgb = _to_uint8(data)[:, :, :3]
        # yuv420p stores colour at half resolution, so both sizes must be even.
        pad_rows, pad_cols = rgb.shape[0] % 2, rgb.shape[1] % 2
        if pad_rows or pad_cols:
            rgb = np.pad(rgb, ((0, pad_rows), (0, pad_cols), (0, 0)), mode="edge")
        if self._video is None:
            import imageio.v2 as iio

            self._tmp = _temp_sibling(self.path)
            self._video = iio.get_writer(
                str(self._tmp),
                format="FFMPEG",
                mode="I",
                fps=self.fps,
                codec="libx264",
                pixelformat="yuv420p",
                quality=None,
                macro_block_size=1,  # we pad ourselves; imageio would resize instead
                ffmpeg_log_level="error",
                # ultrafast: many times the speed of x264's default preset, for renders whose
                # smooth frames compress well anyway; CRF 18 keeps them visually lossless.
                output_params=["-crf", "18", "-preset", "ultrafast"],
            )
        self._video.append_data(np.ascontiguousarray(rgb))

    def _finish(self) -> Path:
        suffix = self.path.suffix.lower()
        if self.kind == "image":
            assert self._image is not None
            return write_image(self.path, self._image)
        if self.kind == "sequence":
            return self._finish_sequence()
        if suffix == ".gif":
            with atomic_path(self.path) as tmp:
                first, *rest = self._gif_frames
                first.save(
                    tmp,
                    format="GIF",
                    save_all=True,
                    append_images=rest,
                    duration=max(10, round(1000.0 / self.fps)),
                    loop=0,
                )
            self._gif_frames.clear()
            return self.path
        assert self._video is not None and self._tmp is not None
        self._video.close()
        self._video = None
        os.replace(self._tmp, self.path)
        self._tmp = None
        return self.path

    # -- sequences -------------------------------------------------------------

    def _sequence_layout(self) -> tuple[Path, str, str, str]:
        """Return (folder, name prefix, printf field, text after the field) for a sequence."""
        if "%" in self.path.name:
            return _split_pattern(self.path)
        if self.path.exists() and not self.path.is_dir():
            raise InputError(
                "exists and is not a folder, so frames cannot be written into it",
                place=str(self.path),
                hint="name a folder, a video (.gif, .mp4) or a pattern like out/frame_%04d.png",
            )
        digits = 4 if self.count is None else max(4, len(str(self.count - 1)))
        return self.path, "frame_", f"%0{digits}d", ".png"

    def _frame_name(self, index: int) -> str:
        return self._prefix + (self._field % index) + self._tail

    def _make_stage(self) -> Path:
        folder = self._folder
        if not folder.exists():
            _make_parent(folder / "frame")
            self._made_folder = folder  # removed again (if empty) when the render fails
        stage = folder / f".shaderworks{_TMP_MARK}{secrets.token_hex(4)}"
        stage.mkdir()
        return stage

    def _finish_sequence(self) -> Path:
        assert self._stage is not None
        for index in range(self.frames_written):
            name = self._frame_name(index)
            os.replace(self._stage / name, self._folder / name)
        self._stage.rmdir()
        self._stage = None
        self._made_folder = None
        self._remove_stale_frames()
        return self._folder

    def _remove_stale_frames(self) -> None:
        """Delete frames of this pattern numbered past the new end (from a longer run)."""
        name_re = re.compile(re.escape(self._prefix) + r"(\d+)" + re.escape(self._tail))
        for entry in self._folder.iterdir():
            match = name_re.fullmatch(entry.name)
            if not match or not entry.is_file():
                continue
            index = int(match.group(1))
            # The name check skips files whose digits are padded differently: not ours.
            if index >= self.frames_written and entry.name == self._frame_name(index):
                entry.unlink()


def _split_pattern(path: Path) -> tuple[Path, str, str, str]:
    """Split ``folder/pre%04dpost.ext`` into (folder, 'pre', '%04d', 'post.ext')."""
    fields = list(_FIELD.finditer(path.name))
    rest = _FIELD.sub("", path.name)
    hint = "use one integer field such as %04d, e.g. out/frame_%04d.png"
    if len(fields) != 1 or "%" in rest:
        raise InputError(
            "a frame sequence pattern needs exactly one %d-style field", place=str(path), hint=hint
        )
    if "%" in str(path.parent):
        raise InputError("only the file name may hold the %d field", place=str(path), hint=hint)
    field = fields[0]
    tail = path.name[field.end() :]
    suffix = _suffix_of(tail)
    if suffix not in IMAGE_SUFFIXES:
        raise InputError(
            f"frames of a sequence must be images, not {suffix or 'files without a suffix'!r}",
            place=str(path),
            hint="end the pattern in " + ", ".join(IMAGE_SUFFIXES),
        )
    return path.parent, path.name[: field.start()], field.group(0), tail


def _suffix_of(tail: str) -> str:
    """The lower-case suffix of a name tail like '.png' or '_lin.exr' (Path('.png') has none)."""
    return Path("x" + tail).suffix.lower()


def _make_parent(path: Path) -> None:
    """Create the output's folder, or say clearly why it cannot be made."""
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except (FileExistsError, NotADirectoryError):
        blocker = next((p for p in [path.parent, *path.parent.parents] if p.is_file()), path.parent)
        raise InputError(
            f"cannot write {path}: {blocker} is a file, not a folder",
            place=str(path),
            hint="choose an output path whose folders are folders",
        ) from None
    except PermissionError as exc:
        raise InputError(f"cannot create the folder {path.parent}: {exc.strerror}") from None


def _temp_sibling(path: Path) -> Path:
    """Create an empty, exclusive temporary file in ``path``'s folder and return it."""
    _make_parent(path)
    suffix = path.suffix
    for _ in range(100):
        tmp = path.with_name(f".{path.stem}{_TMP_MARK}{secrets.token_hex(4)}{suffix}")
        try:
            # O_EXCL: never clobber anything; 0o666 lets the umask decide permissions
            # (tempfile.mkstemp would leave the final file readable by its owner only).
            fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
        except FileExistsError:
            continue
        os.close(fd)
        return tmp
    raise InputError(f"cannot create a temporary file next to {path}", place=str(path.parent))


def _write_image_file(target: Path, suffix: str, data: np.ndarray) -> None:
    """Write float RGBA ``data`` to ``target`` (not atomically) in the ``suffix`` format."""
    if suffix == ".png":
        # Level 1 is ~2x faster than Pillow's default 6 for a few % larger files: frame
        # sequences are written while rendering, where speed matters more than bytes.
        Image.fromarray(_to_uint8(data)).save(target, format="PNG", compress_level=1)
    elif suffix == ".exr":
        import OpenEXR

        header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
        rgba = np.ascontiguousarray(_to_float(_with_alpha(data)))
        OpenEXR.File(header, {"RGBA": rgba}).write(str(target))
    elif suffix == ".npy":
        with open(target, "wb") as handle:  # a file object: np.save(path) would add .npy
            np.save(handle, _to_float(_with_alpha(data)), allow_pickle=False)
    else:  # pragma: no cover - callers validate the suffix first
        raise AssertionError(f"no image writer for {suffix}")


def _as_rgba(rgba: np.ndarray) -> np.ndarray:
    """Check a frame's shape; return contiguous (H, W, 4), float32 or (kept as is) uint8.

    uint8 frames are already 8-bit colour (a renderer reading back an 8-bit target): they
    pass straight to PNG, GIF and MP4 and are divided by 255 for EXR and NPY.
    """
    data = np.asarray(rgba)
    if data.ndim != 3 or data.shape[2] not in (3, 4) or data.shape[0] < 1 or data.shape[1] < 1:
        raise ValueError(f"expected an image array of shape (H, W, 4), got shape {data.shape}")
    if data.dtype != np.uint8:
        data = data.astype(np.float32, copy=False)
    if data.shape[2] == 3 and data.dtype != np.uint8:
        data = _with_alpha(data)
    if data.dtype == np.uint8:
        # 8-bit frames (RGB for video) pass as they are, even as views: the copy, if any,
        # happens where they are encoded, on the writer's thread, beside the next render
        return data
    return np.ascontiguousarray(data)


def _with_alpha(data: np.ndarray) -> np.ndarray:
    if data.shape[2] == 4:
        return data
    alpha = np.full(data.shape[:2] + (1,), 255 if data.dtype == np.uint8 else 1, data.dtype)
    return np.concatenate([data, alpha], axis=2)


def _to_float(data: np.ndarray) -> np.ndarray:
    if data.dtype == np.uint8:
        return data.astype(np.float32) / 255.0
    return data


def _to_uint8(data: np.ndarray) -> np.ndarray:
    """Linear float to 8-bit: round(clamp(v, 0, 1) * 255), NaN as 0; uint8 passes through."""
    if data.dtype == np.uint8:
        return data
    clean = np.nan_to_num(data, nan=0.0, posinf=1.0, neginf=0.0)
    return np.rint(np.clip(clean, 0.0, 1.0) * 255.0).astype(np.uint8)
