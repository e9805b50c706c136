"""Reading images that shaders sample as textures.

Every loader returns ``float32`` data with row 0 at the **top** of the picture (the
order image files store rows in). OpenGL's texture origin is the bottom-left corner,
so whoever uploads the data decides whether to flip; nothing here does.

Values are linear numbers, not colour managed: 8-bit files are divided by 255, 16-bit
greyscale files by 65535, EXR and ``.npy`` data are passed through unchanged.

Formats:

* PNG, JPEG, BMP, TGA, TIFF, WebP, GIF (first frame): Pillow.
* EXR: the OpenEXR package; the first part, channels R, G, B, A (or Y, or one
  channel of any name).
* ``.npy``: numeric arrays of shape (H, W) or (H, W, C); integers are converted to
  float without scaling.

Greyscale pictures (Pillow modes ``L``, ``LA``, ``I;16``, ``F``, ``1``; EXR channel ``Y``)
come back as RGB (or RGBA) with the grey copied to R, G and B, so a shader sees them as
every image viewer shows them and not as red. ``.npy`` data and single EXR channels of
other names stay one channel: they are data, not pictures.

Compressed pictures (Pillow formats and EXR) larger than :func:`max_image_pixels` are
refused before they are decoded (a small file can declare a picture of gigabytes, a
"decompression bomb"). The limit is Pillow's own default, 89,478,485 pixels; the
environment variable ``SHADERWORKS_MAX_IMAGE_PIXELS`` raises it (a number of pixels, or
``none`` for no limit).
"""

from __future__ import annotations

import os
import stat
import threading
from pathlib import Path

import numpy as np
from PIL import Image, UnidentifiedImageError

from shaderworks.errors import InputError
from shaderworks.filekinds import file_kind

PILLOW_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp", ".tga", ".tif", ".tiff", ".webp", ".gif")
TEXTURE_SUFFIXES = (*PILLOW_SUFFIXES, ".exr", ".npy")

# EXR channel names in the order a texture wants them.
_EXR_CHANNEL_ORDERS = (("R", "G", "B", "A"), ("R", "G", "B"), ("Y", "A"), ("Y",))

MAX_IMAGE_PIXELS_ENV = "SHADERWORKS_MAX_IMAGE_PIXELS"
#: Pillow's own default limit (1 GiB of 24-bit pixels, a third of it): the default here too.
DEFAULT_MAX_IMAGE_PIXELS = 89_478_485

# Pillow's bomb check reads a module global; we replace it by our own check of the declared
# size and switch Pillow's off while we decode, so one lock keeps threads from interleaving.
_PILLOW_LIMIT_LOCK = threading.Lock()


def max_image_pixels() -> int | None:
    """The largest picture (width x height) a compressed image file may declare, or None.

    Read from ``SHADERWORKS_MAX_IMAGE_PIXELS`` each call (default
    :data:`DEFAULT_MAX_IMAGE_PIXELS`); ``none`` or ``0`` there means no limit.
    """
    raw = os.environ.get(MAX_IMAGE_PIXELS_ENV, "").strip()
    if not raw:
        return DEFAULT_MAX_IMAGE_PIXELS
    if raw.lower() in ("none", "0", "off", "unlimited"):
        return None
    try:
        value = int(raw.replace("_", ""))
    except ValueError:
        value = -1
    if value < 0:
        raise InputError(
            f"{MAX_IMAGE_PIXELS_ENV}={raw!r} is not a number of pixels",
            place=MAX_IMAGE_PIXELS_ENV,
            hint=f"e.g. {MAX_IMAGE_PIXELS_ENV}=400000000, or none for no limit",
        )
    return value


def check_image_pixels(width: int, height: int, path: Path) -> None:
    """Refuse a picture whose declared size is over :func:`max_image_pixels`."""
    limit = max_image_pixels()
    pixels = int(width) * int(height)
    if limit is not None and pixels > limit:
        raise InputError(
            f"the image is {width}x{height} = {pixels:,} pixels, more than the limit of "
            f"{limit:,} pixels (a file this size may be a decompression bomb)",
            place=str(path),
            hint=f"if you trust the file, raise the limit: {MAX_IMAGE_PIXELS_ENV}={pixels} "
            f"(or none for no limit); or scale the image down",
        )


