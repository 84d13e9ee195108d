"""CAN cycle benchmark: 6 axes through the CanDriver and the simulated drives (both ends in this
process).

    python benchmarks/can_cycle.py fast --cycles 5000            # frames/s as fast as possible
    (virtual) python benchmarks/can_cycle.py realtime --rate 1000 --duration 60   # missed cycles,
    p99 SYNC jitter

`--channel vcan0` runs both ends over SocketCAN instead; `--drives-process` (SocketCAN only) runs
the drives in a second process (`bench drives`), as hardware would be: the master's process then
carries the master alone, and on a 2-CPU machine the two ends run in parallel. `--cpu` pins the run
to one CPU ('auto': the highest; 'none': not pinned), as a real-time `bench run` pins itself
(drivers/can/master/cpu_pin.py). Prints one JSON object.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from drivers.base import AxisLimits  # noqa: E402
from drivers.can.master.cpu_pin import CpuPin  # noqa: E402
from drivers.can.master.driver import CanDriver  # noqa: E402
from drivers.can.setup import local_can_pair  # noqa: E402
from drivers.sim.servo_plant import ServoPlant  # noqa: E402

AXES = tuple(
    AxisLimits(f"j{k + 1}", unit, -1.0, 1.0, 2.0, 20.0, 0.5)
    for k, unit in enumerate(("rad", "rad", "rad", "m", "m", "m"))
)


class _Levels:
    def levels(self) -> tuple[float, float]:
        return 0.1, 0.1


@contextlib.contextmanager
def _drives_process(channel: str, physics_dt: float):
    """`bench drives` for the 6 axes and the level sensor in a process of its own, until NMT
    stop."""
    cmd = [
        sys.executable,
        "-m",
        "bench",
        "drives",
        "--channel",
        channel,
        "--nodes",
        f"1-{len(AXES)}",
        "--physics-dt",
        repr(physics_dt),
        "--exit-on-stop",
        "--duration",
        "3600",
    ]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, text=True)
    try:
        line = proc.stdout.readline()
        while "ready" not in line and proc.poll() is None:
            line = proc.stdout.readline()
        if "ready" not in line:
            raise RuntimeError(f"bench drives did not come up: {line!r}")
        yield proc
    finally:
        if proc.poll() is None:
            proc.terminate()
        proc.wait(30)


def _run(
    cycle: float,
    cycles: int,
    realtime: bool,
    channel: str | None,
    drives_process: bool = False,
    cpu: int | str | None = "auto",
    sync_timer: str = "auto",
) -> dict:
    physics_dt = min(cycle, 1e-3)
    with contextlib.ExitStack() as stack:
        pinned = None
        if (
            not realtime and cpu is not None
        ):  # a real-time driver pins itself (drivers/can/master/cpu_pin.py)
            pin = CpuPin.pin(None if cpu == "auto" else cpu)
            stack.callback(pin.restore)
            pinned = pin.cpu
        if drives_process:
            stack.enter_context(_drives_process(channel, physics_dt))
            driver = CanDriver(
                AXES,
                cycle,
                channel=channel,
                node_ids=list(range(1, len(AXES) + 1)),
                sensor_id=0x20,
                realtime=realtime,
                boot_timeout=20.0,
                sync_timeout=1.0,
                physics_dt=physics_dt,
                cpu=cpu,
                sync_timer=sync_timer,
            )
            driver.configure()
            rack = None
        else:
            driver, rack = local_can_pair(
                len(AXES),
                ServoPlant(len(AXES), physics_dt=physics_dt),
                AXES,
                cycle,
                _Levels(),
                channel=channel,
                realtime=realtime,
                sync_timeout=1.0,
                cpu=cpu,
                sync_timer=sync_timer,
            )
        result = _measure(driver, rack, cycle, cycles)
        return result | {"cpu": pinned if not realtime else result["pacing"].get("cpu")}


def _measure(driver, rack, cycle: float, cycles: int) -> dict:
    try:
        start = driver.enable().position
        phase = np.arange(len(AXES))
        stamps = driver.bus_sync.stamps if driver.bus_sync is not None else None
        first, first_bus = len(driver.sync_times), len(stamps or ())
        t0 = time.perf_counter()
        faults: tuple[str, ...] = ()
        done = 0
        for k in range(cycles):
            t = k * cycle
            driver.write(start + 0.05 * np.sin(2 * np.pi * 0.5 * t + phase) - 0.05 * np.sin(phase))
            fb = driver.sync()
            done = k + 1
            if fb.faults:  # e.g. a TPDO that missed its cycle: the run ends as a bench run would
                faults = fb.faults
                driver.quick_stop()
                break
        elapsed = time.perf_counter() - t0
        # the SYNCs' own times: the bus timer's, as the receiving socket stamped them, where the bus
        # timed them
        syncs = np.array(stamps[first_bus:] if stamps is not None else driver.sync_times[first:])
        missed = driver.missed_cycles
        pacing = driver.diagnostics().pacing
    finally:
        driver.close()
    per_cycle = (
        len(AXES) + 1 + 2 * len(AXES) + 1
    )  # RPDOs, SYNC, two TPDOs per drive, the sensor's TPDO
    periods = np.diff(syncs)
    jitter = np.abs(periods - cycle)
    return {
        "axes": len(AXES),
        "cycle_time": cycle,
        "cycles": done,
        "elapsed_s": elapsed,
        "faults": list(faults),
        "cycles_per_s": done / elapsed,
        "frames_per_cycle": per_cycle,
        "frames_per_s": per_cycle * done / elapsed,
        "missed_cycles": missed,
        "sync_period_mean_s": float(np.mean(periods)) if len(periods) else None,
        "sync_jitter_p99_s": float(np.percentile(jitter, 99)) if len(periods) else None,
        "sync_jitter_max_s": float(np.max(jitter)) if len(periods) else None,
        "pacing": pacing or {},
        "rack_errors": None if rack is None else rack.errors,
        "drives": "process" if rack is None else "local",
    }


def main() -> int:
    p = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    p.add_argument("mode", choices=["fast", "realtime"])
    p.add_argument(
        "--rate", type=float, default=1000.0, help="Hz (realtime) / nominal cycle rate (fast)"
    )
    p.add_argument("--cycles", type=int, default=5000, help="fast mode: number of cycles")
    p.add_argument("--duration", type=float, default=60.0, help="realtime mode: s")
    p.add_argument("--channel", default=None, help="default: a fresh virtual channel; or vcan0")
    p.add_argument(
        "--drives-process", action="store_true", help="the drives in a second process (SocketCAN)"
    )
    p.add_argument(
        "--sync-timer",
        choices=["auto", "pacer", "bus"],
        default="auto",
        help="real time: SYNC from the Python pacer, or the bus's timer (SocketCAN: the kernel's; "
        "virtual: python-can's thread); auto: the kernel's where there is one",
    )
    p.add_argument(
        "--cpu", default="auto", help="pin the run to this CPU: 'auto' (the highest), N, or 'none'"
    )
    p.add_argument(
        "--switch-interval",
        type=float,
        default=None,
        help="sys.setswitchinterval (s); default 5 ms",
    )
    a = p.parse_args()
    if a.switch_interval is not None:
        sys.setswitchinterval(a.switch_interval)
    if a.drives_process and not (a.channel or "").startswith("vcan"):
        p.error("--drives-process needs --channel vcan0 (a virtual channel is one process's own)")
    cycle = 1.0 / a.rate
    cycles = a.cycles if a.mode == "fast" else int(round(a.duration * a.rate))
    cpu = None if a.cpu == "none" else a.cpu if a.cpu == "auto" else int(a.cpu)
    result = {"mode": a.mode, "channel": a.channel or "virtual"} | _run(
        cycle, cycles, a.mode == "realtime", a.channel, a.drives_process, cpu, a.sync_timer
    )
    print(json.dumps(result, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
