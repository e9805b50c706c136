"""Reference ambient occlusion: cosine-weighted, stratified, seeded hemisphere rays.

The convention (lecture slide 51) is *accessibility*::

    A(x) = 1/pi * integral over the hemisphere of v(x, w) (n . w) dw

with v = 0 when the ray from x along w meets geometry within the feeler length R (slide
53) and 1 otherwise: A = 1 is fully open, 0 fully occluded. With cosine-weighted
directions the estimate is the fraction of rays that meet nothing within R (measured from x). Rays
start at ``x + n * eps`` (eps = 1e-4 of the scene scale: the world bounding box's
diagonal) so they do not meet the surface itself.

Directions are stratified per point (a Latin hypercube over the two hemisphere
coordinates, so any ray count works) and seeded per fixed block of points: the result for
a seed does not depend on how the points are split across processes. The standard error
reported is the binomial one, sqrt(A (1 - A) / N): stratification only lowers the true
error, so it is a safe bound.
"""

from __future__ import annotations

import contextlib
import math
import multiprocessing as mp
import os
import sys
import warnings
from collections.abc import Iterator
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import InputError, check_whole
from .scene import Hits, Scene, View, check_radius, primary_hits

#: Rays per block of points: a block's points share one random stream, seeded by
#: (seed, block number); blocks are the unit the work is split into across processes.
BLOCK_RAYS = 1 << 18

#: Jobs with at least this many rays are split across processes when ``workers`` is None.
PARALLEL_RAYS = 1 << 23


@dataclass(frozen=True, eq=False)
class AOResult:
    """Reference AO of a view: accessibility (H, W) float32 (NaN where not covered),
    its standard error (H, W), the coverage mask, the feeler length and rays per pixel."""

    accessibility: np.ndarray
    stderr: np.ndarray
    covered: np.ndarray
    radius: float
    rays: int


def hemisphere_directions(normals: np.ndarray, rays: int, rng: np.random.Generator) -> np.ndarray:
    """(P, rays, 3) cosine-weighted unit directions about each unit normal (P, 3).

    Latin-hypercube strata: sample k of a point has u1 in stratum k and u2 in a random
    permutation's stratum, each jittered, then r = sqrt(u1), phi = 2 pi u2 (Malley's
    method: uniform on the disk, lifted onto the hemisphere).
    """
    p = len(normals)
    strata = np.arange(rays, dtype=np.float64)
    u1 = (strata[None, :] + rng.random((p, rays))) / rays
    perm = np.argsort(rng.random((p, rays)), axis=1)
    u2 = (perm + rng.random((p, rays))) / rays
    r = np.sqrt(u1)
    phi = 2.0 * math.pi * u2
    x, y = r * np.cos(phi), r * np.sin(phi)
    z = np.sqrt(np.maximum(0.0, 1.0 - u1))
    t, b = _basis(normals)
    return (
        x[..., None] * t[:, None, :]
        + y[..., None] * b[:, None, :]
        + z[..., None] * normals[:, None, :]
    )


