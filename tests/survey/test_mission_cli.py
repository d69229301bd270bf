"""`seaslug mission ...` end to end: patterns, preview, and the live subcommands against the fake boat."""
import json

import pytest
from fake_boat import FakeBoat, free_udp_port

from seaslug.cli import main
from survey import load_mission, thesis_mission, thesis_pattern, thesis_start_pose


def run(capsys, *argv):
    code = main(["mission", *argv])
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize(
    "argv, waypoints, relative",
    [
        (["rectangle", "--length", "1000", "--width", "1000", "--heading", "90"], 20, True),
        (["rectangle", "--length", "3000", "--width", "2000", "--density", "sparse", "--anchor", "36.94,-121.96"], 8, False),
        (["triangle", "--length", "1200", "--crossings", "4", "--double-back"], 9, True),
        (["out-and-back", "--length", "500", "--repeats", "2"], 5, True),
        (["trapezoid"], 4, True),
        (["bowtie", "--anchor", "36.947,-122.015"], 4, False),
        (["thesis", "front_detection"], 11, False),
    ],
)
def test_pattern_writes_a_mission_file(capsys, tmp_path, argv, waypoints, relative):
    output = tmp_path / "out.plan"
    code, out, _ = run(capsys, "pattern", *argv, "-o", str(output))
    assert code == 0 and f"wrote {waypoints} waypoints" in out
    mission = load_mission(output)
    assert len(mission) == waypoints and mission.is_relative == relative


def test_pattern_lawnmower_over_a_polygon_file(capsys, tmp_path):
    polygon = tmp_path / "area.csv"
    polygon.write_text("lat,lon\n36.9400,-121.9600\n36.9400,-121.9500\n36.9320,-121.9500\n36.9320,-121.9600\n")
    code, out, _ = run(capsys, "pattern", "lawnmower", "--polygon", str(polygon), "--spacing", "200", "--heading", "90",
                       "-o", str(tmp_path / "lawn.waypoints"))
    assert code == 0
    mission = load_mission(tmp_path / "lawn.waypoints")
    assert not mission.is_relative and len(mission) == 8  # 890 m across / 200 m = 4 lines
    assert all(36.932 < w.x < 36.940 and -121.96 <= w.y <= -121.95 for w in mission.items)
    code, _, err = run(capsys, "pattern", "lawnmower", "--polygon", str(polygon), "--anchor", "1,2", "-o", str(tmp_path / "x.plan"))
    assert code == 1 and "--anchor only applies to relative patterns" in err


def test_preview_prints_figures_json_and_map(capsys, tmp_path):
    path = tmp_path / "bloom.csv"
    run(capsys, "pattern", "thesis", "algal_bloom", "-o", str(path))
    code, out, _ = run(capsys, "preview", str(path), "--speed", "1.4")
    assert code == 0
    assert "20 waypoints, 10.90 km, 18 turns" in out and "2 h 10 min" in out and "188.8 Wh" in out
    assert "actuators 96.8%" in out
    code, out, _ = run(capsys, "preview", str(path), "--speed", "1.4", "--json", "--solar", "11.9", "--actuator-soc", "0.5",
                       "--png", str(tmp_path / "m.png"))
    data = json.loads(out)
    assert code == 0 and data["total_length_m"] == pytest.approx(10900.0, abs=0.5) and data["electronics_soc_after"] == 1.0
    assert data["actuator_soc_after"] == pytest.approx(0.5 - 170.225 / 5280.0, abs=1e-5)
    assert (tmp_path / "m.png").read_bytes()[:4] == b"\x89PNG"


def test_preview_warnings_are_printed(capsys, tmp_path):
    # out and back twice: three 180 deg turns, beyond any planned corner
    path = tmp_path / "out_and_back.waypoints"
    run(capsys, "pattern", "out-and-back", "--length", "300", "--repeats", "2", "-o", str(path))
    code, out, _ = run(capsys, "preview", str(path))
    assert code == 0 and out.count("warning: the turn at waypoint") == 3


def test_the_thesis_bowtie_previews_without_turn_warnings(capsys, tmp_path):
    # its 135 deg corners are flown by planned corners
    path = tmp_path / "bow.waypoints"
    run(capsys, "pattern", "bowtie", "-o", str(path))
    code, out, _ = run(capsys, "preview", str(path))
    assert code == 0 and "warning: the turn at waypoint" not in out


@pytest.mark.parametrize(
    "argv, message",
    [
        (["preview", "missing.plan"], "seaslug mission preview: cannot read missing.plan: No such file or directory"),
        (["preview", "GOOD", "--speed", "0"], "water speed must be a positive"),
        (["pattern", "rectangle", "--length", "100", "--width", "100", "--spacing", "0", "-o", "x.plan"], "spacing_m must be a positive"),
        (["pattern", "rectangle", "--length", "100", "--width", "100", "-o", "x.kml"],
         "cannot write .kml files (x.kml); use one of .plan, .waypoints, .txt, .csv"),
        (["pattern", "bowtie", "-o", "nowhere/x.plan"], "cannot write nowhere/x.plan: the folder nowhere does not exist"),
        (["preview", "GOOD", "--png", "nowhere/map.png"], "cannot write nowhere/map.png: the folder nowhere does not exist"),
        (["preview", "GOOD", "--png", "map.jpg"], "cannot write .jpg files (map.jpg); use one of .png"),
        (["download", "nowhere/back.plan", "--url", "udpin://127.0.0.1:9", "--timeout", "0.3"],
         "seaslug mission download: cannot write nowhere/back.plan: the folder nowhere does not exist"),
        (["preview", "GOOD", "--throttle", "0"], "the throttle must be above 0 and at most 1"),
        (["upload", "BAD"], "latitude 95.0 is not within -90..90 degrees"),
    ],
)
def test_bad_input_is_one_sentence_and_non_zero(capsys, tmp_path, monkeypatch, argv, message):
    monkeypatch.chdir(tmp_path)
    bad = tmp_path / "bad.csv"
    bad.write_text("lat,lon\n95.0,1.0\n")
    good = tmp_path / "good.csv"
    good.write_text("lat,lon\n36.9,-122.0\n36.91,-122.0\n")
    argv = [{"BAD": str(bad), "GOOD": str(good)}.get(a, a) for a in argv]
    code, out, err = run(capsys, *argv)
    assert code == 1 and message in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "x.plan").exists() and not (tmp_path / "nowhere").exists()


