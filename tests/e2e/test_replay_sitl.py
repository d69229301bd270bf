"""A real-time `seaslug sitl` driven as QGroundControl drives it, then `seaslug replay` of its own tlog.

The ground station is pymavlink on a private UDP port, sending what QGC sends: a 1 Hz GCS heartbeat,
DO_SET_MODE (COMMAND_LONG) and SET_MODE mode changes, arm, the virtual joystick's MANUAL_CONTROL, a
mission upload answering the boat's MISSION_REQUEST_INT (item 0 home, ArduPilot style) and
MISSION_START. After Ctrl-C the replay, its own process, must reproduce the rudder and throttle
commands of at least 99.9 % of the recorded control steps.
"""
from __future__ import annotations

import re
import subprocess
import sys
import time

import mavlink_dialect
from sitl_process import SitlProcess, free_port

mavutil = mavlink_dialect.mavutil()
mav = mavutil.mavlink
ROVER_MANUAL, ROVER_HOLD, ROVER_AUTO = 0, 4, 10
HOME = (36.963938, -122.002254)
WAYPOINTS = [(36.964300, -122.002200), (36.964600, -122.001800), (36.964300, -122.001400)]
REQUIRED_FRACTION = 99.9
# The shell reads about one datagram per control step: on a starved CPU (a shared test machine) a
# joystick stream queues up ahead of the next command, whose ACK then doubles as a barrier. QGC sends
# 25 Hz; 10 Hz keeps that queue short and is still well inside the 1 s MAN_TIMEOUT.
ACK_TIMEOUT_S = 180.0
JOYSTICK_PERIOD_S = 0.1


class QgcLikeStation:
    def __init__(self, port: int) -> None:
        self.conn = mavutil.mavlink_connection(f"udpin:127.0.0.1:{port}", source_system=255,
                                               source_component=190, dialect=mavlink_dialect.DIALECT_NAME)
        self._next_heartbeat = 0.0
        self.texts: list[str] = []

    def pump(self, seconds: float, joystick: tuple[int, int] | None = None) -> None:
        """Heartbeat each second and (when given) joystick r, z at 25 Hz for `seconds`, reading replies."""
        end = time.monotonic() + seconds
        next_stick = 0.0
        while (now := time.monotonic()) < end:
            if now >= self._next_heartbeat:
                self.conn.mav.heartbeat_send(mav.MAV_TYPE_GCS, mav.MAV_AUTOPILOT_INVALID, 0, 0, mav.MAV_STATE_ACTIVE)
                self._next_heartbeat = now + 1.0
            if joystick is not None and now >= next_stick:
                self.conn.mav.manual_control_send(1, 0, 0, joystick[1], joystick[0], 0)
                next_stick = now + JOYSTICK_PERIOD_S
            self._read(timeout=0.01)

    def _read(self, timeout: float, types=None):
        msg = self.conn.recv_match(type=types, blocking=True, timeout=timeout)
        if msg is not None and msg.get_type() == "STATUSTEXT":
            self.texts.append(msg.text)
        return msg

    def wait_for(self, predicate, timeout: float, what: str):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            self.pump(0.0)
            msg = self._read(timeout=0.1)
            if msg is not None and predicate(msg):
                return msg
        raise AssertionError(f"no {what} within {timeout:.0f} s; boat said: {self.texts}")

    def command(self, command: int, *params: float) -> int:
        params = (*params, 0, 0, 0, 0, 0, 0, 0)[:7]
        self.conn.mav.command_long_send(1, 1, command, 0, *params)
        ack = self.wait_for(lambda m: m.get_type() == "COMMAND_ACK" and m.command == command, ACK_TIMEOUT_S,
                            f"COMMAND_ACK for {command}")
        return ack.result

    def insist(self, command: int, *params: float, tries: int = 5) -> None:
        """Send until accepted, a few seconds apart, as an operator clicks again after a refusal."""
        for _ in range(tries):
            if self.command(command, *params) == mav.MAV_RESULT_ACCEPTED:
                return
            self.pump(3.0)
        raise AssertionError(f"command {command} {params} refused {tries} times; boat said: {self.texts}")

    def upload(self, home: tuple[float, float], waypoints: list[tuple[float, float]]) -> int:
        items = [home, *waypoints]
        self.conn.mav.mission_count_send(1, 1, len(items), 0)
        while True:
            msg = self.wait_for(lambda m: m.get_type() in ("MISSION_REQUEST_INT", "MISSION_REQUEST", "MISSION_ACK"),
                                30.0, "mission request")
            if msg.get_type() == "MISSION_ACK":
                return msg.type
            lat, lon = items[msg.seq]
            self.conn.mav.mission_item_int_send(1, 1, msg.seq, 0 if msg.seq == 0 else 3, mav.MAV_CMD_NAV_WAYPOINT,
                                                0, 1, 0, 0, 0, 0, round(lat * 1e7), round(lon * 1e7), 0, 0)


def _percent(pattern: str, text: str) -> float:
    match = re.search(pattern, text)
    assert match, text
    return float(match.group(1))


def test_replay_of_a_real_time_sitl_run_reproduces_its_rudder_and_throttle_commands(tmp_path):
    port = free_port()
    config = f'[mavlink]\nendpoints = ["udpout:127.0.0.1:{port}"]\n'
    with SitlProcess(tmp_path, "--gps-startup", "2", config=config) as sitl:
        gcs = QgcLikeStation(port)
        try:
            gcs.wait_for(lambda m: m.get_type() == "HEARTBEAT" and m.get_srcSystem() == 1, 180.0, "heartbeat")
            gcs.wait_for(lambda m: m.get_type() == "GPS_RAW_INT" and m.fix_type >= 3, 180.0, "3-D fix")
            gcs.insist(mav.MAV_CMD_DO_SET_MODE, 1, ROVER_MANUAL)
            gcs.insist(mav.MAV_CMD_COMPONENT_ARM_DISARM, 1)
            gcs.pump(4.0, joystick=(400, 700))      # drive by hand: turn one way...
            gcs.pump(4.0, joystick=(-600, 900))     # ...then the other, faster
            gcs.pump(1.5)                           # stick released: the boat stops by itself
            gcs.insist(mav.MAV_CMD_DO_SET_MODE, 1, ROVER_HOLD)
            assert gcs.upload(HOME, WAYPOINTS) == mav.MAV_MISSION_ACCEPTED, gcs.texts
            gcs.insist(mav.MAV_CMD_DO_SET_MODE, 1, ROVER_AUTO)
            gcs.insist(mav.MAV_CMD_MISSION_START, 0, 0)
            gcs.pump(20.0)                          # the mission, steered by the autopilot
            gcs.conn.mav.set_mode_send(1, 1, ROVER_MANUAL)  # QGC's older mode path: SET_MODE
            gcs.pump(3.0, joystick=(0, 500))
        finally:
            gcs.conn.close()
        assert sitl.stop() == 0, sitl.log()
    (tlog,) = (sitl.state_dir / "logs").glob("*.tlog")
    done = subprocess.run([sys.executable, "-m", "seaslug.cli", "replay", str(tlog), "--plot", str(tmp_path / "r.png")],
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stdout + done.stderr
    rudder = _percent(r"rudder command: identical on ([\d.]+) %", done.stdout)
    throttle = _percent(r"throttle command: identical on ([\d.]+) %", done.stdout)
    print(done.stdout)
    assert rudder >= REQUIRED_FRACTION and throttle >= REQUIRED_FRACTION, done.stdout
    assert "refused on replay" not in done.stdout, done.stdout
