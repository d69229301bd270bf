"""MAVLink byte endpoints selected by a URL string, after python-can's BusABC idea.

    endpoint = endpoint_from_url("udpout:127.0.0.1:14550")   # or udpin:HOST:PORT, serial:DEVICE:BAUD
    await endpoint.open(deliver)        # deliver(data: bytes, address) is called for every chunk read
    endpoint.send(frame)                # to every peer; never blocks the caller
    endpoint.send(frame, address)       # to one peer
    await endpoint.close()

Endpoints move bytes only; parsing, routing and signing live in `gcs_bridge.link`.
"""
from __future__ import annotations

import abc
import asyncio
import collections
import logging
import socket
from dataclasses import dataclass
from typing import Callable

import serial
import serial_asyncio

log = logging.getLogger(__name__)

Address = tuple[str, int] | str  # UDP (host, port), or the serial device path
Deliver = Callable[[bytes, Address], None]


@dataclass
class EndpointStats:
    bytes_in: int = 0
    bytes_out: int = 0
    frames_out: int = 0
    dropped_out: int = 0        # frames dropped because the link could not take them (stalled radio, no peer)
    send_errors: int = 0        # OS errors on send (e.g. ICMP port unreachable: GCS not listening yet)
    reconnects: int = 0         # serial device reopened after it went away (USB radio unplugged)


class Endpoint(abc.ABC):
    """One MAVLink transport. Subclasses implement `_open`, `send`, `peers` and `close`."""

    scheme: str = ""
    datagrams: bool = False  # True: every chunk delivered holds whole MAVLink frames (UDP)

    def __init__(self, url: str) -> None:
        self.url = url
        self.stats = EndpointStats()
        self._deliver: Deliver | None = None
        self._transport: asyncio.BaseTransport | None = None

    async def open(self, deliver: Deliver) -> None:
        self._deliver = deliver
        await self._open()

    def _received(self, data: bytes, address) -> None:
        self.stats.bytes_in += len(data)
        if self._deliver is not None:
            self._deliver(data, address)

    @abc.abstractmethod
    async def _open(self) -> None: ...

    @abc.abstractmethod
    def send(self, frame: bytes, address=None) -> None:
        """Queue `frame` for `address` (None: every peer). Returns at once; overload is counted, not awaited."""

    @abc.abstractmethod
    def peers(self) -> list:
        """Addresses this endpoint currently sends to."""

    @abc.abstractmethod
    async def close(self) -> None: ...

    @property
    def is_open(self) -> bool:
        return self._transport is not None

    def __repr__(self) -> str:
        return f"<{type(self).__name__} {self.url}>"


class _DatagramProtocol(asyncio.DatagramProtocol):
    def __init__(self, endpoint: "_UdpEndpoint") -> None:
        self.endpoint = endpoint

    def datagram_received(self, data: bytes, addr) -> None:
        self.endpoint._datagram(data, addr[:2])

    def error_received(self, exc: Exception) -> None:
        # ICMP port unreachable on a connected socket: the ground station is not listening (yet).
        self.endpoint.stats.send_errors += 1


RECEIVE_BUFFER_BYTES = 1 << 20  # asyncio reads one datagram per loop pass: let the kernel absorb bursts


class _UdpEndpoint(Endpoint):
    datagrams = True

    def __init__(self, url: str, host: str, port: int) -> None:
        super().__init__(url)
        self.host, self.port = host, port

    def _datagram(self, data: bytes, addr) -> None:
        self._received(data, addr)

    def _enlarge_receive_buffer(self) -> None:
        self._transport.get_extra_info("socket").setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, RECEIVE_BUFFER_BYTES)

    def _sendto(self, frame: bytes, addr) -> None:
        if self._transport is None or self._transport.is_closing():
            self.stats.dropped_out += 1
            return
        try:
            self._transport.sendto(frame, addr)
        except OSError:
            self.stats.send_errors += 1
            return
        self.stats.frames_out += 1
        self.stats.bytes_out += len(frame)

    async def close(self) -> None:
        if self._transport is not None:
            self._transport.close()
            self._transport = None

    @property
    def local_address(self) -> tuple[str, int]:
        return self._transport.get_extra_info("sockname")[:2]


