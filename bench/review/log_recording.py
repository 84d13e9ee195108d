"""The rerun recording of a reviewed bus log: the robot from its URDF animated from the ACTUAL
positions (0x6064), commanded vs actual and following error per axis, each drive's CiA 402 state
as a timeline, state changes and EMCY frames as text-log events, the SYNC period, the level
sensors and the slosh from them; with a scenario, its planned path and its simulated run on the
same timeline."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from bench.record.recorder import TIMELINE, RerunRecorder
from bench.record.views import scene_view, series_view
from bench.review.beside_plan import SimBeside
from bench.review.bus_review import ReviewedLog
from drivers.can.files.log_events import STATE_LEVELS
from robots.seam import Robot

ROBOT_PREFIX = "robot"
STATE_VIEW = "drive state [0 not ready ... 4 enabled, 7 fault]"  # the y axis: a state's row
DISPLAY_UNITS = {
    "rad": (np.degrees(1.0), "deg"),
    "m": (1e3, "mm"),
}  # SI unit -> (factor, the unit shown)


def shown_slosh(slosh: dict | None, sim: SimBeside | None) -> dict[str, np.ndarray]:
    """The slosh series the recording's slosh panel shows: measured, and the simulated run's as
    sim_*."""
    out = dict(slosh or {})
    if sim is not None:
        out |= {f"sim_{k}": v for k, v in sim.sim_slosh.items()}
    return out


def _axis_panels(rev: ReviewedLog, sim: bool) -> list[rrb.View]:
    """Commanded vs actual, one panel per axis (each axis at its own place in its own range):
    two or three series, each with its legend row."""
    panels = []
    for k, a in enumerate(rev.axes):
        f, unit = DISPLAY_UNITS[a.unit]
        panels.append(
            series_view(
                f"{a.name}: commanded vs actual [{unit}]",
                f"/plots/axes_{a.unit}/{a.name}",
                [rev.target[:, k] * f, rev.actual[:, k] * f],
                legend_rows=3 if sim else 2,
            )
        )
    return panels


def _panels(rev: ReviewedLog, slosh: dict[str, np.ndarray]) -> list[rrb.View]:
    """Every view but the 3D scene and the axes' panels, one unit per panel."""
    panels = []
    for u in sorted({a.unit for a in rev.axes}):
        k = [i for i, a in enumerate(rev.axes) if a.unit == u]
        f, name = DISPLAY_UNITS[u]
        panels.append(
            series_view(
                f"following error [{name}]",
                f"/plots/following_error_{u}",
                [rev.following_error[:, k] * f],
                floor_span=1e-6,
            )
        )
    panels.append(
        series_view(
            STATE_VIEW,
            "/plots/state",
            [np.array(list(STATE_LEVELS.values()), float)],
            legend_rows=len(rev.node_ids),
        )
    )
    panels.append(
        series_view(
            "SYNC period [ms]", "/plots/sync", [np.array([0.0, rev.layout.cycle_time * 2e3])]
        )
    )
    panels.append(rrb.TextLogView(name="bus events", origin="/events"))
    if rev.levels is not None:
        panels.append(series_view("sensor levels [mm]", "/plots/levels", [rev.levels * 1e3]))
    if slosh:
        panels.append(series_view("slosh angle [rad]", "/plots/slosh", list(slosh.values())))
    return panels


def view_names(rev: ReviewedLog, slosh: dict[str, np.ndarray], sim: bool) -> list[str]:
    """Names of the recording's views, the order `blueprint` lays them out in."""
    views = _axis_panels(rev, sim) + _panels(rev, slosh)
    return ["3D scene"] + [str(v.name) for v in views]


def blueprint(
    rev: ReviewedLog, carried: np.ndarray, slosh: dict[str, np.ndarray], sim: bool
) -> rrb.Blueprint:
    """The camera from the front and above, at a distance that scales with the robot's reach (the
    carried frame's distance from the root), looking between the root and the carried frame. The
    axes' panels are tabs: the window shows one, `bench view` pictures each."""
    middle = carried.mean(axis=0)
    reach = max(0.5, float(np.linalg.norm(middle)))
    target = 0.5 * middle
    eye = rrb.EyeControls3D(
        position=target + reach * np.array([1.6, -2.2, 0.7]), look_target=target, eye_up=[0, 0, 1]
    )
    return rrb.Blueprint(
        rrb.Horizontal(
            scene_view(eye, spacing=0.1),
            rrb.Vertical(rrb.Tabs(*_axis_panels(rev, sim)), *_panels(rev, slosh)),
            column_shares=[3, 2],
        ),
        collapse_panels=True,
    )


