"""Replay of a recorded lockstep run reproduces its rudder commands exactly; changed parameters show."""
import pytest

from evaluation.replay import ReplayError, replay
from evaluation.runner import EvaluationSpec, evaluate


@pytest.fixture(scope="module")
def recorded_log(tmp_path_factory):
    directory = tmp_path_factory.mktemp("logs")
    evaluate(EvaluationSpec(mission="bowtie", horizon_s=30.0, log_dir=str(directory)))
    (path,) = directory.iterdir()
    return path


def test_unchanged_parameters_reproduce_every_rudder_command_exactly(recorded_log):
    result = replay(recorded_log)
    summary = result.summary()
    assert summary["ticks"] > 3000   # the wait for a fix plus 30 s of mission at 100 Hz
    assert summary["rudder_identical_fraction"] == 1.0
    assert summary["rudder_diff_max_deg"] == 0.0 and summary["throttle_diff_max"] == 0.0
    assert result.refusals == []
    assert (abs(result.recorded_rudder) > 0.01).any()  # the run did steer: the check is not vacuous


def test_a_changed_look_ahead_changes_the_rudder_commands(recorded_log):
    result = replay(recorded_log, {"L2_TSTAR": 6.0})
    summary = result.summary()
    assert summary["rudder_identical_fraction"] < 0.9
    assert summary["rudder_diff_max_deg"] > 1.0
    assert result.overrides == {"L2_TSTAR": 6.0}


def test_a_refused_parameter_is_reported(recorded_log):
    with pytest.raises(ReplayError, match="L2_TSTAR"):
        replay(recorded_log, {"L2_TSTAR": 1e6})


def test_a_file_without_control_ticks_is_refused(tmp_path):
    garbage = tmp_path / "garbage.tlog"
    garbage.write_bytes(b"\x00" * 64 + b"not a tlog at all")
    with pytest.raises(ReplayError, match="no CONTROLLER_DATA"):
        replay(garbage)


def test_a_log_without_step_records_is_refused_with_the_reason(tmp_path):
    from autopilot.core import AutopilotCore
    from autopilot.shell.datalogger import Datalogger

    with Datalogger(tmp_path, epoch_s=1_700_000_000.0, fsync=False) as logger:
        core = AutopilotCore()
        for k in range(5):
            core.step(k * 0.01, [])
            logger.record_tick(k * 0.01, core.snapshot())  # ticks only, as an older datalogger wrote them
    with pytest.raises(ReplayError, match="no LOG_SETUP and CONTROL_STEP records"):
        replay(logger.path)
