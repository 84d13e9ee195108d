"""The bench clock and loop: one setpoint per control cycle through a `Driver`, feedback recorded
per cycle.

As fast as possible by default; `realtime=True` paces each cycle to the wall clock (needed with a
real bus).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from bench.run.progress import Progress
from bench.run.signals import RunInterrupted
from drivers.base import Driver, Feedback, quick_stop_cycles
from drivers.start_check import StartCheck, StartCheckError, check_start


@dataclass(frozen=True)
class CycleLog:
    t: np.ndarray  # (M,) s: bench time at the end of each cycle
    demand: np.ndarray  # (M, n) setpoints sent
    position: np.ndarray  # (M, n) actual
    velocity: np.ndarray  # (M, n) actual
    faults: tuple[str, ...]  # every fault seen, in order
    wall_time: float  # s spent in the loop
    late_cycles: int  # realtime, paced by the loop: cycles that started after their deadline
    interrupted: int | None = None  # the signal that stopped the run, if one did

    @property
    def following_error(self) -> np.ndarray:
        return self.demand - self.position


def log_rows(driver: Driver, n_setpoints: int) -> int:
    """Rows a run of `n_setpoints` cycles may log: the setpoints and a quick stop's ramp down
    after them; callers that record per cycle (`on_cycle`) size their arrays with this (or
    `stream_rows` before the driver exists)."""
    return n_setpoints + driver.quick_stop_cycles()


def stream_rows(axes, cycle_time: float, n_setpoints: int) -> int:
    """`log_rows` from the axes and the cycle alone."""
    return n_setpoints + quick_stop_cycles(axes, cycle_time)


def _pace(start: float, k: int, cycle_time: float) -> bool:
    """Sleep until cycle k's deadline on the wall-clock grid from `start`; True if it was passed
    by over a cycle."""
    deadline = start + k * cycle_time
    now = time.perf_counter()
    if now < deadline:
        time.sleep(deadline - now)
        return False
    return now - deadline > cycle_time


def _hold_start(
    driver: Driver, enabled: Feedback, start_pose: np.ndarray, start: StartCheck, realtime: bool
) -> None:
    """At enable and through the hold: the axes stand at the stream's start (`StartCheckError`
    otherwise, or on a fault in the hold: the drives quick-stop and disable). The hold's cycles
    are not logged; the bench clock runs on (the rigs take the offset out as for a bus's
    bring-up)."""
    tol = start.tolerances(driver.axes)
    try:
        check_start(driver.axes, start_pose, enabled.position, tol, "at enable")
        # held at the stream's start (within `tol` of where the axes stand), which the stream's
        # first step is judged from
        held = np.asarray(start_pose, dtype=float).copy()
        driver.stream_from(held)
        t0 = time.perf_counter()
        for k in range(start.hold_cycles(driver.cycle_time)):
            if realtime:
                _pace(t0, k, driver.cycle_time)
            driver.write(held)
            fb = driver.sync()
            if fb.faults:
                raise StartCheckError(
                    f"fault in the start hold at t = {fb.time:.3f} s: {fb.faults[0]}; nothing moved"
                )
            check_start(
                driver.axes,
                start_pose,
                fb.position,
                tol,
                f"in the start hold at t = {fb.time:.3f} s",
            )
    except (
        BaseException
    ):  # a failed check, a fault, a signal: stop the drives before anything moves
        driver.quick_stop()
        for _ in driver.ramp_down():
            pass
        driver.disable()
        raise


def run_setpoints(
    driver: Driver,
    setpoints: np.ndarray,
    *,
    realtime: bool = False,
    on_cycle: Callable[[int, Feedback], None] | None = None,
    label: str = "run",
    start_pose: np.ndarray | None = None,
    start: StartCheck | None = None,
) -> CycleLog:
    """Enable, (with `start_pose`) check the axes stand at the stream's start and hold them there
    for `start.hold_s`, stream every row of `setpoints` (one per cycle), then disable. On a
    fault, or on SIGINT/SIGTERM (inside `bench.run.signals.interrupt_on_signals`), quick-stop
    every drive first, record its ramp down to rest, and end the run."""
    realtime = (
        realtime and not driver.paces_itself
    )  # a real-time bus keeps the cycle with its SYNC timer
    enabled = driver.enable()
    if start_pose is not None:
        _hold_start(driver, enabled, start_pose, start or StartCheck(), realtime)
    n_cycles = len(setpoints)
    size = log_rows(driver, n_cycles)
    t = np.empty(size)
    dem = np.empty((size, driver.n_axes))
    pos = np.empty_like(dem)
    vel = np.empty_like(dem)
    faults: list[str] = []
    late = 0
    progress = Progress(label, n_cycles * driver.cycle_time)
    start = time.perf_counter()
    done = 0
    interrupted = None
    try:
        for k in range(n_cycles):
            if realtime and _pace(start, k, driver.cycle_time):
                late += 1
            driver.write(setpoints[k])
            fb = driver.sync()
            t[k], dem[k], pos[k], vel[k] = fb.time, fb.demand, fb.position, fb.velocity
            done = k + 1
            progress(fb.time)
            if on_cycle is not None:
                on_cycle(k, fb)
            if fb.faults:
                faults.extend(fb.faults)
                driver.quick_stop()
                done = _record_ramp(driver, done, (t, dem, pos, vel), on_cycle)
                break
    except RunInterrupted as exc:
        driver.quick_stop()
        faults.append(str(exc))
        interrupted = exc.signum
        try:
            done = _record_ramp(driver, done, (t, dem, pos, vel), on_cycle)
        except RunInterrupted:  # a second signal: stop ramping, disable now
            pass
    finally:
        driver.disable()
        progress.close()
    wall = time.perf_counter() - start
    return CycleLog(
        t=t[:done],
        demand=dem[:done],
        position=pos[:done],
        velocity=vel[:done],
        faults=tuple(faults),
        wall_time=wall,
        late_cycles=late,
        interrupted=interrupted,
    )


def _record_ramp(
    driver: Driver,
    done: int,
    log: tuple[np.ndarray, ...],
    on_cycle: Callable[[int, Feedback], None] | None,
) -> int:
    """The quick stop's ramp down, cycle by cycle into the log (and `on_cycle`) after the `done`
    cycles there."""
    t, dem, pos, vel = log
    for fb in driver.ramp_down():
        t[done], dem[done], pos[done], vel[done] = fb.time, fb.demand, fb.position, fb.velocity
        if on_cycle is not None:
            on_cycle(done, fb)
        done += 1
    return done
