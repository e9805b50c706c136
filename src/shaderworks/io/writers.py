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
into place frame by frame when the writer is closed. A sequence folder keeps a small
hidden manifest (``.shaderworks-frames.json``) of the frames the tool wrote there: when
a shorter render replaces a longer one, only frames that an earlier render wrote (and
nobody changed since) are removed; files of the user's own are never touched.
Missing parent folders are created.

Temporary files and folders are named ``.shaderworks.tmp-<pid>-<host>-<random>...``. A
process killed outright (SIGKILL, a power cut) cannot remove its own, so each write into
a folder first removes the ones whose process is gone (see :func:`clean_stale_temps`).

Any failure to write (a read-only disk, no permission, a full disk, a path that names a
file as a folder) raises :class:`OutputError`, an :class:`InputError` that is also an
:class:`OSError`, whose message names the output, the cause and what to do.
"""

from __future__ import annotations

import contextlib
import errno
import json
import os
import queue
import re
import secrets
import shutil
import socket
import threading
import time
import warnings
import zlib
from collections.abc import Iterator
from dataclasses import dataclass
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
TEMP_PREFIX = ".shaderworks.tmp-"
MANIFEST_NAME = ".shaderworks-frames.json"
# Temp names carry the host too: on a folder shared between machines a PID means nothing
# elsewhere, so only temps of this host are ever judged stale.
_HOST = f"{zlib.crc32(socket.gethostname().encode()) & 0xFFFFFFFF:08x}"
_STALE_NAME = re.compile(re.escape(TEMP_PREFIX) + r"(\d+)-([0-9a-f]{8})-[0-9a-f]{8}(?:\..*)?")


class OutputError(InputError, OSError):
    """An output that cannot be written: the path, the cause and what to do.

    It is an :class:`OSError` too, so code that catches ``OSError`` around a write keeps
    working; ``errno`` is the system's error number when there was one.
    """

    def __init__(self, path: str | Path, cause: str, *, hint: str, errno_: int | None = None):
        self.path = Path(path)
        self.cause = cause
        super().__init__(f"cannot write {path}: {cause}", hint=hint)
        self.errno = errno_
        self.strerror = cause
        self.filename = str(path)

    def at(self, path: str | Path) -> OutputError:
        """The same failure reported for another path (a staged file's final name)."""
        return OutputError(path, self.cause, hint=self.hint or "", errno_=self.errno)


# What to do about each cause (errno); the cause itself is the system's own words.
_HINTS = {
    errno.ENOSPC: "the disk is full: free some space there, or write the output to another disk "
    "(a smaller size or fewer frames also needs less)",
    errno.EDQUOT: "your disk quota is used up: free some space, or write to another disk",
    errno.EROFS: "that file system is mounted read-only: choose an output path on a writable disk",
    errno.EACCES: "you may not write there: choose a folder you own, or change its permissions",
    errno.EPERM: "you may not write there: choose a folder you own, or change its permissions",
    errno.ENOENT: "that folder does not accept new files (a system folder such as /proc or /sys?): "
    "choose an output path in an ordinary folder",
    errno.ENOTDIR: "a part of the path is a file, not a folder: choose an output path whose "
    "folders are folders",
    errno.EISDIR: "that path is a folder: give a file name",
    errno.EFBIG: "the file is too large for that file system: write to another disk, or make "
    "the output smaller",
    errno.ENAMETOOLONG: "the name is too long: choose a shorter output path",
    errno.EIO: "the disk reported an input/output error: check the disk, or write elsewhere",
}
_DEFAULT_HINT = "choose another output path, or check that folder and its disk"


def output_error(path: str | Path, exc: BaseException) -> OutputError:
    """Turn the ``OSError`` (or a library's error about a file) of writing ``path`` into an
    :class:`OutputError` that names the path, the cause and what to do."""
    if isinstance(exc, OutputError):
        return exc
    code = exc.errno if isinstance(exc, OSError) else None
    if code is None:
        code = _errno_in_text(str(exc))
    if code is None:  # e.g. NumPy's "65536 requested and 15328 written": ask the disk
        code = _disk_trouble(Path(path).parent)
    if code is not None and code in errno.errorcode:
        cause = os.strerror(code)
    else:
        cause = (
            (exc.strerror if isinstance(exc, OSError) else None) or str(exc) or type(exc).__name__
        )
    cause = cause[:1].lower() + cause[1:]  # "no space left on device", as in a sentence
    return OutputError(path, cause, hint=_HINTS.get(code or -1, _DEFAULT_HINT), errno_=code)


def _errno_in_text(text: str) -> int | None:
    """The errno whose message a library put in its own error text (OpenEXR, ffmpeg)."""
    for code in _HINTS:
        if os.strerror(code).lower() in text.lower():
            return code
    return None


@contextlib.contextmanager
def reporting(path: str | Path) -> Iterator[None]:
    """Inside the block, a failure to write becomes an :class:`OutputError` about ``path``."""
    try:
        yield
    except OutputError:
        raise
    except OSError as exc:
        raise output_error(path, exc) from exc


def check_output_path(path: str | Path, *, flag: str = "-o") -> Path:
    """Refuse an empty output path (``Path("")`` would silently mean the current folder)."""
    if isinstance(path, str) and not path.strip():
        raise InputError(
            f"{flag}: the output path is empty",
            hint="name a file (e.g. out/render.png) or a folder (e.g. out/frames)",
        )
    return Path(path)


def output_kind(path: str | Path) -> OutputKind:
    """Say what kind of output ``path`` names: one image, a video, or a frame sequence.

    Raises :class:`InputError` for a suffix nobody writes, listing the accepted ones, and
    for an empty path.
    """
    path = check_output_path(path, flag="output")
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
    path = check_output_path(path, flag="output")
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
    it). If the block raises, the temporary file is deleted and ``path`` is untouched; an
    ``OSError`` (a full or read-only disk) is raised as an :class:`OutputError` about ``path``.
    Stale temporary files of dead processes in that folder are removed first.
    """
    path = Path(path)
    tmp = _temp_sibling(path)
    try:
        yield tmp
        os.replace(tmp, path)
    except BaseException as exc:
        # Tell the cause before the temp goes: a full disk is no longer full after that.
        error = output_error(path, exc) if isinstance(exc, OSError) else None
        with contextlib.suppress(OSError):  # a read-only disk may refuse even this
            tmp.unlink(missing_ok=True)
        if error is not None and error is not exc:
            raise error from exc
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
        self.path = check_output_path(path, flag="output")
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
        if self.path.suffix.lower() == ".gif" and self.kind == "video":
            _check_gif_fps(float(fps))
        self.fps = float(fps)
        self.count = count
        self.frames_written = 0
        self._shape: tuple[int, int] | None = None
        self._finished = False
        self._gif: _GifStream | None = None
        self._image: np.ndarray | None = None
        self._tmp: Path | None = None
        self._video: Any = None  # imageio's ffmpeg writer
        self._stage: Path | None = None
        self._made_folder: Path | None = None
        if self.kind == "sequence":
            self._folder, self._prefix, self._field, self._tail = self._sequence_layout()
            self._format = _suffix_of(self._tail)
        # Encoding (zlib, the pipe to ffmpeg, GIF quantising) releases the GIL: do it on a
        # worker thread so that the next frame renders meanwhile.
        self._threaded = self.kind != "image"
        self._queue: queue.Queue[tuple[int, np.ndarray | Yuv420Frame] | None] = queue.Queue(
            maxsize=3
        )
        self._input: str | None = None  # "rgb" or "yuv420p": what append() was given
        self._worker: threading.Thread | None = None
        self._worker_error: BaseException | None = None

    # -- public API --------------------------------------------------------------

    def append(self, rgba: np.ndarray) -> None:
        """Add the next frame: float ``(H, W, 4)``, all frames the same size."""
        self._check_open()
        data = _as_rgba(rgba)
        self._check_frame((data.shape[0], data.shape[1]), "rgb")
        self._queue_frame(data)

    def append_yuv420p(self, data: np.ndarray | bytes, size: tuple[int, int]) -> None:
        """Add the next frame of an ``.mp4`` as yuv420p bytes, as the encoder stores it.

        ``size`` is the image's (width, height); ``data`` holds the Y plane and the half-size
        U and V planes (BT.601, limited range, rows from the top) of the image padded to an
        even size by repeating its last column or row, ``w * h * 3 // 2`` bytes for the padded
        ``(w, h)``: what :class:`shaderworks.gl.yuv.Yuv420Reader` reads back. The encoder
        then converts nothing. All frames of one output come the same way, RGB or yuv420p.
        """
        self._check_open()
        if self.kind != "video" or self.path.suffix.lower() != ".mp4":
            raise ValueError(f"yuv420p frames go to an .mp4 file, not to {self.path}")
        width, height = int(size[0]), int(size[1])
        padded = (width + width % 2, height + height % 2)
        planes = np.frombuffer(data, dtype=np.uint8) if isinstance(data, bytes) else data
        planes = np.asarray(planes)
        if planes.dtype != np.uint8 or planes.size != padded[0] * padded[1] * 3 // 2:
            raise ValueError(
                f"a yuv420p frame of {width}x{height} is {padded[0] * padded[1] * 3 // 2} "
                f"bytes (uint8), got {planes.size} of {planes.dtype}"
            )
        self._check_frame((height, width), "yuv420p")
        self._queue_frame(Yuv420Frame(planes.reshape(-1), (width, height)))

    def _check_open(self) -> None:
        """Refuse a frame after :meth:`close` and one past ``count``."""
        if self._finished:
            raise ValueError(f"FrameWriter for {self.path} is already closed")
        if self.count is not None and self.frames_written >= self.count:
            raise ValueError(f"FrameWriter for {self.path} expected {self.count} frames, got more")

    def _check_frame(self, shape: tuple[int, int], kind: str) -> None:
        """Refuse a change of size, and a change between RGB and yuv420p."""
        if self._shape is None:
            self._shape = shape
        elif shape != self._shape:
            raise ValueError(
                f"frame {self.frames_written} is {shape[1]}x{shape[0]}, "
                f"earlier frames are {self._shape[1]}x{self._shape[0]}"
            )
        if self._input is None:
            self._input = kind
        elif kind != self._input:
            raise ValueError(
                f"frame {self.frames_written} of {self.path} is {kind}, earlier ones are "
                f"{self._input}: append all frames one way"
            )

    def _queue_frame(self, data: np.ndarray | Yuv420Frame) -> None:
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
        if self._gif is not None:
            self._gif.discard()
            self._gif = None
        if self._tmp is not None:
            with contextlib.suppress(OSError):  # a read-only disk may refuse even this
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
        self._image = None

    def _enqueue(self, index: int, data: np.ndarray | Yuv420Frame) -> None:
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

    def _append(self, data: np.ndarray | Yuv420Frame, index: int) -> None:
        with reporting(self.path):
            if isinstance(data, Yuv420Frame):
                self._append_mp4_yuv(data)
            else:
                self._append_kind(data, index)

    def _append_kind(self, data: np.ndarray, index: int) -> None:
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
            if self._gif is None:
                self._tmp = _temp_sibling(self.path)
                self._gif = _GifStream(self._tmp, duration=int(round(1000.0 / self.fps, -1)))
            self._gif.append(_to_uint8(data)[:, :, :3])
        else:
            self._append_mp4(data)

    def _warn_odd(self, width: int, height: int) -> None:
        """yuv420p stores colour at half resolution, so both sizes must be even."""
        pad_rows, pad_cols = height % 2, width % 2
        if (pad_rows or pad_cols) and self._video is None:
            warnings.warn(
                f"{self.path}: {width}x{height} is stored as "
                f"{width + pad_cols}x{height + pad_rows}: H.264 in yuv420p (the "
                "colour format every player reads) needs an even width and height, so the "
                "edge pixels are repeated once; render an even size to avoid it",
                UserWarning,
                stacklevel=3,
            )

    def _append_mp4_yuv(self, frame: Yuv420Frame) -> None:
        width, height = frame.size
        self._warn_odd(width, height)
        if self._video is None:
            self._tmp = _temp_sibling(self.path)
            self._video = _Yuv420Encoder(
                self._tmp, (width + width % 2, height + height % 2), self.fps
            )
        try:
            self._video.append_data(frame.data)
        except (OSError, RuntimeError, ValueError) as exc:
            raise self._ffmpeg_error(exc) from exc

    def _append_mp4(self, data: np.ndarray) -> None:
        rgb = _to_uint8(data)[:, :, :3]
        self._warn_odd(rgb.shape[1], rgb.shape[0])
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
                output_params=list(_X264_PARAMS),
            )
        try:
            self._video.append_data(np.ascontiguousarray(rgb))
        except (OSError, RuntimeError, ValueError) as exc:
            raise self._ffmpeg_error(exc) from exc

    def _ffmpeg_error(self, exc: BaseException) -> OutputError:
        """ffmpeg writes the file itself and we only see a broken pipe: tell the cause from
        the disk (read-only, full) where we can, else quote ffmpeg."""
        code = _errno_in_text(str(exc)) if not isinstance(exc, BrokenPipeError) else None
        if code is None:
            code = _disk_trouble(self.path.parent)
        if code is not None:
            return output_error(self.path, OSError(code, os.strerror(code)))
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        return OutputError(
            self.path,
            f"ffmpeg stopped writing the video ({first})",
            hint="see ffmpeg's message above; check the disk, or write a .gif or frames instead",
        )

    def _finish(self) -> Path:
        suffix = self.path.suffix.lower()
        if self.kind == "image":
            assert self._image is not None
            return write_image(self.path, self._image)
        if self.kind == "sequence":
            return self._finish_sequence()
        assert self._tmp is not None
        with reporting(self.path):
            if suffix == ".gif":
                assert self._gif is not None
                self._gif.close()
                self._gif = None
            else:
                assert self._video is not None
                video, self._video = self._video, None
                try:
                    video.close()
                except (OSError, RuntimeError, ValueError) as exc:
                    raise self._ffmpeg_error(exc) from exc
                # imageio does not look at ffmpeg's exit status: a full disk at the end
                # (the trailer) would pass unseen, so check that the file is whole.
                if not _mp4_complete(self._tmp):
                    raise self._ffmpeg_error(RuntimeError("the file it wrote is incomplete"))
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
        try:
            if not folder.is_dir():
                existed = folder.exists()
                make_folder(folder)  # says which part of the path is a file
                if not existed:
                    self._made_folder = folder  # removed again (if empty) if the render fails
            clean_stale_temps(folder)  # stages of renders killed outright
            stage = folder / _temp_name()
            stage.mkdir()  # first: a read-only or full disk is the news, if any
        except OutputError as exc:
            raise exc.at(self.path) from exc
        except OSError as exc:
            raise output_error(self.path, exc) from exc
        return stage

    def _finish_sequence(self) -> Path:
        assert self._stage is not None
        manifest = _read_manifest(self._folder)
        earlier = manifest.get(self._prefix + self._field + self._tail)
        # Checked here, once every frame is written: a full or read-only disk met while
        # writing is the first news; the user's files are untouched either way.
        self._refuse_foreign_frames(range(self.frames_written), earlier)
        with reporting(self.path):
            for index in range(self.frames_written):
                name = self._frame_name(index)
                os.replace(self._stage / name, self._folder / name)
            self._stage.rmdir()
            self._stage = None
            self._made_folder = None
            self._remove_frames_of_earlier_runs(manifest, earlier)
        return self._folder

    def _refuse_foreign_frames(self, indices: range, earlier: dict[str, int] | None) -> None:
        """Refuse to replace a frame file that the manifest does not say an earlier render
        wrote (or that changed since): it is the user's own."""
        for index in indices:
            path = self._folder / self._frame_name(index)
            written = _written_by(path, earlier, index)
            if written is False:
                raise InputError(
                    f"{path} exists and was not written by an earlier render (or was changed "
                    "since): it would be replaced",
                    hint="move or delete it, or render into another folder or pattern",
                )

    def _remove_frames_of_earlier_runs(
        self, manifest: dict[str, dict[str, int]], earlier: dict[str, int] | None
    ) -> None:
        """Delete frames of this pattern numbered past the new end that an earlier render
        wrote, as its manifest says, and that nobody changed since; record this render."""
        if earlier is not None:
            for index in range(self.frames_written, earlier["frames"]):
                path = self._folder / self._frame_name(index)
                # A file changed after that render finished is the user's now: keep it.
                if _written_by(path, earlier, index):
                    path.unlink()
        pattern = self._prefix + self._field + self._tail
        manifest[pattern] = {"frames": self.frames_written, "written_ns": time.time_ns()}
        _write_manifest(self._folder, manifest)


