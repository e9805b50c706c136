"""Build GL programs from user sources: preprocess, up-convert legacy GLSL, compile, cache.

Compile and link errors come back as :class:`ShaderCompileError` whose message points at the
user's file and line (through includes, injected defines and the legacy conversion).
"""

from __future__ import annotations

import hashlib
import os
import re
import types
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TypeVar

import moderngl

from shaderworks.errors import GLSLError
from shaderworks.filekinds import recently_modified
from shaderworks.gl.context import get_context
from shaderworks.gl.gltypes import glsl_type_name
from shaderworks.gl.session import session
from shaderworks.glsl import legacy, shadertoy
from shaderworks.glsl.annotations import UniformControl, uniform_controls
from shaderworks.glsl.declarations import UniformDeclaration, declared_uniforms
from shaderworks.glsl.diagnostics import (
    Diagnostic,
    ShaderCompileError,
    format_diagnostics,
    map_reported,
    parse_log,
)
from shaderworks.glsl.limits import check_compile_limits
from shaderworks.glsl.preprocessor import active_code, version_of
from shaderworks.glsl.source import (
    LineOrigin,
    Preprocessed,
    ShaderSource,
    Stage,
    define_text,
    library_root,
    preprocess,
    stages_in,
)
from shaderworks.glsl.tokens import scan
from shaderworks.vocabulary import STAGES

T = TypeVar("T")

_MODERNGL_STAGE = {
    "vertex_shader": "vertex",
    "geometry_shader": "geometry",
    "fragment_shader": "fragment",
}


def fullscreen_vertex_source(
    version: int | None = None, profile: str | None = None
) -> ShaderSource:
    """The vertex shader used when a pass gives only a fragment shader.

    OpenGL links a GLSL ES stage only with stages of the same ``#version``: for a fragment
    shader of ``#version 300 es``, ``310 es`` or ``320 es`` it is ``fullscreen_es.vert`` with
    that version line. Every other fragment shader (``#version 100`` and legacy GLSL are
    up-converted to core) gets ``fullscreen.vert``, ``#version 330 core``.
    """
    if profile == "es" and version is not None and version >= 300:
        path = library_root() / "pipeline" / "fullscreen_es.vert"
        text = path.read_text(encoding="utf-8")
        _, rest = text.split("\n", 1)
        return ShaderSource(text=f"#version {version} es\n{rest}", name="<fullscreen_es.vert>")
    path = library_root() / "pipeline" / "fullscreen.vert"
    return ShaderSource(text=path.read_text(encoding="utf-8"), name="<fullscreen.vert>")


@dataclass
class StageSource:
    """One stage as compiled, with the map from compiled line to user place."""

    stage: Stage
    text: str
    line_map: list[LineOrigin]
    name: str
    renamed: dict[str, str] = field(default_factory=dict)  # user name -> name in the GLSL

    def origin(self, line: int) -> LineOrigin:
        if 1 <= line <= len(self.line_map):
            return self.line_map[line - 1]
        return None


@dataclass
class UniformInfo:
    name: str
    glsl_type: str
    array_length: int
    member: moderngl.Uniform


@dataclass
class CompiledProgram:
    """A linked program plus what we know about its interface."""

    program: moderngl.Program
    stages: dict[Stage, StageSource]
    uniforms: dict[str, UniformInfo]  # active, as the driver reports them
    declared: dict[str, UniformDeclaration]  # declared in any stage (active or not)
    attributes: dict[str, moderngl.Attribute]
    varyings: tuple[str, ...] = ()
    input_primitive: str | None = None
    renamed: dict[str, str] = field(default_factory=dict)  # user name -> name in the GLSL
    controls: dict[str, UniformControl] = field(default_factory=dict)  # from // @ui
    # the built-in uniforms to feed, worked out on the first draw (gl/draw.py)
    builtin_plan: list[tuple[str, UniformInfo, str]] | None = None


@dataclass(frozen=True)
class ProgramRequest:
    """Everything that decides the compiled program (the cache key)."""

    vertex: ShaderSource | None = None
    geometry: ShaderSource | None = None
    fragment: ShaderSource | None = None
    defines: tuple[tuple[str, str], ...] = ()
    project_root: Path | None = None
    varyings: tuple[str, ...] = ()
    input_primitive: str | None = None
    output_primitive: str | None = None
    max_vertices: int | None = None
    need_fragment: bool = True
    include_dirs: tuple[Path, ...] = ()  # -I folders quoted includes are looked up in

    def key(self) -> tuple[object, ...]:
        def text(src: ShaderSource | None) -> tuple[str, str, str] | None:
            # the folder quoted includes are looked up from (the working directory for text)
            return (src.name, src.text, str(src.folder)) if src else None

        return (
            text(self.vertex),
            text(self.geometry),
            text(self.fragment),
            self.defines,
            str(self.project_root.resolve()) if self.project_root else None,
            self.varyings,
            self.input_primitive,
            self.output_primitive,
            self.max_vertices,
            self.need_fragment,
            tuple(str(d.resolve()) for d in self.include_dirs),
        )


