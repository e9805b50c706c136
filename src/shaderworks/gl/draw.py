"""Drawing one pass: mesh buffers, attribute binding, uniform feeding, pipeline state."""

from __future__ import annotations

import warnings
import weakref
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import moderngl
import numpy as np

from shaderworks.errors import InputError, MeshError, UniformError, did_you_mean
from shaderworks.gl.blocks import feed_uniform_blocks
from shaderworks.gl.context import get_context
from shaderworks.gl.gltypes import is_sampler
from shaderworks.gl.program import CompiledProgram, UniformInfo
from shaderworks.gl.session import session
from shaderworks.gl.targets import RenderTarget
from shaderworks.scene.frame import (
    BUILTIN_UNIFORMS,
    FrameMatrices,
    builtin_fill,
    builtin_value,
)
from shaderworks.scene.mesh import Mesh
from shaderworks.scene.primitives import index_buffer
from shaderworks.uniform_values import GLSL_TYPES, MATRIX_SHAPES, coerce_uniform
from shaderworks.vocabulary import (
    GL_MODES,
    PRIMITIVE_BY_GL_MODE,
    PRIMITIVE_CLASS,
    BlendMode,
    CullMode,
)

MODES: Mapping[str, int] = GL_MODES  # primitive name -> GL mode, from the one vocabulary

# Which mesh array an attribute name reads (see _attribute_array for the matching rules).
ATTRIBUTE_ALIASES: dict[str, tuple[str, ...]] = {
    "positions": (
        "vPosition",
        "position",
        "Position",
        "aPosition",
        "a_position",
        "in_position",
        "inPosition",
        "in_Position",
        "vertex_modelSpace",
        "sw_Vertex",
        "pos",
    ),
    "normals": (
        "vNormal",
        "normal",
        "Normal",
        "aNormal",
        "a_normal",
        "in_normal",
        "inNormal",
        "normal_modelSpace",
        "sw_Normal",
    ),
    "uvs": (
        "vTexCoord",
        "texcoord",
        "TexCoord",
        "uv",
        "vUV",
        "aTexCoord",
        "a_texcoord",
        "in_texcoord",
        "in_uv",
        "sw_MultiTexCoord0",
    ),
    "tangents": ("vTangent", "tangent", "aTangent", "a_tangent", "in_tangent"),
    "colors": ("vColor", "color", "aColor", "a_color", "in_color", "sw_Color"),
}
LOCATION_CONVENTION = {0: "positions", 1: "normals", 2: "uvs", 3: "tangents", 4: "colors"}
_NAME_TO_ARRAY = {alias: array for array, names in ATTRIBUTE_ALIASES.items() for alias in names}
# The words tutorials and engines build attribute names from (LearnOpenGL aPos/aTexCoords,
# opengl-tutorial vertexPosition_modelspace/vertexUV, three.js position/uv, glslViewer
# a_position/a_texcoord, in_Position/in_Color, MDN aVertexPosition/aTextureCoord), lower case.
ATTRIBUTE_WORDS: dict[str, tuple[str, ...]] = {
    "positions": ("position", "pos", "vertex", "vert"),
    "normals": ("normal", "norm", "nrm"),
    "uvs": ("texcoord", "texturecoord", "texturecoordinate", "uv", "tex", "multitexcoord"),
    "tangents": ("tangent",),
    "colors": ("color", "colour", "col"),
}
_WORD_TO_ARRAY = {word: array for array, words in ATTRIBUTE_WORDS.items() for word in words}
_LOWER_TO_ARRAY = {alias.lower(): array for alias, array in _NAME_TO_ARRAY.items()}
# Peeled off a lower-cased name (underscores dropped) before looking its word up: a prefix
# or two (a + vertex + position), then a space suffix, a set number and a plural s.
_ATTRIBUTE_PREFIXES = ("attribute", "attrib", "attr", "vertex", "vtx", "in", "a", "v")
_ATTRIBUTE_SUFFIXES = ("modelspace", "objectspace", "worldspace", "os", "ms")
_ARRAY_FORMATS = {"positions": "3f", "normals": "3f", "uvs": "2f", "tangents": "4f", "colors": "4f"}


