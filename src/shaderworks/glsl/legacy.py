"""Up-convert legacy GLSL programs to core-profile GLSL.

Mesa in a core profile compiles neither compatibility-profile GLSL (``attribute``,
``varying``, ``gl_Vertex``, ``gl_ModelViewMatrix``, ``gl_FragColor`` ...) nor
``GL_EXT_geometry_shader4`` geometry shaders, and its built-in ``noise1..noise4`` return
constants. Lecture listings use all of these, so :func:`convert_program` rewrites a whole
program (every stage at once, so that the stage interfaces match) into ``#version 330
core`` (or the version of the other stages):

* ``attribute``/``varying`` become ``in``/``out``; the fixed-function vertex inputs become
  ``sw_*`` attributes (:data:`LEGACY_ATTRIBUTES`) and the matrices ``sw_*`` uniforms
  (:data:`LEGACY_UNIFORMS`), declared only when used; the GL layer feeds them.
* ``gl_FrontColor``/``gl_BackColor``/``gl_TexCoord[]`` travel in an interface block
  ``SW_LegacyVaryings`` whose members are what the writing stage writes, declared with the
  same members by the stage that reads it (``gl_Color``, ``gl_FrontColorIn[i]`` ...).
* ``gl_FragColor``/``gl_FragData[]`` become ``layout(location = 0)`` outputs and the old
  texture functions (``texture2D`` ...) the overloaded core ones.
* A ``GL_EXT_geometry_shader4``/``GL_ARB_geometry_shader4`` geometry shader gets
  ``layout(...) in;`` and ``layout(..., max_vertices = N) out;`` from the draw primitive
  and a count of its ``EmitVertex()`` calls (times the trip counts of loops with constant
  bounds; where a loop cannot be counted, the most GL allows for its outputs, with a
  note); ``gl_PositionIn[i]`` becomes ``gl_in[i].gl_Position``, an array ``varying``
  (``varying vec3 n[];``, no ``in``) an input and a plain one an output.
* Calls to ``noise1..noise4`` in any stage, legacy or not, are renamed ``sw_noise1..4``
  and our own simplex noise (``shaders/legacy/*.glsl``) is injected.

Only active code is looked at or rewritten: comments, code in inactive ``#if`` blocks and
the conditional directives themselves are hidden from every search (the conditions are
evaluated as the driver will, see :mod:`shaderworks.glsl.preprocessor`). Raising the
version keeps the branches the author meant: ``__VERSION__`` outside comments becomes the
stage's original version number (``#if __VERSION__ >= 130`` reads ``#if 120 >= 130``).

Lines kept from the input keep their order; injected lines go right after the
``#version``/``#extension`` lines, and :attr:`ConvertedStage.origin` maps every output
line back to its input line so that driver error messages can be pointed at the source.
"""

from __future__ import annotations

import math
import re
import warnings
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from fractions import Fraction
from functools import cache
from importlib import resources
from typing import Literal

from shaderworks.errors import GLSLError, did_you_mean
from shaderworks.glsl.geometry_outputs import geometry_output_components
from shaderworks.glsl.preprocessor import analyze, mask
from shaderworks.vocabulary import (
    GEOMETRY_INPUT_VERTICES,
    GEOMETRY_OUTPUTS,
    MAX_GEOMETRY_TOTAL_OUTPUT_COMPONENTS,
    MAX_GEOMETRY_VERTICES_OUT,
    PRIMITIVE_BY_GL_MODE,
    PRIMITIVE_CLASS,
    STAGES,
    StageName,
)

Stage = StageName

#: Injected uniforms (name -> GLSL type). The GL layer sets them like the fixed-function
#: matrices: ``sw_ModelViewProjectionMatrix = sw_ProjectionMatrix * sw_ModelViewMatrix``
#: and ``sw_NormalMatrix = transpose(inverse(mat3(sw_ModelViewMatrix)))``. The legacy
#: ``...Inverse``/``...Transpose`` forms are computed in the shader from these.
LEGACY_UNIFORMS: dict[str, str] = {
    "sw_ModelViewMatrix": "mat4",
    "sw_ProjectionMatrix": "mat4",
    "sw_ModelViewProjectionMatrix": "mat4",
    "sw_NormalMatrix": "mat3",
}

#: Injected vertex attributes (name -> the mesh buffer that feeds it). ``sw_Vertex`` is a
#: vec4 fed from the 3-float position buffer (GL fills w = 1), ``sw_Normal`` a vec3 from
#: the normals, ``sw_Color`` a vec4 from the vertex colours (GL default (0, 0, 0, 1) ...
#: feed white if the mesh has none) and ``sw_MultiTexCoord0`` a vec4 from the uv buffer.
LEGACY_ATTRIBUTES: dict[str, str] = {
    "sw_Vertex": "position",
    "sw_Normal": "normal",
    "sw_Color": "color",
    "sw_MultiTexCoord0": "uv",
}

#: GLSL type of each injected attribute.
LEGACY_ATTRIBUTE_TYPES: dict[str, str] = {
    "sw_Vertex": "vec4",
    "sw_Normal": "vec3",
    "sw_Color": "vec4",
    "sw_MultiTexCoord0": "vec4",
}

#: Name of the interface block that carries gl_FrontColor, gl_BackColor and gl_TexCoord.
VARYINGS_BLOCK = "SW_LegacyVaryings"

#: GL_MAX_GEOMETRY_TOTAL_OUTPUT_COMPONENTS that every GL 3.2+ driver offers (llvmpipe: 1024).
GEOMETRY_TOTAL_OUTPUT_COMPONENTS = MAX_GEOMETRY_TOTAL_OUTPUT_COMPONENTS


@dataclass
class ConvertedStage:
    """One stage after conversion."""

    text: str
    """The converted source."""
    origin: list[int | None]
    """``origin[i]``: 0-based input line that output line ``i`` came from; None if injected."""
    converted: bool
    """False when the stage was already modern and left alone (apart from noise injection)."""
    renamed: dict[str, str] = field(default_factory=dict)
    """User identifiers renamed because core GLSL reserves them (e.g. ``texture``)."""
    uniforms: list[str] = field(default_factory=list)
    """Injected ``sw_*`` uniforms this stage declares (see :data:`LEGACY_UNIFORMS`)."""
    attributes: list[str] = field(default_factory=list)
    """Injected ``sw_*`` attributes this stage declares (see :data:`LEGACY_ATTRIBUTES`)."""
    notes: list[tuple[int, str]] = field(default_factory=list)
    """``(1-based input line, one-line note)`` for choices the user should know about (a
    ``max_vertices`` that could not be counted); :func:`warn_notes` shows them."""

    def source_line(self, line: int) -> int | None:
        """Map a 1-based line of :attr:`text` (as drivers report it) to a 1-based input line."""
        if 1 <= line <= len(self.origin):
            found = self.origin[line - 1]
            return None if found is None else found + 1
        return None


# --------------------------------------------------------------------------------------
# primitives

_GL_ENUMS = PRIMITIVE_BY_GL_MODE
_PRIMITIVE_ALIASES = {"point": "points", "line": "lines", "triangle": "triangles"}
# The geometry shader input qualifier for each draw primitive.
_INPUT_LAYOUT = PRIMITIVE_CLASS
_VERTICES_IN = GEOMETRY_INPUT_VERTICES
_OUTPUT_LAYOUT = GEOMETRY_OUTPUTS


def normalize_primitive(name: str | int, role: Literal["input", "output"] | None = None) -> str:
    """Return the GLSL spelling of a primitive given in any common form.

    Accepts layout names (``"triangles"``), draw names (``"triangle_strip"``), the legacy
    host enum names (``"GL_TRIANGLES_ADJACENCY_EXT"``, ``"GL_LINE_STRIP"``) and GL enum
    values (``moderngl.TRIANGLES``). With ``role=None`` the draw primitive is returned
    (``"line_strip"``); ``role="input"`` gives the geometry shader input qualifier it
    feeds (``"lines"``), ``role="output"`` checks it is a geometry output type.
    """
    if isinstance(name, int):
        if name not in _GL_ENUMS:
            raise GLSLError(f"unknown primitive enum {name:#x}", hint="use a name like 'triangles'")
        key = _GL_ENUMS[name]
    else:
        key = name.strip().lower().replace("-", "_").replace(" ", "_")
        key = key.removeprefix("gl_")
        for suffix in ("_ext", "_arb"):
            key = key.removesuffix(suffix)
        key = _PRIMITIVE_ALIASES.get(key, key)
    if key not in _INPUT_LAYOUT:
        raise GLSLError(
            f"unknown primitive {name!r}",
            hint=did_you_mean(key, list(_INPUT_LAYOUT))
            or "use one of: " + ", ".join(_INPUT_LAYOUT),
        )
    if role == "input":
        return _INPUT_LAYOUT[key]
    if role == "output" and key not in _OUTPUT_LAYOUT:
        strip = {"lines": "line_strip", "triangles": "triangle_strip"}.get(key)
        raise GLSLError(
            f"{name!r} is not a geometry shader output primitive",
            hint=(f"geometry shaders emit strips: use {strip!r}" if strip else None)
            or "use one of: " + ", ".join(_OUTPUT_LAYOUT),
        )
    return key


