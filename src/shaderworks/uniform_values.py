"""Turning user-written uniform values into what the GL layer uploads.

Values come from ``--set NAME=VALUE`` on the command line (always a string) or from
``[uniforms]`` tables in a project file (TOML numbers, booleans, strings, arrays).
The GL layer knows each active uniform's GLSL type and array length and calls
:func:`coerce_uniform`, which checks the value strictly and returns it in the shape
moderngl's ``uniform.value = ...`` expects:

* a scalar (``float``, ``int``, ``uint``, ``bool``, ``double``): a Python ``float``,
  ``int`` or ``bool``;
* a vector or matrix: a flat ``tuple`` of its components;
* an array of ``n > 1`` elements: a ``tuple`` of ``n`` scalars, or of ``n`` tuples;
* a sampler: the image file's path as a ``str`` (the GL layer loads the texture), with
  its sampling options after a colon when it has any (see below).

Accepted spellings:

* Vectors: exactly as many numbers as components, comma separated on the command
  line (``0.3,0.15``; brackets ``[0.3, 0.15]`` are allowed, or spaces ``0.3 0.15``)
  or as a list. A single number is **not** spread over all components: that hides
  typos such as a missing component, so ``vec3`` from ``0.5`` is an error.
* Colours for ``vec3`` / ``vec4``: ``#rrggbb`` or ``#rrggbbaa``, each byte divided by
  255. A ``vec4`` from ``#rrggbb`` gets alpha 1; a ``vec3`` from ``#rrggbbaa`` is an
  error (the alpha would be lost).
* Matrices (``matC`` / ``matCxR``: C columns, R rows): ``R * C`` numbers in **row-major
  reading order**, i.e. the way the matrix is written on paper, row by row; or a list
  of R rows of C numbers (a NumPy ``(R, C)`` array is the same). They are returned
  in **column-major** order, ready for GL upload: ``[[1, 2], [3, 4]]`` → ``(1, 3, 2, 4)``.
* ``int`` / ``ivec``: whole numbers (``3`` or ``3.0``, decimal or ``0x`` hex), 32-bit;
  ``uint`` / ``uvec``: the same, at least 0.
* ``bool`` / ``bvec``: ``true``/``false``, ``1``/``0``, ``on``/``off``, ``yes``/``no``.
* Arrays of length ``n``: ``n`` times the element's numbers, flat or nested.
* Samplers: a file path, optionally followed by sampling options after a colon:
  ``bricks.png:wrap=clamp,filter=nearest,mipmap`` (see :func:`split_sampler_value` and
  :class:`SamplerOptions`). A ``samplerCube`` also takes a folder of six face images.
"""

from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass
from pathlib import Path
from typing import cast

import numpy as np

from shaderworks.errors import InputError, UniformError, did_you_mean
from shaderworks.filekinds import file_kind
from shaderworks.vocabulary import TEXTURE_WRAPS

Scalar = float | int | bool
UniformValue = Scalar | str | tuple[Scalar, ...] | tuple[tuple[Scalar, ...], ...]

# Component kinds: f float, d double, i int, u uint, b bool, s sampler (a file path).
_SCALARS = {"float": "f", "double": "d", "int": "i", "uint": "u", "bool": "b"}
_VECTORS = {"vec": "f", "dvec": "d", "ivec": "i", "uvec": "u", "bvec": "b"}

MATRIX_SHAPES: dict[str, tuple[int, int]] = {
    f"{prefix}{c}{'' if c == r and square else f'x{r}'}": (c, r)
    for prefix in ("mat", "dmat")
    for c in (2, 3, 4)
    for r in (2, 3, 4)
    for square in ((False, True) if c == r else (False,))
}
"""GLSL matrix type name -> (columns, rows); ``mat2x3`` has 2 columns of 3 rows."""

