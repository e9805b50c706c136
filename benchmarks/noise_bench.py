"""Noise throughput: shaderworks (NumPy, compiled CPU and GL backends) against Python peers.

Runs everyone side by side in one process on the same points: 1024x1024 2D points and
128^3 3D points, for Perlin, simplex and cellular (Worley F1) noise, and prints Mpoints/s,
the ratio to the fastest peer and, per kind, every backend's ratio to pyfastnoiselite.
Targets (2-core CI machines): the CPU backend >= 4x pyfastnoiselite for 2D Perlin, 3D
simplex and 2D cellular, >= 2x for the others. Every function is called once before it is
timed (JIT compiles, caches).

The CPU backend's first-call compile time is measured apart, in fresh processes with an
empty Numba cache directory: cold (the first process compiles and writes the cache), then
warm (a second process loads it; target: under 1 s for every kind).

Peers (``pip install pyfastnoiselite opensimplex noise vnoise``; missing ones are skipped):
pyfastnoiselite (``gen_from_coords``), opensimplex (``noise2array``/``noise3array``),
vnoise (grid mode), noise (``pnoise``/``snoise`` per point, timed on a subset).

Run: ``.venv/bin/python benchmarks/noise_bench.py [--repeats 3] [--quick]``
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable

import numpy as np

from shaderworks import noise

SCALE = 8.0


def timed(function: Callable[[], object], count: int, repeats: int) -> float:
    """Best-of-``repeats`` Mpoints/s after one warm-up call (JIT compile, caches)."""
    function()
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        best = min(best, time.perf_counter() - start)
    return count / best / 1e6


def axes(dimension: int, quick: bool) -> list[np.ndarray]:
    n = (256 if quick else 1024) if dimension == 2 else (64 if quick else 128)
    return [np.arange(n, dtype=np.float32) * np.float32(SCALE / n) for _ in range(dimension)]


def points(dimension: int, quick: bool) -> list[np.ndarray]:
    mesh = np.meshgrid(*axes(dimension, quick), indexing="ij")
    return [np.ascontiguousarray(m.ravel()) for m in mesh]


def ours(kind: str, dimension: int, quick: bool) -> dict[str, Callable[[], object]]:
    pts = points(dimension, quick)
    n = len(axes(dimension, quick)[0])
    shape = (n,) * dimension
    call = {"perlin": noise.perlin, "simplex": noise.simplex, "cellular": noise.worley}[kind]
    grid_kind = "worley" if kind == "cellular" else kind
    return {
        "shaderworks numpy": lambda: call(*pts),
        "shaderworks cpu (points)": lambda: call(*pts, backend="cpu"),
        "shaderworks cpu (grid)": lambda: noise.grid(grid_kind, shape, scale=SCALE, backend="cpu"),
        "shaderworks gl (points)": lambda: call(*pts, backend="gl"),
        "shaderworks gl (grid)": lambda: noise.grid(grid_kind, shape, scale=SCALE, backend="gl"),
    }


# (kind, dimension) -> the CPU backend's target as a multiple of pyfastnoiselite
TARGETS = {("perlin", 2): 4.0, ("simplex", 3): 4.0, ("cellular", 2): 4.0}
DEFAULT_TARGET = 2.0
CASES = [(kind, dimension) for kind in ("perlin", "simplex", "cellular") for dimension in (2, 3)]

# Run in a fresh interpreter: the first call of every measured kernel, timed one by one.
_FIRST_CALLS = """
import json, sys, time
start = time.perf_counter()
import numpy as np
from shaderworks import noise
from shaderworks.noise import cpu
cpu._load()  # imports Numba and the kernel modules
times = {"import": time.perf_counter() - start}
calls = {"perlin": noise.perlin, "simplex": noise.simplex, "cellular": noise.worley}
for kind, dimension in json.loads(sys.argv[1]):
    pts = [np.linspace(0.0, 3.0, 16, dtype=np.float32)] * dimension
    start = time.perf_counter()
    calls[kind](*pts, backend="cpu")
    times[f"{kind} {dimension}D"] = time.perf_counter() - start
