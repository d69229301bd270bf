"""Log retention: the oldest tlogs are deleted once all of them pass a size, or once they pass an age.

The datalogger writes about 90 MB an hour at 100 Hz; `[log] keep_mb` and `keep_days` bound what stays
on the boat's disk. `logs_to_delete` decides (pure, from the listing); `apply_retention` lists the
directory and deletes, and is what the shell calls at start and once a minute. The file being written
is never deleted. File ages are the files' modification times on the wall clock.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

LOG_PATTERN = "*.tlog"


@dataclass(frozen=True)
class Retention:
    max_total_bytes: int    # 0: no size limit
    max_age_s: float        # 0: no age limit


@dataclass(frozen=True)
class StoredLog:
    path: Path
    size: int
    modified_s: float       # Unix time of the last write


def retention_from_config(log: dict) -> Retention:
    """The retention of a `[log]` section (its ranges are checked when the configuration is read)."""
    return Retention(max_total_bytes=log["keep_mb"] * 1024 * 1024, max_age_s=log["keep_days"] * 86400.0)


def logs_to_delete(logs: Sequence[StoredLog], retention: Retention, now_s: float,
                   keep: Path | None = None) -> list[StoredLog]:
    """The logs to delete, oldest first: those past the age limit, then the oldest until the rest fit."""
    candidates = sorted((log for log in logs if log.path != keep), key=lambda log: (log.modified_s, log.path.name))
    doomed = [log for log in candidates
              if retention.max_age_s > 0 and now_s - log.modified_s > retention.max_age_s]
    if retention.max_total_bytes > 0:
        total = sum(log.size for log in logs) - sum(log.size for log in doomed)
        for log in candidates:
            if total <= retention.max_total_bytes:
                break
            if log not in doomed:
                doomed.append(log)
                total -= log.size
    return sorted(doomed, key=lambda log: (log.modified_s, log.path.name))


def stored_logs(directory: Path) -> list[StoredLog]:
    logs = []
    for path in directory.glob(LOG_PATTERN):
        try:
            status = path.stat()
        except OSError:
            continue    # deleted meanwhile
        logs.append(StoredLog(path, status.st_size, status.st_mtime))
    return logs


def apply_retention(directory: Path, retention: Retention, now_s: float,
                    keep: Path | None = None) -> tuple[list[Path], list[str]]:
    """Delete what `logs_to_delete` picks in `directory`; returns (deleted paths, problems)."""
    deleted, problems = [], []
    for log in logs_to_delete(stored_logs(directory), retention, now_s, keep):
        try:
            log.path.unlink()
            deleted.append(log.path)
        except FileNotFoundError:
            continue
        except OSError as exc:
            problems.append(f"cannot delete old log {log.path.name}: {exc.strerror or exc}")
    return deleted, problems
