"""The project file, ``shaderworks.toml``: its format, validation and data model.

A project is a folder holding ``shaderworks.toml`` and the files it names (shaders,
meshes, textures). Every path in the file is relative to that folder and must stay
inside it. :func:`load_project` reads the file, checks all of it against the pydantic
model :class:`~shaderworks.project.fileformat.ProjectFile` (which also gives
:func:`json_schema`, ``shaderworks schema``), and returns a frozen :class:`Project`
(plain dataclasses: defaults applied, paths absolute). The names it accepts (primitives,
formats, modes, limits) come from :mod:`shaderworks.vocabulary`. Every mistake raises
:class:`~shaderworks.errors.ProjectError` naming the file, the key path (``passes[1].cull``,
``targets.gbuffer.colors.normal``; pass indices count from 0), the bad value, what is
accepted, and a did-you-mean hint or an example where one helps. TOML syntax errors carry
``file:line:column``.

The format::

    [project]
    name = "ssao"            # default: the folder's name
    title = "Screen-space AO"  # optional, for the gallery: a readable title (default: name),
    slide = "54-56"          # the lecture slide(s) it implements, and a sentence or two
    description = "..."
    size = [800, 600]        # output width, height; 1..16384 each; default [512, 512]
    frames = 1               # animation length in frames (>= 1)
    fps = 30                 # (0, 1000]
    output = "screen"        # "target" or "target.attachment" (or "target.depth") to save;
                             # default: the last drawing pass's target, first colour

    [camera]                 # optional; without it the runner frames the first pass's mesh
    eye = [0, 0, 3]          # from +z. Defaults as shown.
    target = [0, 0, 0]
    up = [0, 1, 0]
    fov = 45                 # vertical, degrees, (0, 180)
    near = 0.1               # > 0
    far = 100                # > near
    turntable = false        # orbit the eye 360 degrees about `up` over the animation

    [[lights]]               # optional, any number; the first feeds LightPos / LightColor
    position = [2, 2, 4]     # world space (required)
    color = [1, 1, 1]        # or "#rrggbb"
    intensity = 1.0          # >= 0

    [uniforms]               # raw values for every pass; the GL layer coerces them with
    BrickColor = [1.0, 0.3, 0.2]     # the declared GLSL types (shaderworks.uniform_values)
    Light.color = "#ffeedd"  # nested tables become struct members: "Light.color"

    [defines]                # -D for every pass: integers, floats, booleans (1 / 0) or
    QUALITY = 2              # strings (inserted as written). VERTEX_SHADER,
                             # GEOMETRY_SHADER, FRAGMENT_SHADER are reserved.

    [textures.noise]         # textures by name
    kind = "2d"              # "2d" (image or .npy), "3d" (.npy of D,H,W[,C]) or "cube";
                             # default "2d", or "cube" when faces / equirect is given
    file = "noise.png"       # for 2d and 3d
    # faces = ["px.png", "nx.png", "py.png", "ny.png", "pz.png", "nz.png"]
                             # cube: six images, +x, -x, +y, -y, +z, -z
    # equirect = "sky.exr"   # cube: one latitude-longitude image instead of faces
    filter = "linear"        # linear | nearest | mipmap
    wrap = "repeat"          # repeat | clamp | mirror; default repeat (clamp for cube maps)

    [targets.gbuffer]        # off-screen render targets
    size = [800, 600]        # default: project.size; or
    # scale = 0.5            # a factor of project.size (0, 16], rounded, at least 1 pixel
    colors = { position = "rgba32f", normal = "rgba16f", albedo = "rgba8" }
                             # ordered attachments (MRT): location = order, at most 8;
                             # formats: see COLOR_FORMATS; a list of names means rgba32f
                             # each; default: one "color" attachment, rgba32f
    depth = true             # a depth texture, sampleable as "gbuffer.depth"; default true
    layers = 1               # > 1: a layered target (texture array) written via gl_Layer
    cube = false             # true: a cube-map target (6 layers, square size), sampled as
                             # samplerCube; a layered target's pass needs a geometry shader
    feedback = false         # true: keep the previous frame (ping-pong). A pass drawing
                             # into it may sample it and reads the previous frame, as do
                             # passes before its first writer and inputs "NAME.previous" /
                             # "NAME.ATTACHMENT.previous"; frame 0 reads the first writer's
                             # clear colour (zeros when it keeps). 2D targets only.

    [targets.env]            # a cube-map target, drawn in one pass through gl_Layer: its
    cube = true              # pass gets FaceViewProjection[6], centred at CubeCenter (set
    size = [128, 128]        # CubeCenter, CubeNear, CubeFar as the pass's uniforms)

    [[passes]]               # run in the order written, every frame
    name = "gbuffer"         # unique; default "pass<index>"
    vertex = "gbuffer.vert"  # shader files (any suffix; "<shaderworks/...>" names a file of
    geometry = "x.geom"      # the built-in library) ... (geometry is optional)
    fragment = "gbuffer.frag"
    # shader = "all.glsl"    # ... or one combined file, stages behind #ifdef VERTEX_SHADER /
                             # GEOMETRY_SHADER / FRAGMENT_SHADER (the file is scanned for them)
                             # A fragment shader is required unless `capture` is set. A pass
                             # without a vertex shader is a fullscreen pass: the runtime supplies
                             # a vertex shader that draws a quad and passes `out vec2 uv` (0..1).
    mesh = "sphere"          # a built-in (BUILTIN_MESHES) or a mesh file (MESH_SUFFIXES);
                             # default "quad". "none" draws `vertex_count` vertices without
                             # attributes (use gl_VertexID), e.g. for geometry-shader sprites.
    instances = 1            # instanced drawing (gl_InstanceID)
    primitive = "triangles"  # see PRIMITIVES
    target = "gbuffer"       # default "screen" (project.size, one rgba32f colour + depth)
    clear = [0, 0, 0, 1]     # colour (3 or 4 numbers, or "#rrggbb[aa]"), or false to keep.
                             # Default: the first pass drawing into a target clears it to
                             # [0, 0, 0, 0]; later passes drawing into it keep its contents.
    clear_depth = true       # default: like the colour default (first pass only)
    depth_test = true        # default: true when the target has depth, false in fullscreen passes
    depth_write = true       # default: depth_test
    cull = "none"            # none | back | front
    blend = "none"           # none | alpha | additive | multiply
    inputs = { gPosition = "gbuffer.position", gDepth = "gbuffer.depth", noiseTex = "noise" }
                             # sampler uniform -> texture name, "target.attachment",
                             # "target.depth", or "target" (its first colour). A target must be
                             # drawn by an EARLIER pass, and never by this pass itself,
                             # unless it is a feedback target (its previous frame).
    uniforms = { radius = 0.5 }   # override [uniforms] for this pass
    defines = { SAMPLES = 16 }    # added to (and override) [defines]
    model = { translate = [0, 0, 0], rotate = [0, 30, 0], scale = 1.0 }
                             # ModelToWorldMatrix = T * Rz * Ry * Rx * S; degrees; scale is a
                             # number or 3 numbers (non-zero)
    geometry_input = "points"           # legacy GL_EXT_geometry_shader4 host parameters; GL
    geometry_output = "triangle_strip"  # names like "GL_TRIANGLE_STRIP" are accepted too.
    geometry_vertices_out = 3           # Only with a geometry shader. 1..1024
    capture = ["out_pos"]    # transform-feedback varyings to record (optional)

Built-in uniforms the runner sets: ``ModelToWorldMatrix``, ``CameraMatrix`` (world to
view), ``ProjectionMatrix``, ``LightPos`` (world space), ``LightColor`` (colour times
intensity). Vertex attributes: ``layout(location=0) in vec3 vPosition;``
``layout(location=1) in vec3 vNormal;`` ``layout(location=2) in vec2 vTexCoord;``.

Design notes (additions to the first draft of the format):

* Clearing defaults to "first pass into a target clears, later ones keep", so two
  passes can draw into the same target without ``clear = false`` everywhere.
* ``inputs`` may name a whole target (its first colour attachment).
* ``cube = true`` marks a cube-map target; ``mesh = "none"`` + ``vertex_count`` and
  ``instances`` cover attribute-less and instanced draws.
* ``[uniforms]`` sub-tables become struct member names (``Light.color``).
* ``geometry_input`` is checked against ``primitive`` (GL would refuse to draw).
"""

