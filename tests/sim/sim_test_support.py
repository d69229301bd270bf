"""Shared helpers for the plant tests: the autopilot's actuator frames and decoding with canbus."""
from __future__ import annotations

import math
from collections import defaultdict

from canbus.custom import encode_custom
from canbus.frames import BusDecoder
from canbus.n2k import encode_pgn
from canbus.nodes import ACS300_PARAM_CURRENT_COMMAND, Acs300Command, NodeId
from sim.plant import Plant

PRIMARY = int(NodeId.PRIMARY)


def rudder_order(angle_rad: float, source: int = PRIMARY):
    return encode_pgn(127245, {"instance": None, "directionOrder": 0, "angleOrder": angle_rad, "position": None},
                      source=source)


def throttle_command(value: int):
    run = Acs300Command.RUN if value else Acs300Command.STANDBY
    return [encode_custom("ACS300_VEL_CMD", torque_feed_forward=0, velocity_command=0, command=int(run)),
            encode_custom("ACS300_WR_PARAM", address=ACS300_PARAM_CURRENT_COMMAND, value=value)]


def calibrate_rudder():
    return [encode_custom("RUDDER_SET_STATE", calibrate=1, reset=0, enable=1)]


class Run:
    """Steps a plant in lockstep, decoding everything it sends."""

    def __init__(self, plant: Plant) -> None:
        self.plant = plant
        self.tick = -1
        self.decoder = BusDecoder()
        self.messages = defaultdict(list)     # name -> [Decoded]

    @property
    def t(self) -> float:
        return self.tick / 100

    def step(self, frames=()):
        self.tick += 1
        out = self.plant.step(self.tick / 100, list(frames))
        decoded = []
        for msg in out:
            d = self.decoder.decode(msg)
            if d is not None:
                self.messages[d.name].append(d)
                decoded.append(d)
        return decoded

    def run_for(self, seconds: float, frames=()):
        self.step(frames)
        for _ in range(round(seconds * 100) - 1):
            self.step()

    def clear(self) -> None:
        self.messages.clear()

    def last(self, name: str, node_id: int | None = None):
        items = self.messages[name]
        if node_id is not None:
            items = [d for d in items if d.fields.get("node_id") == node_id]
        return items[-1]


def ideal_l2plus_rudder(pn, pe, vn, ve, yaw_rate, water_speed, wp0, wp1, t_star=12.0, tan_intercept=1.0,
                        max_down_path=2.0, k_psi_dot=0.4, wheelbase=5.8789):
    """The thesis' L2+ steering law (§4.4) on perfect state: a yardstick for the sea
    states, independent of the autopilot's estimator."""
    tn, te = wp1[0] - wp0[0], wp1[1] - wp0[1]
    norm = math.hypot(tn, te)
    tn, te = tn / norm, te / norm
    nn, ne = -te, tn
    speed = math.hypot(vn, ve)
    if speed < 1e-6 or water_speed <= 0.0:
        return 0.0
    l2 = t_star * speed
    dn, de = pn - wp1[0], pe - wp1[1]
    e = abs(dn * nn + de * ne)
    d = abs(dn * tn + de * te)
    min_down = min(e / tan_intercept, max_down_path * l2)
    down = min_down if e > l2 else max(min_down, math.sqrt(l2 * l2 - e * e))
    down = max(0.0, min(d, down))
    an, ae = wp1[0] - (d - down) * tn, wp1[1] - (d - down) * te
    ln, le = an - pn, ae - pe
    ll = math.hypot(ln, le)
    ln, le = (l2 * ln / ll, l2 * le / ll) if ll > 1e-3 else (l2 * tn, l2 * te)
    if ln * vn + le * ve < 0:
        a_cmd = 99.0 if vn * le - ve * ln > 0 else -99.0
    else:
        a_cmd = 2.0 * speed * speed / l2 * (vn * le - ve * ln) / (speed * l2)
    return -math.atan(wheelbase * (a_cmd - k_psi_dot * yaw_rate) / (speed * water_speed))


def crosstrack_on_legs(sea, headings_deg=(45.0, 135.0, 225.0, 315.0), leg_s=300.0, seed=0, settle_s=60.0):
    """Signed crosstrack (m) of the ideal L2+ boat at full speed on straight legs in `sea`."""
    from sim.environment import Environment
    from sim.rudder import RudderActuator
    from sim.vessel import VesselKinematics, VesselState

    errors = []
    for i, heading in enumerate(headings_deg):
        h = math.radians(heading)
        state = VesselState(heading_rad=h)
        kinematics = VesselKinematics(state)
        env = Environment(sea, 0.0, 0.0, seed + i, 0.01)
        rudder = RudderActuator(0.01)
        wp0, wp1 = (0.0, 0.0), (5000.0 * math.cos(h), 5000.0 * math.sin(h))
        nn, ne = -math.sin(h), math.cos(h)
        for k in range(round(leg_s * 100)):
            t = k / 100
            rudder.set_order(ideal_l2plus_rudder(state.north_m, state.east_m, state.ground_north_mps,
                                                 state.ground_east_mps, state.yaw_rate_rps, 1.9, wp0, wp1))
            rudder.step()
            d = env.step(t, state.north_m, state.east_m, state.heading_rad)
            kinematics.step(0.01, 1.9, rudder.angle_rad, d.drift_north_mps, d.drift_east_mps, d.yaw_rate_rps)
            if t >= settle_s:
                errors.append(state.north_m * nn + state.east_m * ne)
    return errors
