"""Field use over a telemetry radio: the autopilot on a serial port at 57600, MAVSDK on the other end."""
from __future__ import annotations

import asyncio
import math

import pytest
from mavsdk.asyncio import ComponentType, Configuration, Mavsdk
from mavsdk.asyncio.plugins.action import ActionAsync
from mavsdk.asyncio.plugins.mission_raw import MissionItem, MissionRawAsync
from mavsdk.asyncio.plugins.param import ParamAsync
from mavsdk.asyncio.plugins.telemetry import TelemetryAsync
from mavsdk_streams import first
from pty_bridge import PtyBridge
from sitl_process import SitlProcess



async def test_mavsdk_over_a_serial_radio_link(tmp_path):
    with PtyBridge() as radios:
        boat_port, ground_port = radios.paths
        endpoints = f'[mavlink]\nendpoints = ["serial:{boat_port}:57600"]\n'
        with SitlProcess(tmp_path, "--gps-startup", "1", config=endpoints) as sitl:
            config = Configuration.create_with_component_type(ComponentType.GROUND_STATION)
            async with Mavsdk(config) as mavsdk:
                await mavsdk.add_any_connection(f"serial://{ground_port}:57600")
                system = await mavsdk.first_autopilot(timeout_s=30.0)
                assert system is not None, sitl.log()
                position = await first(TelemetryAsync(system).subscribe_position(),
                                        lambda p: not math.isnan(p.latitude_deg))
                assert position.latitude_deg == pytest.approx(36.9639, abs=1e-3)

                raw = MissionRawAsync(system)
                plan = [MissionItem(seq=i, frame=6, command=16, current=int(i == 0), autocontinue=1, param1=0.0,
                                    param2=0.0, param3=0.0, param4=math.nan, x=369639000 + 4000 * i,
                                    y=-1220023000, z=0.0, mission_type=0) for i in range(6)]
                await asyncio.wait_for(raw.upload_mission(plan), 15.0)
                downloaded = await asyncio.wait_for(raw.download_mission(), 15.0)
                assert [(i.x, i.y) for i in downloaded[1:]] == [(i.x, i.y) for i in plan[1:]]

                params = ParamAsync(system)
                await asyncio.wait_for(params.set_param_float("WP_SWITCH_DIST", 12.0), 10.0)
                assert await asyncio.wait_for(params.get_param_float("WP_SWITCH_DIST"), 10.0) == 12.0
                await asyncio.wait_for(ActionAsync(system).arm(), 10.0)
                assert await first(TelemetryAsync(system).subscribe_armed(), bool)
