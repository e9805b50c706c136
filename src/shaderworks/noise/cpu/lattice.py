"""Numba kernels of the lattice noises: value, Perlin (plain and periodic) and simplex
(plain and periodic, with analytic gradients), in 1D-4D.

Each kernel is the float32 arithmetic of its NumPy twin (``value_noise.py``,
``perlin_noise.py``, ``simplex_noise.py``) written in the same order, per point, with the same
uint32 hashes, run over the points in parallel (``prange``). Value and Perlin noise use
``fastmath`` (their cells come from the input alone, so it only changes float rounding, ~1e-7);
simplex noise does not (reassociating the skew could pick another simplex). The public
wrappers check the options with the twins' own checks, so errors are the same too.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numba import njit, prange

from shaderworks.noise import perlin_noise as _perlin
from shaderworks.noise import simplex_noise as _simplex
from shaderworks.noise.cpu import register
from shaderworks.noise.value_noise import (
    INTERPOLATIONS,
    check_choice,
    check_seed,
    coordinates,
    state_offset,
)

F32 = np.float32
U32 = np.uint32
_A = np.uint32(1664525)
_C = np.uint32(1013904223)
_M1 = np.uint32(747796405)
_D1 = np.uint32(2891336453)
_S16 = np.uint32(16)
_ONE = np.float32(1.0)
_ZERO = np.float32(0.0)
_HALF = np.float32(0.5)
_TO_SIGNED = np.float32(2.0 / 16777216.0)
_SLOPE = np.float32(2.0 / 15.0)
_MASK = np.int64(0xFFFFFFFF)
# fastmath for value and Perlin noise only: their cells come from floor(input) alone, so
# reordered float arithmetic moves values by float rounding (~1e-7), never to another cell.
# Simplex noise picks its simplex from skewed sums and stays exact (no fastmath).
_FAST = True

# --- hashes from per-axis linear states (value_noise.hash_states, one point at a time)


@njit(inline="always", cache=True)
def _h1(s: Any) -> Any:
    word = np.uint32(((s >> np.uint32((s >> np.uint32(28)) + np.uint32(4))) ^ s) * U32(277803737))
    return np.uint32(word ^ (word >> np.uint32(22)))


@njit(inline="always", cache=True)
def _h2(sx: Any, sy: Any) -> Any:
    x = np.uint32(sx + sy * _A)
    y = np.uint32(sy + x * _A)
    x = np.uint32(x ^ (x >> _S16))
    y = np.uint32(y ^ (y >> _S16))
    x = np.uint32(x + y * _A)
    return np.uint32(x ^ (x >> _S16))


@njit(inline="always", cache=True)
def _h3(sx: Any, sy: Any, sz: Any) -> Any:
    x = np.uint32(sx + sy * sz)
    y = np.uint32(sy + sz * x)
    z = np.uint32(sz + x * y)
    x = np.uint32(x ^ (x >> _S16))
    y = np.uint32(y ^ (y >> _S16))
    z = np.uint32(z ^ (z >> _S16))
    return np.uint32(x + y * z)


@njit(inline="always", cache=True)
def _h4(sx: Any, sy: Any, sz: Any, sw: Any) -> Any:
    x = np.uint32(sx + sy * sw)
    y = np.uint32(sy + sz * x)
    z = np.uint32(sz + x * y)
    w = np.uint32(sw + y * z)
    x = np.uint32(x ^ (x >> _S16))
    y = np.uint32(y ^ (y >> _S16))
    w = np.uint32(w ^ (w >> _S16))
    return np.uint32(x + y * w)


@njit(inline="always", cache=True)
def _u32(cell_f: Any) -> Any:
    """uint(int(floor value)): two's complement, as GLSL and the twins."""
    return np.uint32(np.int64(cell_f) & _MASK)


@njit(inline="always", cache=True)
def _axis(coord: Any, mul: Any, add: Any, period: Any) -> tuple[Any, Any, Any]:
    """(fract, low state, high state) of one axis (value_noise.lattice_axis); period 0 = none."""
    cell_f = np.floor(coord)
    frac = np.float32(coord - cell_f)
    cell = np.int64(cell_f)
    if period == 0:
        low = np.uint32(np.uint32(cell & _MASK) * mul + add)
        return frac, low, np.uint32(low + mul)
    c0 = cell % period
    c1 = c0 + 1
    if c1 == period:
        c1 = 0
    low = np.uint32(np.uint32(c0 & _MASK) * mul + add)
    return frac, low, np.uint32(np.uint32(c1 & _MASK) * mul + add)


