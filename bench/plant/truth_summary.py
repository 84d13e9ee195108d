"""What a plant process saw of its own liquid, as numbers beside its recording: a two-process run
(drives and plant here, the master elsewhere, maybe not the bench) has no run summary of its own on
this side, so the plant writes `plant-summary.json`: how long the liquid ran, how hard the
container moved, how far the surface tilted, the least freeboard, and whether the liquid model
held."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np


def write_truth_summary(rrd_path: Path, record, tilt: np.ndarray | None = None) -> Path:
    """`plant-summary.json` beside `rrd_path`, from a liquid record (`LiquidRecord`, or the
    ladle's); `tilt` (rad): the container's own tilt, taken off the surface's to give its tilt to
    the horizontal."""
    surface = np.arctan(np.asarray(record.plane_slope, dtype=float))
    if tilt is not None:
        surface = surface - tilt
    accel = np.linalg.norm(np.asarray(record.accel_world, dtype=float), axis=1)
    margin = getattr(record, "spill_margin", None)
    t = np.asarray(record.t, dtype=float)
    doc = {
        "samples": int(len(t)),
        "duration_s": float(t[-1] - t[0]) if len(t) else 0.0,
        "peak_container_acceleration_m_s2": float(accel.max()) if len(accel) else 0.0,
        "peak_phi_true_rad": float(np.abs(surface).max()) if len(surface) else 0.0,
        "peak_phi_true_time_s": float(t[int(np.argmax(np.abs(surface)))]) if len(t) else None,
        "min_spill_margin_m": None if margin is None or not len(margin) else float(np.min(margin)),
        "liquid_model_invalid": getattr(record, "invalid_reason", "") or None,
        "recording": rrd_path.name,
    }
    path = rrd_path.with_name("plant-summary.json")
    path.write_text(json.dumps(doc, indent=2) + "\n")
    return path
