"""The ``shaderworks.toml`` file format as pydantic v2 models, and its JSON Schema.

:class:`ProjectFile` is the file as written: every table is a model with
``extra="forbid"``, every value has its type (strict: TOML's ``"10"`` is not an integer),
its range and a description, and validators check what types cannot say: colours, names,
files (inside the project folder, when the folder is given as validation context
``{"root": folder}``), and the cross-references between tables (a pass samples a target an
earlier pass draws, an attachment that exists, a square cube target...).

Pydantic's :class:`~pydantic.ValidationError` is translated by :func:`project_error` into
the project's :class:`~shaderworks.errors.ProjectError` with today's wording: the key path
(``passes[1].cull``), the bad value, what is accepted, and a did-you-mean or an example
as the hint. Validators raise :func:`_bad` errors that already carry that wording.

:func:`json_schema` exports the schema for TOML editors (Taplo / Even Better TOML:
``#:schema ./shaderworks.schema.json`` on the file's first line, or a ``[[schema]]`` rule).
The schema describes the canonical spelling: lower-case names (the loader also accepts
``"ALPHA"``) and GL names for the geometry-shader parameters.
"""

from __future__ import annotations

import json
import math
import os
import re
from collections.abc import Iterable, Mapping
from enum import Enum
from pathlib import Path
from types import UnionType
from typing import Annotated, Any, ClassVar, Union, get_args, get_origin

import annotated_types
from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    PrivateAttr,
    ValidationError,
    ValidationInfo,
    WithJsonSchema,
    field_validator,
    model_validator,
)
from pydantic.fields import FieldInfo
from pydantic.json_schema import GenerateJsonSchema, JsonSchemaValue
from pydantic_core import PydanticCustomError, core_schema

from shaderworks.errors import ProjectError, did_you_mean
from shaderworks.vocabulary import (
    BUILTIN_MESHES as _SCENE_MESHES,
)
from shaderworks.vocabulary import (
    COLOR_FORMATS,
    DEFAULT_COLOR_FORMAT,
    GEOMETRY_INPUTS,
    GEOMETRY_OUTPUTS,
    MAX_COLOR_ATTACHMENTS,
    MAX_GEOMETRY_VERTICES_OUT,
    MAX_LAYERS,
    MAX_SIZE,
    MESH_FORMATS,
    NO_MESH,
    PRIMITIVE_CLASS,
    PRIMITIVES,
    STAGE_MACROS,
    STAGES,
    BlendMode,
    ColorFormatName,
    CullMode,
    GeometryInput,
    GeometryOutput,
    Primitive,
    StageName,
    TextureFilter,
    TextureKind,
    TextureWrap,
)

SCREEN = "screen"
PREVIOUS = "previous"
"""The input suffix that reads a feedback target's previous frame: ``"bufA.previous"``."""
BUILTIN_MESHES: tuple[str, ...] = (*_SCENE_MESHES, NO_MESH)
"""Mesh names that are not files. "quad" is the fullscreen quad, "none" draws no attributes."""
MAX_INT = 2**31 - 1
MAX_VERTEX_COUNT = 2**20
"""Most vertices a ``mesh = "none"`` pass draws: its dummy vertex arrays (48 bytes a
vertex, plus the work of building them) take about 300 MB at this count."""

_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_-]*")  # pass, target, texture names: no dots
_NAME_PATTERN = "^" + _NAME.pattern + "$"
_BARE_KEY = re.compile(r"[A-Za-z0-9_-]+")
_HEX = re.compile(r"#([0-9a-fA-F]{6}|[0-9a-fA-F]{8})")
_ERROR = "shaderworks"

# -- message helpers -----------------------------------------------------------------------


def key_path(parent: str, name: str | int) -> str:
    """Join a key path: 'passes[1]' + 'cull', 'targets' + 'my target' -> 'targets."my target"'."""
    if isinstance(name, int):
        return f"{parent}[{name}]"
    part = name if _BARE_KEY.fullmatch(name) else json.dumps(name)
    return f"{parent}.{part}" if parent else part


def _path(loc: Iterable[str | int]) -> str:
    out = ""
    for part in loc:
        out = key_path(out, part)
    return out


def show(value: object) -> str:
    """A value written the TOML way, shortened for messages."""

    def render(v: object) -> str:
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, str):
            return json.dumps(v, ensure_ascii=False)
        if isinstance(v, (list, tuple)):
            return "[" + ", ".join(render(x) for x in v) + "]"
        if isinstance(v, dict):
            return "{ " + ", ".join(f"{k} = {render(x)}" for k, x in v.items()) + " }"
        return str(v)

    text = render(value)
    return text if len(text) <= 70 else text[:67] + "..."


def kind_of(value: object) -> str:
    """'an integer', 'a table'...: how TOML calls the type of ``value``."""
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, int):
        return "an integer"
    if isinstance(value, float):
        return "a float"
    if isinstance(value, str):
        return "a string"
    if isinstance(value, list):
        return "an array"
    if isinstance(value, dict):
        return "a table"
    return "a date/time"


def suggest(word: str, choices: Iterable[str]) -> str | None:
    """did_you_mean, plus prefixes: difflib alone misses 'add' -> 'additive'."""
    choices = list(choices)
    hint = did_you_mean(word, choices)
    if hint or len(word) < 2:
        return hint
    close = [c for c in choices if c.lower().startswith(word.lower())][:3]
    return ("did you mean " + " or ".join(repr(c) for c in close) + "?") if close else None


def listing(choices: Iterable[str]) -> str:
    return ", ".join(choices)


def _bad(
    message: str,
    hint: str | None = None,
    *,
    sub: tuple[str | int, ...] = (),
    at: str | None = None,
    example: bool = False,
) -> PydanticCustomError:
    """An error with the final wording. ``sub`` extends the key path below the value being
    validated, ``at`` replaces it (cross-references); ``example`` asks for the field's
    example as the hint when there is none."""
    return PydanticCustomError(
        _ERROR,
        "{message}",
        {"message": message, "hint": hint, "sub": sub, "at": at, "example": example},
    )


def _is_number(value: object) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


# -- value validators (run before pydantic's own checks, with the project's wording) -------


def _nonblank(value: object) -> object:
    if isinstance(value, str) and not value.strip():
        raise _bad("is empty", example=True)
    return value


def _vector(value: object, size: int, sub: tuple[str | int, ...] = ()) -> list[float]:
    if not isinstance(value, list) or len(value) != size:
        got = f"{len(value)} items" if isinstance(value, list) else kind_of(value)
        raise _bad(
            f"expected an array of {size} numbers, got {got} ({show(value)})", sub=sub, example=True
        )
    for i, item in enumerate(value):
        if not _is_number(item):
            raise _bad(
                f"expected a number, got {kind_of(item)} ({show(item)})",
                sub=(*sub, i),
                example=True,
            )
        if not math.isfinite(item):
            raise _bad(f"{item} is not a finite number", sub=(*sub, i), example=True)
    return [float(v) for v in value]


def _vec3(value: object) -> list[float]:
    return _vector(value, 3)


def _colour(size: int, value: object) -> list[float]:
    """3 or 4 numbers in 0..inf, or '#rrggbb[aa]'; returns ``size`` components."""
    if isinstance(value, str):
        match = _HEX.fullmatch(value.strip())
        if not match:
            raise _bad(
                f"{show(value)} is not a colour; accepted: #rrggbb, #rrggbbaa or numbers",
                example=True,
            )
        digits = match.group(1)
        channels = [int(digits[i : i + 2], 16) / 255.0 for i in range(0, len(digits), 2)]
    elif isinstance(value, list) and len(value) in (3, 4):
        channels = _vector(value, len(value))
    else:
        raise _bad(
            f'expected a colour (3 or 4 numbers, or "#rrggbb"), got {kind_of(value)} '
            f"({show(value)})",
            example=True,
        )
    if any(c < 0 for c in channels):
        raise _bad(f"colour components cannot be negative ({show(value)})")
    if size == 3 and len(channels) == 4:
        raise _bad(f"expected 3 colour components, got 4 ({show(value)})", example=True)
    if size == 4 and len(channels) == 3:
        channels.append(1.0)
    return channels


