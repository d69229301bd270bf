"""A lossy loopback UDP proxy, for testing MAVLink protocols across a link that drops packets.

    async with LossyUdpProxy(target_port=14551, drop_rate=0.1, seed=7) as proxy:
        ...  # clients send to 127.0.0.1:proxy.port; the target sees one peer per client

Each direction drops a fraction of datagrams with its own seeded RNG, so runs are reproducible.
Stalls hold (or drop) everything in both directions for a while, like a radio that stops.
With `baud`, each direction also carries only baud/10 bytes per second, queueing at most
`max_queue_s` of data and dropping what does not fit, like a 57600-baud telemetry radio.
Only loopback addresses are accepted. Command line:
    python -m gcs_bridge.lossy_proxy --listen 14550 --target 14551 --drop 0.1 --seed 1 --baud 57600
"""
from __future__ import annotations

import argparse
import asyncio
import collections
import ipaddress
import random
from dataclasses import dataclass, field

UP, DOWN = "up", "down"  # up: client -> target, down: target -> client
FORWARD, DROP, HOLD = "forward", "drop", "hold"


@dataclass
class DirectionStats:
    forwarded: int = 0
    dropped: int = 0      # lost by the drop rate (or during a dropping stall)
    held: int = 0         # waited for a stall to end
    overflowed: int = 0   # did not fit the bandwidth queue


class LossModel:
    """Decides the fate of each datagram at time `t`; plain and deterministic for a given seed."""

    def __init__(self, drop_rate: float, seed: int = 0, *, hold_during_stalls: bool = True) -> None:
        if not 0.0 <= drop_rate <= 1.0:
            raise ValueError(f"drop_rate {drop_rate!r} is not within 0..1")
        self.drop_rate = drop_rate
        self.hold_during_stalls = hold_during_stalls
        self._rng = {UP: random.Random(seed), DOWN: random.Random(seed + 1)}
        self._stalls: list[tuple[float, float]] = []

    def stall(self, start: float, duration: float) -> None:
        if duration < 0:
            raise ValueError("a stall cannot have a negative duration")
        self._stalls.append((start, start + duration))

    def stalled(self, t: float) -> bool:
        return any(start <= t < end for start, end in self._stalls)

    def stall_end(self, t: float) -> float:
        return max(end for start, end in self._stalls if start <= t < end)

    def decide(self, direction: str, t: float) -> str:
        # Draw for every datagram, stalled or not, so a stall does not shift the drop pattern.
        lost = self._rng[direction].random() < self.drop_rate
        if self.stalled(t):
            return HOLD if self.hold_during_stalls and not lost else DROP
        return DROP if lost else FORWARD


class BandwidthModel:
    """A serial radio of `baud` (10 bits per byte) in each direction, queueing up to `max_queue_s`."""

    def __init__(self, baud: int, max_queue_s: float = 1.0) -> None:
        if baud <= 0 or max_queue_s < 0:
            raise ValueError("baud must be positive and max_queue_s not negative")
        self.seconds_per_byte = 10.0 / baud
        self.max_queue_s = max_queue_s
        self._free_at = {UP: 0.0, DOWN: 0.0}

    def admit(self, direction: str, size: int, t: float) -> float | None:
        """When a datagram of `size` bytes handed over at `t` has been carried; None if the queue is full."""
        start = max(self._free_at[direction], t)
        if start - t > self.max_queue_s:
            return None
        self._free_at[direction] = start + size * self.seconds_per_byte
        return self._free_at[direction]


def _require_loopback(host: str) -> None:
    if not ipaddress.ip_address(host).is_loopback:
        raise ValueError(f"{host} is not a loopback address: the lossy proxy is for tests on 127.0.0.1")


class _Socket(asyncio.DatagramProtocol):
    def __init__(self, on_datagram) -> None:
        self.on_datagram = on_datagram

    def datagram_received(self, data, addr) -> None:
        self.on_datagram(data, addr[:2])

    def error_received(self, exc) -> None:
        pass  # ICMP unreachable: the other side is not up yet; UDP loses it, so do we


@dataclass
class _Held:
    release_at: float
    data: bytes
    send: object = field(repr=False)


