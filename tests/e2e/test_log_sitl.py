"""`seaslug log export` on the tlog a real-time `seaslug sitl --ocean front` wrote: each command its own process."""
from __future__ import annotations

import subprocess
import sys
import time

import pytest
import xarray as xr

from sim.config import PlantConfig
from sim.plant import Plant
from sitl_process import SitlProcess
from survey.runlog import RunLogError, read_run

OCEAN = "front:north=30,east=0,heading=90,width=40,strength=2"   # the start lies 30 m into its warm side
WANTED_SAMPLES = 8


def _samples(logs) -> int:
    for tlog in logs.glob("*.tlog"):
        try:
            return read_run(tlog).table["time"].size
        except RunLogError:
            return 0      # not yet a fix, or caught mid-write
    return 0


def test_a_real_time_sitl_tlog_exports_to_netcdf(tmp_path):
    with SitlProcess(tmp_path, "--ocean", OCEAN) as sitl:
        logs = sitl.state_dir / "logs"
        deadline = time.monotonic() + 180.0
        while _samples(logs) < WANTED_SAMPLES and time.monotonic() < deadline:
            assert sitl.proc.poll() is None, sitl.log()
            time.sleep(5.0)
        assert sitl.stop() == 0, sitl.log()
    (tlog,) = logs.glob("*.tlog")
    out = tmp_path / "sitl.nc"
    result = subprocess.run([sys.executable, "-m", "seaslug.cli", "log", "export", str(tlog), "--format", "netcdf",
                             "-o", str(out)], capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    ds = xr.open_dataset(out)
    assert ds.attrs["featureType"] == "trajectory"
    assert ds["water_temperature"].attrs["standard_name"] == "sea_water_temperature"
    assert ds.sizes["obs"] >= WANTED_SAMPLES
    # The boat rests at the start: the DST800 reads the field there (the real-time stamps are the wall clock's).
    plant = Plant(PlantConfig(ocean=OCEAN))
    expected = plant.ocean.sample(PlantConfig.start_lat_deg, PlantConfig.start_lon_deg)
    assert ds["water_temperature"].values == pytest.approx(expected.water_temperature_c, abs=0.005 + 1e-9)
    assert ds["depth"].values == pytest.approx(expected.depth_m, abs=0.5)
    assert ds["air_pressure"].values == pytest.approx(expected.air_pressure_pa, abs=100.0)