def _written_by(path: Path, earlier: dict[str, int] | None, index: int) -> bool | None:
    """Whether frame ``index`` at ``path`` is the unchanged work of the render the manifest
    entry ``earlier`` records; None when there is no such file."""
    try:
        info = path.lstat()
    except OSError:
        return None
    return (
        earlier is not None
        and index < earlier["frames"]
        and path.is_file()
        and info.st_mtime_ns <= earlier["written_ns"]
    )


# GIF stores each frame's delay in hundredths of a second, in 16 bits; browsers show a
# delay under 2/100 s as 1/10 s, so a GIF plays at most 50 frames per second.
GIF_MAX_FPS = 50.0
GIF_MIN_FPS = 100.0 / 65535
_GIF_MAX_DELAY_MS = 655350


def _check_gif_fps(fps: float) -> None:
    """Refuse a frame rate a GIF cannot store (or that browsers would not play as given)."""
    if fps > GIF_MAX_FPS:
        raise InputError(
            f"fps {fps:g}: a GIF plays at most {GIF_MAX_FPS:g} frames per second",
            hint="GIF delays count hundredths of a second and browsers slow delays under 2/100 s "
            f"to 1/10 s: use {GIF_MAX_FPS:g} fps or less, or write an .mp4",
        )
    if fps < GIF_MIN_FPS:
        raise InputError(
            f"fps {fps:g}: a GIF frame lasts at most 655.35 s ({GIF_MIN_FPS:.4g} frames per "
            "second)",
            hint=f"use {GIF_MIN_FPS:.4g} fps or more, or write frames (a folder) instead",
        )


