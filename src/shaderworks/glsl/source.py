"""GLSL source handling without a GL context: includes, defines, stage sections, line map.

The output of :func:`preprocess` is one flat source text plus a *line map*: for every output
line, the user's file and 1-based line it came from (``None`` for lines we injected). The
driver's messages are mapped back through it, so errors point at the user's own files, also
inside included files.
"""

from __future__ import annotations

import os
import re
import stat as stat_mode
from collections import OrderedDict
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

from shaderworks.errors import GLSLError, InputError
from shaderworks.filekinds import not_regular, recently_modified
from shaderworks.glsl.preprocessor import (
    Conditions,
    Macro,
    analyze,
    define_macro,
    extension_names,
    make_test,
    neutralise_includes,
    object_macro,
    predefined_macros,
    version_of,
)
from shaderworks.glsl.tokens import COMMENT, Directive, Scanned, scan
from shaderworks.vocabulary import STAGE_MACROS, STAGES, StageName

Stage = StageName  # the vocabulary's stage names
STAGE_DEFINES: Mapping[str, str] = STAGE_MACROS  # stage -> the macro defined while compiling it

_LIBRARY_PREFIX = "shaderworks/"

LineOrigin = tuple[str, int] | None


def library_root() -> Path:
    """The folder of the built-in GLSL library (package data ``shaderworks/shaders``)."""
    return Path(str(resources.files("shaderworks") / "shaders"))


@dataclass
class ShaderSource:
    """A shader given by the user: its text and the name errors should show."""

    text: str
    name: str
    path: Path | None = None

    @property
    def folder(self) -> Path:
        return self.path.parent if self.path else Path.cwd()


def looks_like_path(value: str) -> bool:
    """True when a shader argument names a file rather than holding GLSL text.

    GLSL text has statements or a body; a single line with neither is meant as a path
    (so a mistyped path reports "not found" instead of a syntax error).
    """
    return not ("\n" in value or ";" in value or "{" in value)


# path -> ((st_mtime_ns, st_size), source): the most recently read shader files
_FILE_CACHE: OrderedDict[str, tuple[tuple[int, int], ShaderSource]] = OrderedDict()
_FILE_CACHE_MAX = 256

MAX_SHADER_FILE_BYTES = 16 * 1024 * 1024
"""Largest shader file read (``SHADERWORKS_MAX_SHADER_FILE_BYTES`` raises it): a bigger file
is not a hand-written shader, and reading it whole would cost memory for nothing."""
MAX_SHADER_FILE_ENV = "SHADERWORKS_MAX_SHADER_FILE_BYTES"


def _max_file_bytes() -> int:
    raw = os.environ.get(MAX_SHADER_FILE_ENV, "").strip().replace("_", "")
    try:
        return max(1, int(raw)) if raw else MAX_SHADER_FILE_BYTES
    except ValueError:
        raise InputError(
            f"{MAX_SHADER_FILE_ENV}={raw!r} is not a number of bytes",
            place=MAX_SHADER_FILE_ENV,
            hint=f"e.g. {MAX_SHADER_FILE_ENV}={4 * MAX_SHADER_FILE_BYTES}",
        ) from None


