"""COMMAND_LONG / COMMAND_INT / SET_MODE: what reaches the core, and the exact ACK for every refusal."""
from __future__ import annotations

import math

import pytest

from autopilot.api import CommandResult, Mode, Refusal
from autopilot.mavlink import MavlinkServices
from services_fake_core import FakeCore
from services_harness import Harness, mavlink

CUSTOM = mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED


def make(profile="rover"):
    core = FakeCore()
    return core, Harness(MavlinkServices(core, profile=profile))


def long(h, command, *params):
    params = list(params) + [0.0] * (7 - len(params))
    h.send(h.gcs.mav.command_long_encode(1, 1, command, 0, *params))
    return h.gcs.received("COMMAND_ACK")[-1]


def cmd_int(h, command, frame, x, y, *params):
    params = list(params) + [0.0] * (4 - len(params))
    h.send(h.gcs.mav.command_int_encode(1, 1, frame, command, 0, 0, *params, x, y, 0.0))
    return h.gcs.received("COMMAND_ACK")[-1]


@pytest.mark.parametrize("custom, mode", [(0, Mode.MANUAL), (4, Mode.HOLD), (10, Mode.AUTO), (11, Mode.RETURN)])
def test_do_set_mode_with_rover_numbers(custom, mode):
    core, h = make()
    ack = long(h, mavlink.MAV_CMD_DO_SET_MODE, CUSTOM, custom)
    assert ack.result == mavlink.MAV_RESULT_ACCEPTED and ack.command == mavlink.MAV_CMD_DO_SET_MODE
    assert (ack.target_system, ack.target_component) == (255, 190)
    assert core.called("request_mode")[-1][1] is mode


def test_set_mode_message_is_acknowledged():
    core, h = make()
    h.send(h.gcs.mav.set_mode_encode(1, CUSTOM, 10))
    ack = h.gcs.received("COMMAND_ACK")[0]
    assert (ack.command, ack.result) == (11, mavlink.MAV_RESULT_ACCEPTED)
    assert core.called("request_mode")[0][1] is Mode.AUTO


def test_base_mode_only_requests_follow_the_thesis_semantics():
    core, h = make("generic")
    assert long(h, mavlink.MAV_CMD_DO_SET_MODE, mavlink.MAV_MODE_FLAG_AUTO_ENABLED).result == mavlink.MAV_RESULT_ACCEPTED
    assert core.called("request_mode")[0][1] is Mode.AUTO


@pytest.mark.parametrize("params", [(CUSTOM, 3), (CUSTOM, 99), (0, 0), (math.nan, 0)])
def test_unknown_mode_is_denied_with_reason(params):
    core, h = make()
    ack = long(h, mavlink.MAV_CMD_DO_SET_MODE, *params)
    assert ack.result == mavlink.MAV_RESULT_DENIED and core.called("request_mode") == []
    assert h.gcs.texts()[0].startswith("Command refused")


def test_fault_cannot_be_commanded():
    core, h = make()
    # Fault reports as Rover Hold (4); commanding 4 means Hold, never Fault.
    long(h, mavlink.MAV_CMD_DO_SET_MODE, CUSTOM, 4)
    assert core.called("request_mode")[0][1] is Mode.HOLD


@pytest.mark.parametrize("refusal, code", [
    (Refusal.DENIED, mavlink.MAV_RESULT_DENIED),
    (Refusal.TEMPORARILY_REJECTED, mavlink.MAV_RESULT_TEMPORARILY_REJECTED),
    (Refusal.INVALID, mavlink.MAV_RESULT_DENIED),
    (Refusal.FAILED, mavlink.MAV_RESULT_FAILED),
    (Refusal.UNSUPPORTED, mavlink.MAV_RESULT_UNSUPPORTED),
])
def test_core_refusals_map_to_mav_result_with_statustext(refusal, code):
    core, h = make()
    core.refusals["request_mode"] = CommandResult.refused(refusal, "GPS not ready")
    ack = long(h, mavlink.MAV_CMD_DO_SET_MODE, CUSTOM, 10)
    assert ack.result == code
    # An unsupported request is answered by its ACK alone, as ArduPilot answers it
    assert h.gcs.texts() == ([] if refusal is Refusal.UNSUPPORTED else ["Command refused: GPS not ready"])
    assert all(msg.severity == 4 for msg in h.gcs.received("STATUSTEXT"))


