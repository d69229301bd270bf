"""Sensor state and health from hand-made frames; actuator frames and their send policy."""
import math

import pytest

from autopilot.actuators import ActuatorOutput, REFRESH_S, rudder_calibration_frame
from autopilot.sensing.sensor_state import SensorState
from canbus.frames import BusDecoder
from tests.autopilot import bus_frames as bf

TIMEOUT = 1.25


def feed(state, t, frames, decoder=None):
    decoder = decoder or BusDecoder()
    for msg in frames:
        decoded = decoder.decode(msg)
        if decoded is not None:
            state.apply(t, decoded)


def test_readings_are_decoded_in_si():
    state = SensorState()
    feed(state, 1.0, bf.gps_fix(36.95, -122.0) + bf.cog_sog(1.0, 1.5) + bf.imu(0.5, 0.1) + bf.water_speed(1.4)
         + bf.rudder(-0.2) + bf.prop(150))
    assert (state.lat_deg, state.lon_deg) == pytest.approx((36.95, -122.0), abs=1e-7) and state.gnss_mode == 2
    assert state.cog_rad == pytest.approx(1.0, abs=1e-4) and state.sog_mps == pytest.approx(1.5)
    assert SensorState().gps_velocity_ne == (0.0, 0.0)  # no 129026 yet: at rest
    assert state.gps_velocity_ne == (state.sog_mps * math.cos(state.cog_rad), state.sog_mps * math.sin(state.cog_rad))
    assert state.yaw == pytest.approx(0.5, abs=2e-4) and state.rate_z == pytest.approx(0.1, abs=3e-4)
    assert state.water_speed_mps == pytest.approx(1.4)
    assert state.rudder_angle_rad == pytest.approx(-0.2)
    assert state.prop_rpm == 150


def test_health_enabled_active_and_timeouts():
    state = SensorState()
    feed(state, 0.0, bf.rudder(calibrated=False) + bf.prop(status_bits=0x8000))
    assert state.enabled("rudder", 0.0, TIMEOUT) and not state.active("rudder", 0.0, TIMEOUT)
    assert state.enabled("prop", 0.0, TIMEOUT) and not state.active("prop", 0.0, TIMEOUT)  # booting
    feed(state, 1.0, bf.rudder(calibrated=True) + bf.prop(status_bits=0x4000))
    assert state.active("rudder", 1.0, TIMEOUT) and state.active("prop", 1.0, TIMEOUT)
    assert state.enabled("rudder", 2.25, TIMEOUT) and not state.enabled("rudder", 2.26, TIMEOUT)
    feed(state, 3.0, bf.gps_fix(36.95, -122.0, mode=0))
    assert state.enabled("gps", 3.0, TIMEOUT) and not state.active("gps", 3.0, TIMEOUT)  # no fix


def test_rc_manual_and_estop_bits():
    state = SensorState()
    feed(state, 0.0, bf.status(bf.RC, status=0x3))
    assert state.rc_manual(0.0, 1.0) and not state.estop_seen(0.0, 1.0)
    feed(state, 0.5, bf.status(bf.RC, status=0x2, errors=0x1))
    assert not state.rc_manual(0.5, 1.0) and state.estop_seen(0.5, 1.0)
    assert not state.estop_seen(1.6, 1.0)  # STATUS entry forgotten after the node timeout


def test_garbage_frames_are_refused_and_change_nothing():
    import can
    state, decoder = SensorState(), BusDecoder()
    feed(state, 0.0, [can.Message(arbitration_id=0x102, is_extended_id=False, data=b"\x01"),
                      can.Message(arbitration_id=0x7FF, is_extended_id=False, data=b"12345678"),
                      can.Message(arbitration_id=0x09F80105, is_extended_id=True, data=b"\xff")], decoder)
    assert math.isnan(state.yaw) and math.isnan(state.lat_deg)
    assert sum(decoder.rejected.values()) == 3