def _read_shader_file(path: Path, label: str, size: int) -> str:
    """The text of a regular file, checked: not too large, UTF-8, no NUL bytes, not empty."""
    limit = _max_file_bytes()
    if size > limit:
        raise InputError(
            f"{label} file {path} is {size:,} bytes, more than the {limit:,} a shader file "
            "may have",
            hint=f"a shader is text of at most a few hundred KB; if this one really is "
            f"larger, raise the limit with {MAX_SHADER_FILE_ENV}",
        )
    try:
        with path.open("rb") as file:
            data = file.read(limit + 1)  # never more than the limit, whatever stat said
    except OSError as exc:
        raise InputError(f"cannot read {label} file {path}: {exc.strerror or exc}") from exc
    if len(data) > limit:
        raise InputError(
            f"{label} file {path} is more than the {limit:,} bytes a shader file may have",
            hint=f"raise the limit with {MAX_SHADER_FILE_ENV} if it really is a shader",
        )
    nul = data.find(b"\0")
    if nul >= 0:
        raise InputError(
            f"{label} file {path} is a binary file, not GLSL text (a NUL byte at offset {nul})",
            hint="give the shader's source file (.vert, .frag, .glsl), not a compiled or "
            "other binary file",
        )
    try:
        text = data.decode("utf-8-sig")  # -sig: tolerate a BOM from Windows editors
    except UnicodeDecodeError as exc:
        raise InputError(
            f"{label} file {path} is not UTF-8 text ({exc.reason} at byte {exc.start})",
            hint="save the file as UTF-8 (GLSL itself is ASCII; only comments may hold "
            "other characters)",
        ) from None
    if not text.strip():
        raise InputError(
            f"{label} file {path} is empty" + (" (only white space)" if text else ""),
            hint="write the shader's source in it (a main() function), or leave the option out",
        )
    return text


def load_source(value: str | os.PathLike[str], *, label: str = "shader") -> ShaderSource:
    """Accept a path or GLSL source text; read files, name inline text ``<label>``.

    Files are re-read only when their modification time or size changes (and always
    while they were modified in the last seconds, when a timestamp may not show an edit).
    """
    if isinstance(value, str) and value.startswith("<shaderworks/") and value.endswith(">"):
        library = library_root()
        resolved = (library / value[len("<shaderworks/") : -1]).resolve()
        if not _within(resolved, [library.resolve()]) or not resolved.is_file():
            raise InputError(f"no library shader {value}", hint=f"library files are in {library}")
        source = load_source(resolved, label=label)
        return ShaderSource(text=source.text, name=value, path=source.path)
    if isinstance(value, str) and not value.strip():
        raise _empty_argument(label)
    if isinstance(value, os.PathLike) or (isinstance(value, str) and looks_like_path(value)):
        path = Path(value)
        key = os.path.abspath(path)  # a relative name means another file after a chdir
        hit = None
        try:
            stat = os.stat(key)
            hit = _FILE_CACHE.get(key)
            fresh = recently_modified(stat.st_mtime_ns)
            if hit is not None and hit[0] == (stat.st_mtime_ns, stat.st_size) and not fresh:
                _FILE_CACHE.move_to_end(key)
                return hit[1]
        except OSError:
            stat = None
        if stat is not None and stat_mode.S_ISDIR(stat.st_mode):
            raise InputError(f"{label} {path} is a folder", hint="give the shader file inside it")
        if stat is None:
            raise InputError(
                f"{label} file not found: {path}",
                hint="check the path; a shader argument is a file path or GLSL source text",
            )
        kind = not_regular(stat.st_mode)
        if kind is not None:
            # reading a FIFO blocks until someone writes, /dev/zero never ends: never read
            raise InputError(
                f"{label} file {path} is {kind}, not a regular file",
                hint="give a shader file on disk",
            )
        text = _read_shader_file(path, label, stat.st_size)
        source = ShaderSource(text=text, name=str(path), path=path.resolve())
        if hit is not None and hit[1].text == text:
            source = hit[1]  # unchanged: the same object keeps later cache keys cheap
        _FILE_CACHE[key] = ((stat.st_mtime_ns, stat.st_size), source)
        _FILE_CACHE.move_to_end(key)
        while len(_FILE_CACHE) > _FILE_CACHE_MAX:
            _FILE_CACHE.popitem(last=False)
        return source
    if not isinstance(value, str):
        raise InputError(f"{label} must be a path or GLSL text, got {type(value).__name__}")
    return ShaderSource(text=value, name=f"<{label}>")


def _empty_argument(label: str) -> InputError:
    return InputError(
        f"the {label} is an empty string",
        hint="give a shader file's path or GLSL source text, or leave the argument out",
    )


