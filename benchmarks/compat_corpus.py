"""Other people's shaders, counted: how many public shaders ``shaderworks render`` runs right.

Given folders of public shaders fetched by the user (never committed: their licences
differ), every shader file (``.frag .fs .glsl .vert .vs``) is

1. sorted by the conventions it follows (``shaderworks.glsl.conventions.detect``: Shadertoy,
   glslViewer / The Book of Shaders, GLSL ES, ...; a minimal check of its own if absent);
2. rendered by the tool as a user would: ``shaderworks render --fragment FILE --size 64x64
   --time 1 -o out.npy``, run in-process through the CLI's own ``main``, with ``--set
   u_tex0=IMAGE`` (``iChannel0`` for Shadertoy) for the images the collection itself gives
   the shader (glslViewer ``Makefile`` lines, Book of Shaders ``data-textures`` pages), and
   ``--vertex X.vert --mesh quad`` for a vertex shader of the same name; a PNG/JPEG missing
   from the fetched copy, or a ``u_texN``/``iChannelN`` sampler2D nobody feeds, gets a
   generated stand-in image, the same for both renders (``--no-stand-ins``: none);
3. rendered again by an independent reference written here in plain moderngl: a fullscreen
   quad, the convention's uniforms set by hand (Shadertoy's ``iResolution``/``iTime``... and
   a ``main`` of its own, as GLSL ES 3.00; glslViewer's ``u_resolution``/``u_time``/
   ``u_tex0``/``u_tex0Resolution``... and its billboard varyings ``v_texcoord``/
   ``v_position``), the shader's own ``#version`` for both stages, images flipped on load and
   sampled linear/repeat as glslViewer does (Shadertoy channels with mipmaps, its default),
   ``BUFFER_N`` passes into float buffers in order (a later buffer reads zeros), includes
   inlined by a resolver of its own;
4. classified:

   ``pass``
       both render and agree within 2/255 on every pixel (colours clamped to 0..1; RGB
       only for Shadertoy, whose page shows no alpha);
   ``mismatch``
       both render, the pictures differ (both are drawn again first: a picture that
       changes from one draw to the next is the shader's or the driver's, not a mismatch);
   ``tool_failure``
       the reference renders and the tool does not (an error, a crash, a hang);
   ``own_fault``
       the shader's own fault: the reference fails the same way, or the file needs inputs
       that do not exist (a named texture nobody gives it, an include or a non-PNG/JPEG image
       missing from the collection), is not a shader (no ``main``/``mainImage``), is a vertex
       shader alone, or draws differently each time;
   ``skipped``
       what the reference cannot draw (3D models, glslViewer's post-processing, double
       buffers, pyramids; Shadertoy projects saved as Common/Buffer tabs), with the reason;
   ``unverified``
       no verdict: the tool renders but the reference cannot be built, or the pictures
       differ where the shader reads uniforms the reference has no value for
       (glslViewer's ``u_camera``, ``u_light``...).

Each render runs in a child process (:class:`shaderworks.ProcessGLWorker`, one for the tool,
one for the reference) with a per-file timeout, so a hang or a driver crash costs one file.
The pass rate of a collection is ``pass / (pass + mismatch + tool_failure)``: what is not the
shader's own fault. Failures are grouped by cause (the first line of the error, with paths,
numbers and quoted names normalised).

Results are printed and written to ``OUT/compat.json`` (every file), ``OUT/index.html``
(thumbnails of ours, the reference and their difference wherever pictures differ) and
``OUT/table.md`` (the README's table).

Run (each collection NAME=FOLDER, optionally @COMMIT for the report)::

    .venv/bin/python benchmarks/compat_corpus.py \\
        --collection bookofshaders=/tmp/corpus/thebookofshaders@5a537e7 \\
        --collection lygia=/tmp/corpus/lygia_examples@e58928c --exclude 'lygia/*' \\
        [--out out/compat] [--limit N] [--only SUBSTRING] [--timeout 60]

(README.md, "Shaders from other tools", says how the measured collections were fetched.)
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import fnmatch
import html
import io
import json
import re
import sys
import tempfile
import threading
import time
from collections import Counter, defaultdict
from collections.abc import Iterable, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

SIZE = (64, 64)
TIME = 1.0
FPS = 30.0
TOLERANCE = 2.0 / 255.0
SHADER_SUFFIXES = (".frag", ".fs", ".glsl", ".vert", ".vs")
IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".tga", ".gif", ".psd", ".bmp", ".hdr", ".exr")
MODEL_SUFFIXES = (".obj", ".ply", ".stl", ".gltf", ".glb", ".off")

FLAT = "a one-colour picture"  # the cause noted on a pass whose reference has one colour
NAN_BOTH = "NaN in both pictures"  # a pass that proves little
STATUSES = ("pass", "mismatch", "tool_failure", "own_fault", "skipped", "unverified")


# ---------------------------------------------------------------------------------------------
# source scanning (no GL)


def strip_comments(text: str) -> str:
    """``text`` with // and /* */ comments blanked to spaces (offsets and lines kept)."""

    def blank(match: re.Match[str]) -> str:
        return re.sub(r"[^\n]", " ", match.group(0))

    return re.sub(r"//[^\n]*|/\*.*?(?:\*/|\Z)", blank, text, flags=re.S)


_VERSION = re.compile(r"^[ \t]*#[ \t]*version[ \t]+(\d+)(?:[ \t]+(\w+))?", re.M)


def version_of(text: str) -> tuple[int | None, str | None, str]:
    """(number, profile, the text with its ``#version`` line blanked) of a shader."""
    match = _VERSION.search(strip_comments(text))
    if match is None:
        return None, None, text
    start, end = match.span()
    return int(match.group(1)), match.group(2), text[:start] + text[end:]


def is_es(version: int | None, profile: str | None) -> bool:
    return profile == "es" or version == 100


_FUNCTION = re.compile(r"\b(?:void|vec4|float)\s+(main|mainImage)\s*\(")


def defines(code: str) -> set[str]:
    """Names of ``main``/``mainImage`` functions defined in comment-free ``code``."""
    return {m.group(1) for m in _FUNCTION.finditer(code)}


_UNIFORM = re.compile(
    r"\buniform\s+(?:(?:highp|mediump|lowp)\s+)?(\w+)\s+(\w+)\s*(?:\[\s*\w*\s*\])?\s*[;,=]"
)
_VARYING = re.compile(
    r"^[ \t]*(?:(?:flat|smooth|noperspective|centroid)\s+)*(varying|in)\s+"
    r"(?:(?:highp|mediump|lowp)\s+)?(\w+)\s+(\w+)\s*(\[[^\]]*\])?\s*;",
    re.M,
)


def declared_uniforms(code: str) -> dict[str, str]:
    """name -> GLSL type of the uniforms declared in comment-free ``code``."""
    return {m.group(2): m.group(1) for m in _UNIFORM.finditer(code)}


def declared_varyings(code: str) -> list[tuple[str, str, bool]]:
    """(type, name, is_array) of the fragment stage's inputs declared in ``code``."""
    found: list[tuple[str, str, bool]] = []
    for m in _VARYING.finditer(code):
        glsl_type, name = m.group(2), m.group(3)
        if glsl_type in ("vec2", "vec3", "vec4", "float", "mat2", "mat3", "mat4", "int"):
            found.append((glsl_type, name, m.group(4) is not None))
    return found


