"""Why a picture looks the way it does: ``shaderworks doctor --shader FILE``.

A shader brought from another tool often renders a blank picture for one reason: a uniform it
expects is not fed, so it stays 0. :func:`explain_shader` compiles the shaders the way ``render``
would and says, for every active uniform and vertex attribute, where its value comes from:
fed by shaderworks (and what it holds), given with ``--set``, a ``// @ui`` default, a texture,
or nothing at all (0). It also names the conventions the shader follows (Shadertoy,
glslViewer, GLSL ES, LearnOpenGL, the lecture's, legacy GLSL) and the evidence.
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

from shaderworks.api import DRAW_OPTIONS, DrawOptions, ShaderArg, _sampler_textures, make_draw
from shaderworks.errors import check_options
from shaderworks.gl import draw as gl_draw
from shaderworks.gl.context import get_context
from shaderworks.gl.gltypes import is_sampler
from shaderworks.gl.program import CompiledProgram, ProgramRequest, build_program
from shaderworks.scene.frame import builtin_meaning
from shaderworks.vocabulary import STAGES

if TYPE_CHECKING:
    from typing_extensions import Unpack

SourceKind = Literal["fed", "set", "ui", "texture", "unbound", "zero"]


@dataclass(frozen=True)
class UniformSource:
    """Where one active uniform gets its value."""

    name: str
    glsl_type: str
    kind: SourceKind
    detail: str

    @property
    def missing(self) -> bool:
        """Whether nothing gives it a value (it reads 0, or an unbound sampler)."""
        return self.kind in ("zero", "unbound")


@dataclass(frozen=True)
class AttributeSource:
    """Which mesh array one vertex attribute reads."""

    name: str
    glsl_type: str
    location: int
    array: str | None  # None: no mesh data (the draw would fail)
    detail: str


@dataclass(frozen=True)
class ShaderReport:
    """What :func:`explain_shader` found out; :meth:`text` prints it the way the CLI does."""

    conventions: tuple[tuple[str, tuple[str, ...]], ...]  # (name, evidence)
    stages: tuple[tuple[str, str], ...]  # (stage, file name or what supplied it)
    uniforms: tuple[UniformSource, ...]
    attributes: tuple[AttributeSource, ...]
    warnings: tuple[str, ...]
    inactive: tuple[str, ...] = ()  # declared by the user, but the compiler found them unused

    @property
    def missing(self) -> tuple[UniformSource, ...]:
        return tuple(u for u in self.uniforms if u.missing)

    def text(self) -> str:
        lines: list[str] = []
        if self.conventions:
            lines.append("conventions:")
            for name, evidence in self.conventions:
                shown = ", ".join(evidence[:6]) + (" ..." if len(evidence) > 6 else "")
                lines.append(f"  {name:<12} ({shown})" if shown else f"  {name}")
        else:
            lines.append("conventions: plain GLSL (no other tool's names found)")
        lines.append("stages:")
        for stage, what in self.stages:
            lines.append(f"  {stage:<9} {what}")
        if self.uniforms:
            lines.append("uniforms:")
            width = max(len(f"{u.glsl_type} {u.name}") for u in self.uniforms)
            for u in self.uniforms:
                label = {
                    "fed": "fed",
                    "set": "set",
                    "ui": "@ui",
                    "texture": "texture",
                    "unbound": "MISSING",
                    "zero": "MISSING",
                }[u.kind]
                lines.append(f"  {u.glsl_type + ' ' + u.name:<{width}}  {label:<8} {u.detail}")
        else:
            lines.append("uniforms: none active")
        if self.attributes:
            lines.append("vertex attributes:")
            for a in self.attributes:
                lines.append(f"  {a.glsl_type} {a.name} (location {a.location}): {a.detail}")
        if self.inactive:
            lines.append(
                "declared but unused (the compiler removed them; values are ignored): "
                + ", ".join(self.inactive)
            )
        for text in self.warnings:
            lines.append(f"warning: {text}")
        missing = self.missing
        if missing:
            names = ", ".join(u.name for u in missing)
            lines.append(
                f"{len(missing)} uniform{'s' if len(missing) != 1 else ''} not fed ({names}): "
                "give values with --set NAME=VALUE (a file for a sampler)"
            )
        return "\n".join(lines)


def _conventions(request: ProgramRequest) -> tuple[tuple[str, tuple[str, ...]], ...]:
    from shaderworks.glsl import conventions

    found: dict[str, list[str]] = {}
    for stage in STAGES:
        src = getattr(request, stage)
        if src is None:
            continue
        for name, evidence in conventions.detect(src.text, stage=stage).items():
            seen = found.setdefault(name, [])
            seen.extend(e for e in evidence if e not in seen)
    return tuple((name, tuple(evidence)) for name, evidence in found.items())


def _stages(compiled: CompiledProgram) -> tuple[tuple[str, str], ...]:
    return tuple((stage, src.name) for stage, src in compiled.stages.items())


def _uniforms(
    compiled: CompiledProgram,
    values: Mapping[str, object],
    fed: Mapping[str, str],
    places: Mapping[str, str],
) -> tuple[UniformSource, ...]:
    def given(name: str) -> str:
        flag = places.get(name)
        return f"{flag} {values[name]}" if flag else f"--set {name}={values[name]}"

    out: list[UniformSource] = []
    for name in sorted(compiled.uniforms):
        info = compiled.uniforms[name]
        glsl_type = (
            f"{info.glsl_type}[{info.array_length}]" if info.array_length > 1 else info.glsl_type
        )
        control = compiled.controls.get(name)
        if is_sampler(info.glsl_type):
            if name in values:
                out.append(UniformSource(name, glsl_type, "texture", given(name)))
            elif name in fed:
                out.append(UniformSource(name, glsl_type, "texture", fed[name]))
            else:
                out.append(
                    UniformSource(
                        name,
                        glsl_type,
                        "unbound",
                        f"no texture bound: it reads (0, 0, 0, 1); give one with --set {name}=FILE",
                    )
                )
        elif name in values:
            out.append(UniformSource(name, glsl_type, "set", given(name)))
        elif name in fed:
            out.append(UniformSource(name, glsl_type, "fed", fed[name]))
        elif control is not None and control.default is not None:
            out.append(UniformSource(name, glsl_type, "ui", f"// @ui default {control.default}"))
        else:
            out.append(
                UniformSource(
                    name, glsl_type, "zero", f"stays 0; give it a value with --set {name}=..."
                )
            )
    return tuple(out)


_SCALARS = {
    "f": ("float", "vec"),
    "i": ("int", "ivec"),
    "I": ("uint", "uvec"),
    "d": ("double", "dvec"),
}


def _glsl_type(attribute: object) -> str:
    """``vec3`` for moderngl's (shape ``f``, dimension 3)."""
    shape = str(getattr(attribute, "shape", "f"))
    dimension = int(getattr(attribute, "dimension", 1))
    scalar, vector = _SCALARS.get(shape, (shape, shape + "vec"))
    return scalar if dimension == 1 else f"{vector}{dimension}"


