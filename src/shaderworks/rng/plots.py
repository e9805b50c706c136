"""Pictures of randomness: the lecture's spectral test by eye.

* :func:`pairs_figure`: matplotlib scatter of (x_i, x_{i+1}) with a zoom into a small
  sub-square. For the large LCGs the zoom shows every point of the full period that falls
  in the sub-square, so MINSTD's lines (1/nu_2 = 6e-5 apart) appear.
* :func:`render_cloud`: the triples (x_i, x_{i+1}, x_{i+2}) as a point cloud rendered
  through our own pipeline (the GL layer's programs and draws, ``"points"``).
* :func:`edge_on_camera`: the camera that looks along the planes of a dual vector (9, -6, 1
  for RANDU), so the planes are seen edge-on as parallel lines.
* :func:`turntable_gif`: the cloud spinning about an axis perpendicular to the plane
  normal, so the planes flash into view twice a turn.
* :func:`hash_tiles`: a shader hash as a texture at growing cell coordinates (the sin hash
  breaks down into stripes at 10^5).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from shaderworks.rng.generators import LCG, RANDU, CounterHash, Generator, SinHash

if TYPE_CHECKING:
    from shaderworks.scene.camera import Camera
    from shaderworks.scene.mesh import Mesh

CENTER = (0.5, 0.5, 0.5)

POINT_VERTEX = """#version 330 core
uniform mat4 ModelToWorldMatrix;
uniform mat4 CameraMatrix;
uniform mat4 ProjectionMatrix;
uniform float PointSize;
layout(location = 0) in vec3 vPosition;
layout(location = 4) in vec4 vColor;
out vec4 color;
void main()
{
    gl_Position = ProjectionMatrix * CameraMatrix * ModelToWorldMatrix * vec4(vPosition, 1.0);
    gl_PointSize = PointSize;
    color = vColor;
}
"""

POINT_FRAGMENT = """#version 330 core
in vec4 color;
out vec4 fragColor;
void main()
{
    // round points: drop the corners of the point sprite
    vec2 d = gl_PointCoord - vec2(0.5);
    if (dot(d, d) > 0.25) discard;
    fragColor = color;
}
"""

BACKGROUND = (0.06, 0.06, 0.08, 1.0)


# -- data -----------------------------------------------------------------------------


def pairs(generator: Generator, n: int) -> np.ndarray:
    """(n, 2) overlapping pairs (x_i, x_{i+1}) from ``n + 1`` fresh floats."""
    u = generator.floats(n + 1)
    return np.stack([u[:-1], u[1:]], axis=1)


def triples(generator: Generator, n: int) -> np.ndarray:
    """(n, 3) overlapping triples (x_i, x_{i+1}, x_{i+2}) from ``n + 2`` fresh floats."""
    u = generator.floats(n + 2)
    return np.stack([u[:-2], u[1:-1], u[2:]], axis=1)


def has_lattice(generator: Generator) -> bool:
    """Whether :func:`lattice_window` can enumerate the generator's full period."""
    return isinstance(generator, LCG) and generator.shift == 0


def lattice_window(
    generator: Generator, x0: float, y0: float, width: float, limit: int = 1 << 23
) -> np.ndarray:
    """All pairs (x, f(x)) / R of the generator's full period inside a square window.

    ``R`` is ``out_range`` (floats = state / R). For a prime modulus the period is every
    state 1..m-1; RANDU's (odd seed s) is the odd states congruent to s or 3s mod 8 (the
    powers of 65539 are 1 and 3 mod 8). At most ``limit`` states are enumerated.
    """
    if not has_lattice(generator):
        raise ValueError(f"{generator.name} has no enumerable lattice")
    assert isinstance(generator, LCG)
    scale = generator.out_range
    lo = max(1, math.ceil(x0 * scale))
    hi = min(generator.m - 1, math.floor((x0 + width) * scale), lo + limit)
    states = np.arange(lo, hi + 1, dtype=np.uint64)
    if isinstance(generator, RANDU):
        s = generator.state % 8
        states = states[np.isin(states % np.uint64(8), [s, (3 * s) % 8])]
    nxt = (states * np.uint64(generator.a) + np.uint64(generator.c)) % np.uint64(generator.m)
    x = states.astype(np.float64) / scale
    y = nxt.astype(np.float64) / scale
    keep = (y >= y0) & (y < y0 + width)
    return np.stack([x[keep], y[keep]], axis=1)