class UdpOutEndpoint(_UdpEndpoint):
    """`udpout:HOST:PORT`: send to a ground station that listens; its replies arrive on the same socket."""

    scheme = "udpout"

    async def _open(self) -> None:
        loop = asyncio.get_running_loop()
        self._transport, _ = await loop.create_datagram_endpoint(
            lambda: _DatagramProtocol(self), remote_addr=(self.host, self.port))
        self._enlarge_receive_buffer()

    def send(self, frame: bytes, address=None) -> None:
        self._sendto(frame, None)  # connected socket: the one peer

    def peers(self) -> list:
        if self._transport is not None:
            return [self._transport.get_extra_info("peername")[:2]]  # resolved, as replies report it
        return [(self.host, self.port)]


class UdpInEndpoint(_UdpEndpoint):
    """`udpin:HOST:PORT`: listen; reply to every peer heard, up to the `max_peers` heard most recently."""

    scheme = "udpin"

    def __init__(self, url: str, host: str, port: int, *, max_peers: int = 32) -> None:
        super().__init__(url, host, port)
        self.max_peers = max_peers
        self._peers: collections.OrderedDict[tuple[str, int], None] = collections.OrderedDict()  # by recency

    async def _open(self) -> None:
        loop = asyncio.get_running_loop()
        self._transport, _ = await loop.create_datagram_endpoint(
            lambda: _DatagramProtocol(self), local_addr=(self.host, self.port))
        self._enlarge_receive_buffer()

    def _datagram(self, data: bytes, addr) -> None:
        self._peers[addr] = None
        self._peers.move_to_end(addr)
        if len(self._peers) > self.max_peers:
            self._peers.popitem(last=False)  # a flood of source ports must not grow without bound
        super()._datagram(data, addr)

    def send(self, frame: bytes, address=None) -> None:
        targets = [address] if address is not None else list(self._peers)
        if not targets:
            self.stats.dropped_out += 1  # nobody has spoken to us yet
        for addr in targets:
            self._sendto(frame, addr)

    def peers(self) -> list:
        return list(self._peers)


class _SerialProtocol(asyncio.Protocol):
    def __init__(self, endpoint: "SerialEndpoint") -> None:
        self.endpoint = endpoint

    def data_received(self, data: bytes) -> None:
        self.endpoint._received(data, self.endpoint.device)

    def pause_writing(self) -> None:
        self.endpoint._paused = True

    def resume_writing(self) -> None:
        self.endpoint._paused = False
        self.endpoint._flush()

    def connection_lost(self, exc) -> None:
        self.endpoint._lost(exc)


