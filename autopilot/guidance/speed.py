"""Throttle: fixed mission throttle, or a closed-loop speed setpoint (thesis §7.2 future work 1)."""
from __future__ import annotations

import math


class SpeedController:
    """PI with feed-forward on water or ground speed; throttle clamped to 0..1 with anti-windup."""

    __slots__ = ("integral",)

    def __init__(self) -> None:
        self.integral = 0.0

    def reset(self) -> None:
        self.integral = 0.0

    def throttle(self, setpoint: float, measured: float, dt: float, kp: float, ki: float, ff: float) -> float:
        if not math.isfinite(measured):
            measured = 0.0
        error = setpoint - measured
        unclamped = ff * setpoint + kp * error + ki * (self.integral + error * dt)
        if 0.0 <= unclamped <= 1.0:
            self.integral += error * dt  # integrate only while not saturated
            return unclamped
        return 1.0 if unclamped > 1.0 else 0.0
