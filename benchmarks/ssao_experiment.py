"""SSAO method 2 and the lecture's "Experiment!" slide (56), measured against ray-traced truth.

Method 2 (slide 55, ``shaders/effects/ssao_method2.frag``, example ``ssao-method-2``) turns
every pixel within the screen-space radius of R into a disk F_i of radius r_i facing the
receiver and sums the disks' cosine-weighted projections onto the receiver's hemisphere.
Slide 56 asks what changes when one varies R and r_i, uses spheres, lets r_i depend on the
distance d_i, computes the exact spherical-cap area instead of scaling the disk area, turns
the disks perpendicular to the sample normal, and accounts for surfaces the viewpoint does
not see. Each question is a variant here (a set of the shader's ``#define``s and uniforms);
each is run on the measurement scenes of ``benchmarks/ao_scenes`` (``ao_common``) and
compared with the reference accessibility of the same view and R
(``shaderworks.reference.ambient_occlusion``, cosine-weighted rays): the mean absolute
error over covered pixels and the mean signed error (bias; negative = too dark), for
8/16/32/64 samples. Prints a table and writes ``out/ssao_experiment/mae.png`` (MAE vs
samples per variant) and ``out/ssao_experiment/variants.png`` (the pictures of one scene).

References are cached as ``out/ssao_experiment/ref-<scene>-<W>x<H>-R<r>-<rays>.npy``.

Run: ``.venv/bin/python benchmarks/ssao_experiment.py [--scenes knot,corner,vase]
[--samples 8,16,32,64] [--size 320x180] [--rays 256] [--radius-scale 1] [--quick]``
"""

from __future__ import annotations

import argparse
import math
import sys
from dataclasses import dataclass, field, replace
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:  # run as a script or imported by the tests
    sys.path.insert(0, str(HERE))

import ao_common  # noqa: E402
from shaderworks.errors import InputError, ShaderworksError  # noqa: E402
from shaderworks.project.runner import ProjectRunner  # noqa: E402
from shaderworks.project.schema import InputRef  # noqa: E402
from shaderworks.reference.scene import check_radius  # noqa: E402

ROOT = HERE.parent
METHOD = ROOT / "src" / "shaderworks" / "examples" / "ssao-method-2"
AO = "ao_blur.ao"  # the blurred accessibility the method's project leaves
BACK = "gbuffer_back"  # the back-face layer's target (HIDDEN = 1)
OUT = ROOT / "out" / "ssao_experiment"


@dataclass(frozen=True)
class Variant:
    """One answer to a question of slide 56: defines and uniforms of ssao_method2.frag."""

    name: str
    question: str
    defines: dict[str, int] = field(default_factory=dict)
    uniforms: dict[str, float] = field(default_factory=dict)
    radius_scale: float = 1.0  # the method's R (and the reference's) times the scene's R

    @property
    def back_layer(self) -> bool:
        return self.defines.get("HIDDEN") == 1


VARIANTS: tuple[Variant, ...] = (
    Variant("method 2", "slide 55: disks facing p, r_i fixed, scaled disk area"),
    Variant("R x 0.5", "size of neighbourhood R", radius_scale=0.5),
    Variant("R x 2", "size of neighbourhood R", radius_scale=2.0),
    Variant("r_i x 0.5", "radius of disks r_i", uniforms={"diskRadius": 0.06}),
    Variant("r_i x 2", "radius of disks r_i", uniforms={"diskRadius": 0.24}),
    Variant("r_i ~ d_i (receiver)", "radius depending on the distance d_i", {"RADIUS_MODE": 2}),
    Variant("r_i footprint", "radius depending on the distance d_i", {"RADIUS_MODE": 1}),
    Variant("spheres", "spheres instead of disks (exact cap)", {"SHAPE": 1, "CAP_AREA": 1}),
    Variant("spheres inside", "spheres touching the surface at q_i", {"SHAPE": 2, "CAP_AREA": 1}),
    Variant("exact cap", "exact spherical-cap area", {"CAP_AREA": 1}),
    Variant("perpendicular", "disks perpendicular to the sample normal", {"ORIENT": 1}),
    Variant("back faces", "hidden surfaces: a back-face depth layer", {"HIDDEN": 1}),
    Variant("thickness", "hidden surfaces: thickness heuristic", {"HIDDEN": 2}),
    Variant("product", "accumulate as 1 - prod(1 - o_i), not a sum", {"ACCUMULATE": 1}),
    Variant(
        "combined",
        "footprint + perpendicular + exact cap + back faces",
        {"RADIUS_MODE": 1, "ORIENT": 1, "CAP_AREA": 1, "HIDDEN": 1},
    ),
    Variant(
        "combined (thickness)",
        "the same with the thickness heuristic: one G-buffer",
        {"RADIUS_MODE": 1, "ORIENT": 1, "CAP_AREA": 1, "HIDDEN": 2},
    ),
)
BY_NAME = {v.name: v for v in VARIANTS}


