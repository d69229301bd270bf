"""A real headless MAVProxy loads a waypoint file into the services (a waypoint file, as an operator does)."""
from __future__ import annotations

import asyncio
import os
import socket
import sys
from pathlib import Path

import can
import pytest

from autopilot.core import AutopilotCore
from autopilot.mavlink import MavlinkServices
from autopilot.shell.service import AutopilotShell
from gcs_bridge.link import MavlinkLink
from survey.formats import wpl_text
from survey.model import mission_from_positions

MAVPROXY = Path(sys.executable).with_name("mavproxy.py")
WAYPOINTS = """QGC WPL 110
0\t1\t0\t16\t0\t0\t0\t0\t36.963000\t-122.003000\t0.000000\t1
1\t0\t3\t16\t0\t0\t0\t0\t36.964000\t-122.002000\t0.000000\t1
2\t0\t3\t16\t0\t0\t0\t0\t36.965000\t-122.002000\t0.000000\t1
3\t0\t3\t16\t0\t0\t0\t0\t36.965000\t-122.000500\t0.000000\t1
"""


def free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


# The same three waypoints as seaslug writes them: its home row 0 keeps MAVProxy from losing one.
SEASLUG_WAYPOINTS = wpl_text(mission_from_positions([(36.964, -122.002), (36.965, -122.002), (36.965, -122.0005)]))


@pytest.mark.parametrize("waypoints", [WAYPOINTS, SEASLUG_WAYPOINTS], ids=["mission_planner_file", "seaslug_file"])
async def test_mavproxy_wp_load(tmp_path, waypoints):
    (tmp_path / "mission.waypoints").write_text(waypoints)
    port = free_udp_port()
    core = AutopilotCore()
    services = MavlinkServices(core, profile="rover", telemetry="full")
    bus = can.Bus(interface="virtual", channel=f"services-mavproxy-{port}")
    stop = asyncio.Event()
    async with MavlinkLink([f"udpin:127.0.0.1:{port}"]) as link:
        shell = AutopilotShell(core, services, bus, link)
        running = asyncio.ensure_future(shell.run(stop))
        proxy = await asyncio.create_subprocess_exec(
            sys.executable, str(MAVPROXY), f"--master=udpout:127.0.0.1:{port}", "--target-system=1",
            "--target-component=1", "--daemon", f"--state-basedir={tmp_path}",
            "--default-modules=wp,param,cmdlong,mode", f"--cmd=wp load {tmp_path / 'mission.waypoints'}",
            stdout=asyncio.subprocess.PIPE, stderr=asyncio.subprocess.STDOUT, stdin=asyncio.subprocess.DEVNULL,
            env={**os.environ, "MAVLINK20": "1"})
        try:
            loop = asyncio.get_running_loop()
            deadline = loop.time() + 12.0
            while len(core.mission.items()) < 3 and loop.time() < deadline:
                await asyncio.sleep(0.05)
        finally:
            proxy.terminate()
            output = (await asyncio.wait_for(proxy.communicate(), 10.0))[0].decode(errors="replace")
            stop.set()
            await asyncio.wait_for(running, 5.0)
            bus.shutdown()
    items = core.mission.items()
    assert len(items) == 3, output
    assert [(item.x, item.y) for item in items] == [(pytest.approx(36.964), pytest.approx(-122.002)),
                                                    (pytest.approx(36.965), pytest.approx(-122.002)),
                                                    (pytest.approx(36.965), pytest.approx(-122.0005))]
    assert "ACCEPTED" in output
