"""The CLI's commands. Each parses what argparse gave it and calls the library."""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import re
import sys
from collections.abc import Collection, Iterable, Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

from shaderworks.cli.ao_bake import cmd_ao_bake as cmd_ao_bake  # dispatched by name
from shaderworks.cli.main import (
    channel_values,
    parse_defines,
    parse_sets,
    texture_values,
    uniform_values,
)
from shaderworks.errors import InputError, ShaderworksError
from shaderworks.progress import progress_bar

if TYPE_CHECKING:
    import numpy as np

    from shaderworks.api import Renderer
    from shaderworks.gl.program import CompiledProgram
    from shaderworks.io.writers import Yuv420Frame
    from shaderworks.project.runner import ProjectRunner
    from shaderworks.scene.camera import Camera
    from shaderworks.vocabulary import StageName

DEFAULT_SIZE = (512, 512)


def _clear(text: str) -> tuple[float, float, float, float]:
    from shaderworks.uniform_values import coerce_uniform

    value = coerce_uniform("--clear", text, "vec4", place="--clear")
    # cast: a vec4 comes back as four numbers; the return type cannot say so (it depends on
    # the GLSL type named by a string)
    r, g, b, a = cast("tuple[float, float, float, float]", value)
    return (float(r), float(g), float(b), float(a))


def render_animation(frames, count: int, output: Path, fps: float) -> Path:  # noqa: ANN001
    """Write ``count`` frames from the iterator ``frames`` (images, or the yuv420p frames of
    :func:`yuv420p_frames` for an MP4) with a progress bar."""
    from shaderworks.io.writers import FrameWriter, Yuv420Frame

    with progress_bar() as bar, FrameWriter(output, fps=fps, count=count) as writer:
        task = bar.add_task(f"rendering {output}", total=count)
        for image in frames:
            if isinstance(image, Yuv420Frame):  # converted on the GPU already (MP4)
                writer.append_yuv420p(image.data, image.size)
            else:
                writer.append(image)
            bar.advance(task)
    return output


def yuv420p_frames(renderer: Renderer, calls: Iterable[dict[str, Any]]) -> Iterator[Yuv420Frame]:
    """The frames of ``renderer`` drawn with each keyword set of ``calls``, as yuv420p bytes
    for an MP4: converted by a shader pass and read back one frame late, so the read-back
    of a frame overlaps the draw of the next (see :mod:`shaderworks.gl.yuv`)."""
    import numpy as np

    from shaderworks.diagnose import coverage_warning

    def drawn() -> Iterator[Any]:  # moderngl textures (cli/ does not import moderngl)
        for call in calls:
            renderer._draw(**call)  # the frame stays on the GPU: no RGB read-back
            # what frame_uint8 says of a frame that drew nothing (8-bit: never NaN)
            coverage_warning(np.zeros((1, 1, 3), np.uint8), samples=renderer._samples)
            yield renderer.target.texture()

    return _converted(drawn(), renderer.spec.size)


def _converted(textures: Iterator[Any], size: tuple[int, int]) -> Iterator[Yuv420Frame]:
    from shaderworks.gl.yuv import yuv420p_frames as converted
    from shaderworks.io.writers import Yuv420Frame

    for data in converted(textures, size):
        yield Yuv420Frame(data, size)


def _runner_yuv420p(runner: ProjectRunner, frames: int, fps: float) -> Iterator[Yuv420Frame] | None:
    """A project's frames as yuv420p (see :func:`yuv420p_frames`), or None where its output
    is a depth, layered or cube attachment, or its width is not one the conversion takes."""
    from shaderworks.gl.yuv import supported

    output = runner.project.output
    target = runner.target(output.target)
    if output.attachment == "depth" or target.layered or target.cube:
        return None
    if not supported(target.size):
        return None

    def drawn() -> Iterator[Any]:
        for i in range(frames):
            runner.run_frame(i, fps=fps)
            yield runner.target(output.target).texture(output.attachment or None)

    return _converted(drawn(), target.size)


