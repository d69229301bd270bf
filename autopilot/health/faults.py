"""Fault triggers, evaluated every step from the sensor state and the core's own records.

Each trigger has a stable name (used in events and `VehicleSnapshot.fault_reasons`):
  "<subsystem> lost"  a core subsystem (imu, dst800, rudder, prop) that was enabled and active
                      no longer is (one never seen since boot raises nothing, as in the firmware)
  "gps bad"           no accepted fix for GPS_BAD_TIMEOUT since the last one, whether the GPS is silent
                      or talks without a fix (firmware GPS_DISCONNECTION_TIME): shorter gaps are
                      dead-reckoned through. Before the first fix the boat is "waiting for GPS" (a
                      readiness reason, not a trigger): a GPS still starting up has lost nothing
  "emergency stop"    e-stop from the ground station or an RC/rudder node error bit
  "gcs silent"        no ground-station heartbeat for GCS_TIMEOUT since the last one; a boat that never
                      heard a ground station (a scripted mission, a boat left alone) has none to lose,
                      as in ArduPilot Rover. What the boat then does is GCS_LOSS_ACTION
  "rudder stalled"    rudder node reports its motor inoperable, or lags its order for STALL_TIME
  "prop stalled"      propeller below STALL_PROP_RPM with throttle > 0.2 for STALL_TIME

Documented reaction time: a trigger is seen within its threshold plus the core's 0.05 s health period
(plus the sender's own rate: the DST800 talks at 1 Hz, node STATUS at 2 Hz). In the step the boat
enters Fault it orders the propeller to STANDBY with zero current and the rudder to centre; the rudder
reaches centre at its slew rate (45 deg at 25.8 deg/s: 1.75 s) and is then no longer ordered.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from canbus.nodes import NodeId, PrimaryError, RudderError
from autopilot.sensing.sensor_state import SensorState

CORE_SUBSYSTEMS = ("gps", "imu", "dst800", "rudder", "prop")
GCS_SILENT = "gcs silent"
STALL_THROTTLE = 0.2
_RUDDER_NODE = int(NodeId.RUDDER)
_MOTOR_INOPERABLE = int(RudderError.MOTOR_INOPERABLE)
# Triggers that put the boat in Fault whatever the mode; the others only while navigating.
_LOST = {name: f"{name} lost" for name in CORE_SUBSYSTEMS}
ANY_MODE_TRIGGERS = frozenset({"emergency stop", "rudder stalled", "prop stalled"})
# Trigger -> the firmware primary's error bit for it, for NODE_STATUS and the
# datalogger's fault flags. "prop stalled" has no bit in the firmware's 16-bit error word.
PRIMARY_ERROR_BITS = {
    "gcs silent": PrimaryError.GCS_DISCONNECTED,
    "gps bad": PrimaryError.GPS_DISCONNECTED,
    "dst800 lost": PrimaryError.DST800_DISCONNECTED,
    "emergency stop": PrimaryError.ESTOP_OR_ACS300_DISCONNECTED,
    "prop lost": PrimaryError.ESTOP_OR_ACS300_DISCONNECTED,
    "imu lost": PrimaryError.IMU_DISCONNECTED,
    "rudder lost": PrimaryError.RUDDER_DISCONNECTED,
    "rudder stalled": PrimaryError.RUDDER_ERRORS,
}


@dataclass(slots=True)
class HealthLimits:
    sensor_timeout: float
    node_timeout: float
    gps_bad_timeout: float
    gcs_timeout: float
    stall_time: float
    stall_rudder_error: float
    stall_prop_rpm: float


class FaultMonitor:
    def __init__(self) -> None:
        self.rudder_lag_since = math.inf
        self.prop_stall_since = math.inf
        self.ever_active: set[str] = set()

    def core_missing(self, sensors: SensorState, t: float, timeout: float) -> list[str]:
        """The core subsystems not enabled and active: why Auto cannot be entered."""
        seen, valid = sensors.last_seen, sensors.last_valid
        missing = [name for name in CORE_SUBSYSTEMS if t - seen[name] > timeout or t - valid[name] > timeout]
        if "rudder" not in missing and sensors.rudder_calibrating:
            missing.append("rudder")
        return missing

    def triggers(self, t: float, sensors: SensorState, limits: HealthLimits, last_fix_t: float | None,
                 gcs_last_t: float | None, estop: bool, rudder_cmd: float | None,
                 throttle_cmd: float | None) -> frozenset[str]:
        """`last_fix_t` / `gcs_last_t`: when the last fix / ground-station heartbeat came, None if never."""
        missing = self.core_missing(sensors, t, limits.sensor_timeout)
        if len(self.ever_active) < len(CORE_SUBSYSTEMS):
            self.ever_active.update(name for name in CORE_SUBSYSTEMS if name not in missing)
        active = [_LOST[name] for name in missing if name in self.ever_active and name != "gps"]
        if last_fix_t is not None and t - last_fix_t > limits.gps_bad_timeout:
            active.append("gps bad")
        if estop or sensors.estop_seen(t, limits.node_timeout):
            active.append("emergency stop")
        if gcs_last_t is not None and t - gcs_last_t > limits.gcs_timeout:
            active.append(GCS_SILENT)
        if self._rudder_stalled(t, sensors, limits, rudder_cmd):
            active.append("rudder stalled")
        if self._prop_stalled(t, sensors, limits, throttle_cmd):
            active.append("prop stalled")
        return frozenset(active)

    def _rudder_stalled(self, t: float, sensors: SensorState, limits: HealthLimits, cmd: float | None) -> bool:
        if sensors.node_errors(_RUDDER_NODE, t, limits.node_timeout) & _MOTOR_INOPERABLE:
            return True
        lagging = cmd is not None and abs(cmd - sensors.rudder_angle_rad) > limits.stall_rudder_error
        if not lagging:
            self.rudder_lag_since = math.inf
            return False
        self.rudder_lag_since = min(self.rudder_lag_since, t)
        return t - self.rudder_lag_since >= limits.stall_time

    def _prop_stalled(self, t: float, sensors: SensorState, limits: HealthLimits, throttle: float | None) -> bool:
        stalled_now = (throttle is not None and abs(throttle) > STALL_THROTTLE
                       and sensors.enabled("prop", t, limits.sensor_timeout)
                       and abs(sensors.prop_rpm) < limits.stall_prop_rpm)
        if not stalled_now:
            self.prop_stall_since = math.inf
            return False
        self.prop_stall_since = min(self.prop_stall_since, t)
        return t - self.prop_stall_since >= limits.stall_time
