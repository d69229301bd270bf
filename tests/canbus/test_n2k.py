"""Golden vectors for the NMEA 2000 PGNs, written byte by byte from the 2015 firmware's layouts and canboat's
field layout (all fields little-endian). Reserved bits are written as canboat writes them: all ones."""
import can
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from canbus.n2k import DEFAULT_PRIORITY, SUPPORTED_PGNS, N2kEncodeError, N2kReceiver, can_id, encode_pgn

# (pgn, source, 29-bit id, data hex, fields)
SINGLE_FRAME = [
    # sid 1; source GPS 0 in the low nibble, reserved high nibble ones = 0xf0; date 20435 d (2025-12-13) =
    # 0x4fd3 LE "d34f"; time 43200.25 s = 432002500 * 1e-4 s = 0x19bfd5c4 LE "c4d5bf19".
    # id: prio 3 << 26 | PGN 0x1f010 << 8 | source 5 = 0x0df01005
    (126992, 5, 0x0DF01005, "01f0d34fc4d5bf19", dict(sid=1, source=0, date=20435, time=43200.25)),
    # Primary's command (firmware example id 0x09F10D01): instance 0; direction order 0 in bits 0-2, reserved ones
    # = 0xf8; order 0.1 rad = 1000 = 0x03e8 LE "e803"; position not available 0x7fff LE "ff7f"; reserved "ffff"
    (127245, 1, 0x09F10D01, "00f8e803ff7fffff", dict(instance=0, directionOrder=0, angleOrder=0.1, position=None)),
    # Rudder node's angle (id 0x09F10D02): instance 255 (n/a); order n/a; position -0.05 rad = -500 = 0xfe0c LE
    (127245, 2, 0x09F10D02, "fff8ff7f0cfeffff", dict(instance=None, directionOrder=0, angleOrder=None, position=-0.05)),
    # Power node: instance 0; 12.5 V = 1250 = 0x04e2 LE; 3.2 A = 32 = 0x0020 LE; temperature n/a 0xffff; sid 7.
    # id: prio 3 | PGN 0x1f214 | source 4 = 0x0df21404
    (127508, 4, 0x0DF21404, "00e2042000ffff07", dict(instance=0, voltage=12.5, current=3.2, temperature=None, sid=7)),
    # sid 0; water 1.8 m/s = 180 = 0x00b4 LE; ground n/a 0xffff; type 0 paddle wheel; direction n/a + reserved = 0xffff
    (128259, 5, 0x0DF50305, "00b400ffff00ffff",
     dict(sid=0, speedWaterReferenced=1.8, speedGroundReferenced=None, speedWaterReferencedType=0)),
    # sid 0; depth 12.34 m = 1234 = 0x000004d2 LE; offset 0.5 m = 500 (canboat: 0.001 m) = 0x01f4 LE; range n/a 0xff
    (128267, 5, 0x0DF50B05, "00d2040000f401ff", dict(sid=0, depth=12.34, offset=0.5, range=None)),
    # lat 36.9637650 deg = 369637650 = 0x16083912 LE "12390816"; lon -122.0019100 = -1220019100 = 0xb747fc64 LE.
    # id: prio 2 | PGN 0x1f801 | source 5 = 0x09f80105
    (129025, 5, 0x09F80105, "1239081664fc47b7", dict(latitude=36.963765, longitude=-122.00191)),
    # sid 0; COG reference 0 (true) + reserved ones = 0xfc; COG 1.5708 rad = 15708 = 0x3d5c LE; SOG 2 m/s = 200 = 0x00c8
    (129026, 5, 0x09F80205, "00fc5c3dc800ffff", dict(sid=0, cogReference=0, cog=1.5708, sog=2.0)),
    # sid 0; desired 3D (2) bits 0-2, actual 3D (2) bits 3-5, reserved ones = 0b11_010_010 = 0xd2;
    # HDOP 1.00 = 100 = 0x0064 LE; VDOP 1.50 = 150 = 0x0096 LE; TDOP n/a (signed) = 0x7fff LE "ff7f"
    (129539, 5, 0x09FA0305, "00d264009600ff7f", dict(sid=0, desiredMode=2, actualMode=2, hdop=1.0, vdop=1.5, tdop=None)),
    # sid 0; wind 5.5 m/s = 550 = 0x0226 LE; angle 3.1416 rad = 31416 = 0x7ab8 LE; reference 2 (apparent) + ones = 0xfa
    (130306, 5, 0x09FD0205, "002602b87afaffff", dict(sid=0, windSpeed=5.5, windAngle=3.1416, reference=2)),
    # sid 0; water 288.15 K = 28815 = 0x708f LE; air 293.15 K = 29315 = 0x7283 LE; 101300 Pa = 1013 hPa = 0x03f5
    # LE; reserved 0xff. id: prio 5 | PGN 0x1fd06 | source 5 = 0x15fd0605
    (130310, 5, 0x15FD0605, "008f708372f503ff",
     dict(sid=0, waterTemperature=288.15, outsideAmbientAirTemperature=293.15, atmosphericPressure=101300)),
    # sid 0; temperature source 1 (outside) bits 0-5, humidity source 1 (outside) bits 6-7 = 0x41;
    # 293.15 K = 0x7283 LE; humidity 0.55 / 4e-5 = 13750 = 0x35b6 LE; 1013 hPa = 0x03f5 LE
    (130311, 5, 0x09FD0705, "00418372b635f503",
     dict(sid=0, temperatureSource=1, humiditySource=1, temperature=293.15, humidity=0.55, atmosphericPressure=101300)),
]

