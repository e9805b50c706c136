"""benchmarks/compat_corpus.py: its reference render and its classifier, on shaders written here.

The corpora themselves (The Book of Shaders, lygia, glslViewer, Shadertoy sets) are not in the
repository; these tests run the script's machinery on a tiny collection made in tmp_path.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

import compat_corpus as cc  # noqa: E402

GRADIENT = """\
#ifdef GL_ES
precision mediump float;
#endif
uniform vec2 u_resolution;
uniform float u_time;
void main() {
    vec2 st = gl_FragCoord.xy / u_resolution;
    gl_FragColor = vec4(st, fract(u_time * 0.25), 1.0);
}
"""

NEEDS_TEXTURE = """\
uniform sampler2D u_tex0;
uniform vec2 u_resolution;
void main() { gl_FragColor = texture2D(u_tex0, gl_FragCoord.xy / u_resolution); }
"""

BROKEN = "void main() { gl_FragColor = vec4(1.0) +; }\n"

INCLUDE_ONLY = "float twice(float x) { return 2.0 * x; }\n"

SHADERTOY = """\
void mainImage(out vec4 fragColor, in vec2 fragCoord) {
    fragColor = vec4(fragCoord / iResolution.xy, iTime * 0.5, 0.25);
}
"""


def expected_gradient(size: tuple[int, int], blue: float) -> np.ndarray:
    """The gradient shader in NumPy: pixel centres over the size, row 0 on top."""
    width, height = size
    x = (np.arange(width) + 0.5) / width
    y = (np.arange(height) + 0.5) / height
    image = np.zeros((height, width, 4), np.float32)
    image[..., 0] = x[None, :]
    image[..., 1] = y[::-1, None]
    image[..., 2] = blue
    image[..., 3] = 1.0
    return image


@pytest.fixture(scope="module")
def collection(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("corpus")
    (root / "gradient.frag").write_text(GRADIENT)
    (root / "needs_texture.frag").write_text(NEEDS_TEXTURE)
    (root / "broken.frag").write_text(BROKEN)
    (root / "lib").mkdir()
    (root / "lib" / "twice.glsl").write_text(INCLUDE_ONLY)
    (root / "uses_lib.frag").write_text(
        '#include "lib/twice.glsl"\nuniform vec2 u_resolution;\n'
        "void main() { gl_FragColor = vec4(twice(0.25), 0.0, 0.0, 1.0); }\n"
    )
    (root / "outside.frag").write_text('#include "../nowhere.glsl"\nvoid main() {}\n')
    (root / "image.glsl").write_text(SHADERTOY)
    return root


@pytest.fixture(scope="module")
def runner():
    made = cc.Runner(timeout=60.0, thumbs=None)
    yield made
    made.close()


def outcomes(collection: Path, runner: cc.Runner) -> dict[str, cc.Outcome]:
    return {job.name: runner.run(job) for job in cc.jobs_for("mine", collection, [])}


def test_reference_render_matches_numpy(collection: Path, runner: cc.Runner) -> None:
    """The reference itself must be right: its glslViewer gradient equals NumPy's."""
    job = next(j for j in cc.jobs_for("mine", collection, []) if j.name == "gradient.frag")
    reference, alpha = cc.build_reference(job, job.text)
    reference.uniforms = cc.convention_uniforms(cc.SIZE, {})
    # in the runner's reference process: no second GL context in this one
    got = runner.reference.call(cc.reference_render, reference, cc.SIZE, timeout=60)
    assert alpha
    assert got["unfed"] == [] and got["unset"] == []
    expected = expected_gradient(cc.SIZE, (cc.TIME * 0.25) % 1.0)
    np.testing.assert_allclose(got["image"], expected, atol=1e-5)


def test_shadertoy_reference_gets_main_and_uniforms(collection: Path, runner: cc.Runner) -> None:
    job = next(j for j in cc.jobs_for("mine", collection, []) if j.name == "image.glsl")
    assert job.shadertoy_main and "shadertoy" in job.conventions
    reference, alpha = cc.build_reference(job, job.text)
    reference.uniforms = cc.convention_uniforms(cc.SIZE, {})
    got = runner.reference.call(cc.reference_render, reference, cc.SIZE, timeout=60)
    assert not alpha  # Shadertoy shows no alpha: the reference writes 1
    expected = expected_gradient(cc.SIZE, cc.TIME * 0.5)
    np.testing.assert_allclose(got["image"][..., :3], expected[..., :3], atol=1e-5)
    np.testing.assert_allclose(got["image"][..., 3], 1.0)


