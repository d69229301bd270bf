"""Pattern geometry (spacing, coverage, headings), thesis missions, and the mission preview."""
import json
import math

import numpy as np
import pytest

from sim.power import PowerConfig, actuator_power_w, bank_endurance_h, mission_energy_budget
from survey.model import FRAME_MISSION, Mission, MissionError, Waypoint, mission_from_offsets
from survey.patterns import lawnmower_polygon, lawnmower_rectangle, out_and_back, spacing_for, triangle_dispersion
from survey.preview import MIN_TURN_RADIUS_M, max_turn_deg, path_legs, plot_mission, preview_mission
from survey.thesis_missions import (
    THESIS_MISSION_NAMES,
    thesis_facts,
    thesis_mission,
    thesis_pattern,
    thesis_start_pose,
)


def offsets(mission):
    return np.array([(w.x, w.y) for w in mission.positions])


def line_segments(mission):
    points = offsets(mission)
    return [(points[i], points[i + 1]) for i in range(0, len(points) - 1, 2)]


def distance_to_segment(p, a, b):
    ab = b - a
    t = np.clip(np.dot(p - a, ab) / np.dot(ab, ab), 0.0, 1.0)
    return float(np.linalg.norm(p - (a + t * ab)))


def bearing(a, b):
    return math.degrees(math.atan2(b[1] - a[1], b[0] - a[0])) % 360.0


@pytest.mark.parametrize("heading", [0.0, 37.0, 90.0, 200.0])
def test_rectangle_lawnmower_spacing_headings_and_coverage(heading):
    mission = lawnmower_rectangle(600.0, 450.0, 50.0, heading_deg=heading)
    lines = line_segments(mission)
    assert len(lines) == 9
    for k, (a, b) in enumerate(lines):
        assert np.linalg.norm(b - a) == pytest.approx(600.0, abs=1e-3)
        assert bearing(a, b) == pytest.approx((heading + 180.0 * (k % 2)) % 360.0, abs=1e-3)
    # consecutive lines are one spacing apart, stepping to the right of the heading
    right = np.array([-math.sin(math.radians(heading)), math.cos(math.radians(heading))])
    offsets_across = [float(np.dot(a, right)) for a, _ in lines]
    assert np.diff(offsets_across) == pytest.approx([50.0] * 8, abs=1e-3)
    assert offsets_across[0] == pytest.approx(25.0, abs=1e-3)
    # every point of the rectangle is within half a spacing of a line
    along = np.array([math.cos(math.radians(heading)), math.sin(math.radians(heading))])
    for u in np.linspace(0.0, 600.0, 13):
        for v in np.linspace(0.0, 450.0, 19):
            p = u * along + v * right
            assert min(distance_to_segment(p, a, b) for a, b in lines) <= 25.0 + 1e-3  # offsets are 0.1 mm resolution


def test_polygon_lawnmower_covers_a_triangle_and_stays_inside():
    polygon = [(0.0, 0.0), (1000.0, 0.0), (0.0, 800.0)]
    mission = lawnmower_polygon(polygon, 100.0, heading_deg=0.0)
    lines = line_segments(mission)
    assert len(lines) == 8
    for a, b in lines:
        for p in (a, b):  # ends lie on the hypotenuse or the west edge
            assert p[0] >= -1e-6 and p[1] >= -1e-6 and p[0] / 1000.0 + p[1] / 800.0 <= 1.0 + 1e-9
    rng = np.random.default_rng(5)
    for _ in range(300):
        n, e = rng.uniform(0, 1000), rng.uniform(0, 800)
        if n / 1000.0 + e / 800.0 > 1.0:
            continue
        p = np.array([n, e])
        # a point is covered when it is within half a spacing across-track of a line segment's span,
        # or in the slivers at the tapered ends, within half a spacing of the boundary
        nearest = min(distance_to_segment(p, a, b) for a, b in lines)
        assert nearest <= math.hypot(50.0, 50.0 * 1000.0 / 800.0) + 1e-6


def test_density_presets_are_the_thesis_spacings():
    assert spacing_for("dense") == 100.0 and spacing_for("sparse") == 500.0
    with pytest.raises(MissionError, match="density must be one of"):
        spacing_for("medium")


@pytest.mark.parametrize(
    "build, message",
    [
        (lambda: lawnmower_rectangle(100.0, 30.0, 50.0), "narrower than the 50 m line spacing"),
        (lambda: lawnmower_rectangle(100.0, 300.0, 0.0), "spacing_m must be a positive"),
        (lambda: lawnmower_rectangle(math.nan, 300.0, 10.0), "length_m must be a positive"),
        (lambda: lawnmower_polygon([(0, 0), (1, 1)], 10.0), "at least 3 vertices"),
        (lambda: triangle_dispersion(500.0, 190.0, 3), "spread_deg must be between"),
        (lambda: triangle_dispersion(500.0, 40.0, 0), "crossings must be a whole number"),
        (lambda: out_and_back(500.0, repeats=1.5), "repeats must be a whole number"),
    ],
)
def test_impossible_patterns_are_refused(build, message):
    with pytest.raises(MissionError, match=message):
        build()


