"""Tests for the project file schema (shaderworks.project) and the scaffold."""

from __future__ import annotations

import re
import textwrap
from pathlib import Path

import numpy as np
import pytest

from shaderworks.errors import InputError, ProjectError
from shaderworks.project import (
    BUILTIN_MESHES,
    MESH_SUFFIXES,
    PROJECT_FILE,
    SCREEN,
    InputRef,
    Model,
    OutputRef,
    Project,
    load_project,
    new_project,
)
from shaderworks.project.scaffold import template_files

FIXTURES = Path(__file__).parent / "fixtures" / "projects"
COMBINED = """#version 330 core
#ifdef VERTEX_SHADER
void main() {}
#endif
#ifdef FRAGMENT_SHADER
out vec4 c;
void main() { c = vec4(1.0); }
#endif
"""


def make(folder: Path, toml: str, files: tuple[str, ...] = ("main.frag",)) -> Path:
    """Write a project: the TOML text plus stub files (combined shaders get stage macros)."""
    folder.mkdir(parents=True, exist_ok=True)
    for name in files:
        (folder / name).parent.mkdir(parents=True, exist_ok=True)
        (folder / name).write_text(COMBINED if name.endswith(".glsl") else "// stub\n")
    (folder / PROJECT_FILE).write_text(textwrap.dedent(toml))
    return folder


# -- the scaffold ----------------------------------------------------------------------


def test_scaffold_project_loads(tmp_path: Path) -> None:
    folder = new_project(tmp_path / "demo", "demo")
    assert sorted(p.name for p in folder.iterdir()) == sorted(template_files())
    project = load_project(folder)
    assert project.name == "demo"
    assert project.root == folder.resolve()
    assert [p.name for p in project.pass_order] == ["scene", "post"]
    scene, post = project.passes
    assert scene.target == "scene" and scene.mesh == "sphere" and not scene.fullscreen
    assert scene.depth_test and scene.cull == "back"
    assert project.targets["scene"].colors[0].format in ("rgba16f", "rgba32f")
    assert post.fullscreen and post.target == SCREEN and post.mesh == "quad"
    assert post.inputs["sceneColor"] == InputRef(
        "sceneColor", "scene.color", target="scene", attachment="color"
    )
    assert project.output == OutputRef(SCREEN, "color")
    assert project.lights and project.camera is not None


def test_scaffold_shaders_use_the_documented_interface(tmp_path: Path) -> None:
    files = template_files()
    vertex = files["scene.vert"]
    assert vertex.startswith("#version 330 core")
    for needle in (
        "layout(location = 0) in vec3 vPosition;",
        "layout(location = 1) in vec3 vNormal;",
        "layout(location = 2) in vec2 vTexCoord;",
        "uniform mat4 ModelToWorldMatrix;",
        "uniform mat4 CameraMatrix;",
        "uniform mat4 ProjectionMatrix;",
    ):
        assert needle in vertex
    assert "uniform vec3 LightPos;" in files["scene.frag"]
    assert "in vec2 uv;" in files["post.frag"] and "sceneColor" in files["post.frag"]


def test_scaffold_name_is_escaped_and_defaults_to_the_folder(tmp_path: Path) -> None:
    assert load_project(new_project(tmp_path / "a", 'say "hi" \\ bye')).name == 'say "hi" \\ bye'
    assert load_project(new_project(tmp_path / "my-folder")).name == "my-folder"


def test_scaffold_accepts_an_empty_folder(tmp_path: Path) -> None:
    (tmp_path / "empty").mkdir()
    new_project(tmp_path / "empty", "x")
    assert (tmp_path / "empty" / PROJECT_FILE).is_file()


def test_scaffold_refuses_to_overwrite(tmp_path: Path) -> None:
    folder = tmp_path / "busy"
    folder.mkdir()
    (folder / "notes.txt").write_text("mine")
    with pytest.raises(InputError, match="not empty; refusing to overwrite") as info:
        new_project(folder, "x")
    assert str(folder) in str(info.value)
    assert sorted(p.name for p in folder.iterdir()) == ["notes.txt"]
    (tmp_path / "file").write_text("")
    with pytest.raises(InputError, match="is a file"):
        new_project(tmp_path / "file", "x")


# -- complete, valid projects ------------------------------------------------------------


