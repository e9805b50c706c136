"""Cube-map lookups as GL does them, in NumPy.

Faces are ``(6, S, S, C)`` in GL order +x, -x, +y, -y, +z, -z, each uploaded as it is
(row 0 is the texture's t = 0 row), which is how shaderworks loads a ``samplerCube``.
Face selection and (s, t) follow the OpenGL 4.5 spec's cube-map table (section 8.13):

=========  ====  ====  ====
major      sc    tc    ma
=========  ====  ====  ====
+x         -z    -y    x
-x         +z    -y    x
+y         +x    +z    y
-y         +x    -z    y
+z         +x    -y    z
-z         -x    -y    z
=========  ====  ====  ====

with s = (sc / |ma| + 1) / 2 and t = (tc / |ma| + 1) / 2. Ties in |ma| go to x, then y,
then z. Linear filtering is seamless, as shaderworks turns
``GL_TEXTURE_CUBE_MAP_SEAMLESS`` on: a footprint texel beyond a face's edge is taken from
the neighbouring face (at the corners one of the three neighbours, where GL may average
them).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from shaderworks.scene.cubemap import face_directions

from ..errors import InputError

_FILTERS = ("linear", "nearest")


def check_faces(faces: Any) -> np.ndarray:
    """Six square faces as float (6, S, S, C), or :class:`InputError` naming the shape."""
    arr = np.asarray(faces)
    if arr.ndim == 3:
        arr = arr[..., None]
    if arr.ndim != 4 or arr.shape[0] != 6 or arr.shape[1] != arr.shape[2] or arr.shape[1] < 1:
        raise InputError(
            f"a cube map needs six square faces of shape (6, S, S[, C]), got {arr.shape}",
            hint="stack the faces in GL order +x, -x, +y, -y, +z, -z",
        )
    return arr.astype(np.float64, copy=False)


def face_coordinates(directions: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(face (N,) int, s (N,), t (N,)) of directions (N, 3) by the GL table."""
    d = np.asarray(directions, dtype=np.float64).reshape(-1, 3)
    x, y, z = d[:, 0], d[:, 1], d[:, 2]
    ax, ay, az = np.abs(x), np.abs(y), np.abs(z)
    use_x = (ax >= ay) & (ax >= az)
    use_y = ~use_x & (ay >= az)
    use_z = ~use_x & ~use_y
    face = np.where(use_x, np.where(x >= 0, 0, 1), np.where(use_y, np.where(y >= 0, 2, 3), 0))
    face = np.where(use_z, np.where(z >= 0, 4, 5), face)
    table_sc = [-z, z, x, x, x, -x]
    table_tc = [-y, -y, z, -z, -y, -y]
    table_ma = [ax, ax, ay, ay, az, az]
    sc = np.choose(face, table_sc)
    tc = np.choose(face, table_tc)
    ma = np.choose(face, table_ma)
    with np.errstate(invalid="ignore", divide="ignore"):
        s = (sc / ma + 1.0) * 0.5
        t = (tc / ma + 1.0) * 0.5
    return face, s, t


def _direction_of(face: np.ndarray, sc: np.ndarray, tc: np.ndarray) -> np.ndarray:
    """Inverse of the table: a direction (N, 3) for face coordinates sc, tc (ma = 1)."""
    out = np.empty((len(face), 3))
    for k, (a, b, c) in enumerate(face_directions(sc, tc)):
        pick = face == k
        out[pick] = np.stack([a[pick], b[pick], c[pick]], axis=1)
    return out


def _texel(face: np.ndarray, i: np.ndarray, j: np.ndarray, size: int) -> tuple[np.ndarray, ...]:
    """(face, column, row) of texel (i, j) of ``face``, moved onto the neighbouring face
    when it lies beyond the edge (seamless cube maps)."""
    outside = (i < 0) | (i >= size) | (j < 0) | (j >= size)
    if outside.any():
        sc = (i[outside] + 0.5) / size * 2.0 - 1.0
        tc = (j[outside] + 0.5) / size * 2.0 - 1.0
        f2, s2, t2 = face_coordinates(_direction_of(face[outside], sc, tc))
        face, i, j = face.copy(), i.copy(), j.copy()
        face[outside] = f2
        i[outside] = np.floor(s2 * size).astype(np.int64)
        j[outside] = np.floor(t2 * size).astype(np.int64)
    return face, np.clip(i, 0, size - 1), np.clip(j, 0, size - 1)


def sample_cube(faces: Any, directions: Any, *, filter: str = "linear") -> np.ndarray:
    """Look directions (..., 3) up in a cube map (6, S, S, C): returns (..., C) float64.

    ``filter``: ``"linear"`` (bilinear within the face, seamless across edges; no
    mipmaps) or ``"nearest"``. Zero or non-finite directions give NaN.
    """
    if filter not in _FILTERS:
        raise InputError(f"filter must be 'linear' or 'nearest', got {filter!r}")
    cube = check_faces(faces)
    d = np.asarray(directions, dtype=np.float64)
    if d.shape[-1:] != (3,):
        raise InputError(f"directions must have shape (..., 3), got {d.shape}")
    shape = d.shape[:-1]
    flat = d.reshape(-1, 3)
    size, channels = cube.shape[1], cube.shape[3]
    bad = ~np.isfinite(flat).all(axis=1) | ~(np.abs(flat).max(axis=1, initial=0.0) > 0)
    flat = np.where(bad[:, None], 1.0, flat)
    face, s, t = face_coordinates(flat)
    if filter == "nearest":
        i = np.clip(np.floor(s * size).astype(np.int64), 0, size - 1)
        j = np.clip(np.floor(t * size).astype(np.int64), 0, size - 1)
        out = cube[face, j, i]
    else:
        u = s * size - 0.5
        v = t * size - 0.5
        i0 = np.floor(u).astype(np.int64)
        j0 = np.floor(v).astype(np.int64)
        fu = (u - i0)[:, None]
        fv = (v - j0)[:, None]
        out = np.zeros((len(flat), channels))
        for di, dj, weight in (
            (0, 0, (1 - fu) * (1 - fv)),
            (1, 0, fu * (1 - fv)),
            (0, 1, (1 - fu) * fv),
            (1, 1, fu * fv),
        ):
            f, i, j = _texel(face, i0 + di, j0 + dj, size)
            out += weight * cube[f, j, i]
    out = np.where(bad[:, None], np.nan, out)
    return out.reshape(*shape, channels)