# --------------------------------------------------------------------------------------
# text helpers

_COMMENT_RE = re.compile(r"//[^\n]*|/\*.*?\*/", re.S)


def _mask_comments(text: str) -> str:
    """Blank out comments (same length, newlines kept)."""
    return mask(text)


def _matching_bracket(masked: str, open_at: int) -> int | None:
    """Index of the ``]`` that closes the ``[`` at ``open_at``, or None."""
    depth = 0
    for i in range(open_at, len(masked)):
        ch = masked[i]
        if ch == "[":
            depth += 1
        elif ch == "]":
            depth -= 1
            if depth == 0:
                return i
        elif ch in ";{}":
            return None
    return None


def _bracket_after(masked: str, pos: int) -> tuple[int, int] | None:
    """``(open, close)`` of a ``[...]`` starting after optional blanks at ``pos``."""
    i = pos
    while i < len(masked) and masked[i] in " \t":
        i += 1
    if i < len(masked) and masked[i] == "[":
        close = _matching_bracket(masked, i)
        if close is not None:
            return i, close
    return None


def _word(name: str) -> re.Pattern[str]:
    return re.compile(rf"\b{name}\b")


@cache
def _required(pattern: str) -> str | None:
    """The word every match of a ``\\bword...`` pattern contains, or None."""
    m = re.match(r"\\b([A-Za-z_]\w*)", pattern)
    if m is None:
        return None
    depth = 0
    for ch in pattern:
        depth += ch == "("
        depth -= ch == ")"
        if ch == "|" and depth == 0:
            return None  # a top-level alternative need not hold the word
    return m.group(1)


def _absent(pattern: re.Pattern[str], masked: str) -> bool:
    """True when ``pattern`` cannot match: its word is nowhere in the text. Patterns that
    start with ``\\b`` miss the regex engine's literal-prefix search; this is its quick
    stand-in."""
    word = _required(pattern.pattern)
    return word is not None and word not in masked


class _Editor:
    """Rewrites active code (not comments, not the 0-based ``hidden`` lines), keeping every
    newline where it was."""

    def __init__(self, text: str, hidden: Iterable[int] = ()) -> None:
        self.text = text
        self.hidden = list(hidden)
        self._masked: tuple[str, str] | None = None  # (text, its mask)

    def masked(self) -> str:
        """The text with comments and hidden lines blanked (cached while the text stays)."""
        if self._masked is None or self._masked[0] is not self.text:
            self._masked = (self.text, mask(self.text, self.hidden))
        return self._masked[1]

    def sub(self, pattern: re.Pattern[str], repl: str | Callable[[re.Match[str]], str]) -> int:
        """Replace the matches of ``pattern`` in code; return how many there were."""
        masked = self.masked()
        if _absent(pattern, masked):
            return 0
        pieces: list[str] = []
        last = 0
        count = 0
        for m in pattern.finditer(masked):
            new = repl(m) if callable(repl) else m.expand(repl)
            pieces += [self.text[last : m.start()], new]
            last = m.end()
            count += 1
        if count:
            pieces.append(self.text[last:])
            self.text = "".join(pieces)
        return count

    def sub_indexed(
        self, name: str, build: Callable[[str], str], on_bare: Callable[[int], None]
    ) -> None:
        """Replace ``name[index]`` by ``build(index)``; ``on_bare(line)`` if one is unindexed.

        An index that itself uses ``name`` is rewritten before it is copied into the outer
        replacement. One pass over the text.
        """
        pattern = _word(name)
        masked = self.masked()
        text = self.text

        def rewrite(begin: int, end: int) -> str:
            pieces: list[str] = []
            at = begin
            for m in pattern.finditer(masked, begin, end):
                if m.start() < at:
                    continue
                found = _bracket_after(masked, m.end())
                if found is None or found[1] >= end:
                    on_bare(masked.count("\n", 0, m.start()) + 1)
                    continue
                open_at, close = found
                pieces += [text[at : m.start()], build(rewrite(open_at + 1, close))]
                at = close + 1
            pieces.append(text[at:end])
            return "".join(pieces)

        self.text = rewrite(0, len(text))


_VERSION_RE = re.compile(r"^\s*#\s*version\s+(\d+)(?:\s+(\w+))?\s*$")
_EXTENSION_RE = re.compile(
    r"^(\s*#\s*extension\s+(\w+)\s*:\s*(enable|require|warn|disable)\b)(.*)$"
)
_GS4_EXTENSIONS = ("GL_EXT_geometry_shader4", "GL_ARB_geometry_shader4")

# Words that mark a stage as compatibility-profile GLSL whatever its #version says.
_LEGACY_USAGE_RE = re.compile(
    r"\b(?:attribute|varying|ftransform|GL_EXT_geometry_shader4|GL_ARB_geometry_shader4"
    r"|gl_(?:FragColor|FragData|Vertex|Normal|Color|MultiTexCoord\d|SecondaryColor|FogCoord"
    r"|ModelViewMatrix\w*|ProjectionMatrix\w*|ModelViewProjectionMatrix\w*|NormalMatrix"
    r"|TextureMatrix\w*|FrontColor\w*|BackColor\w*|TexCoord\w*|PositionIn|PointSizeIn"
    r"|VerticesIn|ClipVertex\w*|FrontSecondaryColor\w*|BackSecondaryColor\w*|FogFragCoord\w*"
    r"|LightSource|LightModel|FrontLightModelProduct|BackLightModelProduct|FrontLightProduct"
    r"|BackLightProduct|FrontMaterial|BackMaterial|Fog|ClipPlane|Point|EyePlane[STRQ]"
    r"|ObjectPlane[STRQ]|TextureEnvColor|NormalScale))\b"
)

# Compatibility-only built-ins we do not emulate: (regex, what to do instead).
_UNSUPPORTED: list[tuple[re.Pattern[str], str]] = [
    (
        re.compile(r"\bgl_MultiTexCoord[1-7]\b"),
        "only gl_MultiTexCoord0 (the mesh uv) is fed; declare your own attribute for more",
    ),
    (
        re.compile(
            r"\bgl_(?:SecondaryColor|FogCoord|FrontSecondaryColor|BackSecondaryColor"
            r"|FogFragCoord|ClipVertexIn)\w*\b"
        ),
        "declare your own varying (out in one stage, in in the next) instead",
    ),
    (
        re.compile(
            r"\bgl_(?:TextureMatrix\w*|LightSource|LightModel|FrontLightModelProduct"
            r"|BackLightModelProduct|FrontLightProduct|BackLightProduct|FrontMaterial"
            r"|BackMaterial|Fog|ClipPlane|Point|EyePlane[STRQ]|ObjectPlane[STRQ]"
            r"|TextureEnvColor|NormalScale)\b"
        ),
        "shaderworks feeds only the transform matrices; declare a uniform of your own "
        "(e.g. `uniform vec3 lightPosition;`) and set it from the project or command line",
    ),
]

# Identifiers that were free in GLSL 1.10/1.20 but are keywords (or reserved) in core GLSL.
_NEW_KEYWORDS = frozenset(
    {"layout", "flat", "smooth", "noperspective", "case", "uint", "common", "partition"}
    | {"active", "filter", "superp", "row_major", "patch", "sample", "subroutine"}
    | {"coherent", "restrict", "readonly", "writeonly", "shared", "buffer", "precise"}
    | {"resource", "atomic_uint"}
)

# Legacy texture lookups -> core overloads. Shadow lookups returned vec4 (r, r, r, 1)-ish;
# the core ones return float, so they are wrapped in vec4() to keep `.r` and friends valid.
_TEXTURE_FUNCS: dict[str, str] = {}
for _dim in ("1D", "2D", "3D", "Cube", "2DRect", "1DArray", "2DArray"):
    for _suffix, _core in (
        ("", "texture"),
        ("Proj", "textureProj"),
        ("Lod", "textureLod"),
        ("ProjLod", "textureProjLod"),
        ("Grad", "textureGrad"),
        ("ProjGrad", "textureProjGrad"),
        ("GradARB", "textureGrad"),
        ("ProjGradARB", "textureProjGrad"),
    ):
        _TEXTURE_FUNCS[f"texture{_dim}{_suffix}"] = _core
_SHADOW_FUNCS: dict[str, str] = {}
for _dim in ("1D", "2D", "2DRect", "1DArray", "2DArray", "Cube"):
    for _suffix, _core in (
        ("", "texture"),
        ("Proj", "textureProj"),
        ("Lod", "textureLod"),
        ("ProjLod", "textureProjLod"),
        ("Grad", "textureGrad"),
        ("ProjGrad", "textureProjGrad"),
    ):
        _SHADOW_FUNCS[f"shadow{_dim}{_suffix}"] = _core

_MATRICES = ("ModelViewMatrix", "ProjectionMatrix", "ModelViewProjectionMatrix")