GL_TYPE_NAMES: dict[int, str] = {
    0x1406: "float",
    0x140A: "double",
    0x1404: "int",
    0x1405: "uint",
    0x8B56: "bool",
    0x8B50: "vec2",
    0x8B51: "vec3",
    0x8B52: "vec4",
    0x8FFC: "dvec2",
    0x8FFD: "dvec3",
    0x8FFE: "dvec4",
    0x8B53: "ivec2",
    0x8B54: "ivec3",
    0x8B55: "ivec4",
    0x8DC6: "uvec2",
    0x8DC7: "uvec3",
    0x8DC8: "uvec4",
    0x8B57: "bvec2",
    0x8B58: "bvec3",
    0x8B59: "bvec4",
    0x8B5A: "mat2",
    0x8B65: "mat2x3",
    0x8B66: "mat2x4",
    0x8B67: "mat3x2",
    0x8B5B: "mat3",
    0x8B68: "mat3x4",
    0x8B69: "mat4x2",
    0x8B6A: "mat4x3",
    0x8B5C: "mat4",
    0x8F46: "dmat2",
    0x8F49: "dmat2x3",
    0x8F4A: "dmat2x4",
    0x8F4B: "dmat3x2",
    0x8F47: "dmat3",
    0x8F4C: "dmat3x4",
    0x8F4D: "dmat4x2",
    0x8F4E: "dmat4x3",
    0x8F48: "dmat4",
    0x8B5D: "sampler1D",
    0x8B5E: "sampler2D",
    0x8B5F: "sampler3D",
    0x8B60: "samplerCube",
    0x8B63: "sampler2DRect",
    0x8DC0: "sampler1DArray",
    0x8DC1: "sampler2DArray",
    0x900C: "samplerCubeArray",
    0x8DC2: "samplerBuffer",
    0x9108: "sampler2DMS",
    0x910B: "sampler2DMSArray",
    0x8DC9: "isampler1D",
    0x8DCA: "isampler2D",
    0x8DCB: "isampler3D",
    0x8DCC: "isamplerCube",
    0x8DCD: "isampler2DRect",
    0x8DCE: "isampler1DArray",
    0x8DCF: "isampler2DArray",
    0x900E: "isamplerCubeArray",
    0x8DD0: "isamplerBuffer",
    0x9109: "isampler2DMS",
    0x910C: "isampler2DMSArray",
    0x8DD1: "usampler1D",
    0x8DD2: "usampler2D",
    0x8DD3: "usampler3D",
    0x8DD4: "usamplerCube",
    0x8DD5: "usampler2DRect",
    0x8DD6: "usampler1DArray",
    0x8DD7: "usampler2DArray",
    0x900F: "usamplerCubeArray",
    0x8DD8: "usamplerBuffer",
    0x910A: "usampler2DMS",
    0x910D: "usampler2DMSArray",
    0x8B61: "sampler1DShadow",
    0x8B62: "sampler2DShadow",
    0x8B64: "sampler2DRectShadow",
    0x8DC3: "sampler1DArrayShadow",
    0x8DC4: "sampler2DArrayShadow",
    0x8DC5: "samplerCubeShadow",
    0x900D: "samplerCubeArrayShadow",
}
"""OpenGL type enum (moderngl's ``Uniform.gl_type``) -> GLSL type name."""

SAMPLER_TYPES: frozenset[str] = frozenset(n for n in GL_TYPE_NAMES.values() if "sampler" in n)
"""GLSL sampler type names; their uniforms take an image file path."""

GLSL_TYPES: dict[str, tuple[str, int]] = {
    **{name: (kind, 1) for name, kind in _SCALARS.items()},
    **{f"{pre}{n}": (kind, n) for pre, kind in _VECTORS.items() for n in (2, 3, 4)},
    **{
        name: ("d" if name.startswith("d") else "f", c * r)
        for name, (c, r) in MATRIX_SHAPES.items()
    },
    **{name: ("s", 1) for name in sorted(SAMPLER_TYPES)},
}
"""GLSL type name -> (component kind, component count).

Kinds: ``f`` float, ``d`` double, ``i`` int, ``u`` uint, ``b`` bool, ``s`` sampler.
"""

_TRUE = ("true", "1", "on", "yes")
_FALSE = ("false", "0", "off", "no")
_INT_RANGE = {"i": (-(2**31), 2**31 - 1), "u": (0, 2**32 - 1)}
_KIND_WORDS = {"f": "number", "d": "number", "i": "whole number", "u": "whole number"}
_EXAMPLE = {"f": "0.5", "d": "0.5", "i": "1", "u": "1", "b": "true"}
_COLOUR = re.compile(r"#([0-9a-fA-F]{6}|[0-9a-fA-F]{8})")
# A uniform name as GL reports it: plain, array element, or struct member.
_NAME = re.compile(r"[A-Za-z_]\w*(\[\d+\])?(\.[A-Za-z_]\w*(\[\d+\])?)*")


