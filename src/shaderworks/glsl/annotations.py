"""``// @ui`` annotations: uniforms that describe their own controls (for the GUI and CLI).

A shader states how an artist may tune a uniform on the declaration's line::

    uniform vec2  BrickStepSize;  // @ui min=0.05 max=1 step=0.01 default=0.3,0.15
    uniform vec4  BrickColor;     // @ui color default=#b03a2eff label="Brick colour"
    uniform float border_amp;     // @ui min=0 max=0.3 default=0.05
    uniform bool  show_mortar;    // @ui default=true

Keys: ``min``, ``max``, ``step`` (numbers, or comma lists per component), ``default`` (as for
``--set``), ``label`` (quoted text), and a bare widget word: ``slider`` (default for numbers),
``color``, ``checkbox`` (default for bool), ``vector``, ``file`` (samplers). The same
declarations feed the CLI's ``--set`` checks, project files and any GUI.
"""

from __future__ import annotations

import math
import re
import shlex
from collections.abc import Callable
from dataclasses import dataclass

from shaderworks.errors import GLSLError, ShaderworksError

_DECL = re.compile(
    r"^\s*(?:layout\s*\([^)]*\)\s*)?uniform\s+(?:(?:lowp|mediump|highp)\s+)?(\w+)\s+(\w+)"
    r"\s*(?:\[\s*\d*\s*\])?\s*;\s*//\s*@ui\b(.*)$"
)
WIDGETS = ("slider", "color", "checkbox", "vector", "file")
_KEYS = ("min", "max", "step", "default", "label", "widget")


@dataclass(frozen=True)
class UniformControl:
    """How a uniform is shown to an artist: widget, range, step, default, label."""

    name: str
    glsl_type: str
    widget: str
    minimum: tuple[float, ...] | None = None
    maximum: tuple[float, ...] | None = None
    step: tuple[float, ...] | None = None
    default: str | None = None  # raw text, coerced with the uniform's type when used
    label: str = ""
    place: str = ""

    def as_dict(self) -> dict[str, object]:
        return {
            "name": self.name,
            "type": self.glsl_type,
            "widget": self.widget,
            "min": self.minimum,
            "max": self.maximum,
            "step": self.step,
            "default": self.default,
            "label": self.label or self.name,
        }


def _numbers(text: str, key: str, place: str, glsl_type: str) -> tuple[float, ...]:
    """A number or comma list for ``key``: finite, one value or one per component."""
    try:
        values = tuple(float(part) for part in text.split(","))
    except ValueError:
        raise GLSLError(
            f"@ui {key}={text!r} is not a number or comma list of numbers",
            place=place,
            hint=f"write e.g. {key}=0.5 or {key}=0,0,1",
        ) from None
    if not all(math.isfinite(v) for v in values):
        # nan or inf would also make the GUI's JSON invalid
        raise GLSLError(
            f"@ui {key}={text}: must be finite numbers", place=place, hint=f"e.g. {key}=0.5"
        )
    count = _components(glsl_type)
    if len(values) not in (1, count):
        raise GLSLError(
            f"@ui {key}={text}: {len(values)} numbers for a {glsl_type}",
            place=place,
            hint=f"give one number for every component, or {count} (one each)",
        )
    return values


def _components(glsl_type: str) -> int:
    """Components of a scalar, vector or matrix type (1 for anything else)."""
    match = re.fullmatch(r"[biud]?vec([234])|d?mat([234])(?:x([234]))?", glsl_type)
    if match is None:
        return 1
    if match.group(1):
        return int(match.group(1))
    columns = int(match.group(2))
    return columns * int(match.group(3) or columns)


# the widgets each kind of type can show
def _widgets_for(glsl_type: str) -> tuple[str, ...]:
    if "sampler" in glsl_type or "image" in glsl_type:
        return ("file",)
    if glsl_type == "bool":
        return ("checkbox",)
    if glsl_type in ("vec3", "vec4"):
        return ("color", "vector", "slider")
    if _components(glsl_type) > 1:
        return ("vector", "slider")
    return ("slider",)