def test_triangle_widens_down_current_and_doubles_back():
    mission = triangle_dispersion(1200.0, 60.0, 4, heading_deg=90.0)
    points = offsets(mission)
    assert tuple(points[0]) == (0.0, 0.0) and len(points) == 5
    for k, (n, e) in enumerate(points[1:], start=1):
        assert e == pytest.approx(300.0 * k, abs=1e-3)  # down-current (east) by length / crossings
        assert abs(n) == pytest.approx(300.0 * k * math.tan(math.radians(30.0)), abs=1e-3)  # on a side
    assert np.all(np.sign(points[1:, 0]) == [1, -1, 1, -1])  # alternates sides (left of east = north)
    doubled = offsets(triangle_dispersion(1200.0, 60.0, 4, heading_deg=90.0, double_back=True))
    assert len(doubled) == 9 and np.allclose(doubled[4:], points[::-1])


def test_out_and_back_returns_to_start():
    points = offsets(out_and_back(750.0, heading_deg=45.0, repeats=2))
    assert len(points) == 5 and np.allclose(points[[0, 2, 4]], 0.0)
    assert np.allclose(points[1], [750.0 / math.sqrt(2)] * 2, atol=1e-3)


@pytest.mark.parametrize("name", THESIS_MISSION_NAMES)
def test_thesis_missions_have_the_stated_lengths(name):
    facts = thesis_facts(name)
    assert preview_mission(thesis_pattern(name), 1.4).total_length_m == pytest.approx(facts.planned_length_m, abs=0.01)
    assert preview_mission(thesis_mission(name), 1.4).total_length_m == pytest.approx(facts.planned_length_m, abs=0.5)


def test_thesis_mission_shapes_match_the_text():
    trapezoid = offsets(thesis_pattern("trapezoid"))
    assert len(trapezoid) == 4 and bearing(trapezoid[0], trapezoid[1]) == pytest.approx(90.0)
    legs = path_legs(thesis_pattern("trapezoid"))
    turns = [(b.initial_bearing_deg - a.final_bearing_deg + 180.0) % 360.0 - 180.0 for a, b in zip(legs, legs[1:])]
    assert all(t < 0 for t in turns)  # only left-hand turns (§5.2.1)
    bowtie = offsets(thesis_pattern("bowtie"))
    assert 0 < bearing(bowtie[0], bowtie[1]) < 90 and 270 < bearing(bowtie[2], bowtie[3]) < 360  # NE ... final NW
    bloom = line_segments(thesis_pattern("algal_bloom"))
    assert len(bloom) == 10 and [round(bearing(a, b)) for a, b in bloom] == [90, 270] * 5  # ends on a western leg
    assert [a[0] for a, _ in bloom] == pytest.approx([-100.0 * k for k in range(10)])  # moves south
    front = thesis_pattern("front_detection")
    assert [round(leg.initial_bearing_deg) for leg in path_legs(front)] == [225, 315, 225, 135, 225, 315, 225, 135, 225, 315]


def test_thesis_start_poses():
    trapezoid = thesis_start_pose("trapezoid")
    assert (trapezoid.north_m, trapezoid.east_m, trapezoid.heading_deg) == (0.0, -150.0, 90.0)
    bowtie = thesis_start_pose("bowtie")
    assert (bowtie.north_m, bowtie.east_m, bowtie.heading_deg) == (60.0, -120.0, 157.5)
    relative = thesis_mission("trapezoid").relative_to(trapezoid.lat, trapezoid.lon)
    assert (relative.items[0].x, relative.items[0].y) == pytest.approx((0.0, 150.0), abs=0.02)
    assert thesis_start_pose("algal_bloom").heading_deg == pytest.approx(90.0)
    with pytest.raises(MissionError, match="unknown thesis mission 'zigzag'"):
        thesis_mission("zigzag")


def test_preview_of_the_algal_bloom_mission_matches_the_power_model():
    preview = preview_mission(thesis_mission("algal_bloom"), 1.4)
    budget = mission_energy_budget(preview.total_length_m, 1.4)
    assert preview.total_length_m == pytest.approx(10_900.0, abs=0.5)
    assert preview.duration_s == pytest.approx(10_900.0 / 1.4, abs=1.0)  # 2 h 10 min; the run took 2 h 12 min
    assert preview.actuator_wh == pytest.approx(actuator_power_w(1.4) * preview.duration_s / 3600.0)
    assert preview.total_wh == pytest.approx(188.8, abs=0.1) and preview.total_wh == budget.total_wh
    assert preview.actuator_soc_after == pytest.approx(1.0 - 170.2 / 5280.0, abs=1e-4)
    assert preview.turns == 18 and preview.waypoints == 20 and preview.warnings == ()
    sunny = preview_mission(thesis_mission("algal_bloom"), 1.4, solar_w=11.9)
    assert sunny.electronics_soc_after == 1.0 and sunny.solar_wh == pytest.approx(11.9 * preview.duration_s / 3600.0)