def decoded(frames):
    decoder = BusDecoder()
    return [d for d in (decoder.decode(m) for m in frames) if d is not None]


def test_actuator_frames_are_the_firmware_layouts():
    out = []
    ActuatorOutput().frames(0.0, -0.3, 0.5, out)
    names = [d.name for d in decoded(out)]
    assert names == ["PGN127245", "ACS300_VEL_CMD", "ACS300_WR_PARAM"]
    rudder, vel, param = decoded(out)
    assert rudder.source == 1 and rudder.fields["angleOrder"] == pytest.approx(-0.3) and rudder.fields["position"] is None
    assert vel.fields["command"] == 0x2000 and param.fields == {"address": 0x0105, "value": 500}
    out = []
    ActuatorOutput().frames(0.0, None, 0.0, out)
    assert decoded(out)[0].fields["command"] == 0x4000  # zero throttle: STANDBY
    assert decoded([rudder_calibration_frame()])[0].fields == {"calibrate": 1, "reset": 0, "enable": 1}


def test_actuator_send_policy_change_threshold_and_refresh():
    output, out = ActuatorOutput(), []
    output.frames(0.0, 0.1, 0.5, out)
    assert len(out) == 3
    out.clear()
    output.frames(0.01, 0.1005, 0.5, out)      # below the resend threshold, same throttle
    assert out == []
    output.frames(0.02, 0.103, 0.5, out)       # 3 mrad: sent
    assert [d.name for d in decoded(out)] == ["PGN127245"]
    out.clear()
    output.frames(0.02 + REFRESH_S, 0.103, 0.5, out)  # refresh of both
    assert len(out) == 3
    out.clear()
    output.frames(1.1, None, None, out)        # not commanding: nothing
    assert out == []
    output.forget()
    output.frames(1.2, 0.103, 0.5, out)
    assert len(out) == 3


def test_throttle_orders_follow_each_changed_demand():
    output, out = ActuatorOutput(), []
    sent = []
    for k, throttle in enumerate([0.5, 0.5, 0.2501, -0.3, -0.3, 0.5]):
        output.frames(k * 0.01, None, throttle, out)
        sent.append([d.fields["value"] for d in decoded(out) if d.name == "ACS300_WR_PARAM"])
        out.clear()
    assert sent == [[500], [], [250], [-300], [], [500]]


def test_throttle_frames_are_fresh_messages_equal_to_validated_encodes():
    from autopilot.actuators import throttle_frames
    from canbus.custom import encode_custom
    from canbus.nodes import ACS300_PARAM_CURRENT_COMMAND, Acs300Command

    for raw in (0, 1, -700, 1000, 0, 1):
        command = Acs300Command.RUN if raw else Acs300Command.STANDBY
        expected = [encode_custom("ACS300_VEL_CMD", torque_feed_forward=0, velocity_command=0, command=int(command)),
                    encode_custom("ACS300_WR_PARAM", address=ACS300_PARAM_CURRENT_COMMAND, value=raw)]
        first, again = throttle_frames(raw), throttle_frames(raw)
        for got in (first, again):
            assert [(m.arbitration_id, m.is_extended_id, m.dlc, bytes(m.data), m.timestamp) for m in got] == \
                [(m.arbitration_id, m.is_extended_id, m.dlc, bytes(m.data), m.timestamp) for m in expected]
        assert all(a is not b for a, b in zip(first, again))  # a receiver may stamp its own copy


def test_apply_frames_gives_the_state_of_applying_each_decode():
    frames = (bf.gps_fix(36.95, -122.0) + bf.cog_sog(1.0, 1.5) + bf.imu(0.5, 0.1) + bf.water_speed(1.4)
              + bf.rudder(-0.2) + bf.prop(150))
    one_by_one, in_one_loop = SensorState(), SensorState()
    feed(one_by_one, 2.0, frames)
    in_one_loop.apply_frames(2.0, frames, BusDecoder().decode)
    assert vars(in_one_loop) == vars(one_by_one)
