"""Fractal sums of a base noise: fBm, turbulence and ridged multifractal (NumPy twins).

The GLSL versions are ``shaders/noise/fbm.glsl``, ``turbulence.glsl`` and ``ridged.glsl``.
Each octave o evaluates the base noise at ``p * lacunarity**o`` with seed ``seed + o``,
weighted by ``persistence**o``; the sum is divided by the sum of the weights, so a base noise
in [-1, 1] keeps fBm in [-1, 1] (turbulence and ridged lie in [0, 1]). Arithmetic runs in
float32 in the GLSL order, so both sides agree to float rounding.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from shaderworks.errors import InputError, did_you_mean
from shaderworks.noise.glsl_call import GLSLCall

KINDS = ("value", "perlin", "simplex")
_GLSL_BASE = {"value": "value_noise", "perlin": "perlin_noise", "simplex": "simplex_noise"}
_SHAPES = {"fbm": "fbm", "turbulence": "turbulence", "ridged": "ridged"}
_MACROS = {"fbm": "FBM_NOISE", "turbulence": "TURBULENCE_NOISE", "ridged": "RIDGED_NOISE"}
MAX_OCTAVES = 16


def _base(kind: str) -> Callable[..., np.ndarray]:
    if kind == "value":
        from shaderworks.noise.value_noise import value_noise

        return value_noise
    if kind == "perlin":
        from shaderworks.noise.perlin_noise import perlin_noise

        return perlin_noise
    if kind == "simplex":
        from shaderworks.noise.simplex_noise import simplex_noise

        return simplex_noise
    hint = did_you_mean(str(kind), KINDS) or "kinds: " + ", ".join(KINDS)
    raise InputError(f"unknown noise kind {kind!r} for a fractal sum", place="kind", hint=hint)


def check_fractal_options(octaves: object, lacunarity: object, persistence: object) -> None:
    if isinstance(octaves, bool) or not isinstance(octaves, int | np.integer):
        raise InputError(f"octaves must be a whole number, got {octaves!r}", place="octaves")
    if not 1 <= int(octaves) <= MAX_OCTAVES:
        raise InputError(
            f"octaves must be between 1 and {MAX_OCTAVES}, got {octaves}", place="octaves"
        )
    lacunarity_value = _finite_number("lacunarity", lacunarity)
    persistence_value = _finite_number("persistence", persistence)
    if not lacunarity_value > 0:
        raise InputError(f"lacunarity must be above 0, got {lacunarity}", place="lacunarity")
    if not persistence_value > 0:
        raise InputError(f"persistence must be above 0, got {persistence}", place="persistence")


def _finite_number(name: str, value: object) -> float:
    if not isinstance(value, int | float | np.floating) or not np.isfinite(value):
        raise InputError(f"{name} must be a number, got {value!r}", place=name)
    return float(value)


def _tileable(options: dict[str, Any], kind: str, lacunarity: float) -> tuple[int, ...] | None:
    """The base period of a tileable sum (octave o then has period * lacunarity**o)."""
    period = options.pop("period", None)
    if period is None:
        return None
    if kind not in ("perlin", "simplex"):
        raise InputError(
            f"a tileable fractal sum needs perlin or simplex noise, not {kind}",
            place="kind",
            hint='use kind="perlin" or kind="simplex" with period=...',
        )
    if float(lacunarity) != int(lacunarity) or int(lacunarity) < 1:
        raise InputError(
            f"tiling needs a whole-number lacunarity, got {lacunarity}",
            place="lacunarity",
            hint="octave o repeats with period * lacunarity**o: use e.g. lacunarity=2",
        )
    values = (period,) if isinstance(period, int | np.integer) else tuple(period)
    return tuple(int(v) for v in values)


def _coordinates(*axes: Any) -> list[np.ndarray]:
    given = [a for a in axes if a is not None]
    if not given:
        raise InputError("give at least one coordinate array")
    arrays = np.broadcast_arrays(*(np.asarray(a, dtype=np.float32) for a in given))
    return [np.array(a, dtype=np.float32) for a in arrays]


def _sum(
    shape: str,
    axes: tuple[Any, ...],
    kind: str,
    octaves: int,
    lacunarity: float,
    persistence: float,
    seed: int,
    options: dict[str, Any],
) -> np.ndarray:
    check_fractal_options(octaves, lacunarity, persistence)
    period = _tileable(options, kind, lacunarity)
    base = _base(kind)
    coords = _coordinates(*axes)
    lac = np.float32(lacunarity)
    per = np.float32(persistence)
    total = np.zeros(coords[0].shape, dtype=np.float32)
    amplitude = np.float32(1.0)
    norm = np.float32(0.0)
    for octave in range(int(octaves)):
        if period is not None:
            scale = int(lacunarity) ** octave
            options["period"] = tuple(v * scale for v in period)
        value = np.asarray(base(*coords, seed=(seed + octave) % 2**32, **options), np.float32)
        if shape == "turbulence":
            value = np.abs(value)
        elif shape == "ridged":
            ridge = np.float32(1.0) - np.abs(value)
            value = ridge * ridge
        total += amplitude * value
        norm = np.float32(norm + amplitude)
        coords = [c * lac for c in coords]
        amplitude = np.float32(amplitude * per)
    return total / norm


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
    **options: Any,
) -> np.ndarray:
    """Fractal Brownian motion of ``kind`` noise, in [-1, 1]; ``options`` go to the base."""
    return _sum("fbm", (x, y, z, w), kind, octaves, lacunarity, persistence, seed, options)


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
    **options: Any,
) -> np.ndarray:
    """Sum of |noise| over octaves, in [0, 1] (Perlin's turbulence)."""
    return _sum("turbulence", (x, y, z, w), kind, octaves, lacunarity, persistence, seed, options)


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
    **options: Any,
) -> np.ndarray:
    """Ridged multifractal: sum of (1 - |noise|)^2 over octaves, in [0, 1]."""
    return _sum("ridged", (x, y, z, w), kind, octaves, lacunarity, persistence, seed, options)