def _clear(value: object) -> bool | list[float]:
    return value if isinstance(value, bool) else _colour(4, value)


def _size(value: object) -> list[int]:
    if not isinstance(value, list) or len(value) != 2:
        got = f"{len(value)} items" if isinstance(value, list) else kind_of(value)
        raise _bad(f"expected [width, height], got {got} ({show(value)})", example=True)
    for i, item in enumerate(value):
        if isinstance(item, bool) or not isinstance(item, int):
            raise _bad(
                f"expected a whole number of pixels, got {kind_of(item)} ({show(item)})",
                sub=(i,),
                example=True,
            )
        if not 1 <= item <= MAX_SIZE:
            side = ("width", "height")[i]
            raise _bad(
                f"{side} {item} is out of range ({show(value)}); accepted: 1..{MAX_SIZE} pixels",
                example=True,
            )
    return value


def _choice(enum: type[Enum], what: str, *, gl: bool = False) -> BeforeValidator:
    """Case-insensitive names; ``gl`` also takes GL spellings like GL_TRIANGLE_STRIP(_EXT)."""
    values = tuple(m.value for m in enum)

    def check(value: object) -> Enum:
        if not isinstance(value, str):
            raise _bad(f"expected a string, got {kind_of(value)} ({show(value)})", example=True)
        if not value.strip():
            raise _bad("is empty", example=True)
        text = value.strip().lower()
        if gl:
            text = re.sub(r"_(ext|arb)$", "", re.sub(r"^gl_", "", text))
        if text not in values:
            raise _bad(
                f"{show(value)} is not a valid {what}; accepted: {listing(values)}"
                + (" (or GL names like GL_POINTS)" if gl else ""),
                suggest(text, values),
            )
        return enum(text)

    return BeforeValidator(check)


def check_name(value: object, what: str, sub: tuple[str | int, ...] = ()) -> str:
    """A pass, target, texture or attachment name: letters, digits, '_' and '-', no dots."""
    if not isinstance(value, str):
        raise _bad(f"expected a string, got {kind_of(value)} ({show(value)})", sub=sub)
    if not _NAME.fullmatch(value):
        raise _bad(
            f"{show(value)} is not a valid {what} name",
            "use letters, digits, '_' and '-', starting with a letter or '_' (no dots: "
            "'.' separates a target from its attachment)",
            sub=sub,
        )
    return value


def _identifier(name: str, what: str, sub: tuple[str | int, ...]) -> str:
    if not _IDENT.fullmatch(name):
        raise _bad(
            f"{name!r} is not a valid GLSL {what} name",
            "GLSL names are letters, digits and '_', not starting with a digit",
            sub=sub,
        )
    if name.startswith("gl_"):
        raise _bad(f"{name!r}: names starting with gl_ are reserved by GLSL", sub=sub)
    return name


def _named_tables(what: str) -> BeforeValidator:
    """Checks the names of a table of tables ([targets.NAME], [textures.NAME])."""

    def check(value: object) -> object:
        if isinstance(value, dict):
            for name in value:
                check_name(name, what, (name,))
        return value

    return BeforeValidator(check)


def _raw_uniforms(value: object) -> object:
    """A [uniforms] table: names -> raw values; sub-tables are struct members."""
    if not isinstance(value, dict):
        return value  # pydantic reports "expected a table"

    def walk(table: dict[str, Any], sub: tuple[str | int, ...]) -> None:
        for name, item in table.items():
            here = (*sub, name)
            _identifier(name, "uniform", here)
            if isinstance(item, dict):
                walk(item, here)
            else:
                check_raw(item, here)

    def check_raw(item: object, here: tuple[str | int, ...]) -> None:
        if isinstance(item, list):
            if not item:
                raise _bad(
                    "is an empty array", "give the value's numbers, e.g. [1.0, 0.3, 0.2]", sub=here
                )
            for i, element in enumerate(item):
                if isinstance(element, dict):
                    raise _bad(
                        "arrays of tables are not uniform values",
                        "set struct members by name, e.g. Lights.color",
                        sub=(*here, i),
                    )
                check_raw(element, (*here, i))
        elif not isinstance(item, (bool, int, float, str)):
            raise _bad(
                f"expected a number, boolean, string or array, got {kind_of(item)} ({show(item)})",
                "write e.g. [1.0, 0.3, 0.2]",
                sub=here,
            )

    walk(value, ())
    return value


def _defines(value: object) -> object:
    if not isinstance(value, dict):
        return value
    for name, item in value.items():
        here = (name,)
        _identifier(name, "macro", here)
        if name in STAGE_MACROS.values() or name.startswith("__"):
            raise _bad(f"{name!r} is reserved: the runner defines it", sub=here)
        if isinstance(item, str) and "\n" in item:
            raise _bad("a define cannot span lines", sub=here)
        if not isinstance(item, (bool, int, float, str)):
            raise _bad(
                f"expected a number, boolean or string, got {kind_of(item)} ({show(item)})",
                f"write e.g. {name} = 2",
                sub=here,
            )
    return value


def _inputs(value: object) -> object:
    if not isinstance(value, dict):
        return value
    out = {}
    for sampler, item in value.items():
        here = (sampler,)
        _identifier(sampler, "sampler uniform", here)
        if not isinstance(item, str):
            raise _bad(
                f"expected a string, got {kind_of(item)} ({show(item)})",
                f'write e.g. {sampler} = "gbuffer.position"',
                sub=here,
            )
        if not item.strip():
            raise _bad("is empty", f'write e.g. {sampler} = "gbuffer.position"', sub=here)
        out[sampler] = item.strip()
    return out


def _capture(value: object) -> object:
    if not isinstance(value, list) or not value:
        raise _bad(
            f"expected a non-empty array of varying names, got {kind_of(value)} ({show(value)})",
            example=True,
        )
    seen: list[str] = []
    for i, item in enumerate(value):
        if not isinstance(item, str):
            raise _bad(f"expected a string, got {kind_of(item)} ({show(item)})", sub=(i,))
        if item != "gl_Position":
            _identifier(item, "varying", (i,))
        if item in seen:
            raise _bad(f"{item!r} is listed twice", sub=(i,))
        seen.append(item)
    return value


def _colors(value: object) -> object:
    """Attachments: a table name -> format (ordered), or a list of names (rgba32f each)."""
    if isinstance(value, list):
        pairs = []
        for i, item in enumerate(value):
            if not isinstance(item, str):
                raise _bad(
                    f"expected a string, got {kind_of(item)} ({show(item)})",
                    'write e.g. "color"',
                    sub=(i,),
                )
            pairs.append((item, DEFAULT_COLOR_FORMAT, (i,)))
    elif isinstance(value, dict):
        pairs = [(name, fmt, (name,)) for name, fmt in value.items()]
    else:
        raise _bad(
            f"expected a table of attachment = format, got {kind_of(value)} ({show(value)})",
            example=True,
        )
    if not pairs:
        raise _bad("a target needs at least one colour attachment", example=True)
    if len(pairs) > MAX_COLOR_ATTACHMENTS:
        raise _bad(
            f"{len(pairs)} colour attachments; at most {MAX_COLOR_ATTACHMENTS} are supported"
        )
    out: dict[str, Enum] = {}
    formats = tuple(COLOR_FORMATS)
    for name, fmt, sub in pairs:
        check_name(name, "attachment", sub)
        if name == "depth":
            raise _bad("'depth' names the depth texture; set depth = true instead", sub=sub)
        if name in out:
            raise _bad(f"attachment {name!r} appears twice", sub=sub)
        if not isinstance(fmt, str):
            raise _bad(f"expected a string, got {kind_of(fmt)} ({show(fmt)})", sub=sub)
        text = fmt.strip().lower()
        if text not in formats:
            raise _bad(
                f"{show(fmt)} is not a valid colour format; accepted: {listing(formats)}",
                suggest(text, formats),
                sub=sub,
            )
        out[name] = ColorFormatName(text)
    return out


