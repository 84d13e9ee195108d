"""Minimum time of one rest-to-rest segment under slosh, acceleration and jerk limits: LP + root
finding.

Model: x = (s, v, a, phi, phi'), jerk u piecewise constant on N equal intervals of T / N, and phi''
= -w^2 phi - 2 zeta w phi' - (cos theta_a / l) a, discretised exactly (expm) on each fine step. w^2
is the constant w_n^2 (eq. 19) or, given a stiffness schedule, w^2(t) = (g + a_nom(t) sin theta_a) /
l frozen per fine step (the linearised eq. 18 about a nominal acceleration, `min_time_ltv`): the LP
stays linear in the jerks. For a fixed T the farthest reachable distance D(T) under all limits is
one LP (maximise s(T)):
  |u| <= j_max, |a| <= a_max at the knots (exact: a is piecewise linear), 0 <= v <= v_max at the
  knots, |phi| <= phi_max - margin on a grid `sub` times finer, with
  margin = (max w^2 phi_max + |c| a_max / l) h^2 / 8 bounding the overshoot between grid points,
  v(T) = a(T) = 0, and the free-slosh amplitude at T inside the regular octagon inscribed in the
  circle of radius `residual` (a linear inner approximation).
The minimum time is the root of D(T) = L, found by the Illinois (regula falsi) method inside a
bracket whose lower end is Ruckig's time: nothing rest-to-rest under the same a, j, v limits is
faster.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm
from scipy.optimize import linprog

from planner.min_time.ltv import jerk_steps
from planner.slosh.params import SloshParams

# HiGHS itself (scipy's binding): ranged rows and a warm-start basis, which linprog cannot pass
try:
    import scipy.optimize._highspy._core as _highs
except ImportError:  # pragma: no cover - another scipy layout: linprog, cold
    _highs = None

NX = 5


@dataclass(frozen=True)
class Limits:
    a_max: float  # m/s^2
    j_max: float  # m/s^3
    phi_max: float  # rad, during the motion
    phi_res: float  # rad, residual amplitude after arrival
    v_max: float = 10.0  # m/s

    def __post_init__(self) -> None:
        for name, hi in (
            ("a_max", 1e3),
            ("j_max", 1e5),
            ("phi_max", 1.0),
            ("phi_res", 1.0),
            ("v_max", 1e3),
        ):
            val = getattr(self, name)
            if not (0.0 < val <= hi):
                raise ValueError(f"{name} = {val}: must be in (0, {hi:g}]")


Schedule = Callable[[float, int], np.ndarray]  # (T, M) -> w^2 on each of M fine steps


def segment_step(
    p: SloshParams, cos_th: float, h: float, w2: float | np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Exact zero-order-hold step (Ad, Bd) of the 5-state model with jerk input over h; w2 None:
    w_n^2.

    With an array w2 of M values: M steps at once, shapes (M, 5, 5) and (M, 5).
    """
    w2 = np.asarray(p.omega_n**2 if w2 is None else w2, dtype=float)
    a = np.zeros((*w2.shape, NX + 1, NX + 1))
    a[..., 0, 1] = a[..., 1, 2] = a[..., 3, 4] = 1.0
    a[..., 4, 2], a[..., 4, 3], a[..., 4, 4] = -cos_th / p.length, -w2, -p.damping_per_mass
    a[..., 2, NX] = 1.0
    e = expm(a * h)
    return e[..., :NX, :NX], e[..., :NX, NX]


