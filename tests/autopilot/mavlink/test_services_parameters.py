"""Parameter protocol through MAVLink bytes, against the real `autopilot.params` table."""
from __future__ import annotations

import math
import random
import struct

import pytest

from autopilot.api import Mode
from autopilot.mavlink import MavlinkServices
from autopilot.params import PARAMETERS
from services_fake_core import FakeCore
from services_gcs_clients import fetch_all_params
from services_harness import GroundStation, Harness, mavlink

REAL32 = mavlink.MAV_PARAM_TYPE_REAL32
QGC_ROVER_SETUP_PARAMS = (
    ["RCMAP_ROLL", "RCMAP_PITCH", "RCMAP_YAW", "RCMAP_THROTTLE", "COMPASS_DEV_ID", "COMPASS_DEV_ID2",
     "COMPASS_DEV_ID3", "COMPASS_DEC", "BATT_MONITOR"]
    + [f"COMPASS_OFS{n}_{a}" for n in ("", "2", "3") for a in "XYZ"]
    + [f"INS_ACCOFFS_{a}" for a in "XYZ"]
    # Flight Modes page (ArduRover names), Sensors page, Power page
    + [f"MODE{i}" for i in range(1, 7)] + ["MODE_CH"] + [f"RC{n}_OPTION" for n in range(6, 17)]
    + ["AHRS_ORIENTATION", "BATT_CAPACITY", "BATT_ARM_VOLT", "BATT2_MONITOR"]
)


def make(profile="rover", station=None):
    core = FakeCore()
    return core, Harness(MavlinkServices(core, profile=profile), *([station] if station else []))


def set_param(h, name, value):
    h.send(h.gcs.mav.param_set_encode(1, 1, name.encode(), value, REAL32))


def test_full_download_with_loss_gets_every_parameter_as_real32():
    gs = GroundStation("qgc", rng=random.Random(7), drop_up=0.1, drop_down=0.1)
    core, h = make(station=gs)
    params = fetch_all_params(h)
    core_names = [spec.name for spec in PARAMETERS]
    assert set(core_names) | set(QGC_ROVER_SETUP_PARAMS) <= set(params)
    assert gs.dropped > 0
    assert {kind for _, kind, _ in params.values()} == {REAL32}
    for spec in PARAMETERS:
        value, _, index = params[spec.name]
        assert value == pytest.approx(spec.default, rel=1e-6)
        assert index == core_names.index(spec.name)
    # rover identity: the flight-mode slots name SeaSlug modes by their Rover numbers
    assert [params[f"MODE{i}"][0] for i in range(1, 7)] == [0, 4, 10, 11, 15, 0]
    assert params["FRAME_CLASS"][0] == 2 and params["BATT_MONITOR"][0] == 4
    # one monitored bank, as BATTERY_STATUS reports one; its capacity in mAh so QGC shows a number
    assert params["BATT_CAPACITY"][0] == 220_000 and params["BATT2_MONITOR"][0] == 0


def test_real32_bytes_are_the_same_for_bytewise_and_c_cast_readers():
    core, h = make()
    h.send(h.gcs.mav.param_request_read_encode(1, 1, b"GPS_STARTUP_FIX", -1))
    msg = h.gcs.received("PARAM_VALUE")[0]
    raw = struct.pack("<f", msg.param_value)
    assert struct.unpack("<f", raw)[0] == 5.0 and msg.param_type == REAL32   # not int bits 0x00000005


def test_generic_profile_serves_only_the_core_table():
    core, h = make("generic")
    params = fetch_all_params(h)
    assert set(params) == {spec.name for spec in PARAMETERS}


def test_read_by_index_and_by_name():
    core, h = make()
    h.send(h.gcs.mav.param_request_read_encode(1, 1, b"", 0))
    h.send(h.gcs.mav.param_request_read_encode(1, 1, b"L2_TSTAR", -1))
    first, named = h.gcs.received("PARAM_VALUE")
    assert (first.param_id, first.param_index) == (PARAMETERS[0].name, 0)
    assert (named.param_id, named.param_value) == ("L2_TSTAR", 12.0)


