"""`seaslug sitl`'s console: what the boat's MAVLink says, printed once per event as MAVProxy does."""
from __future__ import annotations

import mavlink_dialect
from mavlink_dialect import modes
from seaslug.sitl_console import ConsoleEcho

mav = mavlink_dialect.mavlink()


class Boat:
    """Messages as they arrive: packed by one pymavlink sender, parsed by another."""

    def __init__(self, system_id: int = 2) -> None:
        self.sender = mav.MAVLink(None, srcSystem=system_id, srcComponent=1)
        self.parser = mav.MAVLink(None)

    def __call__(self, msg):
        (parsed,) = self.parser.parse_buffer(msg.pack(self.sender))
        return parsed

    def heartbeat(self, mode: modes.SeaSlugMode, armed: bool = False, system_status: int = 4):
        return self(mav.MAVLink_heartbeat_message(
            mav.MAV_TYPE_SURFACE_BOAT, mav.MAV_AUTOPILOT_ARDUPILOTMEGA, modes.base_mode(mode, armed),
            modes.custom_mode(mode), system_status, 3))


def _fix(boat: Boat) -> list:
    return [boat(mav.MAVLink_gps_raw_int_message(0, 3, 369639381, -1220022535, 0, 100, 100, 0, 0, 10)),
            boat(mav.MAVLink_global_position_int_message(0, 369639381, -1220022535, 0, 0, 0, 0, 0, 9000))]


def _echo(echo: ConsoleEcho, messages) -> list[str]:
    return [line for msg in messages for line in echo.feed(msg)]


def test_ready_once_then_only_changes():
    boat, echo = Boat(), ConsoleEcho(2, "; MAVSDK: udpin://0.0.0.0:14541")
    manual = boat.heartbeat(modes.SeaSlugMode.MANUAL)
    assert _echo(echo, [manual]) == ["boat 2: online in Manual, waiting for a GPS fix"]
    assert _echo(echo, _fix(boat)) == [
        "boat 2: ready: Manual, disarmed, GPS 3D fix at 36.963938, -122.002253, heading 90 deg; "
        "MAVSDK: udpin://0.0.0.0:14541"]
    # telemetry that repeats the state says nothing, however often it comes
    assert _echo(echo, [manual, *_fix(boat), manual, manual]) == []
    assert _echo(echo, [boat.heartbeat(modes.SeaSlugMode.MANUAL, armed=True)] * 3) == ["boat 2: armed"]
    assert _echo(echo, [boat.heartbeat(modes.SeaSlugMode.AUTO, armed=True)] * 3) == ["boat 2: mode Auto"]
    # the boat's own STATUSTEXT says a waypoint was reached; MISSION_ITEM_REACHED would say it twice
    assert _echo(echo, [boat(mav.MAVLink_mission_item_reached_message(2))]) == []
    fault = boat.heartbeat(modes.SeaSlugMode.FAULT, armed=False, system_status=5)
    assert _echo(echo, [fault, fault]) == ["boat 2: mode Fault", "boat 2: disarmed"]


def test_statustext_with_its_severity_when_it_matters():
    boat, echo = Boat(), ConsoleEcho(2)
    warning = boat(mav.MAVLink_statustext_message(mav.MAV_SEVERITY_WARNING, b"Fault trigger: gps bad"))
    info = boat(mav.MAVLink_statustext_message(mav.MAV_SEVERITY_INFO, b"Home set"))
    assert _echo(echo, [warning, info]) == ["boat 2: WARNING: Fault trigger: gps bad", "boat 2: Home set"]


def test_a_boat_that_comes_up_with_a_fix_is_ready_at_once():
    boat, echo = Boat(), ConsoleEcho(2)
    assert _echo(echo, [*_fix(boat), boat.heartbeat(modes.SeaSlugMode.MANUAL)]) == [
        "boat 2: ready: Manual, disarmed, GPS 3D fix at 36.963938, -122.002253, heading 90 deg"]


def test_other_systems_are_not_this_boat():
    echo = ConsoleEcho(2)
    assert _echo(echo, [Boat(system_id=3).heartbeat(modes.SeaSlugMode.MANUAL)]) == []


def test_a_long_statustext_prints_as_one_line():
    boat, echo = Boat(), ConsoleEcho(2)
    text = b"Not ready for Auto: waiting for GPS; core subsystems not ready: imu, dst800, rudder, prop"
    chunks = [boat(mav.MAVLink_statustext_message(mav.MAV_SEVERITY_NOTICE, text[i:i + 50], 7, seq))
              for seq, i in enumerate(range(0, len(text), 50))]
    assert len(chunks) == 2
    assert _echo(echo, chunks) == [f"boat 2: {text.decode()}"]