@pytest.mark.parametrize("speed", [0.71, 1.07, 1.30, 1.61, 1.93])
def test_preview_of_a_mission_as_long_as_the_endurance_drains_the_actuator_bank(speed):
    # Table 6.2 endurance: a mission of exactly speed x endurance leaves the actuator bank empty.
    distance = speed * bank_endurance_h(speed)["actuator"] * 3600.0
    flat = "the actuator battery bank runs flat before the mission ends"
    preview = preview_mission(out_and_back(distance * 0.50001), speed)
    assert preview.actuator_soc_after == 0.0 and flat in preview.warnings
    half = preview_mission(out_and_back(distance / 4.0), speed)
    assert half.actuator_soc_after == pytest.approx(0.5, abs=1e-6) and flat not in half.warnings


def test_preview_warns_about_short_legs_and_sharp_turns():
    assert max_turn_deg(10.0) == pytest.approx(2 * math.degrees(math.atan(10.0 / MIN_TURN_RADIUS_M)))
    mission = mission_from_offsets([(0.0, 0.0), (200.0, 0.0), (206.0, 0.0), (206.0, 100.0), (216.0, 0.0)])
    preview = preview_mission(mission, 1.0)
    assert preview.warnings == (
        "leg 2->3 is 6.0 m, shorter than the 10 m switch radius: the boat will switch past its end at once",
        "the turn at waypoint 4 is 174 deg, sharper than the 119 deg the boat makes from a 10 m switch radius "
        "(minimum turn radius 5.9 m): expect an overshoot",
    )
    assert preview.turns == 2 and preview.shortest_leg_m == pytest.approx(6.0)
    wider = preview_mission(mission, 1.0, switch_radius_m=200.0)
    assert not any("turn at" in w for w in wider.warnings)


def test_warnings_number_waypoints_as_qgroundcontrol_counts_mission_items():
    # a speed change as item 2 moves every later waypoint's number on by one, as in QGC's plan view
    plain = mission_from_offsets([(0.0, 0.0), (200.0, 0.0), (206.0, 0.0), (206.0, 100.0), (216.0, 0.0)])
    speed = Waypoint(0.0, 0.0, frame=FRAME_MISSION, command=178, param2=1.0)
    mission = Mission([plain.items[0], speed, *plain.items[1:]])
    assert mission.position_numbers == (1, 3, 4, 5, 6)
    assert preview_mission(mission, 1.0).warnings[0].startswith("leg 3->4 is 6.0 m")
    assert "the turn at waypoint 5 is 174 deg" in preview_mission(mission, 1.0).warnings[1]


def test_preview_json_and_start_position():
    mission = thesis_mission("trapezoid")
    start = thesis_start_pose("trapezoid")
    with_start = preview_mission(mission, 1.6, start=(start.lat, start.lon))
    assert with_start.total_length_m == pytest.approx(2450.0, abs=0.5)
    data = json.loads(with_start.to_json())
    assert data["total_length_m"] == with_start.total_length_m and isinstance(data["warnings"], list)


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: preview_mission(thesis_mission("bowtie"), 0.0), "water speed must be a positive"),
        (lambda: preview_mission(thesis_mission("bowtie"), math.nan), "water speed must be a positive"),
        (lambda: preview_mission(thesis_mission("bowtie"), 1.0, solar_w=-5.0), "solar_w must not be negative"),
        (lambda: preview_mission(thesis_mission("bowtie"), 1.0, switch_radius_m=-1.0), "switch radius"),
        (lambda: preview_mission(Mission([Waypoint(0, 0, frame=2, command=178)]), 1.0), "no waypoints with a position"),
    ],
)
def test_preview_refuses_bad_input(call, message):
    with pytest.raises(MissionError, match=message):
        call()


def test_preview_uses_the_configured_batteries():
    half_full = PowerConfig(initial_actuator_soc=0.5)
    preview = preview_mission(thesis_mission("algal_bloom"), 1.4, power_config=half_full)
    assert preview.actuator_soc_after == pytest.approx(0.5 - 170.225 / 5280.0, abs=1e-5)


@pytest.mark.parametrize("mission", [thesis_mission("bowtie"), thesis_pattern("front_detection")])
def test_plot_writes_a_png(tmp_path, mission):
    path = tmp_path / "map.png"
    plot_mission(mission, path)
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and path.stat().st_size > 5000


def test_a_corner_the_autopilot_plans_gets_no_overshoot_warning():
    # 127 deg to port: past the 119 deg a 10 m switch radius allows, but a planned corner flies it when
    # both legs leave room for the plan (about 17 m before the corner and 17 m after).
    turn = math.radians(180.0 - 53.13)
    corner = (0.0, 300.0)
    after = (corner[0] + 300.0 * math.sin(turn), corner[1] + 300.0 * math.cos(turn))
    long_legs = mission_from_offsets([(0.0, 0.0), corner, after])
    assert not any("turn at" in w for w in preview_mission(long_legs, 1.45).warnings)
    short_first = mission_from_offsets([(0.0, 288.0), corner, after])
    assert any("turn at waypoint 2 is 127 deg" in w for w in preview_mission(short_first, 1.45).warnings)
