"""The Python API: ``render``, ``capture``, ``check`` and ``load_mesh``.

Everything the CLI does goes through these functions. Shaders are paths or GLSL text;
repeated calls with the same sources reuse the compiled program, buffers and targets.
"""

from __future__ import annotations

import os
import warnings
import weakref
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, TypedDict

import numpy as np

from shaderworks.diagnose import coverage_warning
from shaderworks.errors import (
    InputError,
    OptionError,  # noqa: F401  # re-exported: shaderworks.api.OptionError, as before
    check_options,
    check_whole,
    did_you_mean,
)
from shaderworks.gl import draw as gl_draw
from shaderworks.gl.context import get_context
from shaderworks.gl.feedback import Capture, run_capture
from shaderworks.gl.gltypes import is_sampler
from shaderworks.gl.program import CompiledProgram, ProgramRequest, build_program, request_from
from shaderworks.gl.targets import check_size, lease_target, return_target
from shaderworks.gl.textures import array_texture, sampler_defaults, texture_for_sampler
from shaderworks.glsl.source import ShaderSource, check_include_dirs
from shaderworks.image import Image, as_image
from shaderworks.scene.camera import Camera, camera_option
from shaderworks.scene.frame import FrameMatrices, FrameState
from shaderworks.scene.light import Light
from shaderworks.scene.mesh import Mesh
from shaderworks.scene.mesh import load_mesh as _load_mesh
from shaderworks.vocabulary import BLEND_MODES, CULL_MODES

if TYPE_CHECKING:
    from typing_extensions import Unpack

ShaderArg = str | os.PathLike[str] | ShaderSource | None

load_mesh = _load_mesh
"""The one mesh loader (:func:`shaderworks.scene.mesh.load_mesh`): immutable, cached meshes."""


def _shader(value: ShaderArg) -> str | ShaderSource | None:
    if value is None or isinstance(value, ShaderSource):
        return value
    return os.fspath(value) if isinstance(value, os.PathLike) else value


@dataclass
class DrawSpec:
    """A single draw as the CLI and the API describe it."""

    request: ProgramRequest
    mesh: Mesh
    primitive: str = "triangles"
    size: tuple[int, int] = (512, 512)
    uniforms: Mapping[str, object] = field(default_factory=dict)
    camera: Camera | None = None
    model: np.ndarray | None = None
    lights: Sequence[Light] = ()
    state: gl_draw.PassState = field(default_factory=gl_draw.PassState)
    time: float = 0.0
    frame: int = 0
    fps: float = 30.0
    mouse: tuple[float, float] = (0.0, 0.0)
    place: str = "uniforms"
    # where each uniform's value came from, when not `place` (the CLI's --texture, --channel0)
    places: Mapping[str, str] = field(default_factory=dict)

    def frame_state(self, *, time: float | None = None, frame: int | None = None) -> FrameState:
        camera = self.camera or Camera.framing(self.mesh, aspect=self.size[0] / self.size[1])
        return FrameState(
            size=self.size,
            camera=camera,
            model=self.model if self.model is not None else np.eye(4, dtype=np.float32),
            time=self.time if time is None else time,
            time_delta=1.0 / self.fps,
            frame=self.frame if frame is None else frame,
            mouse=self.mouse,
            lights=list(self.lights),
        )


_CAMERA_CACHE: dict[tuple[int, float], tuple[weakref.ref[Mesh], Camera]] = {}


def _default_camera(mesh: Mesh, aspect: float) -> Camera:
    """Frame the mesh from +z; cached, since a render loop asks for the same one each call.

    The cache holds meshes weakly: it never keeps a mesh (and its GPU copy) alive.
    """
    key = (id(mesh), aspect)
    hit = _CAMERA_CACHE.get(key)
    if hit is not None and hit[0]() is mesh:
        return hit[1]
    camera = Camera.framing(mesh, aspect=aspect)
    if len(_CAMERA_CACHE) > 64:
        _CAMERA_CACHE.clear()
    _CAMERA_CACHE[key] = (weakref.ref(mesh), camera)
    return camera


