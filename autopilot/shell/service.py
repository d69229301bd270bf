"""The thin asyncio shell: the only part of the autopilot that reads a clock or touches a socket.

Every 10 ms, on a deadline schedule, it drains the CAN bus and the MAVLink links, hands what arrived
to the functional core and the MAVLink services, and sends what they return. Nothing here decides
anything about the boat.
"""
from __future__ import annotations

import asyncio
import logging
import time
from dataclasses import dataclass, field
from typing import Callable, Protocol, Sequence

import can

from autopilot.api import VehicleCore
from autopilot.shell.datalogger import Datalogger
from autopilot.shell.loop_timing import DeadlineSchedule, TimingStats
from autopilot.shell.recording import RestoredMission, ServicesSetup, ShellRecorder, recorded_bus, recorded_link
from seaslug.clock import Clock

log = logging.getLogger("seaslug.autopilot")

CONTROL_PERIOD_S = 0.01
RETENTION_EVERY_S = 60.0
MAX_FRAMES_PER_STEP = 2000  # a flooded bus must not starve the control step


class MavlinkPort(Protocol):
    """What the shell needs of the link layer (`gcs_bridge.link.MavlinkLink`)."""

    def drain(self) -> list:
        """Messages received since the last call, each with `.message` and `.peer`."""

    def send(self, msg: object, peer: object | None = None) -> object:
        """Send to every link (peer None) or to one ground station."""


class MavlinkServicesPort(Protocol):
    """What the shell needs of `autopilot.mavlink.MavlinkServices`: items with `.msg` and `.to`."""

    def handle(self, t: float, msg: object, sender: object) -> Sequence: ...

    def tick(self, t: float) -> Sequence: ...


@dataclass
class BusCounters:
    received: int = 0
    sent: int = 0
    send_errors: int = 0
    receive_errors: int = 0
    truncated_steps: int = 0


@dataclass
class AutopilotShell:
    core: VehicleCore
    services: MavlinkServicesPort
    bus: can.BusABC
    link: MavlinkPort
    period: float = CONTROL_PERIOD_S
    clock: Clock = field(default_factory=Clock)
    timing: TimingStats = field(default_factory=TimingStats)
    counters: BusCounters = field(default_factory=BusCounters)
    after_step: Callable[[float], None] | None = None  # e.g. the datalogger

    def _drain_bus(self) -> list[can.Message]:
        frames: list[can.Message] = []
        while len(frames) < MAX_FRAMES_PER_STEP:
            try:
                frame = self.bus.recv(timeout=0.0)
            except (can.CanError, OSError, ValueError) as exc:
                self.counters.receive_errors += 1
                log.warning("CAN receive failed: %s", exc)
                break
            if frame is None:
                break
            frames.append(frame)
        else:
            self.counters.truncated_steps += 1
        self.counters.received += len(frames)
        return frames

    def _send_frames(self, frames: Sequence[can.Message]) -> None:
        for frame in frames:
            try:
                self.bus.send(frame, timeout=0.0)
                self.counters.sent += 1
            except (can.CanError, OSError) as exc:
                self.counters.send_errors += 1
                log.warning("CAN send of 0x%X failed: %s", frame.arbitration_id, exc)

    def step(self, t: float) -> None:
        """One control period at shell time t (seconds since start)."""
        outgoing: list = []
        for received in self.link.drain():
            outgoing.extend(self.services.handle(t, received.message, received.peer))
        self._send_frames(self.core.step(t, self._drain_bus()))
        outgoing.extend(self.services.tick(t))
        for item in outgoing:
            self.link.send(item.msg, item.to)
        if self.after_step is not None:
            self.after_step(t)

    async def run(self, stop: asyncio.Event) -> TimingStats:
        t0 = self.clock.now()
        schedule = DeadlineSchedule(self.period, start=t0)
        while not stop.is_set():
            await self.clock.sleep_until(schedule.due())  # lets the link tasks run even when behind
            started = self.clock.now()
            self.step(started - t0)
            finished = self.clock.now()
            self.timing.record(self.clock.wall_seconds(finished - started),
                               self.clock.wall_seconds(started - schedule.due()))
            schedule.advance(finished)
        return self.timing


