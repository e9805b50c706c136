"""Textures: 2D from images or arrays, 3D from arrays, cube maps from six faces or a panorama.

Every texture is checked against the driver's size limits before it is made
(``GL_MAX_TEXTURE_SIZE``, ``GL_MAX_3D_TEXTURE_SIZE``, ``GL_MAX_CUBE_MAP_TEXTURE_SIZE``):
GL would accept a larger one and sample it as black. :func:`texture_for_sampler` turns a
file given to a sampler uniform (with its ``FILE:options``, see
:func:`shaderworks.uniform_values.split_sampler_value`) into the texture its GLSL type
samples.
"""

from __future__ import annotations

import os
import re
import stat
import warnings
from collections.abc import Callable, Sequence
from pathlib import Path

import moderngl
import numpy as np

from shaderworks.errors import InputError, UniformError
from shaderworks.filekinds import file_kind
from shaderworks.gl.context import capabilities, get_context
from shaderworks.gl.rawgl import gl_call as _gl_function  # the GL calls moderngl lacks
from shaderworks.gl.session import session
from shaderworks.io.images import (
    find_cube_faces,
    load_cube_faces,
    load_cube_folder,
    load_texture_image,
    load_texture_volume,
)
from shaderworks.scene.cubemap import face_directions
from shaderworks.uniform_values import SamplerOptions, split_sampler_value
from shaderworks.vocabulary import CUBE_FACES, TEXTURE_WRAPS, TextureFilter

# The GL (min, mag) filters of each vocabulary TextureFilter.
FILTERS: dict[str, tuple[int, int]] = {
    TextureFilter.LINEAR.value: (moderngl.LINEAR, moderngl.LINEAR),
    TextureFilter.NEAREST.value: (moderngl.NEAREST, moderngl.NEAREST),
    TextureFilter.MIPMAP.value: (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR),
}
WRAPS = TEXTURE_WRAPS
# Minifying filters with mipmaps, for each base filter.
_MIPMAP_FILTERS = {
    "linear": moderngl.LINEAR_MIPMAP_LINEAR,
    "nearest": moderngl.NEAREST_MIPMAP_NEAREST,
}
_GL_TEXTURE_2D = 0x0DE1
_GL_TEXTURE_3D = 0x806F
_GL_TEXTURE_WRAP_S, _GL_TEXTURE_WRAP_T, _GL_TEXTURE_WRAP_R = 0x2802, 0x2803, 0x8072
_GL_MIRRORED_REPEAT = 0x8370
_GL_TEXTURE_CUBE_MAP = 0x8513
_GL_TEXTURE_CUBE_MAP_SEAMLESS = 0x884F
_SEAMLESS_EXTENSION = "GL_ARB_seamless_cubemap_per_texture"


def _as_float(array: np.ndarray, place: str) -> np.ndarray:
    data = np.asarray(array)
    if data.dtype == np.uint8:
        data = data.astype(np.float32) / 255.0
    data = np.ascontiguousarray(data, dtype=np.float32)
    if not np.isfinite(data).all():
        raise InputError(f"{place}: texture data contains NaN or infinity")
    return data


def texture_size_limit(name: str) -> int | None:
    """The driver's limit ``name`` (``"GL_MAX_TEXTURE_SIZE"`` and friends), None if unknown."""
    value = capabilities().limits.get(name)
    if value is None:  # not in the capabilities table (the cube-map limit): ask the context
        value = get_context().info.get(name)
    return int(value) if isinstance(value, int) else None


def check_texture_size(size: Sequence[int], place: str, *, kind: str = "2d") -> None:
    """Refuse a texture of ``size`` (width, height[, depth]) over the driver's limit.

    ``kind``: ``"2d"``, ``"3d"`` or ``"cube"`` (the size of one face). GL itself would make
    such a texture incomplete, and sampling it gives black without a word.
    """
    limit_name = {
        "2d": "GL_MAX_TEXTURE_SIZE",
        "3d": "GL_MAX_3D_TEXTURE_SIZE",
        "cube": "GL_MAX_CUBE_MAP_TEXTURE_SIZE",
    }[kind]
    limit = texture_size_limit(limit_name)
    if limit is None or max(size) <= limit:
        return
    shown = "x".join(str(int(n)) for n in size)
    what = {"2d": "texture", "3d": "3D texture", "cube": "cube-map face"}[kind]
    raise InputError(
        f"the {what} is {shown} texels, larger than this driver's {limit_name} = {limit} "
        "(a larger texture would sample as black)",
        place=place,
        hint=f"scale it down to at most {limit} texels a side",
    )