@njit(inline="always", cache=True)
def _lerp(a: Any, b: Any, t: Any) -> Any:
    return np.float32(a + t * (b - a))


@njit(inline="always", cache=True)
def _signed(h: Any) -> Any:
    return np.float32(np.float32(h >> np.uint32(8)) * _TO_SIGNED - _ONE)


@njit(inline="always", cache=True)
def _fade(t: Any, mode: int) -> Any:
    """0: value noise's cubic, 1: linear, 2: Perlin's quintic, 3: Perlin's cubic."""
    if mode == 0:
        return np.float32(t * t * (np.float32(3.0) - np.float32(2.0) * t))
    if mode == 1:
        return t
    if mode == 2:
        return np.float32(
            t * t * t * (t * (t * np.float32(6.0) - np.float32(15.0)) + np.float32(10.0))
        )
    return np.float32((t * np.float32(-2.0) + np.float32(3.0)) * (t * t))


# --- value noise


@njit(parallel=True, fastmath=_FAST, cache=True)
def _value1(x, out, mul, add, mode):
    for i in prange(out.size):
        fx, lx, hx = _axis(x[i], mul, add, 0)
        u = _fade(fx, mode)
        out[i] = _lerp(_signed(_h1(lx)), _signed(_h1(hx)), u)


@njit(parallel=True, fastmath=_FAST, cache=True)
def _value2(x, y, out, mul, add, mode):
    for i in prange(out.size):
        fx, lx, hx = _axis(x[i], mul, add, 0)
        fy, ly, hy = _axis(y[i], mul, add, 0)
        u = _fade(fx, mode)
        v = _fade(fy, mode)
        a = _lerp(_signed(_h2(lx, ly)), _signed(_h2(hx, ly)), u)
        b = _lerp(_signed(_h2(lx, hy)), _signed(_h2(hx, hy)), u)
        out[i] = _lerp(a, b, v)


@njit(parallel=True, fastmath=_FAST, cache=True)
def _value3(x, y, z, out, mul, add, mode):
    for i in prange(out.size):
        fx, lx, hx = _axis(x[i], mul, add, 0)
        fy, ly, hy = _axis(y[i], mul, add, 0)
        fz, lz, hz = _axis(z[i], mul, add, 0)
        u = _fade(fx, mode)
        v = _fade(fy, mode)
        t = _fade(fz, mode)
        a = _lerp(_signed(_h3(lx, ly, lz)), _signed(_h3(hx, ly, lz)), u)
        b = _lerp(_signed(_h3(lx, hy, lz)), _signed(_h3(hx, hy, lz)), u)
        c = _lerp(_signed(_h3(lx, ly, hz)), _signed(_h3(hx, ly, hz)), u)
        d = _lerp(_signed(_h3(lx, hy, hz)), _signed(_h3(hx, hy, hz)), u)
        out[i] = _lerp(_lerp(a, b, v), _lerp(c, d, v), t)


@njit(inline="always", cache=True)
def _value4_cube(lx, hx, ly, hy, lz, hz, sw, u, v, t):
    a = _lerp(_signed(_h4(lx, ly, lz, sw)), _signed(_h4(hx, ly, lz, sw)), u)
    b = _lerp(_signed(_h4(lx, hy, lz, sw)), _signed(_h4(hx, hy, lz, sw)), u)
    c = _lerp(_signed(_h4(lx, ly, hz, sw)), _signed(_h4(hx, ly, hz, sw)), u)
    d = _lerp(_signed(_h4(lx, hy, hz, sw)), _signed(_h4(hx, hy, hz, sw)), u)
    return _lerp(_lerp(a, b, v), _lerp(c, d, v), t)


@njit(parallel=True, fastmath=_FAST, cache=True)
def _value4(x, y, z, w, out, mul, add, mode):
    for i in prange(out.size):
        fx, lx, hx = _axis(x[i], mul, add, 0)
        fy, ly, hy = _axis(y[i], mul, add, 0)
        fz, lz, hz = _axis(z[i], mul, add, 0)
        fw, lw, hw = _axis(w[i], mul, add, 0)
        u = _fade(fx, mode)
        v = _fade(fy, mode)
        t = _fade(fz, mode)
        s = _fade(fw, mode)
        low = _value4_cube(lx, hx, ly, hy, lz, hz, lw, u, v, t)
        high = _value4_cube(lx, hx, ly, hy, lz, hz, hw, u, v, t)
        out[i] = _lerp(low, high, s)


# --- Perlin noise

_G2 = np.ascontiguousarray(_perlin.GRADIENTS[2])
_G3 = np.ascontiguousarray(_perlin.GRADIENTS[3])
_G4 = np.ascontiguousarray(_perlin.GRADIENTS[4])


