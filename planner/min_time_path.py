"""The fastest slosh-safe rest-to-rest motion along a whole smooth planar path (no stop at corners).

Decision variable: the path coordinate's jerk s''' piecewise constant on N equal intervals of [0, T] (the path
velocity v = s' follows, as TOPP-RA's path parametrisation but in time, because the slosh is a dynamic state
that evolves in time, not in s). The container translates (upright): its acceleration is
    p'' = X'(s) a + X''(s) v^2      (X'' = curvature x normal),
and the pendulum (linearised eq. 18, the one `min_time_ltv` plans on) is linear time-varying along the path:
    phi'' = -2 zeta w phi' - w^2(t) phi - p''_x / l,      w^2(t) = (g + p''_z(t)) / l.
Limits together: |p''| <= a_max (Cartesian: the tangential part and the curvature's v^2 part), |s'''| <= j_max,
0 <= v <= v_max, |phi| <= phi_max on a fine grid while moving, free-slosh amplitude <= phi_res at arrival, and
optionally the arm's joint rates and accelerations through q' = G(s) v, q'' = G(s) a + G'(s) v^2.
Sequential LP: the geometry X'(s), X''(s), G(s) and the stiffness w^2 are taken on the previous iterate's
schedule s(t/T), and v^2 ~ 2 v_prev v - v_prev^2; at the fixed point the linearisation is exact. For a fixed T
one LP (HiGHS) maximises s(T) subject to all of that; T is root-found on s(T) = L (secant on a bracket) while
the schedule is refreshed from each LP solution. The finished plan is simulated on the true geometry (v^2 exact,
RK4 on a 4x finer grid, eq. 18's nonlinear pendulum with the consistent signs) and re-planned with all phi
limits shrunk by the excess until it passes.

Status (issue 16 item 2, not finished): the plan it returns is checked safe in eq. 18 on the true geometry, but
the linearisation's fixed point does not settle reliably (r(T) is not monotone from one T to the next), so the
check shrinks the budget (to 0.67 on the paper's path with 0.02 m of arcs: 1.656 s, 90 LPs, ~13 s of planning)
and the result is neither near-optimal nor fast; with the paper's 0.005 m of arcs: 2.404 s (budget 0.43,
~25 s of planning), worse than the corner-stopping polyline plan's 1.760 s. Not wired into [timing]; no lower bound yet.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import expm
from scipy.optimize import linprog

from planner.min_time_segment import octagon_rows
from planner.plane_curve import PlaneCurve
from planner.slosh.params import SloshParams

OCT = np.array([(math.cos(k * math.pi / 4), math.sin(k * math.pi / 4)) for k in range(8)])
INSCRIBED = math.cos(math.pi / 8)   # the octagon inside the circle |p''| <= a_max: conservative


@dataclass(frozen=True)
class PathLimits:
    a_max: float           # m/s^2: Cartesian acceleration of the container
    j_max: float           # m/s^3: path jerk s'''
    phi_max: float         # rad while moving
    phi_res: float         # rad: free-slosh amplitude at arrival
    v_max: float = 10.0    # m/s
    qd_max: np.ndarray | None = None    # rad/s per joint (with `joint_gains`)
    qdd_max: float | None = None        # rad/s^2


@dataclass
class PathPlan:
    duration: float
    jerks: np.ndarray      # (N,) m/s^3 on equal intervals of duration/N
    lp_solves: int
    budget: float          # fraction of the phi limits the final LP was given
    check_peak: float      # rad: eq. 18 (nonlinear pendulum) on the true geometry
    check_residual: float  # rad
    plan_seconds: float
    history: list = field(default_factory=list)

    def evaluate(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(s, v, a) at times t in [0, duration] (clamped)."""
        return _kinematics(self.jerks, self.duration, np.clip(t, 0.0, self.duration))


