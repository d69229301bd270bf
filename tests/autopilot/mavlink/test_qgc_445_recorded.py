"""What stock QGroundControl 4.4.5 sent in a live run against `seaslug sitl` (rover profile, radio
telemetry, calm, fresh state), replayed message by message against the real core, services and plant.

Recorded from the SITL's tlog, with QGC's console log naming each command and its ACK: connect and
every Setup page, Plan-view upload of a 4-waypoint plan, Start Mission from disarmed, Pause (QGC's
ArduRover Pause shows "Change altitude not supported." and sends nothing, so the operator chose Hold in
the mode menu), Continue (Hold is not flying, so QGC offers Start Mission, which sends only
MISSION_START), "Go to location" on the map, Return, Disarm and Arm from the toolbar. Every command was
accepted at its first try, and the boat refused only the requests it does not serve.
"""
from __future__ import annotations

import math
import struct

import pytest

from autopilot.api import Mode
from qgc_ardurover import QgcSession
from services_gcs_clients import fetch_all_params
from services_harness import mavlink
from sim.config import PlantConfig

ACCEPTED, UNSUPPORTED = mavlink.MAV_RESULT_ACCEPTED, mavlink.MAV_RESULT_UNSUPPORTED
REQUEST_MESSAGE, SET_MESSAGE_INTERVAL = mavlink.MAV_CMD_REQUEST_MESSAGE, mavlink.MAV_CMD_SET_MESSAGE_INTERVAL
REQUEST_CAMERA_INFORMATION, PREFLIGHT_CALIBRATION = 521, mavlink.MAV_CMD_PREFLIGHT_CALIBRATION

# At connect, in order: ("long", command, params) with the trailing zeros left off, and ("stream", id,
# rate) for REQUEST_DATA_STREAM (start). QGC repeats its camera and gimbal requests while it waits;
# MAV_CMD_PREFLIGHT_CALIBRATION with all zeros comes from opening the Sensors page.
CONNECT = [
    ("long", REQUEST_MESSAGE, (148.0,)), ("long", SET_MESSAGE_INTERVAL, (242.0, 1e6)),
    ("long", REQUEST_MESSAGE, (435.0, 1.0)), ("long", REQUEST_MESSAGE, (435.0, 2.0)), ("stream", 1, 2),
    ("long", REQUEST_MESSAGE, (435.0, 3.0)), ("long", REQUEST_MESSAGE, (435.0, 4.0)), ("stream", 2, 2),
    ("long", REQUEST_MESSAGE, (435.0, 5.0)), ("long", REQUEST_MESSAGE, (397.0,)),
    ("long", REQUEST_MESSAGE, (395.0,)), ("ftp",), ("params",),
    ("stream", 3, 2), ("stream", 6, 3), ("stream", 10, 10), ("long", REQUEST_CAMERA_INFORMATION, (1.0,)),
    ("stream", 11, 10), ("stream", 12, 3), ("long", REQUEST_MESSAGE, (259.0,)),
    ("stream", 1, 2), ("stream", 2, 2), ("long", REQUEST_CAMERA_INFORMATION, (1.0,)), ("stream", 3, 2),
    ("stream", 6, 3), ("mission download",), ("long", REQUEST_MESSAGE, (280.0,)), ("stream", 10, 10),
    ("stream", 11, 10), ("long", REQUEST_MESSAGE, (280.0,)), ("long", REQUEST_CAMERA_INFORMATION, (1.0,)),
    ("stream", 12, 3), ("stream", 1, 2), ("stream", 2, 2), ("long", REQUEST_MESSAGE, (280.0,)),
    ("stream", 3, 2), ("stream", 6, 3), ("long", REQUEST_MESSAGE, (280.0,)),
    ("long", REQUEST_CAMERA_INFORMATION, (1.0,)), ("stream", 10, 10), ("stream", 11, 10),
    ("long", REQUEST_MESSAGE, (280.0,)), ("stream", 12, 3), ("stream", 1, 2),
    ("long", REQUEST_MESSAGE, (280.0,)), ("long", REQUEST_CAMERA_INFORMATION, (1.0,)), ("stream", 2, 2),
    ("stream", 3, 2), ("long", REQUEST_MESSAGE, (259.0,)), ("stream", 6, 3), ("stream", 10, 10),
    ("long", REQUEST_CAMERA_INFORMATION, (1.0,)), ("stream", 11, 10), ("stream", 12, 3),
    ("long", PREFLIGHT_CALIBRATION, ()),
]
# The boat's answers to those commands in the live run, in the same order
CONNECT_RESULTS = [ACCEPTED] * 7 + [UNSUPPORTED] * 16 + [ACCEPTED]
FTP_OPEN_FILE_RO, FTP_NAK = 4, 129
FTP_OPEN_PARAM_PCK = b"\x01\x00\x00\x04\x10\x00\x00\x00\x00\x00\x00\x00@PARAM/param.pck"

