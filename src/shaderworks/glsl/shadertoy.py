"""Compile a Shadertoy image shader as Shadertoy does: a header above it, a ``main`` below.

A Shadertoy shader defines ``void mainImage(out vec4 fragColor, in vec2 fragCoord)`` and no
``main``, and uses uniforms it never declares (``iResolution``, ``iTime``, ``iChannel0`` ...).
Shadertoy (WebGL2) compiles it as GLSL ES 3.00 with ``precision highp float; precision highp
int;`` above it and a ``main`` that calls ``mainImage`` once per pixel. :func:`wrap` does the
same to preprocessed text: ``#version 300 es`` when the shader has no ``#version`` (one it has
is kept), the lines of ``shaders/pipeline/shadertoy_prelude.glsl`` for the uniforms the shader
does not declare itself, after the ``#version``/``#extension`` header, and
``shadertoy_main.glsl`` at the end. The line map marks every added line as injected, so the
driver's messages still name the user's own lines.
"""

from __future__ import annotations

import re
from functools import cache

from shaderworks.glsl.conventions import detect
from shaderworks.glsl.declarations import declared_uniforms
from shaderworks.glsl.preprocessor import analyze
from shaderworks.glsl.source import Preprocessed, library_root

#: The version a Shadertoy shader without a ``#version`` line is compiled as (WebGL2).
SHADERTOY_VERSION = "#version 300 es"

_UNIFORM_LINE = re.compile(r"uniform\s+\w+\s+(\w+)")


def _pipeline_lines(name: str) -> list[str]:
    """A pipeline file's lines without its leading ``//`` description comment."""
    text = (library_root() / "pipeline" / name).read_text(encoding="utf-8")
    lines = text.rstrip("\n").split("\n")
    while lines and lines[0].startswith("//"):
        lines.pop(0)
    return lines


@cache
def prelude() -> tuple[tuple[str, str | None], ...]:
    """(line, the uniform it declares or None for a precision statement) of the prelude."""
    return tuple((line, _uniform_of(line)) for line in _pipeline_lines("shadertoy_prelude.glsl"))


def _uniform_of(line: str) -> str | None:
    match = _UNIFORM_LINE.match(line)
    return match.group(1) if match else None


def needs_wrapper(text: str) -> bool:
    """True when ``text`` (one stage's source) defines ``mainImage`` and no ``main``."""
    if "mainImage" not in text:  # the common case, without a scan
        return False
    return detect(text).defines_main_image


def wrap(pre: Preprocessed) -> Preprocessed:
    """The fragment stage ``pre`` with Shadertoy's header, undeclared uniforms and ``main``."""
    lines = pre.text.split("\n")
    origins = list(pre.line_map)
    trailing = lines[-1] == "" and len(lines) == len(origins) + 1
    if trailing:
        lines.pop()
    version, profile = pre.version, pre.profile
    if version is None:
        lines.insert(0, SHADERTOY_VERSION)
        origins.insert(0, None)
        version, profile = 300, "es"
    es = profile == "es" or version == 100
    declared = declared_uniforms("\n".join(lines))
    added = [
        line
        for line, uniform in prelude()
        if (uniform is None and es) or (uniform is not None and uniform not in declared)
    ]
    insert_at = analyze("\n".join(lines)).insert_after + 1
    lines[insert_at:insert_at] = added
    origins[insert_at:insert_at] = [None] * len(added)
    # before GLSL 1.30 (and in ES 1.00) there are no `out` variables: write gl_FragColor
    old = version == 100 or (profile != "es" and version < 130)
    main = _pipeline_lines("shadertoy_main_100.glsl" if old else "shadertoy_main.glsl")
    lines += main
    origins += [None] * len(main)
    return Preprocessed(
        text="\n".join(lines) + "\n",
        line_map=origins,
        version=version,
        profile=profile,
        files=pre.files,
        paths=pre.paths,
        absent=pre.absent,
    )