from __future__ import annotations

import math
import os
import re
import stat
import sys
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any, Literal

import numpy as np

from shaderworks.errors import InputError, ProjectError
from shaderworks.filekinds import file_kind
from shaderworks.project import fileformat as _fmt
from shaderworks.project.fileformat import BUILTIN_MESHES, SCREEN, ProjectFile, json_schema
from shaderworks.vocabulary import (
    BLEND_MODES,
    COLOR_FORMATS,
    CULL_MODES,
    GEOMETRY_INPUTS,
    GEOMETRY_OUTPUTS,
    MAX_COLOR_ATTACHMENTS,
    MAX_SIZE,
    MESH_FORMATS,
    PRIMITIVES,
    STAGE_MACROS,
    TEXTURE_FILTERS,
    TEXTURE_KINDS,
    TEXTURE_WRAPS,
    BlendModeName,
    CullModeName,
    StageName,
    TextureFilterName,
    TextureKindName,
    TextureWrapName,
)

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

PROJECT_FILE = "shaderworks.toml"
MESH_SUFFIXES = MESH_FORMATS
FILTERS = TEXTURE_FILTERS
WRAPS = TEXTURE_WRAPS

Vec3 = tuple[float, float, float]
Color = tuple[float, float, float, float]
Stage = StageName

