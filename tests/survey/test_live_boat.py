"""The MAVSDK client and `watch` against a pymavlink fake boat on loopback UDP (real MAVLink 2)."""
import math

import pytest
from fake_boat import FakeBoat, free_udp_port
from test_model_formats import RICH

from survey import (
    MissionError,
    MissionWatch,
    Outcome,
    VehicleError,
    connect,
    follow,
    mission_from_positions,
    plan_text,
    thesis_mission,
    thesis_pattern,
    watch_mission,
    wpl_text,
)
from survey.formats import planned_home
from survey.vehicle import to_mission_items

MISSIONS = [RICH, thesis_pattern("algal_bloom"), thesis_pattern("bowtie")] + [
    thesis_mission(name) for name in ("trapezoid", "bowtie", "algal_bloom", "front_detection")
]


def url(port: int) -> str:
    return f"udpin://127.0.0.1:{port}"


def item_key(item):
    return tuple(None if isinstance(v, float) and math.isnan(v) else v for v in (
        item.seq, item.frame, item.command, item.current, item.autocontinue, item.param1, item.param2, item.param3,
        item.param4, item.x, item.y, item.z))


@pytest.fixture(params=[False, True], ids=["generic", "ardupilot-home-first"])
def fake(request):
    with FakeBoat(free_udp_port(), ardupilot=request.param, leg_s=0.15) as boat:
        yield boat


async def test_upload_download_compare_every_mission(fake):
    async with connect(url(fake.port), timeout_s=5) as boat:
        assert boat.home_first == fake.ardupilot
        for mission in MISSIONS:
            await boat.upload(mission, verify=True)
            assert await boat.download() == mission
            assert len(fake.mission_items) == len(mission)
            frames = {item.frame for item in fake.mission_items}
            assert frames == ({7} if mission.is_relative else {item.frame for item in mission.items})


async def test_relative_missions_travel_in_the_local_offset_frame(fake):
    mission = thesis_pattern("bowtie")
    async with connect(url(fake.port), timeout_s=5) as boat:
        await boat.upload(mission)
    sent = [(item.frame, item.x, item.y) for item in fake.mission_items]
    assert sent == [(7, 0, 0), (7, 3_000_000, 4_000_000), (7, 0, 4_000_000), (7, 3_000_000, 0)]  # m * 1e4


async def test_a_mission_too_big_for_the_boat_is_refused_and_the_old_one_kept():
    with FakeBoat(free_udp_port(), capacity=32) as fake:
        async with connect(url(fake.port), timeout_s=5) as boat:
            await boat.upload(thesis_mission("bowtie"))
            big = mission_from_positions([(36.9 + k * 1e-4, -122.0) for k in range(40)])
            with pytest.raises(VehicleError, match="uploading 40 items failed: the boat has no room"):
                await boat.upload(big)
            assert await boat.download() == thesis_mission("bowtie")
            counts = fake.received.count("MISSION_COUNT")
            with pytest.raises(VehicleError, match="refused before sending: the mission has 40 items but the boat holds at most 32"):
                await boat.upload(big, capacity=32)
            assert fake.received.count("MISSION_COUNT") == counts  # nothing was sent


async def test_clear_and_start(fake):
    async with connect(url(fake.port), timeout_s=5) as boat:
        await boat.upload(thesis_mission("bowtie"))
        with pytest.raises(VehicleError, match=r"refused to start the mission: actuators are disabled \(disarmed\) "
                                               r"\(TEMPORARILY_REJECTED\)"):
            await boat.start(arm=False)  # the fake, like the SeaSlug, starts only with actuators enabled
        await boat.clear()
        assert await boat.download() == mission_from_positions([]) and fake.mission_items == []
        with pytest.raises(VehicleError, match=r"refused to start the mission: there is no mission \(DENIED\)"):
            await boat.start()
        assert not fake.armed   # a refused start leaves the boat as it was
        await boat.upload(thesis_mission("bowtie"))
        await boat.start()
        assert fake.mode == 10  # Rover AUTO


async def test_files_we_write_import_into_mavsdk_identically():
    # MAVSDK's own importers read our .plan and WPL files as the items we upload. (They scale every
    # frame as degrees, so relative missions are checked by our reader only; for an ArduPilot
    # autopilot they add their own home item, so a generic boat is used.) MAVSDK's WPL importer
    # takes every row as an item, so our home row comes first, at the mission's planned home.
    with FakeBoat(free_udp_port()) as fake:
        async with connect(url(fake.port), timeout_s=5) as boat:
            for mission in [m for m in MISSIONS if not m.is_relative]:
                ours = [item_key(i) for i in to_mission_items(mission)]
                plan = await boat.mission_raw.import_qgroundcontrol_mission_from_string(plan_text(mission))
                assert [item_key(i) for i in plan.mission_items] == ours
                wpl = await boat.mission_raw.import_mission_planner_mission_from_string(wpl_text(mission))
                home, *items = wpl.mission_items
                assert [i.seq for i in wpl.mission_items] == list(range(len(ours) + 1))

                def content(key):  # all but seq and current, which the home row shifts
                    return key[1:3] + key[4:]

                assert [content(item_key(i)) for i in items] == [content(key) for key in ours]
                lat, lon = planned_home(mission)
                assert (home.frame, home.command, home.x, home.y) == (0, 16, round(lat * 1e7), round(lon * 1e7))


