"""`seaslug log` on a lockstep Algal Bloom run over a temperature front: NetCDF (CF-1.8 trajectory), CSV,
GeoJSON, GPX, the map and the summary, and every bad input refused in one sentence with nothing written."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from xml.etree import ElementTree as ET

import numpy as np
import pandas as pd
import pytest
import xarray as xr

import mavlink_dialect
from evaluation.runner import EvaluationSpec, evaluate
from sim.nodes.dst800 import Dst800Node
from seaslug.cli import main
from survey.runlog import RunLogError, read_run

# A north-south front 120 m east of the start: the first line of the Algal Bloom crosses it after about a minute.
FRONT = "front:north=0,east=120,heading=180,width=20,strength=1.5"
DST800_RESOLUTION_C = 0.01      # PGN 130310 carries 0.01 K


@pytest.fixture(scope="module")
def bloom(tmp_path_factory):
    """(tlog path, {plant time: the ocean's temperature at the boat when the DST800 sampled it})."""
    folder = tmp_path_factory.mktemp("bloom")
    truth: dict[float, float] = {}
    emit = Dst800Node.emit

    def recording_emit(self, tick, t, out):
        if self.schedule.due(tick):
            truth[round(t, 2)] = self.plant.ocean.sample(*self.plant.truth_latlon()).water_temperature_c
        emit(self, tick, t, out)

    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(Dst800Node, "emit", recording_emit)
        evaluate(EvaluationSpec(mission="algal_bloom", ocean=FRONT, horizon_s=150.0, log_dir=str(folder), seed=1))
    (tlog,) = folder.glob("*.tlog")
    return tlog, truth


def process(*argv: str) -> tuple[int, str, str]:
    """`seaslug log ...` as its own process, as a person runs it."""
    result = subprocess.run([sys.executable, "-m", "seaslug.cli", "log", *argv], capture_output=True, text=True,
                            timeout=600)
    return result.returncode, result.stdout, result.stderr


@pytest.fixture
def cli(capsys):
    """`seaslug log ...` in this process (the same entry point, without a fresh interpreter per call)."""
    def call(*argv: str) -> tuple[int, str, str]:
        code = main(["log", *argv])
        out, err = capsys.readouterr()
        return code, out, err
    return call


def test_netcdf_is_a_cf_trajectory_whose_temperature_follows_the_plants_field(bloom, tmp_path):
    tlog, truth = bloom
    out = tmp_path / "bloom.nc"
    code, stdout, stderr = process("export", str(tlog), "--format", "netcdf", "-o", str(out))
    assert code == 0, stderr
    ds = xr.open_dataset(out)
    assert ds.attrs["featureType"] == "trajectory"
    assert ds.attrs["Conventions"] == "CF-1.8, ACDD-1.3"
    for key in ("title", "summary", "keywords", "time_coverage_start", "geospatial_lat_min", "date_created"):
        assert ds.attrs[key]
    names = {ds[v].attrs.get("standard_name"): v for v in ds.variables}
    for standard in ("sea_floor_depth_below_sea_surface", "sea_water_temperature", "latitude", "longitude", "time",
                     "platform_speed_wrt_ground", "platform_speed_wrt_sea_water", "platform_course",
                     "platform_orientation", "wind_speed", "air_temperature", "air_pressure"):
        assert standard in names, standard
    assert ds["trajectory"].attrs["cf_role"] == "trajectory_id"
    assert ds["depth"].attrs["units"] == "m"
    assert ds["water_temperature"].attrs["units"] == "degree_C"
    assert ds["current_north"].attrs["standard_name"] == "northward_sea_water_velocity"
    assert ds["current_east"].attrs["standard_name"] == "eastward_sea_water_velocity"

    # Every sample is the field at the boat when the DST800 read it, to the sensor's resolution.
    epoch = ds.attrs["time_coverage_start"]
    assert epoch.startswith("2015-03-27T17:00")
    plant_t = (ds["time"].values - np.datetime64("2015-03-27T17:00:00")) / np.timedelta64(1, "s")
    temperature = ds["water_temperature"].values
    assert len(temperature) > 100
    for t, value in zip(plant_t, temperature):
        assert value == pytest.approx(truth[round(float(t), 2)], abs=DST800_RESOLUTION_C / 2 + 1e-9)
    assert temperature.max() - temperature.min() > 1.4       # the boat crossed the 1.5 C front
    assert np.all((ds["depth"].values > 15.0) & (ds["depth"].values < 30.0))


def test_the_current_estimate_is_exported_where_it_is_valid(tmp_path):
    folder = tmp_path / "logs"
    drift_n, drift_e = 0.2, -0.15
    evaluate(EvaluationSpec(mission="trapezoid", current_ne=(drift_n, drift_e), horizon_s=400.0, log_dir=str(folder)))
    (tlog,) = folder.glob("*.tlog")
    out = tmp_path / "current.nc"
    code, stdout, stderr = process("export", str(tlog), "--format", "netcdf", "-o", str(out))
    assert code == 0, stderr
    ds = xr.open_dataset(out)
    north, east = ds["current_north"].values, ds["current_east"].values
    valid = np.isfinite(north)
    assert valid.mean() > 0.5 and np.array_equal(valid, np.isfinite(east))
    late = valid & (np.arange(north.size) > north.size // 2)
    assert np.abs(north[late] - drift_n).max() < 0.05 and np.abs(east[late] - drift_e).max() < 0.05
    assert ds["current_sigma"].attrs["units"] == "m s-1"


def test_csv_has_one_row_per_sample_with_units_in_the_headers(bloom, tmp_path, cli):
    tlog, _ = bloom
    out = tmp_path / "bloom.csv"
    assert cli("export", str(tlog), "--format", "csv", "-o", str(out))[0] == 0
    table = pd.read_csv(out)
    assert {"time_utc", "lat_deg", "lon_deg", "depth_m", "water_temperature_degC", "sog_mps", "mode"} <= set(table)
    assert len(table) > 100 and table["water_temperature_degC"].notna().all()
    assert table["time_utc"].str.endswith("Z").all()
    assert set(table["mode"]) <= {"manual", "auto"}


def test_geojson_is_a_valid_track(bloom, tmp_path, cli):
    tlog, _ = bloom
    out = tmp_path / "bloom.geojson"
    assert cli("export", str(tlog), "--format", "geojson", "-o", str(out))[0] == 0
    collection = json.loads(out.read_text())
    assert collection["type"] == "FeatureCollection"
    track, *points = collection["features"]
    assert track["type"] == "Feature" and track["geometry"]["type"] == "LineString"
    line = track["geometry"]["coordinates"]
    assert len(line) >= 2 and len(line) == len(points)
    for lon, lat in line:                                     # RFC 7946: longitude first, WGS84 degrees
        assert -122.1 < lon < -121.9 and 36.9 < lat < 37.0
    assert all(p["geometry"]["type"] == "Point" and "water_temperature" in p["properties"] for p in points)


def test_gpx_is_a_gpx_1_1_track_with_water_temperature_and_depth(bloom, tmp_path, cli):
    tlog, _ = bloom
    out = tmp_path / "bloom.gpx"
    assert cli("export", str(tlog), "--format", "gpx", "-o", str(out))[0] == 0
    ns = {"g": "http://www.topografix.com/GPX/1/1", "x": "http://www.garmin.com/xmlschemas/TrackPointExtension/v2"}
    root = ET.parse(out).getroot()
    assert root.tag == "{http://www.topografix.com/GPX/1/1}gpx" and root.get("version") == "1.1"
    points = root.findall("g:trk/g:trkseg/g:trkpt", ns)
    assert len(points) > 100
    first = points[0]
    assert 36.9 < float(first.get("lat")) < 37.0 and first.find("g:time", ns).text.endswith("Z")
    assert first.find("g:extensions/x:TrackPointExtension/x:wtemp", ns) is not None
    assert first.find("g:extensions/x:TrackPointExtension/x:depth", ns) is not None


def test_the_map_and_the_summary(bloom, tmp_path, cli):
    tlog, _ = bloom
    png = tmp_path / "bloom.png"
    code, stdout, stderr = cli("plot", str(tlog), "--map", "temperature", "-o", str(png))
    assert code == 0, stderr
    assert png.read_bytes().startswith(b"\x89PNG")
    code, stdout, _ = cli("summary", str(tlog), "--json")
    figures = json.loads(stdout)
    assert code == 0
    assert figures["modes_s"]["auto"] == pytest.approx(150.0, abs=1.0)
    assert figures["distance_m"] == pytest.approx(150 * 1.9, rel=0.1)
    assert figures["faults"] == {}
    assert figures["actuator_energy_wh"] > 0
    assert figures["coverage"]["water_temperature"] == 1.0
    assert figures["reading_rates_hz"]["depth"] == pytest.approx(1.0, abs=0.01)
    text = cli("summary", str(tlog))[1]
    assert "modes: manual" in text and "energy:" in text and "coverage" in text


def _records(tlog: Path):
    data = tlog.read_bytes()
    position = 0
    while position < len(data):
        length = data[position + 9]
        end = position + 8 + 12 + length + (13 if data[position + 10] & 1 else 0)
        yield data[position:end]
        position = end


def _msgid(record: bytes) -> int:
    return record[15] | record[16] << 8 | record[17] << 16


@pytest.mark.parametrize("case, message", [
    ("truncated", "ends inside a record"),
    ("foreign", "is not a tlog"),
    ("empty", "is empty"),
    ("no sensor data", "holds no sensor data"),
    ("no control ticks", "holds no CONTROLLER_DATA"),
    ("missing", "cannot read"),
])
def test_bad_logs_are_refused_in_one_sentence_and_nothing_is_written(bloom, tmp_path, cli, case, message):
    tlog, _ = bloom
    bad = tmp_path / "bad.tlog"
    mav = mavlink_dialect.mavlink()
    if case == "truncated":
        bad.write_bytes(tlog.read_bytes()[:-7])
    elif case == "foreign":
        bad.write_bytes(b"\x89PNG\r\n\x1a\n" + bytes(range(256)) * 8)
    elif case == "empty":
        bad.write_bytes(b"")
    elif case == "no sensor data":
        bad.write_bytes(b"".join(r for r in _records(tlog) if _msgid(r) != mav.MAVLINK_MSG_ID_CAN_FRAME))
    elif case == "no control ticks":
        bad.write_bytes(b"".join(r for r in _records(tlog) if _msgid(r) != mav.MAVLINK_MSG_ID_CONTROLLER_DATA))
    for argv in (("export", str(bad), "--format", "netcdf", "-o", str(tmp_path / "out.nc")),
                 ("plot", str(bad), "--map", "depth", "-o", str(tmp_path / "out.png")),
                 ("summary", str(bad))):
        code, stdout, stderr = cli(*argv)
        assert code == 1
        assert message in stderr and stderr.count("\n") == 1 and "Traceback" not in stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == (["bad.tlog"] if case != "missing" else [])


@pytest.mark.parametrize("argv, message", [
    (("plot", "{tlog}", "--map", "chlorophyll"), "unknown map variable 'chlorophyll'"),
    (("plot", "{tlog}", "--map", "salinity"), "has no salinity: the SeaSlug's CTD"),
    (("export", "{tlog}", "--format", "shapefile"), "unknown format 'shapefile'"),
    (("export", "{tlog}", "--format", "csv", "-o", "{tmp}/no/such/folder/out.csv"), "folder"),
])
def test_bad_options_are_refused_in_one_sentence(bloom, tmp_path, cli, argv, message):
    tlog, _ = bloom
    code, _, stderr = cli(*(a.format(tlog=tlog, tmp=tmp_path) for a in argv))
    assert code == 1 and message in stderr and stderr.count("\n") == 1
    assert list(tmp_path.iterdir()) == []


def test_a_failed_write_leaves_no_partial_file(bloom, tmp_path, monkeypatch):
    """The writer dies half-way (a full disk, say): neither the output nor its temporary file is left."""
    import survey.exports as exports

    tlog, _ = bloom
    run = read_run(tlog)

    def half_then_fail(run, path):
        path.write_text("half a file")
        raise OSError(28, "No space left on device")

    monkeypatch.setitem(exports._WRITERS, "csv", half_then_fail)
    with pytest.raises(OSError):
        exports.export(run, "csv", tmp_path / "out.csv")
    assert list(tmp_path.iterdir()) == []


def test_read_run_refuses_a_packet_with_a_bad_checksum(bloom, tmp_path):
    tlog, _ = bloom
    mav = mavlink_dialect.mavlink()
    records = list(_records(tlog))
    index = next(k for k, r in enumerate(records) if _msgid(r) == mav.MAVLINK_MSG_ID_CONTROLLER_DATA)
    broken = bytearray(records[index])
    broken[20] ^= 0xFF                       # a payload byte: the CRC no longer matches
    bad = tmp_path / "junk.tlog"
    bad.write_bytes(b"".join(records[:index]) + bytes(broken) + b"".join(records[index + 1:]))
    with pytest.raises(RunLogError, match="corrupt MAVLink packet"):
        read_run(bad)
