"""The GL side of the object-space ambient-occlusion bake (lecture slides 51-53).

For each direction ``d`` the mesh is drawn orthographically along ``d`` into a per-texel
list of *every* surface layer's height along ``d`` (an A-buffer: an atomic counter and a
fixed number of slots per texel, in shader storage buffers). A compute pass then tests each
bake point against the list of its texel: the point is occluded from ``d`` when a layer
lies above it within the feeler length ``R``. A plain depth map would only give the layer
nearest the outside, which is the wrong occluder as soon as ``R`` is shorter than the mesh.

This module only draws and gathers; choosing directions, checking input and building the
result is :mod:`shaderworks.bake.ao`'s job.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

import moderngl
import numpy as np

from shaderworks.errors import InputError
from shaderworks.gl.context import get_context
from shaderworks.gl.targets import parking_framebuffer
from shaderworks.glsl.source import library_root

_LOCAL_SIZE = 64  # ao_gather.comp's local_size_x


class _GLObject(Protocol):
    def release(self) -> None: ...


def _shader(name: str) -> str:
    return (library_root() / "bake" / name).read_text(encoding="utf-8")


@dataclass(frozen=True)
class LayerView:
    """The orthographic frame of one direction: centre, axes and half extent (world)."""

    center: np.ndarray  # (3,)
    direction: np.ndarray  # (3,) unit, towards the viewer
    right: np.ndarray  # (3,) unit
    up: np.ndarray  # (3,) unit
    half: float
    jitter: tuple[float, float]  # sub-texel shift in NDC units


@dataclass(frozen=True)
class GatherSettings:
    """How a point is tested against its texel's layers (all lengths in world units)."""

    radius: float  # feeler length R
    offset: float  # the query point is lifted this far along its normal
    bias: float  # layers less than this above the (lifted) point are ignored


def _set(program: moderngl.Program | moderngl.ComputeShader, name: str, value: object) -> None:
    if name in program:
        program[name].value = value  # type: ignore[union-attr]


def accumulate_visibility(
    positions: np.ndarray,
    indices: np.ndarray,
    points: np.ndarray,
    normals: np.ndarray,
    views: list[LayerView],
    settings: GatherSettings,
    *,
    size: int,
    layers: int,
    step: Callable[[], None] | None = None,
) -> tuple[np.ndarray, np.ndarray, int]:
    """Cosine-weighted visible and total weights per point over ``views``.

    Returns ``(visible (N,), total (N,), most layers met in one texel)``; when the last is
    above ``layers``, some texels lost layers and the caller should bake again with more.
    ``step`` is called after each direction (a progress bar).
    """
    ctx = get_context()
    limit = int(ctx.info.get("GL_MAX_SHADER_STORAGE_BLOCK_SIZE") or 2**27)
    if size * size * layers * 4 > limit:
        raise InputError(
            f"a {size}x{size} map with {layers} layers per texel needs "
            f"{size * size * layers * 4:,} bytes, more than this driver's "
            f"{limit:,}-byte storage-buffer limit",
            hint="lower the map resolution",
        )
    count = len(points)
    objects: list[_GLObject] = []
    try:
        draw = ctx.program(
            vertex_shader=_shader("ao_layers.vert"), fragment_shader=_shader("ao_layers.frag")
        )
        gather = ctx.compute_shader(_shader("ao_gather.comp"))
        vbo = ctx.buffer(np.ascontiguousarray(positions, np.float32).tobytes())
        ibo = ctx.buffer(np.ascontiguousarray(indices, np.uint32).tobytes())
        vao = ctx.vertex_array(draw, [(vbo, "3f", "aPosition")], index_buffer=ibo)
        color = ctx.renderbuffer((size, size), components=1, dtype="f1")
        fbo = ctx.framebuffer(color_attachments=[color])
        counts = ctx.buffer(reserve=size * size * 4)
        heights = ctx.buffer(reserve=size * size * layers * 4)
        pad = np.zeros((count, 4), np.float32)
        pad[:, :3] = points
        point_buf = ctx.buffer(pad.tobytes())
        pad[:, :3] = normals
        normal_buf = ctx.buffer(pad.tobytes())
        sums = ctx.buffer(reserve=max(count, 1) * 8)
        sums.clear()
        overflow = ctx.buffer(reserve=4)
        overflow.clear()
        objects += [vbo, ibo, vao, color, fbo, counts, heights, point_buf, normal_buf, sums]
        objects += [overflow, draw, gather]

        for program in (draw, gather):
            _set(program, "u_size", size)
            _set(program, "u_layers", layers)
        _set(gather, "u_count", count)
        _set(gather, "u_radius", float(settings.radius))
        _set(gather, "u_offset", float(settings.offset))
        _set(gather, "u_bias", float(settings.bias))
        for binding, buffer in enumerate((counts, heights, point_buf, normal_buf, sums, overflow)):
            buffer.bind_to_storage_buffer(binding)
        groups = (count + _LOCAL_SIZE - 1) // _LOCAL_SIZE

        fbo.use()
        ctx.viewport = (0, 0, size, size)
        ctx.disable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        # Blending on: llvmpipe drops the triangles binned earlier in a 64x64 tile when an
        # "opaque" one covers it whole, side effects (our storage writes) or not; a blended
        # triangle never counts as opaque. The colour itself is never read.
        ctx.enable(moderngl.BLEND)
        ctx.blend_func = (moderngl.ONE, moderngl.ONE)
        for view in views:
            counts.clear()
            for program in (draw, gather):
                _set(program, "u_center", tuple(float(v) for v in view.center))
                _set(program, "u_dir", tuple(float(v) for v in view.direction))
                _set(program, "u_right", tuple(float(v) for v in view.right))
                _set(program, "u_up", tuple(float(v) for v in view.up))
                _set(program, "u_half", float(view.half))
                _set(program, "u_jitter", view.jitter)
            ctx.memory_barrier()
            vao.render(moderngl.TRIANGLES)
            ctx.memory_barrier()
            if groups:
                gather.run(groups)
            ctx.memory_barrier()
            if step is not None:
                step()
        ctx.disable(moderngl.BLEND)
        result = np.frombuffer(sums.read(), np.float32).reshape(-1, 2)[:count]
        most = int(np.frombuffer(overflow.read(), np.uint32)[0])
        return result[:, 0].copy(), result[:, 1].copy(), most
    finally:
        parking_framebuffer().use()  # stays bound while ours is released
        for obj in reversed(objects):
            obj.release()


