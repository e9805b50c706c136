"""lygia-style shader libraries (issue 11): guarded includes, #define overrides, -I folders.

lygia's files guard themselves (``#ifndef FNC_X``), take options as macros the including
shader may define first (``#ifndef X_SCALE #define X_SCALE ...``), pick code by
``__VERSION__`` and hand texture reads to a macro function (``SAMPLER_FNC(TEX, UV)``), and its
examples include it by a path that climbs out of their own folder (``"../lygia/..."``). The
library below is written for these tests in that style; each render is compared with NumPy.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import shaderworks as sw
from shaderworks.cli.main import main
from shaderworks.errors import GLSLError

MOD = """/*
description: a guarded helper the other files include too
use: <float> lib_mod289(<float> x)
*/
#ifndef FNC_LIB_MOD289
#define FNC_LIB_MOD289
float lib_mod289(float x) { return x - floor(x * (1.0 / 289.0)) * 289.0; }
#endif
"""

STRIPES = """#include "../math/mod289.glsl"
// #include "../math/not_there.glsl"   a commented include is never read
/*
#include "../math/also_not_there.glsl"
*/
#ifndef STRIPES_SCALE
#define STRIPES_SCALE 4.0
#endif
#ifndef STRIPES_SAMPLE
#if __VERSION__ >= 130
#define STRIPES_SAMPLE(TEX, UV) texture(TEX, UV)
#else
#define STRIPES_SAMPLE(TEX, UV) texture2D(TEX, UV)
#endif
#endif
#if 0
#include "../math/inactive_not_there.glsl"
#endif
#ifndef FNC_STRIPES
#define FNC_STRIPES
float stripes(vec2 st) { return step(0.5, fract(lib_mod289(st.x * STRIPES_SCALE))); }
float stripesTexel(sampler2D tex, vec2 st) { return STRIPES_SAMPLE(tex, st).r; }
#endif
"""

# The Book of Shaders' header; the options are defined before the include.
EXAMPLE = """#ifdef GL_ES
precision mediump float;
#endif
uniform vec2 u_resolution;
uniform sampler2D u_tex0;
#define STRIPES_SCALE 2.0
#include "../lib/math/mod289.glsl"
#include "../lib/generative/stripes.glsl"
void main() {
    vec2 st = gl_FragCoord.xy / u_resolution;
    gl_FragColor = vec4(stripes(st), st.y, stripesTexel(u_tex0, st), 1.0);
}
"""


@pytest.fixture
def tree(tmp_path: Path) -> Path:
    (tmp_path / "lib" / "math").mkdir(parents=True)
    (tmp_path / "lib" / "generative").mkdir()
    (tmp_path / "examples").mkdir()
    (tmp_path / "lib" / "math" / "mod289.glsl").write_text(MOD)
    (tmp_path / "lib" / "generative" / "stripes.glsl").write_text(STRIPES)
    (tmp_path / "examples" / "stripes.frag").write_text(EXAMPLE)
    return tmp_path


def _png(folder: Path, name: str, value: int) -> Path:
    path = folder / name
    Image.fromarray(np.full((2, 2, 4), value, np.uint8)).save(path)
    return path


def _expected(width: int, height: int, scale: float, texel: np.ndarray) -> np.ndarray:
    x = (np.arange(width) + 0.5) / width
    y = (np.arange(height) + 0.5) / height
    red = (np.mod(x * scale, 1.0) >= 0.5).astype(np.float32)
    out = np.zeros((height, width, 4), np.float32)
    out[..., 0] = red[None, :]
    out[..., 1] = y[::-1, None]  # row 0 is the top
    out[..., 2] = texel
    out[..., 3] = 1.0
    return out


def test_guarded_library_with_overrides_matches_numpy(tree: Path) -> None:
    texture = _png(tree, "quarter.png", 64)
    image = sw.render(
        fragment=tree / "examples" / "stripes.frag",
        size=(16, 4),
        uniforms={"u_tex0": texture},
    )
    # STRIPES_SCALE 2.0 from the example wins over the library's 4.0
    np.testing.assert_allclose(image, _expected(16, 4, 2.0, 64 / 255), atol=1e-3)


def test_a_define_given_with_D_overrides_the_library_default_too(tree: Path) -> None:
    example = tree / "examples" / "stripes.frag"
    example.write_text(EXAMPLE.replace("#define STRIPES_SCALE 2.0\n", ""))
    black = _png(tree, "black.png", 0)
    plain = sw.render(fragment=example, size=(16, 4), uniforms={"u_tex0": black})
    np.testing.assert_allclose(plain[..., 0], _expected(16, 4, 4.0, 0.0)[..., 0], atol=1e-3)
    given = sw.render(
        fragment=example,
        size=(16, 4),
        uniforms={"u_tex0": black},
        defines={"STRIPES_SCALE": "1.0"},
    )
    np.testing.assert_allclose(given[..., 0], _expected(16, 4, 1.0, 0.0)[..., 0], atol=1e-3)


def test_a_modern_shader_takes_the_version_guarded_branch(tree: Path) -> None:
    modern = tree / "examples" / "modern.frag"
    modern.write_text(
        "#version 330 core\n"
        "uniform sampler2D tex;\nout vec4 color;\n"
        '#include "../lib/generative/stripes.glsl"\n'
        "void main() { color = vec4(stripesTexel(tex, vec2(0.5)), 0.0, 0.0, 1.0); }\n"
    )
    texture = _png(tree, "bright.png", 191)
    image = sw.render(fragment=modern, size=(2, 2), uniforms={"tex": texture})
    np.testing.assert_allclose(image[..., 0], 191 / 255, atol=1e-3)


def test_include_dirs_are_searched_and_keyed(tree: Path, tmp_path: Path) -> None:
    shader = tree / "examples" / "searched.frag"
    shader.write_text(
        "#version 330 core\nout vec4 color;\n"
        '#include "generative/value.glsl"\n'
        "void main() { color = vec4(value(), 0.0, 0.0, 1.0); }\n"
    )
    with pytest.raises(GLSLError, match="cannot find included file") as info:
        sw.render(fragment=shader, size=(2, 2))
    assert "-I DIR" in (info.value.hint or "")
    first, second = tmp_path / "first", tmp_path / "second"
    for folder, value in ((first, 0.25), (second, 0.5)):
        (folder / "generative").mkdir(parents=True)
        (folder / "generative" / "value.glsl").write_text(f"float value() {{ return {value}; }}\n")
    # the same text with another -I folder is another program (include_dirs is in the key)
    a = sw.render(fragment=shader, size=(2, 2), include_dirs=[first])
    b = sw.render(fragment=shader, size=(2, 2), include_dirs=[second])
    assert a[0, 0, 0] == pytest.approx(0.25) and b[0, 0, 0] == pytest.approx(0.5)


def test_cli_include_folder_and_bad_folder(
    tree: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    shader = tree / "examples" / "searched.frag"
    shader.write_text(
        "#version 330 core\nout vec4 color;\n"
        '#include "lib/math/mod289.glsl"\n'
        "void main() { color = vec4(lib_mod289(290.5) / 2.0, 0.0, 0.0, 1.0); }\n"
    )
    out = tmp_path / "out.npy"
    code = main(["render", "-f", str(shader), "-I", str(tree), "--size", "2x2", "-o", str(out)])
    assert code == 0, capsys.readouterr().err
    assert np.load(out)[0, 0, 0] == pytest.approx(0.75)
    code = main(["render", "-f", str(shader), "-I", str(tree / "nope"), "-o", str(out)])
    assert code == 2
    err = capsys.readouterr().err
    assert "is not a folder" in err and "Traceback" not in err


def test_a_project_still_confines_its_includes(tree: Path) -> None:
    """Loose files reach like a compiler's includes; a project stays inside its folder."""
    from shaderworks.glsl.source import load_source, preprocess

    source = load_source(tree / "examples" / "stripes.frag")
    assert "lib_mod289" in preprocess(source).text  # a loose file: "../lib" is fine
    with pytest.raises(GLSLError, match="leaves the project"):
        preprocess(source, project_root=tree / "examples")
    # an -I folder given to a project is one more place its includes may be read from
    assert (
        "lib_mod289"
        in preprocess(source, project_root=tree / "examples", include_dirs=[tree / "lib"]).text
    )