def _draw_from_args(args: argparse.Namespace):  # noqa: ANN202
    from shaderworks import api

    if not (args.vertex or args.fragment or args.shader or args.geometry):
        raise InputError(
            "nothing to render",
            hint="give --fragment (and --vertex, --geometry) or a project folder",
        )
    if args.point_size != 1.0:  # 1 is the GL minimum: every driver draws it
        from shaderworks.gl.context import point_size_range

        low, high = point_size_range()
        if not low <= args.point_size <= high:
            raise InputError(
                f"--point-size {args.point_size:g} is outside the driver's point sizes "
                f"{low:g}..{high:g} (GL_POINT_SIZE_RANGE): it would draw nothing",
                hint=f"use {low:g} to {high:g}, or draw larger points as quads (a geometry "
                "shader that emits a triangle strip)",
            )
    spec = api.make_draw(
        args.vertex,
        args.fragment,
        args.geometry,
        shader=args.shader,
        mesh=args.mesh,
        size=args.size or DEFAULT_SIZE,
        uniforms=uniform_values(args),
        defines=parse_defines(args.defines),
        include_dirs=args.include_dirs,
        primitive=args.primitive,
        camera=args.camera,
        camera_place="--camera",
        time=args.time,
        clear=_clear(args.clear),
        cull=args.cull,
        blend=args.blend,
        point_size=args.point_size,
        output_primitive=args.output_primitive,
        max_vertices=args.max_vertices,
    )
    spec.place = "--set"
    spec.places = _non_set_places(args)
    spec.fps = getattr(args, "fps", None) or spec.fps  # iTimeDelta/TimeDelta: one frame at --fps
    return spec


def eight_bit_output(output: Path) -> bool:
    """PNG, GIF and MP4 store 8-bit colour; EXR and NPY keep floats."""
    from shaderworks.io.writers import output_kind

    kind = output_kind(output)
    if kind == "video":
        return True
    if kind == "sequence":
        return "%" not in output.name or output.suffix.lower() == ".png"
    return output.suffix.lower() == ".png"


# render options that describe a single draw; a project file describes its passes itself
_DRAW_OPTIONS: dict[str, object] = {
    "vertex": None,
    "geometry": None,
    "fragment": None,
    "shader": None,
    "mesh": None,
    "primitive": "triangles",
    "output_primitive": None,
    "max_vertices": None,
    "cull": "none",
    "blend": "none",
    "clear": "0,0,0,0",
    "point_size": 1.0,
    "time": 0.0,
    "include_dirs": [],
}


def _leave_out_unread_images(
    args: argparse.Namespace, declared: Collection[str], values: dict[str, object]
) -> None:
    """Drop the ``--texture`` images for ``u_tex<n>`` samplers no shader declares (as
    compiled: with -D, stage sections and glslViewer's buffer variants): glslViewer gives a
    shader every image on its command line and ignores the ones it does not read (The Book of
    Shaders gives some shaders two), so an extra image is a warning, not an error."""
    import warnings

    set_by_hand = parse_sets(args.sets)
    for name, file in texture_values(args).items():
        if name not in declared and name not in set_by_hand and name in values:
            warnings.warn(
                f"--texture {file}: the shaders declare no sampler {name}, so the image is not "
                "used (as glslViewer ignores it)",
                UserWarning,
                stacklevel=2,
            )
            del values[name]


def _refuse_draw_options_with_project(args: argparse.Namespace, command: str = "render") -> None:
    given = [
        name for name, default in _DRAW_OPTIONS.items() if getattr(args, name, default) != default
    ]
    if command == "check" and args.defines:
        given.append("D")
    if given:
        flags = ", ".join(("-" if name == "D" else "--") + name.replace("_", "-") for name in given)
        takes = (
            "render takes --size, --set, -D, --camera, --frames, --fps and --turntable"
            if command == "render"
            else "check takes the project alone"
        )
        raise InputError(
            f"{flags} {'does' if len(given) == 1 else 'do'} not apply to a project",
            hint=f"set them in the project's shaderworks.toml (per pass); with a project, {takes}",
        )


_GLSLVIEWER_REFUSES: tuple[str, ...] = ("geometry", "shader", "primitive", "output_primitive")
_GLSLVIEWER_REFUSES += ("max_vertices", "cull", "blend", "clear", "point_size")


