"""Bad configuration and sweep values, typed as a person would: one line, a non-zero exit, nothing written."""
from __future__ import annotations

import subprocess
import sys


def _seaslug(*argv: str, cwd) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "seaslug.cli", *argv], cwd=cwd, capture_output=True,
                          text=True, timeout=120)


def _config(tmp_path, vehicle: str):
    path = tmp_path / "boat.toml"
    path.write_text(f"[vehicle]\n{vehicle}\n[log]\ndirectory = \"{tmp_path / 'logs'}\"\n"
                    f"[parameters]\nstorage = \"{tmp_path / 'params.json'}\"\n"
                    f"mission_storage = \"{tmp_path / 'mission.json'}\"\n")
    return path


def test_autopilot_and_sitl_refuse_a_system_id_of_300_before_starting(tmp_path):
    config = _config(tmp_path, "system_id = 300")
    for command in ("autopilot", "sitl"):
        done = _seaslug(command, "--config", str(config), cwd=tmp_path)
        lines = (done.stdout + done.stderr).strip().splitlines()
        assert done.returncode != 0
        assert len(lines) == 1 and "system_id = 300 is out of range" in lines[0], lines
    assert sorted(p.name for p in tmp_path.iterdir()) == ["boat.toml"]  # no log, no parameter file


def test_sweep_refuses_an_unknown_sea_state_before_any_worker_starts(tmp_path):
    for axis in ("sea_state=stormy", "L2_TSTAR=1e6"):
        done = _seaslug("sweep", "--grid", axis, "--out", str(tmp_path / "sweep.csv"), cwd=tmp_path)
        lines = (done.stdout + done.stderr).strip().splitlines()
        assert done.returncode == 2
        assert len(lines) == 1 and lines[0].startswith("seaslug sweep: run "), lines
    assert list(tmp_path.iterdir()) == []  # no table, no plot
