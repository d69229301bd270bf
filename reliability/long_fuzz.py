"""The long fuzz run: the suite's fuzz properties (reliability.fuzzing) with many more examples.

    python -m reliability.long_fuzz --examples 5000           # every target
    python -m reliability.long_fuzz --examples 20000 --only mavlink_messages can_core

Prints, per target, the cases tried, the failures (hypothesis' shrunk counterexample, first lines)
and the wall time; exit status 1 if any target failed. No example database is written.
"""
from __future__ import annotations

import argparse
import sys
import tempfile
import time
from dataclasses import dataclass
from typing import Callable

from hypothesis import HealthCheck, Phase, given, seed as hypothesis_seed, settings, strategies as st

from autopilot.core import AutopilotCore
from canbus.frames import BusDecoder
from reliability.fuzzing import (
    CORE_KINDS, can_frame, core_and_services, feed_messages, link_survives, message_fields, mutated_wire,
    received_message, step_core_with, upload_mission,
)
from seaslug.config import ConfigError, load_config
from survey.formats import parse_csv, parse_plan, parse_wpl
from survey.model import MissionError

TEXT = st.one_of(st.text(max_size=400), st.binary(max_size=300).map(lambda b: b.decode("latin-1")))


@dataclass
class Target:
    name: str
    strategy: st.SearchStrategy
    check: Callable[[object], None]


def _mavlink_messages(case) -> None:
    kind, messages = case
    core, services = core_and_services(kind)
    feed_messages(core, services, messages)


def _mission_upload(case) -> None:
    kind, items = case
    core, services = core_and_services(kind)
    upload_mission(core, services, items)


def _can_decoder(frames) -> None:
    decoder = BusDecoder()
    for frame in frames:
        decoder.decode(frame)
    assert decoder.rejected["internal_error"] == 0, decoder.rejected


def _reader(parse) -> Callable[[str], None]:
    def check(text: str) -> None:
        try:
            parse(text)
        except MissionError:
            pass
    return check


def _config(data: bytes) -> None:
    with tempfile.NamedTemporaryFile(suffix=".toml") as handle:
        handle.write(data)
        handle.flush()
        try:
            load_config(handle.name)
        except ConfigError:
            pass


TARGETS = (
    Target("mavlink_messages", st.tuples(st.sampled_from(CORE_KINDS), st.lists(received_message(), min_size=1,
                                                                               max_size=8)), _mavlink_messages),
    Target("mission_upload", st.tuples(st.sampled_from(CORE_KINDS),
                                       st.lists(message_fields("MISSION_ITEM_INT"), min_size=1, max_size=6)),
           _mission_upload),
    Target("link_bytes", st.lists(st.one_of(st.binary(max_size=300), mutated_wire()), min_size=1, max_size=10),
           link_survives),
    Target("can_decoder", st.lists(can_frame(), min_size=1, max_size=60), _can_decoder),
    Target("can_core", st.lists(st.lists(can_frame(), max_size=20), min_size=1, max_size=40),
           lambda batches: step_core_with(AutopilotCore(), batches)),
    Target("plan_reader", TEXT, _reader(parse_plan)),
    Target("wpl_reader", TEXT, _reader(parse_wpl)),
    Target("csv_reader", TEXT, _reader(parse_csv)),
    Target("config_file", st.one_of(st.binary(max_size=300), TEXT.map(lambda t: t.encode("utf-8"))), _config),
)


def run_target(target: Target, examples: int, seed: int) -> tuple[int, str, float]:
    """(cases tried, failure text or "", seconds)."""
    tried = 0

    @settings(max_examples=examples, deadline=None, database=None, derandomize=False,
              suppress_health_check=list(HealthCheck), phases=(Phase.generate, Phase.shrink))
    @given(target.strategy)
    def prop(case) -> None:
        nonlocal tried
        tried += 1
        target.check(case)

    started = time.perf_counter()
    failure = ""
    try:
        hypothesis_seed(seed)(prop)()
    except Exception as exc:  # noqa: BLE001 - report every target's failure, then go on with the next
        failure = f"{type(exc).__name__}: {exc}"
    return tried, failure, time.perf_counter() - started


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m reliability.long_fuzz", description=__doc__.split("\n")[0])
    parser.add_argument("--examples", type=int, default=5000, help="examples per target (default 5000)")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--only", nargs="*", choices=[t.name for t in TARGETS], help="targets to run")
    args = parser.parse_args(argv)
    total_cases = failures = 0
    for target in TARGETS:
        if args.only and target.name not in args.only:
            continue
        tried, failure, seconds = run_target(target, args.examples, args.seed)
        total_cases += tried
        failures += bool(failure)
        verdict = "ok" if not failure else "FAILED\n      " + "\n      ".join(failure.splitlines()[:12])
        print(f"{target.name:18s} {tried:7d} cases {seconds:7.1f} s  {verdict}", flush=True)
    print(f"total {total_cases} cases, {failures} failing targets")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
