"""`N2kReceiver.feed_fields` is `feed` without the DecodedPgn: same header, fields and refusals."""
import can

from canbus.n2k import N2kReceiver, can_id, encode_pgn


def test_feed_fields_matches_feed_for_single_frames_and_fast_packets():
    frames = encode_pgn(129025, dict(latitude=36.9, longitude=-122.0), source=5) + \
        encode_pgn(129029, dict(sid=1, latitude=1.0, longitude=2.0, numberOfSvs=7), source=5)
    by_feed, by_fields = N2kReceiver(), N2kReceiver()
    for frame in frames:
        decoded, found = by_feed.feed(frame), by_fields.feed_fields(frame)
        assert (decoded is None) == (found is None)
        if decoded is not None:
            assert found == (decoded.pgn, decoded.source, decoded.priority, decoded.destination, decoded.fields)
    assert found[0] == 129029 and found[4]["numberOfSvs"] == 7


def test_feed_fields_refuses_with_the_same_reason():
    receiver = N2kReceiver()
    short = can.Message(arbitration_id=can_id(2, 129025, 5), is_extended_id=True, data=b"\x00\x01")
    assert receiver.feed_fields(short) is None and receiver.last_rejection == "wrong_dlc"
