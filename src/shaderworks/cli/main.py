"""The ``shaderworks`` command line: a thin layer over :mod:`shaderworks.api`.

User errors print one clear message and exit with status 2; ``--debug`` shows the traceback.
"""

from __future__ import annotations

import argparse
import contextlib
import faulthandler
import math
import re
import signal
import sys
import threading
import warnings
from collections.abc import Iterator, Sequence
from typing import Any, NoReturn

from shaderworks import vocabulary
from shaderworks.errors import InputError, ShaderworksError, did_you_mean

EXIT_USER_ERROR = 2
# limits the options are checked against (literals here: building the parser stays cheap)
MAX_OCTAVES = 16  # shaderworks.noise.fractal.MAX_OCTAVES
WORLEY_METRICS = ("euclidean", "manhattan", "chebyshev")  # noise.worley_noise.METRICS
REPORT_MIN_SIZE, REPORT_MAX_SIZE = 32, 4096  # noise.report.MIN_SIZE; memory above
MAX_FPS = 1000.0  # the project file's fps limit (project/fileformat.py)
SPECTRAL_MAX_T = 12  # shaderworks.rng.spectral.MAX_T (measured: see there)


class _HelpFormatter(argparse.ArgumentDefaultsHelpFormatter):
    """Adds "(default: X)" where there is a real default the help text does not state."""

    def _get_help_string(self, action: argparse.Action) -> str:
        text = action.help or ""
        if "default" in text or action.default in (None, False, [], argparse.SUPPRESS):
            return text
        return text + " (default: %(default)s)"


