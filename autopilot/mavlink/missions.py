"""Mission protocol (mavlink.io mission.md): upload, download, clear, set current.

- MISSION_*_INT with mission_type; legacy MISSION_ITEM / MISSION_REQUEST accepted, always answered
  with the *_INT forms. Only the MISSION plan type exists; fence and rally are refused UNSUPPORTED.
- The vehicle drives uploads: MISSION_REQUEST_INT re-sent after 250 ms, 5 retries, then the upload
  is cancelled (MAV_MISSION_OPERATION_CANCELLED). Downloads re-send MISSION_COUNT after 1500 ms.
- Atomic: items are collected in a buffer and handed to `MissionStore.replace` only when complete;
  its refusal is the MISSION_ACK result, and the stored mission is then untouched.
- One transfer at a time: another ground station gets MAV_MISSION_DENIED until it ends.
- A lone MISSION_ITEM(_INT) with current = 2 is ArduPilot's guided go-to: `core.reposition`.
- In the rover profile MAVLink item 0 is home (ArduPilot): downloads start with it, uploads drop it,
  and every sequence number the core sees is shifted by one. QGC, Mission Planner and MAVProxy send
  that home item as a NAV_WAYPOINT in an absolute-altitude frame (GLOBAL); MAVSDK's mission plugin
  sends none and starts with the first real waypoint (relative altitude), except in `clear_mission`,
  whose home-only plan is a waypoint at 0,0. So an upload whose item 0 is neither keeps every item, and that ground station then gets downloads without a
  home item too: nobody's first waypoint is dropped. MISSION_CURRENT stays in ArduPilot numbering.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any, Hashable

from autopilot.api import CommandResult, MissionItem, MissionResult, Refusal
from mavlink_dialect.enums import MAV_CMD_NAV_WAYPOINT
from mavlink_dialect.frames import FRAME_GLOBAL, FRAME_GLOBAL_INT, GLOBAL_FRAMES, from_int, int_scale, to_int

from .context import SEVERITY_WARNING, Outgoing, ServiceContext

REQUEST_TIMEOUT_S = 1.5      # waiting for a MISSION_COUNT answer / ack
ITEM_TIMEOUT_S = 0.25        # waiting for a requested item
MAX_RETRIES = 5
INT32_MAX = 2**31 - 1

GUIDED_GOTO = 2   # MISSION_ITEM.current value ArduPilot uses for "go to this point now"
HOME_FRAMES = frozenset({FRAME_GLOBAL, FRAME_GLOBAL_INT})  # absolute altitude, as a home position is


def _from_wire(value: float, frame: int, is_int: bool) -> float:
    return from_int(value, frame) if is_int else float(value)


def _fits_int_message(value: float, frame: int) -> bool:
    """NaN is left for the store to refuse; finite values must fit MISSION_ITEM_INT's int32 x/y."""
    return not math.isfinite(value) or abs(value * int_scale(frame)) <= INT32_MAX


def _to_wire(value: float, frame: int) -> int:
    if not math.isfinite(value) or not _fits_int_message(value, frame):
        return 0   # only unused fields of DO items can hold such values (the store validates positions)
    return to_int(value, frame)


@dataclass
class _Upload:
    partner: tuple[int, int]
    peer: Hashable
    mission_type: int
    count: int
    items: list[MissionItem] = field(default_factory=list)
    deadline: float = 0.0
    retries: int = 0


@dataclass
class _Download:
    partner: tuple[int, int]
    peer: Hashable
    mission_type: int
    items: tuple[MissionItem, ...]   # MAVLink numbering (home first in the rover profile)
    requested: bool = False
    all_sent: bool = False           # the last item went out; only the final ack is outstanding
    deadline: float = 0.0
    retries: int = 0


