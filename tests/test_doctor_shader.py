"""``shaderworks doctor --shader FILE`` (issue 11, part 6): a blank picture explains itself.

The report names the conventions a shader follows and, for every active uniform and vertex
attribute, where its value comes from. Each test writes a small shader of one convention and
checks the rows the report gives, through the Python API and the CLI.
"""

from __future__ import annotations

import re
import warnings
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import shaderworks as sw
from shaderworks.cli.main import main
from shaderworks.explain import ShaderReport
from shaderworks.scene.frame import BUILTIN_UNIFORMS, builtin_meaning

ANSI = re.compile(r"\x1b\[[0-9;]*m")

SHADERTOY = """
void mainImage(out vec4 fragColor, in vec2 fragCoord) {
    vec2 uv = fragCoord / iResolution.xy;
    fragColor = vec4(uv, 0.5 + 0.5 * sin(iTime), 1.0) * texture(iChannel0, uv);
}
"""

LIT_VERTEX = """#version 330 core
layout (location = 0) in vec3 aPos;
layout (location = 1) in vec3 aNormal;
out vec3 FragPos;
out vec3 Normal;
uniform mat4 model;
uniform mat4 view;
uniform mat4 projection;
void main() {
    FragPos = vec3(model * vec4(aPos, 1.0));
    Normal = mat3(transpose(inverse(model))) * aNormal;
    gl_Position = projection * view * vec4(FragPos, 1.0);
}
"""

LIT_FRAGMENT = """#version 330 core
out vec4 FragColor;
in vec3 Normal;
in vec3 FragPos;
uniform vec3 lightPos;
uniform vec3 viewPos;    // declared, never read
uniform vec3 objectColor;
void main() {
    float diff = max(dot(normalize(Normal), normalize(lightPos - FragPos)), 0.0);
    FragColor = vec4((0.1 + diff) * objectColor, 1.0);
}
"""


def _rows(report: ShaderReport) -> dict[str, tuple[str, str]]:
    return {u.name: (u.kind, u.detail) for u in report.uniforms}


@pytest.fixture
def files(tmp_path: Path) -> Path:
    (tmp_path / "toy.glsl").write_text(SHADERTOY, encoding="utf-8")
    (tmp_path / "lit.vert").write_text(LIT_VERTEX, encoding="utf-8")
    (tmp_path / "lit.frag").write_text(LIT_FRAGMENT, encoding="utf-8")
    Image.fromarray(np.full((4, 6, 3), 200, np.uint8)).save(tmp_path / "chan.png")
    return tmp_path


def test_every_builtin_has_a_meaning_of_its_own() -> None:
    generic = "computed from the camera and model matrices"
    for name in BUILTIN_UNIFORMS:
        meaning = builtin_meaning(name)
        assert meaning and meaning != generic, name
    with pytest.raises(KeyError):
        builtin_meaning("objectColor")


def test_shadertoy_report_names_the_convention_and_what_is_fed(files: Path) -> None:
    report = sw.explain_shader(fragment=files / "toy.glsl")
    assert dict(report.conventions)["shadertoy"][:1] == ("mainImage",)
    rows = _rows(report)
    assert rows["iResolution"][0] == "fed" and "render size" in rows["iResolution"][1]
    assert rows["iTime"][0] == "fed" and "--time" in rows["iTime"][1]
    assert rows["iChannel0"][0] == "unbound"  # nothing bound: the picture is black
    assert [u.name for u in report.missing] == ["iChannel0"]
    # the prelude's own declarations are not "declared but unused" by the user
    assert report.inactive == ()

    bound = sw.explain_shader(
        fragment=files / "toy.glsl", uniforms={"iChannel0": str(files / "chan.png")}
    )
    assert _rows(bound)["iChannel0"][0] == "texture"
    assert bound.missing == ()


