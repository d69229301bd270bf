"""Lockstep speed of the plant, frame encoding included: `python -m sim.bench_plant [--seconds S]`.

Prints steps per second and the speed-up over real time (100 steps = 1 simulated second) for a boat
under way with the full node set, calm and in a Beaufort 4 sea, and Beaufort 4 without the Tokimec's
0x108-0x10A. Times are CPU time of this process (the machine is shared).
"""
from __future__ import annotations

import argparse
import time

from canbus.custom import encode_custom
from canbus.n2k import encode_pgn
from canbus.nodes import ACS300_PARAM_CURRENT_COMMAND, Acs300Command
from sim.config import PlantConfig
from sim.plant import Plant


def bench(sea_state: str, seconds: float, tokimec_gps_frames: bool = True) -> tuple[float, int]:
    plant = Plant(PlantConfig(sea_state=sea_state, rudder_calibrated=True, solar=True,
                              tokimec_gps_frames=tokimec_gps_frames))
    commands = [encode_custom("ACS300_VEL_CMD", torque_feed_forward=0, velocity_command=0, command=int(Acs300Command.RUN)),
                encode_custom("ACS300_WR_PARAM", address=ACS300_PARAM_CURRENT_COMMAND, value=1000)]
    steps = round(seconds * 100)
    frames = 0
    start = time.process_time()      # CPU time: the machine is shared
    for k in range(steps):
        if k % 10 == 0:      # a rudder order every 0.1 s, as a busy autopilot sends them
            commands += encode_pgn(127245, {"instance": None, "directionOrder": 0,
                                            "angleOrder": 0.1 if k % 20 else -0.1, "position": None}, source=1)
        frames += len(plant.step(k / 100, commands))
        commands = []
    return time.process_time() - start, frames


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--seconds", type=float, default=300.0, help="simulated seconds per run (default 300)")
    args = parser.parse_args()
    for label, sea_state, tokimec_gps in (("calm", "calm", True), ("beaufort4", "beaufort4", True),
                                          ("beaufort4, no 0x108-0x10A", "beaufort4", False)):
        elapsed, frames = bench(sea_state, args.seconds, tokimec_gps)
        steps = round(args.seconds * 100)
        print(f"{label:26s} {steps / elapsed:7.0f} steps/s  {args.seconds / elapsed:5.0f}x real time  "
              f"{elapsed / steps * 1e6:5.1f} us/step  {frames / args.seconds:4.0f} frames per simulated s")


if __name__ == "__main__":
    main()
