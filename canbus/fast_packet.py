"""NMEA 2000 fast-packet framing with named rejections.

Frame 0 is [sequence<<5 | 0][total length][6 data bytes]; frame k is [sequence<<5 | k][7 data bytes];
the counters must be consecutive under one sequence id (firmware `Nmea2000FastPacketExtract`).
The nmea2000 package reassembles the PGNs canboat knows but drops a broken packet silently and does not
know 127173 at all, so SeaSlug uses this assembler for every fast-packet PGN to say *why* a packet was
lost; the complete payload is then decoded by canboat (see `canbus.n2k`).
"""
from __future__ import annotations

from dataclasses import dataclass, field

FIRST_FRAME_DATA = 6
NEXT_FRAME_DATA = 7
MAX_FRAMES = 32  # the 5-bit frame counter
MAX_PAYLOAD = FIRST_FRAME_DATA + (MAX_FRAMES - 1) * NEXT_FRAME_DATA  # 223 bytes
PAD = 0xFF


def fragment(payload: bytes, sequence: int) -> list[bytes]:
    """Split `payload` into 8-byte fast-packet frame data (the last frame padded with 0xFF)."""
    if not 0 < len(payload) <= MAX_PAYLOAD:
        raise ValueError(f"fast-packet payload must be 1..{MAX_PAYLOAD} bytes, got {len(payload)}")
    prefix = (sequence & 0x7) << 5
    frames = [bytes([prefix, len(payload)]) + payload[:FIRST_FRAME_DATA]]
    rest = payload[FIRST_FRAME_DATA:]
    for counter, start in enumerate(range(0, len(rest), NEXT_FRAME_DATA), start=1):
        frames.append(bytes([prefix | counter]) + rest[start:start + NEXT_FRAME_DATA])
    return [frame.ljust(8, bytes([PAD])) for frame in frames]


@dataclass
class _Pending:
    sequence: int
    next_counter: int
    length: int
    data: bytearray = field(default_factory=bytearray)


@dataclass(frozen=True)
class FastPacketResult:
    """The outcome of one frame: a complete `payload` and/or a `rejection` reason; neither means waiting.

    Both are set when a new packet that fits in one frame supersedes an unfinished one.
    """

    payload: bytes | None = None
    rejection: str | None = None


WAITING = FastPacketResult()


class FastPacketAssembler:
    """Reassembles fast packets per (PGN, source); any gap discards the packet with a reason."""

    def __init__(self) -> None:
        self._pending: dict[tuple[int, int], _Pending] = {}

    def push(self, pgn: int, source: int, data: bytes) -> FastPacketResult:
        if len(data) < 2:
            return FastPacketResult(rejection="fast_packet_truncated")
        key = (pgn, source)
        sequence, counter = data[0] >> 5, data[0] & 0x1F
        if counter == 0:
            return self._start(key, sequence, data)
        pending = self._pending.get(key)
        if pending is None:
            return FastPacketResult(rejection="fast_packet_orphan_frame")
        if sequence != pending.sequence or counter != pending.next_counter:
            del self._pending[key]
            return FastPacketResult(rejection="fast_packet_lost_frame")
        needed = min(NEXT_FRAME_DATA, pending.length - len(pending.data))
        if len(data) - 1 < needed:
            del self._pending[key]
            return FastPacketResult(rejection="fast_packet_truncated")
        pending.data += data[1:1 + needed]
        pending.next_counter += 1
        return self._complete_or_wait(key, pending)

    def _start(self, key: tuple[int, int], sequence: int, data: bytes) -> FastPacketResult:
        superseded = self._pending.pop(key, None)
        length = data[1]
        if not 0 < length <= MAX_PAYLOAD:
            return FastPacketResult(rejection="fast_packet_bad_length")
        needed = min(FIRST_FRAME_DATA, length)
        if len(data) - 2 < needed:
            return FastPacketResult(rejection="fast_packet_truncated")
        pending = _Pending(sequence=sequence, next_counter=1, length=length, data=bytearray(data[2:2 + needed]))
        result = self._complete_or_wait(key, pending)
        if superseded is not None:
            # The previous packet from this source never finished: its last frame(s) were lost.
            return FastPacketResult(payload=result.payload, rejection="fast_packet_incomplete")
        return result

    def _complete_or_wait(self, key: tuple[int, int], pending: _Pending) -> FastPacketResult:
        if len(pending.data) >= pending.length:
            self._pending.pop(key, None)
            return FastPacketResult(payload=bytes(pending.data))
        self._pending[key] = pending
        return WAITING
