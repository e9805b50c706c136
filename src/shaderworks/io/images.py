"""Reading images that shaders sample as textures.

Every loader returns ``float32`` data with row 0 at the **top** of the picture (the
order image files store rows in). OpenGL's texture origin is the bottom-left corner,
so whoever uploads the data decides whether to flip; nothing here does.

Values are the file's numbers, not colour managed: 8-bit files are divided by 255, 16-bit
files by 65535, Radiance HDR, EXR and ``.npy`` data are passed through unchanged. An sRGB
picture is therefore sampled with its sRGB-encoded values (what Shadertoy, glslViewer and
a plain ``glTexImage2D`` of the bytes give); a shader that lights in linear space decodes
them itself (``pow(c, vec3(2.2))``).

Formats:

* PNG, JPEG, BMP, TGA, TIFF, WebP, GIF (first frame): Pillow, turned upright by an EXIF
  orientation tag (a phone's photo) as image viewers show it. 16-bit RGB, RGBA and
  grey-alpha PNGs, which Pillow cuts to 8 bits, are decoded here at full precision
  (:func:`read_png16`; Pillow still undoes the scanline filters).
* Radiance HDR (``.hdr``, RGBE, flat or run-length encoded): :func:`read_radiance_hdr`.
* EXR: the OpenEXR package; the first part, channels R, G, B, A (or Y, or one
  channel of any name).
* ``.npy``: numeric arrays of shape (H, W) or (H, W, C); integers are converted to
  float without scaling.
* A folder of six cube-map faces (:func:`load_cube_folder`), for ``samplerCube`` uniforms.

Greyscale pictures (Pillow modes ``L``, ``LA``, ``I;16``, ``F``, ``1``; EXR channel ``Y``)
come back as RGB (or RGBA) with the grey copied to R, G and B, so a shader samples
(g, g, g, 1) (grey-alpha: (g, g, g, a)) as GL's old luminance formats, glslViewer and
Shadertoy show it, and not (g, 0, 0, 1) as a one-channel GL texture would. Palette
pictures (``P``) become RGB, or RGBA when they have a transparent entry; grey and RGB
pictures with a PNG colour key (``tRNS``) get alpha 0 at that grey or colour. ``.npy`` data
and single EXR channels of other names stay one channel: they are data, not pictures.

Compressed pictures (Pillow formats and EXR) larger than :func:`max_image_pixels` are
refused before they are decoded (a small file can declare a picture of gigabytes, a
"decompression bomb"). The limit is Pillow's own default, 89,478,485 pixels; the
environment variable ``SHADERWORKS_MAX_IMAGE_PIXELS`` raises it (a number of pixels, or
``none`` for no limit).
"""

from __future__ import annotations

import os
import re
import stat
import struct
import threading
import warnings
import zlib
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from PIL import Image, ImageOps, UnidentifiedImageError

from shaderworks.errors import InputError
from shaderworks.filekinds import file_kind

PILLOW_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp", ".tga", ".tif", ".tiff", ".webp", ".gif")
TEXTURE_SUFFIXES = (*PILLOW_SUFFIXES, ".hdr", ".exr", ".npy")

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
    elif suffix == ".hdr":
        data = read_radiance_hdr(path)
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


# How folders of six cube faces name them, each in GL order +x, -x, +y, -y, +z, -z.
# px/nx: three.js, Babylon.js and Filament's cmgen; posx/negx (pos_x, pos-x): Humus's cube
# maps and their copies; positive_x: the GL enum's words (GL_TEXTURE_CUBE_MAP_POSITIVE_X);
# xpos/xneg; right/left/top/bottom/front/back: LearnOpenGL's skybox (front = +z); up/down:
# Unity's six-sided skybox; +x/-x: this project's own face names.
CUBE_FACE_NAMINGS: tuple[tuple[str, ...], ...] = (
    ("px", "nx", "py", "ny", "pz", "nz"),
    ("posx", "negx", "posy", "negy", "posz", "negz"),
    ("pos_x", "neg_x", "pos_y", "neg_y", "pos_z", "neg_z"),
    ("positive_x", "negative_x", "positive_y", "negative_y", "positive_z", "negative_z"),
    ("xpos", "xneg", "ypos", "yneg", "zpos", "zneg"),
    ("right", "left", "top", "bottom", "front", "back"),
    ("right", "left", "up", "down", "front", "back"),
    ("+x", "-x", "+y", "-y", "+z", "-z"),
)
_FACE_SEPARATORS = "_-. "


