"""The scene the reference sees, its ray caster, camera rays and primary hits.

The reference traces the same triangles the GL passes draw: each :class:`SceneObject` is
a :class:`~shaderworks.scene.mesh.Mesh` and the model-to-world matrix its pass gets, and a
:class:`View` adds the camera and the viewport size. Rays are cast in NumPy batches through
trimesh's ray module (Embree's BVH through ``embreex`` when installed, trimesh's own caster,
which needs ``rtree``, with a one-time warning otherwise); the caster only says *which*
triangle a ray meets first, and the hit itself (distance, barycentrics, position) is
recomputed here in float64 against that triangle, so positions do not carry Embree's
float32 rounding.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import InputError
from ..scene.camera import Camera
from ..scene.mesh import Mesh

#: Rays start this fraction of the scene scale off a surface, so they do not hit it again.
EPSILON_FRACTION = 1e-4

_warned_no_embree = False


def _identity() -> np.ndarray:
    return np.eye(4, dtype=np.float64)


@dataclass(frozen=True, eq=False)
class SceneObject:
    """One mesh placed in the world by ``model`` (model-to-world, column vectors, 4x4)."""

    mesh: Mesh
    model: np.ndarray = field(default_factory=_identity)

    def __post_init__(self) -> None:
        if not isinstance(self.mesh, Mesh):
            raise InputError(
                f"a SceneObject needs a shaderworks Mesh, got {type(self.mesh).__name__}",
                hint="load one with shaderworks.load_mesh('torus') or a mesh file",
            )
        m = np.asarray(self.model, dtype=np.float64)
        if m.shape != (4, 4) or not np.isfinite(m).all():
            raise InputError(
                f"the model matrix must be a finite 4x4 matrix, got shape {m.shape}",
                hint="pass e.g. shaderworks.scene.transform(translate=(0, 1, 0))",
            )
        if abs(np.linalg.det(m[:3, :3])) < 1e-300:
            raise InputError("the model matrix is singular (zero scale?)", hint="scale by > 0")
        m = m.copy()
        m.flags.writeable = False
        object.__setattr__(self, "model", m)

    def world_positions(self) -> np.ndarray:
        """Vertex positions in world space, float64 (N, 3)."""
        m = self.model
        return self.mesh.positions.astype(np.float64) @ m[:3, :3].T + m[:3, 3]

    def world_normals(self) -> np.ndarray:
        """Vertex normals in world space (the normal matrix, as GL shaders use), unit (N, 3)."""
        normal_m = np.linalg.inv(self.model[:3, :3]).T
        n = self.mesh.normals.astype(np.float64) @ normal_m.T
        return _unit_rows(n)

    def world_triangles(self) -> np.ndarray:
        """Triangle indices with the winding kept counter-clockwise from outside in world
        space (reversed under a mirroring model matrix), int64 (M, 3)."""
        tri = self.mesh.indices.astype(np.int64)
        if np.linalg.det(self.model[:3, :3]) < 0:
            tri = tri[:, ::-1]
        return tri


@dataclass(frozen=True, eq=False)
class View:
    """What one picture sees: the objects, the camera and the size ``(width, height)``."""

    objects: tuple[SceneObject, ...]
    camera: Camera
    size: tuple[int, int]

    def __post_init__(self) -> None:
        object.__setattr__(self, "objects", as_objects(self.objects))
        object.__setattr__(self, "size", _check_size(self.size))
        if not isinstance(self.camera, Camera):
            raise InputError(
                f"a View needs a shaderworks Camera, got {type(self.camera).__name__}",
                hint="e.g. shaderworks.Camera(eye=(0, 1, 3))",
            )


@dataclass(frozen=True, eq=False)
class Hits:
    """Primary hits per pixel, arrays of shape (H, W[, 3]); row 0 is the top of the image.

    Where ``covered`` is False the float fields hold NaN, ``object`` and ``triangle`` -1.
    ``normal`` is the interpolated vertex normal in world space, unit length and not
    flipped towards the camera (what a GL pass's interpolated normal holds);
    ``geometric_normal`` the triangle's own (from its counter-clockwise winding).
    ``depth`` is GL window depth in [0, 1] (a depth texture's value), ``distance`` the ray
    parameter from the ray origin on the near plane, ``view_position`` camera space.
    """

    position: np.ndarray
    normal: np.ndarray
    geometric_normal: np.ndarray
    view_position: np.ndarray
    depth: np.ndarray
    distance: np.ndarray
    covered: np.ndarray
    object: np.ndarray
    triangle: np.ndarray


def as_objects(objects: Any) -> tuple[SceneObject, ...]:
    """A Mesh, a SceneObject or a sequence of them as a tuple of SceneObjects."""
    if isinstance(objects, Mesh | SceneObject):
        objects = [objects]
    try:
        items = list(objects)
    except TypeError:
        raise InputError(
            f"expected a Mesh, a SceneObject or a sequence of them, got {type(objects).__name__}"
        ) from None
    result = tuple(o if isinstance(o, SceneObject) else SceneObject(o) for o in items)
    if not result:
        raise InputError("the scene has no objects", hint="give at least one mesh")
    if not any(o.mesh.triangle_count for o in result):
        raise InputError("the scene's meshes have no triangles", hint="give a triangle mesh")
    return result


def _check_size(size: Any) -> tuple[int, int]:
    try:
        width, height = (int(v) for v in size)
        exact = all(float(v) == int(v) for v in size)
    except (TypeError, ValueError):
        raise InputError(f"size must be (width, height), got {size!r}") from None
    if not exact or width < 1 or height < 1:
        raise InputError(f"size must be two positive whole numbers, got {size!r}")
    return width, height


def _unit_rows(v: np.ndarray) -> np.ndarray:
    norm = np.linalg.norm(v, axis=-1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(norm > 0, v / np.where(norm > 0, norm, 1.0), 0.0)


class Scene:
    """All objects' triangles in world space, one caster over them (float64 geometry)."""

    def __init__(self, objects: Any) -> None:
        self.objects = as_objects(objects)
        positions, normals, triangles, owners = [], [], [], []
        base = 0
        for number, obj in enumerate(self.objects):
            positions.append(obj.world_positions())
            normals.append(obj.world_normals())
            tri = obj.world_triangles()
            triangles.append(tri + base)
            owners.append(np.full(len(tri), number, np.int64))
            base += obj.mesh.vertex_count
        self.positions = np.concatenate(positions)
        self.normals = np.concatenate(normals)
        self.triangles = np.concatenate(triangles)
        self.owner = np.concatenate(owners)  # triangle -> object number
        self.first_triangle = np.cumsum([0] + [len(t) for t in triangles[:-1]])
        corners = self.positions[self.triangles]
        self.edge1 = corners[:, 1] - corners[:, 0]
        self.edge2 = corners[:, 2] - corners[:, 0]
        self.face_normals = _unit_rows(np.cross(self.edge1, self.edge2))
        lo, hi = self.positions.min(axis=0), self.positions.max(axis=0)
        #: the scene scale: the world bounding box's diagonal
        self.scale = max(float(np.linalg.norm(hi - lo)), 1e-12)
        self.epsilon = EPSILON_FRACTION * self.scale
        self._caster: Any = None

    # -- casting ---------------------------------------------------------------------------

    @property
    def caster(self) -> Any:
        if self._caster is None:
            self._caster = _make_caster(self.positions, self.triangles)
        return self._caster

    def first_triangle_hit(self, origins: np.ndarray, directions: np.ndarray) -> np.ndarray:
        """Index of the first triangle each ray meets (-1: none), int64 (N,)."""
        if not len(origins):
            return np.zeros(0, np.int64)
        tri = self.caster.intersects_first(
            np.ascontiguousarray(origins, np.float64), np.ascontiguousarray(directions, np.float64)
        )
        return np.asarray(tri, np.int64)

    def intersect(
        self, origins: np.ndarray, directions: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """First hits of rays ``origin + t * direction`` (t > 0).

        Returns ``(triangle (N,) int64 -1 none, t (N,), u (N,), v (N,))`` with t, u, v in
        float64 recomputed against the triangle (barycentrics: point = (1-u-v) p0 + u p1
        + v p2); NaN where no hit.
        """
        tri = self.first_triangle_hit(origins, directions)
        t, u, v = self.solve(tri, origins, directions)
        return tri, t, u, v

    def solve(
        self, tri: np.ndarray, origins: np.ndarray, directions: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(t, u, v) of rays against given triangles (Moeller-Trumbore, float64); NaN for -1."""
        n = len(tri)
        t = np.full(n, np.nan)
        u = np.full(n, np.nan)
        v = np.full(n, np.nan)
        hit = tri >= 0
        if not hit.any():
            return t, u, v
        k = tri[hit]
        o = origins[hit].astype(np.float64)
        d = directions[hit].astype(np.float64)
        e1, e2 = self.edge1[k], self.edge2[k]
        p0 = self.positions[self.triangles[k, 0]]
        pvec = np.cross(d, e2)
        det = np.einsum("ij,ij->i", e1, pvec)
        with np.errstate(divide="ignore", invalid="ignore"):
            inv = 1.0 / det
            s = o - p0
            uu = np.einsum("ij,ij->i", s, pvec) * inv
            q = np.cross(s, e1)
            vv = np.einsum("ij,ij->i", d, q) * inv
            tt = np.einsum("ij,ij->i", e2, q) * inv
        t[hit], u[hit], v[hit] = tt, uu, vv
        return t, u, v

    def interpolated_normals(self, tri: np.ndarray, u: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Barycentric blend of the vertex normals, renormalised (NaN rows for -1)."""
        out = np.full((len(tri), 3), np.nan)
        hit = tri >= 0
        corners = self.triangles[tri[hit]]
        n = self.normals
        w = 1.0 - u[hit] - v[hit]
        blend = (
            n[corners[:, 0]] * w[:, None]
            + n[corners[:, 1]] * u[hit, None]
            + n[corners[:, 2]] * v[hit, None]
        )
        out[hit] = _unit_rows(blend)
        return out

    def geometric_normals(self, tri: np.ndarray) -> np.ndarray:
        out = np.full((len(tri), 3), np.nan)
        hit = tri >= 0
        out[hit] = self.face_normals[tri[hit]]
        return out


def _make_caster(positions: np.ndarray, triangles: np.ndarray) -> Any:
    """trimesh's Embree caster over the triangles, or its own one with a warning."""
    global _warned_no_embree
    import trimesh

    mesh = trimesh.Trimesh(vertices=positions, faces=triangles, process=False, validate=False)
    try:
        from trimesh.ray.ray_pyembree import RayMeshIntersector

        return RayMeshIntersector(mesh)
    except ImportError:
        import importlib.util

        if importlib.util.find_spec("rtree") is None:  # trimesh's own caster's triangle tree
            raise InputError(
                "the reference cannot cast rays: neither embreex nor rtree is installed",
                hint="pip install 'shaderworks[reference]' (embreex, Embree's BVH); or rtree "
                "for trimesh's own, slower caster",
            ) from None
        if not _warned_no_embree:
            _warned_no_embree = True
            warnings.warn(
                "embreex is not installed: the reference casts rays with trimesh's own "
                "caster, which is far slower (pip install 'shaderworks[reference]')",
                RuntimeWarning,
                stacklevel=3,
            )
        from trimesh.ray.ray_triangle import RayMeshIntersector as Slow

        return Slow(mesh)


# -- camera rays and primary hits -------------------------------------------------------------


def camera_rays(camera: Camera, size: Sequence[int]) -> tuple[np.ndarray, np.ndarray]:
    """World-space ray origins and unit directions, each (H, W, 3) float64.

    One ray per pixel centre through the camera's projection for ``width / height``
    (the matrices the GL pass gets), row 0 the top of the image as in ``sw.render``'s
    read-backs. Origins lie on the near plane, where GL clips, so geometry nearer than
    ``near`` is not seen either.
    """
    width, height = _check_size(size)
    view = camera.view_matrix().astype(np.float64)
    proj = camera.projection_matrix(width / height).astype(np.float64)
    inverse = np.linalg.inv(proj @ view)
    x = (np.arange(width) + 0.5) / width * 2.0 - 1.0
    y = 1.0 - (np.arange(height) + 0.5) / height * 2.0  # row 0 = top = ndc y near +1
    nx, ny = np.meshgrid(x, y)
    ones = np.ones_like(nx)

    def unproject(z: float) -> np.ndarray:
        clip = np.stack([nx, ny, ones * z, ones], axis=-1) @ inverse.T
        return clip[..., :3] / clip[..., 3:4]

    near, far = unproject(-1.0), unproject(1.0)
    return near, _unit_rows(far - near)


def window_depth(camera: Camera, size: Sequence[int], view_position: np.ndarray) -> np.ndarray:
    """GL window depth (glDepthRange 0..1) of camera-space points (..., 3)."""
    width, height = _check_size(size)
    proj = camera.projection_matrix(width / height).astype(np.float64)
    z = view_position[..., 2]
    clip_z = proj[2, 2] * z + proj[2, 3]
    clip_w = proj[3, 2] * z + proj[3, 3]
    with np.errstate(invalid="ignore", divide="ignore"):
        return clip_z / clip_w * 0.5 + 0.5


def primary_hits(view: View, *, scene: Scene | None = None) -> Hits:
    """What each pixel of ``view`` sees first (see :class:`Hits`); ``scene`` reuses a caster."""
    scene = scene if scene is not None else Scene(view.objects)
    width, height = view.size
    origins, directions = camera_rays(view.camera, view.size)
    o = origins.reshape(-1, 3)
    d = directions.reshape(-1, 3)
    tri, t, u, v = scene.intersect(o, d)
    position = o + d * t[:, None]
    camera_view = view.camera.view_matrix().astype(np.float64)
    view_position = position @ camera_view[:3, :3].T + camera_view[:3, 3]
    depth = window_depth(view.camera, view.size, view_position)
    covered = (tri >= 0) & (depth <= 1.0)  # GL clips at the far plane too
    tri = np.where(covered, tri, -1)
    nan3 = np.where(covered[:, None], 0.0, np.nan)

    def img(a: np.ndarray) -> np.ndarray:
        return a.reshape(height, width, *a.shape[1:])

    obj = np.where(covered, scene.owner[np.maximum(tri, 0)], -1)
    local_tri = np.where(covered, tri - scene.first_triangle[np.maximum(obj, 0)], -1)
    return Hits(
        position=img(position + nan3),
        normal=img(scene.interpolated_normals(tri, u, v)),
        geometric_normal=img(scene.geometric_normals(tri)),
        view_position=img(view_position + nan3),
        depth=img(np.where(covered, depth, np.nan)),
        distance=img(np.where(covered, t, np.nan)),
        covered=img(covered),
        object=img(obj),
        triangle=img(local_tri),
    )


def scene_scale(objects: Any) -> float:
    """The world bounding box's diagonal of the objects (the length eps is measured in)."""
    positions = np.concatenate([o.world_positions() for o in as_objects(objects)])
    return max(float(np.linalg.norm(positions.max(axis=0) - positions.min(axis=0))), 1e-12)


def check_radius(radius: float, what: str = "radius") -> float:
    """A finite positive feeler length, or :class:`InputError` naming the value."""
    try:
        value = float(radius)
    except (TypeError, ValueError):
        raise InputError(f"{what} must be a number, got {radius!r}") from None
    if not (value > 0.0 and math.isfinite(value)):
        raise InputError(
            f"{what} must be a positive finite distance, got {radius!r}",
            hint="the feeler length R in world units, e.g. 0.5",
        )
    return value
