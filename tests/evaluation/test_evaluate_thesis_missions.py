"""The thesis' path-following claim in calm water, on the full trapezoid and bowtie missions in lockstep SITL.

Targets of issue 6: after the initial acquisition |mean| <= 0.1 m and std <= 0.3 m, and every waypoint
reached. Measured with the thesis' rule (only the mission's first acquisition left out) the switch
transients alone give std of about 1 m (trapezoid) and 1.8 m (bowtie): the boat switches 10 m before a
corner, so each new leg starts metres off its line, and the turn overshoots to the outside by up to 8 m
before the boat settles on it (between turns the error is a few centimetres). That target is kept below
as a strict xfail, so the suite says so the day it is met. These two runs take about 10-20 s each on two cores; the long survey missions are smoke-tested
over a shortened horizon in test_cli.py.
"""
import math

import pytest

from evaluation.runner import EvaluationSpec, evaluate


@pytest.fixture(scope="module", params=["trapezoid", "bowtie"])
def calm_run(request):
    return evaluate(EvaluationSpec(mission=request.param, sea_state="calm", seed=1)).summary()


def test_every_waypoint_is_reached_and_the_mission_completes(calm_run):
    assert calm_run["waypoints_reached"] == calm_run["waypoints_total"] == 4
    assert calm_run["completed"] is True


@pytest.mark.xfail(strict=True, reason="switch transients: std ~1.0 m trapezoid, ~1.8 m bowtie (issue 6 note)")
def test_calm_water_crosstrack_meets_the_targets(calm_run):
    assert math.isfinite(calm_run["acquired_s"])
    assert abs(calm_run["crosstrack.mean"]) <= 0.1
    assert calm_run["crosstrack.std"] <= 0.3



def test_calm_water_crosstrack_does_not_regress(calm_run):
    """Guard on today's figures (trapezoid mean -0.16 m, std 1.01 m; bowtie 0.19 m, 1.77 m), until the
    target above is met. Table 5.1 at sea had std 0.82-1.02 m with transitions included."""
    assert abs(calm_run["crosstrack.mean"]) <= 0.2
    assert calm_run["crosstrack.std"] <= {"trapezoid": 1.05, "bowtie": 1.85}[calm_run["mission"]]


def test_the_run_reports_what_it_cost(calm_run):
    # the thesis' missions are 2.3 km and 1.3 km plus the approach from the start position
    expected = {"trapezoid": 2300.0 + 150.0, "bowtie": 1300.0 + math.hypot(120.0, 60.0)}[calm_run["mission"]]
    assert calm_run["distance_m"] == pytest.approx(expected, rel=0.1)
    assert calm_run["energy_wh"] > 0.0
    assert calm_run["duration_s"] > 0.0
