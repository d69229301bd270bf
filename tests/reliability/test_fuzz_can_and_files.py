"""Fuzzing the other outside-world readers: CAN frames into `BusDecoder` and `AutopilotCore.step`
(random ids, wrong DLC, remote/error frames, truncated fast packets, known ids with garbage), and
mission files and configuration files into their readers. Nothing may raise except the readers'
documented refusal types, and nothing on the bus may change the mission or the parameters."""
import copy
import functools
import math
import tomllib

import pytest
from hypothesis import HealthCheck, example, given, settings, strategies as st

from autopilot.api import Mode
from autopilot.core import AutopilotCore
from canbus.frames import BusDecoder
from reliability.fuzzing import CUSTOM_IDS, can_frame, step_core_with
from reliability.sitl import booted_lockstep, lawnmower
from seaslug.config import ConfigError, default_config_text, load_config
from survey.formats import load_mission, parse_csv, parse_plan, parse_wpl
from survey.model import MissionError

FUZZ = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@FUZZ
@given(st.lists(can_frame(), min_size=1, max_size=40))
def test_bus_decoder_refuses_garbage_without_raising(frames):
    decoder = BusDecoder()
    for frame in frames:
        decoded = decoder.decode(frame)
        if frame.is_error_frame or frame.is_remote_frame:
            assert decoded is None
        if decoded is not None and not frame.is_extended_id:
            assert decoded.can_id in CUSTOM_IDS
    assert decoder.rejected["internal_error"] == 0, decoder.rejected


@functools.cache
def _auto_lockstep():
    lockstep = booted_lockstep()
    lockstep.upload_waypoints(lawnmower())
    assert lockstep.start_mission().accepted
    lockstep.run_for(2.0)
    return lockstep


@FUZZ
@given(st.lists(st.lists(can_frame(), max_size=20), min_size=1, max_size=30))
def test_core_step_with_garbage_frames_never_raises_nor_touches_mission_or_params(batches):
    step_core_with(AutopilotCore(), batches)


def _malformed(frame) -> bool:
    """Frames no node may ever send: unknown ids, wrong length, remote/error frames."""
    return frame.is_error_frame or frame.is_remote_frame or frame.dlc != len(frame.data) or (
        not frame.is_extended_id and frame.arbitration_id not in CUSTOM_IDS)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(can_frame().filter(_malformed), min_size=1, max_size=30))
def test_malformed_frames_mixed_into_a_mission_change_nothing(garbage):
    """Auto keeps following the mission when malformed frames arrive with the plant's own."""
    lockstep = copy.deepcopy(_auto_lockstep())
    core = lockstep.core
    seq_before = core.snapshot().mission_current
    for i in range(100):
        t = lockstep.step()
        core.step(t + 0.005, garbage[i % len(garbage):i % len(garbage) + 1])
    snap = core.snapshot()
    assert snap.mode is Mode.AUTO
    assert snap.mission_current >= seq_before
    assert math.isfinite(snap.north_m) and math.isfinite(snap.crosstrack_m)


TEXT = st.one_of(st.text(max_size=400), st.binary(max_size=300).map(lambda b: b.decode("latin-1")))


def _plan_like(draw_items):
    import json
    return json.dumps({"fileType": "Plan", "version": 1, "mission": {"items": draw_items}})


JSON_VALUES = st.recursive(st.none() | st.booleans() | st.integers() | st.floats() | st.text(max_size=10),
                           lambda inner: st.lists(inner, max_size=8) | st.dictionaries(st.text(max_size=10), inner,
                                                                                       max_size=6),
                           max_leaves=30)
PLAN_ITEM = st.fixed_dictionaries({"type": st.sampled_from(["SimpleItem", "ComplexItem", 3]),
                                   "command": st.one_of(st.sampled_from([16, 20, 178]), st.integers()),
                                   "frame": st.one_of(st.sampled_from([0, 3, 5, 7]), st.integers()),
                                   "params": st.lists(st.one_of(st.floats(), st.none(), st.text(max_size=3)),
                                                      max_size=8)},
                                  optional={"autoContinue": JSON_VALUES, "doJumpId": JSON_VALUES})


