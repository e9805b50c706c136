"""An HTML quality report for the noise library: pictures and numbers per noise kind.

:func:`write_noise_report` writes ``folder/index.html`` with PNG figures beside it. For every
kind it shows sample images, the histogram and range, the power spectrum (2D, radial and
angular), a 1D cut with its first and second differences (Perlin: quintic against cubic
fade; value noise: cubic against linear interpolation), the values on the integer lattice,
the float32 precision sweep and, for fBm, the amplitude of every octave. The measures come
from :mod:`shaderworks.noise.quality`; a table marks each against the bound documented in
:data:`BOUNDS` (pass / fail, or "info" where there is no contract to check).

Grids use the backend ``backend="auto"`` picks (GL on a hardware driver, the compiled CPU
backend on a software renderer or without GL: :func:`shaderworks.noise.api.choose_backend`),
NumPy where that cannot run the kind; cuts, lattice values and the precision sweep use NumPy
(the same float32 arithmetic as the GLSL; the chosen backend's agreement with NumPy is
checked on a grid).
"""

from __future__ import annotations

import html
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from datetime import datetime, timezone
from importlib import resources
from pathlib import Path
from string import Template
from typing import Any

import numpy as np

from shaderworks.errors import GLSLError, GLUnavailableError, InputError
from shaderworks.noise import quality

DEFAULT_KINDS = ("value", "perlin", "simplex", "fbm", "worley", "spot", "warped")
SAMPLE_SCALE = 8.0  # lattice units across a sample image
PIXELS_PER_CELL = 8.0  # isotropy grids: the lattice frequency is 1/8 cycle per pixel
ISOTROPY_SEEDS = 4  # spectra averaged for the isotropy numbers
ISOTROPY_MIN_SIZE = 512  # the spectrum grids are at least this big whatever ``size`` is
MIN_SIZE = 32

# Bounds the checks use; measured values and the reasoning are in tests/test_noise_quality.py.
BOUNDS: dict[str, float] = {
    # Whitened angular variation, 4 seeds averaged on 512x512, in the main band (0.25-1
    # cycle per lattice unit, where the energy is) and above the lattice frequency (1-3).
    # Isotropic noise measures <= 0.41 (main) and <= 0.16 (harmonic); Perlin's harmonics
    # 2.3-2.5, value noise's 3.4-3.8: a square lattice's axes.
    "isotropy_main": 0.6,
    "isotropy_harmonic": 0.3,
    # Relative jump of f'' at lattice crossings: C2 (quintic) below, C1 (cubic) above.
    "c2_smooth": 0.2,
    "c1_kink": 0.5,
    # Gradient noise at lattice points (exactly 0 up to float rounding).
    "lattice_zero": 1e-6,
    # |ratio / persistence**o - 1| per fBm octave.
    "octave_error": 0.1,
    # GL against NumPy on the same grid (the package's stated agreement).
    "backend_agreement": 1e-4,
    # Precision sweep: "resolved" while >= 99 % of consecutive samples differ, "smooth"
    # while the second difference is at most 2x as rough as at the origin.
    "resolved": 0.99,
    "smooth": 2.0,
}

# The range each kind promises (None: no promise to check).
_RANGES: dict[str, tuple[float, float] | None] = {
    "value": (-1.0, 1.0),
    "perlin": (-1.0, 1.0),
    "simplex": (-1.0, 1.0),
    "fbm": (-1.0, 1.0),
    "turbulence": (0.0, 1.0),
    "ridged": (0.0, 1.0),
    "worley": (0.0, 1.4143),  # euclidean F1 at jitter 1 (worley.py: sup = sqrt(2))
    "spot": (0.0, 1.0),
    "warped": (-1.0, 1.0),
}
_HIST_RANGE = {
    "worley": (0.0, 1.5),
    "spot": (-0.05, 1.05),
    "turbulence": (0.0, 1.0),
    "ridged": (0.0, 1.0),
}
# Cuts compared side by side (lecture slides 18 and 23).
_VARIANTS: dict[str, tuple[tuple[str, dict[str, Any]], ...]] = {
    "perlin": (("quintic fade", {"fade": "quintic"}), ("cubic fade", {"fade": "cubic"})),
    "value": (
        ("cubic interpolation", {"interpolation": "cubic"}),
        ("linear interpolation", {"interpolation": "linear"}),
    ),
}
_OPTIONS: dict[str, dict[str, Any]] = {"fbm": {"kind": "perlin", "octaves": 5}}
_LATTICE_ZERO = ("perlin", "fbm")  # fBm of Perlin: every octave's lattice holds the integers
_ISOTROPIC = ("perlin", "simplex", "fbm")  # checked in the main band
# No lattice axes above the lattice frequency: simplex noise has no square lattice, and spot
# noise's grid hiding claims to leave no trace of its grid (spot.py).
_ISOTROPIC_HARMONICS = ("simplex", "spot")
_BINARY = ("spot",)  # 0/1 plateaus: the precision sweep's smoothness measures do not apply
_C2 = ("perlin", "simplex", "fbm")
_LATTICE_KINDS = ("value", "perlin", "simplex", "fbm", "turbulence", "ridged")