def split_multistage(source: ShaderSource) -> dict[Stage, ShaderSource]:
    """A file holding several stages behind ``#ifdef VERTEX_SHADER`` etc., stage by stage."""
    found = stages_in(source.text)
    if not found:
        raise GLSLError(
            f"{source.name} has no stage sections",
            hint="wrap each stage in #ifdef VERTEX_SHADER / GEOMETRY_SHADER / FRAGMENT_SHADER",
        )
    return {stage: source for stage in STAGES if stage in found}


# (file, st_mtime_ns, st_size, digest): a file a program read. The digest of the content is
# kept only for files modified within the last seconds, whose timestamps may not yet tell
# two quick edits apart (filekinds.recently_modified).
Dependency = tuple[str, int, int, bytes | None]


def _digest(path: str) -> bytes | None:
    try:
        with open(path, "rb") as file:
            return hashlib.blake2b(file.read(), digest_size=16).digest()
    except OSError:
        return None


def _stat(path: str) -> Dependency:
    try:
        info = os.stat(path)
    except OSError:
        return (path, -1, -1, None)
    racy = recently_modified(info.st_mtime_ns)
    return (path, info.st_mtime_ns, info.st_size, _digest(path) if racy else None)


def _unchanged(dependencies: Sequence[Dependency]) -> bool:
    for path, mtime, size, digest in dependencies:
        try:
            info = os.stat(path)
        except OSError:
            if mtime != -1:
                return False
            continue
        if (info.st_mtime_ns, info.st_size) != (mtime, size):
            return False
        if digest is not None and _digest(path) != digest:
            return False
    return True


def _program_key(stages: Mapping[Stage, StageSource], request: ProgramRequest) -> tuple:
    """What the driver is given: the final text of each stage (and where its lines came
    from, which error messages and @ui places show), plus the captured varyings."""
    return (
        tuple((stage, s.name, s.text, tuple(s.line_map)) for stage, s in stages.items()),
        request.varyings,
    )


def _program_nbytes(stages: Mapping[Stage, StageSource]) -> int:
    # an estimate: the driver's compiled code and reflection grow with the source
    return 256 * 1024 + 16 * sum(len(s.text) for s in stages.values())


def build_program(request: ProgramRequest) -> CompiledProgram:
    """Compile and link, or return the cached program for the same sources and options.

    Two cache levels in the GL session: the request (the user's texts and options) maps to
    the files it read, with their modification times and sizes, and to the key of the final
    preprocessed text; that key maps to the linked program. An edited ``#include``d file is
    seen on the next call (its stat changed), and two requests that preprocess to the same
    text share one program.
    """
    owner = session()
    owner.collect()
    request_key = request.key()
    known = owner.program_requests.get(request_key)
    if known is not None:
        dependencies, program_key = known
        if _unchanged(dependencies):
            compiled = owner.programs.get(program_key)
            if compiled is not None:
                return compiled
    stages, dependencies = _prepare_with_dependencies(request)
    program_key = _program_key(stages, request)
    compiled = owner.programs.get(program_key)
    if compiled is None:
        compiled = _compile(request, stages)
        owner.programs.put(program_key, compiled, _program_nbytes(stages))
    owner.program_requests.put(
        request_key, (dependencies, program_key), sum(len(t) for t in _texts(request))
    )
    return compiled


def _texts(request: ProgramRequest) -> list[str]:
    return [src.text for src in (request.vertex, request.geometry, request.fragment) if src]


def _prepare_with_dependencies(
    request: ProgramRequest,
) -> tuple[dict[Stage, StageSource], tuple[Dependency, ...]]:
    """:func:`prepare_stages` plus the stat of every file the preprocessing read."""
    files: list[str] = []
    extensions = sorted(get_context().extensions)
    stages = prepare_stages(request, files=files, extensions=extensions)
    seen: dict[str, Dependency] = {}
    for path in files:
        if path not in seen:
            seen[path] = _stat(path)
    return stages, tuple(seen.values())


