"""The core's view of `canbus.frames.BusDecoder`, with a small memo per frame id.

Nodes repeat unchanged readings (a steady rudder, a constant propeller speed, a yaw rate of zero), and
decoding a custom frame or a single-frame PGN is a pure function of its id and bytes, so such a frame
identical to one of the last few seen with its id reuses that decode. A few, not one: several nodes
share an id (every CANode's 0x090 NODE_STATUS), and their frames take turns. Fast packets always go
through the decoder (they are stateful), and refused frames are always counted by it.
"""
from __future__ import annotations

import can

from canbus.frames import BusDecoder, Decoded
from canbus.n2k import SINGLE_FRAME_PGNS

PAYLOADS_PER_ID = 8  # distinct payloads remembered per id; a changing reading starts the id's memo over


class SensorDecoder:
    def __init__(self) -> None:
        self.bus = BusDecoder()
        # keyed by arbitration id alone: a memoised 29-bit id (PGN >= 126208) is never a valid 11-bit one
        self._recent: dict[int, dict[bytes, Decoded]] = {}

    @property
    def rejected(self):
        """Refused frames by reason (see `canbus.frames.BusDecoder`)."""
        return self.bus.rejected

    def decode(self, msg: can.Message) -> Decoded | None:
        if msg.is_error_frame or msg.is_remote_frame or (
                msg.is_extended_id and (msg.arbitration_id >> 8) & 0x3FFFF not in SINGLE_FRAME_PGNS):
            return self.bus.decode(msg)
        data = bytes(msg.data)
        recent = self._recent.get(msg.arbitration_id)
        if recent is None:
            recent = self._recent[msg.arbitration_id] = {}
        else:
            decoded = recent.get(data)
            if decoded is not None:
                return decoded
        decoded = self.bus.decode(msg)
        if decoded is not None:
            if len(recent) >= PAYLOADS_PER_ID:
                recent.clear()
            recent[data] = decoded
        return decoded
