"""Outputs that cannot be written, user data that must survive, animations that must stream.

The table rows cause real faults: a read-only tmpfs (``mount -t tmpfs -o ro``), a full one
(a 64 KiB tmpfs and a render bigger than that), ``/proc`` (no new files there), a path
that runs through a file, and an empty ``-o``. Each must give exit 2, a message with the
output path, the cause and a hint, no traceback, no partial or temporary file, and the
older output at that path untouched (every mount holds one). "No permission" cannot be
caused by ``chmod`` for root, so those cases run the CLI in a subprocess without the
DAC-override capabilities (``setpriv``). Then SIGINT and SIGKILL sent to running renders,
the sequence manifest, the stale-temp cleanup and the streaming GIF writer.
"""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from badinput import Case, check_case, parametrize, snapshot

ROOT = Path(__file__).resolve().parents[1]
SHADERWORKS = ROOT / ".venv" / "bin" / "shaderworks"

# Hash noise: PNG, EXR, GIF and MP4 cannot compress it, so outputs outgrow a tiny disk.
NOISE = """#version 330
uniform float Time;
out vec4 color;
float h(vec2 p) { return fract(sin(dot(p, vec2(12.9898, 78.233)) + Time * 7.0) * 43758.5453); }
void main() {
    vec2 p = gl_FragCoord.xy;
    color = vec4(h(p), h(p + 1.7), h(p + 3.1), 1.0);
}
"""
OLD = b"an older output"
_MOUNTS: list[Path] = []


@pytest.fixture(autouse=True)
def _unmount():
    yield
    while _MOUNTS:
        subprocess.run(["umount", "-l", str(_MOUNTS.pop())], check=False, capture_output=True)


def _mount(path: Path, options: str) -> None:
    path.mkdir(parents=True, exist_ok=True)
    done = subprocess.run(
        ["mount", "-t", "tmpfs", "-o", options, "tmpfs", str(path)], capture_output=True, text=True
    )
    if done.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here ({done.stderr.strip()}): needs root and mount")
    _MOUNTS.append(path)


def read_only(old: dict[str, bytes]):  # noqa: ANN201
    """Setup: ``ro/`` is a read-only tmpfs holding ``old`` (name -> bytes)."""

    def setup(folder: Path) -> None:
        (folder / "f.frag").write_text(NOISE)
        mount = folder / "ro"
        _mount(mount, "size=1m")
        for name, data in old.items():
            (mount / name).parent.mkdir(parents=True, exist_ok=True)
            (mount / name).write_bytes(data)
        done = subprocess.run(["mount", "-o", "remount,ro", str(mount)], capture_output=True)
        if done.returncode != 0:
            pytest.skip("cannot remount the tmpfs read-only here")

    return setup


def full_disk(old: dict[str, bytes], size: str = "64k"):  # noqa: ANN201
    """Setup: ``full/`` is a tiny tmpfs holding ``old``; a real render does not fit."""

    def setup(folder: Path) -> None:
        (folder / "f.frag").write_text(NOISE)
        mount = folder / "full"
        _mount(mount, f"size={size}")
        for name, data in old.items():
            (mount / name).parent.mkdir(parents=True, exist_ok=True)
            (mount / name).write_bytes(data)

    return setup


def with_shader(folder: Path) -> None:
    (folder / "f.frag").write_text(NOISE)


RENDER = ["render", "-f", "f.frag"]
ANIM = [*RENDER, "--frames", "3"]
RO = r"cannot write {}: read-only file system.*hint: .*read-only.*writable"
FULL = r"cannot write {}: no space left on device.*hint: .*free some space"
PROC = r"cannot write {}: no such file or directory.*hint: .*ordinary folder"
AFILE = r"cannot write {}: f\.frag is a file, not a folder.*hint"
EMPTY = r"the output path is empty.*hint: name a file"


def ro_case(id: str, argv: list[str], path: str, old: dict[str, bytes]) -> Case:
    return Case(id, "cli", argv, RO.format(path), setup=read_only(old))


def full_case(id: str, argv: list[str], path: str, old: dict[str, bytes], size="64k") -> Case:
    return Case(id, "cli", argv, FULL.format(path), setup=full_disk(old, size))


