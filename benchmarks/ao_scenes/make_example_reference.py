"""Precompute the ``ssao-vs-reference`` example's ``reference.png``: the ray-traced
accessibility (shaderworks.reference.ambient_occlusion, 1024 cosine rays per pixel) of the
example's own G-buffer view and R, 8-bit grey, the background white.

Run: ``.venv/bin/python benchmarks/ao_scenes/make_example_reference.py`` (after changing the
example's camera, mesh, G-buffer size or Radius).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from shaderworks.io.writers import write_image
from shaderworks.project.runner import ProjectRunner
from shaderworks.project.views import view_of
from shaderworks.reference import ambient_occlusion

EXAMPLE = Path(__file__).resolve().parents[2] / "src" / "shaderworks" / "examples"
FOLDER = EXAMPLE / "ssao-vs-reference"
RAYS = 1024


def main() -> None:
    runner = ProjectRunner.open(FOLDER)
    radius = float(runner.project.uniforms["Radius"])
    view = view_of(runner, passes=["gbuffer"])
    result = ambient_occlusion(view, radius, rays=RAYS)
    grey = np.nan_to_num(result.accessibility, nan=1.0)
    rgba = np.dstack([grey, grey, grey, np.ones_like(grey)])
    write_image(FOLDER / "reference.png", rgba)
    print(f"{FOLDER / 'reference.png'}: {view.size[0]}x{view.size[1]}, R = {radius}, {RAYS} rays")


if __name__ == "__main__":
    main()