def load_texture_image(path: str | Path) -> np.ndarray:
    """Load a 2D image as float32 ``(H, W, C)``, row 0 at the top, ``C`` in 1..4.

    Raises :class:`InputError` for a missing file, an unknown suffix or a file that
    cannot be decoded.
    """
    path = _existing_file(path)
    suffix = path.suffix.lower()
    if suffix == ".exr":
        data = read_exr(path)
    elif suffix == ".npy":
        data = _load_npy(path)
        if data.ndim == 2:
            data = data[:, :, None]
        if data.ndim != 3:
            raise InputError(
                f"expected an array of shape (H, W) or (H, W, C) for a 2D texture, "
                f"got shape {data.shape}",
                place=str(path),
                hint="save the array with np.save(path, image) where image is H x W x C",
            )
    elif suffix in PILLOW_SUFFIXES:
        data = _read_pillow(path)
    else:
        raise InputError(
            f"unknown image suffix {path.suffix!r}",
            place=str(path),
            hint="accepted: " + ", ".join(TEXTURE_SUFFIXES),
        )
    _check_channels(data, path)
    return np.ascontiguousarray(data, dtype=np.float32)


def load_texture_volume(path: str | Path) -> np.ndarray:
    """Load a 3D texture from ``.npy`` as float32 ``(D, H, W, C)``, ``C`` in 1..4.

    A ``(D, H, W)`` array is read as one channel. Slice 0 is the first depth layer,
    row 0 of each slice is its top row.
    """
    path = _existing_file(path)
    if path.suffix.lower() != ".npy":
        raise InputError(
            f"a 3D texture must be a .npy file of shape (D, H, W, C), not {path.suffix!r}",
            place=str(path),
            hint="stack the slices with numpy and save them with np.save",
        )
    data = _load_npy(path)
    if data.ndim == 3:
        data = data[..., None]
    if data.ndim != 4:
        raise InputError(
            f"expected an array of shape (D, H, W) or (D, H, W, C) for a 3D texture, "
            f"got shape {data.shape}",
            place=str(path),
        )
    _check_channels(data, path)
    return np.ascontiguousarray(data, dtype=np.float32)


def load_cube_faces(path: str | Path) -> np.ndarray:
    """Load six cube-map faces from ``.npy`` as float32 ``(6, S, S, C)``, ``C`` in 1..4.

    The faces are in GL order +x, -x, +y, -y, +z, -z, row 0 at the top of each.
    """
    path = _existing_file(path)
    if path.suffix.lower() != ".npy":
        raise InputError(
            f"six cube faces come in a .npy file of shape (6, S, S, C), not {path.suffix!r}",
            place=str(path),
        )
    data = _load_npy(path)
    if data.ndim == 3:
        data = data[..., None]
    if data.ndim != 4 or data.shape[0] != 6 or data.shape[1] != data.shape[2]:
        raise InputError(
            f"a cube map from .npy needs shape (6, S, S) or (6, S, S, C), got {data.shape}",
            place=str(path),
            hint="stack the square faces in GL order +x, -x, +y, -y, +z, -z; or give a "
            "panorama image (twice as wide as tall)",
        )
    _check_channels(data, path)
    return np.ascontiguousarray(data, dtype=np.float32)


def read_exr(path: str | Path) -> np.ndarray:
    """Read the first part of an EXR file as float32 ``(H, W, C)``.

    A ``Y`` (luminance) picture comes back as RGB (``Y``, ``A``: RGBA), grey in all three.
    """
    import OpenEXR

    path = _existing_file(path)
    try:
        # the header first: a compressed file may declare far more pixels than it holds
        window = OpenEXR.File(str(path), header_only=True).header().get("dataWindow")
        if window is not None:
            (x0, y0), (x1, y1) = window
            width, height = int(x1) - int(x0) + 1, int(y1) - int(y0) + 1
        else:
            width = height = 0
    except Exception as exc:  # OpenEXR raises bare RuntimeError for every failure
        raise InputError(
            f"cannot read as EXR: {exc}",
            place=str(path),
            hint="check that the file is a complete OpenEXR image",
        ) from exc
    check_image_pixels(width, height, path)
    try:
        exr = OpenEXR.File(str(path), separate_channels=True)
        channels = {name: ch.pixels for name, ch in exr.channels().items()}
    except Exception as exc:  # OpenEXR raises bare RuntimeError for every failure
        raise InputError(
            f"cannot read as EXR: {exc}",
            place=str(path),
            hint="check that the file is a complete OpenEXR image",
        ) from exc
    for order in _EXR_CHANNEL_ORDERS:
        if all(name in channels for name in order):
            names: tuple[str, ...] = order
            break
    else:
        if len(channels) != 1:
            raise InputError(
                "cannot tell which EXR channels are colour: found " + ", ".join(sorted(channels)),
                place=str(path),
                hint="save the texture with channels R, G, B (and A), or Y, or a single channel",
            )
        names = tuple(channels)
    if names[0] == "Y":  # luminance: grey in R, G and B, as a viewer shows it
        names = ("Y", "Y", "Y", *names[1:])
    return np.stack([np.asarray(channels[n], dtype=np.float32) for n in names], axis=-1)


