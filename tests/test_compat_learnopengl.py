"""LearnOpenGL and engine conventions (issue 11, part 3), checked against NumPy.

* a LearnOpenGL-style lit cube (``aPos``/``aNormal``, ``model``/``view``/``projection``,
  world-space ``FragPos``/``Normal``, Phong with ``lightPos``/``viewPos``/``lightColor``)
  rendered with ``--camera`` and ``--turntable``, compared pixel by pixel with a ray cast of
  the same cube in NumPy;
* the same cube with ``layout (std140) uniform Matrices { mat4 projection; mat4 view; }``,
  and blocks whose members need std140 padding, read back value by value;
* the attribute-name families of tutorials and engines, captured by transform feedback.

The shaders are written for these tests.
"""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np
import pytest

import shaderworks as sw
from shaderworks.api import Renderer, make_draw
from shaderworks.cli.main import main
from shaderworks.scene.light import Light
from shaderworks.scene.mesh import Mesh

# -- the lit cube ------------------------------------------------------------------------

CUBE_VERTEX = """#version 330 core
layout (location = 0) in vec3 aPos;
layout (location = 1) in vec3 aNormal;

out vec3 FragPos;   // world space, as LearnOpenGL lights
out vec3 Normal;

uniform mat4 model;
uniform mat4 view;
uniform mat4 projection;
uniform mat3 normalMatrix;

void main()
{
    vec4 world = model * vec4(aPos, 1.0);
    FragPos = world.xyz;
    Normal = normalMatrix * aNormal;
    gl_Position = projection * view * world;
}
"""

# The same stage with the camera's matrices in LearnOpenGL's uniform block.
CUBE_VERTEX_BLOCK = CUBE_VERTEX.replace(
    "uniform mat4 view;\nuniform mat4 projection;\n",
    "layout (std140) uniform Matrices\n{\n    mat4 projection;\n    mat4 view;\n};\n",
)

CUBE_FRAGMENT = """#version 330 core
in vec3 FragPos;
in vec3 Normal;
out vec4 FragColor;

uniform vec3 lightPos;
uniform vec3 viewPos;
uniform vec3 lightColor;
uniform vec3 objectColor;

void main()
{
    vec3 n = normalize(Normal);
    vec3 toLight = normalize(lightPos - FragPos);
    float diffuse = max(dot(n, toLight), 0.0);
    vec3 toEye = normalize(viewPos - FragPos);
    float shine = pow(max(dot(toEye, reflect(-toLight, n)), 0.0), 16.0);
    FragColor = vec4((0.15 + diffuse + 0.4 * shine) * lightColor * objectColor, 1.0);
}
"""

OBJECT_COLOR = np.array([1.0, 0.5, 0.31])
LIGHT_POS = np.array([1.2, 2.0, 2.5])
LIGHT_COLOR = np.array([1.0, 0.9, 0.8])
SIZE = 48


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _phong(p: np.ndarray, n: np.ndarray, eye: np.ndarray, light: np.ndarray, color: np.ndarray):
    to_light = _unit(light - p)
    diffuse = np.maximum((n * to_light).sum(-1), 0.0)
    to_eye = _unit(eye - p)
    reflected = 2.0 * (n * to_light).sum(-1, keepdims=True) * n - to_light
    shine = np.maximum((to_eye * reflected).sum(-1), 0.0) ** 16
    return (0.15 + diffuse + 0.4 * shine)[..., None] * color * OBJECT_COLOR


def _rays(eye, target, up, fov_y: float, size: int, offset: tuple[float, float]):
    """World-space rays through the pixel points (x + 0.5 + dx, y + 0.5 + dy), row 0 on top."""
    eye, target, up = (np.asarray(v, np.float64) for v in (eye, target, up))
    back = _unit(eye - target)
    right = _unit(np.cross(up, back))
    true_up = np.cross(back, right)
    half = math.tan(math.radians(fov_y) / 2.0)
    k = np.arange(size) + 0.5
    x = (2.0 * (k + offset[0]) / size - 1.0) * half
    y = (1.0 - 2.0 * (k + offset[1]) / size) * half
    xs, ys = np.meshgrid(x, y)
    return _unit(xs[..., None] * right + ys[..., None] * true_up - back)


