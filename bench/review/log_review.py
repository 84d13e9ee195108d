"""`bench review LOG`: a bus log (and a level-sensor CSV) into a run folder like `bench run`'s.

log -> read (python-can readers; a cut file named) -> layout (layout file | DBC | EDS + nodes)
    -> decode per SYNC by object index -> states, EMCY, SYNC timing -> levels (bus sensor node, or
    the CSV) -> robot (the scenario's, or the shipped scenario whose robot has the log's axes) ->
    carried frame -> [--scenario: the plan and its simulated run on the same timeline, and the
    differences] -> outputs (.rrd, summary.json, plots) in runs/review_<scenario>/<id>/
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from bench.estimates.residual_slosh import residual_oscillation
from bench.review.beside_plan import SimBeside, differences, measured_slosh, peaks, simulate_beside
from bench.review.bus_review import LogReviewError, ReviewedLog, review_log
from bench.review.levels_csv import LevelsCsv
from bench.review.log_recording import record_review, shown_slosh, view_names
from scenarios import Scenario

EPOCH_LIKE = 1e8  # s: a time this large is a wall-clock stamp (1973 on), not a time since a start


@dataclass(frozen=True)
class ReviewRequest:
    log: Path
    scenario: Scenario | None = (
        None  # --scenario: the robot, and the plan + simulated run beside the log
    )
    layout: Path | None = None
    dbc: Path | None = None
    eds: Path | None = None
    nodes: tuple[int, ...] = ()
    levels: LevelsCsv | None = None
    levels_offset: float = 0.0  # s added to the CSV's time (when it is not a wall-clock time)
    offset: float = 0.0  # s: the plan's t = 0 after the log's first enabled cycle


def _robot_scenario(
    req: ReviewRequest, axis_names: list[str] | None
) -> tuple[Scenario, str | None]:
    """The scenario whose robot decodes the log: the one given, else a shipped one whose robot
    has these axes."""
    from bench.rigs.base import RIGS, rig_for, rig_module
    from scenarios.loader import load

    if req.scenario is not None:
        return req.scenario, None
    for robot in RIGS:
        name = rig_module(
            robot
        ).SHIPPED_SCENARIO  # each rig names the scenario its logs are read with
        sc = load(name)
        axes = [a.name for a in rig_for(sc).robot.axes]
        if (axis_names is not None and axes == axis_names) or (
            axis_names is None and len(axes) == len(req.nodes)
        ):
            return (
                sc,
                f"robot, container and sensors: the shipped scenario {name!r} ({robot}: axes "
                f"{', '.join(axes)})",
            )
    raise LogReviewError(
        f"{req.log}: no robot of the bench has the log's axes {axis_names or len(req.nodes)}; "
        "give --scenario"
    )


def review(req: ReviewRequest) -> tuple[ReviewedLog, Scenario, dict, SimBeside | None]:
    """The decoded log, its scenario, the measured slosh, the simulated run beside it (with
    --scenario)."""
    from bench.rigs.base import rig_for

    if req.eds is not None:
        sc, note = _robot_scenario(req, None)
        rev = review_log(req.log, rig_for(sc).robot.axes, eds=req.eds, nodes=list(req.nodes))
    else:
        rev = review_log(req.log, layout_file=req.layout, dbc=req.dbc)
        sc, note = _robot_scenario(req, [a.name for a in rev.axes])
        robot_axes = [a.name for a in rig_for(sc).robot.axes]
        if robot_axes != [a.name for a in rev.axes]:
            raise LogReviewError(
                f"{req.log}: the log's axes {[a.name for a in rev.axes]} are not those of scenario "
                f"{sc.name!r}'s robot {robot_axes}"
            )
    if note:
        rev.assumed.append(note)
    if req.levels is not None:
        _take_csv(rev, req.levels, req.levels_offset)
    spacing = rig_for(sc).sensor_spacing  # None: the rig has no level sensors
    slosh = measured_slosh(rev, spacing) if spacing is not None else None
    if rev.levels is not None and slosh is None:
        rev.assumed.append(
            "levels shown, no slosh angle: this robot's scenario has no level-sensor spacing"
        )
    sim = None
    if req.scenario is not None:
        if rev.t_enable is None:
            rev.warnings.append(
                "no cycle with every drive enabled: the plan is not put beside the log"
            )
        else:
            sim = simulate_beside(req.scenario, rev.t_enable + req.offset)
    return rev, sc, slosh or {}, sim


def _take_csv(rev: ReviewedLog, csv: LevelsCsv, offset: float) -> None:
    """The CSV's levels replace the bus sensor node's, on the log's timeline."""
    if csv.t[0] > EPOCH_LIKE and rev.clock == "stamps" and rev.stamp0 > EPOCH_LIKE:
        t = csv.t - rev.stamp0 + offset
        how = "aligned by wall-clock time with the log's stamps"
    else:
        t = csv.t + offset
        how = "its t = 0 at the log's first SYNC" + (f", shifted by {offset:g} s" if offset else "")
    rev.levels, rev.levels_t = csv.levels, t
    rev.levels_source = f"CSV {csv.path.name}"
    rev.assumed.append(f"levels: {csv.path.name} ({csv.units[0]}, {csv.units[1]}), {how}")
    rev.warnings.extend(f"level CSV gap: {g}" for g in csv.gaps)


