"""How a pass clears its target (gl/draw.py): depth is cleared even when the pass does not
write depth, a depth-only clear leaves colour writes on, and works on MRT targets.

Each project draws a fullscreen pass and then a mesh pass into the same target with depth; the
mesh pass's pixels are compared with what must be there.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

import shaderworks as sw

FILL = "#version 330\nout vec4 color;\nvoid main() { color = vec4(0.25, 0.0, 0.0, 1.0); }\n"
FILL_MRT = (
    "#version 330\nlayout(location = 0) out vec4 a;\nlayout(location = 1) out vec4 b;\n"
    "void main() { a = vec4(0.25, 0.0, 0.0, 1.0); b = vec4(0.5); }\n"
)
FLAT_VERTEX = (
    "#version 330\nlayout(location = 0) in vec3 vPosition;\n"
    "void main() { gl_Position = vec4(vPosition.xy * 0.5, 0.5, 1.0); }\n"
)
GREEN = "#version 330\nout vec4 color;\nvoid main() { color = vec4(0.0, 1.0, 0.0, 1.0); }\n"
GREEN_MRT = (
    "#version 330\nlayout(location = 0) out vec4 a;\nlayout(location = 1) out vec4 b;\n"
    "void main() { a = vec4(0.0, 1.0, 0.0, 1.0); b = vec4(1.0); }\n"
)


def _project(folder: Path, toml: str, files: dict[str, str]) -> Path:
    folder.mkdir()
    (folder / "shaderworks.toml").write_text(toml, encoding="utf-8")
    for name, text in files.items():
        (folder / name).write_text(text, encoding="utf-8")
    return folder


def _frame(folder: Path) -> np.ndarray:
    return np.asarray(sw.render_project(folder))


def test_a_fullscreen_first_pass_clears_depth_for_the_mesh_pass(tmp_path: Path) -> None:
    # The fullscreen pass does not write depth (depth_write defaults to false there), but its
    # clear must still reset the depth texture, or the quad behind it is hidden.
    folder = _project(
        tmp_path / "p",
        """
[project]
size = [8, 8]
[targets.t]
depth = true
[[passes]]
fragment = "fill.frag"
target = "t"
clear = [0, 0, 0, 1]
[[passes]]
vertex = "flat.vert"
fragment = "green.frag"
mesh = "quad"
target = "t"
depth_test = true
""",
        {"fill.frag": FILL, "flat.vert": FLAT_VERTEX, "green.frag": GREEN},
    )
    image = _frame(folder)
    assert image.shape[:2] == (8, 8)
    np.testing.assert_allclose(image[2:6, 2:6], [[[0, 1, 0, 1]] * 4] * 4)  # the quad
    np.testing.assert_allclose(image[0, 0], [0.25, 0, 0, 1])  # the fill around it


def test_a_depth_only_clear_keeps_colour_writes_on(tmp_path: Path) -> None:
    # clear = false keeps the colour, clear_depth = true resets depth: the mesh must draw.
    folder = _project(
        tmp_path / "p",
        """
[project]
size = [8, 8]
[targets.t]
depth = true
[[passes]]
fragment = "fill.frag"
target = "t"
[[passes]]
vertex = "flat.vert"
fragment = "green.frag"
mesh = "quad"
target = "t"
clear = false
clear_depth = true
depth_test = true
""",
        {"fill.frag": FILL, "flat.vert": FLAT_VERTEX, "green.frag": GREEN},
    )
    image = _frame(folder)
    np.testing.assert_allclose(image[2:6, 2:6], [[[0, 1, 0, 1]] * 4] * 4)
    np.testing.assert_allclose(image[0, 0], [0.25, 0, 0, 1])


def test_a_depth_only_clear_on_an_mrt_target(tmp_path: Path) -> None:
    folder = _project(
        tmp_path / "p",
        """
[project]
size = [8, 8]
output = "t.b"
[targets.t]
colors = ["a", "b"]
depth = true
[[passes]]
fragment = "fill.frag"
target = "t"
[[passes]]
vertex = "flat.vert"
fragment = "green.frag"
mesh = "quad"
target = "t"
clear = false
clear_depth = true
depth_test = true
""",
        {"fill.frag": FILL_MRT, "flat.vert": FLAT_VERTEX, "green.frag": GREEN_MRT},
    )
    image = _frame(folder)
    np.testing.assert_allclose(image[2:6, 2:6], 1.0)  # the quad's second attachment
    np.testing.assert_allclose(image[0, 0], 0.5)  # the fill's, kept around it


READ_DEPTH = (
    "#version 330\nin vec2 uv;\nuniform sampler2D depth;\nout vec4 color;\n"
    "void main() { color = vec4(texture(depth, uv).r); }\n"
)
COMPARE_DEPTH = (
    "#version 330\nin vec2 uv;\nuniform sampler2DShadow depth;\nout vec4 color;\n"
    "void main() { color = vec4(texture(depth, vec3(uv, 0.8)), texture(depth, vec3(uv, 0.7)),"
    " 0.0, 1.0); }\n"
)


def test_a_depth_input_reads_depths_or_comparisons_as_its_sampler_says(tmp_path: Path) -> None:
    toml = """
[project]
size = [8, 8]
[targets.t]
depth = true
[[passes]]
vertex = "flat.vert"
fragment = "green.frag"
mesh = "quad"
target = "t"
depth_test = true
[[passes]]
fragment = "{fragment}"
inputs = {{ depth = "t.depth" }}
"""
    shaders = {"flat.vert": FLAT_VERTEX, "green.frag": GREEN}
    plain = _project(
        tmp_path / "plain",
        toml.format(fragment="read.frag"),
        {**shaders, "read.frag": READ_DEPTH},
    )
    image = _frame(plain)
    # z_ndc = 0.5 is window depth 0.75 inside the quad; the clear depth 1 outside it
    np.testing.assert_allclose(image[3:5, 3:5, 0], 0.75, atol=1e-6)
    np.testing.assert_allclose(image[0, 0, 0], 1.0)
    shadow = _project(
        tmp_path / "shadow",
        toml.format(fragment="compare.frag"),
        {**shaders, "compare.frag": COMPARE_DEPTH},
    )
    image = _frame(shadow)
    # reference <= depth passes: 0.7 <= 0.75 inside, 0.8 <= 0.75 does not
    np.testing.assert_allclose(image[3:5, 3:5, :2], [[[0.0, 1.0]] * 2] * 2)
    np.testing.assert_allclose(image[0, 0, :2], [1.0, 1.0])
