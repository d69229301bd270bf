"""Vessel kinematics and speed mapping against thesis eq. 3.3-3.7 and Fig. 3.2 / Table 6.2."""
import math

import pytest
from hypothesis import given, strategies as st

from sim.config import PlantConfig
from sim.plant import Plant
from sim.vessel import (MAX_WATER_SPEED_MPS, WHEELBASE_M, VesselKinematics, VesselState, bicycle_yaw_rate,
                        linear_water_speed, measured_water_speed)
from sim_test_support import Run, rudder_order, throttle_command


@given(st.floats(0.0, 1.9), st.floats(-math.radians(45), math.radians(45)))
def test_yaw_rate_is_minus_v_tan_delta_over_l(speed, rudder):
    kinematics = VesselKinematics(VesselState())
    state = kinematics.step(0.01, speed, rudder)
    assert state.yaw_rate_rps == pytest.approx(-speed * math.tan(rudder) / WHEELBASE_M, abs=1e-12)
    assert bicycle_yaw_rate(speed, rudder) == pytest.approx(state.yaw_rate_rps, abs=1e-12)


def test_positive_rudder_turns_to_port():
    state = VesselKinematics(VesselState()).step(0.01, 1.0, 0.2)
    assert state.yaw_rate_rps < 0.0 and state.heading_rad < 0.0


def test_linear_speed_mapping_endpoints():
    assert linear_water_speed(0.0) == 0.0
    assert linear_water_speed(1.0) == pytest.approx(1.9)
    assert linear_water_speed(0.5) == pytest.approx(0.95)
    assert linear_water_speed(1.7) == pytest.approx(1.9)        # saturates at full throttle
    assert linear_water_speed(-1.0) == pytest.approx(-1.9)


def test_measured_speed_curve_spans_table_6_2():
    assert measured_water_speed(0.0) == 0.0
    assert measured_water_speed(1.0 / 3.0) == pytest.approx(0.71)   # one third throttle (§6.4)
    assert measured_water_speed(1.0) == pytest.approx(1.93)
    speeds = [measured_water_speed(x / 20) for x in range(21)]
    assert speeds == sorted(speeds)


def test_full_throttle_straight_run_covers_1_9_m_per_s():
    run = Run(Plant(PlantConfig(rudder_calibrated=True, start_heading_rad=math.radians(90))))
    run.step(throttle_command(1000) + rudder_order(0.0))
    run.run_for(60.0)
    truth = run.plant.truth
    duration = truth.t - 1.0                     # the ACS300 boots for its first second
    assert truth.water_speed_mps == pytest.approx(MAX_WATER_SPEED_MPS)
    assert truth.east_m == pytest.approx(1.9 * duration, rel=2e-3)
    assert truth.north_m == pytest.approx(0.0, abs=1e-6)


def test_current_adds_as_a_vector():
    cfg = PlantConfig(rudder_calibrated=True, current_north_mps=0.3, current_east_mps=-0.2)
    run = Run(Plant(cfg))
    run.step(throttle_command(500))
    run.run_for(30.0)
    truth = run.plant.truth
    assert truth.ground_north_mps == pytest.approx(0.95 + 0.3)
    assert truth.ground_east_mps == pytest.approx(-0.2)
    # Drifting 0.3/-0.2 m/s from t = 0 while making 0.95 m/s through the water after boot.
    assert truth.north_m == pytest.approx(0.3 * truth.t + 0.95 * (truth.t - 1.0), rel=1e-3)
    assert truth.east_m == pytest.approx(-0.2 * truth.t, rel=1e-3)


def test_measured_curve_option_drives_the_plant():
    run = Run(Plant(PlantConfig(speed_curve="measured")))
    run.step(throttle_command(1000))
    run.run_for(2.0)
    assert run.plant.truth.water_speed_mps == pytest.approx(1.93)


def test_drive_water_speed_follows_each_change_of_command_and_state():
    from sim.propulsion import Acs300Drive

    drive = Acs300Drive(measured_water_speed)
    drive.step(2.0)                                   # booted
    assert drive.water_speed_mps == 0.0               # not running yet
    drive.command(run=True, standby=False, clear_faults=False)
    speeds = []
    for command in (500, 500, -500, 1000, 0, 500):
        drive.set_current_command(command)
        speeds.append(drive.water_speed_mps)
    assert speeds == [measured_water_speed(c / 1000) for c in (500, 500, -500, 1000, 0, 500)]
    drive.command(run=False, standby=True, clear_faults=False)
    assert drive.water_speed_mps == 0.0
