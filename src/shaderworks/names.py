"""Names shared by every layer: draw primitives, built-in meshes, mesh file formats.

Kept for compatibility: the definitions live in :mod:`shaderworks.vocabulary` (one
dependency-free module that every layer reads); this module re-exports them.
"""

from __future__ import annotations

from shaderworks.vocabulary import (
    BUILTIN_MESHES,
    MESH_FORMATS,
    PRIMITIVE_CLASS,
    PRIMITIVE_INPUTS,
    PRIMITIVES,
)

__all__ = ["BUILTIN_MESHES", "MESH_FORMATS", "PRIMITIVE_CLASS", "PRIMITIVE_INPUTS", "PRIMITIVES"]
