"""Pseudo-random generators and shader hashes behind one small interface.

Every generator is a small stateful object with

* ``next_u32()``: the next output as a Python ``int`` (the scalar reference recurrence),
* ``u32(n)``: the next ``n`` outputs as a ``uint32`` array (vectorised; the same numbers
  ``next_u32`` would give, and it advances the same state),
* ``floats(n)``: the next ``n`` outputs as float64 in [0, 1),
* ``name``, ``bits`` (how many bits one output holds), ``seed`` and ``description``
  (the recurrence in one line, for reports).

Outputs hold ``bits`` bits: ``0 <= u32() < 2**bits`` (RANDU: 31, the C standard's
``rand()``: 15, Knuth's toy generator: 8, the hashes: 32). ``floats`` divides by
:attr:`Generator.out_range` (``2**bits``, or the prime modulus for MINSTD); the PCG-family
hashes use the library's own conversion :func:`shaderworks.noise.hashes.hash_to_float`
(the top 24 bits, exactly what a shader sees). :meth:`Generator.bitstream` packs the
``bits`` bits of consecutive outputs into full 32-bit words, for test suites that expect
32 random bits per word (dieharder).

Linear congruential generators are vectorised by jumping ahead: with
``f(x) = (a x + c) mod m``, ``f^j(x) = (A_j x + C_j) mod m`` where ``A_j = a^j`` and
``C_j = c (a^{j-1} + ... + 1)``, so a block of outputs is one multiply-add on an array.
"""

from __future__ import annotations

import functools
from abc import ABC, abstractmethod
from collections.abc import Callable
from dataclasses import dataclass
from typing import overload

import numpy as np

from shaderworks.noise import hashes

_BLOCK = 1 << 16  # outputs per vectorised block: big enough to amortise Python overhead
_M31 = (1 << 31) - 1
_U64 = (1 << 64) - 1


