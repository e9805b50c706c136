"""The randomness lab's HTML report: spectral tables, pictures and test batteries.

``write_rng_report(["randu", "apple-rand", "pcg3d", "sin-hash"], "report/")`` writes
``report/index.html`` and its images. The page opens with one card per generator (the
3D point cloud, the battery's and dieharder's verdicts), so the lecture's point is seen at
a glance: RANDU's triples stand on 15 planes and the sin hash breaks into stripes, while
the PCG family looks and tests like noise. Every file is written atomically.
"""

from __future__ import annotations

import html
import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

from shaderworks.rng import LCG_PARAMETERS, get_generator, resolve_name
from shaderworks.rng.battery import (
    DEFAULT_SAMPLES,
    DIEHARDER_TESTS,
    BatteryResult,
    DieharderResult,
    dieharder_available,
    run_battery,
    run_dieharder,
)
from shaderworks.rng.generators import CounterHash, SinHash
from shaderworks.rng.spectral import SpectralResult, knuth_rating, spectral_test


@dataclass(frozen=True)
class ReportSettings:
    """Sizes of the work per generator (``quick`` shrinks everything for tests)."""

    samples: int
    scatter_pairs: int
    zoom_stream: int
    cloud_points: int
    cloud_size: tuple[int, int]
    gif_frames: int
    gif_size: tuple[int, int]
    t_max: int = 6

    @classmethod
    def make(cls, quick: bool) -> ReportSettings:
        if quick:
            return cls(1 << 18, 4000, 1 << 18, 6000, (256, 256), 8, (128, 128))
        return cls(DEFAULT_SAMPLES, 20000, 1 << 22, 40000, (512, 512), 36, (288, 288))


@dataclass
class GeneratorReport:
    """Everything the page shows about one generator (file names are relative)."""

    name: str
    description: str
    bits: int
    seed: int
    spectral: SpectralResult | None = None
    battery: BatteryResult | None = None
    dieharder: DieharderResult | None = None
    images: dict[str, str] = field(default_factory=dict)
    seconds: float = 0.0

    @property
    def plane_vector(self) -> tuple[int, ...] | None:
        if self.spectral is None:
            return None
        return self.spectral.vectors.get(3)

    def verdict(self) -> tuple[str, str]:
        """(css class, words) summarising battery, dieharder and spectral test."""
        fails = self.battery.counts()["FAIL"] if self.battery else 0
        if self.dieharder is not None:
            fails += self.dieharder.counts()["FAILED"]
        worst = min(self.spectral.mu.values()) if self.spectral else math.inf
        if fails or knuth_rating(worst) == "fails":
            return "bad", "fails"
        weak = self.battery.counts()["WEAK"] if self.battery else 0
        if knuth_rating(worst) == "marginal" or weak > 1:
            return "meh", "questionable"
        return "good", "passes"


def _study(
    name: str, folder: Path, settings: ReportSettings, dieharder: bool, psamples: int | None
) -> GeneratorReport:
    """Compute and draw everything for one generator."""
    from shaderworks.io.writers import write_image
    from shaderworks.rng import plots

    start = time.perf_counter()
    probe = get_generator(name)
    report = GeneratorReport(name, probe.description, probe.bits, probe.seed)
    if name in LCG_PARAMETERS:
        a, m, c = LCG_PARAMETERS[name]
        report.spectral = spectral_test(a, m, c, t_max=settings.t_max)
    report.battery = run_battery(get_generator(name), settings.samples)

    pairs_file = f"{name}-pairs.png"
    plots.pairs_figure(
        get_generator(name),
        folder / pairs_file,
        n=settings.scatter_pairs,
        stream=settings.zoom_stream,
    )
    report.images["pairs"] = pairs_file

    points = plots.triples(get_generator(name), settings.cloud_points)
    cloud_file = f"{name}-cloud.png"
    write_image(folder / cloud_file, plots.render_cloud(points, size=settings.cloud_size))
    report.images["cloud"] = cloud_file
    normal = report.plane_vector
    if normal is not None:
        planes_file = f"{name}-planes.png"
        camera = plots.edge_on_camera(normal)
        write_image(
            folder / planes_file, plots.render_cloud(points, camera, size=settings.cloud_size)
        )
        report.images["planes"] = planes_file
    gif_file = f"{name}-turntable.gif"
    plots.turntable_gif(
        points,
        folder / gif_file,
        normal=normal,
        frames=settings.gif_frames,
        size=settings.gif_size,
    )
    report.images["turntable"] = gif_file
    if isinstance(probe, CounterHash | SinHash):
        tiles_file = f"{name}-tiles.png"
        tiles = plots.hash_tiles(probe)
        write_image(folder / tiles_file, tiles)
        report.images["tiles"] = tiles_file
        far_file = f"{name}-far.png"  # the tile at 10^6: the card's thumbnail
        write_image(folder / far_file, tiles[:, -tiles.shape[0] :])
        report.images["far"] = far_file
    if dieharder:
        report.dieharder = run_dieharder(get_generator(name), psamples=psamples, jobs=2)
    report.seconds = time.perf_counter() - start
    return report


