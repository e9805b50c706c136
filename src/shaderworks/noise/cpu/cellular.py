"""Numba kernels of the cellular kinds: Worley F1..F4 (:mod:`shaderworks.noise.worley_noise`,
2D and 3D, every metric, jitter, ``k="all"`` and ``combine``) and spot noise
(:mod:`shaderworks.noise.spot_noise`, both versions).

The arithmetic is the twins' own, in float32 and in their order, and the hashes are the
same uint32 words (:mod:`shaderworks.noise.cpu._hash`), so the results agree with NumPy to float
rounding. One point per loop iteration instead of one cell per array pass lets Worley stop
early per point: the search cells are visited in the twin's shell order (nearest possible
point first), and the search ends at the first cell whose lower bound is at least the
current F_kmax key, which cannot change F_1..F_kmax any more (the same result as visiting
them all, see ``worley_noise._distances_block``).
"""

from __future__ import annotations

from typing import Any

import numba
import numpy as np
from numba import njit, prange

from shaderworks.noise import spot_noise as spot_twin
from shaderworks.noise import worley_noise as worley_twin
from shaderworks.noise.cpu import register
from shaderworks.noise.cpu._hash import hash_cell, hash_to_float, pcg2d, pcg3d, seed_term

F32 = np.float32
_HALF = np.float32(0.5)
_ONE = np.float32(1.0)
_ZERO = np.float32(0.0)
_METRIC = {name: index for index, name in enumerate(worley_twin.METRICS)}


@njit(inline="always", cache=True)
def _key2(dx: np.float32, dy: np.float32, metric: int) -> np.float32:
    """Squared euclidean length, or the manhattan / chebyshev length."""
    if metric == 0:
        return dx * dx + dy * dy
    if metric == 1:
        return abs(dx) + abs(dy)
    return max(abs(dx), abs(dy))


@njit(inline="always", cache=True)
def _key3(dx: np.float32, dy: np.float32, dz: np.float32, metric: int) -> np.float32:
    """Squared euclidean length, or the manhattan / chebyshev length."""
    if metric == 0:
        return dx * dx + dy * dy + dz * dz
    if metric == 1:
        return abs(dx) + abs(dy) + abs(dz)
    return max(max(abs(dx), abs(dy)), abs(dz))


# points that visit the search cells together: one AVX-512 vector of float32 (measured
# best of 8..256: larger blocks visit more cells, as a block stops only when all its points
# are done; smaller ones do not fill the vector)
_BLOCK = 16


