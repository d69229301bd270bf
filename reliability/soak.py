"""Soak: a long simulated mission in lockstep SITL, with faults sprinkled in and recovered.

The boat loops a lawnmower (MIS_END_ACTION = 1) with the MAVLink services and a scripted ground
station attached. Every `--fault-every` simulated seconds one fault from `FAULT_ROTATION` is
injected for `FAULT_HOLD_S`, cleared, and recovered the operator's way over MAVLink: Manual if the
boat is in Fault, MISSION_SET_CURRENT back to the waypoint it was heading for, then Auto. Figures:

    python -m reliability.soak --hours 24            # the full soak (about 10-15 min of wall time)
    python -m reliability.soak --hours 0.5 --tracemalloc

prints hours simulated, wall time, RSS and (with --tracemalloc) traced Python memory at start and end
(after a warm-up hour, or a tenth of the run if shorter), faults injected and recovered, laps, the
autopilot's compute time per 10 ms step (p99, max, steps over the period: the real-time deadline),
and failures. Exit status 1 if anything failed. Nothing is written to disk: the soak's logs are the
STATUSTEXT reports, kept in a bounded ring (the tlog datalogger is not attached here).
"""
from __future__ import annotations

import argparse
import gc
import resource
import sys
import time
import tracemalloc
from dataclasses import dataclass, field

from autopilot.api import Mode
from reliability.campaign import CAMPAIGN_LEG_M, CAMPAIGN_LEGS, MAV, RECOVERY_CHECK_S, CampaignRun
from reliability.sitl import booted_lockstep, lawnmower
from sim.faults import Fault

CONTROL_PERIOD_S = 0.01
FAULT_HOLD_S = 6.0
RECOVERY_TIMEOUT_S = 30.0
STUCK_AFTER_S = 600.0   # in Auto without reaching a waypoint this long: the mission is not progressing
KEEP_TEXTS = 1000
# Faults the operator recovers from by Manual then Auto (a jammed rudder would also need a recalibration).
FAULT_ROTATION = (Fault.IMU_OUTAGE, Fault.DST800_OUTAGE, Fault.RUDDER_NODE_OUTAGE, Fault.ACS300_OUTAGE,
                  Fault.GPS_JUMP, Fault.CAN_GARBAGE, Fault.PROP_STALL, Fault.WSO100_OUTAGE, Fault.GPS_JUMP_ZERO)
ROVER_HOME_OFFSET = 1   # MAVLink mission item 0 is home in the rover profile


@dataclass
class SoakReport:
    hours: float = 0.0
    wall_s: float = 0.0
    steps: int = 0
    rss_start_kb: int = 0
    rss_end_kb: int = 0
    traced_start_kb: float | None = None
    traced_end_kb: float | None = None
    gc_objects_start: int = 0
    gc_objects_end: int = 0
    faults_injected: int = 0
    recoveries: int = 0
    laps: int = 0
    statustexts: int = 0
    compute_p99_ms: float = 0.0
    compute_max_ms: float = 0.0
    overruns: int = 0          # steps whose autopilot compute exceeded the 10 ms control period
    failures: list[str] = field(default_factory=list)

    def lines(self) -> list[str]:
        traced = ("not traced (use --tracemalloc)" if self.traced_start_kb is None else
                  f"{self.traced_start_kb:.0f} KiB -> {self.traced_end_kb:.0f} KiB")
        return [
            f"simulated          {self.hours:.2f} h ({self.steps} steps of 10 ms)",
            f"wall time          {self.wall_s:.1f} s ({self.hours * 3600 / max(self.wall_s, 1e-9):.0f}x real time)",
            f"RSS                {self.rss_start_kb} KiB -> {self.rss_end_kb} KiB",
            f"traced Python heap {traced}",
            f"gc objects         {self.gc_objects_start} -> {self.gc_objects_end}",
            f"faults injected    {self.faults_injected}, recovered to Auto {self.recoveries}",
            f"mission laps       {self.laps}",
            f"STATUSTEXT sent    {self.statustexts} (last {KEEP_TEXTS} kept)",
            f"autopilot compute  p99 {self.compute_p99_ms:.3f} ms, max {self.compute_max_ms:.3f} ms, "
            f"{self.overruns} steps over the 10 ms period",
            f"failures           {len(self.failures)}",
        ] + [f"  - {failure}" for failure in self.failures]


def _rss_kb() -> int:
    with open("/proc/self/statm") as statm:
        return int(statm.read().split()[1]) * resource.getpagesize() // 1024


class _ComputeStats:
    """Exact max and overrun count; p99 from a 0.01 ms histogram (bounded memory over 8.6 M steps)."""

    BIN_MS = 0.01

    def __init__(self) -> None:
        self.bins: dict[int, int] = {}
        self.count = self.overruns = 0
        self.max_ms = 0.0

    def add(self, seconds: float) -> None:
        ms = seconds * 1000.0
        self.bins[int(ms / self.BIN_MS)] = self.bins.get(int(ms / self.BIN_MS), 0) + 1
        self.count += 1
        self.max_ms = max(self.max_ms, ms)
        self.overruns += seconds > CONTROL_PERIOD_S

    def p99_ms(self) -> float:
        wanted, seen = 0.99 * self.count, 0
        for index in sorted(self.bins):
            seen += self.bins[index]
            if seen >= wanted:
                return (index + 1) * self.BIN_MS
        return 0.0


