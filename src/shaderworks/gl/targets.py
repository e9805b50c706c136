"""Render targets: framebuffers with named colour attachments (MRT) and a depth texture.

Layered targets (``layers > 1``) attach every colour as a 2D texture array and the depth as
a depth texture array, all *layered* (``glFramebufferTexture``), so a geometry shader picks
the layer of each primitive with ``gl_Layer`` (slide 71: a cube map in one pass). moderngl
attaches a ``TextureArray`` layered by itself but has no depth texture arrays, so the depth
array is made and attached with a few raw GL calls (:class:`_LayeredDepth`), which restore
every binding they touch.

A cube target (``cube=True``) is a layered target of 6 square layers in GL face order
(+x, -x, +y, -y, +z, -z; layer = face index). moderngl cannot attach a ``TextureCube``, so
the layers are copied into one (``glCopyImageSubData`` on GL >= 4.3, through the CPU
otherwise) whenever it is sampled after a draw: :meth:`RenderTarget.texture` hands out a
``samplerCube``-ready :class:`moderngl.TextureCube`. The copy keeps texel rows as they are:
GL renders NDC y = -1 to texel row 0, which is the cube map's t = 0, so a face rendered with
the camera of the GL face table (:func:`shaderworks.project.runner.cube_face_cameras`) is
sampled correctly by direction.
"""

from __future__ import annotations

import contextlib
import ctypes
from collections.abc import Iterator, Sequence
from dataclasses import dataclass

import moderngl
import numpy as np

from shaderworks.errors import InputError
from shaderworks.gl.context import get_context
from shaderworks.gl.rawgl import gl_call as _gl_function
from shaderworks.gl.session import session
from shaderworks.vocabulary import COLOR_FORMATS, MAX_SIZE

# GL enums used by the raw calls below.
_GL_TEXTURE_2D_ARRAY = 0x8C1A
_GL_TEXTURE_CUBE_MAP = 0x8513
_GL_TEXTURE_BINDING_2D_ARRAY = 0x8C1D
_GL_FRAMEBUFFER = 0x8D40
_GL_FRAMEBUFFER_BINDING = 0x8CA6
_GL_DEPTH_ATTACHMENT = 0x8D00
_GL_FRAMEBUFFER_COMPLETE = 0x8CD5
_GL_DEPTH_COMPONENT = 0x1902
_GL_DEPTH_COMPONENT24 = 0x81A6
_GL_FLOAT = 0x1406
_GL_NEAREST = 0x2600
_GL_CLAMP_TO_EDGE = 0x812F
_GL_TEXTURE_MIN_FILTER = 0x2801
_GL_TEXTURE_MAG_FILTER = 0x2800
_GL_TEXTURE_WRAP_S = 0x2802
_GL_TEXTURE_WRAP_T = 0x2803
_GL_PIXEL_PACK_BUFFER = 0x88EB
_GL_PIXEL_PACK_BUFFER_BINDING = 0x88ED
_GL_PACK_ALIGNMENT = 0x0D05


def _get_integer(pname: int) -> int:
    value = ctypes.c_int(0)
    _gl_function("glGetIntegerv")(pname, ctypes.byref(value))
    return int(value.value)


