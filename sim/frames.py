"""Frame builders for the emulated nodes, on the shared contract in `canbus/`.

Custom frames come from the project DBC through cantools. `encode_custom` validates every call; the
plant sends some hundred custom frames per simulated second, so `CustomFrame` checks the signal set
once and then encodes with the same cantools message object without per-call validation.
"""
from __future__ import annotations

from typing import Sequence

import can

from canbus import custom
from canbus.n2k import encode_pgn


class CustomFrame:
    """Encoder for one DBC message; values must be SI and in range (the plant's physics keeps them so)."""

    def __init__(self, name: str, **example: float | int) -> None:
        custom.encode_custom(name, **example)          # one validated encode: names and ranges
        self._message = custom.database().get_message_by_name(name)
        self.frame_id = self._message.frame_id
        self.name = name

    def build(self, t: float, **signals: float | int) -> can.Message:
        data = self._message.encode(signals, scaling=True, padding=False, strict=False)
        return can.Message(timestamp=t, arbitration_id=self.frame_id, is_extended_id=False, data=data,
                           check=False)


def pgn_frames(t: float, pgn: int, fields: dict, source: int) -> Sequence[can.Message]:
    """The frames of one PGN (several for a fast packet), stamped with simulated time."""
    frames = encode_pgn(pgn, fields, source=source)
    for frame in frames:
        frame.timestamp = t
    return frames
