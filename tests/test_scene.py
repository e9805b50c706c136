"""Scene layer without GL: meshes, built-ins, file loading, primitives, adjacency, camera."""

from __future__ import annotations

import math

import numpy as np
import pytest
import trimesh

from shaderworks.errors import InputError, MeshError
from shaderworks.scene import (
    BUILTIN_MESHES,
    PRIMITIVES,
    Camera,
    Light,
    Mesh,
    adjacency_table,
    geometry_input,
    index_buffer,
    load_mesh,
    look_at,
    normal_matrix,
    orthographic,
    parse_camera,
    perspective,
    shapes,
    silhouette_edges,
    transform,
    vertices_per_primitive,
)

CONVEX = ("cube", "sphere", "icosphere", "cylinder")
CLOSED = ("cube", "sphere", "icosphere", "torus", "cylinder", "vase", "knot")
GENUS = {"cube": 0, "sphere": 0, "icosphere": 0, "cylinder": 0, "vase": 0, "torus": 1, "knot": 1}


@pytest.fixture(scope="module")
def builtins() -> dict[str, Mesh]:
    return {name: load_mesh(name) for name in BUILTIN_MESHES}


def _welded_faces(mesh: Mesh) -> np.ndarray:
    mapping, _ = mesh.weld_map()
    return mapping[mesh.indices.astype(np.int64)]


def _project(camera: Camera, points: np.ndarray, aspect: float = 1.0) -> np.ndarray:
    """World points -> normalised device coordinates."""
    p = np.c_[np.asarray(points, np.float64), np.ones(len(points))] @ camera.view_projection(
        aspect
    ).T.astype(np.float64)
    return p[:, :3] / p[:, 3:]


# -- built-in meshes ---------------------------------------------------------------------------


def test_builtin_list_matches_builders() -> None:
    assert tuple(shapes._BUILDERS) == BUILTIN_MESHES
    assert {"plane", "quad", "cube", "sphere", "icosphere", "torus", "cylinder"} <= set(
        BUILTIN_MESHES
    )


@pytest.mark.parametrize("name", BUILTIN_MESHES)
def test_builtin_arrays_are_well_formed(builtins: dict[str, Mesh], name: str) -> None:
    m = builtins[name]
    n = m.vertex_count
    assert m.name == name
    assert m.positions.dtype == np.float32 and m.positions.shape == (n, 3)
    assert m.normals.dtype == np.float32 and m.normals.shape == (n, 3)
    assert m.uvs.dtype == np.float32 and m.uvs.shape == (n, 2)
    assert m.tangents is not None and m.tangents.shape == (n, 4)
    assert m.indices.dtype == np.uint32 and m.indices.shape == (m.triangle_count, 3)
    for arr in (m.positions, m.normals, m.uvs, m.tangents):
        assert np.isfinite(arr).all()
    assert int(m.indices.max()) < n
    # every vertex is used, no triangle repeats a vertex or has zero area
    assert len(np.unique(m.indices)) == n
    idx = m.indices
    assert ((idx[:, 0] != idx[:, 1]) & (idx[:, 1] != idx[:, 2]) & (idx[:, 0] != idx[:, 2])).all()
    np.testing.assert_allclose(np.linalg.norm(m.normals, axis=1), 1.0, atol=1e-5)
    np.testing.assert_allclose(np.linalg.norm(m.tangents[:, :3], axis=1), 1.0, atol=1e-5)
    assert set(np.unique(m.tangents[:, 3])) <= {-1.0, 1.0}
    np.testing.assert_allclose((m.tangents[:, :3] * m.normals).sum(axis=1), 0.0, atol=1e-5)
    # icosphere: triangles straddling the seam reach a little past u = 1 (repeat wrapping)
    u_max = 1.1 if name == "icosphere" else 1.0
    assert (m.uvs >= -1e-6).all() and (m.uvs[:, 0] <= u_max + 1e-6).all()
    assert (m.uvs[:, 1] <= 1 + 1e-6).all()