def _glslviewer_runner(args: argparse.Namespace):  # noqa: ANN202
    """A runner of glslViewer's passes for ``-f FILE`` (--glslviewer, or a shader that tests
    BUFFER_n, DOUBLE_BUFFER_n, BACKGROUND or POSTPROCESSING); None for a plain render."""
    from shaderworks.glsl.source import check_include_dirs, load_source
    from shaderworks.project.multipass import glslviewer_runner, scan

    if not args.fragment or args.shader:
        if getattr(args, "glslviewer", False):
            raise InputError(
                "--glslviewer needs the fragment shader (-f FILE)",
                hint="glslViewer runs one fragment file once per buffer; give it with -f",
            )
        return None
    defines = parse_defines(args.defines)
    source = load_source(args.fragment, label="fragment shader")
    multipass = scan(source.text, defines)
    if not multipass and not getattr(args, "glslviewer", False):
        return None
    given = [n for n in _GLSLVIEWER_REFUSES if getattr(args, n, None) != _DRAW_OPTIONS.get(n)]
    if given:
        flags = ", ".join("--" + name.replace("_", "-") for name in given)
        raise InputError(
            f"{flags}: not used when rendering glslViewer's passes (BUFFER_n, DOUBLE_BUFFER_n, "
            "BACKGROUND, POSTPROCESSING)",
            hint="glslViewer mode takes -v, --mesh, --size, --set, -D, --camera, --time, "
            "--frames, --fps and --turntable",
        )
    fps = args.fps or 30.0
    runner = glslviewer_runner(
        source,
        vertex=args.vertex,
        mesh=args.mesh,
        size=args.size or DEFAULT_SIZE,
        uniforms=uniform_values(args),
        defines=defines,
        camera=args.camera,
        fps=fps,
        start_time=args.time,
        multipass=multipass,
        uniforms_place="--set",
        camera_place="--camera",
        include_dirs=check_include_dirs(args.include_dirs),
    )
    runner.turntable = args.turntable or None
    return runner


def _non_set_places(args: argparse.Namespace) -> dict[str, str]:
    """The uniforms given by --texture or --channel<n> (not by --set), and that flag, for
    messages."""
    by_hand = parse_sets(args.sets)
    places = {name: "--texture" for name in texture_values(args) if name not in by_hand}
    for name in channel_values(args):
        if name not in by_hand:
            places[name] = f"--channel{name[len('iChannel') :]}"
    return places


def _refuse_output_over_inputs(output: Path, args: argparse.Namespace) -> None:
    """Refuse an output that is one of the render's own inputs (a shader file, the mesh, a
    texture given with --set, --texture or --channel<n>, a face of a cube-map folder, the
    project file): writing it would destroy that input."""
    import os

    from shaderworks.uniform_values import split_sampler_value

    if not output.is_file():
        return  # nothing there to overwrite
    inputs: list[tuple[str, str]] = [
        (flag, value)
        for flag, value in (
            ("--vertex", args.vertex),
            ("--geometry", args.geometry),
            ("--fragment", args.fragment),
            ("--shader", args.shader),
            ("--mesh", args.mesh),
        )
        if value
    ]
    flags = _non_set_places(args)
    inputs += [
        (flags.get(name, f"--set {name}"), value) for name, value in uniform_values(args).items()
    ]
    if args.project:
        project = Path(args.project)
        inputs.append(
            ("the project", str(project / "shaderworks.toml" if project.is_dir() else project))
        )
    for flag, value in inputs:
        if flag.startswith(("--set", "--texture", "--channel")):
            with contextlib.suppress(ShaderworksError):  # a bad option is said later
                value = split_sampler_value(value)[0]  # "tex.png:nearest" reads tex.png
        try:  # samefile raises for a path that does not exist (GLSL text, a mesh name)
            same = os.path.samefile(value, output)
            # a cube map's folder of faces: writing into it replaces (or adds) a face
            same = same or (os.path.isdir(value) and os.path.samefile(value, output.parent))
        except (OSError, ValueError):  # GLSL text, a built-in mesh name, a number
            same = False
        if same:
            raise InputError(
                f"-o {output} is the input given by {flag}: rendering would overwrite it",
                hint="write the output to another file",
            )


def _write_runner(runner: ProjectRunner, output: Path, frames: int, fps: float) -> int:
    """Render ``frames`` frames of a project runner into ``output`` (an image or an
    animation, as its suffix says) and print where it went."""
    from shaderworks.io.writers import output_kind, write_image

    runner.animation_frames = frames  # a turntable orbits once over what is rendered
    read = runner.render_frame_uint8 if eight_bit_output(output) else runner.render_frame
    yuv = _runner_yuv420p(runner, frames, fps) if output.suffix.lower() == ".mp4" else None
    if output_kind(output) == "image" and frames == 1:
        write_image(output, read(0, fps=fps))
    elif yuv is not None:
        render_animation(yuv, frames, output, fps)
    else:
        render_animation((read(i, fps=fps) for i in range(frames)), frames, output, fps)
    print(output)
    return 0


