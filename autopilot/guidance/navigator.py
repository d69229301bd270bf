"""The guidance stage (thesis §4.4): a leg and the estimate in, a typed `GuidanceState` out.

`Navigator.steer` runs L2+ on the leg (aim point, crosstrack, lateral acceleration, with the turn
capture of turns.py while the boat turns onto a new leg); `rudder` turns the lateral acceleration into
the rudder demand (eq. 4.21). What is reported between legs follows the firmware: a step without a
position fix keeps the last aim point and orders no turn; leaving the autopilot modes clears it all.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

from autopilot.estimation.estimator import Estimate
from autopilot.guidance.l2plus import aim_point, lateral_acceleration
from autopilot.guidance.rudder import rudder_command
from autopilot.guidance.turns import capture_acceleration

Leg = tuple[float, float, float, float]   # from north, east, to north, east (local metres)
DEGENERATE_LEG_M = 1e-6


@dataclass(frozen=True, slots=True)
class GuidanceSettings:
    t_star: float            # L2_TSTAR
    m_star: float            # L2_MSTAR
    tan_intercept: float     # tan(L2_INTERCEPT)
    wheelbase: float         # WHEELBASE
    k_yaw_rate: float        # YAW_RATE_K
    max_rudder: float        # RUDDER_MAX, rad


@dataclass(frozen=True, slots=True)
class GuidanceState:
    """What guidance last worked out; NaN where it has not (or no longer) navigated."""

    leg: Leg | None                      # the leg being followed
    aim_ne: tuple[float, float]          # L2+ aim point
    crosstrack: float                    # m, positive left of the leg
    lateral_accel: float                 # commanded, m/s^2
    distance: float                      # to the leg's end, m
    bearing: float                       # to the leg's end, rad
    steering: bool = False               # worked out this step; False: no fix or no leg, rudder centred


IDLE = GuidanceState(None, (math.nan, math.nan), math.nan, 0.0, math.nan, math.nan)


class Navigator:
    """L2+ path following; owns the guidance state and the aim-behind memory of eq. 4.20."""

    def __init__(self) -> None:
        self.state = IDLE
        self._aim_behind = False
        self._settings: GuidanceSettings | None = None

    def configure(self, settings: GuidanceSettings) -> None:
        self._settings = settings

    def steer(self, est: Estimate, leg: Leg, capture: bool = False) -> GuidanceState:
        """Follow `leg`; `capture`: the boat is turning onto it."""
        g = self._settings
        if not est.position_fix:
            self.state = replace(self.state, leg=leg, lateral_accel=0.0, steering=False)
            return self.state
        wp0_n, wp0_e, wp1_n, wp1_e = leg
        if math.hypot(wp1_n - wp0_n, wp1_e - wp0_e) < DEGENERATE_LEG_M:
            wp0_n, wp0_e = est.north, est.east  # degenerate leg: head straight for the target
            if math.hypot(wp1_n - wp0_n, wp1_e - wp0_e) < DEGENERATE_LEG_M:
                self.state = replace(self.state, leg=leg, steering=False)
                return self.state
        aim = aim_point(est.north, est.east, wp0_n, wp0_e, wp1_n, wp1_e,
                        est.ground_speed, g.t_star, g.m_star, g.tan_intercept)
        a_cmd, self._aim_behind = lateral_acceleration(est.north, est.east, est.v_north, est.v_east,
                                                       aim.north, aim.east, self._aim_behind)
        if capture and not self._aim_behind:
            length = math.hypot(wp1_n - wp0_n, wp1_e - wp0_e)
            a_capture = capture_acceleration(aim.crosstrack, est.v_north, est.v_east,
                                             (wp1_n - wp0_n) / length, (wp1_e - wp0_e) / length)
            if abs(a_capture) > abs(a_cmd):
                a_cmd = a_capture
        self.state = GuidanceState(leg, (aim.north, aim.east), aim.crosstrack, a_cmd,
                                   math.hypot(wp1_n - est.north, wp1_e - est.east),
                                   math.atan2(wp1_e - est.east, wp1_n - est.north), True)
        return self.state

    def rudder(self, est: Estimate, water_speed: float) -> float:
        """Rudder demand (rad, + = port) for the commanded lateral acceleration (eq. 4.21); centred
        when this step did not steer."""
        g = self._settings
        if not self.state.steering:
            return 0.0
        return rudder_command(self.state.lateral_accel, est.yaw_rate, est.ground_speed,
                              est.ground_speed if math.isnan(water_speed) else water_speed,
                              g.wheelbase, g.k_yaw_rate, g.max_rudder)

    def arrived(self) -> None:
        """At a station: no aim point, no crosstrack, no turn ordered."""
        self.state = replace(self.state, aim_ne=(math.nan, math.nan), crosstrack=0.0, lateral_accel=0.0,
                             steering=False)

    def keeping_station(self, est: Estimate, point: tuple[float, float]) -> None:
        """Keeping station (Loiter): no leg, only the distance and bearing to the point."""
        self.state = GuidanceState(None, (math.nan, math.nan), math.nan, 0.0,
                                   math.hypot(point[0] - est.north, point[1] - est.east),
                                   math.atan2(point[1] - est.east, point[0] - est.north))

    def stop(self) -> None:
        """Out of the autopilot modes: nothing navigated."""
        self.state = IDLE