def _kinematics(jerks: np.ndarray, duration: float, t: np.ndarray) -> tuple[np.ndarray, ...]:
    n = jerks.size
    h = duration / n
    k = np.minimum((t / h).astype(int), n - 1)
    a0 = np.concatenate([[0.0], np.cumsum(jerks * h)])
    v0 = np.concatenate([[0.0], np.cumsum(a0[:-1] * h + jerks * h**2 / 2)])
    s0 = np.concatenate([[0.0], np.cumsum(v0[:-1] * h + a0[:-1] * h**2 / 2 + jerks * h**3 / 6)])
    u = t - k * h
    j = jerks[k]
    return (s0[k] + v0[k] * u + a0[k] * u**2 / 2 + j * u**3 / 6, v0[k] + a0[k] * u + j * u**2 / 2,
            a0[k] + j * u)


def _gains(n: int, sub: int, h: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(S, V, A) (M+1, n): s, v, a at the fine points per unit jerk of each interval (exact, cubic)."""
    m = n * sub
    d = h / sub
    t = np.arange(m + 1) * d
    tk = np.arange(n) * h
    u = np.clip(t[:, None] - tk[None, :], 0.0, None)
    w = np.clip(t[:, None] - tk[None, :] - h, 0.0, None)   # jerk on [tk, tk + h]: difference of two ramps
    return (u**3 - w**3) / 6, (u**2 - w**2) / 2, u - w


def _pendulum_steps(p: SloshParams, w2: np.ndarray, d: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per fine step (w^2 frozen): x+ = F x + G0 u_k + G1 u_{k+1}, x = (phi, phi'), input u = -p''_x / l
    linear over the step (first-order hold, exact via the augmented matrix exponential)."""
    m = w2.size
    big = np.zeros((m, 4, 4))
    big[:, 0, 1] = 1.0
    big[:, 1, 0] = -w2
    big[:, 1, 1] = -2 * p.zeta * p.omega_n
    big[:, 1, 2] = 1.0      # u
    big[:, 2, 3] = 1.0 / d  # u' = (u1 - u0)/d
    e = expm(big * d)
    f = e[:, :2, :2]
    gu, gr = e[:, :2, 2], e[:, :2, 3]   # response to u0 and to the ramp (u1 - u0)
    return f, gu - gr, gr


class _Problem:
    def __init__(self, p: SloshParams, curve: PlaneCurve, lim: PathLimits, n: int, sub: int, joint_gains) -> None:
        self.p, self.curve, self.lim, self.n, self.sub = p, curve, lim, n, sub
        self.joint_gains = joint_gains
        self.rows = np.vstack([octagon_rows(p), -octagon_rows(p)])
        self.solves = 0

    def lp(self, duration: float, sched: tuple[np.ndarray, np.ndarray, np.ndarray], trust: float):
        """At fixed T, on the schedule (s, sigma = v T, p''_z) sampled at the M+1 fine points of unit time: the
        smallest r with |phi| <= r phi_max, residual <= r phi_res, s(T) = L, rest at both ends, the other limits,
        and |s - s_sched| <= trust at the knots (the linearisation's trust region). Returns (r, jerks)."""
        p, lim, n, sub = self.p, self.lim, self.n, self.sub
        h = duration / n
        d = h / sub
        S, V, A = _gains(n, sub, h)
        sb, vb = sched[0], sched[1] / duration
        _, x1, x2 = self.curve.geometry(sb)
        # p'' ~ X' a + X'' (2 vb v - vb^2): affine in jerks, columns [n jerks | constant]
        acc = [np.hstack([x1[:, i:i + 1] * A + (2 * x2[:, i] * vb)[:, None] * V, (-x2[:, i] * vb**2)[:, None]])
               for i in range(2)]
        w2 = np.maximum(p.g + sched[2], 0.05 * p.g) / p.length
        f, g0, g1 = _pendulum_steps(p, w2[:-1], d)
        u = -acc[0] / p.length
        x = np.zeros((sub * n + 1, 2, n + 1))
        for k in range(sub * n):
            x[k + 1] = f[k] @ x[k] + np.outer(g0[k], u[k]) + np.outer(g1[k], u[k + 1])
        phi = x[1:, 0]
        knots = slice(sub, None, sub)
        rows, rhs = [], []

        def add(mat: np.ndarray, bound, r_coef: float = 0.0) -> None:
            rows.append(np.hstack([mat[:, :n], np.full((mat.shape[0], 1), -r_coef)]))
            rhs.append(bound - mat[:, n])

        add(phi, 0.0, lim.phi_max)
        add(-phi, 0.0, lim.phi_max)
        add(self.rows @ x[-1], 0.0, lim.phi_res * INSCRIBED)
        ax, az = acc[0][knots], acc[1][knots]
        for c, s in OCT:
            add(c * ax + s * az, lim.a_max * INSCRIBED)
        zero = np.zeros((n, 1))
        vk = np.hstack([V[knots], zero])
        add(vk, lim.v_max)
        add(-vk, 0.0)
        sk = np.hstack([S[knots], zero])
        add(sk, sb[knots] + trust)
        add(-sk, trust - sb[knots])
        if self.joint_gains is not None and lim.qd_max is not None:
            gq, dgq = self.joint_gains(sb[knots])
            for i in range(gq.shape[1]):
                qd = np.hstack([gq[:, i:i + 1] * V[knots], zero])
                add(qd, lim.qd_max[i])
                add(-qd, lim.qd_max[i])
                qdd = np.hstack([gq[:, i:i + 1] * A[knots] + (2 * dgq[:, i] * vb[knots])[:, None] * V[knots],
                                 (-dgq[:, i] * vb[knots] ** 2)[:, None]])
                add(qdd, lim.qdd_max)
                add(-qdd, lim.qdd_max)
        a_eq = np.hstack([np.vstack([S[-1], V[-1], A[-1]]), np.zeros((3, 1))])
        cost = np.zeros(n + 1)
        cost[n] = 1.0
        res = linprog(cost, A_ub=np.vstack(rows), b_ub=np.concatenate(rhs), A_eq=a_eq,
                      b_eq=np.array([self.curve.length, 0.0, 0.0]),
                      bounds=[(-lim.j_max, lim.j_max)] * n + [(0.0, None)], method="highs")
        self.solves += 1
        if res.status != 0:
            return math.inf, None
        return float(res.x[n]), res.x[:n]

    def ratio(self, duration: float, sched, iters: int = 6, tol: float = 1e-4):
        """The fixed point at T: re-linearise on each solution until the schedule stops moving (trust region
        shrinking); returns (slosh ratio r, jerks, its own schedule)."""
        m = self.n * self.sub
        trust = 0.1 * self.curve.length
        best = (math.inf, None, sched)
        for _ in range(iters):
            r, jer = self.lp(duration, sched, trust)
            if jer is None:
                trust *= 2.0
                continue
            new = _schedule(jer, duration, self.curve, m)
            move = float(np.max(np.abs(new[0] - sched[0])))
            sched = new
            best = (r, jer, new)
            if move <= tol * self.curve.length:
                break
            trust = max(0.5 * move, 1e-3 * self.curve.length)
        return best


def _schedule(jerks: np.ndarray, duration: float, curve: PlaneCurve, m: int) -> tuple[np.ndarray, ...]:
    """(s, v T, p''_z) at the m+1 fine points of unit time, from a plan (v^2 exact)."""
    t = np.linspace(0.0, duration, m + 1)
    s, v, a = _kinematics(jerks, duration, t)
    _, x1, x2 = curve.geometry(s)
    return s, v * duration, x1[:, 1] * a + x2[:, 1] * v**2


def _initial(curve: PlaneCurve, lim: PathLimits, m: int) -> tuple[float, tuple[np.ndarray, ...]]:
    """A quintic rest-to-rest guess whose peak acceleration is a_max / 2 (the LP moves it from there)."""
    L = curve.length
    T = math.sqrt(5.7735 * L / (0.5 * lim.a_max))
    tau = np.linspace(0.0, 1.0, m + 1)
    s = L * (10 * tau**3 - 15 * tau**4 + 6 * tau**5)
    sig = L * (30 * tau**2 - 60 * tau**3 + 30 * tau**4)
    return T, (s, sig, np.zeros(m + 1))


def check(p: SloshParams, curve: PlaneCurve, jerks: np.ndarray, duration: float, fine: int) -> tuple[float, float]:
    """(peak |phi| while moving, residual amplitude at arrival): eq. 18's pendulum (consistent signs, translation)
    on the true geometry, RK4 on `fine` steps. l phi'' = -l 2 zeta w phi' - (g + a_z) sin phi - a_x cos phi."""
    t = np.linspace(0.0, duration, 2 * fine + 1)
    s, v, a = _kinematics(jerks, duration, t)
    _, x1, x2 = curve.geometry(s)
    acc = x1 * a[:, None] + x2 * (v**2)[:, None]
    ell, c = p.length, 2 * p.zeta * p.omega_n

    def rhs(k: int, y: np.ndarray) -> np.ndarray:
        ax, az = acc[k]
        return np.array([y[1], -c * y[1] - ((p.g + az) * math.sin(y[0]) + ax * math.cos(y[0])) / ell])

    y, dt, peak = np.zeros(2), duration / fine, 0.0
    for i in range(fine):
        k = 2 * i
        k1 = rhs(k, y)
        k2 = rhs(k + 1, y + 0.5 * dt * k1)
        k3 = rhs(k + 1, y + 0.5 * dt * k2)
        k4 = rhs(k + 2, y + dt * k3)
        y = y + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        peak = max(peak, abs(y[0]))
    zw, wd = p.zeta * p.omega_n, p.omega_d
    return peak, float(math.hypot(y[0], (y[1] + zw * y[0]) / wd))


def plan_path(p: SloshParams, curve: PlaneCurve, lim: PathLimits, n: int = 80, sub: int = 3,
              rel_tol: float = 1e-3, joint_gains=None, check_rounds: int = 4) -> PathPlan:
    """The sequential-LP min-time plan along `curve` (module doc). joint_gains: s -> (G (k, 6), G' (k, 6)).

    r(T), the smallest slosh ratio a motion of duration T needs, falls with T; the plan is the root of
    r(T) = budget (secant inside a bracket), each r(T) at its own linearisation fixed point."""
    t0 = time.process_time()
    prob = _Problem(p, curve, lim, n, sub, joint_gains)
    m = n * sub
    budget, hist = 1.0, []
    T, sched = _initial(curve, lim, m)
    for _ in range(check_rounds):
        lo, hi, best = None, None, None   # r(lo) > budget >= r(hi)
        for _ in range(40):
            r, jer, own = prob.ratio(T, sched)
            hist.append((T, r))
            if jer is not None:
                sched = own
            if r <= budget:
                hi, best = (T, r), jer
            else:
                lo = (T, r)
            if hi is not None and lo is not None and hi[0] / lo[0] - 1 <= rel_tol:
                break
            if hi is None:
                T *= 1.3
            elif lo is None:
                T *= 0.85
            else:   # secant on r, kept inside the bracket
                if math.isfinite(lo[1]):
                    x = lo[0] + (budget - lo[1]) * (hi[0] - lo[0]) / (hi[1] - lo[1])
                else:
                    x = 0.5 * (lo[0] + hi[0])
                span = hi[0] - lo[0]
                T = min(max(x, lo[0] + 0.1 * span), hi[0] - 0.1 * span)
        if best is None:
            raise RuntimeError(f"no feasible plan found along the path (last T = {T:.3f} s)")
        peak, resid = check(p, curve, best, hi[0], 4 * m)
        excess = max(peak / lim.phi_max, resid / lim.phi_res)
        plan = PathPlan(hi[0], best, prob.solves, budget, peak, resid, time.process_time() - t0, hist)
        if excess <= 1.0:
            return plan
        budget *= (1.0 - 1e-3) / excess
        T = hi[0]
    raise RuntimeError(f"eq. 18 check still over the limits after {check_rounds} rounds (budget {budget:.4f})")