def test_ssao_fixture() -> None:
    project = load_project(FIXTURES / "ssao")
    assert isinstance(project, Project)
    assert [p.name for p in project.passes] == ["gbuffer", "ao", "blur", "lighting"]
    gbuffer = project.targets["gbuffer"]
    assert [(a.name, a.format, a.location) for a in gbuffer.colors] == [
        ("position", "rgba32f", 0),
        ("normal", "rgba16f", 1),
        ("albedo", "rgba8", 2),
    ]
    assert gbuffer.attachment("normal").dtype == "f2"
    assert gbuffer.attachment_names == ("position", "normal", "albedo", "depth")
    assert not project.targets["ao"].depth and project.targets["ao"].colors[0].components == 1
    ao = project.passes[1]
    assert ao.fullscreen and not ao.depth_test
    assert ao.inputs["gDepth"] == InputRef("gDepth", "gbuffer.depth", None, "gbuffer", "depth")
    assert ao.inputs["noiseTex"].kind == "texture" and ao.inputs["noiseTex"].texture == "noise"
    assert ao.defines == {"SAMPLES": "16"}
    assert project.uniforms_for(ao) == {"BaseColor": (0.8, 0.8, 0.8), "radius": 0.5}
    assert project.defines_for(project.passes[0]) == {}
    # A bare target name means its first colour attachment.
    assert project.passes[3].inputs["aoTex"].attachment == "ao"
    noise = project.textures["noise"]
    assert noise.kind == "2d" and noise.filter == "nearest" and noise.file.name == "noise.png"
    assert project.output == OutputRef(SCREEN, "color")
    assert project.writers_of("gbuffer") == (project.passes[0],)


def test_refraction_fixture() -> None:
    project = load_project(FIXTURES / "refraction")
    back, front = project.passes
    assert back.shader is not None and back.shader.name == "back.glsl"
    assert back.stages == ("vertex", "fragment") and back.cull == "front"
    assert back.target == "back" and back.depth_test
    assert front.target == SCREEN and front.cull == "back"
    assert set(front.inputs) == {"backNormal", "backDist", "backDepth", "envMap"}
    sky = project.textures["sky"]
    assert sky.kind == "cube" and len(sky.faces) == 6 and not sky.is_equirect
    assert sky.wrap == "clamp"
    assert [f.name for f in sky.faces] == [
        "px.png",
        "nx.png",
        "py.png",
        "ny.png",
        "pz.png",
        "nz.png",
    ]


def test_project_loads_from_the_toml_path_too() -> None:
    assert load_project(FIXTURES / "ssao" / PROJECT_FILE).name == "ssao"


def test_results_are_read_only() -> None:
    project = load_project(FIXTURES / "ssao")
    with pytest.raises(AttributeError):
        project.name = "x"  # type: ignore[misc]
    with pytest.raises(TypeError):
        project.targets["x"] = project.targets[SCREEN]  # type: ignore[index]


# -- malformed fixtures ------------------------------------------------------------------

BAD_FIXTURES = [
    (
        "missing_file",
        r"passes\[0\]\.fragment: file not found: \"mian\.frag\"",
        "did you mean 'main.frag'?",
    ),
    (
        "unknown_key",
        r"passes\[0\]\.depthtest: unknown key 'depthtest'; *|passes\[0\]\.depthtest: unknown key",
        "did you mean 'depth_test'",
    ),
    (
        "bad_enum",
        r"passes\[0\]\.cull: \"frnt\" is not a valid cull mode; accepted: none, back, front",
        "did you mean 'front'?",
    ),
    (
        "input_own_target",
        r"passes\[1\]\.inputs\.previous: .*samples \"scene\.color\" while drawing into 'scene'",
        "ping-pong",
    ),
    (
        "input_later_pass",
        r"passes\[0\]\.inputs\.blurTex: .*'blurred' is drawn only by a later pass, "
        r"passes\[1\] \('blur'\)",
        "move passes[1] before passes[0]",
    ),
    (
        "bad_size",
        r"project\.size: height 0 is out of range \(\[800, 0\]\); accepted: 1\.\.16384",
        "size = [800, 600]",
    ),
    ("toml_syntax", r"shaderworks\.toml:3:13: TOML syntax error: Unclosed array", "line 3:"),
    (
        "duplicate_pass",
        r"passes\[1\]\.name: pass name 'post' is already used by passes\[0\]",
        None,
    ),
]


@pytest.mark.parametrize(("folder", "pattern", "hint"), BAD_FIXTURES)
def test_malformed_fixtures(folder: str, pattern: str, hint: str | None) -> None:
    with pytest.raises(ProjectError) as info:
        load_project(FIXTURES / folder)
    text = str(info.value)
    assert text.startswith(str((FIXTURES / folder / PROJECT_FILE).resolve())), text
    assert re.search(pattern, text), text
    if hint is not None:
        assert hint in (info.value.hint or ""), info.value.hint


# -- more malformed projects, written on the fly -------------------------------------------

PASS = '[[passes]]\nfragment = "main.frag"\n'

