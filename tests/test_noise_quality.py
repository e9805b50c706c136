"""The noise library against the lecture's list of good-noise properties (slides 15-23).

Bounds and the values they were set from (measured on this implementation; the measures are
deterministic for fixed seeds, so none of these tests is flaky):

* Isotropy, whitened angular variation, 256x256 at 8 px per lattice unit, 8 seeds averaged,
  over 12 disjoint groups of 8 seeds:
  - main band (0.25-1 cycle per lattice unit): simplex 0.17-0.39, Perlin 0.20-0.51, value
    0.55-0.94. This is mostly estimation noise: most of the energy is there and it is nearly
    isotropic for all three. Bound 0.6 for simplex and Perlin.
  - harmonic band (1-3 cycles per lattice unit): simplex 0.05-0.16 (bound 0.3), Perlin
    2.30-2.55 and value 3.40-3.77 (a square lattice's axes: flagged above 1.5), a 2:1
    stretched simplex 3.1, a sine grating 5.1 (16 without whitening).
* C2 at lattice crossings, largest relative jump of f'' over the 4 crossings of a cut
  (1D, 2D, 3D; seeds 0-9): quintic Perlin 0.02-0.11 (float32 rounding left after the fit),
  cubic Perlin 1.5-5.1. Bounds 0.2 / 0.5, and cubic > 10x quintic. Jumps of f' (C1):
  linearly interpolated value noise 2.2-3.4, the cubic one 0.
* fBm octave amplitudes: ratios within 2.5 % of persistence**o; bound 10 %.
"""

from __future__ import annotations

import sys

import numpy as np
import pytest

from shaderworks.errors import InputError
from shaderworks.noise import api, quality
from shaderworks.noise.report import write_noise_report

SIGNED = ("value", "perlin", "simplex", "fbm", "warped")
ISO_MAIN = 0.6
ISO_HARMONIC = 0.3
LATTICE_AXES = 1.5
C2_SMOOTH = 0.2
C1_KINK = 0.5


def _points(count: int = 20000, spread: float = 50.0) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(7)
    x, y = rng.uniform(-spread, spread, (2, count)).astype(np.float32)
    return x, y


# --------------------------------------------------------------------------- range


@pytest.mark.parametrize("kind", SIGNED)
@pytest.mark.parametrize("backend", ["numpy", "gl"])
def test_signed_noises_stay_in_minus_one_one(kind: str, backend: str) -> None:
    x, y = _points()
    stats = quality.value_stats(quality.evaluate(kind, [x, y], backend=backend))
    assert stats.outside == 0, stats
    assert stats.std > 0.05  # not a constant


def test_worley_and_spot_ranges() -> None:
    x, y = _points()
    f1 = quality.evaluate("worley", [x, y])
    assert quality.value_stats(f1, 0.0, np.sqrt(2.0)).outside == 0
    spots = quality.evaluate("spot", [x, y])
    assert quality.value_stats(spots, 0.0, 1.0).outside == 0
    assert 0 < spots.mean() < 1  # some dots, not all dots


def test_value_stats_and_histogram_count_what_is_outside() -> None:
    values = np.array([-1.5, -1.0, 0.0, 0.25, 1.0, np.nan, 2.0])
    stats = quality.value_stats(values)
    assert (stats.minimum, stats.maximum) == (-1.5, 2.0)
    assert stats.outside == pytest.approx(3 / 7)  # -1.5, NaN, 2.0
    assert isinstance(stats.outside, float)  # plain numbers, not NumPy scalars
    hist = quality.histogram(values, bins=4)
    assert (hist.below, hist.above) == (1, 1)
    assert hist.counts.sum() == 4
    assert np.sum(hist.density * np.diff(hist.edges)) == pytest.approx(1.0)


# --------------------------------------------------------------------------- spectrum


def test_power_spectrum_of_a_sine_peaks_at_its_frequency() -> None:
    n = 128
    x = np.arange(n)
    image = 3.0 + np.sin(2 * np.pi * x / 8)[None, :] * np.ones((n, 1))
    spectrum = quality.power_spectrum(image)
    assert spectrum.shape == (n, n)
    peak = np.unravel_index(np.argmax(spectrum), spectrum.shape)
    assert peak[0] == n // 2 and abs(peak[1] - n // 2) == n // 8  # fy = 0, fx = +-1/8
    freq, radial = quality.radial_profile(spectrum)
    assert freq[np.argmax(radial)] == pytest.approx(1 / 8)
    assert radial[0] < 1e-6 * radial.max()  # the mean was removed


