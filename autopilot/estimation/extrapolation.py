"""100 Hz position extrapolation between GPS fixes (thesis §4.2.3)."""
from __future__ import annotations


class PositionExtrapolator:
    """Position = last fix + forward-Euler integral of the ground velocity since that fix.

    The integral restarts at every fix and carries on through missed fixes.
    """

    __slots__ = ("fix_north", "fix_east", "north", "east")

    def __init__(self) -> None:
        self.fix_north = self.fix_east = self.north = self.east = 0.0

    def reset(self, north_m: float, east_m: float) -> None:
        self.fix_north = self.north = north_m
        self.fix_east = self.east = east_m

    def rebase(self, north_m: float, east_m: float) -> None:
        """The last fix expressed in a new frame; the integral since it is kept."""
        self.north += north_m - self.fix_north
        self.east += east_m - self.fix_east
        self.fix_north, self.fix_east = north_m, east_m

    def advance(self, dt: float, v_north: float, v_east: float) -> None:
        self.north += v_north * dt
        self.east += v_east * dt