class MissionService:
    def __init__(self, ctx: ServiceContext) -> None:
        self.ctx = ctx
        self._upload: _Upload | None = None
        self._download: _Download | None = None
        # (partner, last seq, ack result) of the last finished upload, to re-ack a re-sent last item
        self._last_upload: tuple[tuple[int, int], int, int, int] | None = None
        self._without_home: set[tuple[int, int]] = set()  # ground stations that upload no home item

    # --- helpers ---
    @property
    def _offset(self) -> int:
        return self.ctx.profile.mission_seq_offset

    def _ack(self, partner: tuple[int, int], peer: Hashable, result: int, mission_type: int) -> Outgoing:
        return Outgoing(self.ctx.mav.mission_ack_encode(partner[0], partner[1], result, mission_type), peer)

    def _result_code(self, result: MissionResult) -> int:
        return getattr(self.ctx.mavlink, result.value)

    def _busy_with_other(self, partner: tuple[int, int]) -> bool:
        """Another ground station's upload, or its download not yet fully served, is in progress."""
        if self._upload is not None:
            return self._upload.partner != partner
        download = self._download
        return download is not None and download.partner != partner and not download.all_sent

    def _offset_for(self, partner: tuple[int, int]) -> int:
        return 0 if partner in self._without_home else self._offset

    def _wire_items(self, partner: tuple[int, int]) -> tuple[MissionItem, ...]:
        """The stored mission in MAVLink numbering, as this ground station numbers it."""
        offset = self._offset_for(partner)
        stored = self.ctx.core.mission.items()
        items = tuple(replace(item, seq=i + offset) for i, item in enumerate(stored))
        if offset:
            home = self.ctx.core.snapshot().home or (0.0, 0.0)
            items = (MissionItem(seq=0, frame=0, command=MAV_CMD_NAV_WAYPOINT, x=home[0], y=home[1]),) + items
        return items

    def _item_message(self, partner: tuple[int, int], item: MissionItem, mission_type: int) -> Any:
        current = item.seq == self.ctx.core.snapshot().mission_current + self._offset_for(partner)
        return self.ctx.mav.mission_item_int_encode(
            partner[0], partner[1], item.seq, item.frame, item.command, int(current), int(item.autocontinue),
            item.param1, item.param2, item.param3, item.param4, _to_wire(item.x, item.frame),
            _to_wire(item.y, item.frame), item.z, mission_type)

    def _request(self, upload: _Upload, t: float) -> Outgoing:
        upload.deadline = t + ITEM_TIMEOUT_S
        seq = len(upload.items)
        return Outgoing(self.ctx.mav.mission_request_int_encode(
            upload.partner[0], upload.partner[1], seq, upload.mission_type), upload.peer)

    # --- upload ---
    def handle_count(self, t: float, msg: Any, peer: Hashable) -> list[Outgoing]:
        partner = (msg.get_srcSystem(), msg.get_srcComponent())
        mission_type = getattr(msg, "mission_type", 0)
        m = self.ctx.mavlink
        if self._busy_with_other(partner):
            return [self._ack(partner, peer, m.MAV_MISSION_DENIED, mission_type),
                    *self.ctx.statustext("Mission refused: another ground station is transferring a mission",
                                         SEVERITY_WARNING, peer)]
        if mission_type != m.MAV_MISSION_TYPE_MISSION:
            return [self._ack(partner, peer, m.MAV_MISSION_UNSUPPORTED, mission_type),
                    *self.ctx.statustext("Only missions are supported (no fence or rally points)",
                                         SEVERITY_WARNING, peer)]
        self._download = None
        self._upload = None
        stored_count = msg.count - self._offset
        capacity = self.ctx.core.mission.capacity
        if stored_count > capacity:
            return [self._ack(partner, peer, m.MAV_MISSION_NO_SPACE, mission_type),
                    *self.ctx.statustext(f"Mission refused: {stored_count} items, room for {capacity}",
                                         SEVERITY_WARNING, peer)]
        if msg.count == 0:
            return self._finish(partner, peer, mission_type, self.ctx.core.mission.clear(), -1)
        # A home-only plan (rover count 1) is still transferred: ground stations expect the request.
        self._upload = _Upload(partner, peer, mission_type, msg.count)
        return [self._request(self._upload, t)]

    def handle_item(self, t: float, msg: Any, peer: Hashable, is_int: bool) -> list[Outgoing]:
        partner = (msg.get_srcSystem(), msg.get_srcComponent())
        mission_type = getattr(msg, "mission_type", 0)
        upload = self._upload
        if msg.current == GUIDED_GOTO and (upload is None or upload.partner != partner):
            return self._guided_goto(t, msg, partner, peer, is_int)
        if upload is None or upload.partner != partner:
            if self._last_upload and self._last_upload[:2] == (partner, msg.seq):
                # Our final ack was lost and the ground station re-sent its last item.
                return [self._ack(partner, peer, self._last_upload[2], self._last_upload[3])]
            if upload is not None:
                return [self._ack(partner, peer, self.ctx.mavlink.MAV_MISSION_DENIED, mission_type)]
            return []  # a stray item outside any upload (e.g. late duplicate): nothing to refuse
        if mission_type != upload.mission_type:
            return []
        expected = len(upload.items)
        if msg.seq != expected:
            # Out of sequence is recoverable: ask again for the one we need.
            return [self._request(upload, t)] if msg.seq > expected else []
        upload.retries = 0
        m = self.ctx.mavlink
        for value, code, axis in ((msg.x, m.MAV_MISSION_INVALID_PARAM5_X, "x"), (msg.y, m.MAV_MISSION_INVALID_PARAM6_Y, "y")):
            if not is_int and not _fits_int_message(value, msg.frame):
                # Legacy float items must still download as MISSION_ITEM_INT (int32 fields).
                self._upload = None
                return [self._ack(partner, peer, code, mission_type),
                        *self.ctx.statustext(f"Mission refused: item {msg.seq} {axis} {value:g} cannot be "
                                             f"represented in MISSION_ITEM_INT", SEVERITY_WARNING, peer)]
        upload.items.append(MissionItem(
            seq=msg.seq, frame=msg.frame, command=msg.command,
            x=_from_wire(msg.x, msg.frame, is_int), y=_from_wire(msg.y, msg.frame, is_int), z=msg.z,
            param1=msg.param1, param2=msg.param2, param3=msg.param3, param4=msg.param4,
            current=bool(msg.current), autocontinue=bool(msg.autocontinue)))
        if len(upload.items) < upload.count:
            return [self._request(upload, t)]
        self._upload = None
        first = upload.items[0]
        has_home = bool(self._offset) and first.command == MAV_CMD_NAV_WAYPOINT and (
            first.frame in HOME_FRAMES or (first.x == 0.0 and first.y == 0.0))
        if self._offset:
            (self._without_home.discard if has_home else self._without_home.add)(partner)
        kept = upload.items[1:] if has_home else upload.items
        renumbered = [replace(item, seq=i) for i, item in enumerate(kept)]
        return self._finish(partner, peer, upload.mission_type, self.ctx.core.mission.replace(renumbered),
                            upload.count - 1)

    def _guided_goto(self, t: float, msg: Any, partner: tuple[int, int], peer: Hashable, is_int: bool) -> list[Outgoing]:
        """ArduPilot's guided "go to": a lone item with current = 2 (QGC's APM plugin may send it)."""
        m = self.ctx.mavlink
        mission_type = getattr(msg, "mission_type", 0)
        if msg.frame not in GLOBAL_FRAMES:
            return [self._ack(partner, peer, m.MAV_MISSION_UNSUPPORTED_FRAME, mission_type),
                    *self.ctx.statustext(f"Go-to refused: frame {msg.frame} is not a global frame",
                                         SEVERITY_WARNING, peer)]
        result = self.ctx.core.reposition(t, _from_wire(msg.x, msg.frame, is_int), _from_wire(msg.y, msg.frame, is_int))
        if result.accepted:
            return [self._ack(partner, peer, m.MAV_MISSION_ACCEPTED, mission_type)]
        return [self._ack(partner, peer, m.MAV_MISSION_ERROR, mission_type),
                *self.ctx.refusal_text(t, "Go-to refused", result.reason, peer)]

    def _finish(self, partner: tuple[int, int], peer: Hashable, mission_type: int, change: Any,
                last_seq: int) -> list[Outgoing]:
        code = self._result_code(change.result)
        self._last_upload = (partner, last_seq, code, mission_type)
        out = [self._ack(partner, peer, code, mission_type)]
        if change.result is not MissionResult.ACCEPTED:
            # The store counts from the first waypoint; say which MAVLink item that is when home is item 0.
            offset = self._offset_for(partner)
            where = f" (MAVLink item {change.item + offset})" if offset and change.item is not None else ""
            out += self.ctx.statustext(f"Mission refused: {change.reason}{where}", SEVERITY_WARNING, peer)
        return out

    # --- download ---
    def handle_request_list(self, t: float, msg: Any, peer: Hashable) -> list[Outgoing]:
        partner = (msg.get_srcSystem(), msg.get_srcComponent())
        mission_type = getattr(msg, "mission_type", 0)
        m = self.ctx.mavlink
        if self._busy_with_other(partner):
            return [self._ack(partner, peer, m.MAV_MISSION_DENIED, mission_type)]
        if mission_type != m.MAV_MISSION_TYPE_MISSION:
            return [self._ack(partner, peer, m.MAV_MISSION_UNSUPPORTED, mission_type)]
        self._upload = None
        download = _Download(partner, peer, mission_type, self._wire_items(partner))
        self._download = download
        return [self._send_count(download, t)]

    def _send_count(self, download: _Download, t: float) -> Outgoing:
        download.deadline = t + REQUEST_TIMEOUT_S
        return Outgoing(self.ctx.mav.mission_count_encode(
            download.partner[0], download.partner[1], len(download.items), download.mission_type), download.peer)

    def handle_request(self, t: float, msg: Any, peer: Hashable) -> list[Outgoing]:
        partner = (msg.get_srcSystem(), msg.get_srcComponent())
        mission_type = getattr(msg, "mission_type", 0)
        m = self.ctx.mavlink
        if self._upload is not None and self._upload.partner != partner:
            return [self._ack(partner, peer, m.MAV_MISSION_DENIED, mission_type)]
        if mission_type != m.MAV_MISSION_TYPE_MISSION:
            return [self._ack(partner, peer, m.MAV_MISSION_UNSUPPORTED, mission_type)]
        download = self._download
        if download is not None and download.partner == partner:
            items = download.items
            download.requested = True
            download.all_sent |= msg.seq == len(items) - 1
            download.retries = 0
            download.deadline = t + REQUEST_TIMEOUT_S
        else:
            items = self._wire_items(partner)  # a request outside a list transfer is served from the store
        if not 0 <= msg.seq < len(items):
            return [self._ack(partner, peer, m.MAV_MISSION_INVALID_SEQUENCE, mission_type)]
        return [Outgoing(self._item_message(partner, items[msg.seq], mission_type), peer)]

    def handle_ack(self, t: float, msg: Any, peer: Hashable) -> list[Outgoing]:
        partner = (msg.get_srcSystem(), msg.get_srcComponent())
        if self._download is not None and self._download.partner == partner:
            self._download = None
        elif self._upload is not None and self._upload.partner == partner:
            # The ground station gave up (e.g. MAV_MISSION_OPERATION_CANCELLED): drop the buffer.
            self._upload = None
        return []

    # --- clear / current ---
    def handle_clear_all(self, t: float, msg: Any, peer: Hashable) -> list[Outgoing]:
        partner = (msg.get_srcSystem(), msg.get_srcComponent())
        mission_type = getattr(msg, "mission_type", 0)
        m = self.ctx.mavlink
        if self._busy_with_other(partner):
            return [self._ack(partner, peer, m.MAV_MISSION_DENIED, mission_type)]
        if mission_type not in (m.MAV_MISSION_TYPE_MISSION, m.MAV_MISSION_TYPE_ALL):
            return [self._ack(partner, peer, m.MAV_MISSION_UNSUPPORTED, mission_type)]
        self._upload = self._download = None
        change = self.ctx.core.mission.clear()
        out = [self._ack(partner, peer, self._result_code(change.result), mission_type)]
        if change.result is not MissionResult.ACCEPTED:
            out += self.ctx.statustext(f"Mission not cleared: {change.reason}", SEVERITY_WARNING, peer)
        return out

    def set_current(self, t: float, seq: float) -> CommandResult:
        """MAVLink seq -> core; item 0 (home) of the rover profile means the first waypoint."""
        if not math.isfinite(seq) or seq != int(seq) or seq < 0:
            return CommandResult.refused(Refusal.INVALID, f"mission item {seq} is not a valid sequence number")
        return self.ctx.core.set_current_waypoint(t, max(int(seq) - self._offset, 0))

    # --- timeouts ---
    def tick(self, t: float) -> list[Outgoing]:
        out: list[Outgoing] = []
        upload = self._upload
        if upload is not None and t >= upload.deadline:
            upload.retries += 1
            if upload.retries > MAX_RETRIES:
                self._upload = None
                out.append(self._ack(upload.partner, upload.peer, self.ctx.mavlink.MAV_MISSION_OPERATION_CANCELLED,
                                     upload.mission_type))
                out += self.ctx.statustext(
                    f"Mission upload timed out waiting for item {len(upload.items)}; mission unchanged",
                    SEVERITY_WARNING, upload.peer)
            else:
                out.append(self._request(upload, t))
        download = self._download
        if download is not None and t >= download.deadline:
            download.retries += 1
            if download.retries > MAX_RETRIES:
                self._download = None
            elif download.requested:
                download.deadline = t + REQUEST_TIMEOUT_S  # the ground station drives item requests
            else:
                out.append(self._send_count(download, t))
        return out
