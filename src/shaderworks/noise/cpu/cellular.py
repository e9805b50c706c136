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


_BLOCK = 64  # points updated together per search cell (one SIMD-friendly inner loop)


@njit(inline="always", cache=True)
def _insert(
    b0: np.ndarray, b1: np.ndarray, b2: np.ndarray, b3: np.ndarray, i: int, key: np.float32
) -> None:
    """The twin's min/max network (top down, so the old values are used)."""
    b3[i] = min(b3[i], max(b2[i], key))
    b2[i] = min(b2[i], max(b1[i], key))
    b1[i] = min(b1[i], max(b0[i], key))
    b0[i] = min(b0[i], key)


@njit(parallel=True, cache=True)
def _worley_kernel(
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
    """F_1..F_kmax of the (d, n) float32 points into out (kmax, n); offsets (m, d) in the
    mirrored frame with their lower bounds ``bounds`` (m,), in ascending order.

    Blocks of _BLOCK points visit the cells together (the inner loop over points has no
    branch, so LLVM vectorises it); a block stops at the first cell whose bound is at least
    the block's largest F_kmax key."""
    d = coords.shape[0]
    n = coords.shape[1]
    m = offsets.shape[0]
    inf = np.float32(np.inf)
    blocks = (n + _BLOCK - 1) // _BLOCK
    per_chunk = (blocks + chunks - 1) // chunks
    for chunk in prange(chunks):
        # scratch once per chunk, reused by its blocks
        fx = np.empty(_BLOCK, np.float32)
        fy = np.empty(_BLOCK, np.float32)
        fz = np.zeros(_BLOCK, np.float32)
        cx = np.empty(_BLOCK, np.int64)
        cy = np.empty(_BLOCK, np.int64)
        cz = np.zeros(_BLOCK, np.int64)
        sx = np.empty(_BLOCK, np.int64)
        sy = np.empty(_BLOCK, np.int64)
        sz = np.ones(_BLOCK, np.int64)
        b0 = np.empty(_BLOCK, np.float32)
        b1 = np.empty(_BLOCK, np.float32)
        b2 = np.empty(_BLOCK, np.float32)
        b3 = np.empty(_BLOCK, np.float32)
        last = b0 if kmax == 1 else (b1 if kmax == 2 else (b2 if kmax == 3 else b3))
        for block in range(chunk * per_chunk, min(blocks, (chunk + 1) * per_chunk)):
            start = block * _BLOCK
            count = min(_BLOCK, n - start)
            for i in range(count):
                x = coords[0, start + i]
                y = coords[1, start + i]
                cxf = np.floor(x)
                cyf = np.floor(y)
                fx[i] = x - cxf
                fy[i] = y - cyf
                cx[i] = np.int64(cxf)
                cy[i] = np.int64(cyf)
                sx[i] = -1 if fx[i] >= _HALF else 1
                sy[i] = -1 if fy[i] >= _HALF else 1
                if d == 3:
                    z = coords[2, start + i]
                    czf = np.floor(z)
                    fz[i] = z - czf
                    cz[i] = np.int64(czf)
                    sz[i] = -1 if fz[i] >= _HALF else 1
                b0[i] = inf
                b1[i] = inf
                b2[i] = inf
                b3[i] = inf
            for j in range(m):
                worst = np.float32(0.0)
                for i in range(count):
                    worst = max(worst, last[i])
                if worst <= bounds[j]:
                    break  # no cell from here on can lower any F_kmax of the block
                ox = offsets[j, 0]
                oy = offsets[j, 1]
                if d == 3:
                    oz = offsets[j, 2]
                    for i in range(count):
                        ex = sx[i] * ox
                        ey = sy[i] * oy
                        ez = sz[i] * oz
                        wx, wy, wz = pcg3d(
                            hash_cell(cx[i] + ex, seed),
                            hash_cell(cy[i] + ey, seed),
                            hash_cell(cz[i] + ez, seed),
                        )
                        dx = (_HALF + jitter * (hash_to_float(wx) - _HALF)) + (
                            np.float32(ex) - fx[i]
                        )
                        dy = (_HALF + jitter * (hash_to_float(wy) - _HALF)) + (
                            np.float32(ey) - fy[i]
                        )
                        dz = (_HALF + jitter * (hash_to_float(wz) - _HALF)) + (
                            np.float32(ez) - fz[i]
                        )
                        _insert(b0, b1, b2, b3, i, _key3(dx, dy, dz, metric))
                else:
                    for i in range(count):
                        ex = sx[i] * ox
                        ey = sy[i] * oy
                        wx, wy = pcg2d(hash_cell(cx[i] + ex, seed), hash_cell(cy[i] + ey, seed))
                        dx = (_HALF + jitter * (hash_to_float(wx) - _HALF)) + (
                            np.float32(ex) - fx[i]
                        )
                        dy = (_HALF + jitter * (hash_to_float(wy) - _HALF)) + (
                            np.float32(ey) - fy[i]
                        )
                        _insert(b0, b1, b2, b3, i, _key2(dx, dy, metric))
            for i in range(count):
                if metric == 0:
                    out[0, start + i] = np.sqrt(b0[i])
                    if kmax > 1:
                        out[1, start + i] = np.sqrt(b1[i])
                    if kmax > 2:
                        out[2, start + i] = np.sqrt(b2[i])
                    if kmax > 3:
                        out[3, start + i] = np.sqrt(b3[i])
                else:
                    out[0, start + i] = b0[i]
                    if kmax > 1:
                        out[1, start + i] = b1[i]
                    if kmax > 2:
                        out[2, start + i] = b2[i]
                    if kmax > 3:
                        out[3, start + i] = b3[i]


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
    out = np.empty((kmax, coords.shape[1]), dtype=F32)
    chunks = 8 * numba.get_num_threads()
    metric_index = _METRIC[metric]
    _worley_kernel(
        coords, offsets, bounds, kmax, metric_index, F32(jitter), seed_term(seed), chunks, out
    )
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
