"""The dry-run report of a CAN run, as a dict for the bench's summary.json: bus timing, setpoint
dynamics against the limits, timestamp order, and every CiA 402 state transition with its time (from
the statuswords).

SYNC period, jitter and missed cycles are measured only where the layout says the run was paced
(or does not say): an unpaced run's log is stamped on the bench clock
(`drivers.can.bus.bench_clock`), whose periods are the nominal cycle by construction."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from drivers.can import cia402 as c
from drivers.can.files.bus_log import read_log
from drivers.can.files.log_decode import decode_cycles
from drivers.can.files.od_access import where
from drivers.can.pdo.layout import SYNC_ID, BusLayout, layout_path

UNPACED_NOTE = (
    "unpaced run: the log is stamped on the bench clock (SYNC k at the first SYNC + (k - 1) x "
    "nominal_period), not the host's; period, jitter and missed cycles are for --realtime runs only"
)


def _sync_stats(times: np.ndarray, nominal: float, clock: str) -> dict:
    if clock == "bench":
        return {
            "count": int(len(times)),
            "nominal_period": nominal,
            "paced": False,
            "clock": clock,
            "note": UNPACED_NOTE,
        }
    periods = np.diff(times)
    if len(periods) == 0:
        return {"count": int(len(times)), "nominal_period": nominal}
    jitter = np.abs(periods - nominal)
    missed = int(np.sum(np.maximum(np.rint(periods / nominal) - 1, 0)))
    return {
        "count": int(len(times)),
        "nominal_period": nominal,
        "period_mean": float(np.mean(periods)),
        "period_std": float(np.std(periods)),
        "period_min": float(np.min(periods)),
        "period_max": float(np.max(periods)),
        "jitter_p99": float(np.percentile(jitter, 99)),
        "jitter_max": float(np.max(jitter)),
        "missed_cycles": missed,
    }


def late_rpdo_syncs(cycles, layout: BusLayout) -> list[int]:
    """1-based numbers of the SYNCs (after the first) that some drive's RPDO did not precede."""
    ids = {a.node_id for a in layout.axes}
    return [k + 1 for k, cy in enumerate(cycles) if k > 0 and not cy.rpdo_nodes >= ids]


def _late(syncs: list[int]) -> dict:
    return {"cycles": len(syncs), "first_syncs": syncs[:20]}


def dry_run_report(log: str | Path, layout: BusLayout | None = None) -> dict:
    """Everything is judged from the log itself; times are s since the log's first frame."""
    layout = layout or BusLayout.load(layout_path(log))
    frames = list(read_log(log))
    stamps = np.array([m.timestamp for m in frames])
    t0 = float(stamps[0]) if len(stamps) else 0.0
    steps = np.diff(stamps)
    back = int(np.sum(steps < 0))
    max_back = float(-np.min(steps)) if back else 0.0
    cycles = decode_cycles(frames, layout)
    report: dict = {
        "frames": len(frames),
        "timestamps": {"monotone": back == 0, "backward_steps": back, "max_backward_s": max_back},
        "sync": _sync_stats(
            np.array([m.timestamp for m in frames if m.arbitration_id == SYNC_ID]),
            layout.cycle_time,
            layout.clock,
        ),
        "incomplete_cycles": sum(not cy.complete(layout) for cy in cycles),
        # a SYNC some drive's RPDO did not precede: that drive acted on the cycle before's target (a
        # bus-timed run's real "missed" figure: the master's RPDOs came after the timer's next SYNC)
        "rpdo_late": _late(late_rpdo_syncs(cycles, layout)),
        "axes": {},
        "transitions": [],
    }
    T = layout.cycle_time
    moving = [cy for cy in cycles if all(c.commands_enable(int(w)) for w in cy.controlword)]
    targets = np.array([cy.target for cy in moving]) if moving else np.zeros((0, len(layout.axes)))
    mode = c.POSITION_MODES[layout.mode]
    index, sub = mode.setpoint
    report["position_mode"] = {
        "mode": mode.name,
        "label": mode.label,
        "setpoint": where(index, sub),
        # IP: cycles commanding enable operation without the enable-ip bit (the axis holds)
        "cycles_without_follow_bits": sum(
            any(int(w) & mode.follow_bits != mode.follow_bits for w in cy.controlword)
            for cy in moving
        ),
    }
    for k, a in enumerate(layout.axes):
        v = np.diff(targets[:, k]) / T if len(targets) > 1 else np.zeros(0)
        acc = np.diff(v) / T if len(v) > 1 else np.zeros(0)
        vmax = float(np.max(np.abs(v))) if len(v) else 0.0
        amax = float(np.max(np.abs(acc))) if len(acc) else 0.0
        report["axes"][a.axis.name] = {
            "node": a.node_id,
            "unit": a.axis.unit,
            "setpoints": int(len(targets)),
            "max_speed": vmax,
            "speed_limit": a.axis.max_velocity,
            "speed_ok": vmax <= 1.01 * a.axis.max_velocity,
            "max_acceleration": amax,
            "acceleration_limit": a.axis.max_acceleration,
            "acceleration_ok": amax <= a.axis.max_acceleration,
            # one count of rounding in a target is (1 / counts_per_unit) / T**2 of apparent
            # acceleration
            "acceleration_quantum": 2.0 / a.counts_per_unit / T**2,
        }
    previous = [None] * len(layout.axes)
    for cy in cycles:
        for k, sw in enumerate(cy.statusword):
            if sw < 0:
                continue
            state = c.decode_statusword(int(sw)).value
            if state != previous[k]:
                report["transitions"].append(
                    {
                        "time": cy.time - t0,
                        "node": layout.axes[k].node_id,
                        "axis": layout.axes[k].axis.name,
                        "from": previous[k],
                        "to": state,
                        "statusword": f"0x{int(sw):04X}",
                    }
                )
                previous[k] = state
    levels = [cy.levels for cy in cycles if cy.levels is not None]
    if levels:
        lv = np.array(levels)
        report["levels"] = {
            "samples": len(lv),
            "min": lv.min(axis=0).tolist(),
            "max": lv.max(axis=0).tolist(),
        }
    return report
