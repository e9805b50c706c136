"""Public noise functions: one signature, two backends (NumPy twin or the GLSL via GL)."""

from __future__ import annotations

import functools
import importlib
from collections.abc import Sequence
from typing import Any

import numpy as np

from shaderworks.errors import InputError, OptionError, did_you_mean

BACKENDS = ("numpy", "gl", "cpu")
AUTO = "auto"
"""The backend name that picks the fastest usable backend here (:func:`choose_backend`)."""
# kind -> (module, NumPy function name, extra options fixed for that kind)
_KINDS: dict[str, tuple[str, str, dict[str, Any]]] = {
    "value": ("value_noise", "value_noise", {}),
    "perlin": ("perlin_noise", "perlin_noise", {}),
    "simplex": ("simplex_noise", "simplex_noise", {}),
    "fbm": ("fractal", "fbm", {}),
    "turbulence": ("fractal", "turbulence", {"shape": "turbulence"}),
    "ridged": ("fractal", "ridged", {"shape": "ridged"}),
    "worley": ("worley_noise", "worley", {}),
    "spot": ("spot_noise", "spot_noise", {}),
    "warped": ("warp", "warped_noise", {}),
}
KINDS = tuple(_KINDS)
TILEABLE_KINDS = ("perlin", "simplex", "fbm", "turbulence", "ridged")
"""Noise kinds with a periodic (seamless) variant."""


def _check_backend(backend: str) -> str:
    """``backend`` checked, with ``"auto"`` resolved to :func:`choose_backend`'s pick."""
    names = (*BACKENDS, AUTO)
    if backend not in names:
        hint = did_you_mean(str(backend), names) or "backends: " + ", ".join(names)
        raise InputError(f"unknown backend {backend!r}", place="backend", hint=hint)
    return choose_backend()[0] if backend == AUTO else backend


@functools.cache
def choose_backend() -> tuple[str, str]:
    """(backend, why) that ``backend="auto"`` uses in this process (decided once, cached).

    A hardware GL driver runs the GLSL twins fastest ("gl"); on a software renderer
    (llvmpipe) or without a GL context the compiled CPU backend wins ("cpu"; it beats
    llvmpipe several times over on the same cores), and without Numba the GL path on a
    software renderer still beats the NumPy twins, which are the last resort ("numpy").
    Asking creates the GL context if none exists yet.
    """
    from shaderworks.errors import GLUnavailableError
    from shaderworks.noise import cpu

    try:
        from shaderworks.gl.context import capabilities

        caps = capabilities()
    except GLUnavailableError as exc:
        gl_reason = f"no OpenGL context ({exc.message})"
        renderer = None
        software = True
    else:
        renderer, software = caps.renderer, caps.software
        gl_reason = f"{renderer} is a software renderer"
    if renderer is not None and not software:
        return "gl", f"hardware OpenGL renderer ({renderer})"
    if cpu.available():
        return "cpu", f"{gl_reason}; Numba is installed"
    if renderer is not None:
        return "gl", f"{gl_reason}, but Numba is not installed and GL still beats NumPy"
    return "numpy", f"{gl_reason} and Numba is not installed (pip install 'shaderworks[cpu]')"


def _kind(kind: str) -> tuple[Any, Any, dict[str, Any]]:
    if kind not in _KINDS:
        hint = did_you_mean(str(kind), KINDS) or "kinds: " + ", ".join(KINDS)
        raise InputError(f"unknown noise kind {kind!r}", place="kind", hint=hint)
    module_name, function_name, fixed = _KINDS[kind]
    module = importlib.import_module(f"shaderworks.noise.{module_name}")
    return module, getattr(module, function_name), fixed


SEED_RANGE = (0, 2**32 - 1)
"""Seeds the public API takes: the GLSL hashes take a 32-bit uint, so a larger (or negative)
seed would wrap onto another seed's noise."""
_AXES = "xyzw"


