"""What shaderworks costs over hand-written moderngl, measured side by side in one run.

1. A loop of ``sw.render`` calls that only change a uniform, against a hand-written moderngl
   loop doing the same draw and read-back (the lecture's brick shader on a sphere, 1280x720).
   Target: ratio <= 1.1.
2. Animation export (``render --frames`` to MP4 and to a PNG sequence) against the bare
   render loop. Target: >= 0.8 of the bare loop's frames/s. MP4 frames are converted to
   yuv420p on the GPU and read back one frame late; the MP4 export through an RGB
   read-back (the earlier path, converted by ffmpeg) is timed beside it.

Run: ``.venv/bin/python benchmarks/overhead.py [--frames N]``
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

import moderngl
import numpy as np

import shaderworks as sw
from shaderworks.api import Renderer, make_draw
from shaderworks.cli.commands import render_animation, yuv420p_frames
from shaderworks.gl.context import get_context
from shaderworks.glsl.source import load_source, preprocess

ROOT = Path(__file__).resolve().parents[1]
VERT = ROOT / "src" / "shaderworks" / "shaders" / "lecture" / "brick.vert"
FRAG = ROOT / "examples" / "brick-3" / "brick3.frag"
SIZE = (1280, 720)
UNIFORMS = {
    "BrickPercent": (0.9, 0.85),
    "BrickColor": (0.69, 0.23, 0.18, 1.0),
    "MortarColor": (0.85, 0.86, 0.84, 1.0),
    "Shininess": 24.0,
}


def step_size(i: int) -> tuple[float, float]:
    return (0.2 + 0.001 * (i % 50), 0.1)


def hand_written_loop(count: int) -> float:
    """The same frame with raw moderngl: what a careful user would write by hand."""
    ctx = get_context()
    mesh = sw.load_mesh("sphere")
    # the fragment shader #includes library functions: flatten it once (no GL involved)
    fragment = preprocess(load_source(FRAG)).text
    program = ctx.program(vertex_shader=VERT.read_text(), fragment_shader=fragment)
    vbo = ctx.buffer(mesh.positions.tobytes())
    nbo = ctx.buffer(mesh.normals.tobytes())
    ibo = ctx.buffer(mesh.indices.astype("u4").tobytes())
    vao = ctx.vertex_array(
        program, [(vbo, "3f", "vPosition"), (nbo, "3f", "vNormal")], ibo, index_element_size=4
    )
    color = ctx.texture(SIZE, 4, dtype="f4")
    depth = ctx.depth_texture(SIZE)
    fbo = ctx.framebuffer([color], depth)
    camera = sw.Camera.framing(mesh, aspect=SIZE[0] / SIZE[1])
    view = camera.view_matrix()
    proj = camera.projection_matrix(SIZE[0] / SIZE[1])
    program["ProjectionMatrix"].write((proj @ view).T.astype("f4").tobytes())
    program["ModelToWorldMatrix"].write(np.eye(4, dtype="f4").tobytes())
    program["CameraPosition"].value = tuple(float(v) for v in camera.eye)
    program["LightPos"].value = (3.0, 3.0, 4.0)
    for name, value in UNIFORMS.items():
        program[name].value = value

    def frame(i: int) -> np.ndarray:
        program["BrickStepSize"].value = step_size(i)
        fbo.use()
        fbo.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
        ctx.enable_only(moderngl.DEPTH_TEST)
        vao.render(moderngl.TRIANGLES)
        data = fbo.read(components=4, dtype="f4")
        return np.frombuffer(data, dtype=np.float32).reshape(SIZE[1], SIZE[0], 4)[::-1]

    for i in range(3):  # warm up: the first draw pays llvmpipe's JIT compile
        frame(i)
    start = time.perf_counter()
    for i in range(count):
        frame(i)
    return (time.perf_counter() - start) / count


def shaderworks_loop(count: int) -> float:
    """``sw.render`` called in a loop with a changing uniform."""
    for i in range(3):
        sw.render(
            VERT,
            FRAG,
            mesh="sphere",
            size=SIZE,
            uniforms={**UNIFORMS, "BrickStepSize": step_size(i)},
        )
    start = time.perf_counter()
    for i in range(count):
        sw.render(
            VERT,
            FRAG,
            mesh="sphere",
            size=SIZE,
            uniforms={**UNIFORMS, "BrickStepSize": step_size(i)},
        )
    return (time.perf_counter() - start) / count


def bare_frames(renderer: Renderer, count: int) -> float:
    """The bare loop: draw and read back the float image, nothing written."""
    start = time.perf_counter()
    for i in range(count):
        renderer.frame(time=i / 30, frame=i)
    return count / (time.perf_counter() - start)


def export_frames(renderer: Renderer, count: int, output: Path) -> float:
    """What ``shaderworks render --frames`` does: an 8-bit target, the writer, a progress bar;
    for an MP4 the frames are converted to yuv420p on the GPU and read back one frame late."""
    start = time.perf_counter()
    if output.suffix == ".mp4":
        calls = ({"time": i / 30, "frame": i} for i in range(count))
        render_animation(yuv420p_frames(renderer, calls), count, output, 30.0)
    else:
        frames = (renderer.frame_uint8(time=i / 30, frame=i) for i in range(count))
        render_animation(frames, count, output, 30.0)
    return count / (time.perf_counter() - start)


def export_rgb_frames(renderer: Renderer, count: int, output: Path) -> float:
    """The MP4 export before the GPU conversion: RGB read back, converted by ffmpeg."""
    start = time.perf_counter()
    frames = (renderer.frame_uint8(time=i / 30, frame=i, components=3) for i in range(count))
    render_animation(frames, count, output, 30.0)
    return count / (time.perf_counter() - start)


def best_of(function, repeats: int, *args) -> float:  # noqa: ANN001
    return min(function(*args) for _ in range(repeats))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=40, help="frames per timed loop")
    parser.add_argument("--repeats", type=int, default=3, help="timed loops; the best counts")
    args = parser.parse_args()
    caps = sw.api.get_context().info["GL_RENDERER"]
    print(f"renderer: {caps}; {SIZE[0]}x{SIZE[1]}, brick shader on a sphere\n")

    # Interleave the two loops so that drift in machine load hits both alike.
    ours, theirs = [], []
    for _ in range(args.repeats):
        theirs.append(hand_written_loop(args.frames))
        ours.append(shaderworks_loop(args.frames))
    hand, mine = min(theirs), min(ours)
    print("1. per-frame cost (render + read-back), best of", args.repeats)
    print(f"   hand-written moderngl : {hand * 1e3:7.2f} ms")
    print(f"   sw.render loop        : {mine * 1e3:7.2f} ms")
    print(f"   ratio (best loops)    : {mine / hand:7.3f}   (target <= 1.1)")
    median = statistics.median(o / t for o, t in zip(ours, theirs, strict=True))
    print(f"   (median ratio {median:.3f})\n")

    spec = make_draw(
        VERT, FRAG, mesh="sphere", size=SIZE, uniforms={**UNIFORMS, "BrickStepSize": (0.25, 0.1)}
    )
    renderer = Renderer(spec)
    # what `render --frames` uses for 8-bit outputs: an 8-bit target read back by the driver
    exporter = Renderer(spec, color_format="rgba8")
    for i in range(3):
        renderer.frame(frame=i)
        exporter.frame_uint8(frame=i)
    bares, mp4s, rgbs, pngs = [], [], [], []
    with tempfile.TemporaryDirectory() as folder:
        for _ in range(args.repeats):  # interleaved, like section 1
            bares.append(bare_frames(renderer, args.frames))
            mp4s.append(export_frames(exporter, args.frames, Path(folder) / "a.mp4"))
            rgbs.append(export_rgb_frames(exporter, args.frames, Path(folder) / "b.mp4"))
            pngs.append(export_frames(exporter, args.frames, Path(folder) / "seq"))
    bare, mp4, rgb, png = max(bares), max(mp4s), max(rgbs), max(pngs)
    print("2. animation export, frames/s (best of", args.repeats, ")")
    print(f"   bare render loop      : {bare:7.1f}")
    print(f"   render --frames .mp4  : {mp4:7.1f}   ratio {mp4 / bare:.3f}   (target >= 0.8)")
    print(f"   .mp4 via RGB read-back: {rgb:7.1f}   ratio {rgb / bare:.3f}   (the path before)")
    print(f"   render --frames dir/  : {png:7.1f}   ratio {png / bare:.3f}   (PNG sequence)")


if __name__ == "__main__":
    main()