BAD_INLINE = [
    # (toml, extra files, message regex, hint substring or None)
    ("[pass]\n" + PASS, (), r"unknown key 'pass' in the top level", "did you mean 'passes'?"),
    (
        "[passes]\nfragment = 'main.frag'\n",
        (),
        r"passes: expected an array of tables",
        "[[passes]]",
    ),
    ("[project]\nname = 'x'\n", (), r"passes: the project has no passes", "[[passes]]"),
    ("passes = []\n", (), r"no passes", None),
    ("[project]\nnmae = 'x'\n" + PASS, (), r"project\.nmae: unknown key", "'name'"),
    ("[project]\nsize = [20000, 10]\n" + PASS, (), r"width 20000 is out of range", None),
    ("[project]\nsize = [800]\n" + PASS, (), r"expected \[width, height\], got 1 items", None),
    ("[project]\nsize = [800.5, 600]\n" + PASS, (), r"project\.size\[0\]: expected a whole", None),
    (
        "[project]\nframes = 0\n" + PASS,
        (),
        r"project\.frames: 0 is out of range; accepted: 1\.\.",
        None,
    ),
    ("[project]\nframes = '10'\n" + PASS, (), r"frames: expected an integer, got a string", None),
    (
        "[project]\nfps = 0\n" + PASS,
        (),
        r"project\.fps: 0 is out of range; accepted: above 0",
        None,
    ),
    ("[project]\noutput = 'scren'\n" + PASS, (), r"project\.output: unknown target", "'screen'"),
    (
        "[project]\noutput = 'screen.colour'\n" + PASS,
        (),
        r"target 'screen' has no attachment 'colour'; accepted: screen\.color, screen\.depth",
        "'color'",
    ),
    (
        "[project]\noutput = 'spare'\n[targets.spare]\n" + PASS,
        (),
        r"no pass draws into 'spare'",
        None,
    ),
    (
        "[camera]\nfov = 180\n" + PASS,
        (),
        r"camera\.fov: 180 is out of range; accepted: above 0 and below 180",
        None,
    ),
    (
        "[camera]\nnear = 5\nfar = 1\n" + PASS,
        (),
        r"camera\.far: far \(1\) must be greater than near",
        None,
    ),
    (
        "[camera]\nup = [0, 0, 1]\neye = [0, 0, 3]\n" + PASS,
        (),
        r"camera\.up: .*along the view",
        None,
    ),
    (
        "[camera]\neye = [0, 0]\n" + PASS,
        (),
        r"camera\.eye: expected an array of 3 numbers, got 2",
        None,
    ),
    ("[camera]\neye = [0, 'a', 0]\n" + PASS, (), r"camera\.eye\[1\]: expected a number", None),
    (
        "[lights]\nposition = [1, 2, 3]\n" + PASS,
        (),
        r"lights: expected an array of tables",
        "[[lights]]",
    ),
    ("[[lights]]\ncolor = [1, 1, 1]\n" + PASS, (), r"lights\[0\]: a light needs a position", None),
    (
        "[[lights]]\nposition = [1, 2, 3]\ncolor = '#12345'\n" + PASS,
        (),
        r"lights\[0\]\.color: .* is not a colour",
        None,
    ),
    (
        "[[lights]]\nposition = [1, 2, 3]\nintensity = -1\n" + PASS,
        (),
        r"intensity: -1 is out of range",
        None,
    ),
    # files
    (
        '[[passes]]\nfragment = "../outside.frag"\n',
        (),
        r"passes\[0\]\.fragment: \"\.\./outside\.frag\" is outside the project folder",
        None,
    ),
    ('[[passes]]\nfragment = "/etc/passwd"\n', (), r"is outside the project folder", None),
    ('[[passes]]\nfragment = "shaders"\n', ("shaders/a.frag",), r"\"shaders\" is a folder", None),
    (
        '[[passes]]\nfragment = "shaders/mian.frag"\n',
        ("shaders/main.frag",),
        r"file not found",
        "'main.frag'",
    ),
    # targets
    (
        "[[passes]]\nfragment = 'main.frag'\ntarget = 'scen'\n[targets.scene]\n",
        (),
        r"passes\[0\]\.target: unknown target \"scen\"; declared: screen, scene",
        "'scene'",
    ),
    (
        "[targets.screen]\n" + PASS,
        (),
        r"targets\.screen: 'screen' is the built-in final target",
        None,
    ),
    (
        "[targets.'a.b']\n" + PASS,
        (),
        r"targets\.\"a\.b\": \"a\.b\" is not a valid target name",
        "no dots",
    ),
    (
        "[targets.g]\ncolors = { normal = 'rgba32' }\n" + PASS,
        (),
        r"targets\.g\.colors\.normal: \"rgba32\" is not a valid colour format",
        "'rgba32f'",
    ),
    (
        "[targets.g]\ncolors = { depth = 'r32f' }\n" + PASS,
        (),
        r"targets\.g\.colors\.depth: 'depth' names the depth texture",
        None,
    ),
    (
        "[targets.g]\ncolors = {}\n" + PASS,
        (),
        r"targets\.g\.colors: a target needs at least one colour",
        None,
    ),
    (
        "[targets.g]\ncolors = 'rgba8'\n" + PASS,
        (),
        r"targets\.g\.colors: expected a table of attachment = format",
        None,
    ),
    (
        "[targets.g]\nsize = [64, 64]\nscale = 0.5\n" + PASS,
        (),
        r"targets\.g: give size or scale, not both",
        None,
    ),
    ("[targets.g]\nscale = 0\n" + PASS, (), r"targets\.g\.scale: 0 is out of range", None),
    (
        "[targets.g]\nsize = [0, 64]\n" + PASS,
        (),
        r"targets\.g\.size: width 0 is out of range",
        None,
    ),
    (
        "[targets.g]\ncube = true\nsize = [64, 32]\n" + PASS,
        (),
        r"a cube target must be square, this one is 64x32",
        None,
    ),
    (
        "[targets.g]\ncube = true\nlayers = 4\nsize = [8, 8]\n" + PASS,
        (),
        r"a cube target has 6 layers, not 4",
        None,
    ),
    (
        "[targets.g]\nlayers = 6\n[[passes]]\nvertex = 'v.vert'\nfragment = 'main.frag'\n"
        "target = 'g'\n",
        ("main.frag", "v.vert"),
        r"layered target \"g\" \(6 layers\), which needs a geometry shader",
        None,
    ),
    (
        "[textures.g]\nfile = 'n.png'\n[targets.g]\n" + PASS,
        ("main.frag", "n.png"),
        r"'g' is already a texture name",
        None,
    ),
    # textures
    (
        "[textures.noise]\nfile = 'noise.pgn'\n" + PASS,
        ("main.frag", "noise.png"),
        r"textures\.noise\.file: .* unsupported suffix",
        None,
    ),
    (
        "[textures.noise]\nfile = 'nosie.png'\n" + PASS,
        ("main.frag", "noise.png"),
        r"textures\.noise\.file: file not found",
        "'noise.png'",
    ),
    (
        "[textures.noise]\nkind = '2D-ish'\nfile = 'n.png'\n" + PASS,
        ("main.frag", "n.png"),
        r"textures\.noise\.kind: \"2D-ish\" is not a valid texture kind; accepted: 2d, 3d, cube",
        None,
    ),
    (
        "[textures.vol]\nkind = '3d'\nfile = 'v.png'\n" + PASS,
        ("main.frag", "v.png"),
        r"textures\.vol\.file: .*accepted: \.npy",
        None,
    ),
    (
        "[textures.sky]\nfaces = ['a.png']\n" + PASS,
        ("main.frag", "a.png"),
        r"textures\.sky\.faces: expected 6 images",
        None,
    ),
    (
        "[textures.sky]\nequirect = 'a.png'\nfaces = []\n" + PASS,
        ("main.frag", "a.png"),
        r"needs exactly one of faces .* or equirect",
        None,
    ),
    (
        "[textures.sky]\nkind = 'cube'\nfile = 'a.png'\n" + PASS,
        ("main.frag", "a.png"),
        r"textures\.sky\.file: a cube map takes faces",
        None,
    ),
    (
        "[textures.t]\nfile = 'a.png'\nequirect = 'a.png'\nkind = '2d'\n" + PASS,
        ("main.frag", "a.png"),
        r"textures\.t\.equirect: only cube maps take equirect",
        None,
    ),
    (
        "[textures.t]\nfile = 'a.png'\nwrap = 'repeta'\n" + PASS,
        ("main.frag", "a.png"),
        r"textures\.t\.wrap: .*accepted: repeat, clamp, mirror",
        "'repeat'",
    ),
    ("[textures.t]\nkind = '2d'\n" + PASS, (), r"textures\.t: a texture needs a file", None),
    # uniforms and defines
    (
        "[uniforms]\n'my-color' = 1\n" + PASS,
        (),
        r"uniforms\.my-color: 'my-color' is not a valid GLSL uniform name",
        None,
    ),
    ("[uniforms]\ngl_Thing = 1\n" + PASS, (), r"reserved by GLSL", None),
    ("[uniforms]\nEmpty = []\n" + PASS, (), r"uniforms\.Empty: is an empty array", None),
    (
        "[uniforms]\nWhen = 1979-05-27\n" + PASS,
        (),
        r"uniforms\.When: expected a number, boolean, string or array, got a date",
        None,
    ),
    (
        "[defines]\nFRAGMENT_SHADER = 1\n" + PASS,
        (),
        r"defines\.FRAGMENT_SHADER: 'FRAGMENT_SHADER' is reserved",
        None,
    ),
    (
        "[defines]\nA = [1]\n" + PASS,
        (),
        r"defines\.A: expected a number, boolean or string, got an array",
        None,
    ),
    # passes: stages
    (
        "[[passes]]\nname = 'a'\nvertex = 'v.vert'\n",
        ("v.vert",),
        r"passes\[0\]: passes\[0\] \('a'\) has no fragment shader",
        None,
    ),
    (
        "[[passes]]\nshader = 'all.glsl'\nfragment = 'main.frag'\n",
        ("all.glsl", "main.frag"),
        r"passes\[0\]\.fragment: give either shader .* not both",
        None,
    ),
    (
        "[[passes]]\nshader = 'plain.frag'\n",
        ("plain.frag",),
        r"passes\[0\]\.shader: plain\.frag tests none of VERTEX_SHADER",
        None,
    ),
    (
        "[[passes]]\ngeometry = 'g.geom'\nfragment = 'main.frag'\n",
        ("g.geom", "main.frag"),
        r"has a geometry shader but no vertex shader",
        None,
    ),
    (
        "[[passes]]\nname = 'x y'\nfragment = 'main.frag'\n",
        (),
        r"passes\[0\]\.name: \"x y\" is not a valid pass name",
        None,
    ),
    # passes: mesh and drawing
    (
        "[[passes]]\nvertex = 'v.vert'\nfragment = 'main.frag'\nmesh = 'sphre'\n",
        ("v.vert", "main.frag"),
        r"passes\[0\]\.mesh: unknown built-in mesh \"sphre\"",
        "'sphere'",
    ),
    (
        "[[passes]]\nvertex = 'v.vert'\nfragment = 'main.frag'\nmesh = 'bunny.fbx'\n",
        ("v.vert", "main.frag", "bunny.fbx"),
        r"not a mesh file that can be read; accepted suffixes: \.obj",
        None,
    ),
    (
        "[[passes]]\nvertex = 'v.vert'\nfragment = 'main.frag'\nmesh = 'models/bunny.obj'\n",
        ("v.vert", "main.frag"),
        r"passes\[0\]\.mesh: file not found",
        None,
    ),
    (
        "[[passes]]\nfragment = 'main.frag'\nmesh = 'sphere'\n",
        (),
        r"passes\[0\]\.mesh: .* no vertex shader, so it draws a fullscreen quad",
        None,
    ),
    (
        "[[passes]]\nvertex = 'v.vert'\nfragment = 'main.frag'\nmesh = 'none'\n",
        ("v.vert", "main.frag"),
        r"mesh = \"none\" needs vertex_count",
        None,
    ),
    (
        "[[passes]]\nfragment = 'main.frag'\nvertex_count = 3\n",
        (),
        r"vertex_count: vertex_count is only for mesh = \"none\"",
        None,
    ),
    (
        "[[passes]]\nfragment = 'main.frag'\nprimitive = 'triangle'\n",
        (),
        r"passes\[0\]\.primitive: \"triangle\" is not a valid primitive",
        "'triangles'",
    ),
    (
        "[[passes]]\nfragment = 'main.frag'\ninstances = 0\n",
        (),
        r"passes\[0\]\.instances: 0 is out of range",
        None,
    ),
    # passes: render state
    (
        "[[passes]]\nfragment = 'main.frag'\nblend = 'add'\n",
        (),
        r"passes\[0\]\.blend: \"add\" is not a valid blend mode; accepted: none, alpha,"
        r" additive, multiply",
        "'additive'",
    ),
    (
        "[[passes]]\nfragment = 'main.frag'\nclear = [0, 0]\n",
        (),
        r"passes\[0\]\.clear: expected a colour",
        None,
    ),
    (
        "[[passes]]\nfragment = 'main.frag'\nclear = [0, 0, -1]\n",
        (),
        r"colour components cannot be negative",
        None,
    ),
    (
        "[[passes]]\nfragment = 'main.frag'\ndepth_test = 'yes'\n",
        (),
        r"passes\[0\]\.depth_test: expected true or false, got a string",
        None,
    ),
    (
        "[targets.t]\ndepth = false\n[[passes]]\nfragment = 'main.frag'\ntarget = 't'\n"
        "depth_test = true\n",
        (),
        r"passes\[0\]\.depth_test: targets\.t has no depth buffer",
        "depth = true",
    ),
    (
        "[[passes]]\nfragment = 'main.frag'\nmodel = { scale = 0 }\n",
        (),
        r"passes\[0\]\.model\.scale: a scale of 0",
        None,
    ),
    (
        "[[passes]]\nfragment = 'main.frag'\nmodel = { rotation = [0, 1, 0] }\n",
        (),
        r"passes\[0\]\.model\.rotation: unknown key",
        "'rotate'",
    ),
    # passes: geometry shader parameters
    (
        "[[passes]]\nfragment = 'main.frag'\ngeometry_input = 'points'\n",
        (),
        r"passes\[0\]\.geometry_input: .* has no geometry shader",
        None,
    ),
    (
        "[[passes]]\nvertex = 'v.vert'\ngeometry = 'g.geom'\nfragment = 'main.frag'\n"
        "geometry_input = 'points'\n",
        ("v.vert", "g.geom", "main.frag"),
        r"\"points\" does not match primitive = \"triangles\", which gives the geometry shader"
        r" triangles",
        None,
    ),
    (
        "[[passes]]\nvertex = 'v.vert'\ngeometry = 'g.geom'\nfragment = 'main.frag'\n"
        "geometry_output = 'GL_TRIANGLES'\n",
        ("v.vert", "g.geom", "main.frag"),
        r"geometry_output: \"GL_TRIANGLES\" is not a valid geometry output; accepted: points,"
        r" line_strip, triangle_strip",
        None,
    ),
    (
        "[[passes]]\nvertex = 'v.vert'\ngeometry = 'g.geom'\nfragment = 'main.frag'\n"
        "geometry_vertices_out = 0\n",
        ("v.vert", "g.geom", "main.frag"),
        r"geometry_vertices_out: 0 is out of range; accepted: 1\.\.1024",
        None,
    ),
    (
        "[[passes]]\nvertex = 'v.vert'\ncapture = []\n",
        ("v.vert",),
        r"passes\[0\]\.capture: expected a non-empty array",
        None,
    ),
    (
        "[[passes]]\nvertex = 'v.vert'\ncapture = ['a', 'a']\n",
        ("v.vert",),
        r"capture\[1\]: 'a' is listed twice",
        None,
    ),
    # passes: inputs
    (
        "[targets.g]\ncolors = { normal = 'rgba16f' }\n[[passes]]\nfragment = 'main.frag'\n"
        "target = 'g'\n[[passes]]\nfragment = 'main.frag'\ninputs = { n = 'g.normals' }\n",
        (),
        r"passes\[1\]\.inputs\.n: target 'g' has no attachment 'normals'; accepted: g\.normal,"
        r" g\.depth",
        "'normal'",
    ),
    (
        "[targets.g]\ndepth = false\n[[passes]]\nfragment = 'main.frag'\ntarget = 'g'\n"
        "[[passes]]\nfragment = 'main.frag'\ninputs = { d = 'g.depth' }\n",
        (),
        r"target 'g' has no attachment 'depth'; targets\.g has depth = false",
        None,
    ),
    (
        "[[passes]]\nfragment = 'main.frag'\ninputs = { t = 'nosie' }\n[textures.noise]\n"
        "file = 'n.png'\n",
        ("main.frag", "n.png"),
        r"passes\[0\]\.inputs\.t: \"nosie\" is neither a texture nor a target; textures: noise",
        "'noise'",
    ),
    (
        "[[passes]]\nfragment = 'main.frag'\ninputs = { t = 'noise.color' }\n"
        "[textures.noise]\nfile = 'n.png'\n",
        ("main.frag", "n.png"),
        r"unknown target \"noise\" in \"noise\.color\"",
        "'noise' is a texture",
    ),
    (
        "[targets.g]\n[[passes]]\nfragment = 'main.frag'\ninputs = { t = 'g.color' }\n",
        (),
        r"passes\[0\]\.inputs\.t: .* no pass draws into 'g'",
        'target = "g"',
    ),
    (
        "[[passes]]\nfragment = 'main.frag'\ninputs = { '2tex' = 'screen' }\n",
        (),
        r"'2tex' is not a valid GLSL sampler uniform name",
        None,
    ),
    (
        "[[passes]]\nfragment = 'main.frag'\ninputs = { t = 3 }\n",
        (),
        r"passes\[0\]\.inputs\.t: expected a string, got an integer",
        None,
    ),
    # tables of the wrong type, and values pydantic's own checks catch
    ("project = 3\n" + PASS, (), r"project: expected a table, got an integer", "[project]"),
    ("[targets]\ng = 3\n" + PASS, (), r"targets\.g: expected a table", "[targets.g]"),
    ("lights = 3\n" + PASS, (), r"lights: expected an array of tables", "[[lights]]"),
    ("[project]\nfps = inf\n" + PASS, (), r"fps: inf is out of range; accepted: above 0", None),
    ("[project]\nframes = true\n" + PASS, (), r"frames: expected an integer, got a boolean", None),
    ("[camera]\nturntable = 1\n" + PASS, (), r"turntable: expected true or false", None),
    (
        PASS + "primitive = 'TRIANGLES'\nmesh = 3\n",
        (),
        r"passes\[0\]\.mesh: expected a string",
        None,
    ),
    (
        "[targets.g]\ncolors = ['a', 'b', 'c', 'd', 'e', 'f', 'g', 'h', 'i']\n" + PASS,
        (),
        r"targets\.g\.colors: 9 colour attachments; at most 8",
        None,
    ),
    # TOML errors
    ('[[passes]]\nfragment = "main.frag', (), r"shaderworks\.toml:2:\d+: TOML syntax error", None),
    (
        "a = 1\na = 2\n",
        (),
        r"shaderworks\.toml:\d+:\d+: TOML syntax error: Cannot overwrite a value",
        None,
    ),
]


