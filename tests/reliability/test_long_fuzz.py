"""The long-fuzz runner reports cases and failures per target (its figures go in the report)."""
from hypothesis import strategies as st

from reliability.long_fuzz import TARGETS, Target, run_target


def _small(n: int) -> None:
    assert n < 5, f"{n} is not small"


def test_a_failing_target_is_reported_with_its_counterexample():
    tried, failure, _ = run_target(Target("small", st.integers(0, 100), _small), examples=200, seed=3)
    assert tried >= 1 and "5 is not small" in failure   # shrunk to the boundary


def test_every_target_runs_a_few_cases_cleanly():
    for target in TARGETS:
        tried, failure, _ = run_target(target, examples=5, seed=1)
        assert (target.name, failure) == (target.name, "") and tried >= 5
