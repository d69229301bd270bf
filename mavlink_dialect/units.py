"""Unit conversions MAVLink fields need, with refusals instead of silently wrapped integers."""
from __future__ import annotations

import math

E7 = 1e7


def lat_to_e7(lat_deg: float) -> int:
    """Latitude in degrees -> MAVLink degE7 int32. ValueError on NaN/inf or |lat| > 90."""
    return _deg_to_e7(lat_deg, 90.0, "latitude")


def lon_to_e7(lon_deg: float) -> int:
    """Longitude in degrees -> MAVLink degE7 int32. ValueError on NaN/inf or |lon| > 180."""
    return _deg_to_e7(lon_deg, 180.0, "longitude")


def e7_to_deg(value_e7: int) -> float:
    return value_e7 / E7


def _deg_to_e7(deg: float, limit: float, what: str) -> int:
    if not math.isfinite(deg) or abs(deg) > limit:
        raise ValueError(f"{what} {deg!r} is not within +-{limit} degrees")
    return round(deg * E7)
