"""GPS fixes that arrive close together in real time are not outliers (a 90 deg turn, calm water).

In real time the plant and the autopilot are separate processes: a late CAN frame, or either process
catching up after a stall, can deliver two consecutive position fixes one 10 ms control tick apart.
The receiver computed them 0.25 s apart, so the jump between them is a quarter second of motion;
dividing it by the arrival gap made a valid fix look like a 50 m/s slew.
"""
import math

from autopilot.api import EventKind
from autopilot.estimation.gps_filter import FixVerdict, GpsFixFilter
from autopilot.estimation.local_frame import LocalFrame
from tests.autopilot.lockstep_setup import make

POSITION_RAPID_UPDATE = 129025


def _pgn(frame) -> int:
    return (frame.arbitration_id >> 8) & 0x3FFFF


def test_two_fixes_one_tick_apart_are_accepted():
    frame = LocalFrame(36.96, -122.0)
    f = GpsFixFilter(1, 11.0)
    speed, t, north = 1.9, 0.0, 0.0
    assert f.offer(t, *frame.to_global(north, 0.0), True) is FixVerdict.ACCEPTED
    north += speed * 0.25                       # the next solution, 0.25 s later
    assert f.offer(t + 0.01, *frame.to_global(north, 0.0), True) is FixVerdict.ACCEPTED
    assert f.offer(t + 0.02, *frame.to_global(north + 30.0, 0.0), True) is FixVerdict.SLEW   # a real jump


class LateFixes:
    """The plant, but every `every`-th position fix reaches the autopilot `late_s` late, one tick
    before the next one (as a real-time run delivers them after a stall)."""

    def __init__(self, plant, late_s: float = 0.19, every: int = 3) -> None:
        self.plant = plant
        self.late_s, self.every = late_s, every
        self.count = 0
        self.held: list[tuple[float, object]] = []

    def step(self, t, frames):
        out = []
        for msg in self.plant.step(t, frames):
            if _pgn(msg) == POSITION_RAPID_UPDATE:
                self.count += 1
                if self.count % self.every == 0:
                    self.held.append((t + self.late_s, msg))
                    continue
            out.append(msg)
        due = [msg for when, msg in self.held if when <= t + 1e-9]
        self.held = [(when, msg) for when, msg in self.held if when > t + 1e-9]
        return due + out


def test_late_fixes_through_a_90_degree_turn_are_not_discarded():
    lockstep, plant, frame = make()
    lockstep.plant = LateFixes(plant)
    points = [(80.0, 0.0), (80.0, 80.0), (0.0, 80.0)]
    assert lockstep.upload_waypoints([frame.to_global(*p) for p in points]).result.name == "ACCEPTED"
    assert lockstep.start_mission(0).accepted
    lockstep.run_for(90.0)
    assert len(lockstep.events_of(EventKind.WAYPOINT_REACHED)) >= 1       # through the first corner
    turned = math.degrees(abs(math.remainder(plant.truth.heading_rad, math.tau)))
    assert turned > 60.0
    assert [e.text for e in lockstep.events if "outlier" in e.text] == []
