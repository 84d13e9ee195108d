"""SDO requests to a node that is silent or refuses, paced: a real bus carries every other node
too. A node that aborts answers at once, so an unpaced retry loop floods the bus (a drive whose
0x1000 has no value was asked 12 700 times a second); here the first retry waits 0.1 s and each
next one twice as long, up to 1 s: at most 10 requests a second to a node, falling to one.

An abort is an answer (the node is up and says why not, with its CiA 301 code), silence is none;
the two are reported apart."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import canopen
from canopen.sdo import SdoAbortedError, SdoCommunicationError

from drivers.base import DriverError

FIRST_RETRY_S = 0.1  # the wait before the first retry: <= 10 requests a second to a node
MAX_RETRY_S = 1.0  # the back-off doubles up to this


def abort_text(exc: SdoAbortedError) -> str:
    """'abort 0x060A0023 (Resource not available)': the code and its CiA 301 meaning."""
    meaning = SdoAbortedError.CODES.get(exc.code, "not a CiA 301 abort code")
    return f"abort 0x{exc.code:08X} ({meaning})"


class NodeAborts(DriverError):
    """The node answered, but with an SDO abort, until the deadline."""

    def __init__(self, message: str, abort: SdoAbortedError) -> None:
        super().__init__(message)
        self.abort = abort


class NodeSilent(DriverError):
    """No SDO answer from the node until the deadline."""


@dataclass
class Attempts:
    """What one paced wait sent: the requests, and the last answer."""

    requests: int = 0
    last: Exception | None = None


def read_paced(
    node: canopen.RemoteNode,
    index: int,
    sub: int | None,
    timeout: float,
    who: str,
    *,
    clock: Callable[[], float] = time.monotonic,
    sleep: Callable[[float], None] = time.sleep,
    attempts: Attempts | None = None,
):
    """The object's value once the node gives it, retried at the paced rate until `timeout` s:
    `NodeAborts` (with the last abort's code and meaning) or `NodeSilent` after it."""
    seen = Attempts() if attempts is None else attempts
    deadline = clock() + timeout
    wait = FIRST_RETRY_S
    name = f"0x{index:04X}" + ("" if sub is None else f":{sub}")
    while True:
        seen.requests += 1
        try:
            var = node.sdo[index] if sub is None else node.sdo[index][sub]
            return var.raw
        except (SdoCommunicationError, SdoAbortedError) as exc:
            seen.last = exc
        left = deadline - clock()
        if left <= 0:
            break
        sleep(min(wait, left))
        wait = min(2 * wait, MAX_RETRY_S)
    asked = f"{seen.requests} request(s) in {timeout:g} s"
    if isinstance(seen.last, SdoAbortedError):
        raise NodeAborts(
            f"{who}: {name} answered with {abort_text(seen.last)} ({asked})", seen.last
        )
    raise NodeSilent(f"{who}: no SDO answer within {timeout:g} s ({asked}: {seen.last})")
