"""The GPU ambient-occlusion bake (issue 12, slides 51-53) against closed forms and the
ray-traced reference.

Closed forms: a convex mesh never occludes itself; a point under a wide plate at height h
with feeler length R (h < R < plate) is occluded exactly for the directions with
cos(theta) >= h / R, so A = (h / R)^2, whatever lies beyond (a second plate farther out,
which is what a plain depth map from outside would have seen); the floor centre of a
square well sees the sky through the square opening only (the differential-area to
rectangle form factor). Then the vase against ``ambient_occlusion_points``, seeds, the
light map and the CLI round trip.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from shaderworks.bake import bake_ao, save_baked, save_lightmap, sphere_directions
from shaderworks.bake.ao import probe_points
from shaderworks.bake.meshes import well_block
from shaderworks.cli.main import main
from shaderworks.errors import InputError
from shaderworks.scene.mesh import Mesh, load_mesh


def _quad(center: tuple[float, float, float], half: float, up: bool, k: int) -> tuple:
    """A horizontal (2 half)^2 square of k x k cells at ``center``, facing +y or -y."""
    s = np.linspace(-half, half, k + 1)
    x, z = np.meshgrid(s, s)
    pos = np.stack([x.ravel(), np.zeros(x.size), z.ravel()], 1) + center
    i = np.arange(k)
    a = (i[:, None] * (k + 1) + i[None, :]).ravel()
    b, c, d = a + 1, a + k + 2, a + k + 1
    # a -> b is +x, a -> d is +z: (b - a) x (d - a) = -y, so (a, d, c) faces up
    tris = np.concatenate([np.stack([a, d, c], 1), np.stack([a, c, b], 1)])
    if not up:
        tris = tris[:, ::-1]
    nrm = np.tile([0.0, 1.0 if up else -1.0, 0.0], (len(pos), 1))
    return pos, nrm, tris


def _plates(heights: tuple[float, ...], half: float = 2.0) -> tuple[Mesh, int]:
    """A ground square facing up and thin plates (both faces) above it; the ground's
    centre vertex index."""
    parts = [_quad((0.0, 0.0, 0.0), half, True, 8)]
    for h in heights:
        parts.append(_quad((0.0, h, 0.0), half, False, 2))
        parts.append(_quad((0.0, h, 0.0), half, True, 2))
    offsets = np.cumsum([0] + [len(p[0]) for p in parts[:-1]])
    mesh = Mesh(
        np.concatenate([p[0] for p in parts]),
        np.concatenate([p[1] for p in parts]),
        np.zeros((sum(len(p[0]) for p in parts), 2)),
        np.concatenate([p[2] + o for p, o in zip(parts, offsets, strict=True)]),
        name="plates",
    )
    centre = 4 * 9 + 4  # row 4, column 4 of the ground's 9 x 9 vertices
    assert np.allclose(mesh.positions[centre], 0.0)
    return mesh, centre


def test_directions_cover_the_sphere_evenly_and_follow_the_seed() -> None:
    dirs = sphere_directions(1024, seed=3)
    np.testing.assert_allclose(np.linalg.norm(dirs, axis=1), 1.0, atol=1e-12)
    # even: the mean of a uniform set is near 0 and every hemisphere holds about half
    assert np.linalg.norm(dirs.mean(axis=0)) < 2e-3
    for axis in np.eye(3):
        assert abs((dirs @ axis > 0).mean() - 0.5) < 0.01
    np.testing.assert_array_equal(dirs, sphere_directions(1024, seed=3))
    assert not np.allclose(dirs, sphere_directions(1024, seed=4))


def test_a_convex_mesh_is_open_everywhere() -> None:
    baked = bake_ao(load_mesh("sphere", segments=24), radius=10.0, directions=64)
    np.testing.assert_array_equal(baked.accessibility, 1.0)


def test_the_feeler_length_limits_occlusion_to_the_nearest_layer() -> None:
    """Under a plate at h = 0.3 (a second at 1.0): A = 1 for R < h, (h / R)^2 for R above
    it while the far plate is out of reach (a depth map from outside would see only that
    one, and call the point open)."""
    mesh, centre = _plates((0.3, 1.0))
    values = {}
    for radius in (0.2, 0.5, 0.8):
        baked = bake_ao(mesh, radius=radius, directions=128)
        values[radius] = float(baked.accessibility[centre])
    assert values[0.2] == 1.0
    # the bake against the exact answer for its own 128 directions (one within a texel of
    # the cone's edge may flip: 0.02), and that answer against the closed form
    for radius in (0.5, 0.8):
        assert values[radius] == pytest.approx(_under_plate(0.3, radius, 128), abs=0.03)
        assert _under_plate(0.3, radius, 1024) == pytest.approx((0.3 / radius) ** 2, abs=0.01)
    # only the near plate matters: the same with the far plate taken away
    near_only, _ = _plates((0.3,))
    alone = bake_ao(near_only, radius=0.5, directions=128)
    assert float(alone.accessibility[centre]) == pytest.approx(values[0.5], abs=0.02)


def _under_plate(height: float, radius: float, directions: int, seed: int = 0) -> float:
    """The bake's estimator, exactly, for a point under an endless plate: the directions
    d of the bake, weight max(0, d.y), open unless the plate is within R (d.y >= h / R)."""
    d = sphere_directions(directions, seed)
    weight = np.maximum(d[:, 1], 0.0)
    return float((weight * (d[:, 1] < height / radius)).sum() / weight.sum())


def test_more_layers_than_slots_bake_again_with_room_for_all() -> None:
    """Twenty plates (41 layers with the ground, the first guess holds 16): a texel that
    lost layers would lose the nearest plate at random; the bake notices and redoes it."""
    mesh, centre = _plates(tuple(0.3 + 0.05 * i for i in range(20)))
    steps: list[tuple[int, int]] = []
    baked = bake_ao(mesh, radius=0.5, directions=128, progress=lambda *a: steps.append(a))
    assert steps[-1] == (256, 256)  # two rounds of 128 directions
    expected = _under_plate(0.3, 0.5, 128)
    assert float(baked.accessibility[centre]) == pytest.approx(expected, abs=0.03)


def _square_form_factor(side: float, height: float) -> float:
    """Cosine-weighted share of the hemisphere seen through a square of ``side`` centred
    ``height`` above the point (four corner rectangles of the classical form factor)."""
    x = y = side / 2 / height
    corner = (
        x / math.sqrt(1 + x * x) * math.atan(y / math.sqrt(1 + x * x))
        + y / math.sqrt(1 + y * y) * math.atan(x / math.sqrt(1 + y * y))
    ) / (2 * math.pi)
    return 4 * corner


def test_a_vertex_at_the_bottom_of_a_well_sees_only_the_opening() -> None:
    mesh = well_block(subdivisions=6, depth=0.75)
    floor_centre = np.flatnonzero(
        np.all(np.isclose(mesh.positions, [0.0, -0.75, 0.0]), axis=1)
        & np.isclose(mesh.normals[:, 1], 1.0)
    )
    assert len(floor_centre) == 1
    top = np.flatnonzero(np.isclose(mesh.positions[:, 1], 0.0) & np.isclose(mesh.normals[:, 1], 1))
    far = bake_ao(mesh, radius=10.0, directions=512)
    expected = _square_form_factor(0.4, 0.75)  # about 0.083
    assert float(far.accessibility[floor_centre[0]]) == pytest.approx(expected, abs=0.03)
    # the walls are 0.2 away: a shorter feeler does not reach them
    near = bake_ao(mesh, radius=0.15, directions=64)
    assert float(near.accessibility[floor_centre[0]]) == 1.0
    # nothing rises above the top face
    np.testing.assert_array_equal(far.accessibility[top], 1.0)


def test_the_vase_matches_the_ray_traced_reference() -> None:
    from shaderworks.reference import ambient_occlusion_points

    mesh = load_mesh("vase", segments=32, rings=64)
    radius = 0.5
    baked = bake_ao(mesh, radius=radius, directions=64, resolution=256)
    reference, _ = ambient_occlusion_points(
        mesh, probe_points(mesh), mesh.normals, radius, rays=128, seed=1
    )
    error = baked.accessibility - reference
    assert reference.min() < 0.5  # the inside of the vase is well occluded: a real test
    assert np.abs(error).mean() <= 0.05
    assert abs(error.mean()) <= 0.02  # no bias either way


def test_a_seed_gives_the_same_bake_and_another_seed_a_close_one() -> None:
    mesh = load_mesh("knot", segments=64, tube_segments=12)
    a = bake_ao(mesh, radius=0.6, directions=32, seed=5, resolution=256)
    b = bake_ao(mesh, radius=0.6, directions=32, seed=5, resolution=256)
    c = bake_ao(mesh, radius=0.6, directions=32, seed=6, resolution=256)
    np.testing.assert_array_equal(a.accessibility, b.accessibility)
    np.testing.assert_array_equal(a.directions, b.directions)
    assert not np.array_equal(a.accessibility, c.accessibility)
    assert np.abs(a.accessibility - c.accessibility).mean() < 0.08


def test_the_light_map_agrees_with_the_vertices() -> None:
    mesh = load_mesh("knot", segments=96, tube_segments=16)
    baked = bake_ao(mesh, radius=0.6, directions=64, resolution=256, lightmap=128)
    assert baked.lightmap is not None and baked.lightmap.shape == (128, 128)
    assert np.isfinite(baked.lightmap).all()  # the knot's UVs fill [0, 1]^2
    # row 0 is v = 1 (image order); sample at the vertices' own UVs
    size = 128
    col = np.clip((mesh.uvs[:, 0] * size).astype(int), 0, size - 1)
    row = np.clip(((1.0 - mesh.uvs[:, 1]) * size).astype(int), 0, size - 1)
    at_vertices = baked.lightmap[row, col]
    flipped = baked.lightmap[size - 1 - row, col]
    match = np.abs(at_vertices - baked.accessibility).mean()
    assert match < 0.04
    assert np.abs(flipped - baked.accessibility).mean() > 2 * match


def test_bad_input_is_refused() -> None:
    with pytest.raises(InputError, match="radius must be a positive"):
        bake_ao("knot", radius=0.0)
    with pytest.raises(InputError, match="radius must be a positive"):
        bake_ao("knot", radius=float("inf"))
    with pytest.raises(InputError, match="directions: 0 is below 1"):
        bake_ao("knot", radius=1.0, directions=0)
    with pytest.raises(InputError, match="no UVs"):
        bake_ao(well_block(subdivisions=1), radius=1.0, directions=1, lightmap=64)
    with pytest.raises(InputError, match="UVs overlap"):
        bake_ao("cube", radius=1.0, directions=1, lightmap=64)


def _cli(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


def test_cli_bakes_saves_and_the_mesh_loads_back(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "baked.ply"
    code, stdout, err = _cli(
        capsys,
        "ao-bake",
        "knot",
        "--radius",
        "0.6",
        "--directions",
        "16",
        "--resolution",
        "128",
        "--lightmap",
        "64",
        "-o",
        str(out),
    )
    assert code == 0, err
    assert "16 directions" in stdout and "wrote" in stdout
    loaded = load_mesh(out)
    expected = bake_ao("knot", radius=0.6, directions=16, resolution=128)
    assert loaded.colors is not None and loaded.vertex_count == expected.mesh.vertex_count
    np.testing.assert_allclose(loaded.colors[:, 0], expected.accessibility, atol=0.5 / 255 + 1e-6)
    np.testing.assert_allclose(loaded.colors[:, 3], 1.0)
    np.testing.assert_allclose(loaded.normals, expected.mesh.normals, atol=1e-6)
    lightmap = tmp_path / "baked_lightmap.png"
    from PIL import Image

    assert Image.open(lightmap).size == (64, 64)
    # GLB keeps the colours too, and the Python savers write the same
    glb = save_baked(expected, tmp_path / "baked.glb")
    np.testing.assert_allclose(load_mesh(glb).colors[:, 0], loaded.colors[:, 0], atol=1e-6)
    with pytest.raises(InputError, match="no light map"):
        save_lightmap(expected, tmp_path / "x.png")


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--radius", "0"], "--radius must be above 0"),
        (["--radius", "-1"], "--radius must be above 0"),
        (["--radius", "1", "--directions", "0"], "--directions must be between 1"),
        (["--radius", "1", "-o", "baked.obj"], "cannot write a baked mesh as '.obj'"),
        (["--radius", "1", "--lightmap-output", "x.png"], "without --lightmap"),
        (["--radius", "1", "--lightmap", "64", "--lightmap-output", "x.gif"], "one image"),
        ([], "required: --radius"),
    ],
)
def test_cli_bad_input_exits_2(
    capsys: pytest.CaptureFixture[str], args: list[str], message: str
) -> None:
    code, _, err = _cli(capsys, "ao-bake", "knot", *args)
    assert code == 2 and message in err and "Traceback" not in err


def test_cli_light_map_of_a_mesh_with_overlapping_uvs_exits_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "cube.ply"
    code, _, err = _cli(
        capsys, "ao-bake", "cube", "--radius", "1", "--lightmap", "32", "-o", str(out)
    )
    assert code == 2 and "UVs overlap" in err and not out.exists()