@pytest.mark.parametrize(("toml", "files", "pattern", "hint"), BAD_INLINE)
def test_malformed_projects(
    tmp_path: Path, toml: str, files: tuple[str, ...], pattern: str, hint: str | None
) -> None:
    folder = make(tmp_path / "p", toml, files or ("main.frag",))
    with pytest.raises(ProjectError) as info:
        load_project(folder)
    text = str(info.value)
    assert text.startswith(str((folder / PROJECT_FILE).resolve())), text
    assert re.search(pattern, text), text
    if hint is not None:
        assert hint in (info.value.hint or ""), info.value.hint


# -- defaults and resolved values --------------------------------------------------------------


def test_minimal_project_defaults(tmp_path: Path) -> None:
    project = load_project(make(tmp_path / "tiny", PASS))
    assert project.name == "tiny"
    assert project.size == (512, 512) and project.frames == 1 and project.fps == 30.0
    assert project.camera is None and project.lights == ()
    (only,) = project.passes
    assert only.name == "pass0" and only.fullscreen and only.stages == ("fragment",)
    assert only.target == SCREEN and only.clear == (0.0, 0.0, 0.0, 0.0)
    assert not only.depth_test and not only.depth_write
    assert project.targets[SCREEN].implicit and project.targets[SCREEN].size == (512, 512)
    assert project.output == OutputRef(SCREEN, "color")


