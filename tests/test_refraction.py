"""Refraction (issue 12, slides 59-67): the examples' GL passes against ray-traced truth.

The glass pass writes its exit direction and Fresnel term as extra MRT outputs; these are
compared with ``shaderworks.reference.refraction`` of the same view (the benchmark's
helpers, ``benchmarks/refraction_quality.py``, small sizes here).
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

import refraction_quality as rq  # noqa: E402
from shaderworks.errors import InputError, MeshError  # noqa: E402
from shaderworks.project.runner import ProjectRunner  # noqa: E402
from shaderworks.project.schema import load_project  # noqa: E402
from shaderworks.project.views import view_of  # noqa: E402
from shaderworks.reference import camera_rays  # noqa: E402

SIZE = (160, 120)
IOR = 1.5


def _cos_entry(runner: ProjectRunner, ref: Any) -> np.ndarray:
    """cos of the entry angle per pixel (NaN where the reference misses)."""
    view = view_of(runner)
    _, rays = camera_rays(view.camera, view.size)
    return -(rays * np.asarray(ref.entry_normal)).sum(-1)


@pytest.fixture(scope="module")
def sphere() -> dict[str, Any]:
    """The sphere case at 1 and 5 iterations, sharing one reference."""
    case = rq.CASES["sphere"]
    five, reference = rq.measure(case, 5, size=SIZE, ior=IOR)
    one, _ = rq.measure(case, 1, size=SIZE, ior=IOR, reference=reference)
    runner = rq.open_case(case, size=SIZE, ior=IOR)
    return {"five": five, "one": one, "ref": reference[0], "runner": runner}


def test_sphere_exit_direction_converges_with_the_search(gl, sphere) -> None:
    five, one, ref = sphere["five"], sphere["one"], sphere["ref"]
    assert five.pixels > 0.25 * SIZE[0] * SIZE[1]  # the sphere fills the view
    # Away from grazing entry (where the exit sits at the critical angle, so that any
    # error flips it into total internal reflection) the search is nearly exact.
    steady = np.asarray(_cos_entry(sphere["runner"], ref) > 0.25) & np.isfinite(five.angle)
    assert steady.sum() > 0.8 * five.pixels
    mean5, mean1 = float(five.angle[steady].mean()), float(one.angle[steady].mean())
    assert mean5 < 0.6, mean5
    assert mean1 > 3.0 * mean5, (mean1, mean5)
    assert five.p95 < 2.5, five.p95  # all pixels where the exact ray leaves
    # the bisection's own bound: the exit lies within half the last bracket, |B(0) - A(0)|
    # / 2^(n + 1), of the true one (the exact path inside a sphere: 2 r cos(theta_t))
    bound = rq.CASES["sphere"].search_length / 2**6
    path_error = np.abs(five.gl.path_length - np.asarray(ref.path_length))[steady]
    assert path_error.max() < bound + 2e-3, (path_error.max(), bound)
    assert np.abs(one.gl.path_length - np.asarray(ref.path_length))[steady].max() > 4 * bound
    # and the picture: the same colours as the reference's, up to the rim
    assert five.image_mae < 0.01, five.image_mae
    assert one.image_mae > 2.0 * five.image_mae


def test_the_naive_exit_is_far_off(gl, sphere) -> None:
    """Without the search (the exit read at the entry pixel, one bracket, no step) the error
    is large: the measurement can tell a broken search from a working one."""
    case = rq.CASES["sphere"]
    # B(0) at the entry: the exit normal is read at the entry's own pixel, as the naive
    # two-sided fixture (tests/fixtures/projects/refraction) does
    runner = rq.open_case(case, size=SIZE, ior=IOR, search_length=1e-4)
    gl_result = rq.render_gl(runner)
    exact = np.asarray(sphere["ref"].exit_direction)
    both = gl_result.covered & np.isfinite(exact).all(-1)
    angle = rq.angle_degrees(gl_result.exit_direction, exact)[both]
    assert angle.mean() > 10.0 * sphere["five"].mean


def test_total_internal_reflection_where_the_reference_has_it(gl) -> None:
    """A glass cube seen corner-on: most rays through its side faces meet TIR."""
    case = rq.CASES["cube"]
    measured, (ref, _) = rq.measure(case, 5, size=SIZE, ior=IOR)
    gl_tir = measured.gl.covered & (measured.gl.reflections > 0)
    ref_tir = np.asarray(ref.tir, bool) & measured.gl.covered
    assert ref_tir.sum() > 0.2 * measured.gl.covered.sum()
    overlap = (gl_tir & ref_tir).sum() / (gl_tir | ref_tir).sum()
    assert overlap > 0.9, overlap
    # those rays never leave (k = 0): the exit output says so
    assert not measured.gl.leaves[gl_tir].any()
    assert measured.gl.leaves[measured.gl.covered & ~gl_tir].all()
    # where the cube's rays do leave, its flat faces make the search exact
    assert measured.median < 0.05, measured.median


def _schlick(cos_i: np.ndarray, n1: float, n2: float) -> np.ndarray:
    r0 = ((n1 - n2) / (n1 + n2)) ** 2
    return r0 + (1 - r0) * (1 - np.clip(cos_i, 0, 1)) ** 5


def _exact(cos_i: np.ndarray, n1: float, n2: float) -> np.ndarray:
    ci = np.clip(cos_i, 0, 1)
    st2 = (n1 / n2) ** 2 * (1 - ci**2)
    ct = np.sqrt(np.clip(1 - st2, 0, 1))
    rs = (n1 * ci - n2 * ct) / (n1 * ci + n2 * ct)
    rp = (n2 * ci - n1 * ct) / (n2 * ci + n1 * ct)
    return np.where(st2 >= 1, 1.0, (rs**2 + rp**2) / 2)


@pytest.mark.parametrize("mode", ["exact", "schlick"])
def test_fresnel_term_against_numpy(gl, sphere, mode: str) -> None:
    ior = 1.7
    runner = rq.open_case(rq.CASES["sphere"], size=SIZE, ior=ior, fresnel=mode)
    gl_result = rq.render_gl(runner)
    cos_i = _cos_entry(runner, sphere["ref"])  # the same view and mesh as the sphere fixture
    covered = gl_result.covered & np.isfinite(cos_i)
    # leave out silhouette pixels, where a pixel centre may fall on either side of the rim
    inner = covered.copy()
    for axis in (0, 1):
        for shift in (1, -1):
            inner &= np.roll(covered, shift, axis)
    expected = (_exact if mode == "exact" else _schlick)(cos_i, 1.0, ior)
    error = np.abs(gl_result.fresnel - expected)[inner]
    assert inner.sum() > 5000
    assert error.max() < 1e-4, error.max()
    # the two formulas differ measurably at grazing angles, so the define matters
    other = (_schlick if mode == "exact" else _exact)(cos_i, 1.0, ior)
    assert np.abs(gl_result.fresnel - other)[inner].max() > 0.015


def test_internal_reflections_follow_the_reference(gl) -> None:
    """refraction-bounces: each cube's share of rays still inside after k reflections."""
    from shaderworks.reference import primary_hits

    project = load_project(rq.BOUNCES_EXAMPLE)
    runner = ProjectRunner(project)
    gl_result = rq.render_gl(runner)
    which = np.asarray(primary_hits(view_of(runner)).object)
    stuck = []
    for index, k in enumerate((0, 1, 4)):
        ref = rq.reference_of(runner, ior=IOR, bounces=k, follow=False)
        mine = (which == index) & gl_result.covered
        exact_stuck = ~np.isfinite(np.asarray(ref.exit_direction)).all(-1)
        gl_stuck = ~gl_result.leaves
        assert abs(gl_stuck[mine].mean() - exact_stuck[mine].mean()) < 0.05
        stuck.append(gl_stuck[mine].mean())
        if k > 0:  # reflections were followed where TIR stopped the k = 0 cube
            assert gl_result.reflections[mine].max() >= 1
    assert stuck[0] > 0.3 and stuck[1] < stuck[0] and stuck[2] < 0.05, stuck


def test_bad_input_is_refused(capsys) -> None:
    with pytest.raises(InputError, match="index of refraction"):
        rq.open_case(rq.CASES["sphere"], ior=0.0)
    with pytest.raises(InputError, match="index of refraction"):
        rq.check_ior(-1.5)
    assert rq.main(["--quick", "--ior", "0"]) == 2
    assert "index of refraction must be a finite number > 0, got 0.0" in capsys.readouterr().err
    # a mesh that is not closed has no inside: the reference refuses it, the script says why
    with pytest.raises(MeshError, match="not closed"):
        rq.measure(rq.case_named("plane"), 5, size=(32, 24))
    assert rq.main(["--quick", "--cases", "plane"]) == 2
    assert "'plane' (object 0) is not closed" in capsys.readouterr().err
    assert rq.main(["--quick", "--cases", "glass"]) == 2
    assert "no case or built-in mesh 'glass'" in capsys.readouterr().err