def test_standard_modes():
    core, h = make()
    assert long(h, mavlink.MAV_CMD_DO_SET_STANDARD_MODE, mavlink.MAV_STANDARD_MODE_MISSION).result == 0
    assert long(h, mavlink.MAV_CMD_DO_SET_STANDARD_MODE, mavlink.MAV_STANDARD_MODE_SAFE_RECOVERY).result == 0
    assert [call[1] for call in core.called("request_mode")] == [Mode.AUTO, Mode.RETURN]
    ack = long(h, mavlink.MAV_CMD_DO_SET_STANDARD_MODE, mavlink.MAV_STANDARD_MODE_TAKEOFF)
    assert ack.result == mavlink.MAV_RESULT_FAILED


def test_arm_disarm_and_emergency_stop():
    core, h = make()
    assert long(h, mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1).result == 0
    assert long(h, mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 0).result == 0
    assert long(h, mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 0, 21196).result == 0
    assert [c[1] for c in core.called("set_actuators_enabled")] == [True, False]
    assert len(core.called("emergency_stop")) == 1
    assert long(h, mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 3).result == mavlink.MAV_RESULT_DENIED


def test_arm_refused_by_core_is_temporarily_rejected():
    core, h = make()
    core.refusals["set_actuators_enabled"] = CommandResult.refused(Refusal.TEMPORARILY_REJECTED, "rudder uncalibrated")
    assert long(h, mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1).result == mavlink.MAV_RESULT_TEMPORARILY_REJECTED
    assert "rudder uncalibrated" in h.gcs.texts()[0]


def test_rtl_and_mission_start_shift_for_home():
    core, h = make()
    assert long(h, mavlink.MAV_CMD_NAV_RETURN_TO_LAUNCH).result == 0
    assert core.called("request_mode")[0][1] is Mode.RETURN
    assert long(h, mavlink.MAV_CMD_MISSION_START, 0, 0).result == 0
    assert long(h, mavlink.MAV_CMD_MISSION_START, 3, 0).result == 0
    assert [c[1] for c in core.called("start_mission")] == [0, 2]
    assert long(h, mavlink.MAV_CMD_MISSION_START, 1.5).result == mavlink.MAV_RESULT_DENIED


def test_change_speed():
    core, h = make()
    assert long(h, mavlink.MAV_CMD_DO_CHANGE_SPEED, 0, 1.2).result == 0
    assert long(h, mavlink.MAV_CMD_DO_CHANGE_SPEED, 1, 1.5).result == 0
    assert long(h, mavlink.MAV_CMD_DO_CHANGE_SPEED, 1, -1).result == 0      # no change
    assert long(h, mavlink.MAV_CMD_DO_CHANGE_SPEED, 0, -2).result == 0      # back to default
    calls = core.called("set_speed")
    assert [(c[1], c[2]) for c in calls[:2]] == [(pytest.approx(1.2), False), (1.5, True)]
    assert len(calls) == 3 and math.isnan(calls[2][1])
    for params in ((2, 1.0), (0, math.nan), (0, -5.0), (0, 0.0)):
        assert long(h, mavlink.MAV_CMD_DO_CHANGE_SPEED, *params).result == mavlink.MAV_RESULT_DENIED
    assert len(core.called("set_speed")) == 3


def test_set_home_current_and_given_position():
    core, h = make()
    assert long(h, mavlink.MAV_CMD_DO_SET_HOME, 1).result == 0
    assert long(h, mavlink.MAV_CMD_DO_SET_HOME, 0, 0, 0, 0, 36.95, -122.01).result == 0
    assert cmd_int(h, mavlink.MAV_CMD_DO_SET_HOME, mavlink.MAV_FRAME_GLOBAL, 369500000, -1220100000).result == 0
    calls = core.called("set_home")
    assert calls[0][1:] == (None, None)
    assert calls[1][1:] == (pytest.approx(36.95), pytest.approx(-122.01))
    assert calls[2][1:] == (pytest.approx(36.95), pytest.approx(-122.01))
    assert long(h, mavlink.MAV_CMD_DO_SET_HOME, 0, 0, 0, 0, 91.0, 0).result == mavlink.MAV_RESULT_DENIED