class DrawOptions(TypedDict, total=False):
    """The keyword options of :func:`render`, :func:`check` and :func:`capture`.

    Each is documented at :func:`make_draw`, which takes the same names.
    """

    shader: ShaderArg
    mesh: str | os.PathLike[str] | Mesh | None
    size: tuple[int, int]
    uniforms: Mapping[str, object] | None
    defines: Mapping[str, object] | None
    primitive: str
    camera: Camera | str | None
    model: np.ndarray | None
    lights: Sequence[Light]
    time: float
    frame: int
    clear: tuple[float, float, float, float] | None
    depth_test: bool | None
    cull: str
    blend: str
    point_size: float
    output_primitive: str | None
    max_vertices: int | None
    project_root: Path | None
    include_dirs: Sequence[str | os.PathLike[str]]


DRAW_OPTIONS: tuple[str, ...] = tuple(DrawOptions.__annotations__)


def make_draw(
    vertex: ShaderArg = None,
    fragment: ShaderArg = None,
    geometry: ShaderArg = None,
    *,
    shader: ShaderArg = None,
    mesh: str | os.PathLike[str] | Mesh | None = None,
    size: tuple[int, int] = (512, 512),
    uniforms: Mapping[str, object] | None = None,
    defines: Mapping[str, object] | None = None,
    primitive: str = "triangles",
    camera: Camera | str | None = None,
    model: np.ndarray | None = None,
    lights: Sequence[Light] = (),
    time: float = 0.0,
    frame: int = 0,
    clear: tuple[float, float, float, float] | None = (0.0, 0.0, 0.0, 0.0),
    depth_test: bool | None = None,
    cull: str = "none",
    blend: str = "none",
    point_size: float = 1.0,
    varyings: Sequence[str] = (),
    output_primitive: str | None = None,
    max_vertices: int | None = None,
    project_root: Path | None = None,
    include_dirs: Sequence[str | os.PathLike[str]] = (),
    need_fragment: bool = True,
    camera_place: str = "camera",
) -> DrawSpec:
    """Resolve arguments into a :class:`DrawSpec` (compiles nothing yet).

    ``mesh``: a built-in name, a mesh file or a :class:`Mesh` (default: the fullscreen quad
    for a fragment-only draw, else the sphere). ``size``: (width, height). ``uniforms``: name
    to value (a file path for a sampler). ``defines``: ``#define``s for every stage.
    ``primitive``: how the mesh is drawn (``triangles``, ``points``, ``lines_adjacency``...).
    ``camera``: a :class:`Camera` or ``"eye=0,0,3;target=0,0,0;fov=45"`` (default: framing
    the mesh from +z). ``model``: 4x4 model matrix. ``lights``, ``time``, ``frame``: what the
    built-in uniforms report. ``clear``: RGBA or None (keep). ``depth_test`` (default: on
    unless fragment-only), ``cull``, ``blend``, ``point_size``: pipeline state.
    ``output_primitive`` and ``max_vertices``: for legacy geometry shaders. ``varyings``:
    outputs to capture. ``project_root``: where quoted ``#include``s may reach (none: they
    reach anywhere, relative to the including file). ``include_dirs``: folders quoted
    ``#include``s are also looked up in (the CLI's ``-I``).
    ``camera_place`` names the camera option in messages (the CLI passes ``--camera``).
    """
    from shaderworks.scene.primitives import check_primitive

    primitive = check_primitive(primitive, place="primitive")
    uniforms = _mapping(uniforms, "uniforms")
    defines = _mapping(defines, "defines")
    model = _model_matrix(model)
    lights = _lights(lights)
    clear = _clear_color(clear)
    time = _finite(time, "time")
    frame = check_whole(frame, "frame", minimum=0)
    point_size = _finite(point_size, "point_size", positive=True)
    cull = _choice(cull, "cull", CULL_MODES)
    blend = _choice(blend, "blend", BLEND_MODES)
    if depth_test is not None and not isinstance(depth_test, bool):
        raise InputError(f"depth_test: expected True, False or None, got {depth_test!r}")
    request = request_from(
        vertex=_shader(vertex),
        geometry=_shader(geometry),
        fragment=_shader(fragment),
        shader=_shader(shader),
        defines=defines,
        project_root=project_root,
        varyings=varyings,
        input_primitive=primitive,
        output_primitive=output_primitive,
        max_vertices=max_vertices,
        need_fragment=need_fragment,
        include_dirs=check_include_dirs(include_dirs),
    )
    if request.geometry is None and (output_primitive is not None or max_vertices is not None):
        given = "output_primitive" if output_primitive is not None else "max_vertices"
        flag = "--" + given.replace("_", "-")
        raise InputError(
            f"{given} ({flag}) applies to a geometry shader, and none is given",
            hint="pass the geometry shader (--geometry, or a --shader file with a "
            "GEOMETRY_SHADER section), or leave the option out",
        )
    fullscreen = request.vertex is None
    if mesh is None:
        mesh = "quad" if fullscreen else "sphere"
    resolved_mesh = load_mesh(mesh)
    if depth_test is None:
        depth_test = not fullscreen
    width, height = check_size(size)
    resolved_camera: Camera | None
    if camera is None:
        resolved_camera = _default_camera(resolved_mesh, width / height)
    else:
        resolved_camera = camera_option(camera, camera_place)
    state = gl_draw.PassState(
        clear=clear, depth_test=depth_test, cull=cull, blend=blend, point_size=point_size
    )
    return DrawSpec(
        request=request,
        mesh=resolved_mesh,
        primitive=primitive,
        size=(width, height),
        uniforms=dict(uniforms or {}),
        camera=resolved_camera,
        model=model,
        lights=tuple(lights),
        state=state,
        time=time,
        frame=frame,
    )


