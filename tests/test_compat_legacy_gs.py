"""Legacy geometry shaders as old tutorials wrote them (GLSL 1.20 + EXT/ARB_geometry_shader4).

The shaders are written for this project in the style of those tutorials: array varyings
without ``in``, ``gl_FrontColorIn``/``gl_BackColorIn``/``gl_TexCoordIn``/``gl_PointSizeIn``,
``EmitVertex()`` in loops over ``gl_VerticesIn``, the ARB extension name, and the host's
``glProgramParameteri`` settings given as options. Each runs unchanged and is checked
against exact geometry: transform-feedback captures compared with NumPy, or float renders
compared with the colours NumPy computes for each pixel centre.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest

import shaderworks as sw
from shaderworks import geometry_checks as gc
from shaderworks.cli.main import main as cli_main
from shaderworks.errors import GLSLError
from shaderworks.glsl.legacy import convert_program, count_emits
from shaderworks.project.runner import ProjectRunner
from shaderworks.scene.camera import Camera

CAMERA = Camera(eye=(0.6, 0.8, 3.0), target=(0.0, 0.0, 0.0))

# -- the tutorial shaders ---------------------------------------------------------------------

# ozone3d-style pass-through: `int i;` declared before the loop, the loop over gl_VerticesIn
PASS_VERT = """#version 120
void main()
{
    gl_Position = gl_ModelViewProjectionMatrix * gl_Vertex;
}
"""
PASS_GEOM = """#version 120
#extension GL_EXT_geometry_shader4 : enable
void main(void)
{
    int i;
    for (i = 0; i < gl_VerticesIn; i++) {
        gl_Position = gl_PositionIn[i];
        EmitVertex();
    }
    EndPrimitive();
}
"""

# explode along the face normal: `varying vec3 normal[];` is an input (no `in`), the plain
# `varying vec3 faceNormal;` an output; positions travel in object space
EXPLODE_VERT = """#version 120
varying vec3 normal;
void main()
{
    normal = gl_Normal;
    gl_Position = gl_Vertex;
}
"""
EXPLODE_GEOM = """#version 120
#extension GL_EXT_geometry_shader4 : enable
uniform float Distance;
varying vec3 normal[];
varying vec3 faceNormal;
void main()
{
    vec3 n = normalize(normal[0] + normal[1] + normal[2]);
    for (int i = 0; i < 3; ++i) {
        faceNormal = n;
        gl_Position = gl_ModelViewProjectionMatrix * (gl_PositionIn[i] + vec4(Distance * n, 0.0));
        EmitVertex();
    }
    EndPrimitive();
}
"""

# hedgehog: one line per vertex along its normal, `varying in` spelled out, sized array
HEDGEHOG_VERT = """#version 120
varying vec3 vNormal;
void main()
{
    vNormal = gl_Normal;
    gl_Position = gl_Vertex;
}
"""
HEDGEHOG_GEOM = """#version 120
#extension GL_EXT_geometry_shader4 : enable
#define LENGTH 0.25
varying in vec3 vNormal[3];
void main()
{
    for (int i = 0; i < gl_VerticesIn; i++) {
        vec4 base = gl_PositionIn[i];
        gl_Position = gl_ModelViewProjectionMatrix * base;
        EmitVertex();
        gl_Position = gl_ModelViewProjectionMatrix * (base + vec4(LENGTH * vNormal[i], 0.0));
        EmitVertex();
        EndPrimitive();
    }
}
"""

# colour and texture coordinates through the fixed-function varyings, ARB spelling
COLOR_VERT = """#version 120
void main()
{
    gl_FrontColor = vec4(0.5 * gl_Vertex.xy + 0.5, 0.25, 1.0);
    gl_TexCoord[0] = gl_MultiTexCoord0;
    gl_Position = gl_Vertex;
}
"""
COLOR_GEOM = """#version 120
#extension GL_ARB_geometry_shader4 : enable
void main()
{
    for (int i = 0; i < gl_VerticesIn; ++i) {
        gl_FrontColor = gl_FrontColorIn[i];
        gl_TexCoord[0] = gl_TexCoordIn[i][0];
        gl_Position = gl_PositionIn[i];
        EmitVertex();
    }
    EndPrimitive();
}
"""
COLOR_FRAG = """#version 120
void main()
{
    gl_FragColor = vec4(gl_Color.rg, gl_TexCoord[0].st);
}
"""

# wireframe: each triangle as a closed line strip, corner k = i or 0 for the last one
WIRE_GEOM = """#version 120
#extension GL_EXT_geometry_shader4 : enable
void main()
{
    for (int i = 0; i <= gl_VerticesIn; i++) {
        int k = (i == gl_VerticesIn) ? 0 : i;
        gl_TexCoord[0] = gl_TexCoordIn[k][0];
        gl_Position = gl_PositionIn[k];
        EmitVertex();
    }
    EndPrimitive();
}
"""

# sprites: a square per point, sized by the vertex shader's gl_PointSize, coloured by its
# gl_BackColor
SPRITE_VERT = """#version 120
void main()
{
    gl_PointSize = 2.0 + 4.0 * gl_Vertex.x;
    gl_BackColor = vec4(0.25, gl_Vertex.x, 0.75, 1.0);
    gl_Position = gl_Vertex;
}
"""
SPRITE_GEOM = """#version 120
#extension GL_EXT_geometry_shader4 : enable
void main()
{
    float h = 0.05 * gl_PointSizeIn[0];
    const float corner[8] = float[8](-1.0, -1.0, 1.0, -1.0, -1.0, 1.0, 1.0, 1.0);
    for (int c = 0; c < 8; c += 2) {
        gl_FrontColor = gl_BackColorIn[0];
        gl_Position = gl_PositionIn[0] + vec4(h * corner[c], h * corner[c + 1], 0.0, 0.0);
        EmitVertex();
    }
    EndPrimitive();
}
"""
SPRITE_FRAG = "#version 120\nvoid main() { gl_FragColor = gl_Color; }\n"
SPRITES_OBJ = "v 0.2 0.3 0\nv 0.5 -0.4 0\nv 0.8 0.1 0\nf 1 2 3\n"  # drawn as points

# a loop bound by a uniform: no constant count, so max_vertices is the most GL allows
RAYS_GEOM = """#version 120
#extension GL_EXT_geometry_shader4 : enable
uniform int Rays;
void main()
{
    for (int i = 0; i < Rays; i++) {
        gl_Position = gl_PositionIn[0] + vec4(0.01 * float(i), 0.0, 0.0, 0.0);
        EmitVertex();
    }
}
"""


def clip(mesh: sw.Mesh, points: np.ndarray | None = None) -> np.ndarray:
    """Clip coordinates of object-space points (default: the mesh's corners by triangle)."""
    if points is None:
        points = mesh.positions[mesh.indices.reshape(-1)]
    mvp = CAMERA.projection_matrix(1.0).astype(np.float64) @ CAMERA.view_matrix()
    return np.c_[points, np.ones(len(points))] @ mvp.T


def geometry_text(program: object) -> str:
    return program.stages["geometry"].text  # type: ignore[attr-defined]


# -- straight from the tutorials ---------------------------------------------------------------


def test_pass_through_loop_over_vertices_in(gl) -> None:
    mesh = sw.load_mesh("cube")
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # counted: no note
        cap = sw.capture(
            PASS_VERT,
            PASS_GEOM,
            varyings=["gl_Position"],
            mesh=mesh,
            primitive="triangles",
            camera=CAMERA,
        )
    assert cap.primitive_type == "triangles"
    assert cap.primitives == mesh.triangle_count
    np.testing.assert_allclose(cap["gl_Position"], clip(mesh), atol=2e-6)
    program = sw.check(PASS_VERT, WHITE_FRAG, PASS_GEOM, mesh=mesh, primitive="triangles")
    assert "layout(triangle_strip, max_vertices = 3) out;" in geometry_text(program)


def test_explode_with_array_varying_without_in(gl) -> None:
    mesh = sw.load_mesh("cube")
    d = 0.3
    cap = sw.capture(
        EXPLODE_VERT,
        EXPLODE_GEOM,
        varyings=["gl_Position", "faceNormal"],
        mesh=mesh,
        primitive="triangles",
        camera=CAMERA,
        uniforms={"Distance": d},
    )
    corners = mesh.positions[mesh.indices]  # (T, 3, 3)
    normals = mesh.normals[mesh.indices].sum(axis=1)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    moved = corners + d * normals[:, None, :]
    np.testing.assert_allclose(cap["gl_Position"], clip(mesh, moved.reshape(-1, 3)), atol=3e-6)
    np.testing.assert_allclose(
        gc.primitives(cap["faceNormal"], 3), np.repeat(normals[:, None], 3, axis=1), atol=1e-6
    )


def test_hedgehog_counts_two_vertices_per_loop_turn(gl) -> None:
    mesh = sw.load_mesh("cube")
    program = sw.check(HEDGEHOG_VERT, WHITE_FRAG, HEDGEHOG_GEOM, mesh=mesh, primitive="triangles")
    assert "max_vertices = 6) out;" in geometry_text(program)  # 2 per turn, 3 turns
    cap = sw.capture(
        HEDGEHOG_VERT,
        HEDGEHOG_GEOM,
        varyings=["gl_Position"],
        mesh=mesh,
        primitive="triangles",
        camera=CAMERA,
        output_primitive="line_strip",
    )
    assert cap.primitive_type == "lines"
    assert cap.primitives == 3 * mesh.triangle_count
    corners = mesh.positions[mesh.indices.reshape(-1)]
    tips = corners + 0.25 * mesh.normals[mesh.indices.reshape(-1)]
    expected = np.stack([clip(mesh, corners), clip(mesh, tips)], axis=1)
    np.testing.assert_allclose(gc.primitives(cap["gl_Position"], 2), expected, atol=2e-6)


def pixel_centres(size: int) -> tuple[np.ndarray, np.ndarray]:
    """NDC x and y of every pixel centre, row 0 at the top (as sw.render returns them)."""
    coord = (np.arange(size) + 0.5) / size * 2.0 - 1.0
    x, y = np.meshgrid(coord, coord[::-1])
    return x, y


def test_front_color_and_texcoord_in_reach_the_fragment_shader(gl) -> None:
    size = 32
    image = sw.render(COLOR_VERT, COLOR_FRAG, COLOR_GEOM, mesh="quad", size=(size, size))
    x, y = pixel_centres(size)
    expected = np.stack([0.5 * x + 0.5, 0.5 * y + 0.5, 0.5 * x + 0.5, 0.5 * y + 0.5], axis=-1)
    np.testing.assert_allclose(image, expected, atol=1e-5)


def test_back_color_in_and_point_size_in(tmp_path: Path, gl) -> None:
    (tmp_path / "points.obj").write_text(SPRITES_OBJ)
    points = sw.load_mesh(tmp_path / "points.obj").positions
    cap = sw.capture(
        SPRITE_VERT, SPRITE_GEOM, varyings=["gl_Position"], mesh=tmp_path / "points.obj"
    )
    assert cap.primitives == 2 * len(points)  # a strip of 4: two triangles per point
    half = 0.05 * (2.0 + 4.0 * points[:, 0])
    signs = np.array([[-1, -1], [1, -1], [-1, 1], [1, 1]], dtype=np.float64)
    expected = points[:, None, :2] + half[:, None, None] * signs[None]
    got = gc.primitives(cap["gl_Position"], 3).reshape(len(points), 6, 4)  # strips: 2 each
    for p in range(len(points)):
        corners = {tuple(np.round(v[:2].astype(np.float64), 5)) for v in got[p]}
        assert corners == {tuple(np.round(c, 5)) for c in expected[p]}
    # the colour: gl_BackColorIn[0] written as gl_FrontColor, read as gl_Color
    size = 100
    image = sw.render(
        SPRITE_VERT, SPRITE_FRAG, SPRITE_GEOM, mesh=tmp_path / "points.obj", size=(size, size),
        primitive="points", clear=(0.0, 0.0, 0.0, 0.0),
    )  # fmt: skip
    for x, y, _ in points:
        col = int((x + 1.0) / 2.0 * size)
        row = size - 1 - int((y + 1.0) / 2.0 * size)
        np.testing.assert_allclose(image[row, col], [0.25, x, 0.75, 1.0], atol=1e-6)
    # outside the squares: the clear colour
    inside = np.zeros((size, size), bool)
    px, py = pixel_centres(size)
    for (x, y, _), h in zip(points, half, strict=True):
        inside |= (abs(px - x) < h) & (abs(py - y) < h)
    assert (image[~inside] == 0.0).all()
    assert (image[inside][:, 3] == 1.0).all()


def test_wireframe_with_texcoord_in_counts_the_closing_vertex(gl) -> None:
    mesh = sw.load_mesh("quad")
    program = sw.check(
        COLOR_VERT,
        WHITE_FRAG,
        WIRE_GEOM,
        mesh=mesh,
        primitive="triangles",
        output_primitive="line_strip",
    )
    assert "layout(line_strip, max_vertices = 4) out;" in geometry_text(program)
    cap = sw.capture(
        COLOR_VERT,
        WIRE_GEOM,
        varyings=["gl_Position"],
        mesh=mesh,
        primitive="triangles",
        output_primitive="line_strip",
    )
    assert cap.primitives == 3 * mesh.triangle_count
    corners = mesh.positions[mesh.indices]  # (T, 3, 3)
    edges = np.stack([corners, np.roll(corners, -1, axis=1)], axis=2)  # (T, 3, 2, 3)
    got = gc.primitives(cap["gl_Position"], 2).reshape(mesh.triangle_count, 3, 2, 4)
    np.testing.assert_allclose(got[..., :3], edges, atol=1e-7)
    np.testing.assert_array_equal(got[..., 3], 1.0)
    # gl_TexCoordIn[k][0] reaches gl_TexCoord[0]: the quad's uv is (x, y) / 2 + 1/2, so every
    # line fragment shows its own position (within the half pixel it lies off the line)
    size = 64
    image = sw.render(
        COLOR_VERT,
        "#version 120\nvoid main() { gl_FragColor = vec4(gl_TexCoord[0].st, 0.0, 1.0); }\n",
        WIRE_GEOM,
        mesh=mesh,
        size=(size, size),
        output_primitive="line_strip",
        clear=(0.0, 0.0, 0.0, 0.0),
    )
    lit = image[..., 3] > 0
    assert lit.sum() > size  # the diagonal (twice) and what the clip border leaves
    x, y = pixel_centres(size)
    uv = np.stack([0.5 * x + 0.5, 0.5 * y + 0.5], axis=-1)
    np.testing.assert_allclose(image[lit][:, :2], uv[lit], atol=1.0 / size)
    assert (image[~lit] == 0.0).all()


# -- max_vertices from loops -------------------------------------------------------------------


@pytest.mark.parametrize(
    ("loop", "vertices_in", "count"),
    [
        ("for (int i = 0; i < gl_VerticesIn; i++)", 6, 6),
        ("for (int i = 0; i <= gl_VerticesIn; ++i)", 3, 4),
        ("for (int i = 3; i > 0; i--)", None, 3),
        ("for (int i = 10; i >= 0; i -= 5)", None, 3),
        ("for (int i = 0; N > i; i = i + 2)", None, 4),  # N = 8 by #define
        ("for (int i = 0; i < M; i += 1)", None, 12),  # const int M = N + 4
        ("for (float t = 0.0; t <= 1.0; t += 0.25)", None, 5),
        ("for (float t = 0.0; t < 1.0; t += 0.25)", None, 5),  # one more: rounding
        ("for (int i = 0; i < 3; i++) for (int j = 0; j < 2; j++)", None, 6),
        ("for (int i = 0; i < 0; i++)", None, 0),
    ],
)
def test_loop_counts(loop: str, vertices_in: int | None, count: int) -> None:
    gs = (
        "#define N 8\nconst int M = N + 4;\n"
        f"void main() {{\n  {loop} {{ gl_Position = vec4(0.0); EmitVertex(); }}\n}}\n"
    )
    assert count_emits(gs, vertices_in) == (count, False)


@pytest.mark.parametrize(
    "loop",
    [
        "for (int i = 0; i < Rays; i++)",  # a uniform
        "for (int i = 0; i < 3; i--)",  # runs away from its bound
        "for (int i = 0; i != 3; i += 2)",  # steps over it
        "int i = 0; while (i++ < 3)",
        "for (int i = 0; i < 3 && i < Rays; i++)",
    ],
)
def test_loops_that_cannot_be_counted(loop: str) -> None:
    gs = f"uniform int Rays;\nvoid main() {{\n  {loop} {{ EmitVertex(); }}\n}}\n"
    assert count_emits(gs)[1] is True


def test_helpers_and_branches_in_loops_are_upper_bounds() -> None:
    gs = """
void corner(vec4 p) { gl_Position = p; EmitVertex(); }
void main() {
    for (int i = 0; i < gl_VerticesIn; i++)
        if (i == 0) { corner(gl_PositionIn[i]); corner(gl_PositionIn[i]); }
        else corner(gl_PositionIn[i]);
    EndPrimitive();
    do { EndPrimitive(); } while (false);  // a loop that emits nothing does not matter
    corner(vec4(0.0));
}
"""
    assert count_emits(gs, 3) == (3 * 3 + 1, False)


def test_uncountable_loop_takes_the_most_gl_allows_with_a_note(tmp_path: Path, gl) -> None:
    # gl_Position alone: 4 components, 1024 / 4 = 256 vertices (the GL minimum of
    # GL_MAX_GEOMETRY_OUTPUT_VERTICES; llvmpipe allows 1024)
    out = convert_program(
        {"geometry": RAYS_GEOM}, output_primitive="points", source_name={"geometry": "rays.geom"}
    )["geometry"]
    assert "layout(points, max_vertices = 256) out;" in out.text
    assert len(out.notes) == 1 and out.notes[0][0] == 6  # the line of the loop
    assert "max_vertices = 256" in out.notes[0][1] and "--max-vertices" in out.notes[0][1]
    # with gl_FrontColor too: 8 components per vertex -> 128; a driver's own limits are used
    colored = RAYS_GEOM.replace("EmitVertex();", "gl_FrontColor = vec4(1.0); EmitVertex();")
    out = convert_program({"geometry": colored}, output_primitive="points")["geometry"]
    assert "max_vertices = 128) out;" in out.text
    out = convert_program(
        {"geometry": colored},
        output_primitive="points",
        max_output_vertices=1024,
        max_output_components=4096,
    )["geometry"]
    assert "max_vertices = 512) out;" in out.text
    # through the API: it runs, emits what the uniform asks for, and the note names the file
    (tmp_path / "rays.geom").write_text(RAYS_GEOM)
    (tmp_path / "points.obj").write_text(SPRITES_OBJ)
    with pytest.warns(UserWarning, match=r"rays\.geom:6: EmitVertex\(\) runs in a loop"):
        cap = sw.capture(
            "#version 120\nvoid main() { gl_Position = gl_Vertex; }\n",
            tmp_path / "rays.geom",
            varyings=["gl_Position"],
            mesh=tmp_path / "points.obj",
            output_primitive="points",
            uniforms={"Rays": 5},
        )
    assert cap.primitives == 3 * 5
    positions = sw.load_mesh(tmp_path / "points.obj").positions
    offsets = 0.01 * np.arange(5)
    expected = positions[:, None, :] + np.c_[offsets, np.zeros((5, 2))][None]
    np.testing.assert_allclose(cap["gl_Position"][:, :3], expected.reshape(-1, 3), atol=1e-7)
    # the real bound given: no note
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        convert_program({"geometry": RAYS_GEOM}, output_primitive="points", max_vertices=8)


def test_counted_loop_over_the_limits_is_refused_with_the_place() -> None:
    gs = PASS_GEOM.replace("i < gl_VerticesIn", "i < 400 * gl_VerticesIn")
    with pytest.raises(GLSLError) as info:
        convert_program(
            {"geometry": gs}, input_primitive="triangles", source_name={"geometry": "big.geom"}
        )
    assert "emits up to 1200 vertices" in str(info.value)
    assert "GL_MAX_GEOMETRY_OUTPUT_VERTICES" in str(info.value)
    assert info.value.place == "big.geom:8"  # the EmitVertex()
    assert "--max-vertices" in (info.value.hint or "")
    # fewer vertices, but over the output components: 300 x 4 > 1024
    gs = PASS_GEOM.replace("i < gl_VerticesIn", "i < 100 * gl_VerticesIn")
    with pytest.raises(GLSLError, match="max_vertices 300 = 1200") as info:
        convert_program(
            {"geometry": gs}, input_primitive="triangles", source_name={"geometry": "big.geom"}
        )
    assert info.value.place == "big.geom:8"


# -- errors name file:line and the fix -------------------------------------------------------


def test_array_varying_read_past_vertex_zero_needs_the_primitive(tmp_path: Path) -> None:
    with pytest.raises(GLSLError) as info:
        convert_program({"geometry": EXPLODE_GEOM}, source_name={"geometry": "explode.geom"})
    assert info.value.place == "explode.geom:8"  # normal[1], the first read past vertex 0
    assert "--primitive" in (info.value.hint or "")


def test_unindexed_position_in_names_the_line() -> None:
    gs = PASS_GEOM.replace("gl_PositionIn[i]", "gl_PositionIn")
    with pytest.raises(GLSLError, match=r"gl_PositionIn must be indexed") as info:
        convert_program(
            {"geometry": gs}, input_primitive="triangles", source_name={"geometry": "pass.geom"}
        )
    assert info.value.place == "pass.geom:7"


# -- host settings (glProgramParameteri) from the command line and the project file ----------

# one point per corner: what GL_GEOMETRY_INPUT_TYPE says decides how many
CORNERS_GEOM = """#version 120
#extension GL_ARB_geometry_shader4 : enable
void main()
{
    for (int i = 0; i < gl_VerticesIn; i++) {
        gl_Position = gl_PositionIn[i];
        EmitVertex();
    }
}
"""
TRIANGLE_OBJ = "v -0.5 -0.5 0\nv 0.5 -0.5 0\nv 0 0.5 0\nf 1 2 3\n"
FLAT_VERT = "#version 120\nvoid main() { gl_Position = gl_Vertex; }\n"
WHITE_FRAG = "#version 120\nvoid main() { gl_FragColor = vec4(1.0); }\n"


def lit_pixels(image: np.ndarray) -> set[tuple[int, int]]:
    return {(int(r), int(c)) for r, c in zip(*np.nonzero(image[..., 3] > 0), strict=True)}


def corner_pixels(size: int) -> set[tuple[int, int]]:
    """The pixels the triangle's corners fall in (at 31 x 31 none is on a pixel edge)."""
    points = np.array([[-0.5, -0.5], [0.5, -0.5], [0.0, 0.5]])
    cols = np.floor((points[:, 0] + 1.0) / 2.0 * size).astype(int)
    rows = size - 1 - np.floor((points[:, 1] + 1.0) / 2.0 * size).astype(int)
    return set(zip(rows.tolist(), cols.tolist(), strict=True))


def test_cli_flags_set_the_host_parameters(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    for name, text in {
        "flat.vert": FLAT_VERT,
        "corners.geom": CORNERS_GEOM,
        "white.frag": WHITE_FRAG,
        "tri.obj": TRIANGLE_OBJ,
    }.items():
        (tmp_path / name).write_text(text)
    out = tmp_path / "corners.npy"
    args = [
        "render", "-v", str(tmp_path / "flat.vert"), "-g", str(tmp_path / "corners.geom"),
        "-f", str(tmp_path / "white.frag"), "--mesh", str(tmp_path / "tri.obj"),
        "--primitive", "GL_TRIANGLES", "--output-primitive", "GL_POINTS",
        "--size", "31x31", "-o", str(out),
    ]  # fmt: skip
    assert cli_main(args) == 0, capsys.readouterr().err
    assert lit_pixels(np.load(out)) == corner_pixels(31)
    # --max-vertices 2 (GL_GEOMETRY_VERTICES_OUT) drops the third corner
    assert cli_main([*args, "--max-vertices", "2"]) == 0, capsys.readouterr().err
    assert len(lit_pixels(np.load(out))) == 2
    # convert-legacy prints the layout the flags make
    assert cli_main(["convert-legacy", str(tmp_path / "corners.geom"), "--primitive",
                     "GL_TRIANGLES", "--output-primitive", "points"]) == 0  # fmt: skip
    text = capsys.readouterr().out
    assert "layout(triangles) in;" in text and "layout(points, max_vertices = 3) out;" in text
    # GL_LINES_ADJACENCY_EXT: 4 vertices per primitive (shaderworks makes the adjacency
    # primitives from the mesh's edges), so every vertex is a corner of some primitive
    (tmp_path / "two.obj").write_text(TRIANGLE_OBJ + "v 0 0 0\nf 1 3 4\n")
    args[args.index("--primitive") + 1] = "GL_LINES_ADJACENCY_EXT"
    args[args.index("--mesh") + 1] = str(tmp_path / "two.obj")
    assert cli_main(args) == 0, capsys.readouterr().err
    assert lit_pixels(np.load(out)) == corner_pixels(31) | {(15, 15)}  # and (0, 0)
    # an uncountable loop: convert-legacy and render say which max_vertices they chose, where
    (tmp_path / "rays.geom").write_text(RAYS_GEOM)
    assert cli_main(["convert-legacy", str(tmp_path / "rays.geom")]) == 0
    err = capsys.readouterr().err
    assert f"warning: {tmp_path / 'rays.geom'}:6: EmitVertex() runs in a loop" in err
    assert "max_vertices = 256" in err and "--max-vertices" in err
    args[args.index("-g") + 1] = str(tmp_path / "rays.geom")
    assert cli_main([*args, "--set", "Rays=2"]) == 0
    assert f"{tmp_path / 'rays.geom'}:6:" in capsys.readouterr().err


def test_project_keys_set_the_host_parameters(tmp_path: Path, gl) -> None:
    for name, text in {
        "flat.vert": FLAT_VERT,
        "corners.geom": CORNERS_GEOM,
        "white.frag": WHITE_FRAG,
        "tri.obj": TRIANGLE_OBJ,
    }.items():
        (tmp_path / name).write_text(text)
    (tmp_path / "shaderworks.toml").write_text(
        '[project]\nsize = [32, 32]\n\n[[passes]]\nname = "corners"\nvertex = "flat.vert"\n'
        'geometry = "corners.geom"\nfragment = "white.frag"\nmesh = "tri.obj"\n'
        'primitive = "triangles"\ngeometry_input = "GL_TRIANGLES"\n'
        'geometry_output = "GL_POINTS"\ncapture = ["gl_Position"]\n'
    )
    runner = ProjectRunner.open(tmp_path)
    runner.run_frame(0)
    cap = runner.captures["corners"]
    assert cap.primitive_type == "points" and cap.primitives == 3
    np.testing.assert_allclose(
        cap["gl_Position"][:, :3], sw.load_mesh(tmp_path / "tri.obj").positions, atol=1e-7
    )