_NOISE_CALL_RE = re.compile(r"\bnoise([1-4])(?=\s*\()")
_NOISE_DEFINED_RE = re.compile(r"\b(?:float|vec[234])\s+noise([1-4])\s*\(")

_LOOP_RE = re.compile(r"\b(?:for|while|do)\b")
_EMIT_RE = re.compile(r"\bEmitVertex\s*\(")


# --------------------------------------------------------------------------------------
# per-stage analysis


class _Source:
    """One input stage: text, comment-masked text, version, and where errors point."""

    def __init__(self, stage: Stage, text: str, name: str) -> None:
        self.stage = stage
        self.text = text
        self.name = name
        analysis = analyze(text, name=name)
        self.hidden = analysis.hidden_lines
        self.insert_after = analysis.insert_after
        self.masked = mask(text, self.hidden)
        self.version, self.profile = _find_version(mask(text))
        self.legacy = _is_legacy_code(self.masked, self.version, self.profile)

    def place(self, offset: int) -> str:
        """``file:line`` of a character offset."""
        return f"{self.name}:{self.masked.count(chr(10), 0, offset) + 1}"

    def find(self, pattern: re.Pattern[str]) -> re.Match[str] | None:
        if _absent(pattern, self.masked):
            return None
        return pattern.search(self.masked)

    def uses(self, name: str) -> bool:
        return name in self.masked and _word(name).search(self.masked) is not None


def _find_version(masked: str) -> tuple[int | None, str | None]:
    """The ``#version`` number and profile word (or None) of comment-masked source."""
    for line in masked.split("\n"):
        if not line.strip():
            continue
        m = _VERSION_RE.match(line)
        if m:
            return int(m.group(1)), m.group(2)
        if line.strip().startswith("#"):
            continue
        break
    return None, None


def is_legacy(source: str) -> bool:
    """True if ``source`` is compatibility-profile GLSL that needs :func:`convert_program`.

    Legacy: no ``#version``, ``#version 100`` to ``140``, any ``compatibility`` profile, or
    a shader of any version that uses ``attribute``/``varying``/``gl_FragColor``/
    fixed-function built-ins/``GL_EXT_geometry_shader4`` in active code.
    """
    version, profile = _find_version(mask(source))
    return _is_legacy_code(analyze(source).active_code(), version, profile)


def _is_legacy_code(masked: str, version: int | None, profile: str | None) -> bool:
    """:func:`is_legacy` of active code (comments and inactive blocks blanked)."""
    if version is None:
        return True
    if profile == "es":
        return version < 300 or bool(_LEGACY_USAGE_RE.search(masked))
    if version < 150 or profile == "compatibility":
        return True
    return bool(_LEGACY_USAGE_RE.search(masked))


# Members of SW_LegacyVaryings in declaration order.
_MEMBERS = ("FrontColor", "BackColor", "TexCoord")


def _writes(src: _Source) -> set[str]:
    """Legacy varyings a vertex or geometry stage writes."""
    if src.stage == "fragment":
        return set()
    return {m for m in _MEMBERS if src.uses(f"gl_{m}")}


def _reads(src: _Source) -> dict[str, int]:
    """Legacy varyings a stage reads from the previous stage -> offset of the first read."""
    found: dict[str, int] = {}
    if src.stage == "fragment":
        names = {"FrontColor": "gl_Color", "TexCoord": "gl_TexCoord"}
    elif src.stage == "geometry":
        names = {m: f"gl_{m}In" for m in _MEMBERS}
    else:
        return found
    for member, builtin in names.items():
        m = src.find(_word(builtin))
        if m:
            found[member] = m.start()
    return found


def _index_values(masked: str, name: str, second: bool = False) -> tuple[list[int], bool]:
    """Literal indices used on ``name[...]`` (or on ``name[...][...]`` with ``second``).

    Returns (the literal indices, whether some use has no literal index).
    """
    values: list[int] = []
    dynamic = False
    for m in _word(name).finditer(masked):
        found = _bracket_after(masked, m.end())
        if found and second:
            found = _bracket_after(masked, found[1] + 1)
        if not found:
            # gl_TexCoord passed whole, or gl_TexCoordIn[i] without a second index.
            dynamic = True
            continue
        index = masked[found[0] + 1 : found[1]].strip()
        if index.isdigit():
            values.append(int(index))
        else:
            dynamic = True
    return values, dynamic


_TEXCOORD_REDECL_RE = re.compile(
    r"\b(?:(?:varying|in|out)\s+)?vec4\s+gl_TexCoord\s*\[\s*(\d*)\s*\]\s*;"
)


def _texcoord_size(sources: Iterable[_Source]) -> int:
    """Size of the TexCoord array member, the same in every stage of the program."""
    size = 1
    declared = 0
    dynamic = False
    for src in sources:
        # A redeclaration `varying vec4 gl_TexCoord[3];` gives the size and is no use.
        masked = src.masked
        for m in _TEXCOORD_REDECL_RE.finditer(src.masked):
            declared = max(declared, int(m.group(1) or 0))
            masked = masked[: m.start()] + " " * (m.end() - m.start()) + masked[m.end() :]
        uses = [("gl_TexCoord", False)]
        if src.stage == "geometry":
            uses.append(("gl_TexCoordIn", True))
        for name, second in uses:
            values, dyn = _index_values(masked, name, second)
            size = max([size, *(v + 1 for v in values)])
            dynamic |= dyn
    if declared:
        return max(size, declared)
    # An index we cannot read (gl_TexCoord[i]) could reach any unit; 4 covers the usual
    # loops without eating the geometry output budget.
    return max(size, 4) if dynamic else size


# --------------------------------------------------------------------------------------
# geometry shader vertex counting

# Identifiers, numbers, the two-character operators a loop header uses, any other character.
_CODE_TOKEN = re.compile(
    r"[A-Za-z_]\w*|0[xX][0-9a-fA-F]+[uU]?|(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?[uUfF]?"
    r"|\+\+|--|[-+*/<>=!]=|&&|\|\||\S"
)
# Words followed by `(` that are no function calls.
_NOT_CALLS = frozenset({"for", "while", "do", "if", "else", "switch", "return", "case"})


@dataclass
class _Function:
    """What one function body emits: ``EmitVertex()`` calls and calls of other functions,
    each times the trip counts of the loops around it."""

    emits: int = 0
    calls: dict[str, int] = field(default_factory=dict)
    unbounded_at: int | None = None
    """Offset of a loop with no constant trip count around an ``EmitVertex()``."""
    unbounded_calls: dict[str, int] = field(default_factory=dict)
    """Functions called inside such a loop -> offset of the loop."""


def _functions(masked: str, constants: dict[str, Fraction]) -> dict[str, _Function]:
    """Top-level function bodies of active code: name -> what the body emits and calls.

    One pass over the tokens. Overloads share a name; the one that emits most counts.
    """
    functions: dict[str, _Function] = {}
    depth = 0
    parens = 0
    candidate: str | None = None  # `name(` seen at top level
    closed = False  # ... and its `)` was the last token
    previous = ""
    name: str | None = None
    body: list[str] = []
    offsets: list[int] = []
    for m in _CODE_TOKEN.finditer(masked):
        token = m.group()
        if depth == 0:
            if token == "(":
                if parens == 0:
                    candidate = previous if previous[:1].isalpha() or previous[:1] == "_" else None
                parens += 1
                closed = False
            elif token == ")":
                parens = max(parens - 1, 0)
                closed = parens == 0
            elif token == "{":
                name = candidate if closed else None
                body, offsets = [], []
                depth = 1
                candidate, closed = None, False
            elif token == ";":
                candidate, closed, parens = None, False, 0
            else:
                closed = False if parens == 0 else closed
        elif token == "{":
            depth += 1
        elif token == "}":
            depth -= 1
            if depth == 0 and name is not None:
                current = _scan_body(body, offsets, constants)
                old = functions.get(name)
                if old is None or _weight(old) <= _weight(current):
                    functions[name] = current
                name = None
        if depth and name is not None and not (depth == 1 and token == "{"):
            body.append(token)
            offsets.append(m.start())
        previous = token
    return functions


def _weight(fn: _Function) -> int:
    return fn.emits + sum(fn.calls.values())


def _is_name(token: str) -> bool:
    return token[:1].isalpha() or token[:1] == "_"


def _close_paren(tokens: list[str], open_at: int) -> int:
    """Index of the ``)`` closing the ``(`` at ``open_at`` (``len(tokens)`` if none)."""
    depth = 0
    for i in range(open_at, len(tokens)):
        if tokens[i] == "(":
            depth += 1
        elif tokens[i] == ")":
            depth -= 1
            if depth == 0:
                return i
    return len(tokens)


