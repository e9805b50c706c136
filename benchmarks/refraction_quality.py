"""Refraction through a transparent object (slides 59-67) against ray-traced truth.

The GL side is the example ``examples/refraction``: a back-face layer (camera-space normals
and depth), then the front faces refract the view ray, find the exit point by slide 62's
binary search in that layer (``REFRACTION_ITERATIONS`` steps), refract again and look the
environment up. Its glass pass also writes the exit direction (``image.exit``) and the
entry's Fresnel reflectance (``image.info``). The reference is
``shaderworks.reference.refraction`` of the same view (``project.views.view_of``): Snell at
every interface of the same mesh, exact Fresnel, total internal reflection.

For a sphere (where one back-face depth map describes the exit surface exactly), a torus,
and two non-convex meshes, a trefoil knot and a thin-walled vase (slide 66: "if the object
is highly non-convex, the approximation method can fail") it prints, for 1..10 iterations, the mean
and 95th percentile of the angle between the GL exit direction and the exact one (over
pixels both see and where the exact ray leaves the object), the share of pixels whose
total internal reflection disagrees, and the image error (mean absolute error of the final
colour against the reference's colour with the same Fresnel-weighted reflection mixed in).
It writes under ``out/refraction_quality/``: ``table.md``, ``angle_vs_iterations.png`` and
``where_it_fails.png`` (per case: GL image, reference image, angle error map).
``--bounces`` also measures ``examples/refraction-bounces`` (0, 1 and 4 internal
reflections, slide 67) against the reference with the same k (rays stopped at their first
exit: the three cubes stand side by side, and a ray leaving one may pass through another,
which each cube's own search does not model).

Run: ``.venv/bin/python benchmarks/refraction_quality.py [--cases sphere,torus,knot,vase]``
``[--iterations 1-10] [--size 320x240] [--ior 1.5] [--bounces] [--quick]``
"""

from __future__ import annotations

import argparse
import math
import sys
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from shaderworks.errors import InputError, ShaderworksError
from shaderworks.project.fileformat import BUILTIN_MESHES
from shaderworks.project.runner import ProjectRunner, resize_project
from shaderworks.project.schema import Model, load_project
from shaderworks.project.views import view_of

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "src" / "shaderworks" / "examples" / "refraction"
BOUNCES_EXAMPLE = ROOT / "src" / "shaderworks" / "examples" / "refraction-bounces"
OUT = ROOT / "out" / "refraction_quality"
ENVIRONMENT = "sky"  # the examples' cube map texture
FRESNEL_DEFINES = {"schlick": 0, "exact": 1}
FILES = ("table.md", "angle_vs_iterations.png", "where_it_fails.png")


@dataclass(frozen=True)
class Case:
    """A mesh in the refraction example: its pose and the search length B(0) - A(0)."""

    name: str
    mesh: str
    model: Model
    search_length: float  # at least the longest chord of the posed mesh
    note: str


CASES: dict[str, Case] = {
    c.name: c
    for c in (
        Case("sphere", "sphere", Model(), 2.0, "convex: one back-face layer is the exit surface"),
        Case(
            "torus",
            "torus",
            Model(rotate=(30.0, 0.0, 0.0)),
            2.8,
            "non-convex, but seen so that most rays meet two interfaces",
        ),
        Case(
            "knot",
            "knot",
            Model(rotate=(20.0, 0.0, 0.0)),
            2.0,
            "non-convex: rays leave the tube and enter it again (slide 66's failure)",
        ),
        Case(
            "vase",
            "vase",
            Model(rotate=(12.0, 0.0, 0.0)),
            2.2,
            "highly non-convex: a thin wall around air, depth complexity 4",
        ),
        Case("cube", "cube", Model(rotate=(28.0, 38.0, 0.0), scale=(0.8,) * 3), 2.8, "TIR"),
    )
}
DEFAULT_CASES = ("sphere", "torus", "knot", "vase")


