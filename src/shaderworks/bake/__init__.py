"""Baking: precomputed per-object data a shader reads at run time.

:func:`bake_ao` bakes object-space ambient occlusion (lecture slides 51-53) into a mesh's
vertex colours and, optionally, a light map; :func:`save_baked` writes the result. This
package sits above the GL layer (it draws through :mod:`shaderworks.gl.aobake`).
"""

from __future__ import annotations

from shaderworks.bake.ao import AOBake, bake_ao, sphere_directions
from shaderworks.bake.files import save_baked, save_lightmap

__all__ = ["AOBake", "bake_ao", "save_baked", "save_lightmap", "sphere_directions"]
