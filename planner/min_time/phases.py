"""The whole-path planner with the path cut at its sharp features, and the shares of time between
the cuts searched.

Why: on the polyline with 1.5 mm arcs the free schedule never settles (the plan meets an arc a few
ms before or after its nominal does, `min_time_path`); on the sharp polyline the segment planner is
greedy (each segment as short as it can be given what the last one left). Pinning the time at which
the plan reaches each cut (`min_time_path.Phases`: s(t_k) = s_k, at rest at a polyline's corners)
puts every feature on the steps that belong to it, whatever the plan does between, and plans all
segments jointly in one LP. What the pins cost is the choice of the times: the shares of the motion
time per phase are searched, a compass search in log-shares on the LP's shortest duration (the
nominal schedule held), then the fixed point and the truth check of `plan_path_min_time` at the best
shares, twice.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from planner.curves.geometry import AxisMap, PathGeometry
from planner.min_time.path import Budget, Nominal, PathPlan, Phases, plan_path_min_time, shortest
from planner.min_time.segment import Limits
from planner.slosh.params import SloshParams

STEP0 = 0.3  # first compass step in log-share
STEP_MIN = 0.01  # stop when the step is below this
ROUNDS = 2  # search / fixed point rounds


@dataclass(frozen=True)
class PhasedPlan:
    plan: PathPlan
    evaluations: int  # LP root-finds of the share search
    history: tuple[float, ...]  # s: the best duration after each compass sweep


def search_shares(
    p: SloshParams,
    geom: PathGeometry,
    lim: Limits,
    phases: Phases,
    nominal: Nominal,
    axes: AxisMap | None,
    budget: Budget,
    t_lower: float,
    t_guess: float,
    max_evals: int = 80,
    h_target: float = 0.02,
    n_max: int = 72,
) -> tuple[Phases, int, list[float]]:
    """The shares (of a compass search from `phases`) whose LP on `nominal` reaches every cut
    soonest."""
    cache: dict[tuple, float] = {}
    warm: dict = {}

    def duration(z: np.ndarray) -> float:
        key = tuple(np.round(z, 6))
        if key not in cache:
            try:
                cache[key] = shortest(
                    p,
                    geom,
                    axes,
                    lim,
                    budget,
                    lim.phi_res * budget.phi,
                    nominal,
                    t_lower,
                    t_guess,
                    h_target,
                    n_max,
                    2e-3,
                    warm,
                    phases.with_ratios(np.exp(z)),
                )[0]
            except RuntimeError:
                cache[key] = math.inf
        return cache[key]

    z = np.log(phases.ratios)
    best = duration(z)
    step, history = STEP0, [best]
    while step >= STEP_MIN and len(cache) < max_evals:
        improved = False
        for k in range(z.size):
            for sign in (1.0, -1.0):
                trial = z.copy()
                trial[k] += sign * step
                t = duration(trial)
                if t < best * (1.0 - 1e-4):
                    z, best, improved = trial, t, True
                    break
        history.append(best)
        if not improved:
            step *= 0.5
    return phases.with_ratios(np.exp(z)), len(cache), history


def plan_phased(
    p: SloshParams,
    geom: PathGeometry,
    lim: Limits,
    cuts: np.ndarray,
    *,
    rest: bool = False,
    ratios: np.ndarray | None = None,
    axes: AxisMap | None = None,
    max_evals: int = 80,
) -> PhasedPlan:
    """The min-time plan with the crossing time of every cut pinned (at rest at the cuts with
    `rest`), the shares searched. ratios: the first shares (default: the kinematic bound's own)."""
    from planner.min_time.kinematic_bound import kinematic_bound

    cuts = np.asarray(cuts, dtype=float)
    kb = kinematic_bound(geom, lim, axes, rest_at=cuts[1:-1] if rest else None)
    if ratios is None:
        speed = np.maximum(kb.speed, 1e-9)
        t = np.concatenate([[0.0], np.cumsum(2.0 * np.diff(kb.s) / (speed[1:] + speed[:-1]))])
        ratios = np.diff(np.interp(cuts, kb.s, t))
    phases = Phases(cuts, np.asarray(ratios, float) / np.sum(ratios), rest)
    plan = plan_path_min_time(
        p,
        geom,
        lim,
        axes,
        phases=phases,
        t_lower=kb.duration,
        nominal=Nominal.of_speed(kb.s, kb.speed, cuts),
    )
    evals, history = 0, []
    for _ in range(ROUNDS):
        phases, k, h = search_shares(
            p,
            geom,
            lim,
            phases,
            plan.nominal,
            axes,
            plan.budget,
            kb.duration,
            plan.duration,
            max_evals,
        )
        evals += k
        history += h
        plan = plan_path_min_time(
            p, geom, lim, axes, phases=phases, nominal=plan.nominal, t_lower=kb.duration
        )
    return PhasedPlan(plan, evals, tuple(history))


def plan_curve(
    p: SloshParams, geom: PathGeometry, lim: Limits, axes: AxisMap | None = None
) -> PathPlan:
    """The whole-path plan the geometry calls for: free on a smooth curve, with pinned cuts
    (shares searched) where its curvature jumps (`PlaneCurve.features`: arcs, a sharp polyline's
    corners)."""
    feats = geom.curve.features()
    if feats is None:
        return plan_path_min_time(p, geom, lim, axes)
    cuts, rest = feats
    return plan_phased(p, geom, lim, cuts, rest=rest, axes=axes).plan