def parse_set_option(text: str) -> tuple[str, str]:
    """Split a ``--set NAME=VALUE`` option into ``(name, raw value)``.

    Only the first ``=`` splits, so values may contain ``=``. Spaces around the name
    are dropped; the value is kept as written (minus surrounding spaces).
    """
    if "=" not in text:
        raise UniformError(
            f"expected NAME=VALUE, got {text!r} (no '=')",
            place="--set",
            hint="write e.g. --set BrickColor=1,0.3,0.2",
        )
    name, raw = text.split("=", 1)
    name, raw = name.strip(), raw.strip()
    if not name:
        raise UniformError(
            f"expected NAME=VALUE, got {text!r} (the name before '=' is empty)",
            place="--set",
            hint="write e.g. --set BrickColor=1,0.3,0.2",
        )
    if not _NAME.fullmatch(name):
        raise UniformError(
            f"{name!r} is not a GLSL uniform name (in {text!r})",
            place="--set",
            hint="names are letters, digits and '_', not starting with a digit, e.g. BrickColor",
        )
    if not raw:
        raise UniformError(
            f"no value for {name} (in {text!r})",
            place="--set",
            hint=f"write e.g. --set {name}=0.5",
        )
    return name, raw


@dataclass(frozen=True)
class SamplerOptions:
    """How a sampler reads the texture given to it in a value (``FILE:options``).

    ``wrap``: ``repeat``, ``clamp`` (to the edge) or ``mirror`` (mirrored repeat), for
    coordinates outside 0..1; ``filter``: ``linear`` or ``nearest`` between texels;
    ``mipmap``: build mipmaps and filter between them when the texture is minified;
    ``flip``: ``none``, ``x``, ``y`` or ``xy`` mirrors the picture before upload (by
    default an image shows upright with v = 0 at its bottom; ``flip=y`` puts row 0 of the
    file at v = 0, as Direct3D-style code expects). Cube maps take ``filter`` and
    ``mipmap`` only.
    """

    wrap: str = "repeat"
    filter: str = "linear"
    mipmap: bool = False
    flip: str = "none"

    def text(self) -> str:
        """The options as written after the file (``""`` for the defaults)."""
        items = []
        if self.wrap != "repeat":
            items.append(f"wrap={self.wrap}")
        if self.filter != "linear":
            items.append(f"filter={self.filter}")
        if self.mipmap:
            items.append("mipmap")
        if self.flip != "none":
            items.append(f"flip={self.flip}")
        return ",".join(items)


SAMPLER_OPTION_VALUES: dict[str, tuple[str, ...]] = {
    "wrap": TEXTURE_WRAPS,
    "filter": ("linear", "nearest"),
    "mipmap": ("on", "off"),
    "flip": ("none", "x", "y", "xy"),
}
"""Each sampler option and the values it accepts (``mipmap`` also takes true/false, 1/0,
yes/no, and stands alone for ``mipmap=on``)."""

# Bare words that stand for one option's value: "nearest" is filter=nearest.
_SAMPLER_WORDS = {
    **{value: ("wrap", value) for value in TEXTURE_WRAPS},
    "linear": ("filter", "linear"),
    "nearest": ("filter", "nearest"),
    "mipmap": ("mipmap", "on"),
}


