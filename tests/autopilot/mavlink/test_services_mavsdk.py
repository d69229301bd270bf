"""A real MAVSDK 4 client against the services, in real time over loopback UDP.

The services run inside the lead's `AutopilotShell` with the real `AutopilotCore`, the gcs_bridge
`MavlinkLink` (udpin on 127.0.0.1) and an in-process python-can virtual bus with no sensors on it.
"""
from __future__ import annotations

import asyncio
import math
import socket

import can
import pytest
from mavsdk.asyncio import ComponentType, Configuration, Mavsdk
from mavsdk.asyncio.plugins.mission_raw import MissionItem, MissionRawAsync
from mavsdk.asyncio.plugins.param import ParamAsync

from autopilot.core import AutopilotCore
from autopilot.mavlink import MavlinkServices
from autopilot.shell.service import AutopilotShell
from gcs_bridge.link import MavlinkLink


def free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def raw_waypoint(seq: int, lat: float, lon: float) -> MissionItem:
    return MissionItem(seq=seq, frame=0 if seq == 0 else 3, command=16, current=int(seq == 0), autocontinue=1, param1=0.0, param2=0.0,
                       param3=0.0, param4=math.nan, x=round(lat * 1e7), y=round(lon * 1e7), z=0.0, mission_type=0)


async def test_mavsdk_uploads_downloads_and_sets_parameters():
    port = free_udp_port()
    core = AutopilotCore()
    services = MavlinkServices(core, profile="rover", telemetry="full")
    bus = can.Bus(interface="virtual", channel=f"services-mavsdk-{port}")
    stop = asyncio.Event()
    async with MavlinkLink([f"udpin:127.0.0.1:{port}"]) as link:
        shell = AutopilotShell(core, services, bus, link)
        running = asyncio.ensure_future(shell.run(stop))
        config = Configuration.create_with_component_type(ComponentType.GROUND_STATION)
        try:
            async with Mavsdk(config) as mavsdk:
                await mavsdk.add_any_connection(f"udpout://127.0.0.1:{port}")
                system = await mavsdk.first_autopilot(timeout_s=15.0)
                assert system is not None

                mission = MissionRawAsync(system)
                plan = [raw_waypoint(0, 36.9630, -122.0030)]                 # home slot (ArduPilot identity)
                plan += [raw_waypoint(i, 36.9640 + i * 3e-4, -122.0020) for i in range(1, 6)]
                await asyncio.wait_for(mission.upload_mission(plan), 10.0)
                assert len(core.mission.items()) == 5
                assert core.mission.items()[2].x == pytest.approx(36.9640 + 3 * 3e-4)
                downloaded = await asyncio.wait_for(mission.download_mission(), 10.0)
                assert [(item.x, item.y) for item in downloaded[1:]] == [(p.x, p.y) for p in plan[1:]]

                params = ParamAsync(system)
                assert await asyncio.wait_for(params.get_param_float("L2_TSTAR"), 10.0) == 12.0
                await asyncio.wait_for(params.set_param_float("L2_TSTAR", 14.0), 10.0)
                assert core.params.get("L2_TSTAR") == 14.0
                assert services.take_save_request()
        finally:
            stop.set()
            await asyncio.wait_for(running, 5.0)
            bus.shutdown()
