"""The plant's own 0x090 as the HIL node (5): which real actuators and sensors it hears on the bus."""
from __future__ import annotations

from canbus.nodes import HilError, HilStatus, NodeId
from sim.nodes import NODE_STATUS_HZ, NodeStatusFrame
from sim.schedule import RateSchedule, busy_pattern

_STATUS_BITS = {"rudder": HilStatus.RUDDER_PRESENT, "acs300": HilStatus.ACS300_PRESENT, "rc": HilStatus.RC_PRESENT}
_ERROR_BITS = {"gps200": HilError.GPS_PRESENT, "dst800": HilError.DST800_PRESENT, "imu": HilError.IMU_PRESENT}


class HilNode:
    key = "hil"

    def __init__(self, plant) -> None:
        self.plant = plant
        self.schedule = RateSchedule(NODE_STATUS_HZ, phase_ticks=23)
        self.status_frame = NodeStatusFrame(NodeId.HIL)
        self.busy = busy_pattern(self.schedule)

    def emit(self, tick: int, t: float, out: list) -> None:
        if not self.schedule.due(tick):
            return
        present = self.plant.presence.present
        status = HilStatus.HIL_ACTIVE
        for key, bit in _STATUS_BITS.items():
            if present(key, t):
                status |= bit
        errors = 0
        for key, bit in _ERROR_BITS.items():
            if present(key, t):
                errors |= bit
        out.append(self.status_frame.build(t, int(status), int(errors), self.plant.power.electronics_voltage_v))
