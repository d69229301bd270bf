"""Repeated and changed readings, and every frame, are encoded as `encode_custom` does."""
from canbus.custom import encode_custom
from sim.frames import CustomFrame


def test_repeated_and_changed_values_match_encode_custom():
    frame = CustomFrame("ANG_VEL_DATA", x_rate=0.0, y_rate=0.0, z_rate=0.0)
    for values in (dict(x_rate=0.1, y_rate=0.0, z_rate=-0.2), dict(x_rate=0.1, y_rate=0.0, z_rate=-0.2),
                   dict(x_rate=0.1, y_rate=0.0, z_rate=0.3), dict(x_rate=-0.0, y_rate=0.0, z_rate=0.3)):
        assert frame.payload(**values) == bytes(encode_custom("ANG_VEL_DATA", **values).data)


def test_each_build_is_a_fresh_frame_with_its_own_time():
    values = dict(pot_adc=512, port_limit_adc=100, starboard_limit_adc=900, enabled=1, calibrated=1,
                  calibrating=0, starboard_limit_hit=0, port_limit_hit=0)
    frame = CustomFrame("RUDDER_DETAILS", **values)
    first, second = frame.build(1.0, **values), frame.build(2.0, **values)
    assert first is not second and (first.timestamp, second.timestamp) == (1.0, 2.0)
    assert bytes(first.data) == bytes(second.data) == bytes(encode_custom("RUDDER_DETAILS", **values).data)
