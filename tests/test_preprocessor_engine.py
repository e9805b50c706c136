"""The GLSL preprocessor front end: tokens, #if evaluation, includes in active code only,
no #include left for moderngl, injection after the header, legacy conversion of active code."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

import shaderworks as sw
from shaderworks.errors import GLSLError
from shaderworks.gl.program import prepare_stages, request_from
from shaderworks.glsl import legacy
from shaderworks.glsl.declarations import declared_uniforms
from shaderworks.glsl.geometry_outputs import geometry_output_components
from shaderworks.glsl.legacy import convert_program, count_emits, is_legacy
from shaderworks.glsl.preprocessor import active_code, analyze
from shaderworks.glsl.source import ShaderSource, load_source, preprocess, stages_in
from shaderworks.glsl.tokens import Directive, scan, tokenize

# moderngl's own include step reacts to `#include` followed by blanks and a quote; we
# check the broader `#<blanks>include` so that no form of it survives.
MODERNGL_INCLUDE = re.compile(r"#\s*include")

VS = "#version 330 core\nin vec2 in_position;\nvoid main() { gl_Position = vec4(0.0); }\n"
FS = "#version 330 core\nout vec4 color;\nvoid main() { color = vec4(1.0); }\n"


def write(folder: Path, name: str, text: str) -> Path:
    path = folder / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def source(text: str) -> ShaderSource:
    return ShaderSource(text=text, name="<test>")


# --------------------------------------------------------------------------------------
# tokens


def test_tokens_have_lines_and_comments_hide_directives() -> None:
    tokens = tokenize("a /* x\n y */ b\n// c\nd")
    assert [(t.kind, t.text, t.line) for t in tokens if t.kind != "comment"] == [
        ("ident", "a", 0),
        ("ident", "b", 1),
        ("ident", "d", 3),
    ]
    scanned = scan('// #include "x"\n/* #if 0\n*/ int a; # define Q\n  #  define R 1 /* z\n */\n')
    directives = [item for item in scanned.items if isinstance(item, Directive)]
    # `#` after code on a line is no directive; the one on line 3 ends after the comment.
    assert [(d.name, d.line, d.end_line) for d in directives] == [("define", 3, 4)]
    assert [t.text for t in directives[0].tokens] == ["R", "1"]
    assert 2 in scanned.items  # the line with `int a;` holds code


# --------------------------------------------------------------------------------------
# #if evaluation


@pytest.mark.parametrize(
    ("condition", "held"),
    [
        ("defined(A) && !defined(B)", True),
        ("defined A || defined B", True),
        ("A == 2 && N * 3 + 1 == 13", True),
        ("(A << 2) >= 8 && (7 / 2 == 3) && (-7 / 2 == -3) && 7 % 3 == 1", True),
        ("UNKNOWN", False),
        ("UNKNOWN + 1", True),
        ("__VERSION__ >= 330 && GL_core_profile", True),
        ("defined(GL_ES)", False),
        ("defined(GL_ARB_gpu_shader5) && GL_ARB_gpu_shader5 == 1", True),
        ("TWICE(N) == 8 && 1 ? 1 : 0", True),
        ("0x10 == 16 && 010 == 8 && 3u == 3", True),
        ("0 && 1 / 0", False),
    ],
)
def test_conditions(condition: str, held: bool) -> None:
    text = (
        "#version 330 core\n#extension GL_ARB_gpu_shader5 : enable\n#define N 4\n"
        "#define TWICE(x) ((x) * 2)\n#define B\n#undef B\n"
        f"#if {condition}\nint held;\n#endif\n"
    )
    analysis = analyze(text, defines={"A": 2})
    assert bool(analysis.active[7]) is held


def test_version_default_and_compatibility() -> None:
    assert analyze("#if __VERSION__ == 110\nint a;\n#endif\n").active[1]
    text = "#version 150 compatibility\n#if defined(GL_core_profile)\nint a;\n#endif\n"
    assert not analyze(text).active[2]
    assert analyze("#version 120\n#if !defined(GL_core_profile)\nint a;\n#endif\n").active[2]


def test_elif_else_and_nesting() -> None:
    text = (
        "#if 0\n#if 1\nint a;\n#else\nint b;\n#endif\n#elif X > 1\nint c;\n#else\nint d;\n#endif\n"
    )
    active = analyze(text, defines={"X": 2}).active
    assert [active[i] for i in (2, 4, 7, 9)] == [0, 0, 1, 0]


@pytest.mark.parametrize(
    ("text", "message", "line"),
    [
        ("int a;\n#endif\n", "#endif without #if", 2),
        ("int a;\n#ifdef X\nint b;\n", "#if without #endif", 2),
        ("#if 1\n#else\n#else\n#endif\n", "#else after #else", 3),
        ("#if 1 / 0\n#endif\n", "division by zero", 1),
        ("#if (1\n#endif\n", "'(' without ')'", 1),
        ("#if 1.5\n#endif\n", "integers", 1),
        ("#if " + "(" * 300 + "1" + ")" * 300 + "\n#endif\n", "nested parentheses", 1),
    ],
)
def test_condition_errors_name_the_line(text: str, message: str, line: int) -> None:
    with pytest.raises(GLSLError, match=re.escape(message)) as err:
        preprocess(ShaderSource(text, "bad.glsl"))
    assert err.value.place == f"bad.glsl:{line}"
    assert err.value.hint


def test_self_referencing_macro_stops() -> None:
    text = "#define A A + 1\n#define B C\n#define C B\n#if A == 1 && B == 0\nint a;\n#endif\n"
    assert analyze(text).active[4]


# --------------------------------------------------------------------------------------
# includes


def test_includes_in_comments_are_not_resolved(tmp_path: Path) -> None:
    main = write(
        tmp_path,
        "m.frag",
        '#version 330\n// #include "nope.glsl"\n/* #include "nope.glsl"\n'
        '   #include <shaderworks/nope.glsl> */\nvoid main() {} // #include  "x"\n',
    )
    pre = preprocess(load_source(main), project_root=tmp_path)
    assert not MODERNGL_INCLUDE.search(pre.text)
    assert pre.files == [str(main)]
    lines = pre.text.splitlines()
    assert lines[1] == '// #_include "nope.glsl"'  # the comment stays, line for line
    assert len(lines) == 5 and pre.origin(5) == (str(main), 5)


def test_include_with_semicolon(tmp_path: Path) -> None:
    write(tmp_path, "util.glsl", "float twice(float x) { return 2.0 * x; }\n")
    main = write(
        tmp_path, "m.frag", '#version 330\n#include "util.glsl";\n#include "util.glsl" ;\n'
    )
    pre = preprocess(load_source(main), project_root=tmp_path)
    assert pre.text.count("float twice") == 1
    assert pre.files[1].endswith("util.glsl")
    with pytest.raises(GLSLError, match="malformed #include") as err:
        preprocess(source('#version 330\n#include "util.glsl" x\n'), project_root=tmp_path)
    assert err.value.place == "<test>:2"


def test_inactive_include_is_neither_resolved_nor_counted(tmp_path: Path) -> None:
    write(tmp_path, "a.glsl", "float a() { return 1.0; }\n")
    text = (
        "#version 330\n"
        '#if 0\n#include "missing.glsl"\n#include "a.glsl"\n#endif\n'
        '#ifdef NOT_DEFINED\n#include "missing.glsl"\n#endif\n'
        '#ifndef VERTEX_SHADER\n#include "also_missing.glsl"\n#endif\n'
        '#include "a.glsl"\n'
    )
    pre = preprocess(source(text), stage="vertex", project_root=tmp_path)
    assert pre.text.count("float a()") == 1
    assert [f for f in pre.files if f.endswith("a.glsl")]
    lines = pre.text.splitlines()
    # The included text follows the active #include (line 12), not the inactive one.
    at = lines.index("float a() { return 1.0; }")
    assert pre.line_map[at - 1] == ("<test>", 12)
    assert not MODERNGL_INCLUDE.search(pre.text)
    # The inactive directives stay, so the driver still sees the structure; where a driver
    # disagreed about the block, it would stop with a message instead of compiling nonsense.
    assert lines[3].startswith("#error include of missing.glsl skipped")


def test_include_guard_and_defines_across_files(tmp_path: Path) -> None:
    write(tmp_path, "lib.glsl", "#ifndef LIB\n#define LIB\n#define QUALITY 3\nfloat lib;\n#endif\n")
    text = (
        '#version 330\n#include "lib.glsl"\n#if QUALITY > 2\n#include "hq.glsl"\n#endif\n'
        '#if QUALITY > 5\n#include "missing.glsl"\n#endif\n'
    )
    write(tmp_path, "hq.glsl", "float hq;\n")
    pre = preprocess(source(text), project_root=tmp_path)
    assert "float lib;" in pre.text and "float hq;" in pre.text


def test_deep_include_chain_gives_a_message(tmp_path: Path) -> None:
    depth = 10_000
    for i in range(depth):
        write(tmp_path, f"f{i}.glsl", f'#include "f{i + 1}.glsl"\n' if i + 1 < depth else "x;\n")
    with pytest.raises(GLSLError, match="nests deeper than 64 files") as err:
        preprocess(source('#version 330\n#include "f0.glsl"\n'), project_root=tmp_path)
    assert "f0.glsl -> f1.glsl" in str(err.value) and " ... " in str(err.value)
    assert err.value.place and err.value.place.endswith(".glsl:1")


def test_preprocess_has_no_python_recursion_on_long_chains(tmp_path: Path) -> None:
    # 60 nested files stay under the limit and expand in order.
    for i in range(60):
        write(tmp_path, f"g{i}.glsl", f'float g{i};\n#include "g{i + 1}.glsl"\n')
    write(tmp_path, "g60.glsl", "float end;\n")
    pre = preprocess(source('#version 330\n#include "g0.glsl"\n'), project_root=tmp_path)
    names = re.findall(r"float (\w+);", pre.text)
    assert names == [f"g{i}" for i in range(60)] + ["end"]


# --------------------------------------------------------------------------------------
# injection point


def test_banner_before_version() -> None:
    text = "/* A banner\n   over lines */\n// and a line\n#version 330 core\nvoid main() {}\n"
    pre = preprocess(source(text), stage="fragment", defines={"Q": 1})
    lines = pre.text.splitlines()
    assert lines[3] == "#version 330 core"
    assert lines[4:6] == ["#define FRAGMENT_SHADER", "#define Q 1"]


def test_conditional_extension_block() -> None:
    text = (
        "#version 330 core\n#ifdef GL_ARB_shading_language_420pack\n"
        "#extension GL_ARB_shading_language_420pack : enable\n#endif\n"
        "#extension GL_ARB_separate_shader_objects : enable /* a comment\n  over lines */\n"
        "void main() {}\n"
    )
    lines = preprocess(source(text), stage="vertex").text.splitlines()
    assert lines[6] == "#define VERTEX_SHADER"
    # A header block that tests an injected macro keeps the injection above it.
    staged = "#version 330\n#ifdef FRAGMENT_SHADER\n#extension GL_X : enable\n#endif\nint a;\n"
    assert preprocess(source(staged), stage="fragment").text.splitlines()[1] == (
        "#define FRAGMENT_SHADER"
    )


def test_legacy_injection_after_conditional_extension() -> None:
    fs = (
        "#version 120\n#ifdef GL_ARB_shader_texture_lod\n"
        "#extension GL_ARB_shader_texture_lod : enable\n#endif\n"
        "void main() { gl_FragColor = vec4(1.0); }\n"
    )
    out = convert_program({"fragment": fs})["fragment"]
    lines = out.text.split("\n")
    at = lines.index("layout(location = 0) out vec4 sw_FragColor;")
    assert lines.index("#endif") < at
    assert out.origin[: lines.index("#endif") + 1] == [0, 1, 2, 3]


# --------------------------------------------------------------------------------------
# stages and scans of active code


def test_stages_in_reads_active_conditions_only() -> None:
    text = (
        "// #ifdef GEOMETRY_SHADER\n/* #ifdef GEOMETRY_SHADER */\n"
        "#if 0\n#ifdef GEOMETRY_SHADER\n#endif\n#endif\n"
        "#ifdef VERTEX_SHADER\nvoid main() {}\n#elif defined(FRAGMENT_SHADER) || defined(X)\n"
        "void main() {}\n#endif\n#ifndef GEOMETRY_SHADER\n#endif\n"
    )
    assert stages_in(text) == {"vertex", "fragment"}
    assert stages_in("#if defined(VERTEX_SHADER) && Q\n#endif\n", defines={"Q": 1}) == {"vertex"}
    assert stages_in("#if defined(VERTEX_SHADER) && Q\n#endif\n") == set()


def test_scans_skip_inactive_code() -> None:
    text = (
        "#version 330\nuniform float a;\n#if 0\nuniform float b;\n#else\nuniform float c;\n"
        "#endif\n#ifdef OFF\nuniform vec3 d; out vec4 e;\n#endif\nout vec2 f;\n"
    )
    assert set(declared_uniforms(text)) == {"a", "c"}
    assert geometry_output_components(text) == 4 + 2
    code = active_code(text)
    assert len(code) == len(text) and code.count("\n") == text.count("\n")
    assert "b;" not in code and "#else" not in code and "uniform float c;" in code


# --------------------------------------------------------------------------------------
# legacy conversion of active code


def test_legacy_keeps_version_guards_and_uint() -> None:
    fs = (
        "#version 120\n#if __VERSION__ >= 130\nuint bits = 1u;\n#define SHIFTED(x) (x << 1u)\n"
        "#else\nint bits = 1;\n#endif\nvoid main() { gl_FragColor = vec4(float(bits)); }\n"
    )
    out = convert_program({"fragment": fs})["fragment"]
    assert "#if 120 >= 130" in out.text
    assert "uint bits = 1u;" in out.text  # kept as written (inactive, and not renamed)
    assert "sw_uint" not in out.text and out.renamed == {}
    code = active_code(out.text)
    assert "int bits = 1;" in code and "uint bits" not in code


def test_legacy_ignores_inactive_compatibility_builtins() -> None:
    vs = (
        "#version 120\n#if 0\nvec4 l = gl_LightSource[0].position;\n#endif\n"
        "/* gl_LightSource */\nvoid main() { gl_Position = ftransform(); }\n"
    )
    out = convert_program({"vertex": vs})["vertex"]
    assert "gl_LightSource[0]" in out.text  # left alone where the driver skips it
    assert not is_legacy("#version 330 core\n#if 0\nvarying vec2 uv;\n#endif\nvoid main() {}\n")
    with pytest.raises(GLSLError, match="gl_LightSource") as err:
        convert_program({"vertex": vs.replace("#if 0", "#if 1")}, source_name={"vertex": "l.vert"})
    assert err.value.place == "l.vert:3"


def test_legacy_renames_only_declared_reserved_words() -> None:
    fs = (
        "#version 120\nuniform sampler2D texture;\nfloat a, sample = 1.0;\n"
        "void main() { gl_FragColor = texture2D(texture, vec2(sample)); }\n"
    )
    out = convert_program({"fragment": fs})["fragment"]
    assert out.renamed == {"texture": "sw_texture", "sample": "sw_sample"}
    assert "texture(sw_texture, vec2(sw_sample))" in out.text


def test_emit_count_skips_inactive_code() -> None:
    gs = (
        "#if 0\nvoid main() { EmitVertex(); EmitVertex(); }\n"
        "#else\nvoid main() { EmitVertex(); }\n#endif\n"
    )
    assert count_emits(gs) == (1, False)


def test_legacy_conversion_is_linear() -> None:
    n = 10_000
    helpers = "".join(
        f"void f{i}(vec4 p) {{ gl_Position = gl_PositionIn[0] + p; EmitVertex(); }}\n"
        for i in range(n)
    )
    calls = " ".join(f"f{i}(vec4({i}.0));" for i in range(0, n, 100))
    gs = (
        "#version 120\n#extension GL_EXT_geometry_shader4 : enable\n"
        + helpers
        + f"void main() {{ {calls} EndPrimitive(); }}\n"
    )
    assert count_emits(gs) == (n // 100, False)
    out = convert_program({"geometry": gs})["geometry"]
    assert f"max_vertices = {n // 100}" in out.text
    assert out.text.count("gl_in[0].gl_Position") == n


def test_emit_count_work_grows_linearly(monkeypatch: pytest.MonkeyPatch) -> None:
    """Count the regex matches the emit counter asks for: 10x the source, ~10x the work."""
    calls = 0
    real = legacy._CODE_TOKEN

    class Counting:
        def finditer(self, text: str):  # noqa: ANN202 - a thin wrapper
            nonlocal calls
            for m in real.finditer(text):
                calls += 1
                yield m

    monkeypatch.setattr(legacy, "_CODE_TOKEN", Counting())

    def work(n: int) -> int:
        nonlocal calls
        calls = 0
        body = "".join(f"void f{i}() {{ EmitVertex(); f{i - 1}(); }}\n" for i in range(1, n))
        count_emits("void f0() { EmitVertex(); }\n" + body + f"void main() {{ f{n - 1}(); }}\n")
        return calls

    small, large = work(200), work(2000)
    assert large < 15 * small


# --------------------------------------------------------------------------------------
# all the way through the driver


def test_driver_text_has_no_include_in_any_form(tmp_path: Path) -> None:
    write(
        tmp_path,
        "lib.glsl",
        '// uses #include "other.glsl" in a comment\nfloat lib() { return 1.0; }\n',
    )
    fs = write(
        tmp_path,
        "m.frag",
        "#version 330 core\n"
        '// #include "x"\n/* #include "x" */\n#include "lib.glsl";\n'
        '#if 0\n#include "missing.glsl"\n#endif\n'
        "out vec4 color;\nvoid main() { color = vec4(lib()); }\n",
    )
    request = request_from(vertex=VS, fragment=str(fs), project_root=tmp_path)
    stages = prepare_stages(request)
    for stage in stages.values():
        assert not MODERNGL_INCLUDE.search(stage.text), stage.text


@pytest.mark.parametrize(
    "comment",
    ['// #include "x"', '/* #include "x" */', "/* a\n #include <shaderworks/x.glsl>\n */"],
)
def test_comment_includes_compile(gl, comment: str) -> None:
    fs = FS.replace("out vec4 color;", f"{comment}\nout vec4 color;")
    compiled = sw.check(vertex=VS, fragment=fs)  # moderngl raised KeyError here before
    text = compiled.stages["fragment"].text
    assert not MODERNGL_INCLUDE.search(text) and "_include" in text


def test_include_with_semicolon_renders(gl, tmp_path: Path) -> None:
    write(tmp_path, "colour.glsl", "vec4 colour() { return vec4(0.25, 0.5, 0.75, 1.0); }\n")
    fs = write(
        tmp_path,
        "m.frag",
        '#version 330 core\n#include "colour.glsl";\n#if 0\n#include "missing.glsl"\n#endif\n'
        "out vec4 color;\nvoid main() { color = colour(); }\n",
    )
    image = sw.render(fragment=str(fs), size=(4, 4))
    np.testing.assert_allclose(image[2, 2], [0.25, 0.5, 0.75, 1.0], atol=1 / 255)


def test_legacy_guards_and_banner_render(gl) -> None:
    fs = (
        "/* banner before the version */\n#version 120\n"
        "#ifdef GL_ARB_shader_texture_lod\n#extension GL_ARB_shader_texture_lod : enable\n#endif\n"
        "#if __VERSION__ >= 130\nuint pick = 1u;\n#else\nfloat pick = 0.5;\n#endif\n"
        "#if 0\nvec4 l = gl_LightSource[0].diffuse;\n#endif\n"
        "void main() { gl_FragColor = vec4(pick, 0.0, 0.0, 1.0); }\n"
    )
    image = sw.render(fragment=fs, size=(4, 4))
    np.testing.assert_allclose(image[1, 1], [0.5, 0.0, 0.0, 1.0], atol=1 / 255)


def test_multistage_file_with_banner_renders(gl) -> None:
    shader = (
        "// a banner\n#version 330 core\n#ifdef VERTEX_SHADER\nin vec3 in_position;\n"
        "void main() { gl_Position = vec4(in_position.xy * 2.0, 0.0, 1.0); }\n#endif\n"
        "// #ifdef GEOMETRY_SHADER\n#ifdef FRAGMENT_SHADER\nout vec4 color;\n"
        "void main() { color = vec4(0.0, 1.0, 0.0, 1.0); }\n#endif\n"
    )
    assert stages_in(shader) == {"vertex", "fragment"}
    image = sw.render(shader=shader, size=(4, 4))
    np.testing.assert_allclose(image[2, 2], [0.0, 1.0, 0.0, 1.0], atol=1 / 255)
