"""The datalogger in the real-time autopilot shell, without changing the shell.

    recorder = ShellRecorder(Datalogger(directory, epoch_s=time.time()), core)
    shell = AutopilotShell(core, services, recorded_bus(bus, recorder), recorded_link(link, recorder),
                           after_step=recorder.after_step)

The bus and link wrappers record every CAN frame the core receives and all MAVLink traffic both ways;
`after_step` writes the tick's CONTROLLER_DATA and, once a second, the parameters that changed. Frames
and messages are stamped with the time of the last finished tick (the shell hands its time only to
`after_step`); replay groups them by their order before each CONTROLLER_DATA, which is exact.
"""
from __future__ import annotations

from typing import Sequence

import can

from autopilot.api import VehicleCore
from autopilot.datalogger import Datalogger

PARAMS_EVERY_S = 1.0


class ShellRecorder:
    def __init__(self, logger: Datalogger, core: VehicleCore) -> None:
        self.logger = logger
        self.core = core
        self.t = 0.0
        self._next_params_t = 0.0

    def frames_received(self, frames: Sequence[can.Message]) -> None:
        self.logger.record_can(self.t, frames)

    def mavlink(self, traffic, direction: str) -> None:
        self.logger.record_mavlink(self.t, traffic, direction)

    def after_step(self, t: float) -> None:
        self.t = t
        self.logger.record_tick(t, self.core.snapshot())
        if t >= self._next_params_t:
            params = self.core.params
            self.logger.record_params(t, {spec.name: params.get(spec.name) for spec in params.specs()})
            self._next_params_t = t + PARAMS_EVERY_S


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
            self._recorder.mavlink(item.message, "in")
        return received

    def send(self, msg, peer=None):
        sent = self._link.send(msg, peer)
        self._recorder.mavlink(msg, "out")
        return sent


def recorded_bus(bus: can.BusABC, recorder: ShellRecorder) -> _RecordedBus:
    return _RecordedBus(bus, recorder)


def recorded_link(link, recorder: ShellRecorder) -> _RecordedLink:
    return _RecordedLink(link, recorder)