@njit(inline="always", cache=True)
def _ramp1(h, dx):
    return np.float32(np.float32(np.float32(h >> np.uint32(28)) - np.float32(7.5)) * _SLOPE * dx)


@njit(inline="always", cache=True)
def _ramp2(h, dx, dy):
    k = h >> np.uint32(28)
    return np.float32(_G2[k, 0] * dx + _G2[k, 1] * dy)


@njit(inline="always", cache=True)
def _ramp3(h, dx, dy, dz):
    k = ((h >> np.uint32(16)) * np.uint32(12)) >> np.uint32(16)
    return np.float32(_G3[k, 0] * dx + _G3[k, 1] * dy + _G3[k, 2] * dz)


@njit(inline="always", cache=True)
def _ramp4(h, dx, dy, dz, dw):
    k = h >> np.uint32(27)
    return np.float32(_G4[k, 0] * dx + _G4[k, 1] * dy + _G4[k, 2] * dz + _G4[k, 3] * dw)


@njit(parallel=True, fastmath=_FAST, cache=True)
def _perlin1(x, out, mul, add, mode, scale):
    for i in prange(out.size):
        fx, lx, hx = _axis(x[i], mul, add, 0)
        u = _fade(fx, mode)
        r = _lerp(_ramp1(_h1(lx), fx), _ramp1(_h1(hx), fx - _ONE), u)
        out[i] = r * scale


@njit(parallel=True, fastmath=_FAST, cache=True)
def _perlin2(x, y, out, mul, add, mode, scale, px, py):
    for i in prange(out.size):
        fx, lx, hx = _axis(x[i], mul, add, px)
        fy, ly, hy = _axis(y[i], mul, add, py)
        gx = fx - _ONE
        gy = fy - _ONE
        u = _fade(fx, mode)
        v = _fade(fy, mode)
        a = _lerp(_ramp2(_h2(lx, ly), fx, fy), _ramp2(_h2(hx, ly), gx, fy), u)
        b = _lerp(_ramp2(_h2(lx, hy), fx, gy), _ramp2(_h2(hx, hy), gx, gy), u)
        out[i] = _lerp(a, b, v) * scale


@njit(parallel=True, fastmath=_FAST, cache=True)
def _perlin3(x, y, z, out, mul, add, mode, scale, px, py, pz):
    for i in prange(out.size):
        fx, lx, hx = _axis(x[i], mul, add, px)
        fy, ly, hy = _axis(y[i], mul, add, py)
        fz, lz, hz = _axis(z[i], mul, add, pz)
        gx = fx - _ONE
        gy = fy - _ONE
        gz = fz - _ONE
        u = _fade(fx, mode)
        v = _fade(fy, mode)
        t = _fade(fz, mode)
        a = _lerp(_ramp3(_h3(lx, ly, lz), fx, fy, fz), _ramp3(_h3(hx, ly, lz), gx, fy, fz), u)
        b = _lerp(_ramp3(_h3(lx, hy, lz), fx, gy, fz), _ramp3(_h3(hx, hy, lz), gx, gy, fz), u)
        c = _lerp(_ramp3(_h3(lx, ly, hz), fx, fy, gz), _ramp3(_h3(hx, ly, hz), gx, fy, gz), u)
        d = _lerp(_ramp3(_h3(lx, hy, hz), fx, gy, gz), _ramp3(_h3(hx, hy, hz), gx, gy, gz), u)
        out[i] = _lerp(_lerp(a, b, v), _lerp(c, d, v), t) * scale


@njit(inline="always", cache=True)
def _perlin4_cube(lx, hx, ly, hy, lz, hz, sw, fx, fy, fz, dw, u, v, t):
    gx = fx - _ONE
    gy = fy - _ONE
    gz = fz - _ONE
    a = _lerp(
        _ramp4(_h4(lx, ly, lz, sw), fx, fy, fz, dw), _ramp4(_h4(hx, ly, lz, sw), gx, fy, fz, dw), u
    )
    b = _lerp(
        _ramp4(_h4(lx, hy, lz, sw), fx, gy, fz, dw), _ramp4(_h4(hx, hy, lz, sw), gx, gy, fz, dw), u
    )
    c = _lerp(
        _ramp4(_h4(lx, ly, hz, sw), fx, fy, gz, dw), _ramp4(_h4(hx, ly, hz, sw), gx, fy, gz, dw), u
    )
    d = _lerp(
        _ramp4(_h4(lx, hy, hz, sw), fx, gy, gz, dw), _ramp4(_h4(hx, hy, hz, sw), gx, gy, gz, dw), u
    )
    return _lerp(_lerp(a, b, v), _lerp(c, d, v), t)