class Generator(ABC):
    """A source of ``bits``-bit outputs; see the module docstring for the interface."""

    name: str = "generator"
    bits: int = 32
    description: str = ""

    def __init__(self, seed: int) -> None:
        self.seed = int(seed)

    @property
    def out_range(self) -> int:
        """``floats()`` is ``u32() / out_range``: ``2**bits`` unless a generator says otherwise."""
        return 1 << self.bits

    @abstractmethod
    def next_u32(self) -> int:
        """The next output (the reference recurrence, one step)."""

    def u32(self, n: int) -> np.ndarray:
        """The next ``n`` outputs as uint32 (subclasses vectorise this)."""
        return np.fromiter((self.next_u32() for _ in range(n)), dtype=np.uint32, count=n)

    def floats(self, n: int) -> np.ndarray:
        """The next ``n`` outputs as float64 in [0, 1)."""
        return self.u32(n).astype(np.float64) / float(self.out_range)

    def bitstream(self, words: int) -> np.ndarray:
        """``words`` uint32 words of the concatenated ``bits``-bit outputs, first bit = MSB.

        A 31-bit generator contributes 31 bits per output, so every bit of the stream is a
        bit the generator made (padding the top bit with 0 would fail any bit test at once).
        The unused low bits of the last output of a call are dropped.
        """
        if self.bits == 32:
            return self.u32(words)
        needed = -(-words * 32 // self.bits)
        values = self.u32(needed).astype(">u4")
        # unpack big-endian bytes to bits (MSB first) and keep each output's low `bits` bits
        bits = np.unpackbits(values.view(np.uint8)).reshape(-1, 32)[:, 32 - self.bits :]
        packed = np.packbits(bits.ravel()[: words * 32])
        return packed.view(">u4").astype(np.uint32)

    def __repr__(self) -> str:
        return f"<{type(self).__name__} {self.name!r} seed={self.seed}>"


# -- linear congruential generators -----------------------------------------------------


@functools.lru_cache(maxsize=32)
def _jump_tables(a: int, c: int, m: int, size: int) -> tuple[np.ndarray, np.ndarray]:
    """``A_j, C_j`` for j = 1..size (uint64): ``f^j(x) = (A_j x + C_j) mod m``.

    ``m`` is at most 2**32 (exact uint64 products) or exactly 2**64 (wrapping uint64
    arithmetic is then the modulus). Built by doubling: f^{j+L} = f^j o f^L.
    """
    wrap = m == 1 << 64
    mod = np.uint64(0) if wrap else np.uint64(m)
    a_j = np.array([a % m], dtype=np.uint64)
    c_j = np.array([c % m], dtype=np.uint64)
    while len(a_j) < size:
        a_l, c_l = int(a_j[-1]), int(c_j[-1])  # f^L with L = len(a_j)
        with np.errstate(over="ignore"):
            new_a = a_j * np.uint64(a_l)
            new_c = a_j * np.uint64(c_l)
            if not wrap:
                new_a %= mod
                new_c %= mod
            new_c = new_c + c_j
            if not wrap:
                new_c %= mod
        a_j = np.concatenate([a_j, new_a])
        c_j = np.concatenate([c_j, new_c])
    return a_j[:size].copy(), c_j[:size].copy()


def _lcg_states(a: int, c: int, m: int, state: int, n: int) -> np.ndarray:
    """The next ``n`` states x_1..x_n after ``state`` (uint64), block by block."""
    a_j, c_j = _jump_tables(a, c, m, _BLOCK)
    out = np.empty(n, dtype=np.uint64)
    wrap = m == 1 << 64
    x = state
    for start in range(0, n, _BLOCK):
        size = min(_BLOCK, n - start)
        with np.errstate(over="ignore"):
            block = a_j[:size] * np.uint64(x) + c_j[:size]
        if not wrap:
            block %= np.uint64(m)
        out[start : start + size] = block
        x = int(block[-1])
    return out


class LCG(Generator):
    """``x_{k+1} = (a x_k + c) mod m``; output ``(x >> shift) mod 2**bits``.

    ``prime_range`` makes ``floats`` divide by ``m`` (Park and Miller's ``x / m``) instead
    of ``2**bits``. Subclasses fix the parameters and the seeding rules.
    """

    a: int
    c: int
    m: int
    shift: int = 0
    prime_range: bool = False

    def __init__(self, seed: int) -> None:
        super().__init__(seed)
        self.state = self._initial_state(int(seed))

    def _initial_state(self, seed: int) -> int:
        return seed % self.m

    @property
    def out_range(self) -> int:
        return self.m if self.prime_range else 1 << self.bits

    def _output(self, x: int) -> int:
        return (x >> self.shift) & ((1 << self.bits) - 1)

    def next_u32(self) -> int:
        self.state = (self.a * self.state + self.c) % self.m
        return self._output(self.state)

    def u32(self, n: int) -> np.ndarray:
        if n <= 0:
            return np.zeros(0, dtype=np.uint32)
        states = _lcg_states(self.a, self.c, self.m, self.state, n)
        self.state = int(states[-1])
        if self.shift:
            states >>= np.uint64(self.shift)
        states &= np.uint64((1 << self.bits) - 1)
        return states.astype(np.uint32)


class RANDU(LCG):
    """IBM's RANDU (System/360 Scientific Subroutine Package, 1968):
    ``x_{k+1} = 65539 x_k mod 2**31``.

    65539 = 2**16 + 3, so ``a**2 = 6a - 9 (mod 2**31)`` and every triple satisfies
    ``x_{k+2} - 6 x_{k+1} + 9 x_k = 0 (mod 2**31)``: all points (x_k, x_{k+1}, x_{k+2})
    lie on 15 planes. RANDU needs an odd seed; an even seed is made odd (low bit set).
    """

    name = "randu"
    bits = 31
    a, c, m = 65539, 0, 1 << 31
    description = "x' = 65539 x mod 2^31 (IBM RANDU; odd seeds)"

    def _initial_state(self, seed: int) -> int:
        return (seed % self.m) | 1


class MINSTD(LCG):
    """Park and Miller's "minimal standard" ``x_{k+1} = a x_k mod (2**31 - 1)``.

    ``a = 16807`` (Park & Miller, CACM 31(10), 1988; C++ ``minstd_rand0``) or ``a = 48271``
    (Park, Miller & Stockmeyer, CACM 36(7), 1993; C++ ``minstd_rand``). Outputs lie in
    1..m-1 and ``floats`` is ``x / m``. Seeding follows C++'s ``linear_congruential_engine``:
    ``seed mod m``, and 0 (a fixed point) becomes 1.
    """

    bits = 31
    c, m = 0, _M31
    prime_range = True

    def __init__(self, seed: int, a: int = 16807) -> None:
        if a not in (16807, 48271):
            raise ValueError(f"MINSTD multiplier must be 16807 or 48271, got {a}")
        self.a = a
        self.name = f"minstd{a}"
        self.description = f"x' = {a} x mod (2^31 - 1) (Park-Miller minimal standard)"
        super().__init__(seed)

    def _initial_state(self, seed: int) -> int:
        return seed % self.m or 1


class CStandardRand(LCG):
    """The example ``rand()`` of the C standard (ISO C, 7.22.2): ``next = next * 1103515245
    + 12345; return (unsigned)(next / 65536) % 32768;``.

    The output is bits 16..30 of the state, the top 15 bits of a 31-bit state, so the state
    is kept mod 2**31 (the bits above 30 never reach the output). ``RAND_MAX`` = 32767 and
    ``floats`` is ``rand() / 32768``. ``srand(seed)`` sets the state; seed 1 is the default.
    """

    name = "c-rand"
    bits = 15
    a, c, m = 1103515245, 12345, 1 << 31
    shift = 16
    description = "x' = (1103515245 x + 12345) mod 2^31, output x >> 16 (15 bits; ISO C example)"


class Knuth256(LCG):
    """The toy generator ``x_{k+1} = (137 x_k + 187) mod 256`` of Knuth's spectral-test
    illustrations (TAOCP vol. 2, section 3.3.4): full period 256, 8-bit outputs."""

    name = "knuth256"
    bits = 8
    a, c, m = 137, 187, 256
    description = "x' = (137 x + 187) mod 256 (TAOCP 3.3.4 toy example)"


class AppleRand(LCG):
    """Apple's libc ``rand()``: ``x_{k+1} = 16807 x_k mod (2**31 - 1)`` by Schrage's method.

    Behaviour as in Apple Libc's ``stdlib/FreeBSD/rand.c`` (FreeBSD ``rand.c`` 1.17, the
    non-``USE_WEAK_SEEDING`` branch of ``do_rand``): the state is the ``srand`` seed (a
    32-bit ``u_int``); a state of 0 is replaced by 123459876 before stepping; the step is
    ``hi, lo = divmod(x, 127773); x = 16807 lo - 2836 hi`` (+ 2**31 - 1 if negative),
    Schrage's overflow-free form, since 2**31 - 1 = 127773 * 16807 + 2836. ``RAND_MAX`` is
    2**31 - 1 on macOS, so ``rand()`` returns the state itself and ``floats`` is
    ``rand() / 2**31`` (``rand() / (RAND_MAX + 1.0)``). Our own code; the rules are Apple's.

    A quirk the rules imply: a seed that is a multiple of 2**31 - 1 (2147483647 or
    4294967294) makes the first ``rand()`` return 0, after which the zero rule restarts
    the sequence from 123459876.
    """

    name = "apple-rand"
    bits = 31
    a, c, m = 16807, 0, _M31
    description = "Schrage: x' = 16807 x mod (2^31 - 1), state 0 -> 123459876 (Apple libc rand)"
    ZERO_SEED = 123459876

    def _initial_state(self, seed: int) -> int:
        return seed & 0xFFFFFFFF  # srand takes an unsigned int

    @classmethod
    def schrage_step(cls, x: int) -> int:
        """One ``do_rand`` step on the state ``x`` (zero rule included)."""
        if x == 0:
            x = cls.ZERO_SEED
        hi, lo = divmod(x, 127773)
        x = 16807 * lo - 2836 * hi
        if x < 0:
            x += 0x7FFFFFFF
        return x

    def next_u32(self) -> int:
        self.state = self.schrage_step(self.state)
        return self.state

    def u32(self, n: int) -> np.ndarray:
        head = []
        # A state of 0 or >= m needs the scalar rules; from 1..m-1 the block jump is exact.
        while n > 0 and not 0 < self.state < self.m:
            head.append(self.next_u32())
            n -= 1
        rest = super().u32(n) if n > 0 else np.zeros(0, dtype=np.uint32)
        return np.concatenate([np.array(head, dtype=np.uint32), rest])


# -- xorshift32 ---------------------------------------------------------------------------


@overload
def _xorshift_step(y: int) -> int: ...


@overload
def _xorshift_step(y: np.ndarray) -> np.ndarray: ...


def _xorshift_step(y: np.ndarray | int) -> np.ndarray | int:
    """Marsaglia's xorshift32 with shifts (13, 17, 5) on a uint32 array or a Python int."""
    if isinstance(y, int):
        y ^= (y << 13) & 0xFFFFFFFF
        y ^= y >> 17
        y ^= (y << 5) & 0xFFFFFFFF
        return y
    a: np.ndarray = y ^ (y << np.uint32(13))
    a = a ^ (a >> np.uint32(17))
    return a ^ (a << np.uint32(5))


@functools.lru_cache(maxsize=1)
def _xorshift_table(size: int) -> np.ndarray:
    """``T[j, i] = M^(j+1) e_i``: the step matrix M over GF(2) applied j+1 times to bit i."""
    columns = np.uint32(1) << np.arange(32, dtype=np.uint32)
    table = np.empty((size, 32), dtype=np.uint32)
    for j in range(size):
        columns = _xorshift_step(columns)
        table[j] = columns
    return table


class XorShift32(Generator):
    """Marsaglia's xorshift32 (J. Stat. Softw. 8(14), 2003): ``y ^= y << 13; y ^= y >> 17;
    y ^= y << 5`` on 32 bits, period 2**32 - 1. Seed 0 (a fixed point) becomes Marsaglia's
    example seed 2463534242.

    ``u32`` uses linearity over GF(2): y_{k+j} = M^j y_k is the XOR of the precomputed
    columns M^j e_i over the set bits i of y_k.
    """

    name = "xorshift32"
    bits = 32
    description = "y ^= y<<13; y ^= y>>17; y ^= y<<5 (Marsaglia xorshift32)"
    DEFAULT_SEED = 2463534242
    _TABLE = 1024

    def __init__(self, seed: int) -> None:
        super().__init__(seed)
        self.state = (int(seed) & 0xFFFFFFFF) or self.DEFAULT_SEED

    def next_u32(self) -> int:
        self.state = int(_xorshift_step(self.state))
        return self.state

    def u32(self, n: int) -> np.ndarray:
        table = _xorshift_table(self._TABLE)
        out = np.empty(n, dtype=np.uint32)
        bit_index = np.arange(32, dtype=np.uint32)
        for start in range(0, n, self._TABLE):
            size = min(self._TABLE, n - start)
            bits = (np.uint32(self.state) >> bit_index) & np.uint32(1)
            mask = np.uint32(0) - bits  # all ones where bit i is set
            block = np.bitwise_xor.reduce(table[:size] & mask, axis=1)
            out[start : start + size] = block
            self.state = int(block[-1])
        return out


# -- PCG32 --------------------------------------------------------------------------------

_PCG_MULT = 6364136223846793005


def _pcg_output(old: np.ndarray) -> np.ndarray:
    """XSH-RR: xorshift high, then a random rotation by the top 5 bits (uint64 -> uint32)."""
    xorshifted = (((old >> np.uint64(18)) ^ old) >> np.uint64(27)).astype(np.uint32)
    rot = (old >> np.uint64(59)).astype(np.uint32)
    left = (np.uint32(32) - rot) & np.uint32(31)
    return (xorshifted >> rot) | (xorshifted << left)


class PCG32(Generator):
    """O'Neill's PCG32 (pcg-random.org, ``pcg32_random_r``): a 64-bit LCG
    ``s' = s * 6364136223846793005 + inc`` and the XSH-RR output of the old state.

    Seeding is ``pcg32_srandom_r(seed, stream)``: ``inc = 2 stream + 1``, state 0, step,
    add ``seed``, step. ``PCG32(42, stream=54)`` is the reference demo's generator.
    """

    name = "pcg32"
    bits = 32
    description = "s' = s * 6364136223846793005 + inc (mod 2^64), XSH-RR output (O'Neill)"

    def __init__(self, seed: int, stream: int = 54) -> None:
        super().__init__(seed)
        self.stream = int(stream)
        self.inc = ((self.stream << 1) | 1) & _U64
        self.state = 0
        self._advance()
        self.state = (self.state + (int(seed) & _U64)) & _U64
        self._advance()

    def _advance(self) -> None:
        self.state = (self.state * _PCG_MULT + self.inc) & _U64

    def next_u32(self) -> int:
        old = self.state
        self._advance()
        xorshifted = (((old >> 18) ^ old) >> 27) & 0xFFFFFFFF
        rot = old >> 59
        return ((xorshifted >> rot) | (xorshifted << ((-rot) & 31))) & 0xFFFFFFFF

    def u32(self, n: int) -> np.ndarray:
        if n <= 0:
            return np.zeros(0, dtype=np.uint32)
        nxt = _lcg_states(_PCG_MULT, self.inc, 1 << 64, self.state, n)
        old = np.empty(n, dtype=np.uint64)
        old[0] = self.state
        old[1:] = nxt[:-1]
        self.state = int(nxt[-1])
        return _pcg_output(old)


class NumpyPCG64(Generator):
    """NumPy's ``PCG64`` bit generator (a 128-bit LCG with XSL-RR output), as a reference.

    Outputs are the 32-bit halves of ``random_raw()`` words, low half first (what
    ``next_uint32`` of NumPy's C API gives).
    """

    name = "numpy-pcg64"
    bits = 32
    description = "numpy.random.PCG64 (128-bit LCG, XSL-RR), 64-bit words split low half first"

    def __init__(self, seed: int) -> None:
        super().__init__(seed)
        self._bitgen = np.random.PCG64(int(seed))
        self._pending: int | None = None

    def next_u32(self) -> int:
        return int(self.u32(1)[0])

    def u32(self, n: int) -> np.ndarray:
        out = np.empty(n, dtype=np.uint32)
        filled = 0
        if n and self._pending is not None:
            out[0] = self._pending
            self._pending = None
            filled = 1
        words = -(-(n - filled) // 2)
        if words:
            halves = self._bitgen.random_raw(words).astype("<u8").view("<u4")
            take = n - filled
            out[filled:] = halves[:take]
            if take < len(halves):
                self._pending = int(halves[take])
        return out


# -- shader hashes as counter-based generators -----------------------------------------


@dataclass(frozen=True)
class _HashSpec:
    include: str
    dims: int
    numpy: Callable[..., np.ndarray | tuple[np.ndarray, ...]]  # one array per output component


_HASHES = {
    "pcg-hash": _HashSpec("hash/pcg.glsl", 1, hashes.pcg),
    "pcg2d": _HashSpec("hash/pcg2d.glsl", 2, hashes.pcg2d),
    "pcg3d": _HashSpec("hash/pcg3d.glsl", 3, hashes.pcg3d),
    "pcg4d": _HashSpec("hash/pcg4d.glsl", 4, hashes.pcg4d),
}
_GLSL_NAMES = {"pcg-hash": "pcg", "pcg2d": "pcg2d", "pcg3d": "pcg3d", "pcg4d": "pcg4d"}
_UVEC = {1: "uint", 2: "uvec2", 3: "uvec3", 4: "uvec4"}
_IVEC = {1: "int", 2: "ivec2", 3: "ivec3", 4: "ivec4"}


class CounterHash(Generator):
    """A shader hash of the noise library used as a generator: hash the counter 0, 1, 2, ...

    Counter ``k`` becomes the lattice cell ``(k, 0, ..., 0)``, seeded as the noise functions
    seed cells (:func:`shaderworks.noise.hashes.hash_cell`: every component + seed *
    0x9E3779B9), and the d components of the hash are emitted in order: the stream is
    ``h(0).x, h(0).y, ..., h(1).x, ...``, so correlations between components are tested too.
    ``floats`` is :func:`~shaderworks.noise.hashes.hash_to_float` (top 24 bits).

    ``backend="gl"`` evaluates the GLSL hash itself through the pipeline
    (:func:`shaderworks.noise.gl_backend.evaluate`, reading the uint bits back with
    ``uintBitsToFloat``); ``"numpy"`` uses the bit-exact NumPy twin.
    """

    bits = 32

    def __init__(self, seed: int, kind: str = "pcg3d", backend: str = "numpy") -> None:
        if kind not in _HASHES:
            raise ValueError(f"unknown hash {kind!r}; one of {sorted(_HASHES)}")
        if backend not in ("numpy", "gl"):
            raise ValueError(f"backend must be 'numpy' or 'gl', got {backend!r}")
        super().__init__(seed)
        self.kind = kind
        self.name = kind
        self.backend = backend
        self.spec = _HASHES[kind]
        self.position = 0  # outputs produced so far
        dims = self.spec.dims
        cell = "k" if dims == 1 else "(" + ", ".join(["k"] + ["0"] * (dims - 1)) + ")"
        order = " (components in order)" if dims > 1 else ""
        self.description = (
            f"{_GLSL_NAMES[kind]}(hash_cell({cell}, seed)) for k = 0, 1, 2, ...{order}"
        )

    def hash_counters(self, counters: np.ndarray) -> np.ndarray:
        """The hash of counters (uint32 array) as (N, d) uint32, on this generator's backend."""
        counters = np.asarray(counters, dtype=np.uint32)
        if self.backend == "gl":
            return self._gl_hash(counters)
        dims = self.spec.dims
        cells = [hashes.hash_cell(counters.astype(np.int64), self.seed)]
        cells += [hashes.hash_cell(np.zeros_like(counters, dtype=np.int64), self.seed)] * (dims - 1)
        result = self.spec.numpy(*cells)  # a tuple of d arrays for d > 1, one array for d = 1
        parts = list(result) if isinstance(result, tuple) else [result]
        return np.stack(parts, axis=1).astype(np.uint32)

    def _gl_hash(self, counters: np.ndarray) -> np.ndarray:
        from shaderworks.noise import gl_backend

        dims = self.spec.dims
        # Counters travel as exact 16-bit halves: float32 holds integers below 2**24 exactly.
        points = np.stack([counters >> 16, counters & 0xFFFF], axis=1).astype(np.float32)
        k = "int((uint(p.x) << 16u) | uint(p.y))"
        cell = k if dims == 1 else f"{_IVEC[dims]}({k}, {', '.join(['0'] * (dims - 1))})"
        seed = f"{self.seed % 2**32}u"
        expression = f"uintBitsToFloat({_GLSL_NAMES[self.kind]}(hash_cell({cell}, {seed})))"
        result = gl_backend.evaluate(
            expression, points, includes=[self.spec.include, "hash/cell.glsl"], outputs=dims
        )
        return np.ascontiguousarray(result).view(np.uint32).reshape(len(counters), dims)

    def next_u32(self) -> int:
        return int(self.u32(1)[0])

    def u32(self, n: int) -> np.ndarray:
        dims = self.spec.dims
        first, last = self.position // dims, (self.position + n - 1) // dims
        counters = (np.arange(first, last + 1, dtype=np.uint64) & np.uint64(0xFFFFFFFF)).astype(
            np.uint32
        )
        flat = self.hash_counters(counters).ravel() if n > 0 else np.zeros(0, np.uint32)
        offset = self.position - first * dims
        self.position += n
        return flat[offset : offset + n].copy()

    def floats(self, n: int) -> np.ndarray:
        return hashes.hash_to_float(self.u32(n)).astype(np.float64)


class SinHash(Generator):
    """The shader one-liner ``fract(sin(dot(p, vec2(12.9898, 78.233))) * 43758.5453)``.

    Counter ``k`` maps to the integer point ``p = (k mod 4096, k div 4096 + seed)``: the
    raster order of a 4096-pixel-wide image of integer cells, the way shaders call it. The
    float32 result ``f`` gives ``u32 = floor(f * 2**24)`` (24 bits, like ``hash_to_float``).
    ``backend="gl"`` evaluates the GLSL function; it agrees with NumPy only where the two
    ``sin`` implementations agree, which is the hash's documented weakness.
    """

    name = "sin-hash"
    bits = 24
    WIDTH = 4096
    description = "fract(sin(dot(p, (12.9898, 78.233))) * 43758.5453), p = (k % 4096, k / 4096)"

    def __init__(self, seed: int, backend: str = "numpy") -> None:
        if backend not in ("numpy", "gl"):
            raise ValueError(f"backend must be 'numpy' or 'gl', got {backend!r}")
        super().__init__(seed)
        self.backend = backend
        self.position = 0

    def points(self, counters: np.ndarray) -> np.ndarray:
        """The (N, 2) float32 points hashed for these counters."""
        counters = np.asarray(counters, dtype=np.int64)
        x = counters % self.WIDTH
        y = counters // self.WIDTH + self.seed
        return np.stack([x, y], axis=1).astype(np.float32)

    def values(self, counters: np.ndarray) -> np.ndarray:
        """The float32 hash values in [0, 1) for these counters, on this backend."""
        pts = self.points(counters)
        if self.backend == "gl":
            from shaderworks.noise import gl_backend

            return gl_backend.evaluate("sin_hash(p)", pts, includes=["hash/sin_hash.glsl"])
        return hashes.sin_hash(pts[:, 0], pts[:, 1])

    def next_u32(self) -> int:
        return int(self.u32(1)[0])

    def u32(self, n: int) -> np.ndarray:
        counters = np.arange(self.position, self.position + n, dtype=np.int64)
        self.position += n
        f = self.values(counters).astype(np.float64)
        # fract() can round up to exactly 1.0 in float32; keep the output in range
        return np.minimum(np.floor(f * (1 << 24)), (1 << 24) - 1).astype(np.uint32)


# -- the registry -----------------------------------------------------------------------

DEFAULT_SEEDS: dict[str, int] = {
    "randu": 1,
    "minstd16807": 1,
    "minstd48271": 1,
    "c-rand": 1,
    "knuth256": 0,
    "apple-rand": 1,
    "xorshift32": XorShift32.DEFAULT_SEED,
    "pcg32": 42,
    "numpy-pcg64": 12345,
    "pcg-hash": 0,
    "pcg2d": 0,
    "pcg3d": 0,
    "pcg4d": 0,
    "sin-hash": 0,
}

LCG_PARAMETERS: dict[str, tuple[int, int, int]] = {
    # name -> (a, m, c) of the state recurrence, for the spectral test
    "randu": (65539, 1 << 31, 0),
    "minstd16807": (16807, _M31, 0),
    "minstd48271": (48271, _M31, 0),
    "c-rand": (1103515245, 1 << 31, 12345),
    "knuth256": (137, 256, 187),
    "apple-rand": (16807, _M31, 0),
}
