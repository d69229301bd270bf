"""Performance figures of the control loop and links, each measured here and now (printed, never asserted).

- `lockstep_figures`: the core's step compute time per tick (median, p99) while it flies a mission
  against the plant, the mean wall time per tick of the plant's and the core's steps, the lockstep
  speed-up over process CPU time (steadier than wall time on a shared machine), and the full-stack
  lockstep speed-up of `evaluate` (plant + core + CAN codecs per simulated s of wall time).
- `realtime_figures`: the lead's `AutopilotShell` at 100 Hz for a few seconds against the plant on
  an in-process python-can `virtual` bus, with a loopback MAVLink link and the datalogger wired in:
  loop lateness (median, p99), skipped ticks, and the CPU share of the autopilot's steps and of the
  whole process (plant included). The plant steps half a period after the shell's deadlines, as the
  plant process of SITL does not hold the autopilot's event loop at them.
- `stream_figures`: downlink bytes per second of each telemetry stream set, by the MAVLink services
  engineer's `evaluation.bench_streams.measure`.
"""
from __future__ import annotations

import asyncio
import socket
import tempfile
import time
import uuid

from autopilot.shell.loop_timing import DeadlineSchedule, TimingStats
from autopilot.shell.lockstep import Lockstep
from evaluation.runner import (FIX_TIMEOUT_S, GCS_HEARTBEAT_TICKS, PERIOD_S, EvaluationError, EvaluationSpec,
                               make_core, make_plant, evaluate, mission_items, resolve_mission)
from seaslug.clock import Clock


class _TimedPlant:
    """The plant with the total wall time of its steps summed; everything else passes through."""

    def __init__(self, plant) -> None:
        self._plant = plant
        self.seconds = 0.0

    def step(self, t: float, frames):
        started = time.perf_counter()
        sensor_frames = self._plant.step(t, frames)
        self.seconds += time.perf_counter() - started
        return sensor_frames

    def __getattr__(self, name: str):
        return getattr(self._plant, name)


class _TimedCore:
    """The core with the compute time of each `step` recorded; everything else passes through."""

    def __init__(self, core, stats: TimingStats) -> None:
        self._core = core
        self.stats = stats

    def step(self, t: float, frames):
        started = time.perf_counter()
        actuators = self._core.step(t, frames)
        self.stats.record(time.perf_counter() - started, 0.0)
        return actuators

    def __getattr__(self, name: str):
        return getattr(self._core, name)


def lockstep_figures(mission: str = "trapezoid", seconds: float = 300.0) -> dict[str, float]:
    """Core step compute time in Auto, where a tick's time goes, and the speed-up of a full `evaluate`
    over `seconds` of mission."""
    _name, waypoints, start = resolve_mission(mission)
    core = make_core()
    timed = _TimedCore(core, TimingStats())
    plant = _TimedPlant(make_plant(EvaluationSpec(mission=mission), start))
    lock = Lockstep(plant, timed, PERIOD_S)
    lock.upload(mission_items(waypoints))
    # As the runner's operator: with a fix, arm and start, retried each second while refused (the core
    # may still be short of a subsystem, e.g. the 1 Hz DST800). Unchecked, the figures were Manual's.
    while not (core.snapshot().position_fix and core.set_actuators_enabled(lock.t, True).accepted
               and lock.start_mission(0).accepted):
        if lock.t > FIX_TIMEOUT_S:
            raise EvaluationError(f"bench mission {mission} not started after {FIX_TIMEOUT_S:.0f} s of simulated time")
        lock.run_for(1.0)
    timed.stats = TimingStats(capacity=round(seconds / PERIOD_S))  # only the steps in Auto count
    plant.seconds = 0.0
    cpu_start = time.process_time()
    lock.run_for(seconds)
    cpu = time.process_time() - cpu_start
    ticks, core_s = timed.stats.steps, timed.stats.compute_s
    summary = timed.stats.summary()
    record = evaluate(EvaluationSpec(mission=mission, horizon_s=seconds))
    return {"control_step_median_ms": summary["compute_median_ms"], "control_step_p99_ms": summary["compute_p99_ms"],
            "plant_step_mean_us": plant.seconds / ticks * 1e6, "core_step_mean_us": sum(core_s) / len(core_s) * 1e6,
            "lockstep_cpu_speedup": seconds / cpu,
            "lockstep_speedup": record.summary()["speedup"], "lockstep_mission_s": record.duration_s}


