"""The cube-map face orientation table (OpenGL 4.5, table 8.19), written once (no GL here).

GL picks a face by the major axis of a direction and maps the other two components to the
face's (s, t); these are the directions of each face's (sc, tc) in [-1, 1], for resampling a
panorama into faces (gl/textures.py) and for the reference's seamless lookups
(reference/cube.py). ``tc`` grows downwards: row 0 of a face image is its top.
"""

from __future__ import annotations

import numpy as np

Direction = tuple[np.ndarray, np.ndarray, np.ndarray]


def face_directions(sc: np.ndarray, tc: np.ndarray) -> list[Direction]:
    """(x, y, z) for each face, +x, -x, +y, -y, +z, -z, at face coordinates (sc, tc)
    (the major axis has length 1: normalise before use)."""
    one = np.ones_like(sc)
    return [
        (one, -tc, -sc),
        (-one, -tc, sc),
        (sc, one, tc),
        (sc, -one, -tc),
        (sc, -tc, one),
        (-sc, -tc, -one),
    ]


__all__ = ["face_directions"]
