"""Mission progress as reported to the ground station: the item it is at, whether it is finished, and
for which upload; kept by Auto and finished by Return when the mission's RTL item sent the boat home."""
from __future__ import annotations

from dataclasses import dataclass

from autopilot.api import MissionState

UNDER_WAY = frozenset({MissionState.ACTIVE, MissionState.PAUSED, MissionState.COMPLETE})


@dataclass
class MissionProgress:
    seq: int = -1                 # the item reached or steered to
    complete: bool = False
    returning: bool = False       # in Return because the mission's RTL item asked for it
    revision: int = -1            # the mission upload this progress belongs to

    def state(self, mission_revision: int, has_items: bool, following: bool) -> MissionState:
        """MISSION_CURRENT.mission_state; `following`: Auto is flying the mission now."""
        if not has_items:
            return MissionState.NO_MISSION
        if self.revision != mission_revision:
            return MissionState.NOT_STARTED   # this upload never ran
        if self.complete:
            return MissionState.COMPLETE
        if following or self.returning:
            return MissionState.ACTIVE
        return MissionState.PAUSED
