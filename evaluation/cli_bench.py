"""`seaslug bench`: print control-loop and link performance figures, all measured in this one run."""
from __future__ import annotations

import argparse

from evaluation.arguments import positive_seconds


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--lockstep-seconds", type=positive_seconds, default=300.0,
                        help="simulated mission seconds for the step-time and speed-up figures (default %(default)s)")
    parser.add_argument("--realtime-seconds", type=positive_seconds, default=5.0,
                        help="wall seconds of the real-time shell at 100 Hz (default %(default)s)")
    parser.add_argument("--stream-seconds", type=positive_seconds, default=60.0,
                        help="simulated seconds per telemetry stream set (default %(default)s)")


def run(args: argparse.Namespace) -> int:
    from evaluation.bench import lockstep_figures, realtime_figures, stream_figures

    lockstep = lockstep_figures(seconds=args.lockstep_seconds)
    print(f"control step (core.step in Auto, trapezoid): median {lockstep['control_step_median_ms']:.3f} ms, "
          f"p99 {lockstep['control_step_p99_ms']:.3f} ms")
    print(f"per 10 ms tick in Auto: plant step {lockstep['plant_step_mean_us']:.1f} us, core step "
          f"{lockstep['core_step_mean_us']:.1f} us (means); lockstep speed-up over process CPU time "
          f"{lockstep['lockstep_cpu_speedup']:.0f}x")
    print(f"lockstep speed-up (plant + core + CAN codecs, {lockstep['lockstep_mission_s']:.0f} s of mission): "
          f"{lockstep['lockstep_speedup']:.0f}x real time")
    rt = realtime_figures(args.realtime_seconds)
    print(f"real-time shell at 100 Hz for {args.realtime_seconds:g} s ({rt['realtime_steps']:.0f} steps, plant in "
          f"process, datalogger on): lateness median {rt['lateness_median_ms']:.3f} ms, "
          f"p99 {rt['lateness_p99_ms']:.3f} ms; step compute p99 {rt['realtime_compute_p99_ms']:.3f} ms")
    print(f"CPU share: autopilot steps {100 * rt['autopilot_cpu_share']:.1f} % of one core, whole process "
          f"(plant included) {100 * rt['process_cpu_share']:.1f} %; datalogger "
          f"{rt['datalogger_bytes_per_s']:.0f} B/s{' ERROR ' + rt['datalogger_error'] if rt['datalogger_error'] else ''}")
    for key, value in stream_figures(args.stream_seconds).items():
        print(f"MAVLink {key.removeprefix('mavlink_').removesuffix('_bytes_per_s')} stream set: {value:.1f} B/s")
    return 0
