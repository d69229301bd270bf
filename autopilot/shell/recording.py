"""The datalogger in the real-time autopilot shell, without changing the shell.

    recorder = ShellRecorder(Datalogger(directory, epoch_s=time.time()), core, ServicesSetup(1, 1, "rover", "radio"))
    shell = AutopilotShell(core, services, recorded_bus(bus, recorder), recorded_link(link, recorder),
                           after_step=recorder.after_step)

At the start the recorder writes how the services were set up, the whole parameter table and the
mission the autopilot restored from storage. The bus and link wrappers collect what the shell hands
the core and the services during a step (CAN frames received, MAVLink messages received) and what
it sends; `after_step(t)` writes them in the order the step used them, around the step's
CONTROL_STEP, all stamped with the step's own time, then the tick's CONTROLLER_DATA and, once a
second, the parameters that changed. `evaluation.replay` repeats the run from exactly that.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import can

from autopilot.api import MissionItem, VehicleCore
from autopilot.shell.datalogger import Datalogger

PARAMS_EVERY_S = 1.0


@dataclass(frozen=True)
class ServicesSetup:
    """How `autopilot.mavlink.MavlinkServices` was built: what a replay must build the same way."""

    system_id: int = 1
    component_id: int = 1
    profile: str = "rover"
    telemetry: str = "radio"


@dataclass(frozen=True)
class RestoredMission:
    """What `autopilot.shell.persistence.MissionKeeper` put into the core before the first step."""

    items: tuple[MissionItem, ...]
    current: int


class ShellRecorder:
    def __init__(self, logger: Datalogger, core: VehicleCore, setup: ServicesSetup = ServicesSetup(),
                 restored: RestoredMission | None = None) -> None:
        self.logger = logger
        self.core = core
        self._received: list = []
        self._frames: list[can.Message] = []
        self._sent: list = []
        logger.record_setup(setup.system_id, setup.component_id, setup.profile, setup.telemetry)
        self._record_params(0.0)
        if restored is not None:
            logger.record_restored_mission(0.0, restored.items, restored.current)
        self._next_params_t = PARAMS_EVERY_S

    def frames_received(self, frames: Sequence[can.Message]) -> None:
        self._frames.extend(frames)

    def mavlink_received(self, message) -> None:
        self._received.append(message)

    def mavlink_sent(self, message) -> None:
        self._sent.append(message)

    def after_step(self, t: float) -> None:
        for message in self._received:
            self.logger.record_mavlink(t, message, "in")
        self.logger.record_can(t, self._frames)
        self.logger.record_step(t)
        for message in self._sent:
            self.logger.record_mavlink(t, message, "out")
        self._received, self._frames, self._sent = [], [], []
        self.logger.record_tick(t, self.core.snapshot())
        if t >= self._next_params_t:
            self._record_params(t)
            self._next_params_t = t + PARAMS_EVERY_S

    def _record_params(self, t: float) -> None:
        params = self.core.params
        self.logger.record_params(t, {spec.name: params.get(spec.name) for spec in params.specs()})


class _RecordedBus:
    """The shell's view of the bus: `recv`/`send`/`shutdown` pass through; received frames are recorded."""

    def __init__(self, bus: can.BusABC, recorder: ShellRecorder) -> None:
        self._bus = bus
        self._recorder = recorder

    def recv(self, timeout: float | None = None) -> can.Message | None:
        frame = self._bus.recv(timeout=timeout)
        if frame is not None:
            self._recorder.frames_received((frame,))
        return frame

    def send(self, msg: can.Message, timeout: float | None = None) -> None:
        self._bus.send(msg, timeout=timeout)

    def shutdown(self) -> None:
        self._bus.shutdown()


class _RecordedLink:
    """The shell's view of the MAVLink link: received and sent messages are recorded."""

    def __init__(self, link, recorder: ShellRecorder) -> None:
        self._link = link
        self._recorder = recorder

    def drain(self) -> list:
        received = self._link.drain()
        for item in received:
            self._recorder.mavlink_received(item.message)
        return received

    def send(self, msg, peer=None):
        sent = self._link.send(msg, peer)
        self._recorder.mavlink_sent(msg)
        return sent


def recorded_bus(bus: can.BusABC, recorder: ShellRecorder) -> _RecordedBus:
    return _RecordedBus(bus, recorder)


def recorded_link(link, recorder: ShellRecorder) -> _RecordedLink:
    return _RecordedLink(link, recorder)