_BLEND_FUNCTIONS: dict[BlendMode, tuple[int, int]] = {
    BlendMode.ALPHA: (moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA),
    BlendMode.ADDITIVE: (moderngl.ONE, moderngl.ONE),
    BlendMode.MULTIPLY: (moderngl.DST_COLOR, moderngl.ZERO),
}


@dataclass
class PassState:
    """Fixed-function state for one pass."""

    clear: tuple[float, float, float, float] | None = (0.0, 0.0, 0.0, 0.0)
    clear_depth: bool = True
    depth_test: bool = True
    depth_write: bool = True
    cull: str = CullMode.NONE.value  # a vocabulary CullMode
    blend: str = BlendMode.NONE.value  # a vocabulary BlendMode
    point_size: float = 1.0


class MeshBuffers:
    """GPU copies of a mesh's arrays and of its index buffer per primitive.

    Holds the mesh only weakly: the copies belong to the mesh's lifetime (a :class:`Mesh` is
    immutable, so they never go stale) and leave the session's cache when it dies.
    """

    def __init__(self, mesh: Mesh) -> None:
        self._ctx = get_context()
        self._mesh = weakref.ref(mesh)
        self.vbos: dict[str, moderngl.Buffer] = {}
        self.indices: dict[str, moderngl.Buffer] = {}
        self.counts: dict[str, int] = {}

    @property
    def mesh(self) -> Mesh:
        mesh = self._mesh()
        if mesh is None:  # cannot happen while a caller passes the mesh in
            raise InputError("the mesh of these buffers no longer exists")
        return mesh

    def belongs_to(self, mesh: Mesh) -> bool:
        return self._mesh() is mesh

    def vbo(self, array_name: str) -> moderngl.Buffer:
        buffer = self.vbos.get(array_name)
        if buffer is None:
            mesh = self.mesh
            data = getattr(mesh, array_name, None)
            if data is None:
                count = len(mesh.positions)
                width = 4 if array_name in ("colors", "tangents") else 3
                data = np.ones((count, width), dtype=np.float32)
                if array_name == "tangents":
                    data[:, 1:3] = 0.0  # +x tangent, handedness +1
            buffer = self._ctx.buffer(np.ascontiguousarray(data, dtype=np.float32).tobytes())
            self.vbos[array_name] = buffer
        return buffer

    def index(self, primitive: str) -> tuple[moderngl.Buffer, int]:
        buffer = self.indices.get(primitive)
        if buffer is None:
            mesh = self.mesh
            if mesh.sequential:
                # an attribute-less draw (mesh = "none"): vertices 0..N-1 in any primitive
                data = np.arange(mesh.vertex_count, dtype=np.uint32)
            else:
                data = np.ascontiguousarray(index_buffer(mesh, primitive), dtype=np.uint32)
            # GL buffers cannot be empty; an empty index list is refused by vertex_array()
            buffer = self._ctx.buffer(data.tobytes() or bytes(4))
            self.indices[primitive] = buffer
            self.counts[primitive] = int(data.size)
        return buffer, self.counts[primitive]


def _mesh_nbytes(mesh: Mesh) -> int:
    """What the GPU copies of a mesh take, about (every attribute array and the triangles)."""
    return mesh.vertex_count * 4 * (3 + 3 + 2 + 4 + 4) + mesh.indices.nbytes


def _forget_mesh(key: int) -> None:
    # runs when the mesh dies (any thread): only drops references, the GL work is deferred
    session().forget_mesh(key)