def _scan_body(tokens: list[str], offsets: list[int], constants: dict[str, Fraction]) -> _Function:
    """Count a function body statement by statement, without recursion (deeply nested code
    must not exhaust the Python stack). Loops with a constant trip count multiply what they
    hold; others mark it unbounded. Both branches of an ``if`` count (an upper bound)."""
    fn = _Function()
    n = len(tokens)
    # Open scopes: (kind, multiplier, offset of an uncountable loop around it or None).
    # "block": a { } body; "stmt": the one statement a for/while/else controls; "if": an
    # if's statement (an else may follow); "do": a do's statement (while (...); follows).
    frames: list[tuple[str, int, int | None]] = [("block", 1, None)]

    def record(at: int, end: int, mult: int, unbounded: int | None) -> None:
        for j in range(at, end):
            if j + 1 < n and tokens[j + 1] == "(" and _is_name(tokens[j]):
                called = tokens[j]
                if called in _NOT_CALLS:
                    continue
                if called == "EmitVertex":
                    fn.emits += mult
                    if unbounded is not None and fn.unbounded_at is None:
                        fn.unbounded_at = unbounded
                else:
                    fn.calls[called] = fn.calls.get(called, 0) + mult
                    if unbounded is not None:
                        fn.unbounded_calls.setdefault(called, unbounded)

    def finish(i: int) -> int:
        """A statement ended before token ``i``: close the scopes it completes."""
        while frames[-1][0] != "block":
            kind, mult, unbounded = frames.pop()
            if kind == "if" and i < n and tokens[i] == "else":
                frames.append(("stmt", mult, unbounded))
                return i + 1
            if kind == "do" and i < n and tokens[i] == "while":
                close = _close_paren(tokens, i + 1)
                record(i, close, mult, unbounded)
                i = close + 1
                if i < n and tokens[i] == ";":
                    i += 1
        return i

    i = 0
    while i < n:
        token = tokens[i]
        _, mult, unbounded = frames[-1]
        if token == "}":
            while len(frames) > 1 and frames[-1][0] != "block":
                frames.pop()  # an unterminated statement: malformed, the driver will say
            if len(frames) > 1:
                frames.pop()
            i = finish(i + 1)
        elif token == "{":
            frames.append(("block", mult, unbounded))
            i += 1
        elif token in ("for", "while", "if", "switch") and i + 1 < n and tokens[i + 1] == "(":
            close = _close_paren(tokens, i + 1)
            if token == "for":
                trips = _trip_count(tokens[i + 2 : close], constants)
                if trips is None:
                    unbounded = offsets[i] if unbounded is None else unbounded
                    record(i + 2, close, mult, unbounded)
                else:
                    record(i + 2, close, mult * (trips + 1), unbounded)
                    mult *= trips
                frames.append(("stmt", mult, unbounded))
            elif token == "while":
                unbounded = offsets[i] if unbounded is None else unbounded
                record(i + 2, close, mult, unbounded)
                frames.append(("stmt", mult, unbounded))
            else:
                record(i + 2, close, mult, unbounded)
                if token == "if":
                    frames.append(("if", mult, unbounded))
            i = close + 1
        elif token == "do":
            frames.append(("do", mult, offsets[i] if unbounded is None else unbounded))
            i += 1
        elif token == "else":  # stray: an if that was not recognised
            i += 1
        else:
            # A simple statement: up to its `;` (brackets and initializer lists nest).
            start, depth, ended = i, 0, False
            while i < n:
                t = tokens[i]
                if t in "([{":
                    depth += 1
                elif t in ")]}":
                    if depth == 0:
                        break  # `}` without `;`: leave it to the block handling
                    depth -= 1
                elif t == ";" and depth == 0:
                    i += 1
                    ended = True
                    break
                i += 1
            record(start, i, mult, unbounded)
            if ended:
                i = finish(i)
    return fn


def _split(tokens: list[str], sep: str) -> list[list[str]]:
    """``tokens`` split at ``sep`` outside parentheses."""
    parts: list[list[str]] = [[]]
    depth = 0
    for t in tokens:
        depth += t in "(["
        depth -= t in ")]"
        if t == sep and depth == 0:
            parts.append([])
        else:
            parts[-1].append(t)
    return parts


_TYPE_WORDS = frozenset({"int", "uint", "float", "const", "highp", "mediump", "lowp"})
_MIRROR = {"<": ">", "<=": ">=", ">": "<", ">=": "<=", "!=": "!="}


def _trip_count(header: list[str], constants: dict[str, Fraction]) -> int | None:
    """Iterations of ``for (header)`` when its bounds are constants, else None.

    Reads ``[type] i = A; i OP B (or B OP i); i++ / ++i / i-- / --i / i += S / i -= S /
    i = i + S``, with ``A``, ``B``, ``S`` constant expressions (numbers, ``const`` and
    ``#define`` values, ``gl_VerticesIn``). Float loops count one more when the bound is
    reached exactly (rounding may let the last step through).
    """
    parts = _split(header, ";")
    if len(parts) != 3:
        return None
    init, cond, step = parts
    while len(init) > 2 and init[0] in _TYPE_WORDS:
        init = init[1:]
    if len(init) < 3 or not _is_name(init[0]) or init[1] != "=" or len(_split(init, ",")) > 1:
        return None
    var = init[0]
    start = _evaluate(init[2:], constants)
    ops = [j for j, t in enumerate(cond) if t in _MIRROR]
    if len(ops) != 1 or any(t in ("&&", "||", "?") for t in cond):
        return None
    op, left, right = cond[ops[0]], cond[: ops[0]], cond[ops[0] + 1 :]
    if left == [var]:
        bound = _evaluate(right, constants)
    elif right == [var]:
        bound, op = _evaluate(left, constants), _MIRROR[op]
    else:
        return None
    delta: Fraction | None = None
    if step in ([var, "++"], ["++", var]):
        delta = Fraction(1)
    elif step in ([var, "--"], ["--", var]):
        delta = Fraction(-1)
    elif len(step) > 2 and step[0] == var and step[1] in ("+=", "-="):
        delta = _evaluate(step[2:], constants)
        if delta is not None and step[1] == "-=":
            delta = -delta
    elif len(step) > 4 and step[:3] == [var, "=", var] and step[3] in ("+", "-"):
        delta = _evaluate(step[4:], constants)
        if delta is not None and step[3] == "-":
            delta = -delta
    if start is None or bound is None or delta is None or delta == 0:
        return None
    floating = any("." in t or t[-1:] in "fF" and t[:1].isdigit() for t in header) or (
        "float" in header
    )

    def holds(value: Fraction) -> bool:
        return {
            "<": value < bound,
            "<=": value <= bound,
            ">": value > bound,
            ">=": value >= bound,
            "!=": value != bound,
        }[op]

    if not holds(start):
        return 0
    distance = (bound - start) / delta  # steps to reach the bound (> 0 here, or wrong way)
    if distance <= 0:
        return None  # the step runs away from the bound: endless (or wraps around)
    if op == "!=":
        if floating or distance.denominator != 1:
            return None  # steps over the bound
        trips = int(distance)
    elif op in ("<", ">"):
        trips = math.ceil(distance) + (1 if floating and distance.denominator == 1 else 0)
    else:
        trips = math.floor(distance) + 1
    return trips


def _evaluate(tokens: list[str], constants: dict[str, Fraction]) -> Fraction | None:
    """Value of a constant expression of numbers, names in ``constants``, ``+ - * / %``,
    parentheses and ``int()``/``float()``; None for anything else. Integer division
    truncates when both sides are whole numbers, as GLSL's int division does."""
    pos = 0

    def number(t: str) -> Fraction | None:
        try:
            if t[:2] in ("0x", "0X"):
                return Fraction(int(t.rstrip("uU"), 16))
            return Fraction(t.rstrip("uUfF"))
        except (ValueError, ZeroDivisionError):
            return None

    def primary(level: int) -> Fraction | None:
        nonlocal pos
        if pos >= len(tokens) or level > 32:
            return None
        t = tokens[pos]
        pos += 1
        if t in ("-", "+"):
            value = primary(level + 1)
            return None if value is None else (-value if t == "-" else value)
        if t == "(":
            value = expression(level + 1)
            if pos >= len(tokens) or tokens[pos] != ")":
                return None
            pos += 1
            return value
        if t in ("int", "uint", "float") and pos < len(tokens) and tokens[pos] == "(":
            value = primary(level + 1)
            if value is None:
                return None
            return Fraction(math.trunc(value)) if t != "float" else value
        if t[:1].isdigit() or t[:1] == ".":
            return number(t)
        return constants.get(t)

    def term(level: int) -> Fraction | None:
        nonlocal pos
        value = primary(level)
        while value is not None and pos < len(tokens) and tokens[pos] in ("*", "/", "%"):
            op = tokens[pos]
            pos += 1
            other = primary(level)
            if other is None or (op != "*" and other == 0):
                return None
            if op == "*":
                value *= other
            elif op == "/":
                whole = value.denominator == 1 and other.denominator == 1
                value = Fraction(math.trunc(value / other)) if whole else value / other
            else:
                value = Fraction(math.fmod(value, other)) if value.denominator == 1 else None
        return value

    def expression(level: int) -> Fraction | None:
        nonlocal pos
        value = term(level)
        while value is not None and pos < len(tokens) and tokens[pos] in ("+", "-"):
            op = tokens[pos]
            pos += 1
            other = term(level)
            if other is None:
                return None
            value = value + other if op == "+" else value - other
        return value

    result = expression(0)
    return result if pos == len(tokens) else None


