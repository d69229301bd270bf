"""MANUAL_CONTROL (QGC joystick, 25 Hz) -> rudder and throttle, as the firmware shaped them (facts §4.6).

- Rudder from `r` (yaw stick). MAVLink r > 0 means yaw right, i.e. turn to starboard; the SeaSlug's
  positive rudder angle is port and turns the boat to port (plant yaw rate = U tan(-delta) / L), so
  r > 0 becomes a negative (starboard) rudder command. Each 10 ms tick: angle = r x 45 deg / 1000,
  clamped; averaged with the previous average; then the firmware's 9-bin hysteresis (one bin per
  tick, sign kept) picks one of 0, 6, 12, 18, 23, 28, 33, 39, 45 degrees.
- Throttle from `z`: deadband |z| < 40 -> 0, then 7/10 of full drive at full stick (the firmware's
  x 7/10 scaling). The firmware latched z only while a gamepad trigger was held; QGC's virtual
  joystick has no such button, so z is taken directly.
- No MANUAL_CONTROL for MAN_TIMEOUT seconds (1 s default) -> neutral once, filters reset.
- Button 8 (0x0100) rising edge -> rudder calibration (the core decides whether it is allowed).
- An axis at INT16_MAX is "not used" (spec). Other values outside +-1000 are refused: the whole
  message is ignored, counted in `rejected`, and one STATUSTEXT says so until a valid message arrives.
Input is forwarded to the core only in Manual mode.
"""
from __future__ import annotations

import math
from typing import Any, Hashable

from autopilot.api import Mode

from .context import SEVERITY_WARNING, Outgoing, ServiceContext

AXIS_FULL = 1000
AXIS_UNUSED = 32767
RUDDER_FULL_RAD = math.radians(45.0)          # 0.7854 rad: full stick and full rudder
BIN_EDGES_DEG = (0, 6, 11, 16, 21, 26, 31, 36, 40)
BIN_OUTPUTS_DEG = (0, 6, 12, 18, 23, 28, 33, 39, 45)
BIN_UP_MARGIN_RAD = 0.0349                    # 2 deg above an edge to move up one bin
BIN_DOWN_MARGIN_RAD = 0.0436                  # 2.5 deg below an edge to move down one bin
THROTTLE_DEADBAND = 40
THROTTLE_SCALE = 0.7
CALIBRATION_BUTTON = 0x0100
DEFAULT_TIMEOUT_S = 1.0


class RudderShaper:
    """The firmware's averaging and 9-bin hysteresis, stepped once per control tick."""

    def __init__(self) -> None:
        self.average = 0.0
        self.bin = 0

    def reset(self) -> None:
        self.average = 0.0
        self.bin = 0

    def step(self, angle_rad: float) -> float:
        angle = max(-RUDDER_FULL_RAD, min(RUDDER_FULL_RAD, angle_rad))
        self.average = (angle + self.average) / 2.0
        magnitude = abs(self.average)
        if self.bin + 1 < len(BIN_EDGES_DEG) and magnitude > math.radians(BIN_EDGES_DEG[self.bin + 1]) + BIN_UP_MARGIN_RAD:
            self.bin += 1
        elif self.bin > 0 and magnitude < math.radians(BIN_EDGES_DEG[self.bin]) - BIN_DOWN_MARGIN_RAD:
            self.bin -= 1
        return math.copysign(math.radians(BIN_OUTPUTS_DEG[self.bin]), self.average)


def throttle_from_z(z: int) -> float:
    if abs(z) < THROTTLE_DEADBAND:
        return 0.0
    return max(-1.0, min(1.0, z / AXIS_FULL)) * THROTTLE_SCALE


class ManualControlService:
    def __init__(self, ctx: ServiceContext) -> None:
        self.ctx = ctx
        self.shaper = RudderShaper()
        self.rejected = 0
        self._refusal_announced = False
        self._core_refusal_announced = False
        self._r = 0
        self._throttle = 0.0
        self._last_input: float | None = None
        self._buttons = 0

    def _timeout(self) -> float:
        params = self.ctx.core.params
        return params.get("MAN_TIMEOUT") if params.index("MAN_TIMEOUT") is not None else DEFAULT_TIMEOUT_S

    def handle(self, t: float, msg: Any, peer: Hashable) -> list[Outgoing]:
        if not self.ctx.addressed_to_us(msg.target):
            return []
        bad = [name for name in ("r", "z") if getattr(msg, name) != AXIS_UNUSED and abs(getattr(msg, name)) > AXIS_FULL]
        if bad:
            self.rejected += 1
            if self._refusal_announced:
                return []
            self._refusal_announced = True
            values = ", ".join(f"{name}={getattr(msg, name)}" for name in bad)
            return self.ctx.statustext(f"Joystick input ignored: {values} outside +-1000", SEVERITY_WARNING, peer)
        self._refusal_announced = False
        if msg.r != AXIS_UNUSED:
            self._r = msg.r
        if msg.z != AXIS_UNUSED:
            self._throttle = throttle_from_z(msg.z)
        self._last_input = t
        out: list[Outgoing] = []
        pressed = msg.buttons & ~self._buttons
        self._buttons = msg.buttons
        if pressed & CALIBRATION_BUTTON:
            result = self.ctx.core.start_rudder_calibration(t)
            if not result.accepted:
                out += self.ctx.refusal_text(t, "Rudder calibration refused", result.reason, peer)
        return out

    def tick(self, t: float, mode: Mode) -> list[Outgoing]:
        if self._last_input is None:
            return []
        if t - self._last_input > self._timeout():
            self._last_input = None
            self._r, self._throttle, self._buttons = 0, 0.0, 0
            self.shaper.reset()
            if mode is Mode.MANUAL:
                self.ctx.core.set_manual_input(t, 0.0, 0.0)
            return []
        # r > 0 = starboard; SeaSlug rudder > 0 = port.
        rudder_rad = self.shaper.step(-self._r / AXIS_FULL * RUDDER_FULL_RAD)
        if mode is not Mode.MANUAL:
            return []
        result = self.ctx.core.set_manual_input(t, rudder_rad / RUDDER_FULL_RAD, self._throttle)
        if result.accepted:
            self._core_refusal_announced = False
        elif not self._core_refusal_announced:
            self._core_refusal_announced = True
            return self.ctx.refusal_text(t, "Joystick input refused", result.reason)
        return []
