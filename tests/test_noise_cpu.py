"""The compiled CPU backend (noise/cpu: lattice and fractal kernels) against the NumPy twins.

Every kind, dimension and option combination at random points, through the public API with
``backend="cpu"``: same dtype, same shape, values within 1e-4 (simplex is bit-equal; value
and Perlin differ by float rounding, ~1e-7, from their fastmath kernels). The GLSL side is covered
by the twins' own parity tests, so cpu == numpy closes the triangle.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from shaderworks import noise
from shaderworks.errors import InputError

pytest.importorskip("numba")

from shaderworks.noise import cpu  # noqa: E402

rng = np.random.default_rng(1414)


def points(dimension: int, count: int = 4000) -> list[np.ndarray]:
    # wide range: negative cells, cells far from the origin (two's complement hashing)
    return list(rng.uniform(-300, 300, size=(dimension, count)).astype(np.float32))


def assert_same(got: Any, want: Any) -> None:
    if isinstance(want, tuple):
        assert isinstance(got, tuple) and len(got) == len(want)
        for g, w in zip(got, want, strict=True):
            assert_same(g, w)
        return
    assert got.dtype == want.dtype and got.shape == want.shape
    assert np.abs(got.astype(np.float64) - want).max() <= 1e-4


def test_kernels_are_registered() -> None:
    """The kinds run compiled, not through the NumPy fallback."""
    cpu._load()
    for kind in ("value", "perlin", "simplex", "fbm", "turbulence", "ridged"):
        assert kind in cpu._REGISTRY


def fail(*args: Any, **kwargs: Any) -> Any:
    raise AssertionError("the NumPy twin ran instead of the kernel")


LATTICE_CASES = [
    ("value", {"interpolation": "cubic"}, (1, 2, 3, 4)),
    ("value", {"interpolation": "linear"}, (1, 2, 3, 4)),
    ("perlin", {"fade": "quintic"}, (1, 2, 3, 4)),
    ("perlin", {"fade": "cubic"}, (1, 2, 3, 4)),
    ("perlin", {"period": (5, 3, 7)}, (2, 3)),
    ("perlin", {"period": (1, 8, 2), "fade": "cubic"}, (2, 3)),
    ("simplex", {}, (1, 2, 3, 4)),
    ("simplex", {"grad": True}, (1, 2, 3, 4)),
    ("simplex", {"period": (6, 4, 3), "grad": True}, (2, 3)),
    ("simplex", {"period": (0, 8, 0)}, (2, 3)),
    ("simplex", {"period": (5, 0, 7), "grad": True}, (2, 3)),
]


@pytest.mark.parametrize(("kind", "options", "dimensions"), LATTICE_CASES)
def test_lattice_kernels_match_numpy(kind: str, options: dict[str, Any], dimensions: Any) -> None:
    twin = {"value": noise.value, "perlin": noise.perlin, "simplex": noise.simplex}[kind]
    for dimension in dimensions:
        coords = points(dimension)
        opts = dict(options)
        if "period" in opts:
            opts["period"] = opts["period"][:dimension]
        for seed in (0, 4_000_000_000):
            want = twin(*coords, seed=seed, **opts)
            got = cpu.evaluate(kind, coords, fail, {"seed": seed, **opts})
            assert_same(got, want)
            assert_same(twin(*coords, seed=seed, backend="cpu", **opts), want)


@pytest.mark.parametrize("shape", ["fbm", "turbulence", "ridged"])
def test_fractal_kernels_match_numpy(shape: str) -> None:
    function = getattr(noise, shape)
    cases: list[tuple[int, dict[str, Any]]] = [
        (1, {"kind": "value", "interpolation": "linear"}),
        (2, {"kind": "perlin", "fade": "cubic", "lacunarity": 1.9, "persistence": 0.7}),
        (3, {"kind": "simplex", "octaves": 3}),
        (4, {"kind": "value", "octaves": 2}),
        (2, {"kind": "perlin", "period": (4, 6)}),
        (3, {"kind": "simplex", "period": (4, 6, 2), "lacunarity": 3}),
    ]
    for dimension, options in cases:
        coords = points(dimension, 2000)
        want = function(*coords, seed=21, **options)
        assert_same(cpu.evaluate(shape, coords, fail, {"seed": 21, **options}), want)
        assert_same(function(*coords, seed=21, backend="cpu", **options), want)


def test_broadcast_shapes_scalars_and_integer_input() -> None:
    x = np.arange(-3, 4).reshape(7, 1)  # integers: the twins convert to float32
    y = np.linspace(-2.5, 2.5, 5).reshape(1, 5)
    for kind in ("value", "perlin", "simplex", "fbm"):
        function = getattr(noise, kind)
        assert_same(function(x, y, backend="cpu"), function(x, y))
    assert_same(noise.simplex(x, y, backend="cpu", grad=True), noise.simplex(x, y, grad=True))
    scalar = noise.perlin(0.3, 0.7, backend="cpu")
    assert np.shape(scalar) == () and scalar == noise.perlin(0.3, 0.7)


def test_cpu_backend_reports_the_twins_errors() -> None:
    x = np.zeros(3)
    with pytest.raises(InputError, match="fade"):
        noise.perlin(x, x, fade="septic", backend="cpu")
    with pytest.raises(InputError, match="period"):
        noise.perlin(x, backend="cpu", period=(4,))
    with pytest.raises(InputError, match="even"):
        noise.simplex(x, x, backend="cpu", period=(4, 3))
    with pytest.raises(InputError, match="octaves"):
        noise.fbm(x, x, backend="cpu", octaves=0)
    with pytest.raises(InputError, match="whole-number lacunarity"):
        noise.fbm(x, x, backend="cpu", lacunarity=2.5, period=(4, 4))
