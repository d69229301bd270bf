"""The plant's ocean: presets, a user's NetCDF grid, and the DST800/WSO100 sampling it through real N2K frames."""
from __future__ import annotations

import argparse
import math
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr

from canbus.frames import BusDecoder
from sim.config import PlantConfig
from sim.nodes.dst800 import MAX_DEPTH_M
from sim.ocean import ShelfOcean, check_ocean_spec, parse_ocean_spec
from sim.plant import Plant
from sim_test_support import throttle_command

KELVIN = 273.15


def readings(plant: Plant, seconds: float, pgn: int, field: str, commands=()):
    """(truth lat, lon, decoded value) of every `pgn` frame the plant sends over `seconds`."""
    decoder = BusDecoder()
    out = []
    for k in range(1, round(seconds * 100) + 1):
        for frame in plant.step(k / 100, commands if k == 1 else ()):
            decoded = decoder.decode(frame)
            if decoded is not None and decoded.pgn == pgn and decoded.source == 11:
                out.append((*plant.truth_latlon(), decoded.fields.get(field)))
    return out


def test_flat_reads_the_configured_constants_exactly():
    plant = Plant(PlantConfig(rudder_calibrated=True))
    depths = readings(plant, 3.0, 128267, "depth")
    assert [d for *_, d in depths] == [20.0, 20.0, 20.0]
    assert plant.ocean.sample(0.0, 0.0).water_temperature_c == 14.0


@pytest.mark.parametrize("kind", ["shelf", "front"])
def test_presets_are_smooth_seeded_and_deepen_offshore(kind):
    ocean = Plant(PlantConfig(ocean=kind), seed=4).ocean
    assert isinstance(ocean, ShelfOcean)
    again = Plant(PlantConfig(ocean=kind), seed=4).ocean
    other = Plant(PlantConfig(ocean=kind), seed=5).ocean
    assert again.at(300.0, -200.0) == ocean.at(300.0, -200.0)
    assert other.at(300.0, -200.0).depth_m != ocean.at(300.0, -200.0).depth_m
    # smooth: 1 m apart, depth and temperature change by little
    for north in range(-1000, 1000, 97):
        a, b = ocean.at(north, 100.0), ocean.at(north + 1.0, 100.0)
        assert abs(a.depth_m - b.depth_m) < 0.1
        assert abs(a.water_temperature_c - b.water_temperature_c) < 0.02
    # the floor deepens offshore (SSW) by about the slope, and the water freshens shoreward
    off, on = ocean.at(-940.0, -342.0), ocean.at(940.0, 342.0)   # 1 km either side along 200 deg
    assert off.depth_m - on.depth_m == pytest.approx(20.0, abs=5.0)
    assert off.salinity_psu > on.salinity_psu


def test_front_has_the_chosen_strength_and_position():
    ocean = Plant(PlantConfig(ocean="front:strength=2,north=100,east=0,heading=90,width=20,patches=0")).ocean
    # an east-running front through (100, 0): warm to its right (south), cool to the north
    assert ocean.at(0.0, 50.0).water_temperature_c == pytest.approx(15.0, abs=0.01)
    assert ocean.at(200.0, 50.0).water_temperature_c == pytest.approx(13.0, abs=0.01)
    assert ocean.at(100.0, 50.0).water_temperature_c == pytest.approx(14.0, abs=1e-9)


def test_dst800_and_wso100_sample_the_field_at_the_boat():
    plant = Plant(PlantConfig(ocean="front:north=-5,east=0,heading=90,width=3", start_heading_rad=math.pi,
                              rudder_calibrated=True), seed=2)
    # full ahead: the boat drives south across the front
    temperatures = readings(plant, 30.0, 130310, "waterTemperature", throttle_command(1000))
    assert len(temperatures) == 30
    for lat, lon, kelvin in temperatures:
        assert kelvin - KELVIN == pytest.approx(plant.ocean.sample(lat, lon).water_temperature_c, abs=0.005 + 1e-9)
    values = [k - KELVIN for *_, k in temperatures]
    assert max(values) - min(values) > 0.9   # it crossed the 1 C front


