"""``shaderworks new``: create a small, working, commented project from a template.

The files are package data under ``shaderworks/templates/<folder>/`` (:data:`TEMPLATES`):

* ``project`` (``new_project/``, the default): a ``shaderworks.toml`` and GLSL 330 core
  shaders. Pass 1 renders a lit sphere into the float target ``scene``; pass 2 is a
  fullscreen vignette that samples ``scene.color`` (it has no vertex shader: the runtime
  supplies one with ``out vec2 uv``).
* ``shadertoy`` (``shadertoy/``): Shadertoy's Buffer A-D and Image as passes. Each buffer
  draws into a float (rgba32f) feedback target that keeps its previous frame; the image
  pass reads the buffers as ``iChannel0..3``; every shader is a Shadertoy ``mainImage``.
"""

from __future__ import annotations

import json
from importlib import resources
from pathlib import Path

from shaderworks.errors import InputError

TEMPLATE = "new_project"
TEMPLATES: dict[str, str] = {"project": TEMPLATE, "shadertoy": "shadertoy"}
"""Template name (``shaderworks new --template NAME``) -> its folder under templates/."""
_NAME_PLACEHOLDER = '"{{name}}"'


def template_files(template: str = "project") -> dict[str, str]:
    """A template's files: relative name -> text."""
    if template not in TEMPLATES:
        from shaderworks.errors import did_you_mean

        raise InputError(
            f"unknown template {template!r}; accepted: {', '.join(TEMPLATES)}",
            place="template",
            hint=did_you_mean(template, list(TEMPLATES)),
        )
    folder = resources.files("shaderworks") / "templates" / TEMPLATES[template]
    return {
        entry.name: entry.read_text(encoding="utf-8")
        for entry in sorted(folder.iterdir(), key=lambda e: e.name)
        if entry.is_file() and not entry.name.startswith(".")
    }


def new_project(path: str | Path, name: str | None = None, *, template: str = "project") -> Path:
    """Write a starter project (:data:`TEMPLATES`) into ``path`` and return the folder.

    ``name`` goes into ``[project] name`` (default: the folder's name). The folder may
    exist if it is empty; anything else there is never overwritten.

    Raises:
        InputError: ``path`` is a file or a non-empty folder, ``name`` is empty, or
            ``template`` is not one of :data:`TEMPLATES`.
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
    files = template_files(template)
    # All or nothing: the files are written into a hidden folder inside and moved into
    # place together; a failure (a full or read-only disk) leaves nothing half-made.
    with staged_folder(folder) as stage:
        for filename, text in files.items():
            if filename == "shaderworks.toml":
                # JSON string escapes are valid TOML basic-string escapes.
                text = text.replace(_NAME_PLACEHOLDER, json.dumps(name, ensure_ascii=False))
            (stage / filename).write_text(text, encoding="utf-8")
    return folder