def test_learnopengl_report_finds_the_uniform_left_at_zero(files: Path) -> None:
    report = sw.explain_shader(files / "lit.vert", files / "lit.frag")
    assert "learnopengl" in dict(report.conventions)
    rows = _rows(report)
    for name in ("model", "view", "projection", "lightPos"):
        assert rows[name][0] == "fed", name
    assert rows["objectColor"][0] == "zero"  # the reason the cube renders black
    assert report.inactive == ("viewPos",)
    attributes = {a.name: (a.glsl_type, a.array) for a in report.attributes}
    assert attributes == {"aPos": ("vec3", "positions"), "aNormal": ("vec3", "normals")}

    given = sw.explain_shader(
        files / "lit.vert", files / "lit.frag", uniforms={"objectColor": "1,0.5,0.3"}
    )
    assert _rows(given)["objectColor"][0] == "set"
    assert given.missing == ()


def test_the_report_matches_the_picture(files: Path) -> None:
    """What the report calls missing is what makes the render black: set it and it is not.
    The render itself says so too, once, and names doctor."""
    with pytest.warns(UserWarning, match=r"uniform objectColor never given a value") as said:
        dark = sw.render(files / "lit.vert", files / "lit.frag", mesh="cube", size=(32, 32))
    assert "doctor --shader" in str(said[0].message)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        lit = sw.render(
            files / "lit.vert",
            files / "lit.frag",
            mesh="cube",
            size=(32, 32),
            uniforms={"objectColor": "1,0.5,0.3"},
        )
    covered = dark[..., 3] > 0
    assert covered.any()
    assert np.abs(dark[covered, :3]).max() == 0.0
    assert lit[covered, 0].max() > 0.1


