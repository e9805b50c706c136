"""Textures: 2D from images or arrays, 3D from arrays, cube maps from six faces or a panorama."""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

import moderngl
import numpy as np

from shaderworks.errors import InputError
from shaderworks.gl.context import get_context
from shaderworks.gl.session import session
from shaderworks.io.images import load_texture_image
from shaderworks.vocabulary import CUBE_FACES, TEXTURE_WRAPS, TextureFilter

# The GL (min, mag) filters of each vocabulary TextureFilter.
FILTERS: dict[str, tuple[int, int]] = {
    TextureFilter.LINEAR.value: (moderngl.LINEAR, moderngl.LINEAR),
    TextureFilter.NEAREST.value: (moderngl.NEAREST, moderngl.NEAREST),
    TextureFilter.MIPMAP.value: (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR),
}
WRAPS = TEXTURE_WRAPS


def _as_float(array: np.ndarray, place: str) -> np.ndarray:
    data = np.asarray(array)
    if data.dtype == np.uint8:
        data = data.astype(np.float32) / 255.0
    data = np.ascontiguousarray(data, dtype=np.float32)
    if not np.isfinite(data).all():
        raise InputError(f"{place}: texture data contains NaN or infinity")
    return data


def _setup(texture: moderngl.Texture | moderngl.Texture3D, filter: str, wrap: str) -> None:
    if filter not in FILTERS:
        raise InputError(f"unknown texture filter {filter!r}", hint="use " + ", ".join(FILTERS))
    if wrap not in WRAPS:
        raise InputError(f"unknown texture wrap {wrap!r}", hint="use " + ", ".join(WRAPS))
    if filter == TextureFilter.MIPMAP:
        texture.build_mipmaps()
    texture.filter = FILTERS[filter]
    repeat = wrap != "clamp"
    texture.repeat_x = texture.repeat_y = repeat
    if isinstance(texture, moderngl.Texture3D):
        texture.repeat_z = repeat


def texture_2d(
    array: np.ndarray, *, filter: str = "linear", wrap: str = "repeat", place: str = "texture"
) -> moderngl.Texture:
    """A float texture from an (H, W[, C]) array whose row 0 is the top of the image."""
    data = _as_float(array, place)
    if data.ndim == 2:
        data = data[:, :, None]
    if data.ndim != 3 or not 1 <= data.shape[2] <= 4:
        raise InputError(f"{place}: expected an (H, W, C) array with C in 1..4, got {data.shape}")
    height, width, components = data.shape
    # GL's first row is the bottom one: flip so texture(uv) with v up shows the image upright.
    flipped = np.ascontiguousarray(data[::-1])
    texture = get_context().texture((width, height), components, flipped.tobytes(), dtype="f4")
    _setup(texture, filter, wrap)
    return texture


def data_texture(array: np.ndarray) -> moderngl.Texture:
    """A nearest-filtered float texture holding ``array`` (H, W, C) exactly as laid out:
    texel (x, y) = ``array[y, x]``. For bulk data (coordinates), not images: no flip, no
    checks, no copy beyond the upload."""
    data = np.ascontiguousarray(array, dtype=np.float32)
    height, width, components = data.shape
    texture = get_context().texture((width, height), components, data, dtype="f4")
    texture.filter = (moderngl.NEAREST, moderngl.NEAREST)
    texture.repeat_x = texture.repeat_y = False
    return texture


def texture_3d(
    array: np.ndarray, *, filter: str = "linear", wrap: str = "repeat", place: str = "texture"
) -> moderngl.Texture3D:
    """A 3D float texture from a (D, H, W[, C]) array."""
    data = _as_float(array, place)
    if data.ndim == 3:
        data = data[..., None]
    if data.ndim != 4 or not 1 <= data.shape[3] <= 4:
        raise InputError(
            f"{place}: expected a (D, H, W, C) array for a 3D texture, got {data.shape}"
        )
    depth, height, width, components = data.shape
    texture = get_context().texture3d(
        (width, height, depth), components, data.tobytes(), dtype="f4"
    )
    _setup(texture, filter, wrap)
    return texture


