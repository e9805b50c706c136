"""Shadertoy image shaders run unchanged (issue 11, part 1): mainImage, Shadertoy's uniforms,
channels. Every render is read back as float32 and compared with NumPy."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import shaderworks as sw
from shaderworks.cli.main import main
from shaderworks.errors import GLSLError
from shaderworks.glsl.conventions import SHADERTOY_UNIFORMS, detect
from shaderworks.glsl.diagnostics import ShaderCompileError
from shaderworks.glsl.shadertoy import needs_wrapper, prelude

W, H = 6, 4

# uv gradient, time, frame and date in one picture; alpha as mainImage writes it
GRADIENT = """\
// a Shadertoy image shader: no #version, no uniforms declared, no main
void mainImage(out vec4 fragColor, in vec2 fragCoord)
{
    vec2 uv = fragCoord / iResolution.xy;
    float wave = 0.5 + 0.5 * sin(iTime + uv.x);
    fragColor = vec4(uv, wave, 0.1 * float(iFrame) + iDate.w / 10000.0);
}
"""


def _centres(width: int, height: int) -> tuple[np.ndarray, np.ndarray]:
    """Pixel centres (x, y) in GL window coordinates, row 0 of the result at the top."""
    x = np.arange(width) + 0.5
    y = (np.arange(height) + 0.5)[::-1]  # read-back row 0 is the top of the picture
    return np.meshgrid(x, y)


def test_single_pass_matches_numpy(gl) -> None:
    image = sw.render(
        fragment=GRADIENT,
        size=(W, H),
        time=1.25,
        frame=3,
        uniforms={"iDate": (2026.0, 11.0, 16.0, 3000.0)},
    )
    x, y = _centres(W, H)
    u, v = x / W, y / H
    expected = np.stack(
        [u, v, 0.5 + 0.5 * np.sin(1.25 + u), np.full_like(u, 0.3 + 3000.0 / 10000.0)], axis=-1
    )
    np.testing.assert_allclose(image, expected, atol=1e-5)


def test_resolution_and_mouse_are_shadertoys(gl) -> None:
    shader = """
void mainImage(out vec4 c, in vec2 p) {
    c = vec4(iResolution, iMouse.z) + vec4(0.0, 0.0, 0.0, iTimeDelta * iFrameRate);
}"""
    image = sw.render(fragment=shader, size=(W, H))
    np.testing.assert_allclose(image[0, 0], [W, H, 1.0, 1.0], atol=1e-6)  # pixel aspect 1


def test_shader_that_declares_uniforms_itself(gl) -> None:
    """Declared names are not declared twice, and are fed in the declared type."""
    shader = """\
