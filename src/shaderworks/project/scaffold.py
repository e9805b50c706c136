"""``shaderworks new``: create a small, working, commented two-pass project.

The files are package data under ``shaderworks/templates/new_project/``: a
``shaderworks.toml`` and GLSL 330 core shaders. Pass 1 renders a lit sphere into the
float target ``scene``; pass 2 is a fullscreen vignette that samples ``scene.color``
(it has no vertex shader: the runtime supplies one with ``out vec2 uv``).
"""

from __future__ import annotations

import json
from importlib import resources
from pathlib import Path

from shaderworks.errors import InputError

TEMPLATE = "new_project"
_NAME_PLACEHOLDER = '"{{name}}"'


def template_files() -> dict[str, str]:
    """The scaffold's files: relative name -> text."""
    folder = resources.files("shaderworks") / "templates" / TEMPLATE
    return {
        entry.name: entry.read_text(encoding="utf-8")
        for entry in sorted(folder.iterdir(), key=lambda e: e.name)
        if entry.is_file() and not entry.name.startswith(".")
    }


def new_project(path: str | Path, name: str | None = None) -> Path:
    """Write the two-pass starter project into ``path`` and return the folder.

    ``name`` goes into ``[project] name`` (default: the folder's name). The folder may
    exist if it is empty; anything else there is never overwritten.

    Raises:
        InputError: ``path`` is a file or a non-empty folder, or ``name`` is empty.
        OutputError: the files cannot be written (a read-only or full disk); nothing of
            the project is left behind.
    """
    from shaderworks.io.writers import clean_stale_temps, staged_folder

    folder = Path(path)
    if folder.exists() and not folder.is_dir():
        raise InputError(
            "exists and is a file, not a folder",
            place=str(folder),
            hint="choose a new folder name for the project",
        )
    if folder.is_dir():
        clean_stale_temps(folder)  # what a killed `new` left is no reason to refuse
    if folder.is_dir() and any(folder.iterdir()):
        raise InputError(
            "already exists and is not empty; refusing to overwrite it",
            place=str(folder),
            hint="choose a new folder name, or empty this folder first",
        )
    name = folder.resolve().name if name is None else name
    if not name.strip():
        raise InputError("the project name is empty", place="name", hint="give e.g. my-shader")
    files = template_files()
    # All or nothing: the files are written into a hidden folder inside and moved into
    # place together; a failure (a full or read-only disk) leaves nothing half-made.
    with staged_folder(folder) as stage:
        for filename, text in files.items():
            if filename == "shaderworks.toml":
                # JSON string escapes are valid TOML basic-string escapes.
                text = text.replace(_NAME_PLACEHOLDER, json.dumps(name, ensure_ascii=False))
            (stage / filename).write_text(text, encoding="utf-8")
    return folder