def _hit_box(origin: np.ndarray, direction: np.ndarray, half: np.ndarray):
    """Nearest hit of rays with the box |p_i| <= half_i: (t, face id 0..5 or -1)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / direction
        t0 = (-half - origin) * inv
        t1 = (half - origin) * inv
    near = np.minimum(t0, t1)
    far = np.maximum(t0, t1)
    t_enter = near.max(-1)
    axis = near.argmax(-1)
    hit = (t_enter <= far.min(-1)) & (t_enter > 0)
    sign = np.take_along_axis(direction, axis[..., None], -1)[..., 0] < 0  # entering a + face
    face = np.where(hit, axis * 2 + sign, -1)
    return t_enter, face


def expected_cube(
    eye,
    *,
    target=(0.0, 0.0, 0.0),
    up=(0.0, 1.0, 0.0),
    fov_y: float = 45.0,
    model: np.ndarray | None = None,
    light: np.ndarray = LIGHT_POS,
    color: np.ndarray = LIGHT_COLOR,
    size: int = SIZE,
):
    """(colour of every pixel, mask of pixels whose whole footprint sees one face or none).

    Rays are cast in the cube's own space (the inverse model matrix), the size-2 cube of
    ``--mesh cube``; normals go back with the inverse transpose, lighting is in world space.
    """
    model = np.eye(4) if model is None else np.asarray(model, np.float64)
    inverse = np.linalg.inv(model)
    eye = np.asarray(eye, np.float64)
    local_eye = (inverse @ np.append(eye, 1.0))[:3]
    faces = []
    for offset in [(0.0, 0.0), (-0.5, -0.5), (0.5, -0.5), (-0.5, 0.5), (0.5, 0.5)]:
        world_dir = _rays(eye, target, up, fov_y, size, offset)
        local_dir = world_dir @ inverse[:3, :3].T
        t, face = _hit_box(local_eye, local_dir, np.ones(3))
        faces.append(face)
        if offset == (0.0, 0.0):
            local_hit = local_eye + t[..., None] * local_dir
            centre_face = face
    clean = np.all([f == faces[0] for f in faces], axis=0)
    axis = np.clip(centre_face, 0, 5) // 2
    sign = np.where(centre_face % 2 == 1, 1.0, -1.0)  # odd ids: the + faces
    local_normal = np.zeros((size, size, 3))
    np.put_along_axis(local_normal, axis[..., None], sign[..., None], -1)
    world_hit = local_hit @ model[:3, :3].T + model[:3, 3]
    world_normal = _unit(local_normal @ np.linalg.inv(model[:3, :3]))  # (M^-T n) as rows
    rgb = _phong(world_hit, world_normal, eye, light, color)
    rgba = np.concatenate([rgb, np.ones((size, size, 1))], -1)
    rgba[centre_face < 0] = 0.0  # the clear colour
    return rgba, clean


def _compare(image: np.ndarray, eye, **kwargs) -> None:
    expected, clean = expected_cube(eye, **kwargs)
    assert clean.sum() > 0.8 * clean.size  # the comparison covers most pixels
    assert (expected[clean, 3] > 0).sum() > 200  # and plenty of lit cube
    np.testing.assert_allclose(image[clean], expected[clean], atol=2e-3)


def _vector(v) -> str:
    return ",".join(f"{float(c):g}" for c in v)


def _cli(tmp_path: Path, *args: str) -> None:
    (tmp_path / "cube.vs").write_text(CUBE_VERTEX, encoding="utf-8")
    (tmp_path / "cube.fs").write_text(CUBE_FRAGMENT, encoding="utf-8")
    code = main(
        [
            "render",
            "--vertex",
            str(tmp_path / "cube.vs"),
            "--fragment",
            str(tmp_path / "cube.fs"),
            "--mesh",
            "cube",
            "--size",
            f"{SIZE}x{SIZE}",
            "--set",
            f"objectColor={_vector(OBJECT_COLOR)}",
            "--set",
            f"lightPos={_vector(LIGHT_POS)}",
            "--set",
            f"lightColor={_vector(LIGHT_COLOR)}",
            *args,
        ]
    )
    assert code == 0


def test_lit_cube_with_camera(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """model/view/projection/normalMatrix/viewPos come from --camera; the rest from --set."""
    eye = (2.5, 1.8, 3.2)
    out = tmp_path / "cube.npy"
    _cli(tmp_path, "--camera", f"eye={_vector(eye)};target=0,0,0;fov=50", "-o", str(out))
    _compare(np.load(out), eye, fov_y=50.0)


def test_lit_cube_turntable(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Each turntable frame orbits the eye about +y through the target; viewPos follows."""
    eye = np.array([0.8, 1.5, 3.6])
    frames = 3
    _cli(
        tmp_path,
        "--camera",
        f"eye={_vector(eye)};target=0,0,0",
        "--frames",
        str(frames),
        "--turntable",
        "-o",
        str(tmp_path / "turn" / "f_%02d.npy"),
    )
    images = []
    for i in range(frames):
        angle = 2.0 * math.pi * i / frames  # right-handed about +y
        c, s = math.cos(angle), math.sin(angle)
        rotated = np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]) @ eye
        image = np.load(tmp_path / "turn" / f"f_{i:02d}.npy")
        _compare(image, rotated)
        images.append(image)
    assert np.abs(images[0] - images[1]).max() > 0.1  # the frames do differ


