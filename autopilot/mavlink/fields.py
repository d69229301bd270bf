"""Field encodings the telemetry builders share: unknown sentinels and SI readings as MAVLink fields."""
from __future__ import annotations

import math

UINT16_UNKNOWN = 65535
INT16_UNKNOWN = 32767
UINT8_UNKNOWN = 255
INT8_UNKNOWN = 127
FLOAT32_MAX = 3.4028234e38


def finite(value: float, default: float = 0.0) -> float:
    """A float field that must hold a number: `default` when unknown or not representable as float32."""
    return value if math.isfinite(value) and abs(value) <= FLOAT32_MAX else default


def f32(value: float) -> float:
    """A float field where NaN means unknown: NaN also for values float32 cannot hold."""
    return value if abs(value) <= FLOAT32_MAX else math.nan


def int16(value: float, unknown: int) -> int:
    return round(value) if math.isfinite(value) and abs(value) < INT16_UNKNOWN else unknown


def counts(value: float, per_unit: int, bits: int = 16) -> int:
    """An SI reading as the sensor's signed integer (saturating); 0 when unknown, as the firmware sent."""
    if not math.isfinite(value):
        return 0
    top = (1 << (bits - 1)) - 1
    scaled = value * per_unit  # may overflow to inf: compared before rounding
    return top if scaled >= top else -top - 1 if scaled <= -top - 1 else round(scaled)


def milli(value: float, limit: int = UINT16_UNKNOWN - 1) -> int:
    """Volts/amps -> mV/mA uint16, UINT16_MAX when unknown or out of range."""
    if not math.isfinite(value) or value < 0 or value * 1000 > limit:
        return UINT16_UNKNOWN
    return round(value * 1000)
