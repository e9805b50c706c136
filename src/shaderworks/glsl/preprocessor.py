"""Evaluate GLSL preprocessor conditionals the way the driver will, without a GL context.

The driver runs its own preprocessor on the text we hand it, so nothing here deletes code.
What this module decides is *which code is active*: ``#include`` is resolved only there,
and the scans (legacy conversion, ``EmitVertex`` counts, uniform declarations, output
components, stage sections) look only there.

Known macros: the ``defines`` given (``-D`` values and the stage macro), ``__VERSION__``
(the shader's own ``#version``, 110 without one), ``__LINE__``, ``GL_core_profile`` (GLSL
150+ core) or ``GL_compatibility_profile``, the extension macros a driver defines for the
names in ``#extension`` lines (and any ``extensions`` given), and every ``#define``/``#undef``
in active code, in order. ``GL_ES`` is undefined: desktop drivers compile our output.
``#if`` expressions take ``defined``, integer literals, object-like and function-like
macros, ``! ~ - +``, arithmetic, shifts, comparisons, bit operators, ``&& || ?:`` and
parentheses; an identifier that is no macro counts as 0, as in C and Mesa.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Collection, Iterable, Mapping
from dataclasses import dataclass, field

from shaderworks.errors import GLSLError
from shaderworks.glsl.tokens import COMMENT, Directive, Scanned, Token, code_tokens, scan

#: The most tokens one ``#if`` may expand to (a guard against runaway macros).
MAX_EXPANSION = 100_000
#: The deepest parenthesis nesting an ``#if`` expression may have.
MAX_NESTING = 200


class Macro:
    """A ``#define``: parameters (None: object-like) and replacement tokens.

    A macro read from a directive is parsed when an ``#if`` first expands it: most
    ``#define`` bodies are never needed here.
    """

    __slots__ = ("_params", "_body", "_directive", "_place")

    def __init__(
        self,
        params: tuple[str, ...] | None = None,
        body: tuple[Token, ...] = (),
        *,
        directive: Directive | None = None,
        place: str = "",
    ) -> None:
        self._params = params
        self._body = body
        self._directive = directive
        self._place = place

    def _parse(self) -> None:
        directive, self._directive = self._directive, None
        if directive is None:
            return
        tokens = directive.tokens
        name, rest = tokens[0], tokens[1:]
        if rest and rest[0].text == "(" and rest[0].start == name.start + len(name.text):
            close = next((i for i, t in enumerate(rest) if t.text == ")"), None)
            if close is None:
                raise GLSLError(
                    f"#define {name.text}( has no closing parenthesis",
                    place=self._place,
                    hint="close the parameter list",
                )
            self._params = tuple(t.text for t in rest[1:close] if t.kind == "ident")
            self._body = tuple(rest[close + 1 :])
        else:
            self._body = tuple(rest)

    @property
    def params(self) -> tuple[str, ...] | None:
        self._parse()
        return self._params

    @property
    def body(self) -> tuple[Token, ...]:
        self._parse()
        return self._body


def _number(value: int, at: Token | None = None) -> Token:
    return Token("number", str(value), at.start if at else 0, at.line if at else 0)


def object_macro(value: object) -> Macro:
    """A macro whose replacement is the text of ``value`` (``-D NAME=VALUE``)."""
    text = "" if value is None else str(int(value) if isinstance(value, bool) else value)
    return Macro(None, tuple(code_tokens(text)))


def predefined_macros(
    version: int | None, profile: str | None, extensions: Iterable[str] = ()
) -> dict[str, Macro]:
    """The macros a desktop driver defines before the first line."""
    number = version or 110
    macros = {"__VERSION__": object_macro(number)}
    if profile == "compatibility":
        macros["GL_compatibility_profile"] = object_macro(1)
    elif number >= 150 and profile != "es":
        macros["GL_core_profile"] = object_macro(1)
    for name in extensions:
        macros[name] = object_macro(1)
    return macros


_MACRO_NAME = re.compile(r"[ \t]+([A-Za-z_]\w*)")


def define_macro(directive: Directive, macros: dict[str, Macro], place: str) -> None:
    """Apply an active ``#define`` or ``#undef`` to ``macros``."""
    m = _MACRO_NAME.match(directive.text, directive.name_start + len(directive.name), directive.end)
    if m is not None:
        if directive.name == "undef":
            macros.pop(m.group(1), None)
        else:
            macros[m.group(1)] = Macro(directive=directive, place=place)
        return
    tokens = directive.tokens
    if not tokens or tokens[0].kind != "ident":
        raise GLSLError(
            f"#{directive.name} needs a macro name",
            place=place,
            hint=f"write #{directive.name} NAME" + (" value" if directive.name == "define" else ""),
        )
    if directive.name == "undef":
        macros.pop(tokens[0].text, None)
    else:
        macros[tokens[0].text] = Macro(directive=directive, place=place)


