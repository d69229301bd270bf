"""Maps of what a run measured (like thesis Figs 5.17 and 5.22) and its summary figures."""
from __future__ import annotations

import datetime as dt
import math
from pathlib import Path

import numpy as np
from pyproj import Geod

from survey.exports import write_atomically
from survey.runlog import MODE_NAMES, RunLog, fault_names

# --map NAME -> (table column, colour bar label, colour map)
MAP_VARIABLES = {
    "depth": ("depth", "water depth (m), DST800", "viridis_r"),
    "temperature": ("water_temperature", "water temperature (°C), DST800", "coolwarm"),
    "salinity": ("salinity", "salinity (PSU)", "cividis"),
    "speed": ("sog", "speed over ground (m/s), GPS", "plasma"),
}
NO_SALINITY = ("has no salinity: the SeaSlug's CTD (thesis §2.2.2) logs to its own memory, not the CAN bus, "
               "so no tlog carries it")


class MapError(ValueError):
    """The map cannot be drawn (unknown variable, no data for it); says why."""


def plot_map(run: RunLog, variable: str, path: str | Path) -> Path:
    """The track coloured by `variable`, east/north metres from the first fix with lat/lon on the other axes."""
    if variable not in MAP_VARIABLES:
        raise MapError(f"unknown map variable {variable!r}: choose one of {', '.join(MAP_VARIABLES)}")
    key, label, cmap = MAP_VARIABLES[variable]
    if key not in run.table:
        raise MapError(f"{run.path.name} {NO_SALINITY}")
    values = run.table[key]
    measured = np.isfinite(values)
    if not measured.any():
        raise MapError(f"{run.path.name} has no {variable} readings to map")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    lat, lon = run.table["lat"], run.table["lon"]
    lat0, lon0 = float(lat[0]), float(lon[0])
    # Linear in lat/lon over a survey's few kilometres: metres per degree at the first fix (WGS84).
    geod = Geod(ellps="WGS84")
    metres_per_deg_lat = geod.inv(lon0, lat0 - 0.005, lon0, lat0 + 0.005)[2] / 0.01
    metres_per_deg_lon = geod.inv(lon0 - 0.005, lat0, lon0 + 0.005, lat0)[2] / 0.01
    north = (lat - lat0) * metres_per_deg_lat
    east = (lon - lon0) * metres_per_deg_lon

    fig, ax = plt.subplots(figsize=(8, 7))
    ax.plot(east, north, color="0.8", linewidth=0.8, zorder=1)
    points = ax.scatter(east[measured], north[measured], c=values[measured], cmap=cmap, s=6, zorder=2)
    fig.colorbar(points, ax=ax, label=label, shrink=0.85, pad=0.14)
    ax.plot(east[0], north[0], marker="^", color="tab:green", markersize=9, linestyle="none", label="start", zorder=3)
    ax.plot(east[-1], north[-1], marker="s", color="tab:red", markersize=8, linestyle="none", label="end", zorder=3)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel(f"east (m) of {lat0:.5f}, {lon0:.5f}")
    ax.set_ylabel("north (m)")
    top = ax.secondary_xaxis("top", functions=(lambda e: lon0 + e / metres_per_deg_lon,
                                               lambda x: (x - lon0) * metres_per_deg_lon))
    top.set_xlabel("longitude (°E)")
    right = ax.secondary_yaxis("right", functions=(lambda n: lat0 + n / metres_per_deg_lat,
                                                   lambda y: (y - lat0) * metres_per_deg_lat))
    right.set_ylabel("latitude (°N)")
    for axis in (top.xaxis, right.yaxis):
        axis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%.4f"))
    ax.grid(True, linewidth=0.3)
    ax.legend(loc="best", fontsize="small")
    start = dt.datetime.fromtimestamp(run.table["time"][0], dt.timezone.utc)
    lo, hi = np.nanmin(values), np.nanmax(values)
    ax.set_title(f"{run.name}: {variable} along the track\n{start:%Y-%m-%d %H:%M} UTC, "
                 f"{measured.sum()} readings, {lo:.2f} to {hi:.2f}", fontsize=10)
    fig.tight_layout()

    def save(temporary: Path) -> None:
        fig.savefig(temporary, dpi=120, format="png")

    try:
        return write_atomically(Path(path), save)
    finally:
        plt.close(fig)


