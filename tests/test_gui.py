"""The artists' GUI: controls from @ui annotations, live renders over loopback HTTP."""

from __future__ import annotations

import io
import json
import threading
import urllib.error
import urllib.request
from pathlib import Path

import numpy as np
from PIL import Image

from shaderworks.gui import make_server

ROOT = Path(__file__).resolve().parents[1]


def fetch(server, path: str) -> tuple[int, bytes]:  # noqa: ANN001
    """GET on a client thread while this (the GL) thread serves the one request."""
    host, port = server.server_address[:2]
    result: dict[str, object] = {}

    def client() -> None:
        try:
            with urllib.request.urlopen(f"http://{host}:{port}{path}", timeout=30) as reply:
                result["reply"] = (reply.status, reply.read())
        except urllib.error.HTTPError as error:
            result["reply"] = (error.code, error.read())

    thread = threading.Thread(target=client)
    thread.start()
    server.handle_request()
    thread.join(timeout=30)
    return result["reply"]  # type: ignore[return-value]


def test_gui_serves_controls_page_and_renders(gl) -> None:
    server = make_server(ROOT / "examples" / "brick-6", port=0)
    try:
        status, body = fetch(server, "/controls.json")
        assert status == 200
        controls = {c["name"]: c for c in json.loads(body)}
        assert controls["border_amp"]["max"] == [0.2] and controls["border_amp"]["value"]
        assert controls["BrickColor"]["widget"] == "color"
        status, body = fetch(server, "/")
        assert status == 200 and b"border_amp" in body and b"<input" not in body  # built by JS
        status, plain = fetch(server, "/render.png")
        status2, red = fetch(server, "/render.png?BrickColor=%23ff0000ff&MortarColor=%23000000ff")
        assert status == 200 and status2 == 200
        a = np.asarray(Image.open(io.BytesIO(plain)).convert("RGB")).astype(int)
        b = np.asarray(Image.open(io.BytesIO(red)).convert("RGB")).astype(int)
        assert a.shape == (320, 640, 3)
        changed = np.abs(a - b).max(axis=-1) > 10
        assert changed.mean() > 0.1  # the new colours show
        assert (b[..., 1][changed] < 40).mean() > 0.9  # red bricks on black mortar: no green
        status, message = fetch(server, "/render.png?border_amp=loud")
        assert status == 400 and b"border_amp" in message  # a clear error, server still up
        assert fetch(server, "/render.png")[0] == 200
    finally:
        server.server_close()


# Each iteration costs 80 transcendentals per pixel: Heavy=60000 takes tens of seconds.
HEAVY_FRAGMENT = (
    "#version 330 core\nuniform int Heavy; // @ui min=1 max=65000 default=1\n"
    "out vec4 color;\nvoid main() {\n  float acc = gl_FragCoord.x;\n"
    "  for (int i = 0; i < Heavy; i++) {\n"
    + "    acc = sin(acc * 1.0001 + float(i)) + cos(acc);\n" * 40
    + "  }\n  color = vec4(0.5, 0.25, step(1e30, abs(acc)), 1.0);  // acc used: no folding\n}\n"
)


def test_gui_survives_a_render_that_hangs(tmp_path: Path, monkeypatch, gl) -> None:  # noqa: ANN001
    """The server makes no GL call itself: a runaway render costs the worker process only."""
    import shaderworks.gui as gui

    (tmp_path / "heavy.frag").write_text(HEAVY_FRAGMENT)
    (tmp_path / "shaderworks.toml").write_text(
        '[project]\nname = "heavy"\nsize = [32, 32]\n\n[[passes]]\nfragment = "heavy.frag"\n'
    )
    server = make_server(tmp_path, port=0)
    try:
        assert fetch(server, "/render.png?Heavy=1")[0] == 200
        first = server.worker.pid
        monkeypatch.setattr(gui, "RENDER_TIMEOUT_S", 1.5)
        status, message = fetch(server, "/render.png?Heavy=60000")  # minutes of work
        assert status == 500 and b"ran past 1.5 s" in message
        monkeypatch.setattr(gui, "RENDER_TIMEOUT_S", 60.0)
        status, body = fetch(server, "/render.png?Heavy=2")  # a fresh worker answers
        assert status == 200 and server.worker.pid != first
        pixel = np.asarray(Image.open(io.BytesIO(body)).convert("RGB"))[0, 0]
        assert abs(int(pixel[0]) - 128) <= 1
    finally:
        server.server_close()