def glsl_call(
    dimension: int,
    *,
    shape: str = "fbm",
    kind: str = "perlin",
    octaves: int = 5,
    lacunarity: float = 2.0,
    persistence: float = 0.5,
    seed: int = 0,
    **options: Any,
) -> GLSLCall:
    """The GLSL call of ``shape`` (fbm, turbulence, ridged) over ``kind`` noise."""
    check_fractal_options(octaves, lacunarity, persistence)
    period = _tileable(options, kind, lacunarity)
    if shape not in _SHAPES:
        raise InputError(f"unknown fractal {shape!r}", hint="use " + ", ".join(_SHAPES))
    _base(kind)  # validates the kind
    module = f"{kind}_noise"
    if period is not None:
        return _periodic_call(dimension, shape, kind, module, period, octaves, lacunarity,
                              persistence, seed, options)  # fmt: skip
    base_call = __import__(f"shaderworks.noise.{module}", fromlist=["glsl_call"]).glsl_call(
        dimension, seed=seed, **options
    )
    return GLSLCall(
        expression=f"{shape}(p, sw_octaves, sw_lacunarity, sw_persistence, sw_seed)",
        includes=(*base_call.includes, f"noise/{shape}.glsl"),
        outputs=1,
        declarations=base_call.declarations
        + "\nuniform int sw_octaves;\nuniform float sw_lacunarity;\nuniform float sw_persistence;\n"
        + ("" if "sw_seed" in base_call.declarations else "uniform uint sw_seed;\n"),
        uniforms={
            **base_call.uniforms,
            "sw_seed": seed % 2**32,
            "sw_octaves": int(octaves),
            "sw_lacunarity": float(lacunarity),
            "sw_persistence": float(persistence),
        },
        defines={**base_call.defines, _MACROS[shape]: _GLSL_BASE[kind]},
    )


def _periodic_call(
    dimension: int,
    shape: str,
    kind: str,
    module: str,
    period: tuple[int, ...],
    octaves: int,
    lacunarity: float,
    persistence: float,
    seed: int,
    options: dict[str, Any],
) -> GLSLCall:
    """``fbm_periodic.glsl`` over ``perlin_noise_periodic`` / ``simplex_noise_periodic``."""
    if dimension not in (2, 3):
        raise InputError(f"tileable fractal sums are 2D or 3D, got {dimension}D", place="period")
    base_call = __import__(f"shaderworks.noise.{module}", fromlist=["glsl_call"]).glsl_call(
        dimension, seed=seed, period=period, **options
    )
    return GLSLCall(
        expression="fbm_periodic(p, sw_period, sw_octaves, sw_ilacunarity, sw_persistence, "
        "sw_seed)",
        includes=(*base_call.includes, "noise/fbm_periodic.glsl"),
        outputs=1,
        declarations=base_call.declarations
        + "\nuniform int sw_octaves;\nuniform int sw_ilacunarity;\nuniform float sw_persistence;\n",
        uniforms={
            **base_call.uniforms,
            "sw_octaves": int(octaves),
            "sw_ilacunarity": int(lacunarity),
            "sw_persistence": float(persistence),
        },
        defines={
            **base_call.defines,
            "FBM_PERIODIC_NOISE": f"{kind}_noise_periodic",
            "FBM_PERIODIC_SHAPE": {"fbm": 0, "turbulence": 1, "ridged": 2}[shape],
        },
    )