MULTIPASS = """#ifdef GL_ES
precision mediump float;
#endif
uniform sampler2D u_buffer0;
uniform vec2 u_resolution;
#include "../lib/math/mod289.glsl"
#include "generative/stripes.glsl"
void main() {
    vec2 st = gl_FragCoord.xy / u_resolution;
#ifdef BUFFER_0
    gl_FragColor = vec4(lib_mod289(289.5), stripes(st), 0.0, 1.0);
#else
    gl_FragColor = texture2D(u_buffer0, st) * 0.5;
#endif
}
"""


def test_glslviewer_passes_include_like_a_loose_file(
    tree: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    shader = tree / "examples" / "multipass.frag"
    shader.write_text(MULTIPASS)
    expected = np.zeros((4, 8, 4), np.float32)
    expected[..., 0] = 0.25
    expected[..., 1] = _expected(8, 4, 4.0, 0.0)[..., 0] * 0.5
    expected[..., 3] = 0.5
    image = sw.render(fragment=shader, size=(8, 4), include_dirs=[tree / "lib"])
    np.testing.assert_allclose(image, expected, atol=1e-3)
    out = tmp_path / "multipass.npy"
    args = ["render", "-f", str(shader), "-I", str(tree / "lib"), "--size", "8x4", "-o", str(out)]
    assert main(args) == 0, capsys.readouterr().err
    np.testing.assert_allclose(np.load(out), expected, atol=1e-3)