@pytest.mark.parametrize("name", BUILTIN_MESHES)
def test_builtin_winding_is_ccw_outside(builtins: dict[str, Mesh], name: str) -> None:
    """Face normals from the winding agree with the vertex normals, triangle by triangle."""
    m = builtins[name]
    vertex_mean = m.normals[m.indices].mean(axis=1)
    vertex_mean /= np.linalg.norm(vertex_mean, axis=1, keepdims=True)
    agreement = (m.face_normals() * vertex_mean).sum(axis=1)
    assert agreement.min() > 0.5, name


@pytest.mark.parametrize("name", CONVEX)
def test_convex_normals_point_outward(builtins: dict[str, Mesh], name: str) -> None:
    m = builtins[name]
    assert ((m.normals * (m.positions - m.center)).sum(axis=1) > 0).all()


def test_builtins_are_deterministic() -> None:
    for name in ("sphere", "vase", "knot", "icosphere"):
        a, b = load_mesh(name), load_mesh(name)
        np.testing.assert_array_equal(a.positions, b.positions)
        np.testing.assert_array_equal(a.indices, b.indices)
        np.testing.assert_array_equal(a.uvs, b.uvs)


def test_plane_is_exact_unit_square(builtins: dict[str, Mesh]) -> None:
    m = builtins["plane"]
    lo, hi = m.bounds()
    np.testing.assert_array_equal(lo, [-1, -1, 0])
    np.testing.assert_array_equal(hi, [1, 1, 0])
    assert m.vertex_count == 33 * 33 and m.triangle_count == 2 * 32 * 32
    np.testing.assert_array_equal(m.normals, np.tile([0, 0, 1], (m.vertex_count, 1)))
    np.testing.assert_allclose(m.uvs, (m.positions[:, :2] + 1) / 2, atol=1e-7)
    assert (m.face_normals()[:, 2] > 0.999).all()
    np.testing.assert_array_equal(m.tangents, np.tile([1, 0, 0, 1], (m.vertex_count, 1)))
    small = load_mesh("plane", subdivisions=3)
    assert small.vertex_count == 16 and small.triangle_count == 18


def test_quad_is_two_triangles(builtins: dict[str, Mesh]) -> None:
    q = builtins["quad"]
    assert q.vertex_count == 4 and q.triangle_count == 2
    assert sorted(map(tuple, q.positions[:, :2].tolist())) == [(-1, -1), (-1, 1), (1, -1), (1, 1)]


def test_cube_has_flat_faces(builtins: dict[str, Mesh]) -> None:
    m = builtins["cube"]
    assert m.vertex_count == 24 and m.triangle_count == 12
    np.testing.assert_array_equal(m.bounds()[0], [-1, -1, -1])
    np.testing.assert_array_equal(m.bounds()[1], [1, 1, 1])
    # each vertex normal is an axis, and the vertex lies on that face
    assert (np.abs(m.normals).max(axis=1) == 1).all()
    assert np.allclose((m.normals * m.positions).sum(axis=1), 1.0)
    np.testing.assert_allclose(m.face_normals(), m.normals[m.indices[:, 0]], atol=1e-6)
    assert math.isclose(m.radius, math.sqrt(3), rel_tol=1e-6)


def test_sphere_sizes_and_seam(builtins: dict[str, Mesh]) -> None:
    m = builtins["sphere"]
    seg, rings = 64, 32
    assert m.vertex_count == 2 * seg + (rings - 1) * (seg + 1)
    assert m.triangle_count == 2 * seg * (rings - 1)
    np.testing.assert_allclose(np.linalg.norm(m.positions, axis=1), 1.0, atol=1e-6)
    np.testing.assert_allclose(m.normals, m.positions, atol=1e-6)
    assert math.isclose(m.radius, 1.0, rel_tol=1e-6)
    welded, mapping = m.welded()
    assert welded.vertex_count == 2 + (rings - 1) * seg  # seam and pole copies merged
    np.testing.assert_array_equal(welded.positions[mapping], m.positions)
    small = load_mesh("sphere", segments=16)
    assert small.triangle_count == 2 * 16 * 7
    big = load_mesh("sphere", segments="12", rings=6, radius=2.5)
    assert math.isclose(big.radius, 2.5, rel_tol=1e-6)