@dataclass
class Check:
    """One measured number, its bound, and whether it passes (None: information only)."""

    name: str
    value: str
    bound: str
    passed: bool | None
    note: str = ""

    def __post_init__(self) -> None:
        if self.passed is not None:
            self.passed = bool(self.passed)  # NumPy comparisons give np.bool_


@dataclass
class _Section:
    kind: str
    backend: str
    checks: list[Check] = field(default_factory=list)
    figures: list[tuple[str, str, str]] = field(default_factory=list)  # (file, title, text)
    notes: list[str] = field(default_factory=list)
    seconds: float = 0.0


# --------------------------------------------------------------------------- validation


def _check_kinds(kinds: Sequence[str]) -> list[str]:
    """Known kinds whose modules exist; InputError naming the first that does not."""
    from shaderworks.errors import did_you_mean
    from shaderworks.noise import api

    chosen = list(kinds) or list(DEFAULT_KINDS)
    for kind in chosen:
        if kind not in api.KINDS:
            hint = did_you_mean(str(kind), api.KINDS) or "kinds: " + ", ".join(api.KINDS)
            raise InputError(f"unknown noise kind {kind!r}", place="kind", hint=hint)
        probe = np.full(2, 0.5, dtype=np.float32)
        try:
            quality.evaluate(kind, [probe, probe], **_OPTIONS.get(kind, {}))
        except ModuleNotFoundError as exc:
            if not (exc.name or "").startswith("shaderworks"):
                raise
            raise InputError(
                f"noise kind {kind!r} is not available: module {exc.name} is missing",
                place=kind,
                hint="leave it out of the report, or install a version that has it",
            ) from exc
    return chosen


def _grid_backend(kind: str, options: dict[str, Any]) -> tuple[str, str]:
    """(backend, note) for the grids: ``backend="auto"``'s pick (:func:`~shaderworks.noise.api.
    choose_backend`), tried on a small grid first; NumPy where that cannot run here."""
    from shaderworks.noise.api import choose_backend

    backend, why = choose_backend()
    if backend != "numpy":
        try:
            quality.sample_grid(kind, 8, backend=backend, **options)
        except GLUnavailableError as exc:
            backend, why = "numpy", f"no OpenGL context ({exc.message})"
        except (GLSLError, AttributeError, NotImplementedError) as exc:
            # AttributeError: a module without glsl_call (a NumPy-only noise).
            backend, why = "numpy", f"no GLSL version usable ({type(exc).__name__}: {exc})"
    return backend, f"Grids use the {_BACKEND_NAMES[backend]} backend: {why}."


_BACKEND_NAMES = {"gl": "GL", "cpu": "compiled CPU", "numpy": "NumPy"}


# --------------------------------------------------------------------------- figures


def _fmt(value: float) -> str:
    if value == 0 or not np.isfinite(value):
        return str(value)
    if abs(value) >= 1e4 or abs(value) < 1e-3:
        return f"{value:.2e}"
    return f"{value:.4g}"


