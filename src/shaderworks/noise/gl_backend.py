"""Evaluate GLSL library functions in bulk through the pipeline, for arrays and grids.

``evaluate`` runs a GLSL expression at arbitrary points (uploaded as a float texture) and
``evaluate_grid`` on a regular 2D or 3D grid whose coordinates the shader computes itself
(nothing uploaded: the fast path). Both render into float targets and read them back.

Each fragment evaluates up to four samples and writes them into the channels of one texel
(``PACK``): llvmpipe's cost per fragment (rasterisation, tile writes) is then paid once per
four samples, which doubles the throughput of a Perlin grid. The texel layout is chosen so
that the read-back bytes are already in the caller's row-major order.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from contextlib import AbstractContextManager
from typing import Any

import numpy as np

from shaderworks.errors import InputError
from shaderworks.gl.draw import PassState, draw
from shaderworks.gl.program import build_program, request_from
from shaderworks.gl.session import session
from shaderworks.gl.targets import MAX_SIZE, RenderTarget, leased_target
from shaderworks.gl.textures import data_texture
from shaderworks.glsl.source import ShaderSource
from shaderworks.noise.glsl_call import GLSLCall
from shaderworks.scene.mesh import load_mesh

_VEC = {1: "float", 2: "vec2", 3: "vec3", 4: "vec4"}
_SWIZZLE = {1: ".x", 2: ".xy", 3: ".xyz", 4: ""}
_WIDTH = 2048  # texels per row of the coordinate texture and of point targets
_STATE = PassState(clear=None, clear_depth=False, depth_test=False, depth_write=False)
_FORMATS = {1: "r32f", 2: "rg32f", 4: "rgba32f"}

_TO_VEC4 = """
vec4 sw_out(float v) { return vec4(v, 0.0, 0.0, 0.0); }
vec4 sw_out(vec2 v) { return vec4(v, 0.0, 0.0); }
vec4 sw_out(vec3 v) { return vec4(v, 0.0); }
vec4 sw_out(vec4 v) { return v; }
"""

_POINTS_MAIN = """
uniform sampler2D sw_coords;  // PACK consecutive texels hold the PACK points of a fragment
void main()
{
    ivec2 texel = ivec2(gl_FragCoord.xy);
@SAMPLES@
    sw_result = @COMBINE@;
}
"""

_GRID_MAIN = """
uniform vec3 sw_origin;   // coordinate of the first sample
uniform vec3 sw_step;     // spacing between samples along x, y, z
uniform int sw_rows;      // rows per z slice (3D grids stack slices vertically)
void main()
{
    ivec2 texel = ivec2(gl_FragCoord.xy);
    int slice = texel.y / sw_rows;
    int row = texel.y - slice * sw_rows;
@SAMPLES@
    sw_result = @COMBINE@;
}
"""


def packing(outputs: int, width: int) -> int:
    """Samples per fragment: as many as fit in a texel's four channels and divide ``width``."""
    for pack in (4, 2, 1):
        if pack * outputs <= 4 and width % pack == 0 and (outputs != 3 or pack == 1):
            return pack
    return 1


def _fragment(
    main: str,
    samples: str,
    expression: str,
    dimension: int,
    outputs: int,
    pack: int,
    includes: Sequence[str],
    declarations: str,
) -> str:
    channels = 4 if outputs == 3 else pack * outputs
    result_type = _VEC[channels]
    swizzle = _SWIZZLE[outputs]
    parts = [f"sw_eval(p{k}){swizzle}" for k in range(pack)]
    combine = parts[0] if pack == 1 and outputs != 3 else f"{result_type}({', '.join(parts)})"
    if outputs == 3:
        combine = "vec4(sw_eval(p0).xyz, 0.0)"
    return (
        "#version 330 core\n"
        + "".join(f"#include <shaderworks/{name}>\n" for name in includes)
        + _TO_VEC4
        + declarations
        + "\n"
        + f"layout(location = 0) out {result_type} sw_result;\n"
        + f"vec4 sw_eval({_VEC[dimension]} p) {{ return sw_out({expression}); }}\n"
        + main.replace("@SAMPLES@", samples).replace("@COMBINE@", combine)
    )


def _point_samples(dimension: int, pack: int) -> str:
    components = "xyzw"[:dimension]
    lines = []
    for k in range(pack):
        fetch = f"texelFetch(sw_coords, ivec2(texel.x * {pack} + {k}, texel.y), 0)"
        lines.append(f"    {_VEC[dimension]} p{k} = {fetch}.{components};")
    return "\n".join(lines)


