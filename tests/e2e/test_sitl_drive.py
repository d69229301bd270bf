"""Walking skeleton end to end: `seaslug sitl`, a pymavlink ground station on UDP 14550, a boat that drives."""
from __future__ import annotations

import math
import time

import mavlink_dialect
from sitl_process import SitlProcess

mavutil = mavlink_dialect.mavutil()


def _distance_m(lat1, lon1, lat2, lon2) -> float:
    north = (lat2 - lat1) * 111_320.0
    east = (lon2 - lon1) * 111_320.0 * math.cos(math.radians(lat1))
    return math.hypot(north, east)


def _wait_heartbeat(gcs, timeout: float):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        msg = gcs.recv_match(type="HEARTBEAT", blocking=True, timeout=1.0)
        if msg is not None and msg.get_srcSystem() == 1 and msg.get_srcComponent() == 1:
            return msg
    return None


def test_qgc_port_sees_a_boat_that_manual_control_drives(tmp_path):
    with SitlProcess(tmp_path) as sitl:
        gcs = mavutil.mavlink_connection("udpin:127.0.0.1:14550", source_system=255, source_component=190,
                                         dialect=mavlink_dialect.DIALECT_NAME)
        try:
            heartbeat = _wait_heartbeat(gcs, timeout=40.0)
            assert heartbeat is not None, "no heartbeat from 1:1 on UDP 14550\n" + sitl.log()
            assert heartbeat.type == mavutil.mavlink.MAV_TYPE_SURFACE_BOAT
            assert heartbeat.get_msgbuf()[0] == 0xFD, "heartbeat is not MAVLink 2"

            gcs.mav.command_long_send(1, 1, mavutil.mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 0, 1, 0, 0, 0, 0, 0, 0)
            first = None
            first_heading = None
            moved = turned = 0.0
            deadline = time.monotonic() + 60.0
            next_heartbeat = 0.0
            while time.monotonic() < deadline and not (moved > 10.0 and turned > math.radians(20)):
                now = time.monotonic()
                if now >= next_heartbeat:
                    gcs.mav.heartbeat_send(mavutil.mavlink.MAV_TYPE_GCS, mavutil.mavlink.MAV_AUTOPILOT_INVALID, 0, 0, 0)
                    next_heartbeat = now + 1.0
                # full throttle, rudder half to starboard (QGC's joystick convention, scaled to +-1000)
                gcs.mav.manual_control_send(1, 0, 0, 1000, 500, 0)
                msg = gcs.recv_match(type=["GLOBAL_POSITION_INT", "ATTITUDE"], blocking=True, timeout=0.1)
                if msg is None:
                    continue
                if msg.get_type() == "GLOBAL_POSITION_INT" and msg.lat != 0:
                    lat, lon = msg.lat * 1e-7, msg.lon * 1e-7
                    first = first or (lat, lon)
                    moved = _distance_m(*first, lat, lon)
                elif msg.get_type() == "ATTITUDE":
                    first_heading = msg.yaw if first_heading is None else first_heading
                    turned = abs(math.remainder(msg.yaw - first_heading, math.tau))
            assert moved > 10.0, f"boat moved only {moved:.1f} m\n" + sitl.log()
            assert turned > math.radians(20), f"heading turned only {math.degrees(turned):.1f} deg\n" + sitl.log()
        finally:
            gcs.close()
        assert sitl.stop() == 0, sitl.log()
        assert sitl.leftover_pids() == []
    # the autopilot's datalogger kept every control tick: one tlog, readable by pymavlink
    (tlog,) = (sitl.state_dir / "logs").glob("*.tlog")
    reader = mavutil.mavlink_connection(str(tlog), dialect=mavlink_dialect.DIALECT_NAME)
    ticks = 0
    while reader.recv_match(type="CONTROLLER_DATA") is not None:
        ticks += 1
    assert ticks > 1000  # 100 Hz over more than 10 s of driving