def _read_manifest(folder: Path) -> dict[str, dict[str, int]]:
    """The sequences written into ``folder`` (pattern -> frames, finish time); {} if none.

    A damaged or foreign manifest counts as none: then nothing is ever removed.
    """
    try:
        data = json.loads((folder / MANIFEST_NAME).read_text(encoding="utf-8"))
        sequences = data["sequences"]
        return {
            str(pattern): {"frames": int(entry["frames"]), "written_ns": int(entry["written_ns"])}
            for pattern, entry in sequences.items()
        }
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        return {}


def _write_manifest(folder: Path, sequences: dict[str, dict[str, int]]) -> None:
    text = json.dumps(
        {
            "about": "frames written here by shaderworks; only these are ever removed",
            "version": 1,
            "sequences": sequences,
        },
        indent=1,
    )
    with atomic_path(folder / MANIFEST_NAME) as tmp:
        tmp.write_text(text + "\n", encoding="utf-8")


def _mp4_complete(path: Path) -> bool:
    """Whether an MP4's top-level boxes tile the file and include ``ftyp`` and ``moov``
    (ffmpeg writes ``moov``, the index, last: a file cut short has none)."""
    seen: set[bytes] = set()
    try:
        size = path.stat().st_size
        with open(path, "rb") as handle:
            offset = 0
            while offset < size:
                handle.seek(offset)
                header = handle.read(16)
                if len(header) < 8:
                    return False
                length, kind = int.from_bytes(header[:4], "big"), header[4:8]
                if length == 1 and len(header) == 16:  # a 64-bit size follows
                    length = int.from_bytes(header[8:16], "big")
                elif length == 0:  # the box runs to the end of the file
                    length = size - offset
                if length < 8:
                    return False
                seen.add(kind)
                offset += length
    except OSError:
        return False
    return offset == size and {b"ftyp", b"moov"} <= seen


