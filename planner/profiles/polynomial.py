"""Minimal-degree polynomial through constraints on s, v, a, j (value of a derivative at a time).

Solved exactly in rational arithmetic (`fractions.Fraction`, decimals taken as written: 0.569 ->
569/1000) so the paper's coefficients are reproduced without round-off; with `method="float"` (or
for big systems) the system is solved in a Chebyshev basis on the constraint span, which stays well
conditioned where monomials do not, with an `IllConditionedWarning` when even that basis is near
singular.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction

import numpy as np
from numpy.polynomial import chebyshev as C
from numpy.polynomial import polynomial as P

ORDERS = {"s": 0, "v": 1, "a": 2, "j": 3}
EXACT_MAX_CONSTRAINTS = 40
COND_WARN = 1e10


class IllConditionedWarning(UserWarning):
    """The float solve's matrix is near singular: the coefficients may be dominated by round-off."""


def _frac(x: float | int | Fraction | str) -> Fraction:
    if isinstance(x, Fraction):
        return x
    if isinstance(x, float | np.floating):
        if not math.isfinite(x):
            raise ValueError(f"constraint value {x}: must be finite")
        return Fraction(repr(float(x)))
    if isinstance(x, np.integer):
        return Fraction(int(x))
    return Fraction(x)


@dataclass(frozen=True)
class Constraint:
    """d^order s / dt^order at `time` equals `value`; order 0..7 (s, v, a, j, ...)."""

    order: int
    time: Fraction
    value: Fraction

    def __post_init__(self) -> None:
        if not (isinstance(self.order, int) and 0 <= self.order <= 7):
            raise ValueError(f"order = {self.order!r}: must be an int in [0, 7] (s, v, a, j, ...)")


def con(kind: str | int, time: float | Fraction | str, value: float | Fraction | str) -> Constraint:
    """Constraint from 's'|'v'|'a'|'j' (or an order) at a time: con('a', 0.3, 0)."""
    if isinstance(kind, str):
        if kind not in ORDERS:
            raise ValueError(f"kind = {kind!r}: must be one of {sorted(ORDERS)} or an int order")
        kind = ORDERS[kind]
    return Constraint(kind, _frac(time), _frac(value))


@dataclass(frozen=True)
class Poly:
    """A polynomial in t, ascending coefficients; `exact` holds the rational ones when solved
    exactly."""

    coeffs: np.ndarray
    exact: tuple[Fraction, ...] | None = None

    @property
    def degree(self) -> int:
        nz = np.flatnonzero(self.coeffs)
        return int(nz[-1]) if nz.size else 0

    def deriv(self, k: int = 1) -> Poly:
        ex = None
        if self.exact is not None:
            ex = tuple(c * math.perm(i, k) for i, c in enumerate(self.exact) if i >= k) or (
                Fraction(0),
            )
        return Poly(P.polyder(self.coeffs, k) if len(self.coeffs) > k else np.zeros(1), ex)

    def __call__(self, t: np.ndarray | float, k: int = 0) -> np.ndarray:
        return P.polyval(np.asarray(t, dtype=float), self.deriv(k).coeffs if k else self.coeffs)

    def extrema(self, k: int = 0, t0: float = 0.0, t1: float = 1.0) -> tuple[float, float]:
        """(min, max) of the k-th derivative on [t0, t1], from the roots of the (k+1)-th."""
        d = self.deriv(k)
        cand = [t0, t1]
        dd = d.deriv(1).coeffs
        if np.any(dd):
            r = (
                P.polyroots(np.trim_zeros(dd, "b"))
                if len(np.trim_zeros(dd, "b")) > 1
                else np.array([])
            )
            cand += [x.real for x in r if abs(x.imag) < 1e-9 and t0 <= x.real <= t1]
        vals = d(np.array(cand))
        return float(vals.min()), float(vals.max())


def _row(order: int, t: Fraction, n: int) -> list[Fraction]:
    return [
        Fraction(math.perm(p, order)) * t ** (p - order) if p >= order else Fraction(0)
        for p in range(n)
    ]


