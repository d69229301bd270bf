"""Rudder actuator dynamics of thesis Fig. 3.4 and the rudder node's stepper behaviour.

Order of the blocks as in the thesis and `Plant.mdl`: the order is clamped to the mechanical range,
delayed 0.08 s, rate-limited to 25.78 deg/s and clamped again. The rudder node's bang-bang stepper
control (it only steps while the error exceeds 0.03 rad = 1.72 deg) and its 0.2 deg step size are
options, because the thesis' simulator leaves them out.
"""
from __future__ import annotations

import math
from collections import deque

RUDDER_LIMIT_RAD = math.radians(45.0)
SLEW_RATE_RPS = math.radians(25.78)
TRANSPORT_DELAY_S = 0.08
DEADBAND_RAD = math.radians(1.72)
RESOLUTION_RAD = math.radians(0.2)
IDLE_AFTER_S = 1.0            # the Applied Motion 2035 drops to its idle current after 1 s without steps


class RudderActuator:
    """Stepped with `step(dt)`; `order_rad` is the angle order the node currently follows."""

    def __init__(self, dt: float, *, deadband: bool = False, resolution: bool = False,
                 delay_s: float = TRANSPORT_DELAY_S, slew_rps: float = SLEW_RATE_RPS) -> None:
        self.dt = dt
        self.angle_rad = 0.0
        self.order_rad = 0.0
        self.stalled = False
        self.deadband_rad = DEADBAND_RAD if deadband else 0.0
        self.resolution_rad = RESOLUTION_RAD if resolution else 0.0
        self.max_step_rad = slew_rps * dt
        delay_steps = round(delay_s / dt)
        self._delay_line: deque[float] = deque([0.0] * delay_steps, maxlen=delay_steps) if delay_steps else deque()
        self.seconds_since_step = math.inf

    def set_order(self, angle_rad: float, *, to_limit_switch: bool = False) -> None:
        """`to_limit_switch` drives past the deadband until the blade sits on the mechanical limit."""
        if math.isfinite(angle_rad):
            limit = RUDDER_LIMIT_RAD + (2.0 * self.deadband_rad + self.max_step_rad if to_limit_switch else 0.0)
            self.order_rad = max(-limit, min(limit, angle_rad))

    @property
    def delayed_order_rad(self) -> float:
        return self._delay_line[0] if self._delay_line else self.order_rad

    def step(self) -> float:
        line = self._delay_line
        if line:
            target = line[0]
            line.append(self.order_rad)
        else:
            target = self.order_rad
        error = target - self.angle_rad
        moved = False
        if not self.stalled and abs(error) > self.deadband_rad and error != 0.0:
            move = error if abs(error) <= self.max_step_rad else math.copysign(self.max_step_rad, error)
            self.angle_rad = max(-RUDDER_LIMIT_RAD, min(RUDDER_LIMIT_RAD, self.angle_rad + move))
            moved = True
        self.seconds_since_step = 0.0 if moved else self.seconds_since_step + self.dt
        return self.angle_rad

    @property
    def effective_angle_rad(self) -> float:
        """The angle the blade really has: a whole number of stepper steps when resolution is on."""
        if self.resolution_rad:
            return round(self.angle_rad / self.resolution_rad) * self.resolution_rad
        return self.angle_rad

    @property
    def at_port_limit(self) -> bool:
        return self.angle_rad >= RUDDER_LIMIT_RAD - 1e-9

    @property
    def at_starboard_limit(self) -> bool:
        return self.angle_rad <= -RUDDER_LIMIT_RAD + 1e-9

    @property
    def driving(self) -> bool:
        return self.seconds_since_step < IDLE_AFTER_S