def _attributes(compiled: CompiledProgram) -> tuple[AttributeSource, ...]:
    from shaderworks.errors import ShaderworksError
    from shaderworks.gl import draw as gl_draw

    out: list[AttributeSource] = []
    for name in sorted(compiled.attributes):
        attribute = compiled.attributes[name]
        if name.startswith("gl_"):
            continue
        try:
            array: str | None = gl_draw._attribute_source(name, attribute)
            detail = f"the mesh's {array}"
        except ShaderworksError as exc:
            array, detail = None, f"no mesh data ({exc.hint or exc})"
        out.append(AttributeSource(name, _glsl_type(attribute), attribute.location, array, detail))
    return tuple(out)


def _fed(compiled: CompiledProgram) -> dict[str, str]:
    from shaderworks.gl import draw as gl_draw

    fed: dict[str, str] = {}
    for name, _info, _fed_type in gl_draw._builtin_plan(compiled):
        fed[name] = builtin_meaning(name)
    for name, sampler in gl_draw.texture_size_uniforms(compiled).items():
        if name == "iChannelTime":
            fed[name] = "the time in seconds, for every channel"
        elif name == "iChannelResolution":
            fed[name] = "each iChannel's texture size (0 where none is bound)"
        else:
            fed[name] = f"the size of the texture bound to {sampler} (0 while none is)"
    return fed


