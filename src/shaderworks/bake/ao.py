"""Object-space ambient occlusion baked on the GPU (lecture slides 51-53).

The convention is the reference's (:mod:`shaderworks.reference`), *accessibility*::

    A(x) = 1/pi * integral over the hemisphere of v(x, w) (n . w) dw

with ``v = 0`` when the mesh lies along ``w`` within the feeler length ``R`` (slide 53):
1 is fully open, 0 fully occluded. Estimated from ``D`` directions ``d`` spread evenly over
the whole sphere (a spherical Fibonacci set under a seeded random rotation)::

    A = sum_d v(d) max(0, n.d) / sum_d max(0, n.d)

For every direction the GL layer (:mod:`shaderworks.gl.aobake`) draws the mesh along ``d``
into a list of all its layers per texel, so the occluder tested is the nearest one above
the point (a plain depth map would give the outermost one, wrong for a short ``R``).

Bake points are the vertices and, with ``lightmap=SIZE``, the texels of a light map laid
out by the mesh's UVs (which must not overlap). Each vertex is tested a little inside its
own triangles and a little above the surface (a few map texels), the usual shadow-map
biases that keep a surface from occluding itself.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from shaderworks.errors import InputError, MeshError, check_whole
from shaderworks.reference.scene import check_radius
from shaderworks.scene.mesh import Mesh, load_mesh

#: Side of the per-direction layer map, in texels (the bake's spatial resolution).
DEFAULT_RESOLUTION = 512
#: Largest light map side accepted.
MAX_LIGHTMAP = 4096
#: Texels of gutter filled around each UV chart, so bilinear lookups at chart edges do not
#: blend in the empty background.
GUTTER = 4
#: Share of covered light-map texels that may be covered twice before the UVs count as
#: overlapping (shared edges never are, by GL's fill rule; slivers may be).
OVERLAP_TOLERANCE = 0.002

# Biases in map texels (see the module docstring); measured against the reference on the
# knot, vase and well block (benchmarks/ao_bake_quality.py).
_OFFSET = 1.0  # along the normal: the own plane stays below the point across its texel
_INWARD = 2.0  # towards the vertex's own triangles, at most half-way to their centroid
_BIAS = 0.5  # constant height bias
_LAYERS = 16  # first guess at the depth complexity; raised when a texel holds more

Progress = Callable[[int, int], None]


@dataclass(frozen=True, eq=False)
class AOBake:
    """The result of :func:`bake_ao`.

    ``mesh`` is the input mesh with the accessibility as its vertex colour ``(A, A, A, 1)``
    (the runtime's ``vColor``); ``accessibility`` the same per vertex, float32 ``(N,)``;
    ``lightmap`` float32 ``(S, S)`` with row 0 at the top (``v = 1``, as image files and
    shaderworks' textures are laid out), NaN outside the charts and their gutter, or None.
    """

    mesh: Mesh
    accessibility: np.ndarray
    lightmap: np.ndarray | None
    directions: np.ndarray
    radius: float
    resolution: int


def sphere_directions(count: int, seed: int = 0) -> np.ndarray:
    """``count`` unit directions (float64 ``(count, 3)``) evenly spread over the sphere.

    A spherical Fibonacci set (equal-area latitude bands, golden-angle longitudes), turned
    by a uniformly random rotation drawn from ``seed``, so different seeds give independent
    estimates and one seed always the same.
    """
    count = check_whole(count, "directions", minimum=1)
    i = np.arange(count, dtype=np.float64) + 0.5
    z = 1.0 - 2.0 * i / count
    r = np.sqrt(np.maximum(0.0, 1.0 - z * z))
    phi = math.pi * (3.0 - math.sqrt(5.0)) * i
    points = np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=1)
    return points @ _random_rotation(seed).T


def _random_rotation(seed: int) -> np.ndarray:
    """A uniformly random 3x3 rotation (from a unit quaternion with Gaussian components)."""
    q = np.random.default_rng([seed, 0xA0]).normal(size=4)
    w, x, y, z = q / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def bake_ao(
    mesh: Mesh | str | Path,
    *,
    radius: float,
    directions: int = 256,
    seed: int = 0,
    resolution: int = DEFAULT_RESOLUTION,
    lightmap: int | None = None,
    progress: Progress | None = None,
) -> AOBake:
    """Bake object-space ambient occlusion (accessibility, 1 = open) into ``mesh``.

    ``radius`` is the feeler length R (world units, > 0); ``directions`` the number of
    view directions D; ``resolution`` the side of each direction's layer map; ``lightmap``
    the side of a light map to bake as well (the mesh needs non-overlapping UVs).
    ``progress(done, total)`` is called after each direction.

    Raises:
        InputError: a radius <= 0, directions < 1, a bad size, or a light map asked of a
            mesh without UVs or with overlapping ones.
    """
    from shaderworks.gl.aobake import GatherSettings, LayerView, accumulate_visibility

    mesh = load_mesh(mesh)
    radius = check_radius(radius)
    count = check_whole(directions, "directions", minimum=1)
    seed = check_whole(seed, "seed", minimum=0)
    resolution = check_whole(resolution, "resolution", minimum=16)
    if resolution > 4096:
        raise InputError(f"resolution: {resolution} is above 4096", hint="512 is plenty")
    if not mesh.triangle_count:
        raise MeshError("the mesh has no triangles: nothing occludes", place=f"mesh {mesh.name!r}")
    atlas = None
    if lightmap is not None:
        size = check_whole(lightmap, "lightmap", minimum=8)
        if size > MAX_LIGHTMAP:
            raise InputError(f"lightmap: {size} is above {MAX_LIGHTMAP}", hint="e.g. 512")
        atlas = _atlas(mesh, size)

    dirs = sphere_directions(count, seed)
    center = mesh.center.astype(np.float64)
    half = max(mesh.radius, 1e-12) * 1.02 + 1e-9
    texel = 2.0 * half / resolution
    jitter = np.random.default_rng([seed, 0x11]).random((count, 2)) - 0.5
    views = []
    for d, j in zip(dirs, jitter, strict=True):
        right, up = _frame(d)
        views.append(
            LayerView(
                center, d, right, up, half, (2.0 * j[0] / resolution, 2.0 * j[1] / resolution)
            )
        )
    settings = GatherSettings(radius=radius, offset=_OFFSET * texel, bias=_BIAS * texel)
    points = inside_points(mesh, _INWARD * texel)
    normals = mesh.normals.astype(np.float64)
    if atlas is not None:
        points = np.vstack([points, atlas[0]])
        normals = np.vstack([normals, atlas[1]])

    total_steps = count
    done = 0

    def step() -> None:
        nonlocal done
        done += 1
        if progress is not None:
            progress(done, total_steps)

    layers = _LAYERS
    while True:
        visible, weight, most = accumulate_visibility(
            mesh.positions,
            mesh.indices,
            points,
            normals,
            views,
            settings,
            size=resolution,
            layers=layers,
            step=step,
        )
        if most <= layers or layers >= _max_layers(resolution):
            break
        # some texel held more layers than the slots: bake again with room for them all
        layers = min(1 << (most - 1).bit_length(), _max_layers(resolution))
        total_steps += count
    accessibility = np.where(weight > 0, visible / np.maximum(weight, 1e-30), 1.0).astype(
        np.float32
    )
    n = mesh.vertex_count
    per_vertex = accessibility[:n]
    colors = np.ones((n, 4), np.float32)
    colors[:, :3] = per_vertex[:, None]
    image = None
    if atlas is not None:
        image = _fill_lightmap(accessibility[n:], atlas[2])
    return AOBake(
        mesh=mesh.replace(colors=colors, name=f"{mesh.name} (AO)"),
        accessibility=per_vertex.copy(),
        lightmap=image,
        directions=dirs,
        radius=radius,
        resolution=resolution,
    )


def _max_layers(resolution: int) -> int:
    """Most layer slots per texel that fit a 128 MiB storage buffer (llvmpipe's limit)."""
    return max(1, min(128, (1 << 27) // (4 * resolution * resolution)))


def _frame(d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors completing ``d`` to a right-handed orthonormal frame."""
    helper = np.array([1.0, 0.0, 0.0]) if abs(d[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    right = np.cross(helper, d)
    right /= np.linalg.norm(right)
    return right, np.cross(d, right)


def inside_points(mesh: Mesh, inward: float) -> np.ndarray:
    """Each vertex moved towards the centroid of its own triangles by ``inward`` (at most
    half-way), along its tangent plane, float64 (N, 3).

    The bake tests vertices there: one on a concave crease (the floor of a well) then sees
    the wall next to it as a separate layer instead of a surface through itself, which the
    biases would skip.
    """
    positions = mesh.positions.astype(np.float64)
    triangles = mesh.indices.astype(np.int64)
    centroids = positions[triangles].mean(axis=1)
    summed = np.zeros_like(positions)
    uses = np.zeros(len(positions))
    for corner in range(3):
        np.add.at(summed, triangles[:, corner], centroids)
        np.add.at(uses, triangles[:, corner], 1.0)
    target = np.where(uses[:, None] > 0, summed / np.maximum(uses, 1.0)[:, None], positions)
    shift = target - positions
    # only along the surface: around a smooth vertex the centroids' mean lies *below* it
    normals = mesh.normals.astype(np.float64)
    shift -= np.sum(shift * normals, axis=1, keepdims=True) * normals
    length = np.linalg.norm(shift, axis=1, keepdims=True)
    step = np.minimum(inward, 0.5 * length)
    return positions + np.where(length > 1e-30, shift / np.maximum(length, 1e-30) * step, 0.0)


def probe_points(mesh: Mesh, distance: float = 1e-3) -> np.ndarray:
    """Where to ask another method (a ray tracer) for the AO of the vertices: each vertex
    moved ``distance`` towards its own triangles (:func:`inside_points`) and ``distance``
    along its normal, float64 (N, 3).

    At a crease AO jumps (each face has its own limit, and a ray from the vertex starts on
    the neighbour face's plane); these points ask for the limit on the vertex's own side,
    which is what the bake estimates.
    """
    lifted = inside_points(mesh, distance) + mesh.normals.astype(np.float64) * distance
    return np.asarray(lifted, dtype=np.float64)


def _atlas(mesh: Mesh, size: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """World points and normals of the covered light-map texels, and their (row, col) mask.

    Raises :class:`InputError` for a mesh without UVs or with overlapping ones.
    """
    from shaderworks.gl.aobake import rasterise_uvs

    place = f"mesh {mesh.name!r}"
    uv = mesh.uvs.astype(np.float64)[mesh.indices.astype(np.int64)]
    area = 0.5 * np.abs(
        (uv[:, 1, 0] - uv[:, 0, 0]) * (uv[:, 2, 1] - uv[:, 0, 1])
        - (uv[:, 2, 0] - uv[:, 0, 0]) * (uv[:, 1, 1] - uv[:, 0, 1])
    )
    if area.sum() < 1e-10:
        raise InputError(
            "the mesh has no UVs (all texture coordinates are the same), so it has no light "
            "map layout",
            hint="unwrap it (non-overlapping UVs) in a modelling tool, or bake per vertex only "
            "(leave out --lightmap)",
            place=place,
        )
    pos, nrm = rasterise_uvs(mesh.positions, mesh.normals, mesh.uvs, mesh.indices, size)
    pos, nrm = pos[::-1], nrm[::-1]  # row 0 at the top (v = 1), as the image is written
    cover = np.rint(pos[..., 3]).astype(np.int64)
    covered = cover >= 1
    twice = int((cover >= 2).sum())
    if not covered.any():
        raise InputError(
            "no light-map texel centre lies inside a triangle: the UVs are outside [0, 1] or "
            "too small for this light-map size",
            hint="give UVs in [0, 1], or a larger --lightmap",
            place=place,
        )
    if twice > OVERLAP_TOLERANCE * covered.sum():
        share = twice / covered.sum()
        raise InputError(
            f"the mesh's UVs overlap: {twice} of {int(covered.sum())} light-map texels "
            f"({share:.1%}) are covered by more than one triangle",
            hint="a light map needs a UV layout where every surface point has its own texel "
            "(e.g. a lightmap UV set unwrapped without mirroring or tiling); or bake per "
            "vertex only (leave out --lightmap)",
            place=place,
        )
    count = cover[covered][:, None].astype(np.float64)
    points = pos[covered][:, :3] / count
    normals = nrm[covered][:, :3].astype(np.float64)
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    normals = np.where(length > 1e-12, normals / np.maximum(length, 1e-30), [0.0, 0.0, 1.0])
    return points, normals, covered


def _fill_lightmap(values: np.ndarray, covered: np.ndarray) -> np.ndarray:
    """The light map: baked values in covered texels, grown :data:`GUTTER` texels outwards
    (mean of the filled 4-neighbours), NaN beyond."""
    image = np.full(covered.shape, np.nan, np.float32)
    image[covered] = values
    for _ in range(GUTTER):
        filled = np.isfinite(image)
        padded = np.pad(np.where(filled, image, 0.0), 1)
        weight = np.pad(filled.astype(np.float32), 1)
        total = padded[:-2, 1:-1] + padded[2:, 1:-1] + padded[1:-1, :-2] + padded[1:-1, 2:]
        seen = weight[:-2, 1:-1] + weight[2:, 1:-1] + weight[1:-1, :-2] + weight[1:-1, 2:]
        grow = ~filled & (seen > 0)
        image[grow] = total[grow] / seen[grow]
    return image
