"""A run's tidy series (`survey.runlog`) as the files oceanographers and GIS users open.

- NetCDF-4: CF-1.8 discrete sampling geometry, `featureType = trajectory` (one trajectory, dimension
  `obs`), CF standard names and units, ACDD-1.3 discovery attributes: xarray, Panoply and ERDDAP read it
  as it is.
- CSV: one row per sample, ISO 8601 UTC times, SI units named in the headers.
- GeoJSON (RFC 7946): a FeatureCollection of the track as one LineString and a Point per sample with its
  measurements as properties.
- GPX 1.1: one track; each point's time, and water temperature and depth in Garmin's TrackPointExtension.

Every writer writes a temporary file beside the output and renames it into place, so a failure leaves
no half-written file.
"""
from __future__ import annotations

import datetime as dt
import json
import math
import os
import tempfile
from pathlib import Path
from typing import Callable
from xml.etree import ElementTree as ET

import numpy as np

from survey.runlog import MODE_NAMES, RunLog

FORMATS = ("netcdf", "csv", "geojson", "gpx")
SUFFIXES = {"netcdf": ".nc", "csv": ".csv", "geojson": ".geojson", "gpx": ".gpx"}

# column -> (CF standard_name or None, units, long_name); angles are exported in degrees
VARIABLES: dict[str, tuple[str | None, str, str]] = {
    "depth": ("sea_floor_depth_below_sea_surface", "m", "water depth from the DST800 (below the transducer)"),
    "water_temperature": ("sea_water_temperature", "degree_C", "surface water temperature from the DST800"),
    "sog": ("platform_speed_wrt_ground", "m s-1", "speed over ground (GPS)"),
    "water_speed": ("platform_speed_wrt_sea_water", "m s-1", "speed through water (DST800 paddle wheel)"),
    "cog": ("platform_course", "degree", "course over ground, clockwise from true north"),
    "yaw": ("platform_orientation", "degree", "heading, clockwise from true north"),
    "wind_speed": ("wind_speed", "m s-1", "true wind speed (WSO100 apparent wind and the boat's motion)"),
    "wind_from_direction": ("wind_from_direction", "degree", "direction the true wind blows from"),
    "apparent_wind_speed": (None, "m s-1", "apparent wind speed as the WSO100 measured it"),
    "apparent_wind_angle": (None, "degree", "apparent wind angle from the bow, clockwise (WSO100)"),
    "air_temperature": ("air_temperature", "degree_C", "air temperature (WSO100)"),
    "air_pressure": ("air_pressure", "Pa", "air pressure (WSO100)"),
    "air_humidity": ("relative_humidity", "1", "relative humidity (WSO100)"),
    "crosstrack": (None, "m", "crosstrack error from the active mission leg, positive right of it"),
    "north": (None, "m", "north of the autopilot's local origin"),
    "east": (None, "m", "east of the autopilot's local origin"),
    "current_north": ("northward_sea_water_velocity", "m s-1",
                      "surface current north, the autopilot's estimate (GPS against DST800 water speed)"),
    "current_east": ("eastward_sea_water_velocity", "m s-1",
                     "surface current east, the autopilot's estimate (GPS against DST800 water speed)"),
    "current_sigma": (None, "m s-1", "1-sigma uncertainty of each component of the current estimate"),
}
_CSV_UNITS = {"m": "m", "degree_C": "degC", "m s-1": "mps", "degree": "deg", "Pa": "Pa", "1": "ratio"}
_ANGLES = {"cog", "yaw", "wind_from_direction", "apparent_wind_angle"}


class ExportError(ValueError):
    """The export cannot be written (bad format, unwritable place); says why."""


def column(run: RunLog, name: str) -> np.ndarray:
    """A column of the tidy series in export units (angles in degrees 0..360)."""
    values = run.table[name]
    return np.mod(np.degrees(values), 360.0) if name in _ANGLES else values


def iso_times(run: RunLog) -> list[str]:
    return [dt.datetime.fromtimestamp(t, dt.timezone.utc).isoformat(timespec="milliseconds").replace("+00:00", "Z")
            for t in run.table["time"]]


def write_atomically(path: Path, write: Callable[[Path], None]) -> Path:
    """`write(temporary_path)`, then rename it to `path`; nothing is left at `path` if it fails."""
    path = Path(path)
    if not path.parent.is_dir():
        raise ExportError(f"cannot write {path}: folder {path.parent} does not exist")
    handle, temporary = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".partial", dir=path.parent)
    os.close(handle)
    try:
        write(Path(temporary))
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(temporary, 0o666 & ~umask)   # as a plain open() would have made it
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise
    return path