@njit(parallel=True, cache=True)
def _worley2(
    coords: np.ndarray,
    offsets: np.ndarray,
    bounds: np.ndarray,
    kmax: int,
    metric: int,
    jitter: np.float32,
    seed: np.uint32,
    chunks: int,
    out: np.ndarray,
) -> None:
    """F_1..F_kmax of the (2, n) float32 points into out (kmax, n); offsets (m, d) in the
    mirrored frame with their lower bounds ``bounds`` (m,), in ascending order.

    Blocks of _BLOCK points visit the cells together: the loop over a block's points has a
    constant trip count and no branch, so LLVM vectorises it (the cell, fraction and mirror
    are recomputed per cell: cheaper than loading them); a block stops at the first cell
    whose bound is at least the block's largest F_kmax key."""
    n = out.shape[1]  # points (coords has them padded to whole blocks)
    m = offsets.shape[0]
    inf = np.float32(np.inf)
    blocks = (n + _BLOCK - 1) // _BLOCK
    per_chunk = (blocks + chunks - 1) // chunks
    for chunk in prange(chunks):
        # F_1..F_4 keys of the block, row r at r * _BLOCK (one array: constant distances)
        best = np.empty(4 * _BLOCK, np.float32)
        row = (kmax - 1) * _BLOCK
        for block in range(chunk * per_chunk, min(blocks, (chunk + 1) * per_chunk)):
            start = block * _BLOCK
            count = min(_BLOCK, n - start)
            best[:] = inf
            for j in range(m):
                worst = np.float32(0.0)
                for i in range(_BLOCK):
                    worst = max(worst, best[row + i])
                if worst <= bounds[j]:
                    break  # no cell from here on can lower any F_kmax of the block
                ox = np.int32(offsets[j, 0])
                oy = np.int32(offsets[j, 1])
                for i in range(_BLOCK):
                    p = start + i  # the caller pads the points to whole blocks
                    x = coords[0, p]
                    y = coords[1, p]
                    cxf = np.floor(x)
                    cyf = np.floor(y)
                    fx = x - cxf
                    fy = y - cyf
                    ex = -ox if fx >= _HALF else ox
                    ey = -oy if fy >= _HALF else oy
                    hx = np.uint32(np.uint32(np.int32(cxf)) + np.uint32(ex) + seed)
                    hy = np.uint32(np.uint32(np.int32(cyf)) + np.uint32(ey) + seed)
                    wx, wy = pcg2d(hx, hy)
                    dx = (_HALF + jitter * (hash_to_float(wx) - _HALF)) + (np.float32(ex) - fx)
                    dy = (_HALF + jitter * (hash_to_float(wy) - _HALF)) + (np.float32(ey) - fy)
                    key = _key2(dx, dy, metric)
                    # the twin's min/max network, top down (old values used)
                    b0 = best[i]
                    b1 = best[_BLOCK + i]
                    b2 = best[2 * _BLOCK + i]
                    b3 = best[3 * _BLOCK + i]
                    best[3 * _BLOCK + i] = min(b3, max(b2, key))
                    best[2 * _BLOCK + i] = min(b2, max(b1, key))
                    best[_BLOCK + i] = min(b1, max(b0, key))
                    best[i] = min(b0, key)
            for r in range(kmax):
                for i in range(count):
                    v = best[r * _BLOCK + i]
                    out[r, start + i] = np.sqrt(v) if metric == 0 else v


@njit(parallel=True, cache=True)
def _worley3(
    coords: np.ndarray,
    offsets: np.ndarray,
    bounds: np.ndarray,
    kmax: int,
    metric: int,
    jitter: np.float32,
    seed: np.uint32,
    chunks: int,
    out: np.ndarray,
) -> None:
    """:func:`_worley2` in 3D ((3, n) points, offsets (m, 3))."""
    n = out.shape[1]  # points (coords has them padded to whole blocks)
    m = offsets.shape[0]
    inf = np.float32(np.inf)
    blocks = (n + _BLOCK - 1) // _BLOCK
    per_chunk = (blocks + chunks - 1) // chunks
    for chunk in prange(chunks):
        # F_1..F_4 keys of the block, row r at r * _BLOCK (one array: constant distances)
        best = np.empty(4 * _BLOCK, np.float32)
        row = (kmax - 1) * _BLOCK
        for block in range(chunk * per_chunk, min(blocks, (chunk + 1) * per_chunk)):
            start = block * _BLOCK
            count = min(_BLOCK, n - start)
            best[:] = inf
            for j in range(m):
                worst = np.float32(0.0)
                for i in range(_BLOCK):
                    worst = max(worst, best[row + i])
                if worst <= bounds[j]:
                    break  # no cell from here on can lower any F_kmax of the block
                ox = np.int32(offsets[j, 0])
                oy = np.int32(offsets[j, 1])
                oz = np.int32(offsets[j, 2])
                for i in range(_BLOCK):
                    p = start + i  # the caller pads the points to whole blocks
                    x = coords[0, p]
                    y = coords[1, p]
                    cxf = np.floor(x)
                    cyf = np.floor(y)
                    fx = x - cxf
                    fy = y - cyf
                    ex = -ox if fx >= _HALF else ox
                    ey = -oy if fy >= _HALF else oy
                    hx = np.uint32(np.uint32(np.int32(cxf)) + np.uint32(ex) + seed)
                    hy = np.uint32(np.uint32(np.int32(cyf)) + np.uint32(ey) + seed)
                    z = coords[2, p]
                    czf = np.floor(z)
                    fz = z - czf
                    ez = -oz if fz >= _HALF else oz
                    hz = np.uint32(np.uint32(np.int32(czf)) + np.uint32(ez) + seed)
                    wx, wy, wz = pcg3d(hx, hy, hz)
                    dz = (_HALF + jitter * (hash_to_float(wz) - _HALF)) + (np.float32(ez) - fz)
                    dx = (_HALF + jitter * (hash_to_float(wx) - _HALF)) + (np.float32(ex) - fx)
                    dy = (_HALF + jitter * (hash_to_float(wy) - _HALF)) + (np.float32(ey) - fy)
                    key = _key3(dx, dy, dz, metric)
                    # the twin's min/max network, top down (old values used)
                    b0 = best[i]
                    b1 = best[_BLOCK + i]
                    b2 = best[2 * _BLOCK + i]
                    b3 = best[3 * _BLOCK + i]
                    best[3 * _BLOCK + i] = min(b3, max(b2, key))
                    best[2 * _BLOCK + i] = min(b2, max(b1, key))
                    best[_BLOCK + i] = min(b1, max(b0, key))
                    best[i] = min(b0, key)
            for r in range(kmax):
                for i in range(count):
                    v = best[r * _BLOCK + i]
                    out[r, start + i] = np.sqrt(v) if metric == 0 else v