HOME_ITEM = (0, 0, 1, 369639381, -1220022534)            # (seq, frame, current, x, y): frame GLOBAL
PLAN = [HOME_ITEM] + [(seq, 3, 0, x, y) for seq, (x, y) in enumerate(
    ((369644780, -1220022534), (369644780, -1220015788), (369650179, -1220015788), (369650179, -1220022534)),
    start=1)]
GOTO_INT = (369646848, -1220028284)                     # DO_REPOSITION's x, y
GOTO_FLOAT = (36.964683532714844, -122.0028305053711)   # the same point in the legacy guided item
MODE_CUSTOM = float(mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED)
GUIDED, HOLD, RTL = 15.0, 4.0, 11.0


def _replay_connect(s: QgcSession) -> tuple[list[int | None], dict, int | None]:
    results, params, home_items = [], {}, None
    for step in CONNECT:
        kind = step[0]
        if kind == "long":
            ack = s.command_long(step[1], *step[2])
            results.append(None if ack is None else ack.result)
        elif kind == "stream":
            s.send(s.gs.mav.request_data_stream_encode(1, 1, step[1], step[2], 1))
        elif kind == "ftp":
            s.send(s.gs.mav.file_transfer_protocol_encode(0, 1, 1, list(FTP_OPEN_PARAM_PCK.ljust(251, b"\0"))))
        elif kind == "params":
            params = fetch_all_params(s.harness())
        else:  # QGC's mission download: the boat holds only home
            s.gs.take()
            s.send(s.gs.mav.mission_request_list_encode(1, 1, 0))
            s.run_until(lambda: s.gs.received("MISSION_COUNT"), 3.0)
            home_items = s.gs.received("MISSION_COUNT")[0].count
            s.send(s.gs.mav.mission_request_int_encode(1, 1, 0, 0))
            s.run_until(lambda: s.gs.received("MISSION_ITEM_INT"), 3.0)
            s.send(s.gs.mav.mission_ack_encode(1, 1, mavlink.MAV_MISSION_ACCEPTED, 0))
        s.run(0.05)
    return results, params, home_items


def _mode_and_wait(s: QgcSession, custom_mode: float, name: str):
    """QGC's _setFlightModeAndValidate: the command, then the heartbeat must show the mode."""
    ack = s.command_long(mavlink.MAV_CMD_DO_SET_MODE, MODE_CUSTOM, custom_mode)
    s.run_until(lambda: s.vehicle.flight_mode == name, 1.3)
    return ack.result, s.vehicle.flight_mode


