"""MAVProxy, headless, against the real SITL: load a waypoint file, list it back identical, switch modes."""
from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

from sitl_process import SitlProcess, free_port

MAVPROXY = Path(sys.executable).with_name("mavproxy.py")
WAYPOINTS = """QGC WPL 110
0\t1\t0\t16\t0.000000\t0.000000\t0.000000\t0.000000\t36.963938\t-122.002254\t0.000000\t1
1\t0\t3\t16\t0.000000\t0.000000\t0.000000\t0.000000\t36.964500\t-122.002000\t0.000000\t1
2\t0\t3\t16\t0.000000\t0.000000\t0.000000\t0.000000\t36.965500\t-122.002000\t0.000000\t1
3\t0\t3\t16\t0.000000\t0.000000\t0.000000\t0.000000\t36.965500\t-122.000500\t0.000000\t1
"""


def _waypoint_rows(text: str) -> list[list[str]]:
    """Rows after item 0 (home: the boat reports its own), numbers compared at file precision."""
    rows = [line.split("\t") for line in text.strip().splitlines()[2:]]
    return [[f"{float(value):.6f}" for value in row] for row in rows]


def test_mavproxy_loads_lists_back_and_switches_modes(tmp_path):
    port = free_port()
    config = f'[mavlink]\nendpoints = ["udpout:127.0.0.1:{port}"]\n'
    mission = tmp_path / "mission.waypoints"
    mission.write_text(WAYPOINTS)
    saved = tmp_path / "listed.waypoints"
    with SitlProcess(tmp_path, "--gps-startup", "1", config=config) as sitl:
        script = [(f"wp load {mission}", 3.0), ("wp list", 3.0), (f"wp save {saved}", 1.0),
                  ("mode HOLD", 2.0), ("mode MANUAL", 2.0)]
        proxy = subprocess.Popen(
            [sys.executable, str(MAVPROXY), f"--master=udpin:127.0.0.1:{port}", f"--state-basedir={tmp_path}",
             "--default-modules=wp,param,cmdlong,mode", "--target-system=1", "--target-component=1"],
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
            env={**os.environ, "MAVLINK20": "1"})
        try:
            time.sleep(5)  # MAVProxy reads stdin only once the link is up
            for command, pause in script:  # typed with pauses, as a person would
                proxy.stdin.write(command + "\n")
                proxy.stdin.flush()
                time.sleep(pause)
            output, _ = proxy.communicate("exit\n", timeout=30)
        finally:
            if proxy.poll() is None:
                proxy.kill()
        assert "Sent all 4 waypoints" in output or "Loaded 4 waypoints" in output, output + sitl.log()
        assert saved.exists(), output
        assert _waypoint_rows(saved.read_text()) == _waypoint_rows(WAYPOINTS)
        assert "HOLD" in output and "MANUAL" in output