def _disk_trouble(folder: Path) -> int | None:
    """EROFS or ENOSPC if the disk holding ``folder`` is read-only or (almost) full."""
    try:
        info = os.statvfs(folder)
    except OSError:
        return None
    if info.f_flag & os.ST_RDONLY:
        return errno.EROFS
    if info.f_bavail * info.f_frsize < 1 << 20:
        return errno.ENOSPC
    return None


# ultrafast: many times the speed of x264's default preset, for renders whose smooth frames
# compress well anyway; CRF 18 keeps them visually lossless.
_X264_PARAMS = ("-crf", "18", "-preset", "ultrafast")


@dataclass(frozen=True)
class Yuv420Frame:
    """One frame of yuv420p bytes (see :meth:`FrameWriter.append_yuv420p`) and the
    (width, height) of the image it shows."""

    data: np.ndarray
    size: tuple[int, int]


class _Yuv420Encoder:
    """ffmpeg fed yuv420p bytes (imageio-ffmpeg's ``write_frames``): the same encoder
    settings as the RGB path, with no colour conversion or flip left to do."""

    def __init__(self, path: Path, size: tuple[int, int], fps: float) -> None:
        import imageio_ffmpeg  # type: ignore[import-untyped]

        self._frames = imageio_ffmpeg.write_frames(
            str(path),
            size,
            pix_fmt_in="yuv420p",
            pix_fmt_out="yuv420p",
            fps=fps,
            codec="libx264",
            quality=None,
            macro_block_size=1,
            ffmpeg_log_level="error",
            output_params=list(_X264_PARAMS),
        )
        self._frames.send(None)  # starts ffmpeg

    def append_data(self, data: np.ndarray) -> None:
        self._frames.send(data)

    def close(self) -> None:
        self._frames.close()