class _Figures:
    """Makes matplotlib figures (no pyplot state) and saves them atomically as PNG."""

    def __init__(self, folder: Path) -> None:
        from matplotlib.figure import Figure

        self.folder = folder
        self._figure = Figure

    def new(self, width: float, height: float, rows: int = 1, cols: int = 1) -> Any:
        fig = self._figure(figsize=(width, height), dpi=90, layout="constrained")
        axes = fig.subplots(rows, cols, squeeze=False)
        return fig, axes

    def save(self, fig: Any, name: str) -> str:
        from shaderworks.io.writers import atomic_path

        path = self.folder / name
        with atomic_path(path) as tmp:
            fig.savefig(tmp, format="png")
        return name


def _image(ax: Any, data: np.ndarray, title: str, cmap: str = "gray", **kw: Any) -> Any:
    im = ax.imshow(data, cmap=cmap, interpolation="nearest", **kw)
    ax.set_title(title, fontsize=9)
    ax.set_xticks([])
    ax.set_yticks([])
    return im


# --------------------------------------------------------------------------- one kind


def _samples(sec: _Section, figs: _Figures, size: int, seed: int, opts: dict[str, Any]) -> Any:
    kind, backend = sec.kind, sec.backend
    main = quality.sample_grid(kind, size, scale=SAMPLE_SCALE, seed=seed, backend=backend, **opts)
    other = quality.sample_grid(
        kind, size, scale=SAMPLE_SCALE, seed=seed + 1, backend=backend, **opts
    )
    zoom = quality.sample_grid(kind, size, scale=2.0, seed=seed, backend=backend, **opts)
    low, high = _HIST_RANGE.get(kind, (-1.0, 1.0))
    fig, axes = figs.new(12, 4.3, 1, 3)
    for ax, data, title in (
        (axes[0, 0], main, f"seed {seed}, {SAMPLE_SCALE:g} cells across"),
        (axes[0, 1], other, f"seed {seed + 1}"),
        (axes[0, 2], zoom, f"seed {seed}, 2 cells across (zoom)"),
    ):
        im = _image(ax, data, title, vmin=low, vmax=high)
    fig.colorbar(im, ax=axes[0, :], shrink=0.8)
    name = figs.save(fig, f"{kind}-samples.png")
    sec.figures.append((name, "Samples", f"{size}x{size} grid, {backend} backend."))
    return main


def _range(sec: _Section, figs: _Figures, values: np.ndarray) -> None:
    kind = sec.kind
    contract = _RANGES.get(kind)
    low, high = contract if contract is not None else (-np.inf, np.inf)
    stats = quality.value_stats(values, low, high)
    shown = _HIST_RANGE.get(kind, (-1.0, 1.0))
    hist = quality.histogram(values, bins=64, range=shown)
    fig, axes = figs.new(6, 3)
    ax = axes[0, 0]
    ax.stairs(hist.density, hist.edges, fill=True, alpha=0.6)
    for edge in (low, high):
        if np.isfinite(edge):
            ax.axvline(edge, color="red", lw=1, ls="--")
    ax.set_xlabel("value")
    ax.set_ylabel("density")
    ax.set_title(
        f"min {stats.minimum:.3f}  max {stats.maximum:.3f}  mean {stats.mean:.3f}  "
        f"std {stats.std:.3f}",
        fontsize=9,
    )
    name = figs.save(fig, f"{kind}-histogram.png")
    sec.figures.append(
        (name, "Histogram and range", "Dashed lines: the promised range. Sample grid values.")
    )
    bound = f"[{_fmt(low)}, {_fmt(high)}]" if contract else "none promised"
    sec.checks.append(
        Check(
            "values outside the range",
            f"{stats.outside:.2%} (min {stats.minimum:.4f}, max {stats.maximum:.4f})",
            f"0 outside {bound}",
            stats.outside == 0 if contract else None,
        )
    )
    sec.checks.append(
        Check("mean, std", f"{stats.mean:.4f}, {stats.std:.4f}", "-", None, "sample grid")
    )