_TOML_POS = re.compile(r"\s*\(at line (\d+), column (\d+)\)$")


# -- the data model ----------------------------------------------------------------


@dataclass(frozen=True)
class Camera:
    """The ``[camera]`` table: a perspective camera looking from ``eye`` at ``target``."""

    eye: Vec3 = (0.0, 0.0, 3.0)
    target: Vec3 = (0.0, 0.0, 0.0)
    up: Vec3 = (0.0, 1.0, 0.0)
    fov: float = 45.0
    near: float = 0.1
    far: float = 100.0
    turntable: bool = False


@dataclass(frozen=True)
class Light:
    """One ``[[lights]]`` entry."""

    position: Vec3
    color: Vec3 = (1.0, 1.0, 1.0)
    intensity: float = 1.0


@dataclass(frozen=True)
class Texture:
    """A ``[textures.NAME]`` table; paths are absolute.

    ``file`` is the image (2d), the ``.npy`` volume (3d) or the equirectangular image
    (cube); ``faces`` holds the six cube faces (+x, -x, +y, -y, +z, -z) otherwise.
    """

    name: str
    kind: TextureKindName
    file: Path | None
    faces: tuple[Path, ...] = ()
    filter: TextureFilterName = "linear"
    wrap: TextureWrapName = "repeat"

    @property
    def is_equirect(self) -> bool:
        """True for a cube map made from one latitude-longitude image."""
        return self.kind == "cube" and self.file is not None


@dataclass(frozen=True)
class Attachment:
    """One colour attachment of a target; ``location`` is its fragment output location."""

    name: str
    format: str
    location: int

    @property
    def components(self) -> int:
        return COLOR_FORMATS[self.format][0]

    @property
    def dtype(self) -> str:
        """The moderngl texture dtype ("f1", "f2", "f4")."""
        return COLOR_FORMATS[self.format][1]


@dataclass(frozen=True)
class Target:
    """A render target: colour attachments, an optional depth texture, maybe layers."""

    name: str
    size: tuple[int, int]
    colors: tuple[Attachment, ...]
    depth: bool = True
    layers: int = 1
    cube: bool = False
    implicit: bool = False  # True only for "screen"
    scale: float | None = None  # set when the size came from `scale` (a factor of project.size)
    feedback: bool = False  # keeps its previous frame (two textures swapped each frame)

    def attachment(self, name: str) -> Attachment | None:
        """The colour attachment called ``name``, or None."""
        return next((a for a in self.colors if a.name == name), None)

    @property
    def attachment_names(self) -> tuple[str, ...]:
        """Names that ``inputs`` and ``output`` may use after ``<target>.``."""
        return tuple(a.name for a in self.colors) + (("depth",) if self.depth else ())

    @property
    def layered(self) -> bool:
        return self.layers > 1