def test_cli_doctor_shader(files: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code = main(["doctor", "--shader", str(files / "toy.glsl")])
    out = ANSI.sub("", capsys.readouterr().out)
    assert code == 0
    assert re.search(r"^\s+shadertoy\s+\(mainImage", out, re.M)
    assert re.search(r"^\s+vec3 iResolution\s+fed\s", out, re.M)
    assert re.search(r"^\s+sampler2D iChannel0\s+MISSING\s", out, re.M)
    assert "1 uniform not fed (iChannel0)" in out

    code = main(["doctor", "-v", str(files / "lit.vert"), "--shader", str(files / "lit.frag")])
    out = ANSI.sub("", capsys.readouterr().out)
    assert code == 0
    assert re.search(r"^\s+vec3 objectColor\s+MISSING\s+stays 0", out, re.M)
    assert "declared but unused" in out and "viewPos" in out


def test_cli_doctor_shader_errors(files: Path, capsys: pytest.CaptureFixture[str]) -> None:
    broken = files / "broken.frag"
    broken.write_text("#version 330\nout vec4 c;\nvoid main() { c = vec4(nope); }\n")
    assert main(["doctor", "--shader", str(broken)]) == 2
    err = ANSI.sub("", capsys.readouterr().err)
    assert "broken.frag:3:" in err and "Traceback" not in err

    assert main(["doctor", "--shader", str(files / "missing.frag")]) == 2
    assert "missing.frag" in capsys.readouterr().err

    both = ["doctor", "--shader", str(files / "lit.frag"), "-f", str(files / "lit.frag")]
    assert main(both) == 2
    assert "--fragment is given too" in capsys.readouterr().err


def test_uniform_block_members_are_reported(tmp_path: Path) -> None:
    vertex = tmp_path / "ubo.vert"
    vertex.write_text(
        "#version 330 core\nlayout (location = 0) in vec3 aPos;\n"
        "layout (std140) uniform Matrices { mat4 projection; mat4 view; float other; };\n"
        "void main() { gl_Position = projection * view * vec4(aPos * (1.0 + other), 1.0); }\n"
    )
    fragment = tmp_path / "white.frag"
    fragment.write_text("#version 330 core\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n")
    report = sw.explain_shader(vertex, fragment)
    rows = _rows(report)
    assert rows["Matrices.projection"][0] == "fed"
    assert rows["Matrices.view"] == ("fed", builtin_meaning("view"))
    assert any("'Matrices'" in w and "other" in w for w in report.warnings)


def test_the_unfed_warning_names_samplers_and_skips_what_is_fed(files: Path) -> None:
    with pytest.warns(UserWarning, match=r"uniform iChannel0 never given a value.*0, 0, 0, 1"):
        sw.render(fragment=files / "toy.glsl", size=(4, 4))  # iResolution, iTime: fed
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        sw.render(
            fragment=files / "toy.glsl", size=(4, 4), uniforms={"iChannel0": files / "chan.png"}
        )
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # an @ui default is a value
        sw.render(
            fragment="#version 330\nuniform float k; // @ui min=0 max=1 default=0.5\nout vec4 c;\n"
            "void main() { c = vec4(k); }\n",
            size=(2, 2),
        )


def test_doctor_checks_values_as_render_does(
    files: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    toy = str(files / "toy.glsl")
    assert main(["doctor", "--shader", toy, "--set", "iChannel0=missing.png"]) == 2
    assert "image file for iChannel0 not found" in capsys.readouterr().err
    assert main(["doctor", "--shader", toy, "--set", "nope=1"]) == 2
    assert "no uniform named 'nope'" in capsys.readouterr().err
    assert main(["doctor", "--shader", toy, "--channel0", str(files / "chan.png")]) == 0
    out = ANSI.sub("", capsys.readouterr().out)
    assert re.search(r"iChannel0\s+texture\s+--channel0 .*chan\.png", out)


def test_doctor_knows_glslviewers_buffers(tmp_path: Path) -> None:
    shader = tmp_path / "buffers.frag"
    shader.write_text(
        "uniform sampler2D u_buffer0;\nuniform vec2 u_resolution;\nvoid main() {\n"
        "#ifdef BUFFER_0\n    gl_FragColor = vec4(1.0);\n#else\n"
        "    gl_FragColor = texture2D(u_buffer0, gl_FragCoord.xy / u_resolution);\n#endif\n}\n"
    )
    rows = _rows(sw.explain_shader(fragment=shader))
    assert rows["u_buffer0"][0] == "texture" and "BUFFER_0 pass" in rows["u_buffer0"][1]


def test_doctor_and_render_agree_on_texture_sizes(files: Path) -> None:
    shader = (
        "uniform sampler2D u_tex0;\nuniform vec2 u_tex0Resolution;\n"
        "uniform float u_tex1Resolution;\nuniform sampler2D u_tex1;\n"
        "void main() { gl_FragColor = vec4(u_tex0Resolution, u_tex1Resolution, 1.0)"
        " * texture2D(u_tex0, vec2(0.5)).a * texture2D(u_tex1, vec2(0.5)).a; }\n"
    )
    chan = str(files / "chan.png")
    rows = _rows(sw.explain_shader(fragment=shader, uniforms={"u_tex0": chan, "u_tex1": chan}))
    assert rows["u_tex0Resolution"][0] == "fed"
    assert rows["u_tex1Resolution"][0] == "zero"  # a float is not a size: render leaves it 0
    with pytest.warns(UserWarning, match=r"uniform u_tex1Resolution never given a value"):
        image = sw.render(fragment=shader, size=(1, 1), uniforms={"u_tex0": chan, "u_tex1": chan})
    np.testing.assert_allclose(image[0, 0], [6, 4, 0, 1])


def test_projection_matrix_in_a_fullscreen_pass_warns() -> None:
    """The lecture's ProjectionMatrix includes the view when CameraMatrix is unused: right for
    its mesh passes, a trap in a screen-space pass; the warning names the way out."""
    shader = (
        "#version 330\nuniform mat4 ProjectionMatrix;\nout vec4 c;\n"
        "void main() { c = ProjectionMatrix[0]; }\n"
    )
    with pytest.warns(UserWarning, match=r"declare uniform mat4 projection"):
        sw.render(fragment=shader, size=(1, 1))
    pure = shader.replace("ProjectionMatrix", "projection")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        sw.render(fragment=pure, size=(1, 1))