print(json.dumps(times))
"""


def first_calls() -> tuple[dict[str, float], dict[str, float]]:
    """(cold, warm) first-call seconds per kind, in two fresh processes sharing a cache dir."""
    with tempfile.TemporaryDirectory(prefix="numba-cache-") as cache:
        env = {**os.environ, "NUMBA_CACHE_DIR": cache}
        runs = []
        for _ in range(2):
            done = subprocess.run(
                [sys.executable, "-c", _FIRST_CALLS, json.dumps(CASES)],
                env=env,
                capture_output=True,
                text=True,
                check=True,
            )
            runs.append(json.loads(done.stdout.strip().splitlines()[-1]))
    return runs[0], runs[1]


def peers(kind: str, dimension: int, quick: bool) -> dict[str, tuple[Callable[[], object], int]]:
    """name -> (function, number of points it evaluates)."""
    found: dict[str, tuple[Callable[[], object], int]] = {}
    pts = points(dimension, quick)
    count = pts[0].size
    if importlib.util.find_spec("pyfastnoiselite"):
        from pyfastnoiselite.pyfastnoiselite import FastNoiseLite, NoiseType

        fast = FastNoiseLite(seed=1)
        fast.frequency = 1.0
        fast.noise_type = {
            "perlin": NoiseType.NoiseType_Perlin,
            "simplex": NoiseType.NoiseType_OpenSimplex2,
            "cellular": NoiseType.NoiseType_Cellular,
        }[kind]
        coords = np.ascontiguousarray(np.stack(pts), dtype=np.float32)
        found["pyfastnoiselite"] = (lambda: fast.gen_from_coords(coords), count)
    axis = axes(dimension, quick)
    if kind == "simplex" and importlib.util.find_spec("opensimplex"):
        import opensimplex

        opensimplex.seed(1)
        ax64 = [a.astype(np.float64) for a in axis]
        simplex_array = opensimplex.noise2array if dimension == 2 else opensimplex.noise3array
        found["opensimplex"] = (lambda: simplex_array(*ax64), count)
    if kind == "perlin" and importlib.util.find_spec("vnoise"):
        import vnoise

        vn = vnoise.Noise(seed=1)
        vnoise_grid = vn.noise2 if dimension == 2 else vn.noise3
        found["vnoise"] = (lambda: vnoise_grid(*axis, grid_mode=True), count)
    if kind in ("perlin", "simplex") and importlib.util.find_spec("noise"):
        import noise as caseman

        per_point = {
            ("perlin", 2): caseman.pnoise2,
            ("perlin", 3): caseman.pnoise3,
            ("simplex", 2): caseman.snoise2,
            ("simplex", 3): caseman.snoise3,
        }[(kind, dimension)]
        subset = [p[:20000].tolist() for p in pts]  # one call per point: time a subset

        def loop() -> None:
            for coords in zip(*subset, strict=True):
                per_point(*coords)

        found["noise (per point)"] = (loop, len(subset[0]))
    return found


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--quick", action="store_true", help="small grids (a smoke test)")
    parser.add_argument("--no-compile", action="store_true", help="skip the compile timing")
    args = parser.parse_args()
    from shaderworks.gl.context import capabilities
    from shaderworks.noise.api import choose_backend

    print(f"renderer: {capabilities().renderer}; backend='auto' picks {choose_backend()[0]}")
    print(time.strftime("date: %Y-%m-%d %H:%M UTC", time.gmtime()) + "\n")
    if not args.no_compile:
        cold, warm = first_calls()
        print("CPU backend first call (fresh process, own Numba cache dir):")
        print(f"   {'':14s} {'cold':>8s} {'warm':>8s}")
        for name in cold:
            mark = "" if name == "import" else ("  ok" if warm[name] < 1.0 else "  over 1 s")
            print(f"   {name:14s} {cold[name]:7.2f}s {warm[name]:7.2f}s{mark}")
        print()
    summary: list[str] = []
    for kind, dimension in CASES:
        count = points(dimension, args.quick)[0].size
        rows: dict[str, float] = {}
        for name, (function, n) in peers(kind, dimension, args.quick).items():
            rows[name] = timed(function, n, args.repeats)
        peer_rates = dict(rows)
        for name, function in ours(kind, dimension, args.quick).items():
            rows[name] = timed(function, count, args.repeats)
        fastest = max(peer_rates.values(), default=None)
        vnoise_rate = peer_rates.get("vnoise")
        print(f"{kind} {dimension}D, {count} points")
        for name, rate in rows.items():
            extra = ""
            if fastest and name.startswith("shaderworks"):
                extra = f"   {rate / fastest:5.2f}x fastest peer"
                if vnoise_rate and "numpy" in name:
                    extra += f", {rate / vnoise_rate:5.2f}x vnoise"
            print(f"   {name:26s} {rate:9.1f} Mpts/s{extra}")
        fast = peer_rates.get("pyfastnoiselite")
        if fast:
            ours_rates = {k: v for k, v in rows.items() if k.startswith("shaderworks")}
            ratios = " | ".join(f"{rate / fast:.2f}x" for rate in ours_rates.values())
            target = TARGETS.get((kind, dimension), DEFAULT_TARGET)
            best_cpu = max(rows["shaderworks cpu (points)"], rows["shaderworks cpu (grid)"])
            met = "met" if best_cpu / fast >= target else "NOT met"
            summary.append(
                f"| {kind} {dimension}D | {fast:.1f} | {ratios} | >= {target:g}x {met} |"
            )
        print()
    if summary:
        names = [k.removeprefix("shaderworks ") for k in ours("perlin", 2, True)]
        print("ratios to pyfastnoiselite (its Mpts/s; CPU target judged on the faster CPU path):")
        print("| kind | pyfastnoiselite Mpts/s | " + " | ".join(names) + " | CPU target |")
        print("|---" * (len(names) + 3) + "|")
        print("\n".join(summary))


if __name__ == "__main__":
    main()