_DEFINE_RE = re.compile(r"^[ \t]*#[ \t]*define[ \t]+([A-Za-z_]\w*)(?![\w(])[ \t]*(.*)$", re.M)
_CONST_RE = re.compile(
    r"\bconst\s+(?:(?:highp|mediump|lowp)\s+)?(?:int|uint|float)\s+([A-Za-z_]\w*)\s*=\s*([^;{}]*);"
)


def _constants(masked: str, vertices_in: int | None) -> dict[str, Fraction]:
    """Numeric constants active code defines (``#define N 4``, ``const int N = 4;``) and
    ``gl_VerticesIn``; a name given two different values is left out."""
    found: dict[str, Fraction] = {}
    if vertices_in is not None:
        found["gl_VerticesIn"] = found["sw_VerticesIn"] = Fraction(vertices_in)
    twice: set[str] = set()
    matches = sorted(
        [*_DEFINE_RE.finditer(masked), *_CONST_RE.finditer(masked)], key=lambda m: m.start()
    )
    for m in matches:
        name = m.group(1)
        tokens = [t.group() for t in _CODE_TOKEN.finditer(m.group(2))]
        value = _evaluate(tokens, found) if tokens else None
        if value is None or (name in found and found[name] != value):
            twice.add(name)
        found[name] = value if value is not None else Fraction(0)
    for name in twice:
        found.pop(name, None)
    return found


def count_emits(source: str, vertices_in: int | None = None) -> tuple[int, bool]:
    """Upper bound of the vertices ``main`` of a geometry shader emits.

    Counts ``EmitVertex()`` calls in active code, following calls into helper functions (a
    helper that emits twice, called three times, counts six) and multiplying by the trip
    count of ``for`` loops with constant bounds (``vertices_in`` is ``gl_VerticesIn``).
    Returns ``(count, unbounded)``, where ``unbounded`` says an ``EmitVertex()`` sits in a
    loop whose trip count is not known (a ``while``/``do`` loop, a bound read from a
    uniform), so the count is no upper bound. Linear in the size of the source.
    """
    masked = analyze(source).active_code()
    count, unbounded = _count_emits_masked(masked, _constants(masked, vertices_in))
    return count, unbounded is not None


def _count_emits_masked(masked: str, constants: dict[str, Fraction]) -> tuple[int, int | None]:
    """``(count, offset of an uncountable loop around an emit or None)``."""
    functions = _functions(masked, constants)
    if "main" not in functions:
        loop = _LOOP_RE.search(masked)
        return len(_EMIT_RE.findall(masked)), loop.start() if loop else None
    counts: dict[str, int] = {}
    unbounded: dict[str, int | None] = {}
    visiting: set[str] = set()
    # Depth-first with an explicit stack: (function, whether its callees are counted).
    stack: list[tuple[str, bool]] = [("main", False)]
    while stack:
        fn, ready = stack.pop()
        if fn in counts:
            continue
        body = functions[fn]
        if not ready:
            visiting.add(fn)
            stack.append((fn, True))
            for other in body.calls:
                if other in functions and other not in counts and other not in visiting:
                    stack.append((other, False))
            continue
        visiting.discard(fn)
        # A call back into a function still being counted (recursion, illegal in GLSL)
        # adds nothing.
        callees = [other for other in body.calls if other != fn and other in counts]
        counts[fn] = body.emits + sum(body.calls[other] * counts[other] for other in callees)
        at = body.unbounded_at
        for other in callees:
            if at is None and counts[other] and other in body.unbounded_calls:
                at = body.unbounded_calls[other]
            if at is None:
                at = unbounded[other]
        unbounded[fn] = at
    return counts["main"], unbounded["main"]


_COMPONENTS = {"float": 1, "int": 1, "uint": 1, "bool": 1}
for _n in (2, 3, 4):
    for _p in ("", "i", "u", "b"):
        _COMPONENTS[f"{_p}vec{_n}"] = _n
    _COMPONENTS[f"mat{_n}"] = _n * _n
    for _m in (2, 3, 4):
        _COMPONENTS[f"mat{_n}x{_m}"] = _n * _m
_OUT_DECL_RE = re.compile(
    r"(?:^|;|\})\s*(?:(?:flat|smooth|noperspective|centroid|invariant)\s+)*out\s+"
    r"(?:(?:highp|mediump|lowp)\s+)?(\w+)\s+(\w+)\s*(?:\[\s*(\d+)\s*\])?\s*;",
    re.M,
)


def _user_output_components(masked: str) -> int:
    """Components of the plain ``out`` variables a (converted) geometry shader declares."""
    total = 0
    for m in _OUT_DECL_RE.finditer(masked):
        total += _COMPONENTS.get(m.group(1), 0) * (int(m.group(3)) if m.group(3) else 1)
    return total


# --------------------------------------------------------------------------------------
# noise library


@cache
def _library(name: str) -> str:
    """Text of ``shaders/legacy/<name>.glsl``."""
    path = resources.files("shaderworks") / "shaders" / "legacy" / f"{name}.glsl"
    return path.read_text(encoding="utf-8")


def _requires(name: str) -> list[str]:
    m = re.search(r"^//\s*requires:(.*)$", _library(name), re.M)
    return m.group(1).split() if m else []


def _library_closure(names: Iterable[str]) -> list[str]:
    """``names`` and what they require, dependencies first."""
    ordered: list[str] = []

    def visit(name: str) -> None:
        if name in ordered:
            return
        for dep in _requires(name):
            visit(dep)
        ordered.append(name)

    for name in names:
        visit(name)
    return ordered


def _rename_noise(editor: _Editor) -> list[str]:
    """Rename ``noiseN(`` calls to ``sw_noiseN(``; return the library files needed."""
    masked = editor.masked()
    own = {m.group(1) for m in _NOISE_DEFINED_RE.finditer(masked)}
    used: set[str] = set()

    def repl(m: re.Match[str]) -> str:
        if m.group(1) in own:
            return m.group(0)
        used.add(m.group(1))
        return f"sw_noise{m.group(1)}"

    editor.sub(_NOISE_CALL_RE, repl)
    return [f"noise{n}" for n in sorted(used)]


def _noise_lines(files: list[str], es: bool) -> list[str]:
    if not files:
        return []
    lines = ["// shaderworks: noise1..noise4 replacements (Mesa's built-ins are constant)"]
    if es:
        # GLSL ES has no default float precision in fragment shaders.
        lines += ["precision highp float;", "precision highp int;"]
    for name in _library_closure(files):
        lines += _library(name).rstrip("\n").split("\n")
        lines.append("")
    return lines


# --------------------------------------------------------------------------------------
# conversion


def _block_lines(direction: str, members: set[str], texcoords: int, instance: str) -> list[str]:
    lines = [f"{direction} {VARYINGS_BLOCK} {{"]
    for member in _MEMBERS:
        if member in members:
            array = f"[{texcoords}]" if member == "TexCoord" else ""
            lines.append(f"    vec4 {member}{array};")
    lines.append(f"}} {instance};")
    return lines


def _check_unsupported(src: _Source) -> None:
    for pattern, hint in _UNSUPPORTED:
        m = src.find(pattern)
        if m:
            raise GLSLError(
                f"{m.group(0)} is a compatibility-profile built-in that core GLSL lacks",
                hint=hint,
                place=src.place(m.start()),
            )
    if src.stage == "fragment" and src.uses("gl_FragColor") and src.uses("gl_FragData"):
        m = src.find(_word("gl_FragData"))
        assert m is not None
        raise GLSLError(
            "the fragment shader writes both gl_FragColor and gl_FragData",
            hint="write only one of them (gl_FragData[0] is the same as gl_FragColor)",
            place=src.place(m.start()),
        )


def _check_interfaces(sources: dict[Stage, _Source]) -> None:
    """Every legacy varying a stage reads must be written by the stage before it."""
    for stage in ("geometry", "fragment"):
        src = sources.get(stage)
        if src is None or not src.legacy:
            continue
        reads = _reads(src)
        if not reads:
            continue
        producer_stage: Stage = (
            "geometry" if stage == "fragment" and "geometry" in sources else "vertex"
        )
        producer = sources.get(producer_stage)
        written = _writes(producer) if producer is not None and producer.legacy else set()
        missing = [m for m in _MEMBERS if m in reads and m not in written]
        if not missing:
            continue
        member = missing[0]
        read_name = {"FrontColor": "gl_Color", "TexCoord": "gl_TexCoord"}[member]
        if stage == "geometry":
            read_name = f"gl_{member}In"
        if producer is None:
            hint = f"add a vertex shader that writes gl_{member}"
        elif not producer.legacy:
            hint = (
                f"the {producer_stage} shader is core GLSL and cannot write gl_{member}: "
                f"declare your own `out vec4 ...;` there and read it here as "
                f"`varying vec4 ...;` (or `in`)"
            )
        else:
            hint = f"write gl_{member} in the {producer_stage} shader ({producer.name})"
        raise GLSLError(
            f"the {stage} shader reads {read_name}, but the {producer_stage} shader does not "
            f"write gl_{member}",
            hint=hint,
            place=src.place(reads[member]),
        )


