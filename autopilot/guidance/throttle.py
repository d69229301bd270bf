"""The throttle demand: the fixed mission throttle, a mission item's throttle, or a speed setpoint held
by the speed controller on water or ground speed (thesis §7.2 future work 1)."""
from __future__ import annotations

from dataclasses import dataclass

from autopilot.estimation.estimator import Estimate
from autopilot.guidance.speed import SpeedController

CONTROL_PERIOD_S = 0.01   # the speed controller integrates at the nominal 100 Hz


@dataclass(frozen=True, slots=True)
class ThrottleSettings:
    mission_throttle: float   # MIS_THROTTLE
    kp: float                 # SPD_KP
    ki: float                 # SPD_KI
    ff: float                 # SPD_FF


class Throttle:
    def __init__(self) -> None:
        self.controller = SpeedController()
        self.setpoint: float | None = None        # m/s; None: the mission throttle, fixed
        self.over_ground = False
        self.item_throttle: float | None = None   # a mission item's throttle, replacing the parameter's
        self._settings: ThrottleSettings | None = None

    def configure(self, settings: ThrottleSettings) -> None:
        self._settings = settings

    def demand(self, est: Estimate, water_speed: float) -> float:
        g = self._settings
        if self.setpoint is not None:
            measured = est.ground_speed if self.over_ground else water_speed
            return self.controller.throttle(self.setpoint, measured, CONTROL_PERIOD_S, g.kp, g.ki, g.ff)
        if self.item_throttle is not None:
            return self.item_throttle
        return g.mission_throttle

    def start_mission(self) -> None:
        """A mission starts on the mission throttle."""
        self.setpoint = self.item_throttle = None
        self.controller.reset()

    def hold_speed(self, speed: float, over_ground: bool) -> None:
        if self.setpoint != speed or self.over_ground != over_ground:
            self.controller.reset()
        self.setpoint, self.over_ground = speed, over_ground

    def use_item_throttle(self, fraction: float) -> None:
        self.item_throttle = fraction
        self.setpoint = None

    def speed_control_off(self) -> None:
        self.setpoint = None