def _mapping(value: object, name: str) -> Mapping[str, object] | None:
    if value is None or isinstance(value, Mapping):
        return value
    raise InputError(
        f"{name}: expected a mapping of names to values, got {type(value).__name__}",
        hint=f"{name}={{'Name': value}}",
    )


def _model_matrix(value: object) -> np.ndarray | None:
    if value is None:
        return None
    try:
        matrix = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise InputError(f"model: expected a 4x4 matrix of numbers, got {value!r}") from None
    if matrix.shape != (4, 4):
        raise InputError(
            f"model: expected a 4x4 matrix, got shape {matrix.shape}",
            hint="embed a 3x3 rotation: m = np.eye(4); m[:3, :3] = r",
        )
    if not np.isfinite(matrix).all():
        raise InputError("model: the matrix holds NaN or infinity")
    return matrix.astype(np.float32)


def _lights(value: object) -> Sequence[Light]:
    if isinstance(value, Light):
        return (value,)
    if isinstance(value, str) or not isinstance(value, Sequence):
        raise InputError(f"lights: expected a list of Light, got {type(value).__name__}")
    for item in value:
        if not isinstance(item, Light):
            raise InputError(
                f"lights: {item!r} is not a Light",
                hint="lights=[sw.Light(position=(2, 4, 3))]",
            )
    return value


def _clear_color(value: object) -> tuple[float, float, float, float] | None:
    if value is None:
        return None
    from shaderworks.uniform_values import coerce_uniform

    items: object = (
        coerce_uniform("clear", value, "vec4", place="clear") if isinstance(value, str) else value
    )
    try:
        numbers = [float(v) for v in items]  # type: ignore[attr-defined]  # checked below
    except (TypeError, ValueError):
        raise InputError(f"clear: expected an RGBA colour or None, got {value!r}") from None
    if len(numbers) == 3:
        numbers.append(1.0)
    if len(numbers) != 4:
        raise InputError(f"clear: expected 3 or 4 numbers, got {len(numbers)}")
    if not all(np.isfinite(numbers)):
        raise InputError(f"clear: {value!r} holds NaN or infinity")
    return (numbers[0], numbers[1], numbers[2], numbers[3])


def _finite(value: object, name: str, *, positive: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float | np.number):
        raise InputError(f"{name}: expected a number, got {value!r}")
    number = float(value)
    if not np.isfinite(number) or (positive and number <= 0):
        raise InputError(
            f"{name}: {value!r} must be a finite number" + (" > 0" if positive else "")
        )
    return number


def _choice(value: object, name: str, accepted: Sequence[str]) -> str:
    text = str(value).strip().lower() if isinstance(value, str) else value
    if text not in accepted:
        hint = did_you_mean(str(value), list(accepted)) or "use one of " + ", ".join(accepted)
        raise InputError(f"{name}: unknown value {value!r}", hint=hint)
    return str(text)


