"""The fastest slosh-safe motion along a whole curved path: s(t) rest to rest, limits on slosh, the
carried frame's acceleration (curvature included), the path jerk and the robot's axes, all at once.

Why a new planner: the segment planner (`min_time`) must stop at every corner of a polyline; a
smooth path (the GA-IPSO B-spline, the paper's polyline with its 0.005 m of arcs restored) allows no
reason to stop, and there the liquid is driven by the path's curvature as well as its acceleration:
a = X'(s) s'' + X''(s) s'^2.

Decision variable: the path jerk u = s''' piecewise constant on N equal intervals of a duration T
(as the segment LP; TOPP-RA parametrises by s instead, which makes the pendulum's time dynamics
nonlinear). The kinematics (s, v, a) are exact polynomials in u. What is not linear in u is the
geometry at s(t) and the v^2 terms; both are taken on a nominal schedule s0(t) (the previous
iterate, the same shape run in T): X'(s0), X''(s0), gamma(s0), and v^2 ~ v0 v (exact at the fixed
point and at rest). With them the pendulum (eq. 18, consistent signs, linearised in phi; translation
and tilt about the lever D_f, theta_g; stiffness (g + a_pz0) / l frozen per step) is linear
time-varying in u, discretised exactly per step with its forcing held at the step's mean (from the
frame's velocities at the step's ends), and at a fixed T the farthest reachable s(T) is one LP
(HiGHS, warm-started):
  |u| <= j_max;  |phi| <= phi_max - margin on the fine grid;
  0 <= v <= min(v_max, sqrt(a_max / kappa), qd_max / |q'(s0)|) on the fine grid (exact in v;
  kappa the largest within CAP_WINDOW of s0);
  |a| <= a_max at the knots in the path's tangent-normal frame (a 16-gon about the circle, exact
  along the tangent);
  |q'(s0) a + q''(s0) v^2| <= qdd_max at the knots;
  v(T) = a(T) = 0 and the free-slosh amplitude at T in the octagon inscribed in phi_res.
The shortest T with s(T) >= L is root-found (Illinois), the plan becomes the next nominal (damped
once the iterates turn back), until T settles. Then the plan is checked in the truth: the exact
geometry at its own s(t) and the nonlinear eq. 18 (RK4), exact |a|, the axes' rates; a limit class
exceeded is replanned with its limit scaled down by the excess (as `min_time`). Whatever is returned
met the truth. Where it works and where not (measured, docs/slosh_and_timing.md): on the GA-IPSO
spline (curvature < 3 1/m) it settles in 4-11 updates within ~1 % of its local bound; where the
curvature jumps (1.5 mm arcs) a free schedule does not settle (the plan meets the arc a little
before or after its nominal does, and the arc's speed cap and its centripetal acceleration fall on
the wrong steps): there `Phases` pins the time each cut is reached, and `min_time_phases` searches
those times.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from planner.curves.geometry import AxisMap, PathGeometry
from planner.min_time.ltv import jerk_steps
from planner.min_time.segment import Limits, highs_solve, illinois, octagon
from planner.profiles.jerk import PiecewiseJerkProfile
from planner.slosh.excitation import Excitation
from planner.slosh.metrics import residual_amplitude
from planner.slosh.nonlinear import simulate_nonlinear
from planner.slosh.params import SloshParams
from planner.slosh.path import segment_grid

FIXED_POINT_ITER = (
    20  # nominal updates per round at most (4-11 on the GA-IPSO path; pinned cuts 10-20)
)
CHECK_ROUNDS = 6  # truth check / budget shrink rounds at most
SAFETY = 5e-4  # relative room the truth check must leave
DIRECTIONS = 8  # directions of the acceleration polygon in the tangent-normal frame (a 16-gon)
SUB = 3  # fine steps per jerk interval
RELAX = (
    0.25  # damped nominal update once the iterates turn back (a sharp path's oscillate undamped)
)
CAP_WINDOW = (
    1e-3  # m: the curvature speed cap holds for the worst curvature this close to s0 (a free
)
#                         schedule meets a tight arc up to ~1 mm from where its nominal does)
MIN_PHASE_INTERVALS = 4  # jerk intervals per phase at least
W2_FLOOR = 0.1  # of w_n^2: the least stiffness the LP's pendulum is given on a nominal schedule


@dataclass(frozen=True)
class Budget:
    """Fractions of the limits the LP is given (the truth check lowers one when it is exceeded)."""

    phi: float = 1.0
    acc: float = 1.0
    axes: float = 1.0


@dataclass(frozen=True)
class Phases:
    """The path cut at features whose crossing times are pinned: phase k runs from s = bounds[k]
    to bounds[k+1] in ratios[k] of the motion time. One phase: the whole path, nothing pinned.
    Why pin: a feature much shorter than the travel of one jerk interval (a 1.5 mm arc, a sharp
    corner) is met exactly when the plan says, so its geometry falls on the right steps; `rest`
    stops the motion at every inner cut (a polyline's corners)."""

    bounds: np.ndarray  # (P+1,) m: 0 ... L
    ratios: np.ndarray  # (P,) shares of the motion time, summing to 1
    rest: bool = False

    @classmethod
    def whole(cls, length: float) -> Phases:
        return cls(np.array([0.0, float(length)]), np.array([1.0]))

    @property
    def count(self) -> int:
        return int(self.ratios.size)

    def with_ratios(self, ratios: np.ndarray) -> Phases:
        r = np.asarray(ratios, dtype=float)
        return Phases(self.bounds, r / r.sum(), self.rest)

    def knots(self, duration: float, n: int) -> tuple[np.ndarray, np.ndarray]:
        """Jerk-interval boundaries (times, about n intervals shared by the phases' durations, at
        least MIN_PHASE_INTERVALS each) and the index of each cut among them."""
        per = np.maximum(MIN_PHASE_INTERVALS, np.round(n * self.ratios).astype(int))
        cut_t = np.concatenate([[0.0], np.cumsum(self.ratios)]) * duration
        knots = np.concatenate(
            [np.linspace(cut_t[k], cut_t[k + 1], per[k] + 1)[:-1] for k in range(self.count)]
            + [[duration]]
        )
        return knots, np.concatenate([[0], np.cumsum(per)])


@dataclass(frozen=True)
class Nominal:
    """A schedule shape in phase time sigma (phase k: sigma in [k, k + 1], t = t_k + (sigma - k)
    T_k), sampled: s0(sigma) and its sigma-derivatives (m, m, m). One phase: sigma = t / T."""

    sigma: np.ndarray
    s: np.ndarray
    ds: np.ndarray
    dds: np.ndarray

    @classmethod
    def _sampled(cls, evaluate, cut_t: np.ndarray, samples: int) -> Nominal:
        n_ph = cut_t.size - 1
        per = max(50, samples // n_ph)
        sig, s, ds, dds = [], [], [], []
        for k in range(n_ph):
            u = np.linspace(0.0, 1.0, per, endpoint=(k == n_ph - 1))
            span = cut_t[k + 1] - cut_t[k]
            sk, vk, ak = evaluate(cut_t[k] + u * span)
            sig.append(k + u)
            s.append(sk)
            ds.append(vk * span)
            dds.append(ak * span * span)
        return cls(*(np.concatenate(x) for x in (sig, s, ds, dds)))

    @classmethod
    def of_profile(
        cls, prof: PiecewiseJerkProfile, cut_t: np.ndarray | None = None, samples: int = 801
    ) -> Nominal:
        """A plan's shape; cut_t: the times of its phases' cuts (default: one phase)."""
        cuts = np.array([0.0, prof.duration]) if cut_t is None else np.asarray(cut_t, dtype=float)
        return cls._sampled(prof.evaluate, cuts, samples)

    @classmethod
    def of_speed(
        cls, s: np.ndarray, speed: np.ndarray, bounds: np.ndarray | None = None, samples: int = 801
    ) -> Nominal:
        """The shape of a speed profile v(s) (e.g. the kinematic bound's): t(s) by the trapezoid
        rule in 1/v, cut where s crosses `bounds` (default: one phase)."""
        root = np.maximum(speed, 1e-6 * max(float(np.max(speed)), 1e-12))
        t = np.concatenate([[0.0], np.cumsum(2.0 * np.diff(s) / (root[1:] + root[:-1]))])
        grid = np.linspace(0.0, t[-1], 8001)
        s_t = np.interp(grid, t, s)
        v_t = np.gradient(s_t, grid)
        a_t = np.gradient(v_t, grid)

        def evaluate(tq: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
            return np.interp(tq, grid, s_t), np.interp(tq, grid, v_t), np.interp(tq, grid, a_t)

        cuts = np.array([0.0, t[-1]]) if bounds is None else np.interp(bounds, s, t)
        return cls._sampled(evaluate, cuts, samples)

    def blend(self, other: Nominal, weight: float) -> Nominal:
        """(1 - weight) self + weight other, shape by shape (the damped fixed-point update)."""
        return Nominal(
            self.sigma,
            *(
                (1.0 - weight) * a + weight * b
                for a, b in zip(
                    (self.s, self.ds, self.dds), (other.s, other.ds, other.dds), strict=True
                )
            ),
        )

    def at(
        self, sigma: np.ndarray, span: np.ndarray | float
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(s0, v0, a0) at phase times sigma, each phase lasting `span` (per sample): the shape
        run faster or slower."""
        return (
            np.interp(sigma, self.sigma, self.s),
            np.interp(sigma, self.sigma, self.ds) / span,
            np.interp(sigma, self.sigma, self.dds) / span**2,
        )


@dataclass(frozen=True)
class Truth:
    """The plan in the exact geometry and eq. 18 (what it is safe in)."""

    peak_phi: float  # rad, while moving
    residual: float  # rad: free-slosh amplitude at arrival
    peak_acc: float  # m/s^2: max |a| of the carried frame
    peak_speed: float  # m/s: max path speed
    axis_speed: float  # max |q_dot| / qd_max over the axes (0 without axes)
    axis_acc: float  # max |q_ddot| / qdd_max

    def excess(self, lim: Limits) -> Budget:
        """Each limit class's ratio to its limit (> 1: exceeded)."""
        return Budget(
            max(self.peak_phi / lim.phi_max, self.residual / lim.phi_res),
            self.peak_acc / lim.a_max,
            max(self.axis_speed, self.axis_acc),
        )


@dataclass(frozen=True)
class PathPlan:
    profile: PiecewiseJerkProfile  # s(t) along the whole path
    limits: Limits
    budget: Budget  # what the LP was finally given
    truth: Truth
    lp_solves: int
    fixed_point_iterations: int
    nominal: Nominal = field(repr=False)
    settled: bool = (
        True  # the last update moved T by < rel_tol / 2 (else: the last iterate, checked)
    )
    spread: float = 0.0  # relative range of T over the last 5 updates: how far from a fixed point
    phases: Phases | None = None  # the pinned cuts it was planned with (None: the whole path)

    @property
    def duration(self) -> float:
        return self.profile.duration


def _spread(history: list[float]) -> float:
    last = history[-5:]
    return (max(last) - min(last)) / min(last)


def _relu(x: np.ndarray, k: int) -> np.ndarray:
    return np.maximum(x, 0.0) ** k


@dataclass(frozen=True)
class PathLP:
    """The affine maps (jerks, mu) -> every constrained quantity at one (T, N) on one nominal.
    Columns: the n jerks, then mu, the share of each cut's s that the plan reaches at the cut's
    time (mu = 1: the path itself)."""

    n: int
    knots: np.ndarray  # (n + 1,) s: the jerk intervals
    rows: np.ndarray  # (R, n + 1)
    lo: np.ndarray  # (R,)
    hi: np.ndarray  # (R,)

    @classmethod
    def build(
        cls,
        p: SloshParams,
        geom: PathGeometry,
        axes: AxisMap | None,
        lim: Limits,
        budget: Budget,
        residual: float,
        nominal: Nominal,
        duration: float,
        n: int,
        phases: Phases | None = None,
    ) -> PathLP:
        phases = phases or Phases.whole(geom.length)
        knots, cut_idx = phases.knots(duration, n)
        n = knots.size - 1
        m = n * SUB
        step = np.diff(knots) / SUB
        t = np.concatenate(
            [(knots[:-1, None] + step[:, None] * np.arange(SUB)[None, :]).ravel(), knots[-1:]]
        )
        h = np.diff(t)
        starts, ends = knots[:-1][None, :], knots[1:][None, :]
        dt0, dt1 = t[:, None] - starts, t[:, None] - ends
        gs = (
            _relu(dt0, 3) - _relu(dt1, 3)
        ) / 6.0  # (m+1, n): s, v, a per unit jerk on each interval
        gv = (_relu(dt0, 2) - _relu(dt1, 2)) / 2.0
        ga = _relu(dt0, 1) - _relu(dt1, 1)
        nc = n + 2  # jerks, mu, constant
        aff = lambda g: np.hstack([g, np.zeros((g.shape[0], 2))])  # noqa: E731

        cut_t = knots[cut_idx]
        k_ph = np.clip(np.searchsorted(cut_t, t, side="right") - 1, 0, phases.count - 1)
        span = np.diff(cut_t)[k_ph]
        s0, v0, a0 = nominal.at(k_ph + (t - cut_t[k_ph]) / span, span)
        x, d1, d2, gam, g1, g2 = geom.at(s0)
        S, V, A = aff(gs), aff(gv), aff(ga)
        v2 = (
            v0[:, None] * V
        )  # v^2 ~ v0 v: exact at v = v0 and at rest (the tangent 2 v0 v - v0^2 goes negative
        # for v < v0 / 2 and makes a shorter T infeasible wherever v0^2 kappa > a_max) The
        # pendulum's forcing per fine step is the step's MEAN acceleration, from the velocities at
        # its ends: (X'(s1) v1 - X'(s0) v0) / h is exact for any turn between them, where X''(s0)
        # v^2 sampled at points misses a tight arc passed within a step (the 1.5 mm arcs of the
        # water-tank path: ~30 ms).
        mid = lambda x: 0.5 * (x[1:] + x[:-1])  # noqa: E731
        vel = d1[:, :, None] * V[:, None, :]  # (m+1, 2, nc) frame velocity
        vel0 = d1 * v0[:, None]
        e1 = -g1[:, None] * V  # eta' (eta = -gamma, the pendulum's sense)
        e1_0 = -g1 * v0
        psi = mid(p.pivot_angle - gam)
        d = p.pivot_distance
        e2 = np.diff(e1, axis=0) / h[:, None]
        e2_0 = np.diff(e1_0) / h
        e1sq = mid(e1_0)[:, None] * mid(e1)  # eta'^2 ~ eta0' eta'
        apx = np.diff(vel[:, 0], axis=0) / h[:, None] - d * (
            np.sin(psi)[:, None] * e2 + np.cos(psi)[:, None] * e1sq
        )
        apz0 = np.diff(vel0[:, 1]) / h + d * (np.cos(psi) * e2_0 - np.sin(psi) * mid(e1_0) ** 2)
        force = -apx / p.length + p.damping_per_mass * mid(e1)  # phi'' = -c phi' - w^2 phi + force
        # floor: an early nominal may dip towards free fall; the plans it leads to are judged in the
        # truth
        w2 = np.maximum((p.g + apz0) / p.length, W2_FLOOR * p.omega_n**2)
        ad, _ = jerk_steps(p, -p.length, h, w2)  # b = (0, 1): the forcing enters phi'' directly
        phi_m, c0 = ad[:, 3:, 3:], ad[:, 3:, 2]  # exact step, forcing held at its mean
        ph = np.zeros((m + 1, 2, nc))
        for k in range(m):
            ph[k + 1] = phi_m[k] @ ph[k] + np.outer(c0[k], force[k])

        rows, lo, hi = [], [], []

        def add(r: np.ndarray, low, high) -> None:
            rows.append(r)
            lo.append(np.broadcast_to(low, r.shape[:1]))
            hi.append(np.broadcast_to(high, r.shape[:1]))

        margin = (
            (float(np.max(w2)) * lim.phi_max + lim.a_max / p.length) * float(np.max(h)) ** 2 / 8.0
        )
        pb = budget.phi * lim.phi_max - margin
        add(ph[1:, 0], -pb, pb)
        kn = slice(SUB, None, SUB)  # the knots after the start
        kappa = _window_max(geom, s0, CAP_WINDOW)
        a_lim = budget.acc * lim.a_max
        vcap = np.minimum(lim.v_max, np.sqrt(a_lim / np.maximum(kappa, 1e-12)))
        if axes is not None:
            q1, q2 = axes.derivatives(s0)
            vcap = np.minimum(
                vcap, np.min(budget.axes * axes.qd_max / np.maximum(np.abs(q1), 1e-12), axis=1)
            )
            qdd = q1[kn, :, None] * A[kn, None, :] + q2[kn, :, None] * v2[kn, None, :]  # (n, k, nc)
            add(
                qdd.reshape(-1, nc),
                -np.tile(budget.axes * axes.qdd_max, n),
                np.tile(budget.axes * axes.qdd_max, n),
            )
        add(V[1:], 0.0, vcap[1:])
        # |a| <= a_max in the path's own frame: tangential |X'| a + (X'.X'')/|X'| v^2 and normal
        # kappa |X'|^2 v^2,
        # kappa the window's worst (as the speed cap), so a turn the plan meets a little early or
        # late is covered; a 16-gon about the circle, exact along the tangent (a straight line's
        # whole limit)
        speed = np.linalg.norm(d1, axis=1)
        tan_c = np.einsum("ij,ij->i", d1, d2) / speed
        tang = speed[kn, None] * A[kn] + tan_c[kn, None] * v2[kn]
        norm = (kappa * speed**2)[kn, None] * v2[kn]
        ang = np.arange(DIRECTIONS) * math.pi / DIRECTIONS
        rows_tn = (
            np.cos(ang)[None, :, None] * tang[:, None, :]
            + np.sin(ang)[None, :, None] * norm[:, None, :]
        )
        add(rows_tn.reshape(-1, nc), -a_lim, a_lim)
        oct_rows, oct_b = octagon(p, residual)
        add(oct_rows[:4] @ ph[-1], -oct_b, oct_b)
        add(np.vstack([V[-1], A[-1]]), 0.0, 0.0)
        # each cut reached at its time: s(t_k) = mu s_k (mu = 1 at the root), at rest where the
        # phases say
        pins = S[cut_idx[1:] * SUB].copy()
        pins[:, n] = -phases.bounds[1:]
        add(pins, 0.0, 0.0)
        if phases.rest and phases.count > 1:
            inner = cut_idx[1:-1] * SUB
            add(np.vstack([V[inner], A[inner]]), 0.0, 0.0)
        r = np.vstack(rows)
        return cls(
            n,
            knots,
            r[:, : n + 1],
            np.concatenate(lo) - r[:, n + 1],
            np.concatenate(hi) - r[:, n + 1],
        )

    def solve(self, j_max: float, meet: bool, warm: dict) -> np.ndarray | None:
        """(jerks, mu) maximising mu (meet False) or with mu = 1 (meet True); None if infeasible."""
        n = self.n
        lower = np.concatenate([np.full(n, -j_max), [1.0 if meet else 0.0]])
        upper = np.concatenate([np.full(n, j_max), [1.0 if meet else np.inf]])
        cost = np.zeros(n + 1)
        if not meet:
            cost[n] = -1.0
        return highs_solve(self.rows, self.lo, self.hi, cost, (lower, upper), warm)


def _window_max(geom: PathGeometry, s0: np.ndarray, half: float) -> np.ndarray:
    """The largest curvature within `half` of each s0 (on the path's dense curvature grid)."""
    grid, kap = geom.curvature_grid
    samples = grid.size
    lo = np.clip(np.searchsorted(grid, s0 - half, side="left"), 0, samples - 1)
    hi = np.clip(np.searchsorted(grid, s0 + half, side="right"), 1, samples)
    return np.array([kap[a : max(b, a + 1)].max() for a, b in zip(lo, hi, strict=True)])


def intervals(duration: float, h_target: float, n_max: int) -> int:
    return int(min(max(math.ceil(duration / h_target), 24), n_max))


def shortest(
    p,
    geom,
    axes,
    lim,
    budget,
    residual,
    nominal,
    t_lower,
    t_guess,
    h_target,
    n_max,
    rel_tol,
    warm,
    phases: Phases | None = None,
):
    """The shortest T (Illinois on (mu(T) - 1) L) whose LP reaches every cut on this nominal: (T,
    the plan, LPs)."""
    length = geom.length
    solves = 0
    n = intervals(t_guess, h_target, n_max)

    def lp(t: float) -> PathLP:
        return PathLP.build(p, geom, axes, lim, budget, residual, nominal, t, n, phases)

    def excess(t: float) -> float:
        nonlocal solves
        solves += 1
        x = lp(t).solve(lim.j_max, False, warm)
        return -length if x is None else (float(x[-1]) - 1.0) * length

    lo, hi = max(t_lower, 0.9 * t_guess), 1.1 * t_guess
    f_lo, f_hi = excess(lo), excess(hi)
    while f_lo >= 0.0 and lo > t_lower:
        hi, f_hi = lo, f_lo
        lo = max(t_lower, 0.8 * lo)
        f_lo = excess(lo)
    while f_hi < 0.0:
        if hi > 120.0:
            raise RuntimeError(f"{geom.name}: no motion along the {length:.4f} m path within 120 s")
        lo, f_lo, hi = hi, f_hi, 1.3 * hi
        f_hi = excess(hi)
    hi = illinois(excess, lo, f_lo, hi, f_hi, rel_tol, 40)
    for _ in range(3):
        prob = lp(hi)
        x = prob.solve(lim.j_max, True, warm)
        solves += 1
        if x is not None:
            return hi, PiecewiseJerkProfile(np.diff(prob.knots), x[:-1], length), solves
        hi *= 1.0 + rel_tol
    raise RuntimeError(
        f"{geom.name}: the LP reaches L at T = {hi:.4f} s but cannot meet it exactly"
    )


def truth(
    p: SloshParams,
    geom: PathGeometry,
    axes: AxisMap | None,
    prof: PiecewiseJerkProfile,
    dt: float = 5e-4,
) -> Truth:
    """The plan through the exact geometry at its own s(t) and the nonlinear eq. 18 (consistent,
    RK4)."""
    t = segment_grid(prof.duration, dt)
    s, v, a = prof.evaluate(t)
    _, _, acc, g, gd, gdd = geom.motion(s, v, a)
    r = simulate_nonlinear(p, Excitation(t, acc[:, 0], acc[:, 2], -g, -gd, -gdd))
    qs = qa = 0.0
    if axes is not None:
        qs, qa = axes.usage(s, v, a)
    return Truth(
        float(np.max(np.abs(r.phi))),
        float(residual_amplitude(p, r.phi[-1], r.phi_dot[-1])),
        float(np.max(np.linalg.norm(acc, axis=1))),
        float(np.max(v)),
        qs,
        qa,
    )


def plan_path_min_time(
    p: SloshParams,
    geom: PathGeometry,
    lim: Limits,
    axes: AxisMap | None = None,
    *,
    h_target: float = 0.02,
    n_max: int = 72,
    rel_tol: float = 2e-3,
    check_dt: float = 5e-4,
    t_lower: float | None = None,
    phases: Phases | None = None,
    nominal: Nominal | None = None,
) -> PathPlan:
    """The fastest rest-to-rest s(t) along `geom` meeting `lim` (and the axes' limits) in eq. 18.

    t_lower: a time nothing is faster than (default: the kinematic bound,
    `min_time_path_bound.kinematic_bound`). phases: cuts whose crossing times are pinned at fixed
    shares of T (default: none; `min_time_phases` searches the shares); nominal: the first schedule
    (default: the kinematic bound's).
    """
    from planner.min_time.kinematic_bound import kinematic_bound

    phases = phases or Phases.whole(geom.length)
    if t_lower is None or nominal is None:
        bound = kinematic_bound(
            geom, lim, axes, rest_at=phases.bounds[1:-1] if phases.rest else None
        )
        t_lower = bound.duration if t_lower is None else t_lower
        if nominal is None:
            nominal = Nominal.of_speed(
                bound.s, bound.speed, phases.bounds
            )  # curvature-aware from the start
    budget, warm, solves, iters = Budget(), {}, 0, 0
    t_guess = 1.5 * t_lower
    prof, history = None, []
    sigma = np.linspace(0.0, phases.count, 201)
    for _ in range(CHECK_ROUNDS):
        weight, settled = 1.0, False
        for _ in range(FIXED_POINT_ITER):
            iters += 1
            duration, prof, k = shortest(
                p,
                geom,
                axes,
                lim,
                budget,
                lim.phi_res * budget.phi,
                nominal,
                t_lower * (1.0 - 1e-9),
                t_guess,
                h_target,
                n_max,
                rel_tol,
                warm,
                phases,
            )
            solves += k
            cut_t = np.concatenate([[0.0], np.cumsum(phases.ratios)]) * duration
            new = Nominal.of_profile(prof, cut_t)
            drift = float(np.max(np.abs(new.at(sigma, 1.0)[0] - nominal.at(sigma, 1.0)[0])))
            settled = abs(duration / t_guess - 1.0) <= 0.5 * rel_tol and drift <= 1e-3 * geom.length
            if len(history) >= 2 and (duration - history[-1]) * (history[-1] - history[-2]) < 0.0:
                weight = RELAX  # the iterates turned back: damp from here on
            nominal, t_guess = nominal.blend(new, weight), duration
            history.append(duration)
            if settled:
                break
        tr = truth(p, geom, axes, prof, check_dt)
        ex = tr.excess(lim)
        room = {
            "phi": 1.0 - SAFETY,
            "acc": 1.0 + 1e-6,
            "axes": 1.0 + 1e-6,
        }  # phi: the RK4's own error
        over = [k for k in room if getattr(ex, k) > room[k]]
        if not over:
            return PathPlan(
                prof, lim, budget, tr, solves, iters, nominal, settled, _spread(history), phases
            )
        budget = replace(
            budget, **{k: getattr(budget, k) * (1.0 - 2 * SAFETY) / getattr(ex, k) for k in over}
        )
    raise RuntimeError(
        f"{geom.name}: the truth check still exceeds a limit after {CHECK_ROUNDS} rounds "
        f"(budget {budget})"
    )
