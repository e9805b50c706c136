"""glslViewer's multipass convention, run as an in-memory project (the same runner).

glslViewer compiles one fragment file several times, each time with another define:

* ``BUFFER_0`` ... ``BUFFER_n``: one fullscreen pass per buffer, in order, each drawn into
  a float texture that every pass reads as ``uniform sampler2D u_buffer0`` ... A buffer does
  not read itself; a buffer reading a later one gets that buffer's previous frame.
* ``DOUBLE_BUFFER_0`` ...: ping-pong buffers, drawn after the plain ones, read as
  ``u_doubleBuffer0`` ...; a double buffer reading itself (or a later one) gets the previous
  frame (frame 0 reads zeros).
* ``BACKGROUND`` (with a model only): a fullscreen pass drawn first, behind the model.
* ``POSTPROCESSING``: the scene (the main pass, and the background) is drawn into
  ``u_scene`` (colour) and ``u_sceneDepth`` (depth), then the file runs once more with
  ``POSTPROCESSING`` defined as a fullscreen pass onto the screen.
* the main pass: the file without any of these defines (with a vertex shader: the model,
  drawn with depth testing; without: a fullscreen pass).

:func:`scan` finds which of them a shader uses from the names its *live* preprocessor
conditions mention (``#ifdef BUFFER_0``, ``#elif defined(DOUBLE_BUFFER_1)``, ...; comments and
blocks inside ``#if 0`` do not count; included files are not scanned). Buffer ``n`` mentioned
means buffers ``0..n`` exist. :func:`glslviewer_runner` builds the
:class:`~shaderworks.project.schema.Project` of those passes (targets ``buffer<i>``,
``doubleBuffer<i>``, ``scene``; all rgba32f at the render size; double buffers are feedback
targets) and returns its :class:`~shaderworks.project.runner.ProjectRunner`.

A pass binds only the samplers its own variant declares (found in the active code of the
file with that pass's define); a declaration inside an included file is not seen.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType

from shaderworks.errors import GLSLError, InputError, check_whole
from shaderworks.gl.targets import check_size
from shaderworks.glsl.declarations import declared_uniforms
from shaderworks.glsl.preprocessor import analyze, condition_names
from shaderworks.glsl.source import ShaderSource, check_include_dirs, load_source
from shaderworks.image import Image
from shaderworks.project.runner import ProjectRunner
from shaderworks.project.schema import (
    Attachment,
    InputRef,
    OutputRef,
    Pass,
    Project,
    Target,
)
from shaderworks.scene.camera import Camera
from shaderworks.scene.mesh import Mesh

_NAME = re.compile(r"(DOUBLE_)?BUFFER_(\d+)")
_MENTIONS = re.compile(r"BUFFER_\d|POSTPROCESSING|BACKGROUND")
MAX_BUFFERS = 16
"""Most buffers (and double buffers) a shader may use: far more than glslViewer's examples."""

SCREEN = "screen"


@dataclass(frozen=True)
class Multipass:
    """Which of glslViewer's passes a fragment shader uses."""

    buffers: int = 0
    double_buffers: int = 0
    background: bool = False
    postprocessing: bool = False

    def __bool__(self) -> bool:
        return bool(self.buffers or self.double_buffers or self.background or self.postprocessing)


def live_condition_names(text: str, defines: Mapping[str, object] | None = None) -> set[str]:
    """Names mentioned by the conditional directives the preprocessor evaluates.

    A directive counts when the group around it is active: the ``#elif`` of a group whose
    first branch failed is evaluated, one inside ``#if 0`` is not.
    """
    analysis = analyze(text, defines=defines)
    names: set[str] = set()
    parents: list[bool] = []
    for directive, was_active in analysis.directives:
        if not directive.is_conditional:
            continue
        if directive.name in ("if", "ifdef", "ifndef"):
            parents.append(was_active)
            live = was_active
        elif directive.name == "endif":
            if parents:
                parents.pop()
            continue
        else:  # elif, else: evaluated when the group's parent is active
            live = parents[-1] if parents else True
        if live:
            names |= condition_names(directive)
    return names


