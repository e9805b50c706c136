"""Which other tool's conventions a shader follows, from the names its active code uses.

People bring shaders written for Shadertoy, glslViewer / The Book of Shaders, WebGL (GLSL
ES), LearnOpenGL-style engines, the lecture (ShaderEd names) or old compatibility-profile
tutorials. :func:`detect` tells them apart by tokens of active code only: comments, code in
inactive ``#if`` blocks and the bodies of ``#define`` lines say nothing (``#if`` conditions
that are evaluated do: glslViewer's ``#ifdef BUFFER_0``). No GL here.

    >>> found = detect(open("st.glsl").read())
    >>> "shadertoy" in found, found.evidence_of("shadertoy")
    (True, ('mainImage', 'iResolution', 'iTime'))

A shader may follow several (a Book of Shaders file is ``glslviewer`` and ``legacy``).
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from dataclasses import dataclass

from shaderworks.glsl.preprocessor import analyze, mask
from shaderworks.glsl.tokens import Token, code_tokens

#: Every convention :func:`detect` knows, in the order :attr:`Conventions.found` lists them.
CONVENTIONS: tuple[str, ...] = ("shadertoy", "glslviewer", "es", "learnopengl", "lecture", "legacy")

#: The uniforms Shadertoy declares for an image shader (shaders/pipeline/shadertoy_prelude.glsl
#: declares exactly these), plus iGlobalTime, its name for iTime before 2017.
SHADERTOY_UNIFORMS: tuple[str, ...] = (
    "iResolution",
    "iTime",
    "iTimeDelta",
    "iFrame",
    "iFrameRate",
    "iMouse",
    "iDate",
    "iSampleRate",
    "iChannelResolution",
    "iChannelTime",
    "iChannel0",
    "iChannel1",
    "iChannel2",
    "iChannel3",
)
_SHADERTOY_NAMES = frozenset((*SHADERTOY_UNIFORMS, "iGlobalTime"))

# glslViewer's (and The Book of Shaders') uniforms and defines; u_texN, u_texNResolution,
# u_bufferN, BUFFER_N and friends are matched by pattern.
_GLSLVIEWER_NAMES = frozenset(
    {
        "u_resolution",
        "u_time",
        "u_delta",
        "u_date",
        "u_mouse",
        "u_frame",
        "u_camera",
        "u_cameraPosition",
        "u_cameraDistance",
        "u_cameraNearClip",
        "u_cameraFarClip",
        "u_light",
        "u_lightColor",
        "u_scene",
        "u_sceneDepth",
        "BACKGROUND",
        "POSTPROCESSING",
        "PLATFORM_RPI",
        "PLATFORM_OSX",
        "PLATFORM_LINUX",
    }
)
_GLSLVIEWER_PATTERN = re.compile(
    r"u_tex\d+(?:Resolution)?|u_buffer\d+|BUFFER_\d+|u_doubleBuffer\d+|DOUBLE_BUFFER_\d+"
)

# LearnOpenGL's names as uniforms (plain words like ``model`` count only when declared
# uniform), and its attribute names, which are distinctive enough anywhere.
_LEARNOPENGL_UNIFORMS = frozenset(
    {
        "model",
        "view",
        "projection",
        "normalMatrix",
        "viewPos",
        "cameraPos",
        "camPos",
        "lightPos",
        "lightColor",
        "u_model",
        "u_view",
        "u_projection",
        "uModel",
        "uView",
        "uProjection",
    }
)
_LEARNOPENGL_ATTRIBUTES = frozenset({"aPos", "aNormal", "aTexCoords", "aTexCoord", "aColor"})

# The lecture's (ShaderEd-style) uniform names.
_LECTURE_NAMES = frozenset(
    {
        "ModelToWorldMatrix",
        "WorldToModelMatrix",
        "CameraMatrix",
        "CameraToWorldMatrix",
        "ViewProjectionMatrix",
        "ModelNormalMatrix",
        "InverseProjectionMatrix",
        "CameraPosition",
        "vPosition",
        "vNormal",
        "vTexCoord",
    }
)

# Compatibility-profile built-ins (legacy wherever they appear).
_LEGACY_BUILTINS = frozenset(
    {
        "gl_ModelViewMatrix",
        "gl_ProjectionMatrix",
        "gl_ModelViewProjectionMatrix",
        "gl_NormalMatrix",
        "gl_TextureMatrix",
        "gl_ModelViewMatrixInverse",
        "gl_Vertex",
        "gl_Normal",
        "gl_Color",
        "gl_SecondaryColor",
        "gl_FrontColor",
        "gl_BackColor",
        "gl_TexCoord",
        "gl_FogCoord",
        "gl_LightSource",
        "gl_FrontMaterial",
        "gl_PositionIn",
        "gl_VerticesIn",
        "gl_FrontColorIn",
        "gl_TexCoordIn",
        "ftransform",
    }
)
_LEGACY_MULTITEXCOORD = re.compile(r"gl_MultiTexCoord\d")
# Legacy on the desktop, but the ordinary spelling in GLSL ES 1.00 (WebGL 1).
_ES100_WORDS = frozenset({"attribute", "varying", "gl_FragColor", "gl_FragData"})


@dataclass(frozen=True)
class Conventions:
    """What :func:`detect` found: the conventions and, for each, the names that showed it."""

    found: tuple[str, ...]
    """The conventions followed, in :data:`CONVENTIONS` order (may be empty: plain GLSL)."""
    evidence: tuple[tuple[str, tuple[str, ...]], ...]
    """(convention, the symbols that showed it, in order of first use) for each found one."""
    version: int | None = None
    """The ``#version`` number (None: no ``#version`` line)."""
    profile: str | None = None
    """The ``#version`` profile word (``es``, ``core``, ``compatibility``) or None."""
    defines_main_image: bool = False
    """The shader defines ``mainImage(...)`` and no ``main()``: it needs Shadertoy's main."""

    def __contains__(self, name: object) -> bool:
        return name in self.found

    def __iter__(self) -> Iterator[str]:
        return iter(self.found)

    def items(self) -> tuple[tuple[str, tuple[str, ...]], ...]:
        """(convention, symbols) pairs, like ``dict.items()`` of a convention -> evidence map."""
        return self.evidence

    def evidence_of(self, name: str) -> tuple[str, ...]:
        """The symbols that showed convention ``name`` (empty when it was not found)."""
        for convention, symbols in self.evidence:
            if convention == name:
                return symbols
        return ()

    @property
    def is_es(self) -> bool:
        """GLSL ES: ``#version 100`` or ``#version 3x0 es``."""
        return self.profile == "es" or self.version == 100


