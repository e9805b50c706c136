"""The built wheel stands on its own (issue 9): installed into a fresh virtual environment and
run from a folder outside the checkout, ``shaderworks demo`` and ``shaderworks gallery``
render the examples the wheel carries.

The wheel is built offline from a copy of ``pyproject.toml``, ``README.md`` and ``src/``
(nothing else of the checkout: the top-level ``examples/`` link stays behind). The fresh
venv has no system site-packages; it reaches the dependencies already installed here
through a ``.pth`` file naming this interpreter's site-packages. Python appends the folders a
``.pth`` file names without reading the ``.pth`` files inside them, so the editable install's
``__editable__.shaderworks-*.pth`` (which puts the checkout's ``src/`` on the path) is not
loaded; the test also asserts that ``shaderworks`` is imported from the new venv.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE_IDS = sorted(p.parent.name for p in (ROOT / "examples").glob("*/shaderworks.toml"))


def _env() -> dict[str, str]:
    """The environment without anything that could put the checkout on the import path."""
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
    env["PYTHONNOUSERSITE"] = "1"
    return env


def _run(args: list[str], cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        args, cwd=cwd, env=_env(), capture_output=True, text=True, timeout=300, check=False
    )


def _check(result: subprocess.CompletedProcess[str]) -> str:
    assert result.returncode == 0, f"{result.args} failed:\n{result.stdout}\n{result.stderr}"
    return result.stdout + result.stderr


@pytest.fixture(scope="module")
def built(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, str]:
    """The wheel built from a copy of the sources, and the build's log."""
    import setuptools

    major = int(setuptools.__version__.split(".")[0])
    if major < 77:
        pytest.fail(
            f"setuptools {setuptools.__version__} cannot build the SPDX licence field; "
            "install the dev extra (pip install -e '.[dev]', or make venv)"
        )
    tree = tmp_path_factory.mktemp("source")
    for name in ("pyproject.toml", "README.md"):
        shutil.copy2(ROOT / name, tree / name)
    shutil.copytree(
        ROOT / "src",
        tree / "src",
        ignore=shutil.ignore_patterns("__pycache__", "*.pyc", "*.egg-info"),
    )
    dist = tmp_path_factory.mktemp("dist")
    # --no-build-isolation: build offline with this venv's setuptools (the dev extra pins >= 77)
    log = _check(
        _run(
            [sys.executable, "-m", "pip", "wheel", str(tree), "--no-deps", "--no-build-isolation"]
            + ["--no-index", "-v", "-w", str(dist)],
            cwd=tree,
        )
    )
    wheels = list(dist.glob("shaderworks-*.whl"))
    assert len(wheels) == 1, wheels
    return wheels[0], log


@pytest.fixture(scope="module")
def venv(tmp_path_factory: pytest.TempPathFactory, built: tuple[Path, str]) -> Path:
    """A fresh venv holding the wheel (and only a path to the dependencies)."""
    wheel, _ = built
    home = tmp_path_factory.mktemp("venv") / "env"
    _check(_run([sys.executable, "-m", "venv", "--without-pip", str(home)], cwd=home.parent))
    python = home / "bin" / "python"
    query = "import sysconfig; print(sysconfig.get_path('purelib'))"
    site = Path(_check(_run([str(python), "-c", query], cwd=home)).strip())
    here = {sysconfig.get_path("purelib"), sysconfig.get_path("platlib")}
    (site / "shaderworks_test_deps.pth").write_text("\n".join(sorted(here)) + "\n")
    _check(
        _run(
            [sys.executable, "-m", "pip", "--python", str(python), "install", "--no-deps"]
            + ["--no-index", "-q", str(wheel)],
            cwd=home,
        )
    )
    return home


def test_wheel_metadata_has_spdx_licence_and_no_deprecation(built: tuple[Path, str]) -> None:
    wheel, log = built
    with zipfile.ZipFile(wheel) as archive:
        metadata = archive.read("shaderworks-0.1.0.dist-info/METADATA").decode()
        names = set(archive.namelist())
    assert "License-Expression: MIT" in metadata
    # The old `license = { text = ... }` table made setuptools warn on every build.
    licence_warnings = [
        line for line in log.splitlines() if re.search(r"licen[cs]e.*deprecat", line, re.I)
    ]
    assert not licence_warnings, licence_warnings
    # The examples travel as package data; the golden images (tests/) do not.
    for example in EXAMPLE_IDS:
        assert f"shaderworks/examples/{example}/shaderworks.toml" in names
    assert "shaderworks/examples/gloss/gloss.png" in names  # a texture an example reads
    assert not any(name.startswith("tests/") or "golden" in name for name in names)


def _assert_picture(path: Path) -> None:
    assert path.is_file() and path.stat().st_size > 0, path
    with Image.open(path) as image:
        pixels = np.asarray(image.convert("RGB"), dtype=np.float64)
    assert pixels.shape[0] > 0 and pixels.shape[1] > 0
    assert pixels.std() > 1.0, f"{path.name} is a flat image"


def test_installed_wheel_imports_from_its_venv(venv: Path, tmp_path: Path) -> None:
    code = (
        "import shaderworks, shaderworks.gallery as g; "
        "print(shaderworks.__file__); print(g.examples_root())"
    )
    out = _check(_run([str(venv / "bin" / "python"), "-c", code], cwd=tmp_path)).split()
    module, examples = (Path(p).resolve() for p in out[:2])
    assert module.is_relative_to(venv.resolve()), module
    assert examples.is_relative_to(venv.resolve()), examples
    assert not module.is_relative_to(ROOT)


def test_installed_demo_and_gallery_run_outside_the_checkout(venv: Path, tmp_path: Path) -> None:
    work = tmp_path / "elsewhere"  # cwd and outputs far from the checkout
    work.mkdir()
    command = str(venv / "bin" / "shaderworks")
    _check(_run([command, "demo", "-o", "demo"], cwd=work))
    _assert_picture(work / "demo" / "brick.png")
    _check(_run([command, "gallery", "-o", "gallery"], cwd=work))
    for folder in (work / "demo" / "gallery", work / "gallery"):
        page = (folder / "index.html").read_text(encoding="utf-8")
        assert sorted(p.stem for p in folder.glob("*.png")) == EXAMPLE_IDS
        for example in EXAMPLE_IDS:
            assert f'id="{example}"' in page
            _assert_picture(folder / f"{example}.png")
