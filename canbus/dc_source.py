"""PGN 127173 DC source status (absent from canboat): a 21-byte fast packet, little-endian.

Layout (the 2015 firmware's, solar charger -> primary): [0] SID, [1] DC source id, [2-5] voltage int32 mV,
[6-9] current int32 mA, [10-20] reserved (0xFF). Signed all-ones-but-sign (0x7FFFFFFF) means not
available; a 0xFF SID means not available too. The primary keeps only source 21 (solar array 1).
"""
from __future__ import annotations

import math
import struct

PGN = 127173
NAME = "dcSourceStatus"
PAYLOAD_LENGTH = 21
DEFAULT_PRIORITY = 6
SOLAR_ARRAY_1 = 21

_LAYOUT = struct.Struct("<BBii")
_RESERVED = bytes([0xFF]) * (PAYLOAD_LENGTH - _LAYOUT.size)
_INT32_NOT_AVAILABLE = 0x7FFFFFFF
_UINT8_NOT_AVAILABLE = 0xFF
FIELDS = ("sid", "sourceId", "voltage", "current")


class DcSourceError(ValueError):
    """Fields or a payload that are not a valid 127173 message."""


def _milli(name: str, value: float | None) -> int:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return _INT32_NOT_AVAILABLE
    scaled = round(value * 1000)
    if not -0x80000000 <= scaled < _INT32_NOT_AVAILABLE:
        raise DcSourceError(f"{name} {value} is outside the int32 milli-unit range")
    return scaled


def _uint8(name: str, value: int | None) -> int:
    if value is None:
        return _UINT8_NOT_AVAILABLE
    if not isinstance(value, int) or not 0 <= value <= 0xFF:
        raise DcSourceError(f"{name} must be an integer 0..255, got {value!r}")
    return value


def encode_payload(fields: dict[str, float | int | None]) -> bytes:
    """Fields `sid`, `sourceId` (ints), `voltage` (V), `current` (A) -> the 21-byte payload."""
    unknown = sorted(set(fields) - set(FIELDS))
    if unknown:
        raise DcSourceError(f"unknown 127173 fields {unknown}; known: {list(FIELDS)}")
    return _LAYOUT.pack(
        _uint8("sid", fields.get("sid")),
        _uint8("sourceId", fields.get("sourceId")),
        _milli("voltage", fields.get("voltage")),
        _milli("current", fields.get("current")),
    ) + _RESERVED


def decode_payload(payload: bytes) -> dict[str, float | int | None]:
    """The reassembled 21-byte payload -> fields in SI (V, A); not-available values are None."""
    if len(payload) != PAYLOAD_LENGTH:
        raise DcSourceError(f"127173 payload must be {PAYLOAD_LENGTH} bytes, got {len(payload)}")
    sid, source_id, millivolts, milliamps = _LAYOUT.unpack_from(payload)
    return {
        "sid": None if sid == _UINT8_NOT_AVAILABLE else sid,
        "sourceId": None if source_id == _UINT8_NOT_AVAILABLE else source_id,
        "voltage": None if millivolts == _INT32_NOT_AVAILABLE else millivolts / 1000,
        "current": None if milliamps == _INT32_NOT_AVAILABLE else milliamps / 1000,
    }