def own_conventions(code: str) -> tuple[str, ...]:
    """A minimal stand-in for ``shaderworks.glsl.conventions.detect`` (used when absent)."""
    found: list[str] = []
    functions = defines(code)
    if (
        "mainImage" in functions
        and "main" not in functions
        or re.search(r"\bi(Resolution|Time)\b", code)
    ):
        found.append("shadertoy")
    if re.search(r"\bu_(resolution|time|mouse|tex\d+|buffer\d+)\b|\bBUFFER_\d+\b", code):
        found.append("glslviewer")
    version, profile, _ = version_of(code)
    if is_es(version, profile):
        found.append("es")
    return tuple(found)


def conventions_of(text: str) -> tuple[tuple[str, ...], bool]:
    """(conventions, needs Shadertoy's main) by the tool's own detector where it exists."""
    try:
        from shaderworks.glsl.conventions import detect
    except ImportError:
        code = strip_comments(text)
        functions = defines(code)
        return own_conventions(code), "mainImage" in functions and "main" not in functions
    found = detect(text, stage="fragment")
    return tuple(found.found), bool(found.defines_main_image)


# ---------------------------------------------------------------------------------------------
# includes (the reference's own resolver)


class MissingInclude(Exception):
    """An ``#include`` names a file that is not in the collection."""


_INCLUDE = re.compile(r'^[ \t]*#[ \t]*include[ \t]+["<]([^">]+)[">][^\n]*$', re.M)


def resolve_includes(
    text: str, directory: Path, root: Path, stack: tuple[Path, ...] = (), depth: int = 0
) -> str:
    """``text`` with every active-looking ``#include "x"`` replaced by the file's text.

    Paths are tried relative to the including file, then to the collection ``root``.
    Comments are stripped first (a commented-out include is not an include); include guards
    are left to the GLSL preprocessor. Raises :class:`MissingInclude`.
    """
    if depth > 32:
        raise MissingInclude("includes nested deeper than 32 (a cycle?)")
    code = strip_comments(text)

    def replace(match: re.Match[str]) -> str:
        name = match.group(1)
        for base in (directory, root):
            candidate = (base / name).resolve()
            if candidate.is_file():
                break
        else:
            raise MissingInclude(f"#include {name!r} is not in the collection")
        if candidate in stack:
            return ""  # a cycle: the guard would have stopped it
        body = candidate.read_text(errors="replace")
        return resolve_includes(body, candidate.parent, root, (*stack, candidate), depth + 1)

    return _INCLUDE.sub(replace, code)


# ---------------------------------------------------------------------------------------------
# what the collection itself says about a shader's inputs


@dataclass
class Inputs:
    """What the shader's home tool is given beside the fragment shader."""

    images: list[Path] = field(default_factory=list)  # u_tex0, u_tex1 ... in order
    named: dict[str, Path] = field(default_factory=dict)  # glslViewer's -u_noise FILE
    vertex: Path | None = None
    model: Path | None = None
    cubemap: Path | None = None  # glslViewer's -C environment map
    pinned_date: bool = False  # iDate/u_date given to the tool with --set (after a mismatch)
    stand_in_samplers: bool = False  # named holds generated images for unfed u_texN/iChannelN

    def all_images(self) -> list[Path]:
        return [*self.images, *self.named.values()]


def makefile_inputs(root: Path) -> dict[Path, Inputs]:
    """Inputs from ``glslViewer FILE.frag image.png model.obj shader.vert`` Makefile lines.

    A shader named on several lines gets the first line without a model that gives images,
    else the first line without a model, else its first line.
    """
    runs: dict[Path, list[Inputs]] = defaultdict(list)
    for makefile in root.rglob("Makefile"):
        try:
            text = makefile.read_text(errors="replace")
        except OSError:
            continue
        for line in text.splitlines():
            words = line.split()
            if not words or words[0] != "glslViewer":
                continue
            inputs = Inputs()
            frag = None
            rest = iter(words[1:])
            for word in rest:
                if word in ("-w", "-h", "-e", "-E", "-x", "-y", "-C"):  # options with a value
                    value = next(rest, "")
                    if word == "-C":
                        inputs.cubemap = (makefile.parent / value).resolve()
                    continue
                if re.fullmatch(r"-[A-Za-z_]\w+", word):  # -u_noise FILE names a texture
                    value = next(rest, "")
                    if value.lower().endswith(IMAGE_SUFFIXES):
                        inputs.named[word[1:]] = (makefile.parent / value).resolve()
                    continue
                if word.startswith("-") or "." not in word:
                    continue
                path = (makefile.parent / word).resolve()
                if word.endswith((".frag", ".fs")):
                    frag = frag or path
                elif word.lower().endswith(IMAGE_SUFFIXES):
                    inputs.images.append(path)
                elif word.lower().endswith(MODEL_SUFFIXES):
                    inputs.model = path
                elif word.endswith((".vert", ".vs")):
                    inputs.vertex = path
            if frag is None:
                continue
            runs[frag].append(inputs)
    found = {}
    for frag, options in runs.items():
        flat = [o for o in options if o.model is None]
        found[frag] = next((o for o in flat if o.all_images()), flat[0] if flat else options[0])
    return found


_CANVAS = re.compile(r"<[^>]*data-textures=[\"“]([^\"”]+)[\"”][^>]*>", re.S)
_CANVAS_SHADER = re.compile(r"data(?:-fragment-url)?=[\"“]([^\"”]+\.frag)[\"”]")


def page_inputs(root: Path) -> dict[Path, Inputs]:
    """Images from The Book of Shaders' pages: ``<canvas data-fragment-url=X data-textures=Y>``."""
    found: dict[Path, Inputs] = {}
    for page in root.rglob("*.md"):
        try:
            text = page.read_text(errors="replace")
        except OSError:
            continue
        for tag in _CANVAS.finditer(text):
            shader = _CANVAS_SHADER.search(tag.group(0))
            if shader is None:
                continue
            frag = (page.parent / shader.group(1)).resolve()
            images = [(page.parent / t.strip()).resolve() for t in tag.group(1).split(",")]
            found.setdefault(frag, Inputs(images=images))
    return found


# ---------------------------------------------------------------------------------------------
# the jobs


@dataclass
class Job:
    collection: str
    root: Path
    path: Path
    text: str
    conventions: tuple[str, ...]
    shadertoy_main: bool
    inputs: Inputs

    @property
    def name(self) -> str:
        return self.path.relative_to(self.root).as_posix()


@dataclass
class Outcome:
    collection: str
    file: str
    conventions: list[str]
    status: str
    cause: str = ""
    detail: str = ""
    max_diff: float | None = None
    bad_pixels: float | None = None
    seconds: float = 0.0
    thumbnails: list[str] = field(default_factory=list)


_TAB = re.compile(r"(common|buffer[-_ ]?[a-d])\.(glsl|frag|fs)", re.I)


def shadertoy_project(path: Path) -> bool:
    """A file of a Shadertoy project saved as tabs (image.glsl beside common/bufferA.glsl)."""
    return any(_TAB.fullmatch(p.name) for p in path.parent.iterdir() if p.is_file())


def _can_stand_in(path: Path) -> bool:
    return path.suffix.lower() in (".png", ".jpg", ".jpeg", ".tga", ".gif", ".bmp")