def _face_of(stem: str, word: str) -> bool:
    """True when a file stem names the face ``word``: ``px``, ``sky_px``, ``Sky-PX``; a
    ``_`` inside ``word`` also matches ``-``, ``.``, a space (``pos-x`` for ``pos_x``)."""
    stem = stem.lower()
    for spelling in {word.replace("_", sep) for sep in _FACE_SEPARATORS}:
        if stem == spelling or any(stem.endswith(sep + spelling) for sep in _FACE_SEPARATORS):
            return True
    return False


def find_cube_faces(folder: str | Path) -> list[Path]:
    """The six face files of a cube-map folder, in GL order +x, -x, +y, -y, +z, -z.

    Accepts the namings of :data:`CUBE_FACE_NAMINGS` (case-insensitive, with or without a
    common prefix such as ``sky_``), in any image format :func:`load_texture_image` reads.
    Raises :class:`InputError` when no naming has all six faces, or a face has two files.
    """
    folder = Path(folder)
    try:
        files = sorted(
            f for f in folder.iterdir() if f.suffix.lower() in TEXTURE_SUFFIXES and f.is_file()
        )
    except OSError as exc:
        raise InputError(f"cannot list the folder: {exc.strerror}", place=str(folder)) from None
    best: tuple[int, tuple[str, ...]] = (-1, CUBE_FACE_NAMINGS[0])
    for naming in CUBE_FACE_NAMINGS:
        matches = [[f for f in files if _face_of(f.stem, word)] for word in naming]
        for word, found in zip(naming, matches, strict=True):
            if len(found) > 1:
                raise InputError(
                    f"two files name the cube face {word!r}: " + ", ".join(f.name for f in found),
                    place=str(folder),
                    hint="keep one file per face in the folder",
                )
        if all(matches):
            return [found[0] for found in matches]
        count = sum(1 for found in matches if found)
        if count > best[0]:
            best = (count, naming)
    count, naming = best
    missing = [w for w in naming if not any(_face_of(f.stem, w) for f in files)]
    namings = "; ".join("/".join(n) for n in CUBE_FACE_NAMINGS)
    shown = ", ".join(f.name for f in files[:8]) + (", ..." if len(files) > 8 else "")
    raise InputError(
        "the folder does not hold six cube-map faces"
        + (f": faces {', '.join(missing)} are missing" if count > 0 else "")
        + (f" (image files found: {shown})" if files else " (no image files in it)"),
        place=str(folder),
        hint=f"name the faces (in GL order +x, -x, +y, -y, +z, -z) one of: {namings}; "
        "e.g. px.png, nx.png, py.png, ny.png, pz.png, nz.png",
    )


def load_cube_folder(folder: str | Path) -> list[np.ndarray]:
    """The six faces of a cube-map folder (:func:`find_cube_faces`) as float32 arrays.

    Each is ``(S, S, C)`` with row 0 at the top of the face as seen from inside the cube
    (how cube-map faces are drawn and stored: uploaded as they are, not flipped).
    """
    faces = find_cube_faces(folder)
    arrays = [load_texture_image(face) for face in faces]
    first = arrays[0].shape
    for face, array in zip(faces, arrays, strict=True):
        if array.shape[0] != array.shape[1] or array.shape[:2] != first[:2]:
            raise InputError(
                f"cube faces must be square and all of one size: {faces[0].name} is "
                f"{first[1]}x{first[0]}, {face.name} is {array.shape[1]}x{array.shape[0]}",
                place=str(face),
                hint="give six square images of the same size",
            )
    channels = max(a.shape[2] for a in arrays)
    return [_pad_channels(a, channels) for a in arrays]


def _pad_channels(data: np.ndarray, channels: int) -> np.ndarray:
    """Grow an (H, W, C) array to ``channels`` (RGB -> RGBA with alpha 1) for mixed faces."""
    if data.shape[2] >= channels:
        return data
    if data.shape[2] == 3 and channels == 4:
        return np.concatenate([data, np.ones_like(data[:, :, :1])], axis=2)
    pad = np.zeros((*data.shape[:2], channels - data.shape[2]), dtype=data.dtype)
    return np.concatenate([data, pad], axis=2)


