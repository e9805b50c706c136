"""Writing baked results: a mesh with its AO as vertex colours, and a light-map image."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from shaderworks.bake.ao import AOBake
from shaderworks.errors import InputError
from shaderworks.io.writers import IMAGE_SUFFIXES, atomic_path, check_output_path, write_image
from shaderworks.scene.mesh import Mesh

#: Mesh formats :func:`save_baked` writes (trimesh keeps vertex colours and normals in both).
BAKED_MESH_FORMATS = (".ply", ".glb")


def check_baked_path(path: str | Path, *, flag: str = "-o") -> Path:
    """``path`` as a :class:`Path` if :func:`save_baked` can write it, else InputError."""
    path = check_output_path(path, flag=flag)
    suffix = path.suffix.lower()
    if suffix not in BAKED_MESH_FORMATS:
        raise InputError(
            f"{flag}: cannot write a baked mesh as {suffix or '(no extension)'!r}",
            place=str(path),
            hint="use a file ending in " + " or ".join(BAKED_MESH_FORMATS),
        )
    return path


def check_lightmap_path(path: str | Path, *, flag: str = "--lightmap-output") -> Path:
    """``path`` as a :class:`Path` if :func:`save_lightmap` can write it, else InputError."""
    path = check_output_path(path, flag=flag)
    if path.suffix.lower() not in IMAGE_SUFFIXES:
        raise InputError(
            f"{flag}: a light map is one image, not {path.suffix or '(no extension)'!r}",
            place=str(path),
            hint="use a file ending in " + ", ".join(IMAGE_SUFFIXES),
        )
    return path


def save_baked(baked: AOBake | Mesh, path: str | Path) -> Path:
    """Write the baked mesh (positions, normals, AO as RGBA vertex colour) atomically.

    PLY (binary) or GLB, chosen by the suffix; :func:`shaderworks.load_mesh` reads the
    colours back (``vColor`` in a shader, 8 bits per channel). Returns the path.
    """
    mesh = baked.mesh if isinstance(baked, AOBake) else baked
    path = check_baked_path(path, flag="path")
    data = mesh.to_trimesh().export(file_type=path.suffix.lower()[1:])
    with atomic_path(path) as tmp:
        tmp.write_bytes(data if isinstance(data, bytes) else str(data).encode())
    return path


def save_lightmap(baked: AOBake, path: str | Path) -> Path:
    """Write the light map as a grey image (.png 8 bit, .exr or .npy float), atomically.

    Texels outside the charts and their gutter are written as 1 (open) in colour and 0 in
    alpha, so a PNG shows where the charts are.
    """
    if baked.lightmap is None:
        raise InputError("this bake has no light map", hint="bake with lightmap=SIZE")
    covered = np.isfinite(baked.lightmap)
    value = np.where(covered, baked.lightmap, 1.0)
    rgba = np.stack([value, value, value, covered.astype(np.float32)], axis=-1)
    return write_image(check_lightmap_path(path, flag="path"), rgba.astype(np.float32))