def test_other_builtin_bounds(builtins: dict[str, Mesh]) -> None:
    ico = builtins["icosphere"]
    np.testing.assert_allclose(np.linalg.norm(ico.positions, axis=1), 1.0, atol=1e-6)
    torus = builtins["torus"]
    np.testing.assert_allclose(torus.bounds()[1], [1.35, 0.35, 1.35], atol=1e-6)
    cyl = builtins["cylinder"]
    np.testing.assert_allclose(cyl.bounds()[0], [-1, -1, -1], atol=1e-6)
    np.testing.assert_allclose(cyl.bounds()[1], [1, 1, 1], atol=1e-6)
    vase = builtins["vase"]
    lo, hi = vase.bounds()
    assert lo[1] == -1.0 and hi[1] > 0.999 and 0.7 < hi[0] < 0.85
    knot = builtins["knot"]
    assert 0.9 < knot.radius < 1.3
    assert (np.abs(knot.positions[:, 2]) < 0.5).all()  # lies in the xy-plane


@pytest.mark.parametrize("name", CLOSED)
def test_closed_builtins_are_watertight_when_welded(builtins: dict[str, Mesh], name: str) -> None:
    """Welded by position, every edge has exactly two triangles and the Euler characteristic
    matches the genus: seams and poles are stitched correctly."""
    m = builtins[name]
    tri = _welded_faces(m)
    edges = np.sort(np.stack([tri, np.roll(tri, -1, axis=1)], axis=-1).reshape(-1, 2), axis=1)
    uniq, counts = np.unique(edges, axis=0, return_counts=True)
    assert (counts == 2).all()
    v = len(np.unique(tri))
    assert v - len(uniq) + len(tri) == 2 - 2 * GENUS[name]
    assert (adjacency_table(m) >= 0).all()


def test_builtin_name_and_option_errors() -> None:
    with pytest.raises(MeshError) as info:
        load_mesh("sphre")
    assert "'sphere'" in info.value.hint and "torus" in info.value.hint
    with pytest.raises(MeshError) as info:
        load_mesh("sphere", segmnts=8)
    assert "segments" in info.value.hint
    with pytest.raises(InputError):
        load_mesh("sphere", segments=2)
    with pytest.raises(InputError):
        load_mesh("torus", minor=2.0)
    assert load_mesh(" Sphere ", segments=8).name == "sphere"


# -- files ----------------------------------------------------------------------------------------


@pytest.mark.parametrize("ext", ["obj", "ply", "stl", "off", "glb"])
def test_file_round_trip(tmp_path, ext: str) -> None:
    box = trimesh.creation.box(extents=(2.0, 4.0, 6.0))
    path = tmp_path / f"box.{ext}"
    box.export(path)
    m = load_mesh(path)
    assert m.name == "box" and m.triangle_count == 12
    np.testing.assert_allclose(m.bounds()[0], [-1, -2, -3], atol=1e-6)
    np.testing.assert_allclose(m.bounds()[1], [1, 2, 3], atol=1e-6)
    np.testing.assert_allclose(np.linalg.norm(m.normals, axis=1), 1.0, atol=1e-5)
    # smooth normals of a box point out of the corners; the winding stays outward
    assert ((m.normals * m.positions).sum(axis=1) > 0).all()
    assert ((m.face_normals() * m.positions[m.indices].mean(axis=1)).sum(axis=1) > 0).all()
    assert m.uvs.shape == (m.vertex_count, 2)
    assert load_mesh(str(path)).triangle_count == 12


def test_obj_keeps_normals_and_uvs(tmp_path) -> None:
    sphere = load_mesh("sphere", segments=12)
    path = tmp_path / "ball.obj"
    sphere.to_trimesh().export(path)
    m = load_mesh(path)
    assert m.triangle_count == sphere.triangle_count
    # OBJ stores vertices per (v, vt, vn) combination: compare attributes by position + uv
    order_a = np.lexsort(np.c_[sphere.positions.round(5), sphere.uvs.round(5)].T)
    order_b = np.lexsort(np.c_[m.positions.round(5), m.uvs.round(5)].T)
    np.testing.assert_allclose(m.uvs[order_b], sphere.uvs[order_a], atol=1e-5)
    np.testing.assert_allclose(m.normals[order_b], sphere.normals[order_a], atol=1e-5)