class _LayeredDepth:
    """A depth texture array attached layered to a framebuffer (moderngl has none).

    Not sampleable from shaders (``texture()`` refuses it); :meth:`read` reads it back.
    """

    def __init__(self, size: tuple[int, int], layers: int, framebuffer: moderngl.Framebuffer):
        get_context()
        self.size = size
        self.layers = layers
        handle = ctypes.c_uint(0)
        _gl_function("glGenTextures")(1, ctypes.byref(handle))
        self.glo = int(handle.value)
        previous_texture = _get_integer(_GL_TEXTURE_BINDING_2D_ARRAY)
        previous_fbo = _get_integer(_GL_FRAMEBUFFER_BINDING)
        bind = _gl_function("glBindTexture")
        parameter = _gl_function("glTexParameteri")
        try:
            bind(_GL_TEXTURE_2D_ARRAY, self.glo)
            _gl_function("glTexImage3D")(
                _GL_TEXTURE_2D_ARRAY, 0, _GL_DEPTH_COMPONENT24, size[0], size[1], layers, 0,
                _GL_DEPTH_COMPONENT, _GL_FLOAT, None,
            )  # fmt: skip
            for pname, value in (
                (_GL_TEXTURE_MIN_FILTER, _GL_NEAREST),
                (_GL_TEXTURE_MAG_FILTER, _GL_NEAREST),
                (_GL_TEXTURE_WRAP_S, _GL_CLAMP_TO_EDGE),
                (_GL_TEXTURE_WRAP_T, _GL_CLAMP_TO_EDGE),
            ):
                parameter(_GL_TEXTURE_2D_ARRAY, pname, value)
            _gl_function("glBindFramebuffer")(_GL_FRAMEBUFFER, framebuffer.glo)
            _gl_function("glFramebufferTexture")(_GL_FRAMEBUFFER, _GL_DEPTH_ATTACHMENT, self.glo, 0)
            status = int(_gl_function("glCheckFramebufferStatus")(_GL_FRAMEBUFFER))  # type: ignore[call-overload]
        finally:
            bind(_GL_TEXTURE_2D_ARRAY, previous_texture)
            _gl_function("glBindFramebuffer")(_GL_FRAMEBUFFER, previous_fbo)
        if status != _GL_FRAMEBUFFER_COMPLETE:
            self.release()
            raise InputError(
                f"the driver refuses a layered framebuffer of {layers} layers "
                f"(status 0x{status:04x})",
                hint="try fewer layers or colour attachments",
            )

    def read(self) -> np.ndarray:
        """All layers as float32 (layers, H, W), GL row order (row 0 at the bottom)."""
        width, height = self.size
        out = np.empty((self.layers, height, width), dtype=np.float32)
        previous_texture = _get_integer(_GL_TEXTURE_BINDING_2D_ARRAY)
        previous_pack = _get_integer(_GL_PIXEL_PACK_BUFFER_BINDING)
        previous_alignment = _get_integer(_GL_PACK_ALIGNMENT)
        bind = _gl_function("glBindTexture")
        try:
            _gl_function("glBindBuffer")(_GL_PIXEL_PACK_BUFFER, 0)
            _gl_function("glPixelStorei")(_GL_PACK_ALIGNMENT, 4)
            bind(_GL_TEXTURE_2D_ARRAY, self.glo)
            _gl_function("glGetTexImage")(
                _GL_TEXTURE_2D_ARRAY, 0, _GL_DEPTH_COMPONENT, _GL_FLOAT, out.ctypes.data
            )
        finally:
            bind(_GL_TEXTURE_2D_ARRAY, previous_texture)
            _gl_function("glPixelStorei")(_GL_PACK_ALIGNMENT, previous_alignment)
            _gl_function("glBindBuffer")(_GL_PIXEL_PACK_BUFFER, previous_pack)
        return out

    def release(self) -> None:
        if self.glo:
            handle = ctypes.c_uint(self.glo)
            _gl_function("glDeleteTextures")(1, ctypes.byref(handle))
            self.glo = 0

    def __del__(self) -> None:
        # Like moderngl's own objects: queued, and deleted on the context's thread.
        if self.glo:
            with contextlib.suppress(Exception):  # at shutdown the session may be gone
                session().defer(_TextureDeletion(self.glo))
            self.glo = 0


class _TextureDeletion:
    """Deletes one raw texture name (run by the session on the thread owning the context)."""

    def __init__(self, glo: int) -> None:
        self.glo = glo

    def __call__(self) -> None:
        handle = ctypes.c_uint(self.glo)
        _gl_function("glDeleteTextures")(1, ctypes.byref(handle))