# -- matplotlib -----------------------------------------------------------------------


def pairs_figure(
    generator: Generator,
    path: str | Path,
    *,
    n: int = 20000,
    zoom_points: int = 3000,
    zoom_at: tuple[float, float] = (0.3, 0.3),
    stream: int = 1 << 22,
) -> Path:
    """Scatter (x_i, x_{i+1}) of ``n`` pairs and a zoom into a sub-square; writes a PNG.

    The zoom square (lower-left corner ``zoom_at``) is sized to hold about
    ``zoom_points`` points: from the full period for the large LCGs (see
    :func:`lattice_window`), else from the next ``stream`` pairs of the stream.
    """
    import matplotlib

    matplotlib.use("Agg")  # headless: set inside the function, not at import
    import matplotlib.pyplot as plt

    from shaderworks.io.writers import atomic_path

    path = Path(path)
    full = pairs(generator, n)
    x0, y0 = zoom_at
    if has_lattice(generator):
        assert isinstance(generator, LCG)
        density = 0.25 if isinstance(generator, RANDU) else 1.0
        width = min(0.5, math.sqrt(zoom_points / (generator.out_range * density)))
        zoomed = lattice_window(generator, x0, y0, width)
        source = "all points of the period"
    else:
        width = min(0.5, math.sqrt(zoom_points / stream))
        more = pairs(generator, stream)
        inside = (
            (more[:, 0] >= x0)
            & (more[:, 0] < x0 + width)
            & (more[:, 1] >= y0)
            & (more[:, 1] < y0 + width)
        )
        zoomed = more[inside]
        source = f"{stream} pairs"
    fig, (left, right) = plt.subplots(1, 2, figsize=(9.6, 4.8), dpi=100)
    left.scatter(full[:, 0], full[:, 1], s=0.3, c="#1f3a93", marker=".", linewidths=0)
    left.set(xlim=(0, 1), ylim=(0, 1), aspect="equal", xlabel="$x_i$", ylabel="$x_{i+1}$")
    left.set_title(f"{generator.name}: {n} pairs", fontsize=10)
    left.add_patch(
        plt.Rectangle((x0, y0), width, width, fill=False, edgecolor="#d62728", linewidth=1.2)
    )
    if width < 0.02:  # too small to see: ring it
        centre = (x0 + width / 2, y0 + width / 2)
        left.add_patch(plt.Circle(centre, 0.03, fill=False, edgecolor="#d62728", linewidth=1.2))
    right.scatter(zoomed[:, 0], zoomed[:, 1], s=2.0, c="#1f3a93", marker=".", linewidths=0)
    right.set(xlim=(x0, x0 + width), ylim=(y0, y0 + width), aspect="equal")
    right.set_title(f"zoom: side {width:.2g} ({len(zoomed)} points, {source})", fontsize=10)
    right.tick_params(labelsize=7)
    for spine in right.spines.values():
        spine.set_edgecolor("#d62728")
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format="png")
    plt.close(fig)
    return path


# -- point clouds through the pipeline ---------------------------------------------------


def _cube_edges(per_edge: int = 160) -> np.ndarray:
    """Points along the 12 edges of the unit cube (a wireframe made of points)."""
    t = np.linspace(0.0, 1.0, per_edge)
    edges = []
    for axis in range(3):
        for a in (0.0, 1.0):
            for b in (0.0, 1.0):
                p = np.zeros((per_edge, 3))
                p[:, axis] = t
                others = [i for i in range(3) if i != axis]
                p[:, others[0]], p[:, others[1]] = a, b
                edges.append(p)
    return np.concatenate(edges)