MODEL = np.array(
    [
        [0.9, -0.35, 0.0, 0.2],
        [0.3, 0.8, 0.2, -0.1],
        [0.1, -0.2, 1.3, 0.05],
        [0.0, 0.0, 0.0, 1.0],
    ]
)


@pytest.mark.parametrize("vertex", [CUBE_VERTEX, CUBE_VERTEX_BLOCK], ids=["uniforms", "block"])
def test_lit_cube_api_with_model_and_light(vertex: str) -> None:
    """A sheared, scaled model (normalMatrix matters) and a Light for lightPos/lightColor;
    the Matrices block gives the very same picture as plain uniforms."""
    eye = (-2.2, 2.0, 3.0)
    light = Light(position=(-1.5, 2.5, 1.0), color=(0.9, 1.0, 0.7), intensity=1.2)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # nothing about the block may be left unfed
        image = sw.render(
            vertex,
            CUBE_FRAGMENT,
            mesh="cube",
            size=(SIZE, SIZE),
            camera=f"eye={_vector(eye)};target=0,0,0",
            model=MODEL,
            lights=[light],
            uniforms={"objectColor": tuple(OBJECT_COLOR)},
        )
    _compare(
        image,
        eye,
        model=MODEL,
        light=np.array(light.position),
        color=np.array(light.color) * light.intensity,
    )


# -- uniform blocks: where the members lie ----------------------------------------------

# Members that need std140's padding: a vec3 followed by a float shares its 16 bytes, a
# float array has a 16-byte stride, a mat3's columns are padded to vec4s.
BLOCK_BODY = """
    float pad0;
    vec3 viewPos;
    float time;
    float gaps[3];
    mat3 normalMatrix;
    vec2 resolution;
    ivec2 unused;
    mat4 view;
"""

READBACK_FRAGMENT = """#version 330 core
{layout} uniform Scene {{{body}}} {instance};
out vec4 colour;
// pixel x reads value x of: viewPos (3), time, normalMatrix (9, by columns), resolution (2),
// view (16, by columns), gaps (3)
float value(int i)
{{
    if (i < 3) return {p}viewPos[i];
    if (i == 3) return {p}time;
    if (i < 13) return {p}normalMatrix[(i - 4) / 3][(i - 4) % 3];
    if (i < 15) return {p}resolution[i - 13];
    if (i < 31) return {p}view[(i - 15) / 4][(i - 15) % 4];
    return {p}gaps[i - 31] + float({p}unused.x);
}}
void main() {{ colour = vec4(value(int(gl_FragCoord.x)), 0.0, 0.0, 1.0); }}
"""


def _readback_source(layout: str, instance: str = "") -> str:
    prefix = f"{instance}." if instance else ""
    return READBACK_FRAGMENT.format(layout=layout, body=BLOCK_BODY, instance=instance, p=prefix)


