"""The README's journeys the way a person runs them: a fresh `seaslug sitl`, then each command as its
own process with pauses, no ground station in between (the only listener here never sends, as
QGroundControl on the machine would not be running). In order, on one SITL:

1. left alone 60 s from its first heartbeat: no fault and nothing at warning or worse; `Not ready for Auto: waiting
   for GPS` until the fix, then the fix;
2. `seaslug mission start` with no mission is refused with the boat's reason and leaves it disarmed;
   `mission upload` -> `mission start` -> 40 s pause (the boat carries on after 30 s of silence)
   -> `mission watch` until complete, exit 0; `vehicle status` says so;
3. the MAVSDK-4 example script (`examples/mavsdk_mission.py`): upload with the mission plugin, arm,
   start, wait until is_mission_finished().
"""
from __future__ import annotations

import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

import mavlink_dialect
from sitl_process import SitlProcess, free_port

mavutil = mavlink_dialect.mavutil()
REPO = Path(__file__).resolve().parents[2]
SEVERITY_WARNING = 4
MAV_STATE_CRITICAL = 5
COMMAND_TIMEOUT_S = 180.0     # one CLI process, generous: a loaded 2-core machine starts MAVSDK slowly
PAUSE_S = 40.0
BOOT_TIMEOUT_S = 150.0        # until the autopilot's first HEARTBEAT (imports take long on a busy machine)
# 80 m ahead, then 40 m to the right, relative to where the boat starts it: about a minute at full
# throttle, longer than the pause
MISSION_CSV = "north_m,east_m\n80,0\n80,40\n"


class Listener:
    """A passive ground-station port: records STATUSTEXT and HEARTBEAT, never sends a byte."""

    def __init__(self, port: int) -> None:
        self.conn = mavutil.mavlink_connection(f"udpin:127.0.0.1:{port}", dialect=mavlink_dialect.DIALECT_NAME)
        self.t0 = time.monotonic()
        self.texts: list[tuple[float, int, str]] = []
        self.heartbeats: list[tuple[float, int, int, int]] = []   # t, custom_mode, base_mode, system_status
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    def _run(self) -> None:
        while not self._stop.is_set():
            msg = self.conn.recv_match(type=["STATUSTEXT", "HEARTBEAT"], blocking=True, timeout=0.5)
            if msg is None:
                continue
            t = time.monotonic() - self.t0
            if msg.get_type() == "STATUSTEXT":
                self.texts.append((t, msg.severity, msg.text))
            elif msg.get_srcComponent() == 1:
                self.heartbeats.append((t, msg.custom_mode, msg.base_mode, msg.system_status))

    def said(self, fragment: str) -> bool:
        return any(fragment in text for _, _, text in self.texts)

    def close(self) -> None:
        self._stop.set()
        self._thread.join(timeout=5)
        self.conn.close()


@pytest.fixture(scope="module")
def boat(tmp_path_factory):
    directory = tmp_path_factory.mktemp("journeys")
    cli_port, listen_port = free_port(), free_port()
    listener = Listener(listen_port)
    endpoints = f'[mavlink]\nendpoints = ["udpout:127.0.0.1:{cli_port}", "udpout:127.0.0.1:{listen_port}"]\n'
    with SitlProcess(directory, config=endpoints) as sitl:
        sitl.url = f"udpin://127.0.0.1:{cli_port}"
        sitl.listener = listener
        sitl.directory = directory
        try:
            yield sitl
        finally:
            listener.close()


def seaslug(boat, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "seaslug.cli", *args, "--url", boat.url], cwd=boat.directory,
                          capture_output=True, text=True, timeout=COMMAND_TIMEOUT_S)


def test_1_a_fresh_sitl_left_alone_waits_for_gps_and_never_faults(boat):
    listener = boat.listener
    deadline = time.monotonic() + BOOT_TIMEOUT_S
    while not listener.heartbeats and time.monotonic() < deadline:
        time.sleep(0.5)
    assert listener.heartbeats, boat.log()
    time.sleep(max(0.0, listener.heartbeats[0][0] + 60.0 - (time.monotonic() - listener.t0)))
    log = "\n".join(f"{t:6.1f} [{severity}] {text}" for t, severity, text in listener.texts) + "\n" + boat.log()
    assert {mode for _, mode, _, _ in listener.heartbeats} == {0}, log              # Manual throughout
    assert all(status < MAV_STATE_CRITICAL for *_, status in listener.heartbeats), log   # never Fault
    assert [text for _, severity, text in listener.texts if severity <= SEVERITY_WARNING] == [], log
    assert not listener.said("Fault"), log
    assert listener.said("Home set to"), log                                        # the fix came
    waiting = [t for t, _, text in listener.texts if text == "Not ready for Auto: waiting for GPS"]
    fixed = [t for t, _, text in listener.texts if text.startswith("Home set to")]
    assert waiting and waiting[0] < fixed[0], log


def test_2_upload_start_pause_watch_until_complete(boat):
    refused = seaslug(boat, "mission", "start")
    assert refused.returncode == 1, refused.stdout + refused.stderr
    assert "refused to start the mission: no mission item 0 (mission has 0)" in refused.stderr, refused.stderr
    status = seaslug(boat, "vehicle", "status")
    assert status.returncode == 0 and status.stdout.startswith("Manual, disarmed,"), status.stdout + status.stderr

    (boat.directory / "short.csv").write_text(MISSION_CSV)
    upload = seaslug(boat, "mission", "upload", "short.csv")
    assert upload.returncode == 0, upload.stdout + upload.stderr
    start = seaslug(boat, "mission", "start")
    assert start.returncode == 0 and "mission started" in start.stdout, start.stdout + start.stderr
    started = time.monotonic()
    time.sleep(PAUSE_S)
    watch = seaslug(boat, "mission", "watch")
    log = "\n".join(f"{t:6.1f} [{severity}] {text}" for t, severity, text in boat.listener.texts)
    assert watch.returncode == 0, watch.stdout + watch.stderr[-2000:] + "\n" + log
    assert "mission complete" in watch.stdout
    assert time.monotonic() - started > PAUSE_S
    assert boat.listener.said("Ground station silent 30 s: carrying on in auto"), log   # nobody listened
    assert not boat.listener.said("Fault"), log
    status = seaslug(boat, "vehicle", "status")
    assert status.returncode == 0, status.stderr
    assert status.stdout.startswith("Hold, armed,") and "mission item 2 of 2 complete" in status.stdout, status.stdout


def test_3_the_mavsdk_example_script_runs_until_is_mission_finished(boat):
    script = subprocess.run([sys.executable, str(REPO / "examples" / "mavsdk_mission.py"), "--url", boat.url,
                             "--leg", "30", "--timeout", "240"],
                            cwd=boat.directory, capture_output=True, text=True, timeout=300)
    assert script.returncode == 0, script.stdout + script.stderr[-3000:]
    lines = script.stdout.splitlines()
    assert "mission progress 2/2" in lines and "mission finished" in lines, script.stdout