def rasterise_uvs(
    positions: np.ndarray,
    normals: np.ndarray,
    uvs: np.ndarray,
    indices: np.ndarray,
    size: int,
) -> tuple[np.ndarray, np.ndarray]:
    """World position and normal per texel of a ``size`` x ``size`` map laid out by the UVs.

    Returns ``(position (S, S, 4), normal (S, S, 4))`` float32, row 0 at ``v = 0``; ``w``
    is the number of triangles covering the texel centre (sums of xyz where above 1).
    """
    ctx = get_context()
    objects: list[_GLObject] = []
    try:
        program = ctx.program(
            vertex_shader=_shader("uv_atlas.vert"), fragment_shader=_shader("uv_atlas.frag")
        )
        data = np.hstack(
            [
                np.asarray(positions, np.float32),
                np.asarray(normals, np.float32),
                np.asarray(uvs, np.float32),
            ]
        )
        vbo = ctx.buffer(np.ascontiguousarray(data).tobytes())
        ibo = ctx.buffer(np.ascontiguousarray(indices, np.uint32).tobytes())
        vao = ctx.vertex_array(
            program, [(vbo, "3f 3f 2f", "aPosition", "aNormal", "aUV")], index_buffer=ibo
        )
        position = ctx.texture((size, size), 4, dtype="f4")
        normal = ctx.texture((size, size), 4, dtype="f4")
        fbo = ctx.framebuffer(color_attachments=[position, normal])
        objects += [vbo, ibo, vao, position, normal, fbo, program]
        fbo.use()
        ctx.viewport = (0, 0, size, size)
        fbo.clear(0.0, 0.0, 0.0, 0.0)
        ctx.disable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        ctx.enable(moderngl.BLEND)
        ctx.blend_func = (moderngl.ONE, moderngl.ONE)  # the equation is GL's default, ADD
        vao.render(moderngl.TRIANGLES)
        ctx.disable(moderngl.BLEND)
        shape = (size, size, 4)
        pos = np.frombuffer(fbo.read(components=4, attachment=0, dtype="f4"), np.float32)
        nrm = np.frombuffer(fbo.read(components=4, attachment=1, dtype="f4"), np.float32)
        return pos.reshape(shape).copy(), nrm.reshape(shape).copy()
    finally:
        parking_framebuffer().use()
        for obj in reversed(objects):
            obj.release()