def check_seed(seed: object, place: str = "seed") -> int:
    """``seed`` as an int, or an :class:`InputError` naming ``place`` and the range."""
    low, high = SEED_RANGE
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer):
        raise InputError(f"the seed must be a whole number, got {seed!r}", place=place)
    if not low <= int(seed) <= high:
        raise InputError(
            f"the seed must be between {low} and {high}, got {seed}",
            place=place,
            hint="the noise hashes take a 32-bit unsigned seed; a larger or negative one would "
            f"wrap onto another seed's noise (seed % 2**32 = {int(seed) % 2**32})",
        )
    return int(seed)


def _finite_number(value: object, place: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise InputError(f"expected a number, got {value!r}", place=place)
    if not np.isfinite(value):
        raise InputError(f"{value} is not a finite number", place=place)
    return float(value)


def _points(axes: Sequence[Any]) -> list[Any]:
    """The given coordinate arrays, checked: numbers, finite, of shapes that broadcast."""
    coords: list[Any] = []
    for name, axis in zip(_AXES, axes, strict=False):
        if axis is None:
            continue
        try:
            array = np.asarray(axis)
            if array.dtype.kind not in "fiu":  # lists, objects, strings: numbers or an error
                array = array.astype(np.float64)
        except (TypeError, ValueError):
            raise InputError(
                f"coordinates must be numbers or arrays of numbers, got {type(axis).__name__}",
                place=name,
            ) from None
        bad = ~np.isfinite(array) if array.dtype.kind == "f" else None
        if bad is not None and bad.any():
            first = tuple(int(i) for i in np.argwhere(bad)[0])
            where = f" at index {first}" if first else ""
            raise InputError(
                f"coordinates must be finite: {array[bad].flat[0]}{where}",
                place=name,
                hint="replace NaN and inf before evaluating noise (np.nan_to_num)",
            )
        coords.append(axis)
    if not coords:
        raise InputError("give at least one coordinate array")
    shapes = [np.shape(a) for a in coords]
    try:
        np.broadcast_shapes(*shapes)
    except ValueError:
        shown = ", ".join(str(s) for s in shapes)
        raise InputError(
            f"coordinate arrays do not broadcast together: {shown}",
            hint="give arrays of one shape (or shapes NumPy can broadcast, e.g. np.meshgrid)",
        ) from None
    return coords


def _check_options(kind: str, function: Any, options: dict[str, Any], public: str) -> None:
    """Unknown keywords as :class:`~shaderworks.errors.OptionError` naming ``public`` (the
    function the caller called), not the internal one Python would name."""
    import inspect

    parameters = inspect.signature(function).parameters.values()
    allowed = [p.name for p in parameters if p.kind in (p.KEYWORD_ONLY, p.POSITIONAL_OR_KEYWORD)]
    allowed = [name for name in allowed if name not in ("x", "y", "z", "w")] + ["backend"]
    if any(p.kind is p.VAR_KEYWORD for p in parameters):
        # a fractal sum passes the rest on to its base noise: check them against that one
        base = options.get("kind")
        if not isinstance(base, str):
            return
        try:
            _, base_function, _ = _kind(base)
        except InputError:
            return  # an unknown kind is reported where the sum is built
        rest = {k: v for k, v in options.items() if k not in allowed}
        _check_options(base, base_function, rest, public)
        return
    for name in options:
        if name not in allowed:
            hint = did_you_mean(name, allowed) or "options: " + ", ".join(sorted(allowed))
            raise OptionError(f"{public}(): unknown option {name!r} for {kind} noise", hint=hint)


def _evaluate(kind: str, axes: Sequence[Any], backend: str, options: dict[str, Any]) -> Any:
    backend = _check_backend(backend)
    module, function, fixed = _kind(kind)
    _check_options(kind, function, options, kind)
    if "seed" in options:
        options["seed"] = check_seed(options["seed"])
    coords = _points(axes)
    if backend == "numpy":
        return function(*coords, **options)
    if backend == "cpu":
        from shaderworks.noise.cpu import evaluate as evaluate_cpu

        return evaluate_cpu(kind, coords, function, options)
    from shaderworks.noise.gl_backend import evaluate_call

    arrays = np.broadcast_arrays(*(np.asarray(a, dtype=np.float32) for a in coords))
    shape = arrays[0].shape
    points = np.stack([a.ravel() for a in arrays], axis=1)
    call = module.glsl_call(len(coords), **fixed, **options)
    result = evaluate_call(call, points)
    if call.outputs == 1:
        return result.reshape(shape)
    result = result.reshape(*shape, call.outputs)
    if kind == "simplex" and options.get("grad"):
        return result[..., 0], result[..., 1:]
    return result


def value(
    x: Any,
    y: Any = None,
    z: Any = None,
    w: Any = None,
    *,
    seed: int = 0,
    backend: str = "numpy",
    **options: Any,
) -> np.ndarray:
    """Value noise in [-1, 1] (1D-4D); ``interpolation="cubic"`` (default) or ``"linear"``."""
    return _evaluate("value", (x, y, z, w), backend, {"seed": seed, **options})


def perlin(
    x: Any,
    y: Any = None,
    z: Any = None,
    w: Any = None,
    *,
    seed: int = 0,
    backend: str = "numpy",
    **options: Any,
) -> np.ndarray:
    """Gradient (Perlin) noise in [-1, 1] (1D-4D); ``fade="quintic"|"cubic"``,
    ``period=(px, py[, pz])`` for tileable 2D/3D noise."""
    return _evaluate("perlin", (x, y, z, w), backend, {"seed": seed, **options})


def simplex(
    x: Any,
    y: Any = None,
    z: Any = None,
    w: Any = None,
    *,
    seed: int = 0,
    backend: str = "numpy",
    **options: Any,
) -> Any:
    """Simplex noise in [-1, 1] (2D-4D); ``grad=True`` also returns the gradient (..., d);
    ``period=`` for tileable 2D/3D noise."""
    return _evaluate("simplex", (x, y, z, w), backend, {"seed": seed, **options})


def fbm(
    x: Any,
    y: Any = None,
    z: Any = None,
    w: Any = None,
    *,
    kind: str = "perlin",
    octaves: int = 5,
    lacunarity: float = 2.0,
    persistence: float = 0.5,
    seed: int = 0,
    backend: str = "numpy",
    **options: Any,
) -> np.ndarray:
    """Fractal Brownian motion of ``kind`` noise (value, perlin, simplex), in [-1, 1]."""
    opts = dict(kind=kind, octaves=octaves, lacunarity=lacunarity, persistence=persistence)
    return _evaluate("fbm", (x, y, z, w), backend, {**opts, "seed": seed, **options})


def turbulence(
    x: Any,
    y: Any = None,
    z: Any = None,
    w: Any = None,
    *,
    kind: str = "perlin",
    octaves: int = 5,
    lacunarity: float = 2.0,
    persistence: float = 0.5,
    seed: int = 0,
    backend: str = "numpy",
    **options: Any,
) -> np.ndarray:
    """Sum of |noise| over octaves, in [0, 1]."""
    opts = dict(kind=kind, octaves=octaves, lacunarity=lacunarity, persistence=persistence)
    return _evaluate("turbulence", (x, y, z, w), backend, {**opts, "seed": seed, **options})


def ridged(
    x: Any,
    y: Any = None,
    z: Any = None,
    w: Any = None,
    *,
    kind: str = "perlin",
    octaves: int = 5,
    lacunarity: float = 2.0,
    persistence: float = 0.5,
    seed: int = 0,
    backend: str = "numpy",
    **options: Any,
) -> np.ndarray:
    """Ridged multifractal, in [0, 1]."""
    opts = dict(kind=kind, octaves=octaves, lacunarity=lacunarity, persistence=persistence)
    return _evaluate("ridged", (x, y, z, w), backend, {**opts, "seed": seed, **options})


def worley(
    x: Any,
    y: Any,
    z: Any = None,
    *,
    k: int | str = 1,
    metric: str = "euclidean",
    jitter: float = 1.0,
    seed: int = 0,
    backend: str = "numpy",
    **options: Any,
) -> np.ndarray:
    """Worley (cellular) noise F_k, k in 1..4 (``k="all"``: (..., 4)); ``metric`` euclidean,
    manhattan or chebyshev; ``combine=(c1, c2, c3, c4)`` for linear combinations (F2 - F1)."""
    opts = {"k": k, "metric": metric, "jitter": jitter, "seed": seed, **options}
    return _evaluate("worley", (x, y, z), backend, opts)


def spot(x: Any, y: Any, *, seed: int = 0, backend: str = "numpy", **options: Any) -> np.ndarray:
    """Sparse dot (spot) noise: 1 inside random dots, 0 outside (lecture slide 33)."""
    return _evaluate("spot", (x, y), backend, {"seed": seed, **options})


def warped(
    x: Any, y: Any, z: Any = None, *, seed: int = 0, backend: str = "numpy", **options: Any
) -> np.ndarray:
    """Domain-warped noise f(p + a g(p)) (lecture slide 45's idea)."""
    return _evaluate("warped", (x, y, z), backend, {"seed": seed, **options})


def _per_axis(value: float | Sequence[float], count: int, name: str) -> tuple[float, ...]:
    if isinstance(value, int | float | np.integer | np.floating):
        return (_finite_number(value, name),) * count
    if isinstance(value, str | bytes) or not isinstance(value, Sequence | np.ndarray):
        raise InputError(f"{name} needs 1 or {count} numbers, got {value!r}", place=name)
    values = tuple(_finite_number(v, name) for v in value)
    if len(values) != count:
        raise InputError(f"{name} needs 1 or {count} numbers, got {len(values)}", place=name)
    return values


def grid(
    kind: str,
    shape: Sequence[int],
    /,
    *,
    scale: float | Sequence[float] = 8.0,
    offset: float | Sequence[float] = 0.0,
    tile: bool = False,
    backend: str = AUTO,
    **options: Any,
) -> np.ndarray:
    """``kind`` noise on a regular (H, W) or (D, H, W) grid spanning ``scale`` lattice units.

    Sample (k, i, j) lies at ``offset + (j, i, k) * scale / (W, H, D)``. ``tile=True`` makes
    the result seamless (the period is ``scale``, which must then be whole numbers; perlin and
    simplex only). The GL backend computes the coordinates in the shader: nothing is uploaded.
    ``backend="auto"`` (the default) takes :func:`choose_backend`'s pick: GL on a hardware
    driver, the compiled CPU backend on a software renderer or without GL.
    """
    backend = _check_backend(backend)
    module, function, fixed = _kind(kind)
    _check_options(kind, function, options, "grid")
    try:
        dims = tuple(int(s) for s in shape)
    except (TypeError, ValueError):
        dims = ()
    if len(dims) not in (2, 3) or min(dims) < 1:
        raise InputError(
            f"grid shape must be (H, W) or (D, H, W) of positive sizes, got {shape!r}",
            place="shape",
        )
    d = len(dims)
    sizes = dims[::-1]  # W, H[, D]: axis order x, y, z
    scales = _per_axis(scale, d, "scale")
    offsets = _per_axis(offset, d, "offset")
    if min(scales) <= 0:
        raise InputError(
            f"the scale must be above 0, got {scale}",
            place="scale",
            hint="scale counts lattice cells across the grid: 0 samples one point everywhere",
        )
    if "seed" in options:
        options["seed"] = check_seed(options["seed"])
    step = tuple(s / n for s, n in zip(scales, sizes, strict=True))
    if tile:
        if kind not in TILEABLE_KINDS:
            raise InputError(
                f"{kind} noise cannot tile",
                place="tile",
                hint="tile perlin, simplex, or their fbm, turbulence or ridged sums",
            )
        if any(abs(s - round(s)) > 1e-9 or round(s) < 1 for s in scales):
            raise InputError(f"tiling needs a whole-number scale, got {scale}", place="scale")
        options["period"] = tuple(int(round(s)) for s in scales)
    if backend == "gl":
        from shaderworks.noise.gl_backend import evaluate_call_grid

        call = module.glsl_call(d, **fixed, **options)
        return evaluate_call_grid(call, dims, origin=offsets, step=step)
    axes = [
        offsets[i] + np.arange(sizes[i], dtype=np.float32) * np.float32(step[i]) for i in range(d)
    ]
    mesh = np.meshgrid(*axes[::-1], indexing="ij")[::-1]  # back to x, y[, z] order
    if backend == "cpu":
        from shaderworks.noise.cpu import evaluate as evaluate_cpu

        return evaluate_cpu(kind, list(mesh), function, options)
    return function(*mesh, **options)