class _GifStream:
    """A looping GIF written frame by frame, holding at most two frames in memory.

    Like Pillow's own ``save_all`` (which keeps every frame until the end), each frame
    gets an adaptive palette, only the rectangle that changed since the previous frame is
    stored, and identical consecutive frames merge into one longer frame; here the frame
    waits only until the next one shows whether it lasts longer.
    """

    def __init__(self, path: Path, *, duration: int) -> None:
        self.path = path
        self.duration = duration
        self._file = open(path, "wb")  # noqa: SIM115 - closed by close() or discard()
        self._shown: np.ndarray | None = None  # the colours the viewer shows now
        self._pending: tuple[Image.Image, tuple[int, int], int] | None = None
        self._first = True

    def append(self, rgb: np.ndarray) -> None:
        from PIL import GifImagePlugin

        frame = Image.fromarray(np.ascontiguousarray(rgb)).convert(
            "P", palette=Image.Palette.ADAPTIVE
        )
        shown = np.asarray(frame.convert("RGB"))
        if self._shown is None:
            header, _ = GifImagePlugin.getheader(frame, info={"loop": 0})
            self._file.write(b"".join(header))
            self._pending = (frame, (0, 0), self.duration)
            self._shown = shown
            return
        changed = np.any(shown != self._shown, axis=2)
        if not changed.any():  # the same picture: the pending frame lasts longer
            assert self._pending is not None
            image, offset, duration = self._pending
            if duration + self.duration <= _GIF_MAX_DELAY_MS:
                self._pending = (image, offset, duration + self.duration)
                return
            # past the 16-bit delay: go on with a one-pixel frame that changes nothing
            self._flush()
            self._pending = (frame.crop((0, 0, 1, 1)), (0, 0), self.duration)
            return
        self._flush()
        rows, cols = np.flatnonzero(changed.any(axis=1)), np.flatnonzero(changed.any(axis=0))
        box = (int(cols[0]), int(rows[0]), int(cols[-1]) + 1, int(rows[-1]) + 1)
        # The viewer keeps what lies outside the box (no disposal), so the canvas becomes
        # exactly this frame's quantised colours.
        self._pending = (frame.crop(box), box[:2], self.duration)
        self._shown = shown

    def _flush(self) -> None:
        from PIL import GifImagePlugin

        if self._pending is None:
            return
        image, offset, duration = self._pending
        params: dict[str, Any] = {"duration": duration}
        if not self._first:
            params["include_color_table"] = True  # each frame has its own palette
        self._file.write(b"".join(GifImagePlugin.getdata(image, offset, **params)))
        self._first = False
        self._pending = None

    def close(self) -> None:
        """Write the last frame and the trailer; the file is complete."""
        self._flush()
        self._file.write(b";")
        self._file.close()

    def discard(self) -> None:
        with contextlib.suppress(OSError):
            self._file.close()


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