def cmd_render(args: argparse.Namespace) -> int:
    from shaderworks import api
    from shaderworks.io.writers import check_output_path, output_kind, write_image
    from shaderworks.scene.camera import Camera

    output = check_output_path(args.output)
    kind = output_kind(output)
    eight_bit = eight_bit_output(output)
    _refuse_output_over_inputs(output, args)
    if args.project:
        from shaderworks.project.runner import ProjectRunner

        _refuse_draw_options_with_project(args)
        runner = ProjectRunner.open(
            args.project,
            size=args.size,
            uniforms=uniform_values(args),
            defines=parse_defines(args.defines),
            camera=args.camera,
            turntable=args.turntable or None,
            uniforms_place="--set",
            camera_place="--camera",
        )
        frames = args.frames or (runner.frames if kind != "image" else 1)
        _leave_out_unread_images(args, runner.declared_uniforms(), runner.extra_uniforms)
        return _write_runner(runner, output, frames, args.fps or runner.fps)

    glslviewer = _glslviewer_runner(args)
    if glslviewer is not None:  # glslViewer's BUFFER_n / POSTPROCESSING passes: a project
        _leave_out_unread_images(args, glslviewer.declared_uniforms(), glslviewer.extra_uniforms)
        return _write_runner(glslviewer, output, args.frames or 1, args.fps or 30.0)

    spec = _draw_from_args(args)
    if texture_values(args):
        from shaderworks.gl.program import build_program

        values = dict(spec.uniforms)
        _leave_out_unread_images(args, build_program(spec.request).declared, values)
        spec = dataclasses.replace(spec, uniforms=values)
    renderer = api.Renderer(spec, color_format="rgba8" if eight_bit else "rgba32f")

    def draw(
        *, time: float | None = None, frame: int | None = None, camera: Camera | None = None
    ) -> np.ndarray:
        if kind == "video":  # GIF and MP4 keep no alpha: read three channels only
            return renderer.frame_uint8(components=3, time=time, frame=frame, camera=camera)
        if eight_bit:
            return renderer.frame_uint8(time=time, frame=frame, camera=camera)
        return renderer.frame(time=time, frame=frame, camera=camera)

    frames = args.frames or 1
    fps = args.fps or 30.0
    if kind == "image" and frames == 1 and not args.turntable:
        write_image(output, draw())
        print(output)
        return 0
    base = spec.camera or Camera.framing(spec.mesh, aspect=spec.size[0] / spec.size[1])

    def calls():  # noqa: ANN202
        for i in range(frames):
            camera = base.orbit(360.0 * i / frames) if args.turntable else base
            yield {"time": args.time + i / fps, "frame": i, "camera": camera}

    from shaderworks.gl.yuv import supported

    if output.suffix.lower() == ".mp4" and supported(spec.size):
        render_animation(yuv420p_frames(renderer, calls()), frames, output, fps)
    else:
        render_animation((draw(**call) for call in calls()), frames, output, fps)
    print(output)
    return 0


def cmd_check(args: argparse.Namespace) -> int:
    from shaderworks import api

    if args.project:
        from shaderworks.project.runner import ProjectRunner

        _refuse_draw_options_with_project(args, command="check")
        runner = ProjectRunner.open(args.project)
        for name in runner.compile_all():
            print(f"ok: pass {name}")
        return 0
    if not (args.vertex or args.fragment or args.shader or args.geometry):
        raise InputError("nothing to check", hint="give --vertex/--geometry/--fragment or --shader")
    compiled = api.check(
        args.vertex,
        args.fragment,
        args.geometry,
        shader=args.shader,
        defines=parse_defines(args.defines),
        include_dirs=args.include_dirs,
        primitive=args.primitive,
        output_primitive=args.output_primitive,
        max_vertices=args.max_vertices,
    )
    from shaderworks.gl.draw import check_geometry_input

    check_geometry_input(compiled, args.primitive)  # render would draw nothing: say so now
    stages = ", ".join(compiled.stages)
    uniforms = ", ".join(f"{u.glsl_type} {n}" for n, u in sorted(compiled.uniforms.items()))
    channels = _check_channels(compiled, args)
    print(f"ok: {stages} compiled and linked")
    if uniforms:
        print(f"active uniforms: {uniforms}")
    for line in channels:
        print(line)
    return 0


_STAGE_SECTION = re.compile(r"^\s*#\s*if(?:def)?\b.*\b(VERTEX|GEOMETRY|FRAGMENT)_SHADER\b", re.M)


