"""The verdict of a run: every gate of the scenario's [accept] against what the run measured, in the
model the gate names. A gate whose quantity this run cannot measure (e.g. the plant's truth behind
remote drives) fails with that reason: a bench that cannot check a limit must not call it held.

Exit codes of `bench run` (docs in README): 0 every gate passed, 1 a gate failed or a fault, 2 bad
input, 130 / 143 interrupted by SIGINT / SIGTERM.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from bench.run.pipeline import RunResult
from bench.run.summary import (
    Summary,
    bus_slosh,
    carried_frame_error,
    carried_frame_name,
    slosh_figure,
    spill_margins,
)

EXIT_PASS, EXIT_FAIL, EXIT_BAD_INPUT = 0, 1, 2


@dataclass(frozen=True)
class GateRow:
    gate: str
    model: str  # what was measured, and in which model / equation
    limit: float | None
    measured: float | None  # None: not measurable in this run (fails)
    unit: str
    passed: bool
    note: str = ""

    @property
    def margin(self) -> float | None:
        """How far inside the limit (positive) or beyond it (negative), in the gate's unit."""
        if self.limit is None or self.measured is None:
            return None
        return (
            (self.measured - self.limit)
            if self.gate == "spill_margin"
            else (self.limit - self.measured)
        )

    def as_dict(self) -> dict:
        return asdict(self) | {"margin": self.margin}


#: [accept].slosh_estimate -> (the record's slosh series name, label)
SLOSH_SERIES = {
    "plant_truth": ("true", "plant truth: mean surface tilt (least-squares plane)"),
    "pendulum_eq19": ("model", "pendulum eq. 19 (linearised, angle to the wall), planned motion"),
    "formula38": ("formula38", "formula 38 as printed, level sensors"),
    "two_point": ("two_point", "two-point slope, level sensors"),
}


def _eq18(result: RunResult) -> tuple[float, float]:
    """Peak and residual |phi| of eq. 18 (nonlinear, consistent signs) on the planned motion,
    with the pendulum the scenario's planner uses."""
    from planner.slosh.excitation import Excitation
    from planner.slosh.nonlinear import simulate_nonlinear
    from planner.slosh.params import paper_params
    from planner.timing_methods import slosh_params

    sc, traj = result.scenario, result.plan.trajectory
    p = slosh_params(sc) if sc.timing is not None else paper_params()
    resp = simulate_nonlinear(p, Excitation.from_trajectory(traj), variant="consistent")
    moving = resp.t <= traj.arrival
    phi = np.abs(resp.phi)
    return float(phi[moving].max()), float(phi[~moving].max()) if (~moving).any() else 0.0


def _slosh(
    result: RunResult, summary: Summary, estimate: str
) -> tuple[tuple[float, float] | None, str, str]:
    if estimate == "pendulum_eq18":
        return _eq18(result), "pendulum eq. 18 (nonlinear, absolute angle), planned motion", ""
    series, label = SLOSH_SERIES[estimate]
    figure = slosh_figure(summary, series)
    if figure is not None:
        return (figure["peak"], figure["residual"]), label, ""
    bus = bus_slosh(summary)
    if estimate in ("formula38", "two_point") and bus:
        key = "formula38_peak" if estimate == "formula38" else "two_point_peak"
        return (
            (bus[key], bus.get(key.replace("peak", "residual"), np.nan)),
            label + " (from the bus)",
            "",
        )
    why = "not measured in this run" + (
        " (remote drives: no plant here)"
        if result.record is None
        else f" (the {summary.get('robot')} rig has no such estimate)"
    )
    return None, label, why


