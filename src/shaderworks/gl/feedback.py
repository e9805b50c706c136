"""Transform feedback: capture vertex or geometry shader outputs into NumPy arrays."""

from __future__ import annotations

import re
from collections.abc import Mapping

import moderngl
import numpy as np

from shaderworks.errors import GLSLError, InputError
from shaderworks.gl.context import get_context
from shaderworks.gl.draw import MODES, apply_uniforms, vertex_array
from shaderworks.gl.program import CompiledProgram
from shaderworks.gl.session import session
from shaderworks.gl.targets import parking_framebuffer
from shaderworks.image import png_bytes
from shaderworks.scene.frame import FrameMatrices
from shaderworks.scene.mesh import Mesh
from shaderworks.scene.primitives import vertices_per_primitive
from shaderworks.vocabulary import PRIMITIVE_INFO, PRIMITIVE_TABLE

_OUT = re.compile(
    r"\bout\s+(?:(?:flat|smooth|noperspective|highp|mediump|lowp|invariant)\s+)*"
    r"(\w+)\s+(\w+)\s*(?:\[\s*(\d+)\s*\])?\s*;"
)
# type -> (components, NumPy dtype)
_TYPES = {
    "float": (1, "f4"),
    "vec2": (2, "f4"),
    "vec3": (3, "f4"),
    "vec4": (4, "f4"),
    "int": (1, "i4"),
    "ivec2": (2, "i4"),
    "ivec3": (3, "i4"),
    "ivec4": (4, "i4"),
    "uint": (1, "u4"),
    "uvec2": (2, "u4"),
    "uvec3": (3, "u4"),
    "uvec4": (4, "u4"),
    "mat2": (4, "f4"),
    "mat3": (9, "f4"),
    "mat4": (16, "f4"),
}
_BUILTIN_OUTPUTS = {"gl_Position": ("vec4", 1), "gl_PointSize": ("float", 1)}
# A geometry shader's output type -> (captured primitive, vertices per primitive). moderngl
# reports it already as the transform-feedback mode (strips as lines/triangles).
# What a geometry shader's output layout (by GL mode) or a plain draw's primitive is
# captured as: (primitive type, vertices per primitive).
_GS_OUTPUT: dict[int, tuple[str, int]] = {
    PRIMITIVE_INFO[name].gl_mode: (PRIMITIVE_INFO[name].gs_input, PRIMITIVE_INFO[name].gs_vertices)
    for name in ("points", "lines", "line_strip", "triangles", "triangle_strip")
}
_DRAW_OUTPUT: dict[str, tuple[str, int]] = {
    p.name: (p.gs_input, p.gs_vertices) for p in PRIMITIVE_TABLE if not p.adjacency
}


class Capture(dict):
    """Captured varyings by name, each (V, components) in emission order, plus counts."""

    primitives: int
    vertices: int
    primitive_type: str

    def _repr_png_(self) -> bytes:
        """A quick 2D scatter of the captured gl_Position (or first vec) in clip space."""
        name = "gl_Position" if "gl_Position" in self else next(iter(self))
        points = np.asarray(self[name], dtype=np.float32)
        size = 256
        image = np.zeros((size, size, 4), dtype=np.float32)
        image[:, :, 3] = 1.0
        if points.size and points.shape[1] >= 2:
            xy = points[:, :2] / np.where(points.shape[1] == 4, points[:, 3:4], 1.0)
            pix = np.clip(((xy * 0.5 + 0.5) * (size - 1)).round().astype(int), 0, size - 1)
            image[size - 1 - pix[:, 1], pix[:, 0], :3] = 1.0
        return png_bytes(image)


def varying_layout(compiled: CompiledProgram) -> list[tuple[str, int, str]]:
    """(name, components, dtype) of each captured varying, from the last pre-raster stage."""
    stage = compiled.stages.get("geometry") or compiled.stages["vertex"]
    declared: dict[str, tuple[str, int]] = dict(_BUILTIN_OUTPUTS)
    for match in _OUT.finditer(stage.text):
        declared[match.group(2)] = (match.group(1), int(match.group(3) or 1))
    layout = []
    for name in compiled.varyings:
        if name not in declared:
            known = ", ".join(sorted(n for n in declared if not n.startswith("gl_")))
            raise GLSLError(
                f"cannot capture {name!r}: the {stage.stage} shader has no output of that name",
                hint=f"its outputs: {known or 'none'} (and gl_Position)",
            )
        glsl_type, count = declared[name]
        if glsl_type not in _TYPES:
            raise GLSLError(
                f"cannot capture {name!r} of type {glsl_type}", hint="capture scalars/vectors"
            )
        components, dtype = _TYPES[glsl_type]
        layout.append((name, components * count, dtype))
    return layout


def run_capture(
    compiled: CompiledProgram,
    mesh: Mesh,
    primitive: str,
    *,
    matrices: FrameMatrices | None,
    uniforms: Mapping[str, object],
    textures: Mapping[str, moderngl.Texture] | None = None,
    place: str = "uniforms",
    places: Mapping[str, str] | None = None,
    instances: int = 1,
) -> Capture:
    """Draw with rasterisation off and read back what transform feedback wrote."""
    session().collect()
    ctx = get_context()
    layout = varying_layout(compiled)
    stride = sum(components * 4 for _, components, _ in layout)
    vao, count = vertex_array(compiled, mesh, primitive)
    program = compiled.program
    in_primitives = count // vertices_per_primitive(primitive)
    if "geometry" in compiled.stages:
        out_type, per_primitive = _GS_OUTPUT[program.geometry_output]
        # A strip of n vertices gives at most n - 2 triangles of 3 vertices each.
        bound = in_primitives * max(1, program.geometry_vertices) * per_primitive * instances
    else:
        if primitive not in _DRAW_OUTPUT:
            raise InputError(
                f"transform feedback cannot capture {primitive} without a geometry shader",
                hint="add a geometry shader or draw points, lines or triangles",
            )
        out_type, per_primitive = _DRAW_OUTPUT[primitive]
        bound = count * per_primitive * instances
    buffer = ctx.buffer(reserve=max(stride, bound * stride))
    apply_uniforms(compiled, matrices, uniforms, textures or {}, place=place, places=places)
    # A surfaceless context has no default framebuffer; transform feedback draws need one.
    parking_framebuffer().use()
    query = ctx.query(primitives=True)
    with query:
        vao.transform(buffer, mode=MODES[primitive], vertices=count, instances=instances)
    primitives = int(query.primitives)
    vertices = min(primitives * per_primitive, bound)
    # mapping an empty range is an error in GL: read only when something was emitted
    data = buffer.read(size=vertices * stride) if vertices > 0 else b""
    raw = np.frombuffer(data, dtype=np.uint8).reshape(vertices, stride)
    buffer.release()
    result = Capture()
    offset = 0
    for name, components, dtype in layout:
        width = components * 4
        column = np.ascontiguousarray(raw[:, offset : offset + width]).view(dtype)
        result[name] = column.reshape(vertices, components)
        offset += width
    result.primitives = primitives
    result.vertices = vertices
    result.primitive_type = out_type
    return result
