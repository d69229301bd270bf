"""Frame builders for the emulated nodes, on the shared contract in `canbus/`.

Custom frames come from the project DBC. `canbus.custom.encode_custom` validates every call, and the
plant sends some two hundred custom frames per simulated second, so `CustomFrame` checks the signal
set once, then encodes with cantools' own scaling (`numeric_scaled_to_raw`). When every signal of the
message is a whole, byte-aligned 8/16/32-bit integer in one byte order (the Tokimec, ACS300 and
NODE_STATUS frames), the byte layout is compiled from the DBC into one `struct.Struct`; otherwise
cantools packs the bits. `tests/sim/test_sim_frames.py` checks both paths byte for byte against
`encode_custom`.
"""
from __future__ import annotations

import struct
from typing import Sequence

import can

from canbus import custom
from canbus.n2k import pgn_encoder

_STRUCT_CODES = {(8, False): "B", (8, True): "b", (16, False): "H", (16, True): "h", (32, False): "I", (32, True): "i"}


def _compile_layout(message) -> tuple[struct.Struct, list] | None:
    """A struct for the message when its signals tile the payload as whole bytes, else None."""
    orders = {s.byte_order for s in message.signals}
    if len(orders) != 1 or any(s.is_float or s.is_multiplexer for s in message.signals):
        return None
    big = orders == {"big_endian"}
    placed = []
    for s in message.signals:
        code = _STRUCT_CODES.get((s.length, s.is_signed))
        if code is None or s.start % 8 != (7 if big else 0):
            return None
        placed.append((s.start // 8, code, s))
    placed.sort(key=lambda item: item[0])
    position = 0
    for first_byte, code, s in placed:
        if first_byte != position:
            return None
        position += s.length // 8
    if position != message.length:
        return None
    layout = struct.Struct((">" if big else "<") + "".join(code for _, code, _ in placed))
    limits = [(s.name, s.conversion.numeric_scaled_to_raw,
               -(1 << (s.length - 1)) if s.is_signed else 0,
               (1 << (s.length - 1)) - 1 if s.is_signed else (1 << s.length) - 1) for _, _, s in placed]
    return layout, limits


class CustomFrame:
    """Encoder for one DBC message; signal values in SI. Out-of-range values saturate at the field's
    limits (a sensor pegs; it does not wrap)."""

    def __init__(self, name: str, **example: float | int) -> None:
        custom.encode_custom(name, **example)          # one validated encode: names and ranges
        self._message = custom.database().get_message_by_name(name)
        self.frame_id = self._message.frame_id
        self.name = name
        self._compiled = _compile_layout(self._message)
        self._last: tuple[dict, bytes] | None = None
        # Equal values give equal bytes once scaled to integers; an IEEE float signal keeps -0.0 apart from 0.0.
        self._repeats_reuse = not any(s.is_float for s in self._message.signals)

    def payload(self, **signals: float | int) -> bytes:
        # Nodes repeat readings (a steady rudder, a status word): the last payload serves again.
        last = self._last
        if last is not None and last[0] == signals and self._repeats_reuse:
            return last[1]
        return self._encode(signals)

    def build(self, t: float, **signals: float | int) -> can.Message:
        last = self._last   # payload()'s reuse, written out here: a call per frame is what it would cost
        if last is not None and last[0] == signals and self._repeats_reuse:
            data = last[1]
        else:
            data = self._encode(signals)
        return can.Message(timestamp=t, arbitration_id=self.frame_id, is_extended_id=False, data=data, check=False)

    def _encode(self, signals: dict[str, float | int]) -> bytes:
        if self._compiled is None:
            data = self._message.encode(signals, scaling=True, padding=False, strict=False)
        else:
            layout, limits = self._compiled
            raw = []
            for name, to_raw, low, high in limits:
                value = to_raw(signals[name])
                raw.append(low if value < low else high if value > high else value)
            data = layout.pack(*raw)
        self._last = (signals, data)
        return data


def pgn_frames(t: float, pgn: int, fields: dict, source: int) -> Sequence[can.Message]:
    """The frames of one PGN (several for a fast packet), stamped with simulated time."""
    return pgn_encoder(pgn, source).encode(fields, timestamp=t)