def case_named(name: str) -> Case:
    """A case of :data:`CASES`, or any built-in mesh as it is (search length: its bounding
    box's diagonal); an unknown name is an InputError."""
    if name in CASES:
        return CASES[name]
    if name in BUILTIN_MESHES and name not in ("quad", "none"):
        return Case(name, name, Model(), 2.0 * math.sqrt(3.0), "a built-in mesh")
    raise InputError(
        f"--cases: no case or built-in mesh {name!r}",
        hint="cases: " + ", ".join(CASES) + "; or a built-in mesh: " + ", ".join(BUILTIN_MESHES),
    )


def check_ior(ior: float) -> float:
    """``ior`` as a float; an index of refraction <= 0 (or not finite) is an InputError."""
    try:
        value = float(ior)
    except (TypeError, ValueError):
        raise InputError(f"ior: expected a number, got {ior!r}", hint="e.g. ior=1.5") from None
    if not math.isfinite(value) or value <= 0.0:
        raise InputError(
            f"ior: the index of refraction must be a finite number > 0, got {ior!r}",
            hint="glass is about 1.5, water 1.33, diamond 2.42",
        )
    return value


def open_case(
    case: Case,
    *,
    size: tuple[int, int] | None = None,
    iterations: int = 5,
    ior: float = 1.5,
    fresnel: str = "exact",
    search_length: float | None = None,
    example: Path = EXAMPLE,
) -> ProjectRunner:
    """The refraction example with ``case``'s mesh and pose in every mesh pass.

    ``search_length`` replaces the case's |B(0) - A(0)|; ``fresnel`` is "exact" or "schlick".
    """
    ior = check_ior(ior)
    if fresnel not in FRESNEL_DEFINES:
        raise InputError(
            f"fresnel: expected one of {', '.join(FRESNEL_DEFINES)}, got {fresnel!r}",
            hint="fresnel='exact' (the reference's) or 'schlick'",
        )
    if isinstance(iterations, bool) or not isinstance(iterations, int) or iterations < 1:
        raise InputError(f"iterations: expected a whole number >= 1, got {iterations!r}")
    project = load_project(example)
    passes = tuple(
        p if p.fullscreen else replace(p, mesh=case.mesh, mesh_file=None, model=case.model)
        for p in project.passes
    )
    project = replace(project, passes=passes)
    if size is not None:
        project = resize_project(project, size)
    return ProjectRunner(
        project,
        uniforms={
            "IOR": ior,
            "SearchLength": case.search_length if search_length is None else search_length,
        },
        defines={
            "REFRACTION_ITERATIONS": iterations,
            "REFRACTION_FRESNEL": FRESNEL_DEFINES[fresnel],
        },
    )


@dataclass(frozen=True)
class GLRefraction:
    """What the glass pass wrote, per pixel (row 0 at the top)."""

    color: np.ndarray  # (H, W, 3) final colour
    exit_direction: np.ndarray  # (H, W, 3) world-space exit direction, unit
    leaves: np.ndarray  # (H, W) bool: the ray left the object (no TIR left unresolved)
    fresnel: np.ndarray  # (H, W) reflectance at the entry
    reflections: np.ndarray  # (H, W) internal (total) reflections met
    path_length: np.ndarray  # (H, W) distance travelled inside
    covered: np.ndarray  # (H, W) bool: the object is there