def test_depth_beyond_the_dst800_range_is_not_available():
    plant = Plant(PlantConfig(ocean=f"shelf:depth={MAX_DEPTH_M + 20},relief=0", rudder_calibrated=True))
    assert [d for *_, d in readings(plant, 2.0, 128267, "depth")] == [None, None]


@pytest.mark.parametrize("text, message", [
    ("lake", "unknown ocean 'lake'"),
    ("flat:depth=3", "ocean flat takes no parameter 'depth'"),
    ("shelf:strength=1", "ocean shelf takes no parameter 'strength'"),
    ("front:width=0", "width must be positive"),
    ("front:width=wide", "width='wide' is not a number"),
    ("front:width", "expected NAME=VALUE"),
    ("shelf:slope=-1", "must not be negative"),
])
def test_bad_presets_are_refused_in_one_sentence(text, message):
    with pytest.raises(ValueError, match=message):
        parse_ocean_spec(text)
    with pytest.raises(argparse.ArgumentTypeError, match=message):
        check_ocean_spec(text)


def _grid(path, lat_name="lat", variables=("elevation",)):
    lat = np.linspace(36.93, 36.96, 31)
    lon = np.linspace(-122.01, -121.98, 31)
    elevation = -(10.0 + 1000.0 * (36.96 - lat)[:, None] + 0.0 * lon[None, :])   # deeper to the south
    data = {name: ((lat_name, "lon"), elevation if name == "elevation" else 14.0 + 0 * elevation) for name in variables}
    ds = xr.Dataset(data, coords={lat_name: lat, "lon": lon})
    ds.to_netcdf(path)
    return path


def test_a_netcdf_bathymetry_grid_is_sampled_bilinearly(tmp_path):
    grid = _grid(tmp_path / "gebco.nc")
    plant = Plant(PlantConfig(ocean=str(grid), start_lat_deg=36.945, start_lon_deg=-121.995))
    sample = plant.ocean.sample(36.945, -121.995)
    assert sample.depth_m == pytest.approx(10.0 + 1000.0 * 0.015)
    assert sample.water_temperature_c == 14.0      # not in the grid: the flat ocean's
    assert math.isnan(plant.ocean.sample(37.5, -121.995).depth_m)   # off the grid


def test_grids_without_the_expected_coordinates_or_variables_are_refused(tmp_path):
    with pytest.raises(argparse.ArgumentTypeError, match="no one-dimensional latitude coordinate"):
        check_ocean_spec(str(_grid(tmp_path / "nolat.nc", lat_name="row")))
    with pytest.raises(argparse.ArgumentTypeError, match="no depth, elevation, temperature or salinity variable"):
        check_ocean_spec(str(_grid(tmp_path / "novars.nc", variables=("chlorophyll",))))
    (tmp_path / "text.nc").write_text("not netcdf\n")
    with pytest.raises(argparse.ArgumentTypeError, match="is not a NetCDF file"):
        check_ocean_spec(str(tmp_path / "text.nc"))
    with pytest.raises(argparse.ArgumentTypeError, match="does not exist"):
        check_ocean_spec(str(tmp_path / "missing.nc"))


def test_sim_refuses_a_bad_grid_before_starting(tmp_path):
    grid = _grid(tmp_path / "nolat.nc", lat_name="row")
    result = subprocess.run([sys.executable, "-m", "seaslug.cli", "sim", "--ocean", str(grid), "--duration", "1",
                             "--can-interface", "virtual", "--control-port", "-1"],
                            capture_output=True, text=True, timeout=300)
    assert result.returncode == 2
    assert "no one-dimensional latitude coordinate" in result.stderr and "Traceback" not in result.stderr