def mesh_buffers(mesh: Mesh) -> MeshBuffers:
    """The GPU copies of ``mesh``, uploaded once while the mesh lives (and stays cached)."""
    cache = session().meshes
    key = id(mesh)
    entry = cache.get(key)
    if entry is not None and entry.belongs_to(mesh):
        return entry
    entry = MeshBuffers(mesh)
    weakref.finalize(mesh, _forget_mesh, key)
    cache.put(key, entry, _mesh_nbytes(mesh))
    return entry


def _attribute_word(word: str, prefixes: int = 2) -> str | None:
    """The array a peeled lower-case name means: the word itself, or with one prefix gone."""
    for end in ("", *_ATTRIBUTE_SUFFIXES):
        if not word.endswith(end):
            continue
        stem = word[: len(word) - len(end)] if end else word
        stem = stem.removesuffix("0")  # uv0, texcoord0: the first set
        for candidate in (stem, stem.removesuffix("s")):  # aTexCoords, normals
            if candidate in _WORD_TO_ARRAY:
                return _WORD_TO_ARRAY[candidate]
    if prefixes:
        for prefix in _ATTRIBUTE_PREFIXES:
            if word.startswith(prefix) and len(word) > len(prefix):
                found = _attribute_word(word[len(prefix) :], prefixes - 1)
                if found is not None:
                    return found
    return None


def attribute_array(name: str) -> str | None:
    """The mesh array a vertex attribute called ``name`` reads, or None (go by location).

    The first rule that answers wins, so a name shaderworks already knew keeps its meaning:
    1. the exact name in :data:`ATTRIBUTE_ALIASES` (``pos``, ``vTexCoord``, ``sw_Color``);
    2. the same name in any case (``IN_POSITION``, ``A_Normal``);
    3. its word once decorations are peeled off, in any case with underscores dropped:
       up to two prefixes of ``a``/``in``/``v``/``attr``/``vertex``, then a space suffix
       (``_modelspace``), a trailing ``0`` and a plural ``s``: ``aTexCoords``,
       ``vertexPosition_modelspace``, ``aVertexColor``, ``a_uv0``. The word left must be
       one of :data:`ATTRIBUTE_WORDS` exactly (no substrings: ``aOffset``,
       ``instancePos2`` and ``aBitangent`` mean nothing and go by location).
    No lower-case name of the table and no word belongs to two arrays (a test checks), so
    the case-insensitive rules cannot disagree with each other.
    """
    if name in _NAME_TO_ARRAY:
        return _NAME_TO_ARRAY[name]
    lower = name.lower()
    if lower in _LOWER_TO_ARRAY:
        return _LOWER_TO_ARRAY[lower]
    word = lower.replace("_", "")
    return _attribute_word(word) if word else None


def _attribute_source(name: str, attribute: moderngl.Attribute) -> str:
    array = attribute_array(name)
    if array is not None:
        return array
    if attribute.location in LOCATION_CONVENTION:
        return LOCATION_CONVENTION[attribute.location]
    known = ", ".join(names[0] for names in ATTRIBUTE_ALIASES.values())
    raise InputError(
        f"vertex attribute {name!r} (location {attribute.location}) has no mesh data",
        hint=f"name it {known}, or give it layout(location = 0..4)",
    )


def check_geometry_input(
    compiled: CompiledProgram,
    primitive: str,
    *,
    place: str = "primitive",
    option: str = "--primitive on the command line",
) -> None:
    """Refuse a draw whose primitive is not what the geometry shader takes as input.

    OpenGL answers ``layout(triangles) in;`` drawn as points with GL_INVALID_OPERATION and
    draws nothing; read the linked program's input layout and say so before the draw.
    ``place`` and ``option`` say where the primitive was chosen (a project's pass key).
    """
    gs_input = compiled.program.geometry_input if "geometry" in compiled.stages else None
    if gs_input is None or primitive not in PRIMITIVE_CLASS:
        return
    takes = PRIMITIVE_BY_GL_MODE.get(gs_input)
    gives = PRIMITIVE_CLASS[primitive]
    if takes is None or takes == gives:
        return
    fitting = [name for name, kind in PRIMITIVE_CLASS.items() if kind == takes]
    stage = compiled.stages.get("geometry")
    shader = f"the geometry shader {stage.name}" if stage is not None else "the geometry shader"
    raise InputError(
        f"{shader} takes {takes} (layout({takes}) in;) but the draw sends it {gives} "
        f"(primitive {primitive}): OpenGL would draw nothing",
        place=place,
        hint=f"draw with primitive {' or '.join(fitting)} ({option}), "
        f"or declare layout({gives}) in; in the geometry shader",
    )


