"""Two boats side by side, sped up: `seaslug sitl --instance 0|1 --speedup 5`, as ArduPilot's `-I N --speedup`.

Both send to one QGC port and each to its own MAVSDK port (14540 + N); each boat's `time_boot_ms`
advances five times as fast as the wall clock.
"""
from __future__ import annotations

import time

import mavlink_dialect
from sitl_process import SitlProcess, free_port

mavutil = mavlink_dialect.mavutil()

SPEEDUP = 5


def _listen(port: int):
    return mavutil.mavlink_connection(f"udpin:127.0.0.1:{port}", source_system=255, source_component=190,
                                      dialect=mavlink_dialect.DIALECT_NAME)


def _systems_heard(conn, seconds: float) -> set[int]:
    heard, deadline = set(), time.monotonic() + seconds
    while time.monotonic() < deadline:
        msg = conn.recv_match(type="HEARTBEAT", blocking=True, timeout=0.5)
        if msg is not None and msg.get_srcComponent() == 1:
            heard.add(msg.get_srcSystem())
    return heard


def _boot_ms(conn, system_id: int, timeout: float = 20.0) -> tuple[float, int]:
    """(wall time, time_boot_ms) of the next GLOBAL_POSITION_INT from `system_id` sent from now on."""
    while conn.recv_match(blocking=False) is not None:
        pass  # what queued up while nobody read is old news
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        msg = conn.recv_match(type="GLOBAL_POSITION_INT", blocking=True, timeout=0.5)
        if msg is not None and msg.get_srcSystem() == system_id:
            return time.monotonic(), msg.time_boot_ms
    raise AssertionError(f"no GLOBAL_POSITION_INT from system {system_id}")


def _wait_for(sitl: SitlProcess, text: str, timeout: float) -> None:
    deadline = time.monotonic() + timeout
    while text not in sitl.log():
        assert time.monotonic() < deadline, f"no {text!r} in the console\n" + sitl.log()
        time.sleep(0.5)


def test_two_instances_side_by_side_sped_up(tmp_path):
    qgc_port = free_port()
    endpoints = f'[mavlink]\nendpoints = ["udpout:127.0.0.1:{qgc_port}", "udpout:127.0.0.1:14540"]\n'
    qgc, mavsdk = _listen(qgc_port), [_listen(14540), _listen(14541)]
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    args = ("--speedup", str(SPEEDUP), "--gps-startup", "2")
    try:
        with SitlProcess(tmp_path / "a", *args, config=endpoints, instance=0) as first, \
                SitlProcess(tmp_path / "b", *args, config=endpoints, instance=1) as second:
            _wait_for(first, "boat 1: ready", 90)
            _wait_for(second, "boat 2: ready", 90)
            assert _systems_heard(qgc, 3.0) == {1, 2}
            assert _systems_heard(mavsdk[0], 2.0) == {1}
            assert _systems_heard(mavsdk[1], 2.0) == {2}
            for system_id, conn in ((1, mavsdk[0]), (2, mavsdk[1])):
                wall_0, boot_0 = _boot_ms(conn, system_id)
                time.sleep(4.0)
                wall_1, boot_1 = _boot_ms(conn, system_id)
                rate = (boot_1 - boot_0) / 1e3 / (wall_1 - wall_0)
                assert 0.85 * SPEEDUP < rate < 1.15 * SPEEDUP, f"boat {system_id}: {rate:.2f}x\n" + first.log()
            for sitl, system_id in ((first, 1), (second, 2)):
                assert f"boat {system_id} (instance {system_id - 1}) at {SPEEDUP}x real time" in sitl.log()
                assert sitl.stop() == 0, sitl.log()
                assert sitl.leftover_pids() == []
                assert list((sitl.state_dir / "logs").glob("*.tlog")), sitl.log()
    finally:
        for conn in (qgc, *mavsdk):
            conn.close()
