"""Rendered frames as yuv420p bytes, converted on the GPU and read back one frame late.

An H.264 encoder stores yuv420p: a full-size luma plane and two quarter-size chroma
planes, 1.5 bytes a pixel against RGB's 3. :class:`Yuv420Reader` converts a colour
attachment into those planes in a small shader pass (``pipeline/yuv420p.frag``: BT.601,
limited range, the conversion ffmpeg itself applies to RGB input; rows from the top, so no
flip is needed anywhere), so the read-back halves and the encoder skips its own
conversion. The read-back goes into one of two GL buffers and is mapped only after the
next frame's draw was issued, so that the driver's copy of frame n overlaps the draw of
frame n + 1 (a pixel-buffer read on a real GPU; llvmpipe copies at once but loses nothing).
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator

import moderngl
import numpy as np

from shaderworks.gl.context import get_context
from shaderworks.gl.targets import parking_framebuffer
from shaderworks.glsl.source import library_root


def yuv420p_size(size: tuple[int, int]) -> tuple[int, int]:
    """The frame size stored for an image of ``size``: both rounded up to even."""
    return (size[0] + size[0] % 2, size[1] + size[1] % 2)


def supported(size: tuple[int, int]) -> bool:
    """Whether :class:`Yuv420Reader` takes frames of ``size``: four bytes go to a texel and
    two chroma rows to a texel row, so the even-rounded width must be a multiple of 8."""
    return yuv420p_size(size)[0] % 8 == 0


class Yuv420Reader:
    """Convert and read back a texture's frames as yuv420p bytes, one frame behind.

    ``push(texture)`` converts the frame now in ``texture`` (an 8-bit RGB(A) image of
    ``size``) and returns the bytes of the frame pushed before it (None the first time);
    :meth:`flush` returns the last one. Each frame is a uint8 array of
    ``w * h * 3 // 2`` bytes for the even-rounded size ``(w, h)`` of :func:`yuv420p_size`.
    """

    def __init__(self, size: tuple[int, int]) -> None:
        ctx = get_context()
        self.size = (int(size[0]), int(size[1]))
        self.padded = yuv420p_size(self.size)
        width, height = self.padded
        folder = library_root() / "pipeline"
        vertex = (folder / "yuv420p.vert").read_text(encoding="utf-8")
        fragment = (folder / "yuv420p.frag").read_text(encoding="utf-8")
        version, rest = fragment.split("\n", 1)
        self._programs = [
            ctx.program(vertex_shader=vertex, fragment_shader=f"{version}\n{define}{rest}")
            for define in ("#define LUMA\n", "")
        ]
        for program in self._programs:
            values = {"size": self.size, "image": 0, "padded": self.padded}
            for name, value in values.items():
                member = program.get(name, None)  # the Y pass has no use for "padded"
                if isinstance(member, moderngl.Uniform):
                    member.value = value
        self._vaos = [ctx.vertex_array(program, []) for program in self._programs]
        # the Y rows, then the chroma rows below them
        self._viewports = [(0, 0, width // 4, height), (0, height, width // 4, height // 2)]
        if not supported(self.size):
            raise ValueError(f"yuv420p read-back needs a width of 8n or 8n - 1, got {size}")
        self._planes = ctx.texture((width // 4, height * 3 // 2), 4, dtype="f1")
        self._framebuffer = ctx.framebuffer(color_attachments=[self._planes])
        self.nbytes = width * height * 3 // 2
        self._buffers = [ctx.buffer(reserve=self.nbytes) for _ in range(2)]
        self._next = 0  # the buffer the next frame goes into
        self._pending: int | None = None  # the buffer holding a frame not yet returned

    def push(self, texture: moderngl.Texture) -> np.ndarray | None:
        """Convert the frame in ``texture``; return the previous frame's bytes, if any."""
        ctx = get_context()
        previous = ctx.fbo
        try:
            self._framebuffer.use()
            ctx.disable(moderngl.DEPTH_TEST | moderngl.BLEND | moderngl.CULL_FACE)
            texture.use(0)
            for vao, viewport in zip(self._vaos, self._viewports, strict=True):
                self._framebuffer.viewport = viewport
                vao.render(moderngl.TRIANGLES, vertices=3)
            self._framebuffer.viewport = (0, 0, *self._planes.size)
            buffer = self._buffers[self._next]
            self._framebuffer.read_into(buffer, components=4, dtype="f1")
        finally:
            if previous is not None:
                previous.use()
        done, self._pending = self._pending, self._next
        self._next = 1 - self._next
        return None if done is None else self._take(done)

    def flush(self) -> np.ndarray | None:
        """The bytes of the last frame pushed (None if there is none left)."""
        done, self._pending = self._pending, None
        return None if done is None else self._take(done)

    def _take(self, index: int) -> np.ndarray:
        return np.frombuffer(self._buffers[index].read(), dtype=np.uint8)

    def release(self) -> None:
        parking_framebuffer().use()  # never leave a deleted framebuffer bound
        for buffer in self._buffers:
            buffer.release()
        self._framebuffer.release()
        self._planes.release()
        for vao, program in zip(self._vaos, self._programs, strict=True):
            vao.release()
            program.release()


def yuv420p_frames(
    textures: Iterable[moderngl.Texture], size: tuple[int, int]
) -> Iterator[np.ndarray]:
    """The yuv420p bytes of each frame that ``textures`` yields (drawn by the time it
    yields the texture), one frame late: the next frame is asked for (drawn) before the
    previous one is read back."""
    reader = Yuv420Reader(size)
    try:
        for texture in textures:
            done = reader.push(texture)
            if done is not None:
                yield done
        last = reader.flush()
        if last is not None:
            yield last
    finally:
        reader.release()
