"""Frame builders for the emulated nodes, on the shared contract in `canbus/`.

Custom frames go through `canbus.custom`'s encoder in saturating mode: an emulated sensor's reading
beyond what its field carries pegs at the limit, as the real sensor's does.
"""
from __future__ import annotations

from typing import Sequence

import can

from canbus.custom import custom_encoder
from canbus.n2k import pgn_encoder


class CustomFrame:
    """Frames of one DBC message from one emulated node; signal values in SI."""

    def __init__(self, name: str, **example: float | int) -> None:
        self._encoder = custom_encoder(name)
        self._encoder.payload(example)            # names and ranges checked once, at construction
        self.frame_id = self._encoder.frame_id
        self.name = name

    def payload(self, **signals: float | int) -> bytes:
        return self._encoder.payload(signals, saturate=True)

    def build(self, t: float, **signals: float | int) -> can.Message:
        return self._encoder.frame(signals, saturate=True, timestamp=t)


def pgn_frames(t: float, pgn: int, fields: dict, source: int) -> Sequence[can.Message]:
    """The frames of one PGN (several for a fast packet), stamped with simulated time."""
    return pgn_encoder(pgn, source).encode(fields, timestamp=t)
