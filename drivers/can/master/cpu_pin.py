"""A real-time run's threads on one CPU: pinned for the run, the process's affinity given back after
it.

The master, the simulated drives' receive threads and the heartbeat timers are Python threads: the
GIL runs them one at a time, so a second CPU buys no throughput, only hand-offs between CPUs. On
this 2-vCPU machine those were the stalls of the real-time loop: a thread woken on the other (idle)
vCPU took up to ~4 ms to run, ~1.5 times a second (`benchmarks/can_cycle.py realtime --rate 1000`:
15-20 of 10 000 cycles missed over two CPUs, 1 when the process was pinned to one; the same in a
two-thread queue ping-pong outside the bench). Pinning the time-critical process to one core is what
real-time masters do anyway (`taskset`, `isolcpus`).

Linux sets affinity per thread: every thread that exists is pinned, threads started later inherit it
from their creator, and `restore()` gives every thread the affinity the process had.
"""

from __future__ import annotations

import os
from pathlib import Path

_TASKS = Path("/proc/self/task")


def _threads() -> list[int]:
    try:
        return [int(p.name) for p in _TASKS.iterdir()]
    except OSError:
        return [0]


class CpuPin:
    """`CpuPin.pin(cpu)` pins every thread of this process to `cpu` (default: the highest CPU the
    process may use; CPU 0 takes most interrupts); `cpu` says which, None where this OS has no
    affinity. A process that may run on one CPU only (`taskset -c N bench run --realtime`: the
    user's choice of core) stays there."""

    def __init__(self, cpu: int | None, saved: set[int] | None) -> None:
        self.cpu = cpu
        self._saved = saved

    @classmethod
    def pin(cls, cpu: int | None = None) -> CpuPin:
        if not hasattr(os, "sched_setaffinity"):
            return cls(None, None)
        allowed = os.sched_getaffinity(0)
        if (
            cpu is None and len(allowed) == 1
        ):  # already on one CPU (e.g. started under `taskset -c N`)
            return cls(next(iter(allowed)), None)
        if cpu is None:
            cpu = max(allowed)
        if cpu not in allowed:
            raise ValueError(f"cpu = {cpu}: this process may run on CPUs {sorted(allowed)} only")
        for tid in _threads():
            try:
                os.sched_setaffinity(tid, {cpu})
            except OSError:  # a thread that ended meanwhile
                pass
        return cls(cpu, allowed)

    def restore(self) -> None:
        if self._saved is None:
            return
        for tid in _threads():
            try:
                os.sched_setaffinity(tid, self._saved)
            except OSError:
                pass
        self._saved = None