def is_vertex_file(path: Path) -> bool:
    """``x.vert``, ``x.vs``, and ``x.vert.glsl`` as Kodi and others name them."""
    return any(suffix.lower() in (".vert", ".vs") for suffix in path.suffixes[-2:])


def discover(root: Path, excludes: Sequence[str]) -> list[Path]:
    files = []
    for path in sorted(root.rglob("*")):
        if not path.is_file() or path.suffix.lower() not in SHADER_SUFFIXES:
            continue
        rel = path.relative_to(root).as_posix()
        if any(fnmatch.fnmatch(rel, pattern) for pattern in excludes):
            continue
        files.append(path)
    return files


# ---------------------------------------------------------------------------------------------
# the tool's render (runs in a child process)


def tool_render(argv: list[str]) -> tuple[int, str, np.ndarray | None]:
    """``shaderworks render ARGV -o tmp.npy`` in-process: (exit status, stderr, image)."""
    from shaderworks.cli.main import main

    err = io.StringIO()
    with tempfile.TemporaryDirectory() as folder:
        out = Path(folder) / "out.npy"
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            try:
                status = main([*argv, "-o", str(out)])
            except SystemExit as exc:  # argparse refusals
                status = exc.code if isinstance(exc.code, int) else 2
            except Exception as exc:  # a traceback is the tool's failure too
                print(f"uncaught {type(exc).__name__}: {exc}", file=sys.stderr)
                status = 1
        image = np.load(out) if status == 0 and out.is_file() else None
    return status, err.getvalue(), image


# ---------------------------------------------------------------------------------------------
# the reference render (plain moderngl, runs in a child process)


@dataclass
class Pass:
    """One fullscreen draw of the reference."""

    vertex: str
    fragment: str
    target: str | None = None  # the sampler name later passes read this pass as
    size: tuple[int, int] | None = None  # its own size (glslViewer buffers may have one)


@dataclass
class Reference:
    passes: list[Pass]
    uniforms: dict[str, Any]
    images: dict[str, str]  # sampler -> image file
    attributes: dict[str, str] = field(default_factory=dict)
    scrub: bool = False  # draw an unrelated shader first (a stability check)
    mipmapped: tuple[str, ...] = ()  # samplers filtered with mipmaps (Shadertoy's default)


class ReferenceError_(Exception):
    """The reference could not build or draw the shader (compile/link log)."""


_CONTEXT: Any = None
_RESTING: Any = None  # a framebuffer that stays: bound before a draw's own one is deleted


def _context() -> Any:
    global _CONTEXT, _RESTING
    if _CONTEXT is None:
        import moderngl

        # standalone, like the tool's own session (gl/session.py), but another context
        options: dict[str, Any] = {"standalone": True, "require": 330, "backend": "egl"}
        _CONTEXT = moderngl.create_context(**options)
        _RESTING = _CONTEXT.simple_framebuffer((1, 1))
    return _CONTEXT


def _load_image(path: str) -> tuple[np.ndarray, tuple[int, int]]:
    """RGBA float32, first row the image's BOTTOM (glslViewer and Shadertoy flip on load)."""
    from PIL import Image

    with Image.open(path) as image:
        rgba = np.asarray(image.convert("RGBA"), dtype=np.float32) / 255.0
    return np.ascontiguousarray(rgba[::-1]), (rgba.shape[1], rgba.shape[0])


_INT_TYPES = {0x1404, 0x8B53, 0x8B54, 0x8B55, 0x8B56, 0x8B57, 0x8B58, 0x8B59}  # int, bool
_UINT_TYPES = {0x1405, 0x8DC6, 0x8DC7, 0x8DC8}


def _set_uniform(member: Any, value: Any) -> None:
    """Write ``value`` into the uniform ``member``: a tuple is a vector (padded with 0 or cut
    to its width), a list an array (cut to the active length moderngl reports), numbers
    converted to its type; written as bytes, since moderngl's ``value`` refuses ints for
    floats and lists for float arrays."""
    gl_type = getattr(member, "gl_type", None)
    dtype = "i4" if gl_type in _INT_TYPES else "u4" if gl_type in _UINT_TYPES else "f4"
    width, count = member.dimension, max(1, member.array_length)
    rows = value if isinstance(value, list) else [value]  # lists are arrays, tuples vectors
    flat: list[float] = []
    for row in rows[:count]:
        items = list(row) if isinstance(row, list | tuple) else [row]
        flat += (items + [0.0] * width)[:width]
    flat += [0.0] * (width * count - len(flat))
    member.write(np.asarray(flat, dtype=np.float64).astype(dtype).tobytes())


def reference_render(reference: Reference, size: tuple[int, int]) -> dict[str, Any]:
    """Draw ``reference``'s passes; the last one's RGBA float image, row 0 on top.

    Also returns the active samplers no image fed (``unfed``: such a shader needs inputs) and
    the active uniforms it has no value for (``unset``, left 0).
    """
    import moderngl

    ctx = _context()
    _ = ctx.error  # start clean
    width, height = size
    quad = np.array(
        [-1, -1, 0, 0, 1, -1, 1, 0, -1, 1, 0, 1, -1, 1, 0, 1, 1, -1, 1, 0, 1, 1, 1, 1], "f4"
    )
    vbo = ctx.buffer(quad.tobytes())
    released: list[Any] = [vbo]
    textures: dict[str, tuple[Any, tuple[int, int]]] = {}
    unfed: list[str] = []
    unset: list[str] = []  # active uniforms the reference has no value for (left 0)
    unfed_2d: list[str] = []  # the sampler2D ones among the unfed
    image = None
    try:
        for name, path in reference.images.items():
            data, dims = _load_image(path)
            texture = ctx.texture(dims, 4, data.tobytes(), dtype="f4")
            texture.filter = (moderngl.LINEAR, moderngl.LINEAR)
            if name in reference.mipmapped:
                texture.build_mipmaps()
                texture.filter = (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR)
            texture.repeat_x = texture.repeat_y = True
            textures[name] = (texture, dims)
            released.append(texture)
        if reference.scrub:
            _scrub(ctx, size)
        for draw in reference.passes:  # a buffer not drawn yet this frame reads as zeros
            if draw.target is not None:
                blank = ctx.texture(draw.size or size, 4, dtype="f4")
                textures[draw.target] = (blank, draw.size or size)
                released.append(blank)
        for number, draw in enumerate(reference.passes):
            own_size = draw.size or size
            try:
                program = ctx.program(vertex_shader=draw.vertex, fragment_shader=draw.fragment)
            except moderngl.Error as exc:
                raise ReferenceError_(str(exc)) from None
            released.append(program)
            unit = 0
            for name in program:
                member = program[name]
                if not isinstance(member, moderngl.Uniform):
                    continue
                if getattr(member, "gl_type", None) in _SAMPLER_TYPES:
                    bound = textures.get(name)
                    if bound is None:
                        if name not in reference.uniforms:
                            unfed.append(name)
                            if getattr(member, "gl_type", None) == _SAMPLER_2D:
                                unfed_2d.append(name)
                        continue
                    bound[0].use(unit)
                    member.value = unit
                    unit += 1
                    continue
                value = reference.uniforms.get(name)
                if name == "u_resolution" and draw.size is not None:
                    value = tuple(float(v) for v in draw.size)
                if value is None:
                    match = re.fullmatch(r"(u_tex\d+|u_buffer\d+)Resolution", name)
                    if match and match.group(1) in textures:
                        value = textures[match.group(1)][1]
                if value is None:
                    unset.append(name)
                    continue
                _set_uniform(member, value)
            content = []
            for name in program:
                if isinstance(program[name], moderngl.Attribute):
                    # one interleaved buffer (position xy, uv): each attribute reads its part
                    role = reference.attributes.get(name) or _attribute_role(name)
                    content.append((vbo, "8x 2f" if role == "uv" else "2f 8x", name))
            vao = ctx.vertex_array(program, content)
            released.append(vao)
            color = ctx.texture(own_size, 4, dtype="f4")
            color.filter = (moderngl.LINEAR, moderngl.LINEAR)
            fbo = ctx.framebuffer([color])
            released += [color, fbo]
            fbo.use()
            ctx.disable(moderngl.BLEND | moderngl.DEPTH_TEST | moderngl.CULL_FACE)
            fbo.clear(0.0, 0.0, 0.0, 0.0)
            vao.render(moderngl.TRIANGLES, vertices=6)
            ctx.finish()
            if draw.target is not None and number < len(reference.passes) - 1:
                textures[draw.target] = (color, own_size)
            else:
                raw = fbo.read(components=4, dtype="f4")
                image = np.frombuffer(raw, dtype=np.float32).reshape(height, width, 4)[::-1]
        error = ctx.error
        if error != "GL_NO_ERROR":
            raise ReferenceError_(f"OpenGL error after the draw: {error}")
    finally:
        _RESTING.use()  # moderngl rebinds the bound framebuffer: never a deleted one
        for item in reversed(released):  # the VAO before its program, the FBO before its texture
            with contextlib.suppress(Exception):
                item.release()
        _ = ctx.error  # read (and so clear) what releasing left, not to blame the next shader
    return {
        "image": None if image is None else image.copy(),
        "unfed": unfed,
        "unfed_2d": unfed_2d,
        "unset": unset,
    }


