"""Against the real `seaslug sitl` (plant + autopilot, real time) on private loopback ports: upload,
download and compare missions through MAVSDK, then start and watch a short relative mission."""
import asyncio
import socket
import subprocess
import sys
import time

import pytest

from survey import Outcome, VehicleError, connect, mission_from_offsets, thesis_mission, thesis_pattern, watch_mission


def _free_port(kind: int) -> int:
    with socket.socket(socket.AF_INET, kind) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def sitl(tmp_path_factory):
    directory = tmp_path_factory.mktemp("sitl")
    port = _free_port(socket.SOCK_DGRAM)
    config = directory / "sitl.toml"
    config.write_text(
        f'[mavlink]\nendpoints = ["udpout:127.0.0.1:{port}"]\n'
        f'[sitl]\ncan_hub_port = {_free_port(socket.SOCK_STREAM)}\nstate_directory = "{directory}/state"\n'
    )
    process = subprocess.Popen(
        [sys.executable, "-m", "seaslug.cli", "sitl", "--config", str(config), "--rudder", "calibrated", "--gps-startup", "1",
         "--control-port", "0", "--autopilot-log-level", "WARNING"],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )
    try:
        yield f"udpin://127.0.0.1:{port}"
    finally:
        process.terminate()
        process.wait(timeout=20)


async def test_upload_download_compare_against_sitl(sitl):
    async with connect(sitl, timeout_s=20) as boat:
        assert boat.home_first  # the default "rover" profile keeps home in item 0
        for mission in (thesis_pattern("bowtie"), thesis_mission("trapezoid"), thesis_pattern("algal_bloom")):
            await boat.upload(mission, verify=True)
            assert await boat.download() == mission


async def test_watch_a_short_relative_mission_to_completion_against_sitl(sitl):
    mission = mission_from_offsets([(18.0, 0.0)], "dash")  # 18 m dead ahead of the SITL start heading (north)
    async with connect(sitl, timeout_s=20) as boat:
        await boat.upload(mission, verify=True)
        deadline = time.monotonic() + 30.0
        while True:  # Auto is refused (TEMPORARILY_REJECTED) until the estimator has a GPS fix
            try:
                await boat.start()
                break
            except VehicleError as exc:
                if "TEMPORARILY_REJECTED" not in str(exc) or time.monotonic() > deadline:
                    raise
                await asyncio.sleep(0.5)
        seen = []
        final = await watch_mission(boat, 1.9, seen.append, period_s=0.2)
    assert final.outcome is Outcome.COMPLETE, final.reason
    assert final.current == 1 and final.total == 1
    assert any(s.distance_to_go_m > 3.0 for s in seen)
    assert final.battery_voltage_v  # BATTERY_STATUS of the power node's banks