def _make_parent(path: Path, *, report: Path | None = None) -> None:
    """Create the output's folder, or say clearly why it cannot be made (about ``report``,
    by default ``path``)."""
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except (FileExistsError, NotADirectoryError):
        blocker = next((p for p in [path.parent, *path.parent.parents] if p.is_file()), path.parent)
        raise OutputError(
            report or path,
            f"{blocker} is a file, not a folder",
            hint="choose an output path whose folders are folders",
            errno_=errno.ENOTDIR,
        ) from None
    except OSError as exc:
        raise output_error(report or path, exc) from exc


def _temp_name(stem: str = "") -> str:
    """A fresh hidden temporary name; ``stem`` (a file name) keeps the suffix at the end."""
    name = f"{TEMP_PREFIX}{os.getpid()}-{_HOST}-{secrets.token_hex(4)}"
    return f"{name}.{stem}" if stem else name


def _temp_sibling(path: Path) -> Path:
    """Create an empty, exclusive temporary file in ``path``'s folder and return it."""
    _make_parent(path)
    clean_stale_temps(path.parent)
    for _ in range(100):
        tmp = path.with_name(_temp_name(path.name))
        try:
            # O_EXCL: never clobber anything; 0o666 lets the umask decide permissions
            # (tempfile.mkstemp would leave the final file readable by its owner only).
            fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
        except FileExistsError:
            continue
        except OSError as exc:
            raise output_error(path, exc) from exc
        os.close(fd)
        return tmp
    raise OutputError(path, "no free temporary name next to it", hint=_DEFAULT_HINT)


