"""WGS84 geodesy for mission planning, all through pyproj's Geod (which takes lon, lat in that order).

Local north/east offsets are azimuthal-equidistant about an origin: distance and azimuth from the
origin are exact geodesics, which is what "N metres north, E metres east of the boat" means.
"""
from __future__ import annotations

import math

from pyproj import Geod

WGS84 = Geod(ellps="WGS84")


def offset_position(lat: float, lon: float, north_m: float, east_m: float) -> tuple[float, float]:
    """(lat, lon) of the point `north_m`, `east_m` from (lat, lon)."""
    distance = math.hypot(north_m, east_m)
    if distance == 0.0:
        return lat, lon
    azimuth = math.degrees(math.atan2(east_m, north_m))
    lon2, lat2, _ = WGS84.fwd(lon, lat, azimuth, distance)
    return lat2, lon2


def local_ne(origin_lat: float, origin_lon: float, lat: float, lon: float) -> tuple[float, float]:
    """(north, east) metres of (lat, lon) from the origin; the inverse of `offset_position`."""
    azimuth, _, distance = WGS84.inv(origin_lon, origin_lat, lon, lat)
    rad = math.radians(azimuth)
    return distance * math.cos(rad), distance * math.sin(rad)


def geodesic(lat1: float, lon1: float, lat2: float, lon2: float) -> tuple[float, float, float]:
    """(distance m, forward azimuth at the start, forward azimuth at the end), azimuths in degrees."""
    az12, az21, distance = WGS84.inv(lon1, lat1, lon2, lat2)
    return distance, az12, (az21 + 180.0) % 360.0
