"""Run summaries and the thesis figures on a synthetic run along an L-shaped mission."""
import math

import numpy as np
import pytest

from evaluation.plots import plot_all
from evaluation.track import ENDED_COMPLETE, NO_LEG, make_record


def l_shaped_run(offset_m: float = 0.5):
    """Start 100 m west of WP0 heading east, 1 m/s; WP0 at the origin, WP1 100 m north of it."""
    samples = [(float(k), 9.0 * math.exp(-k / 10.0), -100.0 + k, 0) for k in range(100)]  # approach to WP0
    # northbound leg: starts 5 m west (left) and settles offset_m west
    samples += [(100.0 + k, float(k), -(5.0 * math.exp(-k / 10.0) + offset_m), 1) for k in range(100)]
    samples.append((200.0, 99.0, -offset_m, NO_LEG))
    t, north, east, leg = zip(*samples)
    switches = [(99.0, offset_m, -1.0), (199.0, 99.0, -offset_m)]
    return make_record("synthetic", t, north, east, leg, (0.0, -100.0), [(0.0, 0.0), (100.0, 0.0)], switches,
                       energy_wh=12.5, ended=ENDED_COMPLETE, wall_s=2.0, simulated_s=220.0)


def test_summary_has_the_issue_keys_and_values():
    summary = l_shaped_run().summary()
    assert summary["mission"] == "synthetic"
    assert summary["waypoints_reached"] == 2 and summary["waypoints_total"] == 2
    assert summary["duration_s"] == 200.0 and summary["speedup"] == pytest.approx(110.0)
    assert summary["energy_wh"] == 12.5
    first_below_2m = next(k for k in range(100) if 5.0 * math.exp(-k / 10.0) + 0.5 < 2.0)
    assert summary["acquired_s"] == 100.0 + first_below_2m  # the approach to WP0 never counts
    assert summary["crosstrack.max"] < 2.0 and summary["crosstrack.within_2m"] == 1.0
    assert summary["crosstrack.mean"] > 0.5  # left of both legs: positive
    for key in ("crosstrack.std", "crosstrack.p95", "distance_m"):
        assert math.isfinite(summary[key])


def test_distance_is_the_length_of_the_true_track():
    record = l_shaped_run(offset_m=0.0)
    expected = np.sum(np.hypot(np.diff(record.north), np.diff(record.east)))
    assert record.distance_m == pytest.approx(expected)
    assert 199.0 < record.distance_m < 215.0


def test_the_three_thesis_figures_are_written_as_png(tmp_path):
    paths = plot_all(l_shaped_run(), tmp_path / "plots")
    assert [p.name for p in paths] == ["synthetic_track.png", "synthetic_crosstrack_legs.png",
                                       "synthetic_crosstrack_hist.png"]
    for path in paths:
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and path.stat().st_size > 5000