def render_gl(runner: ProjectRunner) -> GLRefraction:
    """Run frame 0 and read the glass pass's outputs back."""
    color = runner.render_frame(0)
    exit_ = runner.read("image.exit")
    info = runner.read("image.info")
    direction = exit_[..., :3].astype(np.float64)
    norm = np.linalg.norm(direction, axis=-1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        direction = direction / norm
    return GLRefraction(
        color=np.asarray(color[..., :3], np.float64),
        exit_direction=direction,
        leaves=exit_[..., 3] > 0.5,
        fresnel=info[..., 0].astype(np.float64),
        reflections=info[..., 1].astype(np.float64),
        path_length=info[..., 2].astype(np.float64),
        covered=info[..., 3] > 0.5,
    )


def environment_faces(runner: ProjectRunner) -> np.ndarray:
    """The cube map's six faces (6, S, S, C) as the GL pass samples them."""
    from shaderworks.io.images import load_texture_image

    spec = runner.project.textures[ENVIRONMENT]
    return np.stack([load_texture_image(face) for face in spec.faces])


def reference_of(
    runner: ProjectRunner, *, ior: float, bounces: int = 0, follow: bool = True
) -> Any:
    """The reference refraction of the runner's view, with the environment lookup: its
    ``combined`` colour mixes the entry's Fresnel reflection in as the glass pass does.
    With ``follow`` rays that leave and meet an object again enter it again, as light does;
    False stops them at their first exit."""
    from shaderworks.reference import refraction

    return refraction(
        view_of(runner),
        ior=check_ior(ior),
        bounces=bounces,
        environment=environment_faces(runner),
        follow=follow,
    )


def angle_degrees(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The angle between unit direction fields (..., 3) in degrees (nan where undefined)."""
    with np.errstate(invalid="ignore"):
        cos = np.clip((a * b).sum(-1), -1.0, 1.0)
        return np.degrees(np.arccos(cos))


@dataclass(frozen=True)
class Measurement:
    """One case at one iteration count."""

    case: str
    iterations: int
    mean: float  # mean angle error, degrees, over pixels where the exact ray leaves
    p95: float  # its 95th percentile
    median: float
    pixels: int  # pixels in those statistics
    tir_mismatch: float  # share of covered pixels whose TIR (GL vs exact) disagrees
    image_mae: float  # mean absolute colour error over pixels both define
    angle: np.ndarray  # (H, W) the per-pixel angle error (nan outside the statistics)
    gl: GLRefraction
    reference_color: np.ndarray  # (H, W, 3)


def measure(
    case: Case,
    iterations: int,
    *,
    size: tuple[int, int] | None = None,
    ior: float = 1.5,
    reference: tuple[Any, np.ndarray] | None = None,
) -> tuple[Measurement, tuple[Any, np.ndarray]]:
    """Render ``case`` with ``iterations`` search steps and compare with the reference.

    Returns the measurement and (reference result, reference colour) to pass back in for
    the next iteration count of the same case (the reference does not depend on it).
    """
    runner = open_case(case, size=size, iterations=iterations, ior=ior)
    gl = render_gl(runner)
    if reference is None:
        ref = reference_of(runner, ior=ior)
        reference = (ref, np.asarray(ref.combined, np.float64)[..., :3])
    ref, ref_color = reference
    exact = np.asarray(ref.exit_direction, np.float64)
    hit = np.asarray(ref.hit, bool)
    both = gl.covered & hit
    leaves = both & np.isfinite(exact).all(-1)
    angle = np.where(leaves, angle_degrees(gl.exit_direction, exact), np.nan)
    values = angle[leaves]
    ref_tir = np.asarray(ref.tir, bool)
    mismatch = float(((gl.reflections > 0) != ref_tir)[both].mean()) if both.any() else math.nan
    defined = np.isfinite(ref_color).all(-1)
    image_mae = float(np.abs(gl.color - ref_color)[defined].mean())
    stats = (
        (float(values.mean()), float(np.percentile(values, 95)), float(np.median(values)))
        if values.size
        else (math.nan,) * 3
    )
    return (
        Measurement(
            case.name,
            iterations,
            *stats,
            pixels=int(values.size),
            tir_mismatch=mismatch,
            image_mae=image_mae,
            angle=angle,
            gl=gl,
            reference_color=ref_color,
        ),
        reference,
    )


def _size(text: str) -> tuple[int, int]:
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected WIDTHxHEIGHT, got {text!r}") from None
    if not (1 <= w <= 4096 and 1 <= h <= 4096):
        raise argparse.ArgumentTypeError(f"size out of range 1..4096: {text!r}")
    return w, h


def _iterations(text: str) -> list[int]:
    try:
        if "-" in text:
            lo, hi = (int(v) for v in text.split("-"))
            values = list(range(lo, hi + 1))
        else:
            values = [int(v) for v in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected e.g. 1-10 or 1,5,10, got {text!r}") from None
    if not values or min(values) < 1 or max(values) > 64:
        raise argparse.ArgumentTypeError(f"iterations must lie in 1..64, got {text!r}")
    return values


def _save_png(path: Path, rgb: np.ndarray) -> None:
    from shaderworks.io.writers import write_image

    path.parent.mkdir(parents=True, exist_ok=True)
    rgba = np.dstack([np.clip(rgb, 0.0, 1.0), np.ones(rgb.shape[:2])]).astype(np.float32)
    write_image(path, rgba)


def _plot(rows: list[Measurement], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for name in dict.fromkeys(r.case for r in rows):
        mine = [r for r in rows if r.case == name]
        its = [r.iterations for r in mine]
        axes[0].plot(its, [r.mean for r in mine], "o-", label=name)
        axes[1].plot(its, [r.p95 for r in mine], "o-", label=name)
    for ax, what in zip(axes, ("mean", "95th percentile"), strict=True):
        ax.set_xlabel("binary-search iterations")
        ax.set_ylabel(f"exit direction error, {what} (degrees)")
        ax.set_yscale("log")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
    fig.suptitle("Refraction: GL exit direction vs ray-traced reference")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _heat(angle: np.ndarray, top: float = 30.0) -> np.ndarray:
    """An angle-error map as colour: black 0, through red, to yellow at ``top`` degrees;
    dark blue where there is no statistic (background, rays that never leave)."""
    x = np.clip(np.nan_to_num(angle, nan=-1.0) / top, 0.0, 1.0)
    rgb = np.stack([np.clip(2 * x, 0, 1), np.clip(2 * x - 1, 0, 1), np.zeros_like(x)], -1)
    return np.where(np.isnan(angle)[..., None], [0.05, 0.05, 0.2], rgb)


def _failure_figure(best: list[Measurement], path: Path) -> None:
    """Per case: the GL image, the reference image and the angle-error map, in rows."""
    stuck = [0.6, 0.0, 0.6]  # magenta: the exact ray never leaves (total internal reflection)
    rows = [
        np.concatenate(
            [
                m.gl.color,
                np.where(np.isfinite(m.reference_color), m.reference_color, stuck),
                _heat(m.angle),
            ],
            axis=1,
        )
        for m in best
    ]
    width = max(r.shape[1] for r in rows)
    rows = [np.pad(r, ((0, 2), (0, width - r.shape[1]), (0, 0))) for r in rows]
    _save_png(path, np.concatenate(rows, axis=0))


def _bounce_rows(size: tuple[int, int] | None, ior: float) -> list[str]:
    """examples/refraction-bounces against the reference with the same k per cube."""
    from shaderworks.reference import primary_hits

    project = load_project(BOUNCES_EXAMPLE)
    if size is not None:
        project = resize_project(project, size)
    runner = ProjectRunner(project, uniforms={"IOR": check_ior(ior)})
    gl = render_gl(runner)
    view = view_of(runner)
    which = primary_hits(view).object
    glass = [p for p in project.passes if p.name.startswith("glass-")]
    lines = [
        "| cube | k | mean angle (deg) | p95 (deg) | pixels | GL still inside "
        "| exact still inside |"
    ]
    lines.append("|---|---|---|---|---|---|---|")
    for index, render_pass in enumerate(glass):
        k = int(render_pass.defines.get("REFRACTION_BOUNCES", 0))
        # stop at the first exit: a ray leaving one cube may go through a neighbour, which
        # the cube's own screen-space search does not model
        ref = reference_of(runner, ior=ior, bounces=k, follow=False)
        exact = np.asarray(ref.exit_direction, np.float64)
        mine = np.asarray(which == index, bool) & gl.covered & np.asarray(ref.hit, bool)
        out = np.asarray(np.isfinite(exact).all(axis=-1), bool)
        leaves = mine & out
        values = angle_degrees(gl.exit_direction, exact)[leaves]
        stuck_gl = float(np.logical_not(gl.leaves)[mine].mean())
        stuck_ref = float(np.logical_not(out)[mine].mean())
        lines.append(
            f"| {index} | {k} | {values.mean():.2f} | {np.percentile(values, 95):.2f} | "
            f"{values.size} | {stuck_gl:.1%} | {stuck_ref:.1%} |"
        )
    return lines


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cases", default=",".join(DEFAULT_CASES), help="of " + ", ".join(CASES))
    parser.add_argument("--iterations", type=_iterations, default=list(range(1, 11)))
    parser.add_argument("--size", type=_size, default=(320, 240))
    parser.add_argument("--ior", type=float, default=1.5)
    parser.add_argument("--bounces", action="store_true", help="also measure refraction-bounces")
    parser.add_argument("--quick", action="store_true", help="160x120, iterations 1,5")
    parser.add_argument("--out", type=Path, default=OUT)
    args = parser.parse_args(argv)
    try:
        return _run(args)
    except ShaderworksError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2


def _run(args: argparse.Namespace) -> int:
    ior = check_ior(args.ior)
    names = [n.strip() for n in args.cases.split(",") if n.strip()]
    cases = [case_named(name) for name in names]
    size, iterations = args.size, args.iterations
    if args.quick:
        size, iterations = (160, 120), [1, 5]
    rows: list[Measurement] = []
    at_default: list[Measurement] = []
    header = (
        f"{'case':8} {'iter':>4} {'mean°':>8} {'p95°':>8} {'median°':>8} {'pixels':>7} "
        f"{'TIR≠':>6} {'image MAE':>9}"
    )
    print(f"refraction at {size[0]}x{size[1]}, ior {ior}: exit direction vs the reference")
    print(header)
    for case in cases:
        name = case.name
        reference = None
        for count in iterations:
            m, reference = measure(case, count, size=size, ior=ior, reference=reference)
            rows.append(m)
            print(
                f"{m.case:8} {m.iterations:4d} {m.mean:8.3f} {m.p95:8.3f} {m.median:8.3f} "
                f"{m.pixels:7d} {m.tir_mismatch:6.1%} {m.image_mae:9.4f}"
            )
            if count == 5 or (
                count == iterations[-1] and not any(r.case == name for r in at_default)
            ):
                at_default.append(m)
    table = [
        "| case | iterations | mean angle (deg) | p95 (deg) | median (deg) | pixels "
        "| TIR mismatch | image MAE |"
    ]
    table.append("|---|---|---|---|---|---|---|---|")
    table += [
        f"| {m.case} | {m.iterations} | {m.mean:.3f} | {m.p95:.3f} | {m.median:.3f} | "
        f"{m.pixels} | {m.tir_mismatch:.1%} | {m.image_mae:.4f} |"
        for m in rows
    ]
    if args.bounces:
        bounce_lines = _bounce_rows(None if not args.quick else (200, 100), ior)
        print("\nrefraction-bounces (slide 67) against the reference with the same k:")
        print("\n".join(bounce_lines))
        table += ["", "refraction-bounces:", "", *bounce_lines]
    out: Path = args.out
    out.mkdir(parents=True, exist_ok=True)
    table_file, plot_file, figure_file = (out / f for f in FILES)
    table_file.write_text("\n".join(table) + "\n")
    _plot(rows, plot_file)
    _failure_figure(at_default, figure_file)
    written = ", ".join(str(out / f) for f in FILES)
    print(f"\nwrote {written}")
    print("where_it_fails.png rows: " + ", ".join(m.case for m in at_default))
    print(
        "  columns: GL image | reference image (magenta: the exact ray never leaves) | "
        "angle error (black 0, yellow >= 30 deg, blue: no statistic)"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