@dataclass
class _GeometryLayout:
    input_layout: str | None  # None: the shader declares its own
    vertices_in: str | None  # value of sw_VerticesIn
    output_layout: str | None
    max_vertices: int | None
    unbounded_at: int | None = None
    """Offset of the loop that keeps EmitVertex() from being counted: max_vertices is
    then the most the output budget allows, decided once the outputs are known."""


_IN_LAYOUT_RE = re.compile(
    r"\blayout\s*\(\s*(points|lines|lines_adjacency|triangles|triangles_adjacency)\b[^)]*\)"
    r"\s*in\s*;"
)
_OUT_LAYOUT_RE = re.compile(
    r"\blayout\s*\(\s*(points|line_strip|triangle_strip)\b[^)]*\)\s*out\s*;"
)


def _geometry_layout(
    src: _Source,
    input_primitive: str | int | None,
    output_primitive: str | int | None,
    max_vertices: int | None,
    max_output_vertices: int,
) -> _GeometryLayout:
    own_in = src.find(_IN_LAYOUT_RE)
    own_out = src.find(_OUT_LAYOUT_RE)
    layout = _GeometryLayout(None, None, None, None)
    if own_in:
        layout.vertices_in = "gl_in.length()"
        count_in: int | None = _VERTICES_IN[own_in.group(1)]
    else:
        if input_primitive is None:
            layout.input_layout = _guess_points(src)
        else:
            layout.input_layout = normalize_primitive(input_primitive, "input")
        count_in = _VERTICES_IN[layout.input_layout]
        layout.vertices_in = str(count_in)
    if not own_out:
        layout.output_layout = normalize_primitive(output_primitive or "triangle_strip", "output")
        if max_vertices is None:
            count, unbounded_at = _count_emits_masked(src.masked, _constants(src.masked, count_in))
            if unbounded_at is not None:
                layout.unbounded_at = unbounded_at
                return layout
            if count > max_output_vertices:
                emit = src.find(_EMIT_RE)
                raise GLSLError(
                    "the geometry shader emits "
                    f"{f'up to {count}' if count < 10**9 else 'over a billion'} vertices per "
                    "invocation "
                    f"(counted from its EmitVertex() calls and loop bounds), more than the "
                    f"{max_output_vertices} GL_MAX_GEOMETRY_OUTPUT_VERTICES allows",
                    hint="emit fewer vertices per input primitive (split the work over "
                    "instances or passes); if a loop stops early (break), give the real "
                    "bound: --max-vertices N (project: geometry_vertices_out = N)",
                    place=src.place(emit.start() if emit else 0),
                )
            max_vertices = max(count, 1)
        if not 1 <= max_vertices <= max_output_vertices:
            raise GLSLError(
                f"max_vertices = {max_vertices} is out of range",
                hint=f"use 1 to {max_output_vertices}",
                place=src.place(0),
            )
        layout.max_vertices = max_vertices
    return layout


def _guess_points(src: _Source) -> str:
    """Input layout when none was given: points, if the shader reads only vertex 0."""
    problem = src.find(_word("gl_VerticesIn"))
    inputs = ["gl_PositionIn", "gl_PointSizeIn", *(f"gl_{m}In" for m in _MEMBERS)]
    # User inputs: `varying in vec3 normal[];` (the declaration itself has no index)
    # and `varying vec3 normal[];`, an input too (see _GS_ARRAY_VARYING_RE).
    user = re.findall(r"\bvarying\s+(?!out\b)(?:in\s+)?(?:\w+\s+)*?\w+\s+(\w+)\s*\[", src.masked)
    for name in [*inputs, *user]:
        for m in _word(name).finditer(src.masked):
            if problem and problem.start() < m.start():
                break  # the error names the first read past vertex 0
            found = _bracket_after(src.masked, m.end())
            index = src.masked[found[0] + 1 : found[1]].strip() if found else None
            if index == "0" or (name in user and (index is None or index == "")):
                continue
            problem = m
            break
    if problem:
        raise GLSLError(
            "the geometry shader reads more than vertex 0 of its input primitive, so the "
            "primitive it is drawn with must be known",
            hint="give the draw primitive (command line: --primitive triangles, project: "
            'geometry_input = "GL_TRIANGLES"; input_primitive= from Python)',
            place=src.place(problem.start()),
        )
    return "points"


# Words before an identifier that do not make it a declaration (`return x;`, `in vec3 n`).
_NOT_TYPES = frozenset(
    {"return", "in", "out", "inout", "uniform", "attribute", "varying", "const", "centroid"}
    | {"flat", "smooth", "noperspective", "invariant", "highp", "mediump", "lowp", "precision"}
    | {"else", "case", "layout", "struct", "discard", "do", "define", "undef", "ifdef"}
    | {"ifndef", "if", "elif", "defined", "extension", "version", "pragma", "line", "error"}
)
_DECL_TOKEN = re.compile(r"[A-Za-z_]\w*|\S")


def _declared_names(masked: str, candidates: Iterable[str]) -> set[str]:
    """Which ``candidates`` active code declares as identifiers (variables, parameters,
    functions, members, macros): ``float sample;``, ``vec2 a, sample = b;``, ``#define
    sample``. A word used only as what it is in core GLSL (``uint x;``) is not declared."""
    wanted = set(candidates)
    declared: set[str] = set()
    if not re.search(r"\b(?:" + "|".join(sorted(wanted)) + r")\b", masked):
        return declared
    tokens = [m.group() for m in _DECL_TOKEN.finditer(masked)]
    depth = 0
    list_depth: int | None = None  # bracket depth of an open `type a, b, ...` list
    for i, token in enumerate(tokens):
        if token in "([":
            depth += 1
        elif token in ")]":
            depth -= 1
        elif token in ";{}":
            list_depth = None
        elif token[0].isalpha() or token[0] == "_":
            prev = tokens[i - 1] if i else ""
            nxt = tokens[i + 1] if i + 1 < len(tokens) else ";"
            if (prev[:1].isalpha() or prev[:1] == "_") and prev not in _NOT_TYPES:
                if nxt in (";", ",", "=", "[", ")", "("):
                    list_depth = depth
                    if token in wanted:
                        declared.add(token)
            elif prev == "," and list_depth == depth and nxt in (";", ",", "=", "["):
                if token in wanted:
                    declared.add(token)
            elif prev == "define" and i >= 2 and tokens[i - 2] == "#" and token in wanted:
                declared.add(token)
    return declared


def _rename_reserved(editor: _Editor, src: _Source) -> dict[str, str]:
    """Rename user identifiers that core GLSL reserves; return old -> new.

    Only words the legacy code declares as its own identifiers are renamed (a variable
    named ``texture`` or ``sample``); ``uint`` written as a type stays ``uint``.
    """
    renamed: dict[str, str] = {}
    old = src.version is None or src.version <= 120
    words = {"texture", *(_NEW_KEYWORDS if old else ())}
    declared = _declared_names(editor.masked(), words)
    # `texture` is the core lookup function that texture2D() turns into: calls stay.
    if "texture" in declared:
        editor.sub(re.compile(r"\btexture\b(?!\s*\()"), "sw_texture")
        renamed["texture"] = "sw_texture"
    for word in sorted(declared - {"texture"}):
        if editor.sub(_word(word), f"sw_{word}"):
            renamed[word] = f"sw_{word}"
    return renamed


# `varying vec3 normal[];` (or `[3]`) in a geometry shader: the lookahead keeps the text.
_GS_ARRAY_VARYING_RE = re.compile(
    r"\bvarying\b(?=(?:\s+(?:flat|smooth|noperspective|centroid|invariant|highp|mediump|lowp)\b)*"
    r"\s+\w+\s+\w+\s*\[)"
)


def _member_of_input(member: str) -> Callable[[str], str]:
    """The rewrite of legacy ``gl_<member>In[i]`` to the converter's input block."""
    return lambda index: f"sw_in[{index}].{member}"


