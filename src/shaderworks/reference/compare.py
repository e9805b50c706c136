"""How close two images are: MAE, RMSE, PSNR and a per-pixel difference."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import InputError


@dataclass(frozen=True, eq=False)
class ImageComparison:
    """Errors over the compared pixels (finite in both images and inside the mask).

    ``mae``, ``rmse`` and ``max_abs`` are over every compared value (pixels x channels);
    ``psnr`` is in dB for a peak of 1.0 (inf for identical images); ``count`` is the
    number of compared pixels; ``diff`` (H, W) the mean absolute error over the channels
    of each pixel, NaN where not compared.
    """

    mae: float
    rmse: float
    psnr: float
    max_abs: float
    count: int
    diff: np.ndarray

    def summary(self) -> str:
        """One line: ``MAE ... RMSE ... PSNR ... dB max ... over N pixels``."""
        psnr = "inf" if math.isinf(self.psnr) else f"{self.psnr:.2f}"
        return (
            f"MAE {self.mae:.6g}  RMSE {self.rmse:.6g}  PSNR {psnr} dB  "
            f"max {self.max_abs:.6g}  over {self.count} pixels"
        )


def _as_image(a: Any, what: str) -> np.ndarray:
    arr = np.asarray(a, dtype=np.float64)
    if arr.ndim == 2:
        arr = arr[..., None]
    if arr.ndim != 3:
        raise InputError(f"{what} must be an (H, W) or (H, W, C) image, got shape {arr.shape}")
    return arr


def compare_images(a: Any, b: Any, *, mask: Any = None) -> ImageComparison:
    """Compare images ``a`` and ``b`` of one size ((H, W) or (H, W, C), same C).

    ``mask`` (H, W) bool limits the comparison; pixels with a NaN or infinity in either
    image are left out too (the reference's uncovered pixels are NaN).
    """
    x, y = _as_image(a, "the first image"), _as_image(b, "the second image")
    if x.shape[:2] != y.shape[:2]:
        raise InputError(
            f"the images differ in size: {x.shape[1]}x{x.shape[0]} and {y.shape[1]}x{y.shape[0]}",
            hint="compare renders of the same size",
        )
    if x.shape[2] != y.shape[2]:
        channels = min(x.shape[2], y.shape[2])
        if channels == 1 or {x.shape[2], y.shape[2]} != {3, 4}:
            raise InputError(
                f"the images differ in channels: {x.shape[2]} and {y.shape[2]}",
                hint="compare images with the same channels (e.g. both RGBA)",
            )
        x, y = x[..., :channels], y[..., :channels]  # RGB against RGBA: the colours
    keep = np.isfinite(x).all(axis=2) & np.isfinite(y).all(axis=2)
    if mask is not None:
        m = np.asarray(mask)
        if m.shape != keep.shape:
            raise InputError(f"the mask's shape {m.shape} is not the images' {keep.shape}")
        keep &= m.astype(bool)
    count = int(keep.sum())
    if count == 0:
        raise InputError(
            "no pixel to compare: the mask is empty or every pixel is NaN in one image",
            hint="check the mask (e.g. --mask alpha needs alpha > 0 somewhere)",
        )
    err = np.abs(x - y)
    values = err[keep]
    mse = float(np.mean(values**2))
    diff = np.full(keep.shape, np.nan, np.float32)
    diff[keep] = err[keep].mean(axis=1)
    return ImageComparison(
        mae=float(values.mean()),
        rmse=math.sqrt(mse),
        psnr=math.inf if mse == 0.0 else 10.0 * math.log10(1.0 / mse),
        max_abs=float(values.max()),
        count=count,
        diff=diff,
    )
