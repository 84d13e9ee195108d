"""The timing comparison on a smooth path: the paper's piecewise plan, its corrected monotone
variant, Ruckig + ZV and ours, each run rest to rest along the WHOLE path and judged in the same
truth (`min_time_path.truth`: exact geometry, eq. 18 consistent, the path's tilt, the robot's axes).

The paper's families have one free parameter, the peak path acceleration A. The paper searches it
per segment until the slosh limit is met; here it is searched for the whole path: the largest A on a
geometric scan (24 values from a_max / 100 to a_max) whose plan meets every limit, refined by
bisection towards the next value (feasibility need not be monotone in A: the residual of a family
oscillates with its duration, so this is "the largest A found", said so in the note). "Stated": a
family at an A given beforehand (the scenario's), unsearched.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from planner.curves.geometry import AxisMap, PathGeometry
from planner.min_time.kinematic_bound import kinematic_bound
from planner.min_time.path import Truth, truth
from planner.min_time.path_bound import local_bound
from planner.min_time.phases import plan_curve
from planner.min_time.segment import Limits
from planner.paper.corrected import corrected_piecewise_unit
from planner.paper.profiles import piecewise_profile
from planner.profiles.ruckig import ruckig_limits_factory
from planner.profiles.shapers import shaped_factory
from planner.slosh.params import SloshParams
from planner.trajectory import SegmentProfile

SCAN = 24
REFINE = 8
Family = Callable[[float, float], SegmentProfile]  # (length, peak path acceleration) -> s(t)


@dataclass(frozen=True)
class CurveRow:
    name: str
    duration: float  # s, motion time (nan: no feasible plan)
    peak: float  # rad, eq. 18 while moving
    residual: float  # rad, free-slosh amplitude at arrival
    peak_acc: float  # m/s^2 of the carried frame
    feasible: bool
    plan_seconds: float  # s of CPU to find it
    note: str
    profile: SegmentProfile | None = field(default=None, repr=False)

    def as_dict(self) -> dict:
        keys = (
            "name",
            "duration",
            "peak",
            "residual",
            "peak_acc",
            "feasible",
            "plan_seconds",
            "note",
        )
        return {k: getattr(self, k) for k in keys}


@dataclass(frozen=True)
class CurveCase:
    name: str
    params: SloshParams
    geom: PathGeometry
    limits: Limits
    axes: AxisMap | None = None
    stated_acceleration: float | None = (
        None  # m/s^2: a family's A given beforehand (None: nothing stated)
    )
    stated_source: str = ""


def _peak_jerk(prof: SegmentProfile) -> float:
    exact = getattr(prof, "peak_jerk", None)
    if exact is not None:
        return float(exact)
    t = np.linspace(0.0, prof.duration, 4001)
    a = prof.evaluate(t)[2]
    return float(np.max(np.abs(np.diff(a) / np.diff(t))))


def judge(case: CurveCase, prof: SegmentProfile) -> tuple[Truth, bool]:
    tr = truth(case.params, case.geom, case.axes, prof)
    lim, tol = case.limits, 1e-6
    ok = (
        tr.peak_phi <= lim.phi_max * (1 + tol)
        and tr.residual <= lim.phi_res * (1 + tol)
        and tr.peak_acc <= lim.a_max * (1 + tol)
        and max(tr.axis_speed, tr.axis_acc) <= 1 + tol
        and _peak_jerk(prof) <= lim.j_max * (1 + 2e-3)
        and tr.peak_speed <= lim.v_max
    )
    return tr, ok


def row(
    case: CurveCase, name: str, prof: SegmentProfile | None, seconds: float, note: str
) -> CurveRow:
    if prof is None:
        return CurveRow(name, math.nan, math.nan, math.nan, math.nan, False, seconds, note)
    tr, ok = judge(case, prof)
    return CurveRow(
        name, prof.duration, tr.peak_phi, tr.residual, tr.peak_acc, ok, seconds, note, prof
    )


def search(case: CurveCase, make: Family) -> tuple[SegmentProfile | None, float]:
    """The largest peak path acceleration found whose whole-path plan meets every limit, and that
    A."""
    lim, length = case.limits, case.geom.length
    grid = lim.a_max * np.geomspace(0.01, 1.0, SCAN)
    ok = [judge(case, make(length, float(a)))[1] for a in grid]
    best = max((i for i, good in enumerate(ok) if good), default=None)
    if best is None:
        return None, math.nan
    lo = float(grid[best])
    if best + 1 < SCAN:
        hi = float(grid[best + 1])
        for _ in range(REFINE):
            mid = math.sqrt(lo * hi)
            lo, hi = (mid, hi) if judge(case, make(length, mid))[1] else (lo, mid)
    return make(length, lo), lo


def families(case: CurveCase) -> dict[str, tuple[Family, str]]:
    lim, p = case.limits, case.params
    corrected = corrected_piecewise_unit()
    rk = ruckig_limits_factory(lim.a_max, lim.j_max, lim.v_max)
    return {
        "paper-piecewise": (piecewise_profile, "eq. 34 unit profile over the whole path"),
        "paper-piecewise (corrected monotone)": (
            lambda length, a: piecewise_profile(length, a, corrected),
            "degree-8 monotone unit profile over the whole path",
        ),
        "ruckig+zv": (
            shaped_factory(rk, "zv", p.omega_n, p.zeta),
            f"time-optimal jerk-limited s(t), ZV-shaped at w_n = {p.omega_n:.2f} rad/s",
        ),
    }


def comparison(case: CurveCase) -> list[CurveRow]:
    rows = []
    if case.stated_acceleration is not None:
        t0 = time.process_time()
        prof = piecewise_profile(
            case.geom.length, case.stated_acceleration, corrected_piecewise_unit()
        )
        rows.append(
            row(
                case,
                "paper-piecewise (stated)",
                prof,
                time.process_time() - t0,
                f"corrected unit profile at the stated {case.stated_acceleration:g} m/s^2 "
                f"({case.stated_source}), not searched",
            )
        )
    else:
        rows.append(
            row(
                case,
                "paper-piecewise (stated)",
                None,
                0.0,
                "none stated: the paper's stage "
                "accelerations are one per straight segment, and this path is timed as a whole",
            )
        )
    for name, (make, what) in families(case).items():
        t0 = time.process_time()
        prof, a = search(case, make)
        rows.append(
            row(
                case,
                name,
                prof,
                time.process_time() - t0,
                f"{what}; largest A found = {a:.4g} m/s^2 (scan + bisection)",
            )
        )
    t0 = time.process_time()
    plan = plan_curve(case.params, case.geom, case.limits, case.axes)
    sec = time.process_time() - t0
    pinned = (
        ""
        if plan.phases is None or plan.phases.count == 1
        else f", {plan.phases.count} phases pinned at the curvature steps, shares searched"
    )
    rows.append(
        row(
            case,
            "ours (min-time, whole path)",
            plan.profile,
            sec,
            f"LP on the LTV pendulum along the path{pinned}, {plan.fixed_point_iterations} "
            f"schedule updates, {plan.lp_solves} LPs"
            + ("" if plan.settled else f", not settled (T spread {100 * plan.spread:.2f} %)"),
        )
    )
    kin = kinematic_bound(case.geom, case.limits, case.axes)
    rows.append(
        CurveRow(
            "kinematic bound",
            kin.duration,
            math.nan,
            math.nan,
            case.limits.a_max,
            False,
            0.0,
            "TOPP in (s, s'^2) without slosh or jerk: no plan under these limits is faster",
        )
    )
    loc = local_bound(case.params, case.geom, case.limits, plan, case.axes)
    rows.append(
        CurveRow(
            "local slosh bound",
            loc.duration,
            math.nan,
            math.nan,
            math.nan,
            False,
            0.0,
            f"the LP about ours' own schedule, whole limits, N = {loc.n} ({loc.coarse:.4f} s) and "
            f"{2 * loc.n} ({loc.fine:.4f} s), extrapolated: an estimate, not a proof",
        )
    )
    return rows