@njit(parallel=True, fastmath=_FAST, cache=True)
def _perlin4(x, y, z, w, out, mul, add, mode, scale):
    for i in prange(out.size):
        fx, lx, hx = _axis(x[i], mul, add, 0)
        fy, ly, hy = _axis(y[i], mul, add, 0)
        fz, lz, hz = _axis(z[i], mul, add, 0)
        fw, lw, hw = _axis(w[i], mul, add, 0)
        u = _fade(fx, mode)
        v = _fade(fy, mode)
        t = _fade(fz, mode)
        s = _fade(fw, mode)
        low = _perlin4_cube(lx, hx, ly, hy, lz, hz, lw, fx, fy, fz, fw, u, v, t)
        high = _perlin4_cube(lx, hx, ly, hy, lz, hz, hw, fx, fy, fz, fw - _ONE, u, v, t)
        out[i] = _lerp(low, high, s) * scale


# --- simplex noise (simplex_noise._corner_sum and the _block functions, one point at a time)

_T1 = np.ascontiguousarray(_simplex.GRADIENTS[1][:, 0])
_T2 = np.ascontiguousarray(_simplex.GRADIENTS[2])
_T3 = np.ascontiguousarray(_simplex.GRADIENTS[3])
_T4 = np.ascontiguousarray(_simplex.GRADIENTS[4])
_F2, _G2S = np.float32(0.36602542), np.float32(0.21132487)
_F3, _G3S = np.float32(1.0 / 3.0), np.float32(1.0 / 6.0)
_F4, _G4S = np.float32(0.309017), np.float32(0.1381966)
_R2 = np.float32(0.5)
_R2P = np.float32(0.8)
_EIGHT = np.float32(8.0)


@njit(inline="always", cache=True)
def _falloff(r2, radius2):
    """(w^4, 8 w^3) of w = max(R2 - r^2, 0)."""
    w = np.float32(radius2 - r2)
    if w < _ZERO:
        w = _ZERO
    w2 = np.float32(w * w)
    return np.float32(w2 * w2), np.float32(w2 * w)


@njit(inline="always", cache=True)
def _corner2(cx, cy, x0, y0, radius2):
    k = _h2(np.uint32(cx * _A + _C), np.uint32(cy * _A + _C)) >> np.uint32(28)
    gx = _T2[k, 0]
    gy = _T2[k, 1]
    w4, w3 = _falloff(np.float32(x0 * x0 + y0 * y0), radius2)
    d = np.float32(gx * x0 + gy * y0)
    w3d8 = np.float32(w3 * d * _EIGHT)
    return (
        np.float32(w4 * d),
        np.float32(w4 * gx - w3d8 * x0),
        np.float32(w4 * gy - w3d8 * y0),
    )


@njit(inline="always", cache=True)
def _corner3(cx, cy, cz, x0, y0, z0, radius2):
    k = _h3(np.uint32(cx * _A + _C), np.uint32(cy * _A + _C), np.uint32(cz * _A + _C))
    k = k >> np.uint32(27)
    gx = _T3[k, 0]
    gy = _T3[k, 1]
    gz = _T3[k, 2]
    w4, w3 = _falloff(np.float32(x0 * x0 + y0 * y0 + z0 * z0), radius2)
    d = np.float32(gx * x0 + gy * y0 + gz * z0)
    w3d8 = np.float32(w3 * d * _EIGHT)
    return (
        np.float32(w4 * d),
        np.float32(w4 * gx - w3d8 * x0),
        np.float32(w4 * gy - w3d8 * y0),
        np.float32(w4 * gz - w3d8 * z0),
    )


@njit(inline="always", cache=True)
def _corner4(cx, cy, cz, cw, x0, y0, z0, w0, radius2):
    k = _h4(
        np.uint32(cx * _A + _C),
        np.uint32(cy * _A + _C),
        np.uint32(cz * _A + _C),
        np.uint32(cw * _A + _C),
    )
    k = k >> np.uint32(27)
    gx = _T4[k, 0]
    gy = _T4[k, 1]
    gz = _T4[k, 2]
    gw = _T4[k, 3]
    w4, w3 = _falloff(np.float32(x0 * x0 + y0 * y0 + z0 * z0 + w0 * w0), radius2)
    d = np.float32(gx * x0 + gy * y0 + gz * z0 + gw * w0)
    w3d8 = np.float32(w3 * d * _EIGHT)
    return (
        np.float32(w4 * d),
        np.float32(w4 * gx - w3d8 * x0),
        np.float32(w4 * gy - w3d8 * y0),
        np.float32(w4 * gz - w3d8 * z0),
        np.float32(w4 * gw - w3d8 * w0),
    )


