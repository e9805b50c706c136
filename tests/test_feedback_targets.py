"""Feedback (ping-pong) targets: ``[targets.NAME] feedback = true`` keeps the previous frame.

Every render is read back as float32 and compared with the same recurrence run in NumPy
(values that are exact in float32, so the comparisons are exact).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from shaderworks.errors import ProjectError
from shaderworks.project.runner import ProjectRunner

W, H = 16, 8

ADD = """#version 330 core
in vec2 uv;
out vec4 color;
uniform sampler2D prev;
void main() {
    // each frame adds 1/8, and x/16 in green: exact in float32
    vec4 last = texelFetch(prev, ivec2(gl_FragCoord.xy), 0);
    color = last + vec4(0.125, floor(gl_FragCoord.x) / 16.0, 0.0, 0.0);
}
"""

SHOW = """#version 330 core
in vec2 uv;
out vec4 color;
uniform sampler2D src;
void main() { color = texelFetch(src, ivec2(gl_FragCoord.xy), 0) * 2.0; }
"""

TRAIL = """#version 330 core
in vec2 uv;
out vec4 color;
uniform sampler2D prev;
uniform int Frame;
void main() {
    // the trail fades by half each frame; a dot at x = Frame, row 2
    ivec2 p = ivec2(gl_FragCoord.xy);
    vec4 last = texelFetch(prev, p, 0) * 0.5;
    float dot = (p.x == Frame % 16 && p.y == 2) ? 1.0 : 0.0;
    color = vec4(max(last.r, dot), last.g + 0.25 * dot, 0.0, 1.0);
}
"""


def _project(tmp_path: Path, toml: str, shaders: dict[str, str]) -> Path:
    for name, text in shaders.items():
        (tmp_path / name).write_text(text)
    (tmp_path / "shaderworks.toml").write_text(toml)
    return tmp_path


ACCUMULATE = f"""
[project]
size = [{W}, {H}]
frames = 6
[targets.acc]
feedback = true
depth = false
[[passes]]
name = "acc"
fragment = "add.frag"
target = "acc"
inputs = {{ prev = "acc" }}
[[passes]]
fragment = "show.frag"
inputs = {{ src = "acc" }}
"""


def _expected_sum(frame: int) -> np.ndarray:
    out = np.zeros((H, W, 4), np.float32)
    x = np.arange(W, dtype=np.float32)[None, :]
    for _ in range(frame + 1):
        out[..., 0] += np.float32(0.125)
        out[..., 1] += x / np.float32(16)
    return out


def test_each_frame_reads_the_previous_one(tmp_path: Path, gl) -> None:
    folder = _project(tmp_path, ACCUMULATE, {"add.frag": ADD, "show.frag": SHOW})
    runner = ProjectRunner.open(folder)
    for frame in range(6):
        image = np.asarray(runner.render_frame(frame))
        # the screen pass comes after the writer: it reads this frame's content
        np.testing.assert_array_equal(image, _expected_sum(frame) * 2)
        np.testing.assert_array_equal(np.asarray(runner.read("acc")), _expected_sum(frame))


def test_frames_out_of_order_replay_from_the_start(tmp_path: Path, gl) -> None:
    folder = _project(tmp_path, ACCUMULATE, {"add.frag": ADD, "show.frag": SHOW})
    runner = ProjectRunner.open(folder)
    np.testing.assert_array_equal(np.asarray(runner.render_frame(4)), _expected_sum(4) * 2)
    np.testing.assert_array_equal(np.asarray(runner.render_frame(1)), _expected_sum(1) * 2)
    np.testing.assert_array_equal(np.asarray(runner.render_frame(1)), _expected_sum(1) * 2)


def test_moving_dot_leaves_a_trail(tmp_path: Path, gl) -> None:
    toml = f"""
[project]
size = [{W}, {H}]
[targets.trail]
feedback = true
[[passes]]
fragment = "trail.frag"
target = "trail"
inputs = {{ prev = "trail" }}
"""
    folder = _project(tmp_path, toml, {"trail.frag": TRAIL})
    runner = ProjectRunner.open(folder)
    frames = 11
    got = np.asarray(runner.render_frame(frames - 1))
    expected = np.zeros((H, W, 4), np.float32)
    row = H - 1 - 2  # read-back row 0 is the top; the dot is at gl_FragCoord.y = 2
    for frame in range(frames):
        last = expected * np.float32(0.5)
        dot = np.zeros((H, W), np.float32)
        dot[row, frame % 16] = 1.0
        expected = np.zeros_like(expected)
        expected[..., 0] = np.maximum(last[..., 0], dot)
        expected[..., 1] = last[..., 1] + np.float32(0.25) * dot
        expected[..., 3] = 1.0
    np.testing.assert_array_equal(got, expected)
    assert got[row, frames - 2, 0] == 0.5  # the dot one frame ago, faded once


def test_previous_suffix_and_passes_before_the_writer(tmp_path: Path, gl) -> None:
    """Before its first writer a feedback target holds the last frame; ``.previous`` reads it
    from any pass; after the writer a plain input reads this frame's content."""
    before = """#version 330 core
in vec2 uv;
layout(location = 0) out vec4 color;
uniform sampler2D acc;
void main() { color = texelFetch(acc, ivec2(gl_FragCoord.xy), 0); }
"""
    after = """#version 330 core
in vec2 uv;
out vec4 color;
uniform sampler2D now;
uniform sampler2D last;
uniform sampler2D seen;
void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    color = vec4(texelFetch(now, p, 0).r, texelFetch(last, p, 0).r, texelFetch(seen, p, 0).r, 1);
}
"""
    toml = f"""
[project]
size = [{W}, {H}]
[targets.early]
depth = false
[targets.acc]
feedback = true
[[passes]]
fragment = "before.frag"
target = "early"
inputs = {{ acc = "acc" }}
[[passes]]
fragment = "add.frag"
target = "acc"
inputs = {{ prev = "acc.color" }}
[[passes]]
fragment = "after.frag"
inputs = {{ now = "acc", last = "acc.color.previous", seen = "early" }}
"""
    folder = _project(tmp_path, toml, {"before.frag": before, "add.frag": ADD, "after.frag": after})
    runner = ProjectRunner.open(folder)
    for frame in range(3):
        image = np.asarray(runner.render_frame(frame))
        now = _expected_sum(frame)[..., 0]
        last = _expected_sum(frame - 1)[..., 0] if frame else np.zeros((H, W), np.float32)
        np.testing.assert_array_equal(image[..., 0], now)
        np.testing.assert_array_equal(image[..., 1], last)
        np.testing.assert_array_equal(image[..., 2], last)


