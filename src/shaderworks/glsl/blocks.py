"""Uniform blocks as a GLSL source declares them, with their std140 layout (no GL here).

LearnOpenGL's "Advanced GLSL" chapter shares its camera matrices through a block::

    layout (std140) uniform Matrices { mat4 projection; mat4 view; };

:func:`uniform_blocks` finds such declarations in active code and, for std140 blocks, works
out where each member lies in the buffer (:func:`std140_layout`), so ``gl/blocks.py`` can
fill the members that are shaderworks built-ins. ``shared`` and ``packed`` blocks (the
default is ``shared``) have offsets only the driver knows; the GL layer asks it for them.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass

from shaderworks.glsl.preprocessor import active_code
from shaderworks.uniform_values import GLSL_TYPES, MATRIX_SHAPES

# [layout(...)] uniform Name { members } [instance [N]] ;  and the default-setting form
# layout(std140) uniform;  (precision and memory qualifiers before `uniform` are allowed)
_BLOCK = re.compile(
    r"(?:\blayout\s*\(([^)]*)\)\s*)?(?:\b(?:highp|mediump|lowp)\s+)?\buniform\s+(\w+)\s*"
    r"\{([^{}]*)\}\s*(?:(\w+)\s*(\[[^\]]*\])?)?\s*;"
)
_DEFAULT = re.compile(r"\blayout\s*\(([^)]*)\)\s*uniform\s*;")
_MEMBER = re.compile(
    r"^\s*(?:layout\s*\(([^)]*)\)\s*)?(?:(?:highp|mediump|lowp|precise|invariant)\s+)*"
    r"(\w+)\s+(.+)$",
    re.S,
)
_DECLARATOR = re.compile(r"^\s*(\w+)\s*(?:\[\s*([^\]]*)\s*\])?\s*$")
_LAYOUTS = ("std140", "std430", "shared", "packed")


@dataclass(frozen=True)
class BlockMember:
    """One member of a uniform block; offsets are in bytes from the block's start.

    ``offset`` is None where the layout is not computed here (not std140, or a member we
    cannot size); ``array_stride`` is 0 for a non-array, ``matrix_stride`` 0 for a non-matrix.
    """

    name: str
    glsl_type: str
    array_length: int | None  # None: not an array
    row_major: bool = False
    offset: int | None = None
    array_stride: int = 0
    matrix_stride: int = 0


@dataclass(frozen=True)
class BlockDeclaration:
    """A uniform block as declared: its layout qualifiers, members and (std140) offsets.

    ``problem`` says why the members cannot be placed from the declaration (a double, an
    array size that is not a number, a layout other than std140); then ``size`` is None.
    ``struct_member`` names the first member of a struct type (such a block is not filled).
    """

    name: str
    instance: str | None
    layout: str  # std140, std430, shared or packed
    binding: int | None  # layout(binding = N), or None
    members: tuple[BlockMember, ...]
    size: int | None
    problem: str | None
    line: int  # 1-based line of the text given to uniform_blocks
    array_length: int | None = None  # an array of blocks (uniform B {..} b[2];)
    struct_member: str | None = None

    def member_name(self, member: BlockMember) -> str:
        """The name GL knows the member by (``Block.member`` when the block has an instance)."""
        return f"{self.name}.{member.name}" if self.instance else member.name


def _qualifiers(text: str | None) -> dict[str, str | None]:
    """``std140, binding = 2`` -> {"std140": None, "binding": "2"}."""
    found: dict[str, str | None] = {}
    for part in (text or "").split(","):
        key, _, value = part.partition("=")
        if key.strip():
            found[key.strip()] = value.strip() or None
    return found


def _round_up(value: int, alignment: int) -> int:
    return (value + alignment - 1) // alignment * alignment


_VEC4_ALIGN = 16


def std140_size(glsl_type: str, row_major: bool = False) -> tuple[int, int, int] | None:
    """(base alignment, size, matrix stride) of one non-array value under std140 rules.

    Scalars take 4 bytes aligned to 4; a vec2 8 aligned to 8; a vec3 12 and a vec4 16, both
    aligned to 16 (rules 1-3). A column-major matrix of C columns and R rows is an array of C
    vecR columns, each padded to a vec4: C x 16 bytes aligned to 16; a row-major one is R
    rows of vecC (rules 5 and 7). Doubles (twice as wide) and non-float matrices are not
    handled: None.
    """
    if glsl_type in MATRIX_SHAPES:
        if glsl_type.startswith("d"):
            return None
        columns, rows = MATRIX_SHAPES[glsl_type]
        vectors = rows if row_major else columns
        return (_VEC4_ALIGN, vectors * _VEC4_ALIGN, _VEC4_ALIGN)
    entry = GLSL_TYPES.get(glsl_type)
    if entry is None or entry[0] not in "fiub":
        return None  # a struct, a sampler (not allowed in blocks) or a double
    count = entry[1]
    if count == 1:
        return (4, 4, 0)
    if count == 2:
        return (8, 8, 0)
    return (_VEC4_ALIGN, 4 * count, 0)


def std140_layout(
    members: Sequence[BlockMember],
) -> tuple[tuple[BlockMember, ...], int] | str:
    """The members with their std140 offsets and strides, and the block's size.

    Each member starts at the next multiple of its base alignment. An array's elements (of
    scalars, vectors or matrices) are each padded to a vec4's alignment: a ``float a[3]`` has
    a stride of 16 and takes 48 bytes (rules 4 and 6), and whatever follows an array starts
    after its padded end. The block's size is rounded up to 16. Returns a sentence instead
    when a member cannot be placed (a struct member: rule 9 is not implemented).
    """
    placed: list[BlockMember] = []
    offset = 0
    for member in members:
        base = std140_size(member.glsl_type, member.row_major)
        if base is None:
            double = member.glsl_type.startswith(("double", "dvec", "dmat"))
            kind = "a double" if double else "a struct (or another type blocks cannot hold)"
            return f"member {member.name!r} is {kind} ({member.glsl_type})"
        alignment, size, matrix_stride = base
        stride = 0
        if member.array_length is not None:
            if member.array_length <= 0:
                return f"member {member.name!r} has no array size shaderworks can read"
            # a vector's or scalar's alignment, a matrix's columns: rounded up to a vec4
            stride = _round_up(max(alignment, size), _VEC4_ALIGN)
            alignment = _round_up(alignment, _VEC4_ALIGN)
            size = stride * member.array_length
        offset = _round_up(offset, alignment)
        placed.append(
            BlockMember(
                member.name,
                member.glsl_type,
                member.array_length,
                member.row_major,
                offset,
                stride,
                matrix_stride,
            )
        )
        offset += size
    return tuple(placed), _round_up(offset, _VEC4_ALIGN)


def _array_size(text: str) -> int:
    """An array size written as a number; 0 for one we cannot read (a macro, an expression)."""
    return int(text) if text.strip().isdigit() else 0


def _members(body: str, row_major: bool) -> list[BlockMember] | str:
    """The members of a block body (``mat4 a; layout(row_major) mat3 b, c[2];``)."""
    out: list[BlockMember] = []
    for statement in body.split(";"):
        if not statement.strip():
            continue
        match = _MEMBER.match(statement)
        if match is None:
            return f"cannot read the member declaration {statement.strip()!r}"
        qualifiers = _qualifiers(match.group(1))
        major = row_major
        if "row_major" in qualifiers:
            major = True
        elif "column_major" in qualifiers:
            major = False
        glsl_type = match.group(2)
        for part in match.group(3).split(","):
            declarator = _DECLARATOR.match(part)
            if declarator is None:
                return f"cannot read the member declarator {part.strip()!r}"
            size = declarator.group(2)
            length = None if size is None else _array_size(size)
            out.append(BlockMember(declarator.group(1), glsl_type, length, major))
    return out


def uniform_blocks(text: str) -> dict[str, BlockDeclaration]:
    """The uniform blocks a GLSL source declares in active code, by block name.

    Comments and inactive ``#if`` branches declare nothing. A block's layout is its own
    ``layout(...)`` qualifier, else the last ``layout(...) uniform;`` default above it,
    else ``shared`` (the GLSL default). std140 blocks get their offsets
    (:func:`std140_layout`); other layouts get members only.
    """
    code = active_code(text)
    defaults = [(m.start(), _qualifiers(m.group(1))) for m in _DEFAULT.finditer(code)]
    found: dict[str, BlockDeclaration] = {}
    for match in _BLOCK.finditer(code):
        layout, row_major = "shared", False
        for start, qualifiers in defaults:
            if start > match.start():
                break
            layout = next((q for q in _LAYOUTS if q in qualifiers), layout)
            if "row_major" in qualifiers or "column_major" in qualifiers:
                row_major = "row_major" in qualifiers
        own = _qualifiers(match.group(1))
        layout = next((q for q in _LAYOUTS if q in own), layout)
        if "row_major" in own or "column_major" in own:
            row_major = "row_major" in own
        binding_text = own.get("binding")
        binding = int(binding_text) if binding_text and binding_text.isdigit() else None
        array_text = match.group(5)
        array_length = None
        if array_text is not None:
            array_length = _array_size(array_text.strip("[] \t"))
        members = _members(match.group(3), row_major)
        problem: str | None = members if isinstance(members, str) else None
        size: int | None = None
        listed = members if isinstance(members, list) else []
        placed: tuple[BlockMember, ...] = tuple(listed)
        if problem is None and layout in ("std140",):
            result = std140_layout(listed)
            if isinstance(result, str):
                problem = result
            else:
                placed, size = result
        elif problem is None:
            problem = f"its layout is {layout}: the driver places its members"
        struct_member = next(
            (m.name for m in listed if m.glsl_type not in GLSL_TYPES | MATRIX_SHAPES), None
        )
        found[match.group(2)] = BlockDeclaration(
            name=match.group(2),
            instance=match.group(4),
            layout=layout,
            binding=binding,
            members=placed,
            size=size,
            problem=problem,
            line=code.count("\n", 0, match.start()) + 1,
            array_length=array_length,
            struct_member=struct_member,
        )
    return found