def _set_filter(
    texture: moderngl.Texture | moderngl.Texture3D | moderngl.TextureCube,
    filter: str,
    mipmap: bool,
) -> None:
    """Filtering: ``filter`` between texels, and between mipmap levels when ``mipmap``
    (``filter="mipmap"`` is linear with mipmaps, the project files' spelling)."""
    if filter not in FILTERS:
        raise InputError(f"unknown texture filter {filter!r}", hint="use " + ", ".join(FILTERS))
    if filter == TextureFilter.MIPMAP:
        filter, mipmap = "linear", True
    if mipmap:
        texture.build_mipmaps()
        texture.filter = (_MIPMAP_FILTERS[filter], FILTERS[filter][1])
    else:
        texture.filter = FILTERS[filter]


def _setup(
    texture: moderngl.Texture | moderngl.Texture3D, filter: str, wrap: str, mipmap: bool = False
) -> None:
    if wrap not in WRAPS:
        raise InputError(f"unknown texture wrap {wrap!r}", hint="use " + ", ".join(WRAPS))
    _set_filter(texture, filter, mipmap)
    repeat = wrap != "clamp"
    texture.repeat_x = texture.repeat_y = repeat
    if isinstance(texture, moderngl.Texture3D):
        texture.repeat_z = repeat
    if wrap == "mirror":  # moderngl knows repeat and clamp only: set it in GL
        target = _GL_TEXTURE_3D if isinstance(texture, moderngl.Texture3D) else _GL_TEXTURE_2D
        texture.use(location=0)  # moderngl binds again before it touches a texture
        parameter = _gl_function("glTexParameteri")
        for axis in (_GL_TEXTURE_WRAP_S, _GL_TEXTURE_WRAP_T, _GL_TEXTURE_WRAP_R):
            parameter(target, axis, _GL_MIRRORED_REPEAT)


def texture_2d(
    array: np.ndarray,
    *,
    filter: str = "linear",
    wrap: str = "repeat",
    place: str = "texture",
    mipmap: bool = False,
    flip: str = "none",
) -> moderngl.Texture:
    """A float texture from an (H, W[, C]) array whose row 0 is the top of the image.

    The rows are uploaded bottom first, so ``texture(t, uv)`` with v up shows the image
    upright; ``flip`` (``x``, ``y``, ``xy``) mirrors it further (``y``: row 0 at v = 0).
    """
    data = _as_float(array, place)
    if data.ndim == 2:
        data = data[:, :, None]
    if data.ndim != 3 or not 1 <= data.shape[2] <= 4:
        raise InputError(f"{place}: expected an (H, W, C) array with C in 1..4, got {data.shape}")
    height, width, components = data.shape
    check_texture_size((width, height), place)
    # GL's first row is the bottom one: flip so texture(uv) with v up shows the image upright.
    if "y" not in flip:
        data = data[::-1]
    if "x" in flip:
        data = data[:, ::-1]
    flipped = np.ascontiguousarray(data)
    texture = get_context().texture((width, height), components, flipped.tobytes(), dtype="f4")
    _setup(texture, filter, wrap, mipmap)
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
    array: np.ndarray,
    *,
    filter: str = "linear",
    wrap: str = "repeat",
    place: str = "texture",
    mipmap: bool = False,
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
    check_texture_size((width, height, depth), place, kind="3d")
    texture = get_context().texture3d(
        (width, height, depth), components, data.tobytes(), dtype="f4"
    )
    _setup(texture, filter, wrap, mipmap)
    return texture


