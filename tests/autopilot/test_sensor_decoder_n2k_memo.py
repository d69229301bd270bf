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


def test_frames_of_several_nodes_sharing_an_id_each_reuse_their_decode():
    from canbus.custom import encode_custom

    def status(node: int, voltage: float) -> can.Message:
        return encode_custom("NODE_STATUS", node_id=node, cpu_load=20, temperature=30, voltage=voltage,
                             status=1, errors=0)

    decoder, reference = SensorDecoder(), BusDecoder()
    first = {node: decoder.decode(status(node, 12.0)) for node in (2, 3, 4)}
    for node in (2, 3, 4, 2, 3, 4):            # the nodes' 0x090 frames take turns on the bus
        again = decoder.decode(status(node, 12.0))
        assert again is first[node] and again.fields == reference.decode(status(node, 12.0)).fields
    for step in range(20):                    # a changing reading keeps decoding right past the memo's size
        voltage = 11.0 + step / 10
        assert decoder.decode(status(2, voltage)).fields == reference.decode(status(2, voltage)).fields
    assert not decoder.rejected
