"""The driver contract: one test class, subclassed per implementation (python-can's back-to-back
model).

A subclass provides `make_driver(following_error_window)` and its tolerances; every behaviour below
holds for the simulator driver and for the CAN driver alike.
"""

from __future__ import annotations

import numpy as np
import pytest

from drivers.base import Driver, DriverError, DriveState, FaultCode, SetpointError


class DriverContract:
    #: how close "holds its position" is for this implementation (drive-unit rounding on a bus)
    position_tolerance: float = 1e-9
    #: largest following error while tracking the contract's smooth 1 s move
    tracking_tolerance: float = 2e-3
    #: a following-error window the contract's fast move must exceed on this implementation's plant
    tight_window: float = 1e-5

    def make_driver(self, following_error_window: float = 0.5) -> Driver:
        raise NotImplementedError

    def make_lagging_driver(self) -> Driver:
        """A driver whose plant lags the contract's fast move beyond `tight_window` (the
        following-error tests). Default: `make_driver` with that window. A plant that tracks the
        fast move to rounding (the stage's world, whose motor has force to spare) overrides it
        with a drive too weak for the move."""
        return self.make_driver(following_error_window=self.tight_window)

    @pytest.fixture
    def driver(self):
        d = self.make_driver()
        yield d
        d.close()

    # --- helpers ----------------------------------------------------------------------------------
    @staticmethod
    def _move(driver: Driver, start: np.ndarray, delta: np.ndarray, duration: float):
        """A smooth (quintic) move of `delta` from `start`; yields the feedback of every cycle."""
        n = int(round(duration / driver.cycle_time))
        for k in range(1, n + 1):
            u = k / n
            s = u**3 * (10 - 15 * u + 6 * u * u)
            driver.write(start + s * delta)
            yield driver.sync()

    @staticmethod
    def _small_delta(driver: Driver, start: np.ndarray, fraction: float = 0.05) -> np.ndarray:
        """A move toward the middle of each axis's range, small against its limits."""
        mids = np.array([(a.lower + a.upper) / 2 for a in driver.axes])
        span = np.array([min(a.upper - a.lower, 2.0) for a in driver.axes])
        return np.sign(mids - start + 1e-12) * fraction * span

    # --- the contract -----------------------------------------------------------------------------
    def test_enable_holds_the_actual_position(self, driver: Driver) -> None:
        fb = driver.enable()
        assert fb.enabled and all(s is DriveState.OPERATION_ENABLED for s in fb.states)
        assert np.max(np.abs(fb.demand - fb.position)) <= self.position_tolerance
        after = driver.sync()
        assert np.max(np.abs(after.position - fb.position)) <= max(self.position_tolerance, 1e-4)

    def test_each_sync_advances_one_cycle(self, driver: Driver) -> None:
        t0 = driver.enable().time
        times = [driver.sync().time for _ in range(5)]
        assert np.allclose(np.diff([t0, *times]), driver.cycle_time, atol=1e-9)

    def test_tracks_a_smooth_move_and_settles(self, driver: Driver) -> None:
        start = driver.enable().position
        delta = self._small_delta(driver, start)
        errors = [
            np.max(np.abs(fb.following_error)) for fb in self._move(driver, start, delta, 1.0)
        ]
        assert max(errors) <= self.tracking_tolerance
        for _ in range(int(0.5 / driver.cycle_time)):
            driver.write(start + delta)
            fb = driver.sync()
        assert np.max(np.abs(fb.position - (start + delta))) <= max(
            10 * self.position_tolerance, 1e-4
        )
        assert not fb.faults

    @pytest.mark.parametrize("bad", ["nan", "beyond_upper", "beyond_lower", "shape"])
    def test_refuses_what_must_not_be_sent(self, driver: Driver, bad: str) -> None:
        start = driver.enable().position
        q = start.copy()
        if bad == "nan":
            q[0] = np.nan
        elif bad == "beyond_upper":
            q[-1] = driver.axes[-1].upper + 1e-3
        elif bad == "beyond_lower":
            q[0] = driver.axes[0].lower - 1e-3
        else:
            q = q[:-1]
        with pytest.raises(SetpointError) as exc:
            driver.write(q)
        if bad in ("nan", "beyond_lower"):
            assert driver.axes[0].name in str(exc.value)
        if bad == "beyond_upper":
            assert driver.axes[-1].name in str(exc.value)
        fb = driver.sync()  # nothing was sent: the drives still hold
        assert np.max(np.abs(fb.demand - start)) <= self.position_tolerance

    def test_refuses_a_step_faster_than_the_velocity_limit(self, driver: Driver) -> None:
        start = driver.enable().position
        ax = driver.axes[0]
        q = start.copy()
        q[0] += 1.5 * ax.max_velocity * driver.cycle_time * np.sign(ax.upper - start[0])
        with pytest.raises(SetpointError, match=ax.name):
            driver.write(q)

    def test_refuses_setpoints_before_enable_and_after_disable(self) -> None:
        d = self.make_driver()
        try:
            q = d.read().position
            with pytest.raises(DriverError):
                d.write(q)
            d.enable()
            d.write(q)
            d.sync()
            d.disable()
            assert all(s is DriveState.SWITCH_ON_DISABLED for s in d.read().states)
            with pytest.raises(DriverError):
                d.write(q)
        finally:
            d.close()

    def test_quick_stop_holds_every_axis(self, driver: Driver) -> None:
        start = driver.enable().position
        delta = self._small_delta(driver, start)
        gen = self._move(driver, start, delta, 1.0)
        for _ in range(int(0.5 / driver.cycle_time)):
            next(gen)
        driver.quick_stop()
        fb = driver.sync()
        assert all(s is DriveState.QUICK_STOP_ACTIVE for s in fb.states)
        held = [driver.sync().position for _ in range(int(0.3 / driver.cycle_time))]
        drift = np.max(np.abs(held[-1] - held[len(held) // 2]))
        assert drift <= 1e-3, f"axes moved {drift:.3g} after quick stop settled"
        with pytest.raises(DriverError):
            driver.write(fb.position)

    def test_quick_stop_ramps_each_axis_to_rest_at_its_max_acceleration(
        self, driver: Driver
    ) -> None:
        start = driver.enable().position
        delta = self._small_delta(driver, start, fraction=0.2)
        gen = self._move(driver, start, delta, 1.0)
        for _ in range(int(0.5 / driver.cycle_time)):  # mid-move: the quintic's peak speed
            fb = next(gen)
        driver.quick_stop()
        ramp = driver.ramp_down()
        a_t = np.array([ax.max_acceleration for ax in driver.axes]) * driver.cycle_time
        speeds = np.abs(np.array([fb.velocity, *[f.velocity for f in ramp]]))
        assert np.all(speeds[-1] <= a_t), "at rest at the end of the ramp"
        drops = -np.diff(speeds, axis=0)
        assert np.all(drops <= 1.5 * a_t + 1e-6), (
            f"faster than the quick-stop deceleration: {drops.max(0)}"
        )
        cycles = np.max(np.abs(fb.velocity) / a_t)
        assert len(ramp) >= int(cycles), (
            f"{len(ramp)} cycles: a ramp from {fb.velocity} needs ~{cycles:.1f}"
        )
        assert all(s is DriveState.QUICK_STOP_ACTIVE for s in ramp[-1].states)

    def test_following_error_beyond_the_window_faults_the_axis(self) -> None:
        d = self.make_lagging_driver()
        try:
            start = d.enable().position
            delta = self._small_delta(d, start, fraction=0.2)
            faulted = None
            for fb in self._move(d, start, delta, 0.5):
                if fb.faults:
                    faulted = fb
                    break
            assert faulted is not None, (
                f"a {self.tight_window} window must be exceeded by a fast move"
            )
            assert {DriveState.FAULT, DriveState.FAULT_REACTION_ACTIVE} & set(faulted.states)
            assert any(ax.name in f for f in faulted.faults for ax in d.axes)
            with pytest.raises(DriverError):
                d.write(faulted.position)
        finally:
            d.close()

    def test_fault_reset_clears_a_fault_and_the_drives_enable_again(self) -> None:
        d = self.make_lagging_driver()
        try:
            start = d.enable().position
            delta = self._small_delta(d, start, fraction=0.2)
            faulted = next((fb for fb in self._move(d, start, delta, 0.5) if fb.faults), None)
            assert faulted is not None and {
                DriveState.FAULT,
                DriveState.FAULT_REACTION_ACTIVE,
            } & set(faulted.states)
            assert all(f.code is FaultCode.FOLLOWING_ERROR for f in faulted.faults), faulted.faults
            with pytest.raises(DriverError):
                d.enable()  # a drive in FAULT does not enable
            d.quick_stop()
            d.ramp_down()
            d.fault_reset()
            fb = d.sync()
            assert DriveState.FAULT not in fb.states and not fb.faults
            assert d.enable().enabled
        finally:
            d.close()

    def test_close_twice_is_safe(self) -> None:
        d = self.make_driver()
        d.enable()
        d.close()
        d.close()

    # --- limits at the edge (drivers.start_check through bench.run.loop, every driver alike) ---
    def test_axes_off_the_streams_start_are_refused_and_left_disabled(self, driver: Driver) -> None:
        from bench.run.loop import run_setpoints
        from drivers.start_check import StartCheck, StartCheckError

        actual = driver.enable().position
        driver.disable()
        believed = actual.copy()
        believed[0] += (
            2.0 * driver.axes[0].following_error_window
        )  # the plan thinks axis 0 is elsewhere
        with pytest.raises(
            StartCheckError, match=rf"axis {driver.axes[0].name}: at enable .* nothing moved"
        ):
            run_setpoints(
                driver, np.tile(believed, (5, 1)), start_pose=believed, start=StartCheck()
            )
        assert not driver.read().enabled

    def test_the_start_hold_keeps_the_axes_still_then_the_stream_runs(self, driver: Driver) -> None:
        from bench.run.loop import run_setpoints
        from drivers.start_check import StartCheck

        actual = driver.enable().position
        driver.disable()
        before = driver.read().time
        hold, n = 0.2, 25
        delta = self._small_delta(driver, actual, 0.01)
        u = np.linspace(0.0, 1.0, n)[:, None]
        stream = actual + u**3 * (10 - 15 * u + 6 * u * u) * delta
        log = run_setpoints(driver, stream[1:], start_pose=actual, start=StartCheck(hold_s=hold))
        assert len(log.t) == n - 1 and not log.faults
        assert log.t[0] - before >= hold + driver.cycle_time - 1e-9  # the hold's cycles came first
        assert np.max(np.abs(log.position[0] - actual)) <= max(10 * self.position_tolerance, 1e-3)