def _free_loopback_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


async def _realtime(seconds: float, log_dir: str) -> dict[str, float]:
    import can

    from autopilot.mavlink import MavlinkServices
    from autopilot.shell.service import AutopilotShell
    from autopilot.shell.datalogger import Datalogger
    from autopilot.shell.recording import ShellRecorder, recorded_bus, recorded_link
    from gcs_bridge.link import MavlinkLink

    name, waypoints, start = resolve_mission("trapezoid")
    plant, core = make_plant(EvaluationSpec(), start), make_core()
    channel = f"bench-{uuid.uuid4().hex}"  # a private in-process virtual bus
    plant_bus = can.Bus(interface="virtual", channel=channel, receive_own_messages=False)
    shell_bus = can.Bus(interface="virtual", channel=channel, receive_own_messages=False)
    link = MavlinkLink([f"udpin:127.0.0.1:{_free_loopback_port()}"])
    logger = Datalogger(log_dir, epoch_s=time.time(), fsync=True, prefix="bench")
    recorder = ShellRecorder(logger, core)
    services = MavlinkServices(core)
    clock = Clock()
    shell = AutopilotShell(core, services, recorded_bus(shell_bus, recorder), recorded_link(link, recorder),
                           clock=clock, after_step=recorder.after_step)
    stop = asyncio.Event()

    async def plant_loop() -> None:
        schedule = DeadlineSchedule(PERIOD_S, start=clock.now() + PERIOD_S / 2)
        tick = 0
        while not stop.is_set():
            await clock.sleep_until(schedule.due())
            received = []
            while (frame := plant_bus.recv(timeout=0.0)) is not None:
                received.append(frame)
            for frame in plant.step(tick * PERIOD_S, received):
                plant_bus.send(frame)
            if tick % GCS_HEARTBEAT_TICKS == 0:
                core.note_gcs_heartbeat(clock.now() - shell_started)
            tick += 1
            schedule.advance(clock.now())

    await link.open()
    shell_started = clock.now()
    cpu_start, wall_start = time.process_time(), time.monotonic()
    try:
        plant_task = asyncio.create_task(plant_loop())
        shell_task = asyncio.create_task(shell.run(stop))
        await asyncio.sleep(seconds)
        stop.set()
        timing = await shell_task
        await plant_task
    finally:
        cpu, wall = time.process_time() - cpu_start, time.monotonic() - wall_start
        await link.close()
        logger.close()
        plant_bus.shutdown()
        shell_bus.shutdown()
    summary = timing.summary()
    return {"realtime_steps": summary["steps"], "lateness_median_ms": summary["lateness_median_ms"],
            "lateness_p99_ms": summary["lateness_p99_ms"], "realtime_compute_p99_ms": summary["compute_p99_ms"],
            "autopilot_cpu_share": sum(timing.compute_s) / wall, "process_cpu_share": cpu / wall,
            "datalogger_bytes_per_s": logger.status().bytes_written / wall,
            "datalogger_error": logger.status().error or ""}


def realtime_figures(seconds: float = 5.0) -> dict[str, float]:
    with tempfile.TemporaryDirectory(prefix="seaslug-bench-") as log_dir:
        return asyncio.run(_realtime(seconds, log_dir))


def stream_figures(seconds: float = 60.0) -> dict[str, float]:
    from evaluation.bench_streams import measure
    from autopilot.mavlink.telemetry import STREAM_SETS

    return {f"mavlink_{stream_set}_bytes_per_s": sum(measure(stream_set, seconds)[0].values()) / seconds
            for stream_set in STREAM_SETS}