def test_reposition_by_command_int_with_speed():
    core, h = make()
    ack = cmd_int(h, mavlink.MAV_CMD_DO_REPOSITION, mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT,
                  369700000, -1220300000, 1.5)
    assert ack.result == 0 and ack.command == mavlink.MAV_CMD_DO_REPOSITION
    assert core.called("reposition")[0][1:] == (pytest.approx(36.97), pytest.approx(-122.03))
    assert core.called("set_speed")[0][1] == 1.5


def test_reposition_refusals():
    core, h = make()
    assert cmd_int(h, mavlink.MAV_CMD_DO_REPOSITION, mavlink.MAV_FRAME_LOCAL_NED, 10, 10).result == mavlink.MAV_RESULT_DENIED
    assert long(h, mavlink.MAV_CMD_DO_REPOSITION, -1, 0, 0, 0, math.nan, math.nan).result == mavlink.MAV_RESULT_DENIED
    core.refusals["reposition"] = CommandResult.refused(Refusal.TEMPORARILY_REJECTED, "no position fix")
    assert long(h, mavlink.MAV_CMD_DO_REPOSITION, -1, 0, 0, 0, 36.9, -122.0).result == mavlink.MAV_RESULT_TEMPORARILY_REJECTED
    assert core.called("reposition") == [(0.0, pytest.approx(36.9), -122.0)]


def test_rudder_calibration_and_other_calibrations():
    core, h = make()
    assert long(h, mavlink.MAV_CMD_PREFLIGHT_CALIBRATION, 0, 0, 0, 0, 0, 0, 1).result == 0
    assert len(core.called("start_rudder_calibration")) == 1
    assert long(h, mavlink.MAV_CMD_PREFLIGHT_CALIBRATION, 1).result == mavlink.MAV_RESULT_UNSUPPORTED
    core.refusals["start_rudder_calibration"] = CommandResult.refused(Refusal.DENIED, "not in Auto")
    assert long(h, mavlink.MAV_CMD_PREFLIGHT_CALIBRATION, 0, 0, 0, 0, 0, 0, 1).result == mavlink.MAV_RESULT_DENIED


def test_request_message_autopilot_version_is_acked_then_sent():
    core, h = make()
    h.send(h.gcs.mav.command_long_encode(1, 1, mavlink.MAV_CMD_REQUEST_MESSAGE, 0,
                                         mavlink.MAVLINK_MSG_ID_AUTOPILOT_VERSION, 0, 0, 0, 0, 0, 0))
    kinds = [m.get_type() for m in h.gcs.inbox]
    assert kinds == ["COMMAND_ACK", "AUTOPILOT_VERSION"]
    caps = h.gcs.received("AUTOPILOT_VERSION")[0].capabilities
    assert caps & mavlink.MAV_PROTOCOL_CAPABILITY_MISSION_INT and caps & mavlink.MAV_PROTOCOL_CAPABILITY_MAVLINK2
    assert caps & mavlink.MAV_PROTOCOL_CAPABILITY_COMMAND_INT
    assert not caps & (mavlink.MAV_PROTOCOL_CAPABILITY_MISSION_FENCE | mavlink.MAV_PROTOCOL_CAPABILITY_MISSION_RALLY
                       | mavlink.MAV_PROTOCOL_CAPABILITY_FTP | mavlink.MAV_PROTOCOL_CAPABILITY_MISSION_FLOAT)


def test_legacy_capabilities_request():
    core, h = make()
    assert long(h, mavlink.MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES, 1).result == 0
    assert h.gcs.received("AUTOPILOT_VERSION")


def test_request_message_refusals():
    core, h = make()
    assert long(h, mavlink.MAV_CMD_REQUEST_MESSAGE, 300).result == mavlink.MAV_RESULT_UNSUPPORTED  # PROTOCOL_VERSION
    assert long(h, mavlink.MAV_CMD_REQUEST_MESSAGE, mavlink.MAVLINK_MSG_ID_AVAILABLE_MODES, 9).result == mavlink.MAV_RESULT_DENIED
    core.update(home=None)
    assert long(h, mavlink.MAV_CMD_REQUEST_MESSAGE, mavlink.MAVLINK_MSG_ID_HOME_POSITION).result == \
        mavlink.MAV_RESULT_TEMPORARILY_REJECTED
    assert long(h, mavlink.MAV_CMD_GET_HOME_POSITION).result == mavlink.MAV_RESULT_TEMPORARILY_REJECTED


