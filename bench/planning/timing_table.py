"""`bench plan timing` without a scenario: one table over the four paths the paper's motion can
take.

Cases: the water tank on the paper's polyline (`water_tank`), on the polyline with its 5 mm of
corner arcs (`water_tank_arcs`), on the GA-IPSO path (`water_tank_smooth`), and the ladle on the
GA-IPSO path with its tilt (`pouring`, in the ladle's own pendulum: the paper's with the ladle-sized
cylinder's first mode). Rows: the paper's piecewise plan at its stated accelerations and searched,
its corrected monotone variant (searched), Ruckig + ZV (searched), ours, and the bounds. Every row
is judged in its case's model (eq. 18, consistent) and its min spill margin is the scenario's liquid
plant (all modes, `bench.plant.spill_margin`) on the row's motion plus TAIL s of free slosh: the
same model that refuses a plan before a run.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

import scenarios
from bench.plant.spill_margin import evaluate_plan
from bench.rigs.base import rig_for
from planner.trajectory import Trajectory

CASES = (
    ("water tank (polyline)", "water_tank"),
    ("water tank (arcs)", "water_tank_arcs"),
    ("water tank (smooth)", "water_tank_smooth"),
    ("ladle (GA-IPSO path)", "pouring"),
)
TAIL = 2.0  # s of free slosh after arrival in the spill margin
PAIR_N = 24  # jerk intervals per segment of the paired bound (and 2x; ~13 s for the water tank)
MARGIN_DT = 1e-3  # s: the margin's trajectory grid


@dataclass(frozen=True)
class TableRow:
    case: str
    name: str
    duration: float  # s
    peak: float  # rad
    residual: float  # rad
    margin_mm: float  # mm, min over the motion and the tail (nan for bounds)
    plan_seconds: float  # s of CPU
    feasible: bool
    note: str

    def as_dict(self) -> dict:
        return dict(vars(self))


def _timed(fn: Callable):
    t0 = time.process_time()
    out = fn()
    return out, time.process_time() - t0


def _margin(model: tuple, traj: Trajectory) -> float:
    """mm: the lowest freeboard of `traj` in a rig's `spill_model()` (built once per case: the
    plant is reset)."""
    vessel, plant, offset = model
    return evaluate_plan(traj, vessel, plant, offset=offset, every=10).minimum * 1e3


def polyline_rows(case: str, sc, rig) -> list[TableRow]:
    from planner.min_time.bound import slosh_lower_bound
    from planner.min_time.pair_bound import paired_slosh_bound
    from planner.min_time.polyline import plan_min_time
    from planner.paper.corrected import corrected_piecewise_unit
    from planner.paper.profiles import piecewise_profile
    from planner.profiles.ruckig import ruckig_limits_factory
    from planner.profiles.shapers import shaped_factory
    from planner.studies.timing import StudyConfig, evaluate, fitted, jerk_capped, per_segment
    from planner.trajectory import polyline_trajectory

    cfg = StudyConfig.from_scenario(sc, sc.timing.phi_max, sc.timing.phi_res)
    lim, p = cfg.limits, cfg.params
    model = rig.spill_model()
    unit = corrected_piecewise_unit()
    rk = ruckig_limits_factory(lim.a_max, lim.j_max, lim.v_max)
    makers = {
        "paper-piecewise (stated)": lambda: evaluate(
            cfg,
            "",
            [piecewise_profile(L, a) for L, a in zip(cfg.lengths, cfg.stage_acc, strict=True)],
            "eqs. 33-37 at the paper's stage accelerations, not searched",
        ),
        "paper-piecewise": lambda: fitted(
            cfg,
            "",
            lambda f, r: per_segment(cfg, jerk_capped(piecewise_profile, lim.j_max), f, r),
            "eq. 34, the paper's search per segment",
        ),
        "paper-piecewise (corrected monotone)": lambda: fitted(
            cfg,
            "",
            lambda f, r: per_segment(
                cfg,
                jerk_capped(lambda length, a: piecewise_profile(length, a, unit), lim.j_max),
                f,
                r,
            ),
            "degree-8 monotone unit profile, searched per segment",
        ),
        "ruckig+zv": lambda: fitted(
            cfg,
            "",
            lambda f, r: per_segment(cfg, shaped_factory(rk, "zv", p.omega_n, p.zeta), f, r),
            "shaped and searched per segment",
        ),
        "ours (min-time, per segment)": lambda: evaluate(
            cfg,
            "",
            plan_min_time(p, cfg.lengths, cfg.angles, lim).profiles,
            "LP per segment on the LTV pendulum, eq.-18 checked",
        ),
    }
    rows = []
    for name, make in makers.items():
        row, sec = _timed(make)
        traj = polyline_trajectory(
            sc.path.start, cfg.angles, row.profiles, MARGIN_DT, row.duration + TAIL
        )
        rows.append(
            TableRow(
                case,
                name,
                row.duration,
                row.peak_motion,
                row.residual,
                _margin(model, traj),
                sec,
                row.feasible,
                row.note,
            )
        )
    rows.append(_joint_polyline(case, sc, cfg, rig, model))
    sb, sec = _timed(lambda: slosh_lower_bound(p, cfg.lengths, cfg.angles, lim))
    rows.append(
        TableRow(
            case,
            "slosh lower bound",
            sb.duration,
            math.nan,
            math.nan,
            math.nan,
            sec,
            False,
            "each segment alone from the best corner state (relaxed LP, extrapolated): no "
            "corner-stopping plan is faster",
        )
    )
    (pb, pairs), sec = _timed(lambda: paired_slosh_bound(p, cfg.lengths, cfg.angles, lim, n=PAIR_N))
    parts = " + ".join(f"{x.duration:.4f}" for x in pairs)
    rows.append(
        TableRow(
            case,
            "paired slosh bound",
            pb,
            math.nan,
            math.nan,
            math.nan,
            sec,
            False,
            "segments (1, 2) and (3, 4) in pairs, their inner corner exact, the corner between the "
            f"pairs relaxed (eq. 19, N = {PAIR_N} and {2 * PAIR_N}, extrapolated): {parts} s",
        )
    )
    return rows


def _joint_polyline(case: str, sc, cfg, rig, model: tuple) -> TableRow:
    """The polyline planned as one path with its corners pinned (at rest) and the shares of time
    searched (`min_time_phases`): all segments in one LP, instead of one after the other."""
    from planner.curves.geometry import AxisMap, PathGeometry
    from planner.curves.plane import Polyline
    from planner.min_time.phases import plan_curve
    from planner.studies.path_timing import CurveCase, row

    start = np.asarray(sc.path.start, dtype=float)
    geom = PathGeometry(
        Polyline.build(cfg.lengths, cfg.angles, start[[0, 2]]),
        np.array([0.0, start[1], 0.0]),
        name="polyline",
    )
    cc = CurveCase(sc.name, cfg.params, geom, cfg.limits, AxisMap.of_robot(rig.robot, geom))
    plan, sec = _timed(lambda: plan_curve(cc.params, geom, cc.limits, cc.axes))
    r = row(
        cc,
        "ours (min-time, whole path, corners pinned)",
        plan.profile,
        sec,
        "one LP over the four segments, at rest at the corners, time shares searched; "
        f"{plan.lp_solves} LPs",
    )
    margin = _margin(model, geom.trajectory(plan.profile, MARGIN_DT, plan.duration + TAIL))
    return TableRow(case, r.name, r.duration, r.peak, r.residual, margin, sec, r.feasible, r.note)


def curve_rows(case: str, rig) -> list[TableRow]:
    """The whole-path comparison of a rig whose motion is a curve (`rig.curve_case()`)."""
    from planner.studies.path_timing import comparison

    cc, geom = rig.curve_case()
    model = rig.spill_model()
    rows = []
    for r in comparison(cc):
        margin = math.nan
        if r.profile is not None:
            margin = _margin(model, geom.trajectory(r.profile, MARGIN_DT, r.duration + TAIL))
        rows.append(
            TableRow(
                case,
                r.name,
                r.duration,
                r.peak,
                r.residual,
                margin,
                r.plan_seconds,
                r.feasible,
                r.note,
            )
        )
    return rows


def load_case(name: str, limits: dict[str, float] | None = None):
    """The scenario with slosh limits set on the section its rig reads them from
    (`slosh_limits_section`)."""
    sc = scenarios.load(name)
    if limits:
        section = rig_for(sc).slosh_limits_section
        sc = scenarios.load(name, [f"{section}.{k}={v!r}" for k, v in limits.items()])
    return sc


def table(
    names: tuple[tuple[str, str], ...] = CASES, limits: dict[str, float] | None = None
) -> list[TableRow]:
    out = []
    for case, name in names:
        rig = rig_for(load_case(name, limits))
        out += (
            curve_rows(case, rig) if rig.timed_as_curve else polyline_rows(case, rig.scenario, rig)
        )
    return out


def ratios(rows: list[TableRow]) -> dict[str, dict[str, float]]:
    """Per case: ours over each baseline and over each bound (ours: the fastest feasible min-time
    row)."""
    out: dict[str, dict[str, float]] = {}
    for case in dict.fromkeys(r.case for r in rows):
        by = {r.name: r for r in rows if r.case == case}
        ours = min(
            (r for n, r in by.items() if n.startswith("ours") and r.feasible),
            key=lambda r: r.duration,
        )
        d = {}
        for n, r in by.items():
            if r is not ours and np.isfinite(r.duration) and r.duration > 0:
                d[f"ours / {n}"] = ours.duration / r.duration
        out[case] = d
    return out


def figures(rows: list[TableRow]) -> list[dict]:
    """The figures these rows give (ours against the paper's plans, Ruckig + ZV and the bounds;
    the plans' margins and planning times), each with its value and unit."""
    by = {(r.case, r.name): r for r in rows}
    out = []

    def figure(what: str, value: float, unit: str = "") -> None:
        if np.isfinite(value):
            out.append({"what": what, "value": value, "unit": unit})

    def get(case: str, name: str) -> TableRow | None:
        return by.get((case, name))

    def feasible(case: str, name: str) -> TableRow | None:
        r = get(case, name)
        return r if r is not None and r.feasible else None

    poly, smooth, ladle = "water tank (polyline)", "water tank (smooth)", "ladle (GA-IPSO path)"
    if (o := get(smooth, "ours (min-time, whole path)")) is not None:
        if (pp := get(poly, "paper-piecewise")) is not None:
            figure(
                "water tank smooth: ours / paper-piecewise searched on the polyline",
                o.duration / pp.duration,
            )
        if (ps := feasible(smooth, "paper-piecewise")) is not None:
            figure(
                "water tank smooth: ours / paper-piecewise searched along the smooth path",
                o.duration / ps.duration,
            )
        if (zv := feasible(smooth, "ruckig+zv")) is not None:
            figure("water tank smooth: ours / ruckig+zv", o.duration / zv.duration)
        figure(
            "water tank smooth: ours / local slosh bound",
            o.duration / get(smooth, "local slosh bound").duration,
        )
        figure("water tank smooth: ours' planning CPU", o.plan_seconds, "s")
    for name in ("ours (min-time, per segment)", "ours (min-time, whole path, corners pinned)"):
        if (o := get(poly, name)) is not None:
            for bound in ("slosh lower bound", "paired slosh bound"):
                if (b := get(poly, bound)) is not None:
                    figure(f"water tank polyline: {name} / {bound}", o.duration / b.duration)
    if (o := get(ladle, "ours (min-time, whole path)")) is not None:
        if (pp := feasible(ladle, "paper-piecewise")) is not None:
            figure(
                "ladle: ours / paper-piecewise searched (ladle's own model)",
                o.duration / pp.duration,
            )
        if (zv := feasible(ladle, "ruckig+zv")) is not None:
            figure("ladle: ours / ruckig+zv", o.duration / zv.duration)
        figure("ladle: ours' min spill margin", o.margin_mm, "mm")
        figure("ladle: ours' planning CPU", o.plan_seconds, "s")
    return out


def markdown(rows: list[TableRow]) -> str:
    lines = [
        "| case | method | motion time (s) | peak phi (rad) | residual (rad) | min spill margin "
        "(mm) | planning (s CPU) | meets limits | note |",
        "|---|---|---|---|---|---|---|---|---|",
    ]

    def f(x: float, fmt: str) -> str:
        return "-" if not np.isfinite(x) else format(x, fmt)

    for r in rows:
        lines.append(
            f"| {r.case} | {r.name} | {f(r.duration, '.3f')} | {f(r.peak, '.4f')} | "
            f"{f(r.residual, '.4f')} | {f(r.margin_mm, '.1f')} | {r.plan_seconds:.2f} | "
            f"{'yes' if r.feasible else 'no'} | {r.note} |"
        )
    return "\n".join(lines) + "\n"
