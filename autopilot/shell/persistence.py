"""Mission persistence across restarts: the stored mission and its current waypoint survive a crash.

    keeper = MissionKeeper(core, MissionFile(path))
    for problem in keeper.restore(t):      # at start: mission back, boat in Manual and disarmed
        log.warning("mission: %s", problem)
    keeper.after_step(t)                   # every control step: saves when the mission or seq changed

`MissionFile.save` writes through `autopilot.atomic_json` (temp file in the same folder, fsync,
os.replace, fsync of the folder), so a kill at any moment leaves the old or the new file, never a torn one. `load` never
raises: a missing, corrupt or refused file gives an empty mission and the reasons. A restart never
resumes navigation by itself: the boat comes up in Manual with the actuators disabled, and the
saved current waypoint is where the next Auto starts.
"""
from __future__ import annotations

import json
from dataclasses import asdict, fields
from pathlib import Path
from typing import Sequence

from autopilot.api import CommandResult, MissionItem, MissionResult, Mode, Refusal, VehicleCore
from autopilot.atomic_json import write_json_atomically

FORMAT = "seaslug-mission"
VERSION = 1
_ITEM_FIELDS = frozenset(f.name for f in fields(MissionItem))
_INT_FIELDS = ("seq", "frame", "command")
_BOOL_FIELDS = ("current", "autocontinue")


class MissionFile:
    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)

    def save(self, items: Sequence[MissionItem], current: int) -> CommandResult:
        """Replace the file with `items` and `current` (-1: none) in one atomic step."""
        document = {"format": FORMAT, "version": VERSION, "current": int(current),
                    "items": [asdict(item) for item in items]}
        try:
            write_json_atomically(self.path, document, indent=1)  # NaN (an unset param4) is kept as NaN
        except OSError as exc:
            return CommandResult.refused(Refusal.FAILED, f"cannot save the mission to {self.path}: {exc}")
        return CommandResult.ok()

    def load(self) -> tuple[tuple[MissionItem, ...], int, list[str]]:
        """(items, current, problems); on any problem with the file: ((), -1, [why])."""
        try:
            document = json.loads(self.path.read_text(encoding="utf-8"))
        except FileNotFoundError:
            return (), -1, [f"no mission file at {self.path}; starting with an empty mission"]
        except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
            return (), -1, [f"mission file {self.path} is unreadable ({exc}); starting with an empty mission"]
        try:
            items, current = _parse(document)
        except ValueError as exc:
            return (), -1, [f"mission file {self.path}: {exc}; starting with an empty mission"]
        return items, current, []


def _parse(document: object) -> tuple[tuple[MissionItem, ...], int]:
    if not isinstance(document, dict) or document.get("format") != FORMAT:
        raise ValueError(f"not a {FORMAT} document")
    if document.get("version") != VERSION:
        raise ValueError(f"version {document.get('version')!r} is not {VERSION}")
    current, raw_items = document.get("current"), document.get("items")
    if isinstance(current, bool) or not isinstance(current, int):
        raise ValueError(f"current {current!r} is not an integer")
    if not isinstance(raw_items, list):
        raise ValueError("items is not a list")
    return tuple(_item(index, raw) for index, raw in enumerate(raw_items)), current


def _item(index: int, raw: object) -> MissionItem:
    if not isinstance(raw, dict) or set(raw) != set(_ITEM_FIELDS):
        raise ValueError(f"item {index} does not have exactly the fields {sorted(_ITEM_FIELDS)}")
    values = {}
    for name, value in raw.items():
        if name in _BOOL_FIELDS:
            ok = isinstance(value, bool)
        elif name in _INT_FIELDS:
            ok = isinstance(value, int) and not isinstance(value, bool)
        else:
            ok = isinstance(value, (int, float)) and not isinstance(value, bool)
            value = float(value) if ok else value
        if not ok:
            raise ValueError(f"item {index}: {name} {value!r} has the wrong type")
        values[name] = value
    return MissionItem(**values)


def _same_mission(a: tuple[MissionItem, ...], b: tuple[MissionItem, ...] | None) -> bool:
    # repr is exact for floats and, unlike ==, treats the NaN of an unset param4 as equal to itself
    return a is b or (b is not None and repr(a) == repr(b))


def restore_mission(core: VehicleCore, t: float, items: Sequence[MissionItem], current: int) -> list[str]:
    """Put a stored mission and its current waypoint into `core` and leave the boat in Manual with
    the actuators disabled, as every start does; what could not be restored, as sentences."""
    problems = []
    if items:
        change = core.mission.replace(items)
        if change.result is not MissionResult.ACCEPTED:
            problems.append(f"stored mission refused ({change.reason}); starting with an empty mission")
            items = ()
    if items and current >= 0:
        result = core.set_current_waypoint(t, current)
        if not result.accepted:
            problems.append(f"stored current waypoint {current} not restored: {result.reason}")
    for mode_result in (core.request_mode(t, Mode.MANUAL), core.set_actuators_enabled(t, False)):
        if not mode_result.accepted:
            problems.append(f"safe start not reached: {mode_result.reason}")
    return problems


class MissionKeeper:
    """Keeps a core's mission and current waypoint in a `MissionFile`."""

    def __init__(self, core: VehicleCore, storage: MissionFile) -> None:
        self.core = core
        self.storage = storage
        self._saved: tuple[tuple[MissionItem, ...], int] | None = None
        self.restored: tuple[tuple[MissionItem, ...], int] | None = None
        self.save_failures = 0

    def restore(self, t: float) -> list[str]:
        """Load the file into the core; the boat is left in Manual with the actuators disabled.

        `restored` keeps what was loaded (for the datalogger, so a replay restores the same)."""
        items, current, problems = self.storage.load()
        self.restored = (items, current)
        problems += restore_mission(self.core, t, items, current)
        self._saved = (self.core.mission.items(), current if self.core.mission.items() else -1)
        return problems

    def after_step(self, t: float) -> str:
        """Save if the mission or its current waypoint changed; returns why a save failed ("" = fine).

        Between missions (current -1) the last waypoint steered to stays the one to resume from. A
        failed save is reported once and retried at the next change, not at every step."""
        items = self.core.mission.items()
        current = self.core.snapshot().mission_current
        saved_items, saved_current = self._saved if self._saved is not None else (None, -1)
        if _same_mission(items, saved_items) and (current < 0 or current == saved_current):
            self._saved = (items, saved_current)  # an equal mission re-uploaded: nothing to write
            return ""
        result = self.storage.save(items, current)
        self._saved = (items, current)
        if not result.accepted:
            self.save_failures += 1
            return result.reason
        return ""