def prepare_stages(
    request: ProgramRequest,
    renamed: dict[str, str] | None = None,
    *,
    files: list[str] | None = None,
    extensions: Sequence[str] = (),
) -> dict[Stage, StageSource]:
    """Preprocess and up-convert every stage; no GL needed (``convert-legacy`` uses this).

    ``files``, when given, receives the path of every file read (the stages' own files and
    everything they include). ``extensions``: what the driver supports, so ``#ifdef
    GL_ARB_...`` takes the branch the driver will.
    """
    renamed = {} if renamed is None else renamed
    given: dict[Stage, ShaderSource] = {}
    for stage in STAGES:
        src = getattr(request, stage)
        if src is not None:
            given[stage] = src
    if "geometry" in given and "vertex" not in given:
        raise GLSLError(
            "a geometry shader needs a vertex shader",
            hint="attaching a geometry shader without a vertex shader is an error in OpenGL; "
            "pass --vertex too",
        )
    if "fragment" not in given and request.need_fragment and not request.varyings:
        raise GLSLError(
            "no fragment shader given",
            hint="pass --fragment (a fragment shader alone draws a fullscreen quad)",
        )
    defines = dict(request.defines)

    def run_preprocessor(stage: Stage, src: ShaderSource) -> Preprocessed:
        return preprocess(
            src,
            stage=stage,
            defines=defines,
            project_root=request.project_root,
            extensions=extensions,
            include_dirs=request.include_dirs,
        )

    pre = {stage: run_preprocessor(stage, src) for stage, src in given.items()}
    if "fragment" in pre and shadertoy.needs_wrapper(pre["fragment"].text):
        pre["fragment"] = shadertoy.wrap(pre["fragment"])
    if "vertex" not in given:
        fragment = pre.get("fragment")
        given["vertex"] = fullscreen_vertex_source(
            fragment.version if fragment else None, fragment.profile if fragment else None
        )
        pre["vertex"] = run_preprocessor("vertex", given["vertex"])
    if files is not None:
        for stage, src in given.items():
            if src.path is not None:
                files.append(str(src.path))
            files.extend(str(path) for path in pre[stage].paths)
            files.extend(str(path) for path in pre[stage].absent)  # stat: missing
    modern_versions = [
        p.version
        for p in pre.values()
        if p.version and p.version >= 330 and p.profile != "compatibility"
    ]
    target = max(modern_versions, default=330)
    # Stage tokens as names let us map the converter's error places back to user files.
    tokens = {stage: f"@stage-{stage}" for stage in given}
    try:
        converted = legacy.convert_program(
            {stage: p.text for stage, p in pre.items()},
            input_primitive=request.input_primitive,
            output_primitive=request.output_primitive,
            max_vertices=request.max_vertices,
            target_version=target,
            source_name=tokens,
        )
    except GLSLError as exc:
        raise _remap_place(exc, tokens, pre, given) from None
    if "geometry" in converted and not converted["geometry"].converted:
        _check_geometry_layout(converted["geometry"].text, pre["geometry"], given["geometry"])
        ignored = [
            name
            for name, value in (
                ("output_primitive", request.output_primitive),
                ("max_vertices", request.max_vertices),
            )
            if value is not None
        ]
        if ignored:  # a modern shader's own layout(..) out; decides: say so, not ignore it
            raise GLSLError(
                f"{' and '.join(ignored)} (--{' and --'.join(n.replace('_', '-') for n in ignored)}"
                f") shape legacy geometry shaders only: this geometry shader declares its "
                "own layout(...) out;",
                place=given["geometry"].name,
                hint="drop the option, or change the layout in the shader",
            )
    generated_es = given["vertex"].name == "<fullscreen_es.vert>" and "fragment" in converted
    if generated_es and _version_line(converted["fragment"].text)[1] != "es":
        # the ES fragment shader was up-converted to core (it used legacy built-ins): the
        # generated vertex shader follows it, or the two would not link
        given["vertex"] = fullscreen_vertex_source()
        pre["vertex"] = run_preprocessor("vertex", given["vertex"])
        converted = {
            **converted,
            "vertex": legacy.convert_program({"vertex": pre["vertex"].text})["vertex"],
        }
    _check_versions(converted, pre, given)
    stages: dict[Stage, StageSource] = {}
    for stage, conv in converted.items():
        legacy.warn_notes(conv, pre[stage].origin, given[stage].name)  # e.g. max_vertices
        renamed.update(conv.renamed)
        origins = pre[stage].line_map
        line_map = [origins[i] if i is not None and i < len(origins) else None for i in conv.origin]
        stages[stage] = StageSource(
            stage, conv.text, line_map, given[stage].name, dict(conv.renamed)
        )
    return stages


