"""Run a project's pass graph each frame: targets, textures, passes, the output image.

The runner turns the validated :class:`~shaderworks.project.schema.Project` into GL work
through the ``shaderworks.gl`` layer; it holds no GL calls of its own.

Layered and cube-map targets (``[targets.NAME] layers = n`` / ``cube = true``): their
attachments are texture arrays drawn layered, so the pass's geometry shader chooses each
primitive's layer with ``gl_Layer``. A later pass samples a layered target as
``sampler2DArray`` and a cube target as ``samplerCube`` (a copy of its 6 layers, made when
it is sampled after a draw). A pass drawing into a cube target renders the scene around one
point, ``CubeCenter`` (a vec3 in the pass's ``uniforms`` or in ``[uniforms]``; default the
origin), with 90-degree square frusta from ``CubeNear`` to ``CubeFar`` (default 0.1 and 100):

* ``uniform mat4 FaceViewProjection[6];`` world -> clip of face (layer) i, in GL face order
  +x, -x, +y, -y, +z, -z, oriented per the GL cube-map table (:func:`cube_face_cameras`), so a
  geometry shader emits each triangle six times, ``gl_Layer = i`` with
  ``gl_Position = FaceViewProjection[i] * world`` (``shaderworks/cubemap/layered_cube.geom``);
* the pass's camera is face +x's: ``CameraPosition`` is the centre, ``ViewProjectionMatrix``
  and friends are face 0's, ``Resolution`` is the face size;
* ``CubeCenter``, ``CubeNear``, ``CubeFar`` are fed to shaders that declare them and are
  otherwise consumed by the runner (no "unknown uniform" error).

Feedback targets (``[targets.NAME] feedback = true``) are two textures
(:class:`~shaderworks.gl.pingpong.FeedbackTarget`) swapped at the start of every frame: the
frame's passes draw into one while inputs resolved as ``previous`` (in or before the
target's first writer, or ``"NAME.previous"``) read the other, last frame's. Frames then
depend on each other, so :meth:`ProjectRunner.run_frame` runs them in order (a skipped frame
is run first; an earlier frame starts again from frame 0).
"""

from __future__ import annotations

import functools
import os
import re
from collections.abc import Mapping
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from shaderworks.errors import (
    GLSLError,
    InputError,
    ProjectError,
    UniformError,
    check_options,
    check_whole,
    did_you_mean,
)
from shaderworks.gl import draw as gl_draw
from shaderworks.gl.feedback import Capture, run_capture
from shaderworks.gl.gltypes import is_sampler
from shaderworks.gl.pingpong import FeedbackTarget
from shaderworks.gl.program import CompiledProgram, build_program, request_from
from shaderworks.gl.targets import RenderTarget, check_size
from shaderworks.gl.textures import (
    array_texture,
    cube_faces_from_equirect,
    sampler_defaults,
    texture_2d,
    texture_3d,
    texture_cube,
    texture_for_sampler,
)
from shaderworks.glsl.source import ShaderSource
from shaderworks.image import Image, as_image
from shaderworks.io.images import load_texture_image, load_texture_volume
from shaderworks.project.schema import Pass, Project, load_project
from shaderworks.scene.camera import Camera, camera_option, perspective
from shaderworks.scene.frame import FrameMatrices, FrameState
from shaderworks.scene.light import Light
from shaderworks.scene.mesh import Mesh, load_mesh
from shaderworks.uniform_values import coerce_uniform

CUBE_FACES: tuple[tuple[str, tuple[float, float, float], tuple[float, float, float]], ...] = (
    ("+x", (1.0, 0.0, 0.0), (0.0, -1.0, 0.0)),
    ("-x", (-1.0, 0.0, 0.0), (0.0, -1.0, 0.0)),
    ("+y", (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)),
    ("-y", (0.0, -1.0, 0.0), (0.0, 0.0, -1.0)),
    ("+z", (0.0, 0.0, 1.0), (0.0, -1.0, 0.0)),
    ("-z", (0.0, 0.0, -1.0), (0.0, -1.0, 0.0)),
)
"""(face, view direction, up) per cube-map layer, in GL order. With these cameras NDC x, y
of a direction are GL's (sc, tc) / |ma| (the spec's cube-map face table), so the face's
texel (s, t) = NDC * 0.5 + 0.5 is what ``texture(samplerCube, direction)`` reads."""

