"""The plant against the wall clock on a python-can bus, with a loopback control channel.

Tick k is due at start + k * 0.01 s on the process's clock (the wall clock, or the sped-up timeline
`seaslug sitl --speedup` shares with the autopilot), so lateness never turns into drift; a late
loop hands the plant the tick the clock has reached and the plant integrates the missed steps (the
simulated boat never runs slow). Frames heard on the bus since the previous tick go in; the frames the
nodes sent go out. The control channel serves `sim.control` commands, one JSON object per line, on
127.0.0.1 only.
"""
from __future__ import annotations

import asyncio
import json
import logging

import can

from seaslug.clock import Clock

from sim.control import apply_command
from sim.plant import Plant, TICKS_PER_SECOND

log = logging.getLogger(__name__)

CONTROL_HOST = "127.0.0.1"
MAX_CONTROL_LINE = 4096


class PlantProcess:
    def __init__(self, plant: Plant, bus: can.BusABC, control_port: int | None = None,
                 clock: Clock | None = None) -> None:
        self.plant = plant
        self.clock = clock or Clock()
        self.bus = bus
        self.control_port = control_port
        self.bound_control_port: int | None = None
        self.ticks = 0
        self.frames_in = 0
        self.frames_out = 0
        self.send_errors = 0

    async def _serve_control(self, reader: asyncio.StreamReader, writer: asyncio.StreamWriter) -> None:
        try:
            while line := await reader.readline():
                if len(line) > MAX_CONTROL_LINE:
                    reply = {"ok": False, "error": f"command longer than {MAX_CONTROL_LINE} bytes"}
                else:
                    try:
                        reply = apply_command(self.plant, json.loads(line))
                    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
                        reply = {"ok": False, "error": f"not JSON: {exc}"}
                writer.write((json.dumps(reply) + "\n").encode())
                await writer.drain()
        except (ConnectionError, ValueError) as exc:       # ValueError: a line past the stream limit
            log.warning("control client dropped: %s", exc)
        finally:
            writer.close()

    async def run(self, stop: asyncio.Event, duration_s: float | None = None) -> None:
        loop = asyncio.get_running_loop()
        reader = can.AsyncBufferedReader()
        notifier = can.Notifier(self.bus, [reader], loop=loop)
        server = None
        if self.control_port is not None:
            server = await asyncio.start_server(self._serve_control, CONTROL_HOST, self.control_port,
                                                limit=MAX_CONTROL_LINE * 2)
            self.bound_control_port = server.sockets[0].getsockname()[1]
            log.info("control channel on %s:%d", CONTROL_HOST, self.bound_control_port)
        period = 1.0 / TICKS_PER_SECOND
        start = self.clock.now()
        last_tick = -1
        try:
            while not stop.is_set():
                tick = int((self.clock.now() - start) / period)
                if duration_s is not None and tick * period > duration_s:
                    break
                if tick > last_tick:
                    heard = []
                    while not reader.buffer.empty():
                        heard.append(reader.buffer.get_nowait())
                    self.frames_in += len(heard)
                    for msg in self.plant.step(tick * period, heard):
                        try:
                            self.bus.send(msg)
                            self.frames_out += 1
                        except can.CanError as exc:
                            self.send_errors += 1
                            log.warning("CAN send failed: %s", exc)
                    self.ticks += tick - last_tick
                    last_tick = tick
                await self.clock.sleep_until(start + (last_tick + 1) * period)
        finally:
            notifier.stop()
            if server is not None:
                server.close()
                await server.wait_closed()