def _doctor_shader(args: argparse.Namespace) -> int:
    from shaderworks.explain import explain_shader
    from shaderworks.glsl.source import load_source

    stages: dict[str, str | None] = {
        "vertex": args.vertex,
        "geometry": args.geometry,
        "fragment": args.fragment,
    }
    shader = None
    if args.shader:
        source = load_source(args.shader, label="--shader")
        if _STAGE_SECTION.search(source.text):
            shader = args.shader
        else:
            stage = _guess_stage(Path(args.shader), source.text)
            if stages[stage]:
                raise InputError(
                    f"--shader {args.shader} is a {stage} shader, and --{stage} is given too",
                    hint=f"give one {stage} shader",
                )
            stages[stage] = args.shader
    report = explain_shader(
        stages["vertex"],
        stages["fragment"],
        stages["geometry"],
        shader=shader,
        uniforms=uniform_values(args),
        defines=parse_defines(args.defines),
        include_dirs=args.include_dirs,
        places={"*": "--set", **_non_set_places(args)},
    )
    print(report.text())
    return 0


def _check_channels(compiled: CompiledProgram, args: argparse.Namespace) -> list[str]:
    """check --channelN FILE: the shader samples iChannelN and the file loads as its texture;
    one line per channel to print."""
    from shaderworks.errors import UniformError
    from shaderworks.gl.gltypes import is_sampler
    from shaderworks.gl.textures import sampler_defaults, texture_for_sampler

    lines: list[str] = []
    for name, path in channel_values(args).items():
        flag = f"--channel{name[8:]}"
        info = compiled.uniforms.get(name)
        if info is None or not is_sampler(info.glsl_type):
            raise UniformError(
                f"{path}: the shader has no active sampler {name}",
                place=flag,
                hint=f"sample {name} in the shader (texture({name}, uv)), or drop {flag}",
            )
        texture = texture_for_sampler(
            path, info.glsl_type, place=flag, defaults=sampler_defaults(name)
        )
        lines.append(f"{name}: {path} ({'x'.join(str(n) for n in texture.size)})")
    return lines


def cmd_doctor(args: argparse.Namespace) -> int:
    import platform

    if args.shader or args.vertex or args.geometry or args.fragment:
        return _doctor_shader(args)

    from shaderworks.gl.context import capabilities, moderngl_version

    caps = capabilities()
    print(f"renderer:      {caps.renderer}{'  (software)' if caps.software else ''}")
    print(f"vendor:        {caps.vendor}")
    print(f"OpenGL:        {caps.version}")
    print(f"GLSL:          {caps.glsl_version}")
    print(f"moderngl:      {moderngl_version()}")
    print(f"python:        {platform.python_version()}")
    print(f"extensions:    {caps.extensions}")
    from shaderworks.gl.context import max_geometry_output_components

    limits = {**caps.limits}
    limits.setdefault("GL_MAX_GEOMETRY_TOTAL_OUTPUT_COMPONENTS", max_geometry_output_components())
    for name, value in limits.items():
        print(f"{name + ':':<48} {value}")
    geometry = caps.version_code >= 320
    print(f"geometry shaders: {'yes' if geometry else 'no'}; transform feedback: yes")
    from shaderworks.noise.api import choose_backend

    backend, why = choose_backend()
    print(f"noise backend (auto): {backend} ({why})")
    return 0


def _guess_stage(path: Path, text: str) -> StageName:
    suffix = path.suffix.lower()
    suffixes_of: dict[StageName, tuple[str, ...]] = {
        "vertex": (".vert", ".vs", ".vsh"),
        "geometry": (".geom", ".gs", ".gsh"),
        "fragment": (".frag", ".fs", ".fsh"),
    }
    for stage, suffixes in suffixes_of.items():
        if suffix in suffixes:
            return stage
    if "EmitVertex" in text or "gl_PositionIn" in text:
        return "geometry"
    fragment_words = ("gl_FragColor", "gl_FragData", "gl_FragCoord", "mainImage", "discard")
    if any(word in text for word in fragment_words):
        return "fragment"
    return "vertex"


def cmd_convert_legacy(args: argparse.Namespace) -> int:
    from shaderworks.glsl import legacy
    from shaderworks.glsl.source import load_source, preprocess

    source = load_source(args.file, label="shader")
    # argparse limits --stage to vocabulary.STAGES
    stage: StageName = args.stage or _guess_stage(Path(args.file), source.text)
    geometry_only = {
        "--primitive": args.primitive,
        "--output-primitive": args.output_primitive,
        "--max-vertices": args.max_vertices,
    }
    given = [flag for flag, value in geometry_only.items() if value is not None]
    if given and stage != "geometry":
        raise InputError(
            f"{', '.join(given)}: {args.file} is a {stage} shader; "
            f"{'this option shapes' if len(given) == 1 else 'these options shape'} "
            "geometry shaders only",
            hint="drop it, or give --stage geometry if the file is a geometry shader",
        )
    pre = preprocess(source, project_root=source.folder)
    converted = legacy.convert_program(
        {stage: pre.text},
        input_primitive=args.primitive,
        output_primitive=args.output_primitive,
        max_vertices=args.max_vertices,
        source_name={stage: source.name},
    )
    legacy.warn_notes(converted[stage], pre.origin, source.name)  # e.g. max_vertices chosen
    sys.stdout.write(converted[stage].text)
    return 0


