"""gcs_bridge: the MAVLink link layer (moves bytes; the MAVLink services live in autopilot/mavlink/).

- `endpoints`: `udpout:`, `udpin:`, `serial:` endpoints selected by URL (`endpoint_from_url`).
- `link`: `MavlinkLink`, parsing per peer, routing, ground-station liveness, optional signing.
- `routing`: `Peer`, `RoutingTable`, `GcsRegistry` (plain objects stepped with time t).
- `lossy_proxy`: `LossyUdpProxy`, a seeded lossy loopback UDP proxy for protocol tests.
- `cli`: `seaslug bridge`; `bench_link`: throughput figures.
"""
