"""GPS antenna lever-arm correction (thesis §4.2.4, eqs. 4.12 and 4.16).

Body frame: x forward, y starboard; navigation frame: north, east; heading psi clockwise from north;
yaw rate r positive clockwise (z down).
"""
from __future__ import annotations

import math


def antenna_offset_ne(heading: float, x_fwd: float, y_stbd: float) -> tuple[float, float]:
    """n P_offset = R(b->n) b P_offset, eq. 4.12."""
    c, s = math.cos(heading), math.sin(heading)
    return x_fwd * c - y_stbd * s, x_fwd * s + y_stbd * c


def induced_velocity_ne(heading: float, yaw_rate: float, x_fwd: float, y_stbd: float) -> tuple[float, float]:
    """R(b->n) (Omega x b P_offset) with Omega = (0, 0, r): the antenna's velocity from turning."""
    return antenna_offset_ne(heading, -yaw_rate * y_stbd, yaw_rate * x_fwd)


def correct_lever_arm(
    north: float, east: float, v_north: float, v_east: float,
    heading: float, yaw_rate: float, x_fwd: float, y_stbd: float,
) -> tuple[float, float, float, float]:
    """Eq. 4.16: centre position and velocity from the antenna's."""
    dn, de = antenna_offset_ne(heading, x_fwd, y_stbd)
    dvn, dve = induced_velocity_ne(heading, yaw_rate, x_fwd, y_stbd)
    return north - dn, east - de, v_north - dvn, v_east - dve


class LeverArm:
    """`antenna_offset_ne` and `induced_velocity_ne` for one antenna offset, with the same arithmetic.

    The heading changes only when an IMU frame arrives (25 Hz) while the loop asks at 100 Hz, so its
    cosine and sine are kept until it changes (a zero heading is always worked out again: 0.0 == -0.0,
    yet their sines differ in sign). The check sits in each method: a call per step is what it saves.
    """

    __slots__ = ("x_fwd", "y_stbd", "_heading", "_cos", "_sin")

    def __init__(self, x_fwd: float, y_stbd: float) -> None:
        self.x_fwd, self.y_stbd = x_fwd, y_stbd
        self._heading = math.nan
        self._cos = self._sin = math.nan

    def _rotate(self, heading: float) -> None:
        self._heading, self._cos, self._sin = heading, math.cos(heading), math.sin(heading)

    def offset_ne(self, heading: float) -> tuple[float, float]:
        if heading != self._heading or heading == 0.0:
            self._rotate(heading)
        c, s = self._cos, self._sin
        return self.x_fwd * c - self.y_stbd * s, self.x_fwd * s + self.y_stbd * c

    def induced_velocity_ne(self, heading: float, yaw_rate: float) -> tuple[float, float]:
        if heading != self._heading or heading == 0.0:
            self._rotate(heading)
        c, s = self._cos, self._sin
        x, y = -yaw_rate * self.y_stbd, yaw_rate * self.x_fwd
        return x * c - y * s, x * s + y * c