def dataset(run: RunLog):
    """The run as a CF-1.8 trajectory `xarray.Dataset` (see the module docstring)."""
    import xarray as xr

    table = run.table
    times = table["time"]
    obs = np.arange(times.size)
    data_vars = {}
    for name, (standard_name, units, long_name) in VARIABLES.items():
        values = column(run, name)
        if not np.isfinite(values).any():
            continue  # a sensor that never reported is left out rather than written as all-missing
        attrs = {"units": units, "long_name": long_name, "coordinates": "time lat lon"}
        if standard_name:
            attrs["standard_name"] = standard_name
        data_vars[name] = ("obs", values.astype("float64"), attrs)
    mode_values = sorted(MODE_NAMES)
    data_vars["mode"] = ("obs", table["mode"].astype("int8"), {
        "long_name": "autopilot mode", "flag_values": np.array(mode_values, dtype="int8"),
        "flag_meanings": " ".join(MODE_NAMES[v] for v in mode_values), "coordinates": "time lat lon"})
    data_vars["fault_flags"] = ("obs", table["fault_flags"].astype("int64"), {
        "long_name": "autopilot fault bits (SeaSlug dialect CONTROLLER_DATA.fault_flags)", "coordinates": "time lat lon"})
    data_vars["trajectory"] = ((), run.name, {"cf_role": "trajectory_id", "long_name": "run name"})
    coords = {
        "time": ("obs", np.round(times * 1e6).astype("int64").astype("datetime64[us]"), {"standard_name": "time", "long_name": "time (UTC)",
                                                                  "axis": "T"}),
        "lat": ("obs", table["lat"], {"standard_name": "latitude", "units": "degrees_north", "axis": "Y"}),
        "lon": ("obs", table["lon"], {"standard_name": "longitude", "units": "degrees_east", "axis": "X"}),
    }
    start, end = iso_times(run)[0], iso_times(run)[-1]
    ds = xr.Dataset(data_vars, coords={**coords, "obs": obs})
    ds = ds.drop_vars("obs")
    ds.attrs = {
        "Conventions": "CF-1.8, ACDD-1.3",
        "featureType": "trajectory",
        "cdm_data_type": "Trajectory",
        "cdm_trajectory_variables": "trajectory",
        "title": f"SeaSlug survey {run.name}",
        "summary": "Surface water depth and temperature (Airmar DST800) and wind, air temperature and pressure "
                   "(Maretron WSO100) along the SeaSlug autonomous surface vessel's track, with its navigation "
                   "and autopilot mode and its estimate of the surface current, from the autopilot's tlog. No salinity: "
                   "the boat's CTD logs to its own memory.",
        "keywords": "sea floor depth, sea water temperature, wind speed, air temperature, air pressure, "
                    "autonomous surface vessel, trajectory",
        "id": run.name,
        "source": f"seaslug log export of {run.path.name}",
        "platform": "SeaSlug autonomous surface vessel",
        "instrument": "Airmar DST800 triducer; Maretron WSO100 wind and air sensor; Maretron GPS200",
        "processing_level": "raw sensor readings at their native rates, one row per DST800 reading",
        "date_created": dt.datetime.now(dt.timezone.utc).isoformat(timespec="seconds").replace("+00:00", "Z"),
        "history": f"{dt.datetime.now(dt.timezone.utc):%Y-%m-%dT%H:%M:%SZ} seaslug log export {run.path.name}",
        "geospatial_lat_min": float(np.min(table["lat"])), "geospatial_lat_max": float(np.max(table["lat"])),
        "geospatial_lon_min": float(np.min(table["lon"])), "geospatial_lon_max": float(np.max(table["lon"])),
        "geospatial_lat_units": "degrees_north", "geospatial_lon_units": "degrees_east",
        "time_coverage_start": start, "time_coverage_end": end,
        "time_coverage_duration": f"PT{times[-1] - times[0]:.0f}S",
        "standard_name_vocabulary": "CF Standard Name Table v84",
    }
    return ds


def _write_netcdf(run: RunLog, path: Path) -> None:
    ds = dataset(run)
    encoding = {name: {"_FillValue": np.nan} for name, var in ds.data_vars.items() if var.dtype.kind == "f"}
    encoding["time"] = {"units": "seconds since 1970-01-01T00:00:00Z", "dtype": "float64"}
    for name in ("lat", "lon"):
        encoding[name] = {"_FillValue": None}
    ds.to_netcdf(path, format="NETCDF4", engine="netcdf4", encoding=encoding)


def _csv_value(value: float) -> str:
    return "" if not math.isfinite(value) else f"{value:.9g}"


