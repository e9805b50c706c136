"""The ray-traced reference (issue 12) against GL and against closed forms.

Primary hits are checked against a G-buffer the GL pipeline renders of the same project;
ambient occlusion against configurations with exact answers (open plane, closed sphere, a
square occluder's form factor, the feeler length); refraction against an analytic sphere
(path 2 r cos(theta_t), the deviation 2 (theta_i - theta_t), the Fresnel equations in their
angle form) and a glass cube's total internal reflection; sample_cube against GL's own
samplerCube lookups.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from shaderworks.errors import InputError, MeshError
from shaderworks.project.runner import ProjectRunner
from shaderworks.project.views import view_of
from shaderworks.reference import (
    SceneObject,
    Sphere,
    View,
    ambient_occlusion,
    ambient_occlusion_points,
    camera_rays,
    compare_images,
    primary_hits,
    refract_rays,
    refraction,
    sample_cube,
)
from shaderworks.scene.camera import Camera, transform
from shaderworks.scene.mesh import load_mesh

# -- primary hits against the GL G-buffer -----------------------------------------------------

GBUFFER_VERT = """#version 330 core
layout(location = 0) in vec3 vPosition;
layout(location = 1) in vec3 vNormal;
uniform mat4 ModelToWorldMatrix;
uniform mat4 ViewProjectionMatrix;
uniform mat3 ModelNormalMatrix;
out vec3 worldPosition;
out vec3 worldNormal;
void main() {
    vec4 p = ModelToWorldMatrix * vec4(vPosition, 1.0);
    worldPosition = p.xyz;
    worldNormal = ModelNormalMatrix * vNormal;
    gl_Position = ViewProjectionMatrix * p;
}
"""

GBUFFER_FRAG = """#version 330 core
in vec3 worldPosition;
in vec3 worldNormal;
uniform float ObjectId;
layout(location = 0) out vec4 position;
layout(location = 1) out vec4 normal;
layout(location = 2) out vec4 info;
void main() {
    position = vec4(worldPosition, 1.0);
    normal = vec4(normalize(worldNormal), 1.0);
    info = vec4(ObjectId, float(gl_PrimitiveID), 0.0, 1.0);
}
"""

GBUFFER_TOML = """
[project]
name = "reference-gbuffer"
size = [96, 72]
output = "g.position"

[camera]
eye = [0.6, 1.6, 3.4]
target = [0.0, 0.1, 0.0]
fov = 45
near = 0.5
far = 20

[targets.g]
colors = { position = "rgba32f", normal = "rgba32f", info = "rgba32f" }
depth = true

[[passes]]
name = "torus"
vertex = "g.vert"
fragment = "g.frag"
mesh = "torus"
model = { translate = [-0.45, 0.0, 0.0], rotate = [60, 20, 0], scale = [1.0, 0.8, 1.2] }
target = "g"
uniforms = { ObjectId = 0.0 }