def split_sampler_value(text: str, *, place: str | None = None) -> tuple[str, SamplerOptions]:
    """Split a sampler's value ``FILE[:OPTIONS]`` into the path and its options.

    ``OPTIONS`` are comma-separated ``key=value`` items (:data:`SAMPLER_OPTION_VALUES`) or
    bare words: a wrap mode, a filter, or ``mipmap``. The colon before them is the last one
    in the value, and what follows it counts as options only when it holds no ``/``, ``\\``
    or ``.``, so ``C:\\tex.png``, ``C:/tex.png`` and ``a:b.png`` stay paths; a value that
    names an existing file is always a plain path. ``filter=mipmap`` (the project-file
    spelling) means linear filtering with mipmaps.

    Raises:
        UniformError: an unknown option or value (repeated, with the accepted ones and a
            did-you-mean), an option given twice, or options with no file before them.
    """
    value = text.strip()
    head, colon, tail = value.rpartition(":")
    if not colon or any(c in tail for c in "/\\.") or os.path.isfile(value):
        return value, SamplerOptions()
    if not head.strip():
        raise UniformError(
            f"no file before the sampler options in {text!r}",
            place=place,
            hint="write FILE:options, e.g. bricks.png:wrap=clamp,filter=nearest",
        )
    chosen: dict[str, str] = {}
    for item in tail.split(","):
        word = item.strip()
        key, equals, choice = (part.strip().lower() for part in word.partition("="))
        if not equals:
            if key not in _SAMPLER_WORDS:
                raise _option_error(word, text, place)
            key, choice = _SAMPLER_WORDS[key]
        elif key not in SAMPLER_OPTION_VALUES:
            raise _option_error(key, text, place)
        if key == "filter" and choice == "mipmap":
            chosen.setdefault("mipmap", "on")
            choice = "linear"
        if key == "mipmap" and choice in _TRUE + _FALSE:
            choice = "on" if choice in _TRUE else "off"
        accepted = SAMPLER_OPTION_VALUES[key]
        if choice not in accepted:
            hint = did_you_mean(choice, accepted) or ""
            raise UniformError(
                f"{key}={choice!r} is not a {key} setting (in {text!r}); accepted: "
                + ", ".join(accepted),
                place=place,
                hint=hint or f"write e.g. {head}:{key}={accepted[0]}",
            )
        if key in chosen and chosen[key] != choice:
            raise UniformError(
                f"the sampler option {key} is given twice ({chosen[key]} and {choice}) in {text!r}",
                place=place,
                hint=f"keep one {key}=...",
            )
        chosen[key] = choice
    options = SamplerOptions(
        wrap=chosen.get("wrap", "repeat"),
        filter=chosen.get("filter", "linear"),
        mipmap=chosen.get("mipmap") == "on",
        flip=chosen.get("flip", "none"),
    )
    return head.strip(), options


def _option_error(word: str, text: str, place: str | None) -> UniformError:
    known = [*SAMPLER_OPTION_VALUES, *_SAMPLER_WORDS]
    if not word:
        return UniformError(
            f"empty sampler option in {text!r}",
            place=place,
            hint="separate the options by single commas, e.g. tex.png:wrap=clamp,mipmap",
        )
    listed = "; ".join(f"{k}={'|'.join(v)}" for k, v in SAMPLER_OPTION_VALUES.items())
    if word in SAMPLER_OPTION_VALUES and word not in _SAMPLER_WORDS:
        values = "|".join(SAMPLER_OPTION_VALUES[word])
        return UniformError(
            f"sampler option {word!r} in {text!r} needs a value: {word}={values}",
            place=place,
            hint=f"write e.g. {word}={SAMPLER_OPTION_VALUES[word][0]}",
        )
    hint = did_you_mean(word, known)
    return UniformError(
        f"unknown sampler option {word!r} in {text!r}; accepted: {listed} (or a bare "
        "wrap mode, filter or mipmap)",
        place=place,
        hint=(hint + " " if hint else "")
        + "e.g. tex.png:wrap=clamp,filter=nearest,mipmap; a file whose name has a colon "
        "is read as a path when it exists",
    )


