"""The datalogger wired into the real-time AutopilotShell records ticks, CAN frames, MAVLink and parameters."""
import asyncio
import time
import uuid

import can

import mavlink_dialect
from autopilot.mavlink import MavlinkServices
from autopilot.params import ParameterStore
from autopilot.shell.service import AutopilotShell
from autopilot.shell.datalogger import Datalogger
from evaluation.runner import EvaluationSpec, make_core, make_plant, resolve_mission
from autopilot.shell.recording import ShellRecorder, recorded_bus, recorded_link
from gcs_bridge.link import MavlinkLink


async def run_shell_for(seconds: float, directory) -> tuple[Datalogger, int]:
    _name, _mission, start = resolve_mission("trapezoid")
    plant, core = make_plant(EvaluationSpec(), start), make_core()
    channel = f"test-{uuid.uuid4().hex}"
    plant_bus = can.Bus(interface="virtual", channel=channel)
    shell_bus = can.Bus(interface="virtual", channel=channel)
    link = MavlinkLink(["udpin:127.0.0.1:0"])
    logger = Datalogger(directory, epoch_s=time.time(), fsync=True)
    recorder = ShellRecorder(logger, core)
    shell = AutopilotShell(core, MavlinkServices(core), recorded_bus(shell_bus, recorder),
                           recorded_link(link, recorder), after_step=recorder.after_step)
    stop = asyncio.Event()
    sent = 0

    async def plant_loop():
        nonlocal sent
        tick = 0
        while not stop.is_set():
            received = []
            while (frame := plant_bus.recv(timeout=0.0)) is not None:
                received.append(frame)
            for frame in plant.step(tick * 0.01, received):
                plant_bus.send(frame)
                sent += 1
            tick += 1
            await asyncio.sleep(0.01)

    await link.open()
    try:
        plant_task = asyncio.create_task(plant_loop())
        shell_task = asyncio.create_task(shell.run(stop))
        await asyncio.sleep(seconds)
        stop.set()
        await shell_task
        await plant_task
    finally:
        await link.close()
        logger.close()
        plant_bus.shutdown()
        shell_bus.shutdown()
    return logger, sent


def count_records(path) -> dict[str, int]:
    conn = mavlink_dialect.mavutil().mavlink_connection(str(path), dialect=mavlink_dialect.DIALECT_NAME)
    counts: dict[str, int] = {}
    while (msg := conn.recv_match()) is not None:
        counts[msg.get_type()] = counts.get(msg.get_type(), 0) + 1
    conn.close()
    return counts


def test_the_shell_log_holds_every_tick_frame_message_and_parameter(tmp_path):
    logger, frames_sent = asyncio.run(run_shell_for(1.5, tmp_path))
    assert logger.status().error is None
    counts = count_records(logger.path)
    assert counts["CONTROLLER_DATA"] >= 100             # one per step of the 100 Hz loop
    assert 0 < counts["CAN_FRAME"] <= frames_sent       # what reached the core over the bus
    assert counts["PARAM_VALUE"] == len(ParameterStore().specs())  # the whole table at start, no change after
    assert counts["CONTROL_STEP"] == counts["CONTROLLER_DATA"] and counts["LOG_SETUP"] == 1
    assert counts["HEARTBEAT"] >= 1                     # the services' own traffic, sent over the link


def test_a_real_time_log_replays_at_its_recorded_times(tmp_path):
    import numpy as np

    from evaluation.replay import replay

    logger, _frames_sent = asyncio.run(run_shell_for(1.0, tmp_path))
    result = replay(logger.path)
    assert result.t.size == count_records(logger.path)["CONTROLLER_DATA"]  # every recorded tick replayed
    assert np.all(np.diff(result.t) > 0)
    off_grid = np.abs(result.t / 0.01 - np.round(result.t / 0.01)) > 1e-3
    assert off_grid.any()  # shell ticks are not on the 10 ms grid; replay keeps their own times
    assert result.refusals == []
    summary = result.summary()
    assert summary["rudder_identical_fraction"] == 1.0 and summary["throttle_identical_fraction"] == 1.0