# 129029 from the GPS (source 5), 43 bytes: sid 1 | date 0x4fd3 | time 0x19bfd5c4 | lat 36.963765 deg * 1e16 int64 |
# lon -122.00191 * 1e16 | altitude 3.5 m = 3500000 um int64 | type GPS 0 + method 1 (GNSS fix) << 4 = 0x10 |
# integrity 0 + reserved ones = 0xfc | 9 satellites | HDOP 0.80 = 0x0050 | PDOP 1.50 = 0x0096 |
# geoidal separation -30.50 m = -3050 = 0xfffff416 | 0 reference stations. All LE.
GNSS_PAYLOAD = bytes.fromhex(
    "01" "d34f" "c4d5bf19" "0034dcf77b372105" "00e84ead179f11ef" "e067350000000000" "10" "fc" "09" "5000" "9600"
    "16f4ffff" "00"
)
GNSS_FIELDS = dict(sid=1, date=20435, time=43200.25, latitude=36.963765, longitude=-122.00191, altitude=3.5,
                   gnssType=0, method=1, integrity=0, numberOfSvs=9, hdop=0.8, pdop=1.5, geoidalSeparation=-30.5,
                   referenceStations=0)


def fast_frames(payload: bytes, sequence: int = 0) -> list[bytes]:
    """Fast-packet frames by the firmware rule: [seq<<5][len][6 bytes], then [seq<<5 | n][7 bytes], 0xff pad."""
    first = bytes([sequence << 5, len(payload)]) + payload[:6]
    rest = payload[6:]
    frames = [first] + [bytes([sequence << 5 | n + 1]) + rest[i:i + 7] for n, i in enumerate(range(0, len(rest), 7))]
    return [f.ljust(8, b"\xff") for f in frames]


def ext(arbitration_id: int, data: bytes) -> can.Message:
    return can.Message(arbitration_id=arbitration_id, is_extended_id=True, data=data)


def assert_fields(actual: dict, expected: dict) -> None:
    for key, value in expected.items():
        assert actual[key] == (None if value is None else pytest.approx(value, abs=1e-9)), key


def test_every_supported_pgn_has_a_golden_vector():
    golden = {g[0] for g in SINGLE_FRAME} | {129029, 127173}
    assert golden == set(SUPPORTED_PGNS)


@pytest.mark.parametrize("pgn,source,arbitration_id,hex_data,fields", SINGLE_FRAME, ids=[str(g[0]) for g in SINGLE_FRAME])
def test_single_frame_golden_decode(pgn, source, arbitration_id, hex_data, fields):
    decoded = N2kReceiver().feed(ext(arbitration_id, bytes.fromhex(hex_data)))
    assert (decoded.pgn, decoded.source, decoded.priority) == (pgn, source, DEFAULT_PRIORITY[pgn])
    assert_fields(decoded.fields, fields)
    assert not any(key.startswith("reserved") for key in decoded.fields)


@pytest.mark.parametrize("pgn,source,arbitration_id,hex_data,fields", SINGLE_FRAME, ids=[str(g[0]) for g in SINGLE_FRAME])
def test_single_frame_golden_encode_byte_for_byte(pgn, source, arbitration_id, hex_data, fields):
    (frame,) = encode_pgn(pgn, fields, source=source)
    assert frame.is_extended_id and frame.arbitration_id == arbitration_id
    assert bytes(frame.data).hex() == hex_data


def test_gnss_position_fast_packet_golden():
    arbitration_id = can_id(3, 129029, 5)
    assert arbitration_id == 0x0DF80505
    receiver = N2kReceiver()
    results = [receiver.feed(ext(arbitration_id, data)) for data in fast_frames(GNSS_PAYLOAD)]
    assert len(results) == 7 and results[:-1] == [None] * 6
    assert_fields(results[-1].fields, GNSS_FIELDS)

    frames = encode_pgn(129029, GNSS_FIELDS, source=5)
    sequence = frames[0].data[0] >> 5  # the encoder's rolling sequence id
    assert [bytes(f.data) for f in frames] == fast_frames(GNSS_PAYLOAD, sequence)
    assert {f.arbitration_id for f in frames} == {arbitration_id}


def test_fast_packets_from_two_sources_interleaved():
    receiver = N2kReceiver()
    a = fast_frames(GNSS_PAYLOAD, sequence=1)
    b = fast_frames(GNSS_PAYLOAD, sequence=1)
    done = []
    for frame_a, frame_b in zip(a, b):
        for source, data in ((10, frame_a), (11, frame_b)):
            decoded = receiver.feed(ext(can_id(3, 129029, source), data))
            if decoded is not None:
                done.append(decoded.source)
    assert done == [10, 11]