def _wpl_row(values):
    return "\t".join(str(v) for v in values)


WPL = st.lists(st.lists(st.one_of(st.integers(-5, 300), st.floats(), st.text(max_size=4)), max_size=14),
               max_size=6).map(lambda rows: "QGC WPL 110\n" + "\n".join(_wpl_row(r) for r in rows))
CSV = st.lists(st.lists(st.one_of(st.floats(), st.integers(), st.text(max_size=5)), max_size=4),
               max_size=6).map(lambda rows: "\n".join(",".join(str(v) for v in r) for r in rows))


@FUZZ
@given(st.one_of(TEXT, st.lists(PLAN_ITEM, max_size=5).map(_plan_like), JSON_VALUES.map(__import__("json").dumps)))
def test_plan_reader_refuses_with_mission_error_only(text):
    try:
        parse_plan(text)
    except MissionError as exc:
        assert str(exc)


@FUZZ
@given(st.one_of(TEXT, WPL))
def test_waypoints_reader_refuses_with_mission_error_only(text):
    try:
        parse_wpl(text)
    except MissionError as exc:
        assert str(exc)


@FUZZ
@given(st.one_of(TEXT, CSV))
@example("\r0")  # a carriage return inside a field made csv raise its own error (fixed in survey.formats)
def test_csv_reader_refuses_with_mission_error_only(text):
    try:
        parse_csv(text)
    except MissionError as exc:
        assert str(exc)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(suffix=st.sampled_from([".plan", ".waypoints", ".csv"]), data=st.binary(max_size=200))
def test_mission_files_with_arbitrary_bytes(tmp_path, suffix, data):
    path = tmp_path / f"fuzz{suffix}"
    path.write_bytes(data)
    try:
        load_mission(path)
    except MissionError as exc:
        assert str(exc)


DEFAULTS = tomllib.loads(default_config_text())
TOML_SCALARS = st.one_of(st.integers(-2**63, 2**63 - 1), st.floats(), st.booleans(), st.text(max_size=12))


def _toml_value(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return "nan" if value != value else ("inf" if value == math.inf else "-inf" if value == -math.inf else repr(value))
    if isinstance(value, str):
        return '"' + value.encode("unicode_escape").decode("ascii").replace('"', '\\"') + '"'
    return str(value)


@st.composite
def config_text(draw) -> str:
    """A TOML file overriding known keys (sometimes unknown ones) with values of any type."""
    lines = []
    for section in draw(st.lists(st.sampled_from(sorted(DEFAULTS) + ["nosuch"]), max_size=3, unique=True)):
        lines.append(f"[{section}]")
        keys = sorted(DEFAULTS.get(section, {"key": 0}))
        for key in draw(st.lists(st.sampled_from(keys + ["unknown_key"]), max_size=4, unique=True)):
            lines.append(f"{key} = {_toml_value(draw(TOML_SCALARS))}")
    return "\n".join(lines) + "\n"


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(text=st.one_of(config_text(), TEXT))
def test_config_files_load_or_refuse_with_config_error(tmp_path, text):
    path = tmp_path / "fuzz.toml"
    path.write_text(text, encoding="utf-8")
    try:
        cfg = load_config(path)
    except ConfigError as exc:
        assert str(exc)
        return
    for section, values in DEFAULTS.items():
        for key, default in values.items() if isinstance(values, dict) else ():
            assert isinstance(cfg.section(section)[key], type(default))


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.binary(min_size=1, max_size=200))
@example(b"\x80")  # raised UnicodeDecodeError before seaslug.config caught it
def test_config_file_of_arbitrary_bytes_is_refused_with_config_error(tmp_path, data):
    path = tmp_path / "binary.toml"
    path.write_bytes(data)
    try:
        load_config(path)
    except ConfigError as exc:
        assert str(exc)
