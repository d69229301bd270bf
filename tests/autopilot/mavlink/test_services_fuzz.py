"""Arbitrary field values in the messages a ground station may send never crash the services."""
from __future__ import annotations

import math

from hypothesis import given, settings, strategies as st

from autopilot.api import ActiveLeg, Mode, NodeReport, RudderRaw, TokimecGps
from autopilot.mavlink import MavlinkServices
from services_fake_core import FakeCore
from services_harness import Harness, mavlink

floats = st.floats(allow_nan=True, allow_infinity=True, width=32)
int32 = st.integers(-2**31, 2**31 - 1)
COMMANDS = [mavlink.MAV_CMD_DO_SET_MODE, mavlink.MAV_CMD_COMPONENT_ARM_DISARM, mavlink.MAV_CMD_MISSION_START,
            mavlink.MAV_CMD_DO_SET_MISSION_CURRENT, mavlink.MAV_CMD_DO_CHANGE_SPEED, mavlink.MAV_CMD_DO_SET_HOME,
            mavlink.MAV_CMD_DO_REPOSITION, mavlink.MAV_CMD_PREFLIGHT_CALIBRATION, mavlink.MAV_CMD_PREFLIGHT_STORAGE,
            mavlink.MAV_CMD_REQUEST_MESSAGE, mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, mavlink.MAV_CMD_GET_MESSAGE_INTERVAL,
            mavlink.MAV_CMD_DO_SET_STANDARD_MODE, 12345]


@settings(max_examples=100, deadline=None)
@given(command=st.sampled_from(COMMANDS), params=st.lists(floats, min_size=7, max_size=7))
def test_command_long_with_any_parameters_is_answered(command, params):
    core = FakeCore()
    h = Harness(MavlinkServices(core))
    h.send(h.gcs.mav.command_long_encode(1, 1, command, 0, *params))
    acks = h.gcs.received("COMMAND_ACK")
    assert len(acks) == 1 and acks[0].command == command
    h.tick()


@settings(max_examples=60, deadline=None)
@given(command=st.sampled_from(COMMANDS), frame=st.integers(0, 21), params=st.lists(floats, min_size=5, max_size=5),
       x=int32, y=int32)
def test_command_int_with_any_fields_is_answered(command, frame, params, x, y):
    core = FakeCore()
    h = Harness(MavlinkServices(core))
    h.send(h.gcs.mav.command_int_encode(1, 1, frame, command, 0, 0, *params[:4], x, y, params[4]))
    assert len(h.gcs.received("COMMAND_ACK")) == 1


@settings(max_examples=60, deadline=None)
@given(frame=st.integers(0, 21), command=st.sampled_from([16, 20, 178, 31000]), current=st.integers(0, 3),
       params=st.lists(floats, min_size=7, max_size=7), legacy=st.booleans(), x=int32, y=int32)
def test_mission_items_with_any_fields_get_a_mission_ack(frame, command, current, params, legacy, x, y):
    core = FakeCore()
    h = Harness(MavlinkServices(core, profile="generic"))
    h.send(h.gcs.mav.mission_count_encode(1, 1, 1, 0))
    if legacy:
        item = h.gcs.mav.mission_item_encode(1, 1, 0, frame, command, current, 1, *params)
    else:
        item = h.gcs.mav.mission_item_int_encode(1, 1, 0, frame, command, current, 1, *params[:4], x, y, params[6])
    h.send(item)
    acks = h.gcs.received("MISSION_ACK")
    assert len(acks) == 1
    if acks[0].type == mavlink.MAV_MISSION_ACCEPTED and core.mission.items():
        stored = core.mission.items()[0]
        assert stored.command == command
        if command == 16 and frame in (0, 3, 5, 6):
            assert math.isfinite(stored.x) and abs(stored.x) <= 90   # a waypoint is never stored unusable
        h.send(h.gcs.mav.mission_request_int_encode(1, 1, 0, 0))
        assert h.gcs.received("MISSION_ITEM_INT")                    # and it downloads again


