"""The plant's custom-frame encoder gives exactly the bytes of canbus.encode_custom (the DBC via cantools)."""
import pytest
from hypothesis import given, settings, strategies as st

from canbus.custom import database, encode_custom, message_names
from sim.frames import CustomFrame


def _signal_values(message):
    """Any in-range measurement (the 'not available' codes are not measurements)."""
    def value(signal):
        reserved = {raw for raw, label in (signal.choices or {}).items() if str(label) == "NOT_AVAILABLE"}
        raw = st.integers(int(signal.conversion.numeric_scaled_to_raw(signal.minimum)),
                          int(signal.conversion.numeric_scaled_to_raw(signal.maximum)))
        return raw.filter(lambda r: r not in reserved).map(
            lambda r: signal.conversion.raw_to_scaled(r, decode_choices=False))
    return st.fixed_dictionaries({s.name: value(s) for s in message.signals})


@pytest.mark.parametrize("name", message_names())
@settings(max_examples=60, deadline=None)
@given(data=st.data())
def test_custom_frame_matches_encode_custom(name, data):
    message = database().get_message_by_name(name)
    values = data.draw(_signal_values(message))
    frame = CustomFrame(name, **{s.name: 0 for s in message.signals})
    expected = encode_custom(name, **values)
    built = frame.build(1.5, **values)
    assert bytes(built.data) == bytes(expected.data)
    assert (built.arbitration_id, built.is_extended_id, built.timestamp) == (expected.arbitration_id, False, 1.5)


def test_out_of_range_values_saturate():
    frame = CustomFrame("IMU_DATA", yaw=0.0, pitch=0.0, roll=0.0)
    data = frame.payload(yaw=100.0, pitch=-100.0, roll=0.0)
    assert data == bytes([0x7F, 0xFF, 0x80, 0x00, 0x00, 0x00])