def check_size(size: object, *, place: str = "size") -> tuple[int, int]:
    """Validate a (width, height) pair of whole numbers against what can be rendered.

    The limit is :data:`~shaderworks.vocabulary.MAX_SIZE` and, once a context exists, the
    driver's ``GL_MAX_TEXTURE_SIZE`` and ``GL_MAX_VIEWPORT_DIMS``.
    """
    if isinstance(size, str | bytes) or not isinstance(size, Sequence | np.ndarray):
        raise InputError(
            f"{place}: expected (width, height), got {size!r}",
            hint="give two whole numbers, e.g. size=(640, 480)",
        )
    if len(size) != 2:
        raise InputError(f"{place}: expected (width, height), got {len(size)} values: {size!r}")
    numbers = []
    for value in size:
        whole = isinstance(value, int | np.integer) and not isinstance(value, bool)
        if not whole and isinstance(value, float | np.floating) and float(value).is_integer():
            whole = True
        if not whole:
            raise InputError(
                f"{place}: {value!r} is not a whole number of pixels",
                hint="give two whole numbers, e.g. size=(640, 480)",
            )
        numbers.append(int(value))
    width, height = numbers
    limit = _driver_size_limit()
    if not (1 <= width <= limit and 1 <= height <= limit):
        raise InputError(
            f"{place}: {width}x{height} is not a renderable size",
            hint=f"width and height must each be between 1 and {limit}",
        )
    return width, height


def _driver_size_limit() -> int:
    """MAX_SIZE, lowered to the driver's texture and viewport limits when a context exists."""
    if not session().started:
        return MAX_SIZE
    limits = get_context().info
    candidates = [MAX_SIZE]
    texture = limits.get("GL_MAX_TEXTURE_SIZE")
    if isinstance(texture, int) and texture > 0:
        candidates.append(texture)
    viewport = limits.get("GL_MAX_VIEWPORT_DIMS")
    if isinstance(viewport, tuple) and viewport:
        candidates.append(int(min(viewport)))
    return min(candidates)


def _texel_bytes(formats: Sequence[str], *, depth: bool) -> int:
    """Bytes per texel of colour attachments of ``formats`` (plus a 32-bit depth)."""
    colour = sum(COLOR_FORMATS[f].components * int(COLOR_FORMATS[f].dtype[1]) for f in formats)
    return colour + (4 if depth else 0)


def _available_memory() -> int | None:
    """MemAvailable from /proc/meminfo in bytes (None where unknown)."""
    try:
        with open("/proc/meminfo", encoding="ascii") as meminfo:
            for line in meminfo:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        return None
    return None


def _check_memory(name: str, size: tuple[int, int], layers: int, nbytes: int) -> None:
    """Refuse a target that cannot fit in memory before the driver is asked for it."""
    available = _available_memory()
    # llvmpipe keeps targets in system memory; a read-back needs a second copy on top
    if available is not None and 2 * nbytes > available:
        gib = 1024**3
        raise InputError(
            f"target {name!r} of {size[0]}x{size[1]}"
            + (f"x{layers} layers" if layers > 1 else "")
            + f" needs {nbytes / gib:.1f} GiB (twice that to read it back), more than the "
            f"{available / gib:.1f} GiB of memory available",
            hint="render smaller (--size), or use an 8-bit or 16-bit format (rgba8, rgba16f)",
        )


@dataclass
class Attachment:
    name: str
    format: str
    texture: moderngl.Texture | moderngl.TextureArray