class _Parser(argparse.ArgumentParser):
    """argparse that reports bad usage like every other user error (exit 2, one message),
    and shows each option's default in --help."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:  # Any: argparse's own parameters
        kwargs.setdefault("formatter_class", _HelpFormatter)
        super().__init__(*args, **kwargs)

    def error(self, message: str) -> NoReturn:
        raise InputError(f"{self.prog}: {message}", hint=f"see `{self.prog} --help`")


def parse_size(text: str) -> tuple[int, int]:
    """``800x600`` (or a single number for a square), each side 1..MAX_SIZE (16384)."""
    from shaderworks.vocabulary import MAX_SIZE

    parts = text.strip().lower().replace("×", "x").split("x")
    accepted = f"write WIDTHxHEIGHT in whole pixels, e.g. 800x600 (each 1..{MAX_SIZE})"
    if len(parts) not in (1, 2) or not all(p.strip() for p in parts):
        raise InputError(f"--size: cannot read {text!r}", hint=accepted)
    sides: list[int] = []
    for part in parts:
        try:
            sides.append(int(part))
        except ValueError:
            raise InputError(
                f"--size: {part.strip()!r} in {text!r} is not a whole number", hint=accepted
            ) from None
    size = (sides[0], sides[-1])
    if not all(1 <= side <= MAX_SIZE for side in size):
        raise InputError(
            f"--size: {size[0]}x{size[1]} is not a renderable size",
            hint=f"width and height must each be between 1 and {MAX_SIZE}",
        )
    return size


def positive_int(flag: str, maximum: int | None = None, why: str = ""):  # noqa: ANN201
    """An argparse type: a whole number of at least 1 (and at most ``maximum``), named after
    its flag in errors; ``why`` says where the maximum comes from."""
    return bounded_int(flag, 1, maximum, why)


def bounded_int(flag: str, minimum: int, maximum: int | None = None, why: str = ""):  # noqa: ANN201
    """An argparse type: a whole number in ``minimum..maximum``, named after its flag."""
    accepted = f"{minimum}..{maximum}" if maximum is not None else f"at least {minimum}"

    def parse(text: str) -> int:
        value = _integer(flag, text, accepted)
        if value < minimum or (maximum is not None and value > maximum):
            if maximum is None:
                raise InputError(f"{flag} must be at least {minimum}, got {value}")
            raise InputError(
                f"{flag} must be between {minimum} and {maximum}, got {value}",
                hint=why or None,
            )
        return value

    return parse


def _integer(flag: str, text: str, accepted: str) -> int:
    """A whole number: decimal, or 0x.. / 0o.. / 0b.. (multipliers are often written in hex)."""
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return int(text.strip(), 0)
    except ValueError:
        raise InputError(
            f"{flag}: {text!r} is not a whole number", hint=f"accepted: {accepted}"
        ) from None


def positive_float(flag: str, maximum: float | None = None, why: str = ""):  # noqa: ANN201
    """An argparse type: a finite number above 0 (and at most ``maximum``), named after its
    flag in errors; ``why`` says where the maximum comes from."""

    def parse(text: str) -> float:
        value = finite_float(flag)(text)
        if not value > 0:
            raise InputError(f"{flag} must be above 0, got {text}")
        if maximum is not None and value > maximum:
            raise InputError(f"{flag} must be at most {maximum:g}, got {text}", hint=why or None)
        return value

    return parse


def finite_float(flag: str):  # noqa: ANN201
    """An argparse type: a finite number (nan and inf refused), named after its flag."""

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise InputError(f"{flag}: {text!r} is not a number", hint="e.g. 0.5 or 2") from None
        if not math.isfinite(value):
            raise InputError(f"{flag} must be a finite number, got {text}", hint="e.g. 0.5 or 2")
        return value

    return parse


def seed_option(flag: str):  # noqa: ANN201
    """An argparse type: a noise seed 0..2**32-1 (the GLSL hashes take a 32-bit uint)."""

    def parse(text: str) -> int:
        from shaderworks.noise.api import check_seed

        return check_seed(_integer(flag, text, "0..4294967295"), place=flag)

    return parse


def port_option(text: str) -> int:
    """``--port``: a TCP port 0..65535."""
    from shaderworks.gui import check_port

    return check_port(_integer("--port", text, "0..65535"), place="--port")


def choice(flag: str, choices: Sequence[str]):  # noqa: ANN201
    """An argparse type: one of ``choices`` (any case), with a did-you-mean for typos."""

    def parse(text: str) -> str:
        key = text.strip().lower()
        if key in choices:
            return key
        close = did_you_mean(key, list(choices))
        listing = "accepted: " + ", ".join(choices)
        raise InputError(
            f"{flag}: unknown value {text!r}", hint=f"{close} {listing}" if close else listing
        )

    return parse


def output_primitive(flag: str):  # noqa: ANN201
    """An argparse type: a geometry shader output type (also its legacy enum names)."""

    def parse(text: str) -> str:
        from shaderworks.glsl.legacy import normalize_primitive

        try:
            return normalize_primitive(text, "output")
        except ShaderworksError as exc:
            outputs = vocabulary.GEOMETRY_OUTPUTS
            close = did_you_mean(text.strip().lower(), list(outputs))
            listing = "accepted: " + ", ".join(outputs)
            raise InputError(
                f"{flag}: {exc.message}", hint=f"{close} {listing}" if close else listing
            ) from None

    return parse


def draw_primitive(flag: str):  # noqa: ANN201
    """An argparse type: a draw primitive in any form the legacy converter reads
    (``triangles``, ``GL_TRIANGLES_ADJACENCY_EXT``)."""

    def parse(text: str) -> str:
        from shaderworks.glsl.legacy import normalize_primitive

        try:
            normalize_primitive(text)
        except ShaderworksError as exc:
            raise InputError(f"{flag}: {exc.message}", hint=exc.hint) from None
        return text

    return parse


def unit_float(flag: str):  # noqa: ANN201
    """An argparse type: a number from 0 to 1."""

    def parse(text: str) -> float:
        value = finite_float(flag)(text)
        if not 0.0 <= value <= 1.0:
            raise InputError(f"{flag} must be between 0 and 1, got {text}")
        return value

    return parse


def _max_vertices():  # noqa: ANN202
    return positive_int(
        "--max-vertices",
        vocabulary.MAX_GEOMETRY_VERTICES_OUT,
        "GL_MAX_GEOMETRY_OUTPUT_VERTICES, the most a geometry shader may emit per input "
        "primitive (`shaderworks doctor` shows your driver's)",
    )


def worley_k(text: str) -> int | str:
    """``--k``: F_k for k in 1..4, or ``all``."""
    if text.strip().lower() == "all":
        return "all"
    value = _integer("--k", text, "1, 2, 3, 4 or all")
    if not 1 <= value <= 4:
        raise InputError(f"--k must be 1, 2, 3, 4 or all, got {value}", hint="F1 is the nearest")
    return value


_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def parse_defines(items: Sequence[str]) -> dict[str, str]:
    defines: dict[str, str] = {}
    for item in items:
        name, _, value = item.partition("=")
        name = name.strip()
        if not name:
            raise InputError(f"-D {item!r}: missing name", hint="write -D NAME or -D NAME=VALUE")
        if not _IDENTIFIER.fullmatch(name):
            raise InputError(
                f"-D {item!r}: {name!r} is not a macro name",
                hint="write -D NAME or -D NAME=VALUE, NAME a C identifier (letters, digits, _; "
                "not starting with a digit)",
            )
        if "\n" in value or "\r" in value:
            raise InputError(f"-D {item!r}: a macro value must be one line")
        if name in defines and defines[name] != value:
            raise InputError(
                f"-D {name} given twice ({defines[name]!r} and {value!r})",
                hint="define each macro once",
            )
        defines[name] = value
    return defines


def parse_sets(items: Sequence[str]) -> dict[str, str]:
    from shaderworks.uniform_values import parse_set_option

    values: dict[str, str] = {}
    for item in items:
        name, value = parse_set_option(item)
        if name in values and values[name] != value:
            raise InputError(
                f"--set {name} given twice ({values[name]!r} and {value!r})",
                hint="give each uniform once",
            )
        values[name] = value
    return values


#: Shadertoy's texture inputs: --channel0 FILE ... --channel3 FILE set sampler iChannel0..3.
CHANNELS = 4


def _add_channel_options(parser: argparse.ArgumentParser) -> None:
    group = parser.add_argument_group("Shadertoy channels (the same as --set iChannelN=FILE)")
    for i in range(CHANNELS):
        group.add_argument(
            f"--channel{i}",
            metavar="FILE",
            help=f"an image for sampler iChannel{i}",
        )


def channel_values(args: argparse.Namespace) -> dict[str, str]:
    """``{"iChannel0": FILE, ...}`` from the --channelN options given."""
    values: dict[str, str] = {}
    for i in range(CHANNELS):
        value = getattr(args, f"channel{i}", None)
        if value is not None:
            values[f"iChannel{i}"] = value
    return values


def _add_texture_option(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--texture",
        dest="textures",
        action="append",
        default=[],
        metavar="FILE[:OPTIONS]",
        help="an image for sampler u_tex0, the next --texture for u_tex1, ... (glslViewer's "
        "image arguments; their sizes go to u_tex<n>Resolution); the same as --set "
        "u_tex<n>=FILE",
    )


def texture_values(args: argparse.Namespace) -> dict[str, str]:
    """``{"u_tex0": FILE, "u_tex1": ...}`` from the --texture options, in order."""
    return {f"u_tex{i}": value for i, value in enumerate(getattr(args, "textures", None) or [])}


def uniform_values(args: argparse.Namespace) -> dict[str, str]:
    """The --set values with the --texture and --channelN files added (each uniform given once)."""
    values = parse_sets(getattr(args, "sets", []))
    for name, value in texture_values(args).items():
        if name in values and values[name] != value:
            raise InputError(
                f"--texture {value!r} and --set {name}={values[name]!r} both give {name}",
                hint=f"give {name} once: the n-th --texture FILE is --set u_tex<n>=FILE",
            )
        values[name] = value
    for name, value in channel_values(args).items():
        flag = f"--channel{name[len('iChannel') :]}"
        if name in values and values[name] != value:
            raise InputError(
                f"{flag} {value!r} and --set {name}={values[name]!r} both give {name}",
                hint=f"give {name} once: {flag} FILE is the same as --set {name}=FILE",
            )
        values[name] = value
    return values


def parse_primitive(text: str) -> str:
    """A draw primitive, any case, also as the legacy host names a GL_EXT_geometry_shader4
    program sets GL_GEOMETRY_INPUT_TYPE with (``GL_TRIANGLES``, ``GL_LINES_ADJACENCY_EXT``);
    unknown names get a did-you-mean (argparse has none)."""
    from shaderworks.glsl.legacy import normalize_primitive
    from shaderworks.scene.primitives import check_primitive

    if text.strip().upper().startswith("GL_"):
        # an unknown GL_ name falls through: check_primitive says so, with a did-you-mean
        with contextlib.suppress(ShaderworksError):
            text = normalize_primitive(text)
    return check_primitive(text, place="--primitive")


def _add_include_option(group: argparse._ActionsContainer) -> None:
    group.add_argument(
        "-I",
        dest="include_dirs",
        action="append",
        default=[],
        metavar="DIR",
        help='a folder quoted #includes are also looked up in (e.g. -I . for "lygia/...")',
    )


def _add_shader_options(parser: argparse.ArgumentParser) -> None:
    group = parser.add_argument_group("shaders (a path or GLSL text each)")
    group.add_argument("--vertex", "-v", metavar="FILE", help="vertex shader")
    group.add_argument("--geometry", "-g", metavar="FILE", help="geometry shader")
    group.add_argument("--fragment", "-f", metavar="FILE", help="fragment shader")
    group.add_argument(
        "--shader",
        metavar="FILE",
        help="one file holding several stages behind #ifdef VERTEX_SHADER / GEOMETRY_SHADER / "
        "FRAGMENT_SHADER",
    )
    group.add_argument(
        "-D", dest="defines", action="append", default=[], metavar="NAME[=VALUE]", help="#define"
    )
    _add_include_option(group)
    group.add_argument(
        "--primitive",
        default="triangles",
        type=parse_primitive,
        choices=vocabulary.PRIMITIVES,
        metavar="NAME",
        help="draw primitive: " + ", ".join(vocabulary.PRIMITIVES) + " (default triangles); "
        "for a legacy geometry shader also its GL_GEOMETRY_INPUT_TYPE (GL_TRIANGLES ... accepted)",
    )
    group.add_argument(
        "--output-primitive",
        type=output_primitive("--output-primitive"),
        metavar="TYPE",
        help="legacy geometry shaders (GL_EXT_geometry_shader4): output type "
        + ", ".join(vocabulary.GEOMETRY_OUTPUTS)
        + " (GL_GEOMETRY_OUTPUT_TYPE)",
    )
    group.add_argument(
        "--max-vertices",
        type=_max_vertices(),
        metavar="N",
        help="legacy geometry shaders: GL_GEOMETRY_VERTICES_OUT (when omitted: counted from "
        "EmitVertex() calls and constant loop bounds, or the most GL allows, with a note)",
    )


def _add_render_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--mesh",
        help=f"built-in mesh ({', '.join(vocabulary.BUILTIN_MESHES)}) or a file "
        f"({', '.join(s[1:].upper() for s in vocabulary.MESH_FORMATS)}); default sphere, or "
        "quad for a fragment shader alone",
    )
    parser.add_argument(
        "--size", type=parse_size, default=None, help="WIDTHxHEIGHT (default 512x512)"
    )
    parser.add_argument(
        "--set",
        dest="sets",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="uniform value: 0.5, comma lists for vectors and matrices (row by row), "
        "#rrggbb[aa] for colours, a file path for a sampler (a folder of six faces or a "
        "panorama for a samplerCube), with options, e.g. FILE:wrap=clamp,filter=nearest,mipmap "
        "(wrap= repeat, clamp, mirror; filter= linear, nearest; mipmap; flip=y)",
    )
    parser.add_argument(
        "--camera",
        help='"eye=X,Y,Z;target=X,Y,Z;up=X,Y,Z;fov=DEG" (default: frame the mesh from +z)',
    )
    parser.add_argument(
        "--cull", choices=vocabulary.CULL_MODES, default="none", help="face culling"
    )
    parser.add_argument(
        "--blend",
        choices=vocabulary.BLEND_MODES,
        default="none",
        help="blending with what is already in the target",
    )
    parser.add_argument(
        "--point-size",
        type=positive_float("--point-size"),
        default=1.0,
        help="size in pixels of points drawn without gl_PointSize",
    )
    parser.add_argument(
        "--clear", default="0,0,0,0", help="background colour r,g,b,a or #rrggbb (default 0,0,0,0)"
    )
    parser.add_argument(
        "--time", type=finite_float("--time"), default=0.0, help="value of the time uniforms"
    )
    parser.add_argument(
        "--frames",
        type=positive_int("--frames"),
        default=None,
        help="render an animation of N frames (default: the project's frames, or 1)",
    )
    parser.add_argument(
        "--fps",
        type=positive_float(
            "--fps", MAX_FPS, "the project file's limit (fps in (0, 1000]); a GIF plays at most 50"
        ),
        default=None,
        help="frames per second (default: the project's, or 30)",
    )
    parser.add_argument(
        "--turntable",
        action="store_true",
        help="orbit the camera once around the mesh during the animation",
    )


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="shaderworks",
        description="Run GLSL vertex, geometry and fragment shaders headless through OpenGL "
        "(Mesa llvmpipe or a GPU).",
    )
    parser.add_argument("--debug", action="store_true", help="show Python tracebacks")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    render = sub.add_parser(
        "render",
        help="render shaders or a project to an image, video or image sequence",
        description="Render shaders (or a project folder with shaderworks.toml). -o takes .png "
        "(8-bit), .exr or .npy (float32 HxWx4, row 0 on top), .gif, .mp4, or a folder for a "
        "numbered sequence.",
    )
    render.add_argument("project", nargs="?", help="a project folder or shaderworks.toml")
    _add_shader_options(render)
    _add_render_options(render)
    _add_channel_options(render)
    _add_texture_option(render)
    render.add_argument(
        "--glslviewer",
        action="store_true",
        help="run -f FILE as glslViewer does: once per BUFFER_n / DOUBLE_BUFFER_n define into "
        "u_buffer<n> / u_doubleBuffer<n>, BACKGROUND, then POSTPROCESSING on u_scene (automatic "
        "when the shader's #if conditions test those names)",
    )
    render.add_argument("-o", "--output", default="out/render.png", help="output path")

    check = sub.add_parser("check", help="compile and link only; exit 2 on error")
    check.add_argument("project", nargs="?", help="a project folder to check every pass of")
    _add_shader_options(check)
    _add_channel_options(check)

    doctor = sub.add_parser(
        "doctor",
        help="show the OpenGL renderer, version, limits and noise backend; with --shader, "
        "what a shader receives",
        description="Without shaders: the OpenGL renderer, version and limits, and the noise "
        "backend that backend='auto' picks here, with why. With --shader "
        "FILE (or -v/-g/-f): which conventions the shader follows (Shadertoy, glslViewer, "
        "GLSL ES, LearnOpenGL, the lecture's, legacy GLSL) and where every active uniform and "
        "vertex attribute gets its value (fed by shaderworks, --set, @ui default, or nothing: "
        "0), so a blank picture explains itself.",
    )
    doctor.add_argument(
        "--shader",
        metavar="FILE",
        help="a shader file: stage sections (#ifdef VERTEX_SHADER ...) or one stage, told by "
        "its suffix (.vert/.geom/.frag) or its code",
    )
    doctor.add_argument("--vertex", "-v", metavar="FILE", help="vertex shader")
    doctor.add_argument("--geometry", "-g", metavar="FILE", help="geometry shader")
    doctor.add_argument("--fragment", "-f", metavar="FILE", help="fragment shader")
    doctor.add_argument(
        "-D", dest="defines", action="append", default=[], metavar="NAME[=VALUE]", help="#define"
    )
    _add_include_option(doctor)
    doctor.add_argument(
        "--set",
        dest="sets",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="a uniform value you would give render (shown as set)",
    )
    _add_texture_option(doctor)
    _add_channel_options(doctor)

    convert = sub.add_parser(
        "convert-legacy", help="print the modern GLSL that a legacy shader is up-converted to"
    )
    convert.add_argument("file", help="a legacy shader file")
    convert.add_argument(
        "--stage",
        choices=vocabulary.STAGES,
        help="the stage (default: from the suffix .vert/.geom/.frag or the code)",
    )
    convert.add_argument(
        "--primitive",
        type=draw_primitive("--primitive"),
        default=None,
        help="geometry input primitive (default: guessed)",
    )
    convert.add_argument(
        "--output-primitive",
        type=output_primitive("--output-primitive"),
        default=None,
        help="geometry output type (default: triangle_strip)",
    )
    convert.add_argument(
        "--max-vertices",
        type=_max_vertices(),
        default=None,
        help="GL_GEOMETRY_VERTICES_OUT (default: counted from EmitVertex() calls)",
    )

    noise = sub.add_parser(
        "noise",
        help="write a noise image or array (value, perlin, simplex, fbm, worley, ...)",
        description="Evaluate a noise on a grid and write it: .png (signed noises mapped from "
        "[-1, 1] to [0, 1]), .exr (raw values in RGB), .npy (the raw float32 array).",
    )
    noise.add_argument(
        "kind",
        help="value, perlin, simplex, fbm, turbulence, ridged, worley, spot or warped",
    )
    noise.add_argument("--size", type=parse_size, default=(512, 512), help="WIDTHxHEIGHT")
    noise.add_argument("--depth", type=positive_int("--depth"), help="a 3D grid of this depth")
    noise.add_argument(
        "--scale",
        type=positive_float("--scale"),
        default=8.0,
        help="lattice cells across the width; cells stay square (default 8)",
    )
    noise.add_argument(
        "--offset", type=finite_float("--offset"), default=0.0, help="shift of the grid's origin"
    )
    noise.add_argument(
        "--seed", type=seed_option("--seed"), default=0, help="seed of the hash (0..2**32-1)"
    )
    noise.add_argument(
        "--octaves",
        type=positive_int(
            "--octaves", MAX_OCTAVES, "more octaves than float32 resolves add nothing but time"
        ),
        help="octaves of a fractal sum (default 5 for fbm, turbulence, ridged); with value, "
        "perlin or simplex, more than 1 means their fBm",
    )
    noise.add_argument(
        "--lacunarity",
        type=positive_float("--lacunarity"),
        default=2.0,
        help="frequency factor per octave",
    )
    noise.add_argument(
        "--persistence",
        type=positive_float("--persistence"),
        default=0.5,
        help="amplitude factor per octave",
    )
    noise.add_argument(
        "--tile",
        action="store_true",
        help="seamless tiling (perlin or simplex, also with --octaves; --scale and "
        "--lacunarity must be whole)",
    )
    noise.add_argument(
        "--k", type=worley_k, default=1, help="Worley: F_k, k in 1..4, or 'all' (for .npy)"
    )
    noise.add_argument(
        "--metric",
        type=choice("--metric", WORLEY_METRICS),
        default="euclidean",
        help="Worley: " + ", ".join(WORLEY_METRICS),
    )
    noise.add_argument(
        "--jitter", type=unit_float("--jitter"), default=1.0, help="Worley: 0 regular .. 1 random"
    )
    noise.add_argument(
        "--backend",
        type=choice("--backend", ("auto", "gl", "cpu", "numpy")),
        default="auto",
        help="auto (default: GL on a hardware driver, else the compiled CPU backend; "
        "`shaderworks doctor` says which), gl, cpu or numpy",
    )
    noise.add_argument("-o", "--output", default="out/noise.png", help="output .png, .exr or .npy")

    noise_report = sub.add_parser(
        "noise-report",
        help="write an HTML quality report of noise kinds (spectra, histograms, continuity)",
    )
    noise_report.add_argument(
        "kinds",
        nargs="*",
        help="noise kinds (default: value perlin simplex fbm worley spot warped)",
    )
    noise_report.add_argument("-o", "--output", default="out/noise-report", help="output folder")
    noise_report.add_argument(
        "--size",
        type=bounded_int(
            "--size",
            REPORT_MIN_SIZE,
            REPORT_MAX_SIZE,
            f"below {REPORT_MIN_SIZE} the statistics mean nothing; above {REPORT_MAX_SIZE} "
            "every kind's images and spectra take gigabytes",
        ),
        default=512,
        help="side of the sample images",
    )
    noise_report.add_argument(
        "--seed", type=seed_option("--seed"), default=0, help="seed of the noises (0..2**32-1)"
    )

    rng_report = sub.add_parser(
        "rng-report",
        help="write an HTML report on random generators and shader hashes (spectral test, "
        "plots, statistical battery, dieharder when installed)",
    )
    rng_report.add_argument("generators", nargs="*", help="generator names (default: all)")
    rng_report.add_argument("-o", "--output", default="out/rng-report", help="output folder")
    rng_report.add_argument("--quick", action="store_true", help="smaller samples, seconds")
    rng_report.add_argument(
        "--no-dieharder", action="store_true", help="skip dieharder even when installed"
    )

    spectral = sub.add_parser(
        "spectral",
        help="Knuth's spectral test of the LCG x' = (A x + C) mod M, exactly",
    )
    spectral.add_argument(
        "a", type=bounded_int("the multiplier A", 1), help="multiplier A (0x.. for hex)"
    )
    spectral.add_argument(
        "m", type=bounded_int("the modulus M", 2), help="modulus M (0x.. for hex)"
    )
    spectral.add_argument("--c", type=bounded_int("--c", 0), default=0, help="increment C (0..M-1)")
    spectral.add_argument(
        "--t-max",
        type=bounded_int(
            "--t-max",
            2,
            SPECTRAL_MAX_T,
            f"the exact search grows about tenfold per dimension: t = {SPECTRAL_MAX_T} takes "
            "seconds, t = 14 half a minute, t = 20 days",
        ),
        default=6,
        help=f"highest dimension, 2..{SPECTRAL_MAX_T} (default 6)",
    )

    gui = sub.add_parser(
        "gui",
        help="tune a project's // @ui uniforms with sliders in the browser (live re-render)",
        description="Serve a page on 127.0.0.1 with a control per // @ui uniform of the "
        "project; every change re-renders it. Nothing is written to your files: the page "
        "shows the --set options that reproduce the picture. Ctrl-C stops it.",
    )
    gui.add_argument("project", help="a project folder or shaderworks.toml")
    gui.add_argument(
        "--port", type=port_option, default=8765, help="port on 127.0.0.1, 0..65535 (0: any free)"
    )

    new = sub.add_parser("new", help="create a new project folder from a template")
    new.add_argument("name", help="folder to create")
    new.add_argument(
        "--template",
        choices=("project", "shadertoy"),
        default="project",
        help="project: a lit sphere and a post-process pass (default); shadertoy: Shadertoy's "
        "Buffer A-D (float targets that keep their previous frame) and Image, as mainImage "
        "shaders reading iChannel0..3",
    )

    gallery = sub.add_parser(
        "gallery", help="render every example project and write an HTML gallery page"
    )
    gallery.add_argument("-o", "--output", default="out/gallery", help="output folder")
    gallery.add_argument(
        "--examples", help="folder of example projects (default: the ones shipped with shaderworks)"
    )
    gallery.add_argument(
        "--only", action="append", metavar="ID[,ID]", help="render only these examples"
    )

    schema = sub.add_parser(
        "schema",
        help="print the JSON Schema of shaderworks.toml (for TOML editors: Taplo, Even Better "
        "TOML)",
        description="Print the JSON Schema of shaderworks.toml. Point your editor at the file, "
        'e.g. "#:schema ./shaderworks.schema.json" as the first line of shaderworks.toml.',
    )
    schema.add_argument("-o", "--output", help="write it to this file (atomically) instead")

    demo = sub.add_parser(
        "demo", help="render the lecture's brick shader on a lit sphere, and the gallery"
    )
    demo.add_argument("-o", "--output", default="out", help="output folder (default out/)")
    _add_reference_commands(sub)
    from shaderworks.cli.ao_bake import add_ao_bake_parser  # here: it imports this module

    add_ao_bake_parser(sub)
    return parser


def _add_reference_commands(sub: Any) -> None:  # Any: argparse's private subparsers action
    """ao-reference and compare: the ray-traced truth and how close a picture is to it."""
    ao_ref = sub.add_parser(
        "ao-reference",
        help="ray-traced ambient occlusion (accessibility) of a project's view",
        description="Trace the meshes, model matrices and camera of a project's mesh-drawing "
        "passes (frame 0) and write each pixel's accessibility A (1 open, 0 occluded: "
        "cosine-weighted hemisphere rays, stratified and seeded, occluders counted within "
        "--radius). The image holds A in RGB and coverage in alpha (0 where no mesh is seen); "
        ".exr/.npy keep float32, .png 8 bits.",
    )
    ao_ref.add_argument("project", help="a project folder or shaderworks.toml")
    ao_ref.add_argument(
        "--radius",
        required=True,
        type=positive_float("--radius"),
        metavar="R",
        help="feeler length R in world units: occluders farther than R do not count",
    )
    ao_ref.add_argument(
        "--rays", type=positive_int("--rays", 1 << 16), default=256, help="rays per pixel"
    )
    ao_ref.add_argument(
        "--seed", type=bounded_int("--seed", 0, 2**63 - 1), default=0, help="random seed"
    )
    ao_ref.add_argument(
        "--passes",
        metavar="A,B",
        help="the passes whose meshes are traced (default: every pass that draws a mesh into "
        "the first such pass's target)",
    )
    ao_ref.add_argument(
        "--size", type=parse_size, help="WxH: render the project at this size (as render --size)"
    )
    ao_ref.add_argument(
        "--normals",
        choices=("interpolated", "geometric"),
        default="interpolated",
        help="hemisphere axis: the vertex normals a G-buffer holds, or the triangles' own",
    )
    ao_ref.add_argument(
        "--workers",
        type=positive_int("--workers", 256),
        help="processes to split into (default: all cores for big jobs); same result",
    )
    ao_ref.add_argument(
        "-o", "--output", default="out/ao-reference.exr", help="output .exr, .npy or .png"
    )

    compare = sub.add_parser(
        "compare",
        help="MAE, RMSE and PSNR between two images; optionally a difference image",
        description="Compare two images of one size (.exr, .npy, .png) over their RGB channels "
        "and print MAE, RMSE, PSNR (peak 1.0) and the largest error. Pixels with NaN in either "
        "are left out.",
    )
    compare.add_argument("a", help="first image")
    compare.add_argument("b", help="second image")
    compare.add_argument(
        "--mask",
        metavar="alpha|FILE",
        help="compare only where both images' alpha is above 0 (alpha), or where FILE's red "
        "channel is above 0.5",
    )
    compare.add_argument(
        "-o", "--output", help="write |a - b| (mean over RGB) as an image; black where not compared"
    )


def main(argv: Sequence[str] | None = None) -> int:
    # A crash inside the OpenGL driver kills the process; the fault handler still prints the
    # stack, whose innermost frame names the shader files being compiled (gl/program.py).
    if not faulthandler.is_enabled() and sys.stderr is not None:
        faulthandler.enable()
    args_list = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in args_list
    if debug:  # accepted anywhere on the line, not only before the command
        args_list = ["--debug", *(a for a in args_list if a != "--debug")]
    try:
        parser = build_parser()
        args = parser.parse_args(_attach_negative_values(parser, args_list))
        if args.command is None:
            parser.print_help()
            return 0
        from shaderworks.cli import commands

        with warnings.catch_warnings(), _terminate_as_interrupt():
            warnings.simplefilter("always")
            warnings.showwarning = _show_warning
            return int(getattr(commands, "cmd_" + args.command.replace("-", "_"))(args) or 0)
    except ShaderworksError as exc:
        if debug:
            raise
        _print_error(exc)
        return EXIT_USER_ERROR
    except Terminated:
        print("terminated (SIGTERM): the output was not written", file=sys.stderr)
        return 128 + signal.SIGTERM
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # `shaderworks doctor | head`: the reader left, nothing is wrong
        sys.stderr.close()
        return 0


class Terminated(KeyboardInterrupt):
    """SIGTERM arrived: unwinds like Ctrl-C, so every atomic write removes its temp."""


@contextlib.contextmanager
def _terminate_as_interrupt() -> Iterator[None]:
    """Treat SIGTERM (``kill PID``, a job scheduler, a closing terminal session) like Ctrl-C
    while a command runs: Python's default would end the process at once and leave the
    hidden temp of a half-written output behind (until the next run cleans it)."""
    if threading.current_thread() is not threading.main_thread():
        yield  # signal handlers can be set only in the main thread
        return

    def handler(signum: int, frame: object) -> None:
        raise Terminated

    previous = signal.signal(signal.SIGTERM, handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


_NEGATIVE_VALUE = re.compile(r"-(\d|\.\d|inf|nan)", re.IGNORECASE)


def _value_options(parser: argparse.ArgumentParser) -> set[str]:
    """The option strings of every option (of every command) that takes a value."""
    found: set[str] = set()
    for action in parser._actions:  # argparse has no public accessor
        if isinstance(action, argparse._SubParsersAction):
            for sub in action.choices.values():
                found |= _value_options(sub)
        elif action.option_strings and action.nargs != 0:
            found.update(action.option_strings)
    return found


def _attach_negative_values(parser: argparse.ArgumentParser, argv: list[str]) -> list[str]:
    """``--size -5x5`` as ``--size=-5x5``: argparse takes ``-5x5`` for an unknown option and
    answers "expected one argument"; attached, the option's own check names the bad value."""
    options = _value_options(parser)
    result: list[str] = []
    i = 0
    while i < len(argv):
        token = argv[i]
        following = argv[i + 1] if i + 1 < len(argv) else None
        if token in options and following is not None and _NEGATIVE_VALUE.match(following):
            result.append(f"{token}={following}" if token.startswith("--") else token + following)
            i += 2
            continue
        result.append(token)
        i += 1
    return result


def _print_error(exc: ShaderworksError) -> None:
    from rich.console import Console

    console = Console(stderr=True, highlight=False, soft_wrap=True)
    text = str(exc)
    console.print(f"[bold red]error:[/] {_escape(text)}")


def _escape(text: str) -> str:
    from rich.markup import escape

    return escape(text)


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:  # noqa: ANN001
    print(f"warning: {message}", file=sys.stderr)


if __name__ == "__main__":
    sys.exit(main())


__all__ = ["main", "parse_size", "build_parser"]