def _spectrum(sec: _Section, figs: _Figures, size: int, seed: int, opts: dict[str, Any]) -> None:
    kind = sec.kind
    size = max(size, ISOTROPY_MIN_SIZE)  # smaller spectra leave directions without bins
    total = np.zeros((size, size))
    for s in range(seed, seed + ISOTROPY_SEEDS):
        image = quality.sample_grid(
            kind, size, scale=size / PIXELS_PER_CELL, seed=s, backend=sec.backend, **opts
        )
        total += quality.power_spectrum(image)
    total /= ISOTROPY_SEEDS
    lattice = 1.0 / PIXELS_PER_CELL
    bands = {
        label: (lo * lattice, hi * lattice)
        for label, (lo, hi) in (("main", quality.MAIN_BAND), ("harmonic", quality.HARMONIC_BAND))
    }
    freq, radial = quality.radial_profile(total)
    fig, axes = figs.new(13, 4, 1, 3)
    ax = axes[0, 0]
    shown = np.log10(total + total.max() * 1e-9)
    extent = (-0.5, 0.5, 0.5, -0.5)
    _image(ax, shown, "log10 power (2D)", cmap="magma", extent=extent)
    ax = axes[0, 1]
    ax.loglog(freq[1:] / lattice, np.maximum(radial[1:], 1e-30))
    for (lo, hi), colour in zip(bands.values(), ("C0", "C1"), strict=True):
        ax.axvspan(lo / lattice, hi / lattice, alpha=0.1, color=colour)
    ax.axvline(1.0, color="gray", lw=0.8, ls=":")
    ax.set_xlabel("frequency (cycles per lattice unit)")
    ax.set_ylabel("power")
    ax.set_title("radial profile", fontsize=9)
    ax = axes[0, 2]
    variations = {}
    for (label, band), colour in zip(bands.items(), ("C0", "C1"), strict=True):
        angles, power = quality.angular_profile(total, 16, band)
        variations[label] = quality.angular_variation(total, 16, band)
        ax.plot(
            np.degrees(angles),
            power,
            marker="o",
            color=colour,
            label=f"{label} band: variation {variations[label]:.2f}",
        )
    ax.set_xlabel("direction (degrees)")
    ax.set_ylabel("whitened power")
    ax.set_xticks([0, 45, 90, 135, 180])
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=8)
    ax.set_title("angular profile (1 = isotropic)", fontsize=9)
    name = figs.save(fig, f"{kind}-spectrum.png")
    sec.figures.append(
        (
            name,
            "Power spectrum",
            f"Averaged over seeds {seed}..{seed + ISOTROPY_SEEDS - 1}, "
            f"{PIXELS_PER_CELL:g} pixels per lattice unit. Shaded: the main band "
            f"{quality.MAIN_BAND} and the harmonic band {quality.HARMONIC_BAND} "
            "(cycles per lattice unit); dotted: the lattice frequency.",
        )
    )
    for label, key, checked in (
        ("main", "isotropy_main", kind in _ISOTROPIC),
        ("harmonic", "isotropy_harmonic", kind in _ISOTROPIC_HARMONICS),
    ):
        value = variations[label]
        sec.checks.append(
            Check(
                f"angular variation, {label} band",
                f"{value:.3f}",
                f"<= {BOUNDS[key]}" if checked else f"(isotropic would be <= {BOUNDS[key]})",
                value <= BOUNDS[key] if checked else None,
            )
        )


def _cut_figure(sec: _Section, figs: _Figures, seed: int, opts: dict[str, Any]) -> None:
    kind = sec.kind
    variants = _VARIANTS.get(kind, (("", {}),))
    fig, axes = figs.new(6 * len(variants), 6, 3, len(variants))
    for col, (label, extra) in enumerate(variants):
        c = quality.cut(kind, seed=seed, **{**opts, **extra})
        d2_jumps = quality.second_difference_jumps(c.x, c.d2)
        d1_jumps = quality.second_difference_jumps(c.x, c.d1)
        if kind == "fbm":
            # A 5-octave fBm's top octave is too fine for float32 second differences at
            # this step (see second_difference_jumps): check C2 on 3 octaves.
            c3 = quality.cut(kind, seed=seed, **{**opts, **extra, "octaves": 3})
            checked = quality.second_difference_jumps(c3.x, c3.d2)
        else:
            checked = d2_jumps
        for row, (series, ylabel) in enumerate(((c.f, "f(x)"), (c.d1, "f'(x)"), (c.d2, "f''(x)"))):
            ax = axes[row, col]
            ax.plot(c.x, series, lw=0.8)
            for n in range(int(np.ceil(c.x[0])), int(np.floor(c.x[-1])) + 1):
                ax.axvline(n, color="gray", lw=0.5, ls=":")
            ax.set_ylabel(ylabel)
        title = f"{label}: " if label else ""
        if kind in _LATTICE_KINDS:
            title += f"f'' jumps {d2_jumps.max_relative:.2f}x typical at x = integers"
        axes[0, col].set_title(title, fontsize=9)
        axes[2, col].set_xlabel(f"x (y = {quality.CUT_Y:.4f})")
        _cut_checks(sec, label, extra, d1_jumps, checked)
    name = figs.save(fig, f"{kind}-cut.png")
    sec.figures.append(
        (
            name,
            "1D cut",
            "f along x with its first and second differences; dotted lines: lattice "
            "crossings. A C2 noise has no jump in f'' there (lecture slide 23).",
        )
    )


