"""The SeaSlug dialect streams (RUDDER_RAW, TOKIMEC, NODE_STATUS, WAYPOINT_STATUS), SYSTEM_TIME's
unix time and MAIN_POWER's solar reading: rates per stream set and values from the snapshot, over real bytes."""
from __future__ import annotations

import math
from collections import Counter

import pytest

from autopilot.api import ActiveLeg, Mode, NodeReport, RudderRaw, TokimecGps
from autopilot.mavlink import MavlinkServices
from canbus.nodes import PrimaryError
from services_fake_core import FakeCore
from services_harness import Harness

NEW_STREAMS = ("RUDDER_RAW", "TOKIMEC", "NODE_STATUS", "WAYPOINT_STATUS")
GPS_TIME_US = 1_427_475_600_250_000   # 2015-03-27 17:00:00.25 UTC
LEG = ActiveLeg(10.0, -20.0, 310.0, 80.0, 36.96402, -122.00248, 36.96672, -122.00135)


def reporting_core() -> FakeCore:
    core = FakeCore()
    core.update(
        gps_unix_time_us=GPS_TIME_US, active_leg=LEG,
        nodes={2: NodeReport(0x1, 0x0, 31, 20, 12.6, 0.0, True), 3: NodeReport(0x2, 0x1, None, None, None, 0.0, True),
               4: NodeReport(0, 0, 28, 15, 25.4, 0.0, True), 6: NodeReport(0x1, 0, 35, 40, 12.7, 0.0, False)},
        rudder_raw=RudderRaw(2100, 3500, 500, True, False, True, True, False),
        body_rates_rps=(0.01, -0.02, 0.05), accel_mps2=(0.25, -0.5, 9.8),
        tokimec_gps=TokimecGps(0.6451, -2.1293, 0.6452, -2.1294, 1.5, 1.75, -0.5, 0x8E60),
        solar_voltage_v=17.5, solar_current_a=0.68, air_temp_c=16.0, air_pressure_pa=101_600.0,
        air_humidity_pct=75.0)
    return core


def make(telemetry="radio", core=None):
    core = core or reporting_core()
    return core, Harness(MavlinkServices(core, telemetry=telemetry))


def counts_over(h: Harness, seconds: float) -> Counter:
    h.gcs.take()
    h.run(seconds)
    return Counter(msg.get_type() for msg in h.gcs.take())


@pytest.mark.parametrize("stream_set", ["radio", "full"])
def test_dialect_streams_at_the_firmware_rates(stream_set):
    core, h = make(stream_set)
    h.run(1.0)
    counts = counts_over(h, 10.0)
    assert {name: counts[name] for name in NEW_STREAMS} == dict.fromkeys(NEW_STREAMS, 10)
    assert counts["MAIN_POWER"] == 20 and counts["SYSTEM_TIME"] == 10 and counts["BASIC_STATE2"] == 10


def test_satellite_set_stays_without_the_dialect_streams():
    core, h = make("satellite")
    h.run(1.0)
    counts = counts_over(h, 20.0)
    assert not any(counts[name] for name in NEW_STREAMS + ("MAIN_POWER", "SYSTEM_TIME"))


def test_system_time_carries_the_gps_unix_time():
    core, h = make()
    h.run(2.0)
    time = h.gcs.received("SYSTEM_TIME")[-1]
    assert time.time_unix_usec == GPS_TIME_US
    core.update(gps_unix_time_us=0)
    h.gcs.take()
    h.run(1.0)
    assert h.gcs.received("SYSTEM_TIME")[-1].time_unix_usec == 0    # not received yet: 0, never the wall clock


def test_rudder_raw_is_the_rudder_nodes_adc_values_and_switches():
    core, h = make()
    h.run(2.0)
    raw = h.gcs.received("RUDDER_RAW")[-1]
    assert (raw.raw_position, raw.port_limit_val, raw.starboard_limit_val) == (2100, 3500, 500)
    assert (raw.port_limit, raw.center_limit, raw.starboard_limit) == (1, 0xFF, 0)   # no centre switch


def test_rudder_raw_and_tokimec_wait_for_their_frames():
    core = FakeCore()
    core.update(heading_rad=math.nan)
    core, h = make(core=core)
    h.run(3.0)
    assert not h.gcs.received("RUDDER_RAW") and not h.gcs.received("TOKIMEC")
    assert len(h.gcs.received("NODE_STATUS")) == 3 and len(h.gcs.received("WAYPOINT_STATUS")) == 3