def _expected_scene(eye, size: tuple[int, int], time: float, model: np.ndarray) -> np.ndarray:
    cam = sw.Camera(eye=eye, target=(0, 0, 0))
    view = cam.view_matrix().astype(np.float64)
    normal = np.linalg.inv(model[:3, :3]).T
    return np.concatenate(
        [eye, [time], normal.T.reshape(-1), size, view.T.reshape(-1), [0.0, 0.0, 0.0]]
    )


@pytest.mark.parametrize(
    ("layout", "instance"),
    [("layout(std140)", ""), ("layout(std140)", "scene"), ("", ""), ("layout(packed)", "s")],
    ids=["std140", "std140-instance", "shared", "packed"],
)
def test_block_members_read_back(layout: str, instance: str) -> None:
    """Every built-in member of a padded block arrives at its place (std140 from the
    declaration; shared and packed from the driver's offsets)."""
    eye = (1.0, 2.0, 4.0)
    size = (34, 1)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        image = sw.render(
            fragment=_readback_source(layout, instance),
            size=size,
            camera=f"eye={_vector(eye)};target=0,0,0",
            model=MODEL,
            time=1.75,
        )
    expected = _expected_scene(eye, size, 1.75, MODEL)
    np.testing.assert_allclose(image[0, :, 0], expected, rtol=1e-5, atol=1e-6)
    messages = [str(w.message) for w in caught]
    # pad0, gaps and unused are not built-ins: said once, they stay 0
    assert any("pad0, gaps, unused are not shaderworks built-ins" in m for m in messages), messages


def test_std140_offsets_match_the_driver() -> None:
    """The std140 offsets computed from the declaration are the ones the driver reports."""
    from shaderworks.gl.blocks import queried_members
    from shaderworks.gl.program import build_program, request_from
    from shaderworks.glsl.blocks import uniform_blocks

    body = (
        BLOCK_BODY
        + "    vec3 a3[2];\n    layout(row_major) mat3 rm;\n    mat2x3 m23;\n    mat3x2 m32[2];\n"
        + "    bool flag;\n    uvec3 u3;\n    float last;\n"
    )
    reads = " + ".join(
        f"float({e})"
        for e in (
            "pad0",
            "viewPos.x",
            "time",
            "gaps[2]",
            "normalMatrix[1][1]",
            "resolution.y",
            "unused.y",
            "view[3][2]",
            "a3[1].z",
            "rm[2][1]",
            "m23[1][2]",
            "m32[1][2][1]",
            "flag",
            "u3.z",
            "last",
        )
    )
    source = (
        f"#version 330 core\nlayout(std140) uniform Many {{{body}}};\nout vec4 c;\n"
        f"void main() {{ c = vec4({reads}); }}\n"
    )
    declared = uniform_blocks(source)["Many"]
    assert declared.problem is None
    compiled = build_program(request_from(fragment=source))
    asked = queried_members(compiled.program, {m.name: m for m in declared.members})
    assert asked is not None and set(asked) == {m.name for m in declared.members}
    for member in declared.members:
        driver = asked[member.name]
        assert (member.offset, member.array_stride, member.row_major) == (
            driver.offset,
            driver.array_stride,
            driver.row_major,
        ), member.name
        if member.matrix_stride:
            assert member.matrix_stride == driver.matrix_stride, member.name
    assert declared.size == compiled.program["Many"].size


def _leave_matrices_bound() -> None:
    """Draw with a filled Matrices block at binding point 0 (projection[0][0] is not 0)."""
    sw.render(CUBE_VERTEX_BLOCK, CUBE_FRAGMENT, mesh="cube", size=(8, 8))


def test_struct_member_block_is_left_alone_with_a_warning() -> None:
    source = """#version 330 core
struct Lamp { vec3 position; float power; };
layout(std140) uniform Matrices { Lamp lamp; mat4 view; };
out vec4 c;
void main() { c = vec4(view[3][2], lamp.power, lamp.position.x, 1.0); }
"""
    _leave_matrices_bound()
    with pytest.warns(UserWarning, match=r"'Matrices' has a struct member 'lamp'.*view\) stay 0"):
        image = sw.render(fragment=source, size=(2, 2), camera="eye=0,0,3;target=0,0,0")
    assert np.all(image[..., :3] == 0.0)


