"""Triangle meshes: the :class:`Mesh` container, built-in shapes and file loading.

This layer is pure NumPy (plus trimesh for file formats); it never touches OpenGL.
A :class:`Mesh` holds flat, GPU-ready vertex arrays: positions, unit normals, UVs,
tangents (computed from the UVs when absent) and optional colours, plus a
``(M, 3)`` ``uint32`` index buffer of counter-clockwise triangles (seen from outside).

Conventions shared by every built-in mesh:

* right-handed, **y up**: surfaces of revolution (``sphere``, ``cylinder``, ``torus``,
  ``vase``) have their axis along +y; the UV seam of a revolved surface sits at the back
  (towards -z), so ``u = 0.5`` faces a camera on +z;
* ``u`` grows to the right and ``v`` upwards when the surface is seen from outside, so
  the tangent frame (T, B, N) is right-handed (tangent ``w = +1``);
* vertices along UV seams and at poles are duplicated (same position, different UV);
  adjacency and silhouette code welds them back by position.
"""

from __future__ import annotations

import dataclasses
import os
import stat
import struct
import threading
import warnings
from collections import OrderedDict
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from shaderworks.filekinds import file_kind
from shaderworks.names import BUILTIN_MESHES, MESH_FORMATS

from ..errors import MeshError, did_you_mean

if TYPE_CHECKING:
    import trimesh


#: File extensions :func:`load_mesh` reads (through trimesh).

_ARRAY_FIELDS = ("positions", "normals", "uvs", "indices", "tangents", "colors")


def _frozen_copy(array: np.ndarray) -> np.ndarray:
    """A read-only array that nobody else can write through (copied unless already so).

    It is a view of a read-only copy, so its own flag cannot be turned back on either.
    """
    base = array.base if isinstance(array.base, np.ndarray) else None
    if base is not None and not base.flags.writeable and not array.flags.writeable:
        return array  # already one of ours
    private = array.copy()
    private.flags.writeable = False
    view = private.view()
    view.flags.writeable = False
    return view


# Positions closer than this fraction of the mesh extent count as the same point when welding.
_WELD_TOLERANCE = 1e-6