def _recover(run: CampaignRun, resume_seq: int, report: SoakReport, fault: Fault) -> None:
    if run.core.snapshot().mode is Mode.FAULT:
        run.request_mode(Mode.MANUAL)
    if run.core.snapshot().mode is not Mode.AUTO:
        run.send(MAV.MAVLink_mission_set_current_message(1, 1, max(resume_seq, 0) + ROVER_HOME_OFFSET))
        run.request_mode(Mode.AUTO)
    run.run_for(RECOVERY_TIMEOUT_S, until=lambda: run.core.snapshot().mode is Mode.AUTO)
    run.run_for(RECOVERY_CHECK_S)
    if run.core.snapshot().mode is Mode.AUTO:
        report.recoveries += 1
    else:
        report.failures.append(f"t={run.t:.0f} s: not in Auto {RECOVERY_CHECK_S:g} s after recovering from "
                               f"{fault.value} "
                               f"(mode {run.core.snapshot().mode.value}, triggers {sorted(run.core.active_triggers)})")


def soak(hours: float, fault_every_s: float = 900.0, seed: int = 1, trace: bool = False,
         progress: bool = False) -> SoakReport:
    report = SoakReport()
    lockstep = booted_lockstep(seed, {"MIS_END_ACTION": 1})
    if lockstep.upload_waypoints(lawnmower(CAMPAIGN_LEGS, CAMPAIGN_LEG_M)).result.name != "ACCEPTED" \
            or not lockstep.start_mission().accepted:
        raise RuntimeError("the soak mission was refused")
    run = CampaignRun(lockstep, seed=seed, keep_texts=KEEP_TEXTS, clock=time.perf_counter)
    stats = _ComputeStats()
    end_tick = run.tick + round(hours * 3600.0 / run.dt)
    warm_up_tick = run.tick + round(min(3600.0, hours * 360.0) / run.dt)
    next_fault_tick = run.tick + round(fault_every_s / run.dt)
    fault_index = 0
    texts_seen = run.statustext_count
    last_progress_t, stuck = run.t, False
    wall_start = time.perf_counter()
    if trace:
        tracemalloc.start()
    run.after_step = lambda: stats.add(run.compute_s)
    while run.tick < end_tick:
        run.step()
        if run.tick == warm_up_tick:
            gc.collect()
            report.rss_start_kb, report.gc_objects_start = _rss_kb(), len(gc.get_objects())
            if trace:
                report.traced_start_kb = tracemalloc.get_traced_memory()[0] / 1024
        if run.tick >= next_fault_tick:
            fault = FAULT_ROTATION[fault_index % len(FAULT_ROTATION)]
            fault_index += 1
            resume = run.core.snapshot().mission_current
            run.plant.inject(fault)
            report.faults_injected += 1
            run.run_for(FAULT_HOLD_S)
            run.plant.clear(fault)
            run.run_for(3.0)
            _recover(run, resume, report, fault)
            next_fault_tick = run.tick + round(fault_every_s / run.dt)
            if progress:
                snap = run.core.snapshot()
                print(f"  {run.t / 3600:6.2f} h  {fault.value:20s} mode {snap.mode.value:6s} "
                      f"wp {snap.mission_current} laps {report.laps}  RSS {_rss_kb()} KiB", flush=True)
        if run.statustext_count != texts_seen:
            new = min(run.statustext_count - texts_seen, len(run.statustexts))
            fresh = [text for _, text in list(run.statustexts)[-new:]]
            report.laps += sum("starting over" in text for text in fresh)
            if any(text.startswith("Reached waypoint") for text in fresh):
                last_progress_t, stuck = run.t, False
            texts_seen = run.statustext_count
        if not stuck and run.t - last_progress_t > STUCK_AFTER_S:
            stuck = True
            snap = run.core.snapshot()
            report.failures.append(f"t={run.t:.0f} s: no waypoint reached for {STUCK_AFTER_S:g} s (mode "
                                   f"{snap.mode.value}, heading to {snap.mission_current}, distance "
                                   f"{snap.distance_to_waypoint_m:.0f} m, triggers {sorted(run.core.active_triggers)})")
    gc.collect()
    report.wall_s = time.perf_counter() - wall_start
    report.steps = stats.count
    report.hours = stats.count * run.dt / 3600.0
    report.rss_end_kb, report.gc_objects_end = _rss_kb(), len(gc.get_objects())
    if trace:
        report.traced_end_kb = tracemalloc.get_traced_memory()[0] / 1024
        tracemalloc.stop()
    report.statustexts = run.statustext_count
    report.compute_p99_ms, report.compute_max_ms, report.overruns = stats.p99_ms(), stats.max_ms, stats.overruns
    if run.core.snapshot().mode is not Mode.AUTO:
        recent = "; ".join(text for _, text in list(run.statustexts)[-6:])
        report.failures.append(f"ended in {run.core.snapshot().mode.value}, not Auto (last reports: {recent})")
    return report


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m reliability.soak", description=__doc__.split("\n")[0])
    parser.add_argument("--hours", type=float, default=24.0, help="simulated hours (default 24)")
    parser.add_argument("--fault-every", type=float, default=900.0, help="simulated s between faults")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--tracemalloc", action="store_true", help="trace Python allocations (slower)")
    parser.add_argument("--quiet", action="store_true", help="no line per fault")
    args = parser.parse_args(argv)
    report = soak(args.hours, args.fault_every, args.seed, args.tracemalloc, progress=not args.quiet)
    print("\n".join(report.lines()))
    return 1 if report.failures else 0


if __name__ == "__main__":
    sys.exit(main())