@dataclass(frozen=True)
class Model:
    """A pass's ``model`` table: ModelToWorldMatrix = T * Rz * Ry * Rx * S (degrees)."""

    translate: Vec3 = (0.0, 0.0, 0.0)
    rotate: Vec3 = (0.0, 0.0, 0.0)
    scale: Vec3 = (1.0, 1.0, 1.0)

    def matrix(self) -> np.ndarray:
        """The 4x4 float32 model matrix in maths (row-major) layout: ``M @ [x, y, z, 1]``.

        Upload it to GL column-major, e.g. ``tuple(M.T.flatten())``.
        """
        rx, ry, rz = (math.radians(a) for a in self.rotate)
        cx, sx, cy, sy, cz, sz = (
            math.cos(rx),
            math.sin(rx),
            math.cos(ry),
            math.sin(ry),
            math.cos(rz),
            math.sin(rz),
        )
        rot_x = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
        rot_y = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
        rot_z = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
        out = np.eye(4)
        out[:3, :3] = rot_z @ rot_y @ rot_x @ np.diag(self.scale)
        out[:3, 3] = self.translate
        return out.astype(np.float32)


@dataclass(frozen=True)
class InputRef:
    """What a pass's sampler uniform reads: a texture, or a target's attachment.

    ``attachment`` is a colour attachment name or ``"depth"`` for the depth texture.
    """

    sampler: str
    source: str  # as written in the file
    texture: str | None = None
    target: str | None = None
    attachment: str | None = None
    previous: bool = False  # a feedback target's previous frame, not this frame's content

    @property
    def kind(self) -> Literal["texture", "attachment"]:
        return "texture" if self.texture is not None else "attachment"


@dataclass(frozen=True)
class OutputRef:
    """The target attachment that becomes the saved image (``attachment`` may be "depth")."""

    target: str
    attachment: str


@dataclass(frozen=True)
class Pass:
    """One ``[[passes]]`` entry, fully resolved (defaults applied, paths absolute)."""

    name: str
    index: int
    stages: tuple[Stage, ...]  # compiled stages, in pipeline order
    vertex: Path | None = None
    geometry: Path | None = None
    fragment: Path | None = None
    shader: Path | None = None  # one combined file with #ifdef'd stages
    mesh: str = "quad"  # a BUILTIN_MESHES name, or "file" when mesh_file is set
    mesh_file: Path | None = None
    vertex_count: int | None = None  # for mesh "none"
    instances: int = 1
    primitive: str = "triangles"
    target: str = SCREEN
    clear: Color | None = (0.0, 0.0, 0.0, 0.0)  # None: keep what is there
    clear_depth: bool = True
    depth_test: bool = False
    depth_write: bool = False
    cull: CullModeName = "none"
    blend: BlendModeName = "none"
    inputs: Mapping[str, InputRef] = field(default_factory=lambda: MappingProxyType({}))
    uniforms: Mapping[str, Any] = field(default_factory=lambda: MappingProxyType({}))
    defines: Mapping[str, str] = field(default_factory=lambda: MappingProxyType({}))
    model: Model = Model()
    geometry_input: str | None = None
    geometry_output: str | None = None
    geometry_vertices_out: int | None = None
    capture: tuple[str, ...] = ()

    @property
    def fullscreen(self) -> bool:
        """True when the runtime supplies the vertex shader (a quad with ``out vec2 uv``)."""
        return "vertex" not in self.stages

    @property
    def key(self) -> str:
        """The pass's key path in the project file, e.g. ``passes[2]``."""
        return f"passes[{self.index}]"


@dataclass(frozen=True)
class Project:
    """A loaded, validated project. Mappings are read-only; paths are absolute."""

    root: Path
    file: Path
    name: str
    size: tuple[int, int]
    frames: int
    fps: float
    output: OutputRef
    camera: Camera | None
    lights: tuple[Light, ...]
    uniforms: Mapping[str, Any]
    defines: Mapping[str, str]
    textures: Mapping[str, Texture]
    targets: Mapping[str, Target]  # "screen" first, then as declared
    passes: tuple[Pass, ...]
    title: str = ""  # for galleries: a readable title, the lecture slide(s), a sentence
    slide: str = ""
    description: str = ""

    @property
    def pass_order(self) -> tuple[Pass, ...]:
        """The passes in the order they run each frame (the order written)."""
        return self.passes

    def uniforms_for(self, render_pass: Pass) -> dict[str, Any]:
        """Raw uniform values for a pass: ``[uniforms]`` overridden by the pass's own."""
        return {**self.uniforms, **render_pass.uniforms}

    def defines_for(self, render_pass: Pass) -> dict[str, str]:
        """Preprocessor defines for a pass: ``[defines]`` overridden by the pass's own."""
        return {**self.defines, **render_pass.defines}

    def writers_of(self, target: str) -> tuple[Pass, ...]:
        """The passes that draw into ``target``, in order."""
        return tuple(p for p in self.passes if p.target == target)


