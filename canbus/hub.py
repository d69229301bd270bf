"""Loopback CAN hub speaking the socketcand protocol, so python-can's built-in `socketcand` interface
joins processes on one machine (this kernel has no SocketCAN/vcan).

Each client does the socketcand handshake (`< hi >`, `< open CH >` -> `< ok >`, `< rawmode >` -> `< ok >`)
and from then on every `< send ID LEN B0 .. >` it writes is delivered to every *other* client as
`< frame ID SEC.USEC DATA >`, in order, like frames on a real bus (no echo to the sender).
"""
from __future__ import annotations

import asyncio
import contextlib
import logging
import threading
import time
from collections import Counter
from dataclasses import dataclass, field

log = logging.getLogger(__name__)

DEFAULT_HOST = "127.0.0.1"
DEFAULT_PORT = 29536
DEFAULT_CHANNEL = "can0"

# The python-can client checks each handshake reply with one exact recv(); a frame that arrives in the
# same TCP segment as the last `< ok >` would break it. A client therefore only starts receiving frames
# once it has sent its first frame (it has finished the handshake) or after this grace period.
JOIN_GRACE_S = 0.25
# A client whose unread output exceeds this is waited for (back-pressure on the sender, as on a
# real bus); one that stays stuck for STALL_TIMEOUT_S is disconnected rather than stalling everyone.
HIGH_WATER_BYTES = 256 * 1024
STALL_TIMEOUT_S = 5.0
MAX_COMMAND_BYTES = 256


class SocketcandSyntaxError(ValueError):
    """A command a client sent that is not valid socketcand."""


def parse_send(command: str) -> tuple[str, bytes]:
    """`send ID LEN B0 ..` (without the angle brackets) -> (id text as sent, data)."""
    parts = command.split()
    if len(parts) < 3 or parts[0] != "send":
        raise SocketcandSyntaxError(f"not a send command: {command!r}")
    id_text, length_text, byte_texts = parts[1], parts[2], parts[3:]
    try:
        can_id = int(id_text, 16)
        length = int(length_text, 16)
        data = bytes(int(b, 16) for b in byte_texts)
    except ValueError as exc:
        raise SocketcandSyntaxError(f"bad number in {command!r}") from exc
    extended = len(id_text) != 3  # the socketcand convention: 3 hex digits = 11-bit id
    if can_id > (0x1FFFFFFF if extended else 0x7FF):
        raise SocketcandSyntaxError(f"id {id_text} out of range")
    if not 0 <= length <= 8 or length != len(data):
        raise SocketcandSyntaxError(f"length {length_text} does not match {len(data)} data bytes")
    return id_text.upper(), data


def format_frame(id_text: str, data: bytes, timestamp: float) -> bytes:
    # An empty data field still needs its separating space: the client splits on exactly three spaces.
    return f"< frame {id_text} {timestamp:.6f} {data.hex().upper()} >".encode("ascii")


@dataclass(eq=False)
class _Client:
    writer: asyncio.StreamWriter
    peer: str
    joined: bool = False


@dataclass
class HubStats:
    clients: int = 0
    joined: int = 0  # clients that receive frames
    frames_in: int = 0
    frames_out: int = 0
    refused: Counter = field(default_factory=Counter)