@njit(parallel=True, cache=True)
def _simplex1(x, out, grad, seed_mix, scale, want):
    for p in prange(out.size):
        fi = np.floor(x[p])
        x0 = np.float32(x[p] - fi)
        x1 = np.float32(x0 - _ONE)
        c = np.uint32(_u32(fi) + seed_mix)
        value = _ZERO
        slope = _ZERO
        for corner in range(2):
            xk = x0 if corner == 0 else x1
            k = _h1(np.uint32((c + np.uint32(corner)) * _M1 + _D1)) >> np.uint32(28)
            g = _T1[k]
            w4, w3 = _falloff(np.float32(xk * xk), _ONE)
            d = np.float32(g * xk)
            value += np.float32(w4 * d)
            slope += np.float32(w4 * g - np.float32(w3 * d * _EIGHT) * xk)
        out[p] = value * scale
        if want:
            grad[p, 0] = slope * scale


@njit(inline="always", cache=True)
def _store2(out, grad, p, want, scale, a, b, c):
    out[p] = np.float32(a[0] + b[0] + c[0]) * scale
    if want:
        grad[p, 0] = np.float32(a[1] + b[1] + c[1]) * scale
        grad[p, 1] = np.float32(a[2] + b[2] + c[2]) * scale


@njit(parallel=True, cache=True)
def _simplex2(x, y, out, grad, seed_mix, scale, want):
    for p in prange(out.size):
        s = np.float32((x[p] + y[p]) * _F2)
        i = np.floor(np.float32(x[p] + s))
        j = np.floor(np.float32(y[p] + s))
        t = np.float32((i + j) * _G2S)
        x0 = np.float32(x[p] - i + t)
        y0 = np.float32(y[p] - j + t)
        first = x0 > y0
        i1 = _ONE if first else _ZERO
        j1 = _ONE - i1
        ci = np.uint32(_u32(i) + seed_mix)
        cj = np.uint32(_u32(j) + seed_mix)
        a = _corner2(ci, cj, x0, y0, _R2)
        b = _corner2(
            np.uint32(ci + np.uint32(first)),
            np.uint32(cj + np.uint32(not first)),
            np.float32(x0 - i1 + _G2S),
            np.float32(y0 - j1 + _G2S),
            _R2,
        )
        g = np.float32(0.42264974)
        c = _corner2(
            np.uint32(ci + np.uint32(1)),
            np.uint32(cj + np.uint32(1)),
            np.float32(x0 - _ONE + g),
            np.float32(y0 - _ONE + g),
            _R2,
        )
        _store2(out, grad, p, want, scale, a, b, c)


@njit(inline="always", cache=True)
def _ranks3(a, b, c):
    ra = np.int64(0)
    rb = np.int64(0)
    rc = np.int64(0)
    if a >= b:
        ra += 1
    else:
        rb += 1
    if a >= c:
        ra += 1
    else:
        rc += 1
    if b >= c:
        rb += 1
    else:
        rc += 1
    return ra, rb, rc


@njit(inline="always", cache=True)
def _store3(out, grad, p, want, scale, a, b, c, d):
    out[p] = np.float32(a[0] + b[0] + c[0] + d[0]) * scale
    if want:
        grad[p, 0] = np.float32(a[1] + b[1] + c[1] + d[1]) * scale
        grad[p, 1] = np.float32(a[2] + b[2] + c[2] + d[2]) * scale
        grad[p, 2] = np.float32(a[3] + b[3] + c[3] + d[3]) * scale


