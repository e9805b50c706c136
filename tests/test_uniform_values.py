"""Tests for shaderworks.uniform_values: parsing and checking uniform values."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from shaderworks.errors import InputError, UniformError
from shaderworks.uniform_values import (
    GL_TYPE_NAMES,
    GLSL_TYPES,
    MATRIX_SHAPES,
    SAMPLER_TYPES,
    coerce_uniform,
    parse_set_option,
)

# (value, glsl type, array length, expected result)
GOOD = [
    # scalars
    ("0.25", "float", 1, 0.25),
    (" -1e-3 ", "float", 1, -0.001),
    (2, "float", 1, 2.0),
    (np.float32(0.5), "float", 1, 0.5),
    ("3", "int", 1, 3),
    ("3.0", "int", 1, 3),
    (4.0, "int", 1, 4),
    ("-7", "int", 1, -7),
    ("0x10", "int", 1, 16),
    (np.int64(5), "int", 1, 5),
    ("4294967295", "uint", 1, 4294967295),
    ("0", "uint", 1, 0),
    ("1.5", "double", 1, 1.5),
    # booleans
    ("true", "bool", 1, True),
    ("FALSE", "bool", 1, False),
    ("on", "bool", 1, True),
    ("off", "bool", 1, False),
    ("1", "bool", 1, True),
    ("0", "bool", 1, False),
    (True, "bool", 1, True),
    (0, "bool", 1, False),
    ("yes,no", "bvec2", 1, (True, False)),
    ([True, False, True], "bvec3", 1, (True, False, True)),
    # vectors
    ("0.3,0.15", "vec2", 1, (0.3, 0.15)),
    ("0.3, 0.15", "vec2", 1, (0.3, 0.15)),
    ("[0.3, 0.15]", "vec2", 1, (0.3, 0.15)),
    ("(1,2,3)", "vec3", 1, (1.0, 2.0, 3.0)),
    ("1 2 3", "vec3", 1, (1.0, 2.0, 3.0)),
    ([1, 0.3, 0.2], "vec3", 1, (1.0, 0.3, 0.2)),
    ((1, 2), "vec2", 1, (1.0, 2.0)),
    (np.array([1, 2, 3, 4], dtype=np.float32), "vec4", 1, (1.0, 2.0, 3.0, 4.0)),
    ("1,2", "ivec2", 1, (1, 2)),
    ([3, 4, 5], "uvec3", 1, (3, 4, 5)),
    ("1,2,3,4", "dvec4", 1, (1.0, 2.0, 3.0, 4.0)),
    # colours
    ("#ff0000", "vec3", 1, (1.0, 0.0, 0.0)),
    ("#FF8000", "vec3", 1, (1.0, 128 / 255, 0.0)),
    ("#b03a2e", "vec4", 1, (0xB0 / 255, 0x3A / 255, 0x2E / 255, 1.0)),
    ("#b03a2e80", "vec4", 1, (0xB0 / 255, 0x3A / 255, 0x2E / 255, 0x80 / 255)),
    (["#ff0000", "#00ff00"], "vec3", 2, ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0))),
    ("#000000,#ffffff", "vec4", 2, ((0.0, 0.0, 0.0, 1.0), (1.0, 1.0, 1.0, 1.0))),
    # matrices: written row by row, returned column by column
    ("1,2,3,4", "mat2", 1, (1.0, 3.0, 2.0, 4.0)),
    ([[1, 2], [3, 4]], "mat2", 1, (1.0, 3.0, 2.0, 4.0)),
    ([[1, 2], [3, 4]], "mat2x2", 1, (1.0, 3.0, 2.0, 4.0)),
    (np.array([[1, 2], [3, 4]]), "mat2", 1, (1.0, 3.0, 2.0, 4.0)),
    ("1,2,3,4,5,6,7,8,9", "mat3", 1, (1.0, 4.0, 7.0, 2.0, 5.0, 8.0, 3.0, 6.0, 9.0)),
    # mat2x3: 2 columns, 3 rows -> written as 3 rows of 2
    ([[1, 2], [3, 4], [5, 6]], "mat2x3", 1, (1.0, 3.0, 5.0, 2.0, 4.0, 6.0)),
    # mat3x2: 3 columns, 2 rows -> written as 2 rows of 3
    ([[1, 2, 3], [4, 5, 6]], "mat3x2", 1, (1.0, 4.0, 2.0, 5.0, 3.0, 6.0)),
    (
        np.eye(4).tolist(),
        "mat4",
        1,
        tuple(float(v) for v in np.eye(4).flatten()),
    ),
    (
        [[1, 0, 0, 5], [0, 1, 0, 6], [0, 0, 1, 7], [0, 0, 0, 1]],  # a translation
        "mat4",
        1,
        (1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 5.0, 6.0, 7.0, 1.0),
    ),
    ("1,2,3,4", "dmat2", 1, (1.0, 3.0, 2.0, 4.0)),
    # arrays
    ("1,2,3", "float", 3, (1.0, 2.0, 3.0)),
    ([1, 2, 3], "int", 3, (1, 2, 3)),
    ("1,2,3,4", "vec2", 2, ((1.0, 2.0), (3.0, 4.0))),
    ([[1, 2], [3, 4]], "vec2", 2, ((1.0, 2.0), (3.0, 4.0))),
    ([1, 2, 3, 4, 5, 6, 7, 8], "mat2", 2, ((1.0, 3.0, 2.0, 4.0), (5.0, 7.0, 6.0, 8.0))),
    (
        [[[1, 2], [3, 4]], [[5, 6], [7, 8]]],
        "mat2",
        2,
        ((1.0, 3.0, 2.0, 4.0), (5.0, 7.0, 6.0, 8.0)),
    ),
    ("on,off", "bool", 2, (True, False)),
]


@pytest.mark.parametrize(("value", "glsl_type", "length", "expected"), GOOD)
def test_good_values(value: object, glsl_type: str, length: int, expected: object) -> None:
    result = coerce_uniform("U", value, glsl_type, length)
    assert _same(result, expected), result
    assert _python_types(result, GLSL_TYPES[glsl_type][0])


def _same(result: object, expected: object) -> bool:
    """Equal structure (tuples, nesting, scalars) with float tolerance."""
    if isinstance(expected, tuple):
        return (
            isinstance(result, tuple)
            and len(result) == len(expected)
            and all(_same(r, e) for r, e in zip(result, expected, strict=True))
        )
    if type(expected) is float:
        return type(result) is float and result == pytest.approx(expected)
    return type(result) is type(expected) and result == expected


def _python_types(value: object, kind: str) -> bool:
    """Results are plain Python scalars or (nested) tuples of them."""
    expected = {"f": float, "d": float, "i": int, "u": int, "b": bool}[kind]
    if isinstance(value, tuple):
        return all(_python_types(v, kind) for v in value)
    return type(value) is expected


# (name, value, glsl type, array length, error class, message regex)
BAD = [
    (
        "BrickStepSize",
        "0.3,0.15,1",
        "vec2",
        1,
        UniformError,
        r"BrickStepSize is a vec2: expected 2 numbers, got 3 \('0\.3,0\.15,1'\)",
    ),
    ("C", "0.5", "vec3", 1, UniformError, r"expected 3 numbers, got 1 .*not spread over all"),
    ("C", 0.5, "vec4", 1, UniformError, r"expected 4 numbers, got 1"),
    ("C", [1, 2], "vec3", 1, UniformError, r"C is a vec3: expected 3 numbers, got 2 \(\[1, 2\]\)"),
    ("C", "#b03a2eff", "vec3", 1, UniformError, r"has an alpha byte, but a vec3 has no alpha"),
    ("C", "#b03a2", "vec3", 1, UniformError, r"is not a colour; accepted: #rrggbb or #rrggbbaa"),
    ("C", "#gg0000", "vec3", 1, UniformError, r"is not a colour"),
    ("C", "#ff0000", "vec2", 1, UniformError, r"only for vec3 and vec4"),
    ("C", "#ff0000", "int", 1, UniformError, r"only for vec3 and vec4"),
    ("C", "#ff0000", "mat2", 1, UniformError, r"only for vec3 and vec4"),
    ("C", ["#ff0000", "#ff0000"], "vec3", 1, UniformError, r"expected 3 numbers, got 6"),
    ("C", "0.5,#ff0000", "vec4", 2, UniformError, r"must start a new vec4"),
    ("X", "abc", "float", 1, UniformError, r"X is a float: 'abc' is not a number"),
    ("X", "1,abc", "vec2", 1, UniformError, r"'abc' is not a number \(in '1,abc'\)"),
    ("X", "", "float", 1, UniformError, r"the value is empty"),
    ("X", "1,,2", "vec3", 1, UniformError, r"empty item between commas"),
    ("X", True, "float", 1, UniformError, r"true is a boolean, expected a number"),
    ("X", None, "float", 1, UniformError, r"cannot use NoneType"),
    ("X", {"a": 1}, "vec2", 1, UniformError, r"cannot use dict"),
    ("N", "2.5", "int", 1, UniformError, r"N is an int: '2\.5' is not a whole number"),
    ("N", 2.5, "ivec2", 1, UniformError, r"expected 2 numbers"),
    ("N", [1, 2.5], "ivec2", 1, UniformError, r"2\.5 is not a whole number \(in \[1, 2\.5\]\)"),
    ("N", "three", "int", 1, UniformError, r"'three' is not a whole number"),
    ("N", "inf", "int", 1, UniformError, r"'inf' is not a whole number"),
    ("N", 2**31, "int", 1, UniformError, r"outside -2147483648\.\.2147483647"),
    ("N", "-1", "uint", 1, UniformError, r"N is a uint: -1 is below 0"),
    ("N", [1, -2], "uvec2", 1, UniformError, r"-2 is below 0"),
    ("B", "maybe", "bool", 1, UniformError, r"'maybe' is not a boolean; accepted: true/false"),
    ("B", 2, "bool", 1, UniformError, r"2 is not a boolean"),
    ("B", "true", "bvec2", 1, UniformError, r"bvec2: expected 2 values, got 1"),
    ("M", "1,2,3", "mat2", 1, UniformError, r"M is a mat2: expected 4 numbers, got 3"),
    (
        "M",
        [[1, 2], [3, 4], [5, 6]],
        "mat3x2",
        1,
        UniformError,
        r"a mat3x2 is written as 2 rows of 3 numbers, but a nested list has 2",
    ),
    ("M", [[1, 2, 3], [4, 5]], "mat2", 1, UniformError, r"2 rows of 2 numbers"),
    ("A", "1,2,3", "vec2", 2, UniformError, r"A is a vec2\[2\]: expected 4 numbers \(2 x 2\)"),
    ("A", [[1, 2, 3], [4, 5, 6]], "vec2", 3, UniformError, r"each vec2 has 2 numbers"),
    ("A", "1,2", "float", 3, UniformError, r"float\[3\]: expected 3 numbers \(3 x 1\), got 2"),
    ("S", {"r": 1}, "LightStruct", 1, UniformError, r"type 'LightStruct', which cannot be set"),
    ("S", 3, "sampler2D", 1, UniformError, r"expected the path of an image file, got 3"),
    ("S", "a.png", "sampler2D", 2, UniformError, r"arrays of samplers"),
    ("S", "missing.png", "sampler2D", 1, InputError, r"image file for S not found: '.*missing"),
]


@pytest.mark.parametrize(("name", "value", "glsl_type", "length", "error", "pattern"), BAD)
def test_bad_values(
    name: str, value: object, glsl_type: str, length: int, error: type, pattern: str
) -> None:
    with pytest.raises(error) as info:
        coerce_uniform(name, value, glsl_type, length, place="--set")
    assert type(info.value) is error
    text = str(info.value)
    assert re.search(pattern, text), text
    assert text.startswith("--set: ")


def test_count_errors_carry_an_example_hint() -> None:
    with pytest.raises(UniformError) as info:
        coerce_uniform("Tint", "1,2", "vec3")
    assert info.value.hint is not None
    assert "0.5,0.5,0.5" in info.value.hint and "#ff8800" in info.value.hint
    with pytest.raises(UniformError) as info:
        coerce_uniform("M", "1", "mat2")
    assert "row by row" in (info.value.hint or "")


def test_sampler_paths(tmp_path: Path) -> None:
    (tmp_path / "bricks.png").write_bytes(b"")
    assert coerce_uniform("Tex", str(tmp_path / "bricks.png"), "sampler2D") == str(
        tmp_path / "bricks.png"
    )
    assert coerce_uniform("Tex", "bricks.png", "usampler2DArray", base_dir=tmp_path) == str(
        tmp_path / "bricks.png"
    )
    assert coerce_uniform("Tex", tmp_path / "bricks.png", "sampler2DShadow") == str(
        tmp_path / "bricks.png"
    )
    with pytest.raises(InputError, match=r"not a regular file \(a folder\)"):
        coerce_uniform("Tex", str(tmp_path), "samplerCube")
    with pytest.raises(InputError, match=re.escape(str(tmp_path))):
        coerce_uniform("Tex", "nope.png", "sampler3D", base_dir=tmp_path)


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("BrickColor=1,0.3,0.2", ("BrickColor", "1,0.3,0.2")),
        (" Radius = 0.5 ", ("Radius", "0.5")),
        ("Expr=a=b", ("Expr", "a=b")),
        ("Lights[0].color=#ffffff", ("Lights[0].color", "#ffffff")),
        ("_x=1", ("_x", "1")),
    ],
)
def test_parse_set_option(text: str, expected: tuple[str, str]) -> None:
    assert parse_set_option(text) == expected


@pytest.mark.parametrize(
    ("text", "pattern"),
    [
        ("BrickColor", r"no '='"),
        ("=1,2", r"name before '=' is empty"),
        (" =1", r"name before '=' is empty"),
        ("2x=1", r"'2x' is not a GLSL uniform name"),
        ("my-color=1", r"is not a GLSL uniform name"),
        ("Radius=", r"no value for Radius"),
    ],
)
def test_parse_set_option_errors(text: str, pattern: str) -> None:
    with pytest.raises(UniformError, match=pattern) as info:
        parse_set_option(text)
    assert str(info.value).startswith("--set: ")


def test_tables_are_consistent() -> None:
    assert GLSL_TYPES["float"] == ("f", 1)
    assert GLSL_TYPES["vec3"] == ("f", 3)
    assert GLSL_TYPES["ivec2"] == ("i", 2)
    assert GLSL_TYPES["uvec4"] == ("u", 4)
    assert GLSL_TYPES["bool"] == ("b", 1)
    assert GLSL_TYPES["bvec2"] == ("b", 2)
    assert GLSL_TYPES["mat2"] == ("f", 4)
    assert GLSL_TYPES["mat3"] == ("f", 9)
    assert GLSL_TYPES["mat4"] == ("f", 16)
    assert GLSL_TYPES["mat2x3"] == ("f", 6)
    assert GLSL_TYPES["dmat4x3"] == ("d", 12)
    assert MATRIX_SHAPES["mat2x3"] == (2, 3)
    assert {"sampler2D", "sampler3D", "samplerCube", "sampler2DArray", "isampler2D"} <= (
        SAMPLER_TYPES
    )
    assert {"usampler3D", "sampler2DShadow", "samplerCubeShadow"} <= SAMPLER_TYPES
    assert all(GLSL_TYPES[name][0] == "s" for name in SAMPLER_TYPES)
    # Every GL enum maps to a known type, and every non-square-alias type has an enum.
    assert set(GL_TYPE_NAMES.values()) <= set(GLSL_TYPES)
    aliases = {f"{p}mat{n}x{n}" for p in ("", "d") for n in (2, 3, 4)}
    assert set(GLSL_TYPES) - set(GL_TYPE_NAMES.values()) == aliases
    assert GL_TYPE_NAMES[0x8B5E] == "sampler2D" and GL_TYPE_NAMES[0x8B51] == "vec3"