def vertex_array(
    compiled: CompiledProgram, mesh: Mesh, primitive: str
) -> tuple[moderngl.VertexArray, int]:
    """The VAO binding this mesh to this program for ``primitive`` (cached per program)."""
    if primitive not in MODES:
        raise InputError(
            f"unknown primitive {primitive!r}",
            hint="use one of " + ", ".join(MODES),
        )
    cache = session().vertex_arrays
    key = (id(compiled.program), id(mesh), primitive)
    cached = cache.get(key)
    # the entry holds the program (so its id is not reused) and the mesh weakly
    if cached is not None and cached[2]() is mesh and cached[0].program is compiled.program:
        return cached[0], cached[1]
    check_geometry_input(compiled, primitive)
    if mesh.vertex_count == 0:
        raise MeshError(
            "the mesh has no vertices", place=f"mesh {mesh.name!r}", hint="give it positions"
        )
    buffers = mesh_buffers(mesh)
    content = []
    for name, attribute in compiled.attributes.items():
        if name.startswith("gl_"):
            continue
        array = _attribute_source(name, attribute)
        content.append((buffers.vbo(array), _ARRAY_FORMATS[array], name))
    index, count = buffers.index(primitive)
    if count == 0:
        raise MeshError(
            f"the mesh has nothing to draw as {primitive} ({mesh.triangle_count} triangles)",
            place=f"mesh {mesh.name!r}",
            hint="give it triangles (indices), or draw its vertices as points",
        )
    vao = get_context().vertex_array(compiled.program, content, index, index_element_size=4)
    cache.put(key, (vao, count, weakref.ref(mesh)))
    return vao, count


def _upload(member: moderngl.Uniform, glsl_type: str, value: object) -> None:
    if glsl_type.startswith("mat") and isinstance(value, np.ndarray):
        rows = {"mat2": 2, "mat3": 3, "mat4": 4}.get(glsl_type)
        matrix = value[:rows, :rows] if rows else value
        # NumPy matrices are in maths (row) order; GL wants columns.
        member.write(np.ascontiguousarray(matrix.T, dtype=np.float32).tobytes())
    else:
        member.value = value


_COERCED: dict[tuple[object, ...], object] = {}


def _coerced(name: str, raw: object, glsl_type: str, length: int, place: str) -> object:
    """coerce_uniform, remembered for hashable values (a render loop repeats most of them)."""
    try:
        key = (name, raw, type(raw), glsl_type, length)
        hit = _COERCED.get(key)
    except TypeError:  # lists and arrays are not hashable
        return coerce_uniform(name, raw, glsl_type, length, place=place)
    if hit is None:
        hit = coerce_uniform(name, raw, glsl_type, length, place=place)
        if len(_COERCED) > 4096:
            _COERCED.clear()
        _COERCED[key] = hit
    return hit