# --------------------------------------------------------------------------------------
# #if expressions


def _take_args(
    work: list[tuple[Token, frozenset[str]]],
) -> list[list[tuple[Token, frozenset[str]]]] | None:
    """Pop ``( a, b )`` off the work stack (top = next token); None if no ``(`` follows."""
    if not work or work[-1][0].text != "(":
        return None
    work.pop()
    args: list[list[tuple[Token, frozenset[str]]]] = [[]]
    depth = 0
    while work:
        item = work.pop()
        text = item[0].text
        if text == "(":
            depth += 1
        elif text == ")":
            if depth == 0:
                return args if args != [[]] else []
            depth -= 1
        elif text == "," and depth == 0:
            args.append([])
            continue
        args[-1].append(item)
    return None


def expand(tokens: Iterable[Token], macros: Mapping[str, Macro], place: str) -> list[Token]:
    """Macro-expand ``#if`` tokens; ``defined X`` becomes 1/0, unknown names 0."""
    nothing_hidden: frozenset[str] = frozenset()
    work: list[tuple[Token, frozenset[str]]] = [(t, nothing_hidden) for t in tokens][::-1]
    out: list[Token] = []
    steps = 0
    while work:
        steps += 1
        if steps > MAX_EXPANSION:
            raise GLSLError(
                "#if expression expands without end", place=place, hint="check recursive macros"
            )
        token, hide = work.pop()
        if token.kind != "ident":
            out.append(token)
            continue
        name = token.text
        if name == "defined":
            paren = bool(work) and work[-1][0].text == "("
            if paren:
                work.pop()
            target = work.pop()[0] if work else None
            if target is None or target.kind != "ident" or (paren and not work):
                raise GLSLError("defined needs a macro name", place=place, hint="defined(NAME)")
            if paren and work.pop()[0].text != ")":
                raise GLSLError("defined( has no ')'", place=place, hint="defined(NAME)")
            out.append(_number(int(target.text in macros), token))
            continue
        if name == "__LINE__":
            out.append(_number(token.line + 1, token))
            continue
        macro = macros.get(name)
        if macro is None or name in hide:
            out.append(_number(0, token))
            continue
        inner = hide | {name}
        if macro.params is None:
            work.extend((t, inner) for t in reversed(macro.body))
            continue
        args = _take_args(work)
        if args is None:
            out.append(_number(0, token))
            continue
        values = dict(zip(macro.params, args, strict=False))
        replaced: list[tuple[Token, frozenset[str]]] = []
        for t in macro.body:
            if t.kind == "ident" and t.text in values:
                replaced += values[t.text]
            else:
                replaced.append((t, inner))
        work.extend(reversed(replaced))
    return out


_BINARY: dict[str, tuple[int, Callable[[int, int], int]]] = {
    "||": (1, lambda a, b: int(bool(a) or bool(b))),
    "&&": (2, lambda a, b: int(bool(a) and bool(b))),
    "|": (3, lambda a, b: a | b),
    "^": (4, lambda a, b: a ^ b),
    "&": (5, lambda a, b: a & b),
    "==": (6, lambda a, b: int(a == b)),
    "!=": (6, lambda a, b: int(a != b)),
    "<": (7, lambda a, b: int(a < b)),
    ">": (7, lambda a, b: int(a > b)),
    "<=": (7, lambda a, b: int(a <= b)),
    ">=": (7, lambda a, b: int(a >= b)),
    "<<": (8, lambda a, b: a << b if 0 <= b < 64 else 0),
    ">>": (8, lambda a, b: a >> b if 0 <= b < 64 else 0),
    "+": (9, lambda a, b: a + b),
    "-": (9, lambda a, b: a - b),
    "*": (10, lambda a, b: a * b),
}
_UNARY: dict[str, Callable[[int], int]] = {
    "!": lambda a: int(not a),
    "~": lambda a: ~a,
    "-": lambda a: -a,
    "+": lambda a: a,
}