def _sampler_textures(
    compiled: CompiledProgram,
    uniforms: Mapping[str, object],
    place: str = "uniforms",
    places: Mapping[str, str] | None = None,
) -> dict:
    """Sampler uniforms given a file path become textures loaded from that file; a NumPy
    array becomes a float texture of its values (sampler2D: (H, W[, C]), row 0 the top;
    sampler3D: (D, H, W[, C]); C channels as given, so one channel reads (v, 0, 0, 1))."""
    from shaderworks.uniform_values import coerce_uniform

    textures: dict[str, object] = {}
    default_place = place
    for name, value in uniforms.items():
        info = compiled.uniforms.get(name)
        place = (places or {}).get(name, default_place)
        if info is not None and is_sampler(info.glsl_type):
            if isinstance(value, np.ndarray):
                textures[name] = array_texture(name, value, info.glsl_type, place)
                continue
            if not isinstance(value, str | os.PathLike):
                if not gl_draw.is_texture(value):  # a number would leave the sampler unbound
                    raise gl_draw.sampler_value_error(name, value, info.glsl_type, place)
                textures[name] = value  # an already-made texture (Python API)
                continue
            path = coerce_uniform(name, value, info.glsl_type, info.array_length, place=place)
            # a samplerCube gets a cube map, a sampler3D a volume, from the same file path
            textures[name] = texture_for_sampler(
                str(path), info.glsl_type, place=name, defaults=sampler_defaults(name)
            )
    return textures


class Renderer:
    """Renders a :class:`DrawSpec`, frame after frame, reusing everything between frames.

    The renderer holds its own render target (leased from the GL session, so no other
    renderer draws into it) until :meth:`close`, the end of a ``with`` block, or garbage
    collection gives it back for reuse.
    """

    def __init__(self, spec: DrawSpec, *, color_format: str = "rgba32f") -> None:
        """``color_format="rgba8"`` renders into an 8-bit target: for 8-bit outputs (PNG,
        GIF, MP4) it gives the same pixels and reads back several times faster."""
        self.spec = spec
        self.compiled = build_program(spec.request)
        self.textures = _sampler_textures(self.compiled, spec.uniforms, spec.place, spec.places)
        self.target = lease_target(spec.size, (("color", color_format),), True, "screen")
        self._lease = weakref.finalize(self, return_target, self.target)
        self._samples: int | None = None  # fragments that passed in the last frame
        self._unfed_said = False  # the unfed-uniforms warning is given once per renderer

    def close(self) -> None:
        """Give the render target back (the renderer cannot draw afterwards)."""
        self._lease()

    def __enter__(self) -> Renderer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def frame_uint8(
        self,
        *,
        components: int = 4,
        time: float | None = None,
        frame: int | None = None,
        camera: Camera | None = None,
    ) -> np.ndarray:
        """Like :meth:`frame`, read back as 8-bit (H, W, components): 3 drops alpha (video)."""
        self._draw(time=time, frame=frame, camera=camera)
        image = self.target.read_uint8(components=components)
        coverage_warning(image, samples=self._samples, stacklevel=3)
        return image

    def frame(
        self, *, time: float | None = None, frame: int | None = None, camera: Camera | None = None
    ) -> Image:
        """Draw a frame and read it back as float32 (H, W, 4), row 0 at the top.

        A frame in which no fragment was drawn, or every pixel is NaN, warns
        (:func:`shaderworks.diagnose.coverage_warning`) with the likely causes.
        """
        self._draw(time=time, frame=frame, camera=camera)
        image = as_image(self.target.read())
        coverage_warning(image, samples=self._samples, stacklevel=3)
        return image

    def _draw(
        self, *, time: float | None = None, frame: int | None = None, camera: Camera | None = None
    ) -> None:
        if not self._lease.alive:
            raise InputError("this Renderer was closed", hint="make a new Renderer(spec)")
        spec = self.spec
        state = spec.frame_state(time=time, frame=frame)
        if camera is not None:
            state.camera = camera
        self._samples = gl_draw.draw(
            self.compiled,
            spec.mesh,
            spec.primitive,
            self.target,
            spec.state,
            matrices=FrameMatrices(state),
            uniforms=spec.uniforms,
            textures=self.textures,
            place=spec.place,
            places=spec.places,
            count_samples=True,
        )
        if not self._unfed_said:
            self._unfed_said = True
            unfed = gl_draw.unfed_uniforms(self.compiled, spec.uniforms, self.textures)
            samplers = [n for n in unfed if is_sampler(self.compiled.uniforms[n].glsl_type)]
            _warn_unfed(unfed, samplers)


