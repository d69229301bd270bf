"""The ideal-boat crosstrack bounds (instant curvature, real rudder): closed forms, the optimisers' guarantees,
and independent replays."""
import math

import numpy as np
import pytest

from evaluation.crosstrack import Leg, signed_crosstrack
from evaluation.turn_bound import (CRUISE_MPS, MIN_TURN_RADIUS_M, PERIOD_S, RUDDER_RATE_RPS, TARGET_MEAN_M,
                                   TARGET_STD_M, TurnBoundError, best_corner, best_rudder_corner, evaluate_corner,
                                   evaluate_rudder_corner, main, mission_bound, rudder_tangent_arc, tangent_arc,
                                   tangent_arc_closed_form)
from sim.rudder import RUDDER_LIMIT_RAD, TRANSPORT_DELAY_S, RudderActuator
from sim.vessel import WHEELBASE_M

R = MIN_TURN_RADIUS_M
V = CRUISE_MPS
R_RATE = RUDDER_RATE_RPS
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
    instant = bound.instant
    assert instant.time_s == pytest.approx(bound.path_m / V + sum(c.time_change_s for c in bound.corners))
    i2, i1 = sum(c.i2 for c in bound.corners), sum(c.i1 for c in bound.corners)
    assert instant.mean_m == pytest.approx(i1 / instant.time_s)
    assert instant.std_m == pytest.approx(math.sqrt(i2 / instant.time_s - instant.mean_m ** 2))
    assert 0.0 < instant.std_m < bound.tangent.std_m
    assert math.isfinite(instant.std_m) and math.isfinite(instant.mean_m)


def test_trapezoid_bound_with_the_real_rudder_still_meets_the_calm_target():
    bound = mission_bound("trapezoid")
    rudder = bound.rudder
    assert rudder.time_s == pytest.approx(bound.path_m / V + sum(c.time_change_s for c in bound.rudder_corners))
    assert bound.instant.std_m <= rudder.std_m < bound.rudder_tangent.std_m
    assert rudder.std_m <= TARGET_STD_M and abs(rudder.mean_m) <= TARGET_MEAN_M


def test_instant_bound_does_not_depend_on_speed_but_the_rudder_limit_does():
    # error and time in a turn scale with R and R / V, so V * i2 is geometry; a rate limit is in time
    turn = math.radians(126.87)
    assert 1.9 * best_corner(turn, 1.9).i2 == pytest.approx(1.0 * best_corner(turn, 1.0).i2, rel=0.01)
    assert 1.9 * rudder_tangent_arc(turn, 1.9).i2 > 1.2 * 1.0 * rudder_tangent_arc(turn, 1.0).i2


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
    bound = mission_bound("trapezoid")
    assert row.split()[-5:] == [f"{figures.std_m:.3f}" for figures in
                                (bound.tangent, bound.instant, bound.rudder_tangent, bound.rudder)] + ["0.30"]


def test_command_refuses_an_unknown_mission(capsys):
    assert main(["--mission", "no_such_mission"]) == 2
    assert "no_such_mission" in capsys.readouterr().err


# --- the real rudder -----------------------------------------------------------------------------

def test_rudder_tangent_arc_ramps_at_full_rate_to_full_rudder_and_back():
    turn = math.radians(126.87)
    plan = rudder_tangent_arc(turn)
    ramp = RUDDER_LIMIT_RAD / R_RATE
    gain = V / WHEELBASE_M
    hold = (turn - 2 * gain * -math.log(math.cos(RUDDER_LIMIT_RAD)) / R_RATE) / gain    # tan(45 deg) = 1
    assert np.array(plan.pieces) == pytest.approx(np.array([(R_RATE, ramp), (0.0, hold), (-R_RATE, ramp)]))
    assert np.array(plan.plateaus) == pytest.approx(np.array([(RUDDER_LIMIT_RAD, hold)]))
    # the ramps turn part of the corner at less than full curvature: dearer than the instant tangent arc
    assert plan.i2 > tangent_arc(turn).i2


def test_rudder_tangent_arc_of_a_small_turn_peaks_below_full_rudder():
    plan = rudder_tangent_arc(math.radians(10.0))
    (peak, hold), = plan.plateaus
    assert 0.0 < peak < RUDDER_LIMIT_RAD and hold == 0.0


def test_a_ramp_past_full_rudder_is_held_at_the_limit():
    turn = math.radians(90.0)
    ramp = RUDDER_LIMIT_RAD / R_RATE
    explicit = rudder_tangent_arc(turn)
    _, (_, hold), _ = explicit.pieces
    clipped = evaluate_rudder_corner(turn, ((R_RATE, ramp + hold), (-R_RATE, ramp)), switch_at_departure=True)
    assert (clipped.i2, clipped.i1, clipped.max_error_m) == pytest.approx(
        (explicit.i2, explicit.i1, explicit.max_error_m), rel=1e-9)


@pytest.mark.parametrize("turn_deg", TRAPEZOID_TURNS_DEG)
def test_rudder_optimum_lies_between_the_instant_optimum_and_the_rudder_tangent_arc(turn_deg):
    turn = math.radians(turn_deg)
    corner = best_rudder_corner(turn)
    assert best_corner(turn).i2 <= corner.i2 <= rudder_tangent_arc(turn).i2
    assert 5 <= len(corner.pieces) <= 7
    assert {abs(rate) for rate, _ in corner.pieces} <= {0.0, R_RATE}
    assert all(abs(angle) <= RUDDER_LIMIT_RAD + 1e-12 and hold >= 0.0 for angle, hold in corner.plateaus)


