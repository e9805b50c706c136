"""Shared fixtures: the GL context with error checks, and golden-image comparison."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
GOLDEN = ROOT / "tests" / "golden"
FAILURES = ROOT / "tests" / "_failures"


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption(
        "--regenerate-golden",
        action="store_true",
        help="rewrite the golden PNGs under tests/golden from the current renders",
    )


@pytest.fixture(autouse=True)
def no_gl_error_left():
    """Every test, GL or not, must leave no GL error behind (a pending one poisons the next)."""
    yield
    import threading

    from shaderworks.gl.session import session

    owner = session().owner
    if session().started and owner is not None and owner[0] == threading.get_ident():
        error = session().context.error
        assert error == "GL_NO_ERROR", f"the test left {error} pending"


@pytest.fixture
def gl():
    """The process's GL context; fails the test if a GL error is pending before or after."""
    from shaderworks.gl.context import get_context

    ctx = get_context()
    assert ctx.error == "GL_NO_ERROR", "a GL error was pending before the test"
    yield ctx
    assert ctx.error == "GL_NO_ERROR", "the test left a GL error pending"


@pytest.fixture(scope="session")
def software_renderer() -> str:
    """Golden images are made on llvmpipe; comparisons elsewhere would be meaningless."""
    from shaderworks.gl.context import capabilities

    renderer = capabilities().renderer
    if "llvmpipe" not in renderer.lower():
        pytest.skip(f"golden images are for Mesa llvmpipe, this is {renderer}")
    return renderer


@pytest.fixture
def golden(request: pytest.FixtureRequest, software_renderer: str):
    """compare(name, rgba) checks an 8-bit render against tests/golden/<name>.png."""
    from PIL import Image

    from shaderworks.image import to_uint8

    regenerate = request.config.getoption("--regenerate-golden")

    def compare(name: str, rgba: np.ndarray, *, atol: int = 2, max_fraction: float = 0.002) -> None:
        actual = to_uint8(rgba)
        path = GOLDEN / f"{name}.png"
        if regenerate or not path.exists():
            if not regenerate and os.environ.get("CI"):
                pytest.fail(
                    f"golden image {path} is missing; run make test PYTEST_ARGS=--regenerate-golden"
                )
            path.parent.mkdir(parents=True, exist_ok=True)
            Image.fromarray(actual, "RGBA").save(path)
            return
        expected = np.asarray(Image.open(path).convert("RGBA"))
        assert expected.shape == actual.shape, (
            f"{name}: size {actual.shape} != golden {expected.shape}"
        )
        diff = np.abs(actual.astype(int) - expected.astype(int)).max(axis=2)
        bad = diff > atol
        if bad.mean() > max_fraction:
            FAILURES.mkdir(parents=True, exist_ok=True)
            Image.fromarray(actual, "RGBA").save(FAILURES / f"{name}.actual.png")
            amplified = np.clip(diff * 16, 0, 255).astype(np.uint8)
            Image.fromarray(amplified, "L").save(FAILURES / f"{name}.diff.png")
            pytest.fail(
                f"{name}: {bad.mean():.2%} of pixels differ by more than {atol}/255 "
                f"(max {diff.max()}); see {FAILURES}/{name}.diff.png"
            )

    return compare
