"""The geometry-shader chapter (lecture slides 68-91), measured against exact geometry.

Every effect is checked by capturing what its geometry shader emits (transform feedback)
and comparing it with NumPy ground truth (``shaderworks.geometry_checks``), on the example
projects' own shader files: amplification counts (gs-amplify), shrinking triangles
(gs-shrink), hedgehog plots, silhouette edges with adjacency, and subdivision fed back
through transform feedback. Then the lecture's caveats (slide 76) and the legacy
``GL_EXT_geometry_shader4`` host parameters in Python, project files and on the CLI.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

import shaderworks as sw
from shaderworks import geometry_checks as gc
from shaderworks.cli.main import main as cli_main
from shaderworks.errors import GLSLError, ProjectError
from shaderworks.project.runner import ProjectRunner
from shaderworks.project.schema import Model
from shaderworks.scene.camera import Camera
from shaderworks.scene.mesh import Mesh
from shaderworks.scene.primitives import silhouette_edges

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
AMPLIFY = EXAMPLES / "gs-amplify"
SHRINK = EXAMPLES / "gs-shrink"
HEDGEHOG = EXAMPLES / "hedgehog"
SILHOUETTE = EXAMPLES / "silhouette"
FEEDBACK = EXAMPLES / "feedback"

PASS_VERT = (
    "#version 330 core\nlayout(location = 0) in vec3 vPosition;\n"
    "void main() { gl_Position = vec4(vPosition, 1.0); }\n"
)


def grid() -> Mesh:
    return sw.load_mesh(AMPLIFY / "grid.obj")


def clear_gl_error() -> str:
    """Read (and so reset) the GL error flag; a failing GL call may leave one behind."""
    from shaderworks.gl.context import get_context

    return get_context().error


# -- gs-amplify: point -> triangle, and variable output (slides 70-78) -------------------------


def test_slide78_legacy_and_modern_forms_emit_the_same_triangles(gl) -> None:
    points = grid()
    camera = Camera(eye=(0.3, 0.2, 2.5), target=(0.0, 0.0, 0.0))
    legacy = sw.capture(
        AMPLIFY / "slide78.vert",
        AMPLIFY / "slide78.geom",
        varyings=["gl_Position"],
        mesh=points,
        primitive="points",
        camera=camera,
        output_primitive="GL_TRIANGLE_STRIP",
        max_vertices=3,
    )
    modern = sw.capture(
        AMPLIFY / "amplify.vert",
        AMPLIFY / "amplify.geom",
        varyings=["gl_Position", "gColor"],
        mesh=points,
        primitive="points",
        camera=camera,
    )
    n = points.vertex_count
    assert legacy.primitives == modern.primitives == n  # one triangle per point
    assert legacy.primitive_type == modern.primitive_type == "triangles"
    np.testing.assert_allclose(modern["gl_Position"], legacy["gl_Position"], atol=1e-6)
    # the corners: (0, d), (d, -d), (-d, -d) about the point's clip position, red/green/blue
    mvp = camera.projection_matrix(1.0).astype(np.float64) @ camera.view_matrix()
    centre = np.c_[points.positions, np.ones(n)] @ mvp.T
    d = 0.04
    offsets = np.array([[0.0, d, 0, 0], [d, -d, 0, 0], [-d, -d, 0, 0]])
    expected = centre[:, None, :] + offsets[None]
    got = gc.primitives(modern["gl_Position"], 3)
    np.testing.assert_allclose(got, expected, atol=2e-6)
    colours = gc.primitives(modern["gColor"], 3)
    np.testing.assert_array_equal(colours, np.broadcast_to(np.c_[np.eye(3), np.ones(3)], (n, 3, 4)))


@pytest.mark.parametrize("count", [1, 2, 5, 8])
def test_emit_count_gives_k_triangles_per_point(count: int, gl) -> None:
    points = grid()
    cap = sw.capture(
        AMPLIFY / "amplify.vert",
        AMPLIFY / "emit_count.geom",
        varyings=["gl_Position"],
        mesh=points,
        primitive="points",
        uniforms={"EmitCount": count},
    )
    assert cap.primitives == count * points.vertex_count
    assert cap.vertices == 3 * count * points.vertex_count
    # every petal starts at its point: the points come in input order, k petals each
    tri = gc.primitives(cap["gl_Position"], 3).reshape(points.vertex_count, count, 3, 4)
    first = tri[:, :, 0]
    np.testing.assert_array_equal(first, np.broadcast_to(first[:, :1], first.shape))


def test_emit_count_zero_destroys_the_points(gl) -> None:
    # rendered as well as captured (test_capture_of_zero_primitives_is_empty)
    options = dict(
        vertex=AMPLIFY / "amplify.vert",
        geometry=AMPLIFY / "emit_count.geom",
        fragment=AMPLIFY / "amplify.frag",
        mesh=grid(),
        primitive="points",
        size=(64, 64),
        camera=Camera(eye=(0.0, 0.0, 3.0), target=(0.0, 0.0, 0.0)),
    )
    with pytest.warns(UserWarning, match="no fragment was drawn"):  # said, not silent
        none = sw.render(**options, uniforms={"EmitCount": 0, "Size": 0.15})
    some = sw.render(**options, uniforms={"EmitCount": 1, "Size": 0.15})
    assert np.all(none == 0.0)  # the clear colour everywhere: no primitive was drawn
    assert (some[..., 3] > 0).sum() > 25


def test_capture_of_zero_primitives_is_empty(gl) -> None:
    try:
        cap = sw.capture(
            AMPLIFY / "amplify.vert",
            AMPLIFY / "emit_count.geom",
            varyings=["gl_Position"],
            mesh=grid(),
            primitive="points",
            uniforms={"EmitCount": 0},
        )
    finally:
        clear_gl_error()
    assert cap.primitives == 0
    assert cap["gl_Position"].shape == (0, 4)


def test_emitting_more_than_max_vertices_is_clamped(gl) -> None:
    """Slide 76: max_vertices bounds the output. Past it, GL leaves the result undefined;
    Mesa drops the extra vertices without a word, so a capture shows the clamp."""
    text = (AMPLIFY / "emit_count.geom").read_text()
    unclamped = text.replace("clamp(EmitCount, 0, MAX_PETALS)", "EmitCount")
    assert unclamped != text
    points = grid()
    for count in (9, 20):
        cap = sw.capture(
            AMPLIFY / "amplify.vert",
            unclamped,
            varyings=["gl_Position"],
            mesh=points,
            primitive="points",
            uniforms={"EmitCount": count},
        )
        # max_vertices = 24 holds 8 whole triangles per point
        assert cap.primitives == 8 * points.vertex_count


# -- caveats (slide 76) ---------------------------------------------------------------------

NO_MAX_GEOM = """#version 330 core
layout(points) in;
layout(triangle_strip) out;
void main()
{
    gl_Position = gl_in[0].gl_Position;
    EmitVertex();
    EndPrimitive();
}
"""


def test_geometry_shader_without_vertex_shader_is_refused(tmp_path: Path) -> None:
    with pytest.raises(GLSLError, match="needs a vertex shader"):
        sw.check(geometry=AMPLIFY / "amplify.geom", fragment=AMPLIFY / "amplify.frag")
    (tmp_path / "shaderworks.toml").write_text(
        '[[passes]]\ngeometry = "a.geom"\nfragment = "a.frag"\nprimitive = "points"\n'
    )
    (tmp_path / "a.geom").write_text((AMPLIFY / "amplify.geom").read_text())
    (tmp_path / "a.frag").write_text((AMPLIFY / "amplify.frag").read_text())
    with pytest.raises(ProjectError, match="geometry shader but no vertex shader"):
        ProjectRunner.open(tmp_path)


def test_modern_geometry_shader_without_max_vertices_is_refused(tmp_path: Path, gl) -> None:
    geom = tmp_path / "nomax.geom"
    geom.write_text(NO_MAX_GEOM)
    with pytest.raises(GLSLError, match="max_vertices"):
        sw.check(PASS_VERT, AMPLIFY / "amplify.frag", geom, primitive="points")


def test_missing_max_vertices_points_at_the_output_layout(tmp_path: Path, gl) -> None:
    geom = tmp_path / "nomax.geom"
    geom.write_text(NO_MAX_GEOM)
    with pytest.raises(GLSLError) as info:
        sw.check(PASS_VERT, AMPLIFY / "amplify.frag", geom, primitive="points")
    message = str(info.value)
    assert "nomax.geom:3" in message
    assert "max_vertices = " in message  # a hint that shows the fix


# -- legacy GL_EXT_geometry_shader4 host parameters (slides 73-76) ----------------------------

# EmitVertex() in a loop of 4 turns: the converter counts it (GL_GEOMETRY_VERTICES_OUT = 4)
LOOP_GEOM = """#version 120
#extension GL_EXT_geometry_shader4 : enable
uniform float HalfSize;
void main()
{
    for (int i = 0; i < 4; i++) {
        vec2 corner = 2.0 * vec2(mod(float(i), 2.0), floor(float(i) / 2.0)) - 1.0;
        gl_Position = gl_PositionIn[0] + vec4(HalfSize * corner, 0.0, 0.0);
        EmitVertex();
    }
    EndPrimitive();
}
"""
# one point per input vertex: how many there are depends on GL_GEOMETRY_INPUT_TYPE
CORNERS_GEOM = """#version 120
#extension GL_EXT_geometry_shader4 : enable
void main()
{
    for (int i = 0; i < gl_VerticesIn; i++) {
        gl_Position = gl_PositionIn[i];
        EmitVertex();
        EndPrimitive();
    }
}
"""
LEGACY_VERT = "#version 120\nvoid main() { gl_Position = gl_Vertex; }\n"
LEGACY_FRAG = "#version 120\nvoid main() { gl_FragColor = vec4(1.0); }\n"
# three points (one triangle) well apart in clip space
TRIANGLE_OBJ = "v -0.5 -0.5 0\nv 0.5 -0.5 0\nv 0 0.5 0\nf 1 2 3\n"

# output type, vertices out -> (captured primitive, primitives per input point)
HOST_CASES = [
    ("GL_TRIANGLE_STRIP", 4, "triangles", 2),
    ("GL_TRIANGLE_STRIP", 3, "triangles", 1),  # the 4th vertex is past the bound: dropped
    ("GL_LINE_STRIP", 4, "lines", 3),
    ("GL_POINTS", 4, "points", 4),
    ("GL_POINTS", 2, "points", 2),
]


@pytest.mark.parametrize(("output", "vertices_out", "kind", "per_point"), HOST_CASES)
def test_legacy_host_parameters_take_effect_from_python(
    output: str, vertices_out: int, kind: str, per_point: int, tmp_path: Path, gl
) -> None:
    (tmp_path / "tri.obj").write_text(TRIANGLE_OBJ)
    cap = sw.capture(
        LEGACY_VERT,
        LOOP_GEOM,
        varyings=["gl_Position"],
        mesh=tmp_path / "tri.obj",
        primitive="points",
        uniforms={"HalfSize": 0.1},
        output_primitive=output,
        max_vertices=vertices_out,
    )
    assert cap.primitive_type == kind
    assert cap.primitives == 3 * per_point


def test_legacy_loop_is_counted() -> None:
    program = sw.check(LEGACY_VERT, LEGACY_FRAG, LOOP_GEOM, primitive="points")
    assert "max_vertices = 4) out;" in program.stages["geometry"].text


def write_project(folder: Path, passes: str, files: dict[str, str]) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "shaderworks.toml").write_text("[project]\nsize = [64, 64]\n\n" + passes)
    for name, text in files.items():
        (folder / name).write_text(text)
    return folder


def capture_pass(name: str, geom: str, mesh: str, primitive: str, **keys: object) -> str:
    lines = [
        "[[passes]]",
        f'name = "{name}"',
        'vertex = "legacy.vert"',
        f'geometry = "{geom}"',
        f'mesh = "{mesh}"',
        f'primitive = "{primitive}"',
        'capture = ["gl_Position"]',
        "uniforms = { HalfSize = 0.1 }" if geom == "loop.geom" else "",
    ]
    for key, value in keys.items():
        lines.append(f'{key} = "{value}"' if isinstance(value, str) else f"{key} = {value}")
    return "\n".join(line for line in lines if line) + "\n\n"


def test_legacy_host_parameters_take_effect_from_the_project_file(tmp_path: Path, gl) -> None:
    files = {
        "legacy.vert": LEGACY_VERT,
        "loop.geom": LOOP_GEOM,
        "corners.geom": CORNERS_GEOM,
        "tri.obj": TRIANGLE_OBJ,
    }
    passes = "".join(
        capture_pass(
            f"case{i}",
            "loop.geom",
            "tri.obj",
            "points",
            geometry_input="GL_POINTS",
            geometry_output=output,
            geometry_vertices_out=vertices_out,
        )
        for i, (output, vertices_out, _, _) in enumerate(HOST_CASES)
    )
    # GL_GEOMETRY_INPUT_TYPE sets gl_VerticesIn: 3 corners per triangle, 2 per line
    passes += capture_pass(
        "triangles",
        "corners.geom",
        "tri.obj",
        "triangles",
        geometry_input="GL_TRIANGLES",
        geometry_output="GL_POINTS",
        geometry_vertices_out=6,
    )
    passes += capture_pass(
        "lines",
        "corners.geom",
        "tri.obj",
        "lines",
        geometry_input="lines",
        geometry_output="points",
        geometry_vertices_out=6,
    )
    runner = ProjectRunner.open(write_project(tmp_path / "p", passes, files))
    runner.run_frame(0)
    for i, (_, _, kind, per_point) in enumerate(HOST_CASES):
        cap = runner.captures[f"case{i}"]
        assert (cap.primitive_type, cap.primitives) == (kind, 3 * per_point), HOST_CASES[i]
    assert runner.captures["triangles"].primitives == 3  # one triangle, 3 corners
    assert runner.captures["lines"].primitives == 3 * 2  # its 3 edges, 2 ends each
    np.testing.assert_allclose(
        runner.captures["triangles"]["gl_Position"][:, :3],
        sw.load_mesh(tmp_path / "p" / "tri.obj").positions,
        atol=1e-7,
    )

    # without GL_GEOMETRY_VERTICES_OUT the loop is counted: 4 vertices, a 2-triangle strip
    counted = write_project(
        tmp_path / "q", capture_pass("loop", "loop.geom", "tri.obj", "points"), files
    )
    runner_q = ProjectRunner.open(counted)
    runner_q.run_frame(0)
    assert runner_q.captures["loop"].primitives == 3 * 2
    # an input type that does not match the draw primitive is refused before GL sees it
    mismatch = write_project(
        tmp_path / "r",
        capture_pass("x", "corners.geom", "tri.obj", "points", geometry_input="GL_TRIANGLES"),
        files,
    )
    with pytest.raises(ProjectError, match="geometry_input"):
        ProjectRunner.open(mismatch)


def covered(path: Path) -> int:
    return int((np.load(path)[..., 3] > 0).sum())


def test_legacy_host_parameters_take_effect_on_the_cli(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], gl
) -> None:
    for name, text in {
        "legacy.vert": LEGACY_VERT,
        "legacy.frag": LEGACY_FRAG,
        "loop.geom": LOOP_GEOM,
        "tri.obj": TRIANGLE_OBJ,
    }.items():
        (tmp_path / name).write_text(text)
    shaders = [
        "--vertex", str(tmp_path / "legacy.vert"),
        "--geometry", str(tmp_path / "loop.geom"),
        "--fragment", str(tmp_path / "legacy.frag"),
        "--primitive", "points",
    ]  # fmt: skip
    base = [*shaders, "--mesh", str(tmp_path / "tri.obj"), "--set", "HalfSize=0.2"]

    def render(name: str, *extra: str) -> Path:
        out = tmp_path / f"{name}.npy"
        args = ["render", *base, *extra, "--size", "64x64", "-o", str(out)]
        assert cli_main(args) == 0, capsys.readouterr().err
        return out

    quads = covered(render("quads", "--output-primitive", "triangle_strip", "--max-vertices", "4"))
    halves = covered(
        render("halves", "--output-primitive", "triangle_strip", "--max-vertices", "3")
    )
    dots = covered(render("dots", "--output-primitive", "points", "--max-vertices", "4"))
    # each quad spans 0.4 of the 2-unit clip square: 12.8 -> 12 pixel centres a side
    assert quads == 3 * 12 * 12
    assert 0.4 * quads < halves < 0.6 * quads  # one triangle of the strip's two
    assert dots == 3 * 4  # the corners only, one pixel each
    # the loop is counted: without --max-vertices it links, and nothing is to be noted
    capsys.readouterr()
    assert cli_main(["check", *shaders]) == 0
    assert "warning" not in capsys.readouterr().err
    assert cli_main(["check", *shaders, "--max-vertices", "4"]) == 0


# -- gs-shrink (slide 79) -------------------------------------------------------------------


@pytest.mark.parametrize("mesh_name", ["sphere", "torus"])
@pytest.mark.parametrize("factor", [0.7, 0.25, 1.0])
def test_shrink_keeps_centroids_and_scales_areas(mesh_name: str, factor: float, gl) -> None:
    mesh = sw.load_mesh(mesh_name)
    model = Model(translate=(0.3, -0.2, 0.1), rotate=(10.0, 20.0, 30.0)).matrix()
    cap = sw.capture(
        SHRINK / "shrink.vert",
        SHRINK / "shrink.geom",
        varyings=["gWorld", "gNormal"],
        mesh=mesh,
        primitive="triangles",
        model=model,
        uniforms={"Shrink": factor},
    )
    assert cap.primitives == mesh.triangle_count
    original = gc.corners(mesh, model)
    got = gc.primitives(cap["gWorld"], 3).astype(np.float64)
    np.testing.assert_allclose(gc.centroids(got), gc.centroids(original), atol=2e-6)
    ratio = gc.areas(got) / gc.areas(original)
    np.testing.assert_allclose(ratio, factor**2, rtol=2e-4)
    np.testing.assert_allclose(got, gc.shrunk(original, factor), atol=2e-6)
    # flat shading: each corner carries its face's unit normal
    normals = gc.primitives(cap["gNormal"], 3)
    np.testing.assert_allclose(
        normals, np.repeat(gc.face_normals(original)[:, None], 3, 1), atol=1e-5
    )


# -- hedgehog (slide 91) ----------------------------------------------------------------------


def test_hedgehog_lines_are_vertex_and_face_normals(gl) -> None:
    mesh = sw.load_mesh(HEDGEHOG / "torus_lowpoly.obj")
    # a non-uniform scale: the normals must follow the inverse transpose
    model = Model(translate=(0.1, 0.2, -0.3), rotate=(25.0, 15.0, 0.0), scale=(1.0, 0.6, 1.3))
    length = 0.2
    cap = sw.capture(
        HEDGEHOG / "hedgehog.vert",
        HEDGEHOG / "hedgehog.geom",
        varyings=["gWorld", "gColor"],
        mesh=mesh,
        primitive="triangles",
        model=model.matrix(),
        uniforms={"NormalLength": length},
    )
    m = mesh.triangle_count
    assert cap.primitive_type == "lines"
    assert cap.primitives == 4 * m  # 3 vertex normals and 1 face normal per triangle
    lines = gc.primitives(cap["gWorld"], 2).reshape(m, 4, 2, 3).astype(np.float64)
    vertex_lines, face_lines = gc.hedgehog(mesh, length, model.matrix())
    np.testing.assert_allclose(lines[:, :3], vertex_lines, atol=3e-6)
    np.testing.assert_allclose(lines[:, 3], face_lines, atol=3e-6)
    spine = np.linalg.norm(lines[:, :, 1] - lines[:, :, 0], axis=-1)
    np.testing.assert_allclose(spine, length, rtol=1e-5)
    colours = gc.primitives(cap["gColor"], 2).reshape(m, 4, 2, 4)
    assert np.all(colours[:, :3] == colours[0, 0, 0]) and np.all(colours[:, 3] == colours[0, 3, 0])
    assert not np.array_equal(colours[0, 0, 0], colours[0, 3, 0])

    only_faces = sw.capture(
        HEDGEHOG / "hedgehog.vert",
        HEDGEHOG / "hedgehog.geom",
        varyings=["gWorld"],
        mesh=mesh,
        primitive="triangles",
        model=model.matrix(),
        uniforms={"NormalLength": length, "ShowVertexNormals": False},
    )
    assert only_faces.primitives == m
    np.testing.assert_allclose(gc.primitives(only_faces["gWorld"], 2), face_lines, atol=3e-6)


def test_hedgehog_example_draws_lines_over_the_shaded_mesh(gl) -> None:
    runner = ProjectRunner.open(HEDGEHOG)
    with_lines = runner.render_frame(0)
    runner_off = ProjectRunner.open(
        HEDGEHOG, uniforms={"ShowVertexNormals": False, "ShowFaceNormals": False}
    )
    without = runner_off.render_frame(0)
    yellow = np.array([1.0, 0xD2 / 255, 0x3F / 255])
    pink = np.array([1.0, 0x4F / 255, 0xA3 / 255])
    for colour in (yellow, pink):
        exact = np.abs(with_lines[..., :3] - colour).max(axis=-1) < 1e-3
        assert exact.sum() > 200
        assert not (np.abs(without[..., :3] - colour).max(axis=-1) < 1e-3).any()


# -- silhouette (slides 84, 89-90) ------------------------------------------------------------


def grazing_margin(mesh: Mesh, eye: np.ndarray) -> float:
    """Smallest |cos| between a face normal and the direction to the eye over all faces.

    The GPU decides front/back in float32; far from zero its sign is the CPU's.
    """
    tri = gc.corners(mesh)
    normals = gc.face_normals(tri)
    to_eye = eye - tri[:, 0]
    cos = (normals * to_eye).sum(axis=1) / np.linalg.norm(to_eye, axis=1)
    return float(np.abs(cos).min())


def silhouette_capture(mesh: Mesh, eye: tuple[float, float, float], tolerance: float = 0.0):
    return sw.capture(
        SILHOUETTE / "silhouette.vert",
        SILHOUETTE / "silhouette.geom",
        varyings=["gWorld"],
        mesh=mesh,
        primitive="triangles_adjacency",
        camera=Camera(eye=eye, target=(0.0, 0.0, 0.0)),
        uniforms={"Tolerance": tolerance},
    )


def open_bowl() -> Mesh:
    """An icosphere cut below z = -0.35: an open mesh whose rim is a boundary."""
    ico = sw.load_mesh("icosphere")
    keep = ico.positions[ico.indices].mean(axis=1)[:, 2] > -0.35
    return Mesh.from_arrays(ico.positions, ico.indices[keep], name="bowl")


def write_obj(mesh: Mesh, path: Path) -> Path:
    mesh.to_trimesh().export(path, file_type="obj")
    return path


def annulus() -> Mesh:
    import trimesh

    shape = trimesh.creation.annulus(r_min=0.45, r_max=1.0, height=0.5, sections=48)
    return Mesh.from_arrays(shape.vertices, shape.faces, name="annulus")


@pytest.mark.parametrize(
    ("source", "eye"),
    [
        ("sphere", (0.7, 0.9, 3.1)),
        ("torus", (-0.7, 1.3, 3.2)),
        ("annulus.obj", (1.3, 2.1, 2.3)),
        ("bowl.obj", (0.5, -1.4, -2.6)),  # looking into the bowl from below: rim + outline
    ],
)
def test_silhouette_edges_equal_the_cpu_ground_truth(
    source: str, eye: tuple[float, float, float], tmp_path: Path, gl
) -> None:
    if source == "annulus.obj":
        mesh = sw.load_mesh(write_obj(annulus(), tmp_path / source))
    elif source == "bowl.obj":
        mesh = sw.load_mesh(write_obj(open_bowl(), tmp_path / source))
    else:
        mesh = sw.load_mesh(source)
    assert grazing_margin(mesh, np.asarray(eye)) > 1e-4  # no face is ambiguous in float32
    cap = silhouette_capture(mesh, eye)
    assert cap.primitive_type == "lines"
    edges = gc.edge_set(gc.primitives(cap["gWorld"], 2), mesh)
    expected = silhouette_edges(mesh, eye)
    assert len(expected) > 20
    assert cap.primitives == len(expected)  # each edge once: only its front side emits it
    assert edges == expected
    if source == "bowl.obj":
        # the rim is part of it: boundary edges of front faces count
        boundary = {e for e in expected if len(_faces_of(mesh, e)) == 1}
        assert len(boundary) > 10


def _faces_of(mesh: Mesh, edge: frozenset[int]) -> list[int]:
    mapping, _ = mesh.weld_map()
    tri = mapping[mesh.indices.astype(np.int64)]
    i, j = tuple(edge)
    return [t for t, row in enumerate(tri) if i in row and j in row]


def test_silhouette_tolerance_thickens_the_silhouette(gl) -> None:
    mesh = sw.load_mesh("torus")
    eye = (-0.7, 1.3, 3.2)
    exact = gc.edge_set(gc.primitives(silhouette_capture(mesh, eye)["gWorld"], 2), mesh)
    wide = gc.edge_set(gc.primitives(silhouette_capture(mesh, eye, 0.1)["gWorld"], 2), mesh)
    assert exact < wide  # a strict superset: near-grazing edges join
    assert len(wide) > 1.5 * len(exact)


def test_silhouette_example_captures_its_own_silhouette(gl) -> None:
    """The example project's pass 2, with the exact condition, is the CPU's silhouette."""
    runner = ProjectRunner.open(SILHOUETTE, uniforms={"Tolerance": 0.0})
    runner.run_frame(0)
    cap = runner.captures["silhouette"]
    silhouette_pass = runner.project.passes[1]
    world = sw.load_mesh(silhouette_pass.mesh).transformed(silhouette_pass.model.matrix())
    eye = runner.project.camera.eye
    assert grazing_margin(world, np.asarray(eye)) > 1e-4
    assert gc.edge_set(gc.primitives(cap["gWorld"], 2), world) == silhouette_edges(world, eye)
    # and the green lines are in the image, on top of the shaded torus
    image = runner.read()
    green = (image[..., 1] > 0.9) & (image[..., 0] < 0.3) & (image[..., 2] < 0.4)
    assert green.sum() > 300


# -- feedback: subdivision fed back through transform feedback ------------------------------


def subdivide(mesh: Mesh, *, levels: int = 1, sphere: bool = True):
    return sw.capture(
        FEEDBACK / "subdivide.vert",
        FEEDBACK / "subdivide.geom",
        varyings=["gPosition"],
        mesh=mesh,
        primitive="triangles",
        defines={"LEVELS": levels},
        uniforms={"ProjectToSphere": sphere},
    )


def test_feedback_twice_subdivides_the_icosahedron_onto_the_sphere(gl) -> None:
    base = sw.load_mesh(FEEDBACK / "icosahedron.obj")
    first = subdivide(base)
    assert first.primitives == 4 * base.triangle_count
    second = subdivide(gc.mesh_from_triangles(first["gPosition"]))
    assert second.primitives == 16 * base.triangle_count  # 1 -> 4 -> 16 per input
    points = second["gPosition"].astype(np.float64)
    np.testing.assert_allclose(np.linalg.norm(points, axis=1), 1.0, atol=1e-6)
    # the same triangles, in the same order, as two levels in one pass and as NumPy's
    one_pass = subdivide(base, levels=2)
    np.testing.assert_allclose(one_pass["gPosition"], second["gPosition"], atol=1e-6)
    expected = gc.subdivided(gc.corners(base), 2, radius=1.0)
    np.testing.assert_allclose(gc.primitives(points, 3), expected, atol=1e-6)


def test_feedback_twice_on_a_flat_mesh_stays_on_the_original_triangles(gl) -> None:
    base = sw.load_mesh("plane", subdivisions=8)
    first = subdivide(base, sphere=False)
    second = subdivide(gc.mesh_from_triangles(first["gPosition"]), sphere=False)
    m = base.triangle_count
    assert (first.primitives, second.primitives) == (4 * m, 16 * m)
    tri = gc.primitives(second["gPosition"], 3).astype(np.float64).reshape(m, 16, 3, 3)
    assert np.all(tri[..., 2] == 0.0)  # on the plane z = 0, exactly
    original = gc.corners(base)
    weights = gc.barycentric(tri.reshape(m, 48, 3), original)
    assert weights.min() > -1e-6 and weights.max() < 1 + 1e-6  # inside the parent triangle
    children = gc.areas(tri.reshape(-1, 3, 3)).reshape(m, 16)
    np.testing.assert_allclose(children.sum(axis=1), gc.areas(original), rtol=1e-5)
    np.testing.assert_allclose(
        children, np.repeat(gc.areas(original)[:, None] / 16, 16, axis=1), rtol=1e-4
    )


def test_feedback_example_captures_its_first_step(gl) -> None:
    runner = ProjectRunner.open(FEEDBACK)
    runner.run_frame(0)
    cap = runner.captures["level1"]
    base = sw.load_mesh(FEEDBACK / "icosahedron.obj")
    assert cap.primitives == 80
    expected = gc.subdivided(gc.corners(base), 1, radius=1.0)
    np.testing.assert_allclose(gc.primitives(cap["gPosition"], 3), expected, atol=1e-6)


# -- the examples' files: every uniform the artist tunes is annotated --------------------------


@pytest.mark.parametrize("folder", [AMPLIFY, SHRINK, HEDGEHOG, SILHOUETTE, FEEDBACK])
def test_example_shaders_are_modern_and_annotated(folder: Path) -> None:
    builtin = {
        "ModelToWorldMatrix", "ViewProjectionMatrix", "ModelViewProjectionMatrix",
        "ModelNormalMatrix", "CameraPosition", "LightPos", "Resolution", "CameraMatrix",
        "ProjectionMatrix",
    }  # fmt: skip
    for path in sorted(folder.glob("*.*")):
        if path.suffix not in (".vert", ".geom", ".frag") or path.name.startswith("slide78"):
            continue
        text = path.read_text()
        assert text.startswith("#version 330 core"), path.name
        for line in text.splitlines():
            match = re.match(r"\s*uniform\s+\w+\s+(\w+)\s*;", line)
            if match and match.group(1) not in builtin:
                assert "// @ui" in line, f"{path.name}: {line.strip()}"


def test_output_budget_over_the_driver_limit_is_refused(tmp_path: Path, gl) -> None:
    """The lecture's caveat, made portable: max_vertices x components must fit the limit."""
    geom = tmp_path / "big.geom"
    geom.write_text(
        "#version 330 core\nlayout(points) in;\n"
        "layout(triangle_strip, max_vertices = 128) out;\n"
        "out vec4 a;\nout vec4 b;\n"
        "void main() { a = vec4(0); b = vec4(0); gl_Position = vec4(0); EmitVertex(); }\n"
    )
    with pytest.raises(GLSLError, match="GL_MAX_GEOMETRY_TOTAL_OUTPUT_COMPONENTS") as info:
        sw.check(PASS_VERT, AMPLIFY / "amplify.frag", geom, primitive="points")
    assert "big.geom:3" in str(info.value) and "at most 85" in str(info.value)
