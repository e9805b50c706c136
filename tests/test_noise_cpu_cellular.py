"""The CPU backend's cellular kinds (noise/cpu/cellular.py, noise/cpu/warp.py) against their
NumPy twins at random points: Worley F1..F4 / "all" / combine for every metric, 2D and 3D,
several jitters and seeds; spot noise with and without the grid hiding; warped noise in 2D and
3D with both fades. Through the public API (backend="cpu"), so dtype and shape are checked
as the caller sees them."""

from __future__ import annotations

import importlib
import warnings

import numpy as np
import pytest

from shaderworks import noise
from shaderworks.errors import InputError

pytest.importorskip("numba")

worley_mod = importlib.import_module("shaderworks.noise.worley_noise")
spot_mod = importlib.import_module("shaderworks.noise.spot_noise")
warp_mod = importlib.import_module("shaderworks.noise.warp")
cpu = importlib.import_module("shaderworks.noise.cpu")

rng = np.random.default_rng(20261216)
# points near cell corners and borders too (where the mirrored search reaches furthest)
_RAW = rng.uniform(-60, 60, size=(6000, 3))
_RAW[:1000] = np.round(_RAW[:1000] * 2) / 2 + rng.normal(0, 1e-3, size=(1000, 3))
POINTS = {2: _RAW[:, :2].astype(np.float32), 3: _RAW.astype(np.float32)}
PARITY = 1e-4


def _same(a: np.ndarray, b: np.ndarray) -> None:
    assert a.dtype == b.dtype and a.shape == b.shape
    np.testing.assert_allclose(a, b, rtol=0, atol=PARITY)


def _cpu(function, *args, **options):
    """Run on the CPU backend and fail if it fell back to the NumPy twin (its warning)."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        return function(*args, backend="cpu", **options)


def test_kernels_are_registered() -> None:
    cpu._load()
    for kind in ("worley", "spot", "warped"):
        assert kind in cpu._REGISTRY


@pytest.mark.parametrize("dimension", [2, 3])
@pytest.mark.parametrize("metric", worley_mod.METRICS)
def test_worley_matches_the_twin(dimension: int, metric: str) -> None:
    p = POINTS[dimension].T
    for k in (1, 2, 3, 4, "all"):
        for jitter, seed in ((1.0, 0), (0.6, 12345), (0.0, 7)):
            options = {"k": k, "metric": metric, "jitter": jitter, "seed": seed}
            _same(_cpu(noise.worley, *p, **options), worley_mod.worley(*p, **options))
    combine = (-1.0, 1.0, 0.0, 0.0)
    _same(
        _cpu(noise.worley, *p, metric=metric, combine=combine),
        worley_mod.worley(*p, metric=metric, combine=combine),
    )


def test_worley_shapes_broadcast_and_errors() -> None:
    x = np.linspace(-3, 3, 7)[:, None]
    y = np.linspace(-2, 2, 5)[None, :]
    out = _cpu(noise.worley, x, y, k="all")
    assert out.shape == (7, 5, 4) and out.dtype == np.float32
    _same(out, worley_mod.worley(x, y, k="all"))
    assert _cpu(noise.worley, 0.25, 0.75).shape == ()
    assert _cpu(noise.worley, np.zeros(0), np.zeros(0)).shape == (0,)
    # F_k really grows with k (the kernel keeps the four smallest, sorted)
    f = _cpu(noise.worley, *POINTS[2].T, k="all")
    assert (np.diff(f, axis=-1) >= 0).all() and (f[:, 0] > 0).all()
    with pytest.raises(InputError):
        noise.worley(x, y, k=5, backend="cpu")
    with pytest.raises(InputError):
        noise.worley(x, y, metric="cosine", backend="cpu")
    with pytest.raises(InputError):
        noise.worley(x, y, jitter=1.5, backend="cpu")


@pytest.mark.parametrize(
    "options",
    [
        {},
        {"density": 1.5, "radius": 0.6, "softness": 0.2, "seed": 99},
        {"density": 0.4, "radius": 0.25, "softness": 0.0, "max_dots": 2, "radius_spread": 0.0},
        {"grid_hiding": False, "density": 0.7, "radius": 0.4, "seed": 3},
    ],
)
def test_spot_matches_the_twin(options: dict) -> None:
    p = POINTS[2].T * 2.0
    out = _cpu(noise.spot, *p, **options)
    _same(out, spot_mod.spot_noise(*p, **options))
    assert 0.05 < float((out >= 0.5).mean()) < 0.95


def test_spot_errors() -> None:
    with pytest.raises(InputError):
        noise.spot(0.0, 0.0, density=2.0, grid_hiding=False, backend="cpu")


@pytest.mark.parametrize("dimension", [2, 3])
def test_warped_matches_the_twin(dimension: int) -> None:
    cpu._load()
    if "perlin" not in cpu._REGISTRY:
        pytest.skip("no CPU Perlin kernel yet (warped noise would run on the NumPy twin)")
    p = POINTS[dimension].T * 0.1
    for options in ({}, {"amount": 2.5, "seed": 17, "fade": "cubic"}, {"amount": 0.0}):
        _same(_cpu(noise.warped, *p, **options), warp_mod.warped_noise(*p, **options))
