"""ACS300 drive on the bus: takes 0x300 VEL_CMD and 0x301 WR_PARAM (0x0105 = current command) and
sends the 0x402 HEARTBEAT at 10 Hz (the HIL node's rate) with the propeller speed in data A."""
from __future__ import annotations

from canbus.nodes import ACS300_PARAM_CURRENT_COMMAND, Acs300Command, Acs300Status
from sim.frames import CustomFrame
from sim.propulsion import Acs300Drive
from sim.schedule import RateSchedule, busy_pattern

# The drive's fault flag in the heartbeat status word. canbus names only BOOTING and STANDBY (the bits
# the firmware reads); the plant marks its latched stall fault in the low bit.
ACS300_FAULT = 0x0001
HEARTBEAT_HZ = 10


class Acs300Node:
    key = "acs300"

    def __init__(self, plant, drive: Acs300Drive) -> None:
        self.plant = plant
        self.drive = drive
        self.powered = True
        self.schedule = RateSchedule(HEARTBEAT_HZ, phase_ticks=10)
        self.busy = busy_pattern(self.schedule)
        self.heartbeat = CustomFrame("ACS300_HEARTBEAT", data_a=0, data_b=0, voltage=0, status=0)

    def on_velocity_command(self, command_bits: int) -> None:
        if self.powered:
            bits = Acs300Command(command_bits & 0xF800)
            self.drive.command(run=Acs300Command.RUN in bits, standby=Acs300Command.STANDBY in bits,
                               clear_faults=Acs300Command.CLEAR_FAULTS in bits)

    def on_write_parameter(self, address: int, value: int) -> None:
        if self.powered and address == ACS300_PARAM_CURRENT_COMMAND:
            self.drive.set_current_command(value)

    def status_word(self) -> int:
        d = self.drive
        return ((Acs300Status.BOOTING if d.booting else 0)
                | (Acs300Status.STANDBY if not d.running else 0)
                | (ACS300_FAULT if d.faulted else 0))

    def emit(self, tick: int, t: float, out: list) -> None:
        if not (self.powered and self.schedule.due(tick)):
            return
        out.append(self.heartbeat.build(
            t, data_a=round(self.drive.prop_rpm), data_b=abs(self.drive.current_command),
            voltage=round(self.plant.power.actuator_voltage_v * 10.0), status=int(self.status_word())))