@pytest.mark.parametrize("lost", range(1, 7))
def test_lost_fast_packet_frame_yields_nothing_and_is_named(lost):
    receiver = N2kReceiver()
    frames = fast_frames(GNSS_PAYLOAD)
    results, reasons = [], []
    for index, data in enumerate(frames):
        if index == lost:
            continue
        results.append(receiver.feed(ext(can_id(3, 129029, 5), data)))
        reasons.append(receiver.last_rejection)
    assert results == [None] * 6
    if lost < 6:
        assert "fast_packet_lost_frame" in reasons
    # the packet after a loss of its last frame supersedes it and is reported as incomplete
    for data in frames:
        decoded = receiver.feed(ext(can_id(3, 129029, 5), data))
        if data is frames[0] and lost == 6:
            assert receiver.last_rejection == "fast_packet_incomplete"
    assert decoded is not None and decoded.fields["numberOfSvs"] == 9


@pytest.mark.parametrize("msg,reason", [
    (ext(0x09F80105, bytes.fromhex("12390816")), "wrong_dlc"),  # truncated single-frame 129025
    (ext(can_id(6, 60928, 5), bytes(8)), "unsupported_pgn"),  # address claim: not part of the contract
    (can.Message(arbitration_id=0x102, is_extended_id=False, data=bytes(6)), "not_extended_id"),
    (ext(can_id(3, 129029, 5), bytes.fromhex("21ffffffffffffff")), "fast_packet_orphan_frame"),
    (ext(can_id(3, 129029, 5), bytes.fromhex("00")), "fast_packet_truncated"),
    (ext(can_id(3, 129029, 5), bytes.fromhex("00e0ffffffffffff")), "fast_packet_bad_length"),  # 224 > 223 bytes
])
def test_receiver_refuses_with_reason(msg, reason):
    receiver = N2kReceiver()
    assert receiver.feed(msg) is None
    assert receiver.last_rejection == reason


@pytest.mark.parametrize("pgn,fields,source,needle", [
    (130311, dict(humidity=55.0), 5, "outside its range"),  # humidity is a ratio in SI
    (129025, dict(latitude=1.0, heading=2.0), 5, "no fields ['heading']"),
    (127251, dict(rate=0.1), 5, "not one SeaSlug uses"),
    (129025, dict(latitude=1.0), 254, "source address"),
])
def test_encode_refuses_with_reason(pgn, fields, source, needle):
    with pytest.raises(N2kEncodeError) as info:
        encode_pgn(pgn, fields, source=source)
    assert needle in str(info.value)


def test_nan_and_none_are_sent_as_not_available():
    (frame,) = encode_pgn(127245, dict(instance=0, directionOrder=0, angleOrder=float("nan")), source=1)
    assert bytes(frame.data)[2:4] == b"\xff\x7f"  # the firmware also writes NaN as 0x7fff


def test_explicit_priority_and_destination_in_the_id():
    (frame,) = encode_pgn(127245, dict(position=0.0), source=2, priority=6)
    assert frame.arbitration_id == 0x19F10D02
    # 59904 ISO request is PDU1 (PF 0xea < 240): the destination replaces the PS byte
    assert can_id(6, 59904, 1, destination=0x22) == 0x18EA2201


ROUND_TRIP_CASES = [
    # (pgn, {field: (low, high, resolution)}) ranges well inside canboat's, resolutions from its database
    (127245, dict(angleOrder=(-3.0, 3.0, 1e-4), position=(-3.0, 3.0, 1e-4))),
    (129025, dict(latitude=(-90.0, 90.0, 1e-7), longitude=(-180.0, 180.0, 1e-7))),
    (129026, dict(cog=(0.0, 6.28, 1e-4), sog=(0.0, 600.0, 1e-2))),
    (130306, dict(windSpeed=(0.0, 600.0, 1e-2), windAngle=(0.0, 6.28, 1e-4))),
    (127508, dict(voltage=(0.0, 300.0, 1e-2), current=(-3000.0, 3000.0, 1e-1))),
]


@pytest.mark.parametrize("pgn,ranges", ROUND_TRIP_CASES, ids=[str(c[0]) for c in ROUND_TRIP_CASES])
def test_values_round_trip_within_half_a_step(pgn, ranges):
    @settings(max_examples=40, deadline=None)
    @given(st.fixed_dictionaries({k: st.floats(lo, hi) for k, (lo, hi, _) in ranges.items()}))
    def round_trip(values):
        receiver = N2kReceiver()
        (decoded,) = [d for d in (receiver.feed(f) for f in encode_pgn(pgn, values, source=7)) if d]
        for key, value in values.items():
            assert abs(decoded.fields[key] - value) <= ranges[key][2] / 2 + 1e-9, key

    round_trip()