# -- files ---------------------------------------------------------------------------------


def resolve_file(root: Path, text: str) -> Path:
    """The absolute path a project file names (``<shaderworks/...>``: the built-in library)."""
    if text.startswith("<shaderworks/") and text.endswith(">"):
        from shaderworks.glsl.source import library_root

        library = library_root().resolve()
        return Path(os.path.normpath(library / text[len("<shaderworks/") : -1]))
    return Path(os.path.normpath(root / text))


def check_file(
    root: Path, text: str, suffixes: Iterable[str] | None = None, sub: tuple[str | int, ...] = ()
) -> Path:
    """A path relative to the project folder that exists and stays inside it."""
    path = resolve_file(root, text)
    if text.startswith("<shaderworks/") and text.endswith(">"):
        from shaderworks.glsl.source import library_root

        library = library_root().resolve()
        if os.path.commonpath([path, library]) != str(library) or not path.is_file():
            raise _bad(f"no library file {show(text)}", f"library files are in {library}", sub=sub)
        return path
    if os.path.commonpath([path, root]) != str(root):
        raise _bad(
            f"{show(text)} is outside the project folder {root}",
            "keep every file inside the project folder and use a relative path like "
            f'"{Path(text).name}"',
            sub=sub,
        )
    if suffixes is not None:
        suffixes = tuple(suffixes)
        if path.suffix.lower() not in suffixes:
            raise _bad(
                f"{show(text)} has an unsupported suffix; accepted: {listing(suffixes)}", sub=sub
            )
    if not path.is_file():
        if path.is_dir():
            raise _bad(f"{show(text)} is a folder, expected a file", sub=sub)
        hint = None
        if path.parent.is_dir():
            hint = suggest(path.name, [p.name for p in path.parent.iterdir()])
        raise _bad(
            f"file not found: {show(text)} (looked for {path})",
            hint or f"paths are relative to the project folder {root}",
            sub=sub,
        )
    return path


def _root(info: ValidationInfo) -> Path | None:
    """The project folder from the validation context; None: file checks are skipped."""
    context = info.context if isinstance(info.context, Mapping) else None
    root = context.get("root") if context else None
    return Path(root) if root is not None else None


def _shader_file(value: str, info: ValidationInfo) -> str:
    root = _root(info)
    if root is not None:
        check_file(root, value)
    return value


def _texture_suffixes() -> tuple[str, ...]:
    from shaderworks.io.images import TEXTURE_SUFFIXES

    return tuple(TEXTURE_SUFFIXES)


# -- annotated value types -----------------------------------------------------------------

_NUMBER_ITEM = Annotated[float, Field(allow_inf_nan=False)]
Vec3 = Annotated[list[_NUMBER_ITEM], Field(min_length=3, max_length=3), BeforeValidator(_vec3)]
Text = Annotated[str, Field(min_length=1), BeforeValidator(_nonblank)]
Name = Annotated[str, Field(pattern=_NAME_PATTERN)]
ShaderFile = Annotated[Text, Field(description="a shader file")]
Size = Annotated[
    list[Annotated[int, Field(ge=1, le=MAX_SIZE)]],
    Field(min_length=2, max_length=2),
    BeforeValidator(_size),
]
_HEX_SCHEMA = {"type": "string", "pattern": r"^\s*#([0-9a-fA-F]{6}|[0-9a-fA-F]{8})\s*$"}
_RGB_SCHEMA = {"type": "string", "pattern": r"^\s*#[0-9a-fA-F]{6}\s*$"}


def _colour_array(low: int, high: int) -> dict[str, Any]:
    return {
        "type": "array",
        "items": {"type": "number", "minimum": 0},
        "minItems": low,
        "maxItems": high,
    }


Colour3 = Annotated[
    list[float],
    BeforeValidator(lambda v: _colour(3, v)),
    WithJsonSchema({"anyOf": [_RGB_SCHEMA, _colour_array(3, 3)]}),
]
ClearColour = Annotated[
    bool | list[float],
    BeforeValidator(_clear),
    WithJsonSchema({"anyOf": [{"type": "boolean"}, _HEX_SCHEMA, _colour_array(3, 4)]}),
]


def _gl_names(values: tuple[str, ...]) -> dict[str, Any]:
    gl = [f"GL_{v.upper()}" for v in values]
    return {"enum": [*values, *gl, *(g + "_EXT" for g in gl)]}


# -- the tables ----------------------------------------------------------------------------


class _Table(BaseModel):
    """A TOML table: unknown keys are errors, values are not converted between types."""

    model_config = ConfigDict(extra="forbid", strict=True)
    needs: ClassVar[Mapping[str, str]] = {}  # required key -> message when it is missing
    example: ClassVar[str] = ""  # the table written in TOML, for hints ("NAME": its key)


class ProjectInfo(_Table):
    """The ``[project]`` table: name, output size, animation length, the saved output."""

    example: ClassVar[str] = '[project] name = "demo"'

    name: Text | None = Field(
        default=None,
        description="The project's name (default: the folder's name).",
        examples=["demo"],
    )
    title: Text | None = Field(
        default=None,
        description="A readable title for the gallery (default: name).",
        examples=["Brick shader"],
    )
    slide: Text | None = Field(
        default=None, description="The lecture slide(s) it implements.", examples=["10-14"]
    )
    description: Text | None = Field(
        default=None, description="A sentence or two for the gallery.", examples=["..."]
    )
    size: Size | None = Field(
        default=None,
        description=f"Output [width, height] in pixels, 1..{MAX_SIZE} each (default [512, 512]).",
        examples=[[800, 600]],
    )
    frames: int = Field(
        default=1, ge=1, le=1_000_000, description="Animation length in frames.", examples=[60]
    )
    fps: float = Field(
        default=30.0,
        gt=0,
        le=1000,
        allow_inf_nan=False,
        description="Frames per second.",
        examples=[30],
    )
    output: Text | None = Field(
        default=None,
        description='What to save: "target", "target.attachment" or "target.depth" (default: '
        "the last drawing pass's target, first colour).",
        examples=["screen"],
    )


class CameraTable(_Table):
    """The ``[camera]`` table: a perspective camera looking from ``eye`` at ``target``."""

    example: ClassVar[str] = "[camera] eye = [0, 0, 3]"

    eye: Vec3 = Field(default=[0.0, 0.0, 3.0], description="Camera position.", examples=[[0, 0, 3]])
    target: Vec3 = Field(
        default=[0.0, 0.0, 0.0], description="The point looked at.", examples=[[0, 0, 0]]
    )
    up: Vec3 = Field(default=[0.0, 1.0, 0.0], description="Up direction.", examples=[[0, 1, 0]])
    fov: float = Field(
        default=45.0,
        gt=0,
        lt=180,
        allow_inf_nan=False,
        description="Vertical field of view, degrees.",
        examples=[45],
    )
    near: float = Field(
        default=0.1,
        gt=0,
        allow_inf_nan=False,
        description="Near plane distance.",
        examples=[0.1],
    )
    far: float = Field(
        default=100.0,
        gt=0,
        allow_inf_nan=False,
        description="Far plane distance (> near).",
        examples=[100],
    )
    turntable: bool = Field(
        default=False, description="Orbit the eye 360 degrees about `up` over the animation."
    )

    @model_validator(mode="after")
    def _view(self) -> CameraTable:
        if self.far <= self.near:
            raise _bad(
                f"far ({self.far:g}) must be greater than near ({self.near:g})",
                "e.g. near = 0.1, far = 100",
                sub=("far",),
            )
        view = [t - e for t, e in zip(self.target, self.eye, strict=True)]
        length = math.sqrt(sum(v * v for v in view))
        if length == 0:
            raise _bad(f"the camera looks from {show(self.eye)} at the same point", sub=("target",))
        up = self.up
        cross = (
            view[1] * up[2] - view[2] * up[1],
            view[2] * up[0] - view[0] * up[2],
            view[0] * up[1] - view[1] * up[0],
        )
        up_length = math.sqrt(sum(u * u for u in up))
        if math.sqrt(sum(c * c for c in cross)) < 1e-9 * length * max(up_length, 1e-30):
            raise _bad(
                f"up {show(up)} is zero or points along the view direction",
                "use an up vector at an angle to the view, e.g. [0, 1, 0] or [0, 0, 1]",
                sub=("up",),
            )
        return self


