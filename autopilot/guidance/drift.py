"""Guidance in a current: the heading that makes good a course through drifting water.

On a straight L2+ steers the velocity over ground, so it crabs into a steady current by itself. A
planned corner (corner_plan.py) is a rudder schedule that turns the heading: in a current the boat
enters it crabbed for the old leg and must leave it crabbed for the new one, so the heading turns by
the change of crab angle more or less than the course does. Flown as in still water, the boat leaves
the corner with its bow along the new leg and the current sets it off the line until L2+ has found the
crab again.
"""
from __future__ import annotations

import math


def crab_heading(course: float, water_speed: float, drift: tuple[float, float]) -> float:
    """The heading (rad) whose velocity through the water, at `water_speed`, plus the drift (north, east m/s)
    points along `course` (rad from north)."""
    drift_across = -drift[0] * math.sin(course) + drift[1] * math.cos(course)   # + sets to the right
    if not water_speed > 0.0:
        return course
    return course - math.asin(max(-1.0, min(1.0, drift_across / water_speed)))
