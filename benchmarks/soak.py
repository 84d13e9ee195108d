"""Soak benchmark of the CAN loop: 6 drives + level sensor paced to the wall clock for 30 minutes
(by default), both ends in this process over python-can's virtual bus. A benchmark, not a test.

    python benchmarks/soak.py [--duration 1800] [--rate 250] [--window 30]

Every window it samples the SYNC period (mean, p99 jitter), missed deadlines and the process's
resident memory; at the end it prints one JSON object: the windows, the drift of the mean period and
of the schedule (wall time of the last SYNC against the grid), and memory growth from the first
window to the last (goal < 10 %). The timing record `CanDriver.sync_times` is drained every window
(it keeps every SYNC otherwise, ~32 B a cycle).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks.can_cycle import AXES, _Levels  # noqa: E402  (the same 6 axes and flat levels as can_cycle)
from drivers.can.setup import local_can_pair  # noqa: E402
from drivers.sim.servo_plant import ServoPlant  # noqa: E402


def rss_bytes() -> int:
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) * 1024
    return 0


def soak(duration: float, rate: float, window: float) -> dict:
    cycle = 1.0 / rate
    driver, rack = local_can_pair(
        len(AXES),
        ServoPlant(len(AXES), min(cycle, 1e-3)),
        AXES,
        cycle,
        _Levels(),
        realtime=True,
        sync_timeout=1.0,
    )
    windows = []
    try:
        start = driver.enable().position
        phase = np.arange(len(AXES))
        driver.sync_times.clear()
        t0 = time.perf_counter()
        first_sync: float | None = None
        k = 0
        missed0 = driver.missed_cycles
        faults: list[str] = []
        while (now := time.perf_counter()) - t0 < duration and not faults:
            w_end = now + window
            while time.perf_counter() < w_end and time.perf_counter() - t0 < duration:
                t = k * cycle
                driver.write(
                    start + 0.05 * np.sin(2 * np.pi * 0.5 * t + phase) - 0.05 * np.sin(phase)
                )
                fb = driver.sync()
                k += 1
                if (
                    fb.faults
                ):  # e.g. a TPDO that missed its cycle: the soak ends there, as a run would
                    faults = list(fb.faults)
                    driver.quick_stop()
                    break
            syncs = np.array(driver.sync_times)
            driver.sync_times.clear()
            if first_sync is None and len(syncs):
                first_sync = float(syncs[0])
            periods = np.diff(syncs)
            jitter = np.abs(periods - cycle)
            windows.append(
                {
                    "t_s": round(time.perf_counter() - t0, 1),
                    "cycles": len(syncs),
                    "period_mean_s": float(np.mean(periods)),
                    "jitter_p99_s": float(np.percentile(jitter, 99)),
                    "jitter_max_s": float(np.max(jitter)),
                    "missed": driver.missed_cycles - missed0,
                    "rss_mb": rss_bytes() / 2**20,
                    "last_sync": float(syncs[-1]),
                }
            )
            missed0 = driver.missed_cycles
    finally:
        driver.close()
    total_missed = sum(w["missed"] for w in windows)
    grid = (k - 1 + total_missed) * cycle
    first, last = windows[0], windows[-1]
    return {
        "axes": len(AXES),
        "rate_hz": rate,
        "duration_s": duration,
        "cycles": k,
        "missed_cycles": total_missed,
        "faults": faults,
        "ran_s": windows[-1]["t_s"],
        "period_drift_s": last["period_mean_s"] - first["period_mean_s"],
        "schedule_drift_s": (last["last_sync"] - first_sync) - grid
        if first_sync is not None
        else None,
        "memory_growth": (last["rss_mb"] - first["rss_mb"]) / first["rss_mb"],
        "memory_first_mb": first["rss_mb"],
        "memory_last_mb": last["rss_mb"],
        "rack_errors": rack.errors,
        "windows": [{k_: v for k_, v in w.items() if k_ != "last_sync"} for w in windows],
    }


def main() -> int:
    p = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    p.add_argument("--duration", type=float, default=1800.0, help="s (default 30 min)")
    p.add_argument("--rate", type=float, default=250.0, help="Hz")
    p.add_argument("--window", type=float, default=30.0, help="s per sample window")
    a = p.parse_args()
    print(json.dumps(soak(a.duration, a.rate, a.window), indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