def _cut_checks(
    sec: _Section, label: str, extra: dict[str, Any], d1: quality.Jumps, d2: quality.Jumps
) -> None:
    kind = sec.kind
    prefix = f"{label}: " if label else ""
    c1_only = extra.get("fade") == "cubic" or extra.get("interpolation") == "cubic"
    linear = extra.get("interpolation") == "linear"
    if kind in _C2 and not c1_only:
        octaves = " (3-octave fBm)" if kind == "fbm" else ""
        sec.checks.append(
            Check(
                f"{prefix}f'' jump at lattice crossings (C2){octaves}",
                f"{d2.max_relative:.3f} x typical",
                f"<= {BOUNDS['c2_smooth']}",
                d2.max_relative <= BOUNDS["c2_smooth"],
            )
        )
    elif c1_only:
        sec.checks.append(
            Check(
                f"{prefix}f'' jump at lattice crossings (C1 only)",
                f"{d2.max_relative:.3f} x typical",
                f">= {BOUNDS['c1_kink']} (the lecture's point: cubic is not C2)",
                d2.max_relative >= BOUNDS["c1_kink"],
            )
        )
    elif linear:
        sec.checks.append(
            Check(
                f"{prefix}f' jump at lattice crossings (C0 only)",
                f"{d1.max_relative:.3f} x typical",
                f">= {BOUNDS['c1_kink']} (slide 18: linear is not sufficient)",
                d1.max_relative >= BOUNDS["c1_kink"],
            )
        )
    elif kind in _LATTICE_KINDS:
        sec.checks.append(
            Check(f"{prefix}f'' jump at lattice crossings", f"{d2.max_relative:.3f}", "-", None)
        )
    # Worley, spot and warped noise have no kinks at integer x (theirs lie elsewhere).


def _lattice(sec: _Section, figs: _Figures, seed: int, opts: dict[str, Any]) -> None:
    kind = sec.kind
    values = quality.lattice_values(kind, 16, seed=seed, **opts)
    peak = float(np.max(np.abs(values)))
    fig, axes = figs.new(4.5, 3.8)
    low, high = _HIST_RANGE.get(kind, (-1.0, 1.0))
    im = _image(axes[0, 0], values, f"max |value| = {_fmt(peak)}", vmin=low, vmax=high)
    fig.colorbar(im, ax=axes[0, 0])
    name = figs.save(fig, f"{kind}-lattice.png")
    sec.figures.append((name, "Lattice values", "The noise at the integer points 0..15."))
    zero = kind in _LATTICE_ZERO and _OPTIONS.get(kind, {}).get("kind", "perlin") == "perlin"
    sec.checks.append(
        Check(
            "max |value| on the integer lattice",
            _fmt(peak),
            f"<= {BOUNDS['lattice_zero']:g} (gradient noise)" if zero else "-",
            peak <= BOUNDS["lattice_zero"] if zero else None,
        )
    )


