"""The gallery: render every example project and write one HTML page about them.

The examples ship inside the package (``shaderworks/examples``, found through
:mod:`importlib.resources`, so an installed wheel renders them too; a checkout's top-level
``examples/`` links there). Each example folder (``<id>/shaderworks.toml``) becomes
``<id>.png`` (and, when the project is animated, ``<id>.gif``) plus a card on ``index.html``
with its title, the lecture slide it implements, its tunable parameters (from ``// @ui``
annotations and the project's values) and its GLSL source, syntax-highlighted.
"""

from __future__ import annotations

import html
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

from shaderworks.errors import InputError
from shaderworks.io.writers import FrameWriter, atomic_path, staged_folder, write_image
from shaderworks.project.runner import ProjectRunner
from shaderworks.project.schema import load_project


@dataclass
class GalleryEntry:
    id: str
    title: str
    slide: str
    description: str
    image: str
    animation: str | None
    parameters: list[dict[str, object]] = field(default_factory=list)
    sources: list[tuple[str, str]] = field(default_factory=list)  # (file name, text)


def _natural_key(name: str) -> list[object]:
    return [int(part) if part.isdigit() else part for part in re.split(r"(\d+)", name)]


def _first_slide(slide: str) -> int:
    match = re.search(r"\d+", slide)
    return int(match.group()) if match else 10**6


def examples_root() -> Path:
    """The folder of the example projects shipped with shaderworks (package data)."""
    root = resources.files("shaderworks") / "examples"
    # Projects read their files through pathlib: they need a real folder, not a zip member.
    if not isinstance(root, Path) or not root.is_dir():
        raise InputError(
            f"the shipped examples are not a folder on disk ({root})",
            hint="install shaderworks from a wheel or a checkout, not as a zipped package",
        )
    return root


def find_examples(root: Path, only: Sequence[str] | None = None) -> list[Path]:
    """Example folders under ``root`` in natural order (brick-2 before brick-10)."""
    folders = sorted(
        (p.parent for p in root.glob("*/shaderworks.toml")), key=lambda p: _natural_key(p.name)
    )
    if only is not None and not [name for name in only if name.strip()]:
        raise InputError(
            "--only names no example", hint="give example ids, e.g. --only brick-3,wood"
        )
    if only:
        known = {p.name: p for p in folders}
        missing = [name for name in only if name not in known]
        if missing:
            raise InputError(
                f"no example named {', '.join(missing)}",
                hint="examples: " + ", ".join(known),
            )
        folders = [known[name] for name in only]
    if not folders:
        raise InputError(f"no example projects under {root}", hint="each needs a shaderworks.toml")
    return folders


def _parameters(runner: ProjectRunner) -> list[dict[str, object]]:
    values = dict(runner.project.uniforms)
    rows: dict[str, dict[str, object]] = {}
    for render_pass in runner.project.passes:
        compiled = runner.program(render_pass)
        pass_values = {**values, **render_pass.uniforms}
        for name, control in compiled.controls.items():
            row = control.as_dict()
            row["value"] = pass_values.get(name, control.default)
            rows.setdefault(name, row)
        for name, value in pass_values.items():
            if name in compiled.declared and name not in rows:
                rows[name] = {
                    "name": name,
                    "label": name,
                    "value": value,
                    "widget": "",
                    "min": None,
                    "max": None,
                }
    return list(rows.values())


def _sources(runner: ProjectRunner) -> list[tuple[str, str]]:
    seen: dict[str, str] = {}
    for render_pass in runner.project.passes:
        for path in (
            render_pass.vertex,
            render_pass.geometry,
            render_pass.fragment,
            render_pass.shader,
        ):
            if path is not None and path.name not in seen:
                seen[path.name] = path.read_text(encoding="utf-8")
    return list(seen.items())


def render_example(folder: Path, out: Path) -> GalleryEntry:
    """Render one example into ``out`` and describe it."""
    runner = ProjectRunner.open(folder)
    project = runner.project
    example_id = folder.name
    image_name = f"{example_id}.png"
    write_image(out / image_name, runner.render_frame_uint8(0))
    animation = None
    if project.frames > 1:
        animation = f"{example_id}.gif"
        with FrameWriter(out / animation, fps=project.fps, count=project.frames) as writer:
            for index in range(project.frames):
                writer.append(runner.render_frame_uint8(index))
    return GalleryEntry(
        id=example_id,
        title=project.title or project.name,
        slide=project.slide,
        description=project.description,
        image=image_name,
        animation=animation,
        parameters=_parameters(runner),
        sources=_sources(runner),
    )


def _highlight(name: str, text: str) -> str:
    from pygments import highlight
    from pygments.formatters import HtmlFormatter
    from pygments.lexers import get_lexer_by_name

    return highlight(text, get_lexer_by_name("glsl"), HtmlFormatter(cssclass="code"))