def _scrub(ctx: Any, size: tuple[int, int]) -> None:
    """Draw an unrelated busy shader: a picture that changes after it reads what it should not."""
    import moderngl

    program = ctx.program(
        vertex_shader="#version 330\nin vec2 p;\nvoid main() { gl_Position = vec4(p, 0.0, 1.0); }",
        fragment_shader="#version 330\nout vec4 c;\nvoid main() {\n"
        "    vec4 v = gl_FragCoord.xyxy * vec4(12.9898, 78.233, 39.34, 11.13);\n"
        "    v = fract(sin(v) * 43758.5);\n"
        "    for (int i = 0; i < 8; i++) v = fract(v.yzwx * 7.31 + v);\n"
        "    c = v;\n}\n",
    )
    vbo = ctx.buffer(np.array([-1, -1, 3, -1, -1, 3], "f4").tobytes())
    vao = ctx.vertex_array(program, [(vbo, "2f", "p")])
    color = ctx.texture(size, 4, dtype="f4")
    fbo = ctx.framebuffer([color])
    fbo.use()
    vao.render(moderngl.TRIANGLES, vertices=3)
    ctx.finish()
    _RESTING.use()
    for item in (vao, program, vbo, fbo, color):
        item.release()


_SAMPLER_2D = 0x8B5E
_SAMPLER_TYPES = {0x8B5E, 0x8B5F, 0x8B60, 0x8DCA, 0x8DCF, 0x8DD2, 0x8DD7}  # 2D,3D,cube,i/u


def _attribute_role(name: str) -> str:
    lower = name.lower()
    if "tex" in lower or "uv" in lower or "coord" in lower:
        return "uv"
    return "position"


# ---------------------------------------------------------------------------------------------
# building the reference for a convention


def _date() -> tuple[float, float, float, float]:
    """The local date ``TIME`` seconds after now: a clock started now, read at ``TIME``
    (Shadertoy's iDate and glslViewer's u_date run with the time)."""
    now = time.time() + TIME
    t = time.localtime(now)
    seconds = t.tm_hour * 3600 + t.tm_min * 60 + t.tm_sec + now % 1.0
    return (float(t.tm_year), float(t.tm_mon), float(t.tm_mday), float(seconds))


def convention_uniforms(
    size: tuple[int, int], images: dict[str, tuple[int, int]]
) -> dict[str, Any]:
    """The values the shaders' home tools give their uniforms for frame 0 at ``TIME``."""
    width, height = float(size[0]), float(size[1])
    year, month, day, seconds = _date()
    channels = [(*images.get(f"iChannel{i}", (0, 0)), 1.0) for i in range(4)]
    return {
        # Shadertoy (https://www.shadertoy.com/howto)
        "iResolution": (width, height, 1.0),
        "iTime": TIME,
        "iGlobalTime": TIME,
        "iTimeDelta": 1.0 / FPS,
        "iFrameRate": FPS,
        "iFrame": 0,
        "iMouse": (0.0, 0.0, 0.0, 0.0),
        "iDate": (year, month - 1.0, day, seconds),
        "iSampleRate": 44100.0,
        "iChannelTime": [TIME] * 4,
        "iChannelResolution": channels,
        # glslViewer / The Book of Shaders
        "u_resolution": (width, height),
        "u_time": TIME,
        "u_delta": 1.0 / FPS,
        "u_frame": 0,
        "u_mouse": (0.0, 0.0),
        "u_date": (year, month, day, seconds),
        # plain names engines feed
        "time": TIME,
        "resolution": (width, height),
    }


def _varying_value(glsl_type: str, name: str) -> str:
    """What the reference's vertex stage writes to a fragment input, glslViewer-style."""
    lower = name.lower()
    if "tex" in lower or "uv" in lower or lower.endswith("st"):
        base = "vec4(a_uv, 0.0, 1.0)"
    elif "pos" in lower:
        base = "vec4(a_position, 0.0, 1.0)"
    elif "color" in lower or "colour" in lower:
        base = "vec4(1.0)"
    elif "normal" in lower:
        base = "vec4(0.0, 0.0, 1.0, 0.0)"
    else:
        base = "vec4(0.0)"
    if glsl_type in ("vec2", "vec3", "vec4"):
        return f"{glsl_type}({base})"
    if glsl_type == "float":
        return f"({base}).x"
    if glsl_type == "int":
        return "0"
    return f"{glsl_type}(1.0)"


def reference_vertex(version_line: str, modern: bool, varyings: list[tuple[str, str, bool]]) -> str:
    """A fullscreen-quad vertex shader in the fragment shader's GLSL version."""
    attr, out = ("in", "out") if modern else ("attribute", "varying")
    lines = [version_line] if version_line else []
    lines += [f"{attr} vec2 a_position;", f"{attr} vec2 a_uv;"]
    body = ["gl_Position = vec4(a_position, 0.0, 1.0);"]
    for glsl_type, name, is_array in varyings:
        if is_array:
            continue
        flat = "flat " if glsl_type == "int" and modern else ""
        lines.append(
            f"{flat}{out} {'highp ' if version_line.endswith('es') else ''}{glsl_type} {name};"
        )
        body.append(f"{name} = {_varying_value(glsl_type, name)};")
    lines.append("void main() {\n    " + "\n    ".join(body) + "\n}")
    return "\n".join(lines) + "\n"


