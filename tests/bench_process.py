"""`bench ...` in a second process, forked from a server that imported the bench once.

The vcan tests put the drives (`bench drives`) in another process than the master, as on a real bus.
Under TCG a fresh interpreter spends ~50 s importing numpy, scipy, rerun and the bench before its
first frame (host: ~2 s), and the guest paid that once per test. A multiprocessing forkserver
imports them once per session (started early by `warm_up()`, while other tests run) and forks each
process from there: the child is still a process of its own, with its own memory and sockets, that
talks to this one over the bus only; it runs the same `bench.cli.main(argv)` the console script
runs, its stdout and stderr in a file.
"""

from __future__ import annotations

import multiprocessing
import os
import sys
import time
from pathlib import Path

PRELOAD = [
    "bench.cli",
    "bench.cli.cmd_drives",
    "bench.cli.cmd_run",
    "bench.rigs.arm.rig",
    "bench.rigs.upu.rig",
    "rerun",
]
_ctx = multiprocessing.get_context("forkserver")
_ctx.set_forkserver_preload(PRELOAD)


def warm_up() -> None:
    """Start the fork server now (it imports PRELOAD in the background); the first `start` waits
    for it."""
    from multiprocessing import forkserver

    forkserver.ensure_running()


def _child(argv: list[str], out: str) -> None:
    fd = os.open(out, os.O_WRONLY | os.O_CREAT | os.O_APPEND, 0o644)
    os.dup2(fd, 1)
    os.dup2(fd, 2)
    os.close(fd)
    sys.stdout.reconfigure(line_buffering=True)
    sys.stderr.reconfigure(line_buffering=True)
    from bench.cli import main

    sys.exit(main(argv))


class BenchProcess:
    """`bench ARGV` in a forked process; `output()` is what it printed so far."""

    def __init__(self, argv: list[str], out: Path) -> None:
        self.out = out
        out.write_text("")
        self._proc = _ctx.Process(target=_child, args=(list(argv), str(out)), daemon=True)
        self._proc.start()

    def output(self) -> str:
        return self.out.read_text(errors="replace")

    def wait_for(self, word: str, timeout: float) -> str:
        """Block until `word` is in the output, the process ends or `timeout` s pass; returns the
        output."""
        deadline = time.monotonic() + timeout
        while (
            word not in (text := self.output())
            and self._proc.is_alive()
            and time.monotonic() < deadline
        ):
            time.sleep(0.1)
        return self.output() if word not in text else text

    def poll(self) -> int | None:
        return self._proc.exitcode

    def wait(self, timeout: float) -> int | None:
        """The exit code, or None if it still runs after `timeout` s."""
        self._proc.join(timeout)
        return self._proc.exitcode

    def terminate(self) -> None:
        if self._proc.is_alive():
            self._proc.terminate()
            self._proc.join(10)
