"""`PgnEncoder`'s direct canboat path gives exactly the frames of nmea2000's message encoder (the reference),
and values it does not take (bool, numpy scalars, labels, out of range) get the reference's result or refusal."""
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from nmea2000 import NMEA2000Field, NMEA2000Message, create_encoder
from nmea2000.input_formats import N2KFormat

from canbus.n2k import N2kEncodeError, PgnEncoder, encode_pgn, pgn_encoder

REFERENCE = create_encoder(N2KFormat.PYTHON_CAN, units="si")
LOOKUPS = {"directionOrder", "cogReference", "desiredMode", "actualMode", "reference", "source", "gnssType",
           "method", "integrity", "speedWaterReferencedType"}


def reference_frames(pgn: int, fields: dict, source: int) -> list[bytes]:
    encoder = PgnEncoder(pgn, source)
    message = NMEA2000Message(PGN=pgn, id=encoder._name, priority=encoder.priority, source=source, destination=255,
                              fields=[NMEA2000Field(id=k, raw_value=v) if k in LOOKUPS and isinstance(v, int)
                                      else NMEA2000Field(id=k, value=v) for k, v in fields.items()
                                      if v is not None and not (isinstance(v, float) and math.isnan(v))])
    return [(m.arbitration_id, bytes(m.data)) for m in REFERENCE.encode(message)]


CASES = [
    (127245, dict(instance=st.none(), directionOrder=st.integers(0, 7), angleOrder=st.floats(-3.2, 3.2),
                  position=st.one_of(st.none(), st.floats(-3.1, 3.1), st.just(math.nan)))),
    (129025, dict(latitude=st.floats(-91.0, 91.0), longitude=st.floats(-181.0, 181.0))),
    (129026, dict(sid=st.integers(0, 255), cogReference=st.integers(0, 3), cog=st.floats(0.0, 6.3),
                  sog=st.floats(-1.0, 700.0))),
    (129539, dict(sid=st.integers(0, 255), desiredMode=st.integers(0, 7), actualMode=st.integers(0, 7),
                  hdop=st.floats(0.0, 400.0), vdop=st.floats(0.0, 400.0))),
    (130306, dict(sid=st.integers(0, 255), windSpeed=st.floats(0.0, 700.0), windAngle=st.floats(0.0, 6.3),
                  reference=st.integers(0, 7))),
]


@pytest.mark.parametrize("pgn,strategies", CASES, ids=[str(c[0]) for c in CASES])
def test_direct_path_matches_the_message_encoder(pgn, strategies):
    @settings(max_examples=60, deadline=None)
    @given(st.fixed_dictionaries(strategies))
    def same(fields):
        try:
            expected = reference_frames(pgn, fields, 5)
        except ValueError as exc:
            with pytest.raises(N2kEncodeError) as info:
                encode_pgn(pgn, fields, source=5)
            assert str(exc) in str(info.value)
            return
        assert [(m.arbitration_id, bytes(m.data)) for m in encode_pgn(pgn, fields, source=5)] == expected
    same()


def test_fast_packet_matches_the_message_encoder_but_for_the_sequence_id():
    fields = dict(sid=1, date=20435, time=43200.25, latitude=36.96, longitude=-122.0, altitude=3.5, gnssType=0,
                  method=1, integrity=0, numberOfSvs=9, hdop=0.9, pdop=1.7, geoidalSeparation=-33.0)
    ours = [bytes(m.data) for m in encode_pgn(129029, fields, source=5)]
    reference = [payload for _id, payload in reference_frames(129029, fields, 5)]
    assert [frame[1:] for frame in ours] == [frame[1:] for frame in reference]
    assert [frame[0] & 0x1F for frame in ours] == [frame[0] & 0x1F for frame in reference]  # frame counters


@pytest.mark.parametrize("value", [np.float64(0.25), 1])
def test_values_outside_plain_float_take_the_message_path_with_the_same_bytes(value):
    assert bytes(encode_pgn(127245, dict(angleOrder=value), source=1)[0].data) == \
        reference_frames(127245, dict(angleOrder=float(value)), 1)[0][1]


def test_bool_is_refused_like_the_message_encoder():
    with pytest.raises(N2kEncodeError, match="must be a number"):
        encode_pgn(127245, dict(angleOrder=True), source=1)


def test_encoder_is_shared_and_stamps_frames():
    encoder = pgn_encoder(129025, 5)
    assert pgn_encoder(129025, 5) is encoder
    (frame,) = encoder.encode(dict(latitude=1.0, longitude=2.0), timestamp=12.5)
    assert frame.timestamp == 12.5 and frame.is_extended_id and not frame.is_rx


def test_header_is_refused_once_at_construction():
    with pytest.raises(N2kEncodeError, match="source address"):
        PgnEncoder(129025, 254)


@pytest.mark.parametrize("code", [-1, 8, 300, 2**64])
def test_lookup_codes_outside_the_wire_bits_give_the_message_encoders_result(code):
    fields = dict(directionOrder=code, angleOrder=0.1)
    try:
        expected = reference_frames(127245, fields, 1)
    except ValueError as exc:
        with pytest.raises(N2kEncodeError) as info:
            encode_pgn(127245, fields, source=1)
        assert str(exc) in str(info.value)
        return
    assert [(m.arbitration_id, bytes(m.data)) for m in encode_pgn(127245, fields, source=1)] == expected