def method2_runner(
    scene: str,
    size: tuple[int, int],
    *,
    radius: float,
    samples: int = 16,
    defines: dict[str, int] | None = None,
    uniforms: dict[str, float] | None = None,
) -> ProjectRunner:
    """A runner of method 2 (the ``ssao-method-2`` project's passes) on scene ``scene``.

    With ``HIDDEN = 1`` in ``defines`` a back-face layer is added: the scene's G-buffer
    passes drawn again with ``cull = "front"`` into :data:`BACK`, read by the AO pass as
    ``gBackPosition`` / ``gBackNormal``.

    Raises:
        InputError: R <= 0 (or not finite), fewer than 1 sample, an unknown scene.
    """
    radius = check_radius(radius, "R (the neighbourhood radius)")
    if int(samples) < 1:
        raise InputError(f"samples must be at least 1, got {samples!r}", hint="e.g. 16")
    all_defines: dict[str, int] = {"SAMPLES": int(samples), **(defines or {})}
    project = ao_common.scene_project(METHOD, scene, size)
    if all_defines.get("HIDDEN") == 1:
        project = _with_back_layer(project)
    values: dict[str, object] = {"Radius": radius, **(uniforms or {})}
    return ProjectRunner(project, uniforms=values, defines=all_defines)


def _with_back_layer(project: Any) -> Any:
    """``project`` with its G-buffer passes repeated for back faces into :data:`BACK`."""
    front = [p for p in project.passes if p.target == ao_common.GBUFFER]
    back = [
        replace(p, name=f"{p.name}_back", target=BACK, cull="front") for p in front
    ]  # the first clears the target, the later ones keep it (the passes' own clear values)
    passes: list[Any] = []
    for render_pass in project.passes:
        passes.append(render_pass)
        if render_pass is front[-1]:
            passes.extend(back)
    extra = {
        sampler: InputRef(sampler, f"{BACK}.{part}", target=BACK, attachment=part)
        for sampler, part in (("gBackPosition", "position"), ("gBackNormal", "normal"))
    }
    passes = [
        replace(p, inputs=MappingProxyType({**p.inputs, **extra})) if p.name == "ao" else p
        for p in passes
    ]
    passes = [replace(p, index=i) for i, p in enumerate(passes)]
    targets = dict(project.targets)
    targets[BACK] = replace(project.targets[ao_common.GBUFFER], name=BACK)
    return replace(project, passes=tuple(passes), targets=MappingProxyType(targets))


def run_variant(
    variant: Variant, scene: str, size: tuple[int, int], samples: int, radius: float
) -> np.ndarray:
    """The variant's blurred accessibility (H, W), row 0 on top."""
    runner = method2_runner(
        scene,
        size,
        radius=radius * variant.radius_scale,
        samples=samples,
        defines=variant.defines,
        uniforms=variant.uniforms,
    )
    runner.run_frame(0)
    return ao_common.read_ao(runner, AO)


def reference(scene: str, size: tuple[int, int], radius: float, rays: int) -> np.ndarray:
    """Reference accessibility (H, W) of the scene's view at R (cached under :data:`OUT`)."""
    from shaderworks.reference import ambient_occlusion

    OUT.mkdir(parents=True, exist_ok=True)
    cache = OUT / f"ref-{scene}-{size[0]}x{size[1]}-R{radius:g}-{rays}.npy"
    if cache.exists():
        return np.load(cache)
    view = ao_common.load_scene(scene, size).view
    result = ambient_occlusion(view, radius, rays=rays).accessibility
    tmp = cache.with_suffix(".tmp.npy")
    np.save(tmp, result)
    tmp.replace(cache)  # atomic: a killed run leaves no half-written cache
    return result


def errors(ao: np.ndarray, ref: np.ndarray) -> tuple[float, float]:
    """(MAE, mean signed error) over the pixels the reference covers."""
    keep = np.isfinite(ref)
    diff = ao[keep] - ref[keep]
    return float(np.abs(diff).mean()), float(diff.mean())


def parse_size(text: str) -> tuple[int, int]:
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise InputError(f"--size: expected WxH, got {text!r}", hint="e.g. 320x180") from None
    if w < 1 or h < 1:
        raise InputError(f"--size: both sides must be at least 1, got {text!r}")
    return w, h


