"""The `Driver` seam: what the bench loop sees of the drives, whether a simulator or a CAN bus is
behind it.

Like a ros2_control hardware interface, one cycle is `write(setpoints)`, `sync()`, `read()`: the
setpoints of the cycle are handed over, the cycle is closed (the simulator advances, a CAN master
sends SYNC), and the actual state of every axis comes back. State names follow CiA 402 for every
driver so logs read the same. Positions are SI (rad or m per axis), times in s of the bench clock.
"""

from __future__ import annotations

import enum
import math
from abc import ABC, abstractmethod
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from drivers.fault_codes import Fault, FaultCode
from robots.axes import AxisLimits
from robots.errors import KinematicsError
from robots.seam import SetpointGuard

__all__ = [
    "AxisLimits",
    "Diagnostics",
    "DriveState",
    "Driver",
    "DriverError",
    "Fault",
    "FaultCode",
    "Feedback",
    "InterlockError",
    "SetpointError",
]


class DriveState(enum.StrEnum):
    """CiA 402 power state machine states (the statusword's meaning)."""

    NOT_READY_TO_SWITCH_ON = "not_ready_to_switch_on"
    SWITCH_ON_DISABLED = "switch_on_disabled"
    READY_TO_SWITCH_ON = "ready_to_switch_on"
    SWITCHED_ON = "switched_on"
    OPERATION_ENABLED = "operation_enabled"
    QUICK_STOP_ACTIVE = "quick_stop_active"
    FAULT_REACTION_ACTIVE = "fault_reaction_active"
    FAULT = "fault"


class DriverError(RuntimeError):
    """A driver used out of order or a bus that does not answer; the message names the axis or
    node."""


class SetpointError(DriverError):
    """A setpoint that must not be sent: not finite, outside the position limits or too fast for
    one cycle."""


class InterlockError(SetpointError):
    """A setpoint the robot's per-cycle interlock refused (e.g. a 4-UPU pose inside the singular
    band)."""


@dataclass(frozen=True)
class Feedback:
    time: float  # s: bench time at which the state was sampled (end of the cycle)
    position: np.ndarray  # (n,) actual position
    velocity: np.ndarray  # (n,) actual velocity
    demand: np.ndarray  # (n,) the setpoint the drives were following this cycle
    states: tuple[DriveState, ...]
    faults: tuple[Fault, ...]  # one per active fault (code + text), empty when none
    levels: tuple[float, float] | None = (
        None  # m: both level sensors' latest reading, when the rig has them
    )

    @property
    def following_error(self) -> np.ndarray:
        """Demand minus actual (CiA 402 0x60F4)."""
        return self.demand - self.position

    @property
    def enabled(self) -> bool:
        return all(s is DriveState.OPERATION_ENABLED for s in self.states)


def quick_stop_cycles(axes: Sequence[AxisLimits], cycle_time: float) -> int:
    """Cycles the slowest axis needs to ramp from its max velocity to rest at its max
    acceleration, plus two."""
    return max(math.ceil(a.max_velocity / a.max_acceleration / cycle_time) for a in axes) + 2


@dataclass(frozen=True)
class Diagnostics:
    """What a driver saw besides the per-cycle feedback: one call at the end of a run
    (`Driver.diagnostics`)."""

    driver: str  # registry name
    detected: dict | None = None  # the first fault while running: sync, bench time, reason, lines
    transitions: tuple[tuple[float, int, str, str], ...] = ()  # (bench time, node, from, to)
    missed_cycles: int | None = None  # paced runs: deadlines passed by more than a cycle
    bus: dict | None = None  # CAN: monitor counts (late TPDOs, tolerated misses, cause SYNC)
    injected: dict | None = None  # a fault injector's record (what, when injected, frames touched)
    bus_log: Path | None = None  # CAN: candump log of the whole bus (layout and DBC beside it)
    survey: dict | None = None  # CAN with --hardware: the drive survey before enable
    pacing: dict | None = None  # CAN real time: the SYNC timer and the CPU the run was pinned to
    notes: tuple[str, ...] = ()  # what the driver skipped or assumed of the drives, with why


