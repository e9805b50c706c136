"""Built-in meshes, generated procedurally and deterministically (no files, no randomness).

Every shape has outward unit normals, UVs and counter-clockwise winding seen from outside.
Axes: y is up; surfaces of revolution turn about +y with the UV seam at the back (-z).

* ``plane`` (subdivisions): the square [-1, 1]² in the xy-plane at z = 0, normal +z;
* ``quad``: ``plane`` with one quad, two triangles: a fullscreen quad in clip space;
* ``cube`` (size): side ``size`` (2) centred at the origin, 24 vertices, flat faces;
* ``sphere`` (segments, rings, radius): UV sphere, poles on ±y;
* ``icosphere`` (subdivisions, radius): trimesh's geodesic sphere, UVs split at the seam;
* ``torus`` (major, minor, segments, tube_segments): ring about +y in the xz-plane;
* ``cylinder`` (radius, height, segments): axis +y, y from -height/2 to height/2, capped;
* ``vase`` (segments, rings): a closed, lathed vase with a wall, lip and inner floor;
* ``knot`` (p, q, tube, segments, tube_segments): a torus-knot tube in the xy-plane.
"""

from __future__ import annotations

import inspect
import math
from collections.abc import Callable
from typing import Any

import numpy as np

from ..errors import InputError, MeshError, did_you_mean
from .mesh import BUILTIN_MESHES, Mesh, _face_cross

TAU = 2.0 * math.pi


# -- option checking ---------------------------------------------------------------------


def _int_opt(shape: str, name: str, value: Any, minimum: int) -> int:
    """An integer option (numeric strings accepted, for CLI values) at least ``minimum``."""
    try:
        number = float(value)
    except (TypeError, ValueError):
        number = math.nan
    if not math.isfinite(number) or number != int(number) or int(number) < minimum:
        raise InputError(
            f"option {name}={value!r} must be a whole number >= {minimum}",
            place=f"built-in mesh {shape!r}",
        )
    return int(number)


def _float_opt(shape: str, name: str, value: Any, minimum: float = 0.0) -> float:
    """A finite float option strictly greater than ``minimum``."""
    try:
        number = float(value)
    except (TypeError, ValueError):
        number = math.nan
    if not math.isfinite(number) or number <= minimum:
        raise InputError(
            f"option {name}={value!r} must be a number > {minimum:g}",
            place=f"built-in mesh {shape!r}",
        )
    return number


# -- shared generators -----------------------------------------------------------------------