class RenderTarget:
    """A framebuffer whose colour attachments have names (``gbuffer.normal``) and formats.

    ``layers > 1`` makes it layered (texture arrays, written through ``gl_Layer``);
    ``cube=True`` a cube map of 6 square layers, sampled as a ``samplerCube``.
    """

    def __init__(
        self,
        size: tuple[int, int],
        colors: Sequence[tuple[str, str]] = (("color", "rgba32f"),),
        *,
        depth: bool = True,
        name: str = "screen",
        layers: int = 1,
        cube: bool = False,
    ) -> None:
        ctx = get_context()
        self.name = name
        self.size = check_size(size)
        if cube:
            if layers not in (1, 6):
                raise InputError(f"target {name!r}: a cube target has 6 layers, not {layers}")
            layers = 6
            if self.size[0] != self.size[1]:
                raise InputError(
                    f"target {name!r}: a cube target must be square, not "
                    f"{self.size[0]}x{self.size[1]}",
                    hint="give it size = [n, n]",
                )
        if layers < 1:
            raise InputError(f"target {name!r}: layers must be at least 1, got {layers}")
        self.layers = int(layers)
        self.cube = bool(cube)
        self.attachments: list[Attachment] = []
        self.depth: moderngl.Texture | _LayeredDepth | None = None
        for _, fmt in colors:
            if fmt not in COLOR_FORMATS:
                accepted = ", ".join(COLOR_FORMATS)
                raise InputError(f"unknown colour format {fmt!r}", hint=f"use one of {accepted}")
        texel = _texel_bytes([f for _, f in colors], depth=True)  # as if with depth: an upper bound
        _check_memory(
            name, self.size, self.layers, self.size[0] * self.size[1] * self.layers * texel
        )
        try:
            self._allocate(ctx, colors, depth)
        except moderngl.Error as exc:
            self.release_partial()
            raise InputError(
                f"the driver cannot allocate target {name!r} of {self.size[0]}x{self.size[1]}"
                + (f"x{self.layers} layers" if self.layered else "")
                + f" ({', '.join(f for _, f in colors)}): {exc}",
                hint="render smaller, or use an 8-bit or 16-bit format (rgba8, rgba16f); "
                "`shaderworks doctor` shows the driver's limits",
            ) from None
        self._cube_maps: dict[str, moderngl.TextureCube] = {}
        self._cube_stale: set[str] = set()

    def _allocate(
        self, ctx: moderngl.Context, colors: Sequence[tuple[str, str]], depth: bool
    ) -> None:
        for attachment_name, fmt in colors:
            components, dtype = COLOR_FORMATS[fmt]
            texture: moderngl.Texture | moderngl.TextureArray
            if self.layered:
                texture = ctx.texture_array((*self.size, self.layers), components, dtype=dtype)
            else:
                texture = ctx.texture(self.size, components, dtype=dtype)
            texture.filter = (moderngl.LINEAR, moderngl.LINEAR)
            texture.repeat_x = texture.repeat_y = False
            self.attachments.append(Attachment(attachment_name, fmt, texture))
        if self.layered:
            # moderngl attaches texture arrays layered (glFramebufferTexture); the depth
            # array is attached the same way by hand, so layer selection covers depth too.
            self._framebuffer = ctx.framebuffer(
                color_attachments=[a.texture for a in self.attachments]
            )
            if depth:
                self.depth = _LayeredDepth(self.size, self.layers, self._framebuffer)
                # moderngl masks depth writes (and depth clears) of framebuffers it made
                # without depth; this one has depth, so unmask them.
                self._framebuffer.depth_mask = True
        else:
            self.depth = ctx.depth_texture(self.size) if depth else None
            self._framebuffer = ctx.framebuffer(
                color_attachments=[a.texture for a in self.attachments],
                depth_attachment=self.depth,
            )

    def release_partial(self) -> None:
        """Free what a failed allocation made (the GL objects nothing else holds)."""
        for attachment in getattr(self, "attachments", []):
            attachment.texture.release()
        depth = getattr(self, "depth", None)
        if depth is not None:
            depth.release()
        framebuffer = getattr(self, "_framebuffer", None)
        if framebuffer is not None:
            parking_framebuffer().use()
            framebuffer.release()
        get_context().error  # noqa: B018  # reading the error clears it: leave none pending

    @property
    def color_formats(self) -> list[tuple[str, str]]:
        """(attachment name, colour format) of each colour attachment, in order."""
        return [(a.name, a.format) for a in self.attachments]

    @property
    def nbytes(self) -> int:
        """GPU memory the attachments take (what the session's caches count)."""
        width, height = self.size
        texel = _texel_bytes([a.format for a in self.attachments], depth=self.depth is not None)
        return width * height * self.layers * texel

    @property
    def layered(self) -> bool:
        """True when the attachments are texture arrays (``layers > 1`` or a cube)."""
        return self.layers > 1

    @property
    def framebuffer(self) -> moderngl.Framebuffer:
        """The framebuffer to draw into. Handing it out marks cube copies as out of date."""
        if self.cube:
            self._cube_stale.update(self._cube_maps)
        return self._framebuffer

    def attachment(self, name: str | None = None) -> Attachment:
        if name is None:
            return self.attachments[0]
        for attachment in self.attachments:
            if attachment.name == name:
                return attachment
        names = ", ".join(a.name for a in self.attachments)
        raise InputError(f"target {self.name!r} has no attachment {name!r}", hint=f"it has {names}")

    def texture(
        self, name: str | None = None
    ) -> moderngl.Texture | moderngl.TextureArray | moderngl.TextureCube:
        """A colour attachment by name, or ``"depth"`` for the depth texture.

        Layered targets give a :class:`moderngl.TextureArray` (``sampler2DArray``); cube
        targets a :class:`moderngl.TextureCube` (``samplerCube``) holding a copy of the
        layers, refreshed when the target was drawn into since the last copy.
        """
        if name == "depth":
            if self.depth is None:
                raise InputError(f"target {self.name!r} has no depth attachment")
            if isinstance(self.depth, _LayeredDepth):
                raise InputError(
                    f"the depth of the layered target {self.name!r} cannot be sampled",
                    hint="write the depth you need into a colour attachment (e.g. r32f)",
                )
            return self.depth
        attachment = self.attachment(name)
        if self.cube:
            return self._cube_map(attachment)
        return attachment.texture

    def _cube_map(self, attachment: Attachment) -> moderngl.TextureCube:
        ctx = get_context()
        cube = self._cube_maps.get(attachment.name)
        if cube is None:
            components, dtype = COLOR_FORMATS[attachment.format]
            cube = ctx.texture_cube(self.size, components, dtype=dtype)
            cube.filter = (moderngl.LINEAR, moderngl.LINEAR)
            self._cube_maps[attachment.name] = cube
        elif attachment.name not in self._cube_stale:
            return cube
        width, height = self.size
        source = attachment.texture
        if ctx.version_code >= 430:
            _gl_function("glCopyImageSubData")(
                source.glo, _GL_TEXTURE_2D_ARRAY, 0, 0, 0, 0,
                cube.glo, _GL_TEXTURE_CUBE_MAP, 0, 0, 0, 0, width, height, 6,
            )  # fmt: skip
        else:  # GL < 4.3: through the CPU, face by face
            data = source.read()
            face_bytes = len(data) // 6
            for face in range(6):
                cube.write(face, data[face * face_bytes : (face + 1) * face_bytes])
        self._cube_stale.discard(attachment.name)
        return cube

    def read(self, name: str | None = None, *, layer: int = 0) -> np.ndarray:
        """Read a colour attachment as float32 (H, W, 4), row 0 at the top.

        ``layer`` picks the layer (the cube face) of a layered target.
        """
        if self.layered:
            return self.read_layers(name)[layer]
        index = self.attachments.index(self.attachment(name)) if name else 0
        width, height = self.size
        data = self._framebuffer.read(components=4, dtype="f4", attachment=index)
        # GL's first row is the bottom one; flipping the view costs nothing.
        return np.frombuffer(data, dtype=np.float32).reshape(height, width, 4)[::-1]

    def read_layers(self, name: str | None = None) -> np.ndarray:
        """Every layer of a colour attachment as float32 (layers, H, W, 4), row 0 at the top.

        Missing channels read as 0 (alpha as 1), as a framebuffer read gives them. A cube
        target's layers are its faces in GL order (+x, -x, +y, -y, +z, -z); "row 0 at the
        top" is texel row ``t = 1`` of the cube map (its t axis grows with GL's row order).
        """
        attachment = self.attachment(name)
        components, dtype = COLOR_FORMATS[attachment.format]
        width, height = self.size
        numpy_dtype = {"f1": np.uint8, "f2": np.float16, "f4": np.float32}[dtype]
        raw = np.frombuffer(attachment.texture.read(), dtype=numpy_dtype)
        data = raw.reshape(self.layers, height, width, components).astype(np.float32)
        if dtype == "f1":
            data /= 255.0
        out = np.zeros((self.layers, height, width, 4), dtype=np.float32)
        out[..., 3] = 1.0
        out[..., :components] = data
        return out[:, ::-1]

    def read_uint8(self, name: str | None = None, *, components: int = 4) -> np.ndarray:
        """A colour attachment as 8-bit (H, W, components), row 0 at the top.

        The driver converts (clamp, scale by 255, round; exactly what PNG writing does), which
        is several times faster than converting a float read-back in NumPy, and a plain copy
        from an ``rgba8`` attachment. A layered target gives layer 0.
        """
        index = self.attachments.index(self.attachment(name)) if name else 0
        width, height = self.size
        data = self._framebuffer.read(components=components, dtype="f1", attachment=index)
        return np.frombuffer(data, dtype=np.uint8).reshape(height, width, components)[::-1]

    def read_depth(self, *, layer: int = 0) -> np.ndarray:
        """The depth buffer in window depth [0, 1], (H, W), row 0 at the top."""
        if self.depth is None:
            raise InputError(f"target {self.name!r} has no depth attachment")
        width, height = self.size
        if isinstance(self.depth, _LayeredDepth):
            return self.depth.read()[layer][::-1]
        data = self.depth.read()
        return np.frombuffer(data, dtype=np.float32).reshape(height, width)[::-1]

    def release(self) -> None:
        # moderngl re-binds "its" bound framebuffer after creating others: never leave it
        # pointing at a deleted one (GL_INVALID_OPERATION on the next target made)
        parking_framebuffer().use()
        self._framebuffer.release()
        for attachment in self.attachments:
            attachment.texture.release()
        for cube in self._cube_maps.values():
            cube.release()
        self._cube_maps.clear()
        if self.depth is not None:
            self.depth.release()


