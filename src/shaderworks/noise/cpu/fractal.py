"""CPU fractal sums (fBm, turbulence, ridged) over the CPU kernels of their base noise.

The octave loop of :mod:`shaderworks.noise.fractal` with each octave's base noise from the
compiled kernel (:mod:`shaderworks.noise.cpu.lattice`) and the per-octave bookkeeping
(shaping, weighting, the coordinate scaling) in one parallel Numba pass, all float32 in the
twin's order, so the sums equal the NumPy twin's to float rounding (bit for bit over
simplex noise, whose kernel does not use fastmath). A base kind without a CPU
kernel falls back to :func:`shaderworks.noise.cpu.evaluate` (its NumPy twin).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numba import njit, prange

from shaderworks.noise import fractal as _twin
from shaderworks.noise.cpu import _REGISTRY, _load, register

F32 = np.float32
_FBM, _TURBULENCE, _RIDGED = 0, 1, 2
_SHAPES = {"fbm": _FBM, "turbulence": _TURBULENCE, "ridged": _RIDGED}


@njit(parallel=True, cache=True)
def _octave(total, value, amplitude, shape, points, lacunarity):
    """total += amplitude * shaped(value), then points *= lacunarity, as fractal._sum does
    it: one parallel pass per octave (each pass waits for its slowest thread)."""
    for i in prange(total.size):
        v = value[i]
        if shape == 1:
            v = abs(v)
        elif shape == 2:
            ridge = np.float32(np.float32(1.0) - abs(v))
            v = np.float32(ridge * ridge)
        total[i] = np.float32(total[i] + np.float32(amplitude * v))
        for k in range(points.shape[0]):
            points[k, i] = np.float32(points[k, i] * lacunarity)


@njit(parallel=True, cache=True)
def _divide(total, norm):
    for i in prange(total.size):
        total[i] = np.float32(total[i] / norm)


def _sum(
    shape: str,
    coords: tuple[Any, ...],
    kind: str,
    octaves: int,
    lacunarity: float,
    persistence: float,
    seed: int,
    options: dict[str, Any],
) -> np.ndarray:
    _twin.check_fractal_options(octaves, lacunarity, persistence)
    period = _twin._tileable(options, kind, lacunarity)
    numpy_base = _twin._base(kind)  # also checks the kind, with the twin's message
    arrays = _twin._coordinates(*coords)  # float32 arrays of the broadcast shape
    out_shape = arrays[0].shape
    points = np.stack([a.ravel() for a in arrays])  # (d, n), a copy: scaled in place
    flat = list(points)
    _load()
    base = _REGISTRY.get(kind)
    lac = F32(lacunarity)
    per = F32(persistence)
    total = np.zeros(flat[0].size, dtype=F32)
    amplitude = F32(1.0)
    norm = F32(0.0)
    for octave in range(int(octaves)):
        if period is not None:
            scale = int(lacunarity) ** octave
            options["period"] = tuple(v * scale for v in period)
        octave_seed = (seed + octave) % 2**32
        if base is not None:
            value = base(*flat, seed=octave_seed, **options)
        else:
            value = numpy_base(*flat, seed=octave_seed, **options)
        value = np.ascontiguousarray(value, dtype=F32).ravel()
        _octave(total, value, amplitude, _SHAPES[shape], points, lac)
        norm = F32(norm + amplitude)
        amplitude = F32(amplitude * per)
    _divide(total, norm)
    return total.reshape(out_shape)


def _register(shape: str) -> None:
    def function(
        *coords: Any,
        kind: str = "perlin",
        octaves: int = 5,
        lacunarity: float = 2.0,
        persistence: float = 0.5,
        seed: int = 0,
        **options: Any,
    ) -> np.ndarray:
        return _sum(shape, coords, kind, octaves, lacunarity, persistence, seed, options)

    function.__name__ = shape
    function.__doc__ = f"CPU twin of :func:`shaderworks.noise.fractal.{shape}`."
    register(shape)(function)


for _shape in _SHAPES:
    _register(_shape)
