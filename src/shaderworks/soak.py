"""Soak runs: many renders in one process, with the resident memory measured around them.

``benchmarks/soak.py`` runs the full size (2,000 distinct sources, 2,000 distinct sizes,
1,000 project renders); the test suite runs a small version. A run warms up first (so the
bounded caches fill to their limits), then reports the growth of the resident set size
from there to the end: an engine that stays right forever keeps it flat.
"""

from __future__ import annotations

import gc
import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

_FRAGMENT = """#version 330 core
out vec4 fragColor;
void main() {{ fragColor = vec4({r:.6f}, {g:.6f}, 0.25, 1.0); }}
"""


def rss_bytes() -> int:
    """Resident set size of this process now (Linux ``/proc``; 0 where unavailable)."""
    try:
        with open("/proc/self/statm", encoding="ascii") as statm:
            pages = int(statm.read().split()[1])
    except (OSError, ValueError, IndexError):
        return 0
    return pages * os.sysconf("SC_PAGE_SIZE")


@dataclass
class SoakResult:
    name: str
    runs: int
    rss_after_warmup: int
    rss_end: int

    @property
    def growth(self) -> int:
        return self.rss_end - self.rss_after_warmup

    def line(self) -> str:
        mib = 1024 * 1024
        return (
            f"{self.name:<16} {self.runs:>6} runs  RSS after warm-up "
            f"{self.rss_after_warmup / mib:7.1f} MiB  at the end {self.rss_end / mib:7.1f} MiB  "
            f"growth {self.growth / mib:+7.1f} MiB"
        )


def distinct_source(index: int) -> str:
    """A fragment shader no earlier call has compiled (its constants encode ``index``)."""
    return _FRAGMENT.format(r=(index % 997) / 997.0, g=(index // 997) / 997.0 + 1e-6 * index)


def soak(
    name: str,
    step: Callable[[int], object],
    runs: int,
    *,
    warmup: int,
    progress: Callable[[int], None] | None = None,
) -> SoakResult:
    """Call ``step(i)`` ``warmup`` times, measure, call it ``runs`` more times, measure."""
    for index in range(warmup):
        step(index)
    gc.collect()
    before = rss_bytes()
    for index in range(warmup, warmup + runs):
        step(index)
        if progress is not None:
            progress(index - warmup + 1)
    gc.collect()
    return SoakResult(name, runs, before, rss_bytes())


def distinct_sources_step(size: tuple[int, int] = (64, 64)) -> Callable[[int], object]:
    import shaderworks as sw

    return lambda index: sw.render(fragment=distinct_source(index), size=size)


def distinct_sizes_step() -> Callable[[int], object]:
    import shaderworks as sw

    fragment = distinct_source(0)

    def step(index: int) -> object:
        width = 16 + (index * 7) % 241
        height = 16 + (index * 13) % 199
        return sw.render(fragment=fragment, size=(width, height))

    return step


def project_step(project: Path) -> Callable[[int], object]:
    import shaderworks as sw

    return lambda index: sw.render_project(project)