def scan(text: str, defines: Mapping[str, object] | None = None) -> Multipass:
    """The glslViewer passes ``text`` asks for (an empty :class:`Multipass`: none).

    A shader whose conditions cannot be evaluated uses none here: compiling it reports why.
    """
    try:
        names = live_condition_names(text, defines)
    except GLSLError:
        return Multipass()
    buffers = double = 0
    for name in names:
        match = _NAME.fullmatch(name)
        if match is None:
            continue
        number = int(match.group(2))
        if number >= MAX_BUFFERS:
            kind = "DOUBLE_BUFFER" if match.group(1) else "BUFFER"
            raise InputError(
                f"the shader tests {name}: at most {MAX_BUFFERS} {kind}s are supported",
                hint=f"number the buffers 0..{MAX_BUFFERS - 1}",
            )
        if match.group(1):
            double = max(double, number + 1)
        else:
            buffers = max(buffers, number + 1)
    return Multipass(buffers, double, "BACKGROUND" in names, "POSTPROCESSING" in names)


def declared_samplers(text: str, defines: Mapping[str, object]) -> set[str]:
    """The ``sampler2D`` uniforms declared in the active code of ``text`` with ``defines``."""
    code = analyze(text, defines=defines).active_code()
    return {d.name for d in declared_uniforms(code).values() if d.glsl_type == "sampler2D"}


def _shader(value: str | os.PathLike[str] | ShaderSource, label: str) -> ShaderSource:
    if isinstance(value, ShaderSource):
        return value
    return load_source(value, label=label)


def _place(source: ShaderSource) -> Path:
    """The path the in-memory project is named by (the file, or a name for GLSL text)."""
    if source.path is not None:
        return source.path
    return Path.cwd() / source.name


def _target(name: str, size: tuple[int, int], *, depth: bool, feedback: bool = False) -> Target:
    return Target(name, size, (Attachment("color", "rgba32f", 0),), depth=depth, feedback=feedback)


@dataclass
class _Builder:
    fragment: ShaderSource
    file: Path
    defines: Mapping[str, object]
    targets: dict[str, Target]
    passes: list[Pass]

    def add(
        self,
        name: str,
        define: str | None,
        target: str,
        reads: Mapping[str, str],
        *,
        vertex: Path | None = None,
        mesh: str = "quad",
        mesh_file: Path | None = None,
        clear: tuple[float, float, float, float] | None = (0.0, 0.0, 0.0, 0.0),
    ) -> None:
        """A pass of the file with ``define`` set, sampling the ``reads`` it declares."""
        defines = {**self.defines, **({define: "1"} if define else {})}
        declared = declared_samplers(self.fragment.text, defines)
        index = len(self.passes)
        inputs: dict[str, InputRef] = {}
        for sampler, source in reads.items():
            if sampler not in declared:
                continue
            source_target, _, attachment = source.partition(".")
            spec = self.targets[source_target]
            writers = [p.index for p in self.passes if p.target == source_target]
            # a feedback target read in (or before) its first writer holds the last frame
            previous = spec.feedback and (not writers or index <= writers[0])
            inputs[sampler] = InputRef(
                sampler,
                source,
                target=source_target,
                attachment=attachment or "color",
                previous=previous,
            )
        fullscreen = vertex is None
        has_depth = self.targets[target].depth
        first = not any(p.target == target for p in self.passes)
        self.passes.append(
            Pass(
                name=name,
                index=index,
                stages=("fragment",) if fullscreen else ("vertex", "fragment"),
                vertex=vertex,
                fragment=self.file,
                mesh=mesh,
                mesh_file=mesh_file,
                target=target,
                clear=clear,
                clear_depth=first and has_depth,
                depth_test=has_depth and not fullscreen,
                # on: the pass's depth clear honours the depth mask; a fullscreen pass
                # writes no depth anyway, with the depth test off
                depth_write=has_depth,
                inputs=MappingProxyType(inputs),
                defines=MappingProxyType({define: "1"} if define else {}),
            )
        )


