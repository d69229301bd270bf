"""A shell run driven the way QGC drives a boat replays bit for bit through the same core and services.

The real `AutopilotShell` steps at irregular, real-time-like times; a scripted ground station (pymavlink
packets, parsed as the link parses them) sends heartbeats, arms, drives with MANUAL_CONTROL, changes a
parameter, uploads a mission with its home item, switches modes with DO_SET_MODE and SET_MODE and
starts the mission; the plant answers over a python-can virtual bus. Everything the datalogger writes
is then replayed, and every rudder and throttle command must come out identical.
"""
from __future__ import annotations

import random
import uuid

import can
import numpy as np
import pytest

import mavlink_dialect
from autopilot.api import Mode
from autopilot.core import AutopilotCore
from autopilot.shell.datalogger import Datalogger
from autopilot.mavlink import MavlinkServices
from autopilot.params import ParameterStore
from autopilot.shell.persistence import restore_mission
from autopilot.shell.recording import RestoredMission, ServicesSetup, ShellRecorder, recorded_bus, recorded_link
from autopilot.shell.service import AutopilotShell
from evaluation.replay import replay
from evaluation.runner import EvaluationSpec, make_plant, mission_items, resolve_mission
from gcs_bridge.link import Received

mavlink = mavlink_dialect.mavlink()
ROVER_HOLD, ROVER_AUTO, ROVER_MANUAL = 4, 10, 0
CUSTOM_MODE_ENABLED = 1


class ScriptedLink:
    """The shell's MAVLink port: what the ground station sent since the last step; sent messages packed."""

    def __init__(self) -> None:
        self.inbox: list[Received] = []
        self.sent: list = []
        self._vehicle = mavlink.MAVLink(None, srcSystem=1, srcComponent=1)

    def drain(self) -> list[Received]:
        received, self.inbox = self.inbox, []
        return received

    def send(self, msg, peer=None) -> bytes:
        self.sent.append(msg)
        return msg.pack(self._vehicle)


class GroundStation:
    def __init__(self, link: ScriptedLink) -> None:
        self.link = link
        self.mav = mavlink.MAVLink(None, srcSystem=255, srcComponent=190)
        self.parser = mavlink.MAVLink(None)

    def send(self, msg) -> None:
        (parsed,) = self.parser.parse_buffer(msg.pack(self.mav))
        self.link.inbox.append(Received(parsed, ("udp", ("127.0.0.1", 14550))))

    def command(self, command: int, *params: float) -> None:
        params = (*params, 0, 0, 0, 0, 0, 0, 0)[:7]
        self.send(self.mav.command_long_encode(1, 1, command, 0, *params))

    def upload(self, home: tuple[float, float], items) -> None:
        """The mission as QGC uploads it to ArduPilot: item 0 is home."""
        self.send(self.mav.mission_count_encode(1, 1, len(items) + 1, 0))
        self.send(self.mav.mission_item_int_encode(1, 1, 0, 0, 16, 0, 1, 0, 0, 0, 0,
                                                   round(home[0] * 1e7), round(home[1] * 1e7), 0, 0))
        for item in items:
            self.send(self.mav.mission_item_int_encode(
                1, 1, item.seq + 1, 3, item.command, 0, 1, item.param1, item.param2, item.param3, item.param4,
                round(item.x * 1e7), round(item.y * 1e7), item.z, 0))


def _fly_and_record(directory) -> Datalogger:
    _name, mission, start = resolve_mission("trapezoid")
    items = mission_items(mission)
    plant = make_plant(EvaluationSpec(), start)
    params = ParameterStore()
    assert params.set("L2_TSTAR", 9.5, Mode.MANUAL).accepted  # as if loaded from the parameter file
    core = AutopilotCore(params)
    stored = tuple(items[:2])                                       # as if restored from mission storage
    restore_mission(core, 0.0, stored, -1)
    services = MavlinkServices(core)
    logger = Datalogger(directory, epoch_s=1_700_000_000.0, fsync=False)
    recorder = ShellRecorder(logger, core, ServicesSetup(), RestoredMission(stored, -1))
    channel = f"replay-{uuid.uuid4().hex}"
    plant_bus = can.Bus(interface="virtual", channel=channel)
    shell_bus = can.Bus(interface="virtual", channel=channel)
    link = ScriptedLink()
    gcs = GroundStation(link)
    shell = AutopilotShell(core, services, recorded_bus(shell_bus, recorder), recorded_link(link, recorder),
                           after_step=recorder.after_step)
    jitter = random.Random(7)
    to_plant: list[can.Message] = []
    events = {1.0: lambda: gcs.command(300, 0),                     # MISSION_START while disarmed: refused
              2.0: lambda: gcs.command(400, 1),                                        # arm
              14.0: lambda: gcs.send(gcs.mav.param_set_encode(1, 1, b"L2_TSTAR", 10.0, 9)),
              15.0: lambda: gcs.upload((start.lat, start.lon), items),
              16.0: lambda: gcs.command(176, CUSTOM_MODE_ENABLED, ROVER_HOLD),            # DO_SET_MODE hold
              17.0: lambda: gcs.command(176, CUSTOM_MODE_ENABLED, ROVER_AUTO),            # DO_SET_MODE auto
              17.5: lambda: gcs.command(300, 0),                                         # MISSION_START
              40.0: lambda: gcs.send(gcs.mav.set_mode_encode(1, CUSTOM_MODE_ENABLED, ROVER_MANUAL))}
    try:
        for k in range(4500):
            t = k * 0.01 + jitter.uniform(0.0, 0.004)  # a real-time loop wakes a little late
            second = round(t, 2)
            if k % 100 == 0:
                gcs.send(gcs.mav.heartbeat_encode(6, 8, 0, 0, 4))
            if (3.0 <= t < 13.0 or t >= 40.0) and k % 4 == 0:  # QGC's joystick at 25 Hz
                gcs.send(gcs.mav.manual_control_encode(1, 0, 0, 800, 400 if t < 8.0 else -600, 0))
            for when in [w for w in events if w <= second]:
                events.pop(when)()
            for frame in plant.step(t, to_plant):
                plant_bus.send(frame)
            shell.step(t)
            to_plant = []
            while (frame := plant_bus.recv(timeout=0.0)) is not None:
                to_plant.append(frame)
    finally:
        logger.close()
        plant_bus.shutdown()
        shell_bus.shutdown()
    return logger


@pytest.fixture(scope="module")
def recorded_log(tmp_path_factory):
    return _fly_and_record(tmp_path_factory.mktemp("logs")).path


def test_a_shell_run_with_mode_changes_joystick_and_mission_replays_bit_for_bit(recorded_log):
    result = replay(recorded_log)
    summary = result.summary()
    assert summary["ticks"] == 4500
    assert summary["rudder_identical_fraction"] == 1.0, summary
    assert summary["throttle_identical_fraction"] == 1.0, summary
    assert result.refusals == []  # the start refused while disarmed was refused in the recorded run too
    # not vacuous: the boat was driven by hand both ways, then steered itself in Auto
    assert (result.recorded_rudder > 0.1).any() and (result.recorded_rudder < -0.1).any()
    assert np.nanmax(result.recorded_throttle) > 0.5


def test_a_changed_parameter_changes_the_replayed_auto_leg_only(recorded_log):
    result = replay(recorded_log, {"L2_TSTAR": 6.0})
    manual = result.t < 14.0
    assert np.array_equal(result.replayed_rudder[manual], result.recorded_rudder[manual])
    assert result.summary()["rudder_identical_fraction"] < 0.95