def _rref_solve(
    rows: list[list[Fraction]], rhs: list[Fraction]
) -> tuple[list[Fraction] | None, int, bool]:
    """Gauss-Jordan over the rationals: (a solution with free unknowns 0 or None, rank,
    consistent)."""
    m = [r[:] + [b] for r, b in zip(rows, rhs, strict=True)]
    n = len(rows[0])
    pivots: list[int] = []
    r = 0
    for c in range(n):
        piv = next((i for i in range(r, len(m)) if m[i][c] != 0), None)
        if piv is None:
            continue
        m[r], m[piv] = m[piv], m[r]
        inv = 1 / m[r][c]
        m[r] = [x * inv for x in m[r]]
        for i in range(len(m)):
            if i != r and m[i][c] != 0:
                f = m[i][c]
                m[i] = [a - f * b for a, b in zip(m[i], m[r], strict=True)]
        pivots.append(c)
        r += 1
        if r == len(m):
            break
    if any(row[-1] != 0 for row in m[r:]):
        return None, r, False
    x = [Fraction(0)] * n
    for i, c in enumerate(pivots):
        x[c] = m[i][-1]
    return x, r, True


def _solve_exact(cons: Sequence[Constraint], extra_degree: int) -> Poly:
    m = len(cons)
    rhs = [c.value for c in cons]
    for n in range(m, m + extra_degree + 1):
        rows = [_row(c.order, c.time, n) for c in cons]
        x, rank, ok = _rref_solve(rows, rhs)
        if not ok:
            continue
        if rank < n:  # not unique at this size: the lowest consistent size may still fix it
            unique = False
            for n2 in range(1, n):
                x2, rank2, ok2 = _rref_solve([_row(c.order, c.time, n2) for c in cons], rhs)
                if ok2:
                    x, unique = x2, rank2 == n2
                    break
            if not unique:
                warnings.warn(
                    "constraints do not fix a unique polynomial; free coefficients set to 0",
                    stacklevel=3,
                )
        while len(x) > 1 and x[-1] == 0:
            x = x[:-1]
        return Poly(np.array([float(v) for v in x]), tuple(x))
    raise ValueError(
        f"no polynomial of degree <= {m + extra_degree - 1} meets the {m} constraints "
        "(inconsistent, e.g. two values of one derivative at one time)"
    )


def _solve_float(cons: Sequence[Constraint]) -> Poly:
    n = len(cons)
    ts = np.array([float(c.time) for c in cons])
    lo, hi = float(ts.min()), float(ts.max())
    half = (hi - lo) / 2.0 or 1.0
    mid = (hi + lo) / 2.0
    mat = np.zeros((n, n))
    for i, c in enumerate(cons):
        x = (float(c.time) - mid) / half
        for k in range(n):
            basis = np.zeros(n)
            basis[k] = 1.0
            mat[i, k] = (
                C.chebval(x, C.chebder(basis, c.order)) / half**c.order
                if c.order
                else C.chebval(x, basis)
            )
    cond = np.linalg.cond(mat)
    if not np.isfinite(cond) or cond > COND_WARN:
        warnings.warn(
            f"constraint matrix condition number {cond:.3g} > {COND_WARN:g} even in a Chebyshev "
            "basis",
            IllConditionedWarning,
            stacklevel=3,
        )
    ch = np.linalg.lstsq(mat, np.array([float(c.value) for c in cons]), rcond=None)[0]
    mono = C.cheb2poly(ch)  # in x = (t - mid) / half; expand back to t
    coeffs = np.zeros(n)
    lin = np.array([-mid / half, 1.0 / half])
    acc = np.array([1.0])
    for k in range(n):
        coeffs[: len(acc)] += mono[k] * acc if k < len(mono) else 0.0
        acc = P.polymul(acc, lin)
    return Poly(np.trim_zeros(coeffs, "b") if np.any(coeffs) else np.zeros(1))


def solve(cons: Sequence[Constraint], method: str = "auto", extra_degree: int = 4) -> Poly:
    """The minimal-degree polynomial meeting every constraint (exact unless float is asked for or
    m > 40)."""
    if method not in ("auto", "exact", "float"):
        raise ValueError(f"method = {method!r}: must be 'auto', 'exact' or 'float'")
    if not cons:
        raise ValueError("cons: need at least one constraint")
    if method == "exact" or (method == "auto" and len(cons) <= EXACT_MAX_CONSTRAINTS):
        return _solve_exact(cons, extra_degree)
    return _solve_float(cons)


def monomial_condition(cons: Sequence[Constraint]) -> float:
    """Condition number of the monomial (Vandermonde-like) system: how hard a float solve would
    be."""
    n = len(cons)
    mat = np.array([[float(v) for v in _row(c.order, c.time, n)] for c in cons])
    return float(np.linalg.cond(mat))