# -- HTML --------------------------------------------------------------------------------

_CSS = """
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 1200px; color: #222; }
h1 { margin-bottom: 0.2em; } .lead { color: #555; max-width: 60em; }
.cards { display: grid; grid-template-columns: repeat(auto-fill, minmax(260px, 1fr)); gap: 1em; }
.card { border: 1px solid #ccc; border-radius: 6px; padding: 0.6em; background: #fafafa; }
.card img { width: 100%; border-radius: 4px; }
.card h3 { margin: 0.1em 0 0.3em; font-size: 1.05em; }
.badge { display: inline-block; padding: 0.1em 0.5em; border-radius: 3px; font-weight: 600; }
.good { background: #d6f5d6; color: #14521e; } .meh { background: #fff1c2; color: #6b5200; }
.bad { background: #ffd4d4; color: #8a1010; }
td.PASS, td.PASSED { background: #e3f7e3; } td.WEAK { background: #fff1c2; }
td.FAIL, td.FAILED { background: #ffd4d4; font-weight: 600; }
td.fails { background: #ffd4d4; font-weight: 600; } td.marginal { background: #fff1c2; }
td.excellent { background: #e3f7e3; }
table { border-collapse: collapse; margin: 0.6em 0 1.4em; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.5em; text-align: right; }
th { background: #eee; } td.l, th.l { text-align: left; }
.small { color: #666; font-size: 0.85em; } .row { display: flex; gap: 1em; flex-wrap: wrap; }
.row img { max-width: 100%; } section { margin-top: 2.5em; }
code { background: #f0f0f0; padding: 0 0.2em; }
"""

_LEAD = (
    "The lecture's spectral test (slides 46-50): plot x<sub>i+1</sub> against x<sub>i</sub>, "
    "and (x<sub>i</sub>, x<sub>i+1</sub>, x<sub>i+2</sub>) in 3D. A linear congruential "
    "generator's points lie on a lattice, hence on parallel lines or planes; Knuth's "
    "spectral test measures their spacing 1/&nu;<sub>t</sub> exactly. IBM's RANDU puts all "
    "its triples on 15 planes; the Park-Miller multiplier 16807 in Apple's "
    "<code>rand()</code> hides its lines at a scale of 6&middot;10<sup>-5</sup>. Shader hashes "
    "are judged by the same pictures and by a statistical battery."
)


def _e(text: object) -> str:
    return html.escape(str(text))


def _img(src: str, alt: str, width: int | None = None) -> str:
    w = f' width="{width}"' if width else ""
    return f'<img src="{_e(src)}" alt="{_e(alt)}"{w} loading="lazy">'