def test_a_first_writer_that_keeps_continues_the_last_frame(tmp_path: Path, gl) -> None:
    """clear = false: the target starts each frame as the last frame (a copy), so additive
    blending accumulates; frame 0 starts from zeros."""
    splat = """#version 330 core
in vec2 uv;
out vec4 color;
void main() { color = vec4(0.25, 0.0, 0.0, 0.0); }
"""
    toml = f"""
[project]
size = [{W}, {H}]
[targets.acc]
feedback = true
depth = false
[[passes]]
fragment = "splat.frag"
target = "acc"
clear = false
blend = "additive"
"""
    folder = _project(tmp_path, toml, {"splat.frag": splat})
    runner = ProjectRunner.open(folder)
    image = np.asarray(runner.render_frame(3))
    np.testing.assert_array_equal(image[..., 0], np.full((H, W), 1.0, np.float32))


def test_first_frame_reads_the_clear_colour(tmp_path: Path, gl) -> None:
    toml = f"""
[project]
size = [{W}, {H}]
[targets.acc]
feedback = true
[[passes]]
fragment = "add.frag"
target = "acc"
clear = [0.5, 0.0, 0.0, 1.0]
inputs = {{ prev = "acc" }}
"""
    folder = _project(tmp_path, toml, {"add.frag": ADD})
    image = np.asarray(ProjectRunner.open(folder).render_frame(0))
    assert image[0, 0, 0] == 0.625 and image[0, 0, 3] == 1.0


def test_a_long_animation_keeps_two_textures(tmp_path: Path, gl) -> None:
    folder = _project(tmp_path, ACCUMULATE, {"add.frag": ADD, "show.frag": SHOW})
    runner = ProjectRunner.open(folder)
    runner.render_frame(0)
    pair = runner.feedback_target("acc")
    first = {pair.current.attachments[0].texture.glo, pair.previous.attachments[0].texture.glo}
    for frame in range(1, 120):
        runner.run_frame(frame)
        now = {pair.current.attachments[0].texture.glo, pair.previous.attachments[0].texture.glo}
        assert now == first
    assert runner.feedback_target("acc") is pair and len(runner._targets) == 1  # screen only
    assert runner.read("acc")[0, 0, 0] == pytest.approx(0.125 * 120)


@pytest.mark.parametrize(
    ("targets", "inputs", "message", "hint"),
    [
        ("[targets.t]\n", '{ prev = "t" }', "cannot read the target it renders into", "feedback"),
        ("[targets.t]\n", '{ prev = "t.previous" }', "keeps no previous frame", "feedback = "),
        (
            "[targets.t]\nfeedback = true\ncube = true\nsize = [8, 8]\n",
            '{ prev = "t" }',
            "feedback targets are 2D",
            "leave feedback out",
        ),
        (
            '[targets.t]\nfeedback = true\ncolors = { previous = "rgba8" }\n',
            "{}",
            "cannot be called 'previous'",
            "rename",
        ),
        (
            '[targets.t]\nfeedback = true\n[textures.n]\nfile = "n.png"\n',
            '{ prev = "n.previous" }',
            "a texture, which has no previous frame",
            'write just "n"',
        ),
    ],
)
def test_misuse_is_refused_with_a_hint(
    tmp_path: Path, targets: str, inputs: str, message: str, hint: str
) -> None:
    from PIL import Image

    Image.new("RGB", (2, 2)).save(tmp_path / "n.png")
    toml = f"""
[project]
size = [8, 8]
{targets}
[[passes]]
fragment = "add.frag"
target = "t"
inputs = {inputs}
"""
    folder = _project(tmp_path, toml, {"add.frag": ADD})
    from shaderworks.project.schema import load_project

    with pytest.raises(ProjectError) as info:
        load_project(folder)
    assert message in str(info.value)
    assert hint in (info.value.hint or "")
