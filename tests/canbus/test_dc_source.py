"""PGN 127173 DC source status (not in canboat): golden frames from the 2015 firmware's layout."""
import can
import pytest
from nmea2000 import _canboat

from canbus import dc_source
from canbus.fast_packet import FastPacketAssembler, fragment
from canbus.n2k import N2kEncodeError, N2kReceiver, can_id, encode_pgn

# sid 0 | DC source 21 (solar array 1) = 0x15 | 48.25 V = 48250 mV = 0x0000bc7a LE "7abc0000" |
# -1.5 A = -1500 mA = 0xfffffa24 LE "24faffff" | 11 reserved bytes 0xff  -> 21 bytes
PAYLOAD = bytes.fromhex("00" "15" "7abc0000" "24faffff") + b"\xff" * 11
# Fast packet, sequence 0: [0x00][0x15 = 21 bytes][payload 0-5], [0x01][6-12], [0x02][13-19], [0x03][20] + pad
FRAMES = [bytes.fromhex(h) for h in ("0015" "00157abc0000", "01" "24faffffffffff", "02" "ffffffffffffff",
                                     "03" "ff" "ffffffffffff")]
FIELDS = dict(sid=0, sourceId=21, voltage=48.25, current=-1.5)
# prio 6 << 26 | PGN 0x1f0c5 (PDU2) << 8 | source 40
ARBITRATION_ID = 0x19F0C528


def test_id_of_dc_source_status():
    assert can_id(6, dc_source.PGN, 40) == ARBITRATION_ID


def test_payload_golden_both_ways():
    assert dc_source.encode_payload(FIELDS) == PAYLOAD
    assert dc_source.decode_payload(PAYLOAD) == FIELDS


def test_frames_golden_decode():
    receiver = N2kReceiver()
    results = [receiver.feed(can.Message(arbitration_id=ARBITRATION_ID, is_extended_id=True, data=f)) for f in FRAMES]
    assert results[:3] == [None] * 3
    assert (results[3].pgn, results[3].name, results[3].source, results[3].priority) == (127173, "dcSourceStatus", 40, 6)
    assert results[3].fields == FIELDS


def test_frames_golden_encode():
    frames = encode_pgn(127173, FIELDS, source=40)
    sequence = frames[0].data[0] >> 5
    assert [bytes(f.data) for f in frames] == fragment(PAYLOAD, sequence)
    assert [bytes(f.data)[1:] for f in frames] == [f[1:] for f in FRAMES]
    assert {(f.arbitration_id, f.is_extended_id) for f in frames} == {(ARBITRATION_ID, True)}


def test_fragmenter_agrees_with_the_nmea2000_package():
    for length in (1, 6, 7, 13, 21, 43, 223):
        payload = bytes(range(length))
        assert fragment(payload, 5) == _canboat.fast_packet_fragment(5, payload)


def test_not_available_values():
    payload = dc_source.encode_payload(dict(sourceId=21))
    assert payload[:10] == bytes.fromhex("ff15ffffff7fffffff7f")
    assert dc_source.decode_payload(payload) == dict(sid=None, sourceId=21, voltage=None, current=None)


@pytest.mark.parametrize("fields,needle", [
    (dict(voltage=3e6), "voltage"),
    (dict(sourceId=300), "sourceId"),
    (dict(power=1.0), "has no fields ['power']"),
])
def test_encode_refusals(fields, needle):
    with pytest.raises(N2kEncodeError) as info:
        encode_pgn(127173, fields, source=40)
    assert needle in str(info.value)


def test_lost_frame_yields_nothing():
    receiver = N2kReceiver()
    msgs = [can.Message(arbitration_id=ARBITRATION_ID, is_extended_id=True, data=f) for f in FRAMES]
    assert [receiver.feed(m) for m in (msgs[0], msgs[2], msgs[3])] == [None, None, None]


def test_assembler_states():
    assembler = FastPacketAssembler()
    assert assembler.push(1, 1, FRAMES[0]).rejection is None
    # a frame of another sequence id in the middle breaks the packet
    assert assembler.push(1, 1, bytes([0x21]) + FRAMES[1][1:]).rejection == "fast_packet_lost_frame"
    assert assembler.push(1, 1, FRAMES[2]).rejection == "fast_packet_orphan_frame"
    assert assembler.push(1, 1, FRAMES[0]).rejection is None
    assert assembler.push(1, 1, FRAMES[1][:4]).rejection == "fast_packet_truncated"
    # a one-frame packet superseding an unfinished one completes and names the loss
    assert assembler.push(1, 1, FRAMES[0]).rejection is None
    result = assembler.push(1, 1, bytes.fromhex("2003aabbccffffff"))
    assert (result.payload, result.rejection) == (bytes.fromhex("aabbcc"), "fast_packet_incomplete")
