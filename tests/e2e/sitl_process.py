"""Start `seaslug sitl` as a child process for end-to-end tests, and prove it leaves nothing behind."""
from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path


def free_port(kind: int = socket.SOCK_DGRAM) -> int:
    with socket.socket(socket.AF_INET, kind) as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def _pids_in_session(session_id: int) -> list[int]:
    pids = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        # fields after the command name: state ppid pgrp session ...
        if int(fields[3]) == session_id and fields[0] != "Z":
            pids.append(int(entry.name))
    return pids


class SitlProcess:
    """`seaslug sitl` in its own session, so every process it starts can be found afterwards."""

    def __init__(self, tmp_path: Path, *extra_args: str, config: str = "", instance: int = 0):
        self.log_path = tmp_path / "sitl.log"
        self.tmp_path = tmp_path
        self.instance = instance
        self.control_port = free_port(socket.SOCK_STREAM)  # the plant's; private like the CAN hub port
        self.state_dir = tmp_path / "state" / str(instance)  # SITL keeps parameters, mission and logs here
        self.extra_args = extra_args
        self.extra_config = config  # more TOML sections, e.g. [mavlink] endpoints
        self.proc: subprocess.Popen | None = None

    def __enter__(self) -> "SitlProcess":
        config = self.tmp_path / "seaslug.toml"
        config.write_text(
            # a private CAN hub port, so a SITL someone else runs on this machine cannot interfere
            f"[sitl]\ncan_hub_port = {free_port(socket.SOCK_STREAM)}\n"
            f'state_directory = "{self.tmp_path / "state"}"\n'
            + self.extra_config
        )
        self._log = open(self.log_path, "wb")
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "seaslug.cli", "sitl", "--config", str(config), "--instance", str(self.instance),
             "--control-port", str(self.control_port), *self.extra_args],
            stdout=self._log,
            stderr=subprocess.STDOUT,
            start_new_session=True,
        )
        return self

    def log(self) -> str:
        return self.log_path.read_text(errors="replace")

    def stop(self, timeout: float = 20.0) -> int:
        """Ctrl-C, as a user would; returns the exit code."""
        assert self.proc is not None
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
        try:
            return self.proc.wait(timeout=timeout)
        finally:
            self._log.close()

    def leftover_pids(self) -> list[int]:
        assert self.proc is not None
        deadline = time.monotonic() + 5.0
        while (pids := _pids_in_session(self.proc.pid)) and time.monotonic() < deadline:
            time.sleep(0.1)
        return pids

    def __exit__(self, *exc) -> None:
        if self.proc is None:
            return
        if self.proc.poll() is None:
            self.stop()
        for pid in _pids_in_session(self.proc.pid):
            os.kill(pid, signal.SIGKILL)