def _builtin_plan(compiled: CompiledProgram) -> list[tuple[str, UniformInfo, str]]:
    """The built-in uniforms this program uses: (name, its uniform, the type we compute).

    Worked out once per program and kept on it. A built-in declared with a type that no
    value of ours fits (``uniform bool Time``, ``uniform mat4 Mouse``, an array) is left out
    with a warning that names it, instead of silently staying 0.
    """
    if compiled.builtin_plan is not None:
        return compiled.builtin_plan
    plan: list[tuple[str, UniformInfo, str]] = []
    for name, info in compiled.uniforms.items():
        if name not in BUILTIN_UNIFORMS:
            continue
        fed_type = BUILTIN_UNIFORMS[name][0]
        if fed_type != info.glsl_type and not builtin_fits(
            fed_type, info.glsl_type, info.array_length
        ):
            warnings.warn(
                f"built-in uniform {name!r} is declared {_declared(info)} but shaderworks "
                f"feeds it as {fed_type}, which does not fit: it is left at 0 (declare it "
                f"{fed_type}, or give it a value with --set / uniforms)",
                stacklevel=4,
            )
            continue
        plan.append((name, info, fed_type))
    vertex = compiled.stages.get("vertex")
    fullscreen = vertex is not None and vertex.name.startswith("<fullscreen")
    if (
        fullscreen
        and "ProjectionMatrix" in compiled.uniforms
        and ("CameraMatrix" not in compiled.uniforms)
    ):
        # the lecture's rule (world-to-clip when CameraMatrix is unused) is meant for mesh
        # passes; a screen-space pass projecting camera-space points wants the projection alone
        warnings.warn(
            "ProjectionMatrix in this fullscreen pass includes the camera (projection * view: "
            "the lecture's rule when CameraMatrix is unused); to project camera-space points "
            "(SSAO, screen-space effects) declare uniform mat4 projection (the projection "
            "alone), or use CameraMatrix too",
            stacklevel=4,
        )
    compiled.builtin_plan = plan
    return plan


def _declared(info: UniformInfo) -> str:
    return f"{info.glsl_type}[{info.array_length}]" if info.array_length > 1 else info.glsl_type


def builtin_fits(fed_type: str, declared_type: str, array_length: int = 1) -> bool:
    """Whether :func:`fit_builtin` can turn a ``fed_type`` value into ``declared_type``."""
    if array_length > 1:
        return False
    if fed_type in MATRIX_SHAPES or declared_type in MATRIX_SHAPES:
        return declared_type in _SQUARE and fed_type in _SQUARE
    fed = GLSL_TYPES.get(fed_type)
    declared = GLSL_TYPES.get(declared_type)
    return bool(fed and declared and declared[0] in _NUMBER_CASTS and fed[0] in "fi")


_SQUARE = {"mat2": 2, "mat3": 3, "mat4": 4}


def _to_uint(value: object) -> int:
    return max(0, int(value))  # type: ignore[call-overload]  # a number of ours


_NUMBER_CASTS: dict[str, Callable[[Any], float | int]] = {
    "f": float,
    "d": float,
    "i": int,
    "u": _to_uint,
}


def fit_builtin(name: str, value: object, fed_type: str, declared_type: str) -> object:
    """A built-in's value in the type the shader declared (see :func:`builtin_fits`).

    Vectors are truncated (``vec2 iResolution`` gets width and height) or extended with
    :func:`~shaderworks.scene.frame.builtin_fill` (``vec4 LightPos`` gets w = 1); numbers
    are converted (``int Time`` gets whole seconds); a mat4 declared mat3 gets its upper-left
    block, a mat3 declared mat4 sits in the identity.
    """
    if declared_type in _SQUARE:
        matrix = np.asarray(value, dtype=np.float64)
        n = _SQUARE[declared_type]
        if n <= matrix.shape[0]:
            return matrix[:n, :n]
        grown = np.eye(n)
        grown[: matrix.shape[0], : matrix.shape[1]] = matrix
        return grown
    kind, count = GLSL_TYPES[declared_type]
    cast = _NUMBER_CASTS[kind]
    numbers = [value] if GLSL_TYPES[fed_type][1] == 1 else list(value)  # type: ignore[call-overload]
    numbers = (numbers + [builtin_fill(name)] * count)[:count]
    converted = [cast(v) for v in numbers]
    return converted[0] if count == 1 else tuple(converted)