uniform float iTime;
uniform vec2 iResolution;     // Shadertoy's is a vec3; a vec2 gets width and height
void mainImage(out vec4 c, in vec2 p) {
    c = vec4(p / iResolution, iTime, 1.0);
}
"""
    image = sw.render(fragment=shader, size=(W, H), time=0.75)
    x, y = _centres(W, H)
    expected = np.stack([x / W, y / H, np.full_like(x, 0.75), np.ones_like(x)], axis=-1)
    np.testing.assert_allclose(image, expected, atol=1e-6)


@pytest.mark.parametrize("version", ["#version 300 es", "#version 330 core", "#version 120"])
def test_shadertoy_shader_keeps_its_version(gl, version: str) -> None:
    precision = "precision highp float;\n" if "es" in version else ""
    shader = f"{version}\n{precision}void mainImage(out vec4 c, in vec2 p) {{ c = vec4(0.5); }}\n"
    compiled = sw.check(fragment=shader)
    text = compiled.stages["fragment"].text
    if version == "#version 120":  # legacy GLSL is up-converted to core as usual
        assert text.startswith("#version 330 core")
    else:
        assert text.startswith(version)
    np.testing.assert_allclose(sw.render(fragment=shader, size=(2, 2)), 0.5)


def test_wrapped_text_is_webgl2(gl) -> None:
    compiled = sw.check(fragment=GRADIENT)
    text = compiled.stages["fragment"].text
    assert text.startswith("#version 300 es\n")
    assert "precision highp float;" in text and "precision highp int;" in text
    assert compiled.stages["vertex"].text.startswith("#version 300 es\n")
    # every added line is marked injected: the user's lines keep their numbers
    origins = [o for o in compiled.stages["fragment"].line_map if o is not None]
    assert [line for _, line in origins] == list(range(1, len(GRADIENT.splitlines()) + 1))


@pytest.mark.parametrize(
    ("shader", "line"),
    [
        # a missing ';' on line 4 (the driver reports the next token, on line 5)
        (
            "// comment\n\nvoid mainImage(out vec4 c, in vec2 p) {\n    c = vec4(p, 0.0, 1.0)\n}\n",
            5,
        ),
        ("void mainImage(out vec4 c, in vec2 p) {\n    c = vec4(p, undeclared, 1.0);\n}\n", 2),
        (
            "#version 300 es\nprecision highp float;\n\n"
            "void mainImage(out vec4 c, in vec2 p) {\n  c = vec3(1.0);\n}\n",
            5,
        ),
    ],
)
def test_error_names_the_users_line(gl, shader: str, line: int) -> None:
    with pytest.raises(ShaderCompileError) as caught:
        sw.check(fragment=shader)
    places = [(d.file, d.file_line) for d in caught.value.diagnostics if d.severity == "error"]
    assert places and places[0] == ("<fragment shader>", line), places
    assert f"<fragment shader>:{line}:" in str(caught.value)


def test_channel_read_and_channel_arrays(gl, tmp_path: Path) -> None:
    from shaderworks.io.writers import write_image

    rng = np.random.default_rng(11)
    pixels = rng.integers(0, 256, size=(H, W, 4), dtype=np.uint8)
    pixels[..., 3] = 255
    png = write_image(tmp_path / "channel.png", pixels)
    # the texture drawn at its own size gives its own pixels back, upright
    fetch = "void mainImage(out vec4 c, in vec2 p) { c = texelFetch(iChannel0, ivec2(p), 0); }"
    image = sw.render(fragment=fetch, size=(W, H), uniforms={"iChannel0": str(png)})
    np.testing.assert_allclose(image * 255.0, pixels, atol=1e-3)
    # sampled at texel centres (llvmpipe filters with 8-bit weights: within half a step)
    shader = "void mainImage(out vec4 c, in vec2 p) { c = texture(iChannel0, p / iResolution.xy); }"
    image = sw.render(fragment=shader, size=(W, H), uniforms={"iChannel0": str(png)})
    np.testing.assert_allclose(image * 255.0, pixels, atol=0.5)

    arrays = """
