"""BusDecoder: every frame on the bus decodes or is refused with a counted reason; nothing raises."""
import can
from hypothesis import given, settings
from hypothesis import strategies as st

from canbus.custom import encode_custom
from canbus.frames import BusDecoder, Decoded
from canbus.n2k import can_id, encode_pgn


def test_custom_and_n2k_frames_decode_with_names_and_timestamps():
    seen = []
    decoder = BusDecoder()
    imu = encode_custom("IMU_DATA", yaw=0.5, pitch=0.0, roll=0.0)
    imu.timestamp = 12.5
    status = encode_custom("NODE_STATUS", node_id=2, cpu_load=10, temperature=20, voltage=12.0, status=1, errors=0)
    (fix,) = encode_pgn(129025, dict(latitude=36.96, longitude=-122.0), source=5)
    fix.timestamp = 13.0
    for msg in (imu, status, fix):
        seen.append(decoder.decode(msg))
    assert seen[0] == Decoded(name="IMU_DATA", can_id=0x102, pgn=None, source=None,
                              fields=dict(yaw=0.5, pitch=0.0, roll=0.0), timestamp=12.5)
    assert (seen[1].name, seen[1].source) == ("NODE_STATUS", 2)
    assert (seen[2].name, seen[2].pgn, seen[2].pgn_name, seen[2].source, seen[2].priority, seen[2].timestamp) == (
        "PGN129025", 129025, "positionRapidUpdate", 5, 2, 13.0)
    assert seen[2].fields["latitude"] == 36.96
    assert not decoder.rejected


def test_fast_packet_decoded_once_complete():
    decoder = BusDecoder()
    frames = encode_pgn(129029, dict(sid=1, latitude=1.0, longitude=2.0, numberOfSvs=7), source=5)
    results = [decoder.decode(f) for f in frames]
    assert results[:-1] == [None] * (len(frames) - 1)
    assert results[-1].name == "PGN129029" and results[-1].fields["numberOfSvs"] == 7
    assert not decoder.rejected


def test_refusals_are_counted_by_reason_and_reported():
    reported = []
    decoder = BusDecoder(on_reject=lambda msg, reason: reported.append((msg.arbitration_id, reason)))
    frames = encode_pgn(129029, dict(sid=1, latitude=1.0, longitude=2.0), source=5)
    bad = [
        can.Message(is_error_frame=True, arbitration_id=0x20000004),
        can.Message(arbitration_id=0x102, is_extended_id=False, is_remote_frame=True, dlc=6),
        can.Message(arbitration_id=0x7FF, is_extended_id=False, data=b"\x01"),
        can.Message(arbitration_id=0x102, is_extended_id=False, data=b"\x01\x02"),
        can.Message(arbitration_id=can_id(2, 129025, 5), is_extended_id=True, data=b"\x01\x02"),
        can.Message(arbitration_id=can_id(6, 60928, 5), is_extended_id=True, data=bytes(8)),
        frames[0], frames[2],  # frame 1 lost
    ]
    assert [decoder.decode(msg) for msg in bad] == [None] * len(bad)
    assert decoder.rejected == {"error_frame": 1, "remote_frame": 1, "unknown_id": 1, "wrong_dlc": 2,
                                "unsupported_pgn": 1, "fast_packet_lost_frame": 1}
    assert reported[2] == (0x7FF, "unknown_id")


frames = st.builds(
    lambda ext, ident, data, remote, error: can.Message(
        arbitration_id=ident if ext else ident & 0x7FF, is_extended_id=ext, data=b"" if remote else data,
        dlc=len(data), is_remote_frame=remote, is_error_frame=error),
    st.booleans(),
    st.one_of(st.integers(0, 0x1FFFFFFF), st.sampled_from([0x080, 0x090, 0x102, 0x10A, 0x300, 0x402,
                                                           can_id(3, 129029, 5), can_id(6, 127173, 40),
                                                           can_id(2, 129025, 5), can_id(2, 127245, 2)])),
    st.binary(min_size=0, max_size=8),
    st.booleans(),
    st.booleans(),
)


@settings(max_examples=300, deadline=None)
@given(st.lists(frames, min_size=1, max_size=30))
def test_random_frames_never_raise(msgs):
    decoder = BusDecoder()
    for msg in msgs:
        result = decoder.decode(msg)
        assert result is None or isinstance(result, Decoded)
    assert "internal_error" not in decoder.rejected