@njit(parallel=True, cache=True)
def _simplex3(x, y, z, out, grad, seed_mix, scale, want):
    for p in prange(out.size):
        s = np.float32((x[p] + y[p] + z[p]) * _F3)
        i = np.floor(np.float32(x[p] + s))
        j = np.floor(np.float32(y[p] + s))
        k = np.floor(np.float32(z[p] + s))
        t = np.float32((i + j + k) * _G3S)
        x0 = np.float32(x[p] - i + t)
        y0 = np.float32(y[p] - j + t)
        z0 = np.float32(z[p] - k + t)
        ra, rb, rc = _ranks3(x0, y0, z0)
        ci = np.uint32(_u32(i) + seed_mix)
        cj = np.uint32(_u32(j) + seed_mix)
        ck = np.uint32(_u32(k) + seed_mix)
        a1, b1, c1 = np.uint32(ra >= 2), np.uint32(rb >= 2), np.uint32(rc >= 2)
        a2, b2, c2 = np.uint32(ra >= 1), np.uint32(rb >= 1), np.uint32(rc >= 1)
        third = np.float32(0.33333334)
        one = np.uint32(1)
        ca = _corner3(ci, cj, ck, x0, y0, z0, _R2)
        cb = _corner3(
            np.uint32(ci + a1),
            np.uint32(cj + b1),
            np.uint32(ck + c1),
            np.float32(x0 - np.float32(a1) + _G3S),
            np.float32(y0 - np.float32(b1) + _G3S),
            np.float32(z0 - np.float32(c1) + _G3S),
            _R2,
        )
        cc = _corner3(
            np.uint32(ci + a2),
            np.uint32(cj + b2),
            np.uint32(ck + c2),
            np.float32(x0 - np.float32(a2) + third),
            np.float32(y0 - np.float32(b2) + third),
            np.float32(z0 - np.float32(c2) + third),
            _R2,
        )
        cd = _corner3(
            np.uint32(ci + one),
            np.uint32(cj + one),
            np.uint32(ck + one),
            np.float32(x0 - _ONE + _HALF),
            np.float32(y0 - _ONE + _HALF),
            np.float32(z0 - _ONE + _HALF),
            _R2,
        )
        _store3(out, grad, p, want, scale, ca, cb, cc, cd)


@njit(parallel=True, cache=True)
def _simplex4(x, y, z, w, out, grad, seed_mix, scale, want):
    unskews = (_G4S, np.float32(0.2763932), np.float32(0.4145898))
    for p in prange(out.size):
        q = (x[p], y[p], z[p], w[p])
        s = np.float32((q[0] + q[1] + q[2] + q[3]) * _F4)
        cell = (
            np.floor(np.float32(q[0] + s)),
            np.floor(np.float32(q[1] + s)),
            np.floor(np.float32(q[2] + s)),
            np.floor(np.float32(q[3] + s)),
        )
        t = np.float32((cell[0] + cell[1] + cell[2] + cell[3]) * _G4S)
        x0 = np.empty(4, dtype=np.float32)
        base = np.empty(4, dtype=np.uint32)
        rank = np.zeros(4, dtype=np.int64)
        for a in range(4):
            x0[a] = np.float32(q[a] - cell[a] + t)
            base[a] = np.uint32(_u32(cell[a]) + seed_mix)
        for a in range(4):
            for b in range(a + 1, 4):
                if x0[a] >= x0[b]:
                    rank[a] += 1
                else:
                    rank[b] += 1
        total = _corner4(base[0], base[1], base[2], base[3], x0[0], x0[1], x0[2], x0[3], _R2)
        v = total[0]
        g0, g1, g2, g3 = total[1], total[2], total[3], total[4]
        for n in range(3):
            step = 3 - n
            unskew = unskews[n]
            o = np.empty(4, dtype=np.uint32)
            for a in range(4):
                o[a] = np.uint32(rank[a] >= step)
            c = _corner4(
                np.uint32(base[0] + o[0]),
                np.uint32(base[1] + o[1]),
                np.uint32(base[2] + o[2]),
                np.uint32(base[3] + o[3]),
                np.float32(x0[0] - np.float32(o[0]) + unskew),
                np.float32(x0[1] - np.float32(o[1]) + unskew),
                np.float32(x0[2] - np.float32(o[2]) + unskew),
                np.float32(x0[3] - np.float32(o[3]) + unskew),
                _R2,
            )
            v += c[0]
            g0 += c[1]
            g1 += c[2]
            g2 += c[3]
            g3 += c[4]
        last = np.float32(0.5527864)
        one = np.uint32(1)
        c = _corner4(
            np.uint32(base[0] + one),
            np.uint32(base[1] + one),
            np.uint32(base[2] + one),
            np.uint32(base[3] + one),
            np.float32(x0[0] - _ONE + last),
            np.float32(x0[1] - _ONE + last),
            np.float32(x0[2] - _ONE + last),
            np.float32(x0[3] - _ONE + last),
            _R2,
        )
        out[p] = np.float32(v + c[0]) * scale
        if want:
            grad[p, 0] = np.float32(g0 + c[1]) * scale
            grad[p, 1] = np.float32(g1 + c[2]) * scale
            grad[p, 2] = np.float32(g2 + c[3]) * scale
            grad[p, 3] = np.float32(g3 + c[4]) * scale


@njit(inline="always", cache=True)
def _wrap(value, period, margin):
    """simplex_noise._wrap for one whole-number float32 (period 0: no wrapping)."""
    if period == 0:
        return value
    size = np.float32(period)
    return np.float32(value - size * np.floor(np.float32(np.float32(value + margin) / size)))


