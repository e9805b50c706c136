"""backend="auto": which backend it picks (and why), and that it returns that backend's numbers."""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Iterator
from typing import Any

import numpy as np
import pytest

from shaderworks.cli.main import main
from shaderworks.errors import GLUnavailableError
from shaderworks.gl import context as gl_context
from shaderworks.noise import api, cpu


@pytest.fixture(autouse=True)
def fresh_choice() -> Iterator[None]:
    """Each test decides anew (the choice is cached per process) and leaves no choice behind."""
    api.choose_backend.cache_clear()
    yield
    api.choose_backend.cache_clear()


def _no_context(monkeypatch: pytest.MonkeyPatch) -> None:
    def fail() -> None:
        raise GLUnavailableError("cannot create a headless OpenGL context (egl): no display")

    monkeypatch.setattr(gl_context, "capabilities", fail)


def test_llvmpipe_with_numba_picks_cpu() -> None:
    assert gl_context.capabilities().software  # this machine renders with llvmpipe
    backend, why = api.choose_backend()
    assert backend == "cpu"
    assert "llvmpipe" in why and "software renderer" in why


def test_no_context_picks_cpu(monkeypatch: pytest.MonkeyPatch) -> None:
    _no_context(monkeypatch)
    backend, why = api.choose_backend()
    assert backend == "cpu"
    assert "no OpenGL context" in why and "no display" in why


def test_without_numba(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(cpu, "available", lambda: False)
    # a software GL still beats the NumPy twins: it stays the pick while a context exists
    assert api.choose_backend()[0] == "gl"
    api.choose_backend.cache_clear()
    _no_context(monkeypatch)
    backend, why = api.choose_backend()
    assert backend == "numpy"
    assert "Numba is not installed" in why


def test_hardware_renderer_picks_gl(monkeypatch: pytest.MonkeyPatch) -> None:
    real = gl_context.capabilities()
    real.renderer, real.software = "NVIDIA H100/PCIe/SSE2", False
    monkeypatch.setattr(gl_context, "capabilities", lambda: real)
    assert api.choose_backend() == ("gl", "hardware OpenGL renderer (NVIDIA H100/PCIe/SSE2)")


def test_choice_is_cached(monkeypatch: pytest.MonkeyPatch) -> None:
    first = api.choose_backend()
    _no_context(monkeypatch)  # would change the answer if it were asked again
    monkeypatch.setattr(cpu, "available", lambda: False)
    assert api.choose_backend() == first


@pytest.mark.parametrize(
    ("kind", "shape", "options"),
    [
        ("perlin", (24, 40), {"seed": 3}),
        ("simplex", (6, 10, 12), {"seed": 5}),
        ("worley", (20, 16), {"k": 2, "metric": "manhattan"}),
        ("fbm", (16, 16), {"octaves": 3}),
    ],
)
def test_auto_grid_equals_the_chosen_backend(
    kind: str, shape: tuple[int, ...], options: dict[str, Any]
) -> None:
    chosen, _ = api.choose_backend()
    auto = api.grid(kind, shape, scale=3.5, offset=0.25, **options)  # the default is auto
    same = api.grid(kind, shape, scale=3.5, offset=0.25, backend=chosen, **options)
    np.testing.assert_array_equal(auto, same)
    assert auto.dtype == same.dtype and auto.shape == same.shape
    # and the chosen backend computes the noise the NumPy twin does
    twin = api.grid(kind, shape, scale=3.5, offset=0.25, backend="numpy", **options)
    np.testing.assert_allclose(auto, twin, atol=1e-4)


def test_auto_without_numba_or_gl_is_numpy(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(cpu, "available", lambda: False)
    _no_context(monkeypatch)
    auto = api.grid("perlin", (12, 20), scale=4.0, seed=7)
    np.testing.assert_array_equal(
        auto, api.grid("perlin", (12, 20), scale=4.0, seed=7, backend="numpy")
    )


def test_point_functions_take_auto() -> None:
    x, y = np.meshgrid(np.linspace(0, 5, 33), np.linspace(0, 3, 17))
    chosen, _ = api.choose_backend()
    np.testing.assert_array_equal(
        api.perlin(x, y, seed=2, backend="auto"), api.perlin(x, y, seed=2, backend=chosen)
    )


def test_unknown_backend_lists_auto() -> None:
    from shaderworks.errors import InputError

    with pytest.raises(InputError, match="unknown backend 'atuo'") as info:
        api.grid("perlin", (4, 4), backend="atuo")
    assert "auto" in str(info.value.hint)


def test_doctor_prints_the_choice(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["doctor"]) == 0
    out = capsys.readouterr().out
    assert "noise backend (auto): cpu (llvmpipe" in out


def test_cli_noise_defaults_to_auto(tmp_path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "n.npy"
    assert main(["noise", "perlin", "--size", "32x16", "--seed", "4", "-o", str(out)]) == 0
    chosen, _ = api.choose_backend()
    expected = api.grid("perlin", (16, 32), scale=(8.0, 4.0), seed=4, backend=chosen)
    np.testing.assert_array_equal(np.load(out), expected)


def test_a_process_without_gl_picks_cpu() -> None:
    # a real failure to create the context: moderngl is asked for a backend that does not exist
    env = {**os.environ, "SHADERWORKS_GL_BACKEND": "no-such-backend"}
    code = "from shaderworks.noise.api import choose_backend; print(*choose_backend(), sep='|')"
    run = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
    )
    backend, why = run.stdout.strip().split("|")
    assert backend == "cpu" and "no OpenGL context" in why


def test_report_uses_the_chosen_backend(tmp_path) -> None:
    from shaderworks.noise.report import write_noise_report

    index = write_noise_report(["perlin"], tmp_path, size=32, progress=False)
    page = index.read_text(encoding="utf-8")
    assert "grids on the cpu backend" in page and "Grids use the compiled CPU backend" in page
    assert "CPU vs NumPy: max difference" in page
    assert '<span class="fail">' not in page