def record_review(
    rev: ReviewedLog,
    robot: Robot,
    urdf: Path,
    rrd: Path,
    carried: np.ndarray,
    slosh: dict | None,
    sim: SimBeside | None,
) -> Path:
    rec = RerunRecorder(rrd, application_id="pourbench")
    rec.log_blueprint(blueprint(rev, carried, shown_slosh(slosh, sim), sim is not None))
    rec.log_urdf(urdf, ROBOT_PREFIX)
    names, q = robot.urdf_joints(rev.filled_actual())
    rec.log_joint_columns(ROBOT_PREFIX, rev.t, names, q)
    world = ["world/carried_actual"] + (
        ["world/planned_path", "world/simulated_carried"] if sim else []
    )
    for entity in world:
        rec.place_in_frame(entity, robot.root_frame)
    rec.log_points_over_time(
        "world/carried_actual", rev.t, carried, color=(30, 120, 230), radius=0.008
    )
    _axes(rec, rev, sim)
    _states(rec, rev)
    _events(rec, rev)
    if len(rev.t) > 1:
        period = np.diff(rev.t) * 1e3
        rec.log_scalars(
            "plots/sync/period", rev.t[1:], period, name=f"SYNC period ({rev.clock}) [ms]"
        )
    if rev.levels is not None:
        for k in range(2):
            rec.log_scalars(
                f"plots/levels/dp{k + 1}",
                rev.levels_t,
                rev.levels[:, k] * 1e3,
                name=f"dp{k + 1} ({rev.levels_source}) [mm]",
            )
    for name, v in (slosh or {}).items():
        rec.log_scalars(
            f"plots/slosh/measured_{name}", rev.levels_t, v, name=f"measured: {name} [rad]"
        )
    if sim is not None:
        keep = sim.plan_t <= rev.t[-1]
        rec.log_static_path(
            "world/planned_path", sim.plan_position[keep], color=(200, 200, 200), radius=0.002
        )
        inside = sim.sim_t <= rev.t[-1]
        rec.log_points_over_time(
            "world/simulated_carried",
            sim.sim_t[inside],
            sim.sim_carried[inside],
            color=(240, 140, 20),
            radius=0.006,
        )
        if sim.sim_slosh_t is not None:
            ok = sim.sim_slosh_t <= rev.t[-1]
            for name, v in sim.sim_slosh.items():
                rec.log_scalars(
                    f"plots/slosh/sim_{name}",
                    sim.sim_slosh_t[ok],
                    v[ok],
                    name=f"simulated: {name} [rad]",
                )
    rec.close()
    return rrd


def _axes(rec: RerunRecorder, rev: ReviewedLog, sim: SimBeside | None) -> None:
    for k, a in enumerate(rev.axes):
        f, unit = DISPLAY_UNITS[a.unit]
        rec.log_scalars(
            f"plots/axes_{a.unit}/{a.name}/commanded",
            rev.t,
            rev.target[:, k] * f,
            name=f"commanded [{unit}]",
        )
        rec.log_scalars(
            f"plots/axes_{a.unit}/{a.name}/actual",
            rev.t,
            rev.actual[:, k] * f,
            name=f"actual [{unit}]",
        )
        rec.log_scalars(
            f"plots/following_error_{a.unit}/{a.name}",
            rev.t,
            rev.following_error[:, k] * f,
            name=f"{a.name} [{unit}]",
        )
        if sim is not None:
            inside = sim.sim_t <= rev.t[-1]
            rec.log_scalars(
                f"plots/axes_{a.unit}/{a.name}/simulated",
                sim.sim_t[inside],
                sim.sim_actual[inside, k] * f,
                name=f"simulated [{unit}]",
            )


def _states(rec: RerunRecorder, rev: ReviewedLog) -> None:
    """Each drive's state as a step series (the row of its state in CiA 402's list), NaN before
    it answered."""
    from drivers.can.files.log_events import state_name

    for k, nid in enumerate(rev.node_ids):
        sw = rev.statusword[:, k]
        level = np.array(
            [STATE_LEVELS.get(state_name(s), -1) if s >= 0 else np.nan for s in sw], float
        )
        rec.log_scalars(
            f"plots/state/node{nid}",
            rev.t,
            level,
            name=f"node {nid}",
        )


def _events(rec: RerunRecorder, rev: ReviewedLog) -> None:
    items = (
        [(e.time, f"events/node{e.node_id}", e.text(), "INFO") for e in rev.states]
        + [
            (e.time, f"events/node{e.node_id}", e.text(), "ERROR" if e.code else "INFO")
            for e in rev.emcy
        ]
        + [(0.0, "events/review", w, "WARN") for w in rev.warnings]
    )
    for t, entity, text, level in sorted(items, key=lambda x: x[0]):
        rec.rec.set_time(TIMELINE, duration=float(t))
        rec.rec.log(entity, rr.TextLog(text, level=level))
