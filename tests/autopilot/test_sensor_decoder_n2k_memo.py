"""The core's decoder reuses the decode of a repeated single-frame PGN, never of a fast packet, and a refused
N2K frame is still counted each time."""
import can

from autopilot.sensing.decoding import SensorDecoder
from canbus.frames import BusDecoder
from canbus.n2k import encode_pgn


def rudder_angle(position: float) -> can.Message:
    (frame,) = encode_pgn(127245, dict(instance=None, directionOrder=0, angleOrder=None, position=position), source=2)
    return frame


def test_repeated_single_frame_pgn_gives_the_same_values_as_the_bus_decoder():
    decoder, reference = SensorDecoder(), BusDecoder()
    first = decoder.decode(rudder_angle(0.1))
    again = decoder.decode(rudder_angle(0.1))
    assert again is first and again.fields == reference.decode(rudder_angle(0.1)).fields
    moved = decoder.decode(rudder_angle(-0.2))
    assert moved.fields["position"] == reference.decode(rudder_angle(-0.2)).fields["position"] == -0.2


def test_fast_packets_are_reassembled_every_time():
    decoder = SensorDecoder()
    fields = dict(sid=1, latitude=1.0, longitude=2.0, numberOfSvs=7)
    for _ in range(2):
        frames = encode_pgn(129029, fields, source=5)
        decoded = [decoder.decode(f) for f in frames]
        assert decoded[:-1] == [None] * (len(frames) - 1)
        assert decoded[-1].fields["numberOfSvs"] == 7


def test_refused_single_frame_pgn_is_counted_each_time():
    decoder = SensorDecoder()
    short = can.Message(arbitration_id=rudder_angle(0.1).arbitration_id, is_extended_id=True, data=b"\x00\x01")
    assert decoder.decode(short) is None and decoder.decode(short) is None
    assert decoder.rejected["wrong_dlc"] == 2