def test_reference_feeds_texture_sizes_and_uniform_arrays(
    tmp_path: Path, runner: cc.Runner
) -> None:
    """u_tex0Resolution from the image (whole numbers), Shadertoy's arrays, image upright."""
    from PIL import Image

    pixels = np.zeros((3, 5, 4), np.uint8)  # 5 wide, 3 high; top row red, the rest blue
    pixels[..., 3] = 255
    pixels[0, :, 0] = 255
    pixels[1:, :, 2] = 255
    Image.fromarray(pixels, "RGBA").save(tmp_path / "img.png")
    viewer = (
        "uniform sampler2D u_tex0; uniform vec2 u_tex0Resolution;\n"
        "void main() { gl_FragColor = vec4(u_tex0Resolution / 100.0,"
        # texel centres: the top row is up (flipped on load, as glslViewer does)
        " texture2D(u_tex0, vec2(0.5, 2.5 / 3.0)).r, texture2D(u_tex0, vec2(0.5, 0.5 / 3.0)).b);"
        " }\n"
    )
    toy = (
        "void mainImage(out vec4 c, in vec2 p) {\n"
        "    c = vec4(iChannelResolution[0].xy / 100.0, iChannelTime[1], 0.0);\n}\n"
    )
    got = []
    for name, text in (("viewer.frag", viewer), ("toy.glsl", toy)):
        (tmp_path / name).write_text(text)
        job = next(j for j in cc.jobs_for("mine", tmp_path, []) if j.name == name)
        job.inputs.images.append(tmp_path / "img.png")
        reference, _ = cc.build_reference(job, job.text)
        reference.uniforms = cc.convention_uniforms(cc.SIZE, {n: (5, 3) for n in reference.images})
        got.append(runner.reference.call(cc.reference_render, reference, cc.SIZE, timeout=60))
    np.testing.assert_allclose(got[0]["image"][10, 10], [0.05, 0.03, 1.0, 1.0], atol=1e-6)
    np.testing.assert_allclose(got[1]["image"][10, 10, :3], [0.05, 0.03, cc.TIME], atol=1e-6)


def test_classifier(collection: Path, runner: cc.Runner) -> None:
    got = outcomes(collection, runner)
    assert got["gradient.frag"].status == "pass", got["gradient.frag"]
    assert got["uses_lib.frag"].status == "pass", got["uses_lib.frag"]
    assert got["needs_texture.frag"].status == "own_fault"
    assert "u_tex0" in got["needs_texture.frag"].detail
    assert got["broken.frag"].status == "own_fault"  # the reference fails the same way
    assert got["lib/twice.glsl"].status == "own_fault"
    assert "no main" in got["lib/twice.glsl"].cause
    assert got["outside.frag"].status == "own_fault"
    assert "include" in got["outside.frag"].cause
    summary = cc.summarise(got.values())
    assert summary["own_fault"] == 4
    assert summary["counted"] == summary["pass"] + summary["mismatch"] + summary["tool_failure"]


@pytest.mark.parametrize(
    ("extra", "status"),
    [
        (["--set", "no_such_uniform=1"], "tool_failure"),  # fails where the reference works
        (["--time", "3"], "mismatch"),  # renders another moment (the last --time wins)
    ],
)
def test_tool_failure_and_mismatch(
    collection: Path,
    runner: cc.Runner,
    monkeypatch: pytest.MonkeyPatch,
    extra: list[str],
    status: str,
) -> None:
    job = next(j for j in cc.jobs_for("mine", collection, []) if j.name == "gradient.frag")
    plain = runner.tool_argv
    monkeypatch.setattr(runner, "tool_argv", lambda job: [*plain(job), *extra])
    outcome = runner.run(job)
    assert outcome.status == status, outcome
    if status == "tool_failure":
        assert "no_such_uniform" not in outcome.cause  # names are normalised out of causes
        assert "no_such_uniform" in outcome.detail
    else:
        assert outcome.max_diff is not None and outcome.max_diff > cc.TOLERANCE


def test_normalise_groups_the_same_error() -> None:
    a = cc.normalise("error: /tmp/a/x.frag:12:3: 'foo' : undeclared identifier\nmore")
    b = cc.normalise("error: /home/b/y.frag:7:9: 'bar' : undeclared identifier")
    assert a == b
    assert "undeclared identifier" in a


def test_compare_ignores_alpha_for_shadertoy() -> None:
    ours = np.zeros((2, 2, 4), np.float32)
    ref = ours.copy()
    ref[..., 3] = 1.0
    assert cc.compare(ours, ref, alpha=False)[0] == 0.0
    assert cc.compare(ours, ref, alpha=True)[0] == 1.0