def _precision(sec: _Section, figs: _Figures, seed: int, opts: dict[str, Any]) -> None:
    kind = sec.kind
    sweep = quality.precision_sweep(kind, seed=seed, **opts)
    fig, axes = figs.new(12, 1.6 * len(sweep), len(sweep), 1)
    for ax, point in zip(axes[:, 0], sweep, strict=True):
        ax.plot(point.x - point.offset, point.f, lw=0.8, drawstyle="steps-post")
        ax.set_ylabel(f"x0 = {point.offset:g}", fontsize=8)
        ax.set_title(
            f"float32 spacing {_fmt(point.ulp)}, distinct {point.distinct:.1%}, "
            f"roughness {point.roughness:.3g}x",
            fontsize=8,
            loc="right",
        )
    axes[-1, 0].set_xlabel("x - x0 (lattice units)")
    name = figs.save(fig, f"{kind}-precision.png")
    sec.figures.append(
        (
            name,
            "Precision sweep",
            "The same short cut (2 lattice units, 500 samples) started further and further "
            "from the origin, evaluated with float32 coordinates as in a shader.",
        )
    )
    if kind in _BINARY:
        return
    resolved = _holds_up_to(sweep, lambda p: p.distinct >= BOUNDS["resolved"])
    smooth = _holds_up_to(sweep, lambda p: p.roughness <= BOUNDS["smooth"])
    sec.checks.append(
        Check(
            "precision: values resolved up to",
            resolved,
            f"distinct >= {BOUNDS['resolved']:.0%} (info)",
            None,
            "; ".join(f"{p.offset:g}: {p.distinct:.1%}" for p in sweep[1:]),
        )
    )
    sec.checks.append(
        Check(
            "precision: smooth up to",
            smooth,
            f"roughness <= {BOUNDS['smooth']:g}x the origin's (info)",
            None,
            "; ".join(f"{p.offset:g}: {p.roughness:.3g}x" for p in sweep[1:]),
        )
    )


def _holds_up_to(sweep: Sequence[quality.PrecisionPoint], ok: Callable[..., bool]) -> str:
    """The last offset before the first one where ``ok`` fails ("< first" if it fails at once)."""
    last = None
    for point in sweep[1:]:  # sweep[0] is the reference cut at the origin
        if not ok(point):
            break
        last = point.offset
    return _fmt(last) if last is not None else f"< {_fmt(sweep[1].offset)}"


def _octaves(sec: _Section, figs: _Figures, seed: int, opts: dict[str, Any]) -> None:
    base = opts.get("kind", "perlin")
    fig, axes = figs.new(6, 3.5)
    ax = axes[0, 0]
    for persistence in (0.5, 1.0):
        amp = quality.octave_amplitudes(
            base, persistence=persistence, size=128, seed=seed, backend=sec.backend
        )
        octaves = np.arange(len(amp.ratio))
        ax.set_xticks(octaves)
        ax.semilogy(octaves, amp.ratio, marker="o", label=f"measured, persistence {persistence}")
        ax.semilogy(octaves, amp.expected, ls="--", color="gray")
        sec.checks.append(
            Check(
                f"octave amplitudes follow {persistence}^o",
                f"max error {amp.max_error:.3f}",
                f"<= {BOUNDS['octave_error']}",
                amp.max_error <= BOUNDS["octave_error"],
                "ratios " + ", ".join(f"{r:.3f}" for r in amp.ratio),
            )
        )
    ax.set_xlabel("octave o")
    ax.set_ylabel("std of octave / std of octave 0")
    ax.legend(fontsize=8)
    ax.set_title("dashed: persistence^o (1/2: pink, 1: white)", fontsize=9)
    name = figs.save(fig, "fbm-octaves.png")
    sec.figures.append((name, "Octave amplitudes", f"fBm of {base} noise (slides 19-20)."))


def _agreement(sec: _Section, seed: int, opts: dict[str, Any]) -> None:
    if sec.backend == "numpy":
        return
    args = dict(scale=SAMPLE_SCALE / 4, seed=seed, **opts)
    chosen = quality.sample_grid(sec.kind, 64, backend=sec.backend, **args)
    twin = quality.sample_grid(sec.kind, 64, backend="numpy", **args)
    diff = np.abs(chosen - twin)
    label = _BACKEND_NAMES[sec.backend].split()[-1]  # GL, CPU
    bound = BOUNDS["backend_agreement"]
    if sec.kind == "spot":  # a binary noise: count the pixels that flip on a dot's edge
        flipped = float(np.mean(diff > 0.5))
        sec.checks.append(
            Check(
                f"{label} vs NumPy: pixels that differ",
                f"{flipped:.3%}",
                "<= 0.1%",
                flipped <= 1e-3,
            )
        )
        return
    sec.checks.append(
        Check(
            f"{label} vs NumPy: max difference",
            _fmt(float(diff.max())),
            f"<= {bound:g}",
            float(diff.max()) <= bound,
        )
    )


