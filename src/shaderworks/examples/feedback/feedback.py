"""Transform feedback as a tool: subdivide, capture, draw the capture, subdivide it again.

Each pass through ``subdivide.geom`` (LEVELS = 1) turns a triangle into four; capturing its
output and feeding it back gives 20 -> 80 -> 320 triangles for the icosahedron, the same
triangles that LEVELS = 2 emits in one pass. The round trip goes through NumPy:
``sw.capture`` reads the transform-feedback buffer back into arrays and
``mesh_from_triangles`` (``Mesh.from_arrays``) uploads them again.

Run: ``python examples/feedback/feedback.py [-o out/feedback.png]``
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

import shaderworks as sw
from shaderworks.geometry_checks import mesh_from_triangles
from shaderworks.scene.camera import Camera

HERE = Path(__file__).resolve().parent


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-o", "--output", default="out/feedback.png")
    args = parser.parse_args()

    shaders = dict(vertex=HERE / "subdivide.vert", geometry=HERE / "subdivide.geom")
    mesh = sw.load_mesh(HERE / "icosahedron.obj")
    for step in (1, 2):
        cap = sw.capture(
            **shaders,
            varyings=["gPosition"],
            mesh=mesh,
            primitive="triangles",
            defines={"LEVELS": 1},
        )
        radius = np.linalg.norm(cap["gPosition"], axis=1)
        print(
            f"step {step}: {mesh.triangle_count} -> {cap.primitives} triangles, "
            f"|p| in [{radius.min():.7f}, {radius.max():.7f}]"
        )
        mesh = mesh_from_triangles(cap["gPosition"], name=f"step{step}")
    # draw the twice-fed-back mesh, as it is (LEVELS = 0 passes triangles through)
    image = sw.render(
        fragment=HERE / "subdivide.frag",
        **shaders,
        mesh=mesh,
        defines={"LEVELS": 0},
        size=(320, 320),
        camera=Camera(eye=(0.0, 0.4, 3.2), target=(0.0, 0.0, 0.0)),
        clear=(0.08, 0.09, 0.11, 1.0),
    )
    from shaderworks.io.writers import write_image

    output = Path(args.output)
    output.parent.mkdir(parents=True, exist_ok=True)
    write_image(output, image)
    print(output)


if __name__ == "__main__":
    main()
