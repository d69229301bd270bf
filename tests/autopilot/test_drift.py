"""Guidance in a current (autopilot/guidance/drift.py): the crab heading that makes good a course."""
import math

import pytest

from autopilot.guidance.drift import crab_heading

EAST = math.pi / 2


def test_the_crab_heading_makes_good_the_course():
    drift = (0.3, 0.0)   # setting north, across an eastward course
    heading = crab_heading(EAST, 1.6, drift)
    over_ground = (1.6 * math.cos(heading) + drift[0], 1.6 * math.sin(heading) + drift[1])
    assert math.atan2(over_ground[1], over_ground[0]) == pytest.approx(EAST)
    assert heading > EAST   # bow turned to the south, into the drift


def test_a_drift_along_the_course_needs_no_crab_and_a_stopped_hull_none_it_can_make():
    assert crab_heading(EAST, 1.6, (0.0, 0.3)) == pytest.approx(EAST)
    assert crab_heading(EAST, 0.0, (0.3, 0.0)) == EAST
    assert crab_heading(0.0, 0.2, (0.0, 0.5)) == pytest.approx(-EAST)   # stronger than the hull: bow into it