def _version_line(text: str) -> tuple[int, str | None]:
    """(number, profile) of a stage's ``#version`` as compiled (110 without one)."""
    version, profile, _ = version_of(scan(text))
    return (version or 110, profile)


def _describe_version(version: tuple[int, str | None], before: Preprocessed) -> str:
    number, profile = version
    shown = f"#version {number}" + (f" {profile}" if profile else "")
    if (before.version, before.profile) != (number, profile) and profile != "es":
        was = f"#version {before.version}" if before.version else "no #version (GLSL 1.10)"
        if before.profile:
            was += f" {before.profile}"
        return f"{shown} (up-converted from {was})"
    return shown


def _check_versions(
    converted: Mapping[Stage, legacy.ConvertedStage],
    pre: Mapping[Stage, Preprocessed],
    given: Mapping[Stage, ShaderSource],
) -> None:
    """Refuse a program that mixes a GLSL ES stage with stages of another version.

    OpenGL links ES stages only with stages of the very same ``#version``; the driver says
    only "all shaders must use same shading language version". Name both versions instead.
    """
    versions = {stage: _version_line(conv.text) for stage, conv in converted.items()}
    if not any(profile == "es" or number == 100 for number, profile in versions.values()):
        return
    if len(set(versions.values())) <= 1:
        return
    parts = [
        f"the {stage} shader {given[stage].name} is "
        + _describe_version(versions[stage], pre[stage])
        for stage in versions
    ]
    es_stage = next(s for s, (n, p) in versions.items() if p == "es" or n == 100)
    number, profile = versions[es_stage]
    wanted = f"#version {number}" + (f" {profile}" if profile else "")
    generated = [s for s in given.values() if s.name.startswith("<fullscreen")]
    hint = f"write {wanted} as the first line of every stage"
    if not generated and "fragment" in given and es_stage == "fragment":
        hint += (
            ", or, for a fullscreen pass, give the fragment shader alone (shaderworks adds a "
            "fullscreen vertex shader of its version)"
        )
    raise GLSLError(
        "GLSL ES stages link only with stages of the same #version: " + "; ".join(parts),
        place=given[es_stage].name,
        hint=hint,
    )


_LAYOUT_OUT = re.compile(r"layout\s*\(([^)]*)\)\s*out\s*;")


def _check_geometry_layout(text: str, pre: Preprocessed, source: ShaderSource) -> None:
    """The lecture's caveat (slide 76): a geometry shader must declare its vertex budget.

    Drivers report a missing ``max_vertices`` only at link time, without a line; say where.
    """
    code = active_code(text)  # comments and inactive #if blocks do not count
    layouts = list(_LAYOUT_OUT.finditer(code))
    if any("max_vertices" in m.group(1) for m in layouts):
        return
    if layouts:
        line = code[: layouts[0].start()].count("\n") + 1
        origin = pre.origin(line)
    else:
        origin = next((o for o in pre.line_map if o is not None), None)
    place = f"{origin[0]}:{origin[1]}" if origin else source.name
    raise GLSLError(
        "the geometry shader does not declare max_vertices",
        place=place,
        hint="write e.g. layout(triangle_strip, max_vertices = 3) out; "
        "(the most vertices one invocation may emit; the lecture's GL_GEOMETRY_VERTICES_OUT)",
    )


def _remap_place(
    exc: GLSLError,
    tokens: Mapping[Stage, str],
    pre: Mapping[Stage, Preprocessed],
    given: Mapping[Stage, ShaderSource],
) -> GLSLError:
    """Turn ``@stage-vertex:12`` (a line of preprocessed text) into the user's file:line."""
    for stage, token in tokens.items():
        for field_name in ("place", "message", "hint"):
            text = getattr(exc, field_name) or ""
            for match in re.finditer(re.escape(token) + r"(?::(\d+))?", text):
                line = int(match.group(1)) if match.group(1) else None
                origin = pre[stage].origin(line) if line else None
                where = f"{origin[0]}:{origin[1]}" if origin else given[stage].name
                text = text.replace(match.group(0), where, 1)
            setattr(exc, field_name, text or None)
    exc.args = (str(exc),)
    return exc


