"""The core's view of `canbus.frames.BusDecoder`, with a one-entry memo per custom frame id.

Nodes repeat unchanged readings (a steady rudder, a constant propeller speed, a yaw rate of zero), and
decoding a custom frame is a pure function of its id and bytes, so an 11-bit frame identical to the
last one seen with its id reuses that decode. NMEA 2000 frames always go through the decoder (fast
packets are stateful), and refused frames are always counted by it.
"""
from __future__ import annotations

import can

from canbus.frames import BusDecoder, Decoded


class SensorDecoder:
    def __init__(self) -> None:
        self.bus = BusDecoder()
        self._last: dict[int, tuple[bytes, Decoded]] = {}

    @property
    def rejected(self):
        """Refused frames by reason (see `canbus.frames.BusDecoder`)."""
        return self.bus.rejected

    def decode(self, msg: can.Message) -> Decoded | None:
        if msg.is_extended_id or msg.is_error_frame or msg.is_remote_frame:
            return self.bus.decode(msg)
        data = bytes(msg.data)
        last = self._last.get(msg.arbitration_id)
        if last is not None and last[0] == data:
            return last[1]
        decoded = self.bus.decode(msg)
        if decoded is not None:
            self._last[msg.arbitration_id] = (data, decoded)
        return decoded
