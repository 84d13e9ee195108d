"""The slosh-constrained minimum-time planner: the fastest motion along a polyline whose slosh stays
safe.

Minimise the motion time subject to |a| <= a_max, |j| <= j_max, |phi(t)| <= phi_max while moving and
a free-slosh amplitude <= phi_res after arrival, in eq. 18 with the consistent signs (translation
only). The polyline's corners are sharp, so the container must stop at each (a speed v through a
turn of angle d needs a velocity jump 2 v sin(d/2), i.e. unbounded acceleration); consecutive
segments closer in direction than the corner splitter's threshold are merged into one first, so no
stop is made where the path allows none to be needed. Method: segment by segment, carrying the slosh
state across the corner, the shortest duration found by `min_time_segment` (an exact LP at fixed T,
root-found in T). model "ltv" (default): the LP's pendulum has the stiffness w^2(t) = (g + a(t) sin
theta_a) / l of its own previous iterate (fixed point, `min_time_ltv`), because eq. 19 drops the
effective-gravity term and on a steep path that costs ~15 % of the slosh; the finished plan is then
run through eq. 18 (fixed-step RK4 on the check grid, `nonlinear_check`) and, if it exceeds a limit,
replanned with every phi limit scaled down by the excess (the remainder: sin phi vs phi, cos phi vs
1, w^2 frozen per step). model "linear": eq. 19 alone, unchecked. A corner may be left with slosh in
the liquid, up to `corner_residual` (default phi_max, the paper's corner criterion); the last
segment must leave <= phi_res. This is greedy: each segment is as short as it can be given what the
previous one left, not jointly optimal. Lower bound: every segment is rest to rest under the same a,
j, v limits, so no plan is faster than the sum of Ruckig's time-optimal durations (the slosh limit
only adds time).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np

from planner.min_time.ltv import (
    ltv_segment_end,
    nonlinear_check,
    nonlinear_path_response,
    schedule_from,
)
from planner.min_time.segment import Limits, min_time_segment
from planner.profiles.jerk import PiecewiseJerkProfile
from planner.profiles.ruckig import ruckig_profile
from planner.slosh.metrics import residual_amplitude
from planner.slosh.params import SloshParams, paper_params
from planner.slosh.path import PathRun, path_response
from planner.trajectory import Trajectory, polyline_trajectory


@dataclass(frozen=True)
class MinTimePlan:
    profiles: list[PiecewiseJerkProfile]
    angles: list[float]
    limits: Limits
    lower_bound: float  # s: sum of Ruckig's rest-to-rest times under the same limits
    corner_residual: float  # rad: slosh amplitude allowed at each corner
    lp_solves: int
    model: str = "linear"  # what the LP planned on: "linear" (eq. 19) or "ltv" (linearised eq. 18)
    budget: float = 1.0  # the fraction of phi_max / phi_res / corner residual the LP was given
    check_peak: float = math.nan  # rad: max |phi| while moving, eq. 18 (consistent), "ltv" only
    check_residual: float = math.nan  # rad: free-slosh amplitude at arrival, eq. 18

    @property
    def duration(self) -> float:
        return float(sum(p.duration for p in self.profiles))

    @property
    def gap(self) -> float:
        """How far above the lower bound: duration / lower_bound - 1."""
        return self.duration / self.lower_bound - 1.0


def lower_bound(lengths: Sequence[float], lim: Limits) -> float:
    """Sum of the time-optimal jerk-limited rest-to-rest durations: a bound for any plan that
    stops at corners."""
    return float(
        sum(
            ruckig_profile(float(length), lim.a_max, lim.j_max, lim.v_max).duration
            for length in lengths
        )
    )


MODELS = ("ltv", "linear")
FIXED_POINT_ITER = 8  # LTV re-plans per segment at most (they converge in 2-4 on the water tank)
CHECK_ROUNDS = 6  # eq.-18 check / budget shrink rounds at most
SAFETY = 5e-4  # the eq.-18 check must pass with this relative room (its own sampling and tolerance)


def _lti(seg, length: float) -> PiecewiseJerkProfile:
    return PiecewiseJerkProfile(
        np.full(seg.jerks.size, seg.duration / seg.jerks.size), seg.jerks, length
    )


def _segment(
    p: SloshParams,
    length: float,
    th: float,
    lim: Limits,
    res: float,
    state: tuple[float, float],
    h_target: float,
    rel_tol: float,
    model: str,
    prev: PiecewiseJerkProfile | None = None,
    warm: dict | None = None,
) -> tuple[PiecewiseJerkProfile, int]:
    """One segment: the eq.-19 optimum, then (ltv) re-planned on its own stiffness schedule until T
    settles and the plan, run through the LTV model with its own a(t), meets the limits.

    The LP at the root time returns some feasible vertex, not the previous one, so the schedule it
    was planned on is not quite its own: when its self-check exceeds a limit the segment's phi
    limits shrink by the excess. prev (this segment in the previous budget round): the fixed point
    restarts from it, not from eq. 19. warm: LP warm-start bases, kept across this segment's solves
    (and rounds).
    """
    t_lo = ruckig_profile(length, lim.a_max, lim.j_max, lim.v_max).duration
    cos_th, sin_th = math.cos(th), math.sin(th)
    warm = {} if warm is None else warm
    ltv = model != "linear" and abs(sin_th) >= 1e-12
    if prev is not None and ltv:
        prof, solves, first = (
            prev,
            0,
            0,
        )  # already on an LTV schedule: judge its self-check from the first pass
    else:
        seg = min_time_segment(
            p,
            length,
            cos_th,
            lim,
            res,
            state,
            t_lo,
            h_target,
            rel_tol,
            warm=warm,
            t_guess=None if prev is None else prev.duration,
        )
        solves, first = (
            seg.lp_solves,
            1,
        )  # the first LTV pass starts from the eq.-19 schedule: judge from the 2nd
        prof = _lti(seg, length)
    if not ltv:
        return prof, solves
    budget, good = 1.0, None
    for it in range(FIXED_POINT_ITER):
        scaled = replace(lim, phi_max=budget * lim.phi_max, phi_res=budget * lim.phi_res)
        seg = min_time_segment(
            p,
            length,
            cos_th,
            scaled,
            budget * res,
            state,
            t_lo,
            h_target,
            rel_tol,
            schedule=schedule_from(p, prof, sin_th, lim.a_max),
            t_guess=prof.duration,
            warm=warm,
        )
        solves += seg.lp_solves
        new = _lti(seg, length)
        peak, *end = ltv_segment_end(p, new, th, state, new.duration / (4 * new.jerks.size))
        excess = max(peak / lim.phi_max, float(residual_amplitude(p, *end)) / res)
        settled = abs(new.duration / prof.duration - 1.0) <= 0.5 * rel_tol
        prof = new
        if excess <= 1.0:
            good = new
            if settled:
                break
        elif it >= first:
            budget *= (1.0 - SAFETY) / excess
    if good is None:
        raise RuntimeError(f"segment of {length} m at {th:.3f} rad: no LTV plan met its own check")
    return good, solves


def _plan(
    p: SloshParams,
    lengths: Sequence[float],
    angles: Sequence[float],
    lim: Limits,
    corner_residual: float,
    h_target: float,
    rel_tol: float,
    model: str = "linear",
    prev: Sequence[PiecewiseJerkProfile] | None = None,
    warm: Sequence[dict] | None = None,
) -> tuple[list[PiecewiseJerkProfile], int]:
    state = (0.0, 0.0)
    out, solves = [], 0
    for i, (length, th) in enumerate(zip(lengths, angles, strict=True)):
        res = lim.phi_res if i == len(lengths) - 1 else corner_residual
        prof, k = _segment(
            p,
            float(length),
            float(th),
            lim,
            res,
            state,
            h_target,
            rel_tol,
            model,
            None if prev is None else prev[i],
            None if warm is None else warm[i],
        )
        solves += k
        out.append(prof)
        dt = prof.duration / (4 * prof.jerks.size)
        if model == "linear":
            run = path_response(p, [prof], [float(th)], dt=dt, tail=0.0, x0=state)
            state = (float(run.phi[-1]), float(run.phi_dot[-1]))
        else:
            state = ltv_segment_end(p, prof, float(th), state, dt)[1:]
    return out, solves


def _checked(
    p: SloshParams,
    lengths: Sequence[float],
    angles: Sequence[float],
    lim: Limits,
    corner: float,
    h_target: float,
    rel_tol: float,
    check_dt: float,
):
    """The LTV plan whose eq.-18 run meets the limits: shrink every phi limit by the excess until it
    does.

    Each later round restarts every segment's fixed point from its plan in the round before (and
    its LP bases)."""
    beta, solves, profs = 1.0, 0, None
    warm = [{} for _ in lengths]
    for _ in range(CHECK_ROUNDS):
        scaled = replace(lim, phi_max=beta * lim.phi_max, phi_res=beta * lim.phi_res)
        profs, k = _plan(
            p, lengths, angles, scaled, beta * corner, h_target, rel_tol, "ltv", profs, warm
        )
        solves += k
        run = nonlinear_check(
            p, profs, angles, dt=check_dt
        )  # (peak, residual): eq. 18 by RK4 on the grid
        excess = max(run[0] / lim.phi_max, run[1] / lim.phi_res)
        if excess <= 1.0 - SAFETY:
            return profs, solves, beta, run
        beta *= (1.0 - 2.0 * SAFETY) / excess
    raise RuntimeError(
        f"eq. 18 check still over the limits after {CHECK_ROUNDS} budget rounds (beta {beta:.4f})"
    )


def plan_min_time(
    p: SloshParams,
    lengths: Sequence[float],
    angles: Sequence[float],
    lim: Limits,
    corner_residual: float | None = None,
    budgets: Sequence[float] | None = None,
    h_target: float = 0.01,
    rel_tol: float = 2e-3,
    model: str = "ltv",
    check_dt: float = 5e-4,
) -> MinTimePlan:
    """The fastest slosh-safe plan. corner_residual None: phi_max (the paper's corner criterion);
    `budgets` (fractions of phi_max) tries each and keeps the fastest (slower to plan: one pass
    per budget). model "ltv": safe in eq. 18 (checked on a check_dt grid); "linear": the eq.-19
    plan, not checked."""
    if model not in MODELS:
        raise ValueError(f"model = {model!r}: must be one of {MODELS}")
    if len(lengths) != len(angles) or not lengths:
        raise ValueError(
            f"lengths ({len(lengths)}) and angles ({len(angles)}): must be non-empty, equal length"
        )
    if corner_residual is not None and not (0.0 < corner_residual <= lim.phi_max):
        raise ValueError(
            f"corner_residual = {corner_residual} rad: must be in (0, phi_max = {lim.phi_max:g}]"
        )
    if budgets is not None:
        tries = [f * lim.phi_max for f in budgets]
    else:
        tries = [lim.phi_max if corner_residual is None else corner_residual]
    best, total = None, 0
    for b in tries:
        try:
            if model == "linear":
                profs, solves = _plan(p, lengths, angles, lim, b, h_target, rel_tol)
                beta, run = 1.0, None
            else:
                profs, solves, beta, run = _checked(
                    p, lengths, angles, lim, b, h_target, rel_tol, check_dt
                )
        except RuntimeError:
            continue
        total += solves
        if best is None or sum(x.duration for x in profs) < sum(x.duration for x in best[0]):
            best = (profs, b, beta, run)
    if best is None:
        raise RuntimeError("no corner budget gave a feasible plan")
    profs, b, beta, run = best
    return MinTimePlan(
        profs,
        [float(a) for a in angles],
        lim,
        lower_bound(lengths, lim),
        b,
        total,
        model,
        beta,
        math.nan if run is None else run[0],
        math.nan if run is None else run[1],
    )


def verify(
    p: SloshParams, plan: MinTimePlan, dt: float = 5e-4, tail: float = 2.0, model: str = "nonlinear"
) -> PathRun:
    """The plan re-simulated on a fine grid (independent of the LP's grid): the numbers to report.

    model "nonlinear": eq. 18, consistent signs (what the plan is safe in); "linear": eq. 19."""
    if model == "linear":
        return path_response(p, plan.profiles, plan.angles, dt=dt, tail=tail)
    return nonlinear_path_response(p, plan.profiles, plan.angles, dt=dt, tail=tail)


@functools.lru_cache(maxsize=64)
def _scenario_plan(
    p: SloshParams, lengths: tuple[float, ...], angles: tuple[float, ...], lim: Limits
) -> MinTimePlan:
    """`plan_min_time` of a scenario's path, remembered by its inputs (all frozen values): a
    campaign's worker runs many points that share one plan (e.g. every damping law and fill depth
    under the paper's pendulum), and the LPs are 0.7 s of each such run. `plan_min_time` itself
    is not cached, so what times it times the planning."""
    return plan_min_time(p, lengths, angles, lim)


def min_time_trajectory(
    scenario,
    phi_max: float = 0.08,
    phi_res: float | None = None,
    a_max: float | None = None,
    j_max: float | None = None,
    params: SloshParams | None = None,
    dt: float | None = None,
) -> Trajectory:
    """The water-tank (or any [path] scenario) motion timed by the min-time planner, as the bench's
    Trajectory.

    Defaults: the paper's pendulum (l_f = 0.04 m, eq. 21 zeta); a_max and j_max the largest the
    paper's own plan commands on this path (`paper_envelope`); phi_res = phi_max; dt the scenario's
    physics step.
    """
    from planner.paper.profiles import (
        paper_envelope,
    )  # local: paper_profiles is a sibling, not a dependency

    path, timing = scenario.path, scenario.timing
    env_a, env_j = paper_envelope(path.segment_lengths, timing.segment_peak_acceleration)
    lim = Limits(a_max or env_a, j_max or env_j, phi_max, phi_max if phi_res is None else phi_res)
    plan = _scenario_plan(
        params or paper_params(), tuple(path.segment_lengths), tuple(path.segment_angles), lim
    )
    step = dt or scenario.bench.physics_dt
    delay = timing.start_delay
    return polyline_trajectory(
        path.start,
        path.segment_angles,
        plan.profiles,
        step,
        max(scenario.meta.duration, delay + plan.duration),
        delay,
    )
