"""GPS antenna lever-arm correction (thesis §4.2.4, eqs. 4.12 and 4.16).

Body frame: x forward, y starboard; navigation frame: north, east; heading psi clockwise from north;
yaw rate r positive clockwise (z down).
"""
from __future__ import annotations

import math


def antenna_offset_ne(heading: float, x_fwd: float, y_stbd: float) -> tuple[float, float]:
    """n P_offset = R(b->n) b P_offset, eq. 4.12: the boat's centre is the antenna's position minus this."""
    c, s = math.cos(heading), math.sin(heading)
    return x_fwd * c - y_stbd * s, x_fwd * s + y_stbd * c


def induced_velocity_ne(heading: float, yaw_rate: float, x_fwd: float, y_stbd: float) -> tuple[float, float]:
    """R(b->n) (Omega x b P_offset) with Omega = (0, 0, r): the antenna's velocity from turning, which
    eq. 4.16 takes off the GPS velocity to give the centre's."""
    return antenna_offset_ne(heading, -yaw_rate * y_stbd, yaw_rate * x_fwd)
