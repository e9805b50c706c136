"""Uniform blocks whose members are built-ins: filled from the frame, like plain uniforms.

LearnOpenGL's ``layout (std140) uniform Matrices { mat4 projection; mat4 view; };`` gets the
camera's matrices, as ``uniform mat4 projection;`` would. A block is filled when it declares
at least one member named like a built-in (:data:`~shaderworks.scene.frame.BUILTIN_UNIFORMS`);
a block of the user's own names is left alone (nothing can set it yet).

Where the members lie: std140 blocks are laid out from the declaration
(:func:`shaderworks.glsl.blocks.std140_layout`); ``shared`` and ``packed`` ones (and std140
ones with a member we cannot size) are asked of the driver (``glGetActiveUniformsiv``
with ``GL_UNIFORM_OFFSET``). A block with a struct member is not filled, with a warning.

Each filled block gets one buffer for the life of its program, kept in the session's
``uniform-blocks`` cache (dropped with the program): a frame rewrites it only when its
bytes change, and binds it to the block's binding point before the draw.
"""

from __future__ import annotations

import ctypes
import warnings
from collections.abc import Mapping
from dataclasses import dataclass, field

import moderngl
import numpy as np

from shaderworks.gl.context import get_context
from shaderworks.gl.program import CompiledProgram
from shaderworks.gl.rawgl import gl_function
from shaderworks.gl.session import session
from shaderworks.glsl.blocks import BlockDeclaration, BlockMember, uniform_blocks
from shaderworks.scene.frame import BUILTIN_UNIFORMS, FrameMatrices, builtin_value
from shaderworks.uniform_values import GLSL_TYPES, MATRIX_SHAPES

_GL_UNIFORM_OFFSET = 0x8A3B
_GL_UNIFORM_ARRAY_STRIDE = 0x8A3C
_GL_UNIFORM_MATRIX_STRIDE = 0x8A3D
_GL_UNIFORM_IS_ROW_MAJOR = 0x8A3E
_GL_INVALID_INDEX = 0xFFFFFFFF

_DTYPES = {"f": np.float32, "d": np.float64, "i": np.int32, "u": np.uint32}


@dataclass(frozen=True)
class FedMember:
    """A built-in member of a block: where it lies and how it is written."""

    name: str
    glsl_type: str  # as declared
    fed_type: str  # what BUILTIN_UNIFORMS computes
    offset: int
    matrix_stride: int
    row_major: bool


@dataclass
class BlockFeed:
    """One block filled from the frame: its binding point, members and buffer."""

    name: str
    binding: int
    size: int
    members: tuple[FedMember, ...]
    buffer: moderngl.Buffer
    written: bytes | None = None  # what the buffer holds now


@dataclass
class BlockPlan:
    """Every filled block of one program (held with the program: its id stays unique)."""

    program: moderngl.Program
    feeds: list[BlockFeed] = field(default_factory=list)
    # (binding point, zero-filled buffer) for the blocks nobody fills: without a buffer of
    # their own they would read whatever another program left bound at their point
    zeros: list[tuple[int, moderngl.Buffer]] = field(default_factory=list)


def queried_members(
    program: moderngl.Program, names: Mapping[str, BlockMember]
) -> dict[str, BlockMember] | None:
    """The members called ``names`` (GL name -> declared member) placed by the driver.

    Asks ``glGetUniformIndices`` and ``glGetActiveUniformsiv`` for their offsets, array and
    matrix strides and majority. A member the driver removed (``packed``) is left out. None
    when the driver's functions cannot be reached.
    """
    get_indices = gl_function(
        "glGetUniformIndices",
        None,
        ctypes.c_uint,
        ctypes.c_int,
        ctypes.POINTER(ctypes.c_char_p),
        ctypes.POINTER(ctypes.c_uint),
    )
    get_values = gl_function(
        "glGetActiveUniformsiv",
        None,
        ctypes.c_uint,
        ctypes.c_int,
        ctypes.POINTER(ctypes.c_uint),
        ctypes.c_uint,
        ctypes.POINTER(ctypes.c_int),
    )
    if get_indices is None or get_values is None or not names:
        return None if get_indices is None or get_values is None else {}
    glo = int(program.glo)
    count = len(names)
    c_names = (ctypes.c_char_p * count)(*(n.encode() for n in names))
    indices = (ctypes.c_uint * count)()
    get_indices(glo, count, c_names, indices)
    present = [(n, i) for n, i in zip(names, indices, strict=True) if i != _GL_INVALID_INDEX]
    if not present:
        return {}
    wanted = (ctypes.c_uint * len(present))(*(i for _, i in present))
    answers: dict[int, list[int]] = {}
    for pname in (
        _GL_UNIFORM_OFFSET,
        _GL_UNIFORM_ARRAY_STRIDE,
        _GL_UNIFORM_MATRIX_STRIDE,
        _GL_UNIFORM_IS_ROW_MAJOR,
    ):
        values = (ctypes.c_int * len(present))()
        get_values(glo, len(present), wanted, pname, values)
        answers[pname] = list(values)
    out: dict[str, BlockMember] = {}
    for k, (gl_name, _) in enumerate(present):
        member = names[gl_name]
        out[gl_name] = BlockMember(
            member.name,
            member.glsl_type,
            member.array_length,
            bool(answers[_GL_UNIFORM_IS_ROW_MAJOR][k]),
            answers[_GL_UNIFORM_OFFSET][k],
            answers[_GL_UNIFORM_ARRAY_STRIDE][k],
            answers[_GL_UNIFORM_MATRIX_STRIDE][k],
        )
    return out