def test_second_pass_into_a_target_keeps_it_by_default(tmp_path: Path) -> None:
    toml = """
        [[passes]]
        vertex = "v.vert"
        fragment = "main.frag"
        mesh = "cube"
        [[passes]]
        vertex = "v.vert"
        fragment = "main.frag"
        mesh = "sphere"
        blend = "ALPHA"
        [[passes]]
        fragment = "main.frag"
        clear = "#ff000080"
        clear_depth = true
    """
    first, second, third = load_project(make(tmp_path / "p", toml, ("v.vert", "main.frag"))).passes
    assert first.clear == (0.0, 0.0, 0.0, 0.0) and first.clear_depth and first.depth_test
    assert second.clear is None and not second.clear_depth and second.depth_test
    assert second.blend == "alpha"
    assert third.clear == pytest.approx((1.0, 0.0, 0.0, 128 / 255)) and third.clear_depth


def test_target_sizes_and_formats(tmp_path: Path) -> None:
    toml = """
        [project]
        size = [801, 600]
        [targets.half]
        scale = 0.5
        colors = ["a", "b"]
        [targets.cubemap]
        cube = true
        size = [64, 64]
        depth = false
        [targets.fixed]
        size = [10, 20]
        colors = { v = "RG16F" }
        [[passes]]
        fragment = "main.frag"
        target = "half"
        [[passes]]
        vertex = "v.vert"
        geometry = "g.geom"
        fragment = "main.frag"
        target = "cubemap"
        geometry_input = "GL_TRIANGLES_EXT"
        geometry_output = "GL_TRIANGLE_STRIP"
        geometry_vertices_out = 18
    """
    project = load_project(make(tmp_path / "p", toml, ("main.frag", "v.vert", "g.geom")))
    half = project.targets["half"]
    assert half.size == (400, 300) and half.scale == 0.5  # round(400.5) == 400
    assert project.targets["fixed"].scale is None
    assert [(a.name, a.format) for a in half.colors] == [("a", "rgba32f"), ("b", "rgba32f")]
    cube = project.targets["cubemap"]
    assert cube.cube and cube.layers == 6 and cube.layered and not cube.depth
    assert project.targets["fixed"].colors[0].format == "rg16f"
    geo = project.passes[1]
    assert geo.stages == ("vertex", "geometry", "fragment")
    assert geo.geometry_input == "triangles" and geo.geometry_output == "triangle_strip"
    assert geo.geometry_vertices_out == 18
    assert project.output == OutputRef("cubemap", "color")
    assert list(project.targets) == [SCREEN, "half", "cubemap", "fixed"]


