"""L2+ path following (thesis §4.4.1; the firmware's `L2PlusWP1`), on north/east metres."""
from __future__ import annotations

import math
from dataclasses import dataclass

# Lateral acceleration demanded when the aim point is behind the boat: far beyond what the rudder can
# give, so the rudder saturates and the boat turns as tightly as it can (the firmware's +-99).
AIM_BEHIND_ACCEL = 99.0
MIN_GUIDANCE_SPEED = 0.1  # m/s; below this there is no velocity direction to steer with
BEHIND_EXIT_ETA = math.radians(80.0)
COS_BEHIND_EXIT = math.cos(BEHIND_EXIT_ETA)


@dataclass(slots=True)
class AimPoint:
    north: float
    east: float
    crosstrack: float   # signed distance from the leg's line, + to the right of the direction of travel
    distance_to_go: float  # along-track distance from the boat's projection to wp1 (>= 0)
    l2: float           # look-ahead distance T* |Vg|


def aim_point(
    p_n: float, p_e: float, wp0_n: float, wp0_e: float, wp1_n: float, wp1_e: float,
    ground_speed: float, t_star: float, m_star: float, tan_intercept: float,
) -> AimPoint:
    """The aim point on the leg wp0 -> wp1, never past wp1.

    Near the path (|e| <= L2) it is where the circle of radius L2 about the boat cuts the path (at
    least |e|/tan(gamma_max) down the path); far away (|e| > L2) it is |e|/tan(gamma_max) down the
    path from the boat's projection, at most M* L2, so the boat closes the path at gamma_max or steeper.
    """
    leg_n, leg_e = wp1_n - wp0_n, wp1_e - wp0_e
    length = math.hypot(leg_n, leg_e)
    t_n, t_e = leg_n / length, leg_e / length
    r_n, r_e = p_n - wp1_n, p_e - wp1_e
    crosstrack = -r_n * t_e + r_e * t_n
    along = -(r_n * t_n + r_e * t_e)          # distance to go to wp1 along the track
    distance_to_go = along if along > 0.0 else 0.0
    e = abs(crosstrack)
    l2 = t_star * ground_speed
    min_down = min(e / tan_intercept, m_star * l2)
    if e > l2:
        down = min_down
    else:
        down = max(min_down, math.sqrt(l2 * l2 - e * e))
    if down > distance_to_go:
        down = distance_to_go
    back = distance_to_go - down
    return AimPoint(wp1_n - back * t_n, wp1_e - back * t_e, crosstrack, distance_to_go, l2)


def lateral_acceleration(p_n: float, p_e: float, v_n: float, v_e: float, aim_n: float, aim_e: float,
                         was_behind: bool = False) -> tuple[float, bool]:
    """a_cmd = 2 |V|^2 sin(eta) / L, with L the distance to the aim point; + = turn to starboard.

    Returns (a_cmd, behind). With the aim point behind the boat (|eta| > 90 deg) it demands the tightest
    turn. Once behind, the boat counts as behind until |eta| < BEHIND_EXIT_ETA: without that hysteresis
    a course hovering near 90 deg makes the order flip between full and moderate rudder every few steps.
    """
    speed = math.hypot(v_n, v_e)
    if speed < MIN_GUIDANCE_SPEED:
        return 0.0, False
    l_n, l_e = aim_n - p_n, aim_e - p_e
    distance = math.hypot(l_n, l_e)
    if distance < 1e-3:
        return 0.0, False
    cross = v_n * l_e - v_e * l_n
    cos_eta = (v_n * l_n + v_e * l_e) / (speed * distance)
    if cos_eta < 0.0 or (was_behind and cos_eta < COS_BEHIND_EXIT):
        return (AIM_BEHIND_ACCEL if cross >= 0.0 else -AIM_BEHIND_ACCEL), True
    sin_eta = cross / (speed * distance)
    return 2.0 * speed * speed * sin_eta / distance, False