def _integer(token: Token, place: str) -> int:
    text = token.text.rstrip("uU")
    try:
        if text[:2] in ("0x", "0X"):
            return int(text[2:], 16)
        if len(text) > 1 and text[0] == "0":
            return int(text, 8)
        return int(text)
    except ValueError:
        raise GLSLError(
            f"#if needs integers, not {token.text!r}",
            place=place,
            hint="preprocessor expressions use integer constants only",
        ) from None


class _Parser:
    """Precedence climbing over expanded tokens; ``live`` is False in a short-circuited
    operand, where a division by zero is no error."""

    def __init__(self, tokens: list[Token], place: str) -> None:
        self.tokens = tokens
        self.at = 0
        self.place = place
        self.depth = 0

    def fail(self, what: str) -> GLSLError:
        return GLSLError(
            f"#if expression: {what}",
            place=self.place,
            hint="write e.g. #if defined(NAME) && X > 1",
        )

    def peek(self) -> str | None:
        return self.tokens[self.at].text if self.at < len(self.tokens) else None

    def parse(self) -> int:
        if not self.tokens:
            raise self.fail("nothing to evaluate")
        value = self.ternary(True)
        if self.at != len(self.tokens):
            raise self.fail(f"unexpected {self.tokens[self.at].text!r}")
        return value

    def ternary(self, live: bool) -> int:
        cond = self.binary(1, live)
        if self.peek() != "?":
            return cond
        self.at += 1
        yes = self.ternary(live and bool(cond))
        if self.peek() != ":":
            raise self.fail("'?' without ':'")
        self.at += 1
        no = self.ternary(live and not cond)
        return yes if cond else no

    def binary(self, level: int, live: bool) -> int:
        left = self.unary(live)
        while True:
            op = self.peek()
            if op in ("/", "%"):
                prec = 10
            elif op in _BINARY:
                prec = _BINARY[op][0]
            else:
                return left
            if prec < level:
                return left
            self.at += 1
            right_live = live
            if op == "&&":
                right_live = live and bool(left)
            elif op == "||":
                right_live = live and not left
            right = self.binary(prec + 1, right_live)
            if op in ("/", "%"):
                if right == 0:
                    if right_live:
                        raise self.fail("division by zero")
                    left = 0
                    continue
                quotient = abs(left) // abs(right) * (1 if (left < 0) == (right < 0) else -1)
                left = quotient if op == "/" else left - quotient * right
            else:
                left = _BINARY[op][1](left, right)

    def unary(self, live: bool) -> int:
        ops: list[str] = []
        while self.peek() in _UNARY:
            ops.append(self.tokens[self.at].text)
            self.at += 1
        token = self.tokens[self.at] if self.at < len(self.tokens) else None
        if token is None:
            raise self.fail("it ends too early")
        self.at += 1
        if token.text == "(":
            self.depth += 1
            if self.depth > MAX_NESTING:
                raise self.fail(f"more than {MAX_NESTING} nested parentheses")
            value = self.ternary(live)
            if self.peek() != ")":
                raise self.fail("'(' without ')'")
            self.at += 1
            self.depth -= 1
        elif token.kind == "number":
            value = _integer(token, self.place)
        else:
            raise self.fail(f"unexpected {token.text!r}")
        for op in reversed(ops):
            value = _UNARY[op](value)
        return value


def evaluate(tokens: Iterable[Token], macros: Mapping[str, Macro], place: str) -> bool:
    """The truth of an ``#if``/``#elif`` expression."""
    return bool(_Parser(expand(tokens, macros, place), place).parse())


# --------------------------------------------------------------------------------------
# conditional groups


@dataclass
class _Group:
    parent_active: bool
    taken: bool  # some branch was (or, inside an inactive parent, counts as) taken
    active: bool
    seen_else: bool
    line: int


