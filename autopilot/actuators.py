"""Actuator orders on CAN: 127245 rudder order, ACS300 0x300 + 0x301 throttle, 0x081 rudder calibration.

Policy: an order is sent when its value changes (the rudder by RUDDER_RESEND_RAD, or to exactly
centre; the throttle by one count), when `force` is given (mode change, the RC
node letting go) and otherwise refreshed once per REFRESH_S so a node that restarted learns it again.
`None` means "not commanding this actuator" and sends nothing (Fault after centring, RC override).
Leaving Fault sends the ACS300 CLEAR_FAULTS once, before the next throttle order.
"""
from __future__ import annotations

import math

import can

from canbus.custom import encode_custom
from canbus.n2k import encode_pgn
from canbus.nodes import ACS300_PARAM_CURRENT_COMMAND, Acs300Command, NodeId

PGN_RUDDER = 127245
THROTTLE_FULL_SCALE = 1000   # ACS300 current command at full throttle (firmware's autonomous value)
RUDDER_ORDER_RESOLUTION = 1e-4  # rad per count of 127245's angle order
REFRESH_S = 1.0
# A new rudder order goes out when it differs from the last one sent by at least this: finer than the
# stepper's 0.2 deg resolution, so nothing is lost, and the order is not re-sent for every 1e-4 rad.
RUDDER_RESEND_RAD = 0.002
UNSENT = -(1 << 31)


def rudder_order_frames(angle_rad: float) -> list[can.Message]:
    """127245 from the primary: instance 0xFF as the firmware sends, order = angle (+ = port), no position."""
    return encode_pgn(PGN_RUDDER, {"instance": None, "directionOrder": 0, "angleOrder": angle_rad, "position": None},
                      source=NodeId.PRIMARY)


def throttle_frames(raw: int) -> list[can.Message]:
    """ACS300 velocity command (RUN or STANDBY) then the current command carrying the throttle."""
    command = Acs300Command.RUN if raw != 0 else Acs300Command.STANDBY
    return [encode_custom("ACS300_VEL_CMD", torque_feed_forward=0, velocity_command=0, command=int(command)),
            encode_custom("ACS300_WR_PARAM", address=ACS300_PARAM_CURRENT_COMMAND, value=raw)]


def drive_clear_faults_frame() -> can.Message:
    """ACS300 velocity command with CLEAR_FAULTS in STANDBY: unlatches a drive fault (e.g. a stall)."""
    return encode_custom("ACS300_VEL_CMD", torque_feed_forward=0, velocity_command=0,
                         command=int(Acs300Command.CLEAR_FAULTS | Acs300Command.STANDBY))


def rudder_calibration_frame() -> can.Message:
    """0x081 = 0x05 (calibrate + enable), what every firmware sender writes."""
    return encode_custom("RUDDER_SET_STATE", calibrate=1, reset=0, enable=1)


def throttle_raw(throttle: float) -> int:
    clamped = -1.0 if throttle < -1.0 else 1.0 if throttle > 1.0 else throttle
    return int(round(clamped * THROTTLE_FULL_SCALE))


class ActuatorOutput:
    """Remembers what was last sent and decides what to send now."""

    def __init__(self) -> None:
        self.rudder_counts = UNSENT
        self.throttle_counts = UNSENT
        self.rudder_sent_t = -math.inf
        self.throttle_sent_t = -math.inf
        self.clear_drive_faults = False

    def request_drive_fault_clear(self) -> None:
        """Send CLEAR_FAULTS before the next throttle order (the operator left Fault through Manual)."""
        self.clear_drive_faults = True

    def forget(self) -> None:
        """Make the next order go out whatever it is (after someone else drove the actuators)."""
        self.rudder_counts = self.throttle_counts = UNSENT

    def frames(self, t: float, rudder_rad: float | None, throttle: float | None, out: list[can.Message]) -> None:
        if rudder_rad is not None:
            counts = int(round(rudder_rad / RUDDER_ORDER_RESOLUTION))
            if abs(counts - self.rudder_counts) * RUDDER_ORDER_RESOLUTION >= RUDDER_RESEND_RAD or (
                    counts != self.rudder_counts and counts == 0) or t - self.rudder_sent_t >= REFRESH_S:
                out.extend(rudder_order_frames(counts * RUDDER_ORDER_RESOLUTION))
                self.rudder_counts, self.rudder_sent_t = counts, t
        if throttle is not None:
            if self.clear_drive_faults:
                out.append(drive_clear_faults_frame())
                self.clear_drive_faults = False
                self.throttle_counts = UNSENT
            raw = throttle_raw(throttle)
            if raw != self.throttle_counts or t - self.throttle_sent_t >= REFRESH_S:
                out.extend(throttle_frames(raw))
                self.throttle_counts, self.throttle_sent_t = raw, t
