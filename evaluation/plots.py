"""The thesis' mission figures (Figs 5.1-5.3) for one evaluation run, as PNG files."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only: no display on CI or the boat
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from evaluation.crosstrack import WITHIN_M, acquisition_index  # noqa: E402
from evaluation.track import TrackRecord  # noqa: E402


MAX_LEGEND_LEGS = 8


def plot_track(record: TrackRecord, path: Path) -> Path:
    """Fig. 5.1: track in the local plane, desired path dashed, start/end and waypoint switches marked."""
    fig, ax = plt.subplots(figsize=(7, 6))
    path_e = [record.start_ne[1]] + [e for _n, e in record.waypoints_ne]
    path_n = [record.start_ne[0]] + [n for n, _e in record.waypoints_ne]
    ax.plot(path_e, path_n, "k--", linewidth=1, label="desired path")
    ax.plot(record.east, record.north, color="tab:blue", linewidth=1, label="vessel track")
    if record.t.size:
        ax.plot(record.east[0], record.north[0], "g^", markersize=10, label="start")
        ax.plot(record.east[-1], record.north[-1], "rs", markersize=8, label="end")
    if record.switches:
        _t, sn, se = zip(*record.switches)
        ax.plot(se, sn, "m.", markersize=10, label="waypoint switch")
    ax.set_xlabel("East (m)")
    ax.set_ylabel("North (m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title(f"{record.mission}: vehicle track")
    ax.legend(loc="best", fontsize="small")
    return _save(fig, path)


def plot_crosstrack_per_leg(record: TrackRecord, path: Path) -> Path:
    """Fig. 5.2: crosstrack of every leg overlaid, against time since the leg began."""
    fig, ax = plt.subplots(figsize=(8, 4))
    for leg in range(len(record.waypoints_ne)):
        on_leg = record.leg == leg
        if on_leg.any():
            t = record.t[on_leg]
            ax.plot(t - t[0], record.crosstrack[on_leg], linewidth=0.8, label=f"leg to WP {leg}")
    ax.axhline(WITHIN_M, color="grey", linestyle=":")
    ax.axhline(-WITHIN_M, color="grey", linestyle=":")
    ax.set_xlabel("Time on leg (s)")
    ax.set_ylabel("Crosstrack error (m), + left")
    ax.set_title(f"{record.mission}: crosstrack error per leg ({len(record.waypoints_ne)} legs)")
    if len(record.waypoints_ne) <= MAX_LEGEND_LEGS:  # a survey's dozens of legs would hide the plot
        ax.legend(loc="best", fontsize="small", ncol=2)
    return _save(fig, path)


def plot_crosstrack_histogram(record: TrackRecord, path: Path) -> Path:
    """Fig. 5.3: histogram of the crosstrack error after the initial line acquisition."""
    fig, ax = plt.subplots(figsize=(6, 4))
    path_crosstrack = record.path_crosstrack
    start = acquisition_index(path_crosstrack)
    acquired = path_crosstrack[start:] if start is not None else path_crosstrack[:0]
    acquired = acquired[np.isfinite(acquired)]
    ax.hist(acquired, bins=80, color="tab:blue")
    ax.set_xlabel("Crosstrack error (m), + left")
    ax.set_ylabel("Samples (100 Hz)")
    ax.set_title(f"{record.mission}: crosstrack after acquisition")
    return _save(fig, path)


def plot_all(record: TrackRecord, directory: Path) -> list[Path]:
    directory.mkdir(parents=True, exist_ok=True)
    stem = record.mission.replace("/", "_")
    return [plot_track(record, directory / f"{stem}_track.png"),
            plot_crosstrack_per_leg(record, directory / f"{stem}_crosstrack_legs.png"),
            plot_crosstrack_histogram(record, directory / f"{stem}_crosstrack_hist.png")]


def _save(fig, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
