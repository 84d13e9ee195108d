"""The simulator driver: the drives are the plant's own servo loops, fed as a CSP drive would feed
them.

Each cycle's setpoint is reached by linear interpolation over the cycle's physics steps, with the
cycle's constant velocity as feed-forward (what a CiA 402 drive does with 0x60C2, the interpolation
period). A following error beyond an axis's window faults that axis, as the drive's 0x6065
monitoring would. A quick stop ramps each axis down at its max acceleration (the CAN master
configures the same as 0x6085, option 6), from the last cycle's velocity, and then holds; a faulted
axis holds where it is.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from drivers.base import AxisLimits, Driver, DriverError, DriveState, Fault, FaultCode, Feedback
from drivers.plant import JointPlant, LevelSource
from robots.seam import SetpointGuard


class SimDriver(Driver):
    """`levels`: the rig's level sensors, read into every cycle's feedback (as the CAN master
    decodes them from the sensor node's TPDO); None for a rig without them."""

    name = "sim"

    def __init__(
        self,
        plant: JointPlant,
        axes: Sequence[AxisLimits],
        cycle_time: float,
        *,
        levels: LevelSource | None = None,
        guard: SetpointGuard | None = None,
    ) -> None:
        super().__init__(axes, cycle_time, guard)
        self.levels = levels
        steps = cycle_time / plant.physics_dt
        if abs(steps - round(steps)) > 1e-9 or round(steps) < 1:
            raise ValueError(
                f"cycle_time = {cycle_time} s: must be a whole number of physics steps "
                f"({plant.physics_dt} s)"
            )
        self.plant = plant
        self.steps_per_cycle = round(steps)
        self._windows = np.array([ax.following_error_window for ax in self.axes])
        self._states = [DriveState.SWITCH_ON_DISABLED] * self.n_axes
        self._faults: list[Fault] = []
        q, _ = plant.joint_state()
        self._demand = np.asarray(q, dtype=float).copy()
        self._target = self._demand.copy()
        self._v = np.zeros(self.n_axes)  # the demand's velocity over the last cycle

    def configure(self) -> None:
        """The simulator's servo loops need no bring-up."""

    def enable(self) -> Feedback:
        if any(s is DriveState.FAULT for s in self._states):
            raise DriverError(f"cannot enable: drives in fault: {'; '.join(self._faults)}")
        q, _ = self.plant.joint_state()
        self._demand = np.asarray(q, dtype=float).copy()  # hold where we are: nothing jumps
        self._target = self._demand.copy()
        self._v = np.zeros(self.n_axes)
        self._remember_actual(q)
        self._states = [DriveState.OPERATION_ENABLED] * self.n_axes
        return self.read()

    def _write(self, setpoints: np.ndarray) -> None:
        if self._states.count(DriveState.OPERATION_ENABLED) != self.n_axes:
            raise DriverError(
                f"setpoints refused: drives are {sorted({s.value for s in self._states})}, "
                "not operation_enabled"
            )
        self._target = setpoints.copy()

    def sync(self) -> Feedback:
        running = self._states.count(DriveState.OPERATION_ENABLED) == self.n_axes
        if running:
            # CSP: the demand runs linearly from the last setpoint to this one over the cycle (the
            # plant's `move_cycle`; step k of it targets the point at k/n with the cycle's velocity
            # as feed-forward)
            self.plant.move_cycle(self._demand, self._target, self.steps_per_cycle)
            self._v = (self._target - self._demand) / self.cycle_time
            self._demand = self._target.copy()
        elif DriveState.QUICK_STOP_ACTIVE in self._states:
            v = np.sign(self._v) * np.maximum(np.abs(self._v) - self.decel_per_cycle, 0.0)
            v[np.array([s is not DriveState.QUICK_STOP_ACTIVE for s in self._states])] = 0.0
            end = self._demand + 0.5 * (self._v + v) * self.cycle_time
            self.plant.move_cycle(self._demand, end, self.steps_per_cycle)
            self._demand, self._v = end, v
        else:
            self.plant.hold()
            self.plant.step(self.steps_per_cycle)
            self._demand, _ = self.plant.joint_state()
            self._demand = np.asarray(self._demand, dtype=float).copy()
        fb = self.read()
        if running:
            self._monitor_following_error(fb)
            if self._faults:
                fb = self.read()
        return fb

    def _monitor_following_error(self, fb: Feedback) -> None:
        err = np.abs(fb.following_error)
        if not np.any(err > self._windows):
            return
        for k, ax in enumerate(self.axes):
            if err[k] > ax.following_error_window:
                self._states[k] = DriveState.FAULT
                self._faults.append(
                    Fault(
                        FaultCode.FOLLOWING_ERROR,
                        f"axis {ax.name}: following error {err[k]:.4g} {ax.unit} > window "
                        f"{ax.following_error_window:.4g} {ax.unit} at t = {fb.time:.3f} s",
                    )
                )
        if self._faults:
            self.plant.hold()

    def read(self) -> Feedback:
        q, qd = self.plant.joint_state()
        return Feedback(
            time=self.plant.time,
            position=np.asarray(q, dtype=float).copy(),
            velocity=np.asarray(qd, dtype=float).copy(),
            demand=self._demand.copy(),
            states=tuple(self._states),
            faults=tuple(self._faults),
            levels=None if self.levels is None else tuple(self.levels.levels()),
        )

    def quick_stop(self) -> None:
        if DriveState.FAULT in self._states:  # a faulted axis holds where it stands now
            q, _ = self.plant.joint_state()
            faulted = np.array([s is DriveState.FAULT for s in self._states])
            self._demand = np.where(faulted, np.asarray(q, dtype=float), self._demand)
            self._v[faulted] = 0.0
        self._states = [
            DriveState.FAULT if s is DriveState.FAULT else DriveState.QUICK_STOP_ACTIVE
            for s in self._states
        ]
        q, _ = self.plant.joint_state()
        self._remember_actual(q)

    def disable(self) -> None:
        self.plant.hold()
        self._v = np.zeros(self.n_axes)
        self._states = [
            DriveState.FAULT if s is DriveState.FAULT else DriveState.SWITCH_ON_DISABLED
            for s in self._states
        ]

    def close(self) -> None:
        """The plant belongs to the caller; nothing to release."""

    def fault_reset(self) -> None:
        """CiA 402 fault reset (controlword bit 7): FAULT -> SWITCH_ON_DISABLED, faults cleared."""
        self._faults.clear()
        self._states = [
            DriveState.SWITCH_ON_DISABLED if s is DriveState.FAULT else s for s in self._states
        ]


def open_request(request) -> SimDriver:
    """From a `drivers.registry.DriveRequest`: the simulator drives the request's plant; bus
    options refused."""
    from drivers.registry import DriverOptionError, refuse_foreign_options

    refuse_foreign_options("sim", vars(request))
    if request.plant is None:
        raise DriverOptionError(
            "the simulator driver needs the run's plant (it has no remote drives)"
        )
    return SimDriver(
        request.plant, request.axes, request.cycle_time, levels=request.levels, guard=request.guard
    )
