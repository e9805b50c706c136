"""Layers point one way (issue 9): each package imports only what lies below it.

Every module under ``src/shaderworks`` is parsed with :mod:`ast` and every import is checked:
top-level, function-local and ``TYPE_CHECKING`` ones, relative ones (resolved against the
module's package) and ``importlib.import_module("...")`` calls with a literal name. The
layers, bottom up::

    errors, names, hooks, ...   leaf modules any layer may use
    glsl/  scene/  io/          no GL, no renderer, no project, no CLI
    reference/                  the ray-traced truth: no GL either (may use the three above)
    gl/                         the one layer that imports moderngl
    noise/  rng/                reach the GL layer directly, never the API
    api, explain, bake/, project/, preview, gallery, gui, cli/   the top

``import shaderworks`` (or ``from shaderworks import render``) counts as the API: the package
re-exports it.
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "shaderworks"

# Targets named by their first component below shaderworks; "" is the package itself.
_ABOVE_GL = {"api", "explain", "bake", "project", "cli", "preview", "gallery", "gui", ""}
_ABOVE_SCENE = _ABOVE_GL | {"gl", "noise", "rng", "reference"}
FORBIDDEN: dict[str, set[str]] = {
    "glsl": _ABOVE_SCENE,
    "scene": _ABOVE_SCENE,
    "io": _ABOVE_SCENE,
    "reference": _ABOVE_SCENE,  # its own layer, beside glsl/ and scene/, below gl/
    "gl": _ABOVE_GL | {"noise", "rng", "reference"},
    "noise": _ABOVE_GL,
    "rng": _ABOVE_GL,
}
GL_LAYER = "gl"
GL_BINDINGS = ("moderngl", "glcontext")  # only gl/ talks to OpenGL


def module_name(path: Path, root: Path = PACKAGE) -> str:
    parts = list(path.relative_to(root.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _is_module(name: str, root: Path) -> bool:
    """Whether ``name`` (``shaderworks.x.y``) is a module or package under ``root``."""
    relative = Path(*name.split(".")[1:]) if "." in name else Path()
    base = root / relative
    return base.with_suffix(".py").is_file() or (base / "__init__.py").is_file()


def imported_names(source: str, module: str, *, is_package: bool, root: Path = PACKAGE):
    """(line, absolute module name) of every import in ``source``."""
    package = module if is_package else module.rpartition(".")[0]
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield node.lineno, alias.name
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            for alias in node.names:
                # `from shaderworks import hooks` imports a module; `... import render` the API
                candidate = f"{target}.{alias.name}"
                if target.startswith("shaderworks") and _is_module(candidate, root):
                    yield node.lineno, candidate
                else:
                    yield node.lineno, target
        elif isinstance(node, ast.Call):
            func = node.func
            called = func.attr if isinstance(func, ast.Attribute) else getattr(func, "id", "")
            if called in ("import_module", "__import__") and node.args:
                first = node.args[0]
                if isinstance(first, ast.Constant) and isinstance(first.value, str):
                    yield node.lineno, first.value


def _layer(name: str) -> str | None:
    """The layer a ``shaderworks...`` module belongs to ("" for the package itself)."""
    if name == "shaderworks":
        return ""
    if name.startswith("shaderworks."):
        return name.split(".")[1]
    return None


def violations(root: Path = PACKAGE) -> list[str]:
    found = []
    for path in sorted(root.rglob("*.py")):
        module = module_name(path, root)
        layer = _layer(module)
        source = path.read_text(encoding="utf-8")
        names = imported_names(source, module, is_package=path.name == "__init__.py", root=root)
        where = path.relative_to(root.parent)
        for line, name in sorted(set(names)):  # ast.walk goes breadth first: sort by line
            if name.split(".")[0] in GL_BINDINGS and layer != GL_LAYER:
                found.append(f"{where}:{line}: {name} (only gl/ talks to OpenGL)")
            target = _layer(name)
            if target is None or target == layer:
                continue
            if target in FORBIDDEN.get(layer or "", set()):
                shown = "shaderworks (the API)" if target == "" else name
                found.append(f"{where}:{line}: {layer}/ imports {shown}")
    return found


def test_no_layer_imports_upwards() -> None:
    problems = violations()
    assert not problems, "imports against the layer order:\n" + "\n".join(problems)


def test_the_scan_sees_every_kind_of_import(tmp_path: Path) -> None:
    """The checker itself: a fake package with one violation of each kind is caught."""
    root = tmp_path / "shaderworks"
    for folder in ("scene", "noise", "gl", "glsl"):
        (root / folder).mkdir(parents=True)
        (root / folder / "__init__.py").write_text("")
    (root / "__init__.py").write_text("")
    (root / "hooks.py").write_text("")
    (root / "api.py").write_text("")
    (root / "scene" / "mesh.py").write_text(
        "from shaderworks import hooks\n"  # allowed: a leaf module
        "from . import camera\n"  # allowed: its own layer
        "def f():\n"
        "    from ..gl import draw\n"  # relative, function-local
        "    return draw\n"
    )
    (root / "scene" / "camera.py").write_text("")
    (root / "gl" / "draw.py").write_text("import moderngl\n")  # allowed here only
    (root / "noise" / "backend.py").write_text(
        "from typing import TYPE_CHECKING\n"
        "if TYPE_CHECKING:\n"
        "    from shaderworks.api import load_mesh\n"
        "import shaderworks as sw\n"
        "from shaderworks import api\n"
        "import importlib\n"
        "m = importlib.import_module('shaderworks.api')\n"
    )
    (root / "glsl" / "source.py").write_text("import moderngl\n")
    found = violations(root)
    assert found == [
        "shaderworks/glsl/source.py:1: moderngl (only gl/ talks to OpenGL)",
        "shaderworks/noise/backend.py:3: noise/ imports shaderworks.api",
        "shaderworks/noise/backend.py:4: noise/ imports shaderworks (the API)",
        "shaderworks/noise/backend.py:5: noise/ imports shaderworks.api",
        "shaderworks/noise/backend.py:7: noise/ imports shaderworks.api",
        "shaderworks/scene/mesh.py:4: scene/ imports shaderworks.gl.draw",
    ], found


def test_lower_layers_import_without_gl_or_the_api() -> None:
    """At run time too: importing the GL-free layers loads neither moderngl nor the API."""
    code = (
        "import sys\n"
        "import shaderworks.scene, shaderworks.scene.mesh, shaderworks.glsl.source\n"
        "import shaderworks.glsl.legacy, shaderworks.project.schema, shaderworks.io.writers\n"
        "import shaderworks.reference\n"
        "bad = [m for m in sys.modules if m.split('.')[0] == 'moderngl'\n"
        "       or m in ('shaderworks.api', 'shaderworks.preview')\n"
        "       or m.startswith('shaderworks.gl.')]\n"
        "print(bad)\n"
    )
    result = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=120, check=True
    )
    assert result.stdout.strip() == "[]", result.stdout + result.stderr


def test_mesh_preview_comes_from_the_hook_the_package_installs(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """Mesh._repr_png_ calls shaderworks.hooks.mesh_png, which the package sets on import."""
    import shaderworks
    from shaderworks import hooks
    from shaderworks.scene.mesh import load_mesh

    assert hooks.mesh_png is shaderworks._mesh_png
    mesh = load_mesh("cube")
    seen = []
    monkeypatch.setattr(hooks, "mesh_png", lambda m: seen.append(m) or b"\x89PNG fake")
    assert mesh._repr_png_() == b"\x89PNG fake"
    assert seen == [mesh]
    monkeypatch.setattr(hooks, "mesh_png", None)
    assert mesh._repr_png_() is None  # no hook: Jupyter falls back to the text repr