CUBE_SETTINGS = ("CubeCenter", "CubeNear", "CubeFar")
"""Uniform names that configure a cube pass (fed when declared, consumed otherwise)."""


def cube_face_cameras(
    center: tuple[float, float, float] = (0.0, 0.0, 0.0), near: float = 0.1, far: float = 100.0
) -> list[Camera]:
    """The six 90-degree cameras at ``center`` that render the faces of a cube map."""
    c = np.asarray(center, dtype=np.float64)
    return [
        Camera(eye=tuple(c), target=tuple(c + direction), up=up, fov_y=90.0, near=near, far=far)
        for _, direction, up in CUBE_FACES
    ]


def cube_face_view_projections(
    center: tuple[float, float, float] = (0.0, 0.0, 0.0), near: float = 0.1, far: float = 100.0
) -> np.ndarray:
    """(6, 4, 4) float32 world -> clip matrices of the faces, maths layout (``M @ p``).

    Computed exactly as a single render with that face's camera computes its
    ``ViewProjectionMatrix``, so one layered pass and six 2D passes rasterise alike.
    """
    out = np.empty((6, 4, 4), dtype=np.float32)
    projection = perspective(90.0, 1.0, near, far).astype(np.float64)
    for i, camera in enumerate(cube_face_cameras(center, near, far)):
        out[i] = projection @ camera.view_matrix().astype(np.float64)
    return out


@functools.lru_cache(maxsize=8)  # one immutable mesh per count: uploaded once, not per render
def _attributeless_mesh(count: int) -> Mesh:
    """``mesh = "none"``: ``count`` vertices for shaders that use gl_VertexID only."""
    positions = np.zeros((count, 3), dtype=np.float32)
    indices = np.zeros((0, 3), dtype=np.uint32)
    return Mesh.from_arrays(positions, indices, name="none").replace(sequential=True)


