"""Replay: a recorded setpoint stream fed back into the simulator, and how far the recorded drives
were from it.

The stream is the RPDO target positions in order of SYNC, from the cycle the drives were enabled
(controlword 0x0F, statusword operation enabled) until the first cycle that was not; the simulator
is `SimDriver` on a `ServoPlant` with the same axes, starting where the recorded drives stood. The
difference is recorded actual (TPDO 0x6064) minus simulated position, per axis: max |d| and RMS.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from drivers.base import SetpointError
from drivers.can.files.bus_log import read_log
from drivers.can.files.log_decode import decode_cycles
from drivers.can.pdo.layout import BusLayout, layout_path
from drivers.sim.driver import SimDriver
from drivers.sim.servo_plant import ServoPlant


class ReplayError(ValueError):
    """A log that cannot be replayed (no layout, no enabled cycles, a setpoint the simulator
    refuses or cannot follow)."""


@dataclass(frozen=True)
class ReplayReport:
    axes: tuple[str, ...]
    units: tuple[str, ...]
    cycles: int
    max_abs: np.ndarray  # per axis, SI
    rms: np.ndarray
    clock: str = (
        "unknown"  # the log's stamps: its layout's `clock` (bench, wall, unknown for a foreign DBC)
    )

    def as_dict(self) -> dict:
        return {
            "cycles": self.cycles,
            "clock": self.clock,
            "axes": {
                name: {"unit": u, "max_abs": float(m), "rms": float(r)}
                for name, u, m, r in zip(self.axes, self.units, self.max_abs, self.rms, strict=True)
            },
        }

    def table(self) -> str:
        w = max(10, *(len(n) for n in self.axes))
        rows = [f"{'axis':<{w}} {'max |d|':>12} {'rms':>12}  unit"]
        rows += [
            f"{n:<{w}} {m:12.4g} {r:12.4g}  {u}"
            for n, u, m, r in zip(self.axes, self.units, self.max_abs, self.rms, strict=True)
        ]
        clock = {
            "bench": "stamped on the bench clock (an unpaced run)",
            "wall": "stamped on wall time (a paced run)",
            "unknown": "its layout does not say which clock stamped it",
        }[self.clock]
        return "\n".join(rows + [f"{self.cycles} cycles replayed; the log is {clock}"])


def replay_log(
    log: str | Path, layout: BusLayout | None = None, bandwidth_hz: float = 30.0
) -> ReplayReport:
    """Replay `log` (its layout from the .layout.json beside it unless given) through SimDriver
    on a ServoPlant."""
    if layout is None:
        lp = layout_path(log)
        if not lp.exists():
            raise ReplayError(
                f"{log}: no layout file {lp.name} beside it (a bench CAN run writes one beside its "
                "bus.log); give --layout FILE or --dbc FILE"
            )
        layout = BusLayout.load(lp)
    cycles = decode_cycles(read_log(log), layout)
    first = next((i for i, cy in enumerate(cycles) if i > 0 and cy.enabled()), None)
    if first is None:
        raise ReplayError(f"{log}: no cycle with every drive commanded 0x0F and operation enabled")
    stream = []
    for cy in cycles[first:]:
        if not cy.enabled():
            break
        stream.append(cy)
    start = cycles[first - 1].actual
    if not np.all(np.isfinite(start)):
        raise ReplayError(f"{log}: the cycle before enabling has no actual position of every drive")
    dt = layout.physics_dt or (
        1e-3
        if abs(layout.cycle_time / 1e-3 - round(layout.cycle_time / 1e-3)) < 1e-9
        else layout.cycle_time
    )
    axes = [a.axis for a in layout.axes]
    sim = SimDriver(ServoPlant(len(axes), dt, bandwidth_hz, initial=start), axes, layout.cycle_time)
    sim.enable()
    diffs = []
    for cy in stream:
        try:
            sim.write(cy.target)
        except SetpointError as exc:
            raise ReplayError(f"{log}: cycle at t = {cy.time:.6f}: {exc}") from exc
        fb = sim.sync()
        if (
            fb.faults
        ):  # the simulator's drive cannot follow the logged stream: named, not a refused next write
            raise ReplayError(
                f"{log}: cycle at t = {cy.time:.6f}: the replay's {bandwidth_hz:g} Hz servo "
                "faulted: "
                f"{fb.faults[0]} (the logged stream steps faster than it follows; --bandwidth-hz)"
            )
        diffs.append(cy.actual - fb.position)
    d = np.array(diffs)
    return ReplayReport(
        tuple(a.name for a in axes),
        tuple(a.unit for a in axes),
        len(stream),
        np.max(np.abs(d), axis=0),
        np.sqrt(np.mean(d**2, axis=0)),
        layout.clock,
    )