_TEXTURE_TYPES = (
    moderngl.Texture,
    moderngl.TextureArray,
    moderngl.TextureCube,
    moderngl.Texture3D,
)


def is_texture(value: object) -> bool:
    """True for a moderngl texture that a sampler uniform can be bound to."""
    return isinstance(value, _TEXTURE_TYPES)


def sampler_value_error(
    name: str, value: object, glsl_type: str, place: str | None
) -> UniformError:
    """The error for a sampler given a value that is neither a file path nor a texture."""
    return UniformError(
        f"{name} is a {glsl_type}: a sampler takes an image file path or a texture, "
        f"got {type(value).__name__} {value!r}"[:300],
        place=place,
        hint=f'give {name} a file, e.g. {name} = "texture.png" (a sampler\'s texture unit '
        "is chosen by shaderworks)",
    )


def unfed_uniforms(
    compiled: CompiledProgram, values: Mapping[str, object], textures: Mapping[str, object]
) -> list[str]:
    """Active uniforms nothing gives a value: not set, not fed by shaderworks, no ``// @ui``
    default (they read 0), and samplers with no texture bound. A shader from another tool
    that renders black usually has one (``objectColor`` in LearnOpenGL's first lighting
    chapter)."""
    given = {compiled.renamed.get(k, k) for k in values}
    fed = {name for name, _info, _type in _builtin_plan(compiled)}
    sizes = texture_size_uniforms(compiled)  # 0 while their sampler has no texture, which
    out: list[str] = []  # is reported with the sampler itself
    for name, info in compiled.uniforms.items():
        if name in given or name in fed or name in sizes:
            continue
        if is_sampler(info.glsl_type):
            if textures.get(name) is None:
                out.append(name)
            continue
        control = compiled.controls.get(name)
        if control is not None and control.default is not None:
            continue
        out.append(name)
    return sorted(out)


def _depth_compare_for(texture: object, sampler_type: str) -> None:
    """A depth texture read by a ``sampler2DShadow`` compares (``<=``); read by a plain
    ``sampler2D`` it must not, or the sampler reads comparison results, not depths
    (moderngl makes depth textures with comparison on)."""
    if not isinstance(texture, moderngl.Texture) or not texture.depth:
        return
    wanted = "<=" if "Shadow" in sampler_type else ""
    if texture.compare_func != wanted:
        texture.compare_func = wanted