def coerce_uniform(
    name: str,
    value: object,
    glsl_type: str,
    array_length: int = 1,
    *,
    place: str | None = None,
    base_dir: str | Path | None = None,
) -> UniformValue:
    """Check ``value`` against a uniform's GLSL type and convert it for upload.

    Args:
        name: the uniform's name (used in messages).
        value: a raw CLI string or a TOML/Python value (number, bool, str, list,
            tuple, NumPy array).
        glsl_type: the declared GLSL type name, e.g. ``"vec3"`` (see
            :data:`GL_TYPE_NAMES` to get it from a GL enum).
        array_length: the declared array length (1 for a non-array).
        place: where the value came from, e.g. ``"--set"`` or
            ``"scene/shaderworks.toml: uniforms.BrickColor"``; prefixes messages.
        base_dir: folder that relative sampler paths are relative to (default: the
            current directory).

    Returns:
        See the module docstring. Matrices come back in column-major order.

    Raises:
        UniformError: the value does not fit the type.
        InputError: a sampler's image file does not exist.
    """
    if glsl_type not in GLSL_TYPES:
        raise UniformError(
            f"{name} has GLSL type {glsl_type!r}, which cannot be set from a value",
            place=place,
            hint="only scalars, vectors, matrices, arrays of them and samplers can be set; "
            "set struct members one by one (e.g. Light.color)",
        )
    if isinstance(array_length, bool) or not isinstance(array_length, int) or array_length < 1:
        raise ValueError(f"array_length must be an int >= 1, got {array_length!r}")
    kind, count = GLSL_TYPES[glsl_type]
    what = f"{name} is {_article(glsl_type)} {glsl_type}" + (
        f"[{array_length}]" if array_length > 1 else ""
    )
    if kind == "s":
        return _sampler_path(name, value, glsl_type, array_length, what, place, base_dir)

    atoms, rows = _flatten(value, what, place)
    atoms = _expand_colours(atoms, kind, count, glsl_type, what, place)
    shape = MATRIX_SHAPES.get(glsl_type)
    row_len = shape[0] if shape else count
    for length in rows:
        if length != row_len:
            layout = (
                f"a {glsl_type} is written as {shape[1]} rows of {shape[0]} numbers"
                if shape
                else f"each {glsl_type} has {count} numbers"
            )
            raise UniformError(
                f"{what}: {layout}, but a nested list has {length} ({_show(value)})",
                place=place,
                hint=_example_hint(glsl_type, kind, count, array_length),
            )
    expected = count * array_length
    if len(atoms) != expected:
        unit = "value" if kind == "b" else "number"
        detail = f"{expected} {unit}" + ("s" if expected != 1 else "")
        if array_length > 1:
            detail += f" ({array_length} x {count})"
        message = f"{what}: expected {detail}, got {len(atoms)} ({_show(value)})"
        if len(atoms) == 1 and expected > 1:
            message += "; one value is not spread over all components"
        raise UniformError(
            message, place=place, hint=_example_hint(glsl_type, kind, count, array_length)
        )

    context = f" (in {_show(value)})" if len(atoms) > 1 else ""
    values = [_convert(atom, kind, what, context, place) for atom in atoms]
    if shape:
        # Rows as written -> columns as GL stores them, one matrix at a time.
        columns, matrix_rows = shape
        reordered: list[Scalar] = []
        for start in range(0, len(values), count):
            m = values[start : start + count]
            reordered += [m[r * columns + c] for c in range(columns) for r in range(matrix_rows)]
        values = reordered

    if array_length == 1:
        return values[0] if count == 1 else tuple(values)
    if count == 1:
        return tuple(values)
    return tuple(tuple(values[i : i + count]) for i in range(0, len(values), count))


# -- helpers ---------------------------------------------------------------------


def _article(glsl_type: str) -> str:
    # "an int", "an ivec2", "an isampler2D", but "a uint", "a uvec3" ("you-int").
    return "an" if glsl_type.startswith(("i", "a", "e", "o")) else "a"


def _show(value: object) -> str:
    """A short, readable rendering of a user's value for messages."""
    if isinstance(value, np.ndarray):
        value = value.tolist()
    text = repr(value) if isinstance(value, str) else _plain(value)
    return text if len(text) <= 80 else text[:77] + "..."


def _plain(value: object) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_plain(v) for v in value) + "]"
    if isinstance(value, str):
        return repr(value)
    return str(value)


def _example_hint(glsl_type: str, kind: str, count: int, array_length: int) -> str:
    one = _EXAMPLE[kind]
    shape = MATRIX_SHAPES.get(glsl_type)
    total = count * array_length
    cli = ",".join([one] * total)
    toml = "[" + ", ".join([one] * total) + "]"
    if total == 1:
        return f"write e.g. {one}"
    if shape:
        rows = "[" + ", ".join("[" + ", ".join([one] * shape[0]) + "]" for _ in range(shape[1]))
        return (
            f"give {total} numbers row by row, e.g. {cli} on the command line or {rows}] "
            "in a project file"
        )
    colour = " (or a colour like #ff8800)" if kind == "f" and count in (3, 4) else ""
    unit = "values" if kind == "b" else "numbers"
    return (
        f"give {total} {unit}, e.g. {cli} on the command line or {toml} in a project file{colour}"
    )


def _flatten(value: object, what: str, place: str | None) -> tuple[list[object], list[int]]:
    """Flatten a value into scalar atoms; also return the lengths of innermost lists.

    Strings are split at commas (or spaces); brackets around them are ignored.
    """
    atoms: list[object] = []
    rows: list[int] = []

    def walk(item: object, depth: int) -> None:
        if isinstance(item, np.ndarray):
            item = item.tolist()
        if isinstance(item, np.generic):
            item = item.item()
        if isinstance(item, (list, tuple)):
            if depth > 0 and all(not isinstance(v, (list, tuple, np.ndarray)) for v in item):
                rows.append(len(item))
            for sub in item:
                walk(sub, depth + 1)
        elif isinstance(item, str):
            atoms.extend(_split_text(item, what, place))
        elif isinstance(item, (bool, int, float)):
            atoms.append(item)
        else:
            raise UniformError(
                f"{what}: cannot use {type(item).__name__} {_show(item)} as a value",
                place=place,
                hint="give numbers, booleans or a comma-separated string",
            )

    walk(value, 0)
    return atoms, rows


