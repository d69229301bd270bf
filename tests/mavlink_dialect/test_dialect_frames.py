"""Frame classes and *_INT scaling."""
import math

import pytest

import mavlink_dialect
from mavlink_dialect import frames

mav = mavlink_dialect.mavlink()


def test_frame_numbers_match_the_generated_dialect():
    for name in dir(frames):
        if name.startswith("FRAME_"):
            assert getattr(frames, name) == getattr(mav, f"MAV_{name}"), name


def test_scaling_by_frame_class():
    assert frames.to_int(36.9628, frames.FRAME_GLOBAL_RELATIVE_ALT_INT) == 369628000
    assert frames.to_int(-12.5, frames.FRAME_LOCAL_OFFSET_NED) == -125000
    assert frames.to_int(3.0, frames.FRAME_MISSION) == 3
    assert frames.from_int(369628000, frames.FRAME_GLOBAL) == pytest.approx(36.9628)
    assert frames.from_int(-125000, frames.FRAME_LOCAL_NED) == -12.5


@pytest.mark.parametrize("bad", [math.nan, math.inf, 300.0])
def test_unrepresentable_positions_are_refused(bad):
    with pytest.raises(ValueError):
        frames.to_int(bad, frames.FRAME_GLOBAL_INT)