def _orient(positions: np.ndarray, normals: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Flip all faces if their winding disagrees with the vertex normals overall.

    The grid builders below produce consistently wound faces whose handedness depends on
    the direction a profile is walked; one global check keeps every generator honest.
    """
    cross = _face_cross(positions, faces)
    agreement = (cross * normals[faces].sum(axis=1)).sum()
    return faces[:, [0, 2, 1]] if agreement < 0 else faces


def _ring_dirs(u: np.ndarray) -> np.ndarray:
    """Horizontal unit directions for ``u`` in [0, 1]: u = 0 at -z, 0.5 at +z, CCW from +y."""
    phi = TAU * u
    return np.stack([-np.sin(phi), np.zeros_like(phi), -np.cos(phi)], axis=-1)


def _lathe(
    r: np.ndarray,
    y: np.ndarray,
    nr: np.ndarray,
    ny: np.ndarray,
    v: np.ndarray,
    segments: int,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Revolve a profile (radius r, height y, profile normal (nr, ny)) about +y.

    Rows with ``r == 0`` must be the first or last and become poles: one vertex per segment
    (so each pole triangle gets its own u) and one triangle per segment. Other rows get
    ``segments + 1`` vertices, the last an exact copy of the first (the UV seam).
    Returns ``(positions, normals, uvs, faces)`` with faces oriented by :func:`_orient`.
    """
    rows: list[np.ndarray] = []
    pos_l, nrm_l, uv_l = [], [], []
    count = 0
    for i in range(len(r)):
        pole = r[i] == 0.0
        if pole:
            u = (np.arange(segments) + 0.5) / segments
            dirs = _ring_dirs(u)
            p = np.zeros((segments, 3))
            p[:, 1] = y[i]
            nrm = np.zeros((segments, 3))
            nrm[:, 1] = 1.0 if ny[i] >= 0 else -1.0
        else:
            u = np.arange(segments + 1) / segments
            dirs = _ring_dirs(u)
            dirs[-1] = dirs[0]  # exact seam copy: sin(2*pi) is not 0 in floating point
            p = dirs * r[i]
            p[:, 1] = y[i]
            nrm = dirs * nr[i]
            nrm[:, 1] = ny[i]
        pos_l.append(p)
        nrm_l.append(nrm)
        uv_l.append(np.column_stack([u, np.full(len(u), v[i])]))
        rows.append(np.arange(count, count + len(p)))
        count += len(p)
    faces = []
    j = np.arange(segments)
    for i in range(len(r) - 1):
        top, bot = rows[i], rows[i + 1]
        if r[i] == 0.0:
            faces.append(np.column_stack([top[j], bot[j], bot[j + 1]]))
        elif r[i + 1] == 0.0:
            faces.append(np.column_stack([top[j], bot[j], top[j + 1]]))
        else:
            a, b, c, d = top[j], bot[j], bot[j + 1], top[j + 1]
            faces.append(np.column_stack([a, b, c]))
            faces.append(np.column_stack([a, c, d]))
    positions = np.concatenate(pos_l)
    normals = np.concatenate(nrm_l)
    faces_arr = _orient(positions, normals, np.concatenate(faces))
    return positions, normals, np.concatenate(uv_l), faces_arr


def _grid_faces(rows: int, cols: int) -> np.ndarray:
    """Two triangles per cell of a (rows+1) x (cols+1) vertex grid, row-major."""
    i, j = np.meshgrid(np.arange(rows), np.arange(cols), indexing="ij")
    a = (i * (cols + 1) + j).ravel()
    b = a + 1
    c = a + cols + 2
    d = a + cols + 1
    return np.concatenate([np.column_stack([a, b, c]), np.column_stack([a, c, d])])


def _merge(parts: list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]]) -> tuple:
    """Concatenate (positions, normals, uvs, faces) parts into one set of arrays."""
    offset = 0
    faces = []
    for p in parts:
        faces.append(p[3] + offset)
        offset += len(p[0])
    return (
        np.concatenate([p[0] for p in parts]),
        np.concatenate([p[1] for p in parts]),
        np.concatenate([p[2] for p in parts]),
        np.concatenate(faces),
    )


# -- the shapes ------------------------------------------------------------------------------


def plane(subdivisions: int = 32) -> Mesh:
    """The square [-1, 1]² at z = 0 facing +z, as ``subdivisions`` x ``subdivisions`` quads.

    ``uv = ((x + 1) / 2, (y + 1) / 2)``. Subdivided so per-vertex lighting looks smooth.
    """
    n = _int_opt("plane", "subdivisions", subdivisions, 1)
    t = np.linspace(-1.0, 1.0, n + 1)  # endpoints exactly -1 and 1
    y, x = np.meshgrid(t, t, indexing="ij")
    positions = np.column_stack([x.ravel(), y.ravel(), np.zeros(x.size)])
    normals = np.tile([0.0, 0.0, 1.0], (len(positions), 1))
    uvs = (positions[:, :2] + 1.0) / 2.0
    return Mesh(positions, normals, uvs, _grid_faces(n, n), name="plane")


def quad() -> Mesh:
    """Fullscreen quad: two triangles covering [-1, 1]² (4 vertices), normal +z."""
    return plane(subdivisions=1).replace(name="quad")


def cube(size: float = 2.0) -> Mesh:
    """Axis-aligned cube centred at the origin: 6 faces x 4 vertices with flat normals.

    Each face's UVs run 0..1 with u to the right and v up as seen from outside
    (the side faces have +y up; the top has -z up, the bottom +z up).
    """
    half = _float_opt("cube", "size", size) / 2.0
    # (normal, u axis, v axis) with cross(u, v) == normal, so corners below are CCW outside
    faces_def = [
        ((1, 0, 0), (0, 0, -1), (0, 1, 0)),
        ((-1, 0, 0), (0, 0, 1), (0, 1, 0)),
        ((0, 1, 0), (1, 0, 0), (0, 0, -1)),
        ((0, -1, 0), (1, 0, 0), (0, 0, 1)),
        ((0, 0, 1), (1, 0, 0), (0, 1, 0)),
        ((0, 0, -1), (-1, 0, 0), (0, 1, 0)),
    ]
    corners = np.array([(-1, -1), (1, -1), (1, 1), (-1, 1)], np.float64)
    pos, nrm, uv = [], [], []
    tris: list[tuple[int, int, int]] = []
    for f, axes in enumerate(faces_def):
        n, u, v = (np.array(a, np.float64) for a in axes)
        pos.append((n + corners[:, :1] * u + corners[:, 1:] * v) * half)
        nrm.append(np.tile(n, (4, 1)))
        uv.append((corners + 1.0) / 2.0)
        base = 4 * f
        tris += [(base, base + 1, base + 2), (base, base + 2, base + 3)]
    return Mesh(
        np.concatenate(pos), np.concatenate(nrm), np.concatenate(uv), np.array(tris), name="cube"
    )