@njit(inline="always", cache=True)
def _pcorner2(cu, cv, px, py, seed_mix, x0, y0):
    if py != 0:
        size = np.float32(py)
        turns = np.floor(np.float32(np.float32(cv + _HALF) / size))
        cv = np.float32(cv - turns * size)
        cu = np.float32(cu - turns * np.float32(size * _HALF))
    cu = _wrap(cu, px, _HALF)
    return _corner2(np.uint32(_u32(cu) + seed_mix), np.uint32(_u32(cv) + seed_mix), x0, y0, _R2P)


@njit(parallel=True, cache=True)
def _simplex_periodic2(x, y, out, grad, seed_mix, scale, want, px, py):
    for p in prange(out.size):
        u = np.float32(x[p] + y[p] * _HALF)
        i = np.floor(u)
        j = np.floor(y[p])
        x0 = np.float32(x[p] - np.float32(i - j * _HALF))
        y0 = np.float32(y[p] - j)
        first = np.float32(u - i) > np.float32(y[p] - j)
        i1 = _ONE if first else _ZERO
        j1 = _ONE - i1
        x1 = np.float32(x0 - np.float32(i1 - j1 * _HALF))
        y1 = np.float32(y0 - j1)
        a = _pcorner2(i, j, px, py, seed_mix, x0, y0)
        b = _pcorner2(np.float32(i + i1), np.float32(j + j1), px, py, seed_mix, x1, y1)
        c = _pcorner2(
            np.float32(i + _ONE),
            np.float32(j + _ONE),
            px,
            py,
            seed_mix,
            np.float32(x0 - _HALF),
            np.float32(y0 - _ONE),
        )
        _store2(out, grad, p, want, scale, a, b, c)


@njit(inline="always", cache=True)
def _pcorner3(vx, vy, vz, px, py, pz, seed_mix, x0, y0, z0):
    quarter = np.float32(0.25)
    cx = _wrap(vx, px, quarter)
    cy = _wrap(vy, py, quarter)
    cz = _wrap(vz, pz, quarter)
    return _corner3(
        np.uint32(_u32(np.float32(cy + cz)) + seed_mix),
        np.uint32(_u32(np.float32(cx + cz)) + seed_mix),
        np.uint32(_u32(np.float32(cx + cy)) + seed_mix),
        x0,
        y0,
        z0,
        _R2,
    )


@njit(inline="always", cache=True)
def _world(ra, rb, rc, step):
    a = _ONE if ra >= step else _ZERO
    b = _ONE if rb >= step else _ZERO
    c = _ONE if rc >= step else _ZERO
    return (
        np.float32(np.float32(b + c - a) * _HALF),
        np.float32(np.float32(a + c - b) * _HALF),
        np.float32(np.float32(a + b - c) * _HALF),
    )


@njit(parallel=True, cache=True)
def _simplex_periodic3(x, y, z, out, grad, seed_mix, scale, want, px, py, pz):
    for p in prange(out.size):
        su = np.float32(y[p] + z[p])
        sv = np.float32(x[p] + z[p])
        sw = np.float32(x[p] + y[p])
        ci = np.floor(su)
        cj = np.floor(sv)
        ck = np.floor(sw)
        v0x = np.float32(np.float32(cj + ck - ci) * _HALF)
        v0y = np.float32(np.float32(ci + ck - cj) * _HALF)
        v0z = np.float32(np.float32(ci + cj - ck) * _HALF)
        x0 = np.float32(x[p] - v0x)
        y0 = np.float32(y[p] - v0y)
        z0 = np.float32(z[p] - v0z)
        ra, rb, rc = _ranks3(np.float32(su - ci), np.float32(sv - cj), np.float32(sw - ck))
        ca = _pcorner3(v0x, v0y, v0z, px, py, pz, seed_mix, x0, y0, z0)
        w1 = _world(ra, rb, rc, 2)
        cb = _pcorner3(
            np.float32(v0x + w1[0]),
            np.float32(v0y + w1[1]),
            np.float32(v0z + w1[2]),
            px,
            py,
            pz,
            seed_mix,
            np.float32(x0 - w1[0]),
            np.float32(y0 - w1[1]),
            np.float32(z0 - w1[2]),
        )
        w2 = _world(ra, rb, rc, 1)
        cc = _pcorner3(
            np.float32(v0x + w2[0]),
            np.float32(v0y + w2[1]),
            np.float32(v0z + w2[2]),
            px,
            py,
            pz,
            seed_mix,
            np.float32(x0 - w2[0]),
            np.float32(y0 - w2[1]),
            np.float32(z0 - w2[2]),
        )
        cd = _pcorner3(
            np.float32(v0x + _HALF),
            np.float32(v0y + _HALF),
            np.float32(v0z + _HALF),
            px,
            py,
            pz,
            seed_mix,
            np.float32(x0 - _HALF),
            np.float32(y0 - _HALF),
            np.float32(z0 - _HALF),
        )
        _store3(out, grad, p, want, scale, ca, cb, cc, cd)