@dataclass
class Preprocessed:
    """Flat GLSL text with a line map back to the user's files."""

    text: str
    line_map: list[LineOrigin]
    version: int | None = None
    profile: str | None = None
    files: list[str] = field(default_factory=list)
    paths: list[Path] = field(default_factory=list)  # resolved paths of the included files
    # places looked in for an include and found empty, before the file that was used
    absent: list[Path] = field(default_factory=list)

    def origin(self, line: int) -> LineOrigin:
        """The (file, line) of 1-based output line ``line``, or None if injected or unknown."""
        if 1 <= line <= len(self.line_map):
            return self.line_map[line - 1]
        return None


def stages_in(
    text: str, *, defines: Mapping[str, object] | None = None, name: str = "<shader>"
) -> set[Stage]:
    """Stages that a multi-stage file provides behind ``#ifdef VERTEX_SHADER`` and friends.

    A stage is provided when, with its macro defined (and the other stage macros not), a
    condition that names the macro is evaluated in active code and holds: ``#ifdef
    VERTEX_SHADER``, ``#if defined(FRAGMENT_SHADER) || X``, ``#elif defined(...)``. Comments,
    inactive blocks (``#if 0``) and conditions that fail (``#ifndef FRAGMENT_SHADER`` for the
    fragment stage) provide nothing. Includes are not followed.
    """
    found: set[Stage] = set()
    for stage in STAGES:
        define = STAGE_DEFINES[stage]
        analysis = analyze(text, defines={**(defines or {}), define: ""}, name=name)
        if define in analysis.taken:
            found.add(stage)
    return found


def _within(path: Path, roots: list[Path]) -> bool:
    return any(path == root or root in path.parents for root in roots)


#: How deep ``#include`` may nest (a chain of files each including the next).
MAX_INCLUDE_DEPTH = 64

_INCLUDE_TARGET = re.compile(r'\s*(?:"([^"\n]+)"|<([^>\n]+)>)\s*;?\s*')
_COMMENT_INCLUDE = re.compile(r"#(\s*)include")
# An #include skipped in inactive code: harmless where the driver agrees that the block is
# inactive, a clear message where it does not (a macro we could not know).
_SKIPPED_INCLUDE = (
    "#error include of {target} skipped: shaderworks evaluated this block as inactive "
    "(declare the macro with -D or #define)"
)


@dataclass
class _Frame:
    """One file being expanded: where its reading stands and the edits to its lines."""

    name: str
    path: Path | None
    scanned: Scanned
    total: int  # lines it contributes (a final newline adds none)
    conditions: Conditions = field(default_factory=Conditions)
    index: int = 0  # next item of scanned.items
    emitted: int = 0  # lines already written out
    edits: list[tuple[int, int, str]] = field(default_factory=list)


def _short(name: str) -> str:
    """A file's name for a chain in a message: library names whole, paths by file name."""
    return name if name.startswith("<") else Path(name).name


def _line_count(text: str) -> int:
    if not text:
        return 0
    return text.count("\n") + (0 if text.endswith("\n") else 1)


