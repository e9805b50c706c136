"""Reference refraction through closed objects: Snell at every interface, exact Fresnel,
total internal reflection and internal bounces, then the environment (cube-map) lookup.

A ray enters an object where it meets a triangle's front (counter-clockwise) side and
leaves where it meets a back side, so the objects must be closed (watertight) and must
not overlap. Surfaces refract with the interpolated vertex normal by default, as a GL
pass shades with (``normals="geometric"``: the triangles' own). Hit points are solved in
float64 against the triangle the caster found, and each ray goes on from the exact hit
point, so a path's length is exact up to the mesh's own geometry. :class:`Sphere` is an
analytic sphere for checks: there the path inside is exactly 2 r cos(theta_t).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import InputError, MeshError, check_whole
from .cube import check_faces, sample_cube
from .scene import Scene, View, _unit_rows, as_objects, camera_rays

#: Rays stop after this many interfaces (enter, leave, re-enter, ...) beyond the bounces.
MAX_INTERFACES = 16


@dataclass(frozen=True)
class Sphere:
    """An analytic sphere (exact intersections and normals), for checks of the optics."""

    center: tuple[float, float, float] = (0.0, 0.0, 0.0)
    radius: float = 1.0

    def __post_init__(self) -> None:
        c = np.asarray(self.center, dtype=np.float64).reshape(-1)
        if c.shape != (3,) or not np.isfinite(c).all():
            raise InputError(f"the sphere's centre must be three numbers, got {self.center!r}")
        if not (float(self.radius) > 0 and math.isfinite(float(self.radius))):
            raise InputError(f"the sphere's radius must be positive, got {self.radius!r}")
        object.__setattr__(self, "center", tuple(float(v) for v in c))
        object.__setattr__(self, "radius", float(self.radius))


@dataclass(frozen=True, eq=False)
class RefractionResult:
    """Per ray (N, ...) or per pixel (H, W, ...) of a view.

    ``hit``: the ray entered an object. ``entry_point``, ``entry_normal`` (the shading
    normal there, facing the incoming ray), ``fresnel`` (exact unpolarised dielectric
    reflectance at the entry) and ``reflect_direction`` (the mirror direction there) are
    NaN where not hit. ``exit_point`` and ``exit_direction`` (unit, world) are where and
    how the ray finally leaves; NaN where it never leaves within the allowed internal
    reflections (or the interface limit), and for rays that miss: no exit point, the
    ray's own direction. ``tir``: total internal reflection was met. ``path_length``: the
    distance travelled inside (0 for misses). ``interfaces``: surfaces crossed or reflected
    at. ``color``, ``reflection``, ``combined`` (with an environment, from
    :func:`refraction`): the refracted ray's lookup (the camera ray's own for misses), the
    mirror lookup, and ``fresnel * reflection + (1 - fresnel) * color``.
    """

    exit_point: np.ndarray
    exit_direction: np.ndarray
    entry_point: np.ndarray
    entry_normal: np.ndarray
    fresnel: np.ndarray
    tir: np.ndarray
    path_length: np.ndarray
    hit: np.ndarray
    reflect_direction: np.ndarray
    interfaces: np.ndarray
    color: np.ndarray | None = None
    reflection: np.ndarray | None = None
    combined: np.ndarray | None = None


def fresnel_dielectric(cos_i: np.ndarray, n1: Any, n2: Any) -> np.ndarray:
    """Exact unpolarised reflectance (Rs + Rp) / 2 of light from index n1 into n2 at
    incidence cosine ``cos_i``; 1 under total internal reflection."""
    cos_i = np.clip(np.asarray(cos_i, dtype=np.float64), 0.0, 1.0)
    n1 = np.asarray(n1, dtype=np.float64)
    n2 = np.asarray(n2, dtype=np.float64)
    sin_t2 = (n1 / n2) ** 2 * (1.0 - cos_i**2)
    cos_t = np.sqrt(np.maximum(0.0, 1.0 - sin_t2))
    with np.errstate(invalid="ignore", divide="ignore"):
        rs = (n1 * cos_i - n2 * cos_t) / (n1 * cos_i + n2 * cos_t)
        rp = (n2 * cos_i - n1 * cos_t) / (n2 * cos_i + n1 * cos_t)
    r = 0.5 * (rs**2 + rp**2)
    return np.where(sin_t2 >= 1.0, 1.0, np.nan_to_num(r, nan=1.0))


def _refract(d: np.ndarray, n: np.ndarray, eta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Snell's law for unit d and unit n facing against d: (direction, tir mask)."""
    cos_i = -np.einsum("ij,ij->i", n, d)
    k = 1.0 - eta**2 * (1.0 - cos_i**2)
    tir = k < 0.0
    t = eta[:, None] * d + (eta * cos_i - np.sqrt(np.maximum(k, 0.0)))[:, None] * n
    return _unit_rows(t), tir