class LightTable(_Table):
    """One ``[[lights]]`` entry; the first feeds the LightPos / LightColor uniforms."""

    example: ClassVar[str] = "[[lights]] position = [2, 2, 4]"

    needs: ClassVar[Mapping[str, str]] = {"position": "a light needs a position"}
    position: Vec3 = Field(description="World-space position.", examples=[[2, 2, 4]])
    color: Colour3 = Field(
        default=[1.0, 1.0, 1.0],
        description='Colour: 3 numbers or "#rrggbb".',
        examples=[[1, 1, 1]],
    )
    intensity: float = Field(
        default=1.0,
        ge=0,
        allow_inf_nan=False,
        description="Multiplies the colour.",
        examples=[1.0],
    )


class TextureTable(_Table):
    """A ``[textures.NAME]`` table: an image (2d), a ``.npy`` volume (3d) or a cube map."""

    example: ClassVar[str] = '[textures.NAME] file = "NAME.png"'

    kind: Annotated[TextureKind, _choice(TextureKind, "texture kind")] | None = Field(
        default=None,
        description='"2d" (image or .npy), "3d" (.npy of D,H,W[,C]) or "cube"; default "2d", '
        'or "cube" when faces or equirect is given.',
        examples=["2d"],
    )
    file: Text | None = Field(
        default=None, description="The image (2d) or .npy volume (3d).", examples=["noise.png"]
    )
    faces: list[Text] | None = Field(
        default=None,
        min_length=6,
        max_length=6,
        description="Cube map: six images, +x, -x, +y, -y, +z, -z.",
        examples=[["px.png", "nx.png", "py.png", "ny.png", "pz.png", "nz.png"]],
    )
    equirect: Text | None = Field(
        default=None,
        description="Cube map: one latitude-longitude image instead of faces.",
        examples=["sky.exr"],
    )
    filter: Annotated[TextureFilter, _choice(TextureFilter, "filter")] = Field(
        default=TextureFilter.LINEAR, description="linear | nearest | mipmap.", examples=["linear"]
    )
    wrap: Annotated[TextureWrap, _choice(TextureWrap, "wrap mode")] | None = Field(
        default=None,
        description="repeat | clamp | mirror; default repeat (clamp for cube maps).",
        examples=["repeat"],
    )

    @model_validator(mode="before")
    @classmethod
    def _shape(cls, data: object) -> object:
        """Which keys go together, checked before the values (as the messages read best)."""
        if not isinstance(data, dict):
            return data
        kind = data.get("kind")
        if isinstance(kind, str):
            kind = kind.strip().lower()
            if kind not in {k.value for k in TextureKind}:
                return data  # the kind's own message comes first
        elif kind is not None:
            return data
        else:
            kind = "cube" if ("faces" in data or "equirect" in data) else "2d"
        if kind == "cube":
            if "file" in data:
                raise _bad(
                    'a cube map takes faces = [6 images] or equirect = "image", not file',
                    sub=("file",),
                )
            if ("faces" in data) == ("equirect" in data):
                raise _bad(
                    "a cube map needs exactly one of faces (6 images: +x, -x, +y, -y, +z, -z) "
                    "or equirect (one latitude-longitude image)",
                    'write e.g. equirect = "sky.exr"',
                )
            faces = data.get("faces")
            if "faces" in data and (not isinstance(faces, list) or len(faces) != 6):
                got = f"{len(faces)} items" if isinstance(faces, list) else kind_of(faces)
                raise _bad(
                    f"expected 6 images (+x, -x, +y, -y, +z, -z), got {got}",
                    'write e.g. faces = ["px.png", "nx.png", "py.png", "ny.png", '
                    '"pz.png", "nz.png"]',
                    sub=("faces",),
                )
        else:
            for extra in ("faces", "equirect"):
                if extra in data:
                    raise _bad(
                        f"only cube maps take {extra}, this texture is kind = {show(kind)}",
                        'set kind = "cube" or use file = "..."',
                        sub=(extra,),
                    )
            if "file" not in data:
                raise _bad("a texture needs a file", 'write e.g. file = "texture.png"')
        return data

    @property
    def resolved_kind(self) -> str:
        if self.kind is not None:
            return self.kind.value
        return "cube" if (self.faces is not None or self.equirect is not None) else "2d"

    @model_validator(mode="after")
    def _files(self, info: ValidationInfo) -> TextureTable:
        root = _root(info)
        if root is None:
            return self
        images = _texture_suffixes()
        if self.faces is not None:
            for i, face in enumerate(self.faces):
                check_file(root, face, images, ("faces", i))
        if self.equirect is not None:
            check_file(root, self.equirect, images, ("equirect",))
        if self.file is not None:
            suffixes = (".npy",) if self.resolved_kind == "3d" else images
            check_file(root, self.file, suffixes, ("file",))
        return self


class TargetTable(_Table):
    """A ``[targets.NAME]`` table: an off-screen render target (colour attachments, depth)."""

    example: ClassVar[str] = '[targets.NAME] colors = { color = "rgba16f" }'

    size: Size | None = Field(
        default=None,
        description="[width, height] (default: project.size).",
        examples=[[800, 600]],
    )
    scale: float | None = Field(
        default=None,
        gt=0,
        le=16,
        allow_inf_nan=False,
        description="Instead of size: a factor of project.size, rounded, at least 1 pixel.",
        examples=[0.5],
    )
    colors: (
        Annotated[
            dict[Name, ColorFormatName] | list[Name],
            Field(min_length=1, max_length=MAX_COLOR_ATTACHMENTS),
            BeforeValidator(_colors),
        ]
        | None
    ) = Field(
        default=None,
        description="Ordered colour attachments (MRT, location = order): name = format, or a "
        f'list of names ({DEFAULT_COLOR_FORMAT} each); default one "color", '
        f"{DEFAULT_COLOR_FORMAT}. Formats: {listing(COLOR_FORMATS)}.",
        examples=[{"position": "rgba32f", "normal": "rgba16f"}],
    )
    depth: bool = Field(default=True, description='A depth texture, sampled as "NAME.depth".')
    layers: int | None = Field(
        default=None,
        ge=1,
        le=MAX_LAYERS,
        description="> 1: a layered target (texture array) written through gl_Layer.",
        examples=[6],
    )
    cube: bool = Field(
        default=False,
        description="A cube-map target (6 layers, square), sampled as samplerCube.",
    )
    feedback: bool = Field(
        default=False,
        description="Keep the previous frame (ping-pong: two textures swapped each frame). "
        "A pass drawing into this target may sample it and reads the previous frame's "
        'content, as does any pass before its first writer or any input "NAME.previous" '
        '/ "NAME.ATTACHMENT.previous"; frame 0 reads the first writer\'s clear colour '
        "(zeros when it keeps).",
    )

    @model_validator(mode="before")
    @classmethod
    def _one_size(cls, data: object) -> object:
        if isinstance(data, dict) and "size" in data and "scale" in data:
            raise _bad("give size or scale, not both")
        return data

    @model_validator(mode="after")
    def _cube(self) -> TargetTable:
        if self.cube and self.layers is not None and self.layers != 6:
            raise _bad(
                f"a cube target has 6 layers, not {self.layers}",
                "leave layers out",
                sub=("layers",),
            )
        if self.feedback and (self.cube or (self.layers or 1) > 1):
            raise _bad(
                "feedback targets are 2D: a layered or cube target cannot keep its previous frame",
                "leave feedback out, or draw into a 2D target",
                sub=("feedback",),
            )
        if self.feedback and PREVIOUS in self.attachments:
            raise _bad(
                f"an attachment of a feedback target cannot be called {PREVIOUS!r}: "
                f'"NAME.{PREVIOUS}" reads the previous frame',
                "rename the attachment",
                sub=("colors", PREVIOUS),
            )
        return self

    @property
    def attachments(self) -> dict[str, str]:
        """Attachment name -> format, in location order."""
        if self.colors is None:
            return {"color": DEFAULT_COLOR_FORMAT}
        if isinstance(self.colors, list):
            return dict.fromkeys(self.colors, DEFAULT_COLOR_FORMAT)
        return {name: fmt.value for name, fmt in self.colors.items()}

    def attachment_names(self) -> tuple[str, ...]:
        return tuple(self.attachments) + (("depth",) if self.depth else ())


