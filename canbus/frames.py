"""One decoder for every frame seen on the SeaSlug bus: custom 11-bit frames and NMEA 2000 PGNs.

`Decoded.name` is the DBC message name for custom frames ("IMU_DATA") and "PGN<number>" for NMEA 2000
("PGN129025"), so names never depend on canboat's naming; canboat's readable id is in `pgn_name`.
Nothing here raises on bad input: a refused frame returns None and is counted in `rejected` by reason.
"""
from __future__ import annotations

from collections import Counter
from collections.abc import Callable, Iterable
from typing import NamedTuple

import can

from canbus.custom import CanDecodeError, decode_custom
from canbus.n2k import SUPPORTED_PGNS, N2kReceiver


class Decoded(NamedTuple):
    """One decoded frame or PGN."""

    name: str
    can_id: int
    pgn: int | None  # None for custom frames
    source: int | None  # N2K source address; for custom frames the node id where the frame carries one
    fields: dict[str, float | int | None]
    timestamp: float = 0.0  # msg.timestamp of the (last) frame
    priority: int | None = None
    pgn_name: str | None = None


RejectionCallback = Callable[[can.Message, str], None]


class BusDecoder:
    """Stateful (fast packets) decoder; `rejected` counts refused frames by reason.

    Reasons: error_frame, remote_frame, unknown_id, wrong_dlc (custom or single-frame PGN),
    unsupported_pgn, undecodable_payload, fast_packet_{truncated,orphan_frame,lost_frame,incomplete,
    bad_length}, internal_error (a library failure on odd input; counted, never raised).
    """

    def __init__(self, pgns: Iterable[int] = SUPPORTED_PGNS, on_reject: RejectionCallback | None = None) -> None:
        self._n2k = N2kReceiver(pgns)
        self._on_reject = on_reject
        self.rejected: Counter[str] = Counter()

    def decode(self, msg: can.Message) -> Decoded | None:
        try:
            if msg.is_error_frame:
                return self._reject(msg, "error_frame")
            if msg.is_remote_frame:
                return self._reject(msg, "remote_frame")
            if not msg.is_extended_id:
                try:
                    name, fields = decode_custom(msg)
                except CanDecodeError as exc:
                    return self._reject(msg, exc.reason)
                return Decoded(name, msg.arbitration_id, None, fields.get("node_id"), fields, msg.timestamp)
            found = self._n2k.feed(msg)
            if self._n2k.last_rejection is not None:
                self._reject(msg, self._n2k.last_rejection)
            if found is None:
                return None
            return Decoded(f"PGN{found.pgn}", msg.arbitration_id, found.pgn, found.source, found.fields,
                           msg.timestamp, found.priority, found.name)
        except Exception:  # noqa: BLE001 - the bus must never take the autopilot down
            self._reject(msg, "internal_error")
            return None

    def _reject(self, msg: can.Message, reason: str) -> None:
        self.rejected[reason] += 1
        if self._on_reject is not None:
            self._on_reject(msg, reason)
        return None
