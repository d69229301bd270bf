"""The SeaSlug dialect's telemetry (seaslug.xml): MAIN_POWER, WSO100, DST800, BASIC_STATE2, RUDDER_RAW,
TOKIMEC, NODE_STATUS and WAYPOINT_STATUS, as the 2015 firmware sent them to its ground station, built
from the core's `VehicleSnapshot`. One that has no data yet is left out rather than sent as zeros."""
from __future__ import annotations

import math
from typing import Any, Callable

from autopilot.api import Mode, NodeReport, VehicleSnapshot
from autopilot.health.faults import PRIMARY_ERROR_BITS
from canbus.nodes import NodeId, PrimaryError, PrimaryStatus, RudderStatus

from .context import ServiceContext
from .fields import INT8_UNKNOWN, UINT8_UNKNOWN, UINT16_UNKNOWN, counts, f32, finite, int16, milli

LIMIT_SENSOR_ABSENT = 0xFF      # RUDDER_RAW: the rudder has no centre limit switch
# Tokimec integer scales (seaslug.xml TOKIMEC): counts per rad, rad/s, m/s^2, m/s
ANGLE_COUNTS, RATE_COUNTS, ACCEL_COUNTS, SPEED_COUNTS, LATLON_COUNTS = 2 ** 13, 2 ** 12, 2 ** 8, 2 ** 6, 2 ** 29
# NODE_STATUS entries in field order (hil_*, imu_*, ...); the primary is this autopilot itself
NODE_STATUS_NODES = (NodeId.HIL, NodeId.IMU, NodeId.POWER, NodeId.PRIMARY, NodeId.RC, NodeId.RUDDER)


