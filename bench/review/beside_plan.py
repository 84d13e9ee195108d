"""The scenario's planned motion and its simulated run on a reviewed log's timeline: the paper's
Fig. 16 as a view.

The plan's t = 0 is put at the log's first enabled cycle (every drive commanded 0x0F and reporting
operation enabled: the bench streams its first setpoint in the next cycle), plus a stated offset
(e.g. a hold before the motion). The simulated run is an ordinary `bench run` of the scenario on the
simulator driver, the same pipeline, so planned, simulated and measured differ only by what the real
rig did.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bench.estimates.formula38 import phi_formula38, phi_two_point
from bench.estimates.residual_slosh import residual_oscillation
from bench.review.bus_review import ReviewedLog
from scenarios import Scenario


@dataclass(frozen=True)
class SimBeside:
    offset: float  # s: review time = plan time + offset
    plan_t: np.ndarray  # the carried frame's planned path, review clock
    plan_position: np.ndarray  # (P, 3) m
    sim_t: np.ndarray  # the simulated run's cycles, review clock
    sim_actual: np.ndarray  # (M, n) SI
    sim_carried: np.ndarray  # (M, 3) m
    sim_slosh_t: np.ndarray | None
    sim_slosh: dict[
        str, np.ndarray
    ]  # formula38 / two_point (level sensors) and true (plant) where the rig has them
    arrival: float  # review clock


def simulate_beside(sc: Scenario, offset: float) -> SimBeside:
    from bench.run.pipeline import run_scenario

    result = run_scenario(sc)
    rec, plan = result.record, result.plan
    slosh = {
        name: v
        for name, v in rec.slosh.series().items()
        if name in ("formula38", "two_point", "true")
    }
    return SimBeside(
        offset=offset,
        plan_t=plan.trajectory.t + offset,
        plan_position=plan.trajectory.position,
        sim_t=rec.log.t + offset,
        sim_actual=rec.log.position,
        sim_carried=rec.carried_frames[:, :3, 3],
        sim_slosh_t=rec.slosh.t + offset,
        sim_slosh=slosh,
        arrival=float(plan.trajectory.arrival) + offset,
    )


def measured_slosh(rev: ReviewedLog, bp: float) -> dict[str, np.ndarray] | None:
    if rev.levels is None:
        return None
    dp1, dp2 = rev.levels[:, 0], rev.levels[:, 1]
    return {"formula38": phi_formula38(dp1, dp2, bp), "two_point": phi_two_point(dp1, dp2, bp)}


def peaks(t: np.ndarray, phi: np.ndarray, arrival: float) -> dict:
    """Largest |phi| while moving (t <= arrival) and after it; None where there is no sample."""
    moving = t <= arrival
    return {
        "peak": float(np.max(np.abs(phi[moving]))) if moving.any() else None,
        "residual": float(np.max(np.abs(phi[~moving]))) if (~moving).any() else None,
    }


def differences(rev: ReviewedLog, sim: SimBeside, carried: np.ndarray, slosh: dict | None) -> dict:
    """Measured minus simulated where both exist (the measured cycles inside the simulated run),
    with units."""
    inside = (rev.t >= sim.sim_t[0]) & (rev.t <= sim.sim_t[-1])
    axes = {}
    act = rev.actual[inside]
    for k, a in enumerate(rev.axes):
        d = act[:, k] - np.interp(rev.t[inside], sim.sim_t, sim.sim_actual[:, k])
        d = d[np.isfinite(d)]
        axes[a.name] = {
            "unit": a.unit,
            "max_abs": float(np.max(np.abs(d))) if len(d) else None,
            "rms": float(np.sqrt(np.mean(d**2))) if len(d) else None,
        }
    dc = carried[inside] - np.column_stack(
        [np.interp(rev.t[inside], sim.sim_t, sim.sim_carried[:, j]) for j in range(3)]
    )
    out = {
        "cycles_compared": int(inside.sum()),
        "offset_s": sim.offset,
        "axes": axes,
        "carried_frame_max_m": float(np.max(np.linalg.norm(dc, axis=1))) if len(dc) else None,
    }
    if slosh is None or sim.sim_slosh_t is None or "two_point" not in sim.sim_slosh:
        out["slosh"] = None
        return out
    mt, st = rev.levels_t, sim.sim_slosh_t
    rows = {}
    for name in ("formula38", "two_point"):
        m, s = peaks(mt, slosh[name], sim.arrival), peaks(st, sim.sim_slosh[name], sim.arrival)
        rows[name] = {
            "unit": "rad",
            "measured": m,
            "simulated": s,
            "peak_difference": None if None in (m["peak"], s["peak"]) else m["peak"] - s["peak"],
        }
    mo, so = (
        residual_oscillation(mt, slosh["two_point"], sim.arrival),
        residual_oscillation(st, sim.sim_slosh["two_point"], sim.arrival),
    )
    rows["residual_oscillation"] = {
        "measured": mo,
        "simulated": so,
        "units": {"frequency_hz": "Hz", "zeta": "1"},
    }
    out["slosh"] = rows
    return out
