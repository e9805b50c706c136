"""Knuth's spectral test for linear congruential generators, in exact integer arithmetic.

For ``x_{k+1} = (a x_k + c) mod m`` the points ``(x_k, ..., x_{k+t-1}) / m`` lie on a
lattice (shifted by a constant when c != 0) and so on families of parallel hyperplanes.
The widest spacing between the hyperplanes of one family is ``1 / nu_t``, where

    nu_t^2 = min { s_1^2 + ... + s_t^2 : s != 0 integer,
                   s_1 + a s_2 + a^2 s_3 + ... + a^{t-1} s_t = 0 (mod m) }

is the squared length of the shortest vector of the *dual* lattice. This module computes
``nu_t^2`` exactly, with Python integers, by Algorithm S of D. E. Knuth, *The Art of
Computer Programming*, vol. 2 (3rd ed.), section 3.3.4: Euclid's algorithm for t = 2,
then for each t a pairwise reduction of the basis U of the dual lattice (through the
companion basis V with ``U V^T = m I``) and an exhaustive search of the box
``|x_j| <= floor(sqrt((V_j . V_j) s / m^2))`` of coefficients ``Y = sum x_j U_j``, which
contains every vector with ``Y . Y <= s``. Our own implementation of the published method.

The figure of merit is Knuth's ``mu_t = pi^{t/2} nu_t^t / ((t/2)! m)`` (the volume of the
t-ball of radius ``nu_t`` over m). Knuth's rating (section 3.3.4 E): ``mu_t >= 0.1`` for
2 <= t <= 6 passes, ``mu_t >= 1`` passes "with flying colors", ``mu_t < 0.01`` fails.

Note: for a multiplicative generator modulo 2^e (c = 0, like RANDU) the generator visits
only a quarter of the residues; Knuth then analyses modulus 2^{e-2}. We apply the test to
the ``(a, m)`` given, exactly as the formula above states.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from fractions import Fraction
from itertools import product
from math import gcd, isqrt
from typing import TypedDict

from shaderworks.errors import InputError

Vector = tuple[int, ...]


class SpectralRow(TypedDict):
    """One row of :meth:`SpectralResult.rows`: the measures of one dimension t."""

    t: int
    nu2: int
    nu: float
    spacing: float
    mu: float
    planes: int
    vector: Vector
    rating: str


def _dot(u: list[int] | Vector, v: list[int] | Vector) -> int:
    return sum(x * y for x, y in zip(u, v, strict=True))


def _round_div(num: int, den: int) -> int:
    """round(num / den) for integers, den > 0, halves rounded up (exact)."""
    return (2 * num + den) // (2 * den)


def _canonical(v: list[int] | Vector) -> Vector:
    """The vector with its first nonzero coordinate positive (v and -v are one family)."""
    for x in v:
        if x:
            return tuple(v) if x > 0 else tuple(-y for y in v)
    return tuple(v)


MAX_T = 12
"""The highest dimension :func:`spectral_test` takes. The exhaustive search grows about
tenfold per dimension: measured on the project's 2-core machine, t = 12 takes 0.5-2 s for
RANDU, MINSTD, drand48 and Knuth's 64-bit MMIX generator, t = 13 takes 6-17 s and t = 14
20-40 s, so anything above 12 is minutes to hours (Knuth tabulates t <= 6)."""


def _check(a: int, m: int, t_max: int, c: int = 0) -> None:
    if isinstance(a, bool) or isinstance(m, bool) or not isinstance(a, int):
        raise InputError(f"the multiplier must be an integer, got {a!r}", place="spectral test")
    if not isinstance(m, int) or m < 2:
        raise InputError(f"the modulus must be an integer >= 2, got {m!r}", place="spectral test")
    if not 0 < a < m:
        raise InputError(f"need 0 < a < m, got a={a}, m={m}", place="spectral test")
    if gcd(a, m) != 1:
        raise InputError(
            f"a={a} and m={m} share the factor {gcd(a, m)}",
            hint="the spectral test needs a relatively prime to m",
            place="spectral test",
        )
    if isinstance(t_max, bool) or not isinstance(t_max, int) or not 2 <= t_max <= MAX_T:
        raise InputError(
            f"t_max must be an integer from 2 to {MAX_T}, got {t_max!r}",
            place="spectral test",
            hint=f"the exact search grows about tenfold per dimension: t = {MAX_T} takes "
            "seconds, t = 14 already half a minute, t = 20 would run for days",
        )
    if isinstance(c, bool) or not isinstance(c, int) or not 0 <= c < m:
        raise InputError(
            f"the increment c must be an integer with 0 <= c < m, got c={c!r}, m={m}",
            place="spectral test",
            hint="c is taken modulo m: give its residue",
        )


def _box_search(u: list[list[int]], v: list[list[int]], m: int, s: int, best: Vector):
    """Exhaustive search (Algorithm S, steps S7-S10) for a shorter nonzero Y = sum x_j U_j.

    Any Y with Y.Y <= s has coefficients x_j = Y.V_j / m, so |x_j| <= z_j below. Only
    coefficient vectors whose first nonzero entry is positive are visited (Y and -Y have
    the same length). Returns the new (s, best).
    """
    t = len(u)
    m2 = m * m
    z = [isqrt(_dot(v[j], v[j]) * s // m2) for j in range(t)]
    # Walk x odometer-style, keeping Y up to date by one vector addition per step.
    for lead in range(t):  # x_0..x_{lead-1} = 0, x_lead > 0, the rest free
        if z[lead] == 0:
            continue
        rest = [range(-z[j], z[j] + 1) for j in range(lead + 1, t)]
        for x_lead in range(1, z[lead] + 1):
            base = [x_lead * c for c in u[lead]]
            for xs in product(*rest):
                y = base[:]
                for j, x in enumerate(xs, start=lead + 1):
                    if x:
                        row = u[j]
                        for i in range(t):
                            y[i] += x * row[i]
                norm = _dot(y, y)
                if 0 < norm < s:
                    s, best = norm, _canonical(y)
    return s, best


def _algorithm_s(a: int, m: int, t_max: int) -> tuple[dict[int, int], dict[int, Vector]]:
    """nu_t^2 and a shortest dual vector for t = 2..t_max (Knuth's Algorithm S)."""
    nu2: dict[int, int] = {}
    vectors: dict[int, Vector] = {}
    # S1-S2: Euclid's algorithm on (m, a), tracking the dual vectors (-h, p) and (-h', p').
    h, hp, p, pp, r, s = a, m, 1, 0, a, 1 + a * a
    best: Vector = _canonical((-a, 1))
    while True:
        q = hp // h
        u_, v_ = hp - q * h, pp - q * p
        if u_ * u_ + v_ * v_ >= s:
            break
        s = u_ * u_ + v_ * v_
        best = _canonical((-u_, v_))
        hp, h, pp, p = h, u_, p, v_
    # S3: the other candidate, then the 2D bases U (dual lattice) and V = m U^{-T}.
    u_, v_ = u_ - h, v_ - p
    if u_ * u_ + v_ * v_ < s:
        s = u_ * u_ + v_ * v_
        best = _canonical((-u_, v_))
        hp, pp = u_, v_
    U = [[-h, p], [-hp, pp]]
    det = U[0][0] * U[1][1] - U[0][1] * U[1][0]
    if abs(det) != m:  # the two vectors must span the dual lattice
        U = [[-a, 1], [m, 0]]
        det = -m
    sign = m // det  # +1 or -1
    V = [[sign * U[1][1], -sign * U[1][0]], [-sign * U[0][1], sign * U[0][0]]]
    t = 2
    while True:
        # S5-S6: pairwise reduction. Shortening V_i by q V_j lengthens nothing in U's span.
        _reduce(U, V, t)
        for row in U:
            norm = _dot(row, row)
            if 0 < norm < s:
                s, best = norm, _canonical(row)
        # S7-S10: the exhaustive search makes the result exact whatever the reduction did.
        s, best = _box_search(U, V, m, s, best)
        nu2[t], vectors[t] = s, best
        # S4: advance t. U_t = (-r, 0, ..., 0, 1) with r = a^{t-1} mod m; V_t = (0, ..., m).
        if t == t_max:
            return nu2, vectors
        t += 1
        r = (a * r) % m
        new_u = [-r] + [0] * (t - 2) + [1]
        for row in U:
            row.append(0)
        for i, row in enumerate(V):
            q = _round_div(row[0] * r, m)
            row.append(row[0] * r - q * m)
            new_u = [x + q * y for x, y in zip(new_u, U[i], strict=True)]
        U.append(new_u)
        V.append([0] * (t - 1) + [m])
        # nu_t <= nu_{t-1}: the old vector padded with 0 is still a dual vector.
        best = (*best, 0)


def _reduce(U: list[list[int]], V: list[list[int]], t: int) -> None:
    """Steps S5-S6: while some 2|V_i.V_j| > V_j.V_j, set V_i -= q V_j and U_j += q U_i."""
    j, k = 0, t - 1
    while True:
        vj = V[j]
        vv = _dot(vj, vj)
        for i in range(t):
            if i == j:
                continue
            d = _dot(V[i], vj)
            if 2 * abs(d) > vv:
                q = _round_div(d, vv)
                V[i] = [x - q * y for x, y in zip(V[i], vj, strict=True)]
                U[j] = [x + q * y for x, y in zip(U[j], U[i], strict=True)]
                k = j
        j = (j + 1) % t
        if j == k:
            return


def _offset(a: int, m: int, c: int, vector: Vector) -> Fraction:
    """delta in [0, 1): every point x of the generator has s . x in delta + Z.

    x_{k+j} = a^j x_k + c (1 + a + ... + a^{j-1}) (mod m), and s . (1, a, a^2, ...) = 0
    (mod m), so s . (x_k, x_{k+1}, ...) = c sum_j s_j (1 + ... + a^{j-1}) (mod m).
    """
    total, geometric, power = 0, 0, 1
    for s_j in vector:
        total += s_j * geometric
        geometric += power
        power *= a
    return Fraction((c * total) % m, m)


def count_planes(vector: Vector, offset: Fraction | int = 0) -> int:
    """How many hyperplanes ``s . x = k + offset`` (k integer) meet the unit cube [0, 1)^t.

    Over [0, 1)^t, ``s . x`` takes exactly the values of an interval from
    ``L = sum of the negative s_i`` to ``P = sum of the positive s_i``; an end is open when
    it is reached only at a corner with a coordinate equal to 1 (L open if some s_i < 0,
    P open if some s_i > 0). Every point of the generator lies on one of these planes.
    RANDU: s = (9, -6, 1), L = -6, P = 10, both open: k = -5..9, 15 planes.
    """
    low = sum(x for x in vector if x < 0)
    high = sum(x for x in vector if x > 0)
    low_open = any(x < 0 for x in vector)
    high_open = any(x > 0 for x in vector)
    offset = Fraction(offset)
    # smallest k with k + offset > low (or >= low when closed), likewise the largest
    k_min = math.floor(low - offset) + 1 if low_open else math.ceil(low - offset)
    k_max = math.ceil(high - offset) - 1 if high_open else math.floor(high - offset)
    return max(0, k_max - k_min + 1)


def _gamma_half(t: int) -> float:
    """(t/2)! = Gamma(t/2 + 1)."""
    return math.gamma(t / 2 + 1)


def figure_of_merit(nu_squared: int, t: int, m: int) -> float:
    """Knuth's mu_t = pi^{t/2} nu_t^t / ((t/2)! m)."""
    log_mu = (t / 2) * (math.log(math.pi) + math.log(nu_squared))
    return math.exp(log_mu - math.log(_gamma_half(t)) - math.log(m))


def knuth_rating(mu: float) -> str:
    """Knuth's verdict on one figure of merit (TAOCP 3.3.4 E)."""
    if mu >= 1.0:
        return "excellent"
    if mu >= 0.1:
        return "passes"
    if mu >= 0.01:
        return "marginal"
    return "fails"


@dataclass(frozen=True)
class SpectralResult:
    """Result of :func:`spectral_test`; prints as a table (``str()`` and rich).

    ``nu_squared[t]`` is exact; ``nu``, ``mu``, ``spacing`` (= 1 / nu_t, the distance
    between adjacent hyperplanes in the unit cube), ``planes`` (see :func:`count_planes`)
    and ``vectors`` (a shortest dual vector, first nonzero entry positive) are keyed by t.
    """

    a: int
    m: int
    c: int
    t_max: int
    nu_squared: dict[int, int]
    vectors: dict[int, Vector]
    nu: dict[int, float] = field(init=False)
    mu: dict[int, float] = field(init=False)
    spacing: dict[int, float] = field(init=False)
    planes: dict[int, int] = field(init=False)

    def __post_init__(self) -> None:
        nu = {t: math.sqrt(v) for t, v in self.nu_squared.items()}
        object.__setattr__(self, "nu", nu)
        mu = {t: figure_of_merit(v, t, self.m) for t, v in self.nu_squared.items()}
        object.__setattr__(self, "mu", mu)
        object.__setattr__(self, "spacing", {t: 1.0 / v for t, v in nu.items()})
        planes = {
            t: count_planes(s, _offset(self.a, self.m, self.c, s)) for t, s in self.vectors.items()
        }
        object.__setattr__(self, "planes", planes)

    @property
    def dimensions(self) -> list[int]:
        return sorted(self.nu_squared)

    def rows(self) -> list[SpectralRow]:
        """One dict per t: t, nu2, nu, spacing, mu, planes, vector, rating."""
        return [
            SpectralRow(
                t=t,
                nu2=self.nu_squared[t],
                nu=self.nu[t],
                spacing=self.spacing[t],
                mu=self.mu[t],
                planes=self.planes[t],
                vector=self.vectors[t],
                rating=knuth_rating(self.mu[t]),
            )
            for t in self.dimensions
        ]

    def title(self) -> str:
        c = f" + {self.c}" if self.c else ""
        return f"spectral test of x' = ({self.a} x{c}) mod {self.m}"

    def _cells(self) -> tuple[list[str], list[list[str]]]:
        header = [
            "t",
            "nu_t^2",
            "nu_t",
            "1/nu_t",
            "mu_t",
            "planes",
            "shortest dual vector",
            "rating",
        ]
        body = [
            [
                str(row["t"]),
                str(row["nu2"]),
                f"{row['nu']:.6g}",
                f"{row['spacing']:.4g}",
                f"{row['mu']:.4g}",
                str(row["planes"]),
                "(" + ", ".join(str(x) for x in row["vector"]) + ")",
                str(row["rating"]),
            ]
            for row in self.rows()
        ]
        return header, body

    def __str__(self) -> str:
        header, body = self._cells()
        widths = [max(len(r[i]) for r in [header, *body]) for i in range(len(header))]
        lines = [self.title()]
        for n, row in enumerate([header, *body]):
            cells = [
                cell.ljust(w) if i >= 6 else cell.rjust(w)
                for i, (cell, w) in enumerate(zip(row, widths, strict=True))
            ]
            lines.append("  ".join(cells).rstrip())
            if n == 0:
                lines.append("  ".join("-" * w for w in widths))
        lines.append(
            "planes: hyperplanes of the shortest dual vector's family meeting [0,1)^t; "
            "mu_t >= 0.1 passes (Knuth)"
        )
        return "\n".join(lines)

    def __rich__(self):  # noqa: ANN204
        from rich.table import Table

        header, body = self._cells()
        table = Table(title=self.title())
        for i, name in enumerate(header):
            table.add_column(name, justify="left" if i >= 6 else "right")
        styles = {"fails": "bold red", "marginal": "yellow", "passes": "", "excellent": "green"}
        for row in body:
            table.add_row(*row, style=styles.get(row[-1], ""))
        return table


def spectral_test(a: int, m: int, c: int = 0, t_max: int = 6) -> SpectralResult:
    """Knuth's spectral test of ``x' = (a x + c) mod m`` for t = 2..t_max, exactly.

    ``c`` does not change the lattice (only shifts it), hence not nu_t; it is used to
    place the planes when counting them.
    """
    _check(a, m, t_max, c)
    nu2, vectors = _algorithm_s(a, m, t_max)
    return SpectralResult(a=a, m=m, c=int(c), t_max=t_max, nu_squared=nu2, vectors=vectors)


def shortest_dual_vector(a: int, m: int, t: int) -> Vector:
    """A shortest nonzero s with s_1 + a s_2 + ... + a^{t-1} s_t = 0 (mod m).

    The sign is chosen so that the first nonzero entry is positive; RANDU (a = 65539,
    m = 2^31, t = 3) gives (9, -6, 1): 9 x_k - 6 x_{k+1} + x_{k+2} = 0 (mod 2^31).
    """
    _check(a, m, t)
    return _algorithm_s(a, m, t)[1][t]


def spectral_table_text(result: SpectralResult) -> str:
    """The result as a plain-text table (for the CLI)."""
    return str(result)


def brute_force_nu_squared(a: int, m: int, t: int, radius: int | None = None) -> int:
    """nu_t^2 by enumerating s_2..s_t in a box (for checking; exponential in t).

    For each (s_2, ..., s_t) the best s_1 is the residue of -(a s_2 + ...) nearest 0, so
    only t - 1 coordinates are enumerated. With ``radius`` >= nu_t the answer is exact
    (every coordinate of a shortest vector is at most nu_t in size); the default radius
    ``isqrt(2 m) + 1`` is safe since nu_t <= nu_2 and nu_2^2 <= (2 / sqrt(3)) m (Hermite).
    """
    import numpy as np

    if radius is None:
        radius = isqrt(2 * m) + 1
    if t == 1:
        return m * m
    best = m * m
    powers = [pow(a, j, m) for j in range(1, t)]
    axis = np.arange(-radius, radius + 1, dtype=np.int64)
    grids = np.meshgrid(*([axis] * (t - 1)), indexing="ij", sparse=True)
    residue = np.zeros((1,) * (t - 1), dtype=np.int64)
    norm = np.zeros((1,) * (t - 1), dtype=np.int64)
    for g, pw in zip(grids, powers, strict=True):
        residue = (residue + g * pw) % m
        norm = norm + g * g
    s1 = np.minimum(residue, m - residue)  # |s_1| for s_1 = -(...) mod m nearest 0
    total = s1 * s1 + norm
    total[(s1 == 0) & (norm == 0)] = m * m  # the zero vector does not count
    best = min(best, int(total.min()))
    return best
