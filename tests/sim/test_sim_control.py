"""Run-time control commands, the command-line switches and the schedules."""
import argparse
import json
import math
import time

import pytest

from sim.cli import add_plant_arguments, plant_config_from_args, run, configure
from sim.config import EMULATED_NODES, PlantConfig
from sim.control import CommandError, apply_command, parse_command_text
from sim.plant import Plant
from sim.schedule import RateSchedule


@pytest.mark.parametrize("text, command", [
    ("inject gps_jump north_m=5 east_m=-2.5",
     {"cmd": "inject", "fault": "gps_jump", "params": {"north_m": 5.0, "east_m": -2.5}}),
    ("clear rudder_stall", {"cmd": "clear", "fault": "rudder_stall"}),
    ("tx on manual rudder=0.5 throttle=-0.2",
     {"cmd": "transmitter", "on": True, "manual": True, "rudder": 0.5, "throttle": -0.2}),
    ("tx calibrate", {"cmd": "transmitter", "calibrate": True}),
    ("current 0.3 -0.1", {"cmd": "current", "north_mps": 0.3, "east_mps": -0.1}),
    ("sea-state beaufort2", {"cmd": "sea_state", "name": "beaufort2"}),
    ("truth", {"cmd": "truth"}),
])
def test_text_commands_parse(text, command):
    assert parse_command_text(text) == command


@pytest.mark.parametrize("text, reason", [
    ("", "empty"), ("fly away", "unknown command"), ("inject", "needs a fault"),
    ("inject gps_jump north_m=abc", "must be a number"), ("current 1", "NORTH_MPS EAST_MPS"),
    ("current nan 0", "finite"), ("tx sideways=1", "no 'sideways'"), ("clear gps_outage extra", "only the fault"),
])
def test_bad_text_commands_are_refused_with_a_reason(text, reason):
    with pytest.raises(CommandError, match=reason):
        parse_command_text(text)


def test_commands_change_the_plant_and_refusals_leave_it_alone():
    plant = Plant(PlantConfig())
    plant.step(0.0)
    assert apply_command(plant, parse_command_text("inject gps_outage"))["faults"] == {"gps_outage": {}}
    assert apply_command(plant, parse_command_text("tx on manual throttle=0.5"))["transmitter"]["manual"]
    assert apply_command(plant, parse_command_text("current 0.2 0.1"))["ok"]
    assert apply_command(plant, parse_command_text("sea-state beaufort4"))["ok"]
    plant.step(0.01)
    truth = json.loads(json.dumps(apply_command(plant, {"cmd": "truth"})))["truth"]    # as on the wire
    assert truth["faults"] == ["gps_outage"] and truth["manual_override"]
    assert plant.env.state.name == "beaufort4" and plant.env.current_north_mps == 0.2
    for bad in ({"cmd": "inject", "fault": "nope"}, {"cmd": "sea_state", "name": "typhoon"},
                {"cmd": "current", "north_mps": "x", "east_mps": 0}, {"cmd": "transmitter", "rudder": 3},
                {"cmd": "inject", "fault": "gps_jump", "params": [1]}, {"nothing": 1}, "inject", {"cmd": "dance"}):
        reply = apply_command(plant, bad)
        assert reply["ok"] is False and reply["error"]
    assert set(plant.faults) == {"gps_outage"} and plant.transmitter.rudder == 0.0
    assert apply_command(plant, parse_command_text("clear gps_outage"))["faults"] == {}


def _args(*argv):
    parser = argparse.ArgumentParser()
    add_plant_arguments(parser.add_argument_group("plant"))
    return parser.parse_args(list(argv))


