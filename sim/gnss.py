"""GPS200 receiver physics: lever arm, output latency, start-up, noise and injected position errors.

The antenna sits at a body offset (forward, right) from the centre of rotation; its velocity adds the
yaw-rate term omega x r (thesis §4.2.4). The receiver reports what the antenna did `latency_s` ago.
"""
from __future__ import annotations

import math
import random
from collections import deque
from dataclasses import dataclass

GNSS_MODE_2D = 1
GNSS_MODE_3D = 2


@dataclass(frozen=True)
class GnssFix:
    """One 4 Hz solution. `mode` None = no solution (position, course and speed not available)."""

    mode: int | None
    north_m: float
    east_m: float
    cog_rad: float
    sog_mps: float
    hdop: float
    vdop: float
    satellites: int


def antenna_offset(heading_rad: float, forward_m: float, right_m: float) -> tuple[float, float]:
    """Body offset rotated into north/east."""
    c, s = math.cos(heading_rad), math.sin(heading_rad)
    return forward_m * c - right_m * s, forward_m * s + right_m * c


def antenna_velocity(ground_north_mps: float, ground_east_mps: float, yaw_rate_rps: float,
                     offset_north_m: float, offset_east_m: float) -> tuple[float, float]:
    """Centre-of-rotation velocity plus [0, 0, psi_dot] x r in the north-east-down frame."""
    return ground_north_mps - yaw_rate_rps * offset_east_m, ground_east_mps + yaw_rate_rps * offset_north_m


class GnssReceiver:
    def __init__(self, dt: float, latency_s: float, startup_s: float, forward_m: float, right_m: float,
                 rng: random.Random, noise_m: float = 0.0, noise_tau_s: float = 60.0) -> None:
        self.forward_m = forward_m
        self.right_m = right_m
        self.startup_s = startup_s
        self.rng = rng
        self.set_noise(noise_m, noise_tau_s)
        steps = round(latency_s / dt)
        self._history: deque[tuple[float, ...]] = deque(maxlen=steps + 1)
        self.offset_north_m = 0.0   # injected jump
        self.offset_east_m = 0.0
        self.force_zero = False
        self.no_fix = False

    def set_noise(self, noise_m: float, tau_s: float = 60.0) -> None:
        self.noise_m = noise_m
        self._noise_decay = math.exp(-0.25 / tau_s)     # updated once per 4 Hz epoch
        self._noise_drive = noise_m * math.sqrt(1.0 - self._noise_decay ** 2)
        self._noise_n = self._noise_e = 0.0

    def record(self, north_m: float, east_m: float, heading_rad: float, ground_north_mps: float,
               ground_east_mps: float, yaw_rate_rps: float) -> None:
        """Called every plant step with the centre-of-rotation truth (the antenna is worked out when a
        solution needs it)."""
        self._history.append((north_m, east_m, heading_rad, ground_north_mps, ground_east_mps, yaw_rate_rps))

    def fix(self, t: float) -> GnssFix:
        """The solution the receiver outputs at time t (called at its 4 Hz data epochs)."""
        north, east, heading, ground_n, ground_e, yaw_rate = self._history[0]
        on, oe = antenna_offset(heading, self.forward_m, self.right_m)
        vn, ve = antenna_velocity(ground_n, ground_e, yaw_rate, on, oe)
        if self._noise_drive:
            self._noise_n = self._noise_decay * self._noise_n + self._noise_drive * self.rng.gauss(0.0, 1.0)
            self._noise_e = self._noise_decay * self._noise_e + self._noise_drive * self.rng.gauss(0.0, 1.0)
        if self.no_fix or t < self.startup_s / 2.0:
            return GnssFix(None, math.nan, math.nan, math.nan, math.nan, math.nan, math.nan, 0)
        if t < self.startup_s:
            mode, hdop, vdop, satellites = GNSS_MODE_2D, 2.5, 99.99, 3
        else:
            mode, hdop, vdop, satellites = GNSS_MODE_3D, 0.9, 1.4, 9
        return GnssFix(mode, north + on + self._noise_n + self.offset_north_m,
                       east + oe + self._noise_e + self.offset_east_m,
                       math.atan2(ve, vn) % math.tau, math.hypot(vn, ve), hdop, vdop, satellites)