CASES = [
    # -- a read-only file system: the older output in it must stay ---------------------
    ro_case("ro-png", [*RENDER, "-o", "ro/x.png"], r"ro/x\.png", {"x.png": OLD}),
    ro_case("ro-npy", [*RENDER, "-o", "ro/x.npy"], r"ro/x\.npy", {"x.npy": OLD}),
    ro_case("ro-exr", [*RENDER, "-o", "ro/x.exr"], r"ro/x\.exr", {"x.exr": OLD}),
    ro_case("ro-gif", [*ANIM, "-o", "ro/x.gif"], r"ro/x\.gif", {"x.gif": OLD}),
    ro_case("ro-mp4", [*ANIM, "-o", "ro/x.mp4"], r"ro/x\.mp4", {"x.mp4": OLD}),
    ro_case("ro-new-sequence-folder", [*ANIM, "-o", "ro/seq"], r"ro/seq", {}),
    ro_case(
        "ro-sequence-over-old-frames",
        [*ANIM, "-o", "ro/seq"],
        r"ro/seq",
        {"seq/frame_0000.png": OLD},
    ),
    ro_case(
        "ro-sequence-pattern",
        [*ANIM, "-o", "ro/f_%04d.exr"],
        r"ro/f_%04d\.exr",
        {"f_0000.exr": OLD},
    ),
    ro_case(
        "ro-turntable-png-one-frame", [*RENDER, "--turntable", "-o", "ro/t.png"], r"ro/t\.png", {}
    ),
    ro_case("ro-png-in-new-subfolder", [*RENDER, "-o", "ro/a/b/x.png"], r"ro/a/b/x\.png", {}),
    ro_case("ro-noise", ["noise", "perlin", "--size", "32", "-o", "ro/n.png"], r"ro/n\.png", {}),
    ro_case("ro-schema", ["schema", "-o", "ro/s.json"], r"ro/s\.json", {"s.json": OLD}),
    ro_case("ro-new", ["new", "ro/proj"], r"ro/proj", {}),
    ro_case("ro-gallery", ["gallery", "--only", "brick-3", "-o", "ro/g"], r"ro/g", {}),
    ro_case("ro-gallery-existing", ["gallery", "--only", "brick-3", "-o", "ro"], r"ro", {}),
    ro_case("ro-demo", ["demo", "-o", "ro/demo"], r"ro/demo", {}),
    ro_case(
        "ro-noise-report", ["noise-report", "value", "--size", "32", "-o", "ro/r"], r"ro/r", {}
    ),
    ro_case("ro-rng-report", ["rng-report", "randu", "--quick", "-o", "ro/r"], r"ro/r", {}),
    # -- a full disk (ENOSPC): nothing half-written, the older output kept -----------
    full_case(
        "full-png", [*RENDER, "--size", "256", "-o", "full/x.png"], r"full/x\.png", {"x.png": OLD}
    ),
    full_case(
        "full-npy", [*RENDER, "--size", "128", "-o", "full/x.npy"], r"full/x\.npy", {"x.npy": OLD}
    ),
    full_case(
        "full-exr", [*RENDER, "--size", "256", "-o", "full/x.exr"], r"full/x\.exr", {"x.exr": OLD}
    ),
    full_case(
        "full-gif", [*ANIM, "--size", "128", "-o", "full/x.gif"], r"full/x\.gif", {"x.gif": OLD}
    ),
    full_case(
        "full-mp4",
        [*RENDER, "--frames", "8", "--size", "256", "-o", "full/x.mp4"],
        r"full/x\.mp4",
        {"x.mp4": OLD},
    ),
    full_case(
        "full-sequence-folder",
        [*ANIM, "--size", "128", "-o", "full/seq"],
        r"full/seq",
        {"seq/frame_0000.png": OLD},
    ),
    full_case(
        "full-sequence-npy-pattern",
        [*ANIM, "--size", "64", "-o", "full/f_%03d.npy"],
        r"full/f_%03d\.npy",
        {"f_000.npy": OLD},
    ),
    full_case(
        "full-noise-npy",
        ["noise", "value", "--size", "256", "-o", "full/n.npy"],
        r"full/n\.npy",
        {},
    ),
    full_case(
        "full-schema", ["schema", "-o", "full/s.json"], r"full/s\.json", {"s.json": OLD}, "4k"
    ),
    full_case("full-new", ["new", "full/proj"], r"full/proj", {}, "4k"),
    full_case(
        "full-gallery", ["gallery", "--only", "brick-3", "-o", "full/g"], r"full/g/\S+", {}, "8k"
    ),
    full_case(
        "full-noise-report",
        ["noise-report", "value", "--size", "32", "-o", "full/r"],
        r"full/r/\S+",
        {"r/index.html": OLD},
    ),
    # -- /proc takes no new files ---------------------------------------------------
    Case(
        "proc-png",
        "cli",
        [*RENDER, "-o", "/proc/x.png"],
        PROC.format(r"/proc/x\.png"),
        setup=with_shader,
    ),
    Case(
        "proc-exr",
        "cli",
        [*RENDER, "-o", "/proc/x.exr"],
        PROC.format(r"/proc/x\.exr"),
        setup=with_shader,
    ),
    Case(
        "proc-gif",
        "cli",
        [*ANIM, "-o", "/proc/x.gif"],
        PROC.format(r"/proc/x\.gif"),
        setup=with_shader,
    ),
    Case(
        "proc-mp4",
        "cli",
        [*ANIM, "-o", "/proc/x.mp4"],
        PROC.format(r"/proc/x\.mp4"),
        setup=with_shader,
    ),
    Case(
        "proc-sequence",
        "cli",
        [*ANIM, "-o", "/proc/seq"],
        PROC.format("/proc/seq"),
        setup=with_shader,
    ),
    Case(
        "proc-pattern",
        "cli",
        [*ANIM, "-o", "/proc/f_%04d.png"],
        PROC.format(r"/proc/f_%04d\.png"),
        setup=with_shader,
    ),
    Case("proc-schema", "cli", ["schema", "-o", "/proc/s.json"], PROC.format(r"/proc/s\.json")),
    Case("proc-new", "cli", ["new", "/proc/proj"], PROC.format("/proc/proj")),
    Case(
        "proc-gallery",
        "cli",
        ["gallery", "--only", "brick-3", "-o", "/proc/g"],
        PROC.format("/proc/g"),
    ),
    Case(
        "proc-noise-report",
        "cli",
        ["noise-report", "value", "--size", "32", "-o", "/proc/r"],
        PROC.format("/proc/r"),
    ),
    # -- a path that runs through a file --------------------------------------------
    full_case(
        "full-rng-report", ["rng-report", "randu", "--quick", "-o", "full/r"], r"full/r/\S+", {}
    ),
    full_case("full-demo", ["demo", "-o", "full/d"], r"full/d/brick\.png", {}, "8k"),
    Case(
        "file-sequence",
        "cli",
        [*ANIM, "-o", "f.frag/seq"],
        AFILE.format(r"f\.frag/seq"),
        setup=with_shader,
    ),
    Case(
        "file-pattern",
        "cli",
        [*ANIM, "-o", "f.frag/f_%04d.png"],
        AFILE.format(r"f\.frag/f_%04d\.png"),
        setup=with_shader,
    ),
    Case(
        "file-new", "cli", ["new", "f.frag/proj"], AFILE.format(r"f\.frag/proj"), setup=with_shader
    ),
    Case(
        "file-noise-report",
        "cli",
        ["noise-report", "value", "--size", "32", "-o", "f.frag/r"],
        AFILE.format(r"f\.frag/r"),
        setup=with_shader,
    ),
    Case(
        "file-rng-report",
        "cli",
        ["rng-report", "randu", "--quick", "-o", "f.frag"],
        AFILE.format(r"f\.frag"),
        setup=with_shader,
    ),
    Case(
        "file-demo",
        "cli",
        ["demo", "-o", "f.frag"],
        AFILE.format(r"f\.frag"),
        setup=with_shader,
    ),
    # -- an empty output path (it used to mean the current folder) -------------------
    Case("empty-render", "cli", [*RENDER, "-o", ""], EMPTY, setup=with_shader),
    Case("empty-render-frames", "cli", [*ANIM, "-o", ""], EMPTY, setup=with_shader),
    Case("empty-render-blank", "cli", [*ANIM, "-o", "  "], EMPTY, setup=with_shader),
    Case("empty-gallery", "cli", ["gallery", "--only", "brick-3", "-o", ""], EMPTY),
    Case("empty-schema", "cli", ["schema", "-o", ""], EMPTY),
    Case("empty-demo", "cli", ["demo", "-o", ""], EMPTY),
    Case("empty-noise-report", "cli", ["noise-report", "value", "-o", ""], EMPTY),
    Case("empty-rng-report", "cli", ["rng-report", "randu", "--quick", "-o", ""], EMPTY),
    Case("empty-new", "cli", ["new", ""], r"new NAME: the output path is empty"),
    # -- the API says the same ------------------------------------------------------
    Case(
        "api-write-image-empty",
        "api",
        lambda folder: _write_image(""),
        r"output: the output path is empty",
    ),
    Case(
        "api-framewriter-empty",
        "api",
        lambda folder: _frame_writer(""),
        r"output: the output path is empty",
    ),
    Case(
        "api-write-image-proc-is-oserror",
        "api",
        lambda folder: _write_image("/proc/x.npy"),
        PROC.format(r"/proc/x\.npy"),
        error=OSError,
    ),
]


