"""The shell moves frames and messages between the bus, the link and the cores, step by step."""
from types import SimpleNamespace

import can

import mavlink_dialect
from autopilot.core import AutopilotCore
from autopilot.mavlink import MavlinkServices
from autopilot.shell.service import AutopilotShell
from sim.config import PlantConfig
from sim.plant import Plant

mavlink = mavlink_dialect.mavlink()


class RecordingLink:
    """Stands in for gcs_bridge's MavlinkLink: a queue of received messages, a list of sent ones."""

    def __init__(self):
        self.inbox = []
        self.sent = []

    def drain(self):
        items, self.inbox = self.inbox, []
        return items

    def send(self, msg, peer=None):
        self.sent.append((msg, peer))


def test_shell_routes_bus_frames_to_core_and_answers_the_commanding_gcs():
    autopilot_bus = can.Bus(interface="virtual", channel="shell-test", receive_own_messages=False)
    plant_bus = can.Bus(interface="virtual", channel="shell-test", receive_own_messages=False)
    try:
        core = AutopilotCore()
        link = RecordingLink()
        shell = AutopilotShell(core, MavlinkServices(core), autopilot_bus, link)
        plant = Plant(PlantConfig(rudder_calibrated=True), seed=3)
        gcs = mavlink.MAVLink(None, srcSystem=255, srcComponent=190)
        peer = ("127.0.0.1", 14550)
        actuator_frames = []
        for k in range(300):
            t = k * 0.01
            for frame in plant.step(t, actuator_frames):
                plant_bus.send(frame)
            if k == 150:
                arm = gcs.command_long_encode(1, 1, mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 0, 1, 0, 0, 0, 0, 0, 0)
                link.inbox.append(SimpleNamespace(message=arm, peer=peer))
            shell.step(t)
            actuator_frames = []
            while (frame := plant_bus.recv(timeout=0.0)) is not None:
                actuator_frames.append(frame)
        assert shell.counters.received > 100          # IMU alone sends 25 Hz x several frames
        assert core.snapshot().health["imu"].active
        acks = [(m, to) for m, to in link.sent if m.get_type() == "COMMAND_ACK"]
        assert [(m.command, m.result, to) for m, to in acks] == [
            (mavlink.MAV_CMD_COMPONENT_ARM_DISARM, mavlink.MAV_RESULT_ACCEPTED, peer)]
        assert core.snapshot().actuators_enabled
        heartbeats = [m for m, to in link.sent if m.get_type() == "HEARTBEAT" and to is None]
        assert len(heartbeats) >= 3                     # 1 Hz over 3 s, plus one on the mode/arm change
    finally:
        autopilot_bus.shutdown()
        plant_bus.shutdown()
