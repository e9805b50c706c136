"""shaderworks: GLSL vertex, geometry and fragment shaders, headless, through real OpenGL.

>>> import shaderworks as sw
>>> img = sw.render(fragment="void main(){ gl_FragColor = vec4(1.0); }", size=(8, 8))
>>> img.shape
(8, 8, 4)
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

__all__ = [
    "render",
    "capture",
    "check",
    "load_mesh",
    "Camera",
    "Light",
    "Mesh",
    "ShaderworksError",
    "GLSLError",
    "load_project",
    "render_project",
    "GLWorker",
    "ProcessGLWorker",
    "gl_session",
    "explain_shader",
    "reference",
    "bake_ao",
]

from shaderworks import hooks as _hooks
from shaderworks.errors import GLSLError, ShaderworksError

if TYPE_CHECKING:
    from shaderworks import reference
    from shaderworks.api import capture, check, load_mesh, render
    from shaderworks.bake import bake_ao
    from shaderworks.explain import explain_shader
    from shaderworks.gl import gl_session
    from shaderworks.gl.worker import GLWorker, ProcessGLWorker
    from shaderworks.project.runner import load_project, render_project
    from shaderworks.scene.camera import Camera
    from shaderworks.scene.light import Light
    from shaderworks.scene.mesh import Mesh

_LAZY = {
    "render": "shaderworks.api",
    "capture": "shaderworks.api",
    "check": "shaderworks.api",
    "load_mesh": "shaderworks.api",
    "Camera": "shaderworks.scene.camera",
    "Light": "shaderworks.scene.light",
    "Mesh": "shaderworks.scene.mesh",
    "load_project": "shaderworks.project.runner",
    "render_project": "shaderworks.project.runner",
    "GLWorker": "shaderworks.gl.worker",
    "ProcessGLWorker": "shaderworks.gl.worker",
    "gl_session": "shaderworks.gl",
    "explain_shader": "shaderworks.explain",
    "reference": "shaderworks.reference",  # a subpackage: sw.reference.ambient_occlusion
    "bake_ao": "shaderworks.bake",
}


def __getattr__(name: str) -> Any:
    # Importing the GL layer creates no context, but keep `import shaderworks` light anyway.
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'shaderworks' has no attribute {name!r}")
    import importlib

    loaded = importlib.import_module(module)
    return loaded if module == f"shaderworks.{name}" else getattr(loaded, name)


def _mesh_png(mesh: Mesh) -> bytes:
    """Jupyter's picture of a :class:`Mesh`: a shaded preview rendered through the pipeline."""
    from shaderworks.preview import preview_png  # the renderer loads on the first picture only

    return preview_png(mesh)


# The scene layer cannot reach the renderer (layers point one way), so the API layer lends
# Mesh its preview here; every import of a shaderworks module runs this file first.
_hooks.mesh_png = _mesh_png
