"""Vessel kinematics of thesis eq. 3.7 and the throttle-to-water-speed mappings (eq. 3.4, Fig. 3.2)."""
from __future__ import annotations

import bisect
import math
from dataclasses import dataclass

WHEELBASE_M = 5.8789          # least-squares fit of harbour telemetry (thesis §3.2.1)
MAX_WATER_SPEED_MPS = 1.9     # eq. 3.4: full throttle

# Fig. 3.2 / Table 6.2: measured water speed across the throttle range. The thesis gives the speeds
# (0, 0.71, 1.07, 1.30, 1.61, 1.93 m/s) and places 0.71 m/s at one-third throttle (134 h endurance,
# §6.4); the remaining points are spread evenly between one third and full throttle.
MEASURED_THROTTLE = (0.0, 1.0 / 3.0, 1.0 / 2.0, 2.0 / 3.0, 5.0 / 6.0, 1.0)
MEASURED_SPEED_MPS = (0.0, 0.71, 1.07, 1.30, 1.61, 1.93)


def linear_water_speed(throttle: float) -> float:
    """Eq. 3.4: v = 1.9 m/s x throttle, throttle in [-1, 1] (negative = astern)."""
    return MAX_WATER_SPEED_MPS * max(-1.0, min(1.0, throttle))


def measured_water_speed(throttle: float) -> float:
    """Piecewise-linear interpolation of the measured curve; astern mirrors ahead."""
    magnitude = min(1.0, abs(throttle))
    i = bisect.bisect_right(MEASURED_THROTTLE, magnitude) - 1
    if i >= len(MEASURED_THROTTLE) - 1:
        speed = MEASURED_SPEED_MPS[-1]
    else:
        x0, x1 = MEASURED_THROTTLE[i], MEASURED_THROTTLE[i + 1]
        y0, y1 = MEASURED_SPEED_MPS[i], MEASURED_SPEED_MPS[i + 1]
        speed = y0 + (y1 - y0) * (magnitude - x0) / (x1 - x0)
    return math.copysign(speed, throttle) if throttle else 0.0


SPEED_CURVES = {"linear": linear_water_speed, "measured": measured_water_speed}


def bicycle_yaw_rate(water_speed_mps: float, rudder_rad: float, wheelbase_m: float = WHEELBASE_M) -> float:
    """Eq. 3.3: psi_dot = -v tan(delta) / L (positive rudder = port, turns to port)."""
    return -water_speed_mps * math.tan(rudder_rad) / wheelbase_m


@dataclass
class VesselState:
    """Centre-of-rotation state in the local tangent plane (north, east metres; heading from north)."""

    north_m: float = 0.0
    east_m: float = 0.0
    heading_rad: float = 0.0
    yaw_rate_rps: float = 0.0
    water_speed_mps: float = 0.0
    ground_north_mps: float = 0.0
    ground_east_mps: float = 0.0
    distance_through_water_m: float = 0.0


class VesselKinematics:
    """Forward-Euler integration of eq. 3.7 at a fixed step, plus disturbance rates.

    `drift_*_mps` is every external horizontal velocity (current, wind drift, swell orbital motion) and
    `yaw_disturbance_rps` the swell's yaw moment expressed as a rate; both are zero in the thesis model.
    """

    def __init__(self, state: VesselState, wheelbase_m: float = WHEELBASE_M) -> None:
        self.state = state
        self.wheelbase_m = wheelbase_m

    def step(self, dt: float, water_speed_mps: float, rudder_rad: float,
             drift_north_mps: float = 0.0, drift_east_mps: float = 0.0,
             yaw_disturbance_rps: float = 0.0) -> VesselState:
        s = self.state
        heading = s.heading_rad
        ground_n = water_speed_mps * math.cos(heading) + drift_north_mps
        ground_e = water_speed_mps * math.sin(heading) + drift_east_mps
        yaw_rate = bicycle_yaw_rate(water_speed_mps, rudder_rad, self.wheelbase_m) + yaw_disturbance_rps
        s.north_m += ground_n * dt
        s.east_m += ground_e * dt
        s.heading_rad = math.remainder(heading + yaw_rate * dt, math.tau)
        s.yaw_rate_rps = yaw_rate
        s.water_speed_mps = water_speed_mps
        s.ground_north_mps = ground_n
        s.ground_east_mps = ground_e
        s.distance_through_water_m += abs(water_speed_mps) * dt
        return s
