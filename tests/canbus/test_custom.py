"""Golden vectors for the custom 11-bit frames, written byte by byte from the 2015 firmware's layouts."""
import math

import can
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from canbus.custom import CanDecodeError, CanEncodeError, database, decode_custom, encode_custom, message_names

# (name, id, data hex, SI values); each hex string is derived in the comment beside it.
GOLDEN = [
    # pot 512 = 0x0200 LE "0002"; port limit 100 = 0x0064 LE "6400"; starboard 3840 = 0x0F00 LE "000f";
    # flags: enabled (bit0) | calibrated (bit1) | port limit hit (bit7) = 0x83
    ("RUDDER_DETAILS", 0x080, "00026400000f83",
     dict(pot_adc=512, port_limit_adc=100, starboard_limit_adc=3840, enabled=1, calibrated=1,
          calibrating=0, starboard_limit_hit=0, port_limit_hit=1)),
    # calibrate (bit0) | enable (bit2) = 0x05, what RudderStartCalibration() sends
    ("RUDDER_SET_STATE", 0x081, "05", dict(calibrate=1, reset=0, enable=1)),
    # 127245 at 10 Hz = 0x0a; 0x080 rate unchanged = 0xff
    ("RUDDER_SET_TX_RATE", 0x082, "0aff", dict(angle_rate=10, details_rate=255)),
    # node 2; load 37 % = 0x25; -5 degC = 0xfb; 12.3 V = 123 = 0x7b; status 0x0003 LE "0300"; errors 0x0201 LE "0102"
    ("NODE_STATUS", 0x090, "0225fb7b03000102",
     dict(node_id=2, cpu_load=37, temperature=-5, voltage=12.3, status=0x0003, errors=0x0201)),
    # yaw 0.5 rad * 8192 = 0x1000 BE; pitch -0.25 * 8192 = -2048 = 0xf800; roll 0.125 * 8192 = 0x0400
    ("IMU_DATA", 0x102, "1000f8000400", dict(yaw=0.5, pitch=-0.25, roll=0.125)),
    # x 0; y -1.0 rad/s * 4096 = 0xf000; z 0.25 * 4096 = 0x0400
    ("ANG_VEL_DATA", 0x106, "0000f0000400", dict(x_rate=0.0, y_rate=-1.0, z_rate=0.25)),
    # x 1.5 m/s^2 * 256 = 0x0180; y -0.5 * 256 = -128 = 0xff80; z 9.75 * 256 = 2496 = 0x09c0
    ("ACCEL_DATA", 0x107, "0180ff8009c0", dict(x_accel=1.5, y_accel=-0.5, z_accel=9.75)),
    # lat 0.5 rad * 2^29 = 2^28 = 0x10000000 BE; lon -2.0 * 2^29 = -2^30 = 0xc0000000
    ("GPS_POS_DATA", 0x108, "10000000c0000000", dict(latitude=0.5, longitude=-2.0)),
    # lat 0.25 * 2^29 = 0x08000000; lon -0.125 * 2^29 = -2^26 = 0xfc000000
    ("GPS_EST_POS_DATA", 0x109, "08000000fc000000", dict(latitude=0.25, longitude=-0.125)),
    # course 1.0 rad * 8192 = 0x2000; speed 2.5 m/s * 64 = 0x00a0; bearing -0.5 * 8192 = 0xf000; status 0x7e60
    ("GPS_VEL_DATA", 0x10A, "200000a0f0007e60",
     dict(course=1.0, speed=2.5, magnetic_bearing=-0.5, tokimec_status=0x7E60)),
    # torque 0, velocity 0, command RUN 0x2000, all BE
    ("ACS300_VEL_CMD", 0x300, "000000002000", dict(torque_feed_forward=0, velocity_command=0, command=0x2000)),
    # address CC 0x0105; throttle -300 = 0xfed4 BE
    ("ACS300_WR_PARAM", 0x301, "0105fed4", dict(address=0x0105, value=-300)),
    # data_a 1200 rpm = 0x04b0; data_b 0x0010; voltage 500 = 0x01f4; status STANDBY 0x4000, all BE
    ("ACS300_HEARTBEAT", 0x402, "04b0001001f44000", dict(data_a=1200, data_b=0x10, voltage=500, status=0x4000)),
]


def test_every_custom_frame_has_a_golden_vector():
    assert sorted(name for name, *_ in GOLDEN) == sorted(message_names())


@pytest.mark.parametrize("name,can_id,hex_data,values", GOLDEN, ids=[g[0] for g in GOLDEN])
def test_golden_decode(name, can_id, hex_data, values):
    msg = can.Message(arbitration_id=can_id, is_extended_id=False, data=bytes.fromhex(hex_data))
    decoded_name, fields = decode_custom(msg)
    assert decoded_name == name
    assert fields.keys() == values.keys()
    for key, expected in values.items():
        assert fields[key] == pytest.approx(expected), key


