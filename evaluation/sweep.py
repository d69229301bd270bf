"""Batch sweeps: many evaluations over a grid or a random sample of conditions, run in parallel on Dask.

A sweep axis is a condition (`mission`, `sea_state`, `current_n`, `current_e`, `seed`) or, written in
capitals, an autopilot parameter (`L2_TSTAR`, `YAW_RATE_K`, ...). Each combination becomes one
`EvaluationSpec`; every worker runs `evaluation.runner.evaluate` on it and returns the summary row.
"""
from __future__ import annotations

import itertools
import random
from dataclasses import replace
from typing import Callable, Iterable, Sequence

from evaluation.runner import EvaluationSpec

CONDITION_AXES = {"mission": str, "sea_state": str, "current_n": float, "current_e": float, "seed": int}


class SweepError(ValueError):
    """A sweep definition that cannot be run (unknown axis, empty values, bad range)."""


def _axis_value(axis: str, text: str):
    kind = CONDITION_AXES.get(axis, float)
    try:
        return kind(text)
    except ValueError:
        raise SweepError(f"axis {axis}: {text!r} is not a {kind.__name__}") from None


def parse_axis(text: str) -> tuple[str, list]:
    """NAME=V1,V2,... for a grid axis."""
    name, sep, values = text.partition("=")
    name = name.strip()
    _check_axis_name(name)
    items = [v.strip() for v in values.split(",") if v.strip()]
    if not sep or not items:
        raise SweepError(f"expected NAME=V1,V2,..., got {text!r}")
    return name, [_axis_value(name, v) for v in items]


def parse_range(text: str) -> tuple[str, float, float]:
    """NAME=LOW:HIGH for a random-sample axis (numeric axes only)."""
    name, sep, bounds = text.partition("=")
    name = name.strip()
    _check_axis_name(name)
    if CONDITION_AXES.get(name, float) is not float:
        raise SweepError(f"axis {name} cannot be sampled from a range; give it as a grid axis")
    low, colon, high = bounds.partition(":")
    if not sep or not colon:
        raise SweepError(f"expected NAME=LOW:HIGH, got {text!r}")
    low_v, high_v = _axis_value(name, low), _axis_value(name, high)
    if not low_v <= high_v:
        raise SweepError(f"axis {name}: low {low_v} is above high {high_v}")
    return name, low_v, high_v


def _check_axis_name(name: str) -> None:
    if name in CONDITION_AXES or (name and name.isupper()):
        return
    raise SweepError(f"unknown sweep axis {name!r}: use one of {sorted(CONDITION_AXES)} or a parameter NAME")


def apply_condition(base: EvaluationSpec, condition: dict) -> EvaluationSpec:
    """`base` with the condition's axes set (parameters merged over base.params)."""
    params = dict(base.params)
    spec = base
    current_n, current_e = base.current_ne
    for axis, value in condition.items():
        if axis == "current_n":
            current_n = value
        elif axis == "current_e":
            current_e = value
        elif axis in CONDITION_AXES:
            spec = replace(spec, **{axis: value})
        else:
            params[axis] = value
    return replace(spec, current_ne=(current_n, current_e), params=params)


def check_conditions(base: EvaluationSpec, conditions: Iterable[dict]) -> None:
    """Refuse the sweep, before any worker starts, if one of its runs would be refused."""
    from evaluation.runner import EvaluationError, check_spec
    from survey.model import MissionError

    for condition in conditions:
        try:
            check_spec(apply_condition(base, condition))
        except (EvaluationError, MissionError) as exc:
            where = ", ".join(f"{axis}={value}" for axis, value in condition.items())
            raise SweepError(f"run {where}: {exc}") from None


def grid_conditions(axes: Sequence[tuple[str, list]]) -> list[dict]:
    """Every combination of the axes' values (the first axis varies slowest)."""
    names = [name for name, _values in axes]
    if len(set(names)) != len(names):
        raise SweepError(f"an axis is given twice: {names}")
    return [dict(zip(names, combo)) for combo in itertools.product(*(values for _name, values in axes))]


def sampled_conditions(ranges: Sequence[tuple[str, float, float]], count: int, seed: int) -> list[dict]:
    """`count` conditions drawn uniformly from the ranges, reproducible from `seed`."""
    if count < 1:
        raise SweepError("a random sweep needs at least one sample")
    rng = random.Random(seed)
    return [{name: rng.uniform(low, high) for name, low, high in ranges} for _ in range(count)]


def run_sweep(base: EvaluationSpec, conditions: Iterable[dict], client,
              evaluate: Callable[[EvaluationSpec], dict] | None = None,
              on_done: Callable[[], None] | None = None) -> list[dict]:
    """Evaluate every condition on the Dask `client`; one row per condition (its axes, then the summary).

    A run that raises becomes a row with `error` set, so one bad combination does not lose the sweep.
    """
    from dask.distributed import as_completed

    from evaluation.runner import evaluate_summary

    conditions = list(conditions)
    specs = [apply_condition(base, condition) for condition in conditions]
    futures = client.map(evaluate or evaluate_summary, specs, pure=False)
    index_of = {future.key: index for index, future in enumerate(futures)}
    rows: list[dict | None] = [None] * len(futures)
    for future in as_completed(futures):
        index = index_of[future.key]
        try:
            summary = future.result()
            error = ""
        except Exception as exc:  # a worker's failure is data for the table, not the end of the sweep
            summary, error = {}, f"{type(exc).__name__}: {exc}"
        rows[index] = {**conditions[index], **summary, "error": error}
        if on_done is not None:
            on_done()
    return [row for row in rows if row is not None]
