"""RoutingTable and GcsRegistry stepped with explicit time."""
from gcs_bridge.routing import GcsRegistry, Peer, RoutingTable

from link_helpers import MAV

A = Peer("udpin:127.0.0.1:14550", ("127.0.0.1", 40001))
B = Peer("udpin:127.0.0.1:14550", ("127.0.0.1", 40002))
RADIO = Peer("serial:/dev/ttyUSB0:57600", "/dev/ttyUSB0")


def heartbeat_from(sysid, compid=190, mav_type=MAV.MAV_TYPE_GCS):
    sender = MAV.MAVLink(None, srcSystem=sysid, srcComponent=compid)
    wire = MAV.MAVLink_heartbeat_message(mav_type, 8, 0, 0, 4, 3).pack(sender)
    return MAV.MAVLink(None).parse_buffer(wire)[0]


def test_routing_targets_the_peer_a_system_was_heard_on():
    table = RoutingTable()
    table.learn(255, 190, A)
    table.learn(254, 190, B)
    assert table.peer_for(255, 190) == A
    assert table.peer_for(254, 0) == B      # any component of 254
    assert table.peer_for(254, 77) == B     # unknown component: where the system was heard
    assert table.peer_for(0, 0) is None     # broadcast
    assert table.peer_for(42, 1) is None    # unknown system: broadcast


def test_routing_follows_a_system_that_moves():
    table = RoutingTable()
    table.learn(255, 190, A)
    table.learn(255, 190, RADIO)
    assert table.peer_for(255, 190) == RADIO


def test_first_gcs_is_latched_and_keeps_the_latch_while_alive():
    registry = GcsRegistry(timeout_s=5.0)
    registry.observe(heartbeat_from(255), A, t=0.0)
    registry.observe(heartbeat_from(254), B, t=1.0)
    registry.observe(heartbeat_from(255), A, t=4.0)
    assert registry.latched(4.5).system_id == 255
    assert {s.system_id for s in registry.alive(4.5)} == {255, 254}
    assert registry.silence_s(4.5) == 0.5


def test_latch_moves_to_a_live_gcs_when_the_latched_one_goes_silent():
    registry = GcsRegistry(timeout_s=5.0)
    registry.observe(heartbeat_from(255), A, t=0.0)
    registry.observe(heartbeat_from(254), B, t=4.0)
    assert registry.latched(5.0).system_id == 255
    latched = registry.latched(5.5)
    assert latched.system_id == 254 and latched.peer == B


def test_silence_grows_when_every_gcs_is_gone():
    registry = GcsRegistry(timeout_s=5.0)
    assert registry.silence_s(100.0) is None  # never heard: no loss to report
    registry.observe(heartbeat_from(255), A, t=10.0)
    assert registry.latched(50.0).system_id == 255
    assert registry.silence_s(50.0) == 40.0
    assert registry.alive(50.0) == []


def test_only_gcs_heartbeats_count():
    registry = GcsRegistry(timeout_s=5.0)
    registry.observe(heartbeat_from(1, 1, MAV.MAV_TYPE_SURFACE_BOAT), A, t=0.0)
    radio_status = MAV.MAVLink(None).parse_buffer(
        MAV.MAVLink_radio_status_message(200, 190, 80, 20, 25, 0, 0).pack(MAV.MAVLink(None, 51, 68)))[0]
    registry.observe(radio_status, RADIO, t=0.0)
    assert registry.latched(0.0) is None
