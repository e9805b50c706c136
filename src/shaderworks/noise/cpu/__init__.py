"""The compiled CPU backend (``backend="cpu"``): Numba kernels of the NumPy twins.

Each kind registers a function with :func:`register` from its own module (lattice noise,
fractal sums, cellular noise, warping); :func:`evaluate` dispatches to it with the checked
coordinate arrays and options the public API (:mod:`shaderworks.noise.api`) passes. The
kernels use the same integer hashes as the GLSL and NumPy versions, so the three agree to
1e-4 (the parity tests cover all three). Numba compiles each kernel once per machine
(``cache=True``: the machine code is kept beside the module); without Numba installed the
NumPy twin runs instead, with a warning.
"""

from __future__ import annotations

import importlib
import importlib.util
import warnings
from collections.abc import Callable
from typing import Any

import numpy as np

# kind -> the function evaluating it: f(*coords, **options) -> array (as the NumPy twin)
_REGISTRY: dict[str, Callable[..., Any]] = {}
# the modules that register kinds, imported on first use (each compiles only what it needs)
_MODULES = ("lattice", "fractal", "cellular", "warp")


def register(kind: str) -> Callable[[Callable[..., Any]], Callable[..., Any]]:
    """Decorator: ``@register("perlin")`` makes the function the CPU backend of ``kind``."""

    def add(function: Callable[..., Any]) -> Callable[..., Any]:
        _REGISTRY[kind] = function
        return function

    return add


_NUMBA: list[bool] = []  # whether Numba can be imported, asked once per process


def available() -> bool:
    """Whether Numba can be imported (the CPU backend compiles with it)."""
    if not _NUMBA:
        _NUMBA.append(importlib.util.find_spec("numba") is not None)
    return _NUMBA[0]


_WARNED: list[bool] = []
_LOADED: list[bool] = []


def _load() -> None:
    """Import the kernel modules (they register their kinds), once: evaluate is a hot path."""
    if not _LOADED:
        for name in _MODULES:
            importlib.import_module(f"shaderworks.noise.cpu.{name}")
        _LOADED.append(True)


def evaluate(
    kind: str, coords: list[Any], numpy_function: Callable[..., Any], options: dict[str, Any]
) -> Any:
    """``kind`` noise at ``coords`` on the CPU backend (the NumPy twin without Numba, or for
    a kind no kernel covers yet, with a warning)."""
    if available():
        _load()
        function = _REGISTRY.get(kind)
        if function is not None:
            return function(*coords, **options)
    if not _WARNED:
        _WARNED.append(True)
        reason = "Numba is not installed" if not available() else f"no kernel for {kind} yet"
        warnings.warn(
            f"backend='cpu': {reason}; using the NumPy twin (pip install 'shaderworks[cpu]')",
            UserWarning,
            stacklevel=4,
        )
    return numpy_function(*coords, **options)


def as_float64(coords: list[Any]) -> tuple[tuple[int, ...], list[np.ndarray]]:
    """(broadcast shape, flat contiguous float64 arrays) of coordinate arrays, for kernels."""
    arrays = np.broadcast_arrays(*(np.asarray(a, dtype=np.float64) for a in coords))
    shape = arrays[0].shape
    return shape, [np.ascontiguousarray(a).ravel() for a in arrays]


__all__ = ["as_float64", "available", "evaluate", "register"]