# -- loading -----------------------------------------------------------------------


# Shader file suffixes (stage -> suffixes): a path like these given as a project is a shader.
_SHADER_SUFFIXES: dict[str, tuple[str, ...]] = {
    "vertex": (".vert", ".vs", ".vsh"),
    "geometry": (".geom", ".gs", ".gsh"),
    "fragment": (".frag", ".fs", ".fsh"),
    "shader": (".glsl",),
}
MAX_PROJECT_FILE_BYTES = 8 * 1024 * 1024
"""Largest project file read: a shaderworks.toml is a few KB of text."""

_PROJECT_HINT = (
    f"give a project folder (one with {PROJECT_FILE}) or its .toml file; "
    "`shaderworks new NAME` creates one"
)


def _stage_of(path: Path) -> str | None:
    """The render option a shader file of this suffix goes to, or None."""
    suffix = path.suffix.lower()
    return next((k for k, v in _SHADER_SUFFIXES.items() if suffix in v), None)


def _not_a_project(path: Path, why: str) -> ProjectError:
    """A file given as a project that is not one: say so, and what the file may be for."""
    stage = _stage_of(path)
    if stage is not None:
        return ProjectError(
            f"is a shader file, not a project ({why})",
            place=str(path),
            hint=f"render a shader with `shaderworks render --{stage} {path}` "
            f"(Python: sw.render({stage}={str(path)!r})); a project is a folder with "
            f"{PROJECT_FILE}",
        )
    return ProjectError(f"is not a project file ({why})", place=str(path), hint=_PROJECT_HINT)


def load_project(path: str | os.PathLike[str]) -> Project:
    """Read and validate a project from its folder or its ``.toml`` file.

    A path that is not a project (a shader file, a picture, a folder without
    ``shaderworks.toml``) is refused with what it seems to be and what to give instead.

    Raises:
        InputError: the folder or file does not exist or cannot be read.
        ProjectError: the file is not a project, not valid TOML or does not match the schema.
    """
    if not isinstance(path, str | os.PathLike):
        raise InputError(
            f"a project is a folder or its {PROJECT_FILE}, got {type(path).__name__} {path!r}",
            hint="pass a path, e.g. render_project('examples/brick-2')",
        )
    path = Path(path)
    file = path / PROJECT_FILE if path.is_dir() else path
    try:
        info = os.stat(file)
    except OSError:
        info = None
    if info is None or not stat.S_ISREG(info.st_mode):
        hint = _PROJECT_HINT
        if path.is_dir():
            message = f"no {PROJECT_FILE} in this folder"
            shaders = sorted(p for p in path.iterdir() if _stage_of(p) is not None)
            if shaders:
                hint += (
                    f"; to render a shader in it: shaderworks render --{_stage_of(shaders[0])} "
                    f"{shaders[0]}"
                )
        elif info is not None:
            message = f"is not a regular file ({file_kind(info.st_mode)}), not a project"
        else:
            message = "project folder or file not found"
        raise InputError(message, place=str(path), hint=hint)
    if _stage_of(file) is not None:  # GLSL, even when it happens to parse as TOML
        raise _not_a_project(path, "GLSL source, by its suffix")
    file = file.resolve()
    if info.st_size > MAX_PROJECT_FILE_BYTES:
        raise _not_a_project(
            path, f"{info.st_size:,} bytes; a project file is a few KB of TOML text"
        )
    try:
        with file.open("rb") as handle:
            raw = handle.read(MAX_PROJECT_FILE_BYTES + 1)
    except OSError as exc:
        raise InputError(f"cannot read: {exc.strerror}", place=str(file)) from exc
    named_toml = file.suffix.lower() == ".toml"
    if b"\0" in raw and not named_toml:
        raise _not_a_project(path, "it is a binary file")
    try:
        text = raw.decode("utf-8-sig")  # -sig: tolerate a BOM from Windows editors
    except UnicodeDecodeError as exc:
        if not named_toml:
            raise _not_a_project(path, "it is not UTF-8 text") from None
        raise ProjectError(
            f"is not UTF-8 text ({exc.reason} at byte {exc.start})",
            place=str(file),
            hint="save the file as UTF-8",
        ) from exc
    if not named_toml:
        try:
            tomllib.loads(text)
        except tomllib.TOMLDecodeError:
            raise _not_a_project(path, "it is not TOML") from None
    data = parse_toml(text, file)
    return resolve(_fmt.validate(data, file), file)


