"""The lossy loopback proxy between pymavlink peers: seeded, reproducible losses and stalls."""
import asyncio

import pytest

from gcs_bridge.lossy_proxy import DOWN, DROP, FORWARD, HOLD, UP, BandwidthModel, LossModel, LossyUdpProxy

from link_helpers import recv_type, until


def expected_forwarded(seed, drop_rate, direction, count):
    model = LossModel(drop_rate, seed)
    return [i for i in range(count) if model.decide(direction, 0.0) == FORWARD]


async def collect_depths(conn, until_count, timeout=3.0):
    depths = []
    loop = asyncio.get_running_loop()
    deadline = loop.time() + timeout
    while loop.time() < deadline and len(depths) < until_count:
        message = await recv_type(conn, "DST800", timeout=0.3)
        if message is None:
            break
        depths.append(int(message.depth))
    return depths


async def test_drops_exactly_what_the_seeded_model_drops_each_way(pymavlink_peers):
    vehicle = pymavlink_peers("udpin:127.0.0.1:0", source_system=1)
    async with LossyUdpProxy(vehicle.port.getsockname()[1], drop_rate=0.1, seed=42) as proxy:
        gcs = pymavlink_peers(f"udpout:127.0.0.1:{proxy.port}", source_system=255)
        for i in range(200):
            gcs.mav.dst800_send(0.0, 0.0, float(i))
            await asyncio.sleep(0)
        up = expected_forwarded(42, 0.1, UP, 200)
        assert await collect_depths(vehicle, len(up)) == up
        assert proxy.stats[UP].dropped == 200 - len(up) > 0

        for i in range(200):
            vehicle.mav.dst800_send(0.0, 0.0, float(i))
            await asyncio.sleep(0)
        down = expected_forwarded(42, 0.1, DOWN, 200)
        assert await collect_depths(gcs, len(down)) == down
        assert down != up  # each direction has its own random stream


async def test_stall_holds_traffic_then_releases_it_in_order(pymavlink_peers):
    vehicle = pymavlink_peers("udpin:127.0.0.1:0", source_system=1)
    async with LossyUdpProxy(vehicle.port.getsockname()[1], drop_rate=0.0) as proxy:
        gcs = pymavlink_peers(f"udpout:127.0.0.1:{proxy.port}", source_system=255)
        gcs.mav.dst800_send(0.0, 0.0, 0.0)
        assert await collect_depths(vehicle, 1) == [0]
        proxy.stall(0.4)
        for i in range(1, 6):
            gcs.mav.dst800_send(0.0, 0.0, float(i))
        assert await recv_type(vehicle, "DST800", timeout=0.2) is None  # nothing gets through yet
        assert await collect_depths(vehicle, 5) == [1, 2, 3, 4, 5]
        assert proxy.stats[UP].held == 5


def test_loss_model_with_explicit_time():
    model = LossModel(0.5, seed=3)
    fates = [model.decide(UP, 0.0) for _ in range(1000)]
    assert 400 < fates.count(DROP) < 600 and set(fates) == {DROP, FORWARD}
    model.stall(10.0, 2.0)
    assert model.decide(UP, 10.5) in (HOLD, DROP)
    assert model.stall_end(10.5) == 12.0
    assert not model.stalled(12.0)
    assert LossModel(0.0).decide(DOWN, 0.0) == FORWARD
    assert LossModel(1.0).decide(DOWN, 0.0) == DROP


def test_refuses_non_loopback_and_bad_rates():
    with pytest.raises(ValueError, match="loopback"):
        LossyUdpProxy(14550, host="10.0.0.1")
    with pytest.raises(ValueError, match="0..1"):
        LossModel(1.5)


async def test_link_sequence_gaps_equal_what_the_proxy_dropped(pymavlink_peers):
    from gcs_bridge.link import MavlinkLink

    async with MavlinkLink(["udpin:127.0.0.1:0"]) as link:
        async with LossyUdpProxy(link.endpoints[0].local_address[1], drop_rate=0.1, seed=5) as proxy:
            gcs = pymavlink_peers(f"udpout:127.0.0.1:{proxy.port}", source_system=255)
            for i in range(100):
                gcs.mav.dst800_send(0.0, 0.0, float(i))
                await asyncio.sleep(0)
            gcs.mav.dst800_send(0.0, 0.0, 100.0)  # delivered unless dropped; a final gap is invisible
            stats = link.stats["udpin:127.0.0.1:0"]
            await until(lambda: stats.messages_in == proxy.stats[UP].forwarded)
            last = link.drain()[-1].message
            invisible_tail = 100 - int(last.depth)
            assert stats.sequence_gaps == proxy.stats[UP].dropped - invisible_tail


def test_bandwidth_model_serialises_like_a_57600_baud_radio():
    radio = BandwidthModel(57600, max_queue_s=0.01)
    per_frame = 24 * 10 / 57600
    assert radio.admit(UP, 24, 0.0) == pytest.approx(per_frame)
    assert radio.admit(UP, 24, 0.0) == pytest.approx(2 * per_frame)
    assert radio.admit(UP, 24, 0.0) == pytest.approx(3 * per_frame)
    assert radio.admit(UP, 24, 0.0) is None              # 12.5 ms already queued > 10 ms
    assert radio.admit(DOWN, 24, 0.0) == pytest.approx(per_frame)  # the other direction is free
    assert radio.admit(UP, 24, 1.0) == pytest.approx(1.0 + per_frame)  # idle again later


async def test_bandwidth_limited_proxy_delivers_in_order_or_counts_overflow(pymavlink_peers):
    vehicle = pymavlink_peers("udpin:127.0.0.1:0", source_system=1)
    async with LossyUdpProxy(vehicle.port.getsockname()[1], drop_rate=0.0, baud=57600,
                             max_queue_s=0.05) as proxy:
        gcs = pymavlink_peers(f"udpout:127.0.0.1:{proxy.port}", source_system=255)
        for i in range(60):  # 60 x 24 B = 250 ms of radio time, far more than the 50 ms queue
            gcs.mav.dst800_send(0.0, 0.0, float(i))
        await until(lambda: proxy.stats[UP].forwarded + proxy.stats[UP].overflowed == 60)
        depths = await collect_depths(vehicle, proxy.stats[UP].forwarded)
        assert len(depths) == proxy.stats[UP].forwarded and depths == sorted(depths) and depths[0] == 0
        assert proxy.stats[UP].overflowed > 0
