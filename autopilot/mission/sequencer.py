"""Mission sequencing: which leg the boat follows, waypoint switching, and the actions items trigger.

Positions are north/east metres, resolved by the core when the mission starts. The first leg runs
from where the boat is to the first waypoint (optionally via an initial point before it, on the first
leg's line, thesis §4.4.1); each later leg from the previous waypoint to the next. DO_CHANGE_SPEED items
act when the sequence reaches them; an RTL item ends the sequence by asking for Return.
"""
from __future__ import annotations

import enum
import math
from dataclasses import dataclass

from autopilot.api import MissionItem
from autopilot.mission.store import CMD_DO_CHANGE_SPEED, CMD_NAV_RETURN_TO_LAUNCH, CMD_NAV_WAYPOINT


class ActionKind(enum.Enum):
    CURRENT = "current"      # now steering to item `seq`
    REACHED = "reached"      # item `seq` reached
    SPEED = "speed"          # DO_CHANGE_SPEED item `seq` (the item is attached)
    RETURN = "return"        # RTL item `seq`: go home
    COMPLETE = "complete"    # past the last item; `loop` says whether it starts over


@dataclass(frozen=True, slots=True)
class Action:
    kind: ActionKind
    seq: int = -1
    item: MissionItem | None = None
    loop: bool = False


class MissionSequencer:
    def __init__(self) -> None:
        self.active = False
        self.items: tuple[MissionItem, ...] = ()
        self.points: list[tuple[float, float] | None] = []
        self.index = -1
        self.prev = (math.nan, math.nan)
        self.initial_point: tuple[float, float] | None = None

    @property
    def current_seq(self) -> int:
        return self.items[self.index].seq if self.active else -1

    def stop(self) -> None:
        self.active = False
        self.initial_point = None

    def start(self, items: tuple[MissionItem, ...], points: list[tuple[float, float] | None],
              here_ne: tuple[float, float], first_seq: int, loop: bool,
              initial_point_dist: float = 0.0) -> list[Action]:
        """Begin at item `first_seq`; the first leg starts here, or at the waypoint before `first_seq`."""
        self.items, self.points = items, points
        actions = self.jump_to(first_seq, here_ne, loop)
        if self.active and initial_point_dist > 0.0 and self.index == self._next_waypoint(-1):
            following = self._next_waypoint(self.index)
            if following is not None:
                (n0, e0), (n1, e1) = self.points[self.index], self.points[following]
                length = math.hypot(n1 - n0, e1 - e0)
                self.initial_point = (n0 - initial_point_dist * (n1 - n0) / length,
                                      e0 - initial_point_dist * (e1 - e0) / length)
        return actions

    def jump_to(self, seq: int, here_ne: tuple[float, float], loop: bool) -> list[Action]:
        """Make item `seq` current; the leg starts at the previous waypoint, or here if there is none."""
        previous = None
        for i in range(seq - 1, -1, -1):
            if self.items[i].command == CMD_NAV_WAYPOINT:
                previous = self.points[i]
                break
        self.prev = previous if previous is not None else here_ne
        self.initial_point = None
        return self._enter(seq, loop)

    def leg(self) -> tuple[float, float, float, float]:
        """(wp0 north, wp0 east, wp1 north, wp1 east) of the leg being followed."""
        target = self.initial_point if self.initial_point is not None else self.points[self.index]
        return self.prev[0], self.prev[1], target[0], target[1]

    def following_waypoint(self) -> tuple[float, float] | None:
        """Where the leg after the current one ends, when the boat will turn onto one at the target.

        None while heading for the initial point (it lies on the first leg's line), at the last
        waypoint, or when an RTL item comes next; DO_CHANGE_SPEED items in between are passed over.
        """
        if not self.active or self.initial_point is not None:
            return None
        for i in range(self.index + 1, len(self.items)):
            command = self.items[i].command
            if command == CMD_NAV_WAYPOINT:
                return self.points[i]
            if command != CMD_DO_CHANGE_SPEED:
                return None
        return None

    def update(self, p_n: float, p_e: float, switch_distance: float, loop: bool) -> list[Action]:
        """Switch to the next leg when the target is within `switch_distance` (or the leg is shorter)."""
        if not self.active:
            return []
        n0, e0, n1, e1 = self.leg()
        if math.hypot(p_n - n1, p_e - e1) > switch_distance and math.hypot(n1 - n0, e1 - e0) >= switch_distance:
            return []
        self.prev = (n1, e1)
        if self.initial_point is not None:
            self.initial_point = None
            return []
        return [Action(ActionKind.REACHED, self.items[self.index].seq), *self._enter(self.index + 1, loop)]

    def _next_waypoint(self, after: int) -> int | None:
        for i in range(after + 1, len(self.items)):
            if self.items[i].command == CMD_NAV_WAYPOINT:
                return i
        return None

    def _enter(self, index: int, loop: bool) -> list[Action]:
        actions: list[Action] = []
        while index < len(self.items):
            item = self.items[index]
            if item.command == CMD_DO_CHANGE_SPEED:
                actions.append(Action(ActionKind.SPEED, item.seq, item))
                index += 1
            elif item.command == CMD_NAV_RETURN_TO_LAUNCH:
                self.active = False
                actions.append(Action(ActionKind.RETURN, item.seq))
                return actions
            else:
                self.active = True
                self.index = index
                actions.append(Action(ActionKind.CURRENT, item.seq))
                return actions
        self.active = False
        restart = loop and self._next_waypoint(-1) is not None
        actions.append(Action(ActionKind.COMPLETE, loop=restart))
        if restart:
            actions.extend(self._enter(0, loop))
        return actions