def parse_toml(text: str, file: Path) -> dict[str, Any]:
    """Parse TOML text; syntax errors become :class:`ProjectError` with line and column."""
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        message = str(exc)
        lines = text.splitlines()
        match = _TOML_POS.search(message)
        if match:
            line, column = int(match.group(1)), int(match.group(2))
            message = message[: match.start()]
        else:  # tomllib says "(at end of document)"
            message = re.sub(r"\s*\(at end of document\)$", "", message) + " (at end of file)"
            line, column = max(1, len(lines)), len(lines[-1]) + 1 if lines else 1
        source = lines[line - 1] if 0 < line <= len(lines) else ""
        hint = f"line {line}: {source.strip()}" if source.strip() else None
        raise ProjectError(
            f"TOML syntax error: {message}", place=f"{file}:{line}:{column}", hint=hint
        ) from exc


# -- from the validated file to the data model ---------------------------------------------


def _freeze(value: Any) -> Any:
    """Lists become tuples so that raw uniform values cannot be changed later."""
    if isinstance(value, list):
        return tuple(_freeze(v) for v in value)
    return value


def _flat_uniforms(table: Mapping[str, Any]) -> dict[str, Any]:
    """Nested uniform tables become struct member names ("Light.color")."""
    out: dict[str, Any] = {}

    def walk(tab: Mapping[str, Any], prefix: str) -> None:
        for name, item in tab.items():
            full = f"{prefix}.{name}" if prefix else name
            if isinstance(item, dict):
                walk(item, full)
            else:
                out[full] = _freeze(item)

    walk(table, "")
    return out


def _define_texts(table: Mapping[str, Any]) -> dict[str, str]:
    """Define values as the text inserted after ``#define NAME`` (booleans as 1 / 0)."""
    out: dict[str, str] = {}
    for name, item in table.items():
        if isinstance(item, bool):
            out[name] = "1" if item else "0"
        elif isinstance(item, float):
            out[name] = repr(item)
        else:
            out[name] = str(item)
    return out


def _vec3(values: list[float]) -> Vec3:
    return (float(values[0]), float(values[1]), float(values[2]))


def resolve(doc: ProjectFile, file: Path) -> Project:
    """The data model of a validated file: defaults applied, paths absolute, read-only."""
    root = file.parent
    info = doc.project
    size = (info.size[0], info.size[1]) if info.size else (512, 512)
    camera = None
    if doc.camera is not None:
        c = doc.camera
        camera = Camera(
            _vec3(c.eye), _vec3(c.target), _vec3(c.up), c.fov, c.near, c.far, c.turntable
        )
    lights = tuple(Light(_vec3(x.position), _vec3(x.color), x.intensity) for x in doc.lights)
    textures: dict[str, Texture] = {}
    for name, t in doc.textures.items():
        kind = t.resolved_kind
        file_text = t.equirect if kind == "cube" else t.file
        textures[name] = Texture(
            name,
            kind,  # type: ignore[arg-type]
            _fmt.resolve_file(root, file_text) if file_text is not None else None,
            tuple(_fmt.resolve_file(root, f) for f in t.faces or ()),
            t.filter.value,
            (t.wrap.value if t.wrap else ("clamp" if kind == "cube" else "repeat")),
        )
    targets: dict[str, Target] = {
        SCREEN: Target(SCREEN, size, (Attachment("color", "rgba32f", 0),), True, 1, False, True)
    }
    for name, table in doc.targets.items():
        colors = tuple(
            Attachment(a, fmt, location)
            for location, (a, fmt) in enumerate(table.attachments.items())
        )
        layers = table.layers if table.layers is not None else (6 if table.cube else 1)
        targets[name] = Target(
            name,
            _fmt.target_size(table, size),
            colors,
            table.depth,
            layers,
            table.cube,
            False,
            table.scale,
            table.feedback,
        )
    pass_targets = [p.target for p in doc.passes]
    passes = tuple(
        _resolve_pass(doc, index, root, targets, pass_targets) for index in range(len(doc.passes))
    )
    output_target, output_attachment = _fmt.output_of(doc)
    return Project(
        root=root,
        file=file,
        name=info.name if info.name is not None else root.name,
        size=size,
        frames=info.frames,
        fps=float(info.fps),
        output=OutputRef(output_target, output_attachment),
        camera=camera,
        lights=lights,
        uniforms=MappingProxyType(_flat_uniforms(doc.uniforms)),
        defines=MappingProxyType(_define_texts(doc.defines)),
        textures=MappingProxyType(textures),
        targets=MappingProxyType(targets),
        passes=passes,
        title=info.title or (info.name if info.name is not None else root.name),
        slide=info.slide or "",
        description=info.description or "",
    )


