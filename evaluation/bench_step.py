"""Benchmark: compute time of one `AutopilotCore.step` in lockstep with the plant, during a mission.

    .venv/bin/python -m evaluation.bench_step [--seconds 300]

Prints median, p99 and mean of core.step alone (and the share spent in the CAN decoder) as CPU time
(process_time, so other load on a shared machine does not inflate it), and the lockstep speed-up over
real time as wall time (plant + core; the timing wrappers add a little). It is a script, so it may read the clock; nothing in the core does.
"""
from __future__ import annotations

import argparse
import math
import statistics
import time

from autopilot.core import AutopilotCore
from autopilot.estimation.local_frame import LocalFrame
from autopilot.shell.lockstep import Lockstep
from sim.config import PlantConfig
from sim.plant import Plant


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=300.0, help="simulated seconds of mission to time")
    args = parser.parse_args(argv)
    config = PlantConfig(rudder_calibrated=True, start_heading_rad=math.pi / 2)
    plant, core = Plant(config, seed=1), AutopilotCore()
    lockstep = Lockstep(plant, core)
    lockstep.run_until(15.0)  # GPS start-up
    frame = LocalFrame(config.start_lat_deg, config.start_lon_deg)
    corners = [(-100.0, 150.0), (300.0, 150.0), (300.0, 350.0), (-100.0, 350.0)]
    lockstep.upload_waypoints([frame.to_global(n, e) for n, e in corners])
    core.params.set("MIS_END_ACTION", 1, core.snapshot().mode)
    result = lockstep.start_mission(1)
    if not result.accepted:
        print(f"mission refused: {result.reason}")
        return 1
    durations, decode_time, frames_seen = [], [0.0], [0]
    core_step, decode = core.step, core.decoder.decode

    def timed_decode(msg):
        start = time.process_time()
        out = decode(msg)
        decode_time[0] += time.process_time() - start
        frames_seen[0] += 1
        return out

    core.decoder.decode = timed_decode  # type: ignore[method-assign]

    def timed_step(t, frames):
        start = time.process_time()
        out = core_step(t, frames)
        durations.append(time.process_time() - start)
        return out

    core.step = timed_step  # type: ignore[method-assign]
    wall = time.perf_counter()
    lockstep.run_for(args.seconds)
    wall = time.perf_counter() - wall
    durations.sort()
    us = [d * 1e6 for d in durations]
    print(f"core.step CPU time over {len(us)} steps: median {statistics.median(us):.1f} us, "
          f"p99 {us[int(0.99 * (len(us) - 1))]:.1f} us, mean {statistics.fmean(us):.1f} us, max {us[-1]:.0f} us")
    print(f"  of which canbus BusDecoder.decode: {decode_time[0] / len(us) * 1e6:.1f} us per step "
          f"({frames_seen[0] / len(us):.2f} frames per step)")
    print(f"lockstep plant+core: {args.seconds / wall:.0f}x real time ({wall:.2f} s wall for {args.seconds:g} s)")
    print(f"final mode {core.snapshot().mode.value}, mission item {core.snapshot().mission_current}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