@pytest.mark.parametrize("request_args, reason", [((b"NO_SUCH", -1), "Unknown parameter"),
                                                  ((b"", 5000), "No parameter at index 5000")])
def test_read_refusals(request_args, reason):
    core, h = make()
    h.send(h.gcs.mav.param_request_read_encode(1, 1, *request_args))
    assert h.gcs.received("PARAM_VALUE") == []
    assert reason in h.gcs.texts()[0]


def test_set_echoes_the_new_value_and_asks_for_a_save():
    core, h = make()
    set_param(h, "L2_TSTAR", 15.0)
    echo = h.gcs.received("PARAM_VALUE")[0]
    assert (echo.param_id, echo.param_value, echo.param_type) == ("L2_TSTAR", 15.0, REAL32)
    assert core.params.get("L2_TSTAR") == 15.0
    assert h.services.take_save_request() is True and h.services.take_save_request() is False


@pytest.mark.parametrize("name, value, reason", [
    ("L2_TSTAR", 500.0, "out of range"),
    ("L2_TSTAR", math.nan, "not finite"),
    ("GPS_STARTUP_FIX", 2.5, "whole number"),
    ("RCMAP_YAW", 2.0, "fixed"),
])
def test_set_refusals_echo_the_value_in_force(name, value, reason):
    core, h = make()
    before = h.services.parameters.value(name)
    set_param(h, name, value)
    echo = h.gcs.received("PARAM_VALUE")[0]
    assert echo.param_id == name and echo.param_value == before
    assert reason in h.gcs.texts()[0]
    assert h.services.take_save_request() is False


def test_locked_parameter_refused_in_auto_but_unlocked_one_accepted():
    core, h = make()
    core.update(mode=Mode.AUTO)
    set_param(h, "L2_TSTAR", 20.0)
    set_param(h, "MAN_TIMEOUT", 2.0)
    echoes = h.gcs.received("PARAM_VALUE")
    assert [(e.param_id, e.param_value) for e in echoes] == [("L2_TSTAR", 12.0), ("MAN_TIMEOUT", 2.0)]
    assert "cannot be changed in auto" in h.gcs.texts()[0]


def test_set_unknown_name_is_refused_with_statustext():
    core, h = make()
    set_param(h, "BOGUS", 1.0)
    assert h.gcs.received("PARAM_VALUE") == []
    assert "Unknown parameter 'BOGUS'" in h.gcs.texts()[0]


def test_list_is_paced_for_the_radio():
    core, h = make()
    h.send(h.gcs.mav.param_request_list_encode(1, 1))
    h.run(0.2)
    assert len(h.gcs.received("PARAM_VALUE")) == 10       # 50 per second on the radio stream set


def test_set_addressed_elsewhere_is_ignored():
    core, h = make()
    h.send(h.gcs.mav.param_set_encode(9, 1, b"L2_TSTAR", 15.0, REAL32))
    assert h.gcs.inbox == [] and core.params.get("L2_TSTAR") == 12.0


def test_preflight_storage_write_requests_a_save():
    core, h = make()
    h.send(h.gcs.mav.command_long_encode(1, 1, mavlink.MAV_CMD_PREFLIGHT_STORAGE, 0, 1, 0, 0, 0, 0, 0, 0))
    assert h.gcs.received("COMMAND_ACK")[0].result == mavlink.MAV_RESULT_ACCEPTED
    assert h.services.take_save_request() is True
    h.send(h.gcs.mav.command_long_encode(1, 1, mavlink.MAV_CMD_PREFLIGHT_STORAGE, 0, 2, 0, 0, 0, 0, 0, 0))
    assert h.gcs.received("COMMAND_ACK")[1].result == mavlink.MAV_RESULT_UNSUPPORTED
