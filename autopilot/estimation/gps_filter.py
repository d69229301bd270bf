"""GPS fix acceptance (thesis §4.2.1): start-up run of good fixes, (0,0) rejection, slew-limit cutoff."""
from __future__ import annotations

import enum
import math

from autopilot.estimation.local_frame import meridian_radius, prime_vertical_radius

# The GPS200 computes a solution every 0.25 s, so a new fix is at least that much
# later than the last one however close together the two arrive: in real time a late CAN frame, or a
# plant or shell catching up, can deliver consecutive fixes one 10 ms control tick apart.
SOLUTION_INTERVAL_S = 0.25


class FixVerdict(enum.Enum):
    ACCEPTED = "accepted"
    STARTING = "starting"          # good fix, but the start-up run is not complete yet
    NO_3D_FIX = "no_3d_fix"        # receiver not in 3D mode; restarts the start-up run
    ZERO = "zero"                  # (0, 0): the receiver's "no position" glitch
    OUT_OF_RANGE = "out_of_range"  # NaN or impossible lat/lon
    SLEW = "slew"                  # implies a jump faster than the slew limit


def jump_distance_m(lat1_deg: float, lon1_deg: float, lat2_deg: float, lon2_deg: float) -> float:
    """Distance between two nearby fixes on the local curvilinear frame of the first."""
    lat1 = math.radians(lat1_deg)
    north = meridian_radius(lat1) * math.radians(lat2_deg - lat1_deg)
    east = prime_vertical_radius(lat1) * math.cos(lat1) * math.radians(lon2_deg - lon1_deg)
    return math.hypot(north, east)


class GpsFixFilter:
    """Decides which fixes the estimator may use.

    Until `startup_fixes` consecutive 3D fixes have arrived every fix is discarded. After that a fix is
    discarded when its distance from the last accepted fix, divided by the time since it (at least one
    receiver solution interval), exceeds `slew_limit_mps` (the size of the jump, so jumps in any
    direction are caught).
    """

    def __init__(self, startup_fixes: int = 5, slew_limit_mps: float = 11.0) -> None:
        self.startup_fixes = startup_fixes
        self.slew_limit_mps = slew_limit_mps
        self.consecutive = 0
        self.last_t = math.nan
        self.last_lat = math.nan
        self.last_lon = math.nan

    @property
    def ready(self) -> bool:
        return self.consecutive >= self.startup_fixes

    def reset(self) -> None:
        self.consecutive = 0
        self.last_t = math.nan

    def offer(self, t: float, lat_deg: float, lon_deg: float, fix_3d: bool) -> FixVerdict:
        if not (math.isfinite(lat_deg) and math.isfinite(lon_deg)) or abs(lat_deg) > 90.0 or abs(lon_deg) > 180.0:
            return FixVerdict.OUT_OF_RANGE
        if lat_deg == 0.0 and lon_deg == 0.0:
            return FixVerdict.ZERO
        if not fix_3d:
            self.consecutive = 0
            return FixVerdict.NO_3D_FIX
        if self.ready:
            dt = max(t - self.last_t, SOLUTION_INTERVAL_S)
            jump = jump_distance_m(self.last_lat, self.last_lon, lat_deg, lon_deg)
            if jump > self.slew_limit_mps * dt:
                return FixVerdict.SLEW
        else:
            self.consecutive += 1
        self.last_t, self.last_lat, self.last_lon = t, lat_deg, lon_deg
        return FixVerdict.ACCEPTED if self.ready else FixVerdict.STARTING