def test_glb_scene_is_concatenated_with_transforms(tmp_path) -> None:
    a = trimesh.creation.box()
    b = trimesh.creation.box()
    scene = trimesh.Scene()
    scene.add_geometry(a, node_name="a")
    scene.add_geometry(
        b, node_name="b", transform=trimesh.transformations.translation_matrix([5, 0, 0])
    )
    path = tmp_path / "two.glb"
    scene.export(path)
    m = load_mesh(path)
    assert m.triangle_count == 24
    np.testing.assert_allclose(m.bounds()[1], [5.5, 0.5, 0.5], atol=1e-6)


def test_degenerate_faces_dropped_and_no_nans(tmp_path) -> None:
    path = tmp_path / "messy.obj"
    path.write_text(
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nv 5 5 5\n"
        "f 1 2 3\n"  # good
        "f 1 2 4\n"  # collinear: zero area
        "f 1 1 3\n"  # repeated vertex
    )
    m = load_mesh(path)
    assert m.triangle_count == 1 and m.vertex_count == 3
    np.testing.assert_allclose(m.normals, np.tile([0, 0, 1], (3, 1)), atol=1e-6)
    assert np.isfinite(m.tangents).all()


def test_bad_files_raise_mesh_error(tmp_path) -> None:
    corrupt = tmp_path / "broken.ply"
    corrupt.write_bytes(b"\x00\x01 this is not a ply file")
    with pytest.raises(MeshError) as info:
        load_mesh(corrupt)
    assert "broken.ply" in str(info.value) and ".obj" in info.value.hint

    cloud = tmp_path / "cloud.ply"
    cloud.write_text(
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
        "property float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n"
    )
    with pytest.raises(MeshError, match="no triangles") as info:
        load_mesh(cloud)
    assert "cloud.ply" in str(info.value)

    empty = tmp_path / "empty.obj"
    empty.write_text("")
    with pytest.raises(MeshError, match=r"empty \(0 bytes\)"):
        load_mesh(empty)

    other = tmp_path / "model.xyz"
    other.write_text("1 2 3\n")
    with pytest.raises(MeshError, match="unsupported") as info:
        load_mesh(other)
    assert ".glb" in info.value.hint

    with pytest.raises(MeshError, match="not found"):
        load_mesh(tmp_path / "missing.obj")
    with pytest.raises(MeshError, match="only apply to built-in"):
        load_mesh(cloud, segments=3)


def test_vertex_colors_and_gltf(tmp_path) -> None:
    box = trimesh.creation.box()
    box.visual = trimesh.visual.ColorVisuals(vertex_colors=np.tile([255, 0, 0, 255], (8, 1)))
    box.export(tmp_path / "red.ply")
    m = load_mesh(tmp_path / "red.ply")
    np.testing.assert_allclose(m.colors, np.tile([1, 0, 0, 1], (8, 1)))
    for name, data in trimesh.Scene([box]).export(file_type="gltf").items():
        (tmp_path / name).write_bytes(data)
    assert load_mesh(tmp_path / "model.gltf").triangle_count == 12


def test_path_is_always_a_file(tmp_path, monkeypatch) -> None:
    from pathlib import Path

    monkeypatch.chdir(tmp_path)
    with pytest.raises(MeshError, match="not found"):
        load_mesh(Path("sphere"))