def _declarations(compiled: CompiledProgram) -> dict[str, BlockDeclaration]:
    found: dict[str, BlockDeclaration] = {}
    for stage in compiled.stages.values():
        found.update(uniform_blocks(stage.text))
    return found


def _warn(message: str) -> None:
    warnings.warn(message, stacklevel=5)  # the draw that first uses the program


def _fed_members(
    compiled: CompiledProgram, declaration: BlockDeclaration
) -> tuple[FedMember, ...] | None:
    """Where the block's built-in members lie, with a warning for what is not fed."""
    from shaderworks.gl.draw import builtin_fits  # draw.py imports this module

    known = [m for m in declaration.members if m.name in BUILTIN_UNIFORMS]
    if not known:
        return None  # the user's own block: nothing of ours in it
    block = declaration.name
    if declaration.struct_member is not None:
        _warn(
            f"uniform block {block!r} has a struct member {declaration.struct_member!r}: "
            f"shaderworks does not fill such blocks, so its built-in members "
            f"({', '.join(m.name for m in known)}) stay 0 (declare them as plain uniforms, "
            "or move the struct out of the block)"
        )
        return None
    if declaration.array_length is not None:
        _warn(
            f"uniform block {block!r} is an array of blocks: shaderworks does not fill it, "
            f"so {', '.join(m.name for m in known)} stay 0 (declare one block)"
        )
        return None
    placed: dict[str, BlockMember] = {m.name: m for m in known if m.offset is not None}
    if len(placed) < len(known):
        asked = queried_members(
            compiled.program,
            {declaration.member_name(m): m for m in known if m.name not in placed},
        )
        if asked is None:
            _warn(
                f"uniform block {block!r} ({declaration.problem}): the driver's member "
                "offsets cannot be read here, so its built-in members stay 0 (declare the "
                "block layout(std140))"
            )
            return None
        placed.update({m.name: m for m in asked.values()})
    members: list[FedMember] = []
    unfit: list[str] = []
    for member in known:
        where = placed.get(member.name)
        if where is None or where.offset is None:
            continue  # removed by the driver (packed, unused): nothing to write
        fed_type = BUILTIN_UNIFORMS[member.name][0]
        fits = member.array_length is None and (
            fed_type == member.glsl_type or builtin_fits(fed_type, member.glsl_type)
        )
        if not fits:
            unfit.append(f"{member.glsl_type} {member.name} (fed as {fed_type})")
            continue
        members.append(
            FedMember(
                member.name,
                member.glsl_type,
                fed_type,
                where.offset,
                where.matrix_stride,
                where.row_major,
            )
        )
    others = [m.name for m in declaration.members if m.name not in BUILTIN_UNIFORMS]
    if unfit:
        _warn(
            f"uniform block {block!r}: {', '.join(unfit)} do not fit what shaderworks feeds, "
            "so they stay 0"
        )
    if others and members:
        _warn(
            f"uniform block {block!r}: {', '.join(others)} are not shaderworks built-ins, so "
            "they stay 0 (block members cannot be --set; declare them as plain uniforms)"
        )
    return tuple(members) if members else None


