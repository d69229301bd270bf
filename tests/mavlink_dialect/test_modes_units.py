"""The shared mode table and unit helpers."""
import math

import pytest

import mavlink_dialect
from mavlink_dialect import modes
from mavlink_dialect.modes import SeaSlugMode
from mavlink_dialect.units import e7_to_deg, lat_to_e7, lon_to_e7

mav = mavlink_dialect.mavlink()


def test_mode_values_match_the_xml_enum():
    for mode in SeaSlugMode:
        assert getattr(mav, f"SEASLUG_MODE_{mode.name}") == mode.value


def test_spelled_out_mavlink_constants_match_the_generated_dialect():
    assert modes.MODE_FLAG_CUSTOM_MODE_ENABLED == mav.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED
    assert modes.MODE_FLAG_AUTO_ENABLED == mav.MAV_MODE_FLAG_AUTO_ENABLED
    assert modes.MODE_FLAG_GUIDED_ENABLED == mav.MAV_MODE_FLAG_GUIDED_ENABLED
    assert modes.MODE_FLAG_STABILIZE_ENABLED == mav.MAV_MODE_FLAG_STABILIZE_ENABLED
    assert modes.MODE_FLAG_MANUAL_INPUT_ENABLED == mav.MAV_MODE_FLAG_MANUAL_INPUT_ENABLED
    assert modes.MODE_FLAG_SAFETY_ARMED == mav.MAV_MODE_FLAG_SAFETY_ARMED
    assert modes.STANDARD_MODE_MISSION == mav.MAV_STANDARD_MODE_MISSION
    assert modes.STANDARD_MODE_SAFE_RECOVERY == mav.MAV_STANDARD_MODE_SAFE_RECOVERY
    assert modes.MODE_PROPERTY_NOT_USER_SELECTABLE == mav.MAV_MODE_PROPERTY_NOT_USER_SELECTABLE


@pytest.mark.parametrize("mode,rover", [(SeaSlugMode.MANUAL, 0), (SeaSlugMode.HOLD, 4),
                                        (SeaSlugMode.AUTO, 10), (SeaSlugMode.RETURN, 11),
                                        (SeaSlugMode.GUIDED, 15)])
def test_rover_custom_mode_round_trip(mode, rover):
    assert modes.custom_mode(mode) == rover
    assert modes.mode_from_custom_mode(rover) is mode


def test_fault_reports_as_hold_but_cannot_be_commanded():
    assert modes.custom_mode(SeaSlugMode.FAULT) == 4
    assert modes.mode_from_custom_mode(4) is SeaSlugMode.HOLD
    assert not modes.info(SeaSlugMode.FAULT).user_selectable
    assert modes.info(SeaSlugMode.FAULT).mode_properties == mav.MAV_MODE_PROPERTY_NOT_USER_SELECTABLE


def test_unknown_rover_modes_are_refused():
    for rover in (1, 3, 12, 16, 9999):
        assert modes.mode_from_custom_mode(rover) is None


def test_loiter_is_ardurovers_mode_5_and_a_position_hold():
    assert modes.mode_from_custom_mode(5) is SeaSlugMode.LOITER
    assert modes.info(SeaSlugMode.LOITER).name == "Loiter"
    assert modes.info(SeaSlugMode.LOITER).standard_mode == mav.MAV_STANDARD_MODE_POSITION_HOLD
    assert modes.mode_from_standard_mode(mav.MAV_STANDARD_MODE_POSITION_HOLD) is SeaSlugMode.LOITER
    assert SeaSlugMode.LOITER == mav.SEASLUG_MODE_LOITER


def test_base_mode_flags_like_ardupilot_rover():
    assert modes.base_mode(SeaSlugMode.MANUAL, armed=True) == 1 | 64 | 128
    assert modes.base_mode(SeaSlugMode.AUTO, armed=True) == 1 | 4 | 8 | 128
    assert modes.base_mode(SeaSlugMode.HOLD, armed=False) == 1
    assert modes.base_mode(SeaSlugMode.RETURN, armed=False) == 1 | 4 | 8


def test_set_mode_with_custom_flag_uses_custom_mode():
    assert modes.mode_from_set_mode(1, 10) is SeaSlugMode.AUTO
    assert modes.mode_from_set_mode(1 | 128, 11) is SeaSlugMode.RETURN
    assert modes.mode_from_set_mode(1, 7) is None


def test_set_mode_without_custom_flag_follows_the_thesis():
    assert modes.mode_from_set_mode(4, 0) is SeaSlugMode.AUTO
    assert modes.mode_from_set_mode(64, 0) is SeaSlugMode.MANUAL
    assert modes.mode_from_set_mode(4 | 64, 0) is None
    assert modes.mode_from_set_mode(0, 0) is None


def test_standard_modes():
    assert modes.mode_from_standard_mode(mav.MAV_STANDARD_MODE_MISSION) is SeaSlugMode.AUTO
    assert modes.mode_from_standard_mode(mav.MAV_STANDARD_MODE_SAFE_RECOVERY) is SeaSlugMode.RETURN
    assert modes.mode_from_standard_mode(mav.MAV_STANDARD_MODE_TAKEOFF) is None
    assert modes.mode_from_standard_mode(mav.MAV_STANDARD_MODE_NON_STANDARD) is None


def test_available_modes_have_unique_names_and_numbers():
    listed = modes.available_modes()
    assert len({entry.name for entry in listed}) == len({entry.rover_custom_mode for entry in listed}) == len(listed)
    assert {entry.mode for entry in listed} == set(SeaSlugMode) - {SeaSlugMode.FAULT}  # Fault reports as Hold


def test_lat_lon_e7():
    assert lat_to_e7(36.9628) == 369628000
    assert lon_to_e7(-122.0016) == -1220016000
    assert e7_to_deg(369628000) == pytest.approx(36.9628)
    assert lon_to_e7(180.0) == 1800000000


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf, 90.0001, -91.0])
def test_lat_refuses_impossible_values(bad):
    with pytest.raises(ValueError, match="latitude"):
        lat_to_e7(bad)


def test_lon_refuses_impossible_values():
    with pytest.raises(ValueError, match="longitude"):
        lon_to_e7(180.5)