def texture_cube(
    faces: Sequence[np.ndarray], *, filter: str = "linear", place: str = "texture"
) -> moderngl.TextureCube:
    """A cube map from six square (S, S, C) arrays in GL order +x, -x, +y, -y, +z, -z."""
    if len(faces) != 6:
        raise InputError(f"{place}: a cube map needs 6 faces ({', '.join(CUBE_FACES)})")
    arrays = [_as_float(f, place) for f in faces]
    arrays = [a[:, :, None] if a.ndim == 2 else a for a in arrays]
    shape = arrays[0].shape
    if shape[0] != shape[1] or any(a.shape != shape for a in arrays):
        raise InputError(f"{place}: cube faces must be square and of one size, got {shape}")
    components = shape[2]
    # Cube map faces are stored with row 0 at the top in GL's cube-map convention.
    data = b"".join(np.ascontiguousarray(a).tobytes() for a in arrays)
    texture = get_context().texture_cube((shape[1], shape[0]), components, data, dtype="f4")
    if filter not in FILTERS:
        raise InputError(f"unknown texture filter {filter!r}", hint="use " + ", ".join(FILTERS))
    if filter == TextureFilter.MIPMAP:
        texture.build_mipmaps()
    texture.filter = FILTERS[filter]
    return texture


def cube_faces_from_equirect(panorama: np.ndarray, size: int | None = None) -> list[np.ndarray]:
    """Resample an equirectangular (H, 2H, C) panorama into six cube faces (GL order)."""
    pano = _as_float(panorama, "equirect")
    if pano.ndim == 2:
        pano = pano[:, :, None]
    height, width = pano.shape[:2]
    size = size or max(8, height // 2)
    t = (np.arange(size) + 0.5) / size * 2.0 - 1.0
    sc, tc = np.meshgrid(t, t)  # tc grows downwards (row 0 at the top)
    one = np.ones_like(sc)
    # Directions for each face per the GL cube-map face orientation table.
    directions = [
        (one, -tc, -sc),
        (-one, -tc, sc),
        (sc, one, tc),
        (sc, -one, -tc),
        (sc, -tc, one),
        (-sc, -tc, -one),
    ]
    faces = []
    for x, y, z in directions:
        norm = np.sqrt(x * x + y * y + z * z)
        lon = np.arctan2(x / norm, -z / norm)  # 0 at -z, the panorama's centre
        lat = np.arcsin(np.clip(y / norm, -1.0, 1.0))
        u = (lon / (2 * np.pi) + 0.5) * width
        v = (0.5 - lat / np.pi) * height
        ui = np.clip(u.astype(int), 0, width - 1)
        vi = np.clip(v.astype(int), 0, height - 1)
        faces.append(pano[vi, ui])
    return faces


def texture_from_file(
    path: str | os.PathLike[str], *, filter: str = "linear", wrap: str = "repeat"
) -> moderngl.Texture:
    """A 2D texture from an image or ``.npy`` file, cached until the file changes.

    The session's ``textures`` cache keys it by resolved path and sampling options; a
    changed modification time or size loads the file again and replaces the old version.
    """
    file = Path(path)
    if not file.is_file():
        raise InputError(f"texture file not found: {file}")
    info = file.stat()
    key = ("file", str(file.resolve()), filter, wrap)
    cache = session().textures
    hit = cache.get(key)
    if hit is not None and hit[0] == (info.st_mtime_ns, info.st_size):
        return hit[1]
    texture = texture_2d(load_texture_image(file), filter=filter, wrap=wrap, place=str(file))
    nbytes = texture.width * texture.height * texture.components * int(texture.dtype[1])
    cache.put(key, ((info.st_mtime_ns, info.st_size), texture), nbytes)
    return texture