def _reflect(d: np.ndarray, n: np.ndarray) -> np.ndarray:
    return d - 2.0 * np.einsum("ij,ij->i", n, d)[:, None] * n


class _SphereSurface:
    """The tracing interface of :class:`Scene` for analytic spheres."""

    def __init__(self, spheres: list[Sphere]) -> None:
        self.centers = np.array([s.center for s in spheres], np.float64)
        self.radii = np.array([s.radius for s in spheres], np.float64)
        lo = (self.centers - self.radii[:, None]).min(axis=0)
        hi = (self.centers + self.radii[:, None]).max(axis=0)
        self.scale = float(np.linalg.norm(hi - lo))

    def trace(
        self, o: np.ndarray, d: np.ndarray, skip: float
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        best = np.full(len(o), np.inf)
        normal = np.full((len(o), 3), np.nan)
        for c, r in zip(self.centers, self.radii, strict=True):
            oc = o - c
            b = np.einsum("ij,ij->i", oc, d)
            disc = b**2 - (np.einsum("ij,ij->i", oc, oc) - r**2)
            root = np.sqrt(np.maximum(disc, 0.0))
            for t in (-b - root, -b + root):
                ok = (disc >= 0) & (t > skip) & (t < best)
                best = np.where(ok, t, best)
                p = o + d * t[:, None]
                normal = np.where(ok[:, None], (p - c) / r, normal)
        t = np.where(np.isfinite(best), best, np.nan)
        return t, normal, normal


class _MeshSurface:
    def __init__(self, scene: Scene) -> None:
        self.scene = scene
        self.scale = scene.scale

    def trace(
        self, o: np.ndarray, d: np.ndarray, skip: float
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        # find the triangle from a point a little along the ray (so the surface the ray
        # starts on is not found again), then solve t from the exact start point
        tri = self.scene.first_triangle_hit(o + d * skip, d)
        t, u, v = self.scene.solve(tri, o, d)
        for _ in range(3):  # at a grazing start the caster may find the start surface again
            again = (tri >= 0) & ~(t > skip)
            if not again.any():
                break
            start = o[again] + d[again] * (np.nan_to_num(t[again], nan=0.0) + 2 * skip)[:, None]
            tri[again] = self.scene.first_triangle_hit(start, d[again])
            t[again], u[again], v[again] = self.scene.solve(tri[again], o[again], d[again])
        return t, self.scene.interpolated_normals(tri, u, v), self.scene.geometric_normals(tri)


def _surface(objects: Any) -> _SphereSurface | _MeshSurface:
    if isinstance(objects, Sphere):
        return _SphereSurface([objects])
    if (
        isinstance(objects, list | tuple)
        and objects
        and all(isinstance(o, Sphere) for o in objects)
    ):
        return _SphereSurface(list(objects))
    scene = objects if isinstance(objects, Scene) else Scene(objects)
    check_closed(scene)
    return _MeshSurface(scene)


def check_closed(scene: Scene) -> None:
    """:class:`MeshError` naming the object when a mesh is not closed (watertight)."""
    import trimesh

    for number, obj in enumerate(scene.objects):
        welded, _ = obj.mesh.welded()
        tm = trimesh.Trimesh(
            vertices=welded.positions.astype(np.float64),
            faces=welded.indices.astype(np.int64),
            process=False,
            validate=False,
        )
        if not tm.is_watertight:
            raise MeshError(
                f"mesh {obj.mesh.name!r} (object {number}) is not closed: refraction needs a "
                "watertight mesh, whose inside is well defined",
                hint="close its holes (e.g. trimesh's fill_holes) or use a closed mesh such as "
                "sphere, torus or knot",
                place=f"mesh {obj.mesh.name!r}",
            )


def refract_rays(
    objects: Any,
    origins: Any,
    directions: Any,
    *,
    ior: float = 1.5,
    bounces: int = 0,
    follow: bool = True,
    normals: str = "interpolated",
) -> RefractionResult:
    """Trace rays (N, 3) from outside through closed objects (see :class:`RefractionResult`).

    ``objects``: a Mesh, SceneObjects, or :class:`Sphere` (s). ``ior``: the objects' index
    of refraction (outside is 1). ``bounces = k``: up to k internal reflections where
    total internal reflection keeps the ray inside; 0 = the lecture's entry and exit
    (slide 60), a ray meeting TIR then has no exit (NaN). ``follow``: a ray that leaves
    and meets an object again (a torus, a non-convex mesh) enters it again, as light does;
    False stops at the first exit, the two interfaces a screen-space pass models. A ray
    whose first surface is a back side starts inside an object (``hit`` stays False, it
    has no entry): its path inside counts from its origin.
    """
    if normals not in ("interpolated", "geometric"):
        raise InputError(f"normals must be 'interpolated' or 'geometric', got {normals!r}")
    try:
        eta_in = float(ior)
    except (TypeError, ValueError):
        raise InputError(f"ior must be a number, got {ior!r}") from None
    if not (eta_in > 0 and math.isfinite(eta_in)):
        raise InputError(
            f"ior must be a positive index of refraction, got {ior!r}", hint="glass: 1.5"
        )
    bounces = check_whole(bounces, "bounces", minimum=0)
    o = np.asarray(origins, dtype=np.float64).reshape(-1, 3)
    d0 = np.asarray(directions, dtype=np.float64).reshape(-1, 3)
    if o.shape != d0.shape:
        raise InputError(f"origins {o.shape} and directions {d0.shape} differ in shape")
    if not (np.isfinite(o).all() and np.isfinite(d0).all()):
        raise InputError("ray origins and directions must be finite")
    d0 = _unit_rows(d0)
    surface = _surface(objects)
    skip = 1e-6 * surface.scale
    n = len(o)
    nan3 = np.full((n, 3), np.nan)
    out_point, out_dir = nan3.copy(), d0.copy()
    entry_point, entry_normal, reflect_dir = nan3.copy(), nan3.copy(), nan3.copy()
    fresnel = np.full(n, np.nan)
    tir = np.zeros(n, bool)
    path = np.zeros(n)
    hit = np.zeros(n, bool)
    interfaces = np.zeros(n, np.int64)
    reflections = np.zeros(n, np.int64)
    inside = np.zeros(n, bool)
    pos, direction = o.copy(), d0.copy()
    active = np.arange(n)
    limit = MAX_INTERFACES + bounces
    while len(active):
        t, n_shade, n_geom = surface.trace(pos[active], direction[active], skip)
        d = direction[active]
        missed = ~np.isfinite(t)
        if missed.any():
            gone = active[missed]
            lost = gone[inside[gone]]  # left a leaky mesh without meeting its back side
            out_point[lost], out_dir[lost] = np.nan, np.nan
            active, t, n_shade, n_geom, d = (
                active[~missed],
                t[~missed],
                n_shade[~missed],
                n_geom[~missed],
                d[~missed],
            )
            if not len(active):
                break
        p = pos[active] + d * t[:, None]
        entering = np.einsum("ij,ij->i", n_geom, d) < 0
        facing = np.where(entering[:, None], n_geom, -n_geom)  # towards the incoming side
        shade = n_geom if normals == "geometric" else n_shade
        shade = np.where((np.einsum("ij,ij->i", shade, facing) < 0)[:, None], -shade, shade)
        # an interpolated normal turned away from the ray (grazing): use the triangle's
        shade = np.where((np.einsum("ij,ij->i", shade, d) >= 0)[:, None], facing, shade)
        # a ray whose first surface is a back side started inside: it travels in the medium
        was_inside = inside[active] | (~entering & (interfaces[active] == 0))
        path[active] += np.where(was_inside, t, 0.0)
        interfaces[active] += 1
        first = entering & ~hit[active]
        if first.any():
            k = active[first]
            hit[k] = True
            entry_point[k] = p[first]
            entry_normal[k] = shade[first]
            cos_i = -np.einsum("ij,ij->i", shade[first], d[first])
            fresnel[k] = fresnel_dielectric(cos_i, 1.0, eta_in)
            reflect_dir[k] = _reflect(d[first], shade[first])
        eta = np.where(entering, 1.0 / eta_in, eta_in)
        new_dir, total = _refract(d, shade, eta)
        mirrored = _reflect(d, shade)
        bounce = total & (reflections[active] < bounces)
        stuck = total & ~bounce
        tir[active[total]] = True
        reflections[active[bounce]] += 1
        new_dir = np.where(bounce[:, None], _unit_rows(mirrored), new_dir)
        # TIR with no bounce left: the ray never leaves
        stop = stuck.copy()
        out_point[active[stuck]], out_dir[active[stuck]] = np.nan, np.nan
        leaving = ~entering & ~total
        k = active[leaving]
        out_point[k], out_dir[k] = p[leaving], new_dir[leaving]
        inside[active] = np.where(total, was_inside, entering)
        if not follow:
            stop |= leaving
        over = interfaces[active] >= limit
        if over.any():  # still inside at the limit: no exit
            still = over & ~stop & inside[active]
            out_point[active[still]], out_dir[active[still]] = np.nan, np.nan
            stop |= over
        pos[active] = p
        direction[active] = new_dir
        active = active[~stop]
    return RefractionResult(
        exit_point=out_point,
        exit_direction=out_dir,
        entry_point=entry_point,
        entry_normal=entry_normal,
        fresnel=fresnel,
        tir=tir,
        path_length=path,
        hit=hit,
        reflect_direction=reflect_dir,
        interfaces=interfaces,
    )


def refraction(
    view: View,
    *,
    ior: float = 1.5,
    bounces: int = 0,
    environment: Any = None,
    follow: bool = True,
    normals: str = "interpolated",
    filter: str = "linear",
) -> RefractionResult:
    """:func:`refract_rays` for the view's camera rays, fields shaped (H, W, ...).

    With ``environment`` (six cube faces (6, S, S, C), GL order, as shaderworks loads a
    samplerCube) also ``color``, ``reflection`` and ``combined`` (H, W, C) looked up with
    :func:`sample_cube` (``filter``); NaN where a ray never leaves.
    """
    faces = None if environment is None else check_faces(environment)
    origins, directions = camera_rays(view.camera, view.size)
    width, height = view.size
    result = refract_rays(
        as_objects(view.objects),
        origins.reshape(-1, 3),
        directions.reshape(-1, 3),
        ior=ior,
        bounces=bounces,
        follow=follow,
        normals=normals,
    )
    fields: dict[str, Any] = {}
    for name in RefractionResult.__dataclass_fields__:
        value = getattr(result, name)
        if value is not None:
            fields[name] = value.reshape(height, width, *value.shape[1:])
    if faces is not None:
        color = sample_cube(faces, fields["exit_direction"], filter=filter)
        reflection = sample_cube(faces, fields["reflect_direction"], filter=filter)
        f = fields["fresnel"][..., None]
        fields["color"] = color
        fields["reflection"] = reflection
        fields["combined"] = np.where(
            fields["hit"][..., None], f * reflection + (1.0 - f) * color, color
        )
    return RefractionResult(**fields)