def _write_csv(run: RunLog, path: Path) -> None:
    names = [name for name in VARIABLES if np.isfinite(column(run, name)).any()]
    header = ["time_utc", "lat_deg", "lon_deg", *(f"{n}_{_CSV_UNITS[VARIABLES[n][1]]}" for n in names), "mode",
              "fault_flags"]
    columns = [column(run, n) for n in names]
    lines = [",".join(header)]
    for i, time in enumerate(iso_times(run)):
        mode = MODE_NAMES.get(int(run.table["mode"][i]), "")
        cells = [time, f"{run.table['lat'][i]:.7f}", f"{run.table['lon'][i]:.7f}",
                 *(_csv_value(c[i]) for c in columns), mode, str(int(run.table["fault_flags"][i]))]
        lines.append(",".join(cells))
    path.write_text("\n".join(lines) + "\n")


def _write_geojson(run: RunLog, path: Path) -> None:
    times = iso_times(run)
    lons, lats = run.table["lon"], run.table["lat"]
    coordinates = [[round(float(lon), 7), round(float(lat), 7)] for lon, lat in zip(lons, lats)]
    names = [name for name in ("depth", "water_temperature", "sog", "water_speed", "yaw", "wind_speed",
                               "wind_from_direction", "air_temperature", "air_pressure", "crosstrack")
             if np.isfinite(column(run, name)).any()]
    columns = {name: column(run, name) for name in names}
    track = {"type": "Feature", "geometry": {"type": "LineString", "coordinates": coordinates},
             "properties": {"name": run.name, "kind": "track", "start": times[0], "end": times[-1],
                            "units": {n: VARIABLES[n][1] for n in names}}}
    points = []
    for i, position in enumerate(coordinates):
        props = {"time": times[i], "mode": MODE_NAMES.get(int(run.table["mode"][i]), "")}
        for name in names:
            value = columns[name][i]
            props[name] = round(float(value), 4) if math.isfinite(value) else None
        points.append({"type": "Feature", "geometry": {"type": "Point", "coordinates": position}, "properties": props})
    collection = {"type": "FeatureCollection", "name": run.name, "features": [track, *points]}
    path.write_text(json.dumps(collection, allow_nan=False, separators=(",", ":")) + "\n")


GPX_NS = "http://www.topografix.com/GPX/1/1"
TPX_NS = "http://www.garmin.com/xmlschemas/TrackPointExtension/v2"


def _write_gpx(run: RunLog, path: Path) -> None:
    ET.register_namespace("", GPX_NS)
    ET.register_namespace("gpxtpx", TPX_NS)
    gpx = ET.Element(f"{{{GPX_NS}}}gpx", {"version": "1.1", "creator": "seaslug log export"})
    metadata = ET.SubElement(gpx, f"{{{GPX_NS}}}metadata")
    ET.SubElement(metadata, f"{{{GPX_NS}}}name").text = run.name
    times = iso_times(run)
    ET.SubElement(metadata, f"{{{GPX_NS}}}time").text = times[0]
    trk = ET.SubElement(gpx, f"{{{GPX_NS}}}trk")
    ET.SubElement(trk, f"{{{GPX_NS}}}name").text = run.name
    segment = ET.SubElement(trk, f"{{{GPX_NS}}}trkseg")
    temperature, depth = run.table["water_temperature"], run.table["depth"]
    for i, time in enumerate(times):
        point = ET.SubElement(segment, f"{{{GPX_NS}}}trkpt",
                              {"lat": f"{run.table['lat'][i]:.7f}", "lon": f"{run.table['lon'][i]:.7f}"})
        ET.SubElement(point, f"{{{GPX_NS}}}time").text = time
        if math.isfinite(temperature[i]) or math.isfinite(depth[i]):
            extension = ET.SubElement(ET.SubElement(point, f"{{{GPX_NS}}}extensions"), f"{{{TPX_NS}}}TrackPointExtension")
            if math.isfinite(temperature[i]):
                ET.SubElement(extension, f"{{{TPX_NS}}}wtemp").text = f"{temperature[i]:.2f}"
            if math.isfinite(depth[i]):
                ET.SubElement(extension, f"{{{TPX_NS}}}depth").text = f"{depth[i]:.2f}"
    ET.ElementTree(gpx).write(path, encoding="UTF-8", xml_declaration=True)


_WRITERS = {"netcdf": _write_netcdf, "csv": _write_csv, "geojson": _write_geojson, "gpx": _write_gpx}


def export(run: RunLog, fmt: str, path: str | Path) -> Path:
    """Write `run` as `fmt` (one of FORMATS) to `path`, atomically."""
    if fmt not in _WRITERS:
        raise ExportError(f"unknown format {fmt!r}: choose one of {', '.join(FORMATS)}")
    return write_atomically(Path(path), lambda temporary: _WRITERS[fmt](run, temporary))
