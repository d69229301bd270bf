"""Station keeping: stay within a radius of a point with one rudder and one propeller.

A boat cannot stand still, but in a current it can stem it: bow into the drift at the water speed that
cancels it. The keeper asks for the ground velocity that brings the boat back to the point (in
proportion to the distance, at most the approach speed), takes the estimated drift from it to get the
velocity the hull must make through the water, and steers that velocity's direction at its speed. Where
that asks for less than the hull can steer with (still water, near the point) the boat drifts with the
actuators neutral and goes back once pushed beyond the radius, as ArduRover's boats loiter.

Angles are radians from north; the rudder order is + to port (thesis eq. 3.3).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from autopilot.estimation.current import CurrentEstimate

HEADING_GAIN_PER_S = 0.4       # yaw rate asked per radian of heading error
MAX_YAW_RATE_RPS = math.radians(10.0)
YAW_DAMPING = 1.0              # rudder also closes the gap between the asked and the measured yaw rate
CATCH_UP_FRACTION = 0.5        # re-approaching, the boat heads back until within this much of the radius


@dataclass(frozen=True, slots=True)
class StationSettings:
    radius_m: float = 3.0              # LOIT_RADIUS: drifting is allowed this far from the point
    approach_speed_mps: float = 1.0    # LOIT_SPEED: fastest ground speed asked for going back
    gain_per_s: float = 0.1            # ground speed asked towards the point per metre away
    min_steering_speed_mps: float = 0.3   # below this water speed the rudder steers too little
    wheelbase_m: float = 5.8789
    max_rudder_rad: float = math.radians(45.0)


@dataclass(frozen=True, slots=True)
class StationOrder:
    """What the keeper asks for: a rudder order (rad, + port) and a water speed (m/s, 0 = propeller off)."""

    rudder: float
    water_speed: float
    drifting: bool
    distance_m: float


def water_velocity(to_point_n: float, to_point_e: float, drift: tuple[float, float],
                   settings: StationSettings) -> tuple[float, float]:
    """The hull's velocity through the water that moves the boat towards the point while the water
    sets it by `drift`: k d towards the point (at most the approach speed) less the drift."""
    distance = math.hypot(to_point_n, to_point_e)
    speed = min(settings.gain_per_s * distance, settings.approach_speed_mps)
    toward_n, toward_e = (to_point_n / distance * speed, to_point_e / distance * speed) if distance > 0 else (0.0, 0.0)
    return toward_n - drift[0], toward_e - drift[1]


def heading_rudder(heading_error: float, yaw_rate: float, water_speed: float, settings: StationSettings) -> float:
    """Rudder for a yaw rate proportional to the heading error (eq. 3.3 inverted, with yaw-rate damping)."""
    wanted = max(-MAX_YAW_RATE_RPS, min(MAX_YAW_RATE_RPS, HEADING_GAIN_PER_S * heading_error))
    rate = wanted + YAW_DAMPING * (wanted - yaw_rate)
    speed = max(water_speed, settings.min_steering_speed_mps)
    rudder = -math.atan(settings.wheelbase_m * rate / speed)
    return max(-settings.max_rudder_rad, min(settings.max_rudder_rad, rudder))


class StationKeeper:
    """Keeps station at one point; `update` once per control step."""

    def __init__(self, point_north: float, point_east: float) -> None:
        self.point = (point_north, point_east)
        self.returning = True   # heading back to the point (else drifting inside the radius)

    def update(self, north: float, east: float, heading: float, yaw_rate: float, water_speed: float,
               current: CurrentEstimate, settings: StationSettings) -> StationOrder:
        to_n, to_e = self.point[0] - north, self.point[1] - east
        distance = math.hypot(to_n, to_e)
        w_n, w_e = water_velocity(to_n, to_e, current.usable(), settings)
        needed = math.hypot(w_n, w_e)
        if distance > settings.radius_m:
            self.returning = True
        elif distance < CATCH_UP_FRACTION * settings.radius_m:
            self.returning = False
        if needed < settings.min_steering_speed_mps and not self.returning:
            return StationOrder(0.0, 0.0, True, distance)
        error = math.remainder(math.atan2(w_e, w_n) - heading, math.tau) if math.isfinite(heading) else 0.0
        # Going the wrong way makes it worse: slow down until the bow comes round, but keep steering way.
        speed = max(needed * max(math.cos(error), 0.0), settings.min_steering_speed_mps)
        return StationOrder(heading_rudder(error, yaw_rate, water_speed if math.isfinite(water_speed) else 0.0,
                                           settings), speed, False, distance)
