"""Loiter (ArduRover mode 5): keep station where it was selected, bow into the current, closed loop with the plant."""
import math

from autopilot.api import Mode, Refusal
from tests.autopilot.lockstep_setup import make


def distance_to(plant, point):
    return math.hypot(plant.truth.north_m - point[0], plant.truth.east_m - point[1])


def test_loiter_keeps_station_where_selected_with_the_bow_into_the_current():
    """From rest heading north in a current setting east: the bow comes round to the west at steering
    speed (about 35 s, drifting some 6.5 m meanwhile), then the boat stems the current at the point."""
    lockstep, plant, frame = make(current_east_mps=0.25)
    core = lockstep.core
    point = (plant.truth.north_m, plant.truth.east_m)
    assert core.request_mode(lockstep.t, Mode.LOITER).accepted
    distances = []
    for _ in range(300):
        lockstep.run_for(1.0)
        distances.append(distance_to(plant, point))
    assert core.snapshot().mode is Mode.LOITER
    assert max(distances[:60]) < 10.0           # turning into the current
    kept = sorted(distances[60:])
    assert kept[int(0.95 * len(kept))] <= 1.0   # then stemming it
    assert abs(math.remainder(plant.truth.heading_rad + math.pi / 2, math.tau)) < math.radians(10.0)  # bow west
    estimate = core.snapshot().current
    assert estimate.valid and math.hypot(estimate.north, estimate.east - 0.25) < 0.05


def test_loiter_is_refused_without_a_position_fix_and_hold_still_stops():
    lockstep, plant, frame = make(current_east_mps=0.25)
    core = lockstep.core
    plant.inject("gps_no_fix")
    lockstep.run_for(2.0)
    refused = core.request_mode(lockstep.t, Mode.LOITER)
    assert not refused.accepted and refused.refusal is Refusal.TEMPORARILY_REJECTED
    plant.clear("gps_no_fix")
    lockstep.run_for(5.0)
    assert core.request_mode(lockstep.t, Mode.LOITER).accepted
    lockstep.run_for(20.0)
    assert core.request_mode(lockstep.t, Mode.HOLD).accepted
    lockstep.run_for(2.0)
    assert plant.truth.throttle == 0.0 and core.snapshot().mode is Mode.HOLD


def test_a_lost_ground_station_can_make_the_boat_keep_station():
    lockstep, plant, frame = make(current_east_mps=0.25)
    core = lockstep.core
    assert core.params.set("GCS_LOSS_ACTION", 4, Mode.MANUAL).accepted
    assert core.params.set("GCS_TIMEOUT", 2.0, Mode.MANUAL).accepted
    lockstep.gcs_heartbeat_period = None
    assert lockstep.run_until_true(lambda: core.snapshot().mode is Mode.LOITER, timeout=4.0)
    assert any("Ground station lost: keeping station" in e.text for e in lockstep.events)
