"""Local tangent plane around the start position <-> WGS84 latitude/longitude, through pyproj."""
from __future__ import annotations

from pyproj import Transformer


class LocalTangentPlane:
    """Azimuthal equidistant projection centred on (lat0, lon0): x = east, y = north in metres."""

    def __init__(self, lat0_deg: float, lon0_deg: float) -> None:
        if not (-90.0 < lat0_deg < 90.0 and -180.0 <= lon0_deg <= 180.0):
            raise ValueError(f"start position ({lat0_deg}, {lon0_deg}) is not a valid latitude/longitude")
        self.lat0_deg = lat0_deg
        self.lon0_deg = lon0_deg
        projection = f"+proj=aeqd +lat_0={lat0_deg!r} +lon_0={lon0_deg!r} +ellps=WGS84 +units=m"
        self._to_geodetic = Transformer.from_crs(projection, "EPSG:4326", always_xy=True)
        self._to_plane = Transformer.from_crs("EPSG:4326", projection, always_xy=True)

    def to_latlon(self, north_m: float, east_m: float) -> tuple[float, float]:
        lon, lat = self._to_geodetic.transform(east_m, north_m)
        return lat, lon

    def to_north_east(self, lat_deg: float, lon_deg: float) -> tuple[float, float]:
        east, north = self._to_plane.transform(lon_deg, lat_deg)
        return north, east