def _card(r: GeneratorReport) -> str:
    css, words = r.verdict()
    # the picture where a failure shows: edge-on planes for LCGs, a far tile for hashes
    thumb = r.images.get("planes") or r.images.get("far") or r.images.get("cloud", "")
    lines = [
        f'<div class="card"><h3><a href="#{_e(r.name)}">{_e(r.name)}</a> '
        f'<span class="badge {css}">{words}</span></h3>'
    ]
    if thumb:
        if "planes" in r.images:
            vector = ", ".join(str(x) for x in r.plane_vector or ())
            what = f"triples seen along the planes with normal ({vector})"
        elif "far" in r.images:
            what = "the hash as a texture at cells near (10<sup>6</sup>, 10<sup>6</sup>)"
        else:
            what = "triples (x<sub>i</sub>, x<sub>i+1</sub>, x<sub>i+2</sub>)"
        lines.append(_img(thumb, f"{r.name} thumbnail"))
        lines.append(f'<div class="small">{what}</div>')
    lines.append(f'<div class="small">{_e(r.description)}</div>')
    if r.battery:
        c = r.battery.counts()
        lines.append(
            f"<div>battery: {c['PASS']} pass, {c['WEAK']} weak, <b>{c['FAIL']} fail</b></div>"
        )
    if r.dieharder:
        c = r.dieharder.counts()
        lines.append(
            f"<div>dieharder: {c['PASSED']} passed, {c['WEAK']} weak, "
            f"<b>{c['FAILED']} failed</b></div>"
        )
    if r.spectral:
        t_worst = min(r.spectral.mu, key=r.spectral.mu.__getitem__)
        mu = r.spectral.mu[t_worst]
        lines.append(
            f"<div>spectral: worst &mu;<sub>{t_worst}</sub> = {mu:.3g} ({knuth_rating(mu)}); "
            f"{r.spectral.planes[3]} planes in 3D</div>"
        )
    lines.append("</div>")
    return "\n".join(lines)


def _spectral_table(r: GeneratorReport) -> str:
    s = r.spectral
    assert s is not None
    head = (
        "<tr><th>t</th><th>&nu;<sub>t</sub><sup>2</sup></th><th>&nu;<sub>t</sub></th>"
        "<th>spacing 1/&nu;<sub>t</sub></th><th>&mu;<sub>t</sub></th><th>planes</th>"
        '<th class="l">shortest dual vector</th><th class="l">Knuth</th></tr>'
    )
    rows = []
    for row in s.rows():
        vector = ", ".join(str(x) for x in row["vector"])
        rows.append(
            f"<tr><td>{row['t']}</td><td>{row['nu2']}</td><td>{row['nu']:.6g}</td>"
            f"<td>{row['spacing']:.4g}</td><td>{row['mu']:.4g}</td><td>{row['planes']}</td>"
            f'<td class="l">({_e(vector)})</td><td class="l {row["rating"]}">{row["rating"]}</td>'
            "</tr>"
        )
    note = ""
    if r.name == "c-rand":
        note = (
            '<p class="small">The lattice is that of the 31-bit state; rand() returns its top '
            "15 bits, so its outputs are a coarsened view of these planes.</p>"
        )
    return f"<h3>{_e(s.title())}</h3><table>{head}{''.join(rows)}</table>{note}"


def _battery_table(reports: Sequence[GeneratorReport]) -> str:
    tests = [t.name for t in reports[0].battery.results] if reports[0].battery else []
    head = '<tr><th class="l">generator</th>' + "".join(f"<th>{_e(t)}</th>" for t in tests)
    head += "</tr>"
    rows = []
    for r in reports:
        if r.battery is None:
            continue
        cells = "".join(
            f'<td class="{t.verdict}" title="{_e(t.detail)}; statistic {t.statistic:.6g}">'
            f"{t.p_value:.3g}</td>"
            for t in r.battery.results
        )
        rows.append(f'<tr><td class="l"><a href="#{_e(r.name)}">{_e(r.name)}</a></td>{cells}</tr>')
    samples = reports[0].battery.samples if reports[0].battery else 0
    return (
        f"<p>p-values on {samples} floats per generator (hover for statistics). Red: p &lt; "
        "10<sup>-6</sup> or (chi-square) p &gt; 1 - 10<sup>-6</sup>; yellow: beyond 0.005.</p>"
        f"<table>{head}{''.join(rows)}</table>"
    )


