"""Navigation in a current, in lockstep SITL: the estimate, tracking through it and keeping station.

One run carries the checks: the bowtie at Beaufort 2 in a 0.3 m/s current from the west (seed 1, the
seed these missions are always tested on), then five minutes of Loiter at its last waypoint
(`seaslug evaluate --mission bowtie --sea-state beaufort2 --current 0 0.3 --seed 1 --hold 300`).
"""
import pytest

from evaluation.runner import EvaluationSpec, evaluate


@pytest.fixture(scope="module")
def bowtie_in_a_current():
    return evaluate(EvaluationSpec(mission="bowtie", sea_state="beaufort2", current_ne=(0.0, 0.3), seed=1,
                                   hold_s=300.0)).summary()


def test_the_current_estimate_is_within_5_cm_per_s_after_the_first_leg(bowtie_in_a_current):
    run = bowtie_in_a_current
    assert run["current.max_error_after_first_leg"] <= 0.05
    assert run["current.north"] == pytest.approx(run["current.true_north"], abs=0.02)
    assert run["current.east"] == pytest.approx(run["current.true_east"], abs=0.02)


def test_corners_planned_for_the_drift_keep_the_track_within_the_targets(bowtie_in_a_current):
    # flown as in still water (CUR_CORNERS 0) the same run gives std 1.14 m, 93.8 % within 2 m, max 5.5 m
    run = bowtie_in_a_current
    assert run["crosstrack.std"] <= 1.0
    assert run["crosstrack.within_2m"] >= 0.95


def test_station_keeping_holds_within_5_m(bowtie_in_a_current):
    run = bowtie_in_a_current
    assert run["completed"] and run["hold.loitered"]
    assert run["hold.duration_s"] == pytest.approx(300.0)
    assert run["hold.p95_m"] <= 5.0
    assert run["hold.energy_wh"] > 0.0   # stemming the current costs propeller power