class SerialEndpoint(Endpoint):
    """`serial:DEVICE:BAUD`: a telemetry radio.

    The writer never blocks: frames go to the transport while it accepts them; once its buffer is
    above `write_buffer_high` bytes (the radio or pty stopped draining) frames wait in a queue of
    `queue_frames`, and when that is full the oldest is dropped and counted (fresh telemetry beats
    stale telemetry). If the device goes away, or is not there at start (a radio plugged in after the
    boat boots), it is opened every `reopen_interval_s` until it is there; meanwhile frames are
    dropped and counted, and the rest of the autopilot runs on.
    """

    scheme = "serial"

    def __init__(self, url: str, device: str, baud: int, *, queue_frames: int = 100,
                 write_buffer_high: int = 2048, reopen_interval_s: float = 1.0) -> None:
        super().__init__(url)
        self.device, self.baud = device, baud
        self.write_buffer_high = write_buffer_high
        self.reopen_interval_s = reopen_interval_s
        self._queue: collections.deque[bytes] = collections.deque()
        self._queue_frames = queue_frames
        self._paused = False
        self._closing = False
        self._reopening: asyncio.Task | None = None

    async def _open(self) -> None:
        loop = asyncio.get_running_loop()
        self._transport, _ = await serial_asyncio.create_serial_connection(
            loop, lambda: _SerialProtocol(self), self.device, baudrate=self.baud)
        self._transport.set_write_buffer_limits(high=self.write_buffer_high)
        self._paused = False

    async def open(self, deliver: Deliver) -> None:
        self._deliver = deliver
        try:
            await self._open()
        except OSError as exc:
            log.warning("serial %s not available (%s); trying every %.1f s", self.device, exc, self.reopen_interval_s)
            self._reopening = asyncio.get_running_loop().create_task(self._reopen())

    def _lost(self, exc) -> None:
        self._transport = None
        if self._closing:
            return
        log.warning("serial %s lost (%s); reopening every %.1f s", self.device, exc, self.reopen_interval_s)
        self._reopening = asyncio.get_running_loop().create_task(self._reopen())

    async def _reopen(self) -> None:
        while not self._closing:
            await asyncio.sleep(self.reopen_interval_s)
            try:
                await self._open()
            except OSError:
                continue  # still unplugged
            self.stats.reconnects += 1
            log.warning("serial %s is back", self.device)
            return

    @property
    def queued_frames(self) -> int:
        return len(self._queue)

    def send(self, frame: bytes, address=None) -> None:
        if self._transport is None:
            self.stats.dropped_out += 1
            return
        if len(self._queue) >= self._queue_frames:
            self._queue.popleft()
            self.stats.dropped_out += 1
        self._queue.append(frame)
        self._flush()

    def _flush(self) -> None:
        while self._queue and not self._paused and self._transport is not None:
            frame = self._queue.popleft()
            self._transport.write(frame)  # may call pause_writing() synchronously
            self.stats.frames_out += 1
            self.stats.bytes_out += len(frame)

    def peers(self) -> list:
        return [self.device]

    async def close(self) -> None:
        self._closing = True
        if self._reopening is not None:
            self._reopening.cancel()
        if self._transport is not None:
            self._transport.abort()  # do not wait for a stalled radio to drain
            self._transport = None
        self._queue.clear()


def endpoint_from_url(url: str, **options) -> Endpoint:
    """Build an endpoint from `udpout:HOST:PORT`, `udpin:HOST:PORT` or `serial:DEVICE:BAUD`.

    ValueError names what is wrong with a malformed URL.
    """
    scheme, sep, rest = url.partition(":")
    if not sep:
        raise ValueError(f"endpoint {url!r}: expected SCHEME:..., e.g. udpout:127.0.0.1:14550")
    head, sep, tail = rest.rpartition(":")
    if not sep or not head:
        raise ValueError(f"endpoint {url!r}: expected {scheme}:HOST_OR_DEVICE:NUMBER")
    try:
        number = int(tail)
    except ValueError:
        raise ValueError(f"endpoint {url!r}: {tail!r} is not a port/baud number") from None
    if scheme in ("udpout", "udpin"):
        lowest = 1 if scheme == "udpout" else 0  # udpin:HOST:0 listens on a port the system picks
        if not lowest <= number <= 65535:
            raise ValueError(f"endpoint {url!r}: port {number} out of range {lowest}..65535")
        cls = UdpOutEndpoint if scheme == "udpout" else UdpInEndpoint
        return cls(url, head, number, **options)
    if scheme == "serial":
        if number <= 0:
            raise ValueError(f"endpoint {url!r}: baud rate must be positive")
        if number not in serial.SerialBase.BAUDRATES:
            raise ValueError(f"endpoint {url!r}: {number} is not a standard serial baud rate "
                             f"(e.g. 57600 for a SiK radio)")
        return SerialEndpoint(url, head, number, **options)
    raise ValueError(f"endpoint {url!r}: unknown scheme {scheme!r} (udpout, udpin, serial)")