def test_gradient_and_simplex_noise_are_isotropic_where_their_energy_is() -> None:
    seeds = tuple(range(8))
    for kind in ("perlin", "simplex"):
        variation = quality.isotropy(kind, 256, seeds=seeds, band=quality.MAIN_BAND)
        assert variation < ISO_MAIN, (kind, variation)


def test_the_square_lattice_shows_above_the_lattice_frequency() -> None:
    seeds = tuple(range(8))
    harmonic = quality.HARMONIC_BAND
    simplex = quality.isotropy("simplex", 256, seeds=seeds, band=harmonic, backend="gl")
    assert simplex < ISO_HARMONIC
    for kind in ("perlin", "value"):
        variation = quality.isotropy(kind, 256, seeds=seeds, band=harmonic, backend="gl")
        assert variation > LATTICE_AXES, (kind, variation)


def test_anisotropic_inputs_are_flagged() -> None:
    n = 256
    x = np.arange(n)
    grating = np.sin(2 * np.pi * x / 8)[None, :] * np.ones((n, 1))
    spectrum = quality.power_spectrum(grating)
    assert quality.angular_variation(spectrum) > 3.0
    assert quality.angular_variation(spectrum, whiten=False) > 10.0
    # Simplex noise stretched 2:1 along x: its spectrum is squeezed along fy.
    coords = np.arange(n, dtype=np.float32) / 8
    xx, yy = np.meshgrid(coords, coords)
    total = sum(
        quality.power_spectrum(quality.evaluate("simplex", [2 * xx, yy], seed=s)) for s in range(4)
    )
    band = tuple(b / 8 for b in quality.HARMONIC_BAND)
    assert quality.angular_variation(total, band=band) > LATTICE_AXES


# --------------------------------------------------------------------------- smoothness


def test_differences_of_a_parabola() -> None:
    x = np.linspace(0.0, 1.0, 101) ** 1.5  # uneven steps
    d1, d2 = quality.differences(x, x**2)
    np.testing.assert_allclose(d2, 2.0, rtol=1e-9)
    np.testing.assert_allclose(d1, x[1:-1] * 2.0, atol=1e-3)


def test_cut_has_the_requested_samples_and_holds_y_fixed() -> None:
    c = quality.cut("perlin", axis_length=2.0, samples=500)
    assert c.x.shape == c.f.shape == c.d1.shape == c.d2.shape == (500,)
    assert c.x[0] == pytest.approx(0.25) and c.x[-1] == pytest.approx(2.25, abs=1e-6)
    direct = api.perlin(c.x.astype(np.float32), np.float32(quality.CUT_Y))
    np.testing.assert_array_equal(c.f, direct)


@pytest.mark.parametrize("dimension", [1, 2, 3])
def test_quintic_fade_is_c2_and_cubic_is_not(dimension: int) -> None:
    """Lecture slide 23: f'' of gradient noise jumps at the lattice with the cubic fade."""
    for seed in range(3):
        quintic = quality.cut("perlin", dimension=dimension, seed=seed, fade="quintic")
        cubic = quality.cut("perlin", dimension=dimension, seed=seed, fade="cubic")
        smooth = quality.second_difference_jumps(quintic.x, quintic.d2)
        kinked = quality.second_difference_jumps(cubic.x, cubic.d2)
        assert list(smooth.positions) == [1.0, 2.0, 3.0, 4.0]
        assert smooth.max_relative < C2_SMOOTH, smooth
        assert kinked.max_relative > C1_KINK, kinked
        assert kinked.max_relative > 10 * smooth.max_relative


def test_linear_value_noise_kinks_in_the_first_difference() -> None:
    """Slide 18: linear interpolation is not sufficient (f' jumps at the lattice)."""
    linear = quality.cut("value", interpolation="linear")
    cubic = quality.cut("value", interpolation="cubic")
    assert quality.second_difference_jumps(linear.x, linear.d1).max_relative > C1_KINK
    assert quality.second_difference_jumps(cubic.x, cubic.d1).max_relative < C2_SMOOTH


# --------------------------------------------------------------------------- structure


@pytest.mark.parametrize("backend", ["numpy", "gl"])
def test_perlin_vanishes_on_the_lattice(backend: str) -> None:
    for dimension in (1, 2, 3):
        values = quality.lattice_values("perlin", 8, dimension=dimension, backend=backend)
        assert values.shape == (8,) * dimension
        assert np.max(np.abs(values)) <= 1e-6
    fbm = quality.lattice_values("fbm", 8, backend=backend, kind="perlin")
    assert np.max(np.abs(fbm)) <= 1e-6  # every octave's lattice contains the integers
    value = quality.lattice_values("value", 8, backend=backend)
    assert np.max(np.abs(value)) > 0.5  # value noise takes its random values there