def _scale(value: object) -> object:
    if isinstance(value, list):
        scale = _vector(value, 3)
    elif _is_number(value):
        if not math.isfinite(value):  # type: ignore[arg-type]
            raise _bad(f"{value} is not a finite number", example=True)
        scale = [float(value)] * 3  # type: ignore[arg-type]
    else:
        raise _bad(f"expected a number, got {kind_of(value)} ({show(value)})", example=True)
    if 0.0 in scale:
        raise _bad(f"a scale of 0 flattens the mesh ({show(value)})", "use a non-zero scale")
    return scale


class ModelTable(_Table):
    """A pass's ``model`` table: ModelToWorldMatrix = T * Rz * Ry * Rx * S (degrees)."""

    example: ClassVar[str] = "model = { rotate = [0, 30, 0] }"

    translate: Vec3 = Field(default=[0.0, 0.0, 0.0], examples=[[0, 0, 0]], description="Offset.")
    rotate: Vec3 = Field(
        default=[0.0, 0.0, 0.0],
        examples=[[0, 30, 0]],
        description="Rotation about x, y, z in degrees (applied x first).",
    )
    scale: Annotated[
        list[float],
        BeforeValidator(_scale),
        WithJsonSchema(
            {
                "anyOf": [
                    {"type": "number"},
                    {"type": "array", "items": {"type": "number"}, "minItems": 3, "maxItems": 3},
                ]
            }
        ),
    ] = Field(default=[1.0, 1.0, 1.0], examples=[1.0], description="A number or 3 (non-zero).")


def _mesh(value: object, info: ValidationInfo) -> object:
    if not isinstance(value, str):
        raise _bad(f"expected a string, got {kind_of(value)} ({show(value)})", example=True)
    if not value.strip():
        raise _bad("is empty", example=True)
    suffix = Path(value).suffix.lower()
    if "/" in value or "\\" in value or suffix:
        if suffix not in MESH_FORMATS:
            raise _bad(
                f"{show(value)} is not a mesh file that can be read; "
                f"accepted suffixes: {listing(MESH_FORMATS)}",
                f"or use a built-in mesh: {listing(BUILTIN_MESHES)}",
            )
        root = _root(info)
        if root is not None:
            check_file(root, value)
        return value
    if value not in BUILTIN_MESHES:
        raise _bad(
            f"unknown built-in mesh {show(value)}; accepted: {listing(BUILTIN_MESHES)}, "
            f"or a file ({listing(MESH_FORMATS)})",
            suggest(value, BUILTIN_MESHES),
        )
    return value


def _pass_name(value: object) -> object:
    return check_name(value, "pass")


def is_mesh_file(mesh: str) -> bool:
    return "/" in mesh or "\\" in mesh or bool(Path(mesh).suffix)


class PassTable(_Table):
    """One ``[[passes]]`` entry; passes run in the order written, every frame."""

    example: ClassVar[str] = '[[passes]] fragment = "main.frag"'

    name: Annotated[str, Field(pattern=_NAME_PATTERN), BeforeValidator(_pass_name)] | None = Field(
        default=None,
        description='Unique pass name (default "pass<index>").',
        examples=["gbuffer"],
    )
    vertex: ShaderFile | None = Field(
        default=None,
        description="Vertex shader file. Without one the pass is fullscreen: the runtime "
        "draws a quad and passes `out vec2 uv` (0..1).",
        examples=["scene.vert"],
    )
    geometry: ShaderFile | None = Field(
        default=None, description="Geometry shader file (optional).", examples=["x.geom"]
    )
    fragment: ShaderFile | None = Field(
        default=None,
        description="Fragment shader file; required unless `capture` is set.",
        examples=["main.frag"],
    )
    shader: ShaderFile | None = Field(
        default=None,
        description="One combined file instead: stages behind #ifdef VERTEX_SHADER / "
        "GEOMETRY_SHADER / FRAGMENT_SHADER.",
        examples=["all.glsl"],
    )
    mesh: Annotated[str, BeforeValidator(_mesh)] = Field(
        default="quad",
        description=f"A built-in mesh ({listing(BUILTIN_MESHES)}) or a mesh file "
        f'({listing(MESH_FORMATS)}). "none" draws `vertex_count` vertices without attributes.',
        examples=["sphere"],
    )
    vertex_count: int | None = Field(
        default=None,
        ge=1,
        le=MAX_VERTEX_COUNT,
        description=f'Vertices to draw with mesh = "none" (at most {MAX_VERTEX_COUNT:,}).',
        examples=[3],
    )
    instances: int = Field(
        default=1,
        ge=1,
        le=MAX_INT,
        description="Instanced drawing (gl_InstanceID).",
        examples=[10],
    )
    primitive: Annotated[Primitive, _choice(Primitive, "primitive")] = Field(
        default=Primitive("triangles"),
        description=f"Draw primitive: {listing(PRIMITIVES)}.",
        examples=["triangles"],
    )
    target: Text = Field(
        default=SCREEN,
        description='The target drawn into (default "screen").',
        examples=["screen"],
    )
    clear: ClearColour | None = Field(
        default=None,
        description='Clear colour (3 or 4 numbers, or "#rrggbb[aa]"), or false to keep. '
        "Default: the first pass into a target clears it to [0, 0, 0, 0], later ones keep.",
        examples=[[0, 0, 0, 1]],
    )
    clear_depth: bool | None = Field(default=None, description="Default: like clear.")
    depth_test: bool | None = Field(
        default=None,
        description="Default: true when the target has depth, false in fullscreen passes.",
    )
    depth_write: bool | None = Field(default=None, description="Default: depth_test.")
    cull: Annotated[CullMode, _choice(CullMode, "cull mode")] = Field(
        default=CullMode.NONE, description="none | back | front.", examples=["none"]
    )
    blend: Annotated[BlendMode, _choice(BlendMode, "blend mode")] = Field(
        default=BlendMode.NONE,
        description="none | alpha | additive | multiply.",
        examples=["none"],
    )
    inputs: Annotated[dict[str, str], BeforeValidator(_inputs)] = Field(
        default_factory=dict,
        description='Sampler uniform -> texture name, "target.attachment", "target.depth" or '
        '"target" (its first colour). A target must be drawn by an earlier pass.',
        examples=[{"gPosition": "gbuffer.position", "noiseTex": "noise"}],
    )
    uniforms: Annotated[dict[str, Any], BeforeValidator(_raw_uniforms)] = Field(
        default_factory=dict,
        description="Overrides [uniforms] for this pass.",
        examples=[{"radius": 0.5}],
    )
    defines: Annotated[dict[str, bool | int | float | str], BeforeValidator(_defines)] = Field(
        default_factory=dict,
        description="Added to (and override) [defines].",
        examples=[{"SAMPLES": 16}],
    )
    model: ModelTable | None = Field(
        default=None,
        description="Model transform: translate, rotate (degrees), scale.",
        examples=[{"rotate": [0, 30, 0]}],
    )
    geometry_input: (
        Annotated[
            GeometryInput,
            _choice(GeometryInput, "geometry input", gl=True),
            WithJsonSchema(_gl_names(GEOMETRY_INPUTS)),
        ]
        | None
    ) = Field(
        default=None,
        description="Legacy GL_EXT_geometry_shader4: GL_GEOMETRY_INPUT_TYPE.",
        examples=["points"],
    )
    geometry_output: (
        Annotated[
            GeometryOutput,
            _choice(GeometryOutput, "geometry output", gl=True),
            WithJsonSchema(_gl_names(GEOMETRY_OUTPUTS)),
        ]
        | None
    ) = Field(
        default=None,
        description="Legacy GL_EXT_geometry_shader4: GL_GEOMETRY_OUTPUT_TYPE.",
        examples=["triangle_strip"],
    )
    geometry_vertices_out: int | None = Field(
        default=None,
        ge=1,
        le=MAX_GEOMETRY_VERTICES_OUT,
        description="Legacy GL_EXT_geometry_shader4: GL_GEOMETRY_VERTICES_OUT.",
        examples=[4],
    )
    capture: Annotated[list[str], Field(min_length=1), BeforeValidator(_capture)] | None = Field(
        default=None,
        description="Transform-feedback varyings to record.",
        examples=[["out_pos"]],
    )

    _stages: tuple[StageName, ...] = PrivateAttr(default=())

    @field_validator("vertex", "geometry", "fragment", "shader")
    @classmethod
    def _exists(cls, value: str | None, info: ValidationInfo) -> str | None:
        return None if value is None else _shader_file(value, info)

    @model_validator(mode="after")
    def _scan(self, info: ValidationInfo) -> PassTable:
        separate = [s for s in STAGES if getattr(self, s) is not None]
        if self.shader is not None:
            if separate:
                raise _bad(
                    "give either shader (one combined file) or vertex/geometry/fragment "
                    "files, not both",
                    sub=(separate[0],),
                )
            root = _root(info)
            self._stages = scan_stages(resolve_file(root, self.shader)) if root else STAGES
        else:
            self._stages = tuple(separate)
        return self

    @property
    def stages(self) -> tuple[StageName, ...]:
        """The stages this pass compiles, in pipeline order (scanned for a combined file)."""
        return self._stages


