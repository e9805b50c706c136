"""Domain-warped noise on the CPU backend: :func:`shaderworks.noise.warp.warped_noise` with
its three (2D) or four (3D) Perlin evaluations done by the CPU backend's Perlin kernel
(through :func:`shaderworks.noise.cpu.evaluate`, so the NumPy twin stands in, with the
backend's warning, until a Perlin kernel is registered). The displacement ``p + amount * g``
is the twin's float32 arithmetic, so the result matches it to the Perlin kernel's rounding.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from shaderworks.noise import warp as warp_twin
from shaderworks.noise import worley_noise as worley_twin
from shaderworks.noise.cpu import evaluate, register
from shaderworks.noise.perlin_noise import perlin_noise

F32 = np.float32


def _perlin(coords: list[np.ndarray], seed: int, fade: str) -> np.ndarray:
    result = evaluate("perlin", list(coords), perlin_noise, {"seed": seed, "fade": fade})
    return np.asarray(result, dtype=F32).reshape(-1)


@register("warped")
def warped(
    x: Any,
    y: Any,
    z: Any = None,
    *,
    amount: float = 1.0,
    seed: int = 0,
    fade: str = "quintic",
) -> np.ndarray:
    """:func:`shaderworks.noise.warp.warped_noise` on the CPU backend (same options, same
    checks, float32 results of the same shape)."""
    a = F32(worley_twin.check_float("amount", amount, -1e3, 1e3))
    seed32 = worley_twin.check_seed(seed)
    warp_twin._check_fade(fade)
    coords, shape = worley_twin.coordinates(*(c for c in (x, y, z) if c is not None))
    coords = [np.ascontiguousarray(c) for c in coords]
    warped_coords = []
    for axis, c in enumerate(coords):
        g = _perlin(coords, (seed32 + axis + 1) % 2**32, fade)
        warped_coords.append(c + a * g)  # p + amount * g, float32 like the shader
    return _perlin(warped_coords, seed32, fade).reshape(shape)


__all__ = ["warped"]