SIGNED_KINDS = ("value", "perlin", "simplex", "fbm", "warped")


def cmd_noise(args: argparse.Namespace) -> int:
    import numpy as np

    from shaderworks import noise
    from shaderworks.io.writers import atomic_path, write_image

    output = Path(args.output)
    suffix = output.suffix.lower()
    if suffix not in (".png", ".exr", ".npy"):
        raise InputError(f"-o {output}: noise is written as .png, .exr or .npy")
    kind = args.kind
    _refuse_foreign_noise_options(args)
    if suffix != ".npy" and args.k == "all":
        raise InputError(
            f"--k all with -o {output}: an image shows one distance, not F1..F4",
            hint="write .npy for all four (an HxWx4 array), or pick one with --k 1..4",
        )
    if suffix != ".npy" and args.depth:
        raise InputError(
            f"--depth {args.depth} with -o {output}: an image holds one 2D slice, not a 3D grid",
            hint="write .npy for the whole grid, or drop --depth for a 2D image",
        )
    options: dict[str, object] = {"seed": args.seed}
    if kind in ("value", "perlin", "simplex") and (args.octaves or 1) > 1:
        options["kind"] = kind
        kind = "fbm"
    if kind in _FRACTAL_KINDS:
        options.update(
            octaves=args.octaves or 5, lacunarity=args.lacunarity, persistence=args.persistence
        )
    if kind == "worley":
        options.update(k=args.k, metric=args.metric, jitter=args.jitter)
    width, height = args.size
    shape = (args.depth, height, width) if args.depth else (height, width)
    # --scale counts lattice cells across the width; the other axes keep the cells square
    scale = [args.scale, args.scale * height / width]
    if args.depth:
        scale.append(args.scale * args.depth / width)
    _check_noise_grid(args, kind, scale)
    values = noise.grid(
        kind,
        shape,
        scale=tuple(scale),
        offset=args.offset,
        tile=args.tile,
        backend=args.backend,
        **options,
    )
    values = np.asarray(values, dtype=np.float32)
    if suffix == ".npy":
        with atomic_path(output) as tmp, open(tmp, "wb") as handle:
            np.save(handle, values, allow_pickle=False)
    else:
        shown = (values + 1.0) * 0.5 if suffix == ".png" and kind in SIGNED_KINDS else values
        rgba = np.dstack([shown, shown, shown, np.ones_like(shown)])
        write_image(output, rgba)
    print(output)
    return 0


def _check_noise_grid(args: argparse.Namespace, kind: str, scale: list[float]) -> None:
    """What the grid options mean together, checked with the flags' names."""
    from shaderworks.vocabulary import MAX_SIZE

    width, height = args.size
    if args.depth and args.kind == "spot":
        raise InputError("--depth: spot noise is 2D only", hint="drop --depth, or use worley")
    if args.depth and args.depth * height > MAX_SIZE:
        raise InputError(
            f"--depth {args.depth} with --size {width}x{height}: {args.depth} slices of "
            f"{height} rows are more than the {MAX_SIZE} rows one evaluation holds",
            hint=f"keep depth x height <= {MAX_SIZE}",
        )
    if not args.tile:
        return
    from shaderworks.noise.api import TILEABLE_KINDS

    if kind not in TILEABLE_KINDS:
        raise InputError(
            f"--tile: {args.kind} noise cannot tile", hint="tile " + ", ".join(TILEABLE_KINDS)
        )
    axes = ("width", "height", "depth")
    for axis, cells in zip(axes, scale, strict=False):
        if abs(cells - round(cells)) > 1e-9:
            raise InputError(
                f"--tile needs whole lattice cells on every axis: --scale {args.scale:g} over "
                f"--size {width}x{height} gives {cells:g} cells across the {axis}",
                hint="choose --scale and --size so that scale x height / width (and depth) "
                "are whole numbers",
            )


