"""Station keeping (autopilot/guidance/station.py): stem the current at the point, drift and go back in still water."""
import math

import pytest

from autopilot.estimation.current import CurrentEstimate
from autopilot.guidance.station import StationKeeper, StationSettings, water_velocity

EAST = math.pi / 2


def current(north, east):
    return CurrentEstimate(north, east, 0.02, True)


def test_the_water_velocity_stems_the_current_at_the_point():
    assert water_velocity(0.0, 0.0, (0.3, 0.0), StationSettings()) == (-0.3, -0.0)
    w_n, w_e = water_velocity(5.0, 0.0, (0.0, 0.0), StationSettings(gain_per_s=0.1))
    assert (w_n, w_e) == pytest.approx((0.5, 0.0))


def test_in_still_water_inside_the_radius_the_boat_drifts_then_goes_back():
    settings = StationSettings(radius_m=3.0)
    keeper = StationKeeper(0.0, 0.0)
    calm = current(0.0, 0.0)
    going_back = keeper.update(-4.0, 0.0, 0.0, 0.0, 0.0, calm, settings)
    assert not going_back.drifting and going_back.water_speed > 0.0
    arrived = keeper.update(-1.0, 0.0, 0.0, 0.0, 0.3, calm, settings)
    assert arrived.drifting and arrived.water_speed == 0.0 and arrived.rudder == 0.0
    assert keeper.update(-2.5, 0.0, 0.0, 0.0, 0.0, calm, settings).drifting   # drifting inside the radius
    assert not keeper.update(-3.5, 0.0, 0.0, 0.0, 0.0, calm, settings).drifting


def test_in_a_current_the_bow_turns_into_it():
    settings = StationSettings()
    keeper = StationKeeper(0.0, 0.0)
    setting_east = current(0.0, 0.3)
    order = keeper.update(0.0, 0.0, 0.0, 0.0, 0.3, setting_east, settings)   # heading north, current from the west
    assert not order.drifting
    assert order.rudder > 0.0   # + = port: the bow comes round to the west, into the current
    facing = keeper.update(0.0, 0.0, -EAST, 0.0, 0.3, setting_east, settings)
    assert facing.rudder == pytest.approx(0.0, abs=1e-9) and facing.water_speed == pytest.approx(0.3)