def _check_control(control: UniformControl) -> None:
    """What the keys mean together: min <= max, step > 0, the default of the right type and
    within the range, a widget that fits the type."""
    place, glsl_type = control.place, control.glsl_type
    fitting = _widgets_for(glsl_type)
    if control.widget not in fitting:
        raise GLSLError(
            f"@ui {control.widget}: a {glsl_type} cannot be shown as a {control.widget}",
            place=place,
            hint=f"for a {glsl_type} use " + " or ".join(fitting),
        )
    if control.step is not None and not all(v > 0 for v in control.step):
        raise GLSLError(
            f"@ui step={','.join(f'{v:g}' for v in control.step)}: a step must be above 0",
            place=place,
            hint="e.g. step=0.01",
        )
    low, high = control.minimum, control.maximum
    if low is not None and high is not None:
        for a, b in zip(_spread(low, high), _spread(high, low), strict=True):
            if a > b:
                raise GLSLError(
                    f"@ui min={_show(low)} is above max={_show(high)}",
                    place=place,
                    hint="swap them, or widen the range",
                )
    if control.default is None or control.widget == "file":
        return
    from shaderworks.uniform_values import coerce_uniform

    try:
        value = coerce_uniform(control.name, control.default, glsl_type)
    except ShaderworksError as exc:  # the value checker's words, placed on the @ui line
        raise GLSLError(
            f"@ui default={control.default}: {exc.message}", place=place, hint=exc.hint
        ) from None
    atoms: tuple[object, ...] = value if isinstance(value, tuple) else (value,)
    # numbers and bools compare as floats; anything else (a sampler's path) has no range
    numbers = [float(v) for v in atoms if isinstance(v, (int, float))]
    if len(numbers) == _components(glsl_type):
        for label, bound, outside in (("min", low, float.__lt__), ("max", high, float.__gt__)):
            if bound is None:
                continue
            limits = bound * len(numbers) if len(bound) == 1 else bound
            if any(outside(v, b) for v, b in zip(numbers, limits, strict=False)):
                raise GLSLError(
                    f"@ui default={control.default} is outside {label}={_show(bound)}",
                    place=place,
                    hint="move the default into min..max, or widen the range",
                )


def _spread(values: tuple[float, ...], other: tuple[float, ...]) -> tuple[float, ...]:
    """``values`` repeated to the length of ``other`` when it holds one number."""
    return values * len(other) if len(values) == 1 else values


def _show(values: tuple[float, ...]) -> str:
    return ",".join(f"{v:g}" for v in values)


def _default_widget(glsl_type: str) -> str:
    if glsl_type == "bool":
        return "checkbox"
    if "sampler" in glsl_type:
        return "file"
    if glsl_type[-1:] in "234" and not glsl_type.startswith("mat"):
        return "vector"
    return "slider"


def parse_control(name: str, glsl_type: str, spec: str, place: str) -> UniformControl:
    """Parse the text after ``@ui`` for uniform ``name`` of ``glsl_type``."""
    try:
        words = shlex.split(spec)
    except ValueError as exc:
        raise GLSLError(f"@ui annotation: {exc}", place=place) from None
    fields: dict[str, str] = {}
    widget = None
    for word in words:
        key, sep, value = word.partition("=")
        if not sep:
            if key not in WIDGETS:
                raise GLSLError(
                    f"@ui: unknown word {key!r}",
                    place=place,
                    hint="widgets: " + ", ".join(WIDGETS) + "; keys: " + ", ".join(_KEYS),
                )
            widget = key
            continue
        if key not in _KEYS:
            raise GLSLError(
                f"@ui: unknown key {key!r}", place=place, hint="keys: " + ", ".join(_KEYS)
            )
        fields[key] = value
    widget = fields.pop("widget", None) or widget or _default_widget(glsl_type)
    if widget not in WIDGETS:
        raise GLSLError(f"@ui: unknown widget {widget!r}", place=place, hint=", ".join(WIDGETS))
    control = UniformControl(
        name=name,
        glsl_type=glsl_type,
        widget=widget,
        minimum=_numbers(fields["min"], "min", place, glsl_type) if "min" in fields else None,
        maximum=_numbers(fields["max"], "max", place, glsl_type) if "max" in fields else None,
        step=_numbers(fields["step"], "step", place, glsl_type) if "step" in fields else None,
        default=fields.get("default"),
        label=fields.get("label", ""),
        place=place,
    )
    _check_control(control)
    return control


def uniform_controls(
    text: str,
    name: str = "<shader>",
    origin: Callable[[int], tuple[str, int] | None] | None = None,
) -> dict[str, UniformControl]:
    """Every ``// @ui``-annotated uniform in ``text``, by uniform name.

    ``origin`` maps a line of ``text`` to the user's (file, line) for error places.
    """
    found: dict[str, UniformControl] = {}
    for number, line in enumerate(text.splitlines(), start=1):
        match = _DECL.match(line)
        if match:
            glsl_type, uniform, spec = match.groups()
            where = origin(number) if origin else None
            place = f"{where[0]}:{where[1]}" if where else f"{name}:{number}"
            found[uniform] = parse_control(uniform, glsl_type, spec, place)
    return found