# Folders already cleaned by this process: stale temps come from processes that died
# before, so one look per folder is enough (and a loop of writes stays O(n)).
_CLEANED: set[str] = set()


def clean_stale_temps(folder: str | Path) -> list[Path]:
    """Remove the temporary files and folders in ``folder`` left by dead processes.

    A temp's name records the PID and host of its writer. It is stale when that process
    has ended, or when the PID now belongs to a process started after the temp was last
    written (the PID was reused). Temps of other hosts and of live writers are kept.
    Returns what was removed; failures to remove are ignored (the next run tries again).
    """
    folder = Path(folder)
    key = str(folder.absolute())
    if key in _CLEANED:
        return []
    if len(_CLEANED) > 4096:
        _CLEANED.clear()
    _CLEANED.add(key)
    removed: list[Path] = []
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return removed
    for entry in entries:
        match = _STALE_NAME.fullmatch(entry.name)
        if match is None or match.group(2) != _HOST:
            continue
        pid = int(match.group(1))
        try:
            made = entry.stat(follow_symlinks=False).st_mtime
        except OSError:
            continue
        if pid == os.getpid() or _process_alive(pid, since=made):
            continue
        path = Path(entry.path)
        with contextlib.suppress(OSError):
            if entry.is_dir(follow_symlinks=False):
                shutil.rmtree(path)
            else:
                path.unlink()
            removed.append(path)
    return removed