class _Expander:
    """Splices includes into one text, file by file with an explicit stack (no recursion),
    evaluating conditionals with one macro table shared by all files in reading order."""

    def __init__(
        self,
        project_root: Path | None,
        main: ShaderSource,
        macros: dict[str, Macro],
        include_dirs: Sequence[Path] = (),
    ) -> None:
        self.library = library_root().resolve()
        # A project confines its includes to its folder (it travels, and the studio serves
        # it); a loose shader file reaches like a C compiler's does: relative to the
        # including file, then the -I folders (lygia's examples include "../lygia/...").
        self.confined = project_root is not None
        self.project_root = (project_root or main.folder).resolve()
        self.include_dirs = [Path(d).resolve() for d in include_dirs]
        self.seen: set[Path] = set()
        self.files: list[str] = [main.name]
        self.paths: list[Path] = []
        self.absent: list[Path] = []
        self.lines: list[str] = []
        self.origins: list[LineOrigin] = []
        self.macros = macros

    def resolve(self, target: str, angle: bool, including: Path | None, place: str) -> Path:
        candidates: list[Path] = []
        if angle or target.startswith(_LIBRARY_PREFIX):
            rel = target[len(_LIBRARY_PREFIX) :] if target.startswith(_LIBRARY_PREFIX) else target
            candidates.append(self.library / rel)
        else:
            if including is not None:
                candidates.append(including.parent / target)
            candidates += [folder / target for folder in self.include_dirs]
            candidates.append(self.project_root / target)
            candidates.append(self.library / target)
        misnamed: tuple[Path, str] | None = None  # a candidate that exists but is no file
        roots = [self.project_root, self.library, *self.include_dirs]
        for candidate in dict.fromkeys(candidates):
            resolved = candidate.resolve()
            if self.confined and not _within(resolved, roots):
                raise GLSLError(
                    f'#include "{target}" leaves the project and library folders',
                    place=place,
                    hint=f"keep included files inside {self.project_root}",
                )
            if resolved.is_file():
                return resolved
            # a file created here later would win: the result depends on its absence too
            self.absent.append(resolved)
            try:
                kind = not_regular(os.stat(resolved).st_mode)
            except OSError:
                kind = None
            if kind is not None and misnamed is None:
                misnamed = (resolved, kind)
        if misnamed is not None:  # it exists: "cannot find" would send the user looking
            raise GLSLError(
                f'#include "{target}" names {misnamed[0]}, which is {misnamed[1]}, not a file',
                place=place,
                hint="include the GLSL files in it one by one, by name",
            )
        looked = ", ".join(str(c) for c in candidates)
        raise GLSLError(
            f"cannot find included file {target!r}",
            place=place,
            hint=f"looked in: {looked}; add the folder that holds it with -I DIR "
            "(include_dirs=); built-in files are included as <shaderworks/...>",
        )

    def frame(self, text: str, name: str, path: Path | None) -> _Frame:
        text = text.replace("\r\n", "\n").replace("\r", "\n")
        scanned = scan(text)
        for extension in extension_names(scanned):
            self.macros.setdefault(extension, object_macro(1))
        frame = _Frame(name, path, scanned, _line_count(text))
        # A `#include` in a comment is never resolved, and must not reach moderngl's own
        # include step either: break the word, keep the comment.
        for start, end in scanned.comments:
            for m in _COMMENT_INCLUDE.finditer(text, start, end):
                frame.edits.append((m.end(1), m.end(1), "_"))
        return frame

    def emit(self, frame: _Frame, upto: int) -> None:
        """Write out ``frame``'s lines before 0-based line ``upto``, edits applied."""
        upto = min(upto, frame.total)
        if upto <= frame.emitted:
            return
        starts = frame.scanned.line_starts
        text = frame.scanned.text
        begin = starts[frame.emitted]
        stop = starts[upto] - 1 if upto < len(starts) else len(text)
        if upto == frame.total and text.endswith("\n"):
            stop = len(text) - 1
        now = sorted(e for e in frame.edits if e[0] < stop + 1)
        frame.edits = [e for e in frame.edits if e[0] >= stop + 1]
        pieces = []
        at = begin
        for start, end, replacement in now:
            pieces += [text[at:start], replacement]
            at = end
        pieces.append(text[at:stop])
        lines = "".join(pieces).split("\n")
        self.lines += lines
        self.origins += [(frame.name, n + 1) for n in range(frame.emitted, upto)]
        frame.emitted = upto

    def expand(self, main: ShaderSource) -> None:
        frames = [self.frame(main.text, main.name, main.path)]

        def place_of(directive: Directive) -> str:
            return f"{frames[-1].name}:{directive.line + 1}"

        test = make_test(self.macros, place_of)
        while frames:
            frame = frames[-1]
            items = frame.scanned.items
            if frame.index >= len(items):
                if frame.conditions.stack:
                    raise GLSLError(
                        "#if without #endif",
                        place=f"{frame.name}:{frame.conditions.stack[-1].line + 1}",
                        hint="close every #if/#ifdef/#ifndef with #endif in the same file",
                    )
                self.emit(frame, frame.total)
                frames.pop()
                continue
            item = items[frame.index]
            frame.index += 1
            if isinstance(item, int):
                continue
            directive = item
            place = place_of(directive)
            if directive.is_conditional:
                frame.conditions.handle(directive, test, place)
                continue
            if not frame.conditions.active:
                if directive.name == "include":
                    target = re.sub(r"[^\w./<>-]", "", self.rest(frame, directive)) or "a file"
                    skipped = _SKIPPED_INCLUDE.format(target=target)
                    frame.edits.append((directive.start, directive.end, skipped))
                continue
            if directive.name in ("define", "undef"):
                define_macro(directive, self.macros, place)
            elif directive.name == "version" and len(frames) > 1:
                # An included file's own #version would be illegal mid-source.
                frame.edits.append((directive.start, directive.end, ""))
            elif directive.name == "include":
                self.include(frames, directive, place)

    @staticmethod
    def rest(frame: _Frame, directive: Directive) -> str:
        """The directive's text after its name, comments blanked."""
        text = frame.scanned.text[directive.name_start : directive.end]
        body = text[len(directive.name) :]
        return re.sub(COMMENT, " ", body, flags=re.S)

    def include(self, frames: list[_Frame], directive: Directive, place: str) -> None:
        frame = frames[-1]
        match = _INCLUDE_TARGET.fullmatch(self.rest(frame, directive))
        if match is None:
            raise GLSLError(
                "malformed #include",
                place=place,
                hint='write #include "file.glsl" or #include <shaderworks/folder/file.glsl>',
            )
        target = match.group(1) or match.group(2)
        resolved = self.resolve(target, match.group(2) is not None, frame.path, place)
        chain = [f.path for f in frames if f.path is not None]
        if resolved in chain:
            names = " -> ".join(p.name for p in [*chain[chain.index(resolved) :], resolved])
            raise GLSLError(
                f"circular #include of {target!r} ({names})",
                place=place,
                hint="remove one of the includes; each file is included once anyway",
            )
        # The directive's line stays (blank) so numbering is unchanged.
        frame.edits.append((directive.start, directive.end, ""))
        if resolved in self.seen:
            return  # each file once
        display = self.display_name(resolved)
        if len(frames) >= MAX_INCLUDE_DEPTH:
            chain_names = [_short(f.name) for f in frames] + [_short(display)]
            shown = (
                chain_names
                if len(chain_names) <= 8
                else [*chain_names[:3], "...", *chain_names[-3:]]
            )
            raise GLSLError(
                f"#include nests deeper than {MAX_INCLUDE_DEPTH} files "
                f"({len(chain_names)} files: {' -> '.join(shown)})",
                place=place,
                hint="include the shared files from one place instead of chaining them",
            )
        self.seen.add(resolved)
        self.files.append(display)
        self.paths.append(resolved)
        size = resolved.stat().st_size
        if size > _max_file_bytes():
            raise GLSLError(
                f"included file {display} is {size:,} bytes, more than the "
                f"{_max_file_bytes():,} a shader file may have",
                place=place,
                hint=f"raise the limit with {MAX_SHADER_FILE_ENV}",
            )
        try:
            included = resolved.read_text(encoding="utf-8")
        except UnicodeDecodeError as exc:
            raise GLSLError(
                f"included file {display} is not UTF-8 text ({exc.reason} at byte {exc.start})",
                place=place,
                hint="save the file as UTF-8",
            ) from None
        self.emit(frame, directive.end_line + 1)
        frames.append(self.frame(included, display, resolved))

    def display_name(self, path: Path) -> str:
        if _within(path, [self.library]):
            return "<shaderworks/" + path.relative_to(self.library).as_posix() + ">"
        try:
            return str(path.relative_to(Path.cwd()))
        except ValueError:
            return str(path)


