"""What every MAVLink microservice shares: the outgoing-message type and the service context."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Hashable

from autopilot.api import Mode, VehicleCore
from mavlink_dialect.modes import SeaSlugMode

from .profiles import IdentityProfile

STATUSTEXT_CHUNK = 50  # STATUSTEXT.text length; longer texts go out as chunks sharing an id

SEVERITY_WARNING = 4
SEVERITY_INFO = 6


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
        # Core refusal reasons a service already told the requester this step; the core's matching
        # REFUSAL event is then not announced a second time.
        self.announced_refusals: set[str] = set()

    def refusal_text(self, prefix: str, reason: str, to: Hashable | None = None) -> list[Outgoing]:
        """STATUSTEXT (warning) for a refusal whose reason came from the core."""
        self.announced_refusals.add(reason)
        return self.statustext(f"{prefix}: {reason}", SEVERITY_WARNING, to)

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
