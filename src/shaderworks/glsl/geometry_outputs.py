"""Count a geometry shader's output components per vertex (no GL context needed).

GL limits ``max_vertices x components`` (GL_MAX_GEOMETRY_TOTAL_OUTPUT_COMPONENTS, 1024 on
llvmpipe). llvmpipe does not enforce it, so a shader that runs here can fail to link on a
GPU; the program builder checks the budget with this count.
"""

from __future__ import annotations

import re

from shaderworks.glsl.preprocessor import active_code

_OUT_BLOCK = re.compile(r"\bout\s+\w+\s*\{([^}]*)\}\s*\w*\s*(?:\[[^\]]*\])?\s*;")
_OUT = re.compile(
    r"\bout\s+(?:(?:flat|smooth|noperspective|invariant|highp|mediump|lowp)\s+)*"
    r"(\w+)\s+\w+\s*(?:\[\s*(\d+)\s*\])?\s*;"
)
_MEMBER = re.compile(r"(\w+)\s+\w+\s*(?:\[\s*(\d+)\s*\])?\s*;")
_BUILTIN_OUTPUTS = {"gl_PointSize": 1, "gl_Layer": 1, "gl_ViewportIndex": 1, "gl_PrimitiveID": 1}
_COMPONENTS = {"float": 1, "int": 1, "uint": 1, "bool": 1, "double": 2}
_COMPONENTS.update({"mat2": 4, "mat3": 9, "mat4": 16})
_COMPONENTS.update({f"{p}vec{n}": n for p in ("", "i", "u", "b") for n in (2, 3, 4)})


def geometry_output_components(text: str) -> int:
    """Output components per vertex: gl_Position (4), every user ``out`` (block members one
    by one, arrays times their length) and the built-in outputs the shader assigns, in active
    code only (not in comments or inactive ``#if`` blocks)."""
    code = active_code(text)
    components = 4
    for block in _OUT_BLOCK.finditer(code):
        for kind, size in _MEMBER.findall(block[1]):
            components += _COMPONENTS.get(kind, 4) * int(size or 1)
    code = _OUT_BLOCK.sub(" ", code)
    code = re.sub(r"layout\s*\([^)]*\)\s*out\s*;", " ", code)
    for kind, size in _OUT.findall(code):
        components += _COMPONENTS.get(kind, 4) * int(size or 1)
    for name, count in _BUILTIN_OUTPUTS.items():
        if re.search(rf"\b{name}\s*=[^=]", code):
            components += count
    clip = re.search(r"\bgl_ClipDistance\s*\[\s*(\d+)\s*\]\s*=", code)
    if clip:
        components += int(clip[1]) + 1
    return components
