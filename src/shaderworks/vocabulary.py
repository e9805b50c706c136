"""The one vocabulary of shaderworks: every name a user can write, defined once.

Stages and their macros, draw primitives (with their GL modes and what a geometry shader
receives), cull and blend modes, colour formats, texture kinds, filters and wraps, built-in
meshes and mesh file suffixes, and the size limits. The project schema
(:mod:`shaderworks.project.schema`), the command line's ``choices`` and help, the GLSL layer
and the GL layer all read these tables, so they cannot disagree.

The module imports nothing but the standard library: every layer may depend on it.
Enumerations are ``str`` enums (a member equals its name: ``CullMode.BACK == "back"``);
the matching tuples of plain names (``CULL_MODES``...) are what messages and ``choices`` use.
"""

from __future__ import annotations

from collections.abc import Mapping
from enum import Enum
from types import MappingProxyType
from typing import Literal, NamedTuple

# -- limits --------------------------------------------------------------------------------

MAX_SIZE = 16384
"""Largest width or height of an image, target or texture, in pixels (GL_MAX_TEXTURE_SIZE on
llvmpipe and most GPUs)."""
MAX_COLOR_ATTACHMENTS = 8
"""Colour attachments of one target (GL_MAX_DRAW_BUFFERS that GL 3.3+ guarantees)."""
MAX_GEOMETRY_VERTICES_OUT = 1024
"""GL_MAX_GEOMETRY_OUTPUT_VERTICES on Mesa llvmpipe (and the GL 4.x minimum is 256)."""
MAX_GEOMETRY_TOTAL_OUTPUT_COMPONENTS = 1024
"""GL_MAX_GEOMETRY_TOTAL_OUTPUT_COMPONENTS that every GL 3.2+ driver offers (llvmpipe: 1024)."""
MAX_LAYERS = 2048
"""Layers of a layered target (GL_MAX_ARRAY_TEXTURE_LAYERS that GL 4.5 guarantees)."""

# -- shader stages -------------------------------------------------------------------------


class Stage(str, Enum):
    """A programmable stage, in pipeline order."""

    VERTEX = "vertex"
    GEOMETRY = "geometry"
    FRAGMENT = "fragment"

    @property
    def macro(self) -> str:
        """The macro a combined file tests for this stage (``#ifdef VERTEX_SHADER``)."""
        return STAGE_MACROS[self.value]


StageName = Literal["vertex", "geometry", "fragment"]
STAGES: tuple[StageName, ...] = ("vertex", "geometry", "fragment")
STAGE_MACROS: Mapping[str, str] = MappingProxyType(
    {"vertex": "VERTEX_SHADER", "geometry": "GEOMETRY_SHADER", "fragment": "FRAGMENT_SHADER"}
)
"""Stage -> the macro defined while compiling it (reserved: a user cannot ``-D`` them)."""
STAGE_SUFFIXES: Mapping[str, str] = MappingProxyType(
    {"vertex": ".vert", "geometry": ".geom", "fragment": ".frag"}
)
"""The conventional file suffix of each stage."""

# -- draw primitives -----------------------------------------------------------------------


class PrimitiveInfo(NamedTuple):
    """One draw primitive: its name, GL mode, and what a geometry shader receives for it."""

    name: str
    gl_mode: int  # the GL enum value (GL_TRIANGLES == 0x4); moderngl uses the same numbers
    gs_input: str  # the geometry shader's input layout qualifier for this primitive
    gs_vertices: int  # gl_in.length() in a geometry shader
    adjacency: bool


