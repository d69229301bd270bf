"""Parameter download and a 100-waypoint upload across a link that loses 10 % of packets each way."""
from __future__ import annotations

import asyncio
import threading
import time

import mavlink_dialect
from gcs_bridge.lossy_proxy import LossyUdpProxy
from sitl_process import SitlProcess, free_port

mavutil = mavlink_dialect.mavutil()
mavlink = mavlink_dialect.mavlink()


def _heartbeat(gcs) -> None:
    gcs.mav.heartbeat_send(mavlink.MAV_TYPE_GCS, mavlink.MAV_AUTOPILOT_INVALID, 0, 0, 0)


def _download_all_parameters(gcs, timeout: float) -> dict[str, float]:
    """What QGC does: PARAM_REQUEST_LIST, then re-request missing indices by PARAM_REQUEST_READ."""
    values: dict[int, tuple[str, float]] = {}
    count = None
    gcs.mav.param_request_list_send(1, 1)
    deadline = time.monotonic() + timeout
    last_progress = time.monotonic()
    while time.monotonic() < deadline:
        msg = gcs.recv_match(type="PARAM_VALUE", blocking=True, timeout=0.3)
        if msg is not None:
            count = msg.param_count
            if msg.param_index not in values:
                values[msg.param_index] = (msg.param_id, msg.param_value)
                last_progress = time.monotonic()
        if count is not None and len(values) == count:
            return {name: value for name, value in values.values()}
        if time.monotonic() - last_progress > 1.0:
            missing = [i for i in range(count)] if count is not None else []
            for index in [i for i in missing if i not in values][:10]:
                gcs.mav.param_request_read_send(1, 1, b"", index)
            if count is None:
                gcs.mav.param_request_list_send(1, 1)
            _heartbeat(gcs)
            last_progress = time.monotonic()
    raise AssertionError(f"only {len(values)} of {count} parameters arrived")


def _upload_mission(gcs, waypoints: list[tuple[float, float]], timeout: float) -> int:
    """A GCS-side mission upload with the protocol's retries; returns the final MISSION_ACK type."""
    count = len(waypoints) + 1  # item 0 = home in the Rover profile
    gcs.mav.mission_count_send(1, 1, count, 0)
    deadline = time.monotonic() + timeout
    last_heard = time.monotonic()
    while time.monotonic() < deadline:
        msg = gcs.recv_match(type=["MISSION_REQUEST_INT", "MISSION_REQUEST", "MISSION_ACK"], blocking=True, timeout=0.25)
        if msg is None:
            if time.monotonic() - last_heard > 1.5:  # the vehicle drives the transfer; nudge it like QGC
                gcs.mav.mission_count_send(1, 1, count, 0)
                last_heard = time.monotonic()
            continue
        last_heard = time.monotonic()
        if msg.get_type() == "MISSION_ACK":
            return msg.type
        seq = msg.seq
        lat, lon = waypoints[seq - 1] if seq > 0 else waypoints[0]
        gcs.mav.mission_item_int_send(1, 1, seq, 0 if seq == 0 else 3, 16, 0, 1, 0, 0, 0, float("nan"),
                                      round(lat * 1e7), round(lon * 1e7), 0.0, 0)
    raise AssertionError("mission upload did not finish")


class ProxyThread:
    """The lossy proxy on its own event loop, so a blocking pymavlink client can use it."""

    def __init__(self, target_port: int, drop_rate: float, seed: int) -> None:
        self.loop = asyncio.new_event_loop()
        self.proxy = LossyUdpProxy(target_port, drop_rate=drop_rate, seed=seed)
        self.thread = threading.Thread(target=self.loop.run_forever, name="lossy-proxy", daemon=True)

    def __enter__(self) -> LossyUdpProxy:
        self.thread.start()
        asyncio.run_coroutine_threadsafe(self.proxy.start(), self.loop).result(timeout=5)
        return self.proxy

    def __exit__(self, *exc) -> None:
        asyncio.run_coroutine_threadsafe(self.proxy.close(), self.loop).result(timeout=5)
        self.loop.call_soon_threadsafe(self.loop.stop)
        self.thread.join(timeout=5)
        self.loop.close()


def test_parameters_and_a_100_waypoint_mission_cross_a_lossy_link(tmp_path):
    boat_port = free_port()
    config = f'[mavlink]\nendpoints = ["udpin:127.0.0.1:{boat_port}"]\n'
    with SitlProcess(tmp_path, config=config) as sitl, ProxyThread(boat_port, 0.10, seed=11) as proxy:
        gcs = mavutil.mavlink_connection(f"udpout:127.0.0.1:{proxy.port}", source_system=255,
                                         source_component=190, dialect=mavlink_dialect.DIALECT_NAME)
        try:
            deadline = time.monotonic() + 30
            while gcs.recv_match(type="HEARTBEAT", blocking=True, timeout=0.5) is None:
                _heartbeat(gcs)
                assert time.monotonic() < deadline, sitl.log()
            parameters = _download_all_parameters(gcs, timeout=60.0)
            assert parameters["L2_TSTAR"] == 12.0
            waypoints = [(36.9639 + 2e-4 * (i // 10), -122.0023 + 3e-4 * (i % 10)) for i in range(100)]
            assert _upload_mission(gcs, waypoints, timeout=90.0) == mavlink.MAV_MISSION_ACCEPTED
            assert proxy.stats["up"].dropped > 0 and proxy.stats["down"].dropped > 0  # it really lost packets
        finally:
            gcs.close()