@pytest.fixture(scope="module")
def live_run():
    s = QgcSession(gps_startup_s=PlantConfig.gps_startup_s)   # as the SITL: QGC connects before the fix
    r: dict = {"session": s}
    s.run(2.0)
    r["connect_results"], r["params"], r["home_items"] = _replay_connect(s)
    s.run_until(lambda: s.core.snapshot().position_fix, 30.0)
    s.run(6.0)
    r["connect_texts"] = [m for m in s.heard if m.get_type() == "STATUSTEXT"]

    items = [s.gs.mav.mission_item_int_encode(1, 1, seq, frame, 16, current, 1, 0.0, 0.0, 0.0,
                                              math.nan if seq else 0.0, x, y, 0.0, 0)
             for seq, frame, current, x, y in PLAN]
    r["upload"] = s.upload_items(items)

    # Start Mission from disarmed: Guided, arm, MISSION_START
    r["start"] = [_mode_and_wait(s, GUIDED, "Guided")]
    r["start"].append(s.command_long(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1.0).result)
    s.run_until(lambda: s.vehicle.armed, 1.5)
    r["start"].append(s.command_long(mavlink.MAV_CMD_MISSION_START).result)
    s.run(0.5)
    r["started"] = (s.core.snapshot().mode, s.vehicle.flight_mode, s.vehicle.armed, s.vehicle.flying)

    # Pause sent nothing; heading to waypoint 3 the operator chose Hold in the mode menu
    s.run_until(lambda: s.core.snapshot().mission_current >= 3, 150.0)
    r["hold"] = _mode_and_wait(s, HOLD, "Hold")
    s.run(3.0)
    r["held"] = (s.core.snapshot().mode, s.vehicle.flying, s.core.snapshot().mission_current)

    r["continue"] = s.command_long(mavlink.MAV_CMD_MISSION_START).result
    s.run(1.0)
    r["continued"] = (s.core.snapshot().mode, s.core.snapshot().mission_current, s.vehicle.flying)

    # "Go to location" heading to waypoint 4: a first go-to of the session also takes QGC's fallback
    # (Guided, then the ArduPilot guided item with current = 2) before it knows DO_REPOSITION works
    s.run_until(lambda: s.core.snapshot().mission_current >= 4, 150.0)
    r["goto"] = [s.command_int(mavlink.MAV_CMD_DO_REPOSITION, mavlink.MAV_FRAME_GLOBAL, -1.0, 1.0, 0.0, math.nan,
                               GOTO_INT[0] / 1e7, GOTO_INT[1] / 1e7, 0.0).result]
    r["goto"].append(_mode_and_wait(s, GUIDED, "Guided"))
    s.gs.take()
    s.send(s.gs.mav.mission_item_encode(1, 1, 0, 3, 16, 2, 1, 0.0, 0.0, 0.0, 0.0, *GOTO_FLOAT, 0.0, 0))
    s.run_until(lambda: s.gs.received("MISSION_ACK"), 3.0)
    r["goto"].append(s.gs.received("MISSION_ACK")[0].type)
    s.run(20.0)
    r["going"] = (s.core.snapshot().mode, s.vehicle.flying)

    r["return"] = _mode_and_wait(s, RTL, "RTL")
    s.run_until(lambda: s.core.snapshot().mode is Mode.HOLD, 150.0)
    r["home_distance"] = math.hypot(s.plant.truth.north_m, s.plant.truth.east_m)
    s.run(2.0)
    r["home"] = (s.core.snapshot().mode, s.vehicle.armed, s.vehicle.flying)

    r["disarm"] = s.command_long(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 0.0).result
    s.run(1.5)
    r["disarmed"] = (s.vehicle.armed, s.vehicle.flying)
    r["arm"] = s.command_long(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1.0).result
    s.run(3.0)
    r["armed"] = (s.vehicle.armed, s.vehicle.flying)
    r["all_texts"] = [m for m in s.heard if m.get_type() == "STATUSTEXT"]
    return r


def test_connect_gets_the_answers_qgc_got(live_run):
    assert live_run["connect_results"] == CONNECT_RESULTS
    assert len(live_run["params"]) == len(live_run["session"].services.parameters.names)
    assert live_run["home_items"] == 1


def test_nothing_at_connect_reaches_qgcs_warning_count(live_run):
    """QGC counts NOTICE and worse as warnings (UASMessageHandler): the toolbar's triangle turns red."""
    texts = [(m.severity, m.text) for m in live_run["connect_texts"]]
    assert [t for t in texts if t[0] <= mavlink.MAV_SEVERITY_NOTICE] == [], texts
    assert any(text == "Not ready for Auto: waiting for GPS" for _, text in texts)   # said, as INFO