PRIMITIVE_TABLE: tuple[PrimitiveInfo, ...] = (
    PrimitiveInfo("points", 0x0, "points", 1, False),
    PrimitiveInfo("lines", 0x1, "lines", 2, False),
    PrimitiveInfo("line_strip", 0x3, "lines", 2, False),
    PrimitiveInfo("line_loop", 0x2, "lines", 2, False),
    PrimitiveInfo("triangles", 0x4, "triangles", 3, False),
    PrimitiveInfo("triangle_strip", 0x5, "triangles", 3, False),
    PrimitiveInfo("triangle_fan", 0x6, "triangles", 3, False),
    PrimitiveInfo("lines_adjacency", 0xA, "lines_adjacency", 4, True),
    PrimitiveInfo("line_strip_adjacency", 0xB, "lines_adjacency", 4, True),
    PrimitiveInfo("triangles_adjacency", 0xC, "triangles_adjacency", 6, True),
    PrimitiveInfo("triangle_strip_adjacency", 0xD, "triangles_adjacency", 6, True),
)
PRIMITIVE_INFO: Mapping[str, PrimitiveInfo] = MappingProxyType({p.name: p for p in PRIMITIVE_TABLE})
PRIMITIVES: tuple[str, ...] = tuple(p.name for p in PRIMITIVE_TABLE)
ADJACENCY_PRIMITIVES: tuple[str, ...] = tuple(p.name for p in PRIMITIVE_TABLE if p.adjacency)
GL_MODES: Mapping[str, int] = MappingProxyType({p.name: p.gl_mode for p in PRIMITIVE_TABLE})
"""Primitive name -> GL enum value (``moderngl.TRIANGLES`` etc. have the same values)."""
PRIMITIVE_BY_GL_MODE: Mapping[int, str] = MappingProxyType(
    {p.gl_mode: p.name for p in PRIMITIVE_TABLE}
)
PRIMITIVE_INPUTS: Mapping[str, tuple[int, str]] = MappingProxyType(
    {p.name: (p.gs_vertices, p.gs_input) for p in PRIMITIVE_TABLE}
)
"""Primitive -> (vertices a geometry shader receives, its input layout qualifier)."""
PRIMITIVE_CLASS: Mapping[str, str] = MappingProxyType({p.name: p.gs_input for p in PRIMITIVE_TABLE})
"""Primitive -> what a geometry shader receives for it (its input layout qualifier)."""

# functional Enum: members come from the table; mypy wants them spelled out (a literal list)
Primitive = Enum(  # type: ignore[misc]
    "Primitive", [(p.name.upper(), p.name) for p in PRIMITIVE_TABLE], type=str
)
Primitive.__doc__ = "A draw primitive (glDrawArrays mode)."


class GeometryInput(str, Enum):
    """What a geometry shader receives (``layout(triangles) in;``)."""

    POINTS = "points"
    LINES = "lines"
    LINES_ADJACENCY = "lines_adjacency"
    TRIANGLES = "triangles"
    TRIANGLES_ADJACENCY = "triangles_adjacency"


class GeometryOutput(str, Enum):
    """What a geometry shader emits (``layout(triangle_strip, max_vertices = 4) out;``)."""

    POINTS = "points"
    LINE_STRIP = "line_strip"
    TRIANGLE_STRIP = "triangle_strip"


GEOMETRY_INPUTS: tuple[str, ...] = tuple(g.value for g in GeometryInput)
"""Input layout qualifiers of a geometry shader."""
GEOMETRY_INPUT_VERTICES: Mapping[str, int] = MappingProxyType(
    {name: PRIMITIVE_INFO[name].gs_vertices for name in GEOMETRY_INPUTS}
)
GEOMETRY_OUTPUTS: tuple[str, ...] = tuple(g.value for g in GeometryOutput)
"""Output layout qualifiers of a geometry shader."""


# -- render state --------------------------------------------------------------------------


class CullMode(str, Enum):
    """Which faces are culled: none, the back faces, or the front faces."""

    NONE = "none"
    BACK = "back"
    FRONT = "front"


class BlendMode(str, Enum):
    """How a pass combines its colour with what the target holds."""

    NONE = "none"
    ALPHA = "alpha"  # src * a + dst * (1 - a)
    ADDITIVE = "additive"  # src + dst
    MULTIPLY = "multiply"  # src * dst


# The same names as types, for annotations (tests check they match the enums).
CullModeName = Literal["none", "back", "front"]
BlendModeName = Literal["none", "alpha", "additive", "multiply"]
CULL_MODES: tuple[str, ...] = tuple(m.value for m in CullMode)
BLEND_MODES: tuple[str, ...] = tuple(m.value for m in BlendMode)

# -- colour formats ------------------------------------------------------------------------


class ColorFormat(NamedTuple):
    """A colour attachment format: components and moderngl dtype (``f1``, ``f2``, ``f4``)."""

    components: int
    dtype: str


COLOR_FORMATS: Mapping[str, ColorFormat] = MappingProxyType(
    {
        "r8": ColorFormat(1, "f1"),
        "rg8": ColorFormat(2, "f1"),
        "rgba8": ColorFormat(4, "f1"),
        "r16f": ColorFormat(1, "f2"),
        "rg16f": ColorFormat(2, "f2"),
        "rgba16f": ColorFormat(4, "f2"),
        "r32f": ColorFormat(1, "f4"),
        "rg32f": ColorFormat(2, "f4"),
        "rgba32f": ColorFormat(4, "f4"),
    }
)
"""Colour attachment format -> (components, moderngl dtype). Three-component formats are
left out on purpose: GL does not require them to be renderable."""
DEFAULT_COLOR_FORMAT = "rgba32f"

