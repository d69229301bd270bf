"""Helpers for link tests: pymavlink peers polled without blocking the event loop.

A module of its own (not conftest): another test folder's conftest would shadow `import conftest`.
"""
import asyncio

import mavlink_dialect

MAV = mavlink_dialect.mavlink()
MAVUTIL = mavlink_dialect.mavutil()


async def recv_type(conn, msg_type, timeout=3.0, src_system=None):
    """Next message of `msg_type` (from `src_system`, if given) on a pymavlink connection, polling so
    the event loop keeps running."""
    loop = asyncio.get_running_loop()
    deadline = loop.time() + timeout
    while loop.time() < deadline:
        message = conn.recv_match(type=msg_type, blocking=False)
        if message is not None and src_system in (None, message.get_srcSystem()):
            return message
        if message is not None:
            continue
        await asyncio.sleep(0.005)
    return None


def gcs_heartbeat(conn):
    conn.mav.heartbeat_send(MAV.MAV_TYPE_GCS, MAV.MAV_AUTOPILOT_INVALID, 0, 0, MAV.MAV_STATE_ACTIVE)


async def until(predicate, timeout=5.0):
    """Wait, letting the loop run, until `predicate()` holds; AssertionError after `timeout`."""
    loop = asyncio.get_running_loop()
    deadline = loop.time() + timeout
    while not predicate():
        if loop.time() > deadline:
            raise AssertionError("condition not reached in time")
        await asyncio.sleep(0.01)


async def beat_as_boat(link, custom_mode: int) -> None:
    """HEARTBEAT of an ArduPilot-identity boat every 0.2 s on `link`, until cancelled."""
    while True:
        link.send(MAV.MAVLink_heartbeat_message(MAV.MAV_TYPE_SURFACE_BOAT, MAV.MAV_AUTOPILOT_ARDUPILOTMEGA,
                                                MAV.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, custom_mode, 4, 3))
        await asyncio.sleep(0.2)
