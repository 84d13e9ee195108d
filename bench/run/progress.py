"""A one-line progress bar on stderr for runs that take longer than a second of wall time, on a
terminal only: into a file or a CI log it would be a wall of carriage returns, so there the CLI
prints a plain line per stage."""

from __future__ import annotations

import sys
import time
from typing import TextIO


class Progress:
    """Call with the simulated time; draws only after `delay` s of wall time and at most 5 times
    a second."""

    def __init__(
        self,
        label: str,
        total: float,
        stream: TextIO | None = None,
        delay: float = 1.0,
        width: int = 30,
    ) -> None:
        self.label, self.total, self.delay, self.width = label, float(total), delay, width
        self.stream = (
            stream or sys.stderr
        )  # looked up now, not at import: a redirected stderr is honoured
        self._t0 = time.perf_counter()
        self._last = -1.0
        self.drawn = False
        isatty = getattr(self.stream, "isatty", None)
        self.enabled = bool(isatty and isatty())

    def __call__(self, sim_time: float) -> None:
        if not self.enabled:
            return
        now = time.perf_counter()
        if now - self._t0 < self.delay or now - self._last < 0.2:
            return
        self._last = now
        frac = min(1.0, max(0.0, sim_time / self.total)) if self.total > 0 else 1.0
        n = int(self.width * frac)
        self.stream.write(
            f"\r  {self.label} [{'#' * n}{'.' * (self.width - n)}] "
            f"{sim_time:6.2f}/{self.total:.2f} s"
        )
        self.stream.flush()
        self.drawn = True

    def close(self) -> None:
        if self.drawn:
            self.stream.write("\n")
            self.stream.flush()