def texture_cube(
    faces: Sequence[np.ndarray],
    *,
    filter: str = "linear",
    place: str = "texture",
    mipmap: bool = False,
) -> moderngl.TextureCube:
    """A cube map from six square (S, S, C) arrays in GL order +x, -x, +y, -y, +z, -z.

    Linear filtering reaches across face edges where the driver has
    ``GL_ARB_seamless_cubemap_per_texture`` (Mesa and the desktop GPU drivers do).
    """
    if len(faces) != 6:
        raise InputError(f"{place}: a cube map needs 6 faces ({', '.join(CUBE_FACES)})")
    arrays = [_as_float(f, place) for f in faces]
    arrays = [a[:, :, None] if a.ndim == 2 else a for a in arrays]
    shape = arrays[0].shape
    if shape[0] != shape[1] or any(a.shape != shape for a in arrays):
        raise InputError(f"{place}: cube faces must be square and of one size, got {shape}")
    components = shape[2]
    check_texture_size((shape[1], shape[0]), place, kind="cube")
    # Cube map faces are stored with row 0 at the top in GL's cube-map convention.
    data = b"".join(np.ascontiguousarray(a).tobytes() for a in arrays)
    ctx = get_context()
    texture = ctx.texture_cube((shape[1], shape[0]), components, data, dtype="f4")
    _set_filter(texture, filter, mipmap)
    if _SEAMLESS_EXTENSION in ctx.extensions:
        # filter across face edges, as WebGL 2 (Shadertoy) always does: no seams at the edges
        texture.use(location=0)  # moderngl binds again before it touches a texture
        _gl_function("glTexParameteri")(_GL_TEXTURE_CUBE_MAP, _GL_TEXTURE_CUBE_MAP_SEAMLESS, 1)
    return texture