class Conditions:
    """The stack of open ``#if`` groups of one file."""

    def __init__(self) -> None:
        self.stack: list[_Group] = []

    @property
    def active(self) -> bool:
        return not self.stack or self.stack[-1].active

    def handle(
        self,
        directive: Directive,
        test: Callable[[Directive], bool],
        place: str,
    ) -> bool | None:
        """Apply a conditional directive; ``test`` evaluates a condition when one is needed.

        Returns the condition's value when one was evaluated, else None.
        """
        name = directive.name
        if name in ("if", "ifdef", "ifndef"):
            parent = self.active
            value = test(directive) if parent else False
            self.stack.append(_Group(parent, value or not parent, value, False, directive.line))
            return value if parent else None
        if not self.stack:
            raise GLSLError(
                f"#{name} without #if", place=place, hint="remove it or add the matching #if"
            )
        group = self.stack[-1]
        if name == "endif":
            self.stack.pop()
            return None
        if group.seen_else:
            raise GLSLError(
                f"#{name} after #else", place=place, hint="#else must be the group's last branch"
            )
        if name == "else":
            group.seen_else = True
            group.active = group.parent_active and not group.taken
            group.taken = True
            return None
        # elif
        if group.taken:
            group.active = False
            return None
        value = test(directive)
        group.active = group.taken = value
        return value


def condition_names(directive: Directive) -> set[str]:
    """Identifiers a conditional directive mentions."""
    return {t.text for t in directive.tokens if t.kind == "ident"}


def make_test(
    macros: Mapping[str, Macro], place: Callable[[Directive], str]
) -> Callable[[Directive], bool]:
    """The condition evaluator for ``Conditions.handle`` over a live macro table."""

    def test(directive: Directive) -> bool:
        where = place(directive)
        if directive.name in ("ifdef", "ifndef"):
            tokens = directive.tokens
            if not tokens or tokens[0].kind != "ident":
                raise GLSLError(
                    f"#{directive.name} needs a macro name",
                    place=where,
                    hint=f"write #{directive.name} NAME",
                )
            found = tokens[0].text in macros
            return found if directive.name == "ifdef" else not found
        return evaluate(directive.tokens, macros, where)

    return test


# --------------------------------------------------------------------------------------
# one file


@dataclass
class Analysis:
    """What the driver's preprocessor will see in one text."""

    scanned: Scanned
    version: int | None
    profile: str | None
    version_line: int | None
    """0-based line of the ``#version`` directive, if the text starts with one."""
    insert_after: int
    """0-based line after which injected code goes (-1: at the top): after ``#version`` and
    the ``#extension`` lines of the header, and after an ``#endif`` closing a header group
    that holds ``#extension`` lines; never inside a comment."""
    active: bytearray
    """Per 0-based line: 1 if it lies in active code."""
    conditional_lines: set[int]
    """Lines of conditional directives (``#if`` ... ``#endif``), active or not."""
    directives: list[tuple[Directive, bool]]
    """Every directive with whether it is active."""
    macros: dict[str, Macro]
    """The macros defined at the end of the text."""
    taken: set[str] = field(default_factory=set)
    """Names mentioned by conditions that were evaluated and held."""

    @property
    def hidden_lines(self) -> list[int]:
        """Lines the scans skip: inactive code and conditional directives."""
        hidden = [i for i, on in enumerate(self.active) if not on]
        return sorted(set(hidden) | self.conditional_lines)

    def active_code(self) -> str:
        """The text with comments, inactive code and conditional directives blanked."""
        return mask(self.scanned.text, self.hidden_lines)


_COMMENT_RE = re.compile(COMMENT, re.S)


def mask(text: str, hidden_lines: Collection[int] = ()) -> str:
    """Blank comments and the 0-based ``hidden_lines`` (same length, newlines kept)."""
    masked = _COMMENT_RE.sub(lambda m: re.sub(r"[^\n]", " ", m.group()), text)
    if not hidden_lines:
        return masked
    lines = masked.split("\n")
    for i in hidden_lines:
        if i < len(lines):
            lines[i] = " " * len(lines[i])
    return "\n".join(lines)


def extension_names(scanned: Scanned) -> set[str]:
    """Names given in ``#extension NAME : ...`` lines (the driver defines their macros)."""
    names = set()
    for item in scanned.items:
        if not (isinstance(item, Directive) and item.name == "extension" and item.tokens):
            continue
        if item.tokens[0].kind == "ident" and item.tokens[0].text != "all":
            names.add(item.tokens[0].text)
    return names