@dataclass
class _Scan:
    """The names of one text's active code, in order of first use."""

    identifiers: list[str]
    uniforms: list[str]  # declared with `uniform` (block members included)
    functions: list[str]  # defined at global scope (a body follows the parameters)


def _scan(text: str) -> tuple[_Scan, int | None, str | None]:
    analysis = analyze(text)
    hidden = set(analysis.hidden_lines)
    code_lines = mask(text, sorted(hidden)).split("\n")
    names_in_conditions: list[str] = []
    for directive, reached in analysis.directives:
        if directive.is_conditional and reached and directive.name != "else":
            names_in_conditions += [t.text for t in directive.tokens if t.kind == "ident"]
        # every other directive (#define bodies, #version, #extension) is no code
        for line in range(directive.line, directive.end_line + 1):
            if line < len(code_lines):
                code_lines[line] = ""
    tokens = code_tokens("\n".join(code_lines))
    identifiers = list(dict.fromkeys([t.text for t in tokens if t.kind == "ident"]))
    identifiers += [n for n in dict.fromkeys(names_in_conditions) if n not in identifiers]
    uniforms, functions = _declarations(tokens)
    return _Scan(identifiers, uniforms, functions), analysis.version, analysis.profile


def _declarations(tokens: list[Token]) -> tuple[list[str], list[str]]:
    """Uniform names and the names of functions defined at global scope."""
    uniforms: list[str] = []
    functions: list[str] = []
    depth = 0
    i = 0
    count = len(tokens)
    while i < count:
        token = tokens[i]
        text = token.text
        if text == "{":
            depth += 1
        elif text == "}":
            depth = max(0, depth - 1)
        elif depth == 0 and text == "uniform":
            i = _uniform_names(tokens, i + 1, uniforms)
            continue
        elif depth == 0 and token.kind == "ident" and i + 1 < count and tokens[i + 1].text == "(":
            close = _matching(tokens, i + 1, "(", ")")
            if close is not None and close + 1 < count and tokens[close + 1].text == "{":
                functions.append(text)
                i = close + 1
                continue
        i += 1
    return uniforms, functions


def _matching(tokens: list[Token], at: int, opening: str, closing: str) -> int | None:
    depth = 0
    for j in range(at, len(tokens)):
        if tokens[j].text == opening:
            depth += 1
        elif tokens[j].text == closing:
            depth -= 1
            if depth == 0:
                return j
    return None