def cube_faces_from_equirect(panorama: np.ndarray, size: int | None = None) -> list[np.ndarray]:
    """Resample an equirectangular (H, 2H, C) panorama into six cube faces (GL order).

    The panorama's centre column looks along -z (the default camera's view), its right
    quarter along +x, its top row straight up (+y): direction ``d`` reads the panorama at
    ``u = atan2(d.x, -d.z) / 2pi + 0.5``, ``v = 0.5 - asin(d.y) / pi`` (v = 0 at its top
    row), bilinearly, wrapping around in u. ``size`` (default: half the panorama's
    height, at least 8) is the side of each face.
    """
    pano = _as_float(panorama, "equirect")
    if pano.ndim == 2:
        pano = pano[:, :, None]
    height, width = pano.shape[:2]
    size = size or max(8, height // 2)
    t = (np.arange(size) + 0.5) / size * 2.0 - 1.0
    sc, tc = np.meshgrid(t, t)  # tc grows downwards (row 0 at the top)
    directions = face_directions(sc, tc)  # GL's cube-map face orientation table
    faces = []
    for x, y, z in directions:
        norm = np.sqrt(x * x + y * y + z * z)
        lon = np.arctan2(x / norm, -z / norm)  # 0 at -z, the panorama's centre
        lat = np.arcsin(np.clip(y / norm, -1.0, 1.0))
        # texel centres sit at half-integers: bilinear between the four around (u, v)
        u = (lon / (2 * np.pi) + 0.5) * width - 0.5
        v = np.clip((0.5 - lat / np.pi) * height - 0.5, 0.0, height - 1.0)
        u0, v0 = np.floor(u), np.floor(v)
        fu, fv = (u - u0)[..., None], (v - v0)[..., None]
        left, right = u0.astype(int) % width, (u0.astype(int) + 1) % width  # wraps in u
        top = v0.astype(int)
        bottom = np.minimum(top + 1, height - 1)
        upper = pano[top, left] * (1 - fu) + pano[top, right] * fu
        lower = pano[bottom, left] * (1 - fu) + pano[bottom, right] * fu
        faces.append((upper * (1 - fv) + lower * fv).astype(np.float32))
    return faces


# GLSL sampler types a file can feed, and the kind of texture each one samples.
_FILE_SAMPLERS = {"sampler2D": "2d", "sampler3D": "3d", "samplerCube": "cube"}


_SHADERTOY_CHANNEL = re.compile(r"iChannel[0-3]")


def sampler_defaults(name: str) -> SamplerOptions:
    """How sampler ``name`` reads a file given without options: Shadertoy's channels
    (``iChannel0..3``) as Shadertoy's defaults (mipmapped, repeating), any other sampler
    linear and repeating without mipmaps."""
    return SamplerOptions(mipmap=bool(_SHADERTOY_CHANNEL.fullmatch(name)))


def texture_for_sampler(
    path: str | os.PathLike[str],
    glsl_type: str,
    *,
    filter: str = "linear",
    wrap: str = "repeat",
    place: str | None = None,
    defaults: SamplerOptions | None = None,
) -> moderngl.Texture | moderngl.Texture3D | moderngl.TextureCube:
    """The texture a sampler uniform of type ``glsl_type`` samples when given a file.

    ``path`` may carry sampling options, ``FILE:wrap=clamp,filter=nearest,mipmap,flip=y``
    (:func:`~shaderworks.uniform_values.split_sampler_value`); they replace the defaults:
    ``defaults`` (:func:`sampler_defaults` gives a uniform's), else ``filter`` and ``wrap``.

    * ``sampler2D``: the image (or ``.npy``) as a 2D texture (:func:`texture_from_file`);
    * ``samplerCube``: a folder of six face images (:func:`~shaderworks.io.images.
      find_cube_faces` names the accepted namings: px/nx..., posx/negx...,
      right/left/top/bottom/front/back...), an equirectangular panorama image (twice as
      wide as tall, e.g. a ``.hdr``) resampled into six faces, or a ``.npy`` of shape
      (6, S, S[, C]) holding the faces in GL order +x, -x, +y, -y, +z, -z (row 0 at the top
      of each face);
    * ``sampler3D``: a ``.npy`` volume (D, H, W[, C]).

    Cube maps and volumes are cached like 2D textures (until the file, or a face file,
    changes). Other sampler types (integer, shadow, array, 1D, buffer samplers) cannot be
    fed from a file: :class:`~shaderworks.errors.UniformError` says so. ``place`` names the
    uniform's origin in messages (``--set``, a project key).
    """
    kind = _FILE_SAMPLERS.get(glsl_type)
    name, options = split_sampler_value(os.fspath(path), place=place)
    if options == SamplerOptions():
        options = defaults or SamplerOptions(wrap=wrap, filter=filter)
    file = Path(name)
    where = place or str(file)
    if kind is None:
        raise UniformError(
            f"a file ({file}) cannot feed a uniform of type {glsl_type}: only "
            + ", ".join(_FILE_SAMPLERS)
            + " uniforms load files",
            place=where,
            hint="declare the uniform as sampler2D (an image), samplerCube (a panorama or a "
            "folder of six faces) or sampler3D (a .npy volume), or bind a texture made in "
            "Python",
        )
    if kind == "2d":
        return texture_from_file(file, options=options)
    if kind == "3d":
        if file.suffix.lower() != ".npy":
            raise InputError(
                f"a sampler3D uniform takes a .npy volume of shape (D, H, W[, C]), not "
                f"{file.suffix or 'a file without suffix'!r}",
                place=where,
                hint="stack the slices with numpy and save them with np.save(path, volume)",
            )
        return _cached_file_texture(
            file,
            ("3d", *_option_key(options)),
            lambda: texture_3d(
                load_texture_volume(file),
                filter=options.filter,
                wrap=options.wrap,
                mipmap=options.mipmap,
                place=str(file),
            ),
        )
    if file.is_dir():
        faces = find_cube_faces(file)  # the signature: each face file's time and size
        return _cached_file_texture(
            file,
            ("cube-folder", *_option_key(options)),
            lambda: texture_cube(
                load_cube_folder(file),
                filter=options.filter,
                mipmap=options.mipmap,
                place=str(file),
            ),
            signature=tuple(_stamp(face) for face in faces),
        )
    return _cached_file_texture(
        file, ("cube", *_option_key(options)), lambda: _cube_from_file(file, options)
    )


def _option_key(options: SamplerOptions) -> tuple[str, ...]:
    """The options as a cache key (every field, so two settings never share a texture)."""
    return (options.wrap, options.filter, str(options.mipmap), options.flip)


def _stamp(file: Path) -> tuple[int, int]:
    info = file.stat()
    return (info.st_mtime_ns, info.st_size)


def _cube_from_file(file: Path, options: SamplerOptions) -> moderngl.TextureCube:
    """A cube map from a (6, S, S[, C]) ``.npy`` of faces or from a panorama image."""
    if file.suffix.lower() == ".npy":
        return texture_cube(
            list(load_cube_faces(file)),
            filter=options.filter,
            mipmap=options.mipmap,
            place=str(file),
        )
    panorama = load_texture_image(file)
    height, width = panorama.shape[:2]
    if abs(width - 2 * height) > max(1, 0.02 * width):
        warnings.warn(
            f"{file}: a samplerCube file is read as an equirectangular panorama, twice as "
            f"wide as tall; this one is {width}x{height}, so the cube map is distorted (a "
            "folder of six faces px/nx/py/ny/pz/nz is read as a cube map as it is)",
            stacklevel=3,
        )
    size = max(8, height // 2)
    check_texture_size((size, size), str(file), kind="cube")
    return texture_cube(
        cube_faces_from_equirect(panorama, size),
        filter=options.filter,
        mipmap=options.mipmap,
        place=str(file),
    )


_FileTexture = moderngl.Texture | moderngl.Texture3D | moderngl.TextureCube


def _cached_file_texture(
    file: Path,
    options: tuple[str, ...],
    build: Callable[[], _FileTexture],
    info: os.stat_result | None = None,
    signature: tuple[object, ...] | None = None,
) -> _FileTexture:
    """``build()``, cached in the session's ``textures`` by path and options until the file's
    modification time or size changes (the old version is then replaced). ``signature``
    replaces the file's time and size (a cube folder gives those of its face files)."""
    if signature is None:
        try:
            info = info or file.stat()
        except OSError:
            return build()  # the loader says what is wrong with the path
        signature = (info.st_mtime_ns, info.st_size)
    key = ("file", str(file.resolve()), *options)
    cache = session().textures
    hit = cache.get(key)
    if hit is not None and hit[0] == signature:
        return hit[1]
    texture = build()
    cache.put(key, (signature, texture), _texture_nbytes(texture))
    return texture


def _texture_nbytes(texture: _FileTexture) -> int:
    """What a texture takes in memory (what the session's cache counts)."""
    width, height = texture.size[0], texture.size[1]
    if isinstance(texture, moderngl.Texture3D):
        texels = width * height * texture.size[2]
    elif isinstance(texture, moderngl.TextureCube):
        texels = 6 * width * height
    else:
        texels = width * height
    return texels * texture.components * int(texture.dtype[1])


def texture_from_file(
    path: str | os.PathLike[str],
    *,
    filter: str = "linear",
    wrap: str = "repeat",
    options: SamplerOptions | None = None,
) -> moderngl.Texture:
    """A 2D texture from an image or ``.npy`` file, cached until the file changes.

    ``options`` (wrap, filter, mipmap, flip) replace ``filter`` and ``wrap`` when given.
    The session's ``textures`` cache keys it by resolved path and sampling options; a
    changed modification time or size loads the file again and replaces the old version.
    """
    if options is None:
        mipmap = filter == TextureFilter.MIPMAP
        options = SamplerOptions(wrap=wrap, filter="linear" if mipmap else filter, mipmap=mipmap)
    file = Path(path)
    try:
        info = file.stat()
    except OSError:
        raise InputError(f"texture file not found: {file}") from None
    if not stat.S_ISREG(info.st_mode):
        raise InputError(
            f"texture file {file} is not a regular file ({file_kind(info.st_mode)})",
            hint="give an image or .npy file",
        )
    chosen = options
    texture = _cached_file_texture(
        file,
        _option_key(chosen),
        lambda: texture_2d(
            load_texture_image(file),
            filter=chosen.filter,
            wrap=chosen.wrap,
            mipmap=chosen.mipmap,
            flip=chosen.flip,
            place=str(file),
        ),
        info,
    )
    assert isinstance(texture, moderngl.Texture)  # what the builder made
    return texture


def array_texture(
    name: str, array: np.ndarray, sampler: str, place: str
) -> moderngl.Texture | moderngl.Texture3D:
    """A float texture of a NumPy array given for sampler ``name`` (Python callers):
    a ``sampler2D`` takes (H, W[, C]), row 0 the top; a ``sampler3D`` (D, H, W[, C]); the
    channels as given (one channel reads (v, 0, 0, 1)). Any other sampler is refused."""
    where = f"{place}: {name}"
    if sampler == "sampler2D":
        return texture_2d(array, place=where)
    if sampler == "sampler3D":
        return texture_3d(array, place=where)
    raise UniformError(
        f"{name} is a {sampler}: an array can feed a sampler2D or a sampler3D only",
        place=place,
        hint=f"give {name} a file (a folder of six faces or a panorama for a samplerCube), "
        "or a texture made in the GL layer",
    )
