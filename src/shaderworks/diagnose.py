"""Diagnoses of a finished picture that is almost certainly not what was meant (no GL here).

A render that covered no pixel, or whose every pixel is NaN, is not an error (a pass may be
meant to draw nothing), but exiting without a word leaves the user guessing. These checks
look at the read-back image (and, when the caller counted them, the samples that passed) and
warn with the likely causes.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence

import numpy as np

NOTHING_DRAWN_CAUSES = (
    "the camera does not see the mesh (try --camera, or frame it: eye=0,0,3;target=0,0,0)",
    "the vertex shader's matrices put every vertex outside the clip volume (w <= 0, or a "
    "matrix left at 0)",
    "face culling removed every triangle (--cull none, or flip the winding)",
    "the primitive gives the shaders nothing to draw (a geometry shader that emits nothing, "
    "points of size 0)",
    "the shaders wrote the clear colour itself (change --clear to see)",
)
NAN_CAUSES = (
    "a division by zero or normalize() of a zero vector",
    "sqrt(), log() or pow() of a negative number",
    "a uniform or texture holding NaN or inf",
    "a variable read before it was written",
)


def coverage_warning(
    image: np.ndarray,
    *,
    clear: Sequence[float] | None = None,
    samples: int | None = None,
    what: str = "the render",
    stacklevel: int = 2,
) -> str | None:
    """Warn (``UserWarning``) when ``image`` shows that nothing was drawn; return the text.

    ``image`` is the read-back picture, (H, W, C) or (H, W), float or uint8 (8-bit values
    are compared with the clear colour at 8 bits). It is reported when

    - every pixel is NaN (float images), or
    - no fragment was drawn: ``samples`` (a GL samples-passed count) is 0, or, when the
      caller did not count samples, every pixel equals ``clear`` (RGBA in 0..1).

    ``what`` names the picture in the message (``"pass 'final'"``). Returns None, and warns
    nothing, for any other image.
    """
    text = _diagnose(np.asarray(image), clear, samples, what)
    if text is not None:
        warnings.warn(text, UserWarning, stacklevel=stacklevel)
    return text


def _diagnose(
    image: np.ndarray, clear: Sequence[float] | None, samples: int | None, what: str
) -> str | None:
    if image.size == 0:
        return None
    # all-NaN is rare: look at one pixel before scanning the whole picture
    if image.dtype.kind == "f" and np.isnan(image.flat[0]) and bool(np.isnan(image).all()):
        return f"{what}: every pixel is NaN; likely causes: " + "; ".join(NAN_CAUSES)
    if samples is not None:
        if samples > 0:
            return None
        return f"{what}: no fragment was drawn; likely causes: " + "; ".join(
            NOTHING_DRAWN_CAUSES[:4]
        )
    if clear is None or not _all_equal(image, clear):
        return None
    shown = ",".join(f"{c:g}" for c in clear)
    return (
        f"{what}: every pixel is the clear colour ({shown}): nothing was drawn, it seems; "
        "likely causes: " + "; ".join(NOTHING_DRAWN_CAUSES)
    )


def _all_equal(image: np.ndarray, clear: Sequence[float]) -> bool:
    """Whether every pixel of ``image`` is the clear colour (its first C components)."""
    pixels = image.reshape(image.shape[0], image.shape[1], -1) if image.ndim >= 2 else image
    if pixels.ndim != 3:
        return False
    channels = pixels.shape[-1]
    colour = np.asarray(list(clear)[:channels], dtype=np.float64)
    if colour.size != channels:
        return False
    if image.dtype == np.uint8:
        colour = np.round(np.clip(colour, 0.0, 1.0) * 255.0)
        expected = colour.astype(np.uint8)
    else:
        expected = colour.astype(pixels.dtype)
    # a cheap first look: most pictures differ from the clear colour in their centre
    centre = pixels[pixels.shape[0] // 2, pixels.shape[1] // 2]
    if not np.array_equal(centre, expected):
        return False
    return bool((pixels == expected).all())


__all__ = ["NAN_CAUSES", "NOTHING_DRAWN_CAUSES", "coverage_warning"]