def _uniform_names(tokens: list[Token], at: int, out: list[str]) -> int:
    """Names declared by the ``uniform`` declaration starting at ``at``; returns the index
    after its ``;``. A name is an identifier followed by ``; , [ =`` outside parentheses
    (``layout(binding = 0)`` names nothing) and outside brackets."""
    parens = brackets = braces = 0
    j = at
    while j < len(tokens):
        text = tokens[j].text
        if text == "(":
            parens += 1
        elif text == ")":
            parens -= 1
        elif text == "[":
            brackets += 1
        elif text == "]":
            brackets -= 1
        elif text == "{":
            braces += 1
        elif text == "}":
            braces -= 1
        elif text == ";" and braces == 0:
            return j + 1
        elif (
            tokens[j].kind == "ident"
            and parens == 0
            and brackets == 0
            and j + 1 < len(tokens)
            and tokens[j + 1].text in (";", ",", "[", "=")
        ):
            out.append(tokens[j].text)
        j += 1
    return j


def detect(text: str, *, stage: str | None = None) -> Conventions:
    """The conventions the shader source ``text`` follows (one stage, includes not followed).

    ``stage`` (``vertex``, ``geometry``, ``fragment`` or None: unknown) says which stage the
    text is: only a fragment shader (or one of unknown stage) can be a Shadertoy image
    shader that needs Shadertoy's ``main``.

    * ``shadertoy``: defines ``mainImage`` and no ``main``, or uses Shadertoy's uniforms
      (``iResolution``, ``iTime``, ``iChannel0`` ...);
    * ``glslviewer``: glslViewer / The Book of Shaders names (``u_resolution``, ``u_time``,
      ``u_tex0``, ``u_tex0Resolution``, ``u_buffer0``, ``#ifdef BUFFER_0``, ``BACKGROUND``);
    * ``es``: ``#version 100`` or ``#version 300/310/320 es``;
    * ``learnopengl``: uniforms ``model``/``view``/``projection``, ``viewPos``, ``lightPos``
      (also ``u_model``/``uModel``), attributes ``aPos``/``aNormal``/``aTexCoords``;
    * ``lecture``: ``ModelToWorldMatrix``, ``CameraMatrix`` and the other ShaderEd names;
    * ``legacy``: compatibility built-ins (``gl_ModelViewMatrix``, ``gl_Vertex``,
      ``ftransform``) anywhere, and ``attribute``/``varying``/``gl_FragColor`` outside
      GLSL ES 1.00 (where they are the standard spelling).
    """
    scanned, version, profile = _scan(text)
    identifiers = scanned.identifiers
    uniforms = set(scanned.uniforms)
    is_es = profile == "es" or version == 100
    evidence: dict[str, list[str]] = {}

    def note(convention: str, symbol: str) -> None:
        symbols = evidence.setdefault(convention, [])
        if symbol not in symbols:
            symbols.append(symbol)

    main_image = (
        stage in (None, "fragment")
        and "mainImage" in scanned.functions
        and "main" not in scanned.functions
    )
    if main_image:
        note("shadertoy", "mainImage")
    if is_es:
        note("es", f"#version {version}" + (f" {profile}" if profile else ""))
    for name in identifiers:
        if name in _SHADERTOY_NAMES:
            note("shadertoy", name)
        if name in _GLSLVIEWER_NAMES or _GLSLVIEWER_PATTERN.fullmatch(name):
            note("glslviewer", name)
        if (name in _LEARNOPENGL_UNIFORMS and name in uniforms) or name in (
            _LEARNOPENGL_ATTRIBUTES
        ):
            note("learnopengl", name)
        if name in _LECTURE_NAMES:
            note("lecture", name)
        legacy_word = name in _ES100_WORDS and version != 100  # ES 1.00's own spelling
        if legacy_word or name in _LEGACY_BUILTINS or _LEGACY_MULTITEXCOORD.fullmatch(name):
            note("legacy", name)
    # the lecture's vertex attribute names alone do not make a lecture shader
    if set(evidence.get("lecture", ())) <= {"vPosition", "vNormal", "vTexCoord"}:
        evidence.pop("lecture", None)
    found = tuple(c for c in CONVENTIONS if c in evidence)
    return Conventions(
        found=found,
        evidence=tuple((c, tuple(evidence[c])) for c in found),
        version=version,
        profile=profile,
        defines_main_image=main_image,
    )