void mainImage(out vec4 c, in vec2 p) {
    int i = int(p.x);            // pixel column i shows channel i
    c = vec4(iChannelResolution[i], iChannelTime[i]);
    if (p.x > 1000.0) c = texture(iChannel0, vec2(0.5));  // keeps iChannel0 active
}"""
    image = sw.render(fragment=arrays, size=(4, 1), time=2.5, uniforms={"iChannel0": str(png)})
    expected = [[W, H, 1.0, 2.5], [0.0, 0.0, 0.0, 2.5], [0.0, 0.0, 0.0, 2.5], [0, 0, 0, 2.5]]
    np.testing.assert_allclose(image[0], expected, atol=1e-6)


def test_set_channel_arrays_win(gl) -> None:
    shader = "void mainImage(out vec4 c, in vec2 p) { c = vec4(iChannelResolution[1], 1.0); }"
    values = {"iChannelResolution": [(1, 2, 3), (4, 5, 6)]}
    image = sw.render(fragment=shader, size=(1, 1), uniforms=values)
    np.testing.assert_allclose(image[0, 0], [4, 5, 6, 1])


def test_cli_channel0_end_to_end(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from shaderworks.io.writers import read_image, write_image

    pixels = np.zeros((H, W, 4), dtype=np.uint8)
    pixels[..., 0] = np.arange(W, dtype=np.uint8)[None, :] * 40
    pixels[..., 1] = np.arange(H, dtype=np.uint8)[:, None] * 60
    pixels[..., 2:] = 255
    png = write_image(tmp_path / "tex.png", pixels)
    shader = tmp_path / "st.glsl"
    shader.write_text(
        "void mainImage(out vec4 fragColor, in vec2 fragCoord) {\n"
        "    fragColor = texture(iChannel0, fragCoord / iResolution.xy);\n"
        "    fragColor.b = iChannelResolution[0].x / 100.0;\n}\n"
    )
    out = tmp_path / "out.npy"
    code = main(
        ["render", "-f", str(shader), "--channel0", str(png), "--size", f"{W}x{H}", "-o", str(out)]
    )
    assert code == 0, capsys.readouterr().err
    image = read_image(out)
    np.testing.assert_allclose(image[..., :2] * 255.0, pixels[..., :2], atol=0.5)
    np.testing.assert_allclose(image[..., 2], W / 100.0, atol=1e-6)

    capsys.readouterr()
    assert main(["check", "-f", str(shader), "--channel0", str(png)]) == 0
    assert f"iChannel0: {png} ({W}x{H})" in capsys.readouterr().out
    # the same channel given twice, differently: one clear error
    code = main(
        ["render", "-f", str(shader), "--channel0", str(png), "--set", "iChannel0=other.png"]
    )
    assert code == 2
    assert "both give iChannel0" in capsys.readouterr().err
    # iTimeDelta and iFrameRate follow --fps
    timing = tmp_path / "timing.glsl"
    timing.write_text(
        "void mainImage(out vec4 c, in vec2 p) { c = vec4(iTimeDelta, iFrameRate, 0, 1); }"
    )
    code = main(["render", "-f", str(timing), "--fps", "20", "--size", "1x1", "-o", str(out)])
    assert code == 0, capsys.readouterr().err
    np.testing.assert_allclose(read_image(out)[0, 0], [0.05, 20.0, 0.0, 1.0], rtol=1e-6)
    # a channel the shader does not sample
    assert main(["check", "-f", str(shader), "--channel2", str(png)]) == 2
    assert "no active sampler iChannel2" in capsys.readouterr().err


def test_main_and_main_image_is_not_wrapped(gl) -> None:
    """A shader with its own main() is compiled as written, mainImage or not."""
    shader = """#version 330 core
out vec4 color;
uniform vec3 iResolution;
void mainImage(out vec4 c, in vec2 p) { c = vec4(1.0); }
void main() { mainImage(color, gl_FragCoord.xy); color.g = 0.5; }
"""
    assert not needs_wrapper(shader)
    np.testing.assert_allclose(sw.render(fragment=shader, size=(1, 1))[0, 0], [1, 0.5, 1, 1])


def test_main_image_in_comments_or_inactive_code_is_not_shadertoy(gl) -> None:
    shader = """#version 330 core