def _grid_samples(dimension: int, pack: int) -> str:
    lines = []
    for k in range(pack):
        c = f"sw_origin + vec3(float(texel.x * {pack} + {k}), float(row), float(slice)) * sw_step"
        lines.append(f"    vec3 c{k} = {c};")
        lines.append(f"    {_VEC[dimension]} p{k} = c{k}.{'xyz'[:dimension]};")
    return "\n".join(lines)


def _program(fragment: str, defines: Mapping[str, object] | None):  # noqa: ANN202
    request = request_from(
        fragment=ShaderSource(text=fragment, name="<noise evaluation>"), defines=defines
    )
    return build_program(request)


def _target(size: tuple[int, int], channels: int) -> AbstractContextManager[RenderTarget]:
    """A float target leased from the GL session for one evaluation (then reused)."""
    return leased_target(size, (("result", _FORMATS[channels]),), False, "noise")


def _run(
    fragment: str,
    size: tuple[int, int],
    channels: int,
    uniforms: Mapping[str, object],
    defines: Mapping[str, object] | None,
    textures: Mapping[str, object] | None = None,
    out: np.ndarray | None = None,
) -> np.ndarray:
    """Draw one fullscreen pass and read the target back as float32 (rows, texels*channels),
    into ``out`` (C-contiguous float32 of that many values) when given."""
    compiled = _program(fragment, defines)
    # our own sw_* uniforms may be optimised away (an expression that ignores p.y): skip them
    uniforms = {
        k: v for k, v in uniforms.items() if not k.startswith("sw_") or k in compiled.uniforms
    }
    with _target(size, channels) as target:
        draw(
            compiled,
            load_mesh("quad"),
            "triangles",
            target,
            _STATE,
            matrices=None,
            uniforms=dict(uniforms),
            # moderngl textures from data_texture; noise/ may not import moderngl to say so
            textures=dict(textures or {}),  # type: ignore[arg-type]
            place="uniforms",
        )
        width, height = size
        if out is None:
            out = np.empty((height, width * channels), dtype=np.float32)
        # straight into the caller's array: no bytes object, no copy out of it
        target.framebuffer.read_into(out, components=channels, dtype="f4")
    return out.reshape(height, width * channels)


def _coordinates(points: np.ndarray, size: tuple[int, int]) -> Any:
    """The coordinate texture of ``size`` (rows, texels) holding ``points`` row-major, one
    texel a point: one texture per size and dimension, kept in the session's texture cache
    and rewritten in place (no allocation per call). Texels past the last point keep what
    an earlier call left there; their results are never read."""
    rows, texels = size
    count, dimension = points.shape
    key = ("noise point coordinates", rows, texels, dimension)
    cache = session().textures
    texture = cache.get(key)
    if texture is None:
        texture = data_texture(np.zeros((rows, texels, dimension), dtype=np.float32))
        cache.put(key, texture, rows * texels * dimension * 4)
    full = count // texels
    if full:  # whole rows straight from the caller's array
        texture.write(points[: full * texels], viewport=(0, 0, texels, full))
    if count > full * texels:
        last = np.zeros((texels, dimension), dtype=np.float32)
        last[: count - full * texels] = points[full * texels :]
        texture.write(last, viewport=(0, full, texels, 1))
    return texture


def evaluate_call(call: GLSLCall, points: np.ndarray) -> np.ndarray:
    """:func:`evaluate` for a library function's :class:`GLSLCall`."""
    return evaluate(
        call.expression,
        points,
        includes=call.includes,
        outputs=call.outputs,
        uniforms=call.uniforms,
        defines=call.defines,
        declarations=call.declarations,
    )


def evaluate_call_grid(call: GLSLCall, shape: Sequence[int], **grid: Sequence[float]) -> np.ndarray:
    """:func:`evaluate_grid` for a library function's :class:`GLSLCall`."""
    return evaluate_grid(
        call.expression,
        shape,
        includes=call.includes,
        outputs=call.outputs,
        uniforms=call.uniforms,
        defines=call.defines,
        declarations=call.declarations,
        **grid,
    )


