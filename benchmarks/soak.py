"""Soak: thousands of renders in one process, resident memory before and after.

2,000 renders of distinct sources, 2,000 renders at distinct sizes and 1,000
``sw.render_project`` calls of the two-pass outline example. Each part warms up first (the
bounded caches of the GL session fill), then prints the resident set size after warm-up and
at the end. Target: growth <= 50 MB for each part.

Run: ``.venv/bin/python benchmarks/soak.py [--scale 0.1]``
"""

from __future__ import annotations

import argparse
from importlib import resources
from pathlib import Path

from rich.progress import Progress

import shaderworks as sw
from shaderworks.soak import distinct_sizes_step, distinct_sources_step, project_step, soak

TARGET_MB = 50


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scale", type=float, default=1.0, help="fraction of the full runs")
    args = parser.parse_args()
    outline = Path(str(resources.files("shaderworks") / "examples" / "outline"))
    parts = [
        ("distinct sources", distinct_sources_step(), 2000),
        ("distinct sizes", distinct_sizes_step(), 2000),
        ("render_project", project_step(outline), 1000),
    ]
    results = []
    with Progress() as progress:
        for name, step, runs in parts:
            runs = max(10, int(runs * args.scale))
            warmup = max(10, runs // 5)
            task = progress.add_task(name, total=runs)
            results.append(
                soak(
                    name,
                    step,
                    runs,
                    warmup=warmup,
                    progress=lambda done, task=task: progress.update(task, completed=done),
                )
            )
    for result in results:
        verdict = "ok" if result.growth <= TARGET_MB * 1e6 else f"OVER {TARGET_MB} MB"
        print(result.line(), verdict)
    for name, stats in sw.gl_session().stats().items():
        print(
            f"  cache {name:<16} {stats.items:>4} items  {stats.bytes / 2**20:8.1f} MiB  "
            f"hits {stats.hits}  misses {stats.misses}  evictions {stats.evictions}"
        )


if __name__ == "__main__":
    main()
