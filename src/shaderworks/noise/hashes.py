"""NumPy twins of the GLSL hashes in ``shaders/hash``: the same uint32 arithmetic, bit for bit.

NumPy's uint32 arithmetic wraps modulo 2**32 exactly like GLSL's ``uint``, so every function
here returns the same integers as its GLSL namesake for the same input.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

U32 = np.uint32
_GOLDEN = U32(0x9E3779B9)
_LCG_A = U32(1664525)
_LCG_C = U32(1013904223)


def _u32(value: np.ndarray | int) -> npt.NDArray[np.uint32]:
    return np.asarray(value).astype(U32, copy=False)


def pcg(v: np.ndarray) -> np.ndarray:
    """PCG RXS-M-XS hash of uint32 values (Jarzynski & Olano 2020)."""
    with np.errstate(over="ignore"):
        state = _u32(v) * U32(747796405) + U32(2891336453)
        word = ((state >> ((state >> U32(28)) + U32(4))) ^ state) * U32(277803737)
        return (word >> U32(22)) ^ word


def pcg2d(x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """2D -> 2D hash (Jarzynski & Olano 2020)."""
    # The state is in fresh uint32 locals vx, vy (GLSL's v.x, v.y) in pcg2d/3d/4d: rebinding
    # the np.ndarray parameters makes NumPy's stubs lose the dtype (mypy on Python 3.11+).
    with np.errstate(over="ignore"):
        vx = _u32(x) * _LCG_A + _LCG_C
        vy = _u32(y) * _LCG_A + _LCG_C
        vx = vx + vy * _LCG_A
        vy = vy + vx * _LCG_A
        vx = vx ^ (vx >> U32(16))
        vy = vy ^ (vy >> U32(16))
        vx = vx + vy * _LCG_A
        vy = vy + vx * _LCG_A
        vx = vx ^ (vx >> U32(16))
        vy = vy ^ (vy >> U32(16))
        return vx, vy


def pcg3d(x: np.ndarray, y: np.ndarray, z: np.ndarray) -> tuple[np.ndarray, ...]:
    """3D -> 3D hash (Jarzynski & Olano 2020)."""
    with np.errstate(over="ignore"):
        vx = _u32(x) * _LCG_A + _LCG_C
        vy = _u32(y) * _LCG_A + _LCG_C
        vz = _u32(z) * _LCG_A + _LCG_C
        vx = vx + vy * vz
        vy = vy + vz * vx
        vz = vz + vx * vy
        vx = vx ^ (vx >> U32(16))
        vy = vy ^ (vy >> U32(16))
        vz = vz ^ (vz >> U32(16))
        vx = vx + vy * vz
        vy = vy + vz * vx
        vz = vz + vx * vy
        return vx, vy, vz


def pcg4d(x: np.ndarray, y: np.ndarray, z: np.ndarray, w: np.ndarray) -> tuple[np.ndarray, ...]:
    """4D -> 4D hash (Jarzynski & Olano 2020)."""
    with np.errstate(over="ignore"):
        vx = _u32(x) * _LCG_A + _LCG_C
        vy = _u32(y) * _LCG_A + _LCG_C
        vz = _u32(z) * _LCG_A + _LCG_C
        vw = _u32(w) * _LCG_A + _LCG_C
        vx = vx + vy * vw
        vy = vy + vz * vx
        vz = vz + vx * vy
        vw = vw + vy * vz
        vx = vx ^ (vx >> U32(16))
        vy = vy ^ (vy >> U32(16))
        vz = vz ^ (vz >> U32(16))
        vw = vw ^ (vw >> U32(16))
        vx = vx + vy * vw
        vy = vy + vz * vx
        vz = vz + vx * vy
        vw = vw + vy * vz
        return vx, vy, vz, vw


def hash_to_float(h: np.ndarray) -> np.ndarray:
    """uint32 -> float32 in [0, 1) from the top 24 bits (exact, as in ``to_float.glsl``)."""
    return (_u32(h) >> U32(8)).astype(np.float32) * np.float32(1.0 / 16777216.0)


def hash_cell(cell: np.ndarray, seed: int = 0) -> np.ndarray:
    """Integer cell (any int dtype) + seed -> uint32, two's complement like GLSL ``uint(int)``."""
    with np.errstate(over="ignore"):
        wrapped = np.asarray(cell).astype(np.int64).astype(U32)
        return wrapped + U32(seed % 2**32) * _GOLDEN


def floor_cell(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(integer cell as int64, fractional part as float32) of float coordinates."""
    x32 = np.asarray(x, dtype=np.float32)
    cell = np.floor(x32)
    return cell.astype(np.int64), (x32 - cell).astype(np.float32)


def sin_hash(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """The classic ``fract(sin(dot(p, (12.9898, 78.233))) * 43758.5453)`` in float32."""
    x32 = np.asarray(x, dtype=np.float32)
    y32 = np.asarray(y, dtype=np.float32)
    dot = x32 * np.float32(12.9898) + y32 * np.float32(78.233)
    value = np.sin(dot).astype(np.float32) * np.float32(43758.5453)
    return (value - np.floor(value)).astype(np.float32)