def scan_stages(path: Path) -> tuple[StageName, ...]:
    """Which stages a combined shader file has, from the stage macros it tests."""
    from shaderworks.glsl.source import stages_in

    try:
        text = path.read_text(encoding="utf-8", errors="replace")
    except OSError as exc:
        raise _bad(f"cannot read {path}: {exc.strerror}", sub=("shader",)) from exc
    found = stages_in(text)
    stages = tuple(s for s in STAGES if s in found)
    if not stages:
        raise _bad(
            f"{path.name} tests none of {', '.join(STAGE_MACROS.values())}",
            "put each stage behind #ifdef VERTEX_SHADER ... #endif (and so on), "
            "or use vertex = / fragment = with separate files",
            sub=("shader",),
        )
    return stages


class ProjectFile(_Table):
    """``shaderworks.toml``: a shaderworks project (shaders, meshes, textures, passes)."""

    model_config = ConfigDict(title="shaderworks.toml")

    project: ProjectInfo = Field(
        default_factory=ProjectInfo, description="Name, output size, animation, saved output."
    )
    camera: CameraTable | None = Field(
        default=None,
        description="A perspective camera; without it the runner frames the first pass's mesh "
        "from +z.",
    )
    lights: list[LightTable] = Field(
        default_factory=list,
        description="Lights; the first feeds LightPos / LightColor.",
        examples=[[{"position": [2, 2, 4]}]],
    )
    uniforms: Annotated[dict[str, Any], BeforeValidator(_raw_uniforms)] = Field(
        default_factory=dict,
        description="Raw uniform values for every pass, coerced to the declared GLSL types; "
        'sub-tables are struct members ("Light.color").',
        examples=[{"radius": 0.5}],
    )
    defines: Annotated[dict[str, bool | int | float | str], BeforeValidator(_defines)] = Field(
        default_factory=dict,
        description="Preprocessor defines for every pass (booleans become 1 / 0). "
        f"{', '.join(STAGE_MACROS.values())} are reserved.",
        examples=[{"QUALITY": 2}],
    )
    textures: Annotated[dict[Name, TextureTable], _named_tables("texture")] = Field(
        default_factory=dict,
        description="Textures by name.",
        examples=[{"noise": {"file": "noise.png"}}],
    )
    targets: Annotated[dict[Name, TargetTable], _named_tables("target")] = Field(
        default_factory=dict,
        description='Off-screen render targets by name ("screen" is built in).',
        examples=[{"scene": {"colors": {"color": "rgba16f"}}}],
    )
    passes: list[PassTable] = Field(
        min_length=1, description="The render passes, run in the order written, every frame."
    )

    @model_validator(mode="after")
    def _references(self, info: ValidationInfo) -> ProjectFile:
        project_size = tuple(self.project.size or (512, 512))
        for name, target in self.targets.items():
            _check_target(name, target, project_size, self.textures)
        names = [p.name or f"pass{i}" for i, p in enumerate(self.passes)]
        declared = [SCREEN, *self.targets]
        for index, render_pass in enumerate(self.passes):
            key = key_path("passes", index)
            if names[index] in names[:index]:
                first = names.index(names[index])
                raise _bad(
                    f"pass name {names[index]!r} is already used by passes[{first}]",
                    "give every pass its own name",
                    at=key_path(key, "name"),
                )
            if render_pass.target not in declared:
                raise _bad(
                    f"unknown target {show(render_pass.target)}; declared: {listing(declared)}",
                    suggest(render_pass.target, declared)
                    or f'declare it as [targets.{render_pass.target}] or use "screen"',
                    at=key_path(key, "target"),
                )
        pass_targets = [p.target for p in self.passes]
        for index in range(len(self.passes)):
            _check_pass(self, index, names, pass_targets)
        _check_output(self, pass_targets)
        return self


# -- cross-references ----------------------------------------------------------------------


def target_size(target: TargetTable, project_size: tuple[int, ...]) -> tuple[int, int]:
    """A target's size in pixels: its own, a scale of the project's, or the project's."""
    if target.size is not None:
        return (target.size[0], target.size[1])
    if target.scale is not None:
        return (
            max(1, round(project_size[0] * target.scale)),
            max(1, round(project_size[1] * target.scale)),
        )
    return (project_size[0], project_size[1])


def _check_target(
    name: str, target: TargetTable, project_size: tuple[int, ...], textures: Mapping[str, Any]
) -> None:
    key = key_path("targets", name)
    if name == SCREEN:
        raise _bad(
            "'screen' is the built-in final target (project.size, one rgba32f colour + depth)",
            "give your target another name",
            at=key,
        )
    if name in textures:
        raise _bad(f"{name!r} is already a texture name; inputs could not tell them apart", at=key)
    size = target_size(target, project_size)
    if target.scale is not None and max(size) > MAX_SIZE:
        raise _bad(
            f"scale {target.scale:g} makes the target {size[0]}x{size[1]}; "
            f"at most {MAX_SIZE} pixels a side",
            at=key_path(key, "scale"),
        )
    if target.cube and size[0] != size[1]:
        raise _bad(
            f"a cube target must be square, this one is {size[0]}x{size[1]}",
            "write e.g. size = [512, 512]",
            at=key,
        )


def _screen_attachments(targets: Mapping[str, TargetTable], name: str) -> tuple[str, ...]:
    return ("color", "depth") if name == SCREEN else targets[name].attachment_names()


