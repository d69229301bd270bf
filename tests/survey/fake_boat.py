"""A small pymavlink boat for testing the survey client against real MAVLink on loopback UDP.

It speaks just enough for MAVSDK: HEARTBEAT from compid 1,
AUTOPILOT_VERSION with MISSION_INT, GLOBAL_POSITION_INT, BATTERY_STATUS, the MISSION_*_INT upload /
download / clear protocol with a capacity, and MAV_CMD_MISSION_START, after which it "sails" the
mission: one item every `leg_s` seconds with MISSION_CURRENT, NAV_CONTROLLER_OUTPUT and
MISSION_ITEM_REACHED, then Hold. It can fault or fall silent part-way to test `watch`.
With `ardupilot=True` it keeps home in item 0 like the SeaSlug "rover" profile.
"""
from __future__ import annotations

import os
import socket
import threading
import time

os.environ["MAVLINK20"] = "1"
from pymavlink import mavutil  # noqa: E402

m = mavutil.mavlink
ROVER_HOLD, ROVER_AUTO = 4, 10


def free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class FakeBoat:
    def __init__(self, port: int, capacity: int = 32, ardupilot: bool = False, leg_s: float = 0.3,
                 fault_at_item: int | None = None, silent_at_item: int | None = None, lat: float = 36.95, lon: float = -122.0):
        self.port = port
        self.capacity = capacity
        self.ardupilot = ardupilot
        self.leg_s = leg_s
        self.fault_at_item = fault_at_item
        self.silent_at_item = silent_at_item
        self.lat, self.lon = lat, lon
        self.stored: list = []  # MISSION_ITEM_INT messages, MAVLink numbering (home first if ardupilot)
        self.received: list[str] = []
        self.mode = ROVER_HOLD
        self.armed = False
        self.state = m.MAV_STATE_STANDBY
        self.silent = False
        self._upload: list | None = None
        self._upload_count = 0
        self._running_since: float | None = None
        self._reached = -1
        self._stop = threading.Event()
        self.conn = mavutil.mavlink_connection(f"udpout:127.0.0.1:{port}", source_system=1, source_component=1, dialect="common")
        self._thread = threading.Thread(target=self._run, daemon=True)

    def __enter__(self) -> "FakeBoat":
        self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._stop.set()
        self._thread.join(timeout=5)
        self.conn.close()

    # --- helpers ---
    @property
    def mission_items(self) -> list:
        return self.stored[1:] if self.ardupilot else self.stored

    def _send_periodic(self) -> None:
        self.conn.mav.heartbeat_send(m.MAV_TYPE_SURFACE_BOAT,
                                     m.MAV_AUTOPILOT_ARDUPILOTMEGA if self.ardupilot else m.MAV_AUTOPILOT_GENERIC,
                                     m.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | (m.MAV_MODE_FLAG_AUTO_ENABLED if self.mode == ROVER_AUTO else 0)
                                     | (m.MAV_MODE_FLAG_SAFETY_ARMED if self.armed else 0),
                                     self.mode, self.state)
        self.conn.mav.global_position_int_send(0, int(self.lat * 1e7), int(self.lon * 1e7), 0, 0, 0, 0, 0, 9000)
        for bank, remaining in ((0, 97), (1, 88)):
            self.conn.mav.battery_status_send(bank, 0, 0, 2500, [12700] + [65535] * 9, 100, -1, -1, remaining)

    def _ack(self, msg, result: int) -> None:
        self.conn.mav.mission_ack_send(msg.get_srcSystem(), msg.get_srcComponent(), result, 0)

    def _handle(self, msg) -> None:
        kind = msg.get_type()
        self.received.append(kind)
        if kind == "COMMAND_LONG":
            self._command(msg)
        elif kind == "MISSION_COUNT":
            if msg.count > self.capacity + (1 if self.ardupilot else 0):
                self._ack(msg, m.MAV_MISSION_NO_SPACE)
                return
            self._upload, self._upload_count = [], msg.count
            self.conn.mav.mission_request_int_send(msg.get_srcSystem(), msg.get_srcComponent(), 0, 0)
        elif kind == "MISSION_ITEM_INT" and self._upload is not None and msg.seq == len(self._upload):
            self._upload.append(msg)
            if len(self._upload) == self._upload_count:
                self.stored, self._upload = self._upload, None
                self._ack(msg, m.MAV_MISSION_ACCEPTED)
            else:
                self.conn.mav.mission_request_int_send(msg.get_srcSystem(), msg.get_srcComponent(), len(self._upload), 0)
        elif kind == "MISSION_REQUEST_LIST":
            self.conn.mav.mission_count_send(msg.get_srcSystem(), msg.get_srcComponent(), len(self.stored), 0)
        elif kind == "MISSION_REQUEST_INT" and msg.seq < len(self.stored):
            self.stored[msg.seq].target_system = msg.get_srcSystem()
            self.stored[msg.seq].target_component = msg.get_srcComponent()
            self.conn.mav.send(self.stored[msg.seq])
        elif kind == "MISSION_CLEAR_ALL":
            self.stored = []
            self._ack(msg, m.MAV_MISSION_ACCEPTED)

    def _command(self, msg) -> None:
        result = m.MAV_RESULT_ACCEPTED
        if msg.command == m.MAV_CMD_REQUEST_MESSAGE and int(msg.param1) == m.MAVLINK_MSG_ID_AUTOPILOT_VERSION:
            self.conn.mav.autopilot_version_send(m.MAV_PROTOCOL_CAPABILITY_MISSION_INT | m.MAV_PROTOCOL_CAPABILITY_MAVLINK2,
                                                 0, 0, 0, 0, [0] * 8, [0] * 8, [0] * 8, 0, 0, 0)
        elif msg.command == m.MAV_CMD_COMPONENT_ARM_DISARM:
            self.armed = msg.param1 == 1.0
        elif msg.command == m.MAV_CMD_MISSION_START:
            if not self.armed:
                result, reason = m.MAV_RESULT_TEMPORARILY_REJECTED, "actuators are disabled (disarmed)"
            elif self.mission_items:
                self.mode, self.state = ROVER_AUTO, m.MAV_STATE_ACTIVE
                self._running_since, self._reached = time.monotonic(), -1
            else:
                result, reason = m.MAV_RESULT_DENIED, "there is no mission"
        elif msg.command != m.MAV_CMD_REQUEST_MESSAGE:
            result = m.MAV_RESULT_UNSUPPORTED
        self.conn.mav.command_ack_send(msg.command, result, 0, 0, msg.get_srcSystem(), msg.get_srcComponent())
        if result not in (m.MAV_RESULT_ACCEPTED, m.MAV_RESULT_UNSUPPORTED):
            self.conn.mav.statustext_send(m.MAV_SEVERITY_WARNING, f"Command refused: {reason}".encode())

    def _sail(self, now: float) -> None:
        if self._running_since is None:
            return
        offset = 1 if self.ardupilot else 0
        total = len(self.mission_items)
        index = min(int((now - self._running_since) / self.leg_s), total)
        if self.silent_at_item is not None and index >= self.silent_at_item:
            self.silent = True
            return
        if self.fault_at_item is not None and index >= self.fault_at_item:
            self.mode, self.state, self._running_since = ROVER_HOLD, m.MAV_STATE_CRITICAL, None
            self.conn.mav.statustext_send(m.MAV_SEVERITY_CRITICAL, b"Fault: rudder not responding")
            return
        while self._reached < index - 1:
            self._reached += 1
            self.conn.mav.mission_item_reached_send(self._reached + offset)
        if index >= total:
            self.mode, self._running_since = ROVER_HOLD, None
            return
        fraction = (now - self._running_since) / self.leg_s - index
        self.conn.mav.mission_current_send(index + offset, total + offset, m.MISSION_STATE_ACTIVE, 1)
        self.conn.mav.nav_controller_output_send(0.0, 0.0, 0, 0, int(100 * (1 - fraction)), 0.0, 0.0, 0.5)

    def _run(self) -> None:
        next_periodic = 0.0
        while not self._stop.is_set():
            now = time.monotonic()
            if not self.silent and now >= next_periodic:
                self._send_periodic()
                self._sail(now)
                next_periodic = now + 0.1
            msg = self.conn.recv_match(blocking=True, timeout=0.02)
            if msg is not None and not self.silent and msg.get_type() != "BAD_DATA":
                self._handle(msg)