def apply_uniforms(
    compiled: CompiledProgram,
    matrices: FrameMatrices | None,
    values: Mapping[str, object],
    textures: Mapping[str, moderngl.Texture | moderngl.TextureCube | moderngl.TextureArray],
    *,
    place: str = "--set",
    places: Mapping[str, str] | None = None,
) -> None:
    """Set predefined uniforms, the user's values and sampler bindings on the program.

    ``places`` names where each value came from (a project key path), for error messages.
    """
    active = compiled.uniforms
    if compiled.renamed:
        # Legacy GLSL may use names core GLSL reserves (``texture``); the converter renamed them.
        values = {compiled.renamed.get(k, k): v for k, v in values.items()}
        textures = {compiled.renamed.get(k, k): v for k, v in textures.items()}
    for name, raw in values.items():
        where = places.get(name, place) if places else place
        info = active.get(name)
        if info is None:
            base = name.split("[")[0]
            if base in compiled.declared or name in textures:
                if name not in compiled.declared:
                    continue
                warnings.warn(
                    f"uniform {name!r} is declared but not used by the shader; value ignored",
                    stacklevel=3,
                )
                continue
            hint = did_you_mean(name, list(compiled.declared)) or (
                "declared uniforms: " + (", ".join(sorted(compiled.declared)) or "none")
            )
            raise UniformError(f"no uniform named {name!r} in the shaders", place=where, hint=hint)
        if is_sampler(info.glsl_type):
            continue  # bound below from `textures`
        info.member.value = _coerced(name, raw, info.glsl_type, info.array_length, where)
    for name, control in compiled.controls.items():
        # A shader's own @ui default applies until someone sets the uniform.
        info = active.get(name)
        if control.default is None or info is None or name in values or is_sampler(info.glsl_type):
            continue
        info.member.value = _coerced(
            name, control.default, info.glsl_type, info.array_length, control.place
        )
    if matrices is not None:
        camera_active = "CameraMatrix" in active
        for name, info, fed_type in _builtin_plan(compiled):
            if name in values:
                continue
            value = builtin_value(name, matrices, camera_active=camera_active)
            if fed_type != info.glsl_type:
                value = fit_builtin(name, value, fed_type, info.glsl_type)
            _upload(info.member, info.glsl_type, value)
        feed_uniform_blocks(compiled, matrices)  # layout(std140) uniform Matrices { ... }
    unit = 0
    for name in sorted(active):
        info = active[name]
        if not is_sampler(info.glsl_type):
            continue
        texture = textures.get(name)
        if texture is not None:
            if not is_texture(texture):  # a number would fail deep in moderngl
                where = places.get(name, place) if places else place
                raise sampler_value_error(name, texture, info.glsl_type, where)
            _depth_compare_for(texture, info.glsl_type)
            texture.use(location=unit)
            info.member.value = unit
            unit += 1
    _feed_texture_sizes(compiled, values, textures)
    if matrices is not None:
        _feed_channel_arrays(compiled, float(matrices.state.time), values, textures)


def texture_size_uniforms(compiled: CompiledProgram) -> dict[str, str]:
    """glslViewer's size uniforms of this program: ``uniform vec2 <sampler>Resolution``
    (``u_tex0Resolution`` for ``u_tex0``; a ``vec3`` too) -> the sampler it measures, and
    Shadertoy's ``iChannelResolution`` / ``iChannelTime`` arrays -> ``iChannel``."""
    out: dict[str, str] = {}
    for name, info in compiled.uniforms.items():
        base = name.removesuffix("Resolution")
        sampler = compiled.uniforms.get(base) if base != name else None
        if sampler is None or not is_sampler(sampler.glsl_type):
            continue
        if info.glsl_type in ("vec2", "vec3") and info.array_length == 1:
            out[name] = base
    for name, glsl_type in _CHANNEL_ARRAYS.items():
        channel = compiled.uniforms.get(name)
        if channel is not None and channel.glsl_type == glsl_type:
            out[name] = "iChannel"
    return out


def _feed_texture_sizes(
    compiled: CompiledProgram, values: Mapping[str, object], textures: Mapping[str, object]
) -> None:
    """glslViewer's ``uniform vec2 <sampler>Resolution`` (``u_tex0Resolution`` for
    ``u_tex0``): the bound texture's width and height (a ``vec3`` also gets its depth, or
    1), unless the user set it. Left alone (0) where no texture is bound."""
    for size_name, name in texture_size_uniforms(compiled).items():
        texture = textures.get(name)
        if size_name in values or not is_texture(texture) or name == "iChannel":
            continue
        info = compiled.uniforms[size_name]
        width, height, *depth = texture.size  # type: ignore[attr-defined]
        size = (float(width), float(height), float(depth[0]) if depth else 1.0)
        info.member.value = size[: 2 if info.glsl_type == "vec2" else 3]


# Shadertoy's per-channel arrays: what each entry holds, from channel iChannel<i>'s texture
_CHANNEL_ARRAYS = {"iChannelResolution": "vec3", "iChannelTime": "float"}