def test_mesh_construction_checks_and_repairs() -> None:
    pos = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
    with pytest.raises(MeshError, match="only 3 vertices"):
        Mesh.from_arrays(pos, [[0, 1, 3]])
    with pytest.raises(MeshError, match="NaN"):
        Mesh.from_arrays([[0, 0, np.nan], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    m = Mesh(pos, np.zeros((3, 3)), np.zeros((3, 2)), [0, 1, 2])  # zero normals get repaired
    np.testing.assert_allclose(m.normals, np.tile([0, 0, 1], (3, 1)))
    assert m.indices.shape == (1, 3) and m.tangents.shape == (3, 4)
    moved = m.transformed(transform(translate=(1, 2, 3), scale=(-1, 1, 1)))
    np.testing.assert_allclose(moved.positions[1], [0, 2, 3])
    assert moved.face_normals()[0] @ moved.normals[0] > 0.99  # mirror keeps CCW outside
    tm = load_mesh("cube").to_trimesh()
    assert isinstance(tm, trimesh.Trimesh) and len(tm.faces) == 12


# -- primitives and adjacency ------------------------------------------------------------------


def _brute_adjacency(mesh: Mesh) -> np.ndarray:
    tri = _welded_faces(mesh)
    out = np.full((len(tri), 3), -1)
    for t in range(len(tri)):
        for k in range(3):
            edge = {tri[t, k], tri[t, (k + 1) % 3]}
            for other in range(len(tri)):
                if other != t and edge <= set(tri[other]):
                    out[t, k] = other
                    break
    return out


@pytest.mark.parametrize(
    "mesh",
    [
        load_mesh("sphere", segments=8),
        load_mesh("plane", subdivisions=3),
        load_mesh("cylinder", segments=5),
    ],
    ids=["sphere", "plane", "cylinder"],
)
def test_adjacency_table_matches_brute_force(mesh: Mesh) -> None:
    np.testing.assert_array_equal(adjacency_table(mesh), _brute_adjacency(mesh))


def test_non_manifold_edge_picks_a_neighbour_deterministically() -> None:
    # three triangles on edge (0, 1): t0 runs 0->1, t1 runs 1->0, t2 runs 0->1
    pos = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1]]
    m = Mesh.from_arrays(pos, [[0, 1, 2], [1, 0, 3], [0, 1, 4]])
    table = adjacency_table(m)
    assert table[0, 0] == 1 and table[2, 0] == 1  # the oppositely wound one is preferred
    assert table[1, 0] == 0  # t1 runs 1->0: both others are opposite, lowest id wins
    np.testing.assert_array_equal(table[:, 1:], -1)
    buf = index_buffer(m, "triangles_adjacency").reshape(-1, 6)
    assert buf[0, 1] == 3 and buf[1, 1] == 2


def test_welding_is_identity_without_duplicates() -> None:
    plane = load_mesh("plane", subdivisions=3)
    mapping, count = plane.weld_map()
    assert count == plane.vertex_count
    np.testing.assert_array_equal(mapping, np.arange(plane.vertex_count))


def test_triangles_adjacency_on_sphere_is_closed_and_symmetric(builtins: dict[str, Mesh]) -> None:
    m = builtins["sphere"]
    raw = index_buffer(m, "triangles_adjacency")
    assert raw.dtype == np.uint32 and len(raw) == 6 * m.triangle_count
    buf = raw.reshape(-1, 6).astype(np.int64)
    np.testing.assert_array_equal(buf[:, 0::2], m.indices)  # original corner indices
    mapping, _ = m.weld_map()
    tri_w = mapping[m.indices.astype(np.int64)]
    table = adjacency_table(m)
    assert (table >= 0).all()
    for k in range(3):
        adj = mapping[buf[:, 2 * k + 1]]
        own_opposite = tri_w[:, (k + 2) % 3]
        assert (adj != own_opposite).all()  # every slot is a real neighbour
        # the adjacent vertex is the neighbour's corner that is not on the shared edge
        neighbour = tri_w[table[:, k]]
        assert (neighbour == adj[:, None]).any(axis=1).all()
        assert (adj != tri_w[:, k]).all() and (adj != tri_w[:, (k + 1) % 3]).all()
    # symmetry: t's neighbour across an edge has t as its neighbour across that edge
    t = np.repeat(np.arange(len(table)), 3)
    n = table.ravel()
    assert (table[n] == t[:, None]).any(axis=1).all()


def test_triangles_adjacency_boundary_convention_on_plane() -> None:
    m = load_mesh("plane", subdivisions=4)
    buf = index_buffer(m, "triangles_adjacency").reshape(-1, 6).astype(np.int64)
    table = adjacency_table(m)
    assert (table == -1).sum() == 4 * 4  # the square's rim
    idx = m.indices.astype(np.int64)
    for k in range(3):
        boundary = table[:, k] == -1
        np.testing.assert_array_equal(buf[boundary, 2 * k + 1], idx[boundary, (k + 2) % 3])
        inner = ~boundary
        assert (buf[inner, 2 * k + 1] != idx[inner, (k + 2) % 3]).all()


