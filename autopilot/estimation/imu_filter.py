"""IMU yaw-rate processing (thesis §4.3): body rates to Euler rates (eq. B.4), then a low-pass."""
from __future__ import annotations

import math


def euler_rates(p: float, q: float, r: float, roll: float, pitch: float) -> tuple[float, float, float]:
    """Eq. B.4: (roll rate, pitch rate, yaw rate) from body rates (p, q, r) for 3-2-1 Euler angles."""
    sr, cr = math.sin(roll), math.cos(roll)
    cp = math.cos(pitch)
    tp = math.tan(pitch)
    return p + (q * sr + r * cr) * tp, q * cr - r * sr, (q * sr + r * cr) / cp


def low_pass_alpha(cutoff_hz: float, dt: float) -> float:
    """Weight of the new sample for a first-order low-pass with corner `cutoff_hz` sampled every dt."""
    rc = 1.0 / (2.0 * math.pi * cutoff_hz)
    return dt / (rc + dt)


class LowPass:
    """Exponentially weighted moving average y += alpha (u - y); starts at the first sample."""

    __slots__ = ("value", "_primed")

    def __init__(self) -> None:
        self.value = 0.0
        self._primed = False

    def update(self, sample: float, alpha: float) -> float:
        if self._primed:
            self.value += alpha * (sample - self.value)
        else:
            self.value = sample
            self._primed = True
        return self.value