def define_text(value: object) -> str:
    """A define's value as GLSL text: booleans as 1/0 (``#if NAME`` must work), None as ""."""
    if value is None:
        return ""
    if isinstance(value, bool):
        return str(int(value))
    return str(value)


def _define_lines(defines: Mapping[str, object]) -> list[str]:
    lines = []
    for key, value in defines.items():
        if not re.fullmatch(r"[A-Za-z_]\w*", key):
            raise InputError(
                f"invalid define name {key!r}", hint="use -D NAME=VALUE with a C identifier"
            )
        text = define_text(value)
        lines.append(f"#define {key} {text}" if text else f"#define {key}")
    return lines


def check_include_dirs(value: object) -> tuple[Path, ...]:
    """``include_dirs`` (``-I``) as folders: one path or a list of them, each a folder."""
    if isinstance(value, (str, os.PathLike)):
        value = [value]  # one folder given bare: not its characters one by one
    if not isinstance(value, (list, tuple)):
        raise InputError(
            f"include_dirs: expected a list of folders, got {type(value).__name__}",
            hint='write include_dirs=["lib"]',
        )
    folders = []
    for item in value:
        if not isinstance(item, (str, os.PathLike)):
            raise InputError(f"include_dirs: expected folder paths, got {item!r}")
        folder = Path(item)
        if not folder.is_dir():
            raise InputError(
                f"include folder {str(folder)!r} is not a folder",
                hint="give an existing folder (-I DIR) that holds the included files",
            )
        folders.append(folder)
    return tuple(folders)


