"""Lateral acceleration to rudder angle by the inverse bicycle model with yaw-rate feedback (eq. 4.21)."""
from __future__ import annotations

import math

MIN_SPEED_PRODUCT = 1e-3  # |Vg| Vw below this (m^2/s^2): boat not moving, rudder centred


def rudder_command(
    a_cmd: float, yaw_rate: float, ground_speed: float, water_speed: float,
    wheelbase: float, k_yaw_rate: float, max_rudder: float,
) -> float:
    """delta = -atan(L (a_cmd - K psidot) / (|Vg| Vw)), saturated to +-max_rudder; + = port."""
    divisor = ground_speed * water_speed
    if not divisor > MIN_SPEED_PRODUCT:
        return 0.0
    delta = -math.atan(wheelbase * (a_cmd - k_yaw_rate * yaw_rate) / divisor)
    if delta > max_rudder:
        return max_rudder
    if delta < -max_rudder:
        return -max_rudder
    return delta
