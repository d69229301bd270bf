"""The ideal-boat crosstrack bound: closed-form cases, the optimiser's guarantees, and an independent replay."""
import math

import numpy as np
import pytest

from evaluation.crosstrack import Leg, signed_crosstrack
from evaluation.turn_bound import (CRUISE_MPS, MIN_TURN_RADIUS_M, PERIOD_S, TurnBoundError, best_corner,
                                   evaluate_corner, main, mission_bound, tangent_arc, tangent_arc_closed_form)
from sim.vessel import WHEELBASE_M

R = MIN_TURN_RADIUS_M
V = CRUISE_MPS
TRAPEZOID_TURNS_DEG = (126.87, 53.13)
SUBSTEPS = 10


def test_minimum_turn_radius_is_the_wheelbase_at_full_rudder():
    assert R == pytest.approx(5.8789)


def test_tangent_arc_closed_form_at_90_degrees():
    i2, i1, time_change = tangent_arc_closed_form(math.pi / 2)
    # e(phi) = R (1 - cos phi), dt = R dphi / V, phi from 0 to pi/2; the arc replaces 2 R of legs
    assert i2 == pytest.approx(R ** 3 / V * (3 * math.pi / 4 - 2))
    assert i1 == pytest.approx(R ** 2 / V * (math.pi / 2 - 1))
    assert time_change == pytest.approx(R * (math.pi / 2 - 2) / V)


@pytest.mark.parametrize("turn_deg", [90.0, 126.87, -53.13])
def test_sampled_tangent_arc_matches_its_closed_form(turn_deg):
    turn = math.radians(turn_deg)
    sampled = tangent_arc(turn)
    i2, i1, time_change = tangent_arc_closed_form(turn)
    # sampling every period (as the loop does) errs by at most one sample of the largest error
    largest = R * (1 - math.cos(turn))
    assert abs(sampled.i2 - i2) <= largest ** 2 * PERIOD_S
    assert abs(sampled.i1 - i1) <= largest * PERIOD_S
    assert sampled.time_change_s == pytest.approx(time_change, abs=1e-9)
    # the first sample against the new leg lies within one sample's travel past the departure
    assert sampled.switch_before_corner_m == pytest.approx(R * math.tan(abs(turn) / 2), abs=V * PERIOD_S)
    assert sampled.max_error_m == pytest.approx(largest, abs=V * PERIOD_S)


@pytest.mark.parametrize("turn_deg", TRAPEZOID_TURNS_DEG)
def test_optimum_is_never_worse_than_the_tangent_arc(turn_deg):
    corner = best_corner(math.radians(turn_deg))
    assert 0.0 < corner.i2 <= tangent_arc(math.radians(turn_deg)).i2


def test_straight_through_costs_nothing():
    corner = best_corner(0.0)
    assert (corner.i2, corner.i1, corner.max_error_m, corner.time_change_s) == (0.0, 0.0, 0.0, 0.0)


def test_left_and_right_turns_mirror():
    left, right = best_corner(math.radians(53.13)), best_corner(math.radians(-53.13))
    assert right.i2 == pytest.approx(left.i2, rel=1e-6)
    assert right.i1 == pytest.approx(-left.i1, abs=1e-9)
    assert right.switch_before_corner_m == pytest.approx(left.switch_before_corner_m)
    assert [k for k, _ in right.segments] == [-k for k, _ in left.segments]
    tangent_left, tangent_right = tangent_arc_closed_form(1.0), tangent_arc_closed_form(-1.0)
    assert tangent_left[0] == tangent_right[0] and tangent_left[1] == -tangent_right[1] > 0


