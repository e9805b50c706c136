"""Find the uniforms a GLSL source declares in active code (no GL context needed).

The driver only reports *active* uniforms; this scanner also knows the declared-but-unused
ones, so setting such a uniform is a warning, while setting one nobody declared is an error.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from shaderworks.glsl.preprocessor import active_code

_COMMENTS = re.compile(r"//[^\n]*|/\*.*?\*/", re.S)
_UNIFORM = re.compile(
    r"\buniform\s+(?:(?:lowp|mediump|highp|layout\s*\([^)]*\))\s+)*(\w+)\s+([^;{]+);"
)
_NAME = re.compile(r"^\s*(\w+)\s*(?:\[\s*(\w*)\s*\])?")


@dataclass(frozen=True)
class UniformDeclaration:
    name: str
    glsl_type: str
    array_length: int | None  # None: not an array


def strip_comments(text: str) -> str:
    """Remove comments, keeping newlines so positions stay countable."""
    return _COMMENTS.sub(lambda m: "\n" * m.group(0).count("\n"), text)


def declared_uniforms(text: str) -> dict[str, UniformDeclaration]:
    """Uniforms declared at global scope, by name (``uniform vec3 a, b[4];`` gives two).

    Comments and code in inactive ``#if`` blocks declare nothing.
    """
    found: dict[str, UniformDeclaration] = {}
    for match in _UNIFORM.finditer(active_code(text)):
        glsl_type = match.group(1)
        for part in match.group(2).split(","):
            name_match = _NAME.match(part)
            if not name_match:
                continue
            name, size = name_match.group(1), name_match.group(2)
            length = int(size) if size and size.isdigit() else (None if size is None else 0)
            found[name] = UniformDeclaration(name, glsl_type, length)
    return found
