"""SSAO method 1 (slide 54), the tutorial baseline and the horizon method against ray-traced AO.

Each method's passes (benchmarks/ao_scenes/methods) run on the corner scene of
benchmarks/ao_scenes at a small size; the reference is shaderworks.reference's
accessibility of the same view and R. The bounds are loose (the benchmark
benchmarks/ao_quality.py has the real numbers) but below what "no occlusion at all" scores
and what the horizon method scores without its range limit, so a broken pass fails.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

from shaderworks.errors import InputError

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

import ao_common  # noqa: E402
import ao_quality  # noqa: E402

SIZE = (128, 72)
SCENE = "corner"
METHODS = ao_common.SCENE_DIR / "methods"
# measured 0.060, 0.082, 0.028 at this size (128 rays); "all open" scores 0.10
BOUNDS = {"method1": 0.075, "tutorial": 0.095, "horizon": 0.035}


@pytest.fixture(scope="module")
def reference() -> np.ndarray:
    from shaderworks.reference import ambient_occlusion

    view = ao_common.load_scene(SCENE, SIZE).view
    return ambient_occlusion(view, ao_common.SCENES[SCENE], rays=128).accessibility


def _run(method: str, **defines: object) -> tuple[object, np.ndarray]:
    runner = ao_common.with_scene(METHODS / method, SCENE, SIZE, defines=defines or None)
    runner.run_frame(0)
    return runner, ao_common.read_ao(runner, "ao_blur.ao")


def _mae(runner: object, ao: np.ndarray, ref: np.ndarray) -> float:
    mask = ao_common.covered(runner) & np.isfinite(ref)  # type: ignore[arg-type]
    assert mask.mean() > 0.5
    return float(np.abs(ao[mask] - ref[mask]).mean())


@pytest.mark.parametrize("method", sorted(BOUNDS))
def test_method_close_to_reference(method: str, reference: np.ndarray, gl) -> None:
    runner, ao = _run(method, SAMPLES=16 if method != "tutorial" else 64)
    assert np.isfinite(ao).all() and ao.min() >= 0.0 and ao.max() <= 1.0 + 1e-6
    # the G-buffer and the reference see the same pixels
    covered = ao_common.covered(runner)  # type: ignore[arg-type]
    assert (covered == np.isfinite(reference)).mean() > 0.995
    mae = _mae(runner, ao, reference)
    assert mae < BOUNDS[method]
    # no occlusion at all is worse than every bound: the pass has to find the occluders
    mask = covered & np.isfinite(reference)
    assert float(np.abs(1.0 - reference[mask]).mean()) > max(BOUNDS.values())


def test_horizon_range_limit_matters(reference: np.ndarray, gl) -> None:
    """Occluders beyond R counted (REACH = 50) darken the corner past the bound."""
    runner, ao = _run("horizon", SAMPLES=16, REACH=50.0)
    assert _mae(runner, ao, reference) > BOUNDS["horizon"]


def test_tutorial_blur_is_a_4x4_box(gl) -> None:
    """The baseline's blur averages the raw AO over offsets -2..1 in x and y."""
    runner, blurred = _run("tutorial", SAMPLES=16)
    raw = ao_common.read_ao(runner, "ao.ao")  # type: ignore[arg-type]
    assert raw.std() > 0.01  # the noise-rotated kernel leaves a pattern to blur
    # rows are top-down, GL's y goes up: offsets -2..1 in GL y are rows +2..-1 here
    expected = np.zeros_like(raw)
    h, w = raw.shape
    for dy in range(-2, 2):
        for dx in range(-2, 2):
            expected[2 : h - 2, 2 : w - 2] += raw[2 - dy : h - 2 - dy, 2 + dx : w - 2 + dx]
    expected /= 16.0
    inner = (slice(2, h - 2), slice(2, w - 2))
    assert np.abs(blurred[inner] - expected[inner]).max() < 1e-5


def test_covered_blur_ignores_the_background(gl) -> None:
    """The horizon method's blur averages covered texels only; the background stays 1."""
    runner, blurred = _run("horizon", SAMPLES=8)
    raw = ao_common.read_ao(runner, "ao.ao")  # type: ignore[arg-type]
    covered = ao_common.covered(runner).astype(np.float32)  # type: ignore[arg-type]
    h, w = raw.shape
    total = np.zeros_like(raw)
    weight = np.zeros_like(raw)
    for dy in range(-2, 2):
        for dx in range(-2, 2):
            rows = slice(2 - dy, h - 2 - dy)
            cols = slice(2 + dx, w - 2 + dx)
            total[2 : h - 2, 2 : w - 2] += (covered * raw)[rows, cols]
            weight[2 : h - 2, 2 : w - 2] += covered[rows, cols]
    inner = np.zeros_like(raw, dtype=bool)
    inner[2 : h - 2, 2 : w - 2] = True
    inside = inner & (covered > 0)
    assert np.abs(blurred[inside] - total[inside] / weight[inside]).max() < 1e-5
    assert np.all(blurred[covered == 0] == 1.0)


@pytest.mark.parametrize("radius", [0.0, -0.5, float("nan")])
def test_radius_must_be_positive(radius: float) -> None:
    with pytest.raises(InputError, match="Radius must be a positive"):
        ao_common.with_scene(METHODS / "horizon", SCENE, SIZE, uniforms={"Radius": radius})


def test_benchmark_refuses_a_bad_radius(capsys: pytest.CaptureFixture[str]) -> None:
    assert ao_quality.main(["--radius", "0", "--no-timing"]) == 2
    assert "--radius must be a positive" in capsys.readouterr().err


def test_horizon_integral_is_one_where_open(reference: np.ndarray, gl) -> None:
    """The closed-form arc integral gives 1 on open surfaces, however tilted to the view."""
    runner, _ = _run("horizon", SAMPLES=16)
    raw = ao_common.read_ao(runner, "ao.ao")  # type: ignore[arg-type]
    normal = np.asarray(runner.read("gbuffer.normal"))[..., :3]  # type: ignore[attr-defined]
    position = np.asarray(runner.read("gbuffer.position"))[..., :3]  # type: ignore[attr-defined]
    view = -position / np.maximum(np.linalg.norm(position, axis=-1, keepdims=True), 1e-9)
    facing = np.abs(np.einsum("ijk,ijk->ij", normal, view))
    open_ = np.isfinite(reference) & (np.nan_to_num(reference) > 0.999)
    assert open_.sum() > 500
    # the floor and walls meet the view at many angles; all of them read open
    assert facing[open_].min() < 0.5 < facing[open_].max()
    assert np.abs(raw[open_] - 1.0).mean() < 0.01