@settings(max_examples=60, deadline=None)
@given(name=st.sampled_from([b"L2_TSTAR", b"GPS_STARTUP_FIX", b"RCMAP_YAW", b"\xff\xfe", b""]), value=floats)
def test_param_set_with_any_value_echoes_the_value_in_force(name, value):
    core = FakeCore()
    h = Harness(MavlinkServices(core))
    h.send(h.gcs.mav.param_set_encode(1, 1, name, value, mavlink.MAV_PARAM_TYPE_REAL32))
    echoes = h.gcs.received("PARAM_VALUE")
    if echoes:
        assert echoes[0].param_value == h.services.parameters.value(echoes[0].param_id)
        assert math.isfinite(echoes[0].param_value)
    else:
        assert "Unknown parameter" in h.gcs.texts()[0]


@settings(max_examples=60, deadline=None)
@given(axes=st.lists(st.integers(-32768, 32767), min_size=4, max_size=4), buttons=st.integers(0, 65535))
def test_manual_control_with_any_axes_never_passes_out_of_range_input(axes, buttons):
    core = FakeCore()
    h = Harness(MavlinkServices(core))
    core.update(mode=Mode.MANUAL)
    h.send(h.gcs.mav.manual_control_encode(1, *axes, buttons))
    h.run(0.05)
    for _t, rudder, throttle in core.called("set_manual_input"):
        assert -1.0 <= rudder <= 1.0 and -1.0 <= throttle <= 1.0


SNAPSHOT_FLOATS = ["lat_deg", "lon_deg", "north_m", "east_m", "hdop", "heading_rad", "roll_rad", "pitch_rad",
                   "yaw_rate_rps", "course_rad", "ground_speed_mps", "water_speed_mps", "rudder_angle_rad",
                   "rudder_command_rad", "throttle_command", "prop_rpm", "crosstrack_m", "distance_to_waypoint_m",
                   "target_bearing_rad", "lateral_accel_cmd", "speed_setpoint_mps", "wind_speed_mps",
                   "wind_direction_rad", "water_depth_m", "water_temp_c", "solar_voltage_v", "solar_current_a",
                   "air_temp_c", "air_pressure_pa", "air_humidity_pct", "drive_throttle"]
wild = st.floats(allow_nan=True, allow_infinity=True)
# The raw-data fields: floats anywhere, integers as wide as their CAN fields can carry.
word = st.integers(0, 65535)
raw_fields = st.fixed_dictionaries({
    "gps_unix_time_us": st.integers(-1, 1 << 70),
    "active_leg": st.none() | st.builds(ActiveLeg, *[wild] * 8),
    "nodes": st.dictionaries(st.integers(0, 255), st.builds(
        NodeReport, word, word, st.none() | st.integers(0, 255), st.none() | st.integers(-128, 127),
        st.none() | wild, wild, st.booleans()), max_size=8),
    "rudder_raw": st.none() | st.builds(RudderRaw, word, word, word, *[st.booleans()] * 5),
    "accel_mps2": st.tuples(wild, wild, wild),
    "tokimec_gps": st.none() | st.builds(TokimecGps, *[wild] * 7, word),
    "active_faults": st.lists(st.sampled_from(["gcs silent", "prop stalled", "rudder lost", "new trouble"])).map(tuple),
})


@settings(max_examples=60, deadline=None)
@given(values=st.fixed_dictionaries({name: wild for name in SNAPSHOT_FLOATS}), fix=st.booleans(),
       satellites=st.integers(-5, 1000), home=st.tuples(wild, wild), aim=st.tuples(wild, wild), raw=raw_fields)
def test_every_stream_packs_whatever_the_snapshot_holds(values, fix, satellites, home, aim, raw):
    core = FakeCore()
    core.update(**values, **raw, position_fix=fix, satellites=satellites, home=home, aim_point_ne=aim, mode=Mode.AUTO)
    services = MavlinkServices(core, telemetry="full")
    packer = mavlink.MAVLink(None, srcSystem=1, srcComponent=1)
    snap = core.snapshot()
    for name in services.telemetry.builders:
        for msg in services.telemetry.build(name, snap):
            assert msg.pack(packer)
