"""A finished run's folder, written from its `RunResult` alone: the robot's outputs (`RunOutputs`
of its rig, or the master-only outputs of a remote run), the bus files' dry-run report and fault
block, the keys every run has, and summary.json. Returns the summary, so nothing re-reads what
was just written."""

from __future__ import annotations

import functools
import json
import platform
import signal
from importlib import metadata
from pathlib import Path

from bench.rigs.base import rig_module
from bench.run.pipeline import RunResult
from bench.run.verdict import verdict
from drivers.registry import backend


def versions() -> dict[str, str]:
    """A copy of `_installed()`, so a caller may change it."""
    return dict(_installed())


@functools.cache
def _installed() -> tuple[tuple[str, str], ...]:
    """Installed versions do not change within a process (a campaign's worker runs many): read
    once, 50 ms."""
    out = {"python": platform.python_version()}
    for dist in (
        "pourbench",
        "numpy",
        "scipy",
        "pybullet",
        "rerun-sdk",
        "python-can",
        "canopen",
        "matplotlib",
    ):
        try:
            out[dist] = metadata.version(dist)
        except metadata.PackageNotFoundError:
            out[dist] = "not installed"
    return tuple(out.items())


def _spill(result: RunResult) -> dict | None:
    """The freeboard: measured in the plant on the actual motion (local runs), and in the model
    on the plan."""
    from bench.plant.spill_margin import SpillMargin

    planned = result.planned_spill
    out = {
        "planned_min_margin_m": None if planned is None else planned.minimum,
        "planned_time_s": None if planned is None else planned.time_of_minimum,
    }
    liquid = getattr(result.record, "liquid", None)
    if liquid is None or liquid.spill_margin is None or not len(liquid.t):
        return out | {"min_margin_m": None, "model": "not measured (no plant in this process)"}
    limit = result.scenario.accept.spill_margin if result.scenario.accept else None
    measured = SpillMargin(
        liquid.t, liquid.spill_margin, liquid.spill_azimuth, 0.0 if limit is None else limit
    )
    return (
        measured.as_dict()
        | out
        | {"model": "plant: all modes plus static part, actual tilt, along the wall"}
    )


#: which runs write their recording, URDF, CSV and plots: every run, or only a run that failed a
#: gate or was interrupted (the others keep summary.json and their bus files: a campaign's points)
KEEP_FILES = ("always", "failed")


def write_outputs(
    result: RunResult,
    stage: Path,
    stamp: str,
    wall_time: float,
    plots: bool = True,
    keep_files: str = "always",
) -> dict:
    """Everything of `result` into `stage` (its bus files are there already); summary.json last.
    With `keep_files="failed"` a local run that passed writes summary.json alone (its summary
    says so); a master-only run's recording is written as it is summarised, so always."""
    if keep_files not in KEEP_FILES:
        raise ValueError(f"keep_files = {keep_files!r}: must be one of {', '.join(KEEP_FILES)}")
    sc, opts, diag = result.scenario, result.options, result.diagnostics
    outputs = None
    if result.record is None:
        from bench.record.master_outputs import write_master_outputs

        doc = write_master_outputs(result, stage, stamp)
        log = result.log
    else:
        outputs = rig_module(sc.meta.robot).outputs()
        doc = outputs.summary(result.record, wall_time)
        doc["recording"] = f"{stamp}.rrd"
        log = result.record.log
    sim_time = float(log.t[-1]) if len(log.t) else 0.0
    head = {
        "scenario": sc.name,
        "scenario_file": sc.file,
        "scenario_sha256": sc.sha256,
        "robot": sc.meta.robot,
        "overrides": list(sc.overrides),
        "driver": opts.driver,
        "drives": None,
        "channel": None,
        **opts.shown(),
        "options": opts.as_dict(),
        "axes": [a.name for a in result.robot.axes],
        "duration_s": sim_time,
        "cycles": int(len(log.t)),
        "control_period_s": sc.bench.control_period,
        "physics_dt_s": sc.bench.physics_dt,
        "physics": sc.bench.physics,
        # the plan as streamed: [bench] speed_scale stretches the motion (path unchanged), the
        # checks saw this one
        "speed_scale": sc.bench.speed_scale,
        "planned_motion_s": float(
            result.plan.trajectory.arrival - result.plan.trajectory.motion_start
        ),
    }
    tail = {
        "faults": list(log.faults),
        "fault_codes": [getattr(f, "code", None) for f in log.faults],
        "interrupted_by": None if log.interrupted is None else signal.Signals(log.interrupted).name,
        "loop_wall_time_s": log.wall_time,
        "total_wall_time_s": wall_time,
        "real_time_factor": sim_time / log.wall_time if log.wall_time > 0 else None,
        "versions": versions(),
    }
    doc = head | doc | tail | {"fault": None}
    doc |= backend(opts.driver).run_report(
        diag
    )  # the driver's own files (a bus log: dry run, faults)
    if diag.pacing is not None:
        doc["pacing"] = (
            diag.pacing
        )  # --realtime: which timer sent SYNC, which CPU the run was pinned to
    if diag.survey is not None:
        doc["survey"] = (
            diag.survey
        )  # --hardware: what the drives said before the bench wrote anything
    doc["spill"] = _spill(result)
    rows = verdict(result, doc)
    doc["verdict"] = {"passed": all(r.passed for r in rows), "gates": [r.as_dict() for r in rows]}
    if outputs is not None:
        if keep_files == "always" or not doc["verdict"]["passed"] or log.interrupted is not None:
            outputs.write_files(result.record, stage, stamp, plots)
        else:
            doc["recording"] = None
            doc["files"] = "summary.json only: the run passed (keep_files = failed)"
    (stage / "summary.json").write_text(json.dumps(doc, indent=2) + "\n")
    return doc
