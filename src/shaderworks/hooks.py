"""Extension points: a lower layer calls them, an upper layer fills them in.

Layers point one way (``scene/`` knows nothing of the renderer above it), yet Jupyter asks a
:class:`~shaderworks.scene.mesh.Mesh` for a picture through ``_repr_png_``. The mesh calls
:data:`mesh_png` instead of importing the renderer, and the package (the API layer,
``shaderworks/__init__.py``) sets it on import. This module imports nothing, so any layer
can use it and importing it costs nothing.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

#: Renders a mesh (a :class:`~shaderworks.scene.mesh.Mesh`, typed ``Any`` so that this
#: module imports no layer) to PNG bytes. ``None``: meshes have no picture, and Jupyter
#: shows their text ``repr``.
mesh_png: Callable[[Any], bytes] | None = None
