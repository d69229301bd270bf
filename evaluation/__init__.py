"""Thesis results in simulation: lockstep evaluation, the datalogger, replay, sweeps, benchmarks.

    seaslug evaluate --mission trapezoid --json out.json --plots plots/   # or bowtie, algal_bloom, front_detection
    seaslug evaluate --mission survey.plan --sea-state beaufort2 --current 0.2 0 --seed 3 --param L2_TSTAR=10
    seaslug replay LOG.tlog --param YAW_RATE_K=0.6                        # open loop, rudder difference + plot
    seaslug sweep --grid sea_state=calm,beaufort2 --grid L2_TSTAR=8,12,16 --out sweep.parquet
    seaslug bench

Modules, one job each:
- `runner`: one mission in lockstep SITL (`autopilot.shell.lockstep` harness: plant + core over CAN frames)
  -> `track.TrackRecord`; `crosstrack`: the thesis' crosstrack statistics; `plots`: Figs 5.1-5.3.
- `datalogger`: the crash-safe tlog (CONTROLLER_DATA per tick, CAN frames, MAVLink, parameters);
  `autopilot.shell.recording`: how the real-time shell feeds it; `core_driver`: ground-station calls, journalled.
- `replay`: a tlog back through a fresh core and MAVLink services; `sweep`: conditions x parameters on Dask; `bench`.

Test-suite budget: the calm trapezoid and bowtie run in full (tests/evaluation/test_thesis_missions.py,
about 15 s each); Algal Bloom and Front Detection are smoke-tested over a 40 s horizon
(tests/evaluation/test_cli.py). Their full runs (about 1.5 h of mission each) are
`seaslug evaluate --mission algal_bloom` / `--mission front_detection`, a minute or two each.
"""