def _glslviewer_buffers(request: ProgramRequest, compiled: CompiledProgram) -> dict[str, str]:
    """The samplers glslViewer's passes fill (u_buffer0 from the BUFFER_0 pass ...), when
    the fragment shader uses them; this report compiles its main pass."""
    from shaderworks.project.multipass import scan

    if request.fragment is None:
        return {}
    passes = scan(request.fragment.text, dict(request.defines))
    fed: dict[str, str] = {}
    for i in range(passes.buffers):
        fed[f"u_buffer{i}"] = f"glslViewer's BUFFER_{i} pass (this file with BUFFER_{i} defined)"
    for i in range(passes.double_buffers):
        fed[f"u_doubleBuffer{i}"] = f"glslViewer's DOUBLE_BUFFER_{i} pass, its previous frame"
    if passes.postprocessing:
        fed["u_scene"] = "the scene drawn before glslViewer's POSTPROCESSING pass"
        fed["u_sceneDepth"] = "the depth of the scene drawn before POSTPROCESSING"
    return {name: what for name, what in fed.items() if name in compiled.uniforms}


def _block_members(compiled: CompiledProgram) -> tuple[UniformSource, ...]:
    """Members of uniform blocks filled from the frame (``Matrices { mat4 view; }``)."""
    from shaderworks.gl.blocks import fed_block_members

    return tuple(
        UniformSource(f"{block}.{member}", "block", "fed", builtin_meaning(member))
        for block, member in fed_block_members(compiled)
    )


def explain_shader(
    vertex: ShaderArg = None,
    fragment: ShaderArg = None,
    geometry: ShaderArg = None,
    *,
    places: Mapping[str, str] | None = None,
    **options: Unpack[DrawOptions],
) -> ShaderReport:
    """Compile the shaders as ``render`` would and say where every input comes from.

    Takes the arguments of :func:`shaderworks.render`; ``uniforms`` are the values the user
    would give, checked as ``render`` checks them. ``places`` names where each value came
    from, for messages (the CLI's ``--set``, ``--texture``). Raises
    :class:`~shaderworks.errors.GLSLError` when the shaders do not compile, like
    :func:`shaderworks.check`, and the errors ``render`` gives for bad values.
    """
    check_options(options, DRAW_OPTIONS)
    options.setdefault("mesh", "quad")
    spec = make_draw(vertex, fragment, geometry, **options)
    if places is not None:
        spec.place = places.get("*", spec.place)
        spec.places = {k: v for k, v in places.items() if k != "*"}
    get_context()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        compiled = build_program(spec.request)
        # the values are checked as render checks them (names, types, files, options)
        textures = _sampler_textures(compiled, spec.uniforms, spec.place, spec.places)
        gl_draw.apply_uniforms(
            compiled, None, spec.uniforms, textures, place=spec.place, places=spec.places
        )
        fed = {**_fed(compiled), **_glslviewer_buffers(spec.request, compiled)}
        members = _block_members(compiled)
    return ShaderReport(
        conventions=_conventions(spec.request),
        stages=_stages(compiled),
        uniforms=_uniforms(compiled, spec.uniforms, fed, spec.places) + members,
        attributes=_attributes(compiled),
        warnings=tuple(str(w.message) for w in caught),
        inactive=_inactive(spec.request, compiled),
    )


def _inactive(request: ProgramRequest, compiled: CompiledProgram) -> tuple[str, ...]:
    """Uniforms the user's own files declare that the linked program does not use."""
    from shaderworks.glsl.declarations import declared_uniforms

    declared: set[str] = set()
    for stage in STAGES:
        src = getattr(request, stage)
        if src is not None:
            declared.update(declared_uniforms(src.text))
    unused = (n for n in declared if compiled.renamed.get(n, n) not in compiled.uniforms)
    return tuple(sorted(unused))
