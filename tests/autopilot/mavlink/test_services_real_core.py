"""The services against the real `autopilot.core.AutopilotCore` (stepped with no CAN frames: no GPS)."""
from __future__ import annotations

import math
import random

import pytest

from autopilot.core import AutopilotCore
from autopilot.mavlink import MavlinkServices
from services_gcs_clients import download, fetch_all_params, upload, waypoint
from services_harness import GroundStation, Harness, mavlink


def make(*stations):
    core = AutopilotCore()
    h = Harness(MavlinkServices(core, profile="rover"), *stations, step_core=True)
    h.run(0.1)
    return core, h


def test_parameters_of_the_real_table_download_completely():
    core, h = make()
    params = fetch_all_params(h)
    assert len(params) == len(h.services.parameters.names)
    for spec in core.params.specs():
        assert params[spec.name][0] == pytest.approx(spec.default, rel=1e-6)


def test_mavsdk_style_mission_with_speed_items_round_trips_with_loss():
    gs = GroundStation("mavsdk", sysid=245, compid=190, rng=random.Random(99), drop_up=0.1, drop_down=0.1)
    core, h = make(gs)
    items = [waypoint(gs, 0, 36.9600, -122.0000, frame=0)]       # home slot
    seq = 1
    for i in range(20):
        items.append(waypoint(gs, seq, 36.9600 + i * 5e-4, -122.0000, frame=3))
        items.append(gs.mav.mission_item_int_encode(1, 1, seq + 1, mavlink.MAV_FRAME_MISSION, 178, 0, 1, 0, 1.5,
                                                    -1, 0, 0, 0, math.nan, 0))
        seq += 2
    result, _ = upload(h, items)
    assert result == mavlink.MAV_MISSION_ACCEPTED
    assert len(core.mission.items()) == 40
    got, _ = download(h)
    assert got is not None and len(got) == 41
    assert [(m.command, m.frame) for m in got[1:3]] == [(16, 3), (178, mavlink.MAV_FRAME_MISSION)]
    assert got[3].x == round((36.9600 + 5e-4) * 1e7)


def test_refused_upload_keeps_the_real_mission_and_names_the_item():
    core, h = make()
    good = [waypoint(h.gcs, 0, 36.96, -122.0, frame=0), waypoint(h.gcs, 1, 36.96, -122.0),
            waypoint(h.gcs, 2, 36.961, -122.0)]
    assert upload(h, good)[0] == mavlink.MAV_MISSION_ACCEPTED
    before = core.mission.items()
    bad = good[:2] + [waypoint(h.gcs, 2, 36.96, 190.0)]
    h.gcs.take()
    h.send(h.gcs.mav.mission_count_encode(1, 1, 3, 0))
    for item in bad:
        h.send(item)
    assert h.gcs.received("MISSION_ACK")[-1].type == mavlink.MAV_MISSION_INVALID_PARAM6_Y
    assert core.mission.items() == before
    assert "MAVLink item 2" in h.gcs.texts()[-1]


def test_auto_without_a_fix_is_temporarily_rejected_with_one_statustext():
    core, h = make()
    h.gcs.take()
    h.send(h.gcs.mav.command_long_encode(1, 1, mavlink.MAV_CMD_DO_SET_MODE, 0,
                                         mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, 10, 0, 0, 0, 0, 0))
    h.run(0.05)
    ack = h.gcs.received("COMMAND_ACK")[0]
    assert ack.result == mavlink.MAV_RESULT_TEMPORARILY_REJECTED
    refusals = [text for text in h.gcs.texts() if "refused" in text.lower() or "fix" in text.lower()]
    assert len(refusals) == 1 and refusals[0].startswith("Command refused: ")


def test_mode_change_is_in_the_next_heartbeat():
    core, h = make()
    h.gcs.take()
    h.send(h.gcs.mav.command_long_encode(1, 1, mavlink.MAV_CMD_DO_SET_MODE, 0,
                                         mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, 4, 0, 0, 0, 0, 0))
    h.tick()
    assert h.gcs.received("COMMAND_ACK")[0].result == mavlink.MAV_RESULT_ACCEPTED
    assert h.gcs.received("HEARTBEAT")[0].custom_mode == 4
    assert "Mode hold" in h.gcs.texts()