@pytest.mark.parametrize("name,can_id,hex_data,values", GOLDEN, ids=[g[0] for g in GOLDEN])
def test_golden_encode_byte_for_byte(name, can_id, hex_data, values):
    msg = encode_custom(name, **values)
    assert (msg.arbitration_id, msg.is_extended_id, msg.dlc) == (can_id, False, len(hex_data) // 2)
    assert bytes(msg.data).hex() == hex_data


def test_node_status_sentinels_decode_to_none_and_encode_back():
    # load 255, temperature 127 (0x7f), voltage 255: the firmware's "invalid" defaults (Node.c)
    msg = can.Message(arbitration_id=0x090, is_extended_id=False, data=bytes.fromhex("01ff7fff01000100"))
    _, fields = decode_custom(msg)
    assert fields == dict(node_id=1, cpu_load=None, temperature=None, voltage=None, status=1, errors=1)
    assert bytes(encode_custom("NODE_STATUS", **fields).data).hex() == "01ff7fff01000100"


def test_imu_values_round_to_the_nearest_step():
    _, fields = decode_custom(encode_custom("IMU_DATA", yaw=math.pi, pitch=0.0, roll=-math.pi))
    assert fields["yaw"] == pytest.approx(math.pi, abs=2 ** -14)
    assert fields["roll"] == pytest.approx(-math.pi, abs=2 ** -14)


@pytest.mark.parametrize("msg,reason", [
    (can.Message(arbitration_id=0x102, is_extended_id=False, data=b"\x00" * 5), "wrong_dlc"),
    (can.Message(arbitration_id=0x090, is_extended_id=False, data=b"\x00" * 7), "wrong_dlc"),
    (can.Message(arbitration_id=0x100, is_extended_id=False, data=b"\x00" * 6), "unknown_id"),
    (can.Message(arbitration_id=0x102, is_extended_id=True, data=b"\x00" * 6), "extended_id"),
    (can.Message(arbitration_id=0x102, is_extended_id=False, is_remote_frame=True, dlc=6), "remote_frame"),
    (can.Message(is_error_frame=True), "error_frame"),
])
def test_decode_refuses_with_reason(msg, reason):
    with pytest.raises(CanDecodeError) as info:
        decode_custom(msg)
    assert info.value.reason == reason


@pytest.mark.parametrize("name,signals,needle", [
    ("NO_SUCH_FRAME", {}, "unknown custom frame"),
    ("IMU_DATA", dict(yaw=0.0, pitch=0.0), "missing signals ['roll']"),
    ("IMU_DATA", dict(yaw=0.0, pitch=0.0, roll=0.0, heave=1.0), "unknown signals ['heave']"),
    ("IMU_DATA", dict(yaw=5.0, pitch=0.0, roll=0.0), "yaw"),
    ("IMU_DATA", dict(yaw=float("nan"), pitch=0.0, roll=0.0), "NaN"),
    ("IMU_DATA", dict(yaw=None, pitch=0.0, roll=0.0), "None cannot be sent"),
    ("RUDDER_SET_TX_RATE", dict(angle_rate=256, details_rate=1), "angle_rate"),
    ("NODE_STATUS", dict(node_id=1, cpu_load=10, temperature=20, voltage=25.5, status=0, errors=0),
     "voltage = 25.5 would be read as 'not available'"),
    ("NODE_STATUS", dict(node_id=1, cpu_load=10, temperature=127, voltage=12.0, status=0, errors=0),
     "temperature = 127 would be read as 'not available'"),
])
def test_encode_refuses_with_reason(name, signals, needle):
    with pytest.raises(CanEncodeError) as info:
        encode_custom(name, **signals)
    assert needle in str(info.value)


def _signal_values(message):
    """Hypothesis strategy of in-range SI values for every signal of a DBC message (sentinels excluded)."""
    strategies = {}
    for signal in message.signals:
        sentinel_raws = {int(raw) for raw in (signal.choices or {})}
        low, high = signal.conversion.scaled_to_raw(signal.minimum), signal.conversion.scaled_to_raw(signal.maximum)
        raw = st.integers(int(round(low)), int(round(high))).filter(lambda r, bad=sentinel_raws: r not in bad)
        strategies[signal.name] = raw.map(lambda r, c=signal.conversion: c.raw_to_scaled(r, decode_choices=False))
    return st.fixed_dictionaries(strategies)


@pytest.mark.parametrize("name", message_names())
def test_any_in_range_values_round_trip_exactly(name):
    @settings(max_examples=40, deadline=None)
    @given(_signal_values(database().get_message_by_name(name)))
    def round_trip(values):
        decoded_name, fields = decode_custom(encode_custom(name, **values))
        assert decoded_name == name
        assert fields == pytest.approx(values)

    round_trip()