[[passes]]
name = "sphere"
vertex = "g.vert"
fragment = "g.frag"
mesh = "sphere"
model = { translate = [0.8, 0.3, 0.4], scale = 0.55 }
target = "g"
uniforms = { ObjectId = 1.0 }
"""


@pytest.fixture
def gbuffer_project(tmp_path: Path) -> Path:
    folder = tmp_path / "gbuffer"
    folder.mkdir()
    (folder / "g.vert").write_text(GBUFFER_VERT)
    (folder / "g.frag").write_text(GBUFFER_FRAG)
    (folder / "shaderworks.toml").write_text(GBUFFER_TOML)
    return folder


def test_primary_hits_agree_with_the_gl_gbuffer(gl, gbuffer_project: Path) -> None:
    runner = ProjectRunner.open(gbuffer_project)
    runner.run_frame(0)
    position = np.asarray(runner.read("g.position"))
    normal = np.asarray(runner.read("g.normal"))
    info = np.asarray(runner.read("g.info"))
    depth = np.asarray(runner.read("g.depth"))[..., 0]
    assert gl.error == "GL_NO_ERROR"

    view = view_of(runner)
    assert [o.mesh.name for o in view.objects] == ["torus", "sphere"]
    hits = primary_hits(view)
    gl_covered = position[..., 3] > 0.5
    both = gl_covered & hits.covered
    # coverage: the same pixels but for a few along silhouettes
    assert both.sum() > 0.3 * gl_covered.size
    assert (gl_covered != hits.covered).sum() <= 0.01 * gl_covered.sum()

    lo = np.nanmin(hits.position.reshape(-1, 3), axis=0)
    hi = np.nanmax(hits.position.reshape(-1, 3), axis=0)
    scale = float(np.linalg.norm(hi - lo))
    err = np.linalg.norm(hits.position[both] - position[both][:, :3], axis=1)
    assert np.mean(err <= 1e-3 * scale) >= 0.99, np.quantile(err, [0.5, 0.99])
    cos = np.einsum("ij,ij->i", hits.normal[both], normal[both][:, :3])
    assert np.mean(cos >= 1.0 - 1e-4) >= 0.99, np.quantile(cos, [0.01, 0.5])
    assert np.mean(np.abs(hits.depth[both] - depth[both]) <= 1e-5) >= 0.99
    assert np.mean(hits.object[both] == np.rint(info[both][:, 0])) >= 0.99
    assert np.mean(hits.triangle[both] == np.rint(info[both][:, 1])) >= 0.98
    # the camera-space position is the world position seen by the view matrix
    v = view.camera.view_matrix().astype(np.float64)
    again = hits.position[both] @ v[:3, :3].T + v[:3, 3]
    np.testing.assert_allclose(hits.view_position[both], again, atol=1e-9)
    assert np.isnan(hits.position[~hits.covered]).all()
    assert (hits.object[~hits.covered] == -1).all()


def test_sw_reference_is_reachable_from_the_package() -> None:
    import shaderworks as sw

    assert sw.reference.ambient_occlusion is ambient_occlusion
    assert sw.reference.refraction is refraction


def test_camera_rays_are_unit_and_run_from_the_top_row_down() -> None:
    camera = Camera(eye=(0.0, 0.0, 3.0), fov_y=60.0, near=0.25)
    origins, directions = camera_rays(camera, (8, 6))
    assert origins.shape == directions.shape == (6, 8, 3)
    np.testing.assert_allclose(np.linalg.norm(directions, axis=2), 1.0, atol=1e-12)
    assert directions[0, 4, 1] > 0 > directions[-1, 4, 1]  # row 0 looks up
    assert directions[3, 0, 0] < 0 < directions[3, -1, 0]  # column 0 looks left
    # origins on the near plane (z = 3 - 0.25 in world, the camera looks down -z)
    np.testing.assert_allclose(origins[..., 2], 2.75, atol=1e-9)
    # the top row's pixel centres lie at ndc y = 1 - 1/6; the middle column at ndc x = 1/8
    up = directions[0, 4, 1] / -directions[0, 4, 2]
    right = directions[0, 4, 0] / -directions[0, 4, 2]
    assert up == pytest.approx((1 - 1 / 6) * math.tan(math.radians(30)), abs=1e-6)  # float32 P
    assert right == pytest.approx(1 / 8 * math.tan(math.radians(30)) * 8 / 6, abs=1e-6)


def test_without_embree_the_reference_warns_and_casts_with_trimesh(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    import sys

    from shaderworks.reference import scene as scene_module

    monkeypatch.setitem(sys.modules, "trimesh.ray.ray_pyembree", None)  # import fails
    monkeypatch.setattr(scene_module, "_warned_no_embree", False)
    objects = [SceneObject(load_mesh("sphere", segments=16))]
    view = View(tuple(objects), Camera(), (12, 10))
    try:
        import rtree  # noqa: F401
    except ImportError:  # trimesh's own caster needs it: without both, a clear error
        with pytest.raises(InputError, match="neither embreex nor rtree"):
            primary_hits(view)
        return
    with pytest.warns(RuntimeWarning, match="embreex is not installed"):
        slow = primary_hits(view)
    monkeypatch.undo()
    fast = primary_hits(view)
    np.testing.assert_array_equal(slow.covered, fast.covered)
    np.testing.assert_allclose(slow.position[slow.covered], fast.position[fast.covered], atol=1e-9)


# -- ambient occlusion -----------------------------------------------------------------------

PLANE = load_mesh("plane")  # [-1, 1]^2 in z = 0, normal +z
UP = [[0.0, 0.0, 1.0]]


def _square_accessibility(half: float, height: float) -> float:
    """1 - the cosine-weighted form factor of a parallel square (half side ``half``)
    centred ``height`` above the point: four corner rectangles of the standard formula."""
    x = y = half / height
    corner = (
        x / math.sqrt(1 + x * x) * math.atan(y / math.sqrt(1 + x * x))
        + y / math.sqrt(1 + y * y) * math.atan(x / math.sqrt(1 + y * y))
    ) / (2 * math.pi)
    return 1.0 - 4.0 * corner


def _floor_and_square(height: float = 1.0, half: float = 0.5) -> list[SceneObject]:
    return [
        SceneObject(PLANE, transform(scale=50.0)),
        SceneObject(PLANE, transform(translate=(0.0, 0.0, height), scale=half)),
    ]


def test_ao_open_plane_is_one_and_a_closed_sphere_zero() -> None:
    a, err = ambient_occlusion_points(
        SceneObject(PLANE, transform(scale=10)), [[0.2, 0.1, 0]], UP, 5.0
    )
    assert a.tolist() == [1.0] and err.tolist() == [0.0]
    points = [[0.0, 0.0, 0.0], [0.3, -0.2, 0.1]]
    normals = [[0.0, 1.0, 0.0], [1.0, 1.0, 0.0]]
    a, err = ambient_occlusion_points(load_mesh("sphere"), points, normals, 10.0, rays=128)
    assert a.tolist() == [0.0, 0.0] and err.tolist() == [0.0, 0.0]


def test_ao_under_a_square_meets_the_form_factor() -> None:
    expected = _square_accessibility(0.5, 1.0)  # about 0.76
    scene = _floor_and_square()
    for seed in range(3):
        a, err = ambient_occlusion_points(scene, [[0, 0, 0]], UP, 40.0, rays=1024, seed=seed)
        assert abs(a[0] - expected) <= 3 * err[0], (a, err, expected)
        assert 0.005 < err[0] < 0.02
    # off-centre too: the square seen from under one of its corners
    x = 2.0 / 1.5  # a 2 x 2 square 1.5 up, the point under its corner: one corner rectangle
    corner = (x / math.sqrt(1 + x * x) * math.atan(x / math.sqrt(1 + x * x))) / math.pi
    a, err = ambient_occlusion_points(
        _floor_and_square(1.5, 1.0), [[1.0, 1.0, 0.0]], UP, 40.0, rays=1024
    )
    assert abs(a[0] - (1.0 - corner)) <= 3 * err[0]


def test_ao_stderr_shrinks_like_one_over_sqrt_n_and_bounds_the_spread() -> None:
    scene = _floor_and_square()
    point = np.zeros((1, 3))
    errors = {}
    for rays in (64, 256, 1024):
        values = [
            ambient_occlusion_points(scene, point, UP, 40.0, rays=rays, seed=s) for s in range(12)
        ]
        estimates = np.array([v[0][0] for v in values])
        errors[rays] = float(np.mean([v[1][0] for v in values]))
        # stratified sampling: the real spread is no larger than the reported error
        assert estimates.std() <= errors[rays] * 1.1
    assert errors[64] / errors[256] == pytest.approx(2.0, rel=0.15)
    assert errors[256] / errors[1024] == pytest.approx(2.0, rel=0.15)


def test_ao_is_seeded_and_the_radius_limits_occlusion() -> None:
    scene = _floor_and_square()
    points = np.array([[0.0, 0.0, 0.0], [0.3, 0.2, 0.0], [2.0, 0.0, 0.0]])
    normals = np.tile(UP, (3, 1))
    a1, _ = ambient_occlusion_points(scene, points, normals, 40.0, rays=64, seed=7)
    a2, _ = ambient_occlusion_points(scene, points, normals, 40.0, rays=64, seed=7)
    a3, _ = ambient_occlusion_points(scene, points, normals, 40.0, rays=64, seed=8)
    assert a1.tolist() == a2.tolist() and a1.tolist() != a3.tolist()
    # the square is 1 above the floor: a feeler of 0.99 never reaches it
    short, err = ambient_occlusion_points(scene, points, normals, 0.99, rays=256)
    assert short.tolist() == [1.0, 1.0, 1.0] and err.tolist() == [0.0, 0.0, 0.0]
    reach, _ = ambient_occlusion_points(scene, points, normals, 1.2, rays=256)
    assert reach[0] < 1.0


def test_ao_split_across_processes_matches_one_process(monkeypatch: pytest.MonkeyPatch) -> None:
    from shaderworks.reference import ao

    monkeypatch.setattr(ao, "BLOCK_RAYS", 64 * 5)  # five points per block: several blocks
    rng = np.random.default_rng(3)
    points = np.column_stack([rng.uniform(-1, 1, (40, 2)), np.zeros(40)])
    normals = np.tile(UP, (40, 1))
    scene = _floor_and_square()
    one = ambient_occlusion_points(scene, points, normals, 3.0, rays=64, seed=5, workers=1)
    two = ambient_occlusion_points(scene, points, normals, 3.0, rays=64, seed=5, workers=2)
    np.testing.assert_array_equal(one[0], two[0])
    np.testing.assert_array_equal(one[1], two[1])
    assert len(set(one[0].tolist())) > 5


def test_ao_workers_do_not_run_an_unguarded_script_again(tmp_path: Path) -> None:
    """A script without ``if __name__ == "__main__":`` splits across spawned workers and
    runs once (spawn would otherwise import it again in every worker)."""
    import subprocess
    import sys

    script = tmp_path / "unguarded.py"
    script.write_text(
        "import numpy as np\n"
        "from shaderworks.reference import ao\n"
        "from shaderworks.scene.mesh import load_mesh\n"
        "ao.BLOCK_RAYS = 8\n"  # one point per block: six blocks for two workers
        "print('start', flush=True)\n"
        "pts = np.column_stack([np.linspace(-0.5, 0.5, 6), np.zeros(6), np.zeros(6)])\n"
        "up = np.tile([0, 0, 1.0], (6, 1))\n"
        "a, _ = ao.ambient_occlusion_points(load_mesh('plane'), pts, up, 1.0, rays=8, workers=2)\n"
        "print('done', a.tolist())\n"
    )
    result = subprocess.run(
        [sys.executable, str(script)], capture_output=True, text=True, timeout=120
    )
    assert result.returncode == 0, result.stderr
    assert result.stdout.split("\n")[:2] == ["start", "done [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]"]
    assert "worker processes failed" not in result.stderr


def test_ao_of_a_view_matches_the_points_and_masks_the_background() -> None:
    scene = _floor_and_square(0.6, 0.4)
    view = View(tuple(scene), Camera(eye=(0.0, -2.5, 2.0), target=(0, 0, 0.3)), (24, 18))
    result = ambient_occlusion(view, 2.0, rays=32, seed=1)
    hits = primary_hits(view)
    assert (result.covered == hits.covered).all()
    assert np.isnan(result.accessibility[~result.covered]).all()
    n = hits.normal[hits.covered]
    eye = np.asarray(view.camera.eye)
    flip = np.einsum("ij,ij->i", n, eye - hits.position[hits.covered]) < 0
    n[flip] *= -1
    a, _ = ambient_occlusion_points(scene, hits.position[hits.covered], n, 2.0, rays=32, seed=1)
    np.testing.assert_allclose(result.accessibility[result.covered], a, atol=1e-6)
    assert a.min() < 0.9 and a.max() == 1.0


@pytest.mark.parametrize("radius", [0.0, -1.0, float("nan"), float("inf")])
def test_ao_refuses_a_bad_radius(radius: float) -> None:
    with pytest.raises(InputError, match="radius must be a positive"):
        ambient_occlusion_points(PLANE, [[0, 0, 0]], UP, radius)


# -- refraction ------------------------------------------------------------------------------


def _random_sphere_rays(n: int, center: np.ndarray, r: float, seed: int = 0):
    """Rays from random points on a far sphere aimed at random points within the sphere's
    disc as seen from there (the impact parameter up to 0.999 r)."""
    rng = np.random.default_rng(seed)
    start = rng.normal(size=(n, 3))
    start = center + 6.0 * r * start / np.linalg.norm(start, axis=1, keepdims=True)
    aim = rng.normal(size=(n, 3))
    aim -= np.einsum("ij,ij->i", aim, start - center)[:, None] * (start - center) / (6 * r) ** 2
    aim *= (0.999 * r * np.sqrt(rng.uniform(size=n)) / np.linalg.norm(aim, axis=1))[:, None]
    d = center + aim - start
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    impact = np.linalg.norm(np.cross(center - start, d), axis=1)  # the line's distance
    return start, d, impact


def test_refraction_through_a_sphere_is_exact() -> None:
    center, r, ior = np.array([0.3, -0.2, 0.5]), 0.7, 1.5
    origins, dirs, impact = _random_sphere_rays(500, center, r)
    res = refract_rays(Sphere(tuple(center), r), origins, dirs, ior=ior)
    assert res.hit.all() and not res.tir.any() and (res.interfaces == 2).all()
    sin_i = impact / r
    theta_i = np.arcsin(sin_i)
    theta_t = np.arcsin(sin_i / ior)
    np.testing.assert_allclose(res.path_length, 2 * r * np.cos(theta_t), atol=1e-5)
    # the exit direction: the ray turned by 2 (theta_i - theta_t) towards the centre
    towards = center - origins
    towards -= np.einsum("ij,ij->i", towards, dirs)[:, None] * dirs
    towards /= np.linalg.norm(towards, axis=1, keepdims=True)
    dev = 2 * (theta_i - theta_t)
    expected = np.cos(dev)[:, None] * dirs + np.sin(dev)[:, None] * towards
    np.testing.assert_allclose(res.exit_direction, expected, atol=1e-9)
    np.testing.assert_allclose(np.linalg.norm(res.exit_point - center, axis=1), r, atol=1e-9)
    # Fresnel: the angle form of the equations, not the cosine form the code uses
    rs = np.sin(theta_i - theta_t) / np.sin(theta_i + theta_t)
    rp = np.tan(theta_i - theta_t) / np.tan(theta_i + theta_t)
    np.testing.assert_allclose(res.fresnel, (rs**2 + rp**2) / 2, rtol=1e-9, atol=1e-12)
    # the mirror direction at the entry
    n = (res.entry_point - center) / r
    np.testing.assert_allclose(
        res.reflect_direction, dirs - 2 * np.einsum("ij,ij->i", dirs, n)[:, None] * n, atol=1e-12
    )


def test_refraction_through_a_mesh_sphere_is_close_to_the_analytic_one() -> None:
    origins, dirs, impact = _random_sphere_rays(300, np.zeros(3), 1.0, seed=2)
    res = refract_rays(load_mesh("sphere", segments=128), origins, dirs, ior=1.33)
    exact = refract_rays(Sphere(), origins, dirs, ior=1.33)
    assert res.hit.all() and np.isfinite(res.exit_direction).all()
    edge = impact < 0.95  # near the rim the facets matter most
    assert np.abs(res.path_length - exact.path_length)[edge].max() < 2e-3
    cos = np.einsum("ij,ij->i", res.exit_direction, exact.exit_direction)
    assert np.degrees(np.arccos(np.clip(cos[edge], -1, 1))).max() < 1.0


def test_total_internal_reflection_inside_a_dense_medium() -> None:
    # from inside a glass sphere, at sin(theta) = 0.9 > 1 / 1.5: trapped; at 0.5: out
    origins = [[0.0, 0.9, 0.0], [0.0, 0.5, 0.0]]
    dirs = [[1.0, 0.0, 0.0], [1.0, 0.0, 0.0]]
    res = refract_rays(Sphere(), origins, dirs, ior=1.5)
    assert res.tir.tolist() == [True, False] and res.hit.tolist() == [False, False]
    assert np.isnan(res.exit_direction[0]).all() and np.isfinite(res.exit_direction[1]).all()
    assert res.path_length[1] == pytest.approx(math.sqrt(0.75), abs=1e-12)
    sin_t = 1.5 * 0.5
    expected = np.array([math.sqrt(1 - sin_t**2) * math.sqrt(0.75) + sin_t * 0.5, 0.0, 0.0])
    expected[1] = 0.5 * math.sqrt(1 - sin_t**2) - sin_t * math.sqrt(0.75)
    np.testing.assert_allclose(res.exit_direction[1], expected, atol=1e-12)
    # bounces: a sphere keeps the angle, so the ray stays trapped after k reflections
    res = refract_rays(Sphere(), origins[:1], dirs[:1], ior=1.5, bounces=3)
    assert res.tir[0] and np.isnan(res.exit_direction[0]).all() and res.interfaces[0] == 4
    # in a medium of 1.05 the critical sine is 0.952 > 0.9: it leaves
    res = refract_rays(Sphere(), origins[:1], dirs[:1], ior=1.05)
    assert not res.tir[0] and np.isfinite(res.exit_direction[0]).all()


def test_bounces_let_a_ray_out_of_a_glass_cube_after_total_internal_reflection() -> None:
    cube = load_mesh("cube")  # [-1, 1]^3
    origin = np.array([[0.8 - 2.0, 3.0, 0.1]])  # enters the top at x = 0.8 at 45 degrees
    d = np.array([[1.0, -1.0, 0.0]]) / math.sqrt(2)
    trapped = refract_rays(cube, origin, d, ior=1.5, normals="geometric")
    assert trapped.tir[0] and np.isnan(trapped.exit_direction[0]).all()
    out = refract_rays(cube, origin, d, ior=1.5, bounces=1, normals="geometric")
    assert out.tir[0] and out.interfaces[0] == 3  # in, reflect at +x, out of the bottom
    np.testing.assert_allclose(
        out.exit_direction[0], [-1 / math.sqrt(2), -1 / math.sqrt(2), 0], atol=1e-9
    )
    cos_t = math.sqrt(1 - (math.sqrt(0.5) / 1.5) ** 2)
    assert out.path_length[0] == pytest.approx(2.0 / cos_t, abs=1e-9)
    assert out.exit_point[0, 1] == pytest.approx(-1.0, abs=1e-9)
    np.testing.assert_allclose(out.entry_point[0], [0.8, 1.0, 0.1], atol=1e-9)
    # a miss keeps its direction and has no exit point
    miss = refract_rays(cube, [[5.0, 5.0, 5.0]], [[1.0, 0.0, 0.0]])
    assert not miss.hit[0] and np.isnan(miss.exit_point[0]).all()
    np.testing.assert_allclose(miss.exit_direction[0], [1.0, 0.0, 0.0])


def test_refraction_needs_a_closed_mesh() -> None:
    with pytest.raises(MeshError, match="'plane' .*is not closed"):
        refract_rays(PLANE, [[0, 0, 1.0]], [[0, 0, -1.0]])


def test_refraction_of_a_view_looks_the_environment_up() -> None:
    rng = np.random.default_rng(0)
    env = rng.random((6, 8, 8, 3))
    view = View((SceneObject(load_mesh("sphere"), transform(scale=0.6)),), Camera(), (20, 16))
    res = refraction(view, ior=1.5, environment=env, filter="nearest")
    assert res.color is not None and res.color.shape == (16, 20, 3)
    assert res.combined is not None and res.reflection is not None
    _, dirs = camera_rays(view.camera, view.size)
    miss = ~res.hit
    assert miss.any() and res.hit.any()
    np.testing.assert_allclose(res.color[miss], sample_cube(env, dirs[miss], filter="nearest"))
    hit = res.hit
    np.testing.assert_allclose(
        res.color[hit], sample_cube(env, res.exit_direction[hit], filter="nearest")
    )
    f = res.fresnel[hit][:, None]
    np.testing.assert_allclose(
        res.combined[hit], f * res.reflection[hit] + (1 - f) * res.color[hit], atol=1e-12
    )


# -- sample_cube against GL -------------------------------------------------------------------

CUBE_FRAG = """#version 330 core
in vec2 uv;
out vec4 color;
uniform samplerCube Env;
uniform sampler2D Dirs;
void main() {
    vec3 d = texelFetch(Dirs, ivec2(gl_FragCoord.xy), 0).xyz;
    color = texture(Env, d);
}
"""


def _cube_project(tmp_path: Path, faces: np.ndarray, dirs: np.ndarray, filter: str) -> Path:
    folder = tmp_path / f"cube-{filter}"
    folder.mkdir()
    names = ["px", "nx", "py", "ny", "pz", "nz"]
    for name, face in zip(names, faces, strict=True):
        np.save(folder / f"{name}.npy", face.astype(np.float32))
    rgba = np.concatenate([dirs, np.ones((*dirs.shape[:2], 1))], axis=2).astype(np.float32)
    np.save(folder / "dirs.npy", rgba)
    height, width = dirs.shape[:2]
    faces_list = ", ".join(f'"{n}.npy"' for n in names)
    (folder / "look.frag").write_text(CUBE_FRAG)
    (folder / "shaderworks.toml").write_text(
        f"""