def open_bus_from_config(cfg) -> can.BusABC:
    """The bus named by the configuration's [can] section ([sitl] host/port/channel for socketcand)."""
    from canbus.bus import open_bus

    can_cfg = cfg.section("can")
    interface = can_cfg["interface"]
    if interface == "socketcand":
        sitl = cfg.section("sitl")
        return open_bus("socketcand", sitl["can_hub_channel"], host=sitl["can_hub_host"], port=sitl["can_hub_port"])
    return open_bus(interface, can_cfg["channel"], bitrate=can_cfg["bitrate"])


async def serve(cfg, stop: asyncio.Event, bus: can.BusABC | None = None, clock: Clock | None = None) -> TimingStats:
    """Run the autopilot service described by `cfg` (a `seaslug.config.Config`) until `stop` is set,
    on `clock` (the wall clock unless given)."""
    from autopilot.core import AutopilotCore
    from autopilot.shell.log_retention import apply_retention, retention_from_config
    from autopilot.mavlink import MavlinkServices
    from autopilot.params import ParameterStore
    from autopilot.shell.persistence import MissionFile, MissionKeeper
    from gcs_bridge.link import MavlinkLink

    clock = clock or Clock()
    retention = retention_from_config(cfg.section("log"))
    vehicle, mavlink_cfg = cfg.section("vehicle"), cfg.section("mavlink")
    params = ParameterStore()
    params_path = cfg.path("parameters", "storage")
    if params_path is not None:
        for problem in params.load(params_path):
            log.warning("parameters: %s", problem)
    core = AutopilotCore(params)
    mission_path = cfg.path("parameters", "mission_storage")
    keeper = MissionKeeper(core, MissionFile(mission_path)) if mission_path is not None else None
    for problem in keeper.restore(0.0) if keeper is not None else ():
        log.warning("mission: %s", problem)
    services = MavlinkServices(core, system_id=vehicle["system_id"], component_id=vehicle["component_id"],
                               profile=mavlink_cfg["profile"], telemetry=mavlink_cfg["telemetry"])
    link = MavlinkLink.from_config(cfg)
    bus = bus or open_bus_from_config(cfg)
    datalogger = recorder = None
    log_directory = cfg.path("log", "directory")
    if log_directory is not None:
        datalogger = Datalogger(log_directory, epoch_s=clock.unix(), system_id=vehicle["system_id"],
                                max_file_bytes=int(cfg.section("log")["max_file_mb"] * 1024 * 1024))
        setup = ServicesSetup(vehicle["system_id"], vehicle["component_id"], mavlink_cfg["profile"],
                              mavlink_cfg["telemetry"])
        restored = RestoredMission(*keeper.restored) if keeper is not None else None
        recorder = ShellRecorder(datalogger, core, setup, restored)
        bus, link_port = recorded_bus(bus, recorder), recorded_link(link, recorder)
        log.info("datalogger: %s", datalogger.status().path or datalogger.status().error)
    else:
        link_port = link
    next_retention_t = 0.0

    def keep_logs_within_retention() -> None:
        deleted, problems = apply_retention(log_directory, retention, time.time(), keep=datalogger.status().path)
        for path in deleted:
            log.info("datalogger: deleted %s (beyond [log] keep_mb / keep_days)", path.name)
        for problem in problems:
            log.warning("datalogger: %s", problem)

    def after_step(t: float) -> None:
        if params_path is not None and services.take_save_request():
            result = params.save(params_path)
            if not result.accepted:
                log.error("parameters not saved: %s", result.reason)
        if keeper is not None and (problem := keeper.after_step(t)):
            log.error("mission not saved: %s", problem)
        if recorder is not None:
            recorder.after_step(t)
        nonlocal next_retention_t
        if datalogger is not None and t >= next_retention_t:
            keep_logs_within_retention()
            next_retention_t = t + RETENTION_EVERY_S

    shell = AutopilotShell(core, services, bus, link_port, clock=clock, after_step=after_step)
    try:
        await link.open()
        log.info("autopilot running: CAN %s, MAVLink %s", cfg.section("can")["interface"],
                 ", ".join(mavlink_cfg["endpoints"]))
        return await shell.run(stop)
    finally:
        await link.close()
        bus.shutdown()
        if datalogger is not None:
            datalogger.close()
        summary = shell.timing.summary()
        log.info("control loop: %d steps, compute p99 %.3f ms, lateness p99 %.3f ms",
                 summary["steps"], summary["compute_p99_ms"], summary["lateness_p99_ms"])