def _worley_order(sec: _Section, size: int, seed: int) -> None:
    from shaderworks.noise import api

    n = min(size, 128)
    all_k = np.asarray(
        api.grid("worley", (n, n), scale=SAMPLE_SCALE, seed=seed, k="all", backend=sec.backend)
    )
    bad = float(np.mean(np.any(np.diff(all_k, axis=-1) < 0, axis=-1)))
    sec.checks.append(Check("F1 <= F2 <= F3 <= F4", f"{bad:.3%} of points violate", "0", bad == 0))


def _kind_section(kind: str, folder: Path, size: int, seed: int) -> _Section:
    start = time.perf_counter()
    opts = dict(_OPTIONS.get(kind, {}))
    backend, note = _grid_backend(kind, opts)
    sec = _Section(kind=kind, backend=backend, notes=[note])
    figs = _Figures(folder)
    values = _samples(sec, figs, size, seed, opts)
    _range(sec, figs, values)
    _agreement(sec, seed, opts)
    _spectrum(sec, figs, size, seed, opts)
    _cut_figure(sec, figs, seed, opts)
    _lattice(sec, figs, seed, opts)
    _precision(sec, figs, seed, opts)
    if kind == "fbm":
        _octaves(sec, figs, seed, opts)
    if kind == "worley":
        _worley_order(sec, size, seed)
    sec.seconds = time.perf_counter() - start
    return sec


# --------------------------------------------------------------------------- HTML


def _mark(passed: bool | None) -> str:
    if passed is None:
        return '<span class="info">info</span>'
    return (
        '<span class="pass">&#10003; pass</span>'
        if passed
        else '<span class="fail">&#10007; fail</span>'
    )


def _checks_table(checks: Sequence[Check]) -> str:
    rows = []
    for c in checks:
        cells = (
            f"<td>{html.escape(c.name)}</td>",
            f"<td class=num>{html.escape(c.value)}</td>",
            f"<td>{html.escape(c.bound)}</td>",
            f"<td>{_mark(c.passed)}</td>",
            f"<td class=note>{html.escape(c.note)}</td>",
        )
        rows.append("<tr>" + "".join(cells) + "</tr>")
    return (
        "<table><tr><th>measure</th><th>value</th><th>bound</th><th></th><th>detail</th></tr>"
        + "".join(rows)
        + "</table>"
    )


def _section_html(sec: _Section) -> str:
    opts = _OPTIONS.get(sec.kind, {})
    shown = ", ".join(f"{k}={v!r}" for k, v in opts.items())
    parts = [
        f'<h2 id="{sec.kind}">{html.escape(sec.kind)}</h2>',
        f"<p class=note>options: {html.escape(shown or 'defaults')}; grids on the "
        f"{sec.backend} backend; {sec.seconds:.1f} s.</p>",
    ]
    parts += [f"<p class=note>{html.escape(n)}</p>" for n in sec.notes]
    parts.append(_checks_table(sec.checks))
    for name, title, text in sec.figures:
        parts.append(
            f"<h3>{html.escape(title)}</h3><p class=note>{html.escape(text)}</p>"
            f'<img src="{html.escape(name)}" alt="{html.escape(sec.kind)} {html.escape(title)}">'
        )
    return "\n".join(parts)


def _summary_html(sections: Sequence[_Section]) -> str:
    rows = []
    for sec in sections:
        passed = sum(c.passed is True for c in sec.checks)  # None (info) is not a pass
        failed = [c.name for c in sec.checks if c.passed is False]
        status = _mark(not failed)
        rows.append(
            f'<tr><td><a href="#{sec.kind}">{html.escape(sec.kind)}</a></td><td>{status}</td>'
            f"<td class=num>{passed}</td><td>{html.escape(', '.join(failed)) or '-'}</td></tr>"
        )
    return (
        "<table><tr><th>kind</th><th></th><th>checks passed</th><th>failed</th></tr>"
        + "".join(rows)
        + "</table>"
    )