def _replay(turn_rad, segments, lead_m=10.0, tail_s=5.0):
    """Drive the manoeuvre with the bicycle model (rudder angle per segment) and measure it with
    `evaluation.crosstrack` against an eastbound old leg and the new leg, switching at the best sample."""
    rudder = [math.atan(curvature * WHEELBASE_M) for curvature, _ in segments]
    durations = [length / V for _, length in segments]
    departure = evaluate_corner(turn_rad, segments).departure_before_corner_m
    north, east, heading = 0.0, -departure - lead_m, math.pi / 2
    steps = int((lead_m / V + sum(durations) + tail_s) / PERIOD_S)
    starts = np.cumsum([lead_m / V, *durations])
    track = []
    substep = PERIOD_S / SUBSTEPS      # integrate finer than the sampling so rudder changes land on time
    for k in range(steps * SUBSTEPS):
        if k % SUBSTEPS == 0:
            track.append((north, east))
        segment = int(np.searchsorted(starts, (k + 0.5) * substep, side="right")) - 1
        delta = rudder[segment] if 0 <= segment < len(rudder) else 0.0
        psi_dot = -V * math.tan(delta) / WHEELBASE_M          # thesis eq. 3.7
        mid = heading + psi_dot * substep / 2
        north, east = north + V * substep * math.cos(mid), east + V * substep * math.sin(mid)
        heading += psi_dot * substep
    n, e = np.array(track).T
    new_heading = math.pi / 2 - turn_rad                      # a left turn lowers the compass heading
    old = signed_crosstrack(Leg((0.0, -100.0), (0.0, 0.0)), n, e)
    new = signed_crosstrack(Leg((0.0, 0.0), (100 * math.cos(new_heading), 100 * math.sin(new_heading))), n, e)
    costs = [np.sum(old[:k] ** 2) + np.sum(new[k:] ** 2) for k in range(len(n) + 1)]
    switch = int(np.argmin(costs))
    return (PERIOD_S * costs[switch], PERIOD_S * (np.sum(old[:switch]) + np.sum(new[switch:])),
            new[-int(tail_s / PERIOD_S):], max(abs(d) for d in rudder))


def test_best_manoeuvre_replayed_by_the_bicycle_model_gives_the_same_figures():
    turn = math.radians(126.87)
    corner = best_corner(turn)
    i2, i1, settled, max_rudder = _replay(turn, corner.segments)
    assert max_rudder <= math.radians(45.0) + 1e-12
    assert i2 == pytest.approx(corner.i2, rel=1e-3)
    # near the best switch i2 is flat over a few samples while i1 is not (the error flips sign there)
    assert i1 == pytest.approx(corner.i1, abs=0.05)
    assert np.abs(settled).max() < 0.01                        # it ends on the new leg, parallel to it


def test_trapezoid_bound():
    bound = mission_bound("trapezoid")
    assert [round(c.turn_deg, 2) for c in bound.corners] == list(TRAPEZOID_TURNS_DEG)   # both left turns
    assert bound.path_m == pytest.approx(2300.0, abs=0.1)
    assert bound.time_s == pytest.approx(bound.path_m / V + sum(c.time_change_s for c in bound.corners))
    i2, i1 = sum(c.i2 for c in bound.corners), sum(c.i1 for c in bound.corners)
    assert bound.mean_m == pytest.approx(i1 / bound.time_s)
    assert bound.std_m == pytest.approx(math.sqrt(i2 / bound.time_s - bound.mean_m ** 2))
    assert 0.0 < bound.std_m < bound.tangent_arc_std_m
    assert math.isfinite(bound.std_m) and math.isfinite(bound.mean_m)


def test_bound_does_not_depend_on_speed():
    # error and time in a turn scale with R and R / V, the mission time with 1 / V: speed cancels
    slow, fast = mission_bound("trapezoid", 1.0), mission_bound("trapezoid", 1.9)
    assert fast.std_m == pytest.approx(slow.std_m, rel=0.01)
    assert fast.tangent_arc_std_m == pytest.approx(slow.tangent_arc_std_m, rel=1e-9)


@pytest.mark.parametrize("turn", [math.nan, math.inf, math.pi, -math.radians(179.5)])
def test_impossible_turns_are_refused(turn):
    with pytest.raises(TurnBoundError):
        best_corner(turn)


@pytest.mark.parametrize("speed", [0.0, -1.0, math.nan])
def test_impossible_speeds_are_refused(speed):
    with pytest.raises(TurnBoundError):
        best_corner(math.pi / 2, speed)


@pytest.mark.parametrize("segments", [((2.0 / R, R * math.pi / 4),), ((1.0 / R, -1.0),), ((1.0 / R, math.nan),)])
def test_manoeuvre_beyond_the_turn_limit_or_malformed_is_refused(segments):
    with pytest.raises(TurnBoundError):
        evaluate_corner(math.pi / 2, segments)


def test_evaluating_a_corner_that_is_not_there_is_refused():
    with pytest.raises(TurnBoundError):
        evaluate_corner(0.0, ())


def test_command_prints_the_table(capsys):
    assert main(["--mission", "trapezoid", "--speed", "1.45"]) == 0
    out = capsys.readouterr().out
    row = next(line for line in out.splitlines() if line.startswith("trapezoid") and "1.45       2" in line)
    assert f"{mission_bound('trapezoid').std_m:.3f}" in row.split()


def test_command_refuses_an_unknown_mission(capsys):
    assert main(["--mission", "no_such_mission"]) == 2
    assert "no_such_mission" in capsys.readouterr().err