def _basis(n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors completing each unit normal to an orthonormal frame (Duff et al.)."""
    sign = np.where(n[:, 2] >= 0.0, 1.0, -1.0)
    a = -1.0 / (sign + n[:, 2])
    b = n[:, 0] * n[:, 1] * a
    t = np.stack([1.0 + sign * n[:, 0] ** 2 * a, sign * b, -sign * n[:, 0]], axis=1)
    s = np.stack([b, sign + n[:, 1] ** 2 * a, -n[:, 1]], axis=1)
    return t, s


def _check_points(points: Any, normals: Any) -> tuple[np.ndarray, np.ndarray]:
    p = np.asarray(points, dtype=np.float64)
    n = np.asarray(normals, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 3:
        raise InputError(f"points must have shape (N, 3), got {p.shape}")
    if n.shape != p.shape:
        raise InputError(f"normals must have the points' shape {p.shape}, got {n.shape}")
    if not (np.isfinite(p).all() and np.isfinite(n).all()):
        raise InputError("points and normals must be finite", hint="drop uncovered pixels first")
    length = np.linalg.norm(n, axis=1)
    if p.size and length.min() < 1e-12:
        raise InputError("a normal has zero length", hint="give unit normals")
    return p, n / np.maximum(length, 1e-300)[:, None]


def _block_open(
    scene: Scene,
    points: np.ndarray,
    normals: np.ndarray,
    radius: float,
    rays: int,
    seed: int,
    block: int,
) -> np.ndarray:
    """Open rays per point (int64) for one block of points."""
    rng = np.random.default_rng([seed, block])
    dirs = hemisphere_directions(normals, rays, rng).reshape(-1, 3)
    lift = normals * scene.epsilon
    origins = np.repeat(points + lift, rays, axis=0)
    tri = scene.first_triangle_hit(origins, dirs)
    open_ = tri < 0
    hit = ~open_
    if hit.any():
        t, _, _ = scene.solve(tri[hit], origins[hit], dirs[hit])
        # R is measured from x itself, not from the lifted origin
        offset = np.repeat(lift, rays, axis=0)[hit] + dirs[hit] * t[:, None]
        # NaN t (a degenerate triangle) counts as a hit: the caster saw one
        open_[hit] = np.linalg.norm(offset, axis=1) > radius
    return open_.reshape(-1, rays).sum(axis=1)


# One scene per worker process, built from the arrays the parent sends once.
_worker_scene: Scene | None = None


def _worker_init(objects: Any) -> None:
    global _worker_scene
    _worker_scene = Scene(objects)


def _worker_blocks(
    job: tuple[np.ndarray, np.ndarray, float, int, int, list[tuple[int, int, int]]],
) -> list[np.ndarray]:
    points, normals, radius, rays, seed, blocks = job
    assert _worker_scene is not None
    return [
        _block_open(_worker_scene, points[a:b], normals[a:b], radius, rays, seed, k)
        for k, a, b in blocks
    ]


def _open_counts(
    scene: Scene,
    points: np.ndarray,
    normals: np.ndarray,
    radius: float,
    rays: int,
    seed: int,
    workers: int | None,
) -> np.ndarray:
    per_block = max(1, BLOCK_RAYS // rays)
    blocks = [
        (k, a, min(a + per_block, len(points)))
        for k, a in enumerate(range(0, len(points), per_block))
    ]
    if workers is None:
        big = len(points) * rays >= PARALLEL_RAYS
        workers = min(os.cpu_count() or 1, len(blocks)) if big else 1
    workers = max(1, min(int(workers), len(blocks)))
    if workers == 1:
        parts = [
            _block_open(scene, points[a:b], normals[a:b], radius, rays, seed, k)
            for k, a, b in blocks
        ]
        return np.concatenate(parts) if parts else np.zeros(0, np.int64)
    # contiguous runs of blocks per worker; each worker builds its own caster once
    runs = np.array_split(np.arange(len(blocks)), workers)
    jobs = []
    for run in runs:
        chosen = [blocks[i] for i in run]
        a, b = chosen[0][1], chosen[-1][2]
        jobs.append(
            (
                points[a:b],
                normals[a:b],
                radius,
                rays,
                seed,
                [(k, x - a, y - a) for k, x, y in chosen],
            )
        )
    context = mp.get_context("spawn")  # never fork a process that may hold a GL context
    try:
        with (
            _main_not_reimported(),
            ProcessPoolExecutor(
                workers, mp_context=context, initializer=_worker_init, initargs=(scene.objects,)
            ) as pool,
        ):
            results = list(pool.map(_worker_blocks, jobs))
    except (BrokenProcessPool, OSError) as exc:
        warnings.warn(
            f"the reference's worker processes failed ({exc}); tracing in this process",
            RuntimeWarning,
            stacklevel=4,
        )
        return _open_counts(scene, points, normals, radius, rays, seed, 1)
    return np.concatenate([part for parts in results for part in parts])


@contextlib.contextmanager
def _main_not_reimported() -> Iterator[None]:
    """Spawned workers import only shaderworks, not the caller's script: a script without an
    ``if __name__ == "__main__":`` guard (or one fed on stdin) would otherwise run again in
    every worker. The workers need nothing from it (their functions live in this module)."""
    main = sys.modules.get("__main__")
    if main is None:
        yield
        return
    saved: dict[str, object] = {
        k: main.__dict__[k] for k in ("__file__", "__spec__") if k in main.__dict__
    }
    main.__dict__.pop("__file__", None)
    main.__dict__["__spec__"] = None
    try:
        yield
    finally:
        main.__dict__.pop("__spec__", None)
        main.__dict__.update(saved)


def ambient_occlusion_points(
    objects: Any,
    points: Any,
    normals: Any,
    radius: float,
    *,
    rays: int = 256,
    seed: int = 0,
    workers: int | None = None,
    scene: Scene | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Accessibility (N,) float64 and its standard error (N,) at world-space points.

    ``objects`` is a Mesh or a sequence of SceneObjects; ``normals`` the points' unit
    normals (the hemisphere's axis). ``workers``: processes to split into (None: all
    cores for jobs of >= 8 M rays, else this process); the result does not depend on it.
    """
    radius = check_radius(radius)
    rays = check_whole(rays, "rays", minimum=1)
    seed = check_whole(seed, "seed", minimum=0)
    p, n = _check_points(points, normals)
    scene = scene if scene is not None else Scene(objects)
    counts = _open_counts(scene, p, n, radius, rays, seed, workers)
    a = counts / rays
    return a, np.sqrt(a * (1.0 - a) / rays)


def ambient_occlusion(
    view: View,
    radius: float,
    *,
    rays: int = 256,
    seed: int = 0,
    hits: Hits | None = None,
    normals: str = "interpolated",
    workers: int | None = None,
) -> AOResult:
    """Reference accessibility of every covered pixel of ``view`` (see the module doc).

    ``normals``: ``"interpolated"`` (the vertex normals a G-buffer holds, default) or
    ``"geometric"`` (the triangles' own) for the hemisphere; either is turned to face the
    camera, as a surface is only ever seen from the side it is lit from. On a coarse mesh
    interpolated normals tilt the hemisphere below the facets, whose neighbours then occlude
    grazing rays a little (a 16-segment sphere: A 0.996 on average instead of 1; 64
    segments: 0.99999). ``hits`` reuses :func:`primary_hits` of the same view.
    """
    if normals not in ("interpolated", "geometric"):
        raise InputError(
            f"normals must be 'interpolated' or 'geometric', got {normals!r}",
            hint="interpolated: the G-buffer's normals; geometric: the triangles' own",
        )
    radius = check_radius(radius)
    rays = check_whole(rays, "rays", minimum=1)
    scene = Scene(view.objects)
    hits = hits if hits is not None else primary_hits(view, scene=scene)
    covered = hits.covered
    p = hits.position[covered]
    n = (hits.normal if normals == "interpolated" else hits.geometric_normal)[covered]
    eye = np.asarray(view.camera.eye, np.float64)
    facing = np.einsum("ij,ij->i", n, eye - p) < 0  # seen from behind: flip towards the eye
    n = np.where(facing[:, None], -n, n)
    a, err = ambient_occlusion_points(
        scene.objects, p, n, radius, rays=rays, seed=seed, workers=workers, scene=scene
    )
    height, width = covered.shape
    access = np.full((height, width), np.nan, np.float32)
    stderr = np.full((height, width), np.nan, np.float32)
    access[covered] = a
    stderr[covered] = err
    return AOResult(access, stderr, covered.copy(), radius, rays)