_PARKING: dict[int, moderngl.Framebuffer] = {}


def parking_framebuffer() -> moderngl.Framebuffer:
    """A 1x1 framebuffer that stays bound while others are released (one per context)."""
    ctx = get_context()
    fbo = _PARKING.get(id(ctx))
    if fbo is None:
        fbo = ctx.framebuffer(color_attachments=[ctx.texture((1, 1), 4)])
        _PARKING[id(ctx)] = fbo
    return fbo


TargetShape = tuple[tuple[int, int], tuple[tuple[str, str], ...], bool, str]


def lease_target(
    size: tuple[int, int], colors: Sequence[tuple[str, str]], depth: bool, name: str
) -> RenderTarget:
    """A render target of this shape for the caller alone, reused from earlier leases.

    Give it back with :func:`return_target` when done (a :class:`Renderer` does so when it
    is closed or collected): it then waits in the session's bounded ``free-targets`` cache
    for the next lease of the same shape. A target is never handed to two holders at once.
    """
    pool = session().targets
    shape: TargetShape = (
        (int(size[0]), int(size[1])),
        tuple((str(a), str(f)) for a, f in colors),
        bool(depth),
        name,
    )
    target = pool.take(lambda key: key[0] == shape)
    if target is not None:
        return target
    session().collect()
    return RenderTarget(size, colors, depth=depth, name=name)


def return_target(target: RenderTarget) -> None:
    """Hand a leased target back to the pool (safe from any thread: no GL call here)."""
    shape: TargetShape = (
        target.size,
        tuple(target.color_formats),
        target.depth is not None,
        target.name,
    )
    session().targets.put((shape, id(target)), target, target.nbytes)


@contextlib.contextmanager
def leased_target(
    size: tuple[int, int], colors: Sequence[tuple[str, str]], depth: bool, name: str
) -> Iterator[RenderTarget]:
    """``with leased_target(...) as target:`` — a lease given back on leaving the block."""
    target = lease_target(size, colors, depth, name)
    try:
        yield target
    finally:
        return_target(target)
