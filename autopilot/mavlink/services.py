"""`MavlinkServices`: the MAVLink microservices of the autopilot as one functional core.

    services = MavlinkServices(core, system_id=1, component_id=1, profile="rover", telemetry="radio")
    out = services.handle(t, msg, sender)   # each received (parsed) message
    out += services.tick(t)                 # every control step (100 Hz)

`Outgoing.to` is None for every link or the `sender` handle for a reply to one ground station. No
clock, no sockets, no files: the shell (`autopilot/shell/service.py`) moves the messages and, when
`take_save_request()` is true, saves the parameter table.
"""
from __future__ import annotations

import logging
from typing import Any, Callable, Hashable

from autopilot.api import VehicleCore
import mavlink_dialect

from .announcements import AnnouncementService, heartbeat_on_event, mission_current_on_event
from .commands import CommandService
from .context import SEVERITY_WARNING, Outgoing, ServiceContext
from .ftp import FtpService
from .identity import IdentityService
from .manual_control import ManualControlService
from .missions import MissionService
from .parameters import ParameterService
from .profiles import profile as identity_profile
from .telemetry import TelemetryService

log = logging.getLogger("seaslug.autopilot.mavlink")


class MavlinkServices:
    def __init__(self, core: VehicleCore, *, system_id: int = 1, component_id: int = 1,
                 profile: str = "rover", telemetry: str = "radio", mav: Any = None) -> None:
        mavlink = mavlink_dialect.mavlink()
        if mav is None:
            mav = mavlink.MAVLink(None, srcSystem=system_id, srcComponent=component_id)
        self.core = core
        self.ctx = ServiceContext(core, mav, mavlink, identity_profile(profile), system_id, component_id)
        self.identity = IdentityService(self.ctx)
        self.telemetry = TelemetryService(self.ctx, telemetry, self.identity)
        self.missions = MissionService(self.ctx)
        self.parameters = ParameterService(self.ctx, telemetry)
        self.commands = CommandService(self.ctx, self.identity, self.telemetry, self.missions, self.parameters)
        self.manual = ManualControlService(self.ctx)
        self.announcements = AnnouncementService(self.ctx)
        self.ftp = FtpService(self.ctx)
        self.ignored = 0     # received messages no service handles (BAD_DATA included)
        self.malformed = 0   # handled messages refused because a field could not be used
        self._home: tuple[float, float] | None = None
        self._handlers: dict[str, Callable[[float, Any, Hashable], list[Outgoing]]] = {
            "HEARTBEAT": self.identity.handle_heartbeat,
            "COMMAND_LONG": self.commands.handle_long,
            "COMMAND_INT": self.commands.handle_int,
            "SET_MODE": self.commands.handle_set_mode,
            "MISSION_COUNT": self.missions.handle_count,
            "MISSION_ITEM_INT": lambda t, m, p: self.missions.handle_item(t, m, p, is_int=True),
            "MISSION_ITEM": lambda t, m, p: self.missions.handle_item(t, m, p, is_int=False),
            "MISSION_REQUEST_LIST": self.missions.handle_request_list,
            "MISSION_REQUEST_INT": self.missions.handle_request,
            "MISSION_REQUEST": self.missions.handle_request,
            "MISSION_ACK": self.missions.handle_ack,
            "MISSION_CLEAR_ALL": self.missions.handle_clear_all,
            "MISSION_SET_CURRENT": self._mission_set_current,
            "PARAM_REQUEST_LIST": self.parameters.handle_request_list,
            "PARAM_REQUEST_READ": self.parameters.handle_request_read,
            "PARAM_SET": self.parameters.handle_set,
            "REQUEST_DATA_STREAM": self.telemetry.handle_request_data_stream,
            "MANUAL_CONTROL": self.manual.handle,
            "FILE_TRANSFER_PROTOCOL": self.ftp.handle,
        }
        # Mission messages are addressed; the others check their own target fields.
        self._mission_messages = {name for name in self._handlers if name.startswith("MISSION_")}

    def handle(self, t: float, msg: Any, sender: Hashable) -> list[Outgoing]:
        handler = self._handlers.get(msg.get_type())
        if handler is None:
            self.ignored += 1
            return []
        if msg.get_type() in self._mission_messages and not self.ctx.addressed_to_us(
                msg.target_system, msg.target_component):
            return []
        try:
            return handler(t, msg, sender)
        except (ValueError, OverflowError, TypeError) as exc:
            # A value no check foresaw (e.g. an infinite float where a number is cast): refuse the
            # message, keep serving, and say why.
            self.malformed += 1
            log.warning("%s from %s refused: %s", msg.get_type(), sender, exc)
            return self.ctx.statustext(f"{msg.get_type()} refused: {exc}", SEVERITY_WARNING, sender)

    def tick(self, t: float) -> list[Outgoing]:
        out: list[Outgoing] = []
        snap = self.core.snapshot()
        self.identity.update_under_way(t, snap)
        beat_now = mission_current_now = False
        for event in self.core.drain_events():
            out += self.announcements.on_event(t, event, snap)
            beat_now |= heartbeat_on_event(event)
            mission_current_now |= mission_current_on_event(event)
        if beat_now:
            out += self.identity.mode_changed(t, snap)
        else:
            out += self.identity.tick(t, snap)
        if mission_current_now:
            out.append(Outgoing(self.telemetry.mission_current(snap)))
        if snap.home != self._home:
            # HOME_POSITION at once when home moves, not only on its slow stream
            self._home = snap.home
            out += [Outgoing(msg) for msg in self.telemetry.build("HOME_POSITION", snap)]
        out += self.telemetry.tick(t, snap)
        out += self.missions.tick(t)
        out += self.parameters.tick(t)
        out += self.manual.tick(t, snap.mode)
        out += self.announcements.tick(t, snap)
        self.ctx.announced_refusals.clear()
        return out

    def take_save_request(self) -> bool:
        """True once after an accepted PARAM_SET or PREFLIGHT_STORAGE write: the shell saves the table."""
        return self.parameters.take_save_request()

    def _mission_set_current(self, t: float, msg: Any, sender: Hashable) -> list[Outgoing]:
        result = self.missions.set_current(t, msg.seq)
        if result.accepted:
            return [Outgoing(self.telemetry.mission_current(self.core.snapshot()))]
        return self.ctx.refusal_text(t, "Mission current refused", result.reason, sender)
