"""Turning onto the next leg: where to switch waypoints, and how hard to turn onto the new line.

L2+ alone (thesis §4.4) switches a fixed distance before the corner and then pursues an aim point
T*|Vg| (about 18 m) down the new leg. For the SeaSlug's 110-150 deg survey corners that gives a turn
far wider than the boat can fly: at the 10 m switch the boat is already late (GPS latency and rudder
slew), and once it crosses the new line at a steep angle the distant aim point asks for a gentle turn,
so it overshoots by up to 8 m and needs about 40 s to settle (measured, trapezoid in calm water).

Two additions, both in terms of the boat's minimum turn radius R = L / tan(rudder max) (eq. 3.1):
- anticipation: switch where a minimum-radius arc tangent to both legs must begin,
  R tan(turn / 2) before the corner, plus the distance covered during the response time;
- capture: for a while after a switch, while the boat closes the new line at a steep angle, steer at
  least as hard as the arc that meets the line tangentially, so it arrives on the line heading along it.
The aim point itself is untouched and never passes the next waypoint.
"""
from __future__ import annotations

import math

# Beyond this turn the tangent distance R tan(turn/2) grows without bound (a U-turn has none).
MAX_ANTICIPATED_TURN = math.radians(150.0)
# Below this course offset the boat is lined up: L2+ finishes the approach smoothly on its own.
CAPTURE_MIN_COURSE_OFFSET = math.radians(10.0)
CAPTURE_MIN_SPEED = 0.3   # m/s; slower than this the course from GPS is too noisy to steer by
MIN_CAPTURE_DISTANCE = 1e-3  # m; on the line already: the tightest turn is the only tangent "arc"


def min_turn_radius(wheelbase: float, max_rudder: float) -> float:
    """The tightest turn of the bicycle model (eq. 3.1): R = L / tan(delta_max)."""
    return wheelbase / math.tan(max_rudder)


def port_turn(wp0: tuple[float, float], wp1: tuple[float, float], wp2: tuple[float, float]) -> float:
    """The change of course (rad, -pi..pi, + to port) at wp1 from leg wp0->wp1 to leg wp1->wp2."""
    course_in = math.atan2(wp1[1] - wp0[1], wp1[0] - wp0[0])
    course_out = math.atan2(wp2[1] - wp1[1], wp2[0] - wp1[0])
    return -math.remainder(course_out - course_in, math.tau)


def heading_change(wp0: tuple[float, float], wp1: tuple[float, float], wp2: tuple[float, float]) -> float:
    """The unsigned change of course (rad, 0..pi) at wp1 from leg wp0->wp1 to leg wp1->wp2."""
    return abs(port_turn(wp0, wp1, wp2))


def anticipated_switch_distance(turn: float, ground_speed: float, radius: float, lead_s: float) -> float:
    """How far before the corner the turn onto the next leg must begin.

    A minimum-radius arc tangent to both legs starts R tan(turn/2) before the corner; the boat needs
    `lead_s` to respond (the position it steers by is a GPS fix old by its latency, and the rudder takes
    time to slew over), during which it covers |Vg| lead_s.
    """
    return radius * math.tan(min(turn, MAX_ANTICIPATED_TURN) / 2.0) + ground_speed * lead_s


def capture_acceleration(crosstrack: float, v_n: float, v_e: float, leg_n: float, leg_e: float) -> float:
    """Lateral acceleration (+ = starboard) of the arc that meets the leg's line tangentially, or 0.

    `crosstrack` is + to the right of the leg, (`leg_n`, `leg_e`) the leg's unit direction. With the
    course phi off the leg and the boat |e| from the line and closing it, the circle tangent to the
    line through the boat has radius |e| / (1 - cos phi), so a = |V|^2 (1 - cos phi) / |e|. Zero when
    the boat is lined up (|phi| below CAPTURE_MIN_COURSE_OFFSET), moving away from the line, or slow.
    """
    speed = math.hypot(v_n, v_e)
    if speed < CAPTURE_MIN_SPEED:
        return 0.0
    sin_phi = (leg_n * v_e - leg_e * v_n) / speed   # + = course to the right of the leg
    cos_phi = (leg_n * v_n + leg_e * v_e) / speed
    if abs(math.atan2(sin_phi, cos_phi)) < CAPTURE_MIN_COURSE_OFFSET or crosstrack * sin_phi >= 0.0:
        return 0.0
    magnitude = speed * speed * (1.0 - cos_phi) / max(abs(crosstrack), MIN_CAPTURE_DISTANCE)
    return -magnitude if sin_phi > 0.0 else magnitude