def _check_pass(doc: ProjectFile, index: int, names: list[str], pass_targets: list[str]) -> None:
    p = doc.passes[index]
    key = key_path("passes", index)
    label = f"{key} ({names[index]!r})"
    stages = p.stages
    target_name = pass_targets[index]
    has_depth = True if target_name == SCREEN else doc.targets[target_name].depth
    if "fragment" not in stages and not p.capture:
        raise _bad(
            f"{label} has no fragment shader",
            'add fragment = "file.frag" (or shader = "all.glsl" with #ifdef FRAGMENT_SHADER)',
            at=key,
        )
    if "geometry" in stages and "vertex" not in stages:
        raise _bad(
            f"{label} has a geometry shader but no vertex shader",
            'add vertex = "file.vert"',
            at=key,
        )
    fullscreen = "vertex" not in stages
    if fullscreen and p.mesh != "quad":
        raise _bad(
            f"{label} has no vertex shader, so it draws a fullscreen quad, not {show(p.mesh)}",
            "add a vertex shader to draw a mesh, or remove mesh",
            at=key_path(key, "mesh"),
        )
    if p.mesh == NO_MESH and p.vertex_count is None:
        raise _bad(
            'mesh = "none" needs vertex_count (how many vertices to draw)',
            "e.g. vertex_count = 3",
            at=key,
        )
    if p.vertex_count is not None and p.mesh != NO_MESH:
        raise _bad('vertex_count is only for mesh = "none"', at=key_path(key, "vertex_count"))
    if not has_depth:
        for flag in ("clear_depth", "depth_test", "depth_write"):
            if getattr(p, flag):
                raise _bad(
                    f"targets.{target_name} has no depth buffer",
                    f"set depth = true in [targets.{target_name}], or leave this key out",
                    at=key_path(key, flag),
                )
    target = doc.targets.get(target_name)
    layers = (target.layers or (6 if target.cube else 1)) if target is not None else 1
    if layers > 1 and "geometry" not in stages:
        raise _bad(
            f"{label} draws into the layered target {show(target_name)} ({layers} layers), "
            "which needs a geometry shader that sets gl_Layer",
            "add a geometry shader, or draw into a target without layers",
            at=key,
        )
    for sampler, source in p.inputs.items():
        _check_input(doc, index, label, sampler, source, names, pass_targets)
    for flag in ("geometry_input", "geometry_output", "geometry_vertices_out"):
        if getattr(p, flag) is not None and "geometry" not in stages:
            raise _bad(
                f"{label} has no geometry shader",
                f'remove {flag} or add geometry = "file.geom"',
                at=key_path(key, flag),
            )
    if p.geometry_input is not None:
        wanted = PRIMITIVE_CLASS[p.primitive.value]
        if p.geometry_input.value != wanted:
            raise _bad(
                f"{show(p.geometry_input.value)} does not match primitive = "
                f"{show(p.primitive.value)}, which gives the geometry shader {wanted}",
                f'set geometry_input = "{wanted}" or change primitive',
                at=key_path(key, "geometry_input"),
            )


def split_previous(source: str) -> tuple[str, bool]:
    """An input's source without its ``.previous`` suffix, and whether it had one."""
    suffix = "." + PREVIOUS
    if source.endswith(suffix) and len(source) > len(suffix):
        return source[: -len(suffix)], True
    return source, False


def split_source(doc: ProjectFile, source: str) -> tuple[str | None, str | None, str | None]:
    """An input's source as (texture, target, attachment); None where it names nothing.

    A ``.previous`` suffix (a feedback target's previous frame) is not part of it: strip it
    with :func:`split_previous` first.
    """
    if "." in source:
        target, attachment = source.split(".", 1)
        return None, target, attachment
    if source in doc.textures:
        return source, None, None
    if source == SCREEN:
        return None, SCREEN, "color"
    if source in doc.targets:
        return None, source, next(iter(doc.targets[source].attachments))
    return None, None, None


def _check_input(
    doc: ProjectFile,
    index: int,
    label: str,
    sampler: str,
    source: str,
    names: list[str],
    pass_targets: list[str],
) -> None:
    at = key_path(key_path(key_path("passes", index), "inputs"), sampler)
    targets = [SCREEN, *doc.targets]
    written = source
    source, previous = split_previous(source)
    texture, target_name, attachment = split_source(doc, source)
    if texture is not None:
        if previous:
            raise _bad(
                f"{show(written)}: {texture!r} is a texture, which has no previous frame",
                f"write just {show(texture)}",
                at=at,
            )
        return
    if target_name is None:
        choices = list(doc.textures) + [
            f"{t}.{a}" for t in targets for a in _screen_attachments(doc.targets, t)
        ]
        raise _bad(
            f"{show(source)} is neither a texture nor a target; textures: "
            f"{listing(doc.textures) or '(none)'}; targets: {listing(targets)}",
            suggest(source, choices + targets),
            at=at,
        )
    if target_name not in targets:
        raise _bad(
            f"unknown target {show(target_name)} in {show(source)}; targets: {listing(targets)}",
            suggest(target_name, targets)
            or (
                f"{target_name!r} is a texture: write just {show(target_name)}"
                if target_name in doc.textures
                else None
            ),
            at=at,
        )
    accepted = _screen_attachments(doc.targets, target_name)
    if attachment not in accepted:
        extra = f"; targets.{target_name} has depth = false" if attachment == "depth" else ""
        raise _bad(
            f"target {target_name!r} has no attachment {attachment!r}{extra}; "
            f"accepted: {listing(target_name + '.' + a for a in accepted)}",
            suggest(attachment or "", accepted),
            at=at,
        )
    feedback = target_name != SCREEN and doc.targets[target_name].feedback
    if previous and not feedback:
        raise _bad(
            f"{label} samples {show(written)}, but target {target_name!r} keeps no previous frame",
            f"set feedback = true in [targets.{target_name}]"
            if target_name != SCREEN
            else "draw into a target with feedback = true and read that",
            at=at,
        )
    if pass_targets[index] == target_name and not feedback:
        raise _bad(
            f"{label} samples {show(source)} while drawing into {target_name!r}; "
            "a pass cannot read the target it renders into",
            f"set feedback = true in [targets.{target_name}] to read its previous frame "
            "(ping-pong), or render into another target and read that in a later pass"
            if target_name != SCREEN
            else "render into another target and read that in a later pass (ping-pong)",
            at=at,
        )
    writers = [i for i, t in enumerate(pass_targets) if t == target_name]
    if feedback and writers:
        return  # before (or in) its first writer a feedback target holds the last frame
    if not any(i < index for i in writers):
        if writers:
            later = writers[0]
            raise _bad(
                f"{label} samples {show(source)}, but {target_name!r} is drawn only by a "
                f"later pass, passes[{later}] ({names[later]!r}); passes run in the order written",
                f"move passes[{later}] before passes[{index}]",
                at=at,
            )
        raise _bad(
            f"{label} samples {show(source)}, but no pass draws into {target_name!r}",
            f'add a pass with target = "{target_name}" before this one',
            at=at,
        )


def output_of(doc: ProjectFile) -> tuple[str, str]:
    """The (target, attachment) to save: project.output, or the last drawing pass's target."""
    if doc.project.output is None:
        drawing = [p for p in doc.passes if "fragment" in p.stages] or list(doc.passes)
        target = drawing[-1].target
        return target, _screen_attachments(doc.targets, target)[0]
    target, _, attachment = doc.project.output.strip().partition(".")
    if not attachment and target in (SCREEN, *doc.targets):
        attachment = _screen_attachments(doc.targets, target)[0]
    return target, attachment


def _check_output(doc: ProjectFile, pass_targets: list[str]) -> None:
    if doc.project.output is None:
        return
    at = "project.output"
    targets = [SCREEN, *doc.targets]
    target_name, attachment = output_of(doc)
    if target_name not in targets:
        raise _bad(
            f"unknown target {show(target_name)}; targets: {listing(targets)}",
            suggest(target_name, targets),
            at=at,
        )
    accepted = _screen_attachments(doc.targets, target_name)
    if attachment not in accepted:
        raise _bad(
            f"target {target_name!r} has no attachment {attachment!r}; accepted: "
            f"{listing(target_name + '.' + a for a in accepted)}",
            suggest(attachment, accepted),
            at=at,
        )
    if target_name not in pass_targets:
        raise _bad(
            f"no pass draws into {target_name!r}, so there is nothing to save",
            f'add a pass with target = "{target_name}" or pick another output',
            at=at,
        )


# -- pydantic's errors in the project's words ------------------------------------------------

