"""The thesis' path-following claim on the full trapezoid and bowtie missions in lockstep SITL.

Targets of issue 6, measured with the thesis' rule (the error against the leg being steered, only the
mission's first acquisition left out, so the waypoint transitions count): in calm water |mean| <= 0.1 m
and std <= 0.3 m; at the Beaufort 2-4 presets std <= 1.1 m (Table 5.1's worst) with >= 95 % within
2.0 m; every waypoint reached.

With the turn handling (`autopilot/guidance/turns.py`) the calm mean is met and the std is 0.46 m
(trapezoid) / 0.77 m (bowtie), all of it from the corners: a 127-135 deg turn at the tightest radius
starts metres off the new leg. `python -m evaluation.turn_bound` shows that an ideal boat with an
instant rudder could still reach 0.08 / 0.16 m by a swing-out manoeuvre the L2+ guidance does not fly,
so the std target stays a strict xfail that reports the day it is met. Calm runs are deterministic;
the sea-state runs use seed 1 (issue 6 note: the spread over seeds 1-3). Each run takes 5-15 s.
"""
import math

import pytest

from evaluation.runner import EvaluationSpec, evaluate

MISSIONS = ("trapezoid", "bowtie")


@pytest.fixture(scope="module", params=MISSIONS)
def calm_run(request):
    return evaluate(EvaluationSpec(mission=request.param, sea_state="calm", seed=1)).summary()


def test_every_waypoint_is_reached_and_the_mission_completes(calm_run):
    assert calm_run["waypoints_reached"] == calm_run["waypoints_total"] == 4
    assert calm_run["completed"] is True


def test_calm_water_mean_meets_the_target(calm_run):
    assert math.isfinite(calm_run["acquired_s"])
    assert abs(calm_run["crosstrack.mean"]) <= 0.1


@pytest.mark.xfail(strict=True, reason="corners: std 0.46 m trapezoid, 0.77 m bowtie (issue 6 note)")
def test_calm_water_crosstrack_std_meets_the_target(calm_run):
    assert calm_run["crosstrack.std"] <= 0.3


def test_calm_water_crosstrack_does_not_regress(calm_run):
    """Guard on today's figures (std 0.46 m / 0.77 m, 99.4 % / 98.7 % within 2 m) until the target is met.

    Before the turn handling: 1.01 m / 1.77 m and 96.0 % / 89.3 %."""
    assert calm_run["crosstrack.std"] <= {"trapezoid": 0.5, "bowtie": 0.85}[calm_run["mission"]]
    assert calm_run["crosstrack.within_2m"] >= 0.98


def test_the_run_reports_what_it_cost(calm_run):
    # the thesis' missions are 2.3 km and 1.3 km plus the approach from the start position
    expected = {"trapezoid": 2300.0 + 150.0, "bowtie": 1300.0 + math.hypot(120.0, 60.0)}[calm_run["mission"]]
    assert calm_run["distance_m"] == pytest.approx(expected, rel=0.1)
    assert calm_run["energy_wh"] > 0.0
    assert calm_run["duration_s"] > 0.0


BOWTIE_BEAUFORT4_MISS = pytest.mark.xfail(strict=True, reason="bowtie at Beaufort 4: std 1.21 m, 94.6 % within 2 m")


@pytest.fixture(scope="module", params=[
    ("trapezoid", "beaufort2"), ("bowtie", "beaufort2"), ("trapezoid", "beaufort4"),
    pytest.param(("bowtie", "beaufort4"), marks=BOWTIE_BEAUFORT4_MISS),
], ids=lambda p: "-".join(p))
def sea_run(request):
    mission, sea_state = request.param
    return evaluate(EvaluationSpec(mission=mission, sea_state=sea_state, seed=1)).summary()


def test_sea_state_crosstrack_meets_the_thesis_figures(sea_run):
    assert sea_run["waypoints_reached"] == sea_run["waypoints_total"]
    assert sea_run["crosstrack.std"] <= 1.1
    assert sea_run["crosstrack.within_2m"] >= 0.95