def _write_image(path: str) -> None:
    from shaderworks.io.writers import write_image

    write_image(path, np.zeros((4, 4, 4), np.float32))


def _frame_writer(path: str) -> None:
    from shaderworks.io.writers import FrameWriter

    FrameWriter(path)


@parametrize(CASES)
def test_bad_output(case: Case, tmp_path: Path, capsys) -> None:
    check_case(case, tmp_path, capsys)


def test_enough_rows() -> None:
    assert len(CASES) >= 35


# -- no permission: root without the capabilities that let it ignore file modes ------------


def _run(argv: list[str], cwd: Path, *, drop_caps: bool = False) -> subprocess.CompletedProcess:
    command = [str(SHADERWORKS), *argv]
    if drop_caps:
        command = ["setpriv", "--bounding-set", "-dac_override,-dac_read_search,-fowner", *command]
    return subprocess.run(command, cwd=cwd, capture_output=True, text=True, timeout=300)


@pytest.mark.parametrize(
    ("argv", "path"),
    [
        pytest.param([*RENDER, "-o", "locked/x.png"], "locked/x.png", id="png"),
        pytest.param([*ANIM, "-o", "locked/x.gif"], "locked/x.gif", id="gif"),
        pytest.param([*ANIM, "-o", "locked/seq"], "locked/seq", id="sequence"),
        pytest.param(["schema", "-o", "locked/s.json"], "locked/s.json", id="schema"),
        pytest.param(["new", "locked/proj"], "locked/proj", id="new"),
    ],
)
def test_no_permission(tmp_path: Path, argv: list[str], path: str) -> None:
    if shutil.which("setpriv") is None or os.geteuid() != 0:
        pytest.skip("needs root and setpriv to drop the DAC-override capability")
    with_shader(tmp_path)
    locked = tmp_path / "locked"
    locked.mkdir()
    (locked / "x.png").write_bytes(OLD)
    locked.chmod(0o555)
    before = snapshot(tmp_path)
    try:
        done = _run(argv, tmp_path, drop_caps=True)
    finally:
        locked.chmod(0o755)
    output = done.stdout + done.stderr
    assert done.returncode == 2, output
    assert "Traceback" not in output
    assert f"cannot write {path}: permission denied" in output
    assert "choose a folder you own" in output
    assert snapshot(tmp_path) == before