def cloud_mesh(points: np.ndarray, *, edges: bool = True):  # noqa: ANN201
    """A points-only :class:`~shaderworks.scene.mesh.Mesh` (no triangles) with colours.

    Each point is coloured by its position (x, y, z -> a blend of red, green, blue), so
    depth reads in a still image; the cube's edges are grey.
    """
    from shaderworks.scene.mesh import Mesh

    pts = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    colors = np.ones((len(pts), 4))
    colors[:, :3] = 0.25 + 0.75 * pts
    if edges:
        frame = _cube_edges()
        pts = np.concatenate([pts, frame])
        grey = np.tile([0.55, 0.55, 0.6, 1.0], (len(frame), 1))
        colors = np.concatenate([colors, grey])
    return Mesh.from_arrays(pts, np.zeros((0, 3), np.uint32), colors=colors, name="cloud")


def view_camera(direction: ArrayLike, up: ArrayLike = (0.0, 1.0, 0.0), fov: float = 1.2) -> Camera:
    """A camera looking at the cube's centre from ``direction``, nearly orthographic.

    A tiny field of view from far away: under a wide perspective, planes that do not pass
    through the eye would be seen slightly from the side and smear into bands.
    """
    from shaderworks.scene.camera import Camera

    d = np.asarray(direction, dtype=np.float64)
    d /= np.linalg.norm(d)
    distance = 0.93 / math.sin(math.radians(fov) / 2)
    eye = np.asarray(CENTER) + d * distance
    return Camera(
        eye=tuple(eye),
        target=CENTER,
        up=tuple(np.asarray(up, dtype=np.float64)),  # Camera checks for three finite numbers
        fov_y=fov,
        near=distance - 1.5,
        far=distance + 1.5,
    )


def _perpendicular(normal: np.ndarray) -> np.ndarray:
    """A unit vector perpendicular to ``normal`` (crossed with the least aligned axis)."""
    axis = np.zeros(3)
    axis[int(np.argmin(np.abs(normal)))] = 1.0
    p = np.cross(normal, axis)
    return p / np.linalg.norm(p)


def edge_on_camera(normal: ArrayLike) -> Camera:
    """The camera looking along the planes with this normal, the normal pointing up.

    Looking *along the normal* would show the planes face-on, stacked and invisible;
    looking along a direction inside them shows each plane as a line: RANDU's normal
    (9, -6, 1) gives 15 horizontal lines.
    """
    n = np.asarray(normal, dtype=np.float64)
    n /= np.linalg.norm(n)
    return view_camera(_perpendicular(n), up=tuple(n))


OBLIQUE = (1.0, 0.75, 1.6)


class _CloudPass:
    """A point cloud drawn through the GL layer: one program and one target, many frames.

    This layer sits beside ``noise/`` under the API: it compiles and draws with
    ``shaderworks.gl`` directly, never through ``shaderworks.api``.
    """

    def __init__(
        self, mesh: Mesh, size: tuple[int, int], point_size: float, color_format: str = "rgba32f"
    ) -> None:
        from shaderworks.gl.draw import PassState
        from shaderworks.gl.program import build_program, request_from
        from shaderworks.gl.targets import RenderTarget
        from shaderworks.glsl.source import ShaderSource

        request = request_from(
            vertex=ShaderSource(text=POINT_VERTEX, name="<point cloud vertex>"),
            fragment=ShaderSource(text=POINT_FRAGMENT, name="<point cloud fragment>"),
            input_primitive="points",
        )
        self.program = build_program(request)
        self.mesh = mesh
        self.size = size
        self.uniforms = {"PointSize": float(point_size)}
        self.state = PassState(clear=BACKGROUND)
        self.target = RenderTarget(size, (("color", color_format),), depth=True, name="cloud")

    def draw(self, camera: Camera) -> None:
        from shaderworks.gl.draw import draw
        from shaderworks.scene.frame import FrameMatrices, FrameState

        matrices = FrameMatrices(FrameState(size=self.size, camera=camera))
        draw(
            self.program,
            self.mesh,
            "points",
            self.target,
            self.state,
            matrices=matrices,
            uniforms=self.uniforms,
            place="uniforms",
        )

    def release(self) -> None:
        self.target.release()