_WANTED = {
    "int_type": "an integer",
    "float_type": "a number",
    "bool_type": "true or false",
    "string_type": "a string",
    "list_type": "an array",
    "dict_type": "a table",
    "model_type": "a table",
    "model_attributes_type": "a table",
}
_ARRAYS_OF_TABLES = {"lights": "light", "passes": "pass"}


def _unwrap(annotation: Any) -> Any:
    """``X | None`` -> X, ``Annotated[X, ...]`` -> X."""
    while True:
        origin = get_origin(annotation)
        if origin is Annotated:
            annotation = get_args(annotation)[0]
        elif origin in (Union, UnionType):
            args = [a for a in get_args(annotation) if a is not type(None)]
            if len(args) != 1:
                return annotation
            annotation = args[0]
        else:
            return annotation


def _is_model(annotation: Any) -> bool:
    return isinstance(annotation, type) and issubclass(annotation, BaseModel)


def _field_at(loc: tuple[str | int, ...]) -> tuple[str | None, FieldInfo | None, Any]:
    """(the last field's name, its FieldInfo, the model the path ends in) for an error loc."""
    model: Any = ProjectFile  # a model class while the path is in a table
    annotation: Any = None
    name: str | None = None
    info: FieldInfo | None = None
    for part in loc:
        if model is not None:
            if not isinstance(part, str) or part not in model.model_fields:
                return name, info, None
            name, info = part, model.model_fields[part]
            annotation, model = _unwrap(info.annotation), None
        elif annotation is not None and get_origin(annotation) in (list, dict):
            annotation = _unwrap(get_args(annotation)[-1])
        else:
            return name, info, None
        if _is_model(annotation):
            model, annotation = annotation, None
    return name, info, model


def _example(name: str | None, info: FieldInfo | None) -> str | None:
    if name is None or info is None:
        return None
    if info.examples:
        return f"write e.g. {name} = {show(info.examples[0])}"
    if _unwrap(info.annotation) is bool:
        return f"write e.g. {name} = true"
    return None


def _bounds(info: FieldInfo | None, integer: bool) -> str:
    low = high = None
    parts = []
    for item in info.metadata if info is not None else ():
        if isinstance(item, annotated_types.Gt):
            parts.append(f"above {item.gt:g}")
        elif isinstance(item, annotated_types.Ge):
            low = item.ge
            parts.append(f"at least {item.ge:g}")
        elif isinstance(item, annotated_types.Lt):
            parts.append(f"below {item.lt:g}")
        elif isinstance(item, annotated_types.Le):
            high = item.le
            parts.append(f"at most {item.le:g}")
    if integer and low is not None and high is not None:
        return f"{low}..{high}"
    return " and ".join(parts) or "a finite number"


def _translate(error: Mapping[str, Any]) -> tuple[str, str, str | None]:
    """One pydantic error as (key path, message, hint)."""
    loc = tuple(error["loc"])
    kind = error["type"]
    ctx = error.get("ctx") or {}
    value = error.get("input")
    name, info, model = _field_at(loc)
    key = _path(loc)
    if kind == _ERROR:
        key = ctx["at"] if ctx.get("at") else _path(loc + tuple(ctx.get("sub") or ()))
        hint = ctx.get("hint") or (_example(name, info) if ctx.get("example") else None)
        return key, ctx["message"], hint
    if kind == "extra_forbidden":
        parent = _field_at(loc[:-1])[2]
        allowed = tuple(parent.model_fields) if parent is not None else ()
        where = _path(loc[:-1]) or "the top level"
        word = str(loc[-1])
        return (
            key,
            f"unknown key {word!r} in {where}; accepted: {listing(allowed)}",
            suggest(word, allowed) or "remove it or check the spelling",
        )
    if kind == "missing":
        if loc == ("passes",):
            return (
                key,
                "the project has no passes",
                ('add at least one: [[passes]] fragment = "main.frag"'),
            )
        parent = _field_at(loc[:-1])[2]
        needs = getattr(parent, "needs", {})
        message = needs.get(str(loc[-1]), f"{loc[-1]} is required")
        return _path(loc[:-1]), message, _example(name, info)
    if kind == "too_short" and loc == ("passes",):
        return key, "the project has no passes", 'add [[passes]] fragment = "main.frag"'
    if kind == "list_type" and name in _ARRAYS_OF_TABLES and len(loc) == 1:
        noun = _ARRAYS_OF_TABLES[name]
        if isinstance(value, dict):
            return (
                key,
                "expected an array of tables",
                (f"write each {noun} as [[{name}]], not [{name}]"),
            )
        item = _unwrap(get_args(_unwrap(info.annotation))[0]) if info is not None else None
        example = getattr(item, "example", "")
        return (
            key,
            f"expected an array of tables, got {kind_of(value)} ({show(value)})",
            f"write e.g. {example}" if example else None,
        )
    table_example = str(getattr(model, "example", ""))
    if kind in ("model_type", "model_attributes_type") and table_example:
        example = table_example.replace("NAME", str(loc[-1]))
        return (
            key,
            f"expected a table, got {kind_of(value)} ({show(value)})",
            (f"write e.g. {example}"),
        )
    if kind in _WANTED:
        return (
            key,
            f"expected {_WANTED[kind]}, got {kind_of(value)} ({show(value)})",
            _example(name, info) if name == loc[-1] else None,
        )
    if kind in ("greater_than", "greater_than_equal", "less_than", "less_than_equal"):
        integer = isinstance(value, int)
        return (
            key,
            f"{show(value)} is out of range; accepted: {_bounds(info, integer)}",
            _example(name, info),
        )
    if kind == "finite_number":
        return (
            key,
            f"{show(value)} is out of range; accepted: {_bounds(info, False)}",
            _example(name, info),
        )
    if kind in ("string_too_short",):
        return key, "is empty", _example(name, info)
    if kind in ("too_short", "too_long"):
        return key, f"{error['msg'].lower()} ({show(value)})", _example(name, info)
    if kind == "string_pattern_mismatch":
        return (
            key,
            f"{show(value)} is not a valid name",
            ("use letters, digits, '_' and '-', starting with a letter or '_'"),
        )
    return key, f"{error['msg']} ({show(value)})", _example(name, info)


def project_error(exc: ValidationError, file: Path | str) -> ProjectError:
    """The first of pydantic's errors as a :class:`ProjectError` naming the file and key."""
    key, message, hint = _translate(exc.errors(include_url=False)[0])
    return ProjectError(f"{key}: {message}" if key else message, place=str(file), hint=hint)


def validate(data: Mapping[str, Any], file: Path) -> ProjectFile:
    """Validate parsed TOML; files are looked up beside ``file``. Raises ProjectError."""
    try:
        return ProjectFile.model_validate(data, context={"root": file.parent})
    except ValidationError as exc:
        raise project_error(exc, file) from None


class _TomlJsonSchema(GenerateJsonSchema):
    """TOML has no null: an optional key is one that may be left out, not ``X | null``."""

    def nullable_schema(self, schema: core_schema.NullableSchema) -> JsonSchemaValue:
        return self.generate_inner(schema["schema"])


def _tidy(node: Any) -> Any:
    """Drop ``default: null`` and close tables of named tables to names that match."""
    if isinstance(node, list):
        return [_tidy(item) for item in node]
    if not isinstance(node, dict):
        return node
    out = {k: _tidy(v) for k, v in node.items() if not (k == "default" and v is None)}
    if "patternProperties" in out and "additionalProperties" not in out:
        out["additionalProperties"] = False
    return out


def json_schema() -> dict[str, Any]:
    """The JSON Schema of ``shaderworks.toml`` (draft 2020-12), for editors and checkers.

    It describes the canonical spelling; the loader checks more than a schema can say
    (files exist, passes read targets that earlier passes draw).
    """
    schema = ProjectFile.model_json_schema(mode="validation", schema_generator=_TomlJsonSchema)
    return {"$schema": "https://json-schema.org/draft/2020-12/schema", **_tidy(schema)}
