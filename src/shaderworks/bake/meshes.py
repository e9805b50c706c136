"""A test mesh with deep concavities for the AO bake: a block with square wells."""

from __future__ import annotations

import numpy as np

from shaderworks.errors import check_whole
from shaderworks.scene.mesh import Mesh

# Cells of the 4x4 top grid that are wells (row, column): an L, a pair and a lone one, so
# wells have neighbours on some sides and open top on others.
_WELLS = ((0, 0), (1, 0), (1, 1), (0, 3), (2, 3), (3, 3), (3, 1))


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
    """A 2 x 1.25 x 2 block (top at y = 0) whose 4 x 4 top grid has seven square wells
    ``depth`` deep: concave creases, corners and narrow shafts, flat-shaded (split vertices
    per face), each face a ``subdivisions`` grid so most vertices are inside a face."""
    k = check_whole(subdivisions, "subdivisions", minimum=1)
    x, y, z = np.eye(3)
    cell = 0.5
    height = 1.25
    parts: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
    for row in range(4):
        for col in range(4):
            x0, z0 = -1.0 + col * cell, -1.0 + row * cell
            corner = np.array([x0, 0.0, z0])
            if (row, col) not in _WELLS:
                parts.append(_rectangle(corner, cell * z, cell * x, k))  # up: z x x = +y
                continue
            floor = corner - depth * y
            parts.append(_rectangle(floor, cell * z, cell * x, k))
            # walls face into the well
            parts.append(_rectangle(floor, depth * y, cell * z, k))  # x = x0, normal +x
            parts.append(_rectangle(floor + cell * x, cell * z, depth * y, k))  # -x
            parts.append(_rectangle(floor, cell * x, depth * y, k))  # z = z0, normal +z
            parts.append(_rectangle(floor + cell * z, depth * y, cell * x, k))  # -z
    base = np.array([-1.0, -height, -1.0])
    parts.append(_rectangle(base, 2 * x, 2 * z, 2 * k))  # bottom, -y
    parts.append(_rectangle(base, 2 * z, height * y, 2 * k))  # x = -1, normal -x
    parts.append(_rectangle(base + 2 * x, height * y, 2 * z, 2 * k))  # x = +1, +x
    parts.append(_rectangle(base, height * y, 2 * x, 2 * k))  # z = -1, -z
    parts.append(_rectangle(base + 2 * z, 2 * x, height * y, 2 * k))  # z = +1, +z
    offsets = np.cumsum([0] + [len(p[0]) for p in parts[:-1]])
    positions = np.concatenate([p[0] for p in parts])
    normals = np.concatenate([p[1] for p in parts])
    faces = np.concatenate([p[2] + o for p, o in zip(parts, offsets, strict=True)])
    uvs = np.zeros((len(positions), 2))
    return Mesh(positions, normals, uvs, faces, name="well block")
