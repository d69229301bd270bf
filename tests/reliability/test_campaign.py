"""The fault campaign: every row of `reliability.campaign.SCENARIOS` (published as
docs/fault_campaign.md) run in lockstep SITL and checked: mode, rudder, propeller, reports, detection
time, recovery. Rows with a known bug in another package state the intended behaviour and are strict
xfails, so the fix turns them into failures that ask for the marker to go."""
import pytest

from reliability.campaign import DOC_PATH, SCENARIOS, markdown, problems, run_scenario


def _param(scenario):
    marks = [pytest.mark.xfail(strict=True, reason=scenario.known_bug)] if scenario.known_bug else []
    return pytest.param(scenario, id=scenario.name, marks=marks)


@pytest.mark.parametrize("scenario", [_param(s) for s in SCENARIOS])
def test_campaign_row_holds(scenario):
    seen = run_scenario(scenario)
    assert problems(scenario, seen) == [], "\n".join(f"{t:7.2f} {text}" for t, text in seen.reports)


def test_published_table_is_generated_from_the_rows():
    assert DOC_PATH.read_text() == markdown(), "run: python -m reliability.campaign --doc"


def test_a_row_that_does_not_hold_is_reported():
    """The checker itself: the 29 s silence row judged against the faulting 31 s row's expectation fails."""
    by_name = {s.name: s for s in SCENARIOS}
    seen = run_scenario(by_name["gcs_silent_29s"])
    found = problems(by_name["gcs_silent_31s_fault"], seen)
    assert any(f.startswith("mode: expected Mode.FAULT") for f in found)
    assert "no STATUSTEXT containing 'Fault: gcs silent'" in found
