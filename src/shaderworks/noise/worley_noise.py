"""Worley (cellular) noise F1..F4 (lecture slides 35-40; Worley, "A Cellular Texture Basis
Function", SIGGRAPH 1996): the NumPy twin of ``shaders/noise/worley_noise.glsl``,
``worley_f1.glsl`` and ``worley_octaves.glsl``.

Every integer cell ``c`` holds one feature point ``c + 0.5 + jitter * (u - 0.5)`` with
``u = hash_to_float(pcgNd(hash_cell(c, seed)))`` (jitter 0: the cell centres, a regular
grid; jitter 1: anywhere in the cell). ``F_k(p)`` is the distance from ``p`` to its k-th
nearest feature point, in the euclidean, manhattan or chebyshev metric.

Which cells must be searched (why 3x3 is not enough)
----------------------------------------------------
Mirror each axis so that ``p`` lies in the lower half of its cell along it (``f' = min(f, 1 - f)``
in [0, 0.5]; the search offsets are flipped back per axis). With jitter <= 1 the point of
cell ``o`` lies in the box ``[o, o + 1]``, so from ``p`` it is at least ``mindist(p, box)``
and at most ``maxdist(p, box)`` away. The k cells with the smallest ``maxdist`` guarantee k
points within ``U_k(p)`` (their k-th smallest maxdist), so ``F_k(p) <= U_k(p)``; a cell with
``mindist >= U_k(p)`` can never lower ``F_k``, and every cell with ``mindist < U_k(p)`` can
(put all other points at their far corners). The exact search set is therefore the union
over f' in [0, 0.5]^d of ``{o : mindist < U_k}`` (:func:`required_offsets` derives it; the
tables below were derived on a 1/256 (2D) and 1/48 (3D) grid, with every excluded cell
touching the bound exactly, gap 0, and every included one exceeding it by >= 0.068).
Smaller jitter shrinks the boxes, which only shrinks the set, so the tables hold for every
jitter in [0, 1].

Cells searched (mirrored frame), F1 / F2 / F3 / F4; the classic unmirrored 3x3 / 3x3x3
window is 9 / 27 cells and misses some F1 points already at jitter 1 (e.g. 2D, p at a cell
corner: the four cells around the corner may all have their points about sqrt(2) away while
the point two cells over sits 1 away):

    ===========  ===================  =========================
    metric       2D                   3D
    ===========  ===================  =========================
    euclidean    12 / 15 / 19 / 19    56 / 72 / 90 / 90
    manhattan    12 / 15 / 21 / 21    80 / 87 / 117 / 117
    chebyshev     8 /  9 / 15 / 15    26 / 27 / 54 / 54
    ===========  ===================  =========================

Manhattan needs offsets of 3 (its unit ball reaches furthest along the axes): even the
"safe" 5x5 / 5x5x5 window is inexact for manhattan F3 in 2D and F1 in 3D.

Ranges (jitter 1; the suprema ``max_p U_k(p)``, reached only when points sit at cell corners;
smaller jitter gives smaller values). 0 <= F1 <= F2 <= F3 <= F4 and

    ===========  =================================  =================================
    metric       2D: F1 / F2 / F3 / F4              3D: F1 / F2 / F3 / F4
    ===========  =================================  =================================
    euclidean    1.4143 / 1.5812 / 1.8028 / 1.8385  1.7321 / 1.7321 / 1.8709 / 1.8709
    manhattan    2 / 2 / 2.5 / 2.5                  3 / 3 / 3 / 3
    chebyshev    1 / 1.5 / 1.5 / 1.5                1 / 1.5 / 1.5 / 1.5
    ===========  =================================  =================================

Typical values stay lower (10^6 random points, jitter 1, 2D euclidean: max F1 1.16,
max F4 1.64).

Speed: the GLSL expands the tables inline (no loop over a const array, which llvmpipe
indexes with a chain of selects); NumPy visits the cells nearest group first and drops the
points whose F_k can no longer change (see ``_distances_block``), and gathers precomputed
feature points from a table when the points cover few cells. The arithmetic is float32 in
the shader's order and the hashes are bit-exact, so NumPy and GLSL agree to float rounding
(measured: bit-identical on llvmpipe).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from shaderworks.errors import InputError
from shaderworks.noise.glsl_call import GLSLCall
from shaderworks.noise.hashes import hash_to_float, pcg2d, pcg3d

F32 = np.float32
U32 = np.uint32
METRICS = ("euclidean", "manhattan", "chebyshev")
_METRIC_DEFINE = {name: index for index, name in enumerate(METRICS)}
_CHUNK = 1 << 15  # points per block, so the per-cell temporaries stay in cache
_MAX_TABLE = 1 << 22  # most cells whose feature points are precomputed in one table
_PRUNE_CELLS = 12  # drop finished points only while at least this many cells are left
_PRUNE_KEEP = 0.6  # ... and only when at most this fraction of the points goes on
_GOLDEN = 0x9E3779B9
_LCG_A = 1664525
_LCG_C = 1013904223

# Search offsets in the mirrored frame (module docstring), sorted so that the first
# counts[k - 1] entries are exactly the cells F_k needs; the same order as worley_offsets.glsl.
_CELL_TEXT: dict[tuple[int, str], tuple[tuple[int, int, int, int], str]] = {
    (2, "euclidean"): (
        (12, 15, 19, 19),
        "-1,-1 -1,0 0,-1 0,0 -1,1 0,1 1,-1 1,0 -2,-1 -2,0 -1,-2 0,-2 1,1 0,2 2,0 -2,1 1,-2 "
        "-1,2 2,-1",
    ),
    (2, "manhattan"): (
        (12, 15, 21, 21),
        "-1,-1 -1,0 0,-1 0,0 -1,1 0,1 1,-1 1,0 -2,-1 -2,0 -1,-2 0,-2 1,1 0,2 2,0 -2,1 -1,2 "
        "1,-2 2,-1 -3,0 0,-3",
    ),
    (2, "chebyshev"): (
        (8, 9, 15, 15),
        "-1,-1 -1,0 0,-1 0,0 -1,1 0,1 1,-1 1,0 1,1 -2,-1 -2,0 -2,1 -1,-2 0,-2 1,-2",
    ),
    (3, "euclidean"): (
        (56, 72, 90, 90),
        "-1,-1,-1 -1,-1,0 -1,0,-1 -1,0,0 0,-1,-1 0,-1,0 0,0,-1 0,0,0 -1,-1,1 -1,0,1 -1,1,-1 "
        "-1,1,0 0,-1,1 0,0,1 0,1,-1 0,1,0 1,-1,-1 1,-1,0 1,0,-1 1,0,0 -1,1,1 0,1,1 1,-1,1 "
        "1,0,1 1,1,-1 1,1,0 -2,-1,-1 -2,-1,0 -2,0,-1 -2,0,0 -1,-2,-1 -1,-2,0 -1,-1,-2 -1,0,-2 "
        "0,-2,-1 0,-2,0 0,-1,-2 0,0,-2 -2,-1,1 -2,0,1 -2,1,-1 -2,1,0 -1,-2,1 -1,1,-2 0,-2,1 "
        "0,1,-2 1,-2,-1 1,-2,0 1,-1,-2 1,0,-2 -2,-2,-1 -2,-2,0 -2,-1,-2 -2,0,-2 -1,-2,-2 "
        "0,-2,-2 1,1,1 -1,0,2 -1,2,0 0,-1,2 0,0,2 0,2,-1 0,2,0 2,-1,0 2,0,-1 2,0,0 0,1,2 "
        "0,2,1 1,0,2 1,2,0 2,0,1 2,1,0 -2,1,1 1,-2,1 1,1,-2 -1,-1,2 -1,2,-1 2,-1,-1 -1,1,2 "
        "-1,2,1 1,-1,2 1,2,-1 2,-1,1 2,1,-1 -2,0,2 -2,2,0 0,-2,2 0,2,-2 2,-2,0 2,0,-2",
    ),
    (3, "manhattan"): (
        (80, 87, 117, 117),
        "-1,-1,-1 -1,-1,0 -1,0,-1 -1,0,0 0,-1,-1 0,-1,0 0,0,-1 0,0,0 -1,-1,1 -1,0,1 -1,1,-1 "
        "-1,1,0 0,-1,1 0,0,1 0,1,-1 0,1,0 1,-1,-1 1,-1,0 1,0,-1 1,0,0 -2,-1,-1 -2,-1,0 "
        "-2,0,-1 -2,0,0 -1,-2,-1 -1,-2,0 -1,-1,-2 -1,0,-2 -1,1,1 0,-2,-1 0,-2,0 0,-1,-2 "
        "0,0,-2 0,1,1 1,-1,1 1,0,1 1,1,-1 1,1,0 -2,-1,1 -2,0,1 -2,1,-1 -2,1,0 -1,-2,1 -1,-1,2 "
        "-1,0,2 -1,1,-2 -1,2,-1 -1,2,0 0,-2,1 0,-1,2 0,0,2 0,1,-2 0,2,-1 0,2,0 1,-2,-1 1,-2,0 "
        "1,-1,-2 1,0,-2 2,-1,-1 2,-1,0 2,0,-1 2,0,0 -3,-1,-1 -3,-1,0 -3,0,-1 -3,0,0 -2,-2,-1 "
        "-2,-2,0 -2,-1,-2 -2,0,-2 -1,-3,-1 -1,-3,0 -1,-2,-2 -1,-1,-3 -1,0,-3 0,-3,-1 0,-3,0 "
        "0,-2,-2 0,-1,-3 0,0,-3 1,1,1 0,1,2 0,2,1 1,0,2 1,2,0 2,0,1 2,1,0 -2,1,1 -1,1,2 "
        "-1,2,1 1,-2,1 1,-1,2 1,1,-2 1,2,-1 2,-1,1 2,1,-1 -3,0,1 -3,1,0 -2,0,2 -2,2,0 -1,0,3 "
        "-1,3,0 0,-3,1 0,-2,2 0,-1,3 0,0,3 0,1,-3 0,2,-2 0,3,-1 0,3,0 1,-3,0 1,0,-3 2,-2,0 "
        "2,0,-2 3,-1,0 3,0,-1 3,0,0",
    ),
    (3, "chebyshev"): (
        (26, 27, 54, 54),
        "-1,-1,-1 -1,-1,0 -1,0,-1 -1,0,0 0,-1,-1 0,-1,0 0,0,-1 0,0,0 -1,-1,1 -1,0,1 -1,1,-1 "
        "-1,1,0 -1,1,1 0,-1,1 0,0,1 0,1,-1 0,1,0 0,1,1 1,-1,-1 1,-1,0 1,-1,1 1,0,-1 1,0,0 "
        "1,0,1 1,1,-1 1,1,0 1,1,1 -2,-1,-1 -2,-1,0 -2,-1,1 -2,0,-1 -2,0,0 -2,0,1 -2,1,-1 "
        "-2,1,0 -2,1,1 -1,-2,-1 -1,-2,0 -1,-2,1 -1,-1,-2 -1,0,-2 -1,1,-2 0,-2,-1 0,-2,0 "
        "0,-2,1 0,-1,-2 0,0,-2 0,1,-2 1,-2,-1 1,-2,0 1,-2,1 1,-1,-2 1,0,-2 1,1,-2",
    ),
}


def _parse_cells(text: str) -> np.ndarray:
    return np.array([[int(v) for v in item.split(",")] for item in text.split()], dtype=np.int64)


_CELLS = {key: (counts, _parse_cells(text)) for key, (counts, text) in _CELL_TEXT.items()}


def search_offsets(dimension: int, metric: str, k: int) -> np.ndarray:
    """The (n, dimension) cell offsets, in the mirrored frame, that F_k is computed from."""
    counts, offsets = _CELLS[(dimension, metric)]
    return offsets[: counts[k - 1]]


def _metric_np(v: np.ndarray, metric: str) -> np.ndarray:
    v = np.abs(v)
    if metric == "euclidean":
        return np.sqrt((v * v).sum(-1))
    if metric == "manhattan":
        return v.sum(-1)
    return v.max(-1)


def required_offsets(
    dimension: int, metric: str, k: int, *, step: float = 1 / 64, reach: int = 4
) -> set[tuple[int, ...]]:
    """Derive the exact search set for F_k (module docstring) by sampling f' in [0, 0.5]^d
    with spacing ``step``: the cells whose nearest possible point beats the guaranteed bound
    U_k somewhere. Slow (seconds); the tables above are its output at a fine ``step``."""
    offsets = np.array(list(itertools.product(range(-reach, reach + 1), repeat=dimension)))
    axis = np.arange(0.0, 0.5 + 1e-12, step)
    samples = np.array(list(itertools.product(axis, repeat=dimension)))
    low = offsets[None].astype(np.float64)
    high = low + 1.0
    gap = np.full(len(offsets), -np.inf)
    for block in np.array_split(samples, max(1, len(samples) // 2000)):
        p = block[:, None, :]
        nearest = _metric_np(np.maximum(0.0, np.maximum(low - p, p - high)), metric)
        farthest = _metric_np(np.maximum(np.abs(low - p), np.abs(high - p)), metric)
        bound = np.partition(farthest, k - 1, axis=1)[:, k - 1 : k]
        gap = np.maximum(gap, (bound - nearest).max(axis=0))
    return {tuple(int(v) for v in o) for o in offsets[gap > 1e-9]}


# --- argument checks ------------------------------------------------------------------------


def _fail(name: str, value: Any, accepted: str) -> InputError:
    return InputError(f"{name} must be {accepted}, got {value!r}", place=name)


def check_seed(seed: Any) -> int:
    """The seed as the GLSL ``uint`` it becomes (wrapped modulo 2**32)."""
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer):
        raise _fail("seed", seed, "an integer")
    return int(seed) % 2**32


def check_float(name: str, value: Any, low: float, high: float) -> float:
    """A real number in [low, high]."""
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise _fail(name, value, f"a number in [{low:g}, {high:g}]")
    number = float(value)
    if not (math.isfinite(number) and low <= number <= high):
        raise _fail(name, value, f"a number in [{low:g}, {high:g}]")
    return number


def check_int(name: str, value: Any, low: int, high: int) -> int:
    """An integer in [low, high]."""
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        raise _fail(name, value, f"an integer in {low}..{high}")
    if not low <= int(value) <= high:
        raise _fail(name, value, f"an integer in {low}..{high}")
    return int(value)


def check_metric(metric: Any) -> str:
    """One of :data:`METRICS`."""
    if not isinstance(metric, str) or metric not in METRICS:
        raise _fail("metric", metric, "one of " + ", ".join(repr(m) for m in METRICS))
    return metric


def check_dimension(dimension: Any, allowed: Sequence[int] = (2, 3)) -> int:
    """A number of coordinates from ``allowed``."""
    if isinstance(dimension, bool) or not isinstance(dimension, int | np.integer):
        raise _fail("dimension", dimension, " or ".join(map(str, allowed)))
    if int(dimension) not in allowed:
        raise _fail("dimension", dimension, " or ".join(map(str, allowed)))
    return int(dimension)


def _check_k(k: Any) -> int:
    if k == "all" and isinstance(k, str):
        return 4
    if isinstance(k, bool) or not isinstance(k, int | np.integer) or not 1 <= int(k) <= 4:
        raise _fail("k", k, "1, 2, 3, 4 or 'all'")
    return int(k)


def _check_combine(combine: Any) -> tuple[float, float, float, float]:
    try:
        values = tuple(float(c) for c in combine)
    except (TypeError, ValueError):
        raise _fail("combine", combine, "four numbers (c1, c2, c3, c4)") from None
    if len(values) != 4 or not all(math.isfinite(v) for v in values):
        raise _fail("combine", combine, "four finite numbers (c1, c2, c3, c4)")
    return values  # len() narrows the tuple to four floats


def coordinates(*axes: Any) -> tuple[list[np.ndarray], tuple[int, ...]]:
    """The coordinate arrays as flat float32 of their broadcast shape, and that shape."""
    arrays = []
    for name, value in zip("xyz", axes, strict=False):
        array = np.asarray(value)
        if array.dtype.kind not in "fiu":
            raise InputError(
                f"coordinate {name} must be a real number array, got dtype {array.dtype}",
                place=name,
            )
        arrays.append(array.astype(F32, copy=False))
    try:
        shape = np.broadcast_shapes(*(a.shape for a in arrays))
    except ValueError as exc:
        shapes = ", ".join(str(a.shape) for a in arrays)
        raise InputError(f"coordinate arrays do not broadcast together: {shapes}") from exc
    return [np.broadcast_to(a, shape).reshape(-1) for a in arrays], shape


# --- the kernel -----------------------------------------------------------------------------


def feature_points(cells: Sequence[np.ndarray], jitter: float, seed: int) -> list[np.ndarray]:
    """The feature point of each integer cell, relative to the cell's corner (float32 per
    axis): ``0.5 + jitter * (hash_to_float(pcgNd(hash_cell(cell, seed))) - 0.5)``."""
    with np.errstate(over="ignore"):
        offset = U32(seed * _GOLDEN % 2**32)
        hashed = [np.asarray(c).astype(np.int64).astype(U32) + offset for c in cells]
        words = pcg2d(*hashed) if len(cells) == 2 else pcg3d(*hashed)
    j = F32(jitter)
    return [F32(0.5) + j * (hash_to_float(w) - F32(0.5)) for w in words]


class _Table:
    """Feature points of every cell in the points' bounding box (plus the search reach),
    precomputed once so the per-point work is a gather instead of a hash."""

    def __init__(self, low: list[int], size: list[int], jitter: float, seed: int) -> None:
        self.low = low
        self.strides = [int(np.prod(size[:a])) for a in range(len(size))]
        axes = [np.arange(lo, lo + n, dtype=np.int64) for lo, n in zip(low, size, strict=True)]
        grids = np.meshgrid(*axes, indexing="ij")
        # flat index = sum(cell_a - low_a) * stride_a with x fastest (Fortran order)
        self.points = [g.ravel(order="F") for g in feature_points(grids, jitter, seed)]


def _plan_table(cells: list[np.ndarray], reach: int, jitter: float, seed: int) -> _Table | None:
    low = [int(c.min()) - reach for c in cells]
    size = [int(c.max()) + reach + 1 - lo for c, lo in zip(cells, low, strict=True)]
    total = math.prod(size)
    if total > _MAX_TABLE or total > 2 * cells[0].size + 4096:
        return None
    return _Table(low, size, jitter, seed)


def _key(deltas: list[np.ndarray], metric: str, out: np.ndarray, tmp: np.ndarray) -> None:
    """The comparison key: squared euclidean length, or the manhattan / chebyshev length."""
    if metric == "euclidean":
        np.multiply(deltas[0], deltas[0], out=out)
        for d in deltas[1:]:
            np.multiply(d, d, out=tmp)
            out += tmp
        return
    np.abs(deltas[0], out=out)
    for d in deltas[1:]:
        np.abs(d, out=tmp)
        if metric == "manhattan":
            out += tmp
        else:
            np.maximum(out, tmp, out=out)


def _insert(best: list[np.ndarray], key: np.ndarray, tmp: np.ndarray) -> None:
    """Insert ``key`` into the ascending list ``best`` (the GLSL's min/max network:
    new_i = min(old_i, max(old_{i-1}, key)), top down so the old values are used)."""
    for i in range(len(best) - 1, 0, -1):
        np.maximum(best[i - 1], key, out=tmp)
        np.minimum(best[i], tmp, out=best[i])
    np.minimum(best[0], key, out=best[0])


def _lower_bound(offset: Sequence[int], metric: str) -> float:
    """The smallest key any point of cell ``offset`` (mirrored frame) can have from any
    position in the half cell [0, 0.5]^d: per axis 0 for -1 and 0, v - 0.5 above, -v - 1
    below."""
    m = [0.0 if v in (-1, 0) else (v - 0.5 if v > 0 else -v - 1.0) for v in offset]
    if metric == "euclidean":
        return sum(x * x for x in m)
    return sum(m) if metric == "manhattan" else max(m)


def _shells(offsets: np.ndarray, metric: str) -> list[tuple[float, np.ndarray]]:
    """The offsets grouped by their lower bound, nearest group first (stable within)."""
    bounds = np.array([_lower_bound(o, metric) for o in offsets.tolist()])
    order = np.argsort(bounds, kind="stable")
    groups: list[tuple[float, np.ndarray]] = []
    for i in order:
        if groups and groups[-1][0] == bounds[i]:
            groups[-1] = (groups[-1][0], np.vstack([groups[-1][1], offsets[i : i + 1]]))
        else:
            groups.append((float(bounds[i]), offsets[i : i + 1]))
    return groups


def _distances_block(
    coords: list[np.ndarray],
    offsets: np.ndarray,
    kmax: int,
    metric: str,
    jitter: float,
    seed: int,
    table: _Table | None,
    want_cell: bool = False,
) -> tuple[list[np.ndarray], list[np.ndarray] | None]:
    """Sorted F_1..F_kmax keys (before the euclidean sqrt) of one block of points, and the
    cell of the F1 point if ``want_cell``.

    The cells are visited nearest group first; before each group, the points whose F_kmax
    key is already at most the group's lower bound are finished (no cell of that group or
    a later one can change them) and drop out, so most points visit only the nearest cells.
    The result is the same as visiting every cell (the min/max network is order-free)."""
    d = len(coords)
    n = coords[0].size
    cell_f = [np.floor(c) for c in coords]
    fract = [c - cf for c, cf in zip(coords, cell_f, strict=True)]
    cells = [cf.astype(np.int64) for cf in cell_f]
    # mirror: +1 where f < 0.5, -1 where f >= 0.5 (the GLSL's 1 - 2 * step(0.5, f))
    signs = [np.where(f >= F32(0.5), np.int64(-1), np.int64(1)) for f in fract]
    base = None
    if table is not None:
        base = sum((c - lo) * st for c, lo, st in zip(cells, table.low, table.strides, strict=True))
    hash_offset = U32(seed * _GOLDEN % 2**32)
    j = F32(jitter)
    best = [np.full(n, np.inf, dtype=F32) for _ in range(kmax)]
    winner = [c.copy() for c in cells] if want_cell else None
    final = best
    final_winner = winner
    ids: np.ndarray | None = None  # block indices of the live points (None: all of them)
    shells = _shells(offsets, metric)
    remaining = len(offsets)
    cache_size = -1
    shift: list[dict[int, np.ndarray]] = []
    index: list[dict[int, np.ndarray]] = []
    for bound, shell in shells:
        live = best[0].size
        # dropping finished points pays off only with enough cells left to skip
        if bound > 0.0 and remaining >= _PRUNE_CELLS:
            keep = best[-1] > F32(bound)
            count = int(np.count_nonzero(keep))
            if count < _PRUNE_KEEP * live:
                if final is best:  # first retirement: keep the full arrays as output
                    final = [b.copy() for b in best]
                    final_winner = [w.copy() for w in winner] if winner else None
                    ids = np.arange(n)
                assert ids is not None
                gone = ids[~keep]
                for i in range(kmax):
                    final[i][gone] = best[i][~keep]
                if winner is not None and final_winner is not None:
                    for a in range(d):
                        final_winner[a][gone] = winner[a][~keep]
                ids = ids[keep]
                fract = [f[keep] for f in fract]
                signs = [sg[keep] for sg in signs]
                cells = [c[keep] for c in cells]
                best = [b[keep] for b in best]
                if base is not None:
                    base = base[keep]
                if winner is not None:
                    winner = [w[keep] for w in winner]
                live = count
                if count == 0:
                    break
        remaining -= len(shell)
        if cache_size != live:  # (re)fill the per-axis tables for the current live points
            cache_size = live
            shift = [{} for _ in range(d)]
            index = [{} for _ in range(d)]
        for a in range(d):
            for v in {int(v) for v in shell[:, a]} - shift[a].keys():
                # float(offset) - f (delta = point + that), and either the table index part
                # or the hashed cell coordinate
                shift[a][v] = (signs[a] * v).astype(F32) - fract[a]
                if base is not None and table is not None:
                    index[a][v] = signs[a] * (v * table.strides[a]) + (base if a == 0 else 0)
                else:
                    with np.errstate(over="ignore"):
                        index[a][v] = (cells[a] + signs[a] * v).astype(U32) + hash_offset
        key = np.empty(live, dtype=F32)
        tmp = np.empty(live, dtype=F32)
        idx = np.empty(live, dtype=np.int64)
        deltas = [np.empty(live, dtype=F32) for _ in range(d)]
        for o in shell:
            if base is not None and table is not None:
                np.add(index[0][o[0]], index[1][o[1]], out=idx)
                if d == 3:
                    idx += index[2][o[2]]
                for a in range(d):
                    np.take(table.points[a], idx, out=deltas[a])
            else:
                with np.errstate(over="ignore"):
                    words = (pcg2d if d == 2 else pcg3d)(*(index[a][o[a]] for a in range(d)))
                for a in range(d):
                    deltas[a][...] = F32(0.5) + j * (hash_to_float(words[a]) - F32(0.5))
            for a in range(d):
                deltas[a] += shift[a][o[a]]
            _key(deltas, metric, key, tmp)
            if winner is not None:
                closer = key < best[0]
                for a in range(d):
                    np.copyto(winner[a], cells[a] + signs[a] * o[a], where=closer)
            _insert(best, key, tmp)
    if final is best:
        return best, winner
    assert ids is not None
    for i in range(kmax):
        final[i][ids] = best[i]
    if winner is not None and final_winner is not None:
        for a in range(d):
            final_winner[a][ids] = winner[a]
    return final, final_winner


def _distances(
    coords: list[np.ndarray],
    kmax: int,
    metric: str,
    jitter: float,
    seed: int,
    want_cell: bool = False,
) -> tuple[np.ndarray, np.ndarray | None]:
    """(kmax, N) float32 distances F_1..F_kmax, and the (N, d) F1 cells if ``want_cell``."""
    d = len(coords)
    n = coords[0].size
    offsets = search_offsets(d, metric, kmax)
    out = np.empty((kmax, n), dtype=F32)
    cells_out = np.empty((n, d), dtype=np.int64) if want_cell else None
    table = None
    if n:
        reach = int(np.abs(offsets).max())
        table = _plan_table([np.floor(c).astype(np.int64) for c in coords], reach, jitter, seed)
    for start in range(0, n, _CHUNK):
        stop = min(start + _CHUNK, n)
        block = [c[start:stop] for c in coords]
        best, winner = _distances_block(
            block, offsets, kmax, metric, jitter, seed, table, want_cell
        )
        for i, b in enumerate(best):
            out[i, start:stop] = np.sqrt(b) if metric == "euclidean" else b
        if cells_out is not None and winner is not None:
            for a in range(d):
                cells_out[start:stop, a] = winner[a]
    return out, cells_out


# --- public functions -----------------------------------------------------------------------


def worley(
    x: Any,
    y: Any,
    z: Any = None,
    *,
    k: int | str = 1,
    metric: str = "euclidean",
    jitter: float = 1.0,
    seed: int = 0,
    combine: Sequence[float] | None = None,
) -> np.ndarray:
    """Worley noise F_k at the points (x, y[, z]) (arrays that broadcast; 2D or 3D).

    ``k`` in 1..4 returns F_k (shape of the broadcast inputs); ``k="all"`` returns
    (..., 4) = (F1, F2, F3, F4). ``combine=(c1, c2, c3, c4)`` returns the linear
    combination ``c1 F1 + c2 F2 + c3 F3 + c4 F4`` instead (e.g. ``(-1, 1, 0, 0)`` for F2 - F1,
    the cell borders), whatever ``k``. ``metric``: "euclidean", "manhattan" or "chebyshev";
    ``jitter`` in [0, 1]: 0 puts the feature points on the cell centres, 1 anywhere in the
    cell. Every F_k is exact (see the module docstring for the search window and ranges).
    Returns float32; the same numbers as GLSL ``worley_noise`` / ``worley_f1``.
    """
    kmax = _check_k(k)
    check_metric(metric)
    jitter = check_float("jitter", jitter, 0.0, 1.0)
    seed32 = check_seed(seed)
    weights = None
    if combine is not None:
        weights = _check_combine(combine)
        nonzero = [i for i, c in enumerate(weights) if c != 0.0]
        kmax = nonzero[-1] + 1 if nonzero else 1
    coords, shape = coordinates(*(a for a in (x, y, z) if a is not None))
    distances, _ = _distances(coords, kmax, metric, jitter, seed32)
    if weights is not None:
        total = np.zeros(distances.shape[1], dtype=F32)
        for i in range(kmax):
            total += F32(weights[i]) * distances[i]
        return total.reshape(shape)
    if k == "all":
        return np.ascontiguousarray(distances.T).reshape(*shape, 4)
    return distances[kmax - 1].reshape(shape)


def worley_cell(
    x: Any, y: Any, z: Any = None, *, metric: str = "euclidean", jitter: float = 1.0, seed: int = 0
) -> np.ndarray:
    """The integer cell (int64, shape (..., d)) whose feature point is the nearest (F1):
    constant over each Voronoi cell, for colouring cells (hash it for a random colour).
    GLSL: the ``out ivecN cell`` overload of ``worley_f1``."""
    check_metric(metric)
    jitter = check_float("jitter", jitter, 0.0, 1.0)
    seed32 = check_seed(seed)
    coords, shape = coordinates(*(a for a in (x, y, z) if a is not None))
    _, cells = _distances(coords, 1, metric, jitter, seed32, want_cell=True)
    assert cells is not None
    return cells.reshape(*shape, len(coords))


def worley_octaves(
    x: Any,
    y: Any,
    z: Any = None,
    *,
    octaves: int = 4,
    lacunarity: float = 2.0,
    gain: float = 0.5,
    metric: str = "euclidean",
    jitter: float = 1.0,
    seed: int = 0,
) -> np.ndarray:
    """Octaves of F1 with increasing point density (lecture slide 37):
    ``sum_{o < octaves} gain^o * F1(p * lacunarity^o, seed + o)``; each octave has its own
    point set (seed + o). Range [0, F1max * sum gain^o] for gain >= 0 (F1max in the module
    docstring). Returns float32; the same numbers as GLSL ``worley_octaves``.
    """
    octaves = check_int("octaves", octaves, 1, 16)
    lacunarity = check_float("lacunarity", lacunarity, 1e-3, 1e3)
    gain = check_float("gain", gain, -1e3, 1e3)
    check_metric(metric)
    jitter = check_float("jitter", jitter, 0.0, 1.0)
    seed32 = check_seed(seed)
    coords, shape = coordinates(*(a for a in (x, y, z) if a is not None))
    total = np.zeros(coords[0].size, dtype=F32)
    freq, amp = F32(1.0), F32(1.0)
    for o in range(octaves):
        scaled = [c * freq for c in coords]
        f1, _ = _distances(scaled, 1, metric, jitter, (seed32 + o) % 2**32)
        total += amp * f1[0]
        freq = F32(freq * F32(lacunarity))
        amp = F32(amp * F32(gain))
    return total.reshape(shape)


def glsl_call(
    dimension: int,
    *,
    seed: int = 0,
    k: int | str = 1,
    metric: str = "euclidean",
    jitter: float = 1.0,
    combine: Sequence[float] | None = None,
) -> GLSLCall:
    """The GLSL call that matches :func:`worley` with the same options (2D or 3D):
    ``worley_f1`` for k=1, ``worley_noise(...)[k-1]`` otherwise, ``dot(c, worley_noise)``
    for ``combine``; 4 outputs for ``k="all"``."""
    check_dimension(dimension)
    kmax = _check_k(k)
    uniforms: dict[str, object] = {
        "sw_seed": check_seed(seed),
        "sw_jitter": check_float("jitter", jitter, 0.0, 1.0),
    }
    declarations = "uniform uint sw_seed;\nuniform float sw_jitter;\n"
    defines = {"WORLEY_METRIC": _METRIC_DEFINE[check_metric(metric)]}
    outputs = 1
    if combine is not None:
        uniforms["sw_combine"] = _check_combine(combine)
        declarations += "uniform vec4 sw_combine;\n"
        expression = "dot(sw_combine, worley_noise(p, sw_jitter, sw_seed))"
        includes: tuple[str, ...] = ("noise/worley_noise.glsl",)
    elif k == "all":
        expression, outputs = "worley_noise(p, sw_jitter, sw_seed)", 4
        includes = ("noise/worley_noise.glsl",)
    elif kmax == 1:
        expression, includes = "worley_f1(p, sw_jitter, sw_seed)", ("noise/worley_f1.glsl",)
    else:
        expression = f"worley_noise(p, sw_jitter, sw_seed)[{kmax - 1}]"
        includes = ("noise/worley_noise.glsl",)
    return GLSLCall(
        expression=expression,
        includes=includes,
        outputs=outputs,
        declarations=declarations,
        uniforms=uniforms,
        defines=defines,
    )


def octaves_glsl_call(
    dimension: int,
    *,
    seed: int = 0,
    octaves: int = 4,
    lacunarity: float = 2.0,
    gain: float = 0.5,
    metric: str = "euclidean",
    jitter: float = 1.0,
) -> GLSLCall:
    """The GLSL call that matches :func:`worley_octaves` with the same options."""
    check_dimension(dimension)
    return GLSLCall(
        expression="worley_octaves(p, sw_octaves, sw_lacunarity, sw_gain, sw_jitter, sw_seed)",
        includes=("noise/worley_octaves.glsl",),
        declarations=(
            "uniform uint sw_seed;\nuniform float sw_jitter;\nuniform int sw_octaves;\n"
            "uniform float sw_lacunarity;\nuniform float sw_gain;\n"
        ),
        uniforms={
            "sw_seed": check_seed(seed),
            "sw_jitter": check_float("jitter", jitter, 0.0, 1.0),
            "sw_octaves": check_int("octaves", octaves, 1, 16),
            "sw_lacunarity": check_float("lacunarity", lacunarity, 1e-3, 1e3),
            "sw_gain": check_float("gain", gain, -1e3, 1e3),
        },
        defines={"WORLEY_METRIC": _METRIC_DEFINE[check_metric(metric)]},
    )