def _process_alive(pid: int, *, since: float) -> bool:
    """Whether process ``pid`` runs and could have written something at time ``since``."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True  # another user's process: alive
    proc = Path(f"/proc/{pid}")
    try:
        stat = (proc / "stat").read_text()
        started = proc.stat().st_ctime
    except OSError:
        return True  # no /proc: trust the signal
    if stat[stat.rfind(")") + 2 : stat.rfind(")") + 3] in ("Z", "X"):
        return False  # a zombie: it has exited, only its parent has not reaped it yet
    # 1 s of slack: the /proc time and file times have different resolutions.
    return started <= since + 1.0


def make_folder(folder: str | Path) -> Path:
    """Create ``folder`` (and its parents) for output, or raise an :class:`OutputError`."""
    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise OutputError(
            folder,
            f"{folder} is a file, not a folder",
            hint="name a new folder, or remove that file",
            errno_=errno.ENOTDIR,
        )
    _make_parent(folder / "x", report=folder)
    return folder


@contextlib.contextmanager
def staged_folder(folder: str | Path) -> Iterator[Path]:
    """Build a folder of outputs all or nothing: yield a hidden staging folder inside
    ``folder``; when the block succeeds its files are moved into ``folder`` (replacing files
    of the same names, keeping every other file there), else it is deleted, and so is
    ``folder`` if this call created it and it is empty. Failures to write are reported
    with the final names, not the staging ones."""
    folder = Path(folder)
    created = not folder.exists()
    make_folder(folder)
    clean_stale_temps(folder)
    stage = folder / _temp_name()
    try:
        with reporting(folder):
            stage.mkdir()
        yield stage
        with reporting(folder):
            _merge_into(stage, folder)
            stage.rmdir()
    except BaseException as exc:
        with contextlib.suppress(OSError):
            shutil.rmtree(stage)
        if created:
            with contextlib.suppress(OSError):
                folder.rmdir()
        if isinstance(exc, OSError):
            raise _unstaged(exc, stage, folder) from exc
        raise


def _unstaged(exc: OSError, stage: Path, folder: Path) -> OutputError:
    """The error of writing into ``stage``, told with the final names below ``folder``."""
    if not isinstance(exc, OutputError):
        exc = output_error(exc.filename if isinstance(exc.filename, str) else folder, exc)
    try:
        return exc.at(folder / exc.path.relative_to(stage))
    except ValueError:  # not about a staged file
        return exc


def _merge_into(stage: Path, folder: Path) -> None:
    """Move every file below ``stage`` to the same place below ``folder``."""
    for entry in sorted(stage.iterdir()):
        target = folder / entry.name
        if entry.is_dir() and not entry.is_symlink():
            if not target.exists():
                os.replace(entry, target)
                continue
            if not target.is_dir():
                raise OutputError(
                    target, "it is a file, but a folder belongs there", hint=_DEFAULT_HINT
                )
            _merge_into(entry, target)
            entry.rmdir()
        else:
            if target.is_dir():
                raise OutputError(target, "it is a folder", hint=_HINTS[errno.EISDIR])
            os.replace(entry, target)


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
        try:
            OpenEXR.File(header, {"RGBA": rgba}).write(str(target))
        except RuntimeError as exc:  # OpenEXR reports a full disk as a RuntimeError
            code = _errno_in_text(str(exc))
            if code is None:
                raise OSError(f"OpenEXR: {exc}") from exc
            raise OSError(code, os.strerror(code), str(target)) from exc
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
