"""The SeaSlug CAN contract, shared by the plant (sim/) and the autopilot.

- `canbus.custom`  : custom 11-bit frames via cantools and `seaslug.dbc` (encode_custom / decode_custom)
- `canbus.n2k`     : NMEA 2000 PGNs via the nmea2000 package (encode_pgn / N2kReceiver)
- `canbus.dc_source`: PGN 127173 DC source status (not in canboat)
- `canbus.fast_packet`: fast-packet framing with named rejections
- `canbus.frames`  : BusDecoder, one never-raising decoder for every frame on the bus
- `canbus.nodes`   : node ids and status/error bitfields
- `canbus.bus`     : open_bus (any python-can interface, by interface and channel)
- `canbus.hub`     : loopback socketcand-protocol hub for SITL (serve_hub, HubThread)
Submodules are imported explicitly so that e.g. the hub does not load the NMEA 2000 database.
"""