def test_block_buffer_is_reused_across_frames() -> None:
    """One buffer per block for the program's life: frames rewrite it, never add one."""
    from shaderworks.gl.blocks import block_plan
    from shaderworks.gl.program import build_program
    from shaderworks.gl.session import session

    spec = make_draw(
        fragment=_readback_source("layout(std140)"), size=(34, 1), camera="eye=1,2,4;target=0,0,0"
    )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with Renderer(spec) as renderer:
            first = renderer.frame(time=0.5)
            plan = block_plan(build_program(spec.request))
            buffer = plan.feeds[0].buffer
            before = len(session().uniform_blocks)
            for k in range(5):
                image = renderer.frame(time=1.0 + k)
                assert image[0, 3, 0] == pytest.approx(1.0 + k)  # time, at its std140 offset
    assert first[0, 3, 0] == pytest.approx(0.5)
    assert len(session().uniform_blocks) == before
    assert plan.feeds[0].buffer is buffer and block_plan(build_program(spec.request)) is plan


# -- vertex attribute names ---------------------------------------------------------------

_GLSL = dict(positions="vec3", normals="vec3", uvs="vec2", colors="vec4", tangents="vec4")
# Locations that disagree with the location convention (0 positions, 1 normals, 2 uvs,
# 3 tangents, 4 colors): a name that failed to match would read the wrong array.
_WRONG_LOCATION = {"positions": 4, "normals": 0, "uvs": 3, "colors": 1, "tangents": 2}

FAMILIES: dict[str, dict[str, str]] = {
    "learnopengl": {
        "positions": "aPos",
        "normals": "aNormal",
        "uvs": "aTexCoords",
        "colors": "aColor",
        "tangents": "aTangent",
    },
    "learnopengl-2": {"positions": "aPosition", "uvs": "aTexCoord", "normals": "aNormal"},
    "opengl-tutorial": {
        "positions": "vertexPosition_modelspace",
        "normals": "vertexNormal_modelspace",
        "uvs": "vertexUV",
        "colors": "vertexColor",
    },
    "three.js": {
        "positions": "position",
        "normals": "normal",
        "uvs": "uv",
        "colors": "color",
        "tangents": "tangent",
    },
    "glslviewer": {
        "positions": "a_position",
        "normals": "a_normal",
        "uvs": "a_texcoord",
        "colors": "a_color",
        "tangents": "a_tangent",
    },
    "in-prefix": {
        "positions": "in_Position",
        "normals": "in_Normal",
        "uvs": "in_TexCoord",
        "colors": "in_Color",
    },
    "in-short": {"positions": "inPos", "normals": "inNormal", "uvs": "inUV", "colors": "inColor"},
    "mdn-webgl": {
        "positions": "aVertexPosition",
        "normals": "aVertexNormal",
        "uvs": "aTextureCoord",
        "colors": "aVertexColor",
    },
    "upper-case": {
        "positions": "POSITION",
        "normals": "NORMAL",
        "uvs": "TEXCOORD0",
        "colors": "COLOR0",
        "tangents": "TANGENT",
    },
    "engine-misc": {"positions": "pos", "normals": "vNormal", "uvs": "uv0", "colors": "vColor"},
}


@pytest.fixture(scope="module")
def attribute_mesh() -> Mesh:
    rng = np.random.default_rng(11)
    positions = rng.uniform(-1, 1, (6, 3)).astype(np.float32)
    return Mesh(
        positions,
        _unit_rows(rng.normal(size=(6, 3))),
        rng.uniform(0, 1, (6, 2)).astype(np.float32),
        np.array([[0, 1, 2], [3, 4, 5]]),
        tangents=np.c_[_unit_rows(rng.normal(size=(6, 3))), np.ones(6)].astype(np.float32),
        colors=rng.uniform(0, 1, (6, 4)).astype(np.float32),
    )


def _unit_rows(a: np.ndarray) -> np.ndarray:
    return (a / np.linalg.norm(a, axis=1, keepdims=True)).astype(np.float32)