def _warn_unfed(names: Sequence[str], samplers: Sequence[str]) -> None:
    if not names:
        return
    s = "s" if len(names) > 1 else ""
    reads = "they read" if s else "it reads"
    note = " (a sampler without a texture reads 0, 0, 0, 1)" if samplers else ""
    warnings.warn(
        f"uniform{s} {', '.join(names)} never given a value: {reads} 0{note}; give values "
        "with --set NAME=VALUE (uniforms= in Python); `shaderworks doctor --shader FILE` "
        "shows where every input comes from",
        UserWarning,
        stacklevel=5,
    )


def render(
    vertex: ShaderArg = None,
    fragment: ShaderArg = None,
    geometry: ShaderArg = None,
    *,
    glslviewer: bool | None = None,
    **options: Unpack[DrawOptions],
) -> Image:
    """Render once and return a float32 (H, W, 4) array, row 0 at the top.

    ``vertex``/``geometry``/``fragment`` are paths or GLSL text (legacy GLSL is up-converted);
    ``shader=`` takes one file with ``#ifdef VERTEX_SHADER``-style stage sections. With only a
    fragment shader, a fullscreen quad is drawn. Options: ``mesh`` (built-in name, file or
    :class:`Mesh`), ``size`` (width, height), ``uniforms``, ``defines``, ``primitive``,
    ``camera`` (:class:`Camera` or ``"eye=0,0,3;target=0,0,0;fov=45"``), ``model`` (4x4),
    ``lights``, ``time``, ``frame``, ``clear``, ``depth_test``, ``cull``, ``blend``,
    ``output_primitive`` and ``max_vertices`` (legacy geometry shaders).

    A fragment shader whose preprocessor conditions test glslViewer's ``BUFFER_n``,
    ``DOUBLE_BUFFER_n``, ``BACKGROUND`` or ``POSTPROCESSING`` runs as glslViewer runs it, one
    pass per define (:mod:`shaderworks.project.multipass`); ``glslviewer=True`` forces that
    mode, ``False`` renders the file once as written.
    """
    check_options(options, DRAW_OPTIONS)
    if fragment is not None and glslviewer is not False:
        from shaderworks.project.multipass import render_glslviewer

        image = render_glslviewer(
            vertex, fragment, geometry, force=bool(glslviewer), options=options
        )
        if image is not None:
            return image
    spec = make_draw(vertex, fragment, geometry, **options)
    with Renderer(spec) as renderer:
        return renderer.frame()


def capture(
    vertex: ShaderArg = None,
    geometry: ShaderArg = None,
    *,
    varyings: Sequence[str],
    instances: int = 1,
    **options: Unpack[DrawOptions],
) -> Capture:
    """Run the vertex (and geometry) stage and capture ``varyings`` by transform feedback.

    Returns a dict of arrays (one row per captured vertex, in emission order; strips arrive
    as separate primitives) with ``.primitives``, the number of primitives written.
    """
    check_options(options, DRAW_OPTIONS)
    if isinstance(varyings, str) or not isinstance(varyings, Sequence):
        raise InputError(
            f"varyings: expected a list of output names, got {varyings!r}",
            hint=f"varyings=[{varyings!r}]" if isinstance(varyings, str) else None,
        )
    if not varyings:
        raise InputError("capture needs at least one varying name", hint="varyings=['gl_Position']")
    instances = check_whole(instances, "instances", minimum=1)
    options.setdefault("primitive", "points")
    spec = make_draw(vertex, None, geometry, varyings=varyings, need_fragment=False, **options)
    compiled = build_program(spec.request)
    state = spec.frame_state()
    textures = _sampler_textures(compiled, spec.uniforms)
    return run_capture(
        compiled,
        spec.mesh,
        spec.primitive,
        matrices=FrameMatrices(state),
        uniforms=spec.uniforms,
        textures=textures,
        instances=instances,
    )


def check(
    vertex: ShaderArg = None,
    fragment: ShaderArg = None,
    geometry: ShaderArg = None,
    **options: Unpack[DrawOptions],
) -> CompiledProgram:
    """Compile and link only; raises :class:`~shaderworks.errors.GLSLError` on failure."""
    check_options(options, DRAW_OPTIONS)
    options.setdefault("mesh", "quad")
    spec = make_draw(vertex, fragment, geometry, **options)
    get_context()
    return build_program(spec.request)