# functional Enum built from COLOR_FORMATS (mypy wants a literal member list)
ColorFormatName = Enum(  # type: ignore[misc]
    "ColorFormatName", [(name.upper(), name) for name in COLOR_FORMATS], type=str
)
ColorFormatName.__doc__ = "A colour attachment format: r, rg or rgba, 8-bit or 16/32-bit float."

# -- textures ------------------------------------------------------------------------------


class TextureKind(str, Enum):
    """A sampled texture: an image (2d), a volume from ``.npy`` (3d), or a cube map."""

    TWO_D = "2d"
    THREE_D = "3d"
    CUBE = "cube"


class TextureFilter(str, Enum):
    """Texture filtering; ``mipmap`` is trilinear with generated mipmaps."""

    LINEAR = "linear"
    NEAREST = "nearest"
    MIPMAP = "mipmap"


class TextureWrap(str, Enum):
    """What texture coordinates outside 0..1 read."""

    REPEAT = "repeat"
    CLAMP = "clamp"  # to the edge
    MIRROR = "mirror"


TextureKindName = Literal["2d", "3d", "cube"]
TextureFilterName = Literal["linear", "nearest", "mipmap"]
TextureWrapName = Literal["repeat", "clamp", "mirror"]
TEXTURE_KINDS: tuple[str, ...] = tuple(k.value for k in TextureKind)
TEXTURE_FILTERS: tuple[str, ...] = tuple(f.value for f in TextureFilter)
TEXTURE_WRAPS: tuple[str, ...] = tuple(w.value for w in TextureWrap)
CUBE_FACES: tuple[str, ...] = ("+x", "-x", "+y", "-y", "+z", "-z")
"""Cube map faces in GL order (layer index = position here)."""

# -- meshes --------------------------------------------------------------------------------

BUILTIN_MESHES: tuple[str, ...] = (
    "plane",
    "quad",
    "cube",
    "sphere",
    "icosphere",
    "torus",
    "cylinder",
    "vase",
    "knot",
)
"""Names accepted by ``load_mesh`` besides file paths (the generators are in scene/shapes.py)."""
NO_MESH = "none"
"""The project file's mesh name for attribute-less draws (``gl_VertexID``)."""
MESH_FORMATS: tuple[str, ...] = (".obj", ".ply", ".stl", ".off", ".glb", ".gltf")
"""Mesh file suffixes that can be read (through trimesh)."""

__all__ = [
    "ADJACENCY_PRIMITIVES",
    "BLEND_MODES",
    "BUILTIN_MESHES",
    "COLOR_FORMATS",
    "CUBE_FACES",
    "CULL_MODES",
    "DEFAULT_COLOR_FORMAT",
    "GEOMETRY_INPUTS",
    "GEOMETRY_INPUT_VERTICES",
    "GEOMETRY_OUTPUTS",
    "GL_MODES",
    "MAX_COLOR_ATTACHMENTS",
    "MAX_GEOMETRY_TOTAL_OUTPUT_COMPONENTS",
    "MAX_GEOMETRY_VERTICES_OUT",
    "MAX_LAYERS",
    "MAX_SIZE",
    "MESH_FORMATS",
    "NO_MESH",
    "PRIMITIVES",
    "PRIMITIVE_BY_GL_MODE",
    "PRIMITIVE_CLASS",
    "PRIMITIVE_INFO",
    "PRIMITIVE_INPUTS",
    "PRIMITIVE_TABLE",
    "STAGES",
    "STAGE_MACROS",
    "STAGE_SUFFIXES",
    "TEXTURE_FILTERS",
    "TEXTURE_KINDS",
    "TEXTURE_WRAPS",
    "BlendMode",
    "BlendModeName",
    "ColorFormat",
    "ColorFormatName",
    "CullMode",
    "CullModeName",
    "GeometryInput",
    "GeometryOutput",
    "Primitive",
    "PrimitiveInfo",
    "Stage",
    "StageName",
    "TextureFilter",
    "TextureFilterName",
    "TextureKind",
    "TextureKindName",
    "TextureWrap",
    "TextureWrapName",
]