def _split_text(text: str, what: str, place: str | None) -> list[str]:
    body = text.strip()
    if len(body) >= 2 and (body[0], body[-1]) in (("[", "]"), ("(", ")")):
        body = body[1:-1].strip()
    if not body:
        raise UniformError(f"{what}: the value is empty ({text!r})", place=place)
    parts = [p.strip() for p in body.split(",")] if "," in body else body.split()
    if any(not p for p in parts):
        raise UniformError(
            f"{what}: empty item between commas in {text!r}",
            place=place,
            hint="separate the numbers by single commas, e.g. 0.3,0.15",
        )
    return parts


def _expand_colours(
    atoms: list[object], kind: str, count: int, glsl_type: str, what: str, place: str | None
) -> list[object]:
    """Replace '#rrggbb[aa]' atoms by their components divided by 255."""
    if not any(isinstance(a, str) and a.startswith("#") for a in atoms):
        return atoms
    is_colour_type = kind in "fd" and count in (3, 4) and glsl_type not in MATRIX_SHAPES
    out: list[object] = []
    for atom in atoms:
        if not (isinstance(atom, str) and atom.startswith("#")):
            out.append(atom)
            continue
        if not is_colour_type:
            raise UniformError(
                f"{what}: colours like {atom!r} are only for vec3 and vec4 uniforms",
                place=place,
                hint="give plain numbers instead",
            )
        match = _COLOUR.fullmatch(atom)
        if not match:
            raise UniformError(
                f"{what}: {atom!r} is not a colour; accepted: #rrggbb or #rrggbbaa (hex digits)",
                place=place,
                hint="e.g. #b03a2e, or #b03a2eff with alpha",
            )
        if len(out) % count:
            raise UniformError(
                f"{what}: colour {atom!r} must start a new {glsl_type}, not fill the rest of one",
                place=place,
            )
        digits = match.group(1)
        channels = [int(digits[i : i + 2], 16) / 255.0 for i in range(0, len(digits), 2)]
        if count == 3 and len(channels) == 4:
            raise UniformError(
                f"{what}: {atom!r} has an alpha byte, but a vec3 has no alpha",
                place=place,
                hint=f"drop the alpha: #{digits[:6]}, or declare the uniform as vec4",
            )
        if count == 4 and len(channels) == 3:
            channels.append(1.0)  # opaque unless told otherwise
        out.extend(channels)
    return out


def _convert(atom: object, kind: str, what: str, context: str, place: str | None) -> Scalar:
    """Convert one atom (a Python scalar or a string) to the component kind."""
    if kind == "b":
        if isinstance(atom, bool):
            return atom
        if isinstance(atom, int) and atom in (0, 1):
            return bool(atom)
        if isinstance(atom, float) and atom in (0.0, 1.0):
            return bool(atom)
        if isinstance(atom, str) and atom.lower() in _TRUE + _FALSE:
            return atom.lower() in _TRUE
        raise UniformError(
            f"{what}: {_show(atom)} is not a boolean{context}; accepted: true/false, 1/0, "
            "on/off, yes/no",
            place=place,
        )
    if isinstance(atom, bool):
        raise UniformError(
            f"{what}: {_show(atom)} is a boolean, expected a {_KIND_WORDS[kind]}{context}",
            place=place,
            hint="write 1 or 0",
        )
    number = (
        _parse_number(atom, kind, what, context, place)
        if isinstance(atom, str)
        else cast(float | int, atom)  # _flatten only lets numbers, bools and strings through
    )
    if kind in "fd":
        if not math.isfinite(number):
            # a NaN or inf uniform turns every result it touches into NaN: a silent black
            # or garbage picture, so it is refused like a non-number
            raise UniformError(
                f"{what}: {_show(atom)} is not a finite number{context}",
                place=place,
                hint="give a finite number such as 0.5 or 1e6",
            )
        return float(number)
    if isinstance(number, float):
        if not number.is_integer():
            raise UniformError(
                f"{what}: {_show(atom)} is not a whole number{context}",
                place=place,
                hint="integer uniforms take whole numbers such as 3",
            )
        number = int(number)
    low, high = _INT_RANGE[kind]
    if not low <= number <= high:
        if kind == "u" and number < 0:
            message = f"{what}: {number} is below 0{context}; unsigned integers cannot be negative"
        else:
            message = f"{what}: {number} is outside {low}..{high}{context}"
        raise UniformError(message, place=place)
    return int(number)


