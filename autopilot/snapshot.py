"""`VehicleSnapshot`, what telemetry is built from, assembled from the stages' records: the sensor
state, the `Estimate`, the health stage, the mode and its mission progress, the `GuidanceState` and the
throttle and actuator stages."""
from __future__ import annotations

import math
from typing import TYPE_CHECKING

from autopilot.actuators import THROTTLE_FULL_SCALE, UNSENT
from autopilot.api import (
    ActiveLeg, BatteryState, Mode, NodeReport, RudderRaw, SubsystemHealth, TokimecGps, VehicleSnapshot,
)
from autopilot.estimation.local_frame import LocalFrame
from autopilot.guidance.navigator import Leg
from autopilot.mission.progress import UNDER_WAY
from autopilot.sensing.battery import ACTUATOR_BANK
from autopilot.sensing.sensor_state import GNSS_MODE_2D, GNSS_MODE_3D, NEVER, SUBSYSTEMS

if TYPE_CHECKING:
    from autopilot.core import AutopilotCore


def vehicle_snapshot(core: AutopilotCore) -> VehicleSnapshot:
    s, t, g, est, guidance = core.sensors, core.t, core.settings, core.est, core.navigator.state
    timeout = g.limits.sensor_timeout
    frame = core.estimator.frame
    if frame is not None and not math.isnan(est.north):
        lat, lon = frame.to_global(est.north, est.east)
    else:
        lat = lon = math.nan
    auto = core.auto
    mission_state = core.progress.state(core.mission.revision, bool(core.mission.items()),
                                        core.mode is auto and auto.sequencer.active)
    fix_type = 3 if s.gnss_mode == GNSS_MODE_3D else 2 if s.gnss_mode == GNSS_MODE_2D else 0
    rates = (s.rate_x, s.rate_y, s.rate_z)
    batteries = (BatteryState("actuators", s.battery_v, s.battery_a,
                              ACTUATOR_BANK.state_of_charge(s.battery_v, s.battery_a)),) \
        if not math.isnan(s.battery_v) else ()
    return VehicleSnapshot(
        t=t, mode=core.mode.mode, actuators_enabled=core.armed and core.mode.actuators_live,
        fault_reasons=core.health.fault_reasons if core.mode.mode is Mode.FAULT else (),
        rc_override=core.health.rc_override, lat_deg=lat, lon_deg=lon, north_m=est.north, east_m=est.east,
        position_fix=est.position_fix, gps_fix_type=fix_type, satellites=s.satellites, hdop=s.hdop,
        heading_rad=s.yaw, roll_rad=s.roll, pitch_rad=s.pitch, yaw_rate_rps=est.yaw_rate,
        body_rates_rps=rates, course_rad=est.course, ground_speed_mps=est.ground_speed,
        water_speed_mps=s.water_speed_mps, rudder_angle_rad=s.rudder_angle_rad,
        rudder_command_rad=core.rudder_cmd if core.rudder_cmd is not None else math.nan,
        throttle_command=core.throttle_cmd if core.throttle_cmd is not None else 0.0,
        prop_rpm=s.prop_rpm, home=est.home, mission_current=auto.sequencer.current_seq,
        mission_count=len(core.mission.items()), crosstrack_m=guidance.crosstrack,
        distance_to_waypoint_m=guidance.distance, target_bearing_rad=guidance.bearing,
        aim_point_ne=guidance.aim_ne, lateral_accel_cmd=guidance.lateral_accel,
        speed_setpoint_mps=math.nan if core.throttle.setpoint is None else core.throttle.setpoint,
        health={name: SubsystemHealth(s.enabled(name, t, timeout), s.active(name, t, timeout))
                for name in SUBSYSTEMS},
        batteries=batteries, wind_speed_mps=s.wind_speed_mps, wind_direction_rad=s.wind_dir_rad,
        water_depth_m=s.water_depth_m, water_temp_c=s.water_temp_c,
        gps_unix_time_us=s.gps_time_us + round((t - s.gps_time_t) * 1e6) if s.gps_time_us else 0,
        gps_new_data=(1 if s.gps_fix_t == t else 0) | (2 if s.gps_vel_t == t else 0)
        | (4 if s.gps_dop_t == t else 0),
        active_leg=_active_leg(guidance.leg, frame), active_faults=tuple(sorted(core.health.active_triggers)),
        nodes={node: NodeReport(n.status, n.errors, n.cpu_load, n.temperature, n.voltage, n.t,
                                t - n.t <= g.limits.node_timeout) for node, n in s.nodes.items()},
        rudder_raw=_rudder_raw(s.rudder_details), accel_mps2=(s.accel_x, s.accel_y, s.accel_z),
        tokimec_gps=TokimecGps(s.tok_lat, s.tok_lon, s.tok_est_lat, s.tok_est_lon, s.tok_course, s.tok_speed,
                               s.tok_mag_bearing, s.tok_status) if s.tok_gps_t != NEVER else None,
        solar_voltage_v=s.solar_v, solar_current_a=s.solar_a, air_temp_c=s.air_temp_c,
        air_pressure_pa=s.air_pressure_pa, air_humidity_pct=s.air_humidity_ratio * 100.0,
        drive_throttle=_drive_throttle(core), not_ready=core.readiness(t, require_armed=False),
        mission_state=mission_state, current=est.current,
        mission_seq=core.progress.seq if mission_state in UNDER_WAY else auto.next_start_seq or 0,
    )


def _active_leg(leg: Leg | None, frame: LocalFrame | None) -> ActiveLeg | None:
    if leg is None or frame is None:
        return None
    from_n, from_e, to_n, to_e = leg
    return ActiveLeg(from_n, from_e, to_n, to_e, *frame.to_global(from_n, from_e), *frame.to_global(to_n, to_e))


def _drive_throttle(core: AutopilotCore) -> float:
    """What the ACS300 was last ordered: by the RC node while it overrides, else by this core."""
    if core.health.rc_override:
        return core.sensors.rc_throttle_raw / THROTTLE_FULL_SCALE
    counts = core.output.throttle_counts
    return math.nan if counts == UNSENT else counts / THROTTLE_FULL_SCALE


def _rudder_raw(fields: dict | None) -> RudderRaw | None:
    if fields is None:
        return None
    return RudderRaw(int(fields["pot_adc"]), int(fields["port_limit_adc"]), int(fields["starboard_limit_adc"]),
                     bool(fields["port_limit_hit"]), bool(fields["starboard_limit_hit"]), bool(fields["enabled"]),
                     bool(fields["calibrated"]), bool(fields["calibrating"]))
