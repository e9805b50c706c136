"""SSAO method 2 (lecture slide 55) and its slide-56 variants, against ray-traced truth.

The method's passes run on the knot scene of benchmarks/ao_scenes at a small size; the
reference is shaderworks.reference.ambient_occlusion of the same view and R. The exact
spherical-cap formula (ssao_method2_cap.glsl) is checked by a tiny fragment render against
a NumPy quadrature of the directions that hit a disk.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

import shaderworks as sw
from shaderworks.errors import InputError

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

import ao_common  # noqa: E402
import ssao_experiment as exp  # noqa: E402

SIZE = (128, 72)
SCENE = "knot"


@pytest.fixture(scope="module")
def reference() -> np.ndarray:
    from shaderworks.reference import ambient_occlusion

    view = ao_common.load_scene(SCENE, SIZE).view
    return ambient_occlusion(view, ao_common.SCENES[SCENE], rays=128).accessibility


def _variant(variant: exp.Variant, samples: int = 16) -> np.ndarray:
    return exp.run_variant(variant, SCENE, SIZE, samples, ao_common.SCENES[SCENE])


def test_method2_close_to_the_reference(gl, reference: np.ndarray) -> None:
    plain = _variant(exp.BY_NAME["method 2"])
    mae, bias = exp.errors(plain, reference)
    # a broken method (no occlusion at all: A = 1 everywhere) is this far off
    open_mae, _ = exp.errors(np.ones_like(plain), reference)
    assert open_mae > 0.05
    # measured: 0.056 against 0.076 (it sees no hidden surface, so it is too light)
    assert mae < 0.07 and mae < 0.85 * open_mae, (mae, open_mae)
    assert 0.0 < bias < 0.08
    # the combination of the slide-56 answers is far closer (measured 0.025)
    combined, _ = exp.errors(_variant(exp.BY_NAME["combined"]), reference)
    assert combined < 0.04 and combined < 0.6 * mae, (combined, mae)
    # darker where the reference is darker: a positive correlation over covered pixels
    keep = np.isfinite(reference)
    assert np.corrcoef(plain[keep], reference[keep])[0, 1] > 0.5


def test_every_variant_compiles_and_changes_the_picture(gl) -> None:
    base = _variant(exp.BY_NAME["method 2"], samples=8)
    assert np.isfinite(base).all() and base.min() >= 0.0 and base.max() <= 1.0
    for variant in exp.VARIANTS:
        if variant.name == "method 2":
            continue
        image = _variant(variant, samples=8)
        assert np.isfinite(image).all(), variant.name
        change = np.abs(image - base)
        # the product differs from the sum only where the occlusion is large: least change
        assert change.max() > 0.01 and change.mean() > 1e-4, (variant.name, change.max())


CAP_SHADER = """
#version 330 core
#include <shaderworks/effects/ssao_method2_cap.glsl>
out vec4 color;
void main() {
    // disk i: centre at distance 1 from the receiver, at angle beta_i from its normal (z),
    // radius r_i, facing the receiver: it covers the cone of half-angle atan(r_i)
    float i = floor(gl_FragCoord.x);
    float beta = 0.15 + 0.24 * i;
    float r = 0.2 + 0.06 * i;
    vec3 c = vec3(sin(beta), 0.0, cos(beta));
    float sinAlphaSq = r * r / (r * r + dot(c, c));
    color = vec4(ssaoMethod2Cap(c.z / length(c), sinAlphaSq), 0.0, 0.0, 1.0);
}
"""


def _disk_projected_area(beta: float, r: float, steps: int = 600) -> float:
    """(1/pi) * integral of max(n.w, 0) over the directions w whose ray from the origin hits
    the disk of radius r centred at c = (sin beta, 0, cos beta), facing the origin."""
    c = np.array([np.sin(beta), 0.0, np.cos(beta)])
    # a fine grid of directions about c, wider than the disk's cone, each tested for a hit
    u = np.cross(c, [0.0, 1.0, 0.0])
    u /= np.linalg.norm(u)
    v = np.cross(c, u)
    reach = 1.3 * np.arctan(r)
    theta = (np.arange(steps) + 0.5) / steps * reach
    phi = (np.arange(2 * steps) + 0.5) / (2 * steps) * 2 * np.pi
    t, p = np.meshgrid(theta, phi, indexing="ij")
    w = (
        np.cos(t)[..., None] * c
        + (np.sin(t) * np.cos(p))[..., None] * u
        + (np.sin(t) * np.sin(p))[..., None] * v
    )
    # the ray s * w meets the disk's plane (normal c, through c) at s = 1 / (w . c)
    s = 1.0 / (w @ c)
    hit = np.linalg.norm(s[..., None] * w - c, axis=-1) <= r
    solid = np.sin(t) * (reach / steps) * (2 * np.pi / (2 * steps))
    return float((hit * np.maximum(w[..., 2], 0.0) * solid).sum() / np.pi)


def test_cap_area_matches_numpy_for_disks(gl) -> None:
    count = 8  # betas 0.15 .. 1.83: above, across and mostly below the horizon
    image = sw.render(fragment=CAP_SHADER, size=(count, 1))
    got = image[0, :, 0]
    want = np.array([_disk_projected_area(0.15 + 0.24 * i, 0.2 + 0.06 * i) for i in range(count)])
    assert want[0] > 0.03 and want[-1] < want[3]  # the cases are not all trivial
    np.testing.assert_allclose(got, want, atol=2e-3)


def test_radius_must_be_positive() -> None:
    for bad in (0.0, -0.5, float("nan"), float("inf")):
        with pytest.raises(InputError, match="R"):
            exp.method2_runner(SCENE, SIZE, radius=bad)
    with pytest.raises(InputError, match="samples"):
        exp.method2_runner(SCENE, SIZE, radius=0.5, samples=0)


def test_experiment_script_refuses_bad_radius(capsys: pytest.CaptureFixture[str]) -> None:
    assert exp.main(["--radius-scale", "0", "--quick"]) == 2
    assert "positive" in capsys.readouterr().err
    assert exp.main(["--radius-scale", "-1", "--quick"]) == 2
