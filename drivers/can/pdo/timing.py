"""When a simulated node sends each TPDO: the CiA 301 transmission types, on the node's own clock.

Transmission type (0x1800 + n, sub 2):
- 0 acyclic synchronous: at a SYNC, only if a mapped value changed since the PDO was last sent;
- 1-240 cyclic synchronous: at every n-th SYNC;
- 254 / 255 event-driven: when a mapped value changed, but not sooner than the inhibit time (sub 3,
  100 us) after the last transmission, and at the latest when the event timer (sub 5, ms; 0 = off)
  expired;
- 241-251 are reserved and 252 / 253 (on remote request only) need RTR, which the bench does not
  use: the nodes refuse them (`TPDO_TYPES`).

The clock: a simulated node's application runs once per SYNC (it samples its plant there), so its
clock is the SYNC count times its cycle (the interpolation period 0x60C2 of a drive, the rack's
cycle for the sensor). It is the clock a real CSP drive locks to SYNC, and it makes the timing the
same whether the bench runs in real time (SYNC on the wall clock) or as fast as possible (SYNC as
soon as the last cycle is done): an inhibit time or an event timer is a number of the node's cycles,
never of host seconds. Its resolution is one cycle: a changed value waits for the first cycle at or
after the inhibit time, an expired event timer is served at the first cycle at or after its expiry
(a real drive's resolution is its own control cycle).
"""

from __future__ import annotations

from dataclasses import dataclass

from canopen.pdo import PdoMap

ACYCLIC_SYNC = 0
EVENT_TYPES = (254, 255)
TPDO_TYPES = frozenset({ACYCLIC_SYNC, *range(1, 241), *EVENT_TYPES})
RPDO_TYPES = frozenset({*range(0, 241), *EVENT_TYPES})
_EPS = 1e-9  # s: clock values are sums of cycle times; equal means within this


@dataclass
class _Sent:
    data: bytes
    time: float


class TpdoClock:
    """One node's TPDO scheduler: `due(pdo_map, data, now, sync_count)` says whether to send now."""

    def __init__(self) -> None:
        self._sent: dict[int, _Sent] = {}

    def reset(self) -> None:
        """Forget what was sent (NMT start): every TPDO's first chance goes out, as on a fresh
        node."""
        self._sent.clear()

    def due(self, pdo_map: PdoMap, data: bytes, now: float, sync_count: int) -> bool:
        """Whether `pdo_map`, carrying `data`, goes out at this SYNC (node clock `now` s, SYNC
        number)."""
        n = pdo_map.trans_type
        if not pdo_map.enabled or n is None:
            return False
        last = self._sent.get(pdo_map.com_record.od.index)
        changed = last is None or last.data != data
        if n == ACYCLIC_SYNC:
            return changed
        if 1 <= n <= 240:
            return sync_count % n == 0
        if n in EVENT_TYPES:
            if last is None:
                return True
            elapsed = now - last.time
            inhibit = (pdo_map.inhibit_time or 0) * 100e-6
            timer = (pdo_map.event_timer or 0) * 1e-3
            if elapsed < inhibit - _EPS:
                return False
            return changed or (timer > 0.0 and elapsed >= timer - _EPS)
        return False

    def sent(self, pdo_map: PdoMap, data: bytes, now: float) -> None:
        self._sent[pdo_map.com_record.od.index] = _Sent(bytes(data), now)


def transmit_due(clock: TpdoClock, pdo_maps: list[PdoMap], now: float, sync_count: int) -> int:
    """Send every TPDO of `pdo_maps` (values already set) that is due; how many went out."""
    sent = 0
    for pdo_map in pdo_maps:
        data = bytes(pdo_map.data)
        if clock.due(pdo_map, data, now, sync_count):
            pdo_map.transmit()
            clock.sent(pdo_map, data, now)
            sent += 1
    return sent