# --- the registered wrappers: the twins' checks, float32 points, the twins' output


def _points(coords: tuple[Any, ...]) -> tuple[tuple[int, ...], list[np.ndarray]]:
    """(broadcast shape, flat contiguous float32 arrays); the twins' checks and errors."""
    arrays = coordinates(*coords, *([None] * (4 - len(coords))))
    shape = np.broadcast_shapes(*(a.shape for a in arrays))
    flat = [np.ascontiguousarray(np.broadcast_to(a, shape)).ravel() for a in arrays]
    return shape, flat


_VALUE: dict[int, Any] = {1: _value1, 2: _value2, 3: _value3, 4: _value4}
_PERLIN: dict[int, Any] = {1: _perlin1, 2: _perlin2, 3: _perlin3, 4: _perlin4}
_SIMPLEX: dict[int, Any] = {1: _simplex1, 2: _simplex2, 3: _simplex3, 4: _simplex4}


@register("value")
def value_noise(*coords: Any, seed: int = 0, interpolation: str = "cubic") -> np.ndarray:
    """CPU twin of :func:`shaderworks.noise.value_noise.value_noise`."""
    check_choice("interpolation", interpolation, INTERPOLATIONS)
    seed32 = check_seed(seed)
    shape, flat = _points(coords)
    out = np.empty(flat[0].size, dtype=F32)
    mul, add = state_offset(seed32, len(flat))
    mode = 1 if interpolation == "linear" else 0
    _VALUE[len(flat)](*flat, out, U32(mul), U32(add), mode)
    return out.reshape(shape)


@register("perlin")
def perlin_noise(
    *coords: Any, seed: int = 0, fade: str = "quintic", period: Any = None
) -> np.ndarray:
    """CPU twin of :func:`shaderworks.noise.perlin_noise.perlin_noise`."""
    check_choice("fade", fade, _perlin.FADES)
    seed32 = check_seed(seed)
    shape, flat = _points(coords)
    d = len(flat)
    periods: tuple[int, ...] = () if period is None else _perlin.check_period(period, d)
    out = np.empty(flat[0].size, dtype=F32)
    mul, add = state_offset(seed32, d)
    scale = _perlin.SCALE[d, fade]
    mode = 2 if fade == "quintic" else 3
    if d in (2, 3):
        wraps = periods or (0,) * d
        _PERLIN[d](*flat, out, U32(mul), U32(add), mode, scale, *(np.int64(p) for p in wraps))
    else:
        _PERLIN[d](*flat, out, U32(mul), U32(add), mode, scale)
    return out.reshape(shape)


@register("simplex")
def simplex_noise(
    *coords: Any, seed: int = 0, grad: bool = False, period: Any = None
) -> np.ndarray | tuple[np.ndarray, np.ndarray]:
    """CPU twin of :func:`shaderworks.noise.simplex_noise.simplex_noise` (``grad=True``:
    (value, gradient of shape (..., d)))."""
    if not coords or any(c is None for c in coords):
        # the twin's own messages for missing or out-of-order coordinates
        return _simplex.simplex_noise(*coords, seed=seed, grad=grad, period=period)
    seed32 = _simplex._check_seed(seed)
    shape, flat = _points(coords)
    d = len(flat)
    periods = _simplex._check_period(period, d)
    want = bool(grad)
    out = np.empty(flat[0].size, dtype=F32)
    gradient = np.empty((flat[0].size if want else 1, d), dtype=F32)
    seed_mix = U32(seed32 * 0x9E3779B9 % 2**32)
    if periods is None:
        scale = F32(_simplex.SCALES[f"{d}d"])
        _SIMPLEX[d](*flat, out, gradient, seed_mix, scale, want)
    else:
        scale = F32(_simplex.SCALES[f"periodic{d}d"])
        kernel: Any = _simplex_periodic2 if d == 2 else _simplex_periodic3
        kernel(*flat, out, gradient, seed_mix, scale, want, *(np.int64(p) for p in periods))
    if not want:
        return out.reshape(shape)
    return out.reshape(shape), gradient.reshape(*shape, d)


__all__ = ["perlin_noise", "simplex_noise", "value_noise"]