def check_geometry_budget(stage: StageSource, max_vertices: int) -> None:
    """Refuse a geometry shader whose max_vertices x output components exceeds the driver's
    GL_MAX_GEOMETRY_TOTAL_OUTPUT_COMPONENTS (llvmpipe does not check it; GPUs fail to link).

    ``max_vertices`` is the linked program's, so macros around the layout are resolved.
    """
    from shaderworks.gl.context import max_geometry_output_components
    from shaderworks.glsl.geometry_outputs import geometry_output_components

    components = geometry_output_components(stage.text)
    limit = max_geometry_output_components()
    if max_vertices * components <= limit:
        return
    lines = active_code(stage.text).splitlines()
    line = next((i + 1 for i, text in enumerate(lines) if "max_vertices" in text), 0)
    origin = stage.origin(line) if line else None
    raise GLSLError(
        f"the geometry shader may emit max_vertices = {max_vertices} vertices of "
        f"{components} output components each ({max_vertices * components}), more than "
        f"GL_MAX_GEOMETRY_TOTAL_OUTPUT_COMPONENTS = {limit}",
        place=f"{origin[0]}:{origin[1]}" if origin else stage.name,
        hint=f"emit at most {limit // components} vertices per invocation (split the work "
        "over instances or passes), or pass fewer or smaller outputs",
    )


def _split_moderngl_error(message: str) -> list[tuple[str | None, str]]:
    """moderngl reports ``GLSL Compiler failed\\n\\nvertex_shader\\n=====\\n<log>``."""
    parts: list[tuple[str | None, str]] = []
    current: str | None = None
    buffer: list[str] = []
    lines = message.splitlines()
    i = 0
    while i < len(lines):
        line = lines[i].strip()
        if line in _MODERNGL_STAGE and i + 1 < len(lines) and lines[i + 1].startswith("==="):
            if buffer:
                parts.append((current, "\n".join(buffer)))
            current, buffer = _MODERNGL_STAGE[line], []
            i += 2
            continue
        if line == "Program" and i + 1 < len(lines) and lines[i + 1].startswith("==="):
            i += 2  # the header moderngl puts above a link log
            continue
        if line not in ("GLSL Compiler failed", "GLSL Linker failed"):
            buffer.append(lines[i])
        i += 1
    if buffer:
        parts.append((current, "\n".join(buffer)))
    return parts


def _link(ctx: moderngl.Context, **sources: Any) -> moderngl.Program:
    return ctx.program(**sources)


def _labelled(function: Callable[..., T], stages: Mapping[Stage, StageSource]) -> Callable[..., T]:
    """``function`` under a name that says which shaders it compiles.

    Nothing in Python survives a crash inside the driver's compiler, but the fault handler
    (the CLI enables it) prints the frames on the stack: this one then reads
    ``File "main.frag, <fullscreen.vert>", line 1 in <the OpenGL driver compiling ...>``.
    """
    names = ", ".join(dict.fromkeys(s.name for s in stages.values()))
    code = function.__code__.replace(
        co_filename=names, co_name="<the OpenGL driver compiling these shaders>", co_firstlineno=1
    )
    return types.FunctionType(code, function.__globals__, function.__name__)


def _compile(request: ProgramRequest, stages: dict[Stage, StageSource]) -> CompiledProgram:
    renamed: dict[str, str] = {}
    for stage in stages.values():
        renamed.update(stage.renamed)
    ctx = get_context()
    for stage in stages.values():
        check_compile_limits(stage.text, stage.name, stage.origin)
    geometry = stages.get("geometry")
    link = _labelled(_link, stages)
    try:
        program = link(
            ctx,
            vertex_shader=stages["vertex"].text,
            geometry_shader=geometry.text if geometry else None,
            fragment_shader=stages["fragment"].text if "fragment" in stages else None,
            varyings=tuple(request.varyings),
        )
    except moderngl.Error as exc:
        raise _compile_error(str(exc), stages) from None
    if "geometry" in stages:
        try:
            check_geometry_budget(stages["geometry"], program.geometry_vertices)
        except GLSLError:
            program.release()  # nothing half-made stays in the cache
            raise
    uniforms: dict[str, UniformInfo] = {}
    attributes: dict[str, moderngl.Attribute] = {}
    for name in program:
        member = program[name]
        if isinstance(member, moderngl.Uniform):
            uniforms[name] = UniformInfo(
                name,
                glsl_type_name(member.gl_type),  # type: ignore[attr-defined]  # not in the stub
                member.array_length,
                member,
            )
        elif isinstance(member, moderngl.Attribute):
            attributes[name] = member
    declared: dict[str, UniformDeclaration] = {}
    controls: dict[str, UniformControl] = {}
    for stage in stages.values():
        declared.update(declared_uniforms(stage.text))
        controls.update(uniform_controls(stage.text, stage.name, stage.origin))
    return CompiledProgram(
        program=program,
        stages=stages,
        uniforms=uniforms,
        declared=declared,
        attributes=attributes,
        varyings=request.varyings,
        input_primitive=request.input_primitive,
        renamed=renamed,
        controls=controls,
    )