def test_available_modes_all_and_one():
    core, h = make()
    long(h, mavlink.MAV_CMD_REQUEST_MESSAGE, mavlink.MAVLINK_MSG_ID_AVAILABLE_MODES, 0)
    modes = h.gcs.received("AVAILABLE_MODES")
    assert [(m.mode_index, m.mode_name, m.custom_mode) for m in modes] == [
        (1, "Manual", 0), (2, "Hold", 4), (3, "Auto", 10), (4, "RTL", 11), (5, "Guided", 15),
        (6, "Loiter", 5)]  # Fault reports as Hold
    assert all(m.number_modes == 6 for m in modes)
    # QGC would rename a standard mode ("Mission"), and its ArduPilot plugin's buttons look for "Auto"
    assert {m.standard_mode for m in modes} == {mavlink.MAV_STANDARD_MODE_NON_STANDARD}
    h.gcs.take()
    long(h, mavlink.MAV_CMD_REQUEST_MESSAGE, mavlink.MAVLINK_MSG_ID_AVAILABLE_MODES, 4)
    assert [m.mode_name for m in h.gcs.received("AVAILABLE_MODES")] == ["RTL"]


def test_generic_identity_reports_standard_modes():
    core, h = make("generic")
    long(h, mavlink.MAV_CMD_REQUEST_MESSAGE, mavlink.MAVLINK_MSG_ID_AVAILABLE_MODES, 0)
    standard = {m.mode_name: m.standard_mode for m in h.gcs.received("AVAILABLE_MODES")}
    assert standard["Auto"] == mavlink.MAV_STANDARD_MODE_MISSION
    assert standard["RTL"] == mavlink.MAV_STANDARD_MODE_SAFE_RECOVERY


def test_unknown_command_is_unsupported_both_carriers():
    core, h = make()
    assert long(h, mavlink.MAV_CMD_NAV_TAKEOFF).result == mavlink.MAV_RESULT_UNSUPPORTED
    assert cmd_int(h, mavlink.MAV_CMD_DO_ORBIT, mavlink.MAV_FRAME_GLOBAL, 0, 0).result == mavlink.MAV_RESULT_UNSUPPORTED


def test_commands_for_another_system_or_component_are_ignored():
    core, h = make()
    h.send(h.gcs.mav.command_long_encode(2, 1, mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 0, 1, 0, 0, 0, 0, 0, 0))
    h.send(h.gcs.mav.command_long_encode(1, 100, mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 0, 1, 0, 0, 0, 0, 0, 0))
    assert h.gcs.inbox == [] and core.called("set_actuators_enabled") == []


def test_malformed_bytes_reach_the_services_as_bad_data_and_are_ignored():
    core, h = make()
    parser = mavlink.MAVLink(None)
    parser.robust_parsing = True      # how a link layer hands on what failed to parse
    good = h.gcs.mav.command_long_encode(1, 1, mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 0, 1, 0, 0, 0, 0, 0, 0)
    data = bytearray(good.pack(h.gcs.mav))
    data[-1] ^= 0xFF                  # corrupt the CRC
    parsed = parser.parse_buffer(bytes(data)) or []
    assert parsed and {msg.get_type() for msg in parsed} == {"BAD_DATA"}
    assert [h.services.handle(0.0, msg, "qgc") for msg in parsed] == [[] for _ in parsed]
    assert core.calls == [] and h.services.ignored == len(parsed)


def test_set_mode_message_refusal():
    core, h = make()
    h.send(h.gcs.mav.set_mode_encode(1, CUSTOM, 3))      # Rover Steering: no SeaSlug counterpart
    ack = h.gcs.received("COMMAND_ACK")[0]
    assert (ack.command, ack.result) == (11, mavlink.MAV_RESULT_DENIED) and core.called("request_mode") == []


def test_preflight_storage_of_the_mission_is_unsupported():
    core, h = make()
    assert long(h, mavlink.MAV_CMD_PREFLIGHT_STORAGE, 1, 1).result == mavlink.MAV_RESULT_UNSUPPORTED
    assert h.services.take_save_request() is False


def test_request_message_with_nan_id_is_denied():
    core, h = make()
    assert long(h, mavlink.MAV_CMD_REQUEST_MESSAGE, math.nan).result == mavlink.MAV_RESULT_DENIED