def _feed_channel_arrays(
    compiled: CompiledProgram,
    time: float,
    values: Mapping[str, object],
    textures: Mapping[str, object],
) -> None:
    """Shadertoy's ``iChannelTime[4]`` (every channel plays from 0: the time) and
    ``iChannelResolution[4]`` (channel i's texture width, height, depth or 1; zeros where
    no texture is bound), unless the user set them."""
    for name, glsl_type in _CHANNEL_ARRAYS.items():
        info = compiled.uniforms.get(name)
        if info is None or name in values or info.glsl_type != glsl_type:
            continue
        if glsl_type == "float":
            info.member.value = [time] * info.array_length if info.array_length > 1 else time
            continue
        sizes: list[tuple[float, float, float]] = []
        for i in range(info.array_length):
            texture = textures.get(f"iChannel{i}")
            if isinstance(texture, _TEXTURE_TYPES):
                width, height, *depth = texture.size
                sizes.append((float(width), float(height), float(depth[0]) if depth else 1.0))
            else:
                sizes.append((0.0, 0.0, 0.0))
        info.member.value = sizes if info.array_length > 1 else sizes[0]


def apply_state(state: PassState) -> None:
    ctx = get_context()
    flags = moderngl.NOTHING
    if state.depth_test:
        flags |= moderngl.DEPTH_TEST
    if state.cull in (CullMode.BACK, CullMode.FRONT):
        flags |= moderngl.CULL_FACE
        ctx.cull_face = state.cull
    if state.blend != BlendMode.NONE:
        flags |= moderngl.BLEND
        ctx.blend_func = _BLEND_FUNCTIONS[BlendMode(state.blend)]
    flags |= moderngl.PROGRAM_POINT_SIZE
    ctx.enable_only(flags)
    ctx.point_size = state.point_size


def draw(
    compiled: CompiledProgram,
    mesh: Mesh,
    primitive: str,
    target: RenderTarget,
    state: PassState,
    *,
    matrices: FrameMatrices | None,
    uniforms: Mapping[str, object],
    textures: Mapping[str, moderngl.Texture] | None = None,
    place: str = "--set",
    places: Mapping[str, str] | None = None,
    instances: int = 1,
    count_samples: bool = False,
) -> int | None:
    """Clear (as the state says) and draw ``mesh`` into ``target``.

    With ``count_samples`` returns how many samples passed (a GL samples-passed query: 0
    means no fragment was drawn, see :func:`shaderworks.diagnose.coverage_warning`);
    otherwise returns None.
    """
    session().collect()
    vao, count = vertex_array(compiled, mesh, primitive)
    apply_uniforms(compiled, matrices, uniforms, textures or {}, place=place, places=places)
    fbo = target.framebuffer
    fbo.use()
    # glClear honours the depth mask: clear with depth writes on, then take the pass's own
    # (a fullscreen pass does not write depth, but must still clear it).
    fbo.depth_mask = True
    if state.clear is not None:
        fbo.clear(*state.clear, depth=1.0)
    elif state.clear_depth and target.depth is not None:
        # moderngl clears colour with depth; mask colour so only depth is reset. An MRT
        # framebuffer's mask is one (r, g, b, a) per attachment.
        mask = fbo.color_mask
        off = (False, False, False, False)
        fbo.color_mask = tuple(off for _ in mask) if isinstance(mask[0], tuple) else off
        fbo.clear(depth=1.0)
        fbo.color_mask = mask
    fbo.depth_mask = state.depth_write
    fbo.use()  # moderngl hands a changed colour mask to GL only when the framebuffer is used
    apply_state(state)
    if not count_samples:
        vao.render(MODES[primitive], vertices=count, instances=instances)
        return None
    query = _sample_query()
    with query:
        vao.render(MODES[primitive], vertices=count, instances=instances)
    return int(query.samples)


_SAMPLE_QUERIES: dict[int, moderngl.Query] = {}


def _sample_query() -> moderngl.Query:
    """One samples-passed query per context, reused by every draw that counts."""
    ctx = get_context()
    query = _SAMPLE_QUERIES.get(id(ctx))
    if query is None:
        query = _SAMPLE_QUERIES[id(ctx)] = ctx.query(samples=True)
    return query