class ProjectRunner:
    """Compiles a project's passes once and renders any frame of it."""

    def __init__(
        self,
        project: Project,
        *,
        uniforms: Mapping[str, object] | None = None,
        defines: Mapping[str, object] | None = None,
        camera: Camera | str | None = None,
        turntable: bool | None = None,
        uniforms_place: str = "uniforms",
        camera_place: str = "camera",
        sources: Mapping[Path, ShaderSource] | None = None,
    ) -> None:
        """``uniforms_place`` and ``camera_place`` name those options in messages: the API
        keywords by default, the CLI passes its flags (``--set``, ``--camera``). ``sources``
        gives the text of shaders a pass names by a path that is no file (an in-memory
        project built from GLSL text, :mod:`shaderworks.project.multipass`)."""
        self.project = project
        self.sources = dict(sources or {})
        self.start_time = 0.0  # the time of frame 0 (frame i: start_time + i / fps)
        # values for uniforms a pass declares but does not use go unsaid (no warning): for
        # passes compiled from one file with different defines (glslViewer's)
        self.active_uniforms_only = False
        # A project's includes stay inside its folder; an in-memory project built from a loose
        # shader file (glslViewer's passes) includes like that file would alone, plus -I.
        self.confine_includes = True
        self.include_dirs: tuple[Path, ...] = ()
        if uniforms is not None and not isinstance(uniforms, Mapping):
            raise UniformError(
                f"expected a mapping of uniform names to values, got {type(uniforms).__name__}",
                place=uniforms_place,
                hint="uniforms={'Name': value}",
            )
        if turntable is not None and not isinstance(turntable, bool):
            raise InputError(
                f"turntable: expected True, False or None, got {turntable!r}",
                hint="turntable=True orbits the camera once over the animation",
            )
        self.uniforms_place = uniforms_place
        self.extra_uniforms = dict(uniforms or {})
        self.extra_defines = {k: str(v) for k, v in (defines or {}).items()}
        self.camera_override = camera_option(camera, camera_place)
        self.turntable = turntable
        # frames of the animation being rendered (the CLI's --frames); None: the project's
        self.animation_frames: int | None = None
        self.captures: dict[str, Capture] = {}
        self._programs: dict[str, CompiledProgram] = {}
        self._compiled_all = False  # compile_all ran: every pass compiled, uniform names checked
        self._meshes: dict[str, Mesh] = {}
        self._targets: dict[str, RenderTarget] = {}
        self._feedback: dict[str, FeedbackTarget] = {}
        self._next_frame = 0  # the frame feedback targets are ready to run
        self._textures: dict[str, object] = {}
        self._arrays: dict[str, tuple[np.ndarray, object]] = {}  # caller's arrays, uploaded

    @classmethod
    def open(
        cls,
        path: str | os.PathLike[str],
        *,
        size: tuple[int, int] | None = None,
        uniforms: Mapping[str, object] | None = None,
        defines: Mapping[str, object] | None = None,
        camera: Camera | str | None = None,
        turntable: bool | None = None,
        uniforms_place: str = "uniforms",
        camera_place: str = "camera",
    ) -> ProjectRunner:
        """Load and validate ``path`` (a folder or its shaderworks.toml).

        ``size`` renders at another output size; ``uniforms`` and ``defines`` override the
        project's; ``camera`` and ``turntable`` replace its camera. ``uniforms_place`` and
        ``camera_place`` name the options in messages (the CLI passes its flags).
        """
        project = load_project(path)
        if size is not None:
            project = resize_project(project, check_size(size))
        return cls(
            project,
            uniforms=uniforms,
            defines=defines,
            camera=camera,
            turntable=turntable,
            uniforms_place=uniforms_place,
            camera_place=camera_place,
        )

    @property
    def frames(self) -> int:
        return self.project.frames

    @property
    def fps(self) -> float:
        return self.project.fps

    # -- resources ------------------------------------------------------------------

    def program(self, render_pass: Pass) -> CompiledProgram:
        compiled = self._programs.get(render_pass.name)
        if compiled is None:
            defines = {**self.project.defines_for(render_pass), **self.extra_defines}
            request = request_from(
                vertex=self._source(render_pass.vertex),
                geometry=self._source(render_pass.geometry),
                fragment=self._source(render_pass.fragment),
                shader=self._source(render_pass.shader),
                defines=defines,
                project_root=self.project.root if self.confine_includes else None,
                include_dirs=self.include_dirs,
                varyings=render_pass.capture,
                input_primitive=render_pass.geometry_input or render_pass.primitive,
                output_primitive=render_pass.geometry_output,
                max_vertices=render_pass.geometry_vertices_out,
                need_fragment=not render_pass.capture,
            )
            try:
                compiled = build_program(request)
            except GLSLError as exc:
                raise self._capture_placed(exc, render_pass) from None
            self._check_inputs(render_pass, compiled)
            # fixed once compiled: checked here, not on every frame
            gl_draw.check_geometry_input(
                compiled,
                render_pass.primitive,
                place=f"{self.project.file}: {render_pass.key}.primitive",
                option="the pass's primitive key",
            )
            self._programs[render_pass.name] = compiled
        return compiled

    def _source(self, path: Path | None) -> str | ShaderSource | None:
        """What a pass names by ``path``: the file, or the text given in ``sources``."""
        if path is None:
            return None
        return self.sources.get(path, str(path))

    def _capture_placed(self, exc: GLSLError, render_pass: Pass) -> GLSLError:
        """A link error about a captured varying, placed at the pass's ``capture`` key."""
        text = exc.message.lower()
        named = [n for n in render_pass.capture if re.search(rf"\b{re.escape(n.lower())}\b", text)]
        if not named or "varying" not in text or exc.place is not None:
            return exc
        exc.place = f"{self.project.file}: {render_pass.key}.capture"
        exc.hint = exc.hint or (
            "capture names outputs (out variables) of the last vertex or geometry stage, or "
            "gl_Position"
        )
        return exc

    def _check_inputs(self, render_pass: Pass, compiled: CompiledProgram) -> None:
        """A pass's ``inputs`` must name samplers its shaders declare (else it reads black)."""
        samplers = [n for n, d in compiled.declared.items() if is_sampler(d.glsl_type)]
        for name in render_pass.inputs:
            if name.split("[")[0] in compiled.declared:
                continue
            hint = did_you_mean(name, samplers) or (
                "the pass's samplers: " + (", ".join(sorted(samplers)) or "none")
            )
            raise ProjectError(
                f"the pass's shaders declare no sampler named {name!r}",
                place=f"{self.project.file}: {render_pass.key}.inputs.{name}",
                hint=hint,
            )

    def compile_all(self) -> list[str]:
        """Compile every pass and check the project's uniforms against the shaders."""
        for render_pass in self.project.passes:
            self.program(render_pass)
        self.check_uniform_names(self.project.uniforms, place=f"{self.project.file}: [uniforms]")
        self.check_uniform_names(self.extra_uniforms, place=self.uniforms_place)
        self._compiled_all = True
        return [p.name for p in self.project.passes]

    def declared_uniforms(self) -> set[str]:
        """The uniforms some pass declares; compiles the passes not compiled yet."""
        declared: set[str] = set()
        for render_pass in self.project.passes:
            declared |= set(self.program(render_pass).declared)
        return declared

    def check_uniform_names(self, values: Mapping[str, object], *, place: str) -> None:
        """Refuse a value for a uniform no pass declares (``place`` names where it came from),
        as ``render --set`` does; compiles the passes not compiled yet."""
        declared = self.declared_uniforms()
        cube_project = any(t.cube for t in self.project.targets.values())
        for name in values:
            if cube_project and name in CUBE_SETTINGS:
                continue  # the runner itself reads them
            if name.split("[")[0].split(".")[0] not in declared:
                hint = did_you_mean(name, declared) or (
                    "declared uniforms: " + (", ".join(sorted(declared)) or "none")
                )
                raise UniformError(
                    f"no pass declares a uniform named {name!r}", place=place, hint=hint
                )

    def mesh(self, render_pass: Pass) -> Mesh:
        key = render_pass.name
        mesh = self._meshes.get(key)
        if mesh is None:
            if render_pass.mesh == "none":
                mesh = _attributeless_mesh(render_pass.vertex_count or 1)
            elif render_pass.mesh_file is not None:
                mesh = load_mesh(render_pass.mesh_file)
            else:
                mesh = load_mesh(render_pass.mesh)
            self._meshes[key] = mesh
        return mesh

    def use_mesh(self, pass_name: str, mesh: Mesh) -> None:
        """Draw ``mesh`` in pass ``pass_name`` instead of the one the pass names."""
        self._meshes[pass_name] = mesh

    def target(self, name: str) -> RenderTarget:
        """The render target ``name`` (of a feedback target: the one drawn this frame)."""
        if self.project.targets[name].feedback:
            return self.feedback_target(name).current
        target = self._targets.get(name)
        if target is None:
            spec = self.project.targets[name]
            colors = [(a.name, a.format) for a in spec.colors]
            try:
                target = RenderTarget(
                    spec.size,
                    colors,
                    depth=spec.depth,
                    name=name,
                    layers=spec.layers,
                    cube=spec.cube,
                )
            except InputError as exc:
                if not (spec.layered or spec.cube):
                    raise
                raise ProjectError(
                    exc.message, place=f"{self.project.file}: targets.{name}", hint=exc.hint
                ) from None
            self._targets[name] = target
        return target

    def feedback_target(self, name: str) -> FeedbackTarget:
        """The two textures of a ``feedback = true`` target, made once (frame 0 reads the
        first writer's clear colour, zeros when it keeps)."""
        pair = self._feedback.get(name)
        if pair is None:
            spec = self.project.targets[name]
            writers = self.project.writers_of(name)
            initial = writers[0].clear if writers and writers[0].clear else (0.0, 0.0, 0.0, 0.0)
            pair = FeedbackTarget(
                spec.size,
                [(a.name, a.format) for a in spec.colors],
                depth=spec.depth,
                name=name,
                initial=initial,
            )
            self._feedback[name] = pair
        return pair

    def texture(self, name: str) -> object:
        texture = self._textures.get(name)
        if texture is None:
            place = f"{self.project.file}: textures.{name}"
            try:
                texture = self._load_texture(name, place)
            except InputError as exc:
                raise _placed(exc, place) from None
            self._textures[name] = texture
        return texture

    def _load_texture(self, name: str, place: str) -> object:
        """Texture ``name`` of the project's ``[textures]``, made from its file(s)."""
        spec = self.project.textures[name]
        if spec.kind == "2d":
            data = load_texture_image(spec.file)  # type: ignore[arg-type]
            return texture_2d(data, filter=spec.filter, wrap=spec.wrap, place=place)
        if spec.kind == "3d":
            data = load_texture_volume(spec.file)  # type: ignore[arg-type]
            return texture_3d(data, filter=spec.filter, wrap=spec.wrap, place=place)
        if spec.is_equirect:
            faces = cube_faces_from_equirect(load_texture_image(spec.file))  # type: ignore[arg-type]
            return texture_cube(faces, filter=spec.filter, place=place)
        faces = [load_texture_image(face) for face in spec.faces]
        return texture_cube(faces, filter=spec.filter, place=place)

    def _bound(self, render_pass: Pass, file_textures: Mapping[str, object]) -> dict[str, Any]:
        """Every texture a pass samples: its ``inputs``, then sampler uniforms given files."""
        return {**self._inputs(render_pass), **file_textures}

    def _file_samplers(
        self,
        render_pass: Pass,
        compiled: CompiledProgram,
        values: Mapping[str, object],
        places: Mapping[str, str],
    ) -> dict[str, object]:
        """Sampler uniforms given a file path, in ``[uniforms]``, a pass's ``uniforms`` or
        ``--set``: the texture their GLSL type samples (a cube map for ``samplerCube``).

        The pass's ``inputs`` bind a sampler unless ``--set`` names it (the command line
        wins). Relative paths start in the project folder, those from ``--set`` in the
        current folder.
        """
        bound: dict[str, object] = {}
        for name, value in values.items():
            info = compiled.uniforms.get(compiled.renamed.get(name, name))
            if info is None or not is_sampler(info.glsl_type):
                continue
            place = places.get(name, f"{self.project.file}: {render_pass.key}")
            if not isinstance(value, str | os.PathLike):
                # a number for a sampler would leave it unbound: black, silently
                if name in self.extra_uniforms and gl_draw.is_texture(value):
                    bound[name] = value  # a texture made by the Python caller
                    continue
                if name in self.extra_uniforms and isinstance(value, np.ndarray):
                    bound[name] = self._array_texture(name, value, info.glsl_type, place)
                    continue
                raise gl_draw.sampler_value_error(name, value, info.glsl_type, place)
            from_cli = name in self.extra_uniforms  # the caller's, not the project file's
            if name in render_pass.inputs and not from_cli:
                continue
            path = coerce_uniform(
                name,
                value,
                info.glsl_type,
                info.array_length,
                place=place,
                base_dir=None if from_cli else self.project.root,
            )
            try:
                bound[name] = texture_for_sampler(
                    str(path), info.glsl_type, place=place, defaults=sampler_defaults(name)
                )
            except InputError as exc:
                raise _placed(exc, place) from None
        return bound

    def _array_texture(self, name: str, array: np.ndarray, sampler: str, place: str) -> object:
        """The texture of a caller's array, made once per array (not every frame)."""
        held = self._arrays.get(name)
        if held is None or held[0] is not array:
            held = (array, array_texture(name, array, sampler, place))
            self._arrays[name] = held
        return held[1]

    # -- rendering ------------------------------------------------------------------

    def frame_state(self, index: int, fps: float) -> FrameState:
        project = self.project
        spec = project.camera
        first_mesh = self.mesh(project.passes[0])
        if self.camera_override is not None:
            camera = self.camera_override
        elif spec is not None:
            camera = Camera(
                eye=spec.eye,
                target=spec.target,
                up=spec.up,
                fov_y=spec.fov,
                near=spec.near,
                far=spec.far,
            )
        else:
            camera = Camera.framing(first_mesh, aspect=project.size[0] / project.size[1])
        turntable = self.turntable if self.turntable is not None else bool(spec and spec.turntable)
        total = self.animation_frames or project.frames
        if turntable and total > 1:
            camera = camera.orbit(360.0 * index / total)
        lights = [
            Light(position=light.position, color=light.color, intensity=light.intensity)
            for light in project.lights
        ]
        return FrameState(
            size=project.size,
            camera=camera,
            time=self.start_time + index / fps,
            time_delta=1.0 / fps,
            frame=index,
            lights=lights,
        )

    def _inputs(self, render_pass: Pass) -> dict[str, object]:
        bound: dict[str, object] = {}
        for sampler, ref in render_pass.inputs.items():
            if ref.texture is not None:
                bound[sampler] = self.texture(ref.texture)
            elif ref.previous:
                previous = self.feedback_target(ref.target).previous  # type: ignore[arg-type]
                bound[sampler] = previous.texture(ref.attachment)
            else:
                bound[sampler] = self.target(ref.target).texture(ref.attachment)  # type: ignore[arg-type]
        return bound

    def _uniforms(
        self, render_pass: Pass, compiled: CompiledProgram
    ) -> tuple[dict[str, object], dict[str, str]]:
        """The pass's uniform values and, for messages, the key each one came from."""
        # Project-wide values go to the passes that declare them; a pass's own are strict.
        file = self.project.file
        values: dict[str, object] = {}
        places: dict[str, str] = {}
        for source, table in (
            ("[uniforms]", self.project.uniforms),
            ("--set", self.extra_uniforms),
        ):
            for name, value in table.items():
                if self.active_uniforms_only and not _active(compiled, name):
                    continue  # declared for another variant of the same file
                if name.split("[")[0].split(".")[0] in compiled.declared:
                    values[name] = value
                    places[name] = (
                        self.uniforms_place if source == "--set" else f"{file}: uniforms.{name}"
                    )
        for name, value in render_pass.uniforms.items():
            if name not in self.extra_uniforms:  # the command line wins
                values[name] = value
                places[name] = f"{file}: {render_pass.key}.uniforms.{name}"
        return values, places

    def cube_settings(self, render_pass: Pass) -> tuple[tuple[float, float, float], float, float]:
        """(centre, near, far) of a pass that draws into a cube target.

        From ``--set``, else the pass's ``uniforms``, else ``[uniforms]`` (as for any uniform):
        ``CubeCenter`` (default the origin), ``CubeNear`` (0.1) and ``CubeFar`` (100).
        """
        file = self.project.file
        found: dict[str, tuple[object, str]] = {}
        for table, where in (  # later tables win
            (self.project.uniforms, "uniforms"),
            (render_pass.uniforms, f"{render_pass.key}.uniforms"),
            (self.extra_uniforms, self.uniforms_place),
        ):
            for name in CUBE_SETTINGS:
                if name in table:
                    found[name] = (table[name], where)

        def numbers(name: str, count: int, default: tuple[float, ...]) -> tuple[float, ...]:
            if name not in found:
                return default
            raw, where = found[name]
            try:
                values = np.asarray(
                    [float(v) for v in str(raw).strip("[]() ").replace(",", " ").split()]
                    if isinstance(raw, str)
                    else raw,
                    dtype=np.float64,
                ).reshape(-1)
            except (TypeError, ValueError):
                values = np.zeros(0)
            if values.shape != (count,) or not np.isfinite(values).all():
                raise ProjectError(
                    f"{name} must be {count} finite number{'s' if count > 1 else ''}, got {raw!r}",
                    place=where if where == self.uniforms_place else f"{file}: {where}.{name}",
                    hint=f"{name} = {list(default) if count > 1 else default[0]}",
                )
            return tuple(float(v) for v in values)

        center = numbers("CubeCenter", 3, (0.0, 0.0, 0.0))
        (near,) = numbers("CubeNear", 1, (0.1,))
        (far,) = numbers("CubeFar", 1, (100.0,))
        if not 0.0 < near < far:
            raise ProjectError(
                f"a cube pass needs 0 < CubeNear < CubeFar, got {near} and {far}",
                place=f"{file}: {render_pass.key}.uniforms",
            )
        return (center[0], center[1], center[2]), near, far

    def _cube_pass(
        self,
        render_pass: Pass,
        compiled: CompiledProgram,
        state: FrameState,
        uniforms: dict[str, object],
        places: dict[str, str],
    ) -> FrameState:
        """Feed a cube pass's face matrices; its camera becomes face +x's at the centre."""
        center, near, far = self.cube_settings(render_pass)
        for name in CUBE_SETTINGS:
            if name in compiled.declared:
                uniforms[name] = (
                    center if name == "CubeCenter" else (near if name == "CubeNear" else far)
                )
                places.setdefault(name, f"{self.project.file}: {render_pass.key}")
            else:
                uniforms.pop(name, None)
        if "FaceViewProjection" not in uniforms:
            uniforms["FaceViewProjection"] = cube_face_view_projections(center, near, far)
            places["FaceViewProjection"] = f"{self.project.file}: {render_pass.key} (cube faces)"
        if "FaceViewProjection" not in compiled.declared:
            uniforms.pop("FaceViewProjection")
        size = self.project.targets[render_pass.target].size
        return replace(state, camera=cube_face_cameras(center, near, far)[0], size=size)

    def run_frame(self, index: int = 0, *, fps: float | None = None) -> None:
        """Run every pass for frame ``index``.

        With feedback targets frame n reads frame n-1, so frames run in order: asking for
        a later frame first runs the ones skipped, an earlier one starts again from 0.
        """
        if not self._compiled_all:
            self.compile_all()
        feedback = [n for n, t in self.project.targets.items() if t.feedback]
        if not feedback:
            self._run_passes(index, fps)
            return
        if index < self._next_frame:
            for name in feedback:
                self.feedback_target(name).reset()
            self._next_frame = 0
        for frame in range(self._next_frame, index + 1):
            for name in feedback:
                writers = self.project.writers_of(name)
                self.feedback_target(name).advance(keep=bool(writers) and writers[0].clear is None)
            self._run_passes(frame, fps)
            self._next_frame = frame + 1

    def _run_passes(self, index: int, fps: float | None) -> None:
        state = self.frame_state(index, fps or self.project.fps)
        for render_pass in self.project.passes:
            compiled = self.program(render_pass)
            mesh = self.mesh(render_pass)
            model = render_pass.model.matrix()
            pass_state = replace(state, model=model)
            uniforms, places = self._uniforms(render_pass, compiled)
            file_textures = self._file_samplers(render_pass, compiled, uniforms, places)
            if self.project.targets[render_pass.target].cube:
                pass_state = self._cube_pass(render_pass, compiled, pass_state, uniforms, places)
            matrices = FrameMatrices(pass_state)
            place = f"{self.project.file}: {render_pass.key}"
            if render_pass.capture:
                self.captures[render_pass.name] = run_capture(
                    compiled,
                    mesh,
                    render_pass.primitive,
                    matrices=matrices,
                    uniforms=uniforms,
                    textures=self._bound(render_pass, file_textures),
                    place=place,
                    places=places,
                    instances=render_pass.instances,
                )
                if render_pass.fragment is None and render_pass.shader is None:
                    continue
            gl_draw.draw(
                compiled,
                mesh,
                render_pass.primitive,
                self.target(render_pass.target),
                gl_draw.PassState(
                    clear=render_pass.clear,
                    clear_depth=render_pass.clear_depth,
                    depth_test=render_pass.depth_test,
                    depth_write=render_pass.depth_write,
                    cull=render_pass.cull,
                    blend=render_pass.blend,
                ),
                matrices=matrices,
                uniforms=uniforms,
                textures=self._bound(render_pass, file_textures),
                place=place,
                places=places,
                instances=render_pass.instances,
            )

    def read(self, name: str | None = None) -> Image:
        """Read a target attachment (``"target.attachment"``; default: the project output)."""
        if name is None:
            target_name, attachment = self.project.output.target, self.project.output.attachment
        else:
            target_name, _, attachment = name.partition(".")
        target = self.target(target_name)
        if attachment == "depth":
            depth = target.read_depth()
            return as_image(np.dstack([depth, depth, depth, np.ones_like(depth)]))
        return as_image(target.read(attachment or None))

    def render_frame_uint8(self, index: int = 0, *, fps: float | None = None) -> np.ndarray:
        """Run frame ``index`` and read the output back as 8-bit (H, W, 4)."""
        self.run_frame(index, fps=fps)
        output = self.project.output
        if output.attachment == "depth":
            return (np.clip(self.read(), 0, 1) * 255 + 0.5).astype(np.uint8)
        return self.target(output.target).read_uint8(output.attachment or None)

    def render_frame(self, index: int = 0, *, fps: float | None = None) -> Image:
        """Run frame ``index`` and return the output image, float32 (H, W, 4)."""
        self.run_frame(index, fps=fps)
        return self.read()