def _convert_body(src: _Source, vertices_in: str | None) -> tuple[str, dict[str, str], list[str]]:
    """Rewrite the code of a legacy stage; same number of lines as the input.

    Returns (text, renamed identifiers, extra declarations it needs).
    """
    ed = _Editor(src.text, src.hidden)
    stage = src.stage
    renamed = _rename_reserved(ed, src)
    extra: list[str] = []

    def bare(name: str) -> Callable[[int], None]:
        def fail(line: int) -> None:
            raise GLSLError(
                f"{name} must be indexed with a vertex number (e.g. {name}[0])",
                hint="gl_in[] replaces it in core GLSL; index it vertex by vertex",
                place=f"{src.name}:{line}",
            )

        return fail

    # gl_TexCoord redeclarations: the block declares the array now.
    ed.sub(_TEXCOORD_REDECL_RE, lambda m: "/* gl_TexCoord: see " + VARYINGS_BLOCK + " */")

    # Matrices, in every stage; the derived forms are computed from the four uniforms.
    for base in (*_MATRICES, "NormalMatrix"):
        ed.sub(_word(f"gl_{base}"), f"sw_{base}")
    for base in _MATRICES:
        ed.sub(_word(f"gl_{base}InverseTranspose"), f"transpose(inverse(sw_{base}))")
        ed.sub(_word(f"gl_{base}Inverse"), f"inverse(sw_{base})")
        ed.sub(_word(f"gl_{base}Transpose"), f"transpose(sw_{base})")

    if stage == "vertex":
        ed.sub(
            re.compile(r"\bftransform[ \t]*\([ \t]*\)"),
            "(sw_ModelViewProjectionMatrix * sw_Vertex)",
        )
        for name in ("Vertex", "Normal", "Color", "MultiTexCoord0"):
            ed.sub(_word(f"gl_{name}"), f"sw_{name}")
    if stage == "geometry":
        ed.sub_indexed("gl_PositionIn", lambda i: f"gl_in[{i}].gl_Position", bare("gl_PositionIn"))
        ed.sub_indexed(
            "gl_PointSizeIn", lambda i: f"gl_in[{i}].gl_PointSize", bare("gl_PointSizeIn")
        )
        for member in _MEMBERS:
            name = f"gl_{member}In"
            ed.sub_indexed(name, _member_of_input(member), bare(name))
        if vertices_in is not None:
            ed.sub(_word("gl_VerticesIn"), "sw_VerticesIn")
    if stage in ("vertex", "geometry"):
        for member in _MEMBERS:
            ed.sub(_word(f"gl_{member}"), f"sw_out.{member}")
        # Core GLSL has no user clip vertex; writes go to a dummy (no clip planes are used).
        if ed.sub(_word("gl_ClipVertex"), "sw_ClipVertex"):
            extra.append("vec4 sw_ClipVertex;  // gl_ClipVertex: unused without clip planes")
    if stage == "fragment":
        ed.sub(_word("gl_Color"), "sw_in.FrontColor")
        ed.sub(_word("gl_TexCoord"), "sw_in.TexCoord")
        if ed.sub(_word("gl_FragColor"), "sw_FragColor"):
            extra.append("layout(location = 0) out vec4 sw_FragColor;")
        values, dynamic = _index_values(src.masked, "gl_FragData")
        if ed.sub(_word("gl_FragData"), "sw_FragData"):
            size = "gl_MaxDrawBuffers" if dynamic else str(max(values) + 1)
            extra.append(f"layout(location = 0) out vec4 sw_FragData[{size}];")

    # Texture lookups.
    names = "|".join(sorted(_TEXTURE_FUNCS, key=len, reverse=True))
    ed.sub(re.compile(rf"\b({names})(?=\s*\()"), lambda m: _TEXTURE_FUNCS[m.group(1)])
    _wrap_shadow_calls(ed)

    # Storage qualifiers.
    if stage == "vertex":
        ed.sub(_word("attribute"), "in")
        ed.sub(_word("varying"), "out")
    elif stage == "geometry":
        ed.sub(re.compile(r"\bvarying[ \t]+(in|out)\b"), r"\1")
        # Tutorials often omit EXT's in/out: an array varying is per input vertex, an input.
        ed.sub(_GS_ARRAY_VARYING_RE, "in")
        ed.sub(_word("varying"), "out")
    else:
        ed.sub(_word("varying"), "in")
    return ed.text, renamed, extra


def _wrap_shadow_calls(ed: _Editor) -> None:
    """``shadow2D(s, c)`` -> ``vec4(texture(s, c))``: core returns a float, legacy a vec4."""
    names = "|".join(sorted(_SHADOW_FUNCS, key=len, reverse=True))
    pattern = re.compile(rf"\b({names})\s*\(")
    masked = ed.masked()
    text = ed.text
    closing: dict[int, int] = {}  # offset of each '(' -> offset of its ')'
    opened: list[int] = []
    for m in re.finditer(r"[()]", masked):
        if m.group() == "(":
            opened.append(m.start())
        elif opened:
            closing[opened.pop()] = m.start()

    def rewrite(begin: int, end: int) -> str:
        pieces: list[str] = []
        at = begin
        for m in pattern.finditer(masked, begin, end):
            if m.start() < at:
                continue
            core = _SHADOW_FUNCS[m.group(1)]
            close = closing.get(m.end() - 1)
            pieces.append(text[at : m.start()])
            if close is None or close >= end:
                # Unbalanced: let the driver report it, but in core spelling.
                pieces.append(core)
                at = m.end(1)
                continue
            gap = text[m.end(1) : m.end() - 1]  # may hold a newline: keep it
            pieces.append(f"vec4({core}{gap}({rewrite(m.end(), close)}))")
            at = close + 1
        pieces.append(text[at:end])
        return "".join(pieces)

    ed.text = rewrite(0, len(text))


def _header_end(masked_lines: list[str]) -> int:
    """Number of leading lines that are blank, comments or preprocessor directives."""
    n = 0
    for line in masked_lines:
        stripped = line.strip()
        if stripped and not stripped.startswith("#"):
            break
        n += 1
    return n


def _assemble(
    lines: list[str],
    masked_lines: list[str],
    injected: list[str],
    *,
    insert_after: int,
    version_line: str | None,
    legacy: bool,
) -> tuple[list[str], list[int | None]]:
    """Put the injected lines after the 0-based line ``insert_after`` (the end of the
    ``#version``/``#extension`` header, from :func:`~shaderworks.glsl.preprocessor.analyze`).

    With ``legacy``, the ``#version`` line becomes ``version_line`` (or one is added) and
    geometry-shader-4 extension lines are turned into comments; code that followed an
    extension's behaviour on the same line stays, as its own line, after the injection.
    """
    head: list[tuple[str, int | None]] = []
    tail: list[tuple[str, int | None]] = []
    header = _header_end(masked_lines)
    has_version = False
    deferred: tuple[str, int] | None = None
    for i in range(header):
        mline = masked_lines[i]
        if _VERSION_RE.match(mline):
            has_version = True
        else:
            m = _EXTENSION_RE.match(mline)
            if m and legacy and m.group(4).strip():
                # `#extension X : enable void` - the rest is code.
                deferred = (lines[i][m.start(4) :].strip(), i)
                break
    if deferred is not None:
        header = deferred[1] + 1
        insert_after = deferred[1]
    # Never inject into a block comment that runs past the insertion point.
    raw_text = "\n".join(lines)
    while deferred is None and 0 <= insert_after < len(lines) - 1:
        newline = sum(len(line) + 1 for line in lines[: insert_after + 1]) - 1
        if not _in_block(raw_text, newline):
            break
        insert_after += 1
    for i, line in enumerate(lines):
        out = head if i <= insert_after else tail
        mline = masked_lines[i]
        version = _VERSION_RE.match(mline) if legacy and i < header else None
        if version:
            # Keep a comment that followed the directive: it may open a /* block.
            comment = line[version.end(version.lastindex or 1) :].strip()
            out.append(((version_line or line) + (f" {comment}" if comment else ""), i))
            continue
        m = _EXTENSION_RE.match(mline) if legacy and i < header else None
        if m and m.group(2) in _GS4_EXTENSIONS:
            directive = m.group(1).strip()
            note = f"{directive}  (shaderworks: core geometry shaders need no extension)"
            comment = "" if deferred is not None else line[m.start(4) :].strip()
            out.append((f"/* {note} */ {comment}" if comment else f"// {note}", i))
        elif m and deferred is not None and i == deferred[1]:
            out.append((lines[i][: m.start(4)].rstrip(), i))
        else:
            out.append((line, i))
        if deferred is not None and i == deferred[1] and deferred[0]:
            tail.append((deferred[0], i))
    if legacy and not has_version:
        head.insert(0, (version_line or "#version 330 core", None))
    result = head + [(line, None) for line in injected] + tail
    return [t for t, _ in result], [o for _, o in result]


def _in_block(text: str, offset: int) -> bool:
    """True if ``offset`` lies inside a ``/* */`` comment of ``text``."""
    for m in _COMMENT_RE.finditer(text):
        if m.start() <= offset < m.end() and m.group().startswith("/*"):
            return True
        if m.start() > offset:
            break
    return False


def _declared(text: str, names: Iterable[str], hidden: Iterable[int]) -> list[str]:
    masked = mask(text, list(hidden))
    return [n for n in names if _word(n).search(masked)]