[project]
name = "cube-lookup"
size = [{width}, {height}]
output = "t.color"

[textures.env]
kind = "cube"
faces = [{faces_list}]
filter = "{filter}"

[textures.dirs]
file = "dirs.npy"
filter = "nearest"

[targets.t]
colors = {{ color = "rgba32f" }}
depth = false

[[passes]]
fragment = "look.frag"
target = "t"
inputs = {{ Env = "env", Dirs = "dirs" }}
"""
    )
    return folder


def test_sample_cube_agrees_with_gl(gl, tmp_path: Path) -> None:
    rng = np.random.default_rng(4)
    size = 8
    faces = rng.random((6, size, size, 4))
    dirs = rng.normal(size=(24, 32, 3))
    # the GL table leaves ties to the implementation: keep the major axis clear
    mags = np.sort(np.abs(dirs), axis=2)
    dirs[(mags[..., 2] - mags[..., 1]) < 1e-3] = [0.3, 1.0, 0.2]
    near = np.asarray(
        ProjectRunner.open(_cube_project(tmp_path, faces, dirs, "nearest")).render_frame()
    )
    expected = sample_cube(faces, dirs, filter="nearest")
    # nearest: exact but for directions within float rounding of a texel boundary
    same = np.all(np.abs(near - expected) < 1e-6, axis=2)
    assert same.mean() >= 0.995
    linear = np.asarray(
        ProjectRunner.open(_cube_project(tmp_path, faces, dirs, "linear")).render_frame()
    )
    err = np.abs(linear - sample_cube(faces, dirs, filter="linear")).max(axis=2)
    # llvmpipe filters with 8-bit weights: about 1/256 of the texel differences
    assert np.quantile(err, 0.97) < 6e-3, np.quantile(err, [0.5, 0.97, 1.0])
    assert gl.error == "GL_NO_ERROR"


def test_sample_cube_picks_faces_by_the_gl_table() -> None:
    faces = np.arange(6, dtype=np.float64)[:, None, None, None] * np.ones((6, 2, 2, 1))
    dirs = [
        [1, 0.1, 0.2],
        [-1, 0.1, 0.2],
        [0.1, 1, 0.2],
        [0.1, -1, 0.2],
        [0.1, 0.2, 1],
        [0.1, 0.2, -1],
    ]
    assert sample_cube(faces, dirs, filter="nearest")[:, 0].tolist() == [0, 1, 2, 3, 4, 5]
    # +x face: s grows with -z, t with -y: texel (row 1, column 0) for z > 0, y < 0
    face = np.zeros((6, 2, 2, 1))
    face[0, 1, 0, 0] = 1.0
    assert sample_cube(face, [[1.0, -0.5, 0.5]], filter="nearest")[0, 0] == 1.0


# -- compare_images --------------------------------------------------------------------------


def test_compare_images_reports_mae_rmse_psnr() -> None:
    a = np.zeros((4, 5, 3))
    b = np.zeros((4, 5, 3))
    b[0, 0] = 0.5
    b[1, 1, 0] = 0.1
    c = compare_images(a, b)
    values = np.abs(a - b)
    assert c.mae == pytest.approx(values.mean())
    assert c.rmse == pytest.approx(math.sqrt((values**2).mean()))
    assert c.psnr == pytest.approx(10 * math.log10(1 / (values**2).mean()))
    assert c.max_abs == 0.5 and c.count == 20
    assert c.diff[0, 0] == pytest.approx(0.5) and c.diff[1, 1] == pytest.approx(0.1 / 3)
    assert compare_images(a, a).psnr == math.inf
    # NaN (the reference's background) and the mask leave pixels out
    a[2, 2] = np.nan
    mask = np.ones((4, 5), bool)
    mask[0, 0] = False
    c = compare_images(a, b, mask=mask)
    assert c.count == 18 and c.max_abs == pytest.approx(0.1) and np.isnan(c.diff[0, 0])
    with pytest.raises(InputError, match="differ in size"):
        compare_images(np.zeros((4, 4)), np.zeros((4, 5)))


# -- the CLI -----------------------------------------------------------------------------------


def _cli(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    from shaderworks.cli.main import main

    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


def test_cli_ao_reference_and_compare(
    gbuffer_project: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    ref = tmp_path / "ref.npy"
    code, out, err = _cli(
        capsys,
        "ao-reference",
        str(gbuffer_project),
        "--radius",
        "0.4",
        "--rays",
        "8",
        "--size",
        "24x18",
        "-o",
        str(ref),
    )
    assert code == 0, err
    assert "24x18" in out and "wrote" in out
    image = np.load(ref)
    runner = ProjectRunner.open(gbuffer_project, size=(24, 18))
    expected = ambient_occlusion(view_of(runner), 0.4, rays=8)
    assert image.shape == (18, 24, 4)
    np.testing.assert_array_equal(image[..., 3] > 0, expected.covered)
    np.testing.assert_allclose(
        image[expected.covered, 0], expected.accessibility[expected.covered], atol=1e-7
    )
    # only the sphere pass: fewer covered pixels
    only = tmp_path / "sphere.npy"
    code, _, err = _cli(
        capsys,
        "ao-reference",
        str(gbuffer_project),
        "--radius",
        "0.4",
        "--rays",
        "4",
        "--size",
        "24x18",
        "--passes",
        "sphere",
        "-o",
        str(only),
    )
    assert code == 0, err
    assert 0 < (np.load(only)[..., 3] > 0).sum() < expected.covered.sum()

    other = tmp_path / "other.npy"
    changed = image.copy()
    changed[expected.covered, :3] *= 0.5
    np.save(other, changed)
    diff = tmp_path / "diff.npy"
    code, out, err = _cli(
        capsys, "compare", str(ref), str(other), "--mask", "alpha", "-o", str(diff)
    )
    assert code == 0, err
    c = compare_images(image[..., :3], changed[..., :3], mask=expected.covered)
    assert f"MAE {c.mae:.6g}" in out and f"over {int(expected.covered.sum())} pixels" in out
    np.testing.assert_allclose(np.load(diff)[..., 0], np.nan_to_num(c.diff), atol=1e-7)
    code, out, _ = _cli(capsys, "compare", str(ref), str(ref))
    assert code == 0 and "PSNR inf dB" in out


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--radius", "0"], "--radius must be above 0"),
        (["--radius", "-2"], "--radius must be above 0"),
        (["--radius", "1", "--passes", "spehre"], "no pass 'spehre'"),
        (["--radius", "1", "-o", "ref.gif"], "not a single image"),
    ],
)
def test_cli_ao_reference_bad_input_exits_2(
    gbuffer_project: Path, capsys: pytest.CaptureFixture[str], args: list[str], message: str
) -> None:
    code, _, err = _cli(capsys, "ao-reference", str(gbuffer_project), *args)
    assert code == 2 and message in err and "Traceback" not in err


def test_cli_compare_bad_input_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    a = tmp_path / "a.npy"
    np.save(a, np.zeros((4, 4, 4), np.float32))
    code, _, err = _cli(capsys, "compare", str(a), str(tmp_path / "missing.exr"))
    assert code == 2 and "missing.exr" in err and "not found" in err
    b = tmp_path / "b.npy"
    np.save(b, np.zeros((4, 5, 4), np.float32))
    code, _, err = _cli(capsys, "compare", str(a), str(b))
    assert code == 2 and "differ in size" in err
    code, _, err = _cli(capsys, "compare", str(a), str(a), "--mask", "alpha")
    assert code == 2 and "no pixel to compare" in err