def test_lines_and_lines_adjacency() -> None:
    plane = load_mesh("plane", subdivisions=4)
    lines = index_buffer(plane, "lines").reshape(-1, 2)
    assert len(lines) == 2 * 4 * 5 + 4 * 4  # grid lines plus one diagonal per quad
    assert len({frozenset(e) for e in lines.tolist()}) == len(lines)
    adj = index_buffer(plane, "lines_adjacency").reshape(-1, 4).astype(np.int64)
    np.testing.assert_array_equal(adj[:, 1:3], lines)
    boundary = adj[:, 3] == adj[:, 2]
    assert boundary.sum() == 16  # rim edges have no triangle on the far side
    cube = load_mesh("cube")
    assert len(index_buffer(cube, "lines")) == 2 * 30  # by index: faces share no vertices
    cube_adj = index_buffer(cube, "lines_adjacency").reshape(-1, 4)
    mapping, _ = cube.weld_map()
    assert (mapping[cube_adj[:, 3]] != mapping[cube_adj[:, 2]]).all()  # welded: all inner


def _decode_strip(strip: np.ndarray) -> list[tuple[int, int, int]]:
    out = []
    for i in range(len(strip) - 2):
        a, b, c = strip[i : i + 3] if i % 2 == 0 else strip[[i + 1, i, i + 2]]
        if len({a, b, c}) == 3:
            out.append((int(a), int(b), int(c)))
    return out


def test_simple_primitives() -> None:
    m = load_mesh("sphere", segments=6)
    n = m.vertex_count
    np.testing.assert_array_equal(index_buffer(m, "points"), np.arange(n))
    np.testing.assert_array_equal(index_buffer(m, "line_strip"), np.arange(n))
    np.testing.assert_array_equal(index_buffer(m, "line_loop"), np.arange(n))
    lsa = index_buffer(m, "line_strip_adjacency")
    assert len(lsa) == n + 2 and lsa[0] == 0 and lsa[-1] == n - 1
    np.testing.assert_array_equal(index_buffer(m, "triangles"), m.indices.ravel())
    strip = index_buffer(m, "triangle_strip")
    assert len(strip) == 6 * m.triangle_count - 3
    assert _decode_strip(strip) == [tuple(t) for t in m.indices.tolist()]
    for prim in PRIMITIVES:
        if prim in ("triangle_fan", "triangle_strip_adjacency"):
            with pytest.raises(MeshError):
                index_buffer(m, prim)
        else:
            assert index_buffer(m, prim).dtype == np.uint32
    with pytest.raises(InputError) as info:
        index_buffer(m, "triangle")
    assert "'triangles'" in info.value.hint


def test_vertices_per_primitive() -> None:
    expected = {"points": 1, "lines": 2, "line_strip": 2, "triangles": 3, "triangle_fan": 3}
    expected |= {"lines_adjacency": 4, "triangles_adjacency": 6, "triangle_strip_adjacency": 6}
    for prim, count in expected.items():
        assert vertices_per_primitive(prim) == count
    assert geometry_input("line_loop") == "lines"
    assert geometry_input("triangle_strip_adjacency") == "triangles_adjacency"
    with pytest.raises(InputError):
        vertices_per_primitive("quads")


def test_silhouette_of_sphere_is_the_equator(builtins: dict[str, Mesh]) -> None:
    m = builtins["sphere"]
    welded, _ = m.welded()
    edges = silhouette_edges(m, (0.0, 0.0, 1000.0))
    assert len(edges) >= 64
    verts = np.array(sorted({v for e in edges for v in e}))
    assert (np.abs(welded.positions[verts, 2]) < 0.1).all()  # one ring spacing: pi/32
    # a closed curve: every silhouette vertex has an even number of silhouette edges
    degree = np.bincount([v for e in edges for v in e])
    assert (degree[verts] % 2 == 0).all()


