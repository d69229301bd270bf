"""Core events -> STATUSTEXT / MISSION_ITEM_REACHED / MISSION_CURRENT, and the 30 s navigation report.

QGC speaks STATUSTEXT aloud; the SeaSlug tells the operator the crosstrack error and the distance to
the next waypoint every 30 s in Auto (thesis §2.5.1), counting again from entering Auto and from
each waypoint reached (firmware_facts §4.7).
"""
from __future__ import annotations

import math

from autopilot.api import Event, EventKind, Mode, VehicleSnapshot

from .context import SEVERITY_INFO, Outgoing, ServiceContext

NAV_REPORT_PERIOD_S = 30.0


def nav_report_text(snap: VehicleSnapshot) -> str:
    def metres(value: float, digits: int) -> str:
        return f"{abs(value):.{digits}f} m" if math.isfinite(value) else "unknown"

    return (f"crosstrack {metres(snap.crosstrack_m, 1)}, "
            f"waypoint distance {metres(snap.distance_to_waypoint_m, 0)}")


class AnnouncementService:
    def __init__(self, ctx: ServiceContext) -> None:
        self.ctx = ctx
        self._next_report: float | None = None

    def on_event(self, t: float, event: Event, snap: VehicleSnapshot) -> list[Outgoing]:
        out: list[Outgoing] = []
        offset = self.ctx.profile.mission_seq_offset
        seq = event.data.get("seq")
        if event.kind is EventKind.WAYPOINT_REACHED and isinstance(seq, int):
            out.append(Outgoing(self.ctx.mav.mission_item_reached_encode(seq + offset)))
            self._next_report = t + NAV_REPORT_PERIOD_S
        if event.kind is EventKind.REFUSAL:
            if event.text not in self.ctx.announced_refusals:   # else the requester got it with its ACK
                out.extend(self.ctx.limited_text(t, ("refusal", event.text), event.text, severity=event.severity))
            return out
        if event.text:
            out.extend(self.ctx.statustext(event.text, event.severity))
        return out

    def tick(self, t: float, snap: VehicleSnapshot) -> list[Outgoing]:
        if snap.mode is not Mode.AUTO:
            self._next_report = None
            return []
        if self._next_report is None or t >= self._next_report:
            # First tick in Auto reports at once, then every 30 s.
            self._next_report = t + NAV_REPORT_PERIOD_S
            return self.ctx.statustext(nav_report_text(snap), SEVERITY_INFO)
        return []


def mission_current_on_event(event: Event) -> bool:
    """Events after which MISSION_CURRENT is sent at once (not just on its stream)."""
    return event.kind in (EventKind.MISSION_CURRENT, EventKind.WAYPOINT_REACHED, EventKind.MISSION_COMPLETE)


def heartbeat_on_event(event: Event) -> bool:
    """Events after which HEARTBEAT is sent at once (QGC validates mode changes from it)."""
    return event.kind in (EventKind.MODE_CHANGED, EventKind.FAULT_TRIGGERED, EventKind.FAULT_CLEARED)

