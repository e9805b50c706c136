"""Limits a shader must keep before it reaches the driver's compiler, which cannot stop.

Mesa's GLSL compiler (the front end of llvmpipe and of Mesa's GPU drivers) recurses once per
operator of an expression: one statement of about 12,000 chained terms overflows its stack
and kills the process with a segmentation fault. A source of many megabytes compiles for
minutes, and nothing can interrupt a compile. Both are refused here, with the place and the
way to raise the limit (environment variables, for shaders that really need more).
"""

from __future__ import annotations

import os
import re
from collections.abc import Callable

from shaderworks.errors import GLSLError, InputError
from shaderworks.glsl.preprocessor import active_code

MAX_SHADER_BYTES = 4 * 1024 * 1024
"""Largest stage source handed to the driver (``SHADERWORKS_MAX_SHADER_BYTES``)."""
MAX_EXPRESSION_OPERATORS = 8000
"""Most operators in one statement (``SHADERWORKS_MAX_EXPRESSION_OPERATORS``). Measured on
llvmpipe with an 8 MB stack: a chain of 10,000 terms ``+ p.x*k`` compiles, 15,000 crash."""

_STATEMENT_END = re.compile(r"[;{}]")
_OPERATOR = re.compile(r"&&|\|\||\^\^|<<|>>|[-+*/%<>&|^?,]")
# A statement shorter than this cannot hold MAX_EXPRESSION_OPERATORS operators anyway
# (each needs an operand), so only long ones are counted.
_SHORTEST_SUSPECT = 2 * MAX_EXPRESSION_OPERATORS


def _limit(name: str, default: int) -> int:
    """The whole number > 0 in environment variable ``name`` (unset or empty: ``default``).

    A value that is not one is refused: silently using the default would hide the typo.
    """
    raw = os.environ.get(name, "").strip()
    if not raw:
        return default
    try:
        value = int(raw.replace("_", ""))
    except ValueError:
        value = 0
    if value < 1:
        raise InputError(
            f"{name}={raw!r} is not a whole number above 0",
            place=name,
            hint=f"e.g. {name}={default * 2} (the default is {default}), or unset it",
        )
    return value


def check_compile_limits(
    text: str, name: str, origin: Callable[[int], tuple[str, int] | None]
) -> None:
    """Raise :class:`GLSLError` when ``text`` (one stage, as compiled) is past a limit.

    ``origin`` maps a 1-based line of ``text`` to the user's (file, line).
    """
    max_bytes = _limit("SHADERWORKS_MAX_SHADER_BYTES", MAX_SHADER_BYTES)
    size = len(text.encode("utf-8", "replace"))
    if size > max_bytes:
        raise GLSLError(
            f"the shader is {_amount(size)} after preprocessing, more than the "
            f"{_amount(max_bytes)} the driver is given (it would compile for minutes, "
            "and a compile cannot be interrupted)",
            place=name,
            hint="move data into textures or uniform buffers, or raise the limit with "
            "SHADERWORKS_MAX_SHADER_BYTES",
        )
    max_operators = _limit("SHADERWORKS_MAX_EXPRESSION_OPERATORS", MAX_EXPRESSION_OPERATORS)
    shortest = min(_SHORTEST_SUSPECT, 2 * max_operators)
    code = active_code(text)
    start = 0
    for end_match in [*_STATEMENT_END.finditer(code), None]:
        end = end_match.start() if end_match else len(code)
        if end - start >= shortest:
            operators = len(_OPERATOR.findall(code, start, end))
            if operators > max_operators:
                line = code.count("\n", 0, start) + 1 + _leading_newlines(code, start, end)
                where = origin(line)
                raise GLSLError(
                    f"one statement holds {operators} operators, more than the "
                    f"{max_operators} let through to the driver: Mesa's compiler recurses "
                    "once per operator, and past about 12,000 chained terms its stack "
                    "overflows and the process crashes",
                    place=f"{where[0]}:{where[1]}" if where else name,
                    hint="split the expression into several statements (sum = a; sum += b; "
                    "...) or a loop, or raise the limit with "
                    "SHADERWORKS_MAX_EXPRESSION_OPERATORS",
                )
        start = end + 1


def _amount(nbytes: int) -> str:
    return f"{nbytes / 1e6:.1f} MB" if nbytes >= 100_000 else f"{nbytes:,} bytes"


def _leading_newlines(code: str, start: int, end: int) -> int:
    """Lines between a statement's start and its first non-blank character."""
    stripped = len(code[start:end]) - len(code[start:end].lstrip())
    return code.count("\n", start, start + stripped)