def test_uniforms_defines_model_and_capture(tmp_path: Path) -> None:
    toml = """
        [uniforms]
        Tint = "#ffffff"
        Light.color = [1, 0.5, 0.25]
        Light.power = 2
        Matrix = [[1, 0], [0, 1]]
        [defines]
        QUALITY = 2
        USE_AO = true
        SCALE = 0.5
        MODE = "FAST"
        [[passes]]
        vertex = "v.vert"
        mesh = "none"
        vertex_count = 100
        primitive = "points"
        capture = ["out_pos", "gl_Position"]
        uniforms = { Tint = [1, 0, 0] }
        defines = { QUALITY = 3 }
        model = { translate = [1, 2, 3], rotate = [0, 90, 0], scale = [2, 2, 2] }
        [[passes]]
        fragment = "main.frag"
    """
    project = load_project(make(tmp_path / "p", toml, ("v.vert", "main.frag")))
    assert dict(project.uniforms) == {
        "Tint": "#ffffff",
        "Light.color": (1, 0.5, 0.25),
        "Light.power": 2,
        "Matrix": ((1, 0), (0, 1)),
    }
    assert dict(project.defines) == {"QUALITY": "2", "USE_AO": "1", "SCALE": "0.5", "MODE": "FAST"}
    capture_pass = project.passes[0]
    assert capture_pass.capture == ("out_pos", "gl_Position") and capture_pass.mesh == "none"
    assert capture_pass.vertex_count == 100 and capture_pass.stages == ("vertex",)
    assert project.uniforms_for(capture_pass)["Tint"] == (1, 0, 0)
    assert project.defines_for(capture_pass)["QUALITY"] == "3"
    # The output defaults to the last pass that draws pixels.
    assert project.output == OutputRef(SCREEN, "color")
    matrix = capture_pass.model.matrix()
    assert matrix.shape == (4, 4) and matrix.dtype == np.float32
    # Rotating +x by 90 degrees about y gives -z; scale 2 then translate (1, 2, 3).
    np.testing.assert_allclose(matrix @ [1, 0, 0, 1], [1, 2, 1, 1], atol=1e-6)