_HDR_RESOLUTION = re.compile(rb"([-+])([XY]) (\d+) ([-+])([XY]) (\d+)")


def read_radiance_hdr(path: str | Path) -> np.ndarray:
    """Read a Radiance ``.hdr`` (RGBE) picture as float32 ``(H, W, 3)``, row 0 at the top.

    Flat and run-length encoded scanlines; every orientation of the resolution line
    (``-Y H +X W`` is the usual one). A texel is ``mantissa * 2**(exponent - 136)`` (as
    stb_image and most loaders decode it); the header's ``EXPOSURE`` is not applied.
    XYZE files and the old (pre-1991) run-length encoding are refused.
    """
    path = _existing_file(path)
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise InputError(f"cannot read: {exc.strerror}", place=str(path)) from None

    def bad(what: str) -> InputError:
        return InputError(
            f"cannot read as a Radiance HDR file: {what}",
            place=str(path),
            hint="check that the file is a complete .hdr (RGBE) picture",
        )

    if not raw.startswith((b"#?RADIANCE", b"#?RGBE")):
        raise bad("it does not start with #?RADIANCE")
    end = raw.find(b"\n\n")
    if end < 0:
        raise bad("no blank line ends the header")
    header = raw[:end].split(b"\n")
    for entry in header:
        if entry.startswith(b"FORMAT=") and entry.strip() != b"FORMAT=32-bit_rle_rgbe":
            raise bad(f"{entry.decode('ascii', 'replace')} is not RGBE")
    eol = raw.find(b"\n", end + 2)
    match = _HDR_RESOLUTION.fullmatch(raw[end + 2 : eol].strip()) if eol > 0 else None
    if match is None or match.group(2) == match.group(5):
        raise bad("no resolution line such as -Y 512 +X 1024")
    sign1, axis1, n1, sign2, _axis2, n2 = match.groups()
    lines, length = int(n1), int(n2)  # `lines` scanlines of `length` pixels
    check_image_pixels(length if axis1 == b"Y" else lines, lines if axis1 == b"Y" else length, path)
    data = raw[eol + 1 :]
    rgbe = np.empty((lines, length, 4), dtype=np.uint8)
    offset = 0
    for line in range(lines):
        head = bytes(data[offset : offset + 4])
        if 8 <= length < 32768 and len(head) == 4 and head[0] == 2 and head[1] == 2:
            if (head[2] << 8 | head[3]) != length:
                raise bad(f"scanline {line} says it has {head[2] << 8 | head[3]} pixels")
            offset = _hdr_rle_scanline(data, offset + 4, rgbe[line], bad)
        else:
            if len(data) < offset + length * 4:
                raise bad(f"the file ends in scanline {line} of {lines}")
            rgbe[line] = np.frombuffer(data, np.uint8, length * 4, offset).reshape(length, 4)
            offset += length * 4
    exponent = rgbe[:, :, 3:].astype(np.int32)
    scale = np.where(exponent > 0, np.ldexp(1.0, exponent - 136), 0.0)
    picture = (rgbe[:, :, :3] * scale).astype(np.float32)
    if axis1 == b"X":  # scanlines are columns
        picture = picture.transpose(1, 0, 2)
        sign_y, sign_x = sign2, sign1
    else:
        sign_y, sign_x = sign1, sign2
    if sign_y == b"+":  # +Y: bottom row first
        picture = picture[::-1]
    if sign_x == b"-":
        picture = picture[:, ::-1]
    return np.ascontiguousarray(picture)


def _hdr_rle_scanline(
    data: bytes, offset: int, out: np.ndarray, bad: Callable[[str], InputError]
) -> int:
    """Decode one run-length encoded RGBE scanline (four runs of channels) into ``out``.

    Gathered in a bytearray (cheaper per run than NumPy slices), copied once at the end.
    """
    length = out.shape[0]
    size = len(data)
    planes = bytearray()
    for _channel in range(4):
        end = len(planes) + length
        while len(planes) < end:
            if offset >= size:
                raise bad("the file ends inside a scanline")
            count = data[offset]
            if count > 128:  # a run of one value
                count -= 128
                if len(planes) + count > end or offset + 1 >= size:
                    raise bad("a run goes past the end of its scanline")
                planes += data[offset + 1 : offset + 2] * count
                offset += 2
            else:  # `count` literal values
                if count == 0 or len(planes) + count > end or offset + 1 + count > size:
                    raise bad("a run goes past the end of its scanline")
                planes += data[offset + 1 : offset + 1 + count]
                offset += 1 + count
    out[:] = np.frombuffer(planes, np.uint8).reshape(4, length).T
    return offset