# -- sequences: only the tool's own frames are ever removed ------------------------------


def test_rerender_keeps_the_users_frames(tmp_path: Path, capsys, monkeypatch) -> None:
    from badinput import run_cli
    from shaderworks.io.writers import MANIFEST_NAME

    with_shader(tmp_path)
    monkeypatch.chdir(tmp_path)
    status, out = run_cli([*RENDER, "--size", "8", "--frames", "4", "-o", "seq"], capsys)
    assert status == 0, out
    (tmp_path / "seq" / "frame_0042.png").write_bytes(b"mine")  # not written by the tool
    status, out = run_cli([*RENDER, "--size", "8", "--frames", "2", "-o", "seq"], capsys)
    assert status == 0, out
    names = sorted(p.name for p in (tmp_path / "seq").iterdir())
    assert names == [MANIFEST_NAME, "frame_0000.png", "frame_0001.png", "frame_0042.png"]
    assert (tmp_path / "seq" / "frame_0042.png").read_bytes() == b"mine"


def test_a_frame_the_user_changed_after_the_render_is_kept(tmp_path: Path) -> None:
    from shaderworks.io.writers import FrameWriter

    frame = np.zeros((4, 4, 4), np.float32)
    with FrameWriter(tmp_path / "seq", count=3) as out:
        for _ in range(3):
            out.append(frame)
    time.sleep(0.01)
    (tmp_path / "seq" / "frame_0002.png").write_bytes(b"edited by hand")
    with FrameWriter(tmp_path / "seq", count=1) as out:
        out.append(frame)
    assert not (tmp_path / "seq" / "frame_0001.png").exists()  # ours, from the longer run
    assert (tmp_path / "seq" / "frame_0002.png").read_bytes() == b"edited by hand"


