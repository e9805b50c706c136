"""Quick shaded previews of meshes, for Jupyter.

``Mesh._repr_png_`` calls :data:`shaderworks.hooks.mesh_png`, which the package sets to
:func:`preview_png` on import: the scene layer itself never reaches up to the renderer.
"""

from __future__ import annotations

from shaderworks.glsl.source import library_root
from shaderworks.image import Image, png_bytes
from shaderworks.scene.mesh import Mesh


def preview(mesh: Mesh, size: tuple[int, int] = (320, 240)) -> Image:
    """Render ``mesh`` with the built-in preview shader; returns a float32 (H, W, 4) image."""
    from shaderworks.api import render

    folder = library_root() / "pipeline"
    return render(
        vertex=folder / "preview.vert",
        fragment=folder / "preview.frag",
        mesh=mesh,
        size=size,
        clear=(0.12, 0.12, 0.14, 1.0),
    )


def preview_png(mesh: Mesh, size: tuple[int, int] = (320, 240)) -> bytes:
    """:func:`preview` encoded as PNG bytes (what Jupyter displays)."""
    return png_bytes(preview(mesh, size))
