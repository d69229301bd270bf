"""Log retention: the oldest tlogs go once all of them pass [log] keep_mb, or once past keep_days."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from autopilot.shell.log_retention import (Retention, StoredLog, apply_retention, logs_to_delete,
                                     retention_from_config)
from seaslug.config import ConfigError, load_config

MB = 1024 * 1024
DAY = 86400.0


def _logs(*sizes_and_ages):
    now = 1.8e9
    return now, [StoredLog(Path(f"seaslug-{i:03d}.tlog"), size, now - age) for i, (size, age) in enumerate(sizes_and_ages)]


def test_oldest_go_first_until_the_rest_fit():
    now, logs = _logs((100 * MB, 3 * DAY), (100 * MB, 2 * DAY), (100 * MB, 1 * DAY), (50 * MB, 0))
    doomed = logs_to_delete(logs, Retention(max_total_bytes=200 * MB, max_age_s=0), now)
    assert doomed == logs[:2]          # 350 MB -> 150 MB


def test_past_the_age_limit_goes_whatever_the_size():
    now, logs = _logs((1 * MB, 10 * DAY), (1 * MB, 8 * DAY), (1 * MB, 1 * DAY))
    assert logs_to_delete(logs, Retention(0, 7 * DAY), now) == logs[:2]


def test_no_limits_delete_nothing():
    now, logs = _logs((900 * MB, 900 * DAY), (900 * MB, 1 * DAY))
    assert logs_to_delete(logs, Retention(0, 0), now) == []


def test_the_file_being_written_is_never_deleted():
    now, logs = _logs((300 * MB, 30 * DAY))
    assert logs_to_delete(logs, Retention(256 * MB, 1 * DAY), now, keep=logs[0].path) == []


def test_apply_deletes_from_the_directory_only_tlogs(tmp_path):
    now = 1.8e9
    for name, age in (("a.tlog", 5 * DAY), ("b.tlog", 1 * DAY), ("notes.txt", 50 * DAY)):
        (tmp_path / name).write_bytes(b"x" * 10)
        os.utime(tmp_path / name, (now - age, now - age))
    deleted, problems = apply_retention(tmp_path, Retention(0, 2 * DAY), now)
    assert deleted == [tmp_path / "a.tlog"] and problems == []
    assert sorted(p.name for p in tmp_path.iterdir()) == ["b.tlog", "notes.txt"]


def test_defaults_keep_20_gb_without_an_age_limit():
    assert retention_from_config(load_config().section("log")) == Retention(20000 * MB, 0.0)


@pytest.mark.parametrize("log, message", [
    ({"keep_mb": 100}, "[log] keep_mb = 100 is out of range: 0 keeps every log, otherwise from max_file_mb (256)"),
    ({"keep_mb": -1}, "[log] keep_mb = -1 is out of range"),
    ({"keep_days": -2.0}, "[log] keep_days = -2.0 is out of range: 0 is no age limit, otherwise up to 3650 days"),
    ({"keep_days": float("nan")}, "[log] keep_days = nan is out of range"),
])
def test_out_of_range_retention_is_refused(log, message):
    with pytest.raises(ConfigError) as refused:
        load_config(overrides={"log": log})
    assert message in str(refused.value)


def test_the_autopilot_refuses_it_in_one_sentence(tmp_path):
    config = tmp_path / "boat.toml"
    config.write_text("[log]\nkeep_mb = 10\n")
    result = subprocess.run([sys.executable, "-m", "seaslug.cli", "autopilot", "--config", str(config)],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 2
    assert "[log] keep_mb = 10 is out of range" in result.stderr and "Traceback" not in result.stderr
