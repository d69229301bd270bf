"""Ground-station sides of the mission and parameter protocols, with QGC's timeouts and retries,
driven in the harness' simulated time."""
from __future__ import annotations

import math

from services_harness import Harness, mavlink

GCS_TIMEOUT_S = 1.5
GCS_ITEM_TIMEOUT_S = 0.25
GCS_RETRIES = 5


def waypoint(station, seq: int, lat: float, lon: float, frame: int = 6, command: int = 16,
             param2: float = 0.0, target=(1, 1), mission_type: int = 0):
    return station.mav.mission_item_int_encode(target[0], target[1], seq, frame, command, 0, 1, 0.0, param2, 0.0,
                                               math.nan, round(lat * 1e7), round(lon * 1e7), 0.0, mission_type)


def upload(h: Harness, items: list, station: str | None = None, limit_s: float = 120.0,
           mission_type: int = 0) -> tuple[int | None, int]:
    """Upload `items` (MISSION_ITEM_INT messages); returns (MISSION_ACK type or None, resends)."""
    gs = h.stations[station] if station else h.gcs
    count = gs.mav.mission_count_encode(1, 1, len(items), mission_type)
    last_sent, resends, retries = count, 0, 0
    h.send(count, gs.name)
    deadline = h.t + GCS_TIMEOUT_S
    end = h.t + limit_s
    while h.t < end:
        h.tick()
        for msg in gs.take():
            kind = msg.get_type()
            if kind in ("MISSION_REQUEST_INT", "MISSION_REQUEST") and msg.seq < len(items):
                last_sent = items[msg.seq]
                h.send(last_sent, gs.name)
                deadline, retries = h.t + GCS_TIMEOUT_S, 0
            elif kind == "MISSION_ACK":
                return msg.type, resends
        if h.t >= deadline:
            retries += 1
            if retries > GCS_RETRIES:
                return None, resends
            resends += 1
            h.send(last_sent, gs.name)
            deadline = h.t + GCS_TIMEOUT_S
    return None, resends


def download(h: Harness, station: str | None = None, limit_s: float = 120.0,
             mission_type: int = 0) -> tuple[list | None, int]:
    """Download the mission; returns (MISSION_ITEM_INT messages or None, re-requests)."""
    gs = h.stations[station] if station else h.gcs
    request_list = gs.mav.mission_request_list_encode(1, 1, mission_type)
    last_sent, resends, retries = request_list, 0, 0
    h.send(request_list, gs.name)
    deadline = h.t + GCS_TIMEOUT_S
    count: int | None = None
    items: list = []
    end = h.t + limit_s
    while h.t < end:
        h.tick()
        for msg in gs.take():
            kind = msg.get_type()
            progressed = False
            if kind == "MISSION_COUNT" and count is None:
                count = msg.count
                progressed = True
            elif kind == "MISSION_ITEM_INT" and count is not None and msg.seq == len(items):
                items.append(msg)
                progressed = True
            if progressed:
                retries = 0
                if len(items) == count:
                    h.send(gs.mav.mission_ack_encode(1, 1, mavlink.MAV_MISSION_ACCEPTED, mission_type), gs.name)
                    return items, resends
                last_sent = gs.mav.mission_request_int_encode(1, 1, len(items), mission_type)
                h.send(last_sent, gs.name)
                deadline = h.t + GCS_ITEM_TIMEOUT_S
        if h.t >= deadline:
            retries += 1
            if retries > GCS_RETRIES:
                return None, resends
            resends += 1
            h.send(last_sent, gs.name)
            deadline = h.t + (GCS_TIMEOUT_S if count is None else GCS_ITEM_TIMEOUT_S)
    return None, resends


def fetch_all_params(h: Harness, station: str | None = None, limit_s: float = 60.0) -> dict[str, tuple[float, int, int]]:
    """QGC-style full download: list request, then re-read missing indices in batches of 10.

    Returns name -> (value, param_type, index)."""
    gs = h.stations[station] if station else h.gcs
    h.send(gs.mav.param_request_list_encode(1, 1), gs.name)
    got: dict[int, tuple[str, float, int]] = {}
    total: int | None = None
    quiet_since = h.t
    end = h.t + limit_s
    while h.t < end:
        h.tick()
        for msg in gs.take():
            if msg.get_type() == "PARAM_VALUE":
                total = msg.param_count
                got[msg.param_index] = (msg.param_id, msg.param_value, msg.param_type)
                quiet_since = h.t
        if total is not None and len(got) == total:
            break
        if h.t - quiet_since > 1.0:
            missing = [i for i in range(total or 0) if i not in got][:10]
            if total is None:
                h.send(gs.mav.param_request_list_encode(1, 1), gs.name)
            for index in missing:
                h.send(gs.mav.param_request_read_encode(1, 1, b"", index), gs.name)
            quiet_since = h.t
    return {name: (value, kind, index) for index, (name, value, kind) in got.items()}