def evaluate(
    expression: str,
    points: np.ndarray,
    *,
    includes: Sequence[str] = (),
    outputs: int = 1,
    uniforms: Mapping[str, object] | None = None,
    defines: Mapping[str, object] | None = None,
    declarations: str = "",
) -> np.ndarray:
    """Evaluate ``expression`` (GLSL, of ``p``: float/vec2/vec3/vec4) at each row of ``points``.

    ``points`` is (N, d) or (N,) for d = 1; returns float32 (N, outputs) (or (N,) when
    ``outputs`` is 1). ``includes`` are library files such as ``"noise/perlin_noise.glsl"``.
    """
    pts = np.ascontiguousarray(points, dtype=np.float32)
    if pts.ndim == 1:
        pts = pts[:, None]
    if pts.ndim != 2:
        raise InputError(
            f"points must be an (N, d) array (or (N,) for d = 1), got shape {pts.shape}",
            place="points",
        )
    count, dimension = pts.shape
    if not 1 <= dimension <= 4:
        raise InputError(f"points must have 1 to 4 coordinates each, got {dimension}")
    if not 1 <= outputs <= 4:
        raise InputError(f"outputs must be 1 to 4, got {outputs}")
    if count == 0:
        return np.zeros((0,) if outputs == 1 else (0, outputs), dtype=np.float32)
    pack = packing(outputs, 4)
    texels = -(-count // pack)
    width = min(texels, _WIDTH)
    height = -(-texels // width)
    if height > MAX_SIZE:
        raise InputError(f"too many points ({count}); evaluate at most {_WIDTH * MAX_SIZE * pack}")
    coords = _coordinates(pts, (height, width * pack))
    channels = 4 if outputs == 3 else pack * outputs
    fragment = _fragment(
        _POINTS_MAIN,
        _point_samples(dimension, pack),
        expression,
        dimension,
        outputs,
        pack,
        includes,
        declarations,
    )
    per_sample = 4 if outputs == 3 else outputs
    # the caller's result itself: read back into, then returned as a view of it (the texels
    # past the last point only pad the last row)
    data = np.empty(height * width * pack * per_sample, dtype=np.float32)
    _run(fragment, (width, height), channels, uniforms or {}, defines, {"sw_coords": coords}, data)
    result = data.reshape(-1, per_sample)[:count, :outputs]
    if outputs == 1:
        return result[:, 0]
    return result if per_sample == outputs else result.copy()


def evaluate_grid(
    expression: str,
    shape: Sequence[int],
    *,
    origin: Sequence[float] = (0.0, 0.0, 0.0),
    step: Sequence[float] = (1.0, 1.0, 1.0),
    includes: Sequence[str] = (),
    outputs: int = 1,
    uniforms: Mapping[str, object] | None = None,
    defines: Mapping[str, object] | None = None,
    declarations: str = "",
) -> np.ndarray:
    """Evaluate on a grid: ``shape`` is (H, W) or (D, H, W); sample (k, i, j) sits at
    ``origin + (j, i, k) * step``. Returns float32 of ``shape`` (+ (outputs,) if > 1).
    """
    dims = tuple(int(s) for s in shape)
    if len(dims) not in (2, 3) or min(dims) < 1:
        raise InputError(f"grid shape must be (H, W) or (D, H, W) of positive sizes, got {shape}")
    if not 1 <= outputs <= 4:
        raise InputError(f"outputs must be 1 to 4, got {outputs}")
    depth, height, width = (1, *dims) if len(dims) == 2 else dims
    pack = packing(outputs, width)
    if width // pack > MAX_SIZE or height * depth > MAX_SIZE:
        raise InputError(f"grid {shape} is too large for one pass (at most {MAX_SIZE} per side)")
    dimension = len(dims)
    fragment = _fragment(
        _GRID_MAIN,
        _grid_samples(dimension, pack),
        expression,
        dimension,
        outputs,
        pack,
        includes,
        declarations,
    )
    origin3 = tuple(float(v) for v in (*origin, 0.0, 0.0, 0.0)[:3])
    step3 = tuple(float(v) for v in (*step, 1.0, 1.0, 1.0)[:3])
    channels = 4 if outputs == 3 else pack * outputs
    grid_uniforms = {"sw_origin": origin3, "sw_step": step3, "sw_rows": height}
    data = _run(
        fragment,
        (width // pack, height * depth),
        channels,
        {**(uniforms or {}), **grid_uniforms},
        defines,
    )
    per_sample = 4 if outputs == 3 else outputs
    result = data.reshape(depth, height, width, per_sample)[..., :outputs]
    if len(dims) == 2:
        result = result[0]
    return result[..., 0] if outputs == 1 else result
