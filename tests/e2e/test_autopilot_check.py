"""`seaslug autopilot --check`, as run on the dock: config, CAN bus and radio checked, no control loop."""
from __future__ import annotations

import socket
import subprocess
import sys
import threading
import time

import mavlink_dialect
from canbus.hub import HubThread
from pty_bridge import PtyBridge
from sitl_process import free_port

mav = mavlink_dialect.mavlink()


def _check(tmp_path, hub_port: int, endpoints: list[str]) -> subprocess.CompletedProcess:
    config = tmp_path / "boat.toml"
    quoted = ", ".join(f'"{url}"' for url in endpoints)
    config.write_text(f'[can]\ninterface = "socketcand"\n[sitl]\ncan_hub_port = {hub_port}\n'
                      f'[mavlink]\nendpoints = [{quoted}]\n')
    return subprocess.run([sys.executable, "-m", "seaslug.cli", "autopilot", "--config", str(config), "--check"],
                          capture_output=True, text=True, timeout=180)


def _ground_station(path: str, stop: threading.Event) -> None:
    """The far radio: a GCS heartbeat once a second, as QGC sends."""
    sender = mav.MAVLink(None, srcSystem=255, srcComponent=190)
    with open(path, "wb", buffering=0) as radio:
        while not stop.is_set():
            radio.write(mav.MAVLink_heartbeat_message(mav.MAV_TYPE_GCS, mav.MAV_AUTOPILOT_INVALID, 0, 0, 0, 3)
                        .pack(sender))
            stop.wait(0.5)


def test_a_boat_with_bus_traffic_and_a_radio_passes(tmp_path):
    with HubThread(port=0) as hub, PtyBridge() as radios:
        plant = subprocess.Popen([sys.executable, "-m", "seaslug.cli", "sim", "--can-port", str(hub.port),
                                  "--control-port", "-1", "--log-level", "WARNING"])
        stop = threading.Event()
        gcs = threading.Thread(target=_ground_station, args=(radios.paths[1], stop), daemon=True)
        gcs.start()
        try:
            deadline = time.monotonic() + 60
            while hub.stats.frames_in == 0 and time.monotonic() < deadline:
                time.sleep(0.2)
            result = _check(tmp_path, hub.port, [f"serial:{radios.paths[0]}:57600", "udpout:127.0.0.1:14550",
                                                 f"udpin:127.0.0.1:{free_port()}"])
        finally:
            stop.set()
            plant.terminate()
            plant.wait(timeout=30)
    assert result.returncode == 0, result.stdout + result.stderr
    lines = result.stdout.splitlines()
    assert lines[0].startswith("ok   configuration: system id 1")
    assert lines[1].startswith("ok   CAN socketcand can0:") and "frames with" in lines[1]
    assert lines[2].startswith(f"ok   radio serial:{radios.paths[0]}:57600: open; heard HEARTBEAT")
    assert lines[-1] == "seaslug autopilot --check: all passed; the control loop was not started"


def test_a_silent_bus_a_missing_radio_and_a_taken_port_each_say_what_to_do(tmp_path):
    with HubThread(port=0) as hub, socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as taken:
        taken.bind(("127.0.0.1", 0))
        taken_port = taken.getsockname()[1]
        result = _check(tmp_path, hub.port, ["serial:/dev/ttyNoSuchRadio:57600", f"udpin:127.0.0.1:{taken_port}"])
    assert result.returncode == 1
    out = result.stdout
    assert "FAIL CAN socketcand can0: open, but no frame in 2 s: are the nodes powered" in out
    assert "FAIL radio serial:/dev/ttyNoSuchRadio:57600: no such device: is the radio plugged in?" in out
    assert f"FAIL udpin:127.0.0.1:{taken_port}: cannot listen on 127.0.0.1:{taken_port}" in out
    assert "3 failed; the control loop was not started" in out and "Traceback" not in result.stderr


def test_no_can_hub_is_one_line(tmp_path):
    result = _check(tmp_path, free_port(socket.SOCK_STREAM), ["udpout:127.0.0.1:14550"])
    assert result.returncode == 1
    assert "FAIL CAN socketcand can0: no CAN hub listening" in result.stdout