class Driver(ABC):
    """Base of every driver: the setpoint checks live here once, so no implementation can skip them.

    Life cycle: construct (validates, opens nothing) -> `configure()` (bring-up: a bus's SDO
    configuration) -> `enable()` -> cycles of `write()` / `sync()` -> `disable()` -> `close()`.
    `guard`: the robot's per-cycle interlock (`robots.seam.SetpointGuard`), run after the limit
    checks of every `write()`."""

    name = "driver"
    #: True where `sync()` itself keeps the wall-clock cycle (a real-time bus: its SYNC timer); the
    #: run loop paces only a driver that does not, so two clocks never pace one cycle
    paces_itself = False

    def __init__(
        self, axes: Sequence[AxisLimits], cycle_time: float, guard: SetpointGuard | None = None
    ) -> None:
        if not axes:
            raise ValueError("a driver needs at least one axis")
        if not (math.isfinite(cycle_time) and cycle_time > 0):
            raise ValueError(f"cycle_time = {cycle_time}: must be > 0 s")
        self.axes = tuple(axes)
        self.cycle_time = float(cycle_time)
        # lower, upper, max velocity and acceleration with the checks' 1 % margin, per axis
        # (vectorised checks)
        self._limits = tuple(
            list(x)
            for x in zip(
                *[
                    (a.lower, a.upper, 1.01 * a.max_velocity, 1.01 * a.max_acceleration)
                    for a in self.axes
                ],
                strict=True,
            )
        )
        # the speed each axis sheds in one cycle at its max acceleration: the quick-stop ramp
        # (0x6085) and "at rest"
        self.decel_per_cycle = np.array([a.max_acceleration for a in self.axes]) * self.cycle_time
        self._last: np.ndarray | None = None
        self._last_v: np.ndarray | None = (
            None  # velocity of the last step; zero after enable or a stop
        )
        self.guard = guard

    @property
    def n_axes(self) -> int:
        return len(self.axes)

    def check_setpoints(self, setpoints: np.ndarray) -> np.ndarray:
        """Refuse what must not be sent: wrong shape, not finite, beyond a position limit, a step
        from the previous setpoint faster than the axis's velocity limit, or a change of that
        step's velocity beyond its acceleration limit (1 % margin for rounding each): checked
        every cycle, whatever checked the plan."""
        q = np.asarray(setpoints, dtype=float)
        if q.shape != (self.n_axes,):
            raise SetpointError(
                f"setpoints have shape {q.shape}: must be ({self.n_axes},), one per axis"
            )
        if self._within_limits(q):
            self._interlock(q)
            return q
        for k, ax in enumerate(
            self.axes
        ):  # something fails: find the first axis and check that says what
            v = q[k]
            if not math.isfinite(v):
                raise SetpointError(f"axis {ax.name}: setpoint {v} is not finite")
            if not ax.lower <= v <= ax.upper:
                raise SetpointError(
                    f"axis {ax.name}: setpoint {v:.6g} {ax.unit} outside "
                    f"[{ax.lower:.6g}, {ax.upper:.6g}] {ax.unit}"
                )
            if self._last is not None:
                speed = abs(v - self._last[k]) / self.cycle_time
                if speed > 1.01 * ax.max_velocity:
                    raise SetpointError(
                        f"axis {ax.name}: setpoint step {v - self._last[k]:+.6g} {ax.unit} in one "
                        f"cycle is {speed:.6g} {ax.unit}/s > limit {ax.max_velocity:.6g} "
                        f"{ax.unit}/s"
                    )
                if (
                    self._last_v is not None and self._last_v[k] != 0.0
                ):  # from standstill: the velocity check
                    acc = (
                        abs((v - self._last[k]) / self.cycle_time - self._last_v[k])
                        / self.cycle_time
                    )
                    if acc > 1.01 * ax.max_acceleration:
                        raise SetpointError(
                            f"axis {ax.name}: setpoint {v:.6g} {ax.unit} changes the velocity by "
                            f"{acc:.6g} {ax.unit}/s^2 > limit {ax.max_acceleration:.6g} "
                            f"{ax.unit}/s^2"
                        )
        self._interlock(q)
        return q

    def _interlock(self, q: np.ndarray) -> None:
        if self.guard is None:
            return
        try:
            self.guard(q)
        except KinematicsError as exc:
            raise InterlockError(str(exc)) from exc

    def _within_limits(self, q: np.ndarray) -> bool:
        """All of `check_setpoints`'s tests at once for every axis, on floats (numpy's per-call
        cost on a few axes is most of a cycle's Python); the per-axis loop then runs only to name
        a failure."""
        lower, upper, vmax, amax = self._limits
        ct = self.cycle_time
        last = None if self._last is None else self._last.tolist()
        last_v = None if self._last_v is None else self._last_v.tolist()
        for k, v in enumerate(q.tolist()):
            if not (math.isfinite(v) and lower[k] <= v <= upper[k]):
                return False
            if last is not None:
                rate = (v - last[k]) / ct
                if abs(rate) > vmax[k]:
                    return False
                if last_v is not None and last_v[k] != 0.0 and abs(rate - last_v[k]) / ct > amax[k]:
                    return False
        return True

    def write(self, setpoints: np.ndarray) -> None:
        """Hand over one cycle of position setpoints (checked first; nothing is sent when a check
        fails)."""
        q = self.check_setpoints(setpoints)
        self._write(q)
        if self._last is not None:
            self._last_v = (q - self._last) / self.cycle_time
        self._last = q

    def stream_from(self, start: np.ndarray) -> None:
        """Judge the next setpoint's step from `start`, the stream's planned start, instead of
        where the axes were read at enable: the start check found them within its tolerance of
        it, and a drive counting in coarse increments reads a position up to half an increment
        off (taken as a step, the plan's first cycle would look like an acceleration spike)."""
        self._remember_actual(start)

    def _remember_actual(self, position: np.ndarray) -> None:
        """After enable or a stop, the next setpoint is judged against where the axes actually
        are."""
        self._last = np.asarray(position, dtype=float).copy()
        self._last_v = (
            None  # a step from standstill is bounded by the velocity check alone (documented)
        )

    @abstractmethod
    def configure(self) -> None:
        """Bring the drives up (a bus: NMT, SDO configuration with read-back), once, before
        `enable()`."""

    @abstractmethod
    def enable(self) -> Feedback:
        """Bring every drive to OPERATION_ENABLED holding its actual position; returns that
        state."""

    @abstractmethod
    def _write(self, setpoints: np.ndarray) -> None: ...

    @abstractmethod
    def sync(self) -> Feedback:
        """Close the cycle: the setpoints take effect, one cycle passes, the actual state comes
        back."""

    @abstractmethod
    def read(self) -> Feedback:
        """The latest feedback, without advancing anything."""

    @abstractmethod
    def quick_stop(self) -> None:
        """Stop every axis at once (CiA 402 quick stop), e.g. on a fault anywhere: each axis
        ramps down at its quick-stop deceleration (0x6085 = its max acceleration, option 6: ramp,
        then stay) over the next `sync()`s; `ramp_down()` runs them."""

    def quick_stop_cycles(self) -> int:
        """Cycles the slowest axis needs to ramp from its max velocity to rest, plus two."""
        return quick_stop_cycles(self.axes, self.cycle_time)

    def ramp_down(self) -> list[Feedback]:
        """After `quick_stop()`: run cycles until every axis is at rest (speed within one cycle's
        deceleration), at most `quick_stop_cycles()`; their feedback, for the record. A driver
        whose bus cannot carry the ramp returns what it got."""
        out: list[Feedback] = []
        for _ in range(self.quick_stop_cycles()):
            out.append(fb := self.sync())
            if not self._answering() or np.all(np.abs(fb.velocity) <= self.decel_per_cycle):
                break
        return out

    def _answering(self) -> bool:
        """Did the last cycle bring fresh feedback? (A bus that went silent carries no ramp.)"""
        return True

    @abstractmethod
    def fault_reset(self) -> None:
        """CiA 402 fault reset (rising edge of controlword bit 7): every drive in FAULT to SWITCH
        ON DISABLED, its faults cleared; `enable()` may follow."""

    def diagnostics(self) -> Diagnostics:
        """Everything the run's outputs need beyond the feedback, in one call."""
        return Diagnostics(driver=self.name)

    @abstractmethod
    def disable(self) -> None:
        """Leave OPERATION_ENABLED in order (disable operation); the driver refuses setpoints
        afterwards."""

    @abstractmethod
    def close(self) -> None:
        """Release the bus or the simulator; safe to call twice."""

    def __enter__(self) -> Driver:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
