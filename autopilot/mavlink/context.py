"""What every MAVLink microservice shares: the outgoing-message type and the service context."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Hashable

from autopilot.api import Mode, VehicleCore
from mavlink_dialect.enums import (MAV_SEVERITY_INFO as SEVERITY_INFO, MAV_SEVERITY_NOTICE as SEVERITY_NOTICE,
                                   MAV_SEVERITY_WARNING as SEVERITY_WARNING)
from mavlink_dialect.modes import SeaSlugMode
from mavlink_dialect.statustext import STATUSTEXT_CHUNK

from .profiles import IdentityProfile

# A refusal is answered every time (COMMAND_ACK, MISSION_ACK, PARAM_VALUE), but its STATUSTEXT goes out
# at most once per kind in this period: QGC lists each one in red, and on a 57600 radio the echo of a
# request QGC repeats costs bandwidth too.
REFUSAL_TEXT_PERIOD_S = 60.0
REFUSAL_KINDS_KEPT = 256


@dataclass(frozen=True)
class Outgoing:
    """A message for the shell to send: to every link (`to` None) or only back to one ground station.

    `to` is the sender object the shell passed to `handle` (its peer handle), returned unchanged.
    """

    msg: Any
    to: Hashable | None = None


def seaslug_mode(mode: Mode) -> SeaSlugMode:
    return SeaSlugMode[mode.name]


def core_mode(mode: SeaSlugMode) -> Mode:
    return Mode[SeaSlugMode(mode).name]


class ServiceContext:
    """The core, the message builder and the identity, plus STATUSTEXT building for every service."""

    def __init__(self, core: VehicleCore, mav: Any, mavlink: Any, profile: IdentityProfile,
                 system_id: int, component_id: int) -> None:
        self.core = core
        self.mav = mav              # pymavlink MAVLink object, used only for its *_encode builders
        self.mavlink = mavlink      # the generated dialect module (constants)
        self.profile = profile
        self.system_id = system_id
        self.component_id = component_id
        self._text_id = 0
        self._refusal_text_t: dict[Hashable, float] = {}   # kind -> when its text last went out
        # Core refusal reasons a service already told the requester this step; the core's matching
        # REFUSAL event is then not announced a second time.
        self.announced_refusals: set[str] = set()

    def refusal_text(self, t: float, prefix: str, reason: str, to: Hashable | None = None,
                     kind: Hashable | None = None) -> list[Outgoing]:
        """STATUSTEXT (warning) for a refusal whose reason came from the core, unless one of the same
        kind (default: the same text) went out within REFUSAL_TEXT_PERIOD_S."""
        self.announced_refusals.add(reason)
        return self.limited_text(t, (prefix, reason) if kind is None else kind, f"{prefix}: {reason}", to)

    def limited_text(self, t: float, kind: Hashable, text: str, to: Hashable | None = None,
                     severity: int = SEVERITY_WARNING) -> list[Outgoing]:
        """STATUSTEXT at most once per `kind` per REFUSAL_TEXT_PERIOD_S of the services' time."""
        last = self._refusal_text_t.get(kind)
        if last is not None and t - last < REFUSAL_TEXT_PERIOD_S:
            return []
        if len(self._refusal_text_t) >= REFUSAL_KINDS_KEPT:
            self._refusal_text_t = {k: v for k, v in self._refusal_text_t.items() if t - v < REFUSAL_TEXT_PERIOD_S}
        self._refusal_text_t[kind] = t
        return self.statustext(text, severity, to)

    def addressed_to_us(self, target_system: int, target_component: int | None = None) -> bool:
        """MAVLink addressing: 0 is broadcast; anything else must be our id."""
        if target_system not in (0, self.system_id):
            return False
        return target_component is None or target_component in (0, self.component_id)

    def statustext(self, text: str, severity: int = SEVERITY_INFO, to: Hashable | None = None) -> list[Outgoing]:
        """STATUSTEXT, split into 50-character chunks with a shared id when longer (MAVLink 2)."""
        data = text.encode("utf-8", errors="replace")
        if len(data) <= STATUSTEXT_CHUNK:
            return [Outgoing(self.mav.statustext_encode(severity, data), to)]
        self._text_id = self._text_id % 65535 + 1
        chunks = [data[i:i + STATUSTEXT_CHUNK] for i in range(0, len(data), STATUSTEXT_CHUNK)]
        return [Outgoing(self.mav.statustext_encode(severity, chunk, self._text_id, seq), to)
                for seq, chunk in enumerate(chunks)]
