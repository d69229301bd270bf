"""A real MAVSDK client decodes a SeaSlug message sent by a pymavlink sender over loopback UDP."""
import asyncio
import json
import socket

from mavsdk.asyncio import ComponentType, Configuration, Mavsdk
from mavsdk.asyncio.plugins.mavlink_direct import MavlinkDirectAsync

import mavlink_dialect


def free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


async def send_boat_traffic(conn, mav, stop: asyncio.Event):
    while not stop.is_set():
        conn.mav.heartbeat_send(mav.MAV_TYPE_SURFACE_BOAT, mav.MAV_AUTOPILOT_ARDUPILOTMEGA,
                                mav.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, 10, mav.MAV_STATE_ACTIVE)
        conn.mav.controller_data_send(
            time_boot_ms=123450, last_wp_north=1.0, last_wp_east=2.0, next_wp_north=3.0, next_wp_east=4.0,
            yaw=1.5, pitch=0.0, roll=0.0, x_angle_vel=0.0, y_angle_vel=0.0, z_angle_vel=0.125,
            x_accel=0.0, y_accel=0.0, z_accel=9.75, water_speed=1.5, new_gps_fix=3, lat=369628000,
            lon=-1220016000, sog=1.75, cog=0.5, hdop=0.75, reset=0, north=10.5, east=-4.25,
            north_speed=1.0, east_speed=0.5, yaw_rate=0.0625, a_cmd=-0.25, aim_point_n=20.0,
            aim_point_e=-3.0, crosstrack=1.25, commanded_rudder_angle=0.125, commanded_throttle=0.5,
            rudder_angle=0.0625, throttle=0.5, prop_speed=600.0, mode=mav.SEASLUG_MODE_AUTO, fault_flags=0)
        await asyncio.sleep(0.1)


async def test_mavsdk_mavlink_direct_decodes_controller_data():
    port = free_udp_port()
    mavutil = mavlink_dialect.mavutil()
    mav = mavlink_dialect.mavlink()
    sender = mavutil.mavlink_connection(f"udpout:127.0.0.1:{port}", source_system=1, source_component=1,
                                        dialect=mavlink_dialect.DIALECT_NAME)
    stop = asyncio.Event()
    config = Configuration.create_with_component_type(ComponentType.GROUND_STATION)
    async with Mavsdk(config) as mavsdk:
        await mavsdk.add_any_connection(f"udpin://127.0.0.1:{port}")
        traffic = asyncio.create_task(send_boat_traffic(sender, mav, stop))
        try:
            system = await mavsdk.first_autopilot(timeout_s=10.0)
            assert system is not None
            direct = MavlinkDirectAsync(system)
            await direct.load_custom_xml(mavlink_dialect.xml_path().read_text())
            messages = direct.subscribe_message("CONTROLLER_DATA")
            received = await asyncio.wait_for(messages.__anext__(), timeout=10.0)
            await messages.aclose()
            direct.destroy()
        finally:
            stop.set()
            await traffic
            sender.close()
    fields = json.loads(received.fields_json)
    assert received.message_name == "CONTROLLER_DATA"
    assert received.system_id == 1
    assert fields["message_id"] == 42180
    assert fields["lat"] == 369628000
    assert fields["crosstrack"] == 1.25
    assert fields["mode"] == mav.SEASLUG_MODE_AUTO
