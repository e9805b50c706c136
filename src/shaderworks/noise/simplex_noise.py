"""Simplex noise in 1D-4D with analytic gradients, and tileable 2D/3D simplex noise.

NumPy twins of ``shaders/noise/simplex_noise*.glsl`` (lecture slides 26-29). The algorithm is
the one of S. Gustavson, "Simplex noise demystified" (2005): skew the input so that the
simplex lattice becomes the integer lattice, find the containing simplex by ranking the
fractional coordinates, and sum over its d + 1 corners a radial falloff ``max(R2 - r^2, 0)^4``
times the dot product of a corner gradient with the offset to that corner.

Choices of this implementation (the GLSL does exactly the same):

* Corner gradients come from tables indexed by the top bits of
  ``pcgNd(hash_cell(corner cell, seed)).x`` (``pcg`` in 1D): 16 slopes evenly spaced in
  [-1, 1] without 0 (1D, where the "simplex" is the segment [i, i + 1] and nothing is
  skewed), 16 unit directions evenly spaced on the circle (2D), the 32 vertex directions of
  a rhombic triacontahedron, i.e. the 12 icosahedron plus 20 dodecahedron vertices (3D),
  and the 32 directions (0, +-1, +-1, +-1)/sqrt(3) with all permutations (4D).
* The falloff radius is R2 = 0.5 in 2D, 3D and 4D (Gustavson uses 0.6 in 3D/4D), 1 in 1D.
  That is exactly the squared distance from a vertex to the far side of its neighbouring
  simplices, so every kernel ends before it crosses into a simplex that does not have that
  vertex: the noise and its gradient are continuous everywhere, with no kinks along faces.
* The sum is multiplied by a factor that maps its true extreme to 1 (see ``SCALES``), so the
  range is [-1, 1]: the extreme is found by maximising over the point inside a simplex and
  over the gradient choice of every corner independently (every combination occurs
  somewhere), so no sample can exceed it, and samples do come close (the 2D noise reaches
  0.9999 within 10^6 random points). Standard deviation (rms) of the values: 0.35 in 1D,
  0.54 in 2D, 0.39 in 3D, 0.25 in 4D, 0.48 and 0.39 for the tileable 2D and 3D noise.

Tileable noise (``period=``) follows the idea of S. Gustavson and I. McEwan, "Tiling simplex
noise and flow noise in two and three dimensions", JCGT 11(1), 2022: use a simplex lattice
that contains the period vectors, and wrap every corner's lattice point into one period
before hashing it, so corners one period apart get the same gradient.

* 2D: the lattice of triangles with base 1 and height 1 (vertices (i - j/2, j)). It contains
  (px, 0) for every integer px but (0, py) only for even py: the y period must be even.
  Kernel radius R2 = 0.8 (again the exact continuity limit of this lattice). The triangles
  are slightly stretched (isosceles, legs 1.118), so features are ~1.3x larger than in the
  plain 2D simplex noise and very slightly anisotropic.
* 3D: the body-centred cubic lattice of Z^3 plus (1/2, 1/2, 1/2) (the same lattice, up to a
  rotation, as the plain 3D simplex noise), reached with the skew u = y + z, v = x + z,
  w = x + y. It contains every integer axis vector, so any integer periods work.
* A period of 0 along an axis means "no wrapping along that axis".
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from typing import Any, Literal, cast, overload

import numpy as np

from shaderworks.errors import InputError
from shaderworks.noise.glsl_call import GLSLCall

__all__ = ["SCALES", "glsl_call", "simplex_noise"]

F32 = np.float32
U32 = np.uint32

# Skew/unskew factors (Gustavson 2005): F = (sqrt(d + 1) - 1) / d, G = (1 - 1/sqrt(d + 1)) / d.
_F2, _G2 = F32(0.36602542), F32(0.21132487)
_F3, _G3 = F32(1.0 / 3.0), F32(1.0 / 6.0)
_F4, _G4 = F32(0.309017), F32(0.1381966)
_R2_1D = F32(1.0)  # in 1D the next vertex is 1 away
_R2 = F32(0.5)  # kernel radius^2 of the plain lattices (continuity limit, see module doc)
_R2_PERIODIC2 = F32(0.8)  # the same limit for the stretched 2D periodic lattice

# Factors that map each variant's true extreme to 1: the reciprocal of the extreme of the raw
# corner sum (maximised over positions and gradient choices; tests/test_noise_simplex.py
# recomputes it), rounded down to 4 digits so that the bound holds with a small margin.
SCALES: dict[str, float] = {
    "1d": 3.160,  # 0.31640625 = 2 * 0.75^4 * 0.5 (1 / 3.1605), at x = 1/2 with slopes +1, -1
    "2d": 99.41,  # extreme of the raw sum 0.0100587 (1 / 99.416)
    "3d": 107.6,  # 0.00928906 (1 / 107.653)
    "4d": 108.7,  # 0.00919674 (1 / 108.734)
    "periodic2d": 11.08,  # 0.0902320 (1 / 11.0825), wider kernel R2 = 0.8
    "periodic3d": 107.6,  # 0.00928906, the same lattice as 3D up to a rotation
}

_PCG_A = U32(1664525)
_PCG_C = U32(1013904223)
_MAX_PERIOD = 1 << 20  # float32 wrapping (NumPy and GLSL) stays exact for such periods
_CHUNK = 1 << 14  # points per block: the block's temporaries stay in the CPU cache


def _gradients1() -> np.ndarray:
    return ((2.0 * np.arange(16) - 15.0) / 15.0).astype(F32)[:, None]


def _gradients2() -> np.ndarray:
    angles = (np.arange(16) + 0.5) * (np.pi / 8.0)
    return np.stack([np.cos(angles), np.sin(angles)], axis=1).astype(F32)


def _gradients3() -> np.ndarray:
    phi = (1.0 + 5.0**0.5) / 2.0
    rows: list[tuple[float, float, float]] = []
    for a in (1.0, -1.0):  # icosahedron: cyclic permutations of (0, +-1, +-phi)
        for b in (phi, -phi):
            rows += [(0.0, a, b), (a, b, 0.0), (b, 0.0, a)]
    rows += [(a, b, c) for a in (1.0, -1.0) for b in (1.0, -1.0) for c in (1.0, -1.0)]
    for a in (1.0 / phi, -1.0 / phi):  # dual dodecahedron: cyclic perms of (0, +-phi, +-1/phi)
        for b in (phi, -phi):
            rows += [(0.0, b, a), (b, a, 0.0), (a, 0.0, b)]
    table = np.array(rows)
    return (table / np.linalg.norm(table, axis=1, keepdims=True)).astype(F32)


def _gradients4() -> np.ndarray:
    rows = []
    for zero in range(4):
        for signs in np.ndindex(2, 2, 2):
            row = [1.0 - 2.0 * s for s in signs]
            row.insert(zero, 0.0)
            rows.append(row)
    return (np.array(rows) / np.sqrt(3.0)).astype(F32)


# Gradient tables; 3D rows padded to 4 floats (16-byte rows gather faster).
GRADIENTS = {1: _gradients1(), 2: _gradients2(), 3: _gradients3(), 4: _gradients4()}
_TABLE = {d: np.pad(t, ((0, 0), (0, 1 if d == 3 else 0))) for d, t in GRADIENTS.items()}
_INDEX_SHIFT = {
    1: U32(28),
    2: U32(28),
    3: U32(27),
    4: U32(27),
}  # top 4 or 5 hash bits pick the gradient


# --- integer hashing: hashes.pcgNd(...)[0], with the work that only feeds the other outputs
# left out (the GLSL compiler drops the same dead code).


def _pcg1(x: np.ndarray) -> np.ndarray:
    state = x * U32(747796405)
    state += U32(2891336453)
    word = state >> ((state >> U32(28)) + U32(4))
    word ^= state
    word *= U32(277803737)
    word ^= word >> U32(22)
    return word


def _pcg2d_x(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    x = x * _PCG_A
    x += _PCG_C
    y = y * _PCG_A
    y += _PCG_C
    x += y * _PCG_A
    y += x * _PCG_A
    x ^= x >> U32(16)
    y ^= y >> U32(16)
    x += y * _PCG_A
    x ^= x >> U32(16)
    return x


def _pcg3d_x(x: np.ndarray, y: np.ndarray, z: np.ndarray) -> np.ndarray:
    x = x * _PCG_A
    x += _PCG_C
    y = y * _PCG_A
    y += _PCG_C
    z = z * _PCG_A
    z += _PCG_C
    x += y * z
    y += z * x
    z += x * y
    x ^= x >> U32(16)
    y ^= y >> U32(16)
    z ^= z >> U32(16)
    x += y * z
    return x


def _pcg4d_x(x: np.ndarray, y: np.ndarray, z: np.ndarray, w: np.ndarray) -> np.ndarray:
    x = x * _PCG_A
    x += _PCG_C
    y = y * _PCG_A
    y += _PCG_C
    z = z * _PCG_A
    z += _PCG_C
    w = w * _PCG_A
    w += _PCG_C
    x += y * w
    y += z * x
    z += x * y
    w += y * z
    x ^= x >> U32(16)
    y ^= y >> U32(16)
    w ^= w >> U32(16)
    x += y * w
    return x


# Callable[...]: one hash per dimension, each taking that many coordinate arrays
_PCG_X: dict[int, Callable[..., np.ndarray]] = {1: _pcg1, 2: _pcg2d_x, 3: _pcg3d_x, 4: _pcg4d_x}


def _cell_u32(cell: np.ndarray, seed_mix: np.uint32) -> np.ndarray:
    """hash_cell for one axis: uint(int(cell)) + seed * golden, as in ``hash/cell.glsl``."""
    hashed = cell.astype(np.int32).view(U32)
    hashed += seed_mix
    return hashed


# --- the corner sum shared by every variant


def _corner_sum(
    offsets: Sequence[Sequence[np.ndarray]],
    cells: Sequence[Sequence[np.ndarray]],
    radius2: np.float32,
    want_grad: bool,
) -> tuple[np.ndarray, list[np.ndarray]]:
    """Sum over corners k of max(R2 - |x_k|^2, 0)^4 (g_k . x_k) and its gradient.

    ``offsets[k]`` are the components of x_k (point minus corner), ``cells[k]`` the corner's
    hash_cell values per axis. The order of the float operations matches the GLSL.
    """
    dimension = len(offsets[0])
    table = _TABLE[dimension]
    shift = _INDEX_SHIFT[dimension]
    pcg_x = _PCG_X[dimension]
    value: np.ndarray | None = None
    grad: list[np.ndarray] = []
    for xk, ck in zip(offsets, cells, strict=True):
        index = pcg_x(*ck) >> shift
        rows = np.take(table, index, axis=0)  # one gather of whole rows beats d gathers
        g = [rows[:, axis] for axis in range(dimension)]
        r2 = xk[0] * xk[0]
        for c in xk[1:]:
            r2 += c * c
        w = np.subtract(radius2, r2, out=r2)
        np.maximum(w, F32(0.0), out=w)
        w2 = w * w
        w4 = w2 * w2
        d = g[0] * xk[0]
        for gc, c in zip(g[1:], xk[1:], strict=True):
            d += gc * c
        term = w4 * d
        value = term if value is None else np.add(value, term, out=value)
        if want_grad:
            # d/dx [w^4 (g.x)] = w^4 g - 8 w^3 (g.x) x
            w3d8 = w2 * w
            w3d8 *= d
            w3d8 *= F32(8.0)
            for axis in range(dimension):
                part = w4 * g[axis]
                part -= w3d8 * xk[axis]
                if len(grad) <= axis:
                    grad.append(part)
                else:
                    grad[axis] += part
    assert value is not None
    return value, grad


def _ranks(x0: Sequence[np.ndarray]) -> list[np.ndarray]:
    """Rank (0 = smallest) of each component; ties go to the earlier axis, as in the GLSL."""
    dimension = len(x0)
    ranks = [np.zeros(x0[0].shape, dtype=np.uint8) for _ in range(dimension)]
    for a in range(dimension):
        for b in range(a + 1, dimension):
            ge = x0[a] >= x0[b]
            ranks[a] += ge
            ranks[b] += ~ge
    return ranks


# --- the variants, each on one block of float32 points


def _block1(coords: Sequence[np.ndarray], seed_mix: np.uint32, want_grad: bool):
    (x,) = coords
    i = np.floor(x)
    x0 = x - i
    x1 = x0 - F32(1.0)
    cell = _cell_u32(i, seed_mix)
    corners = [(cell,), (cell + U32(1),)]
    value, grad = _corner_sum([(x0,), (x1,)], corners, _R2_1D, want_grad)
    return value, grad, SCALES["1d"]


def _block2(coords: Sequence[np.ndarray], seed_mix: np.uint32, want_grad: bool):
    x, y = coords
    s = (x + y) * _F2
    i = np.floor(x + s)
    j = np.floor(y + s)
    t = (i + j) * _G2
    x0 = x - i + t
    y0 = y - j + t
    first = x0 > y0  # which edge of the skewed unit square the simplex takes first
    i1 = first.astype(F32)
    j1 = F32(1.0) - i1
    x1 = x0 - i1 + _G2
    y1 = y0 - j1 + _G2
    x2 = x0 - F32(1.0) + F32(0.42264974)
    y2 = y0 - F32(1.0) + F32(0.42264974)
    ci = _cell_u32(i, seed_mix)
    cj = _cell_u32(j, seed_mix)
    cells = [(ci, cj), (ci + first, cj + ~first), (ci + U32(1), cj + U32(1))]
    value, grad = _corner_sum([(x0, y0), (x1, y1), (x2, y2)], cells, _R2, want_grad)
    return value, grad, SCALES["2d"]


def _block3(coords: Sequence[np.ndarray], seed_mix: np.uint32, want_grad: bool):
    x, y, z = coords
    s = (x + y + z) * _F3
    i = np.floor(x + s)
    j = np.floor(y + s)
    k = np.floor(z + s)
    t = (i + j + k) * _G3
    x0 = [x - i + t, y - j + t, z - k + t]
    rank = _ranks(x0)
    o1 = [r >= 2 for r in rank]  # the axis of the largest component
    o2 = [r >= 1 for r in rank]  # ... and of the second largest
    x1 = [c - o.astype(F32) + _G3 for c, o in zip(x0, o1, strict=True)]
    x2 = [c - o.astype(F32) + F32(0.33333334) for c, o in zip(x0, o2, strict=True)]
    x3 = [c - F32(1.0) + F32(0.5) for c in x0]
    base = [_cell_u32(c, seed_mix) for c in (i, j, k)]
    cells = [
        base,
        [b + o for b, o in zip(base, o1, strict=True)],
        [b + o for b, o in zip(base, o2, strict=True)],
        [b + U32(1) for b in base],
    ]
    value, grad = _corner_sum([x0, x1, x2, x3], cells, _R2, want_grad)
    return value, grad, SCALES["3d"]


def _block4(coords: Sequence[np.ndarray], seed_mix: np.uint32, want_grad: bool):
    x, y, z, w = coords
    s = (x + y + z + w) * _F4
    cell = [np.floor(c + s) for c in coords]
    t = (cell[0] + cell[1] + cell[2] + cell[3]) * _G4
    x0 = [c - i + t for c, i in zip(coords, cell, strict=True)]
    rank = _ranks(x0)
    offsets = [x0]
    corners = []
    base = [_cell_u32(c, seed_mix) for c in cell]
    cells = [base]
    for step, unskew in ((3, _G4), (2, F32(0.2763932)), (1, F32(0.4145898))):
        o = [r >= step for r in rank]
        corners.append(o)
        offsets.append([c - oc.astype(F32) + unskew for c, oc in zip(x0, o, strict=True)])
        cells.append([b + oc for b, oc in zip(base, o, strict=True)])
    offsets.append([c - F32(1.0) + F32(0.5527864) for c in x0])
    cells.append([b + U32(1) for b in base])
    value, grad = _corner_sum(offsets, cells, _R2, want_grad)
    return value, grad, SCALES["4d"]


def _wrap(values: np.ndarray, period: int, margin: np.float32) -> np.ndarray:
    """Whole-number-valued float32 ``values`` mod ``period`` (0 = no wrapping), as in the GLSL.

    ``margin`` (less than the spacing of the values) keeps the quotient away from whole
    numbers, so the floor is exact although the division rounds.
    """
    if period == 0:
        return values
    size = F32(period)
    return values - size * np.floor((values + margin) / size)


def _block_periodic2(
    coords: Sequence[np.ndarray], seed_mix: np.uint32, want_grad: bool, period: tuple[int, ...]
):
    x, y = coords
    half = F32(0.5)
    u = x + y * half  # skew: the lattice point (i - j/2, j) goes to (i, j)
    i = np.floor(u)
    j = np.floor(y)
    x0 = x - (i - j * half)
    y0 = y - j
    first = (u - i) > (y - j)
    i1 = first.astype(F32)
    j1 = F32(1.0) - i1
    x1 = x0 - (i1 - j1 * half)
    y1 = y0 - j1
    x2 = x0 - half
    y2 = y0 - F32(1.0)
    px, py = period
    corners = []
    for cu, cv in ((i, j), (i + i1, j + j1), (i + F32(1.0), j + F32(1.0))):
        if py:
            # one period up is (py/2, py) in skewed cells: wrap v, and shift u along with it
            turns = np.floor((cv + half) / F32(py))
            cv = cv - turns * F32(py)
            cu = cu - turns * (F32(py) * half)
        cu = _wrap(cu, px, half)
        corners.append((_cell_u32(cu, seed_mix), _cell_u32(cv, seed_mix)))
    value, grad = _corner_sum([(x0, y0), (x1, y1), (x2, y2)], corners, _R2_PERIODIC2, want_grad)
    return value, grad, SCALES["periodic2d"]


def _block_periodic3(
    coords: Sequence[np.ndarray], seed_mix: np.uint32, want_grad: bool, period: tuple[int, ...]
):
    x, y, z = coords
    half = F32(0.5)
    # skew u = y + z, v = x + z, w = x + y: the BCC lattice goes to Z^3
    skewed = [y + z, x + z, x + y]
    cell = [np.floor(c) for c in skewed]
    frac = [c - i for c, i in zip(skewed, cell, strict=True)]
    ci, cj, ck = cell
    v0 = [(cj + ck - ci) * half, (ci + ck - cj) * half, (ci + cj - ck) * half]
    x0 = [c - v for c, v in zip(coords, v0, strict=True)]
    rank = _ranks(frac)
    offsets = [x0]
    worlds = []
    for step in (2, 1):  # the axis of the largest skewed offset, then of the two largest
        a, b, c = ((r >= step).astype(F32) for r in rank)
        world = [(b + c - a) * half, (a + c - b) * half, (a + b - c) * half]
        worlds.append(world)
        offsets.append([xc - wc for xc, wc in zip(x0, world, strict=True)])
    offsets.append([c - half for c in x0])
    corners = []
    shifts: list[Sequence[np.ndarray | np.float32]] = [[F32(0.0)] * 3, *worlds, [half] * 3]
    for shift in shifts:
        # the corner in world space (multiples of 1/2), wrapped per axis, skewed to its cell
        cx, cy, cz = (_wrap(v + o, p, F32(0.25)) for v, o, p in zip(v0, shift, period, strict=True))
        corners.append([_cell_u32(cc, seed_mix) for cc in (cy + cz, cx + cz, cx + cy)])
    value, grad = _corner_sum(offsets, corners, _R2, want_grad)
    return value, grad, SCALES["periodic3d"]


# --- driver: validation, broadcasting, blocks


def _check_seed(seed: object) -> int:
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer):
        raise InputError(f"seed must be a whole number, got {seed!r}", place="seed")
    return int(seed) % 2**32


def _check_period(period: object, dimension: int) -> tuple[int, ...] | None:
    if period is None:
        return None
    if dimension not in (2, 3):
        raise InputError(
            f"period is supported for 2D and 3D simplex noise, not {dimension}D",
            place="period",
            hint="drop period=, or use 2 or 3 coordinates",
        )
    if isinstance(period, int | np.integer) and not isinstance(period, bool):
        period = (int(period),) * dimension
    try:
        # cast: any object may come in; one that is not iterable raises TypeError, caught here
        values: tuple[object, ...] = tuple(cast("Iterable[object]", period))
    except TypeError:
        values = ()
    whole = [p for p in values if isinstance(p, int | np.integer) and not isinstance(p, bool)]
    if len(values) != dimension or len(whole) != len(values):
        raise InputError(
            f"period must be {dimension} whole numbers (one per axis), got {period!r}",
            place="period",
            hint="e.g. period=(8, 4); 0 means no wrapping along that axis",
        )
    result = tuple(int(p) for p in whole)
    if any(p < 0 or p > _MAX_PERIOD for p in result):
        raise InputError(
            f"period values must be between 0 and {_MAX_PERIOD}, got {result}", place="period"
        )
    if dimension == 2 and result[1] % 2:
        nearby = " or ".join(str(p) for p in sorted({max(2, result[1] - 1), result[1] + 1}))
        raise InputError(
            f"the y period of 2D tileable simplex noise must be even, got {result[1]}",
            place="period",
            hint=f"the triangle lattice repeats every 2 rows along y; use {nearby}",
        )
    return result


def _coordinates(axes: Sequence[Any]) -> list[np.ndarray]:
    arrays = []
    for name, axis in zip("xyzw", axes, strict=False):
        try:
            arrays.append(np.asarray(axis, dtype=F32))
        except (TypeError, ValueError) as error:
            raise InputError(f"coordinate {name} is not numeric: {error}", place=name) from None
    try:
        return list(np.broadcast_arrays(*arrays))
    except ValueError:
        shapes = ", ".join(f"{n}{a.shape}" for n, a in zip("xyzw", arrays, strict=False))
        raise InputError(f"coordinate shapes do not broadcast together: {shapes}") from None


Block = Callable[..., tuple[np.ndarray, list[np.ndarray], float]]


def _run(
    block: Block, coords: list[np.ndarray], seed: int, want_grad: bool, *extra: Any
) -> np.ndarray | tuple[np.ndarray, np.ndarray]:
    shape = coords[0].shape
    dimension = len(coords)
    flat = [np.ascontiguousarray(c).reshape(-1) for c in coords]
    count = flat[0].size
    value = np.empty(count, dtype=F32)
    grad = np.empty((count, dimension), dtype=F32) if want_grad else None
    seed_mix = U32(seed * 0x9E3779B9 % 2**32)  # hash_cell adds seed * golden to every axis

    # One thread: NumPy's per-call overhead keeps threads from scaling on few cores, and
    # they lose badly when the cores are busy (measured: up to 2x slower).
    with np.errstate(over="ignore", invalid="ignore"):
        for start in range(0, count, _CHUNK):
            stop = min(start + _CHUNK, count)
            v, g, scale = block([c[start:stop] for c in flat], seed_mix, want_grad, *extra)
            np.multiply(v, F32(scale), out=value[start:stop])
            if grad is not None:
                for axis, part in enumerate(g):
                    np.multiply(part, F32(scale), out=grad[start:stop, axis])
    if grad is None:
        return value.reshape(shape)
    return value.reshape(shape), grad.reshape(*shape, dimension)


@overload
def simplex_noise(
    x: Any,
    y: Any = None,
    z: Any = None,
    w: Any = None,
    *,
    seed: int = 0,
    grad: Literal[False] = False,
    period: Sequence[int] | int | None = None,
) -> np.ndarray: ...


@overload
def simplex_noise(
    x: Any,
    y: Any = None,
    z: Any = None,
    w: Any = None,
    *,
    seed: int = 0,
    grad: Literal[True],
    period: Sequence[int] | int | None = None,
) -> tuple[np.ndarray, np.ndarray]: ...


@overload
def simplex_noise(
    x: Any,
    y: Any = None,
    z: Any = None,
    w: Any = None,
    *,
    seed: int = 0,
    grad: bool = False,
    period: Sequence[int] | int | None = None,
) -> np.ndarray | tuple[np.ndarray, np.ndarray]: ...


def simplex_noise(
    x: Any,
    y: Any = None,
    z: Any = None,
    w: Any = None,
    *,
    seed: int = 0,
    grad: bool = False,
    period: Sequence[int] | int | None = None,
) -> np.ndarray | tuple[np.ndarray, np.ndarray]:
    """Simplex noise in [-1, 1] at the broadcast coordinates (1D with x alone, 2D adds y, ...).

    ``grad=True`` also returns the analytic gradient, float32 of shape (..., d): the function
    is C^2, so the gradient is continuous everywhere. ``period=(px, py[, pz])`` (whole
    numbers, 2D and 3D only; 0 = no wrapping on that axis) makes the noise tile:
    f(p + px e_x) == f(p), and so on; the 2D y period must be even. The tileable noise uses
    another lattice than the plain one (see the module doc), so it is a different pattern.
    Float32 throughout, matching the GLSL ``simplex_noise*`` functions within 1e-4.
    """
    given = [a is not None for a in (x, y, z, w)]
    if not given[0]:
        raise InputError("the x coordinate is missing (got None)", place="x")
    if given != sorted(given, reverse=True):
        missing = "xyzw"[given.index(False)]
        extra = "xyzw"[len(given) - 1 - given[::-1].index(True)]
        raise InputError(
            f"{extra} was given without {missing}: give the coordinates in order x, y, z, w",
            place=missing,
        )
    axes = [a for a in (x, y, z, w) if a is not None]
    dimension = len(axes)
    seed_value = _check_seed(seed)
    periods = _check_period(period, dimension)
    coords = _coordinates(axes)
    want_grad = bool(grad)
    block: Block
    if periods is None:
        block = {1: _block1, 2: _block2, 3: _block3, 4: _block4}[dimension]
        return _run(block, coords, seed_value, want_grad)
    block = {2: _block_periodic2, 3: _block_periodic3}[dimension]
    return _run(block, coords, seed_value, want_grad, periods)


def glsl_call(
    dimension: int,
    *,
    seed: int = 0,
    grad: bool = False,
    period: Sequence[int] | int | None = None,
) -> GLSLCall:
    """The GLSL call of :func:`simplex_noise` for ``dimension`` (1-4) coordinates.

    With ``grad=True`` it yields d + 1 floats (value, gradient). The 4D gradient needs five
    outputs, more than the GL backend reads back, so ``glsl_call(4, grad=True)`` raises;
    GLSL code can still call ``simplex_noise_grad(vec4 p, uint seed, out vec4 gradient)``.
    """
    if isinstance(dimension, bool) or dimension not in (1, 2, 3, 4):
        raise InputError(
            f"simplex noise has 1 to 4 dimensions, got {dimension!r}", place="dimension"
        )
    seed_value = _check_seed(seed)
    periods = _check_period(period, dimension)
    if grad and dimension == 4:
        raise InputError(
            "the 4D simplex gradient has 5 outputs, more than the GL backend returns (4)",
            place="grad",
            hint="use the NumPy backend for 4D gradients, or call simplex_noise_grad(p, seed, "
            "gradient) in your own GLSL",
        )
    name = "simplex_noise" + ("_periodic" if periods else "") + ("_grad" if grad else "")
    declarations = "uniform uint sw_seed;"
    uniforms: dict[str, object] = {"sw_seed": seed_value}
    if periods is None:
        expression = f"{name}(p, sw_seed)"
    else:
        expression = f"{name}(p, sw_period, sw_seed)"
        declarations += f"\nuniform ivec{dimension} sw_period;"
        uniforms["sw_period"] = periods
    return GLSLCall(
        expression=expression,
        includes=(f"noise/{name}.glsl",),
        outputs=dimension + 1 if grad else 1,
        declarations=declarations,
        uniforms=uniforms,
    )