def version_of(scanned: Scanned) -> tuple[int | None, str | None, Directive | None]:
    """``#version`` number and profile when the text's first item is a ``#version``."""
    first = scanned.items[0] if scanned.items else None
    if isinstance(first, Directive) and first.name == "version" and first.tokens:
        number = first.tokens[0]
        if number.kind == "number" and number.text.isdigit():
            profile = first.tokens[1].text if len(first.tokens) > 1 else None
            return int(number.text), profile, first
    return None, None, None


def analyze(
    text: str,
    *,
    defines: Mapping[str, object] | None = None,
    extensions: Iterable[str] = (),
    avoid: Collection[str] = (),
    name: str = "<shader>",
    scanned: Scanned | None = None,
) -> Analysis:
    """Evaluate the conditionals of one text (no includes) with the macros known at each point.

    ``avoid``: names that code injected at :attr:`Analysis.insert_after` will define; the
    injection stays above header groups whose conditions use them.
    """
    scanned = scanned or scan(text)
    version, profile, version_directive = version_of(scanned)
    macros = predefined_macros(version, profile, [*extension_names(scanned), *extensions])
    for key, value in (defines or {}).items():
        macros[key] = object_macro(value)

    def place(d: Directive) -> str:
        return f"{name}:{d.line + 1}"

    conditions = Conditions()
    test = make_test(macros, place)
    active = bytearray(b"\x01") * scanned.line_count
    conditional_lines: set[int] = set()
    directives: list[tuple[Directive, bool]] = []
    taken: set[str] = set()
    insert_after = version_directive.end_line if version_directive else -1
    header = True  # no active code seen yet
    frozen = False  # a header group uses an injected name: keep the injection above it
    group_extension = False
    group_blocked = False
    inactive_from: int | None = None

    for item in scanned.items:
        if isinstance(item, int):
            if conditions.active:
                header = False
            continue
        directive = item
        if not directive.is_conditional:
            is_active = conditions.active
            directives.append((directive, is_active))
            if not is_active:
                continue
            if directive.name in ("define", "undef"):
                define_macro(directive, macros, place(directive))
            elif directive.name == "extension" and header and not frozen:
                if conditions.stack:
                    group_extension = True
                else:
                    insert_after = directive.end_line
            continue
        was_active = conditions.active
        opening = directive.name in ("if", "ifdef", "ifndef")
        if header and opening and not conditions.stack:
            group_extension = False
            group_blocked = False
        if header and directive.name in ("if", "ifdef", "ifndef", "elif"):
            group_blocked |= bool(condition_names(directive) & set(avoid))
        held = conditions.handle(directive, test, place(directive))
        if held:
            taken |= condition_names(directive)
        directives.append((directive, was_active))
        conditional_lines.update(range(directive.line, directive.end_line + 1))
        if directive.name == "endif" and header and not conditions.stack and not frozen:
            if group_blocked:
                frozen = True
            elif group_extension:
                insert_after = directive.end_line
        now_active = conditions.active
        if was_active and not now_active:
            inactive_from = directive.end_line + 1
        elif not was_active and now_active and inactive_from is not None:
            active[inactive_from : directive.line] = bytes(directive.line - inactive_from)
            inactive_from = None
    if conditions.stack:
        group = conditions.stack[-1]
        raise GLSLError(
            "#if without #endif",
            place=f"{name}:{group.line + 1}",
            hint="close every #if/#ifdef/#ifndef with #endif in the same file",
        )
    return Analysis(
        scanned=scanned,
        version=version,
        profile=profile,
        version_line=version_directive.line if version_directive else None,
        insert_after=insert_after,
        active=active,
        conditional_lines=conditional_lines,
        directives=directives,
        macros=macros,
        taken=taken,
    )


def active_code(text: str, *, defines: Mapping[str, object] | None = None) -> str:
    """``text`` with comments, inactive code and conditional directives blanked (same length,
    newlines kept), so that searches see only the code the driver compiles."""
    return analyze(text, defines=defines).active_code()


_INCLUDE_WORD = re.compile(r"#(\s*)include")


def neutralise_includes(text: str) -> str:
    """Break every ``#include`` word (moderngl would try to resolve it): ``#_include``."""
    return _INCLUDE_WORD.sub(r"#\1_include", text)