_SHADERTOY_DECLS = {
    "iResolution": "uniform vec3 iResolution;",
    "iTime": "uniform float iTime;",
    "iTimeDelta": "uniform float iTimeDelta;",
    "iFrameRate": "uniform float iFrameRate;",
    "iFrame": "uniform int iFrame;",
    "iMouse": "uniform vec4 iMouse;",
    "iDate": "uniform vec4 iDate;",
    "iSampleRate": "uniform float iSampleRate;",
    "iChannelTime": "uniform float iChannelTime[4];",
    "iChannelResolution": "uniform vec3 iChannelResolution[4];",
    "iChannel0": "uniform sampler2D iChannel0;",
    "iChannel1": "uniform sampler2D iChannel1;",
    "iChannel2": "uniform sampler2D iChannel2;",
    "iChannel3": "uniform sampler2D iChannel3;",
}


class NotDrawable(Exception):
    """The reference cannot draw this shader (the reason is the message)."""


def build_reference(job: Job, body: str) -> tuple[Reference, bool]:
    """The reference passes for ``job`` (its includes already resolved into ``body``).

    Returns (reference, compare alpha?).
    """
    version, profile, rest = version_of(body)
    code = strip_comments(rest)
    images = {f"u_tex{i}": str(p) for i, p in enumerate(job.inputs.images)}
    images.update({name: str(p) for name, p in job.inputs.named.items()})
    if job.shadertoy_main:
        images = {f"iChannel{i}": str(p) for i, p in enumerate(job.inputs.images)}
        images.update({name: str(p) for name, p in job.inputs.named.items()})
        # Shadertoy compiles image shaders as GLSL ES 3.00 (WebGL 2) with its own main
        version_line = "#version 300 es"
        declared = declared_uniforms(code)
        prelude = [
            version_line,
            "precision highp float;",
            "precision highp int;",
            "precision mediump sampler3D;",
        ]
        prelude += [decl for name, decl in _SHADERTOY_DECLS.items() if name not in declared]
        # iGlobalTime: Shadertoy's iTime before 2017 (Kodi's host still declares it)
        if re.search(r"\biGlobalTime\b", code) and not re.search(
            r"(#\s*define|\bfloat)\s+iGlobalTime\b", code
        ):
            prelude.append("uniform float iGlobalTime;")
        fragment = "\n".join(prelude) + "\n#line 1\n" + rest
        fragment += (
            "\nout vec4 reference_color;\n"
            "void main() {\n"
            "    vec4 color = vec4(0.0);\n"
            "    mainImage(color, gl_FragCoord.xy);\n"
            "    reference_color = vec4(color.rgb, 1.0);\n"
            "}\n"
        )
        vertex = reference_vertex(version_line, True, [])
        # Shadertoy's channel defaults: filter "mipmap", wrap "repeat", vflip on
        channels = tuple(f"iChannel{i}" for i in range(4))
        return Reference([Pass(vertex, fragment)], {}, images, mipmapped=channels), False
    if re.search(
        r"\b(u_doubleBuffer\d+|DOUBLE_BUFFER_\d+|u_scene\w*|POSTPROCESSING|u_pyramid\d+|PYRAMID_\d+|u_flood\d+|FLOOD_\d+)\b",
        code,
    ):
        raise NotDrawable(
            "glslViewer post-processing, double buffers, pyramids or floods (not in the reference)"
        )
    version_line = ""
    if version is not None:
        version_line = f"#version {version}" + (f" {profile}" if profile else "")
    modern = version is not None and version >= 130
    fragment = (version_line + "\n" if version_line else "") + rest
    if job.inputs.vertex is not None:
        vertex = job.inputs.vertex.read_text(errors="replace")
        v_version, v_profile, _ = version_of(vertex)
        if v_version is None and version_line:
            vertex = version_line + "\n" + vertex
    else:
        vertex = reference_vertex(version_line, modern, declared_varyings(code))
    passes = []
    # glslViewer multipass: the source once per BUFFER_N (N up to the highest named), then
    # without; each pass may read every u_bufferN (those not drawn yet this frame are zero)
    numbers = {int(n) for n in re.findall(r"\bBUFFER_(\d+)\b", code)}
    for number in range(max(numbers) + 1 if numbers else 0):
        head = (version_line + "\n" if version_line else "") + f"#define BUFFER_{number}\n"
        passes.append(Pass(vertex, head + rest, f"u_buffer{number}", _buffer_size(code, number)))
    passes.append(Pass(vertex, fragment))
    return Reference(passes, {}, images), True


def _buffer_size(code: str, number: int) -> tuple[int, int] | None:
    """glslViewer's ``uniform sampler2D u_bufferN; // 512x512`` (or ``// 0.5``) size."""
    for line in code.splitlines():
        match = re.search(rf"uniform\s*sampler2D\s*u_buffer{number}\s*;\s*//+\s*(\S+)", line)
        if match is None:
            continue
        fixed = re.fullmatch(r"(\d+)x(\d+)", match.group(1))
        if fixed:
            return int(fixed.group(1)), int(fixed.group(2))
        with contextlib.suppress(ValueError):
            scale = float(match.group(1))
            return max(1, int(SIZE[0] * scale)), max(1, int(SIZE[1] * scale))
    return None


# ---------------------------------------------------------------------------------------------
# classification


def normalise(message: str) -> str:
    """The cause of a failure: its first meaningful line with the particulars taken out."""
    lines = [line.strip() for line in message.strip().splitlines() if line.strip()]
    line = lines[0] if lines else "(no message)"
    for candidate in lines:  # the compiler's own line says more than "failed to compile"
        if re.search(r"\berror\b", candidate, re.I) and re.search(r"\d+:\d+\(\d+\)", candidate):
            line = candidate
            break
    line = re.sub(r"^error:\s*", "", line)
    line = re.sub(r"(?:[A-Za-z]:)?[\w.\-~]*/[\w./\-~ ]*\.\w+", "<file>", line)
    line = re.sub(r"[`'\"‘“]([^`'\"’”]{1,80})[`'\"’”]", "'…'", line)
    line = re.sub(r"\d+", "N", line)
    return line[:160]


def compare(ours: np.ndarray, reference: np.ndarray, alpha: bool) -> tuple[float, float]:
    """(largest difference, fraction of pixels off by more than the tolerance)."""
    channels = 4 if alpha else 3
    a = np.clip(np.nan_to_num(ours[..., :channels], nan=0.0), 0.0, 1.0)
    b = np.clip(np.nan_to_num(reference[..., :channels], nan=0.0), 0.0, 1.0)
    diff = np.abs(a.astype(np.float64) - b)
    return float(diff.max()), float((diff.max(axis=-1) > TOLERANCE).mean())


def mismatch_kind(ours: np.ndarray, reference: np.ndarray, alpha: bool) -> str:
    """A first guess at why two pictures differ, for grouping mismatches."""
    if np.isnan(ours).any() and not np.isnan(reference).any():
        return "pictures differ: NaN in ours (a uniform left 0, divided by?)"
    if not np.any(np.nan_to_num(ours[..., :3])):
        return "pictures differ: ours is black"
    if compare(ours[::-1], reference, alpha)[0] <= TOLERANCE:
        return "pictures differ: ours is upside down"
    if alpha and compare(ours, reference, False)[0] <= TOLERANCE:
        return "pictures differ: only in alpha"
    return "pictures differ"