def test_no_button_of_a_nominal_run_reaches_qgcs_warning_count(live_run):
    """Arming, Return, home reached, go-to reached: routine texts go out as INFO, as ArduPilot's do."""
    texts = [(m.severity, m.text) for m in live_run["all_texts"]]
    assert [t for t in texts if t[0] <= mavlink.MAV_SEVERITY_NOTICE] == [], texts
    assert any(text == "Home reached; holding" for _, text in texts)


def test_the_ftp_request_gets_a_prompt_nak(live_run):
    naks = [m for m in live_run["session"].heard if m.get_type() == "FILE_TRANSFER_PROTOCOL"]
    _seq, _session, opcode, size, request = struct.unpack_from("<HBBBB", bytes(naks[0].payload))
    assert (opcode, size, request) == (FTP_NAK, 1, FTP_OPEN_FILE_RO)


def test_the_plan_uploads_and_start_mission_runs_it(live_run):
    assert live_run["upload"] == mavlink.MAV_MISSION_ACCEPTED
    assert live_run["start"] == [(ACCEPTED, "Guided"), ACCEPTED, ACCEPTED]
    assert live_run["started"] == (Mode.AUTO, "Auto", True, True)


def test_hold_then_start_mission_continues_at_the_same_waypoint(live_run):
    assert live_run["hold"] == (ACCEPTED, "Hold")
    mode, flying, current = live_run["held"]
    assert mode is Mode.HOLD and not flying and current >= 3
    assert live_run["continue"] == ACCEPTED
    assert live_run["continued"] == (Mode.AUTO, current, True)


def test_go_to_location_with_qgcs_fallback_goes_there_in_guided(live_run):
    assert live_run["goto"] == [ACCEPTED, (ACCEPTED, "Guided"), mavlink.MAV_MISSION_ACCEPTED]
    assert live_run["going"] == (Mode.GUIDED, True)


def test_return_brings_the_boat_home_and_the_toolbar_disarms_and_arms_it(live_run):
    assert live_run["return"] == (ACCEPTED, "RTL")
    assert live_run["home_distance"] < 25.0
    assert live_run["home"] == (Mode.HOLD, True, False)
    assert live_run["disarm"] == ACCEPTED and live_run["disarmed"] == (False, False)
    assert live_run["arm"] == ACCEPTED and live_run["armed"] == (True, False)


def test_the_toolbar_state_is_steady(live_run):
    changes = live_run["session"].vehicle.flying_changes
    gaps = [later[0] - earlier[0] for earlier, later in zip(changes, changes[1:])]
    assert changes and min(gaps) > 2.0


def test_qgc_never_sees_a_disarmed_boat_flying(live_run):
    """Live, the arm in Start Mission was followed by EXTENDED_SYS_STATE IN_AIR 0.8 s before the next
    HEARTBEAT said armed: QGC showed the disarmed boat flying, then not, then flying again."""
    assert live_run["session"].vehicle.flying_while_disarmed == []



def test_arming_reaches_qgc_in_a_heartbeat_at_once():
    """Start Mission arms in Guided, where the boat is under way as soon as it is armed: the armed,
    ACTIVE heartbeat goes out in the tick that arms, ahead of any EXTENDED_SYS_STATE saying IN_AIR."""
    s = QgcSession()
    s.run_until(lambda: s.core.snapshot().position_fix, 30.0)
    assert s.command_long(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 0.0).result == ACCEPTED
    assert _mode_and_wait(s, GUIDED, "Guided") == (ACCEPTED, "Guided")
    s.run(0.5)
    assert not s.vehicle.armed
    heard_before = len(s.heard)
    assert s.command_long(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1.0).result == ACCEPTED
    s.run_until(lambda: s.vehicle.armed, 0.05)
    assert s.vehicle.armed          # in the tick that armed, not at the next 1 Hz heartbeat
    s.run(1.5)
    states = [m for m in s.heard[heard_before:] if m.get_type() in ("HEARTBEAT", "EXTENDED_SYS_STATE")]
    assert states[0].get_type() == "HEARTBEAT" and states[0].system_status == mavlink.MAV_STATE_ACTIVE
    assert s.vehicle.flying and s.vehicle.flying_while_disarmed == []
