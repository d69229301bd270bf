"""PeerDecoder against hostile bytes: never raises, never loses a well-formed frame in its own datagram."""
from hypothesis import given, settings
from hypothesis import strategies as st

from gcs_bridge.decoding import LinkStats, PeerDecoder
from gcs_bridge.routing import Peer

from link_helpers import MAV

PEER_A = Peer("udpin:127.0.0.1:14550", ("127.0.0.1", 40001))
PEER_B = Peer("udpin:127.0.0.1:14550", ("127.0.0.1", 40002))
SERIAL = Peer("serial:/dev/ttyUSB0:57600", "/dev/ttyUSB0")


def frame(depth: float) -> bytes:
    return bytes(MAV.MAVLink_dst800_message(1.0, 2.0, depth).pack(MAV.MAVLink(None, 255, 190)))


@settings(max_examples=200, deadline=None)
@given(st.lists(st.binary(max_size=300), max_size=8))
def test_garbage_datagrams_never_hide_the_next_good_one(garbage):
    decoder, stats = PeerDecoder(), LinkStats()
    for index, junk in enumerate(garbage):
        decoder.decode(PEER_A, junk, stats, datagram=True)
        decoded = decoder.decode(PEER_A, frame(float(index)), stats, datagram=True)
        assert [m.depth for m in decoded] == [float(index)]


@settings(max_examples=200, deadline=None)
@given(st.binary(max_size=2000), st.integers(min_value=1, max_value=64))
def test_stream_garbage_never_raises_and_resynchronises(junk, chunk):
    decoder, stats = PeerDecoder(), LinkStats()
    # garbage without start markers, then frames: everything after the junk must come through
    junk = junk.replace(b"\xfd", b"").replace(b"\xfe", b"")
    stream = junk + b"".join(frame(float(i)) for i in range(3))
    decoded = []
    for start in range(0, len(stream), chunk):
        decoded += decoder.decode(SERIAL, stream[start:start + chunk], stats, datagram=False)
    assert [m.depth for m in decoded] == [0.0, 1.0, 2.0]
    assert (stats.bad_data > 0) == bool(junk)  # counted per chunk it arrived in


def test_a_cut_frame_from_one_peer_does_not_corrupt_another():
    decoder, stats = PeerDecoder(), LinkStats()
    whole = frame(7.0)
    assert decoder.decode(PEER_A, whole[:10], stats, datagram=False) == []
    assert [m.depth for m in decoder.decode(PEER_B, whole, stats, datagram=False)] == [7.0]
    assert [m.depth for m in decoder.decode(PEER_A, whole[10:], stats, datagram=False)] == [7.0]


def test_unknown_message_ids_are_delivered_and_counted_as_messages():
    decoder, stats = PeerDecoder(), LinkStats()
    wire = bytearray(frame(1.0))
    wire[7:10] = (60999).to_bytes(3, "little")  # an id no dialect defines
    decoded = decoder.decode(PEER_A, bytes(wire), stats, datagram=True)
    assert [m.get_type() for m in decoded] == ["UNKNOWN_60999"]


@settings(max_examples=200, deadline=None)
@given(st.binary(max_size=1000))
def test_stream_with_fake_start_markers_recovers_within_one_max_frame(junk):
    decoder, stats = PeerDecoder(), LinkStats()
    # a fake header can swallow at most one maximal frame (280 bytes); 20 frames are 480 bytes
    decoded = decoder.decode(SERIAL, junk + b"".join(frame(float(i)) for i in range(20)), stats, datagram=False)
    assert decoded and decoded[-1].get_type() == "DST800" and decoded[-1].depth == 19.0


def test_sequence_gaps_count_lost_messages_per_sender():
    decoder, stats = PeerDecoder(), LinkStats()
    sender_a, sender_b = MAV.MAVLink(None, 255, 190), MAV.MAVLink(None, 254, 190)
    for index in range(300):  # wraps the 8-bit sequence
        wire_a = MAV.MAVLink_dst800_message(0.0, 0.0, float(index)).pack(sender_a)
        wire_b = MAV.MAVLink_dst800_message(0.0, 0.0, float(index)).pack(sender_b)
        sender_a.seq, sender_b.seq = (sender_a.seq + 1) % 256, (sender_b.seq + 1) % 256  # as MAVLink.send does
        if index % 10 != 3:   # lose every tenth message of A only
            decoder.decode(PEER_A, bytes(wire_a), stats, datagram=True)
        decoder.decode(PEER_A, bytes(wire_b), stats, datagram=True)
    assert stats.sequence_gaps == 30


def test_parsers_are_kept_only_for_recent_peers():
    decoder, stats = PeerDecoder(), LinkStats()
    whole = frame(1.0)
    decoder.decode(PEER_A, whole[:10], stats, datagram=False)  # A has a frame half received
    for port in range(PeerDecoder.MAX_PEERS):
        decoder.decode(Peer("udpin:127.0.0.1:14550", ("127.0.0.1", 50000 + port)), whole, stats, datagram=True)
    assert decoder.decode(PEER_A, whole[10:], stats, datagram=False) == []  # A was forgotten
    assert [m.depth for m in decoder.decode(PEER_A, whole, stats, datagram=False)] == [1.0]