def _parse_number(text: str, kind: str, what: str, context: str, place: str | None) -> float | int:
    if kind in "iu":
        for base in (10, 0):  # base 0 reads 0x1f, 0o17, 0b101
            try:
                return int(text, base)
            except ValueError:
                pass
    try:
        number = float(text)
    except ValueError:
        number = math.nan
    if (
        math.isnan(number)
        and text.strip().lower() != "nan"
        or (kind in "iu" and not math.isfinite(number))
    ):
        raise UniformError(
            f"{what}: {text!r} is not a {_KIND_WORDS[kind]}{context}",
            place=place,
            hint="write numbers like 0.5, 2 or -1e-3" if kind in "fd" else "write e.g. 3",
        )
    return number


def _sampler_path(
    name: str,
    value: object,
    glsl_type: str,
    array_length: int,
    what: str,
    place: str | None,
    base_dir: str | Path | None,
) -> str:
    if array_length != 1:
        raise UniformError(
            f"{what}: arrays of samplers cannot be set from file paths",
            place=place,
            hint="use one sampler uniform per texture",
        )
    if not isinstance(value, (str, os.PathLike)) or not str(value).strip():
        raise UniformError(
            f"{what}: expected the path of an image file, got {_show(value)}",
            place=place,
            hint=f"write e.g. --set {name}=textures/bricks.png",
        )
    file, options = split_sampler_value(str(value), place=place)
    _check_options_fit(options, glsl_type, what, str(value), place)
    path = Path(file)
    if base_dir is not None and not path.is_absolute():
        path = Path(base_dir) / path
    suffix = f":{options.text()}" if options.text() else ""
    if glsl_type == "samplerCube" and path.is_dir():
        from shaderworks.io.images import find_cube_faces

        try:
            find_cube_faces(path)  # six faces by one of the usual namings
        except InputError as exc:
            raise InputError(
                f"{what}: {path} is not a regular file (a folder), and not a cube-map "
                f"folder: {exc.message}",
                place=place,
                hint=exc.hint,
            ) from None
        return str(path) + suffix
    if path.exists() and not path.is_file():
        raise InputError(
            f"{what}: {path} is not a regular file ({file_kind(path.stat().st_mode)})",
            place=place,
            hint="give an image file (PNG, JPEG, EXR...) or a .npy array"
            + (
                "; or a folder of six face images (px.png, nx.png, py.png, ny.png, pz.png, nz.png)"
                if glsl_type == "samplerCube"
                else ""
            ),
        )
    if not path.is_file():
        raise InputError(
            f"image file for {name} not found: {str(path)!r}"
            + (" (it is a folder)" if path.is_dir() else ""),
            place=place,
            hint="check the path; relative paths start in "
            + (str(base_dir) if base_dir is not None else "the current folder"),
        )
    return str(path) + suffix


def _check_options_fit(
    options: SamplerOptions, glsl_type: str, what: str, text: str, place: str | None
) -> None:
    """Refuse options the sampler's texture kind has no use for (they would do nothing)."""
    unused = []
    if glsl_type.startswith("samplerCube") and options.wrap != "repeat":
        unused.append(f"wrap={options.wrap}")  # a cube map is sampled by direction
    if ("Cube" in glsl_type or "3D" in glsl_type) and options.flip != "none":
        unused.append(f"flip={options.flip}")
    if unused:
        raise UniformError(
            f"{what}: {', '.join(unused)} does nothing for a {glsl_type} (in {text!r})",
            place=place,
            hint="a samplerCube takes filter= and mipmap, a sampler3D wrap=, filter= and mipmap",
        )


def describe_types() -> str:
    """A one-line list of settable GLSL types, for help texts and hints."""
    plain = [t for t in GLSL_TYPES if GLSL_TYPES[t][0] != "s"]
    return ", ".join(plain) + ", and sampler types (file paths)"