def render_cloud(
    points: np.ndarray,
    camera=None,  # noqa: ANN001
    *,
    size: tuple[int, int] = (512, 512),
    point_size: float = 2.0,
    edges: bool = True,
) -> np.ndarray:
    """Render (N, 3) points in the unit cube; float32 (H, W, 4). Default: an oblique view."""
    from shaderworks.image import as_image

    cloud = _CloudPass(cloud_mesh(points, edges=edges), size, point_size)
    try:
        cloud.draw(camera or view_camera(OBLIQUE))
        return as_image(cloud.target.read())
    finally:
        cloud.release()


def turntable_gif(
    points: np.ndarray,
    path: str | Path,
    *,
    normal: Sequence[float] | None = None,
    frames: int = 48,
    fps: float = 12,
    size: tuple[int, int] = (320, 320),
    point_size: float = 1.5,
) -> Path:
    """An animated GIF of the cloud turning once about an axis.

    With a plane ``normal`` the axis is perpendicular to it and the turn starts looking
    along the normal, so the planes appear edge-on at a quarter and three quarters of the
    turn. Without one the cloud turns about the y axis. Renders reuse one program.
    """
    from shaderworks.io.writers import FrameWriter

    if normal is not None:
        n = np.asarray(normal, dtype=np.float64)
        n /= np.linalg.norm(n)
        axis = _perpendicular(n)
        start = view_camera(n, up=tuple(axis))
    else:
        axis = np.array([0.0, 1.0, 0.0])
        start = view_camera(OBLIQUE)
    # an 8-bit target: the GIF is 8-bit anyway, and it reads back faster
    cloud = _CloudPass(cloud_mesh(points), size, point_size, color_format="rgba8")
    try:
        with FrameWriter(path, fps=fps, count=frames) as out:
            for i in range(frames):
                cloud.draw(start.orbit(360.0 * i / frames, axis=tuple(axis)))
                out.append(cloud.target.read_uint8().astype(np.float32) / 255.0)
    finally:
        cloud.release()
    return Path(path)


# -- hashes as textures -----------------------------------------------------------------

HASH_ORIGINS = (0.0, 1e4, 1e5, 1e6)


def hash_expression(generator: Generator) -> tuple[str, list[str]]:
    """The GLSL expression (of the grid point ``p``) that shades a hash as grey values.

    The cell (x, y) is hashed as ``(x, y, 0, ...)`` (seeded like the noise functions) and
    the first component shown; the 1D ``pcg`` hashes ``x + pcg(y)``.
    """
    if isinstance(generator, SinHash):
        return "sin_hash(p)", ["hash/sin_hash.glsl"]
    if isinstance(generator, CounterHash):
        from shaderworks.rng.generators import _GLSL_NAMES, _IVEC

        dims = generator.spec.dims
        seed = f"{generator.seed % 2**32}u"
        if dims == 1:
            # a 1D hash covers 2D cells by nesting, pcg(x + pcg(y)) (Jarzynski & Olano 2020)
            call = f"pcg(hash_cell(int(p.x), {seed}) + pcg(uint(int(p.y))))"
        else:
            args = ", ".join(["int(p.x)", "int(p.y)", "0", "0"][:dims])
            call = f"{_GLSL_NAMES[generator.kind]}(hash_cell({_IVEC[dims]}({args}), {seed})).x"
        includes = [generator.spec.include, "hash/cell.glsl", "hash/to_float.glsl"]
        return f"hash_to_float({call})", includes
    raise ValueError(f"{generator.name} is not a shader hash")


def hash_tiles(
    generator: Generator, origins: Sequence[float] = HASH_ORIGINS, tile: int = 192
) -> np.ndarray:
    """The hash over integer cells (x, y) near each origin (o, o), tiles side by side.

    Evaluated in GLSL through the pipeline (``gl_backend.evaluate_grid``); float32
    (tile, tile * len(origins), 4) grey image with a 4-pixel gap between tiles.
    """
    from shaderworks.noise import gl_backend

    expression, includes = hash_expression(generator)
    gap = 4
    out = np.ones((tile, len(origins) * (tile + gap) - gap, 4), dtype=np.float32)
    for i, origin in enumerate(origins):
        grey = gl_backend.evaluate_grid(
            expression, (tile, tile), origin=(origin, origin), includes=includes
        )
        x = i * (tile + gap)
        out[:, x : x + tile, :3] = np.clip(grey, 0.0, 1.0)[::-1, :, None]
    return out
