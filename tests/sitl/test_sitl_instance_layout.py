"""Where SITL instance N lives, and what `seaslug autopilot --sitl-instance N --out URL` makes of a config."""
from __future__ import annotations

import argparse
from pathlib import Path

import pytest

from autopilot.shell.cli import config_from_args, configure
from seaslug.config import load_config
from seaslug.sitl import _forget_state
from seaslug.sitl_instance import sitl_instance


def _config(tmp_path: Path):
    path = tmp_path / "c.toml"
    path.write_text(f'[sitl]\nstate_directory = "{tmp_path / "sitl"}"\ncan_hub_port = 30000\n')
    return path


def test_instance_n_moves_system_id_ports_and_state(tmp_path):
    cfg = load_config(_config(tmp_path))
    zero, three = sitl_instance(cfg, 0), sitl_instance(cfg, 3)
    assert (zero.system_id, zero.can_hub_port, zero.plant_control_port, zero.mavsdk_port) == (1, 30000, 29537, 14540)
    assert (three.system_id, three.can_hub_port, three.plant_control_port, three.mavsdk_port) == (4, 30030, 29567, 14543)
    assert three.state_directory == tmp_path / "sitl" / "3"
    assert three.endpoint("udpout:127.0.0.1:14540") == "udpout:127.0.0.1:14543"
    assert three.endpoint("udpout:127.0.0.1:14550") == "udpout:127.0.0.1:14550"   # QGC shows them all
    assert three.endpoint("serial:/dev/ttyUSB0:14540") == "serial:/dev/ttyUSB0:14540"


@pytest.mark.parametrize("number", [-1, 255])
def test_instances_outside_the_system_id_range_are_refused(tmp_path, number):
    with pytest.raises(ValueError, match="instance must be 0..254"):
        sitl_instance(load_config(_config(tmp_path)), number)


def test_the_autopilot_as_an_instance_never_uses_the_boats_state(tmp_path):
    parser = argparse.ArgumentParser()
    configure(parser)
    args = parser.parse_args(["--config", str(_config(tmp_path)), "--sitl-instance", "2",
                              "--out", "udpout:10.1.2.3:14550", "--out", "udpin:0.0.0.0:14560"])
    cfg = config_from_args(args)
    boat = load_config()
    assert cfg.section("vehicle")["system_id"] == 3
    assert cfg.section("mavlink")["endpoints"] == ["udpout:127.0.0.1:14550", "udpout:127.0.0.1:14542",
                                                  "udpout:10.1.2.3:14550", "udpin:0.0.0.0:14560"]
    assert cfg.section("sitl")["can_hub_port"] == 30020
    state = tmp_path / "sitl" / "2"
    assert cfg.path("parameters", "storage") == state / "parameters.json"
    assert cfg.path("parameters", "mission_storage") == state / "mission.json"
    assert cfg.path("log", "directory") == state / "logs"
    for section, key in (("parameters", "storage"), ("parameters", "mission_storage"), ("log", "directory")):
        assert cfg.path(section, key) != boat.path(section, key)


def test_out_adds_to_the_configured_endpoints_on_the_boat_too():
    parser = argparse.ArgumentParser()
    configure(parser)
    cfg = config_from_args(parser.parse_args(["--out", "serial:/dev/ttyUSB0:57600"]))
    assert cfg.section("mavlink")["endpoints"] == [*load_config().section("mavlink")["endpoints"],
                                                  "serial:/dev/ttyUSB0:57600"]


def _stored_state(tmp_path: Path):
    instance = sitl_instance(load_config(_config(tmp_path)), 0)
    instance.state_directory.mkdir(parents=True)
    instance.parameters_path.write_text("{}")
    instance.mission_path.write_text("{}")
    return instance


def test_a_fresh_run_forgets_the_mission_and_keeps_the_parameters(tmp_path):
    instance = _stored_state(tmp_path)
    assert _forget_state(instance, wipe=False, resume_mission=False) == ["mission.json"]
    assert instance.parameters_path.exists() and not instance.mission_path.exists()


def test_resume_mission_keeps_both_and_wipe_removes_both(tmp_path):
    instance = _stored_state(tmp_path)
    assert _forget_state(instance, wipe=False, resume_mission=True) == []
    assert instance.mission_path.exists()
    assert sorted(_forget_state(instance, wipe=True, resume_mission=True)) == ["mission.json", "parameters.json"]
    assert not instance.parameters_path.exists() and not instance.mission_path.exists()