def glslviewer_project(
    fragment: ShaderSource,
    multipass: Multipass,
    *,
    vertex: ShaderSource | None = None,
    mesh: str | os.PathLike[str] | None = None,
    size: tuple[int, int] = (512, 512),
    frames: int = 1,
    fps: float = 30.0,
    defines: Mapping[str, object] | None = None,
) -> tuple[Project, dict[Path, ShaderSource]]:
    """The project of glslViewer's passes for ``fragment`` (see the module's text), and the
    shader sources its passes name by path (for GLSL text that is not a file)."""
    file = _place(fragment)
    sources = {file: fragment}
    vertex_file = None
    if vertex is not None:
        vertex_file = _place(vertex)
        if vertex_file == file:
            vertex_file = file.with_name(file.name + ".vert")
        sources[vertex_file] = vertex
    mesh_name, mesh_file = "quad", None
    if vertex is not None:
        mesh_name = "sphere"
        if mesh is not None:
            text = os.fspath(mesh)
            if "/" in text or "\\" in text or Path(text).suffix:
                mesh_name, mesh_file = "file", Path(text).resolve()
            else:
                mesh_name = text
    elif mesh is not None and os.fspath(mesh) != "quad":
        raise InputError(
            f"mesh {os.fspath(mesh)!r} (--mesh): a glslViewer shader draws a model only with "
            "a vertex shader",
            hint="give the model's vertex shader too (--vertex), or leave the mesh out",
        )
    builder = _Builder(fragment, file, dict(defines or {}), {}, [])
    targets = builder.targets
    targets[SCREEN] = Target(
        SCREEN, size, (Attachment("color", "rgba32f", 0),), True, 1, False, True
    )
    nb, nd = multipass.buffers, multipass.double_buffers
    reads_buffer = {
        i: declared_samplers(fragment.text, {**builder.defines, f"BUFFER_{i}": "1"})
        for i in range(nb)
    }
    for j in range(nb):
        # a buffer read by an earlier one is read before it is drawn: its last frame
        later = any(f"u_buffer{j}" in reads_buffer[i] for i in range(j))
        targets[f"buffer{j}"] = _target(f"buffer{j}", size, depth=False, feedback=later)
    for j in range(nd):
        targets[f"doubleBuffer{j}"] = _target(f"doubleBuffer{j}", size, depth=False, feedback=True)
    model = vertex is not None
    scene = multipass.postprocessing
    if scene:
        targets["scene"] = _target("scene", size, depth=True)
    buffers = {f"u_buffer{j}": f"buffer{j}" for j in range(nb)}
    doubles = {f"u_doubleBuffer{j}": f"doubleBuffer{j}" for j in range(nd)}
    for i in range(nb):
        others = {k: v for k, v in buffers.items() if k != f"u_buffer{i}"}
        builder.add(f"BUFFER_{i}", f"BUFFER_{i}", f"buffer{i}", {**others, **doubles})
    for i in range(nd):
        builder.add(
            f"DOUBLE_BUFFER_{i}", f"DOUBLE_BUFFER_{i}", f"doubleBuffer{i}", {**buffers, **doubles}
        )
    main_target = "scene" if scene else SCREEN
    if model and multipass.background:
        builder.add("BACKGROUND", "BACKGROUND", main_target, {**buffers, **doubles})
    builder.add(
        "main",
        None,
        main_target,
        {**buffers, **doubles},
        vertex=vertex_file,
        mesh=mesh_name,
        mesh_file=mesh_file,
        clear=None if model and multipass.background else (0.0, 0.0, 0.0, 0.0),
    )
    if scene:
        builder.add(
            "POSTPROCESSING",
            "POSTPROCESSING",
            SCREEN,
            {**buffers, **doubles, "u_scene": "scene.color", "u_sceneDepth": "scene.depth"},
        )
    project = Project(
        root=file.parent,
        file=file,
        name=file.stem,
        size=size,
        frames=frames,
        fps=fps,
        output=OutputRef(SCREEN, "color"),
        camera=None,
        lights=(),
        uniforms=MappingProxyType({}),
        defines=MappingProxyType({}),
        textures=MappingProxyType({}),
        targets=MappingProxyType(targets),
        passes=tuple(builder.passes),
    )
    return project, sources