_FRACTAL_KINDS = ("fbm", "turbulence", "ridged")
# option -> (its default, the kinds it applies to); value, perlin and simplex take the
# fractal options too (with --octaves above 1 they become their fBm)
_NOISE_OPTIONS: dict[str, tuple[object, tuple[str, ...]]] = {
    "octaves": (None, ("value", "perlin", "simplex", *_FRACTAL_KINDS)),
    "lacunarity": (2.0, ("value", "perlin", "simplex", *_FRACTAL_KINDS)),
    "persistence": (0.5, ("value", "perlin", "simplex", *_FRACTAL_KINDS)),
    "k": (1, ("worley",)),
    "metric": ("euclidean", ("worley",)),
    "jitter": (1.0, ("worley",)),
}


def _refuse_foreign_noise_options(args: argparse.Namespace) -> None:
    """An option the chosen kind ignores would be silently dropped: refuse it instead."""
    from shaderworks.noise import KINDS

    if args.kind not in KINDS:
        return  # the noise API names the unknown kind
    for name, (default, kinds) in _NOISE_OPTIONS.items():
        if getattr(args, name) == default:
            continue
        if args.kind not in kinds:
            raise InputError(
                f"--{name} does not apply to {args.kind} noise",
                hint=f"--{name} shapes {', '.join(kinds)} noise",
            )
        fractal_option = name in ("lacunarity", "persistence")
        if fractal_option and args.kind not in _FRACTAL_KINDS and (args.octaves or 1) == 1:
            raise InputError(
                f"--{name} shapes a fractal sum: {args.kind} noise of one octave ignores it",
                hint=f"add --octaves N (N > 1) for the fBm of {args.kind} noise",
            )


def cmd_noise_report(args: argparse.Namespace) -> int:
    from shaderworks.io.writers import check_output_path
    from shaderworks.noise.report import write_noise_report

    output = check_output_path(args.output)
    index = write_noise_report(args.kinds, output, size=args.size, seed=args.seed)
    print(index)
    return 0


def cmd_rng_report(args: argparse.Namespace) -> int:
    from shaderworks.io.writers import check_output_path
    from shaderworks.rng import generator_names
    from shaderworks.rng.report import write_rng_report

    output = check_output_path(args.output)
    names = args.generators or generator_names()
    index = write_rng_report(
        names, output, quick=args.quick, dieharder=False if args.no_dieharder else None
    )
    print(index)
    return 0


def cmd_spectral(args: argparse.Namespace) -> int:
    from shaderworks.rng.spectral import spectral_table_text, spectral_test

    print(spectral_table_text(spectral_test(args.a, args.m, c=args.c, t_max=args.t_max)))
    return 0


def cmd_gui(args: argparse.Namespace) -> int:
    from shaderworks.gui import make_server

    try:
        server = make_server(args.project, port=args.port)
    except OSError as exc:
        raise InputError(
            f"--port {args.port}: cannot listen ({exc.strerror})", hint="try --port 0"
        ) from None
    host, port = server.server_address[:2]
    assert isinstance(host, str)  # an AF_INET socket names its host as str (stubs allow bytes)
    print(f"tuning {args.project}: open http://{host}:{port}/  (Ctrl-C stops)", flush=True)
    try:
        server.serve_forever()
    except KeyboardInterrupt:
        pass
    finally:
        server.server_close()
    return 0


def cmd_new(args: argparse.Namespace) -> int:
    from shaderworks.io.writers import check_output_path
    from shaderworks.project.scaffold import new_project

    folder = check_output_path(args.name, flag="new NAME")
    path = new_project(folder, folder.name, template=args.template)
    print(f"created {path}; render it with: shaderworks render {path} -o {path}/out.png")
    return 0


def cmd_schema(args: argparse.Namespace) -> int:
    import json

    from shaderworks.project import json_schema

    text = json.dumps(json_schema(), indent=2, ensure_ascii=False) + "\n"
    if args.output is None:
        sys.stdout.write(text)
        return 0
    from shaderworks.io.writers import atomic_path, check_output_path

    output = check_output_path(args.output)
    if output.is_dir():
        raise InputError(f"{output} is a folder", hint="give a file name, e.g. -o schema.json")
    if not output.parent.is_dir():
        raise InputError(f"no folder {output.parent}", place="-o")
    with atomic_path(output) as tmp:
        tmp.write_text(text, encoding="utf-8")
    print(f"wrote {output}")
    return 0