_LEGEND = """<ul>
<li><b>Range</b>: the fraction of sample values outside the range the kind promises.</li>
<li><b>Angular variation</b>: (max - min) / mean of the power in 16 direction sectors, after
dividing every frequency by its ring's mean power; 0 is perfectly isotropic, estimation noise
alone gives isotropic noise up to about 0.4 here, a sine grating about 5. The <i>main</i>
band (0.25-1 cycles per lattice unit) holds most of the energy; the <i>harmonic</i> band
(1-3) is where a square lattice's axes show (value and Perlin noise, 2.3-3.8), simplex noise
has none.</li>
<li><b>f'' jump</b>: the jump of the second difference at integer x along the cut, relative
to its RMS; quintic-fade Perlin is C2 (about 0), the cubic fade only C1 (order 1).</li>
<li><b>Precision</b>: coordinates are float32; far from the origin their spacing exceeds
the sample step and the cut becomes a staircase (values no longer resolved); long before that
the fractional coordinate's rounding makes the second difference noisy (no longer smooth).</li>
</ul>"""


def write_noise_report(
    kinds: Sequence[str],
    folder: str | Path,
    *,
    size: int = 512,
    seed: int = 0,
    progress: bool = True,
) -> Path:
    """Write the quality report for ``kinds`` (empty: :data:`DEFAULT_KINDS`) into ``folder``.

    Returns the path of ``folder/index.html``; the figures are PNG files beside it. Every
    file is written atomically. ``size`` is the side of the sample images (the spectra use
    at least 512x512, below which estimation noise swamps the isotropy numbers).
    Raises :class:`InputError` for an unknown kind or one whose module is missing (before
    anything is written), :class:`~shaderworks.io.writers.OutputError` when a file cannot
    be written. The files appear in ``folder`` only once all are written (files of other
    names there are kept).
    """
    import sys

    import matplotlib

    if "matplotlib.pyplot" not in sys.modules:
        matplotlib.use("Agg")  # headless; the figures below never touch pyplot anyway
    if isinstance(size, bool) or not isinstance(size, int | np.integer) or size < MIN_SIZE:
        raise InputError(f"size must be a whole number >= {MIN_SIZE}, got {size!r}", place="size")
    chosen = _check_kinds(kinds)
    from shaderworks.io.writers import staged_folder

    out = Path(folder)
    # All or nothing: a failure (a full disk, Ctrl-C) leaves the folder as it was.
    with staged_folder(out) as stage:
        _write_report(chosen, stage, size=int(size), seed=seed, progress=progress)
    return out / "index.html"


def _write_report(chosen: list[str], out: Path, *, size: int, seed: int, progress: bool) -> None:
    start = time.perf_counter()
    sections = _run_all(chosen, lambda kind: _kind_section(kind, out, size, seed), progress)
    stamp = datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    template = Template(
        resources.files("shaderworks")
        .joinpath("templates/noise_report/index.html")
        .read_text(encoding="utf-8")
    )
    page = template.substitute(
        title="shaderworks noise quality report",
        subtitle=html.escape(
            f"{', '.join(chosen)}; size {size}, seed {seed}; generated {stamp} in "
            f"{time.perf_counter() - start:.1f} s"
        ),
        nav="".join(f'<a href="#{k}">{html.escape(k)}</a>' for k in chosen),
        summary=_summary_html(sections),
        sections="\n".join(_section_html(s) for s in sections),
        legend=_LEGEND,
    )
    from shaderworks.io.writers import atomic_path

    with atomic_path(out / "index.html") as tmp:
        tmp.write_text(page, encoding="utf-8")


def _run_all(
    kinds: Sequence[str], work: Callable[[str], _Section], progress: bool
) -> list[_Section]:
    if not progress:
        return [work(kind) for kind in kinds]
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeElapsedColumn

    bar = Progress(
        "[progress.description]{task.description}",
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        console=Console(stderr=True),  # stdout stays for the output path
    )
    sections = []
    with bar:
        task = bar.add_task("noise report", total=len(kinds))
        for kind in kinds:
            bar.update(task, description=f"noise report: {kind}")
            sections.append(work(kind))
            bar.advance(task)
    return sections