def preprocess(
    source: ShaderSource,
    *,
    stage: Stage | None = None,
    defines: Mapping[str, object] | None = None,
    project_root: Path | None = None,
    extensions: Iterable[str] = (),
    include_dirs: Sequence[Path] = (),
) -> Preprocessed:
    """Resolve the includes of active code; inject the stage define and ``-D`` defines.

    Conditionals are evaluated (see :mod:`shaderworks.glsl.preprocessor`) but kept in the
    text: the driver evaluates them again, the same way. ``extensions`` names extensions the
    driver supports (their macros are defined). The injected lines go after ``#version`` and
    the header's ``#extension`` lines. No ``#include`` is left in the text, not even in a
    comment or an inactive block, for moderngl would try to resolve it.

    A quoted ``#include`` is looked up beside the including file, then in ``include_dirs``
    (``-I``), then in ``project_root`` (default: the main file's folder), then in the
    library. With a ``project_root``, no include may leave it (or the library, or an
    ``include_dirs`` folder); a loose file's includes may reach anywhere.
    """
    injected = []
    if stage is not None:
        injected.append(f"#define {STAGE_DEFINES[stage]}")
    injected += _define_lines(defines or {})
    known: dict[str, object] = dict(defines or {})
    if stage is not None:
        known[STAGE_DEFINES[stage]] = ""

    head = scan(source.text.replace("\r\n", "\n").replace("\r", "\n"))
    version, profile, _ = version_of(head)
    macros = predefined_macros(version, profile, extensions)
    macros.update((key, object_macro(value)) for key, value in known.items())
    expander = _Expander(project_root, source, macros, include_dirs)
    if source.path is not None:
        expander.seen.add(source.path)
    expander.expand(source)
    lines, origins = expander.lines, expander.origins

    flat = "\n".join(lines)
    analysis = analyze(flat, defines=known, extensions=extensions, avoid=set(known))
    insert_at = analysis.insert_after + 1
    lines = lines[:insert_at] + injected + lines[insert_at:]
    origins = origins[:insert_at] + [None] * len(injected) + origins[insert_at:]
    return Preprocessed(
        text=neutralise_includes("\n".join(lines) + "\n"),
        line_map=origins,
        version=analysis.version,
        profile=analysis.profile,
        files=expander.files,
        paths=expander.paths,
        absent=expander.absent,
    )
