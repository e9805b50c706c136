"""A GLSL tokenizer with line numbers, and the line structure the preprocessor needs.

Two levels, both linear in the text:

* :func:`tokenize` splits text into fine tokens (identifiers, numbers, punctuators,
  comments) for directive lines and ``#if`` expressions;
* :func:`scan` walks a whole file once with coarse tokens and returns its *items* in order:
  every preprocessor directive (a ``#`` that starts a line outside comments, up to the
  newline that ends it, block comments and ``\\``-continuations included) and every line
  that holds code, plus the comment spans. Comments are never searched for directives.

GLSL has no string literals, so ``//`` and ``/*`` always open comments.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import NamedTuple

#: One comment, exactly as both levels of the tokenizer see it (an unclosed ``/*`` runs to
#: the end of the text, as in a compiler).
COMMENT = r"//[^\n]*|/\*.*?(?:\*/|\Z)"

_FINE = re.compile(
    rf"(?P<comment>{COMMENT})"
    r"|(?P<newline>\n)"
    r"|(?P<space>(?:[ \t\r\f\v]|\\\r?\n)+)"
    r"|(?P<ident>[A-Za-z_]\w*)"
    r"|(?P<number>(?:\d|\.\d)(?:[eE][+-]|[\w.])*)"
    r"|(?P<punct><<=|>>=|\+\+|--|<<|>>|<=|>=|==|!=|&&|\|\||\^\^|##|[-+*/%&|^]="
    r"|[-+*/%<>=!&|^~?:;,.(){}\[\]#])"
    r"|(?P<other>.)",
    re.S,
)

# Coarse tokens for whole files: a run of code (blanks inside it included) is one match.
_COARSE = re.compile(
    rf"(?P<comment>{COMMENT})"
    r"|(?P<newline>\n)"
    r"|(?P<space>(?:[ \t\r\f\v]|\\\r?\n)+)"
    r"|(?P<hash>\#)"
    r"|(?P<code>[^\n/#\\]+|[/\\])",
    re.S,
)


_NAME = re.compile(r"[ \t]*([A-Za-z_]\w*)")


class Token(NamedTuple):
    """One token: kind (``ident``, ``number``, ``punct``, ``comment``, ``other``), its text,
    its offset in the text it came from, and its 0-based line there."""

    kind: str
    text: str
    start: int
    line: int


def tokenize(text: str, *, offset: int = 0, line: int = 0) -> list[Token]:
    """Fine tokens of ``text`` without whitespace and newlines (comments kept).

    ``offset`` and ``line`` say where ``text`` starts in a larger text.
    """
    tokens: list[Token] = []
    for m in _FINE.finditer(text):
        kind = m.lastgroup or "other"
        value = m.group()
        if kind not in ("space", "newline"):
            tokens.append(Token(kind, value, offset + m.start(), line))
        line += value.count("\n") if kind in ("space", "comment") else kind == "newline"
    return tokens


def code_tokens(text: str, *, offset: int = 0, line: int = 0) -> list[Token]:
    """Fine tokens of ``text`` without comments."""
    return [t for t in tokenize(text, offset=offset, line=line) if t.kind != "comment"]


@dataclass
class Directive:
    """A preprocessor directive as written: ``#name rest``."""

    name: str
    """The directive's name (``if``, ``include``, ...); "" for a lone ``#``."""
    text: str
    """The text the directive was read from (its tokens are cut from it when first asked)."""
    start: int
    """Offset of the ``#``."""
    end: int
    """Offset just past the directive's last non-comment character."""
    line: int
    """0-based line of the ``#``."""
    end_line: int
    """0-based line of the newline that ends the directive (its last line)."""
    name_start: int = 0
    """Offset of the name (equal to ``end`` when there is none)."""
    _tokens: list[Token] | None = field(default=None, repr=False)

    @property
    def tokens(self) -> list[Token]:
        """Fine tokens after the name, comments left out (a long ``#define`` body is only
        tokenized when something needs it)."""
        if self._tokens is None:
            after = self.name_start + len(self.name) if self.name else self.start + 1
            self._tokens = code_tokens(self.text[after : self.end], offset=after, line=self.line)
            # Lines of tokens after a continuation or block comment count from the '#'.
            first_newline = self.text.find("\n", self.start, after)
            if first_newline != -1:
                extra = self.text.count("\n", self.start, after)
                self._tokens = [t._replace(line=t.line + extra) for t in self._tokens]
        return self._tokens

    @property
    def is_conditional(self) -> bool:
        return self.name in CONDITIONALS


CONDITIONALS = frozenset({"if", "ifdef", "ifndef", "elif", "else", "endif"})


@dataclass
class Scanned:
    """The structure of one file: directives and code lines in order, comments, lines."""

    text: str
    items: list[Directive | int] = field(default_factory=list)
    """Directives and the 0-based numbers of lines holding code, in text order."""
    comments: list[tuple[int, int]] = field(default_factory=list)
    """``(start, end)`` offsets of every comment."""
    line_starts: list[int] = field(default_factory=list)
    """Offset of the first character of each line."""

    @property
    def line_count(self) -> int:
        return len(self.line_starts)


def scan(text: str) -> Scanned:
    """Directives, code lines and comments of ``text`` (see the module docstring)."""
    result = Scanned(text)
    starts = [0]
    starts += [m.end() for m in re.finditer("\n", text)]
    result.line_starts = starts
    items = result.items
    comments = result.comments
    line = 0
    at_line_start = True  # only blanks and comments since the last newline
    directive_at = -1  # offset of the '#' of the directive being read, or -1
    directive_line = 0
    directive_end = 0
    last_code_line = -1

    def finish(end_line: int) -> None:
        m = _NAME.match(text, directive_at + 1, directive_end)
        if m is not None:
            name, name_start = m.group(1), m.start(1)
        else:  # a comment before the name, or no name: read the tokens
            tokens = code_tokens(text[directive_at + 1 : directive_end], offset=directive_at + 1)
            name, name_start = "", directive_end
            if tokens and tokens[0].kind == "ident":
                name, name_start = tokens[0].text, tokens[0].start
        items.append(
            Directive(name, text, directive_at, directive_end, directive_line, end_line, name_start)
        )

    for m in _COARSE.finditer(text):
        kind = m.lastgroup
        value = m.group()
        if kind == "newline":
            if directive_at >= 0:
                finish(line)
                directive_at = -1
            line += 1
            at_line_start = True
            continue
        if kind == "comment":
            comments.append((m.start(), m.end()))
            line += value.count("\n")
            continue
        if kind == "space":
            line += value.count("\n")
            continue
        if directive_at >= 0:
            directive_end = m.end()
            continue
        if kind == "hash" and at_line_start:
            directive_at = m.start()
            directive_line = line
            directive_end = m.end()
            at_line_start = False
            continue
        at_line_start = False
        if line != last_code_line:
            items.append(line)
            last_code_line = line
    if directive_at >= 0:
        finish(line)
    return result
