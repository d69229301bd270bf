"""Crosstrack geometry, sign convention and the thesis statistics on synthetic tracks."""
import math

import numpy as np
import pytest

from evaluation.crosstrack import (Leg, acquisition_index, crosstrack_stats, mission_legs, signed_crosstrack,
                                   track_crosstrack)


def test_left_of_an_eastbound_leg_is_positive():
    leg = Leg((0.0, 0.0), (0.0, 100.0))
    errors = signed_crosstrack(leg, np.array([3.0, -2.0, 0.0]), np.array([50.0, 10.0, 200.0]))
    assert errors.tolist() == pytest.approx([3.0, -2.0, 0.0])


def test_left_of_a_northbound_leg_is_west():
    leg = Leg((0.0, 0.0), (100.0, 0.0))
    assert signed_crosstrack(leg, np.array([10.0]), np.array([-4.0]))[0] == pytest.approx(4.0)


def test_degenerate_leg_has_no_crosstrack():
    assert np.isnan(signed_crosstrack(Leg((1.0, 1.0), (1.0, 1.0)), np.array([0.0]), np.array([0.0]))).all()


def test_mission_legs_start_from_the_boat():
    legs = mission_legs((0.0, -150.0), [(0.0, 0.0), (100.0, 0.0)])
    assert legs == [Leg((0.0, -150.0), (0.0, 0.0)), Leg((0.0, 0.0), (100.0, 0.0))]


def test_track_crosstrack_uses_the_leg_being_steered():
    legs = mission_legs((0.0, -100.0), [(0.0, 0.0), (100.0, 0.0)])
    north = np.array([1.0, 50.0, 5.0])
    east = np.array([-50.0, -1.0, 3.0])
    errors = track_crosstrack(legs, np.array([0, 1, -1]), north, east)
    assert errors[:2].tolist() == pytest.approx([1.0, 1.0])
    assert math.isnan(errors[2])


def test_statistics_ignore_the_initial_acquisition():
    errors = np.concatenate([np.linspace(30.0, 2.5, 50), [1.0, -1.0, 1.0, -1.0, 3.0]])
    assert acquisition_index(errors) == 50
    stats = crosstrack_stats(errors)
    assert stats.samples == 5
    assert stats.mean == pytest.approx(0.6)
    assert stats.std == pytest.approx(np.std([1.0, -1.0, 1.0, -1.0, 3.0]))
    assert stats.max == pytest.approx(3.0)
    assert stats.within_2m == pytest.approx(0.8)
    assert stats.p95 == pytest.approx(np.percentile([1, 1, 1, 1, 3], 95))


def test_statistics_of_a_gaussian_track_match_its_distribution():
    rng = np.random.default_rng(4)
    errors = rng.normal(0.1, 0.9, 200_000)
    stats = crosstrack_stats(errors)
    assert stats.mean == pytest.approx(0.1, abs=0.01)
    assert stats.std == pytest.approx(0.9, abs=0.01)
    assert stats.within_2m == pytest.approx(0.9728, abs=0.003)  # P(|N(0.1, 0.9)| <= 2)


def test_a_track_that_never_acquires_has_no_statistics():
    stats = crosstrack_stats(np.array([5.0, np.nan, 4.0]))
    assert stats.samples == 0 and math.isnan(stats.mean) and math.isnan(stats.within_2m)


def test_nan_samples_are_left_out_after_acquisition():
    stats = crosstrack_stats(np.array([1.0, np.nan, -1.0]))
    assert stats.samples == 2 and stats.mean == pytest.approx(0.0)
