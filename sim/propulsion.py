"""The ACS300 brushless drive and propeller: current command in, propeller speed and water speed out.

The drive follows the last current command (ACS300_WR_PARAM to address 0x0105, +-1000 = full
ahead/astern) while it is in RUN; STANDBY or a fault stops the propeller. There are no throttle
dynamics (thesis §3.2.2). A stalled propeller latches a drive fault that only CLEAR_FAULTS
(0x8000 on ACS300_VEL_CMD) clears, and only once the stall itself is gone.
"""
from __future__ import annotations

import math
from typing import Callable

THROTTLE_FULL_SCALE = 1000          # current command for full throttle (the firmware's autonomous value)
FULL_THROTTLE_PROP_RPM = 200.0      # thesis §2.3.4: about 200 rpm at maximum throttle
BOOT_TIME_S = 1.0                   # the drive reports BOOTING for its first second


class Acs300Drive:
    def __init__(self, speed_curve: Callable[[float], float]) -> None:
        self.speed_curve = speed_curve
        self.current_command = 0          # raw int16 from the last 0x301 write to 0x0105
        self.running = False              # last VEL_CMD asked for RUN
        self.stall = False                # the propeller is physically jammed (injected fault)
        self.faulted = False              # the drive has latched the stall fault
        self.booting = True
        self._speed_throttle = self._speed = math.nan  # speed_curve of the last throttle (asked every step)

    def command(self, run: bool, standby: bool, clear_faults: bool) -> None:
        if clear_faults and not self.stall:
            self.faulted = False
        if run:
            self.running = True
        elif standby:
            self.running = False

    def set_current_command(self, value: int) -> None:
        self.current_command = max(-THROTTLE_FULL_SCALE, min(THROTTLE_FULL_SCALE, int(value)))

    def step(self, t: float) -> float:
        """Advance to t; returns the water speed the propeller now gives (`water_speed_mps`)."""
        self.booting = t < BOOT_TIME_S
        if self.stall and self.running and self.current_command != 0:
            self.faulted = True
        return self.water_speed_mps

    @property
    def throttle(self) -> float:
        """Effective throttle in [-1, 1]: what actually turns the propeller."""
        if self.booting or self.faulted or self.stall or not self.running:
            return 0.0
        return self.current_command / THROTTLE_FULL_SCALE

    @property
    def prop_rpm(self) -> float:
        return FULL_THROTTLE_PROP_RPM * self.throttle

    @property
    def water_speed_mps(self) -> float:
        throttle = self.throttle
        if throttle != self._speed_throttle or throttle == 0.0:  # 0.0 == -0.0, yet a curve may keep the sign
            self._speed_throttle, self._speed = throttle, self.speed_curve(throttle)
        return self._speed
