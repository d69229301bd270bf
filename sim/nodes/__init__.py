"""The emulated bus nodes: each turns plant state into the frames its real counterpart sends.

Every node has a `key` (see `sim.config.EMULATED_NODES`) and `emit(tick, t, out)`; actuator nodes
also take decoded commands. The plant calls `emit` only while the node is emulated.
"""
from __future__ import annotations

from canbus.nodes import NodeId
from sim.frames import CustomFrame

# NMEA 2000 source addresses of the third-party devices (the CANodes send from their node id).
GPS200_ADDRESS = 10
DST800_ADDRESS = 11
WSO100_ADDRESS = 12
SOLAR_CHARGER_ADDRESS = 13

NODE_STATUS_HZ = 2


class NodeStatusFrame:
    """0x090 NODE_STATUS for one CANode (load and temperature are plausible constants)."""

    def __init__(self, node_id: NodeId, cpu_load_pct: int = 20, temperature_c: int = 30) -> None:
        self.node_id = int(node_id)
        self.cpu_load_pct = cpu_load_pct
        self.temperature_c = temperature_c
        self._frame = CustomFrame("NODE_STATUS", node_id=self.node_id, cpu_load=0, temperature=0,
                                  voltage=12.0, status=0, errors=0)

    def build(self, t: float, status: int, errors: int, voltage_v: float):
        return self._frame.build(t, node_id=self.node_id, cpu_load=self.cpu_load_pct,
                                 temperature=self.temperature_c, voltage=min(25.4, max(0.0, voltage_v)),
                                 status=int(status), errors=int(errors))