def cmd_demo(args: argparse.Namespace) -> int:
    from shaderworks.gallery import examples_root, write_gallery
    from shaderworks.io.writers import check_output_path, staged_folder, write_image
    from shaderworks.project.runner import ProjectRunner

    out = check_output_path(args.output)
    runner = ProjectRunner.open(examples_root() / "brick-3")
    with staged_folder(out) as stage:  # all or nothing: a failed gallery keeps no brick.png
        write_image(stage / "brick.png", runner.render_frame_uint8(0))
        write_gallery(stage / "gallery")
    path, index = out / "brick.png", out / "gallery" / "index.html"
    print(f"the lecture's brick shader on a plane and a lit sphere: {path.resolve()}")
    print(f"the gallery of every example: {index.resolve()}")
    return 0


def cmd_gallery(args: argparse.Namespace) -> int:
    from shaderworks.gallery import write_gallery

    root = Path(args.examples) if args.examples else None  # None: the shipped examples
    only = None
    if args.only is not None:
        only = [name.strip() for part in args.only for name in part.split(",")]
        if not all(only):  # `--only ''` or `--only a,,b`: never "all of them"
            raise InputError(
                f"--only {','.join(args.only)!r}: an empty example id",
                hint="give example ids separated by commas, e.g. --only brick-3,wood",
            )
    from shaderworks.io.writers import check_output_path

    index = write_gallery(check_output_path(args.output), examples=root, only=only)
    print(index)
    return 0


def _image_output(path: str, flag: str = "-o") -> Path:
    """An output path that names one image (.exr, .npy, .png), checked before the work."""
    from shaderworks.io.writers import IMAGE_SUFFIXES, check_output_path, output_kind

    output = check_output_path(path, flag=flag)
    if output_kind(output) != "image":
        raise InputError(
            f"{flag} {path}: not a single image",
            hint="name an image file ending in " + ", ".join(IMAGE_SUFFIXES),
        )
    return output


def cmd_ao_reference(args: argparse.Namespace) -> int:
    import time

    import numpy as np

    from shaderworks.io.writers import write_image
    from shaderworks.project.runner import ProjectRunner
    from shaderworks.project.views import view_of
    from shaderworks.reference import ambient_occlusion

    output = _image_output(args.output)
    runner = ProjectRunner.open(args.project, size=args.size)
    passes = None
    if args.passes is not None:
        passes = [p.strip() for p in args.passes.split(",") if p.strip()]
        if not passes:
            raise InputError(
                f"--passes {args.passes!r} names no pass", hint="e.g. --passes gbuffer"
            )
    view = view_of(runner, passes)
    start = time.perf_counter()
    result = ambient_occlusion(
        view,
        args.radius,
        rays=args.rays,
        seed=args.seed,
        normals=args.normals,
        workers=args.workers,
    )
    seconds = time.perf_counter() - start
    covered = result.covered
    image = np.zeros((*covered.shape, 4), np.float32)
    image[covered, :3] = result.accessibility[covered, None]
    image[..., 3] = covered
    write_image(output, image)
    count = int(covered.sum())
    width, height = view.size
    if count:
        mean = float(result.accessibility[covered].mean())
        worst = float(result.stderr[covered].max())
        summary = f"mean A {mean:.4f}, largest standard error {worst:.4f}"
    else:
        summary = "no pixel sees a mesh"
    print(
        f"ao-reference {width}x{height}: {count} covered pixels x {args.rays} rays, "
        f"R = {args.radius:g}: {summary} ({seconds:.1f} s); wrote {output}"
    )
    return 0


def cmd_compare(args: argparse.Namespace) -> int:
    import numpy as np

    from shaderworks.io.writers import read_image, write_image
    from shaderworks.reference import compare_images

    output = None if args.output is None else _image_output(args.output)
    a = read_image(args.a)
    b = read_image(args.b)
    mask = None
    if args.mask is not None:
        if args.mask == "alpha":
            mask = (np.nan_to_num(a[..., 3]) > 0) & (np.nan_to_num(b[..., 3]) > 0)
        else:
            mask_image = read_image(args.mask)
            if mask_image.shape[:2] != a.shape[:2]:
                raise InputError(
                    f"--mask {args.mask}: {mask_image.shape[1]}x{mask_image.shape[0]} is not "
                    f"the images' {a.shape[1]}x{a.shape[0]}",
                    hint="give a mask image of the same size, or --mask alpha",
                )
            mask = np.nan_to_num(mask_image[..., 0]) > 0.5
    result = compare_images(a[..., :3], b[..., :3], mask=mask)
    print(f"{args.a} vs {args.b}: {result.summary()}")
    if output is not None:
        diff = np.nan_to_num(result.diff, nan=0.0)
        image = np.dstack([diff, diff, diff, np.ones_like(diff)]).astype(np.float32)
        write_image(output, image)
        print(f"wrote {output}")
    return 0