def _value_text(value: object) -> str:
    if isinstance(value, list | tuple):
        return ", ".join(_value_text(v) for v in value)
    if isinstance(value, float):
        return f"{value:g}"
    return "" if value is None else str(value)


def _card(entry: GalleryEntry) -> str:
    rows = "".join(
        "<tr><td>{}</td><td>{}</td><td>{}</td></tr>".format(
            html.escape(str(p.get("label") or p["name"])),
            html.escape(_value_text(p.get("value"))),
            html.escape(
                ""
                if p.get("min") is None
                else f"{_value_text(p.get('min'))} .. {_value_text(p.get('max'))}"
            ),
        )
        for p in entry.parameters
    )
    table = (
        f"<table><tr><th>parameter</th><th>value</th><th>range</th></tr>{rows}</table>"
        if rows
        else ""
    )
    sources = "".join(
        f"<details><summary>{html.escape(name)}</summary>{_highlight(name, text)}</details>"
        for name, text in entry.sources
    )
    picture = entry.animation or entry.image
    slide = f'<span class="slide">slide {html.escape(entry.slide)}</span>' if entry.slide else ""
    return (
        f'<section class="card" id="{html.escape(entry.id)}">'
        f'<a href="{html.escape(picture)}">'
        f'<img src="{html.escape(picture)}" alt="{html.escape(entry.title)}"></a>'
        f"<h2>{html.escape(entry.title)} {slide}</h2>"
        f'<p class="id">{html.escape(entry.id)}</p>'
        f"<p>{html.escape(entry.description)}</p>{table}{sources}</section>"
    )


_STYLE = """
body { font-family: system-ui, sans-serif; margin: 2rem; background: #f6f5f2; color: #222; }
h1 { font-weight: 600; }
.grid { display: grid; grid-template-columns: repeat(auto-fill, minmax(340px, 1fr)); gap: 1.2rem; }
.card { background: white; border-radius: 10px; padding: 1rem; box-shadow: 0 1px 4px #0002; }
.card img { width: 100%; border-radius: 6px; background: #111; }
.card h2 { font-size: 1.1rem; margin: 0.6rem 0 0.2rem; }
.slide { font-size: 0.8rem; color: #666; font-weight: normal; margin-left: 0.4rem; }
.id { font-family: monospace; color: #888; margin: 0; }
table { border-collapse: collapse; font-size: 0.85rem; margin: 0.5rem 0; width: 100%; }
td, th { border-bottom: 1px solid #eee; padding: 2px 6px; text-align: left; }
details { margin-top: 0.4rem; } summary { cursor: pointer; font-family: monospace; }
.code { font-size: 0.78rem; overflow-x: auto; }
"""


def write_gallery(
    out: Path,
    *,
    examples: Path | None = None,
    only: Sequence[str] | None = None,
    progress: bool = True,
) -> Path:
    """Render the examples under ``examples`` (default: the shipped ones) into ``out``;
    returns ``out/index.html``.

    All or nothing: the pictures and the page are made in a hidden folder inside ``out``
    and moved there only when all are done, so a failure (a shader error, a full disk)
    leaves ``out`` as it was. Files of other names in ``out`` are kept.
    """

    folders = find_examples(examples_root() if examples is None else examples, only)
    projects = {folder: load_project(folder) for folder in folders}  # validate all first
    if not only:  # in lecture order: by the first slide number, then by id
        folders.sort(key=lambda f: (_first_slide(projects[f].slide), _natural_key(f.name)))
    with staged_folder(out) as stage:
        entries = _render_examples(folders, stage, progress)
        _write_page(entries, stage / "index.html")
    return out / "index.html"


def _render_examples(folders: list[Path], out: Path, progress: bool) -> list[GalleryEntry]:
    if not progress:
        return [render_example(folder, out) for folder in folders]
    from shaderworks.progress import progress_bar

    entries: list[GalleryEntry] = []
    with progress_bar() as bar:
        task = bar.add_task("rendering the gallery", total=len(folders))
        for folder in folders:
            entries.append(render_example(folder, out))
            bar.advance(task)
    return entries


def _write_page(entries: list[GalleryEntry], index: Path) -> None:
    from pygments.formatters import HtmlFormatter

    css = _STYLE + HtmlFormatter(cssclass="code").get_style_defs(".code")
    page = (
        "<!doctype html><html><head><meta charset='utf-8'>"
        "<title>shaderworks gallery</title>"
        f"<style>{css}</style></head><body>"
        "<h1>shaderworks gallery</h1>"
        "<p>Every example renders headless through OpenGL (Mesa llvmpipe); each is also a "
        "render test with a golden image.</p>"
        f'<div class="grid">{"".join(_card(e) for e in entries)}</div></body></html>'
    )
    with atomic_path(index) as tmp:
        tmp.write_text(page, encoding="utf-8")
