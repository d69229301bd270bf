"""CAN node ids and the per-node status/error bitfields of NODE_STATUS (0x090), plus ACS300 bits.

Values are the firmware's (`Node.h`, `PrimaryNode.h`, `RudderNode.h`, `RcNode.h`, `HilNode.h`,
`ImuNode.h`, `Acs300.h`).
"""
from __future__ import annotations

import enum


class NodeId(enum.IntEnum):
    """CAN node id; also the NMEA 2000 source address a node sends from."""

    PRIMARY = 1
    RUDDER = 2
    RC = 3
    POWER = 4
    HIL = 5
    IMU = 6
    GYRO = 7  # obsolete
    ATTITUDE = 8  # MPU60xx node; its CAN transmit was never enabled
    BALLAST = 9  # incomplete


class PrimaryStatus(enum.IntFlag):
    AUTOMODE = 0x01
    UNUSED_RTB = 0x02  # was return-to-base, no longer set
    ECAN_TX_ERROR = 0x04
    ECAN_RX_ERROR = 0x08
    GPS_INVALID = 0x10
    RC_DISCONNECTED = 0x20


class PrimaryError(enum.IntFlag):
    STARTUP = 0x0001
    GCS_DISCONNECTED = 0x0002
    GPS_DISCONNECTED = 0x0004
    DST800_DISCONNECTED = 0x0008
    MANUAL_OVERRIDE = 0x0010
    RUDDER_CALIBRATING = 0x0020
    RUDDER_UNCALIBRATED = 0x0040
    ESTOP_OR_ACS300_DISCONNECTED = 0x0080
    IMU_DISCONNECTED = 0x0100
    RUDDER_DISCONNECTED = 0x0200
    RTB_ENGAGED = 0x0400
    RUDDER_ERRORS = 0x0800


# Errors that make the primary return to base while autonomous (firmware RTB_RESET_MASK = 0x0B8E).
RTB_RESET_MASK = (
    PrimaryError.GCS_DISCONNECTED
    | PrimaryError.GPS_DISCONNECTED
    | PrimaryError.DST800_DISCONNECTED
    | PrimaryError.ESTOP_OR_ACS300_DISCONNECTED
    | PrimaryError.IMU_DISCONNECTED
    | PrimaryError.RUDDER_DISCONNECTED
    | PrimaryError.RUDDER_ERRORS
)


class RudderStatus(enum.IntFlag):
    CALIBRATED = 0x1
    CALIBRATING = 0x2
    AT_STARBOARD_LIMIT = 0x4
    AT_PORT_LIMIT = 0x8


class RudderError(enum.IntFlag):
    MOTOR_INOPERABLE = 0x1  # stall check failed
    ESTOP = 0x2  # saw the primary's e-stop error bit


class RcStatus(enum.IntFlag):
    MANUAL_MODE = 0x1  # transmitter connected and switch in manual
    TRANSMITTER_CONNECTED = 0x2


class RcError(enum.IntFlag):
    ESTOP = 0x1
    UNCALIBRATED = 0x2
    ECAN_TX_ERROR = 0x4
    ECAN_RX_ERROR = 0x8


class HilStatus(enum.IntFlag):
    HIL_ACTIVE = 0x1  # simulator UDP seen within 0.2 s
    RUDDER_PRESENT = 0x2
    ACS300_PRESENT = 0x4
    RC_PRESENT = 0x8


class HilError(enum.IntFlag):
    """A real sensor heard on the bus; any of them disables the HIL node's emulation of it."""

    GPS_PRESENT = 0x1
    DST800_PRESENT = 0x2
    IMU_PRESENT = 0x4


class ImuStatus(enum.IntFlag):
    TOKIMEC_ACTIVE = 0x1  # Tokimec frames received within 0.2 s


class Acs300Command(enum.IntFlag):
    """ACS300_VEL_CMD `command` bits."""

    READ_EEPROM = 0x0800
    WRITE_EEPROM = 0x1000
    RUN = 0x2000
    STANDBY = 0x4000
    CLEAR_FAULTS = 0x8000


class Acs300Status(enum.IntFlag):
    """ACS300_HEARTBEAT `status` bits the firmware interprets (the drive is active when STANDBY is clear)."""

    STANDBY = 0x4000
    BOOTING = 0x8000


# ACS300 parameter address "CC" (current command): ACS300_WR_PARAM to it carries the signed throttle.
ACS300_PARAM_CURRENT_COMMAND = 0x0105