def test_switches_make_the_plant_config():
    cfg = plant_config_from_args(_args(
        "--start-lat", "36.95", "--start-lon", "-122.01", "--start-heading", "90", "--sea-state", "beaufort2",
        "--current", "0.1", "-0.2", "--speed-curve", "measured", "--rudder-deadband", "--rudder-resolution",
        "--rudder", "calibrated", "--gps-latency", "1.0", "--gps-antenna", "-2", "0.3", "--gps-startup", "4",
        "--water-depth", "8", "--no-swell-attitude", "--no-tokimec-gps", "--solar", "--solar-w", "9.5", "--no-emulate", "rc",
        "--no-emulate", "wso100", "--start-utc", "2015-03-27T17:00:00"))
    assert cfg == PlantConfig(
        start_lat_deg=36.95, start_lon_deg=-122.01, start_heading_rad=math.radians(90), sea_state="beaufort2",
        current_north_mps=0.1, current_east_mps=-0.2, speed_curve="measured", rudder_deadband=True,
        rudder_resolution=True, rudder_calibrated=True, gps_latency_s=1.0, gps_antenna_forward_m=-2.0,
        gps_antenna_right_m=0.3, gps_startup_s=4.0, water_depth_m=8.0, roll_pitch_from_swell=False,
        tokimec_gps_frames=False, solar=True,
        solar_w=9.5, emulate=frozenset(EMULATED_NODES) - {"rc", "wso100"})
    assert plant_config_from_args(_args("--start-utc", "2015-03-27T17:00:00")) == PlantConfig(rudder_calibrated=True)


def test_a_real_time_plant_reports_the_computer_s_utc_date_by_default():
    before = time.time()
    cfg = plant_config_from_args(_args())
    assert before - 1 <= cfg.start_days_since_1970 * 86400 + cfg.start_seconds_of_day <= time.time() + 1
    with pytest.raises(SystemExit):
        _args("--start-utc", "yesterday")


def test_bad_switches_are_refused():
    with pytest.raises(SystemExit):
        _args("--fault", "gremlins")
    with pytest.raises(SystemExit):
        _args("--sea-state", "typhoon")
    with pytest.raises(ValueError, match="gps_latency_s"):
        plant_config_from_args(_args("--gps-latency", "-1"))
    parser = argparse.ArgumentParser()
    configure(parser)
    assert run(parser.parse_args(["--start-lat", "95"])) == 2                  # refused before opening a bus
    assert run(parser.parse_args(["--send", "inject gps_outage", "--control-port", "1"])) == 1  # nobody listens
    assert run(parser.parse_args(["--send", "fly away"])) == 2


def test_fault_switch_takes_parameters():
    assert _args("--fault", "gps_jump:north_m=3,east_m=-4", "--fault", "can_garbage").fault == [
        ("gps_jump", {"north_m": 3.0, "east_m": -4.0}), ("can_garbage", {})]


def test_rate_schedules_are_exact_and_validated():
    for hz in (1, 2, 3, 4, 5, 7, 10, 25, 33, 100):
        schedule = RateSchedule(hz, phase_ticks=13)
        assert sum(schedule.due(tick) for tick in range(1000)) == hz * 10
    for bad in (0, 101, 2.5):
        with pytest.raises(ValueError):
            RateSchedule(bad)


@pytest.mark.parametrize("field, value", [
    ("sea_state", "typhoon"), ("speed_curve", "cubic"), ("emulate", frozenset({"sonar"})), ("wheelbase_m", 0.0),
    ("water_depth_m", -1.0), ("gps_latency_s", 11.0), ("start_lat_deg", 91.0), ("current_north_mps", math.nan),
    ("humidity_ratio", 55.0), ("air_pressure_pa", 1.0), ("solar_w", -5.0), ("air_temperature_c", math.inf),
])
def test_impossible_plant_configs_are_refused(field, value):
    with pytest.raises(ValueError, match=field.split("_")[0]):
        PlantConfig(**{field: value})


def test_things_that_are_not_frames_are_counted_and_ignored():
    plant = Plant(PlantConfig())
    plant.step(0.0, [None, b"\x01\x02", "frame"])
    assert plant.rejected_frames["not_a_can_message"] == 3