class LossyUdpProxy:
    def __init__(self, target_port: int, *, listen_port: int = 0, host: str = "127.0.0.1",
                 drop_rate: float = 0.1, seed: int = 0, hold_during_stalls: bool = True,
                 baud: int | None = None, max_queue_s: float = 1.0) -> None:
        _require_loopback(host)
        self.host, self.listen_port, self.target = host, listen_port, (host, target_port)
        self.model = LossModel(drop_rate, seed, hold_during_stalls=hold_during_stalls)
        self.bandwidth = BandwidthModel(baud, max_queue_s) if baud else None
        self.stats = {UP: DirectionStats(), DOWN: DirectionStats()}
        self._downstream: asyncio.DatagramTransport | None = None
        self._upstream: dict[tuple[str, int], asyncio.DatagramTransport] = {}
        self._opening: dict[tuple[str, int], list[bytes]] = {}
        self._held = {UP: collections.deque(), DOWN: collections.deque()}  # FIFO per direction
        self._release_tasks: dict[str, asyncio.Task] = {}
        self._loop: asyncio.AbstractEventLoop | None = None

    @property
    def port(self) -> int:
        return self._downstream.get_extra_info("sockname")[1]

    async def start(self) -> None:
        self._loop = asyncio.get_running_loop()
        self._downstream, _ = await self._loop.create_datagram_endpoint(
            lambda: _Socket(self._from_client), local_addr=(self.host, self.listen_port))

    async def close(self) -> None:
        for task in self._release_tasks.values():
            task.cancel()
        for transport in self._upstream.values():
            transport.close()
        if self._downstream is not None:
            self._downstream.close()

    async def __aenter__(self) -> "LossyUdpProxy":
        await self.start()
        return self

    async def __aexit__(self, *exc) -> None:
        await self.close()

    def stall(self, duration_s: float) -> None:
        """Stall both directions for `duration_s` from now."""
        self.model.stall(self._loop.time(), duration_s)

    def _from_client(self, data: bytes, client) -> None:
        upstream = self._upstream.get(client)
        if upstream is not None:
            self._pass(UP, data, upstream.sendto)
        elif client in self._opening:
            self._opening[client].append(data)  # keep order while its socket opens
        else:
            # One upstream socket per client, so the target can tell clients apart and answer each.
            self._opening[client] = [data]
            self._loop.create_task(self._open_upstream(client))

    async def _open_upstream(self, client) -> None:
        def reply(data: bytes, _addr) -> None:
            self._pass(DOWN, data, lambda d: self._downstream.sendto(d, client))

        transport, _ = await self._loop.create_datagram_endpoint(lambda: _Socket(reply), remote_addr=self.target)
        self._upstream[client] = transport
        for data in self._opening.pop(client):
            self._pass(UP, data, transport.sendto)

    def _pass(self, direction: str, data: bytes, send) -> None:
        now = self._loop.time()
        fate = self.model.decide(direction, now)
        stats = self.stats[direction]
        if fate == DROP:
            stats.dropped += 1
            return
        release_at = now
        if fate == HOLD:
            stats.held += 1
            release_at = self.model.stall_end(now)
        if self.bandwidth is not None:
            carried_at = self.bandwidth.admit(direction, len(data), release_at)
            if carried_at is None:
                stats.overflowed += 1
                return
            release_at = carried_at
        queue = self._held[direction]
        if release_at <= now and not queue:  # nothing to wait for, nothing to overtake
            stats.forwarded += 1
            send(data)
            return
        queue.append(_Held(release_at, data, send))
        task = self._release_tasks.get(direction)
        if task is None or task.done():
            self._release_tasks[direction] = self._loop.create_task(self._release(direction))

    async def _release(self, direction: str) -> None:
        queue = self._held[direction]
        while queue:
            await asyncio.sleep(max(0.0, queue[0].release_at - self._loop.time()))
            now = self._loop.time()
            while queue and queue[0].release_at <= now:
                held = queue.popleft()
                self.stats[direction].forwarded += 1
                held.send(held.data)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m gcs_bridge.lossy_proxy", description=__doc__.split("\n")[0])
    parser.add_argument("--listen", type=int, required=True, help="UDP port clients send to")
    parser.add_argument("--target", type=int, required=True, help="UDP port of the listening side")
    parser.add_argument("--drop", type=float, default=0.1, help="fraction of datagrams dropped each way")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--baud", type=int, default=None, help="emulate a serial radio of this rate each way")
    args = parser.parse_args(argv)

    async def serve() -> None:
        async with LossyUdpProxy(args.target, listen_port=args.listen, drop_rate=args.drop, seed=args.seed,
                                 baud=args.baud):
            await asyncio.Event().wait()

    try:
        asyncio.run(serve())
    except KeyboardInterrupt:
        pass
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
