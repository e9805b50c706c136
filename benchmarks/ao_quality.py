"""How close each SSAO method comes to ray-traced ambient occlusion, and what it costs.

For the three scenes of ``benchmarks/ao_scenes`` (``ao_common.SCENES``: a torus knot above a
floor, a corner of boxes, a vase on a floor) this computes the reference accessibility of
the same view and R (``shaderworks.reference.ambient_occlusion``: cosine-weighted rays,
256 per pixel by default; cached under the output folder), then every method's mean
absolute error (and mean signed error, the bias) over the pixels both cover, for 8, 16, 32
and 64 samples, and the milliseconds per frame of each method at 1280x720 on the first
scene (the fastest of 7 frames after 2 that warm the JIT up, the G-buffer frame alone
subtracted). Methods: the lecture's method 1 (slide 54), the tutorial SSAO (LearnOpenGL's
algorithm: the baseline to beat), a GTAO-style horizon method and, when
``benchmarks/ssao_experiment.py`` is there, method 2 (slide 55) plain and with its best
one-G-buffer options.

Prints a table; writes ``mae_vs_samples.png``, ``mae_vs_ms.png``, ``side_by_side.png``
(slide 58: SSAO beside the reference, the exaggeration visible in the difference) and
``results.json`` under ``--out`` (default ``out/ao_quality``). The goal: a method of ours at
16 samples with a lower MAE than the tutorial at 64 on every scene, in less time.

Run: ``.venv/bin/python benchmarks/ao_quality.py [--size 480x270] [--rays 256]``
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

import ao_common  # noqa: E402
from shaderworks.errors import InputError  # noqa: E402
from shaderworks.project.runner import ProjectRunner  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
METHODS_DIR = ao_common.SCENE_DIR / "methods"
AO_TARGET = "ao_blur.ao"
SAMPLES = (8, 16, 32, 64)
BASELINE = "tutorial"


@dataclass(frozen=True)
class Method:
    """An SSAO method: how to make its runner on a scene, and whether it is ours."""

    name: str
    make: Callable[[str, tuple[int, int], int], ProjectRunner]
    ours: bool = True
    note: str = ""
    defines: dict[str, object] = field(default_factory=dict)


def _folder_method(
    name: str, folder: Path, *, ours: bool = True, note: str = "", **defines: object
) -> Method:
    def make(scene: str, size: tuple[int, int], samples: int) -> ProjectRunner:
        return ao_common.with_scene(folder, scene, size, defines={"SAMPLES": samples, **defines})

    return Method(name, make, ours, note, dict(defines))


def methods() -> list[Method]:
    """The methods measured (method 2's only when its benchmark module is present)."""
    out = [
        _folder_method(
            "tutorial", METHODS_DIR / "tutorial", ours=False, note="LearnOpenGL-style baseline"
        ),
        _folder_method("method1", METHODS_DIR / "method1", note="slide 54, depth range check"),
        _folder_method(
            "method1-norange",
            METHODS_DIR / "method1",
            note="slide 54, the depth buffer as infinitely thick",
            RANGE=0,
        ),
        _folder_method("horizon", METHODS_DIR / "horizon", note="GTAO-style"),
    ]
    try:
        import ssao_experiment  # R4's method 2 (slide 55), benchmarks/ssao_experiment.py
    except ImportError:
        return out
    best = {"RADIUS_MODE": 1, "ORIENT": 1, "CAP_AREA": 1, "HIDDEN": 2}

    def method2(options: dict[str, int]) -> Callable[[str, tuple[int, int], int], ProjectRunner]:
        def make(scene: str, size: tuple[int, int], samples: int) -> ProjectRunner:
            return ssao_experiment.method2_runner(
                scene,
                size,
                radius=ao_common.SCENES[scene],
                samples=samples,
                defines=dict(options),
            )

        return make

    out.append(Method("method2", method2({}), note="slide 55, plain"))
    out.append(Method("method2-best", method2(best), note="slide 56 options, one G-buffer"))
    return out


def _size(text: str) -> tuple[int, int]:
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected WxH, e.g. 480x270, got {text!r}") from None
    if w < 16 or h < 16:
        raise argparse.ArgumentTypeError(f"size {text!r} is too small (at least 16x16)")
    return w, h


def reference(
    scene: str, size: tuple[int, int], rays: int, cache: Path
) -> tuple[np.ndarray, float]:
    """The reference accessibility (H, W), nan where not covered, and its seconds (0 if cached)."""
    from shaderworks.reference import ambient_occlusion

    radius = ao_common.SCENES[scene]
    path = cache / f"ref_{scene}_{size[0]}x{size[1]}_R{radius:g}_{rays}.npy"
    if path.exists():
        return np.load(path), 0.0
    loaded = ao_common.load_scene(scene, size)
    start = time.perf_counter()
    result = ambient_occlusion(loaded.view, radius, rays=rays)
    seconds = time.perf_counter() - start
    cache.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".tmp.npy")
    np.save(tmp, result.accessibility)
    tmp.replace(path)
    return result.accessibility, seconds


