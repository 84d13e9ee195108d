"""A finished run's folder, written from its `RunResult` alone: the robot's outputs (`RunOutputs` of its rig, or
the master-only outputs of a remote run), the bus files' dry-run report and fault block, the keys every run
has, and summary.json. Returns the summary, so nothing re-reads what was just written."""

from __future__ import annotations

import json
import platform
import signal
from importlib import metadata
from pathlib import Path

from bench.rigs.base import rig_module
from bench.run.pipeline import RunResult


def versions() -> dict[str, str]:
    out = {"python": platform.python_version()}
    for dist in ("pourbench", "numpy", "scipy", "pybullet", "rerun-sdk", "python-can", "canopen", "matplotlib"):
        try:
            out[dist] = metadata.version(dist)
        except metadata.PackageNotFoundError:
            out[dist] = "not installed"
    return out


def write_outputs(result: RunResult, stage: Path, stamp: str, wall_time: float) -> dict:
    """Everything of `result` into `stage` (its bus files are there already); summary.json last."""
    sc, opts, diag = result.scenario, result.options, result.diagnostics
    if result.record is None:
        from bench.record.master_outputs import write_master_outputs

        doc = write_master_outputs(result, stage, stamp)
        log = result.log
    else:
        doc = rig_module(sc.meta.robot).outputs().write(result.record, stage, stamp, wall_time)
        doc["recording"] = f"{stamp}.rrd"
        log = result.record.log
    sim_time = float(log.t[-1]) if len(log.t) else 0.0
    head = {
        "scenario": sc.name, "scenario_file": sc.file, "scenario_sha256": sc.sha256, "robot": sc.meta.robot,
        "driver": opts.driver, "drives": (opts.drives or "local") if opts.driver == "can" else None,
        "channel": (opts.channel or "virtual") if opts.driver == "can" else None, "options": opts.as_dict(),
        "axes": [a.name for a in result.robot.axes],
        "duration_s": sim_time, "cycles": int(len(log.t)), "control_period_s": sc.bench.control_period,
        "physics_dt_s": sc.bench.physics_dt,
    }
    tail = {
        "faults": list(log.faults), "fault_codes": [getattr(f, "code", None) for f in log.faults],
        "interrupted_by": None if log.interrupted is None else signal.Signals(log.interrupted).name,
        "loop_wall_time_s": log.wall_time, "total_wall_time_s": wall_time,
        "real_time_factor": sim_time / log.wall_time if log.wall_time > 0 else None,
        "versions": versions(),
    }
    doc = head | doc | tail | {"fault": None}
    if diag.bus_log is not None:
        from drivers.can.faults import fault_report
        from drivers.dry_run import dry_run_report

        doc["bus_log"] = diag.bus_log.name
        doc["dry_run"] = dry_run_report(diag.bus_log)
        doc["fault"] = fault_report(diag)
    (stage / "summary.json").write_text(json.dumps(doc, indent=2) + "\n")
    return doc