def block_plan(compiled: CompiledProgram) -> BlockPlan:
    """The program's filled blocks, worked out on its first draw and kept in the session."""
    cache_ = session().uniform_blocks
    key = id(compiled.program)
    plan = cache_.get(key)
    if plan is not None and plan.program is compiled.program:
        return plan
    plan = BlockPlan(compiled.program)
    program = compiled.program
    blocks: dict[str, moderngl.UniformBlock] = {}
    for name in program:
        member = program[name]
        if isinstance(member, moderngl.UniformBlock):
            blocks[name] = member
    if blocks:
        declarations = _declarations(compiled)
        chosen: list[tuple[str, tuple[FedMember, ...], int]] = []
        for name in blocks:
            declaration = declarations.get(name)
            if declaration is None:
                continue
            members = _fed_members(compiled, declaration)
            if members is not None:
                explicit = declaration.binding
                chosen.append((name, members, -1 if explicit is None else explicit))
        ours = {name for name, _, _ in chosen}
        # binding points: a block's own layout(binding = N) stays; the others get points no
        # other block of the program uses (GL starts them all at 0)
        used = {blocks[n].binding for n in blocks if n not in ours}
        used |= {binding for _, _, binding in chosen if binding >= 0}
        ctx = get_context()
        free = (n for n in range(1 << 16) if n not in used)
        for name, members, binding in chosen:
            if binding < 0:
                binding = next(free)
                blocks[name].binding = binding
            size = max(int(blocks[name].size), _end(members))
            plan.feeds.append(BlockFeed(name, binding, size, members, ctx.buffer(reserve=size)))
        unfed: dict[int, int] = {}  # binding point -> the largest unfilled block there
        for name, block in blocks.items():
            if name not in ours:
                unfed[block.binding] = max(unfed.get(block.binding, 0), int(block.size), 16)
        plan.zeros = [(point, ctx.buffer(bytes(size))) for point, size in unfed.items()]
    nbytes = sum(f.size for f in plan.feeds) + sum(z.size for _, z in plan.zeros)
    cache_.put(key, plan, nbytes)
    return plan


def _end(members: tuple[FedMember, ...]) -> int:
    """Bytes up to the end of the last member (a floor for the buffer's size)."""
    end = 0
    for member in members:
        if member.glsl_type in MATRIX_SHAPES:
            columns, rows = MATRIX_SHAPES[member.glsl_type]
            vectors, width = (rows, columns) if member.row_major else (columns, rows)
            end = max(end, member.offset + (vectors - 1) * member.matrix_stride + 4 * width)
        else:
            kind, count = GLSL_TYPES[member.glsl_type]
            end = max(end, member.offset + np.dtype(_DTYPES[kind]).itemsize * count)
    return end


def _write(data: bytearray, member: FedMember, value: object) -> None:
    if member.glsl_type in MATRIX_SHAPES:
        # NumPy matrices are in maths order: column c is matrix[:, c]
        matrix = np.asarray(value, dtype=np.float32)
        vectors = matrix if member.row_major else matrix.T
        for k, vector in enumerate(vectors):
            start = member.offset + k * member.matrix_stride
            data[start : start + 4 * len(vector)] = np.ascontiguousarray(vector).tobytes()
        return
    kind = GLSL_TYPES[member.glsl_type][0]
    numbers = np.atleast_1d(np.asarray(value, dtype=_DTYPES[kind]))
    data[member.offset : member.offset + numbers.nbytes] = numbers.tobytes()


def feed_uniform_blocks(compiled: CompiledProgram, matrices: FrameMatrices) -> None:
    """Fill (when this frame's values differ) and bind the program's built-in blocks;
    bind zeros to its other blocks, so that what they read is 0 like an unset uniform."""
    plan = block_plan(compiled)
    for point, zeros in plan.zeros:
        zeros.bind_to_uniform_block(point)
    if not plan.feeds:
        return
    from shaderworks.gl.draw import fit_builtin  # draw.py imports this module

    camera_active = "CameraMatrix" in compiled.uniforms
    for feed in plan.feeds:
        data = bytearray(feed.size)
        for member in feed.members:
            value = builtin_value(member.name, matrices, camera_active=camera_active)
            if member.fed_type != member.glsl_type:
                value = fit_builtin(member.name, value, member.fed_type, member.glsl_type)
            _write(data, member, value)
        written = bytes(data)
        if written != feed.written:
            feed.buffer.write(written)
            feed.written = written
        feed.buffer.bind_to_uniform_block(feed.binding)


def fed_block_members(compiled: CompiledProgram) -> list[tuple[str, str]]:
    """(block, member) for every block member this program gets from the frame, in order
    (for reports such as ``shaderworks doctor --shader``)."""
    return [
        (feed.name, member.name) for feed in block_plan(compiled).feeds for member in feed.members
    ]
