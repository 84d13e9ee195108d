"""python-can's in-process virtual bus with a cheap per-receiver copy of each frame.

`can.interfaces.virtual.VirtualBus.send` gives every other bus on the channel its own copy of the
frame through `copy.deepcopy`, whose generic machinery (memo, `__reduce_ex__` for the bytearray) was
the largest single cost of a cycle with the master and the simulated drives in one process: ~17 % of
all CPU time in `benchmarks/can_cycle.py fast` (yappi). This subclass makes the same copy directly:
a new `Message` with its own bytearray, the bus's timestamp, channel and `is_rx`, for every
receiver, as the parent does. It shares the parent's channel registry, so it talks to any plain
`VirtualBus` on the same channel.
"""

from __future__ import annotations

import queue
import time

from can import Message
from can.exceptions import CanOperationError
from can.interfaces.virtual import VirtualBus, channels_lock


class LeanVirtualBus(VirtualBus):
    """`send_only=True`: a bus that only sends (a SYNC timer's): it takes itself off the
    channel's receivers, so no frame queues up unread in it."""

    def __init__(self, *args, send_only: bool = False, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self._receiving = not send_only
        if send_only:
            with channels_lock:
                self.channel.remove(self.queue)

    def shutdown(self) -> None:
        if not self._receiving and self._open:
            with channels_lock:
                self.channel.append(self.queue)  # the parent's shutdown removes it again
        super().shutdown()

    def send(self, msg: Message, timeout: float | None = None) -> None:
        self._check_if_open()
        timestamp = msg.timestamp if self.preserve_timestamps else time.time()
        all_sent = True
        for bus_queue in self.channel:
            if bus_queue is self.queue and not self.receive_own_messages:
                continue
            copy = Message(
                timestamp=timestamp,
                arbitration_id=msg.arbitration_id,
                is_extended_id=msg.is_extended_id,
                is_remote_frame=msg.is_remote_frame,
                is_error_frame=msg.is_error_frame,
                channel=self.channel_id,
                dlc=msg.dlc,
                data=bytearray(msg.data),
                is_fd=msg.is_fd,
                is_rx=bus_queue is not self.queue,
                bitrate_switch=msg.bitrate_switch,
                error_state_indicator=msg.error_state_indicator,
            )
            try:
                bus_queue.put(copy, block=True, timeout=timeout)
            except queue.Full:
                all_sent = False
        if not all_sent:
            raise CanOperationError("Could not send message to one or more recipients")
