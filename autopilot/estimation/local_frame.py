"""Local curvilinear frame on the WGS84 ellipsoid (thesis §4.2.2, eqs. 4.2, 4.3 and 4.9)."""
from __future__ import annotations

import math

WGS84_A = 6378137.0               # semi-major axis, m (thesis table 4.1)
WGS84_E2 = 6.69437999014e-3       # first eccentricity squared


def meridian_radius(lat_rad: float) -> float:
    """M(phi), eq. 4.2: radius of curvature along the meridian."""
    s = math.sin(lat_rad)
    return WGS84_A * (1.0 - WGS84_E2) / (1.0 - WGS84_E2 * s * s) ** 1.5


def prime_vertical_radius(lat_rad: float) -> float:
    """N, eq. 4.3: radius of curvature in the prime vertical."""
    s = math.sin(lat_rad)
    return WGS84_A / math.sqrt(1.0 - WGS84_E2 * s * s)


class LocalFrame:
    """Eq. 4.9: north = M(phi_ref)(phi - phi_ref), east = N cos(phi)(lambda - lambda_ref).

    M and N are fixed at the reference; only the cosine of the current latitude is evaluated per fix.
    """

    __slots__ = ("lat0_deg", "lon0_deg", "_lat0", "_lon0", "_m", "_n")

    def __init__(self, lat0_deg: float, lon0_deg: float) -> None:
        self.lat0_deg = lat0_deg
        self.lon0_deg = lon0_deg
        self._lat0 = math.radians(lat0_deg)
        self._lon0 = math.radians(lon0_deg)
        self._m = meridian_radius(self._lat0)
        self._n = prime_vertical_radius(self._lat0)

    def to_local(self, lat_deg: float, lon_deg: float) -> tuple[float, float]:
        lat = math.radians(lat_deg)
        north = self._m * (lat - self._lat0)
        east = self._n * math.cos(lat) * (math.radians(lon_deg) - self._lon0)
        return north, east

    def to_global(self, north_m: float, east_m: float) -> tuple[float, float]:
        """Exact inverse of `to_local`."""
        lat = self._lat0 + north_m / self._m
        lon = self._lon0 + east_m / (self._n * math.cos(lat))
        return math.degrees(lat), math.degrees(lon)