def summary(
    rev: ReviewedLog,
    sc: Scenario,
    robot,
    carried: np.ndarray,
    slosh: dict,
    sim: SimBeside | None,
    stamp: str,
    log_sha256: str,
) -> dict:
    arrival = sim.arrival if sim is not None else None
    fe = np.abs(rev.following_error)
    fe = np.where(np.isnan(fe), -np.inf, fe).max(
        axis=0, initial=-np.inf
    )  # -inf: a drive that never answered
    doc = {
        "kind": "review",
        "driver": "log",
        "log": str(rev.log),
        "log_sha256": log_sha256,
        "frames": rev.frames,
        "scenario": sc.name,
        "robot": sc.meta.robot,
        "axes": [a.name for a in rev.axes],
        "node_ids": rev.node_ids,
        "pdo_layout": rev.pdo_source,
        "assumed": rev.assumed,
        "warnings": rev.warnings,
        "clock": rev.clock,
        "cycles": int(len(rev.t)),
        "duration_s": float(rev.t[-1]),
        "first_enabled_s": rev.t_enable,
        "sync": rev.sync,
        "peak_following_error": {
            a.name: {"value": _f(v), "unit": a.unit} for a, v in zip(rev.axes, fe, strict=True)
        },
        "states": [
            {
                "time_s": e.time,
                "node": e.node_id,
                "axis": e.axis,
                "from": e.before,
                "to": e.after,
                "statusword": f"0x{e.statusword:04X}",
            }
            for e in rev.states
        ],
        "emcy": [
            {
                "time_s": e.time,
                "node": e.node_id,
                "code": f"0x{e.code:04X}",
                "meaning": e.meaning,
                "error_register": f"0x{e.register:02X}",
            }
            for e in rev.emcy
        ],
        "levels": None
        if rev.levels is None
        else {"source": rev.levels_source, "samples": int(len(rev.levels))},
        "recording": f"{stamp}.rrd",
        "review": {
            "root_frame": robot.root_frame,
            "carried_frame": robot.carried_link,
            "planned_start_position_m": [float(v) for v in carried[0]],
            "planned_end_position_m": [float(v) for v in carried[-1]],
            "carried_record": None,  # the log's own positions animate the recording
            "views": view_names(rev, shown_slosh(slosh, sim), sim is not None),
        },
    }
    if slosh:
        peak = {name: float(np.max(np.abs(v))) for name, v in slosh.items()}
        doc["slosh_rad"] = {name: {"peak_whole_log": peak[name]} for name in slosh}
        doc["peak_slosh_time_s"] = float(rev.levels_t[int(np.argmax(np.abs(slosh["two_point"])))])
        if arrival is not None:
            for name, v in slosh.items():
                doc["slosh_rad"][name] |= peaks(rev.levels_t, v, arrival)
            doc["residual_oscillation"] = residual_oscillation(
                rev.levels_t, slosh["two_point"], arrival
            )
    if sim is not None:
        doc["arrival_s"] = arrival
        doc["beside"] = differences(rev, sim, carried, slosh or None)
    return doc


def _f(v: float) -> float | None:
    return float(v) if np.isfinite(v) else None


def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def write_review(req: ReviewRequest, out_root: Path) -> tuple[Path, dict]:
    """The whole review into `out_root/review_<scenario>/<id>/`, written whole or not at all."""
    from bench.review.log_plots import plot_axes, plot_slosh
    from bench.rigs.base import rig_for
    from bench.run.folder import run_id, staged_run_folder

    rev, sc, slosh, sim = review(req)
    robot = rig_for(sc).robot
    carried = robot.carried_pose(rev.filled_actual())[:, :3, 3]
    digest = _sha256(req.log)
    rid = run_id(
        {
            "log": digest,
            "scenario": sc.sha256,
            "beside": sim is not None,
            "layout": rev.pdo_source,
            "offset": req.offset,
            "levels": None if req.levels is None else str(req.levels.path),
        }
    )
    with staged_run_folder(out_root, f"review_{sc.name}", rid) as (stage, rid):
        stamp = rid
        urdf = robot.write_urdf(stage / f"{sc.name}.urdf")
        record_review(rev, robot, urdf, stage / f"{stamp}.rrd", carried, slosh or None, sim)
        plot_axes(rev, sim, stage / "axes.png")
        if slosh:
            plot_slosh(rev, slosh, sim, stage / "slosh_phi.png")
        doc = summary(rev, sc, robot, carried, slosh, sim, stamp, digest)
        (stage / "summary.json").write_text(json.dumps(doc, indent=2) + "\n")
    return out_root / f"review_{sc.name}" / rid, doc
