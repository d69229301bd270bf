import json
import math

import pytest

from autopilot.api import Mode
from autopilot.params import PARAMETERS, ParameterStore


def test_names_fit_mavlink_and_defaults_are_in_range():
    names = [spec.name for spec in PARAMETERS]
    assert len(names) == len(set(names))
    for spec in PARAMETERS:
        assert len(spec.name) <= 16
        assert spec.minimum <= spec.default <= spec.maximum
        assert spec.description


def test_firmware_defaults():
    store = ParameterStore()
    assert store.get("WHEELBASE") == 5.8789
    assert store.get("GPS_SLEW_LIMIT") == 11.0
    assert store.get("L2_TSTAR") == 12.0
    assert store.get("L2_MSTAR") == 2.0
    assert store.get("L2_INTERCEPT") == 30.0
    assert store.get("WP_SWITCH_DIST") == 10.0
    assert store.get("YAW_RATE_K") == 0.4
    assert store.get("LEVER_ARM_EN") == 1
    assert store.get("GCS_TIMEOUT") == 30.0
    assert store.get("GPS_BAD_TIMEOUT") == 10.0


@pytest.mark.parametrize(
    "name, value, fragment",
    [
        ("L2_TSTAR", math.nan, "not finite"),
        ("L2_TSTAR", math.inf, "not finite"),
        ("L2_TSTAR", 0.5, "out of range"),
        ("MIS_END_ACTION", 0.5, "whole number"),
        ("NO_SUCH", 1.0, "unknown parameter"),
        ("L2_TSTAR", "12", "not a number"),
    ],
)
def test_set_refuses_bad_values_with_reason(name, value, fragment):
    store = ParameterStore()
    result = store.set(name, value, Mode.MANUAL)
    assert not result.accepted
    assert fragment in result.reason
    if store.index(name) is not None:
        assert result.value == store.get(name)  # the value in force is echoed, unchanged


def test_locked_in_auto_but_free_in_manual():
    store = ParameterStore()
    refused = store.set("L2_TSTAR", 10.0, Mode.AUTO)
    assert not refused.accepted and "auto" in refused.reason and refused.value == 12.0
    assert store.set("MAN_TIMEOUT", 2.0, Mode.AUTO).accepted  # not locked
    accepted = store.set("L2_TSTAR", 10.0, Mode.MANUAL)
    assert accepted.accepted and accepted.value == 10.0 == store.get("L2_TSTAR")


def test_save_load_round_trip(tmp_path):
    path = tmp_path / "sub" / "params.json"
    store = ParameterStore()
    store.set("L2_TSTAR", 9.5, Mode.MANUAL)
    assert store.save(path).accepted
    assert not list(path.parent.glob("*.tmp"))
    fresh = ParameterStore()
    assert fresh.load(path) == []
    assert fresh.get("L2_TSTAR") == 9.5


def test_corrupt_or_missing_file_falls_back_to_defaults(tmp_path):
    path = tmp_path / "params.json"
    store = ParameterStore()
    assert "no parameter file" in store.load(path)[0]
    path.write_text('{"L2_TSTAR": 9')
    reasons = store.load(path)
    assert "unreadable" in reasons[0] and store.get("L2_TSTAR") == 12.0
    path.write_text(json.dumps({"L2_TSTAR": 500, "WHEELBASE": 6.0, "BOGUS": 1, "YAW_RATE_K": "x"}))
    reasons = store.load(path)
    assert store.get("WHEELBASE") == 6.0 and store.get("L2_TSTAR") == 12.0
    assert len(reasons) == 3


def test_save_failure_is_reported(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    result = ParameterStore().save(blocker / "params.json")
    assert not result.accepted and "cannot save" in result.reason


def test_markdown_lists_every_parameter():
    text = ParameterStore().generate_markdown()
    for spec in PARAMETERS:
        assert f"`{spec.name}`" in text


def test_parameter_docs_are_current():
    import subprocess
    import sys
    from pathlib import Path
    generated = subprocess.run([sys.executable, "-m", "autopilot.params"], capture_output=True, text=True,
                               check=True).stdout
    docs = Path(__file__).resolve().parents[2] / "autopilot" / "PARAMETERS.md"
    assert docs.read_text() == generated, "run: python -m autopilot.params > autopilot/PARAMETERS.md"