def test_model_matrix_order() -> None:
    model = Model(translate=(0, 0, 0), rotate=(90, 90, 0), scale=(1, 1, 1))
    # X first: +y -> +z; then Y: +z -> +x.
    np.testing.assert_allclose(model.matrix() @ [0, 1, 0, 0], [1, 0, 0, 0], atol=1e-6)
    np.testing.assert_allclose(Model().matrix(), np.eye(4))


def test_mesh_files_and_equirect(tmp_path: Path) -> None:
    toml = """
        [textures.sky]
        equirect = "env/sky.exr"
        [textures.vol]
        kind = "3d"
        file = "vol.npy"
        filter = "mipmap"
        [[passes]]
        vertex = "v.vert"
        fragment = "main.frag"
        mesh = "models/bunny.OBJ"
        inputs = { sky = "sky", vol = "vol" }
    """
    files = ("v.vert", "main.frag", "models/bunny.OBJ", "env/sky.exr", "vol.npy")
    project = load_project(make(tmp_path / "p", toml, files))
    (only,) = project.passes
    assert (
        only.mesh == "file"
        and only.mesh_file == (tmp_path / "p" / "models" / "bunny.OBJ").resolve()
    )
    sky = project.textures["sky"]
    assert sky.is_equirect and sky.file is not None and sky.file.name == "sky.exr"
    assert project.textures["vol"].kind == "3d" and project.textures["vol"].filter == "mipmap"


def test_mesh_names_match_the_scene_package() -> None:
    mesh = pytest.importorskip("shaderworks.scene.mesh")
    assert set(BUILTIN_MESHES) == set(mesh.BUILTIN_MESHES) | {"none"}
    assert set(MESH_SUFFIXES) == set(mesh.MESH_FORMATS)


def test_missing_project_is_an_input_error(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="not found"):
        load_project(tmp_path / "nope")
    (tmp_path / "empty").mkdir()
    with pytest.raises(InputError, match=f"no {PROJECT_FILE} in this folder"):
        load_project(tmp_path / "empty")


def test_non_utf8_file(tmp_path: Path) -> None:
    (tmp_path / PROJECT_FILE).write_bytes(b"name = '\xff'\n")
    with pytest.raises(ProjectError, match="is not UTF-8 text"):
        load_project(tmp_path)