def _dieharder_table(reports: Sequence[GeneratorReport]) -> str:
    done = [(r, r.dieharder) for r in reports if r.dieharder is not None]
    if not done:
        return ""
    names: list[str] = []
    for _, result in done:
        for row in result.rows:
            if row.test not in names:
                names.append(row.test)
    head = '<tr><th class="l">generator</th>' + "".join(f"<th>{_e(n)}</th>" for n in names)
    head += "<th>passed / weak / failed</th></tr>"
    rows = []
    for r, result in done:
        cells = []
        for name in names:
            found = [row for row in result.rows if row.test == name]
            if not found:
                cells.append("<td></td>")
                continue
            worst = max(found, key=lambda x: ("PASSED", "WEAK", "FAILED").index(x.assessment))
            ps = " ".join(f"{x.p_value:.3g}" for x in found)
            cells.append(f'<td class="{worst.assessment}">{ps}</td>')
        c = result.counts()
        errors = f' <span class="small">{_e("; ".join(result.errors))}</span>'
        cells.append(
            f"<td>{c['PASSED']} / {c['WEAK']} / {c['FAILED']}{errors if result.errors else ''}</td>"
        )
        rows.append(f'<tr><td class="l">{_e(r.name)}</td>{"".join(cells)}</tr>')
    return (
        "<p>dieharder (<code>-g 200</code>, stdin_input_raw) fed the generator's "
        "bit stream; tests " + ", ".join(f"-d {n}" for n in DIEHARDER_TESTS) + ".</p>"
        f"<table>{head}{''.join(rows)}</table>"
    )


def _generator_section(r: GeneratorReport) -> str:
    parts = [
        f'<section id="{_e(r.name)}"><h2>{_e(r.name)}</h2>',
        f"<p><code>{_e(r.description)}</code>; {r.bits}-bit outputs, seed {r.seed}. "
        f'<span class="small">({r.seconds:.1f} s)</span></p>',
    ]
    if r.spectral:
        parts.append(_spectral_table(r))
    parts.append(_img(r.images["pairs"], f"{r.name} pairs scatter"))
    views = [_img(r.images["cloud"], f"{r.name} oblique view", 320)]
    if "planes" in r.images:
        views.append(_img(r.images["planes"], f"{r.name} edge-on view", 320))
    views.append(_img(r.images["turntable"], f"{r.name} turntable", 320))
    parts.append('<div class="row">' + "".join(views) + "</div>")
    caption = "Triples (x<sub>i</sub>, x<sub>i+1</sub>, x<sub>i+2</sub>) rendered as points"
    # plane_vector is only set from a spectral result; naming both lets the type checker see it
    if r.spectral is not None and r.plane_vector is not None:
        vector = ", ".join(str(x) for x in r.plane_vector)
        caption += (
            f"; oblique view, the view along the planes with normal ({vector}) "
            f"({r.spectral.planes[3]} planes cross the cube, "
            f"{r.spectral.spacing[3]:.3g} apart), and a turn about an axis perpendicular "
            "to that normal"
        )
    parts.append(f'<p class="small">{caption}.</p>')
    if "tiles" in r.images:
        parts.append(_img(r.images["tiles"], f"{r.name} as a texture"))
        parts.append(
            '<p class="small">The hash as a texture over integer cells near (0, 0), '
            "(10<sup>4</sup>, 10<sup>4</sup>), (10<sup>5</sup>, 10<sup>5</sup>) and "
            "(10<sup>6</sup>, 10<sup>6</sup>), evaluated in GLSL through the pipeline.</p>"
        )
    if r.battery:
        parts.append(f"<pre>{_e(r.battery)}</pre>")
    parts.append("</section>")
    return "\n".join(parts)