def summary(run: RunLog) -> dict:
    """Duration, distance, time in each mode, faults, energy and data coverage of a run."""
    nav, table, readings = run.nav, run.table, run.readings
    t = nav["t"]
    duration = float(t[-1] - t[0])
    fixed = table["north"], table["east"]
    distance = float(np.sum(np.hypot(np.diff(fixed[0]), np.diff(fixed[1])))) if table["time"].size > 1 else 0.0
    dt_ticks = np.diff(t, append=t[-1])
    modes = {}
    for value, name in MODE_NAMES.items():
        seconds = float(dt_ticks[nav["mode"] == value].sum())
        if seconds > 0:
            modes[name] = round(seconds, 2)
    changes = int(np.count_nonzero(np.diff(nav["mode"])))
    faults: dict[str, dict] = {}
    flags = nav["fault_flags"].astype(np.int64)
    for value in np.unique(flags[flags != 0]):
        ticks = flags == value
        first, seconds = float(t[ticks][0] - t[0]), float(dt_ticks[ticks].sum())
        for name in fault_names(int(value)):
            entry = faults.setdefault(name, {"first_s": first, "seconds": 0.0})
            entry["first_s"] = round(min(entry["first_s"], first), 2)
            entry["seconds"] = round(entry["seconds"] + seconds, 2)
    battery = readings["battery"]
    energy = float(np.sum(battery["power"][:-1] * np.diff(battery["t"]))) / 3600.0 if battery["t"].size > 1 else math.nan
    rows = table["time"].size
    coverage = {}
    for name, column in (("depth", "depth"), ("water_temperature", "water_temperature"), ("wind", "wind_speed"),
                         ("air_temperature", "air_temperature"), ("air_pressure", "air_pressure")):
        coverage[name] = round(float(np.isfinite(table[column]).mean()) if rows else 0.0, 4)
    valid = np.isfinite(table["current_north"])
    current = ({"north_mps": round(float(np.mean(table["current_north"][valid])), 3),
                "east_mps": round(float(np.mean(table["current_east"][valid])), 3),
                "valid_share": round(float(valid.mean()), 4)} if valid.any() else None)
    rates = {name: round((r["t"].size - 1) / float(r["t"][-1] - r["t"][0]), 2) if r["t"].size > 1 else 0.0
             for name, r in readings.items()}
    return {
        "run": run.name,
        "start_utc": dt.datetime.fromtimestamp(t[0], dt.timezone.utc).isoformat(timespec="seconds"),
        "duration_s": round(duration, 2),
        "distance_m": round(distance, 1),
        "modes_s": modes,
        "mode_changes": changes,
        "faults": faults,
        "actuator_energy_wh": round(energy, 2) if math.isfinite(energy) else None,
        "samples": rows,
        "coverage": coverage,
        "current": current,
        "reading_rates_hz": rates,
        "records": run.records,
    }


def format_summary(figures: dict) -> str:
    def hms(seconds: float) -> str:
        seconds = int(round(seconds))
        return f"{seconds // 3600}:{seconds % 3600 // 60:02d}:{seconds % 60:02d}"

    modes = ", ".join(f"{name} {hms(s)}" for name, s in figures["modes_s"].items())
    faults = "; ".join(f"{name} (from {f['first_s']:.0f} s, {f['seconds']:.0f} s in all)"
                       for name, f in figures["faults"].items()) or "none"
    energy = figures["actuator_energy_wh"]
    coverage = ", ".join(f"{name} {100 * share:.0f} %" for name, share in figures["coverage"].items())
    rates = figures["reading_rates_hz"]
    return "\n".join([
        f"run {figures['run']}: started {figures['start_utc']}, {hms(figures['duration_s'])} long, "
        f"{figures['distance_m'] / 1000:.2f} km with a position fix",
        f"modes: {modes} ({figures['mode_changes']} changes)",
        f"faults: {faults}",
        "energy: " + (f"{energy:.1f} Wh from the actuator bank (127508; the electronics bank's current is not on the bus)"
                      if energy is not None else "no actuator battery readings (127508) in the log"),
        f"data: {figures['samples']} samples; coverage {coverage}",
        ("current estimate: mean {north_mps:+.3f} m/s north, {east_mps:+.3f} m/s east, valid on {share:.0f} % of "
         "samples".format(**figures["current"], share=100 * figures["current"]["valid_share"])
         if figures["current"] else "current estimate: none valid in the log"),
        f"reading rates: depth {rates['depth']} Hz, water temperature {rates['water_temperature']} Hz, "
        f"wind {rates['wind']} Hz, air {rates['air']} Hz",
    ])
