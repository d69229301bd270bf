"""The full waypoint sequences of the thesis trapezoid and bowtie (§5.2) flown in lockstep with the plant.

Each runs 700-1300 s of simulated time (about 10-20 s here): the missions are flown whole.
"""
import pytest

from autopilot.api import EventKind, MissionFrame, Mode
from survey.thesis_missions import thesis_mission, thesis_start_pose
from tests.autopilot.lockstep_setup import make


@pytest.mark.parametrize("name", ["trapezoid", "bowtie"])
def test_thesis_mission_full_waypoint_sequence(name):
    mission = thesis_mission(name)
    start = thesis_start_pose(name)
    lockstep, plant, _ = make(heading_deg=start.heading_deg, start_lat_deg=start.lat, start_lon_deg=start.lon)
    points = [(wp.x, wp.y) for wp in mission.positions]
    assert lockstep.upload_waypoints(points, MissionFrame.GLOBAL).result.name == "ACCEPTED"
    assert lockstep.start_mission(0).accepted
    complete = lambda: any(e.kind is EventKind.MISSION_COMPLETE for e in lockstep.events[-4:])  # noqa: E731
    assert lockstep.run_until_true(complete, timeout=2000.0)
    assert lockstep.core.snapshot().mode is Mode.HOLD
    reached = [e.data["seq"] for e in lockstep.events_of(EventKind.WAYPOINT_REACHED)]
    assert reached == list(range(len(points)))
    currents = [e.data["seq"] for e in lockstep.events_of(EventKind.MISSION_CURRENT)]
    assert currents == list(range(len(points)))
    assert lockstep.events_of(EventKind.MISSION_COMPLETE)[-1].data == {"loop": False}
    assert not lockstep.events_of(EventKind.FAULT_TRIGGERED)