def test_silhouette_of_cube_and_plane() -> None:
    cube = load_mesh("cube")
    edges = silhouette_edges(cube, (3.0, 4.0, 5.0))
    assert len(edges) == 6  # the hexagonal outline of three visible faces
    welded, _ = cube.welded()
    assert welded.vertex_count == 8
    plane = load_mesh("plane", subdivisions=2)
    assert len(silhouette_edges(plane, (0, 0, 5))) == 8  # the rim of the front face
    assert silhouette_edges(plane, (0, 0, -5)) == set()


# -- camera -------------------------------------------------------------------------------------


def test_look_at_by_hand() -> None:
    v = look_at((0, 0, 5), (0, 0, 0), (0, 1, 0))
    expected = np.eye(4)
    expected[2, 3] = -5
    np.testing.assert_allclose(v, expected, atol=1e-6)
    # camera on +x looking at the origin: world -x is the camera's forward (-z)
    v = look_at((3, 0, 0), (0, 0, 0), (0, 1, 0))
    np.testing.assert_allclose(v @ [0, 0, 0, 1], [0, 0, -3, 1], atol=1e-6)
    np.testing.assert_allclose(v @ [0, 0, -1, 0], [1, 0, 0, 0], atol=1e-6)  # right is -z
    assert v.dtype == np.float32
    with pytest.raises(InputError):
        look_at((0, 0, 0), (0, 0, 0), (0, 1, 0))
    with pytest.raises(InputError, match="parallel"):
        look_at((0, 5, 0), (0, 0, 0), (0, 1, 0))


def test_perspective_by_hand() -> None:
    p = perspective(90.0, 2.0, 1.0, 10.0)
    np.testing.assert_allclose(p[0, 0], 0.5, atol=1e-6)
    np.testing.assert_allclose(p[1, 1], 1.0, atol=1e-6)
    np.testing.assert_allclose(p[2, 2], -11 / 9, atol=1e-6)
    np.testing.assert_allclose(p[2, 3], -20 / 9, atol=1e-6)
    assert p[3, 2] == -1 and p[3, 3] == 0
    with pytest.raises(InputError):
        perspective(45.0, 1.0, 0.0, 10.0)


def test_camera_maps_target_to_centre_and_near_far_to_depth() -> None:
    cam = Camera(eye=(1.0, 2.0, 3.0), target=(0.0, 0.5, -1.0), fov_y=40.0, near=0.5, far=20.0)
    d = cam.direction
    pts = np.array([cam.target, np.add(cam.eye, d * cam.near), np.add(cam.eye, d * cam.far)])
    ndc = _project(cam, pts, aspect=16 / 9)
    np.testing.assert_allclose(ndc[0, :2], [0, 0], atol=1e-5)
    np.testing.assert_allclose(ndc[1], [0, 0, -1], atol=1e-5)
    np.testing.assert_allclose(ndc[2], [0, 0, 1], atol=1e-4)
    # a point on the upper edge of the field of view maps to y = 1
    up = np.cross(np.cross(d, cam.up), d)
    up /= np.linalg.norm(up)
    edge = np.add(cam.eye, 5.0 * (d + math.tan(math.radians(20.0)) * up))
    np.testing.assert_allclose(_project(cam, edge[None])[0, 1], 1.0, atol=1e-5)


def test_framing_fits_the_bounding_sphere(builtins: dict[str, Mesh]) -> None:
    for name in ("sphere", "knot", "vase"):
        m = builtins[name]
        cam = Camera.framing(m, fov_y=45.0, margin=1.1)
        np.testing.assert_allclose(cam.target, m.center, atol=1e-6)
        assert cam.eye[2] > m.center[2] and np.allclose(cam.eye[:2], m.center[:2], atol=1e-6)
        ndc = _project(cam, m.positions)
        assert (np.abs(ndc) < 1).all()  # inside the view and between near and far
        dist, r = cam.distance, m.radius
        assert cam.near < dist - r and cam.far > dist + r
        # the bounding sphere, grown by the margin, is tangent to the view cone
        assert math.isclose(r * 1.1 / dist, math.sin(math.radians(22.5)), rel_tol=1e-5)
    ndc = _project(Camera.framing(builtins["sphere"]), builtins["sphere"].positions)
    assert 0.8 < np.abs(ndc[:, 1]).max() < 1.0
    # a wide viewport with a tall, thin box still fits horizontally
    cam = Camera.framing(([-1, -1, -1], [1, 1, 1]), direction=(0, 1, 0), aspect=0.5)
    corners = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)])
    assert (np.abs(_project(cam, corners, aspect=0.5)) < 1).all()
    assert np.allclose(cam.up, (0, 0, -1))