def _resolve_pass(
    doc: ProjectFile,
    index: int,
    root: Path,
    targets: Mapping[str, Target],
    pass_targets: list[str],
) -> Pass:
    p = doc.passes[index]
    target = targets[p.target]
    first_writer = pass_targets.index(p.target) == index
    fullscreen = "vertex" not in p.stages
    if p.clear is None:
        clear: Color | None = (0.0, 0.0, 0.0, 0.0) if first_writer else None
    elif p.clear is False:
        clear = None
    elif p.clear is True:
        clear = (0.0, 0.0, 0.0, 0.0)
    else:
        clear = (p.clear[0], p.clear[1], p.clear[2], p.clear[3])
    clear_depth = p.clear_depth if p.clear_depth is not None else first_writer and target.depth
    depth_test = p.depth_test if p.depth_test is not None else target.depth and not fullscreen
    depth_write = p.depth_write if p.depth_write is not None else depth_test
    inputs: dict[str, InputRef] = {}
    for sampler, source in p.inputs.items():
        base, previous = _fmt.split_previous(source)
        texture, target_name, attachment = _fmt.split_source(doc, base)
        if texture is not None:
            inputs[sampler] = InputRef(sampler, source, texture=texture)
            continue
        assert target_name is not None  # the file format checked the source
        if targets[target_name].feedback:
            # in (or before) the target's first writer of a frame it holds the last frame
            previous = previous or index <= pass_targets.index(target_name)
        inputs[sampler] = InputRef(
            sampler,
            source,
            target=target_name,
            attachment=attachment,
            previous=previous,
        )
    mesh_file = None
    mesh = p.mesh
    if _fmt.is_mesh_file(p.mesh):
        mesh, mesh_file = "file", _fmt.resolve_file(root, p.mesh)
    model = Model()
    if p.model is not None:
        model = Model(_vec3(p.model.translate), _vec3(p.model.rotate), _vec3(p.model.scale))

    def path(text: str | None) -> Path | None:
        return _fmt.resolve_file(root, text) if text is not None else None

    return Pass(
        name=p.name or f"pass{index}",
        index=index,
        stages=p.stages,
        vertex=path(p.vertex),
        geometry=path(p.geometry),
        fragment=path(p.fragment),
        shader=path(p.shader),
        mesh=mesh,
        mesh_file=mesh_file,
        vertex_count=p.vertex_count,
        instances=p.instances,
        primitive=p.primitive.value,
        target=p.target,
        clear=clear,
        clear_depth=clear_depth,
        depth_test=depth_test,
        depth_write=depth_write,
        cull=p.cull.value,
        blend=p.blend.value,
        inputs=MappingProxyType(inputs),
        uniforms=MappingProxyType(_flat_uniforms(p.uniforms)),
        defines=MappingProxyType(_define_texts(p.defines)),
        model=model,
        geometry_input=p.geometry_input.value if p.geometry_input else None,
        geometry_output=p.geometry_output.value if p.geometry_output else None,
        geometry_vertices_out=p.geometry_vertices_out,
        capture=tuple(p.capture or ()),
    )


__all__ = [
    "BLEND_MODES",
    "BUILTIN_MESHES",
    "COLOR_FORMATS",
    "CULL_MODES",
    "FILTERS",
    "GEOMETRY_INPUTS",
    "GEOMETRY_OUTPUTS",
    "MAX_COLOR_ATTACHMENTS",
    "MAX_SIZE",
    "MESH_SUFFIXES",
    "PRIMITIVES",
    "PROJECT_FILE",
    "SCREEN",
    "STAGE_MACROS",
    "TEXTURE_KINDS",
    "WRAPS",
    "Attachment",
    "Camera",
    "InputRef",
    "Light",
    "Model",
    "OutputRef",
    "Pass",
    "Project",
    "ProjectFile",
    "Target",
    "Texture",
    "json_schema",
    "load_project",
    "parse_toml",
    "resolve",
]
