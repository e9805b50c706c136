"""Write the three SSAO measurement scenes' meshes (issue 12) as binary PLY files here.

Each scene is one mesh (its parts concatenated in world space), so the G-buffer pass, the
reference ray tracer and ``view_of`` all see exactly the same triangles with an identity
model matrix:

* ``knot.ply``: a (2, 3) torus knot lying flat just above a square floor: contact shadows
  under the tube and the self-occlusion where the tube crosses itself;
* ``corner.ply``: a floor and two walls meeting in a corner, with three boxes pushed into
  it (creases, box-on-floor contact, box-to-wall gaps);
* ``vase.ply``: the built-in vase standing on a floor: its inside is deep concavity.

Run: ``.venv/bin/python benchmarks/ao_scenes/make_meshes.py`` (deterministic: the files are
committed; rerun only to change a scene).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from shaderworks.scene import shapes
from shaderworks.scene.mesh import Mesh

HERE = Path(__file__).resolve().parent


def _matrix(
    *,
    translate: tuple[float, float, float] = (0.0, 0.0, 0.0),
    rotate_x: float = 0.0,
    rotate_y: float = 0.0,
    scale: tuple[float, float, float] | float = 1.0,
) -> np.ndarray:
    """T * Ry * Rx * S (degrees), the project files' model-matrix order."""
    sx, sy, sz = (scale, scale, scale) if isinstance(scale, float) else scale
    ax, ay = math.radians(rotate_x), math.radians(rotate_y)
    rx = np.array([[1, 0, 0], [0, math.cos(ax), -math.sin(ax)], [0, math.sin(ax), math.cos(ax)]])
    ry = np.array([[math.cos(ay), 0, math.sin(ay)], [0, 1, 0], [-math.sin(ay), 0, math.cos(ay)]])
    m = np.eye(4)
    m[:3, :3] = ry @ rx @ np.diag([sx, sy, sz])
    m[:3, 3] = translate
    return m


def _concat(parts: list[Mesh], name: str) -> Mesh:
    positions, normals, uvs, indices = [], [], [], []
    offset = 0
    for part in parts:
        positions.append(part.positions)
        normals.append(part.normals)
        uvs.append(part.uvs)
        indices.append(part.indices.astype(np.int64) + offset)
        offset += part.vertex_count
    return Mesh(
        np.concatenate(positions),
        np.concatenate(normals),
        np.concatenate(uvs),
        np.concatenate(indices),
        name=name,
    )


def _floor(half: float) -> Mesh:
    """The square [-half, half]^2 at y = 0 facing +y."""
    return shapes.plane(1).transformed(_matrix(rotate_x=-90.0, scale=half))


def knot_scene() -> Mesh:
    knot = shapes.knot(tube=0.18, segments=160, tube_segments=16)
    # lying in the xz-plane; its lowest point (y = -0.45 - ...) lifted to 0.04 above the floor
    lying = knot.transformed(_matrix(rotate_x=-90.0))
    lift = 0.04 - float(lying.positions[:, 1].min())
    return _concat([lying.transformed(_matrix(translate=(0.0, lift, 0.0))), _floor(2.5)], "knot")


def corner_scene() -> Mesh:
    walls = [
        _floor(1.5),
        # back wall at z = -1.5 facing +z, left wall at x = -1.5 facing +x, both 0..3 high
        shapes.plane(1).transformed(_matrix(translate=(0.0, 1.5, -1.5), scale=1.5)),
        shapes.plane(1).transformed(_matrix(translate=(-1.5, 1.5, 0.0), rotate_y=90.0, scale=1.5)),
    ]
    boxes = [
        # a large box in the corner, a small one against the back wall, a tall one in front
        shapes.cube(1.0).transformed(_matrix(translate=(-0.95, 0.5, -0.95), rotate_y=0.0)),
        shapes.cube(0.5).transformed(_matrix(translate=(0.05, 0.25, -1.2), rotate_y=0.0)),
        shapes.cube(1.0).transformed(
            _matrix(translate=(0.3, 0.6, 0.1), rotate_y=30.0, scale=(0.4, 1.2, 0.4))
        ),
    ]
    return _concat(walls + boxes, "corner")


def vase_scene() -> Mesh:
    vase = shapes.vase(segments=40, rings=64)
    # standing on the floor: its base at y = 0
    lift = -float(vase.positions[:, 1].min())
    return _concat([vase.transformed(_matrix(translate=(0.0, lift, 0.0))), _floor(2.0)], "vase")


SCENES = {"knot": knot_scene, "corner": corner_scene, "vase": vase_scene}


def main() -> None:
    for name, build in SCENES.items():
        mesh = build()
        path = HERE / name / f"{name}.ply"
        path.parent.mkdir(exist_ok=True)
        data = mesh.to_trimesh().export(file_type="ply", encoding="binary")
        path.write_bytes(data)
        print(
            f"{path.relative_to(HERE)}: {mesh.vertex_count} vertices, "
            f"{mesh.triangle_count} triangles, {len(data) // 1024} KiB"
        )


if __name__ == "__main__":
    main()
