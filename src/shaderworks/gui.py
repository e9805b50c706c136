"""A browser GUI for artists: sliders and colour pickers for a project's ``// @ui`` uniforms.

``shaderworks gui PROJECT`` serves a page on 127.0.0.1 whose controls are generated from the
shaders' annotations; every change re-renders the project (through the same runner as the
CLI) and shows the picture, plus the ``--set`` options that reproduce it on the command
line. Nothing is written to the user's files.

The server itself makes no GL call: every compile and render runs in a
:class:`~shaderworks.gl.worker.ProcessGLWorker`, so a shader that crashes the driver or
hangs it only restarts that child process (the page shows the error, the server keeps
serving). It handles one request at a time.
"""

from __future__ import annotations

import html
import json
from collections.abc import Callable, Mapping
from http.server import BaseHTTPRequestHandler, HTTPServer
from pathlib import Path
from typing import Any
from urllib.parse import parse_qs, urlparse

from shaderworks.errors import (
    GLWorkerError,
    InputError,
    ShaderworksError,
)
from shaderworks.gl.worker import ProcessGLWorker
from shaderworks.image import png_bytes
from shaderworks.project.runner import ProjectRunner


def controls(runner: ProjectRunner) -> list[dict[str, Any]]:
    """Every tunable uniform of the project: its @ui control, current value, and type."""
    found: dict[str, dict[str, Any]] = {}
    for render_pass in runner.project.passes:
        compiled = runner.program(render_pass)
        values = {**runner.project.uniforms, **render_pass.uniforms}
        for name, control in compiled.controls.items():
            info = compiled.uniforms.get(name)
            if info is None or name in found:
                continue  # declared but unused, or already listed by an earlier pass
            row = control.as_dict()
            row["value"] = _text(values.get(name, control.default))
            row["components"] = _components(control.glsl_type)
            found[name] = row
    return list(found.values())


def _components(glsl_type: str) -> int:
    if glsl_type[-1:] in "234" and "vec" in glsl_type:
        return int(glsl_type[-1])
    return 1


def _text(value: object) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, list | tuple):
        return ",".join(_text(v) for v in value)
    return str(value)


_PAGE = """<!doctype html>
<html><head><meta charset="utf-8"><title>{title} - shaderworks</title>
<style>
body {{ font-family: system-ui, sans-serif; margin: 0; display: flex; background: #1b1c20;
       color: #ddd; }}
#panel {{ width: 340px; padding: 1rem; overflow-y: auto; height: 100vh; box-sizing: border-box;
          background: #24262c; }}
#view {{ flex: 1; display: flex; flex-direction: column; align-items: center; padding: 1rem; }}
#view img {{ max-width: 100%; border-radius: 6px; }}
label {{ display: block; margin-top: 0.8rem; font-size: 0.9rem; }}
input[type=range] {{ width: 100%; }}
.value {{ font-family: monospace; color: #9cf; float: right; }}
#cli {{ font-family: monospace; font-size: 0.8rem; white-space: pre-wrap; color: #aaa;
        margin-top: 1rem; max-width: 90%; }}
#error {{ color: #f88; font-family: monospace; white-space: pre-wrap; }}
</style></head><body>
<div id="panel"><h2>{title}</h2><p>{description}</p><div id="controls"></div></div>
<div id="view"><img id="picture" alt="render"><div id="error"></div><div id="cli"></div></div>
<script>
const CONTROLS = {controls};
const PROJECT = {project};
const state = {{}};
function hex(v) {{
  return "#" + v.slice(0, 3).map(x => Math.round(Math.min(Math.max(x, 0), 1) * 255)
    .toString(16).padStart(2, "0")).join("");
}}
function build() {{
  const box = document.getElementById("controls");
  for (const c of CONTROLS) {{
    state[c.name] = c.value;
    const label = document.createElement("label");
    label.textContent = c.label;
    const shown = document.createElement("span");
    shown.className = "value"; shown.textContent = c.value; label.appendChild(shown);
    box.appendChild(label);
    const parts = c.value === "" ? [] : c.value.split(",");
    if (c.widget === "color") {{
      const input = document.createElement("input"); input.type = "color";
      const nums = parts.map(Number);
      input.value = c.value.startsWith("#") ? c.value.slice(0, 7) : hex(nums);
      input.oninput = () => {{
        const alpha = c.components === 4 ? "ff" : "";
        state[c.name] = input.value + alpha; shown.textContent = state[c.name]; update();
      }};
      box.appendChild(input);
    }} else if (c.widget === "checkbox") {{
      const input = document.createElement("input"); input.type = "checkbox";
      input.checked = c.value === "true" || c.value === "1";
      input.onchange = () => {{
        state[c.name] = input.checked ? "true" : "false"; shown.textContent = state[c.name];
        update();
      }};
      box.appendChild(input);
    }} else {{
      const values = parts.length ? parts.map(Number) : new Array(c.components).fill(0);
      values.forEach((v, i) => {{
        const input = document.createElement("input"); input.type = "range";
        const pick = (arr, fallback) => arr ? arr[Math.min(i, arr.length - 1)] : fallback;
        input.min = pick(c.min, Math.min(0, v)); input.max = pick(c.max, Math.max(1, 2 * v));
        input.step = pick(c.step, (input.max - input.min) / 200); input.value = v;
        input.oninput = () => {{
          values[i] = Number(input.value); state[c.name] = values.join(",");
          shown.textContent = state[c.name]; update();
        }};
        box.appendChild(input);
      }});
    }}
  }}
  update();
}}
let pending = null;
function update() {{
  clearTimeout(pending);
  pending = setTimeout(() => {{
    const query = new URLSearchParams(state).toString();
    const img = document.getElementById("picture");
    fetch("/render.png?" + query).then(async r => {{
      if (r.ok) {{
        img.src = URL.createObjectURL(await r.blob());
        document.getElementById("error").textContent = "";
      }} else {{
        document.getElementById("error").textContent = await r.text();
      }}
    }});
    document.getElementById("cli").textContent = "shaderworks render " + PROJECT + " " +
      Object.entries(state).map(([k, v]) => "--set " + k + "=" + v).join(" ") +
      " -o out.png";
  }}, 60);
}}
build();
</script></body></html>
"""