@pytest.mark.parametrize(
    "options, outcome, reason",
    [
        ({}, Outcome.COMPLETE, "reached the last of 4 items"),
        ({"fault_at_item": 2}, Outcome.FAULT, "entered Fault mode (last message: Fault: rudder not responding)"),
        ({"silent_at_item": 2}, Outcome.LINK_LOST, "link lost"),
    ],
)
async def test_watch_follows_a_mission_to_its_end(options, outcome, reason):
    with FakeBoat(free_udp_port(), leg_s=0.15, **options) as fake:
        async with connect(url(fake.port), timeout_s=5) as boat:
            await boat.upload(thesis_mission("bowtie"))
            await boat.start()
            seen = []
            final = await watch_mission(boat, 1.4, seen.append, link_timeout_s=1.0, period_s=0.05)
    assert final.outcome is outcome and reason in final.reason
    numbers = [s.current for s in seen if s.current]
    assert numbers == sorted(numbers) and numbers[0] >= 1
    assert {0: 97.0, 1: 88.0} == final.battery_percent
    if outcome is Outcome.COMPLETE:
        assert final.current == 4 and final.distance_to_go_m == 0.0
        assert any(s.crosstrack_m == 0.5 and 0 < s.distance_to_go_m <= 1400.0 for s in seen)
    else:
        assert final.current < 4


async def test_watch_with_home_first_numbering():
    with FakeBoat(free_udp_port(), ardupilot=True, leg_s=0.1) as fake:
        async with connect(url(fake.port), timeout_s=5) as boat:
            mission = thesis_pattern("trapezoid")
            await boat.upload(mission)
            await boat.start()
            final = await follow(boat, MissionWatch(mission, 1.4, boat.seq_offset, link_timeout_s=1.0), lambda s: None, 0.05)
    assert final.outcome is Outcome.COMPLETE and final.total == 4


async def test_no_boat_and_bad_urls_are_one_sentence():
    port = free_udp_port()
    with pytest.raises(VehicleError, match=f"no boat answered on udpin://127.0.0.1:{port} within 0.5 s"):
        async with connect(url(port), timeout_s=0.5):
            pass
    with pytest.raises(VehicleError, match="cannot open the connection 'udpin://:14999'"):
        async with connect("udpin://:14999", timeout_s=0.5):
            pass
    with pytest.raises(VehicleError, match="timeout must be a positive"):
        async with connect(url(port), timeout_s=0.0):
            pass


async def test_watch_refuses_an_empty_mission(fake):
    async with connect(url(fake.port), timeout_s=5) as boat:
        with pytest.raises(VehicleError, match="no mission to watch"):
            await watch_mission(boat, 1.4, lambda s: None)


def test_bad_waypoints_never_reach_the_wire():
    with pytest.raises(MissionError):
        mission_from_positions([(36.9, -122.0), (91.0, 0.0)])


async def test_a_mission_planner_files_home_row_is_not_uploaded_as_a_waypoint(fake):
    from test_model_formats import MISSION_PLANNER_FILE

    from survey import parse_wpl

    mission = parse_wpl(MISSION_PLANNER_FILE)
    async with connect(url(fake.port), timeout_s=5) as boat:
        await boat.upload(mission, verify=True)
    sent = [(item.frame, item.x, item.y) for item in fake.mission_items]
    assert sent == [(3, 369650000, -1220030000), (3, 369660000, -1220030000)]  # the file's two waypoints only
    if fake.ardupilot:  # item 0 is the placeholder home the boat replaces with its own
        assert (fake.stored[0].x, fake.stored[0].y) == (0, 0)


def test_a_downloaded_home_item_becomes_the_missions_home():
    from mavsdk.asyncio.plugins.mission_raw import MissionItem

    from survey.vehicle import from_mission_items

    def item(seq, frame, x, y):
        return MissionItem(seq=seq, frame=frame, command=16, current=int(seq == 0), autocontinue=1, param1=0.0,
                           param2=0.0, param3=0.0, param4=0.0, x=x, y=y, z=0.0, mission_type=0)

    items = [item(0, 0, 369639382, -1220022534), item(1, 3, 369650000, -1220030000)]
    mission = from_mission_items(items, home_first=True)
    assert mission.home == (36.9639382, -122.0022534) and len(mission) == 1
    assert from_mission_items([item(0, 0, 0, 0), *items[1:]], home_first=True).home is None  # no home yet
    assert from_mission_items(items).home is None and len(from_mission_items(items)) == 2
