"""The snapshot fields behind the full telemetry set, filled from the plant's real CAN frames."""
import math

import pytest

from autopilot.api import Mode
from canbus.nodes import ImuStatus, NodeId, RudderStatus
from sim.config import DEFAULT_START_DAYS, DEFAULT_START_SECONDS
from sim.faults import Fault
from sim.nodes.rudder_node import pot_adc
from sim.power import PowerConfig
from tests.autopilot.lockstep_setup import make


@pytest.fixture(scope="module")
def solar_run():
    lockstep, plant, frame = make(solar=True)
    return lockstep, plant, frame, lockstep.core.snapshot()


def test_gps_time_is_the_gps200_date_and_time_advanced_to_the_step(solar_run):
    lockstep, plant, _, snap = solar_run
    start_us = (DEFAULT_START_DAYS * 86400 + DEFAULT_START_SECONDS) * 1e6
    assert snap.gps_unix_time_us == pytest.approx(start_us + snap.t * 1e6, abs=1e3)


def test_node_status_words_and_their_freshness(solar_run):
    lockstep, plant, _, snap = solar_run
    rudder, imu, power = (snap.nodes[int(n)] for n in (NodeId.RUDDER, NodeId.IMU, NodeId.POWER))
    assert rudder.status & RudderStatus.CALIBRATED and rudder.errors == 0 and rudder.fresh
    assert imu.status & ImuStatus.TOKIMEC_ACTIVE and imu.fresh
    assert power.fresh and snap.t - power.received_t <= 0.5       # 0x090 at 2 Hz
    assert power.cpu_load_pct is not None and power.voltage_v > 0


def test_rudder_raw_adc_values_and_flags(solar_run):
    lockstep, plant, _, snap = solar_run
    raw = snap.rudder_raw
    assert raw.enabled and raw.calibrated and not raw.calibrating
    assert (raw.port_limit_adc, raw.starboard_limit_adc) == (plant.rudder_node.port_limit_adc,
                                                             plant.rudder_node.starboard_limit_adc)
    assert abs(raw.pot_adc - pot_adc(plant.truth.rudder_angle_rad)) <= 2
    assert not raw.port_limit_hit and not raw.starboard_limit_hit


def test_tokimec_accelerations_and_gps_frames(solar_run):
    lockstep, plant, frame, snap = solar_run
    assert snap.accel_mps2[2] == pytest.approx(9.81, abs=0.1)      # at rest: gravity on z
    gps = snap.tokimec_gps
    lat, lon = plant.truth_latlon()
    assert gps.latitude_rad == pytest.approx(math.radians(lat), abs=1e-6)
    assert gps.longitude_rad == pytest.approx(math.radians(lon), abs=1e-6)
    assert gps.est_latitude_rad == pytest.approx(math.radians(lat), abs=1e-6)
    assert gps.status != 0


def test_solar_and_weather_from_127173_and_130311(solar_run):
    lockstep, plant, _, snap = solar_run
    panel_v = PowerConfig().solar_panel_voltage_v
    assert snap.solar_voltage_v == pytest.approx(panel_v)
    assert snap.solar_current_a == pytest.approx(plant.power.solar_current_a, abs=0.01)   # the charger's figure
    assert 0.0 < snap.solar_current_a <= plant.config.solar_w / panel_v
    assert snap.air_temp_c == pytest.approx(plant.config.air_temperature_c, abs=0.01)
    assert snap.air_pressure_pa == pytest.approx(plant.config.air_pressure_pa)
    assert snap.air_humidity_pct == pytest.approx(plant.config.humidity_ratio * 100, abs=0.01)


def test_without_a_solar_charger_solar_stays_unknown():
    lockstep, _, _ = make()
    snap = lockstep.core.snapshot()
    assert math.isnan(snap.solar_voltage_v) and math.isnan(snap.solar_current_a)


def test_a_silent_node_goes_stale():
    lockstep, plant, _ = make()
    plant.inject(Fault.POWER_OUTAGE)
    lockstep.run_for(2.0)
    power = lockstep.core.snapshot().nodes[int(NodeId.POWER)]
    assert not power.fresh


def test_active_leg_drive_throttle_and_gps_new_data_in_a_mission():
    lockstep, plant, frame = make()
    wp0, wp1 = frame.to_global(0.0, 0.0), frame.to_global(500.0, 0.0)
    lockstep.upload_waypoints([wp0, wp1])
    assert lockstep.start_mission(1).accepted
    bits = set()
    lockstep.run_for(10.0, lambda ls, t: bits.add(ls.core.snapshot().gps_new_data))
    snap = lockstep.core.snapshot()
    leg = snap.active_leg
    assert (leg.to_lat_deg, leg.to_lon_deg) == (pytest.approx(wp1[0], abs=1e-7), pytest.approx(wp1[1], abs=1e-7))
    assert math.hypot(leg.to_north_m - leg.from_north_m, leg.to_east_m - leg.from_east_m) > 400.0
    assert snap.drive_throttle == pytest.approx(snap.throttle_command, abs=1e-3) and snap.drive_throttle > 0.5
    assert 0 in bits                      # most steps bring no GPS data
    assert all(any(b & bit for b in bits) for bit in (1, 2, 4))   # 129025, 129026, 129539 each seen new
    assert lockstep.core.request_mode(lockstep.t, Mode.HOLD).accepted
    assert lockstep.core.snapshot().active_leg is None
