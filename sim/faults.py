"""Faults the plant can inject, each with what it does to the frames on the bus."""
from __future__ import annotations

import enum


class Fault(str, enum.Enum):
    """Inject with `Plant.inject(fault, **params)`, remove with `Plant.clear(fault)`."""

    GPS_OUTAGE = "gps_outage"          # the GPS200 falls silent (all five PGNs stop)
    GPS_NO_FIX = "gps_no_fix"          # the GPS200 keeps sending but reports no fix (fields not available)
    GPS_JUMP_ZERO = "gps_jump_zero"    # every fix reads latitude 0, longitude 0
    GPS_JUMP = "gps_jump"              # every fix is displaced by north_m / east_m (params, default 50 m north)
    IMU_OUTAGE = "imu_outage"          # the Tokimec stops, so the IMU node's 0x102-0x10A stop
    DST800_OUTAGE = "dst800_outage"    # 128259 / 128267 / 130310 stop
    WSO100_OUTAGE = "wso100_outage"    # 130306 / 130311 stop
    POWER_OUTAGE = "power_outage"      # the power node falls silent (127508, 127173, its 0x090)
    RUDDER_NODE_OUTAGE = "rudder_node_outage"  # the rudder node falls silent; the blade holds still
    RUDDER_STALL = "rudder_stall"      # the blade jams; the node's stall check raises MOTOR_INOPERABLE
    PROP_STALL = "prop_stall"          # the propeller jams; the ACS300 latches a fault, speed 0
    ACS300_OUTAGE = "acs300_outage"    # the drive stops its 0x402 heartbeat and ignores commands
    CAN_GARBAGE = "can_garbage"        # malformed frames (short DLC, unknown ids, broken fast packets) at 10 Hz

    @classmethod
    def parse(cls, name: "str | Fault") -> "Fault":
        if isinstance(name, Fault):
            return name
        try:
            return cls(name)
        except ValueError:
            raise ValueError(f"unknown fault {name!r}; choose one of {', '.join(f.value for f in cls)}") from None


FAULT_PARAMETERS: dict[Fault, dict[str, float]] = {Fault.GPS_JUMP: {"north_m": 50.0, "east_m": 0.0}}