def render_html(reports: Sequence[GeneratorReport], *, quick: bool, dieharder_note: str) -> str:
    """The report page for computed generator reports."""
    spectral = [r for r in reports if r.spectral is not None]
    body = [
        "<h1>Is your random number generator random?</h1>",
        f'<p class="lead">{_LEAD}</p>',
        '<div class="cards">' + "\n".join(_card(r) for r in reports) + "</div>",
    ]
    if spectral:
        body.append('<section id="spectral"><h2>Spectral test (exact)</h2>')
        body.append(
            '<p class="small">&nu;<sub>t</sub><sup>2</sup> is exact (Knuth, TAOCP vol. 2, '
            "3.3.4, Algorithm S, in integer arithmetic). &mu;<sub>t</sub> = "
            "&pi;<sup>t/2</sup>&nu;<sub>t</sub><sup>t</sup>/((t/2)! m); Knuth: "
            "&mu;<sub>t</sub> &ge; 0.1 passes, &lt; 0.01 fails. <i>planes</i>: hyperplanes of "
            "the shortest dual vector's family that meet the unit cube [0,1)<sup>t</sup>.</p>"
        )
        body.extend(_spectral_table(r) for r in spectral)
        body.append("</section>")
    body.append('<section id="battery"><h2>Statistical battery</h2>')
    body.append(_battery_table(reports))
    body.append("</section>")
    body.append('<section id="dieharder"><h2>dieharder</h2>')
    body.append(_dieharder_table(reports) or f"<p>{_e(dieharder_note)}</p>")
    body.append("</section>")
    body.extend(_generator_section(r) for r in reports)
    mode = "quick settings (small samples)" if quick else "full settings"
    total = sum(r.seconds for r in reports)
    body.append(f'<p class="small">Made by shaderworks.rng with {mode} in {total:.1f} s.</p>')
    return (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        "<title>Randomness lab</title>"
        f"<style>{_CSS}</style></head><body>\n" + "\n".join(body) + "\n</body></html>\n"
    )


def write_rng_report(
    generators: Sequence[str],
    folder: str | Path,
    *,
    quick: bool = False,
    progress: bool = True,
    dieharder: bool | None = None,
    dieharder_psamples: int | None = None,
) -> Path:
    """Write ``folder/index.html`` (and its images) for the named generators.

    ``quick`` shrinks sample sizes and animations (seconds instead of a minute).
    ``dieharder``: None runs it when installed and not ``quick``; True runs it when
    installed; False never. ``dieharder_psamples`` is passed as ``-p``. Returns the page.
    The files appear in ``folder`` only once all are written (files of other names there
    are kept); a failure to write raises :class:`~shaderworks.io.writers.OutputError`.
    """
    names = [resolve_name(g) for g in generators]  # InputError before any work
    if not names:
        from shaderworks.errors import InputError

        raise InputError("no generators to report on", hint="e.g. randu apple-rand pcg3d")
    names = list(dict.fromkeys(names))
    from shaderworks.io.writers import atomic_path, staged_folder

    out = Path(folder)
    settings = ReportSettings.make(quick)
    available = dieharder_available()
    run_dh = available and (not quick if dieharder is None else dieharder)
    if not available:
        note = "dieharder is not installed (apt-get install dieharder), so it was skipped."
    else:
        note = "dieharder was not run (quick settings)."
    # All or nothing: a failure (a full disk, Ctrl-C) leaves the folder as it was.
    with staged_folder(out) as stage:
        reports = _run_all(names, stage, settings, run_dh, dieharder_psamples, progress)
        page = render_html(reports, quick=quick, dieharder_note=note)
        with atomic_path(stage / "index.html") as tmp:
            tmp.write_text(page, encoding="utf-8")
    return out / "index.html"


def _run_all(
    names: Sequence[str],
    folder: Path,
    settings: ReportSettings,
    dieharder: bool,
    psamples: int | None,
    progress: bool,
) -> list[GeneratorReport]:
    if not progress:
        return [_study(n, folder, settings, dieharder, psamples) for n in names]
    from shaderworks.progress import progress_bar

    reports = []
    with progress_bar() as bar:
        task = bar.add_task("rng report", total=len(names))
        for name in names:
            bar.update(task, description=f"rng report: {name}")
            reports.append(_study(name, folder, settings, dieharder, psamples))
            bar.advance(task)
    return reports
