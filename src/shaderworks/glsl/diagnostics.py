"""Driver log parsing and compiler-style error reports.

Drivers print compile logs in a few formats; we parse them into :class:`Diagnostic` records,
map the line numbers back to the user's files through the preprocessor's line map, and render
them like a compiler would: ``file:line:col: error: message``, the line, a caret.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

from shaderworks.errors import GLSLError

# Mesa:        0:12(5): error: syntax error
# Mesa (cpp):  0:12(1): preprocessor error: #error stop
# Nvidia:      0(12) : error C0000: syntax error
# ATI/Intel:   ERROR: 0:12: syntax error
_PATTERNS = (
    re.compile(
        r"^\s*(?P<src>\d+):(?P<line>\d+)\((?P<col>\d+)\):\s*(?:preprocessor\s+)?"
        r"(?P<sev>error|warning)[^:]*:\s*(?P<msg>.*)$"
    ),
    re.compile(
        r"^\s*(?P<src>\d+)\((?P<line>\d+)\)\s*:\s*(?P<sev>error|warning)\s*\w*:\s*(?P<msg>.*)$"
    ),
    re.compile(r"^\s*(?P<sev>ERROR|WARNING):\s*(?P<src>\d+):(?P<line>\d+):\s*(?P<msg>.*)$"),
)


@dataclass
class Diagnostic:
    """One message from the driver, with the place in the user's sources when known."""

    severity: str
    message: str
    line: int | None = None  # line in the text the driver compiled (1-based)
    column: int | None = None
    file: str | None = None  # user's file after mapping
    file_line: int | None = None
    source: int = 0  # the source string number the driver gave (``#line L S`` sets it)


def parse_log(log: str) -> list[Diagnostic]:
    """Parse a driver info log into diagnostics; unrecognised lines become plain messages."""
    found: list[Diagnostic] = []
    for raw in log.splitlines():
        if not raw.strip():
            continue
        for pattern in _PATTERNS:
            match = pattern.match(raw)
            if match:
                col = match.groupdict().get("col")
                found.append(
                    Diagnostic(
                        severity=match.group("sev").lower(),
                        message=match.group("msg").strip(),
                        line=int(match.group("line")),
                        column=int(col) if col else None,
                        source=int(match.group("src")),
                    )
                )
                break
        else:
            found.append(Diagnostic(severity="error", message=raw.strip()))
    return found


def _read_user_line(file: str, line: int, sources: dict[str, str]) -> str | None:
    text = sources.get(file)
    if text is None:
        path = Path(file)
        if path.is_file():
            text = path.read_text(encoding="utf-8", errors="replace")
        else:
            from shaderworks.glsl.source import library_root

            if file.startswith("<shaderworks/"):
                lib = library_root() / file[len("<shaderworks/") : -1]
                text = lib.read_text(encoding="utf-8") if lib.is_file() else None
    if text is None:
        return None
    lines = text.splitlines()
    return lines[line - 1] if 1 <= line <= len(lines) else None


def format_diagnostics(
    stage: str,
    diagnostics: Sequence[Diagnostic],
    *,
    sources: dict[str, str] | None = None,
) -> str:
    """Render diagnostics as ``file:line:col: error: message`` with the line and a caret."""
    out: list[str] = []
    for diag in diagnostics:
        if diag.file is not None and diag.file_line is not None:
            col = f":{diag.column}" if diag.column else ""
            out.append(f"{diag.file}:{diag.file_line}{col}: {stage} shader {diag.severity}: ")
            out[-1] += diag.message
            code = _read_user_line(diag.file, diag.file_line, sources or {})
            if code is not None:
                out.append(f"    {code.rstrip()}")
                if diag.column:
                    # Mesa counts columns from 1, tabs as one character.
                    pad = "".join("\t" if ch == "\t" else " " for ch in code[: diag.column - 1])
                    out.append(f"    {pad}^")
        else:
            out.append(f"{stage} shader {diag.severity}: {diag.message}")
    return "\n".join(out)


def map_diagnostics(
    diagnostics: list[Diagnostic], origin: Callable[[int], tuple[str, int] | None]
) -> list[Diagnostic]:
    """Fill in ``file``/``file_line`` from a function mapping compiled line -> user place."""
    for diag in diagnostics:
        if diag.line is not None:
            place = origin(diag.line)
            if place is not None:
                diag.file, diag.file_line = place
    return diagnostics


_LINE_DIRECTIVE = re.compile(r"^[ \t]*#[ \t]*line[ \t]+(\d+)(?:[ \t]+(\d+))?[ \t]*$")
_VERSION = re.compile(r"^[ \t]*#[ \t]*version[ \t]+(\d+)", re.MULTILINE)


def reported_lines(text: str) -> Callable[[int, int], int | None]:
    """A function (source number, line the driver reported) -> line of ``text`` (1-based).

    The driver numbers lines as ``#line`` directives in the compiled text say: a shader's
    own ``#line 100`` makes the next line 100 (GLSL 3.30 and later, GLSL ES) or 101 (GLSL
    1.10 to 1.50). Undoing that lets the line map find the user's file and line again.
    """
    from shaderworks.glsl.preprocessor import mask

    version_match = _VERSION.search(text)
    version = int(version_match.group(1)) if version_match else 110
    # Mesa numbers GLSL ES (100 and 3x0 es) like desktop 3.30: "#line N" makes the next line N
    if version == 100 or re.search(r"#\s*version\s+\d+\s+es\b", text[:4096]):
        version = 330
    table: dict[tuple[int, int], int] = {}
    source, current, renumbered = 0, 1, False
    for index, code in enumerate(mask(text).splitlines(), start=1):
        table.setdefault((source, current), index)
        directive = _LINE_DIRECTIVE.match(code)
        if directive:
            renumbered = True
            current = int(directive.group(1)) + (0 if version >= 330 else 1)
            if directive.group(2) is not None:
                source = int(directive.group(2))
        else:
            current += 1
    if not renumbered:
        return lambda _source, line: line  # the driver's lines are the text's own
    return lambda source_, line: table.get((source_, line))


def map_reported(
    diagnostics: list[Diagnostic],
    text: str,
    origin: Callable[[int], tuple[str, int] | None],
) -> list[Diagnostic]:
    """:func:`map_diagnostics` for a log about ``text``: undo ``#line`` renumbering first."""
    lines = reported_lines(text)
    for diag in diagnostics:
        if diag.line is not None:
            compiled = lines(diag.source, diag.line)
            place = origin(compiled) if compiled is not None else None
            if place is not None:
                diag.file, diag.file_line = place
    return diagnostics


class ShaderCompileError(GLSLError):
    """A stage failed to compile or the program failed to link; carries the diagnostics."""

    def __init__(
        self, stage: str, diagnostics: list[Diagnostic], report: str, hint: str | None = None
    ) -> None:
        self.stage = stage
        self.diagnostics = diagnostics
        super().__init__(report, place=None, hint=hint)