def test_tokimec_carries_the_raw_integers():
    core, h = make()
    h.run(2.0)
    tok = h.gcs.received("TOKIMEC")[-1]
    assert (tok.yaw, tok.pitch, tok.roll) == (round(math.pi / 2 * 8192), round(-0.02 * 8192), round(0.01 * 8192))
    assert (tok.x_angle_vel, tok.y_angle_vel, tok.z_angle_vel) == (41, -82, 205)      # 2^-12 rad/s
    assert (tok.x_accel, tok.y_accel, tok.z_accel) == (64, -128, round(9.8 * 256))     # 2^-8 m/s^2
    assert (tok.latitude, tok.longitude) == (round(0.6451 * 2 ** 29), round(-2.1293 * 2 ** 29))
    assert (tok.est_latitude, tok.est_longitude) == (round(0.6452 * 2 ** 29), round(-2.1294 * 2 ** 29))
    assert (tok.gps_heading, tok.gps_speed, tok.mag_bearing) == (round(1.5 * 8192), 112, -4096)
    assert tok.status & 0xFFFF == 0x8E60                   # the uint16 word in the dialect's int16 field


def test_node_status_reports_each_node_and_invalidates_a_silent_one():
    core, h = make()
    h.run(2.0)
    ns = h.gcs.received("NODE_STATUS")[-1]
    assert (ns.rudder_status, ns.rudder_errors, ns.rudder_temp, ns.rudder_load, ns.rudder_voltage) == (1, 0, 20, 31, 126)
    assert (ns.rc_status, ns.rc_errors, ns.rc_temp, ns.rc_load, ns.rc_voltage) == (2, 1, 127, 255, 255)
    assert (ns.power_temp, ns.power_voltage) == (15, 254)
    # the IMU node is stale and the HIL node never reported: invalid, as the firmware's 1 s reset
    for node in ("imu", "hil"):
        assert [getattr(ns, f"{node}_{f}") for f in ("status", "errors", "temp", "load", "voltage")] == [0, 0, 127, 255, 255]
    assert (ns.primary_status, ns.primary_errors) == (0, 0)           # Hold, nothing wrong


def test_node_status_primary_words_follow_mode_faults_and_override():
    core, h = make()
    core.update(mode=Mode.RETURN, active_faults=("gcs silent", "prop stalled"), rc_override=True)
    h.run(2.0)
    ns = h.gcs.received("NODE_STATUS")[-1]
    assert ns.primary_status == 1                                      # AUTOMODE
    assert ns.primary_errors == PrimaryError.GCS_DISCONNECTED | PrimaryError.MANUAL_OVERRIDE | PrimaryError.RTB_ENGAGED
    core.update(mode=Mode.HOLD, active_faults=(), rc_override=False,
                nodes={2: NodeReport(0x2, 0, None, None, None, 0.0, True)})
    h.gcs.take()
    h.run(1.0)
    ns = h.gcs.received("NODE_STATUS")[-1]
    assert (ns.primary_status, ns.primary_errors) == (0, PrimaryError.RUDDER_CALIBRATING)


def test_waypoint_status_gives_the_active_leg_or_nan():
    core, h = make()
    h.run(2.0)
    wp = h.gcs.received("WAYPOINT_STATUS")[-1]
    assert (wp.last_wp_north, wp.last_wp_east, wp.next_wp_north, wp.next_wp_east) == (10.0, -20.0, 310.0, 80.0)
    assert (wp.last_wp_lat, wp.last_wp_lon) == (pytest.approx(36.96402), pytest.approx(-122.00248))
    assert (wp.next_wp_lat, wp.next_wp_lon) == (pytest.approx(36.96672), pytest.approx(-122.00135))
    core.update(active_leg=None)
    h.gcs.take()
    h.run(1.0)
    wp = h.gcs.received("WAYPOINT_STATUS")[-1]
    assert all(math.isnan(getattr(wp, f)) for f in ("last_wp_lat", "last_wp_north", "next_wp_lon", "next_wp_east"))


def test_main_power_solar_and_wso100_air_data():
    core, h = make()
    h.run(2.0)
    power = h.gcs.received("MAIN_POWER")[-1]
    assert (power.solar_voltage, power.solar_current) == (17500, 680)
    wso = h.gcs.received("WSO100")[-1]
    assert (wso.temperature, wso.pressure, wso.humidity) == (16.0, pytest.approx(101.6), 75.0)
    core.update(solar_voltage_v=0.4, solar_current_a=-0.02)         # at night the charger reads below zero
    h.gcs.take()
    h.run(1.0)
    power = h.gcs.received("MAIN_POWER")[-1]
    assert (power.solar_voltage, power.solar_current) == (400, 0)
    core.update(solar_voltage_v=math.nan, solar_current_a=math.nan)  # no charger on the bus
    h.gcs.take()
    h.run(1.0)
    power = h.gcs.received("MAIN_POWER")[-1]
    assert (power.solar_voltage, power.solar_current) == (65535, 65535)