class SeaSlugStreams:
    def __init__(self, ctx: ServiceContext) -> None:
        self.ctx = ctx

    def builders(self) -> dict[str, Callable[[VehicleSnapshot], list[Any]]]:
        return {"MAIN_POWER": self._main_power, "WSO100": self._wso100, "DST800": self._dst800,
                "BASIC_STATE2": self._basic_state2, "RUDDER_RAW": self._rudder_raw, "TOKIMEC": self._tokimec,
                "NODE_STATUS": self._node_status, "WAYPOINT_STATUS": self._waypoint_status}

    def _main_power(self, snap: VehicleSnapshot) -> list[Any]:
        banks = {bank.name: bank for bank in snap.batteries}
        electronics, actuators = banks.get("electronics"), banks.get("actuators")

        def vi(bank):
            return (milli(bank.voltage_v), milli(bank.current_a)) if bank else (UINT16_UNKNOWN, UINT16_UNKNOWN)

        def solar(value):  # the firmware reports a negative charger reading (night) as 0
            return milli(0.0 if value < 0.0 else value)

        return [self.ctx.mav.main_power_encode(*vi(electronics), *vi(actuators), solar(snap.solar_voltage_v),
                                               solar(snap.solar_current_a))]

    def _wso100(self, snap: VehicleSnapshot) -> list[Any]:
        return [self.ctx.mav.wso100_encode(f32(snap.wind_speed_mps), f32(snap.wind_direction_rad),
                                           f32(snap.air_temp_c), f32(snap.air_pressure_pa / 1000.0),
                                           f32(snap.air_humidity_pct))]

    def _dst800(self, snap: VehicleSnapshot) -> list[Any]:
        return [self.ctx.mav.dst800_encode(f32(snap.water_speed_mps), f32(snap.water_temp_c), f32(snap.water_depth_m))]

    def _basic_state2(self, snap: VehicleSnapshot) -> list[Any]:
        """Each source's command is the muxed one while that source is in force, NaN/0 otherwise."""
        rudder_mrad = f32(snap.rudder_command_rad * 1000)
        throttle = round(max(-1.0, min(1.0, finite(snap.throttle_command))) * 1023)
        auto = snap.mode.is_autopilot_mode and not snap.rc_override
        primary = snap.mode.has_manual_input and not snap.rc_override
        secondary = snap.rc_override
        north, east = snap.aim_point_ne
        l2 = (f32((north - snap.north_m) * 1000), f32((east - snap.east_m) * 1000))
        rpm = int16(snap.prop_rpm, 0)
        return [self.ctx.mav.basic_state2_encode(
            rudder_mrad if auto else math.nan, rudder_mrad if primary else math.nan,
            rudder_mrad if secondary else math.nan, rudder_mrad, f32(snap.rudder_angle_rad),
            throttle if auto else 0, throttle if primary else 0, throttle if secondary else 0, throttle,
            rpm, f32(snap.lateral_accel_cmd), *l2)]

    def _rudder_raw(self, snap: VehicleSnapshot) -> list[Any]:
        raw = snap.rudder_raw
        if raw is None:
            return []  # no 0x080 yet: zeros would read as a pot at its end stop
        # Port and starboard limit values as the rudder node sent them (the firmware swapped them: QUIRK).
        return [self.ctx.mav.rudder_raw_encode(raw.pot_adc, int(raw.port_limit_hit), LIMIT_SENSOR_ABSENT,
                                               int(raw.starboard_limit_hit), raw.port_limit_adc,
                                               raw.starboard_limit_adc)]

    def _tokimec(self, snap: VehicleSnapshot) -> list[Any]:
        if not math.isfinite(snap.heading_rad):
            return []  # no Tokimec attitude received
        p, q, r = snap.body_rates_rps
        ax, ay, az = snap.accel_mps2
        gps = snap.tokimec_gps
        if gps is None:
            lat = lon = est_lat = est_lon = course = speed = bearing = math.nan
            status = 0
        else:
            lat, lon, est_lat, est_lon = gps.latitude_rad, gps.longitude_rad, gps.est_latitude_rad, gps.est_longitude_rad
            course, speed, bearing, status = gps.course_rad, gps.speed_mps, gps.magnetic_bearing_rad, gps.status
        return [self.ctx.mav.tokimec_encode(
            counts(snap.heading_rad, ANGLE_COUNTS), counts(snap.pitch_rad, ANGLE_COUNTS),
            counts(snap.roll_rad, ANGLE_COUNTS), counts(p, RATE_COUNTS), counts(q, RATE_COUNTS),
            counts(r, RATE_COUNTS), counts(ax, ACCEL_COUNTS), counts(ay, ACCEL_COUNTS), counts(az, ACCEL_COUNTS),
            counts(bearing, ANGLE_COUNTS), counts(lat, LATLON_COUNTS, 32), counts(lon, LATLON_COUNTS, 32),
            counts(est_lat, LATLON_COUNTS, 32), counts(est_lon, LATLON_COUNTS, 32), counts(course, ANGLE_COUNTS),
            counts(speed, SPEED_COUNTS), status - 0x10000 if status >= 0x8000 else status)]  # int16 field, uint16 word

    def _node_status(self, snap: VehicleSnapshot) -> list[Any]:
        """Each node's latest 0x090 words and health; a node silent for NODE_TIMEOUT reads as invalid."""
        fields: list[int] = []
        for node in NODE_STATUS_NODES:
            if node is NodeId.PRIMARY:
                fields += [*self._primary_words(snap), INT8_UNKNOWN, UINT8_UNKNOWN, UINT8_UNKNOWN]
                continue
            report = snap.nodes.get(int(node))
            fields += _node_fields(report if report is not None and report.fresh else None)
        return [self.ctx.mav.node_status_encode(*fields)]

    @staticmethod
    def _primary_words(snap: VehicleSnapshot) -> tuple[int, int]:
        """This autopilot's own status and error words, in the firmware primary's bit layout."""
        status = int(PrimaryStatus.AUTOMODE) if snap.mode.is_autopilot_mode else 0
        errors = 0
        for trigger in snap.active_faults:
            errors |= int(PRIMARY_ERROR_BITS.get(trigger, 0))
        if snap.rc_override:
            errors |= PrimaryError.MANUAL_OVERRIDE
        if snap.mode is Mode.RETURN:
            errors |= PrimaryError.RTB_ENGAGED
        rudder = snap.nodes.get(int(NodeId.RUDDER))
        if rudder is not None and rudder.fresh:
            if rudder.status & RudderStatus.CALIBRATING:
                errors |= PrimaryError.RUDDER_CALIBRATING
            elif not rudder.status & RudderStatus.CALIBRATED:
                errors |= PrimaryError.RUDDER_UNCALIBRATED
        return status, int(errors)

    def _waypoint_status(self, snap: VehicleSnapshot) -> list[Any]:
        leg = snap.active_leg
        if leg is None:
            return [self.ctx.mav.waypoint_status_encode(*(math.nan,) * 8)]
        return [self.ctx.mav.waypoint_status_encode(
            f32(leg.from_lat_deg), f32(leg.from_lon_deg), f32(leg.from_north_m), f32(leg.from_east_m),
            f32(leg.to_lat_deg), f32(leg.to_lon_deg), f32(leg.to_north_m), f32(leg.to_east_m))]




def _node_fields(report: NodeReport | None) -> list[int]:
    """status, errors, temperature, load, voltage (0.1 V) of one NODE_STATUS entry; sentinels when unknown."""
    if report is None:
        return [0, 0, INT8_UNKNOWN, UINT8_UNKNOWN, UINT8_UNKNOWN]
    temperature = report.temperature_c if report.temperature_c is not None and -128 <= report.temperature_c < 127 \
        else INT8_UNKNOWN
    load = report.cpu_load_pct if report.cpu_load_pct is not None and 0 <= report.cpu_load_pct < 255 else UINT8_UNKNOWN
    volts = report.voltage_v
    decivolts = round(volts * 10) if volts is not None and math.isfinite(volts) and 0 <= volts * 10 < 254.5 \
        else UINT8_UNKNOWN
    return [report.status & 0xFFFF, report.errors & 0xFFFF, temperature, load, decivolts]
