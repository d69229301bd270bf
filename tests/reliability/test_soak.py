"""A short soak (9 simulated minutes) in the normal suite: the looping lawnmower keeps going through
two injected faults, each recovered over MAVLink, and the Python object count stays flat. The 24 h
figures come from `python -m reliability.soak` (see the module docstring)."""
from reliability.soak import soak


def test_short_soak_loops_the_mission_through_recovered_faults():
    report = soak(hours=0.15, fault_every_s=200.0)
    assert report.failures == []
    assert report.steps >= round(0.15 * 3600 / 0.01)
    assert (report.faults_injected, report.recoveries) == (2, 2)
    assert report.laps >= 1
    # no per-step accumulation anywhere (events drained, texts in a bounded ring, no growing caches)
    assert report.gc_objects_end - report.gc_objects_start < 500
    assert report.rss_end_kb > 0 and report.statustexts > 0