def sphere(segments: int = 64, rings: int | None = None, radius: float = 1.0) -> Mesh:
    """UV sphere: ``segments`` around +y, ``rings`` from pole to pole (default segments/2).

    Vertices are duplicated along the seam (u = 0 and 1) and at the poles (one per segment).
    ``v`` is 1 at the north pole (+y) and 0 at the south pole.
    """
    seg = _int_opt("sphere", "segments", segments, 3)
    rng = _int_opt("sphere", "rings", max(2, seg // 2) if rings is None else rings, 2)
    rad = _float_opt("sphere", "radius", radius)
    theta = np.linspace(0.0, math.pi, rng + 1)
    r = np.sin(theta)
    y = np.cos(theta)
    r[0] = r[-1] = 0.0  # exact poles
    y[0], y[-1] = 1.0, -1.0
    pos, nrm, uv, faces = _lathe(r, y, r, y, 1.0 - np.arange(rng + 1) / rng, seg)
    return Mesh(pos * rad, nrm, uv, faces, name="sphere")


def icosphere(subdivisions: int = 3, radius: float = 1.0) -> Mesh:
    """Geodesic sphere from trimesh with spherical UVs; vertices split along the UV seam.

    UVs follow ``sphere`` (u = 0 at -z). No edge lies on the seam, so triangles straddling
    it get ``u`` slightly above 1 on one side: sample with repeat wrapping.
    """
    import trimesh

    sub = _int_opt("icosphere", "subdivisions", subdivisions, 0)
    if sub > 7:
        raise InputError(
            f"option subdivisions={subdivisions!r} is too large (at most 7)",
            place="built-in mesh 'icosphere'",
        )
    rad = _float_opt("icosphere", "radius", radius)
    ico = trimesh.creation.icosphere(subdivisions=sub, radius=1.0)
    unit = np.asarray(ico.vertices, np.float64)
    unit /= np.linalg.norm(unit, axis=1, keepdims=True)
    faces = np.asarray(ico.faces, np.int64)

    # same mapping as `sphere`: u = 0 at -z, growing counter-clockwise seen from +y
    x = np.where(np.abs(unit[:, 0]) < 1e-12, 0.0, unit[:, 0])
    phi = np.arctan2(-x, -unit[:, 2]) % TAU
    u = np.where(phi > TAU - 1e-9, 0.0, phi / TAU)
    v = 0.5 + np.arcsin(np.clip(unit[:, 1], -1.0, 1.0)) / math.pi
    cu = u[faces]
    # a face straddling the seam: lift its small-u corners by one turn
    wraps = (cu.max(axis=1) - cu.min(axis=1)) > 0.5
    cu = np.where(wraps[:, None] & (cu < 0.5), cu + 1.0, cu)
    # a pole has no longitude: give it the mean u of the face's other corners
    pole = np.abs(unit[faces, 1]) > 1.0 - 1e-9
    others = np.where(pole, 0.0, cu).sum(axis=1) / np.maximum((~pole).sum(axis=1), 1)
    cu = np.where(pole, others[:, None], cu)
    cu = np.where((cu >= 1.0).all(axis=1, keepdims=True), cu - 1.0, cu)
    # one output vertex per distinct (input vertex, u)
    keys = np.column_stack([faces.ravel(), np.round(cu.ravel() * 1e9).astype(np.int64)])
    uniq, first, inverse = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    vid = uniq[:, 0]
    uvs = np.column_stack([cu.ravel()[first], v[vid]])
    out_faces = inverse.reshape(-1, 3)
    out_faces = _orient(unit[vid], unit[vid], out_faces)
    return Mesh(unit[vid] * rad, unit[vid], uvs, out_faces, name="icosphere")


def torus(
    major: float = 1.0, minor: float = 0.35, segments: int = 64, tube_segments: int = 32
) -> Mesh:
    """Torus about +y: tube centre circle of radius ``major`` in the xz-plane.

    ``u`` runs around the ring (seam at -z), ``v`` around the tube starting at the outer
    equator. Both seams have duplicated vertices.
    """
    big = _float_opt("torus", "major", major)
    small = _float_opt("torus", "minor", minor)
    if small >= big:
        raise InputError(
            f"minor={minor!r} must be smaller than major={major!r} (else it self-intersects)",
            place="built-in mesh 'torus'",
        )
    seg = _int_opt("torus", "segments", segments, 3)
    tube = _int_opt("torus", "tube_segments", tube_segments, 3)
    psi = np.linspace(0.0, TAU, tube + 1)
    nr, ny = np.cos(psi), np.sin(psi)
    nr[-1], ny[-1] = nr[0], ny[0]  # exact seam copy
    r = big + small * nr
    y = small * ny
    pos, nrm, uv, faces = _lathe(r, y, nr, ny, np.arange(tube + 1) / tube, seg)
    return Mesh(pos, nrm, uv, faces, name="torus")


def cylinder(radius: float = 1.0, height: float = 2.0, segments: int = 64) -> Mesh:
    """Capped cylinder along +y from ``-height/2`` to ``height/2``.

    Side: ``u`` around (seam at -z), ``v`` = 0 at the bottom to 1 at the top. Caps have flat
    normals and planar UVs (``x`` to the right, readable from outside).
    """
    rad = _float_opt("cylinder", "radius", radius)
    h = _float_opt("cylinder", "height", height) / 2.0
    seg = _int_opt("cylinder", "segments", segments, 3)
    zero2 = np.zeros(2)
    bottom = _lathe(np.array([0.0, rad]), np.array([-h, -h]), zero2, -np.ones(2), zero2, seg)
    side = _lathe(
        np.array([rad, rad]), np.array([-h, h]), np.ones(2), zero2, np.array([0.0, 1.0]), seg
    )
    top = _lathe(np.array([rad, 0.0]), np.array([h, h]), zero2, np.ones(2), zero2, seg)
    for cap, flip in ((bottom, 1.0), (top, -1.0)):
        cap[2][:] = np.column_stack(
            [(cap[0][:, 0] / rad + 1.0) / 2.0, (flip * cap[0][:, 2] / rad + 1.0) / 2.0]
        )
    pos, nrm, uv, faces = _merge([bottom, side, top])
    return Mesh(pos, nrm, uv, faces, name="cylinder")


# vase outer radius g(s) = _VASE_R0 + sum a_k (1 - cos(k pi s)), s = 0 (foot) .. 1 (lip);
# every term has zero slope at both ends so the wall meets the fillet and lip smoothly
_VASE_R0 = 0.42
_VASE_COEFFS = (-0.168, 0.152, 0.106, 0.0, 0.032)
_VASE_WALL = 0.05  # wall thickness
_VASE_FILLET = 0.12  # radius of the rounded outer foot


def _vase_profile(samples: int) -> tuple[np.ndarray, ...]:
    """(r, y, nr, ny, arc) of the closed vase profile, walked from the outer foot centre,
    up the outside, over the lip, down the inside to the inner floor centre."""
    k = np.arange(1, len(_VASE_COEFFS) + 1)
    a = np.asarray(_VASE_COEFFS)

    def g(s: np.ndarray) -> np.ndarray:
        return _VASE_R0 + ((1.0 - np.cos(np.pi * np.outer(s, k))) @ a)

    def dg(s: np.ndarray) -> np.ndarray:
        return (np.pi * np.sin(np.pi * np.outer(s, k))) @ (a * k)

    w, f = _VASE_WALL, _VASE_FILLET
    y0, y1 = -1.0 + f, 1.0 - w / 2.0  # wall from the fillet top to the lip centre
    height = y1 - y0
    cx, cy = _VASE_R0 - f, y0  # foot fillet centre (shared by the inner fillet)
    lip_cx = g(np.array([1.0]))[0] - w / 2.0
    pieces: list[Callable[[np.ndarray], tuple[np.ndarray, ...]]] = [
        # outer floor, walking outwards: normal -y
        lambda t: (t * cx, np.full_like(t, -1.0), 0 * t, -np.ones_like(t)),
        # outer fillet, angle -90 -> 0 degrees
        lambda t: _arc(cx, cy, f, -np.pi / 2 + t * np.pi / 2, 1.0),
        # outer wall, upwards; normal (height, -g') normalised
        lambda t: _wall(g(t), y0 + t * height, height, dg(t), 1.0),
        # lip, half circle over the top
        lambda t: _arc(lip_cx, y1, w / 2.0, t * np.pi, 1.0),
        # inner wall, downwards; normal points into the cavity
        lambda t: _wall(g(1.0 - t) - w, y1 - t * height, height, dg(1.0 - t), -1.0),
        # inner fillet, angle 0 -> -90 degrees, normal towards the fillet centre
        lambda t: _arc(cx, cy, f - w, -t * np.pi / 2, -1.0),
        # inner floor, walking to the axis: normal +y
        lambda t: ((1.0 - t) * cx, np.full_like(t, -1.0 + w), 0 * t, np.ones_like(t)),
    ]
    # sample each piece densely, then resample the whole profile evenly in a measure of
    # arc length plus turning angle, so the thin lip and the fillets get rows too
    fine = np.linspace(0.0, 1.0, 400)
    chunks = [np.column_stack(piece(fine)) for piece in pieces]
    prof = np.concatenate([c[:-1] for c in chunks[:-1]] + [chunks[-1]])
    step = np.hypot(*np.diff(prof[:, :2], axis=0).T)
    turn = np.abs(np.diff(np.unwrap(np.arctan2(prof[:, 3], prof[:, 2]))))
    arc = np.concatenate([[0.0], np.cumsum(step)])
    measure = np.concatenate([[0.0], np.cumsum(step + 0.15 * turn)])
    target = np.interp(np.linspace(0.0, measure[-1], samples + 1), measure, arc)
    cols = [np.interp(target, arc, prof[:, c]) for c in range(4)]
    r, y, nr, ny = cols
    length = np.hypot(nr, ny)
    nr, ny = nr / length, ny / length
    r[0] = r[-1] = 0.0  # exact poles on the axis
    return r, y, nr, ny, target / arc[-1]


def _arc(cx: float, cy: float, radius: float, angle: np.ndarray, side: float) -> tuple:
    """Points on a circular arc with normals ``side * (cos, sin)``."""
    c, s = np.cos(angle), np.sin(angle)
    return cx + radius * c, cy + radius * s, side * c, side * s


def _wall(r: np.ndarray, y: np.ndarray, dy: float, dr: np.ndarray, side: float) -> tuple:
    """Wall points r(y) with the normal perpendicular to the slope (dr/ds, dy/ds)."""
    return r, y, side * dy * np.ones_like(r), -side * dr


def vase(segments: int = 64, rings: int = 128) -> Mesh:
    """A solid lathed vase (closed surface): foot, bulging body, neck, rounded lip and a
    0.05-thick wall down to an inner floor. Height 2 (y from -1 to 1), max radius ~0.79.

    Smooth normals from the analytic profile; ``u`` around (seam at -z), ``v`` the
    normalised arc length of the profile from the outer foot centre (0) to the inner floor
    centre (1). Used for Perlin's marble vase.
    """
    seg = _int_opt("vase", "segments", segments, 3)
    samples = _int_opt("vase", "rings", rings, 16)
    r, y, nr, ny, v = _vase_profile(samples)
    pos, nrm, uv, faces = _lathe(r, y, nr, ny, v, seg)
    return Mesh(pos, nrm, uv, faces, name="vase")


def knot(
    p: int = 2,
    q: int = 3,
    tube: float = 0.12,
    segments: int = 256,
    tube_segments: int = 24,
) -> Mesh:
    """A (p, q) torus-knot tube (default: the trefoil) lying in the xy-plane, radius ~1.

    The centre curve winds p times about +z and q times through the torus hole; the tube
    frame is parallel-transported with its end twist spread along the curve, so the seam
    closes exactly. ``u`` runs along the curve, ``v`` around the tube; both seams duplicate.
    """
    pp = _int_opt("knot", "p", p, 1)
    qq = _int_opt("knot", "q", q, 1)
    if math.gcd(pp, qq) != 1:
        raise InputError(
            f"p={p!r} and q={q!r} must be coprime (else the curve is not one knot)",
            place="built-in mesh 'knot'",
        )
    rho = _float_opt("knot", "tube", tube)
    if rho >= 0.25:
        raise InputError(f"option tube={tube!r} must be below 0.25", place="built-in mesh 'knot'")
    seg = _int_opt("knot", "segments", segments, 8)
    ring = _int_opt("knot", "tube_segments", tube_segments, 3)

    t = np.linspace(0.0, TAU, seg + 1)[:-1]
    scale = 1.0 / 3.0  # torus with major 2 and minor 1, shrunk to outer radius ~1

    def curve(tt: np.ndarray) -> np.ndarray:
        rr = 2.0 + np.cos(qq * tt)
        return scale * np.column_stack(
            [rr * np.cos(pp * tt), rr * np.sin(pp * tt), -np.sin(qq * tt)]
        )

    centre = curve(t)
    eps = 1e-5
    tangent = curve(t + eps) - curve(t - eps)
    tangent /= np.linalg.norm(tangent, axis=1, keepdims=True)

    # parallel transport of a normal along the closed curve
    def transport(n: np.ndarray, ti: np.ndarray) -> np.ndarray:
        n = n - ti * (n @ ti)
        return n / np.linalg.norm(n)

    normal = np.empty_like(tangent)
    normal[0] = transport(np.array([0.0, 0.0, 1.0]), tangent[0])
    for i in range(1, seg):
        normal[i] = transport(normal[i - 1], tangent[i])
    # transported all the way round, the frame differs from normal[0] by a twist angle
    end = transport(normal[-1], tangent[0])
    binormal0 = np.cross(tangent[0], normal[0])
    twist = math.atan2(end @ binormal0, end @ normal[0])
    # undo the twist gradually: rotate each frame about its tangent by -twist * i / seg
    angle = -twist * np.arange(seg) / seg
    bin_ = np.cross(tangent, normal)
    normal, bin_ = (
        normal * np.cos(angle)[:, None] + bin_ * np.sin(angle)[:, None],
        bin_ * np.cos(angle)[:, None] - normal * np.sin(angle)[:, None],
    )

    psi = TAU * np.arange(ring + 1) / ring
    cos_p, sin_p = np.cos(psi), np.sin(psi)
    cos_p[-1], sin_p[-1] = cos_p[0], sin_p[0]
    idx = np.r_[np.arange(seg), 0]  # row seg is an exact copy of row 0
    # v turns from the normal towards -binormal so (d/du, d/dv, outward) is right-handed
    dirs = (
        normal[idx][:, None, :] * cos_p[None, :, None]
        - bin_[idx][:, None, :] * sin_p[None, :, None]
    )
    positions = (centre[idx][:, None, :] + rho * dirs).reshape(-1, 3)
    normals = dirs.reshape(-1, 3)
    uu, vv = np.meshgrid(np.arange(seg + 1) / seg, np.arange(ring + 1) / ring, indexing="ij")
    uvs = np.column_stack([uu.ravel(), vv.ravel()])
    faces = _orient(positions, normals, _grid_faces(seg, ring))
    return Mesh(positions, normals, uvs, faces, name="knot")


_BUILDERS: dict[str, Callable[..., Mesh]] = {
    "plane": plane,
    "quad": quad,
    "cube": cube,
    "sphere": sphere,
    "icosphere": icosphere,
    "torus": torus,
    "cylinder": cylinder,
    "vase": vase,
    "knot": knot,
}
assert tuple(_BUILDERS) == BUILTIN_MESHES, "keep BUILTIN_MESHES in sync with the builders"


def builtin_options(name: str) -> dict[str, Any]:
    """The options of a built-in mesh with their defaults, e.g. ``{"segments": 64, ...}``."""
    params = inspect.signature(_BUILDERS[name]).parameters.values()
    return {p.name: p.default for p in params}


def build(name: str, **options: Any) -> Mesh:
    """Build the built-in mesh ``name``; unknown options raise :class:`MeshError`."""
    if name not in _BUILDERS:
        close = did_you_mean(name, BUILTIN_MESHES)
        listing = "built-in meshes: " + ", ".join(BUILTIN_MESHES)
        raise MeshError(
            f"unknown built-in mesh {name!r}", hint=f"{close} {listing}" if close else listing
        )
    accepted = builtin_options(name)
    for key in options:
        if key not in accepted:
            close = did_you_mean(key, tuple(accepted))
            known = ", ".join(accepted) if accepted else "none"
            raise MeshError(
                f"built-in mesh {name!r} has no option {key!r}",
                hint=f"{close + ' ' if close else ''}its options: {known}",
            )
    return _BUILDERS[name](**options)