def verdict(result: RunResult, summary: Summary) -> list[GateRow]:
    acc = result.scenario.accept
    rows: list[GateRow] = []
    if acc is None:
        return rows
    if acc.peak_slosh is not None or acc.residual_slosh is not None:
        values, label, why = _slosh(result, summary, acc.slosh_estimate)
        for gate, limit, k in (
            ("peak_slosh", acc.peak_slosh, 0),
            ("residual_slosh", acc.residual_slosh, 1),
        ):
            if limit is None:
                continue
            got = (
                None
                if values is None or values[k] is None or not np.isfinite(values[k])
                else float(values[k])
            )
            if got is None and values is not None and not why:
                why = "the run ended before arrival" if k == 1 else "no samples while moving"
            rows.append(
                GateRow(gate, label, limit, got, "rad", got is not None and got <= limit, why)
            )
    if acc.tracking_error is not None:
        got = carried_frame_error(summary)
        carried = carried_frame_name(summary)
        rows.append(
            GateRow(
                "tracking_error",
                f"peak distance of the {carried} from the plan (physics world or bus FK)",
                acc.tracking_error,
                got,
                "m",
                got is not None and got <= acc.tracking_error,
            )
        )
    if acc.following_error is not None:
        ferr = (
            np.abs(result.log.following_error).max(axis=0)
            if len(result.log.t)
            else np.zeros(len(result.robot.axes))
        )
        frac = float(np.max(ferr / np.array([a.following_error_window for a in result.robot.axes])))
        rows.append(
            GateRow(
                "following_error",
                "largest |demand - actual| / window 0x6065 over the axes",
                acc.following_error,
                frac,
                "1",
                frac <= acc.following_error,
            )
        )
    if acc.spill_margin is not None:
        got, planned = spill_margins(summary)
        model = "smallest freeboard along the wall (plant, all modes, actual tilt)"
        if got is None and planned is not None:  # remote drives: no plant here
            got, model = (
                planned,
                (
                    "smallest freeboard along the wall on the PLAN, in the plant's model (no plant "
                    "in this process)"
                ),
            )
        frozen = summary.get("liquid_model_invalid")  # the plant stopped the liquid there
        note = (
            f"{frozen}: the freeboard after that is not known"
            if frozen
            else ("" if got is not None else "not measured in this run")
        )
        rows.append(
            GateRow(
                "spill_margin",
                model,
                acc.spill_margin,
                got,
                "m",
                got is not None and got >= acc.spill_margin and not frozen,
                note,
            )
        )
    if acc.motion_time is not None:
        traj = result.plan.trajectory
        got = float(traj.arrival - traj.motion_start)
        rows.append(
            GateRow(
                "motion_time",
                "planned arrival - motion start",
                acc.motion_time,
                got,
                "s",
                got <= acc.motion_time,
            )
        )
    if acc.no_fault:
        faults = summary.get("faults") or []
        interrupted = summary.get("interrupted_by")
        note = (
            "; ".join(faults[:2])
            if faults
            else (f"interrupted by {interrupted}" if interrupted else "")
        )
        rows.append(
            GateRow(
                "no_fault",
                "drive and bus faults, interruptions",
                0.0,
                float(len(faults)),
                "count",
                not faults and not interrupted,
                note,
            )
        )
    return rows


def table(rows: list[GateRow]) -> str:
    """The verdict as a fixed-width table (SI units; mm for lengths)."""
    if not rows:
        return "verdict: no gates in [accept]"
    scale = {"m": (1e3, "mm")}
    out = [f"{'gate':<16} {'limit':>10} {'measured':>10} {'margin':>10} {'unit':<6} {'':<4} model"]
    for r in rows:
        k, unit = scale.get(r.unit, (1.0, r.unit))

        def cell(v: float | None, k: float = k) -> str:
            return "—" if v is None else f"{v * k:.4g}"

        if r.gate == "no_fault":
            lim, meas, mar = "0", f"{r.measured:.0f}", "—"
        else:
            lim, meas, mar = cell(r.limit), cell(r.measured), cell(r.margin)
        mark = "PASS" if r.passed else "FAIL"
        out.append(
            f"{r.gate:<16} {lim:>10} {meas:>10} {mar:>10} {unit:<6} {mark:<4} {r.model}"
            + (f" — {r.note}" if r.note else "")
        )
    failed = [r.gate for r in rows if not r.passed]
    out.append("verdict: PASS" if not failed else f"verdict: FAIL ({', '.join(failed)})")
    return "\n".join(out)