def test_orbit_turntable() -> None:
    cam = Camera(eye=(0.0, 1.0, 3.0), target=(0.0, 1.0, 0.0))
    turned = cam.orbit(90.0)
    np.testing.assert_allclose(turned.eye, (3.0, 1.0, 0.0), atol=1e-9)
    assert turned.up == cam.up and turned.fov_y == cam.fov_y
    np.testing.assert_allclose(cam.orbit(360.0).eye, cam.eye, atol=1e-9)
    over = cam.orbit(90.0, axis=(1, 0, 0))
    np.testing.assert_allclose(over.eye, (0.0, -2.0, 0.0), atol=1e-9)  # +z turns to -y
    np.testing.assert_allclose(over.up, (0.0, 0.0, 1.0), atol=1e-9)
    over.view_matrix()  # the up vector turned along: no degenerate view


def test_parse_camera() -> None:
    cam = parse_camera("eye=0,1,3;target=0,0,0;fov=40")
    assert cam.eye == (0, 1, 3) and cam.target == (0, 0, 0) and cam.fov_y == 40
    assert parse_camera("0, 1, 3").eye == (0, 1, 3)
    cam = parse_camera(" eye = 1,2,3 ; up=0,0,1; near=0.5; far=50 ;")
    assert cam.up == (0, 0, 1) and cam.near == 0.5 and cam.far == 50
    for bad, word in [
        ("eye=1,2", "eye"),
        ("eye=1,2,3;tagret=0,0,0", "tagret"),
        ("fov=wide", "fov"),
        ("1,2", "eye"),
        ("eye=0,0,0", "same point"),
        ("near=5;far=1", "near"),
        ("fov=200", "180"),
        ("", "empty"),
    ]:
        with pytest.raises(InputError) as info:
            parse_camera(bad)
        assert word in str(info.value), bad
        assert "eye=X,Y,Z" in (info.value.hint or ""), bad
    with pytest.raises(InputError) as info:
        parse_camera("eye=1,2,3;tagret=0,0,0")
    assert "'target'" in info.value.hint


def test_transform_orthographic_normal_matrix() -> None:
    m = transform(translate=(1, 2, 3), rotate_deg=(0, 0, 90), scale=2)
    np.testing.assert_allclose(m @ [1, 0, 0, 1], [1, 4, 3, 1], atol=1e-6)  # x -> y, scaled
    np.testing.assert_allclose(
        transform(rotate_deg=(90, 0, 0)) @ [0, 1, 0, 0], [0, 0, 1, 0], atol=1e-6
    )
    o = orthographic(-2, 2, -1, 1, 0.5, 10)
    np.testing.assert_allclose(o @ [2, 1, -0.5, 1], [1, 1, -1, 1], atol=1e-6)
    np.testing.assert_allclose(o @ [-2, -1, -10, 1], [-1, -1, 1, 1], atol=1e-6)
    nm = normal_matrix(transform(scale=(2, 1, 1)))
    n = nm @ np.array([1, 1, 0]) / math.sqrt(2)
    tangent = transform(scale=(2, 1, 1))[:3, :3] @ np.array([1, -1, 0])
    assert abs(n @ tangent) < 1e-6  # normals stay perpendicular to transformed surfaces
    with pytest.raises(InputError):
        normal_matrix(transform(scale=0))


def test_light() -> None:
    light = Light(position=[1, 2, 3], color=(1, 0.5, 0), intensity=2)
    assert light.position == (1, 2, 3)
    np.testing.assert_allclose(light.radiance, [2, 1, 0])
    with pytest.raises(InputError):
        Light(intensity=-1)
    with pytest.raises(InputError):
        Light(position=(1, 2))