@dataclass(frozen=True)
class SegmentLP:
    """The fine-grid response of the segment to each jerk interval, for one (cos theta, T, N,
    sub)."""

    free: np.ndarray  # (M+1, 5): response to the initial slosh state
    gain: np.ndarray  # (M+1, 5, N): response to a unit jerk on each interval
    sub: int

    @classmethod
    def build(
        cls,
        p: SloshParams,
        cos_th: float,
        duration: float,
        n: int,
        sub: int,
        x0: tuple[float, float],
        schedule: Schedule | None = None,
    ) -> SegmentLP:
        m = n * sub
        free = np.empty((m + 1, NX))
        free[0] = [0.0, 0.0, 0.0, x0[0], x0[1]]
        if (
            schedule is None
        ):  # time-invariant: one step, the gains are shifts of one impulse response
            ad, bd = segment_step(p, cos_th, duration / m)
            imp = np.empty((m + 1, NX))
            imp[0] = 0.0
            for k in range(m):
                free[k + 1] = ad @ free[k]
                imp[k + 1] = ad @ imp[k] + (bd if k < sub else 0.0)
            idx = np.arange(m + 1)[:, None] - sub * np.arange(n)[None, :]
            gain = np.where((idx >= 0)[:, :, None], imp[np.clip(idx, 0, None)], 0.0).transpose(
                0, 2, 1
            )
            return cls(free, gain, sub)
        ads, bds = jerk_steps(p, cos_th, duration / m, schedule(duration, m))
        gain = np.zeros((m + 1, NX, n))
        for k in range(m):
            free[k + 1] = ads[k] @ free[k]
            gain[k + 1] = ads[k] @ gain[k]
            gain[k + 1, :, k // sub] += bds[k]
        return cls(free, gain, sub)


def octagon_rows(p: SloshParams) -> np.ndarray:
    """Four unit directions in the free-slosh amplitude plane (phi, (phi' + zeta w phi) / w_d),
    as rows on (phi, phi'): |row . x| <= r for all 8 signs is the regular octagon circumscribed
    about amplitude r."""
    zw, wd = p.zeta * p.omega_n, p.omega_d
    r = math.sqrt(0.5)
    dirs = np.array([(1.0, 0.0), (0.0, 1.0), (r, r), (r, -r)])
    return np.column_stack([dirs[:, 0] + dirs[:, 1] * zw / wd, dirs[:, 1] / wd])


def octagon(p: SloshParams, radius: float) -> tuple[np.ndarray, float]:
    """Rows (on phi, phi') of the octagon inscribed in the residual circle, and its bound."""
    rows = octagon_rows(p)
    return np.vstack([rows, -rows]), radius * math.cos(math.pi / 8.0) * (
        1.0 - 1e-4
    )  # strictly inside


def solve_segment(
    p: SloshParams,
    cos_th: float,
    duration: float,
    n: int,
    lim: Limits,
    residual: float,
    x0: tuple[float, float],
    length: float | None = None,
    sub: int = 3,
    schedule: Schedule | None = None,
    warm: dict | None = None,
):
    """The LP at fixed T: with `length` None maximise s(T) and return (D, u); else meet s(T) =
    length.

    warm: a dict of warm-start bases, updated (one per LP shape); None: a cold start.
    Returns (distance or nan if infeasible, jerks or None).
    """
    lp = SegmentLP.build(p, cos_th, duration, n, sub, x0, schedule)
    g, f = lp.gain, lp.free
    h = duration / (n * sub)
    w2_max = (
        p.omega_n**2
        if schedule is None
        else max(p.omega_n**2, float(np.max(schedule(duration, n * sub))))
    )
    margin = (w2_max * lim.phi_max + abs(cos_th) * lim.a_max / p.length) * h * h / 8.0
    pb = lim.phi_max - margin
    knots = g[::sub]
    oct_rows, oct_b = octagon(p, residual)
    if _highs is None:
        return _solve_linprog(g, f, knots, pb, n, lim, oct_rows, oct_b, length)
    # the same LP as two-sided rows: |phi| <= pb, |a| <= a_max, 0 <= v <= v_max, the octagon, v(T) =
    # a(T) = 0, and s(T) (free when maximised, = length when met)
    oct4, oct_f = oct_rows[:4] @ g[-1, 3:], oct_rows[:4] @ f[-1, 3:]
    a_rows = np.concatenate([g[1:, 3], knots[1:, 2], knots[1:, 1], oct4, g[-1, 1:3], g[-1, :1]])
    inf = _highs.kHighsInf
    s_lo, s_hi = (-inf, inf) if length is None else (length, length)
    lo = np.concatenate(
        [-pb - f[1:, 3], np.full(n, -lim.a_max), np.zeros(n), -oct_b - oct_f, [0.0, 0.0, s_lo]]
    )
    hi = np.concatenate(
        [
            pb - f[1:, 3],
            np.full(n, lim.a_max),
            np.full(n, lim.v_max),
            oct_b - oct_f,
            [0.0, 0.0, s_hi],
        ]
    )
    cost = -g[-1, 0] if length is None else np.zeros(n)
    x = highs_solve(a_rows, lo, hi, cost, lim.j_max, warm)
    if x is None:
        return float("nan"), None
    return float(g[-1, 0] @ x), x


def highs_solve(
    a_rows: np.ndarray,
    lo: np.ndarray,
    hi: np.ndarray,
    cost: np.ndarray,
    bound: float | tuple[np.ndarray, np.ndarray],
    warm: dict | None,
) -> np.ndarray | None:
    """min cost x subject to lo <= A x <= hi, |x| <= bound, by HiGHS' dual simplex without
    presolve (the rows are dense), started from the last optimal basis of an LP of the same shape
    in `warm` (the neighbouring T of the root search): a few pivots instead of a cold start. None
    if not optimal."""
    m, n = a_rows.shape
    if isinstance(bound, tuple):  # per-column (lower, upper)
        col_lo, col_hi = (np.ascontiguousarray(b, dtype=float) for b in bound)
    else:
        col_lo, col_hi = np.full(n, -bound), np.full(n, bound)
    solver = _highs._Highs()
    solver.setOptionValue("output_flag", False)
    solver.setOptionValue("presolve", "off")
    # the arrays go in as numpy buffers (a HighsLp's fields are copied element by element: ~5 ms per
    # LP here)
    solver.passModel(
        n,
        m,
        m * n,
        int(_highs.MatrixFormat.kColwise),
        int(_highs.ObjSense.kMinimize),
        0.0,
        np.ascontiguousarray(cost, dtype=float),
        col_lo,
        col_hi,
        np.ascontiguousarray(lo, dtype=float),
        np.ascontiguousarray(hi, dtype=float),
        np.arange(0, m * n + 1, m, dtype=np.int32),
        np.tile(np.arange(m, dtype=np.int32), n),
        np.ascontiguousarray(a_rows.T).ravel(),
        np.zeros(n, dtype=np.int32),
    )
    key = (m, n)
    if warm is not None and key in warm:
        solver.setBasis(warm[key])
    solver.run()
    if solver.getModelStatus() != _highs.HighsModelStatus.kOptimal:
        return None
    if warm is not None:
        warm[key] = solver.getBasis()
    return np.array(solver.getSolution().col_value)


def _solve_linprog(g, f, knots, pb, n, lim, oct_rows, oct_b, length):
    a_ub = np.vstack(
        [
            g[1:, 3],
            -g[1:, 3],
            knots[1:, 2],
            -knots[1:, 2],
            -knots[1:, 1],
            knots[1:, 1],
            oct_rows @ g[-1, 3:],
        ]
    )
    b_ub = np.concatenate(
        [
            pb - f[1:, 3],
            pb + f[1:, 3],
            np.full(n, lim.a_max),
            np.full(n, lim.a_max),
            np.zeros(n),
            np.full(n, lim.v_max),
            oct_b - oct_rows @ f[-1, 3:],
        ]
    )
    if length is None:
        a_eq, b_eq, c = g[-1, 1:3], np.zeros(2), -g[-1, 0]
    else:
        a_eq, b_eq, c = g[-1, 0:3], np.array([length, 0.0, 0.0]), np.zeros(n)
    res = linprog(
        c,
        A_ub=a_ub,
        b_ub=b_ub,
        A_eq=a_eq,
        b_eq=b_eq,
        bounds=(-lim.j_max, lim.j_max),
        method="highs",
    )
    if res.status != 0:
        return float("nan"), None
    return float(g[-1, 0] @ res.x), res.x


@dataclass(frozen=True)
class SegmentPlan:
    duration: float  # s
    jerks: np.ndarray  # (N,) m/s^3 on N equal intervals
    lp_solves: int


def illinois(
    excess: Callable[[float], float],
    lo: float,
    f_lo: float,
    hi: float,
    f_hi: float,
    rel_tol: float,
    max_iter: int,
) -> float:
    """The least T (to rel_tol) with excess(T) >= 0 in a bracket [lo, hi] with excess(hi) >= 0:
    the Illinois (regula falsi) method, each end's value halved when the other end moved twice.
    lo itself if excess(lo) >= 0."""
    if f_lo >= 0.0:
        return lo
    side = 0
    for _ in range(max_iter):
        if hi / lo - 1.0 <= rel_tol:
            break
        t = (lo * f_hi - hi * f_lo) / (f_hi - f_lo) if f_hi != f_lo else 0.5 * (lo + hi)
        t = min(max(t, lo + 0.05 * (hi - lo)), hi - 0.05 * (hi - lo))  # keep off the ends
        ft = excess(t)
        if ft >= 0.0:
            hi, f_hi = t, ft
            if side == 1:
                f_lo *= 0.5
            side = 1
        else:
            lo, f_lo = t, ft
            if side == -1:
                f_hi *= 0.5
            side = -1
    return hi


def min_time_segment(
    p: SloshParams,
    length: float,
    cos_th: float,
    lim: Limits,
    residual: float,
    x0: tuple[float, float],
    t_lower: float,
    h_target: float = 0.01,
    rel_tol: float = 2e-3,
    max_iter: int = 40,
    schedule: Schedule | None = None,
    t_guess: float | None = None,
    warm: dict | None = None,
) -> SegmentPlan:
    """The shortest T whose LP reaches `length` (Illinois method on D(T) - L), and a jerk plan for
    it.

    t_guess (e.g. the previous fixed-point iterate): bracket +-3 % around it first, widened if it
    misses.
    """
    if not length > 0.0:
        raise ValueError(f"length = {length} m: must be > 0")
    if not t_lower > 0.0:
        raise ValueError(f"t_lower = {t_lower} s: must be > 0")
    solves = 0
    warm = {} if warm is None else warm  # each LP starts from the previous one's basis

    def excess(t: float, n: int) -> float:
        nonlocal solves
        solves += 1
        d, _ = solve_segment(p, cos_th, t, n, lim, residual, x0, schedule=schedule, warm=warm)
        return -length if math.isnan(d) else d - length

    if t_guess is not None and t_guess > t_lower:
        n = int(min(max(math.ceil(t_guess / h_target), 16), 64))
        lo, hi = max(t_lower, 0.97 * t_guess), 1.03 * t_guess
        f_lo, f_hi = excess(lo, n), excess(hi, n)
        if (
            f_lo >= 0.0 and lo > t_lower
        ):  # the root is below the bracket: fall back to Ruckig's time
            hi, f_hi, lo = lo, f_lo, t_lower
            f_lo = excess(lo, n)
    else:
        lo = t_lower
        hi = 1.6 * t_lower
        n = int(min(max(math.ceil(1.3 * t_lower / h_target), 16), 64))
        f_lo, f_hi = excess(lo, n), excess(hi, n)
    while f_hi < 0.0:
        if hi > 60.0:
            raise RuntimeError(f"no feasible motion for a {length} m segment within 60 s")
        lo, f_lo, hi = hi, f_hi, hi * 1.6
        n = int(min(max(math.ceil(hi / h_target), 16), 64))
        f_lo, f_hi = excess(lo, n), excess(hi, n)
    hi = illinois(lambda t: excess(t, n), lo, f_lo, hi, f_hi, rel_tol, max_iter)
    _, u = solve_segment(
        p, cos_th, hi, n, lim, residual, x0, length=length, schedule=schedule, warm=warm
    )
    solves += 1
    if u is None:  # the max-distance LP said reachable; meet L exactly a hair later
        hi *= 1.0 + rel_tol
        _, u = solve_segment(
            p, cos_th, hi, n, lim, residual, x0, length=length, schedule=schedule, warm=warm
        )
        solves += 1
        if u is None:
            raise RuntimeError(f"segment LP infeasible at T = {hi:.4f} s although D(T) >= L")
    return SegmentPlan(hi, np.asarray(u), solves)