_TABLES: dict[tuple[int, str, int], tuple[np.ndarray, np.ndarray]] = {}


def _search_table(dimension: int, metric: str, kmax: int) -> tuple[np.ndarray, np.ndarray]:
    """The twin's search offsets for F_kmax in its shell order, with their lower bounds."""
    key = (dimension, metric, kmax)
    if key not in _TABLES:
        offsets = worley_twin.search_offsets(dimension, metric, kmax)
        bounds = np.array([worley_twin._lower_bound(o, metric) for o in offsets.tolist()])
        order = np.argsort(bounds, kind="stable")
        _TABLES[key] = (
            np.ascontiguousarray(offsets[order], dtype=np.int64),
            bounds[order].astype(F32),
        )
    return _TABLES[key]


def _points(axes: tuple[Any, ...]) -> tuple[np.ndarray, tuple[int, ...]]:
    """(d, n) contiguous float32 points (the twin's float32 conversion) and their shape."""
    coords, shape = worley_twin.coordinates(*(a for a in axes if a is not None))
    return np.ascontiguousarray(np.stack(coords)), shape


def _distances(coords: np.ndarray, kmax: int, metric: str, jitter: float, seed: int) -> np.ndarray:
    """(kmax, n) float32 F_1..F_kmax, as ``worley_noise._distances``."""
    offsets, bounds = _search_table(coords.shape[0], metric, kmax)
    n = coords.shape[1]
    out = np.empty((kmax, n), dtype=F32)
    if n == 0:
        return out
    # whole blocks (the last point repeated): a clamped index would stop the vectorising
    padded = -(-n // _BLOCK) * _BLOCK
    if padded != n:
        coords = np.concatenate([coords, np.repeat(coords[:, -1:], padded - n, axis=1)], axis=1)
    chunks = 8 * numba.get_num_threads()
    metric_index = _METRIC[metric]
    kernel = _worley2 if coords.shape[0] == 2 else _worley3
    kernel(coords, offsets, bounds, kmax, metric_index, F32(jitter), seed_term(seed), chunks, out)
    return out


@register("worley")
def worley(
    x: Any,
    y: Any,
    z: Any = None,
    *,
    k: int | str = 1,
    metric: str = "euclidean",
    jitter: float = 1.0,
    seed: int = 0,
    combine: Any = None,
) -> np.ndarray:
    """:func:`shaderworks.noise.worley_noise.worley` on the CPU backend (same options,
    same checks, same float32 results)."""
    kmax = worley_twin._check_k(k)
    worley_twin.check_metric(metric)
    jitter = worley_twin.check_float("jitter", jitter, 0.0, 1.0)
    seed32 = worley_twin.check_seed(seed)
    weights = None
    if combine is not None:
        weights = worley_twin._check_combine(combine)
        nonzero = [i for i, c in enumerate(weights) if c != 0.0]
        kmax = nonzero[-1] + 1 if nonzero else 1
    coords, shape = _points((x, y, z))
    distances = _distances(coords, kmax, metric, jitter, seed32)
    if weights is not None:
        total = np.zeros(distances.shape[1], dtype=F32)
        for i in range(kmax):
            total += F32(weights[i]) * distances[i]
        return total.reshape(shape)
    if k == "all":
        return np.ascontiguousarray(distances.T).reshape(*shape, 4)
    return distances[kmax - 1].reshape(shape)


# --- spot noise ---------------------------------------------------------------------------


@njit(parallel=True, cache=True)
def _spot_kernel(
    x: np.ndarray,
    y: np.ndarray,
    seed: np.uint32,
    hiding: bool,
    density: np.float32,
    radius: np.float32,
    half: np.float32,
    spread: np.float32,
    inv: np.float32,
    thr: np.ndarray,
    out: np.ndarray,
) -> None:
    """spot_noise at the float32 points (x, y) into out (the twin's blocks, per point)."""
    n = x.size
    max_dots = thr.size
    hi = 1 if radius + half > _HALF else 0
    for i in prange(n):
        cxf = np.floor(x[i])
        cyf = np.floor(y[i])
        fx = x[i] - cxf
        fy = y[i] - cyf
        cx = np.int64(cxf)
        cy = np.int64(cyf)
        if hiding:
            sx = -1 if fx >= _HALF else 1
            sy = -1 if fy >= _HALF else 1
            best = np.float32(-1.0)
            for oy in range(-1, hi + 1):
                for ox in range(-1, hi + 1):
                    ex = sx * ox
                    ey = sy * oy
                    fox = np.float32(ex) - fx
                    foy = np.float32(ey) - fy
                    hx = hash_cell(cx + ex, seed)
                    hy = hash_cell(cy + ey, seed)
                    r1 = hash_to_float(pcg3d(hx, hy, np.uint32(0))[0])
                    for s in range(max_dots):
                        if r1 < thr[s]:
                            break  # the thresholds rise: no later slot of this cell exists
                        wx, wy, wr = pcg3d(hx, hy, np.uint32(s + 1))
                        reach = radius * (_ONE - spread * hash_to_float(wr)) + half
                        dx = hash_to_float(wx) + fox
                        dy = hash_to_float(wy) + foy
                        dist = np.sqrt(dx * dx + dy * dy)
                        best = max(best, reach - dist)
        else:
            hx = hash_cell(cx, seed)
            hy = hash_cell(cy, seed)
            r1 = hash_to_float(pcg3d(hx, hy, np.uint32(0))[0])
            wx, wy, wr = pcg3d(hx, hy, np.uint32(1))
            dx = hash_to_float(wx) - fx
            dy = hash_to_float(wy) - fy
            e = radius * (_ONE - spread * hash_to_float(wr)) + half - np.sqrt(dx * dx + dy * dy)
            best = e if r1 > _ONE - density else np.float32(-1.0)
        t = min(max(best * inv, _ZERO), _ONE)
        out[i] = t * t * (np.float32(3.0) - np.float32(2.0) * t)


@register("spot")
def spot(
    x: Any,
    y: Any,
    *,
    density: float = 1.0,
    radius: float = 0.3,
    softness: float = 0.05,
    seed: int = 0,
    grid_hiding: bool = True,
    max_dots: int = 4,
    radius_spread: float = 0.5,
) -> np.ndarray:
    """:func:`shaderworks.noise.spot_noise.spot_noise` on the CPU backend."""
    density, radius, softness, hiding, max_dots, spread = spot_twin._check(
        density, radius, softness, grid_hiding, max_dots, radius_spread
    )
    seed32 = worley_twin.check_seed(seed)
    coords, shape = _points((x, y))
    s32 = F32(softness)
    half = F32(F32(0.5) * s32)
    inv = F32(1.0) / max(s32, F32(1e-6))
    thr = spot_twin.poisson_thresholds(density, max_dots)
    out = np.empty(coords.shape[1], dtype=F32)
    _spot_kernel(
        coords[0],
        coords[1],
        seed_term(seed32),
        hiding,
        F32(density),
        F32(radius),
        half,
        F32(spread),
        F32(inv),
        thr,
        out,
    )
    return out.reshape(shape)


__all__ = ["spot", "worley"]