out vec4 color;
// void mainImage(out vec4 c, in vec2 p) {}
#if 0
void mainImage(out vec4 c, in vec2 p) { c = vec4(1.0); }
#endif
void main() { color = vec4(0.25); }
"""
    assert not needs_wrapper(shader)
    with pytest.raises(GLSLError):  # mainImage only, inside #if 0: no main at all
        sw.check(fragment="#if 0\nvoid mainImage(out vec4 c, in vec2 p) {}\n#endif\n")


def test_prelude_declares_every_shadertoy_uniform() -> None:
    declared = [uniform for _, uniform in prelude() if uniform is not None]
    assert sorted(declared) == sorted((*SHADERTOY_UNIFORMS, "iGlobalTime"))


def test_detect_shadertoy_evidence() -> None:
    found = detect(GRADIENT)
    assert "shadertoy" in found and found.defines_main_image
    evidence = ("mainImage", "iResolution", "iTime", "iFrame", "iDate")
    assert found.evidence_of("shadertoy") == evidence
    assert found.found == ("shadertoy",)


def test_a_wrong_main_image_signature_says_what_shadertoy_expects() -> None:
    shader = "void mainImage(out vec3 fragColor, in vec2 fragCoord) { fragColor = vec3(1.0); }\n"
    with pytest.raises(GLSLError) as info:
        sw.check(fragment=shader)
    assert "void mainImage(out vec4 fragColor, in vec2 fragCoord)" in (info.value.hint or "")
    # an error of the user's own code gets no such hint
    with pytest.raises(GLSLError) as info:
        sw.check(fragment="void mainImage(out vec4 c, in vec2 p) { c = vec4(nope); }\n")
    assert info.value.hint is None


def test_an_old_shader_with_iglobaltime_and_texture2d_runs(tmp_path: Path) -> None:
    """Shaders from before 2017 say iGlobalTime for iTime (and WebGL 1's texture2D)."""
    shader = (
        "void mainImage(out vec4 fragColor, in vec2 fragCoord) {\n"
        "    vec2 uv = fragCoord / iResolution.xy;\n"
        "    fragColor = vec4(uv.x, texture2D(iChannel0, uv).g, fract(iGlobalTime), 1.0);\n"
        "}\n"
    )
    channel = np.full((2, 2, 4), 0.75, np.float32)
    image = sw.render(fragment=shader, size=(4, 2), time=2.25, uniforms={"iChannel0": channel})
    x = (np.arange(4) + 0.5) / 4
    np.testing.assert_allclose(image[0, :, 0], x, atol=1e-6)
    np.testing.assert_allclose(image[..., 1], 0.75, atol=1e-6)
    np.testing.assert_allclose(image[..., 2], 0.25, atol=1e-6)


def test_idate_runs_with_the_time_not_the_wall_clock() -> None:
    """Frames of one animation share a start date; iDate.w advances by the frames' time."""
    shader = (
        "void mainImage(out vec4 c, in vec2 p) {\n"
        "    c = vec4(iDate.w, iDate.y, iDate.x, 1.0);\n"
        "}\n"
    )
    glslviewer = (
        "uniform vec4 u_date;\nvoid main() { gl_FragColor = vec4(u_date.w, u_date.y, 0.0, 1.0); }\n"
    )
    first = sw.render(fragment=shader, size=(1, 1), time=0.0)[0, 0]
    later = sw.render(fragment=shader, size=(1, 1), time=2.5)[0, 0]
    assert later[0] - first[0] == pytest.approx(2.5, abs=0.02)  # float32 seconds of the day
    assert later[1:3].tolist() == first[1:3].tolist()
    viewer = sw.render(fragment=glslviewer, size=(1, 1), time=2.5)[0, 0]
    assert viewer[0] == pytest.approx(later[0], abs=0.02)
    assert viewer[1] == later[1] + 1.0  # glslViewer counts months from 1, Shadertoy from 0


def test_a_brace_left_open_is_blamed_on_the_users_file(tmp_path: Path) -> None:
    shader = tmp_path / "open.glsl"
    shader.write_text("void mainImage(out vec4 c, in vec2 p) {\n    c = vec4(1.0);\n")
    with pytest.raises(GLSLError) as info:
        sw.check(fragment=shader)
    assert f"is left open before the end of {shader}" in (info.value.hint or "")


def test_channels_read_files_with_shadertoys_mipmapped_default(tmp_path: Path) -> None:
    """Shadertoy samples a channel image with mipmaps (and repeat); other samplers get none.
    Options given with the file replace the default."""
    from PIL import Image

    checker = np.array([[[255, 255, 255], [0, 0, 0]], [[0, 0, 0], [255, 255, 255]]], np.uint8)
    Image.fromarray(checker).save(tmp_path / "checker.png")
    shader = (
        "void mainImage(out vec4 c, in vec2 p) {\n"
        "    c = vec4(textureLod(iChannel0, vec2(0.25, 0.25), 1.0).rgb, 1.0);\n"
        "}\n"
    )
    chan = str(tmp_path / "checker.png")
    mipmapped = sw.render(fragment=shader, size=(1, 1), uniforms={"iChannel0": chan})
    np.testing.assert_allclose(mipmapped[0, 0, :3], 0.5, atol=2 / 255)  # level 1: the mean
    plain = sw.render(fragment=shader, size=(1, 1), uniforms={"iChannel0": chan + ":nearest"})
    assert plain[0, 0, 0] in (0.0, 1.0)  # no mipmaps: one texel of level 0