@pytest.mark.parametrize("family", sorted(FAMILIES))
def test_attribute_family(family: str, attribute_mesh: Mesh) -> None:
    names = FAMILIES[family]
    declarations, copies = [], []
    for array, name in names.items():
        glsl = _GLSL[array]
        declarations.append(f"layout(location = {_WRONG_LOCATION[array]}) in {glsl} {name};")
        declarations.append(f"out {glsl} got_{array};")
        copies.append(f"got_{array} = {name};")
    vertex = (
        "#version 330 core\n"
        + "\n".join(declarations)
        + "\nvoid main() {\n    "
        + "\n    ".join(copies)
        + "\n    gl_Position = vec4(0.0, 0.0, 0.0, 1.0);\n}\n"
    )
    captured = sw.capture(vertex, varyings=[f"got_{a}" for a in names], mesh=attribute_mesh)
    for array in names:
        np.testing.assert_allclose(
            captured[f"got_{array}"], getattr(attribute_mesh, array), atol=1e-6, err_msg=array
        )


def test_unknown_attribute_names_go_by_location(attribute_mesh: Mesh) -> None:
    """Names with no known word keep the location convention (aBitangent at 1: normals)."""
    vertex = """#version 330 core
layout(location = 1) in vec3 aBitangent;
layout(location = 2) in vec2 aOffset;
out vec3 b; out vec2 o;
void main() { b = aBitangent; o = aOffset; gl_Position = vec4(0.0, 0.0, 0.0, 1.0); }
"""
    captured = sw.capture(vertex, varyings=["b", "o"], mesh=attribute_mesh)
    np.testing.assert_allclose(captured["b"], attribute_mesh.normals, atol=1e-6)
    np.testing.assert_allclose(captured["o"], attribute_mesh.uvs, atol=1e-6)


def test_alias_rules_are_unambiguous() -> None:
    """Every name of the table keeps its array; no lower-case spelling or word has two."""
    from shaderworks.gl.draw import ATTRIBUTE_ALIASES, ATTRIBUTE_WORDS, attribute_array

    lower: dict[str, str] = {}
    for array, names in ATTRIBUTE_ALIASES.items():
        for name in names:
            assert attribute_array(name) == array, name
            assert lower.setdefault(name.lower(), array) == array, name
    words = [w for ws in ATTRIBUTE_WORDS.values() for w in ws]
    assert len(words) == len(set(words))
    for name in ("aOffset", "instanceMatrix", "aBitangent", "weights", "inst", "a", "s", "vs"):
        assert attribute_array(name) is None, name


# -- the uniform names, value by value ----------------------------------------------------

NAMES_EYE = (1.5, -0.5, 3.5)
NAMES_TARGET = (0.2, 0.1, -0.3)


def _expected_matrices() -> dict[str, np.ndarray]:
    """view, projection and model computed here (gluLookAt / gluPerspective by hand)."""
    eye, target = np.array(NAMES_EYE), np.array(NAMES_TARGET)
    back = _unit(eye - target)
    right = _unit(np.cross((0.0, 1.0, 0.0), back))
    up = np.cross(back, right)
    view = np.eye(4)
    view[:3, :3] = np.stack([right, up, back])
    view[:3, 3] = -view[:3, :3] @ eye
    near, far, f = 0.1, 100.0, 1.0 / math.tan(math.radians(30.0) / 2.0)
    projection = np.zeros((4, 4))
    projection[0, 0] = f / 2.0  # a 2:1 image
    projection[1, 1] = f
    projection[2, 2:] = ((far + near) / (near - far), 2.0 * far * near / (near - far))
    projection[3, 2] = -1.0
    return {"model": MODEL, "view": view, "projection": projection}


def _expected_value(kind: str) -> np.ndarray:
    m = _expected_matrices()
    light = np.array([0.5, 3.0, -1.0])
    values = {
        "model": m["model"],
        "view": m["view"],
        "projection": m["projection"],
        "modelView": m["view"] @ m["model"],
        "mvp": m["projection"] @ m["view"] @ m["model"],
        "normal": np.linalg.inv(m["model"][:3, :3]).T,  # world space, as LearnOpenGL
        "eye": np.array(NAMES_EYE),
        "light": light,
    }
    value = values[kind]
    return value.T.reshape(-1) if value.ndim == 2 else value  # matrices by columns


