"""Numba versions of :mod:`shaderworks.noise.hashes`, for the CPU kernels.

The same uint32 arithmetic bit for bit: every intermediate is an ``np.uint32`` (Numba wraps
uint32 products and sums modulo 2**32 like GLSL's ``uint``), so the kernels pick the same
lattice values and gradients as the NumPy and GLSL twins. All are ``inline="always"`` scalar
functions, called from inside the ``prange`` loops of the kernel modules.
"""

from __future__ import annotations

import numpy as np
from numba import njit

U32 = np.uint32
_GOLDEN = np.uint32(0x9E3779B9)
_LCG_A = np.uint32(1664525)
_LCG_C = np.uint32(1013904223)
_TO_FLOAT = np.float32(1.0 / 16777216.0)


@njit(inline="always", cache=True)
def pcg(v: np.uint32) -> np.uint32:
    """PCG RXS-M-XS hash of one uint32 (hashes.pcg)."""
    state = np.uint32(np.uint32(v) * np.uint32(747796405) + np.uint32(2891336453))
    shift = np.uint32((state >> np.uint32(28)) + np.uint32(4))
    word = np.uint32(((state >> shift) ^ state) * np.uint32(277803737))
    return np.uint32((word >> np.uint32(22)) ^ word)


@njit(inline="always", cache=True)
def pcg2d(x: np.uint32, y: np.uint32) -> tuple[np.uint32, np.uint32]:
    """2D -> 2D hash (hashes.pcg2d)."""
    vx = np.uint32(np.uint32(x) * _LCG_A + _LCG_C)
    vy = np.uint32(np.uint32(y) * _LCG_A + _LCG_C)
    vx = np.uint32(vx + vy * _LCG_A)
    vy = np.uint32(vy + vx * _LCG_A)
    vx = np.uint32(vx ^ (vx >> np.uint32(16)))
    vy = np.uint32(vy ^ (vy >> np.uint32(16)))
    vx = np.uint32(vx + vy * _LCG_A)
    vy = np.uint32(vy + vx * _LCG_A)
    vx = np.uint32(vx ^ (vx >> np.uint32(16)))
    vy = np.uint32(vy ^ (vy >> np.uint32(16)))
    return vx, vy


@njit(inline="always", cache=True)
def pcg3d(x: np.uint32, y: np.uint32, z: np.uint32) -> tuple[np.uint32, np.uint32, np.uint32]:
    """3D -> 3D hash (hashes.pcg3d)."""
    vx = np.uint32(np.uint32(x) * _LCG_A + _LCG_C)
    vy = np.uint32(np.uint32(y) * _LCG_A + _LCG_C)
    vz = np.uint32(np.uint32(z) * _LCG_A + _LCG_C)
    vx = np.uint32(vx + vy * vz)
    vy = np.uint32(vy + vz * vx)
    vz = np.uint32(vz + vx * vy)
    vx = np.uint32(vx ^ (vx >> np.uint32(16)))
    vy = np.uint32(vy ^ (vy >> np.uint32(16)))
    vz = np.uint32(vz ^ (vz >> np.uint32(16)))
    vx = np.uint32(vx + vy * vz)
    vy = np.uint32(vy + vz * vx)
    vz = np.uint32(vz + vx * vy)
    return vx, vy, vz


@njit(inline="always", cache=True)
def pcg4d(
    x: np.uint32, y: np.uint32, z: np.uint32, w: np.uint32
) -> tuple[np.uint32, np.uint32, np.uint32, np.uint32]:
    """4D -> 4D hash (hashes.pcg4d)."""
    vx = np.uint32(np.uint32(x) * _LCG_A + _LCG_C)
    vy = np.uint32(np.uint32(y) * _LCG_A + _LCG_C)
    vz = np.uint32(np.uint32(z) * _LCG_A + _LCG_C)
    vw = np.uint32(np.uint32(w) * _LCG_A + _LCG_C)
    vx = np.uint32(vx + vy * vw)
    vy = np.uint32(vy + vz * vx)
    vz = np.uint32(vz + vx * vy)
    vw = np.uint32(vw + vy * vz)
    vx = np.uint32(vx ^ (vx >> np.uint32(16)))
    vy = np.uint32(vy ^ (vy >> np.uint32(16)))
    vz = np.uint32(vz ^ (vz >> np.uint32(16)))
    vw = np.uint32(vw ^ (vw >> np.uint32(16)))
    vx = np.uint32(vx + vy * vw)
    vy = np.uint32(vy + vz * vx)
    vz = np.uint32(vz + vx * vy)
    vw = np.uint32(vw + vy * vz)
    return vx, vy, vz, vw


@njit(inline="always", cache=True)
def hash_to_float(h: np.uint32) -> np.float32:
    """uint32 -> float32 in [0, 1) from the top 24 bits (hashes.hash_to_float)."""
    return np.float32(np.uint32(h) >> np.uint32(8)) * _TO_FLOAT


@njit(inline="always", cache=True)
def hash_cell(cell: np.int64, seed_term: np.uint32) -> np.uint32:
    """Integer cell + ``seed_term(seed)`` -> uint32, two's complement like GLSL ``uint(int)``."""
    return np.uint32(np.uint32(cell & np.int64(0xFFFFFFFF)) + seed_term)


def seed_term(seed: int) -> np.uint32:
    """The seed's share of :func:`hash_cell`: ``uint32(seed) * golden`` (computed once, in
    Python, and passed to the kernels)."""
    return np.uint32((seed % 2**32) * 0x9E3779B9 % 2**32)


__all__ = ["hash_cell", "hash_to_float", "pcg", "pcg2d", "pcg3d", "pcg4d", "seed_term"]
