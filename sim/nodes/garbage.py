"""The CAN_GARBAGE fault: malformed frames a robust receiver must refuse without harm, at 10 Hz."""
from __future__ import annotations

import can

from sim.schedule import RateSchedule, busy_pattern

_GPS_POSITION_RAPID_ID = 0x09F8010A        # 129025 from a phantom source 10
_GNSS_POSITION_ID = 0x0DF8050A             # 129029 (fast packet) from source 10


class GarbageSource:
    def __init__(self, rng) -> None:
        self.rng = rng
        self.schedule = RateSchedule(10, phase_ticks=29)
        self.busy = busy_pattern(self.schedule)
        self._kind = 0

    def _random(self, n: int) -> bytes:
        return bytes(self.rng.getrandbits(8) for _ in range(n))

    def emit(self, tick: int, t: float, out: list) -> None:
        if not self.schedule.due(tick):
            return
        kind = self._kind
        self._kind = (kind + 1) % 6
        if kind == 0:      # a Tokimec attitude frame cut short
            msg = can.Message(arbitration_id=0x102, is_extended_id=False, data=self._random(3))
        elif kind == 1:    # an id nobody defines
            msg = can.Message(arbitration_id=0x7F3, is_extended_id=False, data=self._random(8))
        elif kind == 2:    # a single-frame PGN with the wrong length
            msg = can.Message(arbitration_id=_GPS_POSITION_RAPID_ID, is_extended_id=True, data=self._random(5))
        elif kind == 3:    # a fast-packet continuation frame with no start
            msg = can.Message(arbitration_id=_GNSS_POSITION_ID, is_extended_id=True,
                              data=bytes([0x63]) + self._random(7))
        elif kind == 4:    # NODE_STATUS with two bytes
            msg = can.Message(arbitration_id=0x090, is_extended_id=False, data=self._random(2))
        else:              # an error frame
            msg = can.Message(is_error_frame=True)
        msg.timestamp = t
        out.append(msg)