def parse_samples(text: str) -> list[int]:
    try:
        counts = [int(v) for v in text.split(",")]
    except ValueError:
        raise InputError(f"--samples: expected whole numbers, got {text!r}", hint="8,16") from None
    if min(counts) < 1:
        raise InputError(f"--samples: each count must be at least 1, got {text!r}")
    return counts


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--scenes", default=",".join(ao_common.SCENES))
    parser.add_argument("--samples", default="8,16,32,64")
    parser.add_argument("--size", default="320x180")
    parser.add_argument("--rays", type=int, default=256)
    parser.add_argument("--variants", default=",".join(BY_NAME), help="comma list of names")
    parser.add_argument(
        "--radius-scale", type=float, default=1.0, help="every scene's R times this"
    )
    parser.add_argument("--quick", action="store_true", help="knot only, 16 samples, 160x90")
    args = parser.parse_args(argv)
    try:
        scale = check_radius(args.radius_scale, "--radius-scale")
        scenes = ["knot"] if args.quick else args.scenes.split(",")
        for name in scenes:
            ao_common.scene_folder(name)
        samples = [16] if args.quick else parse_samples(args.samples)
        size = (160, 90) if args.quick else parse_size(args.size)
        variants = []
        for name in args.variants.split(","):
            if name not in BY_NAME:
                raise InputError(f"unknown variant {name!r}", hint=", ".join(BY_NAME))
            variants.append(BY_NAME[name])
        return _measure(scenes, samples, size, args.rays, variants, scale)
    except ShaderworksError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2


def _measure(
    scenes: list[str],
    samples: list[int],
    size: tuple[int, int],
    rays: int,
    variants: list[Variant],
    scale: float,
) -> int:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    OUT.mkdir(parents=True, exist_ok=True)
    table: dict[tuple[str, str, int], tuple[float, float]] = {}
    pictures: dict[str, np.ndarray] = {}
    refs: dict[tuple[str, float], np.ndarray] = {}
    for scene in scenes:
        base = ao_common.SCENES[scene] * scale
        for variant in variants:
            radius = base * variant.radius_scale
            key = (scene, radius)
            if key not in refs:
                refs[key] = reference(scene, size, radius, rays)
            for count in samples:
                ao = run_variant(variant, scene, size, count, base)
                table[(scene, variant.name, count)] = errors(ao, refs[key])
                if scene == scenes[0] and count == (16 if 16 in samples else samples[0]):
                    pictures[variant.name] = ao
        pictures["reference"] = refs[(scenes[0], ao_common.SCENES[scenes[0]] * scale)]
    header = f"{'variant':22s} {'question':52s}" + "".join(
        f" {f'{s}/{n}':>13s}" for s in scenes for n in samples
    )
    print(f"MAE (bias) of method 2's accessibility against the reference, {size[0]}x{size[1]}")
    print(header)
    for variant in variants:
        cells = "".join(
            f" {table[(s, variant.name, n)][0]:6.3f}({table[(s, variant.name, n)][1]:+.2f})"
            for s in scenes
            for n in samples
        )
        print(f"{variant.name:22s} {variant.question[:52]:52s}{cells}")
    mean = {
        v.name: float(np.mean([table[(s, v.name, n)][0] for s in scenes for n in samples]))
        for v in variants
    }
    best = min(mean, key=mean.__getitem__)
    print(f"lowest mean MAE: {best} ({mean[best]:.3f})")

    fig, axes = plt.subplots(1, len(scenes), figsize=(5 * len(scenes) + 2, 4), squeeze=False)
    colours = plt.get_cmap("tab20")
    for ax, scene in zip(axes[0], scenes, strict=True):
        for i, variant in enumerate(variants):
            ax.plot(
                samples,
                [table[(scene, variant.name, n)][0] for n in samples],
                "o-" if i % 2 == 0 else "s--",
                color=colours(i % 20),
                label=variant.name,
            )
        ax.set_xscale("log", base=2)
        ax.set_yscale("log")  # the bad variants are 30 times off: keep the good ones apart
        ax.set_xlabel("samples")
        ax.set_ylabel("MAE vs reference")
        ax.set_title(f"{scene} (R = {ao_common.SCENES[scene] * scale:g})")
    axes[0][-1].legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0))
    fig.tight_layout()
    _save(fig, OUT / "mae.png")
    columns = 4
    rows = math.ceil(len(pictures) / columns)
    fig, axes = plt.subplots(rows, columns, figsize=(4 * columns, 2.4 * rows), squeeze=False)
    for ax in axes.ravel():
        ax.axis("off")
    for ax, (name, image) in zip(axes.ravel(), pictures.items(), strict=False):
        ax.imshow(np.nan_to_num(image, nan=1.0), cmap="gray", vmin=0, vmax=1)
        ax.set_title(name, fontsize=9)
    fig.tight_layout()
    _save(fig, OUT / "variants.png")
    print(f"plots: {OUT / 'mae.png'}, {OUT / 'variants.png'}")
    return 0


def _save(fig: Any, path: Path) -> None:
    """Write a figure atomically."""
    import matplotlib.pyplot as plt

    tmp = path.with_name(path.stem + ".tmp.png")
    fig.savefig(tmp, dpi=100)
    plt.close(fig)
    tmp.replace(path)


if __name__ == "__main__":
    sys.exit(main())