def test_preview_flies_at_the_sitl_boats_speed_at_its_throttle(capsys, tmp_path):
    # MIS_THROTTLE defaults to full throttle, where the SITL plant does 1.9 m/s (thesis eq. 3.4)
    path = tmp_path / "bowtie.plan"
    run(capsys, "pattern", "bowtie", "-o", str(path))
    code, out, _ = run(capsys, "preview", str(path))
    assert code == 0 and "1.30 km" in out and "at 1.9 m/s: 0 h 11 min" in out  # 1300 m / 1.9 m/s = 11.4 min
    code, out, _ = run(capsys, "preview", str(path), "--throttle", "0.5", "--json")
    assert json.loads(out)["water_speed_mps"] == pytest.approx(0.95)
    assert json.loads(path.read_text())["mission"]["cruiseSpeed"] == pytest.approx(1.9)


def test_pattern_files_carry_the_boats_home(capsys, tmp_path):
    plan, waypoints = tmp_path / "bowtie.plan", tmp_path / "bowtie.waypoints"
    run(capsys, "pattern", "bowtie", "--home", "36.95,-122.01", "-o", str(plan))
    assert json.loads(plan.read_text())["mission"]["plannedHomePosition"] == [36.95, -122.01, 0.0]
    run(capsys, "pattern", "bowtie", "--anchor", "36.947,-122.015", "-o", str(waypoints))
    assert load_mission(waypoints).home == (36.947, -122.015) and len(load_mission(waypoints)) == 4
    run(capsys, "pattern", "thesis", "bowtie", "-o", str(plan))
    start = thesis_start_pose("bowtie")
    assert json.loads(plan.read_text())["mission"]["plannedHomePosition"] == [start.lat, start.lon, 0.0]


def test_no_boat_is_one_sentence(capsys, tmp_path):
    port = free_udp_port()
    for action in (["download"], ["clear"], ["start"], ["watch"]):
        code, _, err = run(capsys, *action, "--url", f"udpin://127.0.0.1:{port}", "--timeout", "0.3")
        assert code == 1 and err.strip() == f"seaslug mission {action[0]}: no boat answered on udpin://127.0.0.1:{port} within 0.3 s"


def test_upload_download_clear_start_watch_against_a_boat(capsys, tmp_path):
    plan = tmp_path / "trapezoid.plan"
    run(capsys, "pattern", "thesis", "trapezoid", "-o", str(plan))
    with FakeBoat(free_udp_port(), leg_s=0.1) as fake:
        connection = ["--url", f"udpin://127.0.0.1:{fake.port}", "--timeout", "5"]
        code, out, _ = run(capsys, "upload", str(plan), *connection)
        assert code == 0 and out.strip() == f"uploaded 4 items from {plan} and verified them"
        code, out, _ = run(capsys, "download", str(tmp_path / "back.waypoints"), *connection)
        assert code == 0 and load_mission(tmp_path / "back.waypoints") == thesis_mission("trapezoid")
        code, out, _ = run(capsys, "download", *connection)
        assert out.startswith("QGC WPL 110\n0\t1\t0\t16\t") and len(out.splitlines()) == 6  # home row, 4 items
        code, out, _ = run(capsys, "start", *connection)
        assert code == 0 and out.strip() == "mission started"
        code, out, err = run(capsys, "watch", *connection, "--link-timeout", "1")
        assert code == 0 and "mission complete: the boat reached the last of 4 items" in out and "wp 4/4" in err
        final = err.replace("\r", "\n").strip().splitlines()[-1]
        assert final.startswith("100%|") and " 2300/2300 m, wp 4/4 " in final and final.count("ETA") == 1
        code, out, _ = run(capsys, "clear", *connection)
        assert code == 0 and fake.mission_items == []
        code, _, err = run(capsys, "upload", str(plan), "--capacity", "3", *connection)
        assert code == 1 and "the mission has 4 items but the boat holds at most 3" in err and fake.mission_items == []


@pytest.mark.parametrize("options, exit_code, message", [({"fault_at_item": 2}, 3, "Fault mode"), ({"silent_at_item": 2}, 4, "link lost")])
def test_watch_exits_non_zero_on_fault_and_link_loss(capsys, tmp_path, options, exit_code, message):
    plan = tmp_path / "trapezoid.plan"
    run(capsys, "pattern", "trapezoid", "-o", str(plan))
    with FakeBoat(free_udp_port(), leg_s=0.5, **options) as fake:
        connection = ["--url", f"udpin://127.0.0.1:{fake.port}", "--timeout", "5"]
        run(capsys, "upload", str(plan), "--no-verify", *connection)
        run(capsys, "start", *connection)
        code, _, err = run(capsys, "watch", *connection, "--link-timeout", "1")
    assert code == exit_code and message in err