NAME_CASES = [
    # LearnOpenGL
    ("model", "mat4", "model"),
    ("view", "mat4", "view"),
    ("projection", "mat4", "projection"),
    ("normalMatrix", "mat3", "normal"),
    ("viewPos", "vec3", "eye"),
    ("camPos", "vec3", "eye"),
    ("viewPosition", "vec3", "eye"),
    ("lightPos", "vec3", "light"),
    # the engine spellings
    ("u_model", "mat4", "model"),
    ("uView", "mat4", "view"),
    ("uProjection", "mat4", "projection"),
    ("cameraPos", "vec3", "eye"),
    ("mvp", "mat4", "mvp"),
    # opengl-tutorial.org
    ("MVP", "mat4", "mvp"),
    ("M", "mat4", "model"),
    ("V", "mat4", "view"),
    ("LightPosition_worldspace", "vec3", "light"),
    # three.js
    ("modelMatrix", "mat4", "model"),
    ("viewMatrix", "mat4", "view"),
    ("projectionMatrix", "mat4", "projection"),
    ("modelViewMatrix", "mat4", "modelView"),
    ("cameraPosition", "vec3", "eye"),
    # MDN WebGL
    ("uModelViewMatrix", "mat4", "modelView"),
    ("uProjectionMatrix", "mat4", "projection"),
]


@pytest.mark.parametrize(("name", "glsl_type", "kind"), NAME_CASES, ids=[c[0] for c in NAME_CASES])
def test_engine_uniform_names(name: str, glsl_type: str, kind: str) -> None:
    """Each name gets what its tool means by it (pixel i holds component i)."""
    count = {"mat4": 16, "mat3": 9, "vec3": 3}[glsl_type]
    if glsl_type.startswith("mat"):
        n = int(glsl_type[-1])
        read = f"{name}[i / {n}][i % {n}]"
    else:
        read = f"{name}[i]"
    fragment = (
        f"#version 330 core\nuniform {glsl_type} {name};\nout vec4 colour;\n"
        f"void main() {{ int i = int(gl_FragCoord.x) % {count}; "
        f"colour = vec4({read}, 0.0, 0.0, 1.0); }}\n"
    )
    image = sw.render(
        fragment=fragment,
        size=(32, 16),
        camera=f"eye={_vector(NAMES_EYE)};target={_vector(NAMES_TARGET)};fov=30",
        model=MODEL,
        lights=[Light(position=(0.5, 3.0, -1.0))],
    )
    np.testing.assert_allclose(image[0, :count, 0], _expected_value(kind), rtol=1e-5, atol=1e-6)


def test_block_bindings_and_unfed_blocks() -> None:
    """A block's own layout(binding = N) is kept, another filled block gets a point no other
    block uses, and a block of the user's own names reads zeros whatever was bound before."""
    from shaderworks.gl.blocks import fed_block_members
    from shaderworks.gl.program import build_program, request_from

    fragment = """#version 420 core
layout(std140, binding = 3) uniform Matrices { mat4 projection; mat4 view; };
layout(std140) uniform Clock { float time; };
layout(std140) uniform Mine { vec4 tint; };
out vec4 colour;
void main() { colour = vec4(view[3][2], projection[3][2], time, tint.x + 1.0); }
"""
    _leave_matrices_bound()  # at point 0, where Mine sits
    image = sw.render(fragment=fragment, size=(4, 4), camera="eye=0,0,5;target=0,0,0", time=0.25)
    near, far = 0.1, 100.0
    np.testing.assert_allclose(
        image[0, 0], [-5.0, 2.0 * far * near / (near - far), 0.25, 1.0], rtol=1e-6
    )
    program = build_program(request_from(fragment=fragment)).program
    points = {name: program[name].binding for name in ("Matrices", "Clock", "Mine")}
    assert points["Matrices"] == 3 and points["Clock"] not in (0, 3) and points["Mine"] == 0
    compiled = build_program(request_from(fragment=fragment))
    assert sorted(fed_block_members(compiled)) == [
        ("Clock", "time"),
        ("Matrices", "projection"),
        ("Matrices", "view"),
    ]