def test_without_a_manifest_nothing_is_removed(tmp_path: Path) -> None:
    from shaderworks.io.writers import FrameWriter

    folder = tmp_path / "seq"
    folder.mkdir()
    (folder / "frame_0005.png").write_bytes(b"whose? nobody knows: keep it")
    with FrameWriter(folder, count=2) as out:
        for _ in range(2):
            out.append(np.zeros((4, 4, 4), np.float32))
    assert (folder / "frame_0005.png").exists()


# -- signals sent to a running render ---------------------------------------------------


def _start_render(tmp_path: Path, frames: int) -> subprocess.Popen:
    with_shader(tmp_path)
    return subprocess.Popen(
        [str(SHADERWORKS), *RENDER, "--size", "64", "--frames", str(frames), "-o", "seq"],
        cwd=tmp_path,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def _wait_for_first_frame(tmp_path: Path, proc: subprocess.Popen) -> None:
    deadline = time.monotonic() + 120  # a generous guard against a hang, not a timing
    while not list(tmp_path.glob("seq/.shaderworks.tmp-*/frame_*.png")):
        assert proc.poll() is None, f"the render ended early: {proc.communicate()}"
        assert time.monotonic() < deadline, "no frame appeared"
        time.sleep(0.02)


def _temps(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.rglob("*") if ".shaderworks.tmp-" in p.name)


def test_sigint_stops_the_render_cleanly(tmp_path: Path) -> None:
    proc = _start_render(tmp_path, frames=100000)
    try:
        _wait_for_first_frame(tmp_path, proc)
        os.kill(proc.pid, signal.SIGINT)
        out, err = proc.communicate(timeout=120)
    finally:
        proc.kill()
    assert proc.returncode == 130, err
    assert "interrupted" in err
    assert "Traceback" not in err
    assert _temps(tmp_path) == []
    assert not (tmp_path / "seq").exists()  # the folder it had created is gone again


def test_sigkill_leaves_a_temp_that_the_next_run_cleans(tmp_path: Path) -> None:
    proc = _start_render(tmp_path, frames=100000)
    try:
        _wait_for_first_frame(tmp_path, proc)
        os.kill(proc.pid, signal.SIGKILL)
    finally:
        proc.kill()
        proc.communicate(timeout=60)
    assert proc.returncode == -signal.SIGKILL
    stale = _temps(tmp_path / "seq")
    assert stale, "SIGKILL should have left the staging folder"
    done = _run([*RENDER, "--size", "8", "--frames", "2", "-o", "seq"], tmp_path)
    assert done.returncode == 0, done.stderr
    assert _temps(tmp_path) == []
    assert (tmp_path / "seq" / "frame_0001.png").is_file()


def test_stale_temps_of_live_processes_and_other_hosts_are_kept(tmp_path: Path) -> None:
    from shaderworks.io import writers

    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    host = writers._HOST
    other = "0" * 8 if host != "0" * 8 else "1" * 8
    names = {
        "dead": f".shaderworks.tmp-{dead.pid}-{host}-0badc0de.x.png",
        "dead-dir": f".shaderworks.tmp-{dead.pid}-{host}-0badc0df",
        "live": f".shaderworks.tmp-{os.getppid()}-{host}-0badc0de.x.png",
        "other-host": f".shaderworks.tmp-{dead.pid}-{other}-0badc0de.x.png",
        "mine": "my.shaderworks.tmp-1-notes.txt",
    }
    for key, name in names.items():
        if key == "dead-dir":
            (tmp_path / name).mkdir()
            (tmp_path / name / "frame_0000.png").write_bytes(b"half")
        else:
            (tmp_path / name).write_bytes(b"x")
    writers.write_image(tmp_path / "x.png", np.zeros((2, 2, 4), np.float32))
    left = {p.name for p in tmp_path.iterdir()}
    assert names["dead"] not in left and names["dead-dir"] not in left
    assert {names["live"], names["other-host"], names["mine"], "x.png"} <= left


# -- animations stream: memory does not grow with the frame count ------------------------

_RSS_SCRIPT = """
import resource, sys
import numpy as np
from shaderworks.io.writers import FrameWriter

size, first, total = 128, 100, int(sys.argv[2])
ramp = np.linspace(0, 1, size, dtype=np.float32)
def frame(i):
    image = np.zeros((size, size, 3), np.float32)
    image[:, :, 0] = np.roll(ramp, i)[None, :]
    image[:, :, 1] = ramp[:, None]
    image[:, :, 2] = (i % 97) / 97
    return image
with FrameWriter(sys.argv[1], fps=30, count=total) as out:
    for i in range(total):
        out.append(frame(i))
        if i == first:
            early = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
late = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print(early, late)
"""


def test_gif_memory_does_not_grow_per_frame(tmp_path: Path) -> None:
    total = 2000  # 1900 more 128x128 frames: 93 MB if they were kept, as Pillow's save_all does
    done = subprocess.run(
        [sys.executable, "-c", _RSS_SCRIPT, str(tmp_path / "long.gif"), str(total)],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 0, done.stderr
    early_kib, late_kib = map(int, done.stdout.split())
    assert late_kib - early_kib < 25_000, f"peak RSS grew {late_kib - early_kib} KiB"
    from PIL import Image

    with Image.open(tmp_path / "long.gif") as gif:
        assert gif.n_frames == total


def test_streamed_gif_matches_pillows_own(tmp_path: Path) -> None:
    import imageio.v3 as iio
    from PIL import Image

    from shaderworks.io.writers import FrameWriter

    rng = np.random.default_rng(3)
    frames = [rng.random((20, 30, 3)).astype(np.float32)]
    for i in range(5):
        frame = frames[-1].copy()
        if i != 2:  # frame 3 repeats frame 2: one frame, twice as long
            frame[2 + i : 6 + i, 4 : 9 + 2 * i] = rng.random((4, 5 + 2 * i, 3))
        frames.append(frame)
    with FrameWriter(tmp_path / "ours.gif", fps=25) as out:
        for frame in frames:
            out.append(frame)
    images = [Image.fromarray(np.rint(f * 255).astype(np.uint8)) for f in frames]
    images[0].save(
        tmp_path / "pillow.gif", save_all=True, append_images=images[1:], duration=40, loop=0
    )
    ours = iio.imread(tmp_path / "ours.gif", index=None)
    theirs = iio.imread(tmp_path / "pillow.gif", index=None)
    assert ours.shape == theirs.shape == (5, 20, 30, 3)
    np.testing.assert_array_equal(ours, theirs)
    with Image.open(tmp_path / "ours.gif") as gif:
        durations = []
        for index in range(gif.n_frames):
            gif.seek(index)
            durations.append(gif.info["duration"])
        assert gif.info["loop"] == 0
    assert durations == [40, 40, 80, 40, 40]