@dataclass(eq=False, frozen=True)
class Mesh:
    """An indexed triangle mesh with per-vertex attributes, ready for a vertex buffer.

    Arrays are coerced to contiguous ``float32`` (attributes) and ``uint32`` (indices) on
    construction; normals are renormalised (zero or non-finite ones are recomputed from
    the faces) and tangents are computed from the UVs when not given. ``eq=False``: two
    meshes compare by identity, since element-wise array equality is not a truth value.

    A mesh is immutable: its fields cannot be reassigned and its arrays are read-only
    (its own copies), so a mesh can be shared (``load_mesh`` hands out one object per
    name) and its GPU copy never goes stale. :meth:`replace` makes a changed copy.
    """

    positions: np.ndarray  # (N, 3) float32
    normals: np.ndarray  # (N, 3) float32, unit length
    uvs: np.ndarray  # (N, 2) float32
    indices: np.ndarray  # (M, 3) uint32, counter-clockwise seen from outside
    tangents: np.ndarray | None = None  # (N, 4) float32: xyz tangent, w handedness (+1/-1)
    colors: np.ndarray | None = None  # (N, 4) float32 RGBA
    name: str = "mesh"
    # True: draw vertices 0..N-1 in order for any primitive, ignoring `indices` (the
    # attribute-less draws of mesh = "none", whose shaders use gl_VertexID)
    sequential: bool = False

    def __post_init__(self) -> None:
        place = f"mesh {self.name!r}"
        object.__setattr__(self, "positions", _vertex_array(self.positions, 3, "positions", place))
        n = len(self.positions)
        if not np.isfinite(self.positions).all():
            raise MeshError("positions contain NaN or infinity", place=place)
        indices = np.asarray(self.indices)
        if indices.size and not np.issubdtype(indices.dtype, np.number):
            raise MeshError(
                f"indices are not numbers (got {indices.dtype} values)",
                hint="indices are triangles: integers of shape (M, 3)",
                place=place,
            )
        if indices.size % 3:
            raise MeshError(
                f"indices hold {indices.size} values, not a multiple of 3",
                hint="indices are triangles: shape (M, 3)",
                place=place,
            )
        # float arrays are fine (e.g. from JSON) as long as they hold whole numbers
        fractional = indices.size and not np.issubdtype(indices.dtype, np.integer)
        if fractional and not (np.isfinite(indices).all() and (indices == indices.round()).all()):
            raise MeshError("indices must be whole numbers", place=place)
        indices = indices.reshape(-1, 3).astype(np.int64)
        if indices.size and indices.min() < 0:
            # NumPy would wrap a negative index round to the end; a mesh index never does
            raise MeshError(
                f"indices hold a negative index ({int(indices.min())})",
                hint="indices count vertices from 0",
                place=place,
            )
        if indices.size and indices.max() >= n:
            raise MeshError(
                f"indices reach {int(indices.max())} but there are only {n} vertices",
                place=place,
            )
        object.__setattr__(self, "indices", np.ascontiguousarray(indices, dtype=np.uint32))
        object.__setattr__(
            self, "normals", _vertex_array(self.normals, 3, "normals", place, count=n)
        )
        object.__setattr__(
            self, "normals", _repair_normals(self.positions, self.indices, self.normals)
        )
        object.__setattr__(self, "uvs", _vertex_array(self.uvs, 2, "uvs", place, count=n))
        if not np.isfinite(self.uvs).all():
            raise MeshError("uvs contain NaN or infinity", place=place)
        if self.colors is not None:
            object.__setattr__(
                self, "colors", _vertex_array(self.colors, 4, "colors", place, count=n)
            )
        if self.tangents is None:
            object.__setattr__(
                self,
                "tangents",
                compute_tangents(self.positions, self.normals, self.uvs, self.indices),
            )
        else:
            object.__setattr__(
                self, "tangents", _vertex_array(self.tangents, 4, "tangents", place, count=n)
            )
        for array_name in _ARRAY_FIELDS:
            array = getattr(self, array_name)
            if array is not None:
                object.__setattr__(self, array_name, _frozen_copy(array))

    def replace(self, **changes: Any) -> Mesh:
        """A new mesh with some fields changed (``mesh.replace(positions=2 * mesh.positions)``).

        Tangents are recomputed when positions, normals, UVs or indices change and no
        tangents are given.
        """
        if "tangents" not in changes and changes.keys() & {
            "positions",
            "normals",
            "uvs",
            "indices",
        }:
            changes["tangents"] = None
        return dataclasses.replace(self, **changes)

    # -- construction --------------------------------------------------------------------

    @classmethod
    def from_arrays(
        cls,
        positions: np.ndarray,
        indices: np.ndarray,
        *,
        normals: np.ndarray | None = None,
        uvs: np.ndarray | None = None,
        colors: np.ndarray | None = None,
        name: str = "mesh",
    ) -> Mesh:
        """Build a mesh from positions and triangles; smooth normals and zero UVs by default."""
        # checked here, not reshaped: (N, 2) points must not turn silently into 3-D ones
        positions = _vertex_array(positions, 3, "positions", f"mesh {name!r}")
        if normals is None:
            normals = np.zeros_like(positions)  # __post_init__ repairs zeros: smooth normals
        if uvs is None:
            uvs = np.zeros((len(positions), 2), np.float32)
        return cls(positions, normals, uvs, indices, colors=colors, name=name)

    # -- sizes and bounds ----------------------------------------------------------------

    @property
    def vertex_count(self) -> int:
        """Number of vertices (rows of the attribute arrays)."""
        return len(self.positions)

    @property
    def triangle_count(self) -> int:
        """Number of triangles (rows of :attr:`indices`)."""
        return len(self.indices)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Axis-aligned bounding box as ``(min, max)``, each a float32 (3,) array."""
        if not len(self.positions):
            zero = np.zeros(3, np.float32)
            return zero, zero.copy()
        return self.positions.min(axis=0), self.positions.max(axis=0)

    @property
    def center(self) -> np.ndarray:
        """Centre of the bounding box (also the centre of the bounding sphere)."""
        lo, hi = self.bounds()
        return ((lo.astype(np.float64) + hi) / 2).astype(np.float32)

    @property
    def radius(self) -> float:
        """Radius of the bounding sphere about :attr:`center` (farthest vertex)."""
        if not len(self.positions):
            return 0.0
        offsets = self.positions.astype(np.float64) - self.center
        return float(np.sqrt((offsets**2).sum(axis=1).max()))

    # -- derived geometry ----------------------------------------------------------------

    def face_normals(self) -> np.ndarray:
        """Unit normal of each triangle from its winding (CCW = towards the viewer), (M, 3)."""
        raw = _face_cross(self.positions, self.indices)
        return _normalize(raw, fallback=np.array([0.0, 0.0, 1.0])).astype(np.float32)

    def weld_map(self) -> tuple[np.ndarray, int]:
        """Map each vertex to a position class: ``(map (N,) int64, number of classes)``.

        Vertices within a tiny tolerance (1e-6 of the extent) share a class. Classes are
        numbered in order of first appearance, so a mesh without duplicates maps to itself.
        """
        return weld_positions(self.positions)

    def welded(self) -> tuple[Mesh, np.ndarray]:
        """Merge vertices that share a position; return ``(welded mesh, vertex map)``.

        ``map[i]`` is the welded index of original vertex ``i``. The welded mesh keeps one
        triangle per original triangle (degenerate ones included, so face ids match), the
        first vertex's UV and colour, and the averaged normal of the merged vertices.
        """
        mapping, count = self.weld_map()
        _, first = np.unique(mapping, return_index=True)  # first original vertex per class
        summed = np.zeros((count, 3), np.float64)
        np.add.at(summed, mapping, self.normals.astype(np.float64))
        normals = _normalize(summed, fallback=self.normals[first].astype(np.float64))
        colors = None if self.colors is None else self.colors[first]
        mesh = Mesh(
            self.positions[first],
            normals,
            self.uvs[first],
            mapping[self.indices.astype(np.int64)],
            colors=colors,
            name=f"{self.name} (welded)",
        )
        return mesh, mapping

    def transformed(self, matrix: np.ndarray) -> Mesh:
        """A copy moved by a 4x4 model matrix (normals by its inverse transpose).

        A mirroring matrix (negative determinant) also reverses the winding so triangles
        stay counter-clockwise from outside.
        """
        m = np.asarray(matrix, dtype=np.float64).reshape(4, 4)
        pos = self.positions.astype(np.float64) @ m[:3, :3].T + m[:3, 3]
        normal_m = np.linalg.inv(m[:3, :3]).T
        normals = self.normals.astype(np.float64) @ normal_m.T
        indices = self.indices
        if np.linalg.det(m[:3, :3]) < 0:
            indices = indices[:, ::-1]
        return Mesh(pos, normals, self.uvs, indices, colors=self.colors, name=self.name)

    def _repr_png_(self) -> bytes | None:
        """A shaded preview in Jupyter, drawn by :data:`shaderworks.hooks.mesh_png`.

        This layer has no GL of its own and imports nothing above it: the API layer installs
        the hook (``None``, when it has not, gives no picture and Jupyter shows the repr).
        """
        from shaderworks import hooks  # a leaf module with no imports: free at any layer

        return None if hooks.mesh_png is None else hooks.mesh_png(self)

    def to_trimesh(self) -> trimesh.Trimesh:
        """The same mesh as a :class:`trimesh.Trimesh` (not processed: vertices stay split)."""
        import trimesh

        visual: trimesh.visual.ColorVisuals | trimesh.visual.TextureVisuals
        if self.colors is not None:
            colors = np.clip(np.round(self.colors * 255), 0, 255).astype(np.uint8)
            visual = trimesh.visual.ColorVisuals(vertex_colors=colors)
        else:
            visual = trimesh.visual.TextureVisuals(uv=self.uvs.astype(np.float64))
        return trimesh.Trimesh(
            vertices=self.positions.astype(np.float64),
            faces=self.indices.astype(np.int64),
            vertex_normals=self.normals.astype(np.float64),
            visual=visual,
            process=False,
        )

    def __repr__(self) -> str:
        return (
            f"Mesh(name={self.name!r}, vertices={self.vertex_count}, "
            f"triangles={self.triangle_count})"
        )


# -- array helpers ---------------------------------------------------------------------------


def _vertex_array(
    value: Any, width: int, what: str, place: str, count: int | None = None
) -> np.ndarray:
    """Coerce a per-vertex attribute to a contiguous float32 (N, width) array."""
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise MeshError(f"{what} are not numbers: {exc}", place=place) from None
    if arr.ndim == 1 and arr.size % width == 0:
        arr = arr.reshape(-1, width)
    if arr.ndim != 2 or arr.shape[1] != width:
        raise MeshError(f"{what} have shape {arr.shape}, expected (N, {width})", place=place)
    if count is not None and len(arr) != count:
        raise MeshError(f"{len(arr)} {what} for {count} vertices", place=place)
    return np.ascontiguousarray(arr, dtype=np.float32)


def _normalize(vectors: np.ndarray, fallback: ArrayLike) -> np.ndarray:
    """Unit vectors; rows that are zero or non-finite take ``fallback`` (normalised too)."""
    vectors = np.asarray(vectors, dtype=np.float64)
    length = np.linalg.norm(vectors, axis=-1, keepdims=True)
    good = np.isfinite(length) & (length > 1e-20)
    out = np.where(good, vectors / np.where(good, length, 1.0), 0.0)
    if not good.all():
        fb = np.broadcast_to(np.asarray(fallback, np.float64), vectors.shape)
        fb_len = np.linalg.norm(fb, axis=-1, keepdims=True)
        fb_good = np.isfinite(fb_len) & (fb_len > 1e-20)
        fb_unit = np.where(fb_good, fb / np.where(fb_good, fb_len, 1.0), [0.0, 0.0, 1.0])
        out = np.where(good, out, fb_unit)
    return out


def _face_cross(positions: np.ndarray, indices: np.ndarray) -> np.ndarray:
    """Un-normalised face normals (twice the area, direction from the winding), float64."""
    p = positions.astype(np.float64)[np.asarray(indices, dtype=np.int64)]
    return np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])


def weld_positions(positions: np.ndarray) -> tuple[np.ndarray, int]:
    """Group vertices by (nearly) equal position: ``(map (N,), class count)``.

    Positions are snapped to a grid of 1e-6 of the extent, so exact duplicates along UV
    seams, and float noise from file formats, merge. Classes are numbered in order of
    first appearance (deterministic and the identity for meshes without duplicates).
    """
    pos = np.asarray(positions, dtype=np.float64).reshape(-1, 3)
    if not len(pos):
        return np.zeros(0, np.int64), 0
    extent = float(np.ptp(pos, axis=0).max())
    step = _WELD_TOLERANCE * (extent if extent > 0 else 1.0)
    keys = np.round(pos / step).astype(np.int64)
    _, first, inverse = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    inverse = inverse.reshape(-1)
    # renumber the sorted classes by first appearance
    order = np.argsort(first, kind="stable")
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    return rank[inverse].astype(np.int64), len(order)


def smooth_normals(positions: np.ndarray, indices: np.ndarray) -> np.ndarray:
    """Smooth vertex normals: angle-weighted face normals summed over welded positions.

    Welding first means split vertices (UV seams, STL triangle soup) still get one shared
    normal, so no lighting crease appears along a seam. Vertices no triangle uses get +z.
    """
    pos = np.asarray(positions, dtype=np.float64).reshape(-1, 3)
    tri = np.asarray(indices, dtype=np.int64).reshape(-1, 3)
    n = len(pos)
    if not len(tri):
        return np.tile(np.array([0.0, 0.0, 1.0], np.float32), (n, 1))
    mapping, count = weld_positions(pos)
    face_n = _normalize(_face_cross(pos, tri), fallback=np.zeros(3))
    p = pos[tri]
    angles = np.empty((len(tri), 3))
    for k in range(3):
        e1 = _normalize(p[:, (k + 1) % 3] - p[:, k], fallback=np.zeros(3))
        e2 = _normalize(p[:, (k + 2) % 3] - p[:, k], fallback=np.zeros(3))
        angles[:, k] = np.arccos(np.clip((e1 * e2).sum(axis=1), -1.0, 1.0))
    welded = mapping[tri]
    summed = np.zeros((count, 3))
    for axis in range(3):
        weights = (angles * face_n[:, axis : axis + 1]).ravel()
        summed[:, axis] = np.bincount(welded.ravel(), weights=weights, minlength=count)
    # fallback where contributions cancel: the normal of any face using the vertex
    any_face = np.zeros((count, 3))
    any_face[welded.ravel()] = np.repeat(face_n, 3, axis=0)
    unit = _normalize(summed, fallback=any_face)
    return unit[mapping].astype(np.float32)


def _repair_normals(positions: np.ndarray, indices: np.ndarray, normals: np.ndarray) -> np.ndarray:
    """Renormalise normals; zero or non-finite ones are replaced by smooth normals."""
    length = np.linalg.norm(normals.astype(np.float64), axis=1)
    bad = ~np.isfinite(length) | (length < 1e-12)
    if bad.any():
        fallback = smooth_normals(positions, indices).astype(np.float64)
        fixed = np.where(bad[:, None], fallback, np.nan_to_num(normals.astype(np.float64)))
    else:
        fixed = normals.astype(np.float64)
    return np.ascontiguousarray(_normalize(fixed, fallback=[0.0, 0.0, 1.0]), dtype=np.float32)


def _any_perpendicular(normals: np.ndarray) -> np.ndarray:
    """A unit vector perpendicular to each normal (x axis projected, or y when n ~ x)."""
    axis = np.where(np.abs(normals[:, :1]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
    t = axis - normals * (normals * axis).sum(axis=1, keepdims=True)
    return _normalize(t, fallback=[1.0, 0.0, 0.0])


def compute_tangents(
    positions: np.ndarray, normals: np.ndarray, uvs: np.ndarray, indices: np.ndarray
) -> np.ndarray:
    """Per-vertex tangents (N, 4) from UV derivatives (Lengyel's method).

    ``xyz`` is the direction of increasing ``u`` orthogonalised against the normal; ``w`` is
    the handedness, so the bitangent is ``w * cross(normal, tangent)``. Where the UVs give no
    direction (all zero, or degenerate) an arbitrary perpendicular is used with ``w = 1``.
    """
    pos = positions.astype(np.float64)
    nrm = normals.astype(np.float64)
    uv = uvs.astype(np.float64)
    tri = np.asarray(indices, dtype=np.int64).reshape(-1, 3)
    n = len(pos)
    sdir = np.zeros((n, 3))
    tdir = np.zeros((n, 3))
    if len(tri):
        p0, p1, p2 = (pos[tri[:, k]] for k in range(3))
        t0, t1, t2 = (uv[tri[:, k]] for k in range(3))
        e1, e2 = p1 - p0, p2 - p0
        d1, d2 = t1 - t0, t2 - t0
        det = d1[:, 0] * d2[:, 1] - d2[:, 0] * d1[:, 1]
        ok = np.abs(det) > 1e-20
        inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)[:, None]
        s = (e1 * d2[:, 1:2] - e2 * d1[:, 1:2]) * inv
        t = (e2 * d1[:, 0:1] - e1 * d2[:, 0:1]) * inv
        flat = tri.ravel()
        for axis in range(3):
            sdir[:, axis] = np.bincount(flat, weights=np.repeat(s[:, axis], 3), minlength=n)
            tdir[:, axis] = np.bincount(flat, weights=np.repeat(t[:, axis], 3), minlength=n)
    tangent = sdir - nrm * (nrm * sdir).sum(axis=1, keepdims=True)
    tangent = _normalize(tangent, fallback=_any_perpendicular(nrm))
    handed = np.where((np.cross(nrm, tangent) * tdir).sum(axis=1) < 0.0, -1.0, 1.0)
    return np.ascontiguousarray(np.column_stack([tangent, handed]), dtype=np.float32)


# -- loading ---------------------------------------------------------------------------------


_LOADED: OrderedDict[tuple[object, ...], Mesh] = OrderedDict()
_LOADED_LOCK = threading.Lock()
_LOADED_MAX = 32
_LOADED_BYTES = 512 * 1024 * 1024


def load_mesh(spec: str | os.PathLike[str] | Mesh, **options: int | float | None) -> Mesh:
    """Load a built-in mesh by name (``"sphere"``, ``segments=16``) or a mesh file.

    A :class:`Mesh` is returned as it is. Loaded meshes are immutable and cached (the 32
    most recently used, up to 512 MB; files by path, modification time and size), so
    repeated renders share one object and upload it once, and an edited file is read again.

    A bare name (a ``str`` from :data:`BUILTIN_MESHES`) wins over a file of the same name
    in the working directory (write ``./sphere`` for the file); a ``Path`` is always a file.
    Files (:data:`MESH_FORMATS`) are read with trimesh; a scene's meshes are concatenated
    with their node transforms applied. Missing normals become smooth vertex normals,
    missing UVs zeros. Degenerate and non-finite triangles are dropped.

    Raises:
        MeshError: unknown built-in name or option, missing, unreadable or empty file.
        InputError: a built-in option with an impossible value.
    """
    if isinstance(spec, Mesh):
        return spec
    _check_spec(spec)
    key = _load_key(spec, options)
    with _LOADED_LOCK:
        mesh = _LOADED.get(key)
        if mesh is not None:
            _LOADED.move_to_end(key)
            return mesh
    mesh = _load_uncached(spec, **options)
    with _LOADED_LOCK:
        _LOADED[key] = mesh
        while len(_LOADED) > 1 and (
            len(_LOADED) > _LOADED_MAX or sum(_nbytes(m) for m in _LOADED.values()) > _LOADED_BYTES
        ):
            _LOADED.popitem(last=False)
    return mesh


def _nbytes(mesh: Mesh) -> int:
    arrays = (mesh.positions, mesh.normals, mesh.uvs, mesh.indices, mesh.tangents, mesh.colors)
    return sum(a.nbytes for a in arrays if a is not None)


def _load_key(spec: str | os.PathLike[str], options: dict[str, Any]) -> tuple[object, ...]:
    """Everything that decides what :func:`load_mesh` returns."""
    try:
        frozen_options: object = tuple(sorted(options.items()))
        hash(frozen_options)
    except TypeError:  # unhashable option values: never cached under the same key twice
        frozen_options = object()
    if isinstance(spec, str) and spec.strip().lower() in BUILTIN_MESHES:
        return ("builtin", spec.strip().lower(), frozen_options)
    path = Path(spec)
    try:
        info = path.stat()
        return ("file", str(path.resolve()), info.st_mtime_ns, info.st_size, frozen_options)
    except OSError:
        return ("missing", os.fspath(spec), frozen_options)


def _check_spec(spec: object) -> None:
    """Refuse what is neither a built-in name, a path nor a :class:`Mesh` (before any use)."""
    if isinstance(spec, str | os.PathLike) and not isinstance(os.fspath(spec), bytes):
        if not os.fspath(spec).strip():
            raise MeshError(
                "an empty string is not a mesh",
                hint="give a built-in name (" + ", ".join(BUILTIN_MESHES) + ") or a mesh file",
            )
        return
    shown = repr(spec) if len(repr(spec)) <= 40 else repr(spec)[:37] + "..."
    raise MeshError(
        f"a mesh is a built-in name, a file path or a Mesh, not {type(spec).__name__} {shown}",
        hint="built-in meshes: "
        + ", ".join(BUILTIN_MESHES)
        + "; files: "
        + ", ".join(MESH_FORMATS)
        + "; or Mesh.from_arrays(positions, indices)",
    )


# mesh file suffix -> the format's name, for messages
_FORMAT_NAMES = {
    ".obj": "Wavefront OBJ",
    ".ply": "PLY",
    ".stl": "STL",
    ".off": "OFF",
    ".glb": "binary glTF (GLB)",
    ".gltf": "glTF",
}


def _load_uncached(spec: str | os.PathLike[str], **options: Any) -> Mesh:
    from . import shapes

    if isinstance(spec, str) and spec.strip().lower() in BUILTIN_MESHES:
        return shapes.build(spec.strip().lower(), **options)
    path = Path(spec)
    try:
        mode = os.stat(path).st_mode
    except OSError:
        mode = None
    if mode is not None and stat.S_ISDIR(mode):
        raise MeshError(
            f"{os.fspath(spec)} is a folder, not a mesh file",
            hint="give the mesh file inside it (" + ", ".join(MESH_FORMATS) + ")",
        )
    if mode is not None and not stat.S_ISREG(mode):
        # a FIFO or a device would block or never end: never read one
        raise MeshError(
            f"{os.fspath(spec)} is not a regular file ({file_kind(mode)})",
            hint="give a mesh file on disk",
        )
    if path.is_file():
        if options:
            raise MeshError(
                f"options {sorted(options)} only apply to built-in meshes",
                hint="transform a loaded file with Mesh.transformed(matrix)",
                place=str(path),
            )
        return _load_file(path)
    text = os.fspath(spec)
    builtin_list = "built-in meshes: " + ", ".join(BUILTIN_MESHES)
    # a bare word (str, no extension, no directory) was meant as a built-in name
    if isinstance(spec, str) and not path.suffix and os.sep not in text and "/" not in text:
        close = did_you_mean(text.strip().lower(), BUILTIN_MESHES)
        raise MeshError(
            f"unknown built-in mesh {text!r} (and no such file)",
            hint=f"{close} {builtin_list}" if close else builtin_list,
        )
    raise MeshError(
        "mesh file not found",
        hint=f"check the path; formats: {', '.join(MESH_FORMATS)}; or a {builtin_list}",
        place=text,
    )


def _load_file(path: Path) -> Mesh:
    """Read a mesh file with trimesh and turn it into a clean :class:`Mesh`."""
    import trimesh

    place = str(path)
    formats = "supported formats: " + ", ".join(MESH_FORMATS)
    suffix = path.suffix.lower()
    if suffix not in MESH_FORMATS:
        raise MeshError(
            f"unsupported mesh format {suffix or '(no extension)'!r}",
            place=str(path),
            hint=formats,
        )
    fmt = _FORMAT_NAMES.get(suffix, suffix)
    cannot = f"cannot read mesh file {path} as {fmt}"
    size = path.stat().st_size
    if size == 0:
        raise MeshError(f"{cannot}: the file is empty (0 bytes)", hint=f"re-export it; {formats}")
    try:
        # no force="mesh": that path drops the normals stored in the file; we concatenate
        # scene nodes ourselves below. process=False keeps UV seams split.
        loaded = trimesh.load(str(path), process=False)
        parts = _trimesh_parts(loaded, f"{cannot}: ")
    except MeshError:
        raise
    except MemoryError:
        raise MeshError(f"{cannot}: not enough memory", hint="simplify the mesh") from None
    except Exception as exc:  # trimesh raises anything from ValueError to struct.error
        raise MeshError(
            f"{cannot}: {_read_failure(exc, path, suffix, size)}",
            hint=f"the file may be truncated or corrupt, or not really {fmt}; re-export it; "
            + formats,
        ) from None
    if not parts or sum(len(p[1]) for p in parts) == 0:
        raise MeshError(
            "the file contains no triangles (a point cloud, lines or an empty scene?)",
            hint=f"export a surface with faces; {formats}",
            place=place,
        )
    return _assemble(parts, path.stem, place)


def _read_failure(exc: Exception, path: Path, suffix: str, size: int) -> str:
    """What trimesh's exception means for the user."""
    # trimesh decodes non-UTF-8 text through charset_normalizer, an optional package: its
    # absence (or any decode error) means the bytes are not text in the first place
    text_failure = isinstance(exc, UnicodeDecodeError) or (
        isinstance(exc, ImportError) and "charset" in str(exc)
    )
    if text_failure and suffix == ".stl":
        with path.open("rb") as file:
            head = file.read(84)
        if len(head) == 84:
            (count,) = struct.unpack("<I", head[80:84])
            return (
                "it is neither ASCII STL text nor a binary STL (its header promises "
                f"{count:,} triangles, {84 + 50 * count:,} bytes; the file has {size:,})"
            )
        return f"it is neither ASCII STL text nor a binary STL (only {size} bytes)"
    if text_failure:
        return "it is not UTF-8 text (a binary or corrupt file?)"
    if suffix == ".gltf":
        import json

        try:
            json.loads(path.read_bytes())
        except (ValueError, UnicodeDecodeError) as bad:
            return f"it is not glTF's JSON text ({bad})"
    if isinstance(exc, KeyError):  # a field the format requires is missing
        return f"{exc} is missing or refers to nothing"
    return str(exc) or type(exc).__name__


_Part = tuple[np.ndarray, np.ndarray, "np.ndarray | None", "np.ndarray | None", "np.ndarray | None"]


def _trimesh_parts(loaded: Any, prefix: str = "") -> list[_Part]:
    """(positions, faces, normals|None, uvs|None, colors|None) per mesh, in world space.

    ``prefix`` starts the message of a :class:`MeshError` for malformed data.
    """
    import trimesh

    items: list[tuple[trimesh.Trimesh, np.ndarray]] = []
    if isinstance(loaded, trimesh.Trimesh):
        items.append((loaded, np.eye(4)))
    elif isinstance(loaded, trimesh.Scene):
        for node in loaded.graph.nodes_geometry:
            transform, geom_name = loaded.graph[node]
            geom = loaded.geometry.get(geom_name)
            if isinstance(geom, trimesh.Trimesh):
                items.append((geom, np.asarray(transform, dtype=np.float64)))
    parts: list[_Part] = []
    for geom, transform in items:
        pos = np.asarray(geom.vertices, dtype=np.float64)
        if pos.ndim != 2 or pos.shape[1] != 3:
            # trimesh keeps the shortest vertex line's width: a truncated "v x y" line
            raise MeshError(
                f"{prefix}vertices need 3 coordinates each, the file gives "
                f"{pos.shape[1] if pos.ndim == 2 else 0} (a truncated or malformed line?)",
                hint="re-export the mesh; every vertex needs x, y and z",
            )
        faces = np.asarray(geom.faces, dtype=np.int64).reshape(-1, 3)
        n = len(pos)
        # trimesh keeps file normals only in its cache; asking for .vertex_normals would
        # compute them instead (and needs scipy)
        normals = geom._cache["vertex_normals"]
        if normals is not None:
            normals = np.asarray(normals, dtype=np.float64)
            if normals.shape != (n, 3):
                normals = None
        visual = geom.visual  # a Trimesh's visual: TextureVisuals, ColorVisuals or None
        uvs = None
        colors = None
        if isinstance(visual, trimesh.visual.TextureVisuals) and visual.uv is not None:
            uv = np.asarray(visual.uv, dtype=np.float64)
            if uv.ndim == 2 and uv.shape[0] == n and uv.shape[1] >= 2:
                uvs = uv[:, :2]
        elif isinstance(visual, trimesh.visual.ColorVisuals) and visual.kind == "vertex":
            vc = np.asarray(visual.vertex_colors, dtype=np.float64)
            if vc.shape == (n, 4):
                colors = vc / 255.0
        if not np.allclose(transform, np.eye(4)):
            pos = pos @ transform[:3, :3].T + transform[:3, 3]
            if normals is not None:
                normals = normals @ np.linalg.inv(transform[:3, :3])
            if np.linalg.det(transform[:3, :3]) < 0:
                faces = faces[:, ::-1]  # a mirroring node would turn the winding inside out
        parts.append((pos, faces, normals, uvs, colors))
    return parts


def _assemble(parts: list[_Part], name: str, place: str) -> Mesh:
    """Concatenate parts, drop bad triangles and unused vertices, fill missing attributes."""
    positions = np.concatenate([p[0] for p in parts])
    offsets = np.cumsum([0] + [len(p[0]) for p in parts[:-1]])
    faces = np.concatenate([p[1] + off for p, off in zip(parts, offsets, strict=True)])
    n = len(positions)
    if faces.size and (faces.min() < 0 or faces.max() >= n):
        raise MeshError("faces refer to vertices that do not exist", place=place)

    has_normals = np.concatenate([np.full(len(p[0]), p[2] is not None) for p in parts])
    normals = np.concatenate(
        [p[2] if p[2] is not None else np.zeros((len(p[0]), 3)) for p in parts]
    )
    uvs = np.concatenate([p[3] if p[3] is not None else np.zeros((len(p[0]), 2)) for p in parts])
    colors = None
    if any(p[4] is not None for p in parts):
        colors = np.concatenate(
            [p[4] if p[4] is not None else np.ones((len(p[0]), 4)) for p in parts]
        )

    # drop triangles touching non-finite vertices, repeating a vertex, or with no area
    finite = np.isfinite(positions).all(axis=1)
    keep = finite[faces].all(axis=1)
    bad_vertices = int((~finite[np.unique(faces)]).sum()) if faces.size else 0
    if bad_vertices and not keep.any():
        raise MeshError(
            f"{bad_vertices} of the {n} vertices have NaN or infinite coordinates and every "
            "triangle uses one of them: nothing is left to draw",
            hint="fix the export (NaN often comes from a division by zero in a script)",
            place=place,
        )
    if bad_vertices:
        # the documented repair, but a picture with holes must not arrive silently
        warnings.warn(
            f"{place}: {bad_vertices} vertex(es) with NaN or infinite coordinates; the "
            f"{int((~keep).sum())} triangle(s) using them are dropped",
            stacklevel=5,  # _assemble, _load_file, _load_uncached, load_mesh: its caller
        )
    keep &= (
        (faces[:, 0] != faces[:, 1]) & (faces[:, 1] != faces[:, 2]) & (faces[:, 2] != faces[:, 0])
    )
    safe_pos = np.where(finite[:, None], positions, 0.0)
    extent = float(np.ptp(safe_pos[finite], axis=0).max()) if finite.any() else 0.0
    area2 = np.linalg.norm(_face_cross(safe_pos, faces), axis=1)
    keep &= area2 > (1e-12 * extent) ** 2
    faces = faces[keep]
    if not len(faces):
        raise MeshError("every triangle in the file is degenerate or not finite", place=place)

    used = np.zeros(n, bool)
    used[faces.ravel()] = True
    remap = np.cumsum(used) - 1
    positions, normals, uvs = positions[used], normals[used], uvs[used]
    has_normals = has_normals[used]
    colors = None if colors is None else colors[used]
    faces = remap[faces]

    uvs = np.where(np.isfinite(uvs), uvs, 0.0)
    if colors is not None:
        colors = np.clip(np.where(np.isfinite(colors), colors, 1.0), 0.0, 1.0)
    # file normals where present and usable, computed smooth normals elsewhere
    length = np.linalg.norm(normals, axis=1)
    usable = has_normals & np.isfinite(length) & (length > 1e-12)
    if not usable.all():
        smooth = smooth_normals(positions, faces).astype(np.float64)
        normals = np.where(usable[:, None], np.nan_to_num(normals), smooth)
    return Mesh(positions, normals, uvs, faces, colors=colors, name=name)