def page(runner: ProjectRunner) -> str:
    project = runner.project
    return _PAGE.format(
        title=html.escape(project.title or project.name),
        description=html.escape(project.description),
        controls=json.dumps(controls(runner)),
        project=json.dumps(str(project.root)),
    )


# -- what runs in the GL worker process: one runner per project, kept between requests ----

_RUNNERS: dict[str, ProjectRunner] = {}

RENDER_TIMEOUT_S = 120.0
"""How long one compile or render may take before the worker process is replaced."""


def _runner(project: str) -> ProjectRunner:
    runner = _RUNNERS.get(project)
    if runner is None:
        runner = ProjectRunner.open(project)
        runner.compile_all()
        _RUNNERS.clear()  # one project per worker: nothing piles up
        _RUNNERS[project] = runner
    return runner


def worker_page(project: str) -> str:
    """The page for ``project`` (runs in the worker)."""
    return page(_runner(project))


def worker_controls(project: str) -> list[dict[str, Any]]:
    """The controls of ``project`` (runs in the worker)."""
    return controls(_runner(project))


def worker_render_png(project: str, values: Mapping[str, object]) -> bytes:
    """``project`` rendered with ``values`` as a PNG (runs in the worker)."""
    runner = _runner(project)
    runner.check_uniform_names(values, place="render.png query")
    runner.extra_uniforms = dict(values)
    return png_bytes(runner.render_frame(0))


class _Handler(BaseHTTPRequestHandler):
    project: str  # set on the subclass made by make_server
    worker: ProcessGLWorker

    def log_message(self, format: str, *args: object) -> None:  # noqa: A002
        pass  # keep the terminal for the URL and errors

    def _send(self, status: int, kind: str, body: bytes) -> None:
        self.send_response(status)
        self.send_header("Content-Type", kind)
        self.send_header("Content-Length", str(len(body)))
        self.send_header("Cache-Control", "no-store")
        self.end_headers()
        self.wfile.write(body)

    def _answer(self, kind: str, work: Callable[..., object], *args: object) -> None:
        try:
            result = self.worker.call(work, self.project, *args, timeout=RENDER_TIMEOUT_S)
        except GLWorkerError as exc:  # the driver crashed or hung: the worker was replaced
            self._send(500, "text/plain; charset=utf-8", str(exc).encode())
            return
        except ShaderworksError as exc:  # a bad value or shader: show it, keep serving
            self._send(400, "text/plain; charset=utf-8", str(exc).encode())
            return
        body = result if isinstance(result, bytes) else str(result).encode()
        self._send(200, kind, body)

    def do_GET(self) -> None:  # noqa: N802 - the http.server API
        url = urlparse(self.path)
        if url.path == "/":
            self._answer("text/html; charset=utf-8", worker_page)
        elif url.path == "/controls.json":
            self._answer("application/json", _controls_json)
        elif url.path == "/render.png":
            query = parse_qs(url.query, keep_blank_values=False)
            values: dict[str, object] = {k: v[-1] for k, v in query.items()}
            self._answer("image/png", worker_render_png, values)
        else:
            self._send(404, "text/plain", b"not found")


def _controls_json(project: str) -> str:
    return json.dumps(worker_controls(project))


def check_port(port: object, place: str = "port") -> int:
    """A TCP port for 127.0.0.1: a whole number 0..65535 (0: any free port)."""
    if isinstance(port, bool) or not isinstance(port, int):
        raise InputError(f"the port must be a whole number, got {port!r}", place=place)
    if not 0 <= port <= 65535:
        raise InputError(
            f"port {port} does not exist",
            place=place,
            hint="TCP ports are 0..65535 (0 picks any free one; below 1024 needs root)",
        )
    return port


class GuiServer(HTTPServer):
    """The GUI's HTTP server; :meth:`server_close` also stops its GL worker process."""

    def __init__(
        self, address: tuple[str, int], handler: type[_Handler], worker: ProcessGLWorker
    ) -> None:
        self.worker = worker  # before binding: a failed bind closes the server at once
        super().__init__(address, handler)

    def server_close(self) -> None:
        super().server_close()
        self.worker.close()


def make_server(project: str | Path, *, port: int = 8765) -> GuiServer:
    """An HTTP server on 127.0.0.1 for ``project`` (port 0 picks a free one).

    The project is compiled once in the GL worker process before serving, so shader errors
    are reported here. Raises :class:`InputError` for a port outside 0..65535 and
    ``OSError`` when the port cannot be listened on (in use, or privileged).
    """
    check_port(port)
    folder = str(Path(project).resolve())
    worker = ProcessGLWorker(name="shaderworks-gui-gl")
    try:
        worker.call(worker_controls, folder, timeout=RENDER_TIMEOUT_S)
        handler = type("ProjectHandler", (_Handler,), {"project": folder, "worker": worker})
        return GuiServer(("127.0.0.1", port), handler, worker)
    except BaseException:
        worker.close()
        raise