class Runner:
    """Holds the two child processes: the tool's and the reference's."""

    def __init__(self, timeout: float, thumbs: Path | None, stand_ins: Path | None = None) -> None:
        from shaderworks.gl.worker import ProcessGLWorker

        self.stand_ins = stand_ins  # where stand-ins for missing images go (None: none)
        self._pins: dict[str, Any] = {}  # uniform values given to the tool with --set
        self.tool = ProcessGLWorker(name="compat-tool")
        self.reference = ProcessGLWorker(name="compat-reference")
        self.timeout = timeout
        self.thumbs = thumbs

    def close(self) -> None:
        self.tool.close()
        self.reference.close()

    def tool_argv(self, job: Job) -> list[str]:
        argv = ["render", "--fragment", str(job.path)]
        argv += ["--size", f"{SIZE[0]}x{SIZE[1]}", "--time", repr(TIME)]
        # the flags a user of each tool types: glslViewer's image arguments are --texture
        # (u_tex0, u_tex1, ...), Shadertoy's channels --channel<n>
        for i, image in enumerate(job.inputs.images):
            argv += (
                [f"--channel{i}", str(image)] if job.shadertoy_main else ["--texture", str(image)]
            )
        for name, image in job.inputs.named.items():
            argv += ["--set", f"{name}={image}"]
        for name, value in self._pins.items():
            argv += ["--set", f"{name}=" + ",".join(repr(float(v)) for v in value)]
        if job.inputs.vertex is not None:
            argv += ["--vertex", str(job.inputs.vertex), "--mesh", "quad"]
        return argv

    def run(self, job: Job) -> Outcome:
        started = time.perf_counter()
        outcome = self._run(job)
        outcome.seconds = round(time.perf_counter() - started, 2)
        return outcome

    def _run(self, job: Job) -> Outcome:
        from shaderworks.errors import GLWorkerError

        note = ""
        if job.inputs.stand_in_samplers:
            note = "stand-in images for " + ", ".join(
                n for n, p in job.inputs.named.items() if p.name == "sampler-stand-in.png"
            )

        def result(status: str, cause: str = "", detail: str = "", **extra: Any) -> Outcome:
            detail = "; ".join(t for t in (note, detail) if t)
            return Outcome(
                job.collection, job.name, list(job.conventions), status, cause, detail, **extra
            )

        code = strip_comments(job.text)
        functions = defines(code)
        if is_vertex_file(job.path):
            if any(job.path.with_suffix(s).is_file() for s in (".frag", ".fs")):
                return result("skipped", "vertex stage of the fragment shader of the same name")
            return result("own_fault", "a vertex shader alone (nothing to draw it with)")
        if shadertoy_project(job.path):
            return result("skipped", "a Shadertoy multipass project (Common/Buffer A-D tabs)")
        if not functions:
            return result("own_fault", "not a shader on its own (no main or mainImage)")
        if job.inputs.model is not None:
            return result("skipped", "draws a 3D model (the reference draws fullscreen only)")
        if job.inputs.cubemap is not None:
            return result("skipped", "a glslViewer environment cube map (-C): not in the reference")
        missing = [p for p in job.inputs.all_images() if not p.is_file()]
        if missing and self.stand_ins is not None and all(_can_stand_in(p) for p in missing):
            # the picture's content does not matter to the comparison, only that both renders
            # get the same one: a generated image stands in for one the snapshot lacks
            given = dataclasses.replace(
                job.inputs,
                images=[p if p.is_file() else self._stand_in(p) for p in job.inputs.images],
                named={
                    k: p if p.is_file() else self._stand_in(p) for k, p in job.inputs.named.items()
                },
            )
            job = dataclasses.replace(job, inputs=given)
            note = "stand-in images for " + ", ".join(p.name for p in missing)
            missing = []
        if missing:
            return result(
                "own_fault",
                "an input image is missing from the collection (not fetched?)",
                str(missing[0]),
            )
        try:
            body = resolve_includes(job.text, job.path.parent, job.root)
        except MissingInclude as exc:
            return result("own_fault", "an include outside the collection", str(exc))
        except (OSError, UnicodeDecodeError) as exc:
            return result("own_fault", "an include cannot be read", str(exc))
        try:
            reference, alpha = build_reference(job, body)
        except NotDrawable as exc:
            return result("skipped", str(exc))
        images = {}
        for name, path in reference.images.items():
            try:
                from PIL import Image

                with Image.open(path) as img:
                    images[name] = img.size
            except Exception as exc:  # an image PIL cannot read: the reference cannot feed it
                return result("skipped", "an input image the reference cannot read", str(exc))
        reference.uniforms = convention_uniforms(SIZE, images)

        answers: dict[str, Any] = {}

        def call_tool() -> None:
            try:
                answers["tool"] = self.tool.call(
                    tool_render, self.tool_argv(job), timeout=self.timeout
                )
            except GLWorkerError as exc:
                answers["tool_error"] = str(exc)
            except Exception as exc:
                answers["tool_error"] = f"{type(exc).__name__}: {exc}"

        thread = threading.Thread(target=call_tool)
        thread.start()
        try:
            ref = self.reference.call(reference_render, reference, SIZE, timeout=self.timeout)
            ref_error = None
        except ReferenceError_ as exc:
            ref, ref_error = None, str(exc)
        except GLWorkerError as exc:
            ref, ref_error = None, str(exc)
        except Exception as exc:
            ref, ref_error = None, f"{type(exc).__name__}: {exc}"
        thread.join()

        if ref is not None and ref["unfed"]:
            names = ", ".join(ref["unfed"])
            standable = all(
                re.fullmatch(r"u_tex\d+|iChannel[0-3]", n) and n in ref["unfed_2d"]
                for n in ref["unfed"]
            )
            if self.stand_ins is not None and standable and not job.inputs.stand_in_samplers:
                # measure it with a generated image in each channel, the same for both renders
                named = dict(job.inputs.named)
                for name in ref["unfed"]:
                    named[name] = self._stand_in(Path("sampler-stand-in.png"))
                given = dataclasses.replace(job.inputs, named=named, stand_in_samplers=True)
                outcome = self._run(dataclasses.replace(job, inputs=given))
                outcome.detail = "; ".join(t for t in (note, outcome.detail) if t)
                if outcome.status in ("mismatch", "tool_failure"):
                    outcome.cause += " (with stand-in images)"
                return outcome
            return result("own_fault", "needs an input texture nobody gives it", f"sampler {names}")
        tool_image = None
        tool_error = answers.get("tool_error")
        if tool_error is None:
            status, stderr, tool_image = answers["tool"]
            if status != 0 or tool_image is None:
                tool_error = stderr.strip() or f"exit status {status} and no message"
        if ref is None:
            assert ref_error is not None
            if tool_error is not None:
                return result("own_fault", normalise(ref_error), _excerpt(tool_error))
            return result(
                "unverified", "the reference failed: " + normalise(ref_error), _excerpt(ref_error)
            )
        if tool_error is not None:
            return result("tool_failure", normalise(tool_error), _excerpt(tool_error))
        assert tool_image is not None and ref["image"] is not None
        if tool_image.shape != ref["image"].shape:
            return result(
                "tool_failure",
                "image of the wrong shape",
                f"{tool_image.shape} vs {ref['image'].shape}",
            )
        worst, bad = compare(tool_image, ref["image"], alpha)
        if worst <= TOLERANCE:
            # a one-colour picture passes too, but says less: count those apart
            channels = 4 if alpha else 3
            flat = bool(np.ptp(np.nan_to_num(ref["image"][..., :channels]), axis=(0, 1)).max() == 0)
            nan = bool(np.isnan(ref["image"][..., :channels]).any())
            noted = NAN_BOTH if nan else FLAT if flat else ""
            return result("pass", noted, max_diff=worst, bad_pixels=bad)
        dates = [n for n in ("iDate", "u_date") if re.search(rf"\b{n}\b", code)]
        if dates and not job.inputs.pinned_date:
            # a clock differs by the moment each render read it: pin the reference's date in
            # the tool too (--set, as the tool's README says for reproducible pictures)
            pinned = dataclasses.replace(job.inputs, pinned_date=True)
            self._pins = {n: reference.uniforms[n] for n in dates}
            try:
                outcome = self._run(dataclasses.replace(job, inputs=pinned))
            finally:
                self._pins = {}
            outcome.detail = "; ".join(t for t in ("date pinned with --set", outcome.detail) if t)
            return outcome
        thumbs = self._thumbnails(job, tool_image, ref["image"], alpha)
        if self._unstable(job, reference, tool_image, ref["image"], alpha):
            return result(
                "own_fault",
                "the picture changes from one draw to the next (undefined behaviour?)",
                f"first draws differ by {worst * 255:.1f}/255; drawn again, ours or the "
                "reference came out different",
                max_diff=worst,
                bad_pixels=bad,
                thumbnails=thumbs,
            )
        if ref["unset"]:  # the home tool feeds these somehow; the reference cannot say how
            return result(
                "unverified",
                "pictures differ, and the shader reads uniforms the reference leaves 0",
                ", ".join(sorted(set(ref["unset"]))),
                max_diff=worst,
                bad_pixels=bad,
                thumbnails=thumbs,
            )
        return result(
            "mismatch",
            mismatch_kind(tool_image, ref["image"], alpha),
            f"largest difference {worst * 255:.1f}/255, {bad:.1%} of pixels",
            max_diff=worst,
            bad_pixels=bad,
            thumbnails=thumbs,
        )

    def _stand_in(self, missing: Path) -> Path:
        """A generated RGBA image (97x61: odd, not square) in place of ``missing``."""
        from PIL import Image

        assert self.stand_ins is not None
        path = self.stand_ins / (missing.stem + ".png")
        if not path.is_file():
            y, x = np.mgrid[0:61, 0:97]
            pixels = np.stack(
                [x * 255 // 96, y * 255 // 60, (x * 7 + y * 13) % 256, 255 + 0 * x], -1
            )
            Image.fromarray(pixels.astype(np.uint8), "RGBA").save(path)
        return path

    def _unstable(
        self, job: Job, reference: Reference, ours: np.ndarray, theirs: np.ndarray, alpha: bool
    ) -> bool:
        """Draw both again, and the reference once more after an unrelated draw: does any
        picture change? (Seen on llvmpipe, in plain moderngl too: lygia's color_ryb.frag
        draws differently depending on what the process drew before.)"""
        try:
            again = self.reference.call(reference_render, reference, SIZE, timeout=self.timeout)
            scrubbed = self.reference.call(
                reference_render,
                dataclasses.replace(reference, scrub=True),
                SIZE,
                timeout=self.timeout,
            )
            status, _, ours_again = self.tool.call(
                tool_render, self.tool_argv(job), timeout=self.timeout
            )
        except Exception:
            return False
        if again["image"] is None or scrubbed["image"] is None or ours_again is None or status:
            return False
        return (
            compare(again["image"], theirs, alpha)[0] > TOLERANCE
            or compare(scrubbed["image"], theirs, alpha)[0] > TOLERANCE
            or compare(ours_again, ours, alpha)[0] > TOLERANCE
        )

    def _thumbnails(self, job: Job, ours: np.ndarray, ref: np.ndarray, alpha: bool) -> list[str]:
        if self.thumbs is None:
            return []
        from PIL import Image

        stem = re.sub(r"[^\w.-]+", "_", f"{job.collection}_{job.name}")
        names = []
        diff = np.abs(np.clip(ours, 0, 1) - np.clip(ref, 0, 1))
        diff[..., 3] = 1.0
        for label, image in (("ours", ours), ("reference", ref), ("diff", diff)):
            pixels = np.clip(np.nan_to_num(image), 0.0, 1.0)
            if not alpha:
                pixels = pixels.copy()
                pixels[..., 3] = 1.0
            name = f"{stem}.{label}.png"
            Image.fromarray((pixels * 255.0 + 0.5).astype(np.uint8), "RGBA").save(
                self.thumbs / name
            )
            names.append(name)
        return names


def _excerpt(text: str, limit: int = 600) -> str:
    text = text.strip()
    return text if len(text) <= limit else text[:limit] + " ..."


# ---------------------------------------------------------------------------------------------
# reporting


def summarise(outcomes: Iterable[Outcome]) -> dict[str, Any]:
    outcomes = list(outcomes)
    counts = Counter(o.status for o in outcomes)
    counted = counts["pass"] + counts["mismatch"] + counts["tool_failure"]
    return {
        "files": sum(counts.values()),
        **{status: counts[status] for status in STATUSES},
        "counted": counted,
        "pass_rate": (counts["pass"] / counted) if counted else None,
        "pass_flat": sum(1 for o in outcomes if o.status == "pass" and o.cause == FLAT),
        "pass_nan": sum(1 for o in outcomes if o.status == "pass" and o.cause == NAN_BOTH),
    }


def grouped(outcomes: Iterable[Outcome], statuses: Sequence[str]) -> list[dict[str, Any]]:
    groups: dict[str, list[Outcome]] = defaultdict(list)
    for o in outcomes:
        if o.status in statuses:
            groups[f"{o.status}: {o.cause}"].append(o)
    return [
        {
            "cause": cause,
            "count": len(items),
            "examples": [
                {"file": f"{o.collection}/{o.file}", "detail": o.detail} for o in items[:3]
            ],
        }
        for cause, items in sorted(groups.items(), key=lambda kv: (-len(kv[1]), kv[0]))
    ]


def write_html(path: Path, report: dict[str, Any], outcomes: list[Outcome]) -> None:
    esc = html.escape
    parts = [
        "<!doctype html><meta charset='utf-8'><title>shaderworks compatibility corpus</title>",
        "<style>body{font-family:sans-serif}td,th{padding:2px 8px;text-align:left}"
        "img{width:128px;height:128px;image-rendering:pixelated;background:"
        "repeating-conic-gradient(#ccc 0 25%,#fff 0 50%) 0 0/16px 16px}</style>",
        f"<h1>Compatibility corpus</h1><p>{esc(report['date'])}, "
        f"tool at {esc(report['tool_commit'])}"
        f", {SIZE[0]}x{SIZE[1]}, time {TIME}, tolerance 2/255</p>",
        "<table><tr><th>collection</th><th>commit</th><th>pass rate</th>"
        + "".join(f"<th>{s}</th>" for s in STATUSES)
        + "</tr>",
    ]
    for name, entry in report["collections"].items():
        s = entry["summary"]
        rate = "n/a" if s["pass_rate"] is None else f"{s['pass_rate']:.1%}"
        parts.append(
            f"<tr><td>{esc(name)}</td><td>{esc(entry['commit'] or '?')}</td><td>{rate}"
            f" ({s['pass']}/{s['counted']})</td>"
            + "".join(f"<td>{s[st]}</td>" for st in STATUSES)
            + "</tr>"
        )
    parts.append("</table><h2>Tool failures by cause</h2><ul>")
    for group in report["tool_failures"]:
        examples = ", ".join(esc(e["file"]) for e in group["examples"])
        parts.append(
            f"<li>{group['count']} &times; <code>{esc(group['cause'])}</code>: {examples}</li>"
        )
    parts.append(
        "</ul><h2>Pictures that differ</h2><table><tr><th>file</th><th>ours</th><th>reference</th>"
        "<th>difference</th><th></th></tr>"
    )
    for o in outcomes:
        if not o.thumbnails:  # mismatches, and unverified pictures that differ
            continue
        cells = "".join(f"<td><img src='thumbs/{esc(t)}'></td>" for t in o.thumbnails)
        parts.append(
            f"<tr><td>{esc(o.collection)}/{esc(o.file)}</td>{cells}<td>{esc(o.detail)}</td></tr>"
        )
    parts.append("</table>")
    path.write_text("\n".join(parts), encoding="utf-8")


def markdown_table(report: dict[str, Any]) -> str:
    """The README's compatibility table for ``report``."""
    lines = [
        "| collection | commit | pass rate | pass | mismatch | tool failure | own fault | "
        "skipped | unverified |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for name, entry in report["collections"].items():
        s = entry["summary"]
        rate = "n/a" if s["pass_rate"] is None else f"{s['pass_rate']:.1%}"
        commit = (entry["commit"] or "?")[:7]
        lines.append(
            f"| {name} | {commit} | **{rate}** ({s['pass']}/{s['counted']}) | {s['pass']} | "
            f"{s['mismatch']} | {s['tool_failure']} | {s['own_fault']} | {s['skipped']} | "
            f"{s['unverified']} |"
        )
    return "\n".join(lines) + "\n"


def _tool_commit() -> str:
    """The tool's commit, ``+changes`` when src/ differs from it (other work in progress)."""
    import subprocess

    root = Path(__file__).resolve().parents[1]
    try:
        commit = subprocess.run(
            ["git", "-C", str(root), "rev-parse", "--short", "HEAD"],
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()
        changes = subprocess.run(
            ["git", "-C", str(root), "status", "--porcelain", "--", "src"],
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "?"
    return commit + (" +changes" if changes else "")


def parse_collection(text: str) -> tuple[str, Path, str | None]:
    """``NAME=FOLDER[@COMMIT]``."""
    name, sep, rest = text.partition("=")
    if not sep or not name:
        raise argparse.ArgumentTypeError(f"expected NAME=FOLDER[@COMMIT], got {text!r}")
    folder, _, commit = rest.partition("@")
    path = Path(folder).expanduser()
    if not path.is_dir():
        raise argparse.ArgumentTypeError(f"{folder!r} is not a folder")
    return name, path.resolve(), commit or None


def jobs_for(name: str, root: Path, excludes: Sequence[str]) -> list[Job]:
    inputs = page_inputs(root)
    inputs.update(makefile_inputs(root))
    jobs = []
    for path in discover(root, excludes):
        text = path.read_text(errors="replace")
        found, needs_main = conventions_of(text)
        given = inputs.get(path.resolve(), Inputs())
        if given.vertex is None and path.suffix.lower() in (".frag", ".fs"):
            for suffix in (".vert", ".vs"):
                if path.with_suffix(suffix).is_file():
                    given = dataclasses.replace(given, vertex=path.with_suffix(suffix))
        jobs.append(Job(name, root, path, text, found, needs_main, given))
    return jobs


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument(
        "--collection",
        action="append",
        type=parse_collection,
        required=True,
        metavar="NAME=FOLDER[@COMMIT]",
    )
    parser.add_argument(
        "--exclude",
        action="append",
        default=[],
        metavar="GLOB",
        help="skip files whose path in the collection matches (repeatable)",
    )
    parser.add_argument("--out", type=Path, default=Path("out/compat"))
    parser.add_argument("--limit", type=int, default=None, help="first N files per collection")
    parser.add_argument("--only", default=None, help="files whose path contains this")
    parser.add_argument("--timeout", type=float, default=60.0, help="seconds per render")
    parser.add_argument(
        "--no-stand-ins",
        action="store_true",
        help="count a shader whose input image is missing from the collection as its own fault "
        "(default: a generated image stands in for a missing PNG/JPEG, the same for both renders)",
    )
    args = parser.parse_args(argv)

    thumbs = args.out / "thumbs"
    thumbs.mkdir(parents=True, exist_ok=True)
    stand_ins = None if args.no_stand_ins else args.out / "stand-ins"
    if stand_ins is not None:
        stand_ins.mkdir(parents=True, exist_ok=True)
    runner = Runner(args.timeout, thumbs, stand_ins)
    outcomes: list[Outcome] = []
    report: dict[str, Any] = {
        "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
        "tool_commit": _tool_commit(),
        "size": list(SIZE),
        "time": TIME,
        "tolerance": TOLERANCE,
        "collections": {},
    }
    try:
        for name, root, commit in args.collection:
            jobs = jobs_for(name, root, args.exclude)
            if args.only:
                jobs = [j for j in jobs if args.only in j.name]
            if args.limit is not None:
                jobs = jobs[: args.limit]
            mine: list[Outcome] = []
            print(f"== {name} ({root}, {len(jobs)} files)", flush=True)
            for job in jobs:
                outcome = runner.run(job)
                mine.append(outcome)
                print(f"  {outcome.status:12} {job.name}  {outcome.cause}", flush=True)
            outcomes += mine
            report["collections"][name] = {
                "folder": str(root),
                "commit": commit,
                "summary": summarise(mine),
                "tool_failures": grouped(mine, ("tool_failure", "mismatch")),
            }
    finally:
        runner.close()
    report["tool_failures"] = grouped(outcomes, ("tool_failure", "mismatch"))
    report["own_faults"] = grouped(outcomes, ("own_fault", "skipped", "unverified"))
    report["files"] = [asdict(o) for o in outcomes]
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "compat.json").write_text(json.dumps(report, indent=1), encoding="utf-8")
    write_html(args.out / "index.html", report, outcomes)
    (args.out / "table.md").write_text(markdown_table(report), encoding="utf-8")

    print("\ncollection          pass rate        " + " ".join(f"{s:>12}" for s in STATUSES))
    for name, entry in report["collections"].items():
        s = entry["summary"]
        rate = "n/a" if s["pass_rate"] is None else f"{s['pass_rate']:6.1%}"
        print(
            f"{name:20}{rate:>7} ({s['pass']:>3}/{s['counted']:<3}) "
            + " ".join(f"{s[st]:>12}" for st in STATUSES)
            + f"   ({s['pass_flat']} passes one-colour, {s['pass_nan']} with NaN in both)"
        )
    print("\ntool failures and mismatches by cause:")
    for group in report["tool_failures"]:
        print(f"  {group['count']:4}  {group['cause']}")
        for example in group["examples"][:2]:
            print(f"          {example['file']}")
    print("\nnot counted (shader's own fault, skipped, unverified):")
    for group in report["own_faults"]:
        print(f"  {group['count']:4}  {group['cause']}")
    print(f"\nwritten: {args.out / 'compat.json'}, {args.out / 'index.html'}, table.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())