def glslviewer_runner(
    fragment: str | os.PathLike[str] | ShaderSource,
    *,
    vertex: str | os.PathLike[str] | ShaderSource | None = None,
    mesh: str | os.PathLike[str] | Mesh | None = None,
    size: tuple[int, int] = (512, 512),
    uniforms: Mapping[str, object] | None = None,
    defines: Mapping[str, object] | None = None,
    camera: Camera | str | None = None,
    frames: int = 1,
    fps: float = 30.0,
    start_time: float = 0.0,
    multipass: Multipass | None = None,
    uniforms_place: str = "uniforms",
    camera_place: str = "camera",
    include_dirs: Sequence[str | os.PathLike[str]] = (),
) -> ProjectRunner:
    """A :class:`ProjectRunner` for glslViewer's passes of ``fragment`` (path or text).

    ``multipass`` defaults to what :func:`scan` finds (none: just the main pass, as glslViewer
    runs a shader without buffers). Frame ``i`` is at time ``start_time + i / fps``.
    ``mesh`` (a name, a file or a :class:`Mesh`) is the model the vertex shader draws
    (default: the sphere); without a camera it is framed from +z, as a plain render does.
    """
    source = _shader(fragment, "fragment shader")
    vertex_source = _shader(vertex, "vertex shader") if vertex is not None else None
    if multipass is None:
        multipass = scan(source.text, defines)
    mesh_object = mesh if isinstance(mesh, Mesh) else None
    project, sources = glslviewer_project(
        source,
        multipass,
        vertex=vertex_source,
        mesh=None if isinstance(mesh, Mesh) else mesh,
        size=size,
        frames=frames,
        fps=fps,
        defines=defines,
    )
    runner = ProjectRunner(
        project,
        uniforms=uniforms,
        defines=defines,
        camera=camera,
        uniforms_place=uniforms_place,
        camera_place=camera_place,
        sources=sources,
    )
    runner.start_time = start_time
    runner.confine_includes = False  # a loose file's includes: relative to it, and -I
    runner.include_dirs = tuple(Path(d) for d in include_dirs)
    runner.active_uniforms_only = True  # u_tex0 may be used by one buffer's variant only
    main = next(p for p in project.passes if p.name == "main")
    if vertex_source is not None:
        model = mesh_object if mesh_object is not None else runner.mesh(main)
        runner.use_mesh(main.name, model)
        if camera is None:
            runner.camera_override = Camera.framing(model, aspect=size[0] / size[1])
    return runner


GLSLVIEWER_OPTIONS = (
    "size",
    "uniforms",
    "defines",
    "camera",
    "mesh",
    "time",
    "frame",
    "include_dirs",
)
"""The options of :func:`shaderworks.render` that glslViewer multipass rendering takes."""


def render_glslviewer(
    vertex: str | os.PathLike[str] | ShaderSource | None,
    fragment: str | os.PathLike[str] | ShaderSource,
    geometry: object = None,
    *,
    force: bool = False,
    options: Mapping[str, object] | None = None,
) -> Image | None:
    """:func:`shaderworks.render` of a glslViewer multipass shader, or None when ``fragment``
    uses none of glslViewer's passes (and ``force`` is false): then it is a plain render.

    Frame ``frame`` (default 0) is at ``time``; frames before it run first (1/30 s apart), so
    double buffers hold what they would after an animation of that many frames.
    """
    options = dict(options or {})
    source = _shader(fragment, "fragment shader")
    defines = options.get("defines")
    if defines is not None and not isinstance(defines, Mapping):
        return None  # make_draw's own message names the mistake
    if not force and not _MENTIONS.search(source.text):
        return None  # the common case, without a preprocessor pass
    multipass = scan(source.text, defines)
    if not multipass and not force:
        return None
    unused = [name for name in options if name not in GLSLVIEWER_OPTIONS]
    if geometry is not None:
        unused.insert(0, "geometry")
    if unused:
        raise InputError(
            f"{', '.join(unused)}: not used when rendering glslViewer's passes "
            f"(BUFFER_n, DOUBLE_BUFFER_n, BACKGROUND, POSTPROCESSING)",
            hint=f"glslViewer mode takes {', '.join(GLSLVIEWER_OPTIONS)}; pass glslviewer=False "
            "to render the shader once, without its passes",
        )
    frame = check_whole(options.get("frame", 0), "frame", minimum=0)
    time = options.get("time", 0.0)
    if isinstance(time, bool) or not isinstance(time, int | float) or not math.isfinite(time):
        raise InputError(f"time: expected a finite number, got {time!r}")
    fps = 30.0
    size = check_size(options.get("size", (512, 512)))
    runner = glslviewer_runner(
        source,
        vertex=vertex,
        mesh=options.get("mesh"),  # type: ignore[arg-type]
        size=size,
        uniforms=options.get("uniforms"),  # type: ignore[arg-type]
        defines=defines,
        camera=options.get("camera"),  # type: ignore[arg-type]
        frames=frame + 1,
        fps=fps,
        start_time=float(time) - frame / fps,
        multipass=multipass,
        include_dirs=check_include_dirs(options.get("include_dirs", ())),
    )
    return runner.render_frame(frame)


__all__ = [
    "GLSLVIEWER_OPTIONS",
    "MAX_BUFFERS",
    "Multipass",
    "declared_samplers",
    "glslviewer_project",
    "glslviewer_runner",
    "live_condition_names",
    "render_glslviewer",
    "scan",
]