def measure(runner: ProjectRunner, ref: np.ndarray) -> tuple[float, float, np.ndarray]:
    """MAE and bias of the runner's AO against ``ref`` over the pixels both cover."""
    runner.run_frame(0)
    ao = ao_common.read_ao(runner, AO_TARGET)
    mask = ao_common.covered(runner) & np.isfinite(ref)
    diff = ao[mask] - ref[mask]
    return float(np.abs(diff).mean()), float(diff.mean()), ao


def frame_ms(runner: ProjectRunner, *, warmup: int = 2, repeats: int = 7) -> float:
    """Milliseconds of one frame (every pass, GL finished): the fastest of ``repeats`` after
    ``warmup`` frames, the least disturbed by other work on a shared machine."""
    from shaderworks.gl.context import get_context

    ctx = get_context()
    for _ in range(warmup):
        runner.run_frame(0)
    ctx.finish()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        runner.run_frame(0)
        ctx.finish()
        times.append((time.perf_counter() - start) * 1000.0)
    return min(times)


def gbuffer_ms(scene: str, size: tuple[int, int]) -> float:
    """The G-buffer pass alone, subtracted from every method's frame."""
    runner = ProjectRunner.open(ao_common.scene_folder(scene), size=size)
    return frame_ms(runner)


def plots(results: dict[str, object], out: Path, images: dict[str, dict[str, np.ndarray]]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    mae: dict[str, dict[str, dict[str, float]]] = results["mae"]  # type: ignore[assignment]
    ms: dict[str, dict[str, float]] = results["ms"]  # type: ignore[assignment]
    scenes = list(next(iter(mae.values())).keys())
    fig, axes = plt.subplots(1, len(scenes), figsize=(4.2 * len(scenes), 3.6), sharey=True)
    for ax, scene in zip(np.atleast_1d(axes), scenes, strict=True):
        for name, per_scene in mae.items():
            ns = sorted(int(n) for n in per_scene[scene])
            ax.plot(ns, [per_scene[scene][str(n)] for n in ns], "o-", label=name)
        ax.set_xscale("log", base=2)
        ax.set_xticks(list(SAMPLES), [str(n) for n in SAMPLES])
        ax.set_title(f"{scene} (R = {ao_common.SCENES[scene]:g})")
        ax.set_xlabel("samples")
        ax.grid(alpha=0.3)
    np.atleast_1d(axes)[0].set_ylabel("MAE vs ray-traced AO")
    np.atleast_1d(axes)[-1].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "mae_vs_samples.png", dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(5.5, 4))
    for name, per_scene in mae.items():
        ns = sorted(int(n) for n in per_scene[scenes[0]])
        means = [statistics.fmean(per_scene[s][str(n)] for s in scenes) for n in ns]
        times = [ms[name][str(n)] for n in ns]
        ax.plot(times, means, "o-", label=name)
        for t, m, n in zip(times, means, ns, strict=True):
            ax.annotate(str(n), (t, m), fontsize=7, xytext=(3, 3), textcoords="offset points")
    ax.set_xlabel("ms per frame of the AO passes, 1280x720 (llvmpipe)")
    ax.set_ylabel("MAE, mean over the scenes")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "mae_vs_ms.png", dpi=110)
    plt.close(fig)

    # slide 58: SSAO beside the reference; the difference shows where it exaggerates
    columns = list(next(iter(images.values())).keys())
    fig, axes = plt.subplots(
        len(images), len(columns) + 1, figsize=(3.2 * (len(columns) + 1), 2.0 * len(images))
    )
    axes = np.atleast_2d(axes)
    for row, (scene, pictures) in enumerate(images.items()):
        ref = pictures[columns[0]]
        for col, title in enumerate(columns):
            axes[row, col].imshow(
                np.nan_to_num(pictures[title], nan=1.0), cmap="gray", vmin=0, vmax=1
            )
            axes[row, col].set_title(f"{scene}: {title}", fontsize=8)
        diff = pictures[columns[1]] - ref
        axes[row, -1].imshow(np.nan_to_num(diff), cmap="RdBu", vmin=-0.5, vmax=0.5)
        axes[row, -1].set_title(f"{columns[1]} - reference (red: darker)", fontsize=8)
    for ax in axes.ravel():
        ax.set_axis_off()
    fig.tight_layout()
    fig.savefig(out / "side_by_side.png", dpi=110)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--size", type=_size, default=(480, 270), help="MAE size (480x270)")
    parser.add_argument("--time-size", type=_size, default=(1280, 720), help="timing size")
    parser.add_argument("--rays", type=int, default=256, help="reference rays per pixel")
    parser.add_argument("--scenes", default=",".join(ao_common.SCENES), help="comma list")
    parser.add_argument("--samples", default=",".join(map(str, SAMPLES)), help="comma list")
    parser.add_argument("--out", type=Path, default=ROOT / "out" / "ao_quality")
    parser.add_argument(
        "--radius", type=float, default=None, help="one R for every scene (default: theirs)"
    )
    parser.add_argument("--no-timing", action="store_true", help="skip the 1280x720 timing")
    args = parser.parse_args(argv)
    scenes = [s.strip() for s in args.scenes.split(",") if s.strip()]
    try:
        for scene in scenes:
            ao_common.scene_folder(scene)
        samples = [int(s) for s in args.samples.split(",")]
        if args.radius is not None:
            from shaderworks.reference.scene import check_radius

            radius = check_radius(args.radius, "--radius")
            for scene in scenes:
                ao_common.SCENES[scene] = radius
        if args.rays < 16 or min(samples) < 1:
            raise InputError("--rays must be >= 16 and every sample count >= 1")
    except (InputError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    out: Path = args.out
    out.mkdir(parents=True, exist_ok=True)
    all_methods = methods()

    mae: dict[str, dict[str, dict[str, float]]] = {m.name: {} for m in all_methods}
    bias: dict[str, dict[str, dict[str, float]]] = {m.name: {} for m in all_methods}
    images: dict[str, dict[str, np.ndarray]] = {}
    for scene in scenes:
        ref, seconds = reference(scene, args.size, args.rays, out)
        note = f"traced in {seconds:.1f} s" if seconds else "cached"
        print(f"{scene}: reference {args.size[0]}x{args.size[1]}, {args.rays} rays ({note})")
        images[scene] = {"reference": ref}
        for method in all_methods:
            mae[method.name][scene] = {}
            bias[method.name][scene] = {}
            for n in samples:
                m, b, ao = measure(method.make(scene, args.size, n), ref)
                mae[method.name][scene][str(n)] = m
                bias[method.name][scene][str(n)] = b
                if (method.name, n) == (BASELINE, 64):
                    images[scene]["tutorial, 64"] = ao
                if (method.name, n) == ("horizon", 16):
                    images[scene]["horizon, 16"] = ao
        # the slide-58 figure: the baseline first (its difference image is drawn)
        images[scene] = {
            k: images[scene][k]
            for k in ("reference", "tutorial, 64", "horizon, 16")
            if k in images[scene]
        }

    ms: dict[str, dict[str, float]] = {m.name: {} for m in all_methods}
    if not args.no_timing:
        scene = scenes[0]
        base = gbuffer_ms(scene, args.time_size)
        for method in all_methods:
            for n in samples:
                total = frame_ms(method.make(scene, args.time_size, n))
                ms[method.name][str(n)] = max(total - base, 0.0)
        print(
            f"timing: {scene}, {args.time_size[0]}x{args.time_size[1]}, "
            f"G-buffer alone {base:.1f} ms (subtracted)"
        )

    header = f"{'method':16s} {'N':>3s} " + " ".join(
        f"{s + ' MAE':>11s} {'bias':>7s}" for s in scenes
    )
    header += f" {'mean MAE':>9s} {'ms':>7s}"
    print(header)
    for method in all_methods:
        for n in samples:
            cells = " ".join(
                f"{mae[method.name][s][str(n)]:11.4f} {bias[method.name][s][str(n)]:+7.3f}"
                for s in scenes
            )
            mean = statistics.fmean(mae[method.name][s][str(n)] for s in scenes)
            t = ms[method.name].get(str(n))
            print(
                f"{method.name:16s} {n:3d} {cells} {mean:9.4f} "
                + (f"{t:7.1f}" if t is not None else f"{'-':>7s}")
            )

    results: dict[str, object] = {
        "size": list(args.size),
        "time_size": list(args.time_size),
        "rays": args.rays,
        "radius": {s: ao_common.SCENES[s] for s in scenes},
        "mae": mae,
        "bias": bias,
        "ms": ms,
    }
    if BASELINE in mae and 64 in samples and 16 in samples:
        base_mae = {s: mae[BASELINE][s]["64"] for s in scenes}
        base_ms = ms[BASELINE].get("64")
        for method in all_methods:
            if not method.ours:
                continue
            wins = all(mae[method.name][s]["16"] < base_mae[s] for s in scenes)
            t = ms[method.name].get("16")
            faster = base_ms is not None and t is not None and t < base_ms
            verdict = "meets the goal" if wins and faster else "does not meet the goal"
            print(
                f"goal: {method.name} at 16 vs tutorial at 64: lower MAE on every scene "
                f"{'yes' if wins else 'no'}, faster "
                f"{'yes' if faster else ('-' if t is None else 'no')}: {verdict}"
            )
    tmp = out / "results.json.tmp"
    tmp.write_text(json.dumps(results, indent=1), encoding="utf-8")
    tmp.replace(out / "results.json")
    if args.no_timing:  # the MAE-vs-ms plot stays empty
        results["ms"] = {m: {str(n): float("nan") for n in samples} for m in mae}
    plots(results, out, images)
    print(f"wrote {out}/mae_vs_samples.png, mae_vs_ms.png, side_by_side.png, results.json")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