def _existing_file(path: str | Path) -> Path:
    path = Path(path)
    try:
        mode = os.stat(path).st_mode
    except FileNotFoundError:
        raise InputError(
            "file not found", place=str(path), hint="check the path and spelling"
        ) from None
    except OSError as exc:
        raise InputError(f"cannot read: {exc.strerror}", place=str(path)) from None
    if stat.S_ISDIR(mode):
        raise InputError(
            "is a folder, not an image file", place=str(path), hint="name an image file in it"
        )
    if not stat.S_ISREG(mode):
        # a FIFO or device would block or never end: never open one
        raise InputError(
            f"is not a regular file ({file_kind(mode)})",
            place=str(path),
            hint="name an image file on disk",
        )
    return path


def _load_npy(path: Path) -> np.ndarray:
    try:
        # allow_pickle=False: a texture file must never run code when loaded.
        data = np.load(path, allow_pickle=False)
    except Exception as exc:
        raise InputError(
            f"cannot read as a NumPy .npy file: {exc}",
            place=str(path),
            hint="write it with np.save(path, array)",
        ) from exc
    if not isinstance(data, np.ndarray) or not (
        np.issubdtype(data.dtype, np.number) or data.dtype == np.bool_
    ):
        raise InputError(
            f"expected a numeric array, got dtype {getattr(data, 'dtype', type(data))}",
            place=str(path),
        )
    return data.astype(np.float32, copy=False)


def _read_pillow(path: Path) -> np.ndarray:
    try:
        with _PILLOW_LIMIT_LOCK:
            previous = Image.MAX_IMAGE_PIXELS
            Image.MAX_IMAGE_PIXELS = None  # our own check below, with our own limit
            try:
                with Image.open(path) as im:  # reads the header only
                    check_image_pixels(im.width, im.height, path)
                    im.load()
                    return _pillow_to_float(im)
            finally:
                Image.MAX_IMAGE_PIXELS = previous
    except (UnidentifiedImageError, OSError, ValueError, SyntaxError) as exc:
        # SyntaxError: some Pillow plugins report a malformed header that way
        raise InputError(
            f"cannot read as an image: {exc}",
            place=str(path),
            hint="check that the file is complete and really is a " + path.suffix.lstrip("."),
        ) from exc
    except MemoryError:
        raise InputError(
            "not enough memory to decode the image", place=str(path), hint="scale it down"
        ) from None


def _pillow_to_float(im: Image.Image) -> np.ndarray:
    """Convert a Pillow image to float32 (H, W, 3 or 4) in 0..1 (or raw for mode F).

    Grey (with or without alpha) is copied to R, G and B: uploaded as one channel, GL
    would show it as red (L, 0, 0, 1).
    """
    mode = im.mode
    if mode == "F":
        return _grey_to_rgb(np.asarray(im, dtype=np.float32)[:, :, None])
    if mode in ("I", "I;16", "I;16B", "I;16L", "I;16N"):
        # 16-bit greyscale PNGs open as I;16 (or I); scale them like 8-bit ones.
        return _grey_to_rgb((np.asarray(im, dtype=np.float32) / 65535.0)[:, :, None])
    if mode == "P":
        im = im.convert("RGBA" if "transparency" in im.info else "RGB")
    elif mode == "1":
        im = im.convert("L")
    elif mode == "PA":
        im = im.convert("RGBA")
    elif mode not in ("L", "LA", "RGB", "RGBA"):
        im = im.convert("RGB")  # CMYK, YCbCr, HSV, ...
    data = np.asarray(im, dtype=np.float32) / 255.0
    return _grey_to_rgb(data[:, :, None] if data.ndim == 2 else data)


def _grey_to_rgb(data: np.ndarray) -> np.ndarray:
    """(H, W, 1) grey -> RGB, (H, W, 2) grey + alpha -> RGBA; more channels unchanged."""
    channels = data.shape[2]
    if channels == 1:
        return np.repeat(data, 3, axis=2)
    if channels == 2:
        return np.concatenate([np.repeat(data[:, :, :1], 3, axis=2), data[:, :, 1:]], axis=2)
    return data


def _check_channels(data: np.ndarray, path: Path) -> None:
    channels = data.shape[-1]
    if not 1 <= channels <= 4:
        raise InputError(
            f"a texture has 1 to 4 channels, this one has {channels} (shape {data.shape})",
            place=str(path),
        )
    if 0 in data.shape:
        raise InputError(f"the image is empty (shape {data.shape})", place=str(path))