@pytest.mark.parametrize("backend", ["numpy", "gl"])
def test_worley_distances_are_ordered(backend: str) -> None:
    x, y = _points(4096, 20.0)
    every = np.asarray(api.worley(x, y, k="all", backend=backend))
    assert every.shape == (4096, 4)
    assert np.all(np.diff(every, axis=-1) >= 0)
    assert np.all(every[..., 0] >= 0)
    for k in range(1, 5):
        np.testing.assert_allclose(api.worley(x, y, k=k, backend=backend), every[..., k - 1])


# --------------------------------------------------------------------------- precision


def test_precision_degrades_monotonically_far_from_the_origin() -> None:
    sweep = quality.precision_sweep("perlin")
    assert [p.offset for p in sweep] == [0.0, 1e3, 1e4, 1e5, 1e6, 1e7]
    distinct = [p.distinct for p in sweep]
    ulps = [p.ulp for p in sweep]
    assert all(a >= b for a, b in zip(distinct, distinct[1:], strict=False)), distinct
    assert all(a < b for a, b in zip(ulps, ulps[1:], strict=False))
    assert distinct[1] == 1.0 and distinct[2] == 1.0  # 1e3, 1e4: every sample resolved
    assert distinct[4] < 0.1 and distinct[5] < 0.01  # 1e6, 1e7: a staircase
    rough = [p.roughness for p in sweep]
    assert rough[0] == 1.0 and rough[1] < 2.0  # smooth at 1e3
    assert all(a <= b for a, b in zip(rough[1:], rough[2:], strict=False)), rough
    assert rough[-1] > 100


# --------------------------------------------------------------------------- fractal sums


def test_fbm_octave_amplitudes_follow_persistence() -> None:
    """Slides 19-20: persistence 1/2 halves each octave (pink), 1 keeps them equal (white)."""
    pink = quality.octave_amplitudes("perlin", persistence=0.5, size=128)
    white = quality.octave_amplitudes("perlin", persistence=1.0, size=128)
    np.testing.assert_allclose(pink.expected, [1, 0.5, 0.25, 0.125, 0.0625])
    assert pink.max_error < 0.1, pink.ratio
    assert white.max_error < 0.1, white.ratio
    assert white.ratio[-1] / pink.ratio[-1] > 10


# --------------------------------------------------------------------------- report


def test_report_writes_a_page_with_its_images(tmp_path) -> None:
    index = write_noise_report(["perlin"], tmp_path, size=64, progress=True)
    assert index == tmp_path / "index.html"
    page = index.read_text(encoding="utf-8")
    images = sorted(p.name for p in tmp_path.glob("*.png"))
    assert {"perlin-samples.png", "perlin-cut.png", "perlin-spectrum.png"} <= set(images)
    for name in images:
        assert f'src="{name}"' in page
        assert (tmp_path / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert '<span class="fail">' not in page  # every perlin check passes
    assert not list(tmp_path.glob(".tmp-*"))  # atomic writes left nothing behind


def test_report_rejects_unknown_and_missing_kinds(tmp_path, monkeypatch) -> None:
    with pytest.raises(InputError, match="unknown noise kind 'perlon'"):
        write_noise_report(["perlon"], tmp_path / "a", progress=False)
    # A module that cannot be imported (None in sys.modules makes the import fail).
    monkeypatch.setitem(sys.modules, "shaderworks.noise.spot_noise", None)
    with pytest.raises(InputError, match="shaderworks.noise.spot_noise is missing"):
        write_noise_report(["perlin", "spot"], tmp_path / "b", progress=False)
    assert not (tmp_path / "b" / "index.html").exists()


def test_report_falls_back_to_numpy_without_gl(tmp_path, monkeypatch) -> None:
    from shaderworks.errors import GLUnavailableError
    from shaderworks.noise import gl_backend

    def no_gl(*args: object, **kwargs: object) -> None:
        raise GLUnavailableError("no EGL here")

    monkeypatch.setattr(gl_backend, "evaluate_call_grid", no_gl)
    # backend="auto" picking GL (as without Numba), which then fails
    monkeypatch.setattr(api, "choose_backend", lambda: ("gl", "a GL renderer"))
    index = write_noise_report(["simplex"], tmp_path, size=32, progress=False)
    page = index.read_text(encoding="utf-8")
    assert "grids on the numpy backend" in page and "no EGL here" in page
    assert '<span class="fail">' not in page