def test_rudder_left_and_right_turns_mirror():
    left, right = best_rudder_corner(math.radians(53.13)), best_rudder_corner(math.radians(-53.13))
    assert right.i2 == pytest.approx(left.i2, rel=1e-9)
    assert right.i1 == pytest.approx(-left.i1, rel=1e-9)
    assert right.switch_before_corner_m == pytest.approx(left.switch_before_corner_m)
    assert right.pieces == tuple((-rate, duration) for rate, duration in left.pieces)


def test_rudder_straight_through_costs_nothing():
    corner = best_rudder_corner(0.0)
    assert (corner.i2, corner.i1, corner.max_error_m, corner.pieces) == (0.0, 0.0, 0.0, ())


def _replay_rudder(turn_rad, pieces, lead_m=10.0, tail_s=5.0):
    """Fly the plan through the rudder actuator (orders sent one transport delay early) and the
    bicycle model, measure it with `evaluation.crosstrack` against an eastbound old leg and the new
    leg, switching at the best sample."""
    substep = PERIOD_S / SUBSTEPS
    actuator = RudderActuator(substep)
    order_times, orders, angle = [], [], 0.0
    elapsed = lead_m / V
    for rate, duration in pieces:    # each piece's order: the angle it ends at, sent a delay early
        angle = max(-RUDDER_LIMIT_RAD, min(RUDDER_LIMIT_RAD, angle + rate * duration))
        order_times.append(elapsed - TRANSPORT_DELAY_S)
        orders.append(angle)
        elapsed += duration
    departure = evaluate_rudder_corner(turn_rad, pieces).departure_before_corner_m
    north, east, heading, delta = 0.0, -departure - lead_m, math.pi / 2, 0.0
    track, next_order, largest = [], 0, 0.0
    for k in range(int((elapsed + tail_s) / substep)):
        if k % SUBSTEPS == 0:
            track.append((north, east))
        while next_order < len(orders) and order_times[next_order] <= k * substep + 1e-12:
            actuator.set_order(orders[next_order])
            next_order += 1
        previous, delta = delta, actuator.step()
        largest = max(largest, abs(delta))
        psi_dot = -V * math.tan((previous + delta) / 2) / WHEELBASE_M       # thesis eq. 3.7
        mid = heading + psi_dot * substep / 2
        north, east = north + V * substep * math.cos(mid), east + V * substep * math.sin(mid)
        heading += psi_dot * substep
    n, e = np.array(track).T
    new_heading = math.pi / 2 - turn_rad
    old = signed_crosstrack(Leg((0.0, -100.0), (0.0, 0.0)), n, e)
    new = signed_crosstrack(Leg((0.0, 0.0), (100 * math.cos(new_heading), 100 * math.sin(new_heading))), n, e)
    costs = [np.sum(old[:k] ** 2) + np.sum(new[k:] ** 2) for k in range(len(n) + 1)]
    switch = int(np.argmin(costs))
    return (PERIOD_S * costs[switch], PERIOD_S * (np.sum(old[:switch]) + np.sum(new[switch:])),
            new[-int(tail_s / PERIOD_S):], largest)


def test_best_rudder_plan_replayed_through_the_actuator_gives_the_same_figures():
    turn = math.radians(126.87)
    corner = best_rudder_corner(turn)
    i2, i1, settled, largest = _replay_rudder(turn, corner.pieces)
    assert largest <= RUDDER_LIMIT_RAD
    assert i2 == pytest.approx(corner.i2, rel=1e-3)
    assert i1 == pytest.approx(corner.i1, abs=0.05)
    assert np.abs(settled).max() < 0.01                        # it ends on the new leg, parallel to it


@pytest.mark.parametrize("pieces", [((2 * R_RATE, 1.0), (-2 * R_RATE, 1.0)), ((R_RATE, -1.0), (-R_RATE, -1.0)),
                                    ((R_RATE, math.nan), (-R_RATE, 1.0)), ((math.inf, 1.0),),
                                    ((R_RATE, 1.0, 2.0),), ((R_RATE, 1.0), (-R_RATE,)), "ramp"])
def test_rudder_plan_beyond_the_actuator_or_malformed_is_refused(pieces):
    with pytest.raises(TurnBoundError, match="pieces need"):
        evaluate_rudder_corner(math.pi / 2, pieces)


def test_rudder_plan_that_does_not_end_centred_is_refused():
    with pytest.raises(TurnBoundError, match="not 0"):
        evaluate_rudder_corner(math.pi / 2, ((R_RATE, 1.0), (0.0, 3.0)))


def test_rudder_plan_that_turns_the_wrong_amount_is_refused():
    with pytest.raises(TurnBoundError, match="would not end along the new leg"):
        evaluate_rudder_corner(math.pi / 2, ((R_RATE, 1.0), (-R_RATE, 1.0)))


@pytest.mark.parametrize("turn, speed", [(math.nan, V), (math.pi, V), (math.pi / 2, 0.0), (math.pi / 2, math.inf)])
def test_impossible_rudder_corners_are_refused(turn, speed):
    with pytest.raises(TurnBoundError):
        best_rudder_corner(turn, speed)
