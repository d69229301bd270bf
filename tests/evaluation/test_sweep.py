"""Sweep definitions: axes, ranges, grids and random samples, and how a condition changes a spec."""
import pytest

from evaluation.runner import EvaluationSpec
from evaluation.sweep import (SweepError, apply_condition, check_conditions, grid_conditions, parse_axis, parse_range,
                              run_sweep, sampled_conditions)


def test_axes_parse_to_typed_values():
    assert parse_axis("sea_state=calm,beaufort2") == ("sea_state", ["calm", "beaufort2"])
    assert parse_axis("seed=1,2") == ("seed", [1, 2])
    assert parse_axis("L2_TSTAR=8, 12") == ("L2_TSTAR", [8.0, 12.0])
    assert parse_range("current_e=-0.3:0.3") == ("current_e", -0.3, 0.3)


@pytest.mark.parametrize("text", ["colour=red", "L2_TSTAR=", "L2_TSTAR", "seed=one", "L2_TSTAR=a,b"])
def test_bad_axes_are_refused(text):
    with pytest.raises(SweepError):
        parse_axis(text)


@pytest.mark.parametrize("text", ["sea_state=calm:beaufort4", "K=1", "YAW_RATE_K=2:1", "YAW_RATE_K=a:1"])
def test_bad_ranges_are_refused(text):
    with pytest.raises(SweepError):
        parse_range(text)


def test_grid_is_the_full_product_with_the_first_axis_slowest():
    grid = grid_conditions([("sea_state", ["calm", "beaufort2"]), ("L2_TSTAR", [8.0, 12.0, 16.0])])
    assert len(grid) == 6
    assert grid[0] == {"sea_state": "calm", "L2_TSTAR": 8.0} and grid[3] == {"sea_state": "beaufort2", "L2_TSTAR": 8.0}
    with pytest.raises(SweepError):
        grid_conditions([("seed", [1]), ("seed", [2])])


def test_random_samples_are_reproducible_and_inside_their_ranges():
    ranges = [("YAW_RATE_K", 0.0, 1.0), ("current_n", -0.2, 0.2)]
    first, again = sampled_conditions(ranges, 50, seed=7), sampled_conditions(ranges, 50, seed=7)
    assert first == again and first != sampled_conditions(ranges, 50, seed=8)
    assert all(0.0 <= c["YAW_RATE_K"] <= 1.0 and -0.2 <= c["current_n"] <= 0.2 for c in first)
    with pytest.raises(SweepError):
        sampled_conditions(ranges, 0, seed=1)


def test_a_condition_sets_the_spec_and_merges_parameters():
    base = EvaluationSpec(mission="bowtie", current_ne=(0.1, 0.2), params={"YAW_RATE_K": 0.5}, horizon_s=60.0)
    spec = apply_condition(base, {"current_e": -0.3, "sea_state": "beaufort4", "L2_TSTAR": 9.0, "seed": 4})
    assert spec.current_ne == (0.1, -0.3) and spec.sea_state == "beaufort4" and spec.seed == 4
    assert spec.params == {"YAW_RATE_K": 0.5, "L2_TSTAR": 9.0}
    assert spec.mission == "bowtie" and spec.horizon_s == 60.0
    assert base.params == {"YAW_RATE_K": 0.5}


@pytest.mark.parametrize("condition, words", [
    ({"sea_state": "stormy"}, "unknown sea state 'stormy'"),
    ({"mission": "atlantis"}, "neither a thesis mission"),
    ({"L2_TSTAR": 1e6}, "L2_TSTAR=1e+06 refused"),
    ({"NO_SUCH_PARAM": 1.0}, "NO_SUCH_PARAM"),
    ({"current_n": float("nan")}, "not a finite"),
])
def test_a_condition_a_run_would_refuse_stops_the_sweep_before_it_starts(condition, words):
    fine = {key: EvaluationSpec.__dataclass_fields__[key].default for key in ("sea_state", "mission")
            if key in condition} or {"seed": 0}
    with pytest.raises(SweepError, match="run ") as refused:
        check_conditions(EvaluationSpec(), [fine, condition])
    assert words in str(refused.value)


def _fails_on_seed_1(spec: EvaluationSpec) -> dict:
    if spec.seed == 1:
        raise RuntimeError("plant diverged")
    return {"duration_s": 1.0}


def test_a_run_that_fails_on_a_worker_becomes_a_row_with_its_error():
    from dask.distributed import Client, LocalCluster

    with LocalCluster(n_workers=1, processes=False, dashboard_address=None) as cluster, Client(cluster) as client:
        rows = run_sweep(EvaluationSpec(), [{"seed": 0}, {"seed": 1}], client, evaluate=_fails_on_seed_1)
    assert rows[0]["error"] == "" and rows[0]["duration_s"] == 1.0
    assert rows[1]["error"] == "RuntimeError: plant diverged"