def _active(compiled: CompiledProgram, name: str) -> bool:
    """Whether uniform ``name`` (``"a"``, ``"s.member"``, ``"a[2]"``) is active in ``compiled``."""
    base = compiled.renamed.get(name, name).split("[")[0].split(".")[0]
    return any(key == base or key.startswith((base + ".", base + "[")) for key in compiled.uniforms)


def _placed(exc: InputError, place: str) -> InputError:
    """``exc`` placed at a project key path, the file the loader named kept in the message."""
    if exc.place == place:
        return exc
    message = f"{exc.place}: {exc.message}" if exc.place else exc.message
    return type(exc)(message, place=place, hint=exc.hint)


def resize_project(project: Project, size: tuple[int, int]) -> Project:
    """The same project at another output size (targets that follow the screen follow it)."""
    old = project.size
    new_size = (int(size[0]), int(size[1]))
    targets = {}
    for name, target in project.targets.items():
        if target.size == old and not target.cube:  # a cube keeps its square faces
            target = replace(target, size=new_size)
        targets[name] = target
    return replace(project, size=new_size, targets=targets)


RENDER_PROJECT_OPTIONS = ("frame", "size", "uniforms", "defines", "camera", "turntable")


def render_project(
    path: str | os.PathLike[str],
    *,
    frame: int = 0,
    size: tuple[int, int] | None = None,
    uniforms: Mapping[str, object] | None = None,
    defines: Mapping[str, object] | None = None,
    camera: Camera | str | None = None,
    turntable: bool | None = None,
    **unknown: object,
) -> Image:
    """Render one frame of a project folder and return its output image (float32 H x W x 4).

    ``frame`` is a whole number >= 0; the other options are :meth:`ProjectRunner.open`'s.
    An unknown option is an :class:`~shaderworks.errors.OptionError` (a TypeError too, with a
    did-you-mean), as :func:`shaderworks.render` gives.
    """
    check_options(unknown, RENDER_PROJECT_OPTIONS)
    frame = check_whole(frame, "frame", minimum=0)
    runner = ProjectRunner.open(
        path, size=size, uniforms=uniforms, defines=defines, camera=camera, turntable=turntable
    )
    return runner.render_frame(frame)


__all__ = [
    "CUBE_FACES",
    "ProjectRunner",
    "cube_face_cameras",
    "cube_face_view_projections",
    "load_project",
    "render_project",
    "resize_project",
]