def _compile_error(message: str, stages: Mapping[Stage, StageSource]) -> ShaderCompileError:
    linking = "Linker failed" in message
    reports: list[str] = []
    all_diags: list[Diagnostic] = []
    first_stage = "program"
    appended: str | None = None  # a user file an error falls after (in code we appended)
    for stage, log in _split_moderngl_error(message):
        diags = parse_log(log)
        if stage is not None and stage in stages:
            compiled = stages[stage]  # type: ignore[index]
            map_reported(diags, compiled.text, compiled.origin)
            appended = appended or _error_after_user_code(diags, compiled)
        label = stage or ("link" if linking else "program")
        if first_stage == "program":
            first_stage = label
        reports.append(format_diagnostics(label, diags))
        all_diags += diags
    head = "shader program failed to link" if linking else "shader failed to compile"
    report = head + "\n" + "\n".join(r for r in reports if r)
    hint = _compile_hint(all_diags, appended)
    return ShaderCompileError(first_stage, all_diags, report, hint=hint)


def _error_after_user_code(diagnostics: list[Diagnostic], stage: StageSource) -> str | None:
    """The user's file when an error lies in lines appended after all of its code (the
    ``main`` a Shadertoy shader gets): the user left something open."""
    for d in diagnostics:
        if d.file_line is not None or d.line is None:
            continue
        after = stage.line_map[d.line - 1 :]
        last = next((o for o in reversed(stage.line_map[: d.line - 1]) if o), None)
        if after and last is not None and not any(after):
            return last[0]
    return None


def _compile_hint(diagnostics: list[Diagnostic], appended: str | None) -> str | None:
    """What to do about errors in the code shaderworks added (they have no user line)."""
    for d in diagnostics:
        if d.file_line is None and "mainImage" in d.message:
            # the main that calls a Shadertoy shader's mainImage found no matching signature
            return (
                "a Shadertoy shader defines void mainImage(out vec4 fragColor, in vec2 "
                "fragCoord); shaderworks calls it with those types"
            )
    if appended is not None:
        return (
            f"the error is in the code shaderworks adds after {appended} (its main): most "
            f"likely a {{ or ( is left open before the end of {appended}"
        )
    return None


def request_from(
    *,
    vertex: str | ShaderSource | None = None,
    geometry: str | ShaderSource | None = None,
    fragment: str | ShaderSource | None = None,
    shader: str | ShaderSource | None = None,
    defines: Mapping[str, object] | None = None,
    project_root: Path | None = None,
    varyings: Sequence[str] = (),
    input_primitive: str | None = None,
    output_primitive: str | None = None,
    max_vertices: int | None = None,
    need_fragment: bool = True,
    include_dirs: Sequence[str | os.PathLike[str]] = (),
) -> ProgramRequest:
    """Build a :class:`ProgramRequest` from paths or GLSL text."""
    from shaderworks.glsl.source import load_source

    def load(value: str | ShaderSource | None, label: str) -> ShaderSource | None:
        if value is None or isinstance(value, ShaderSource):
            return value
        return load_source(value, label=label)

    sources: dict[str, ShaderSource | None] = {
        "vertex": load(vertex, "vertex shader"),
        "geometry": load(geometry, "geometry shader"),
        "fragment": load(fragment, "fragment shader"),
    }
    if shader is not None:
        multi = load(shader, "shader")
        assert multi is not None
        for stage, src in split_multistage(multi).items():
            if sources[stage] is None:
                sources[stage] = src
    return ProgramRequest(
        vertex=sources["vertex"],
        geometry=sources["geometry"],
        fragment=sources["fragment"],
        defines=tuple((str(k), define_text(v)) for k, v in (defines or {}).items()),
        project_root=project_root,
        varyings=tuple(varyings),
        input_primitive=input_primitive,
        output_primitive=output_primitive,
        max_vertices=max_vertices,
        need_fragment=need_fragment,
        include_dirs=tuple(Path(d) for d in include_dirs),
    )
