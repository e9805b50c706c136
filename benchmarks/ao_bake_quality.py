"""How close the GPU AO bake (``sw.bake_ao``) comes to ray-traced ambient occlusion.

For the showcase meshes (the torus knot, the vase, and a block with seven square wells
0.75 deep, ``shaderworks.bake.meshes.well_block``: deep concave creases and shafts) and a
feeler length R each, the reference accessibility of every vertex
(``shaderworks.reference.ambient_occlusion_points``: cosine-weighted stratified rays, the
same normals and R; 4096 rays by default, so its own noise, printed, is well below the
bake's) against the bake's for 16 ... 1024 directions: mean absolute error, mean signed
error (bias) and the bake's seconds.

The reference is asked at :func:`shaderworks.bake.ao.probe_points`: the vertices moved
1e-3 into their own triangles and 1e-3 along the normal. At a crease (the floor of a well)
AO jumps, and a ray from the vertex itself starts on the neighbouring wall's plane and
meets it at t ~ 0 from every direction (A = 0); the moved point asks for the limit on the
vertex's own side, which is what the bake estimates. On smooth meshes it changes nothing.

Prints a table; writes ``mae_vs_directions.png`` and ``results.json`` under ``--out``
(default ``out/ao_bake_quality``). Target: MAE <= 0.02 at 256 directions on every mesh.

Run: ``.venv/bin/python benchmarks/ao_bake_quality.py [--rays 4096] [--meshes knot,vase]``
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

from shaderworks.bake import bake_ao
from shaderworks.bake.ao import probe_points
from shaderworks.bake.meshes import well_block
from shaderworks.scene.mesh import Mesh, load_mesh

ROOT = Path(__file__).resolve().parents[1]
DIRECTIONS = (16, 32, 64, 128, 256, 512, 1024)
TARGET = 0.02  # MAE at 256 directions


def _meshes() -> dict[str, tuple[Mesh, float]]:
    """name -> (mesh, feeler length R): R about a third of each mesh's size, so that it
    matters (shorter than the mesh) and still reaches across its concavities."""
    return {
        "knot": (load_mesh("knot"), 0.6),
        "vase": (load_mesh("vase"), 0.5),
        "wells": (well_block(), 0.6),
    }


def _reference(name: str, mesh: Mesh, radius: float, rays: int, out: Path) -> np.ndarray:
    """The reference accessibility per vertex, cached under ``out``."""
    from shaderworks.reference import ambient_occlusion_points

    cache = out / f"reference_{name}_R{radius:g}_{rays}.npz"
    if cache.exists():
        return np.load(cache)["accessibility"]
    start = time.perf_counter()
    accessibility, stderr = ambient_occlusion_points(
        mesh, probe_points(mesh), mesh.normals, radius, rays=rays, seed=12
    )
    seconds = time.perf_counter() - start
    print(
        f"  reference {name}: {mesh.vertex_count} vertices x {rays} rays in {seconds:.1f} s, "
        f"mean standard error {float(stderr.mean()):.4f}",
        flush=True,
    )
    out.mkdir(parents=True, exist_ok=True)
    np.savez(cache, accessibility=accessibility, stderr=stderr)
    return accessibility


def _plot(results: dict[str, dict[str, object]], out: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for name, result in results.items():
        rows = result["rows"]
        assert isinstance(rows, list)
        ax.loglog(
            [r["directions"] for r in rows],
            [r["mae"] for r in rows],
            marker="o",
            label=f"{name} (R = {result['radius']:g})",
        )
    ax.axhline(TARGET, color="grey", linestyle="--", linewidth=1, label=f"target {TARGET}")
    ax.axvline(256, color="grey", linestyle=":", linewidth=1)
    ax.set_xlabel("directions D")
    ax.set_ylabel("mean absolute error vs ray-traced reference")
    ax.set_title("GPU AO bake per vertex (accessibility)")
    ax.legend()
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    path = out / "mae_vs_directions.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--rays", type=int, default=4096, help="reference rays per vertex")
    parser.add_argument("--meshes", default="knot,vase,wells", help="comma list")
    parser.add_argument("--directions", default=",".join(map(str, DIRECTIONS)), help="comma list")
    parser.add_argument("--resolution", type=int, default=512, help="layer map side")
    parser.add_argument("--out", type=Path, default=ROOT / "out" / "ao_bake_quality")
    args = parser.parse_args(argv)
    available = _meshes()
    names = [n.strip() for n in args.meshes.split(",") if n.strip()]
    unknown = [n for n in names if n not in available]
    if unknown:
        parser.error(f"unknown meshes {unknown}; known: {', '.join(available)}")
    counts = [int(d) for d in args.directions.split(",")]
    results: dict[str, dict[str, object]] = {}
    print(f"{'mesh':<6} {'R':>4} {'D':>5} {'MAE':>7} {'bias':>8} {'bake s':>7}")
    failed = []
    for name in names:
        mesh, radius = available[name]
        reference = _reference(name, mesh, radius, args.rays, args.out)
        rows = []
        for count in counts:
            start = time.perf_counter()
            baked = bake_ao(mesh, radius=radius, directions=count, resolution=args.resolution)
            seconds = time.perf_counter() - start
            error = baked.accessibility.astype(np.float64) - reference
            row = {
                "directions": count,
                "mae": float(np.abs(error).mean()),
                "bias": float(error.mean()),
                "seconds": seconds,
            }
            rows.append(row)
            print(
                f"{name:<6} {radius:>4g} {count:>5} {row['mae']:>7.4f} {row['bias']:>+8.4f} "
                f"{seconds:>7.2f}",
                flush=True,
            )
            if count == 256 and row["mae"] > TARGET:
                failed.append(name)
        results[name] = {
            "radius": radius,
            "vertices": mesh.vertex_count,
            "reference_rays": args.rays,
            "rows": rows,
        }
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "results.json").write_text(json.dumps(results, indent=2) + "\n")
    plot = _plot(results, args.out)
    print(f"wrote {plot} and {args.out / 'results.json'}")
    if failed:
        print(f"MAE at 256 directions above {TARGET} on: {', '.join(failed)}")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