def convert_program(
    stages: dict[Stage, str],
    *,
    input_primitive: str | int | None = None,
    output_primitive: str | int | None = None,
    max_vertices: int | None = None,
    target_version: int = 330,
    source_name: dict[Stage, str] | None = None,
    max_output_vertices: int = MAX_GEOMETRY_VERTICES_OUT,
    max_output_components: int = MAX_GEOMETRY_TOTAL_OUTPUT_COMPONENTS,
) -> dict[Stage, ConvertedStage]:
    """Convert every legacy stage of a program to core GLSL; inject noise where called.

    ``stages`` holds preprocessed source text (includes resolved) by stage. Legacy stages
    become ``#version <target_version> core`` (at least 330; pass the highest version of
    the program's modern stages). ``input_primitive`` is the draw primitive (needed by an
    ``GL_EXT_geometry_shader4`` geometry shader that reads more than vertex 0),
    ``output_primitive`` its output (default ``triangle_strip``) and ``max_vertices`` its
    ``max_vertices`` (default: counted from the ``EmitVertex()`` calls, times the trip
    counts of loops with constant bounds or ``gl_VerticesIn``; where a loop cannot be
    counted, the most that ``max_output_vertices`` (GL_MAX_GEOMETRY_OUTPUT_VERTICES) and
    ``max_output_components`` (GL_MAX_GEOMETRY_TOTAL_OUTPUT_COMPONENTS) allow for the
    shader's outputs, with a note in :attr:`ConvertedStage.notes`). The defaults of both
    limits are the values every GL 3.2+ driver offers (and llvmpipe's).
    ``source_name`` names the stages in error places (``file:line``, lines of ``stages``).

    Raises :class:`GLSLError` for what cannot be converted: compatibility built-ins with no
    core equivalent, a legacy varying that no earlier stage writes, an unknown geometry
    vertex count or primitive, a geometry output budget over 1024 components.
    """
    unknown = set(stages) - set(STAGES)
    if unknown:
        raise ValueError(f"unknown stage(s) {sorted(unknown)}; expected {STAGES}")
    names = source_name or {}
    sources = {
        stage: _Source(stage, stages[stage], names.get(stage, f"<{stage} shader>"))
        for stage in STAGES
        if stage in stages
    }
    legacy = [src for src in sources.values() if src.legacy]
    for src in legacy:
        _check_unsupported(src)
    _check_interfaces(sources)
    texcoords = _texcoord_size(legacy)
    version = max(330, target_version)

    result: dict[Stage, ConvertedStage] = {}
    for stage, src in sources.items():
        if src.legacy:
            result[stage] = _convert_legacy(
                src,
                sources,
                texcoords=texcoords,
                version=max(version, src.version or 0) if (src.version or 0) >= 330 else version,
                input_primitive=input_primitive,
                output_primitive=output_primitive,
                max_vertices=max_vertices,
                limits=(max_output_vertices, max_output_components),
            )
        else:
            result[stage] = _convert_modern(src)
    return result


def _convert_modern(src: _Source) -> ConvertedStage:
    """A core stage: unchanged apart from the noise functions it calls."""
    ed = _Editor(src.text, src.hidden)
    files = _rename_noise(ed)
    if not files:
        return ConvertedStage(src.text, list(range(src.text.count("\n") + 1)), False)
    lines = ed.text.split("\n")
    masked_lines = ed.masked().split("\n")
    text_lines, origin = _assemble(
        lines,
        masked_lines,
        _noise_lines(files, es=src.profile == "es"),
        insert_after=src.insert_after,
        version_line=None,
        legacy=False,
    )
    return ConvertedStage("\n".join(text_lines), origin, False)


def _convert_legacy(
    src: _Source,
    sources: dict[Stage, _Source],
    *,
    texcoords: int,
    version: int,
    input_primitive: str | int | None,
    output_primitive: str | int | None,
    max_vertices: int | None,
    limits: tuple[int, int],
) -> ConvertedStage:
    stage = src.stage
    layout = None
    if stage == "geometry":
        layout = _geometry_layout(src, input_primitive, output_primitive, max_vertices, limits[0])
    body, renamed, extra = _convert_body(src, layout.vertices_in if layout else None)
    ed = _Editor(body, src.hidden)
    noise_files = _rename_noise(ed)
    # The raised #version must not flip the author's `#if __VERSION__ >= 130` branches:
    # __VERSION__ reads the version the stage was written for.
    ed_version = _Editor(ed.text)
    ed_version.sub(_word("__VERSION__"), str(src.version or 110))
    body = ed_version.text
    if body.count("\n") != src.text.count("\n"):  # pragma: no cover - internal invariant
        raise AssertionError("legacy conversion changed the line count")

    was = f"GLSL {src.version}" if src.version else "GLSL 110 (no #version)"
    injected = [f"// shaderworks: converted from legacy {was} to {version} core"]
    if layout is not None:
        if layout.input_layout:
            injected.append(f"layout({layout.input_layout}) in;")
        output_at = len(injected)  # the output layout goes here once max_vertices is known
        if _word("sw_VerticesIn").search(mask(body, src.hidden)):
            if layout.vertices_in and layout.vertices_in.isdigit():
                injected.append(f"const int sw_VerticesIn = {layout.vertices_in};")
            else:
                injected.append(f"#define sw_VerticesIn ({layout.vertices_in})")
    attributes = _declared(body, LEGACY_ATTRIBUTES, src.hidden) if stage == "vertex" else []
    injected += [f"in {LEGACY_ATTRIBUTE_TYPES[a]} {a};" for a in attributes]
    uniforms = _declared(body, LEGACY_UNIFORMS, src.hidden)
    injected += [f"uniform {LEGACY_UNIFORMS[u]} {u};" for u in uniforms]

    # Interface blocks: out = what this stage writes; in = what the previous stage writes
    # (checked by _check_interfaces to cover what this stage reads).
    if stage in ("geometry", "fragment") and _reads(src):
        producer = sources[
            "geometry" if stage == "fragment" and "geometry" in sources else "vertex"
        ]
        instance = "sw_in[]" if stage == "geometry" else "sw_in"
        injected += _block_lines("in", _writes(producer), texcoords, instance)
    writes = _writes(src)
    if writes:
        injected += _block_lines("out", writes, texcoords, "sw_out")
    injected += extra

    notes: list[tuple[int, str]] = []
    if layout is not None and layout.output_layout:
        comment = ""
        if layout.unbounded_at is not None:
            layout.max_vertices, note = _fallback_max_vertices(
                src, "\n".join([*injected, body]), limits
            )
            line = src.masked.count("\n", 0, layout.unbounded_at) + 1
            notes.append((line, note))
            comment = "  // shaderworks: " + note
        injected.insert(
            output_at,
            f"layout({layout.output_layout}, max_vertices = {layout.max_vertices}) out;{comment}",
        )
    if layout is not None and layout.max_vertices is not None:
        _check_geometry_budget(src, body, writes, texcoords, layout.max_vertices, limits[1])

    injected += _noise_lines(noise_files, es=False)
    lines = body.split("\n")
    text_lines, origin = _assemble(
        lines,
        mask(body, src.hidden).split("\n"),
        injected,
        insert_after=src.insert_after,
        version_line=f"#version {version} core",
        legacy=True,
    )
    return ConvertedStage(
        "\n".join(text_lines),
        origin,
        True,
        renamed=renamed,
        uniforms=uniforms,
        attributes=attributes,
        notes=notes,
    )


def _fallback_max_vertices(src: _Source, text: str, limits: tuple[int, int]) -> tuple[int, str]:
    """max_vertices for a geometry shader whose loops cannot be counted: the most the
    driver allows for its outputs; and the note that says so (``text``: the converted
    declarations and body, to count the output components of)."""
    max_output_vertices, max_output_components = limits
    per_vertex = geometry_output_components(text)
    value = max(1, min(max_output_vertices, max_output_components // per_vertex))
    note = (
        f"EmitVertex() runs in a loop with no constant trip count: max_vertices = {value}, "
        f"the most GL allows for {per_vertex} output components per vertex; set the real "
        "bound with --max-vertices N (project: geometry_vertices_out = N)"
    )
    return value, note


def warn_notes(
    stage: ConvertedStage, origin: Callable[[int], tuple[str, int] | None], name: str
) -> None:
    """Show the notes of a converted stage as ``UserWarning`` s, placed at the user's
    ``file:line`` (``origin`` maps a 1-based line of the converter's input to it)."""
    for line, note in stage.notes:
        where = origin(line)
        place = f"{where[0]}:{where[1]}" if where else name
        warnings.warn(f"{place}: {note}", UserWarning, stacklevel=3)


def _check_geometry_budget(
    src: _Source, body: str, writes: set[str], texcoords: int, max_vertices: int, limit: int
) -> None:
    """max_vertices x components per vertex must fit GL_MAX_limit
    (``limit``)."""
    masked = mask(body, src.hidden)
    per_vertex = 4  # gl_Position
    if re.search(r"(?<!\.)\bgl_PointSize\b", masked):  # written, not gl_in[i].gl_PointSize
        per_vertex += 1
    per_vertex += sum(texcoords * 4 if m == "TexCoord" else 4 for m in writes)
    per_vertex += _user_output_components(masked)
    total = per_vertex * max_vertices
    if total > limit:
        emit = src.find(_EMIT_RE)
        raise GLSLError(
            f"the geometry shader outputs {per_vertex} components per vertex x "
            f"max_vertices {max_vertices} = {total}, over the "
            f"{limit} that GL allows",
            hint=f"emit at most {limit // per_vertex} vertices "
            "(--max-vertices / geometry_vertices_out), or write fewer outputs "
            "(each gl_TexCoord unit costs 4)",
            place=src.place(emit.start() if emit else 0),
        )