# PNG raw modes of Pillow's 16-bit colour pictures (it would cut them to 8 bits) and the
# bytes per pixel of each.
_PNG16_RAWMODES = {"RGB;16B": 6, "RGBA;16B": 8, "LA;16B": 4}


def read_png16(path: Path, channels: int) -> np.ndarray:
    """The pixels of a non-interlaced 16-bit PNG with ``channels`` colour channels (2, 3
    or 4), as float32 in 0..1, at full precision.

    The scanline filters work byte by byte on the byte ``bpp`` places back, so each of the
    ``bpp`` byte lanes of a pixel is an 8-bit grey picture with the same filters: Pillow
    unfilters the lanes (as one picture), and they are put back together here.
    """
    raw = path.read_bytes()
    pos, chunks = 8, []
    width = height = 0
    while pos + 8 <= len(raw):
        size, kind = struct.unpack(">I4s", raw[pos : pos + 8])
        if kind == b"IHDR":
            width, height = struct.unpack(">II", raw[pos + 8 : pos + 16])
        elif kind == b"IDAT":
            chunks.append(raw[pos + 8 : pos + 8 + size])
        elif kind == b"IEND":
            break
        pos += 12 + size
    bpp = 2 * channels
    stride = 1 + width * bpp
    try:
        filtered = zlib.decompressobj().decompress(b"".join(chunks), stride * height)
    except zlib.error as exc:
        raise OSError(f"broken PNG data: {exc}") from None
    if len(filtered) < stride * height:
        raise OSError("the PNG data ends early (truncated file)")
    rows = np.frombuffer(filtered, np.uint8, stride * height).reshape(height, stride)
    # One grey picture of the bpp lanes stacked, each below a row of zeros stored unfiltered
    # (what "the row above" is for a picture's first row): one decode unfilters them all.
    stacked = np.zeros((bpp, height + 1, 1 + width), dtype=np.uint8)
    stacked[:, 1:, 0] = rows[:, 0]
    stacked[:, 1:, 1:] = rows[:, 1:].reshape(height, width, bpp).transpose(2, 0, 1)
    picture = Image.frombytes(
        "L", (width, bpp * (height + 1)), zlib.compress(stacked.tobytes(), 0), "zip", "L"
    )
    lanes = np.asarray(picture).reshape(bpp, height + 1, width)[:, 1:]
    # big-endian samples: lane 2c holds channel c's high byte, lane 2c + 1 its low byte
    values = (lanes[0::2].astype(np.uint16) << 8) | lanes[1::2]
    return values.transpose(1, 2, 0).astype(np.float32) / np.float32(65535.0)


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
                    wide = _png16_channels(im)
                    if wide:
                        return _grey_to_rgb(read_png16(path, wide))
                    im.load()
                    # a camera's orientation tag: upright, as every image viewer shows it
                    return _pillow_to_float(ImageOps.exif_transpose(im))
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


def _png16_channels(im: Image.Image) -> int:
    """The channel count of a 16-bit colour (or grey-alpha) PNG that Pillow would cut to 8
    bits, else 0. An interlaced one is left to Pillow (8 bits), with a warning."""
    tile: list[Any] = getattr(im, "tile", [])  # an ImageFile's, read from the header
    if im.format != "PNG" or len(tile) != 1:
        return 0
    args = tile[0][3]  # the raw mode (a string, or a tuple starting with it)
    bpp = _PNG16_RAWMODES.get(str(args if isinstance(args, str) else args[0]), 0)
    if bpp and im.info.get("interlace"):
        warnings.warn(
            f"{getattr(im, 'filename', 'a PNG')}: an interlaced 16-bit PNG is read with 8 "
            "bits per channel; save it without interlacing for full precision",
            stacklevel=5,
        )
        return 0
    return bpp // 2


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
    elif mode in ("L", "RGB") and "transparency" in im.info:
        # a PNG's tRNS colour key: that grey or colour is transparent (alpha 0)
        im = im.convert("LA" if mode == "L" else "RGBA")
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