class CanHub:
    """The broadcast core of the hub; one instance per served channel."""

    def __init__(self, channel: str = DEFAULT_CHANNEL) -> None:
        self.channel = channel
        self.stats = HubStats()
        self._clients: set[_Client] = set()

    async def handle(self, reader: asyncio.StreamReader, writer: asyncio.StreamWriter) -> None:
        peer = "%s:%s" % writer.get_extra_info("peername")[:2]
        client = _Client(writer=writer, peer=peer)
        self._clients.add(client)
        self._count_clients()
        join_timer = None
        try:
            await self._write_now(writer, b"< hi >")
            if not await self._handshake(reader, client):
                return
            join_timer = asyncio.get_running_loop().call_later(JOIN_GRACE_S, self._join, client)
            while True:
                command = await self._read_command(reader, client)
                if command is None:
                    return
                if command.startswith("send "):
                    if not client.joined:
                        self._join(client)
                    await self._forward(client, command)
                elif command == "echo":
                    writer.write(b"< echo >")
                else:
                    self._refuse(client, "unsupported_command", command)
        except (ConnectionError, asyncio.IncompleteReadError):
            pass
        finally:
            if join_timer is not None:
                join_timer.cancel()
            self._clients.discard(client)
            self._count_clients()
            writer.close()
            with contextlib.suppress(ConnectionError, OSError):
                await writer.wait_closed()
            log.info("CAN hub client %s left", peer)

    @staticmethod
    async def _write_now(writer: asyncio.StreamWriter, data: bytes) -> None:
        writer.write(data)
        await writer.drain()

    async def _handshake(self, reader: asyncio.StreamReader, client: _Client) -> bool:
        opened = False
        while True:
            command = await self._read_command(reader, client)
            if command is None:
                return False
            if command == f"open {self.channel}":
                opened = True
                await self._write_now(client.writer, b"< ok >")
            elif command.startswith("open "):
                self._refuse(client, "unknown_channel", command)
                await self._write_now(client.writer, f"< error unknown channel, this hub serves {self.channel} >".encode())
                return False
            elif command == "rawmode" and opened:
                await self._write_now(client.writer, b"< ok >")
                log.info("CAN hub client %s joined %s", client.peer, self.channel)
                return True
            else:
                self._refuse(client, "bad_handshake", command)
                await self._write_now(client.writer, b"< error expected open then rawmode >")
                return False

    async def _read_command(self, reader: asyncio.StreamReader, client: _Client) -> str | None:
        """The next `< ... >` command's inside, stripped; None at end of stream."""
        while True:
            try:
                chunk = await reader.readuntil(b">")
            except asyncio.IncompleteReadError:
                return None
            except asyncio.LimitOverrunError:
                return None
            text = chunk.decode("ascii", errors="replace")
            start = text.rfind("<")
            if start > 0 and text[:start].strip():
                self._refuse(client, "garbage", text[:min(start, 40)])
            if start >= 0 and len(text) - start <= MAX_COMMAND_BYTES:
                return text[start + 1:-1].strip()
            if start < 0:
                self._refuse(client, "garbage", text[:40])
            else:
                self._refuse(client, "oversized_command", text[start:start + 40])

    def _refuse(self, client: _Client, reason: str, command: str) -> None:
        self.stats.refused[reason] += 1
        log.warning("CAN hub refused %s from %s: %r", reason, client.peer, command)

    def _join(self, client: _Client) -> None:
        client.joined = True
        self._count_clients()

    def _count_clients(self) -> None:
        self.stats.clients = len(self._clients)
        self.stats.joined = sum(c.joined for c in self._clients)

    def disconnect_all(self) -> None:
        """Drop every client connection (their handlers then finish)."""
        for client in list(self._clients):
            client.writer.transport.abort()

    async def _forward(self, sender: _Client, command: str) -> None:
        try:
            id_text, data = parse_send(command)
        except SocketcandSyntaxError as exc:
            self._refuse(sender, "malformed_send", str(exc))
            return
        self.stats.frames_in += 1
        line = format_frame(id_text, data, time.time())
        congested = []
        for client in self._clients:
            if client is sender or not client.joined:
                continue
            client.writer.write(line)
            self.stats.frames_out += 1
            if client.writer.transport.get_write_buffer_size() > HIGH_WATER_BYTES:
                congested.append(client)
        for client in congested:
            try:
                await asyncio.wait_for(client.writer.drain(), STALL_TIMEOUT_S)
            except (TimeoutError, ConnectionError):
                log.warning("CAN hub dropped %s: not reading", client.peer)
                self._clients.discard(client)
                self._count_clients()
                client.writer.transport.abort()


async def serve_hub(host: str = DEFAULT_HOST, port: int = DEFAULT_PORT, channel: str = DEFAULT_CHANNEL,
                    hub: CanHub | None = None) -> asyncio.Server:
    """Start the hub (listening once this returns); port 0 picks a free port (see server.sockets).

    Pass your own `hub` (a CanHub for `channel`) to read its stats or disconnect its clients on stop.
    """
    hub = CanHub(channel) if hub is None else hub
    if hub.channel != channel:
        raise ValueError(f"hub serves {hub.channel!r}, not {channel!r}")
    return await asyncio.start_server(hub.handle, host, port)


class HubThread:
    """The hub on its own event loop in a background thread (tests, benchmarks, in-process SITL).

    with HubThread(port=0) as hub: can.Bus(interface="socketcand", host=hub.host, port=hub.port, channel=hub.channel)
    """

    def __init__(self, host: str = DEFAULT_HOST, port: int = 0, channel: str = DEFAULT_CHANNEL) -> None:
        self.host, self.port, self.channel = host, port, channel
        self.hub = CanHub(channel)
        self._loop = asyncio.new_event_loop()
        self._thread = threading.Thread(target=self._loop.run_forever, name="can-hub", daemon=True)
        self._server: asyncio.Server | None = None

    @property
    def stats(self) -> HubStats:
        return self.hub.stats

    def start(self) -> "HubThread":
        self._thread.start()
        future = asyncio.run_coroutine_threadsafe(serve_hub(self.host, self.port, self.channel, self.hub), self._loop)
        self._server = future.result(timeout=10)
        self.port = self._server.sockets[0].getsockname()[1]
        return self

    def stop(self) -> None:
        async def close() -> None:
            assert self._server is not None
            self._server.close()
            self.hub.disconnect_all()
            await self._server.wait_closed()

        if self._server is not None:
            asyncio.run_coroutine_threadsafe(close(), self._loop).result(timeout=10)
        self._loop.call_soon_threadsafe(self._loop.stop)
        self._thread.join(timeout=10)
        self._loop.close()

    def __enter__(self) -> "HubThread":
        return self.start()

    def __exit__(self, *exc_info: object) -> None:
        self.stop()
