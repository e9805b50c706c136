"""A test mesh with deep concavities for the AO bake: a block with square wells."""

from __future__ import annotations

import numpy as np

from shaderworks.errors import check_whole
from shaderworks.scene.mesh import Mesh

# The top is a 5 x 5 grid of 0.4 cells inside a 0.25 rim; wells sit in every other cell
# (row, column), so no two share a wall or an edge and no wall lies on the block's sides:
# the surface has no coplanar faces of opposite orientation (they would z-fight).
_GRID = 5
_CELL = 0.4
_RIM = 0.25
_WELLS = tuple((r, c) for r in range(0, _GRID, 2) for c in range(0, _GRID, 2))


def _rectangle(
    corner: np.ndarray, e1: np.ndarray, e2: np.ndarray, k: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A k x k grid of quads spanning ``corner + s e1 + t e2``; normal cross(e1, e2)."""
    s = np.linspace(0.0, 1.0, k + 1)
    grid = corner + s[None, :, None] * e1 + s[:, None, None] * e2  # [t, s]
    positions = grid.reshape(-1, 3)
    normal = np.cross(e1, e2)
    normals = np.repeat((normal / np.linalg.norm(normal))[None], len(positions), axis=0)
    i = np.arange(k)
    a = (i[:, None] * (k + 1) + i[None, :]).ravel()  # lower-left of each quad
    b, c, d = a + 1, a + k + 2, a + k + 1
    faces = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])
    return positions, normals, faces


def well_block(subdivisions: int = 6, depth: float = 0.75) -> Mesh:
    """A 2.5 x 1.25 x 2.5 block (top at y = 0, centred on the y axis) with nine square
    wells 0.4 wide and ``depth`` deep in a 5 x 5 grid: concave creases and corners and
    narrow shafts. Flat-shaded (split vertices per face); each face a ``subdivisions`` grid
    so that most vertices lie inside a face. Well (row, column) has its floor centre at
    ``x = -0.8 + 0.4 column``, ``z = -0.8 + 0.4 row``, ``y = -depth``."""
    k = check_whole(subdivisions, "subdivisions", minimum=1)
    x, y, z = np.eye(3)
    half = _GRID * _CELL / 2
    outer = half + _RIM
    height = 1.25
    parts: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
    for row in range(_GRID):
        for col in range(_GRID):
            corner = np.array([-half + col * _CELL, 0.0, -half + row * _CELL])
            if (row, col) not in _WELLS:
                parts.append(_rectangle(corner, _CELL * z, _CELL * x, k))  # z x x = +y
                continue
            floor = corner - depth * y
            parts.append(_rectangle(floor, _CELL * z, _CELL * x, k))
            # walls face into the well
            parts.append(_rectangle(floor, depth * y, _CELL * z, k))  # x = x0, normal +x
            parts.append(_rectangle(floor + _CELL * x, _CELL * z, depth * y, k))  # -x
            parts.append(_rectangle(floor, _CELL * x, depth * y, k))  # z = z0, normal +z
            parts.append(_rectangle(floor + _CELL * z, depth * y, _CELL * x, k))  # -z
    # the rim around the grid, facing up: strips along the back and front, then the sides
    parts.append(_rectangle(np.array([-outer, 0.0, -outer]), _RIM * z, 2 * outer * x, k))
    parts.append(_rectangle(np.array([-outer, 0.0, half]), _RIM * z, 2 * outer * x, k))
    parts.append(_rectangle(np.array([-outer, 0.0, -half]), 2 * half * z, _RIM * x, k))
    parts.append(_rectangle(np.array([half, 0.0, -half]), 2 * half * z, _RIM * x, k))
    base = np.array([-outer, -height, -outer])
    side = 2 * outer
    parts.append(_rectangle(base, side * x, side * z, 2 * k))  # bottom, -y
    parts.append(_rectangle(base, side * z, height * y, 2 * k))  # x = -outer, normal -x
    parts.append(_rectangle(base + side * x, height * y, side * z, 2 * k))  # +x
    parts.append(_rectangle(base, height * y, side * x, 2 * k))  # z = -outer, -z
    parts.append(_rectangle(base + side * z, side * x, height * y, 2 * k))  # +z
    offsets = np.cumsum([0] + [len(p[0]) for p in parts[:-1]])
    positions = np.concatenate([p[0] for p in parts])
    normals = np.concatenate([p[1] for p in parts])
    faces = np.concatenate([p[2] + o for p, o in zip(parts, offsets, strict=True)])
    uvs = np.zeros((len(positions), 2))
    return Mesh(positions, normals, uvs, faces, name="well block")
