"""The health stage: fault triggers checked at 20 Hz (thesis §2.7, faults.py), what they do in each mode,
the ground-station link loss (GCS_LOSS_ACTION), the RC override, and why the boat cannot navigate now.

Fault triggers are evaluated every HEALTH_PERIOD_S (all their thresholds are >= 0.5 s; an e-stop request
acts at once), which adds at most 0.05 s to each documented detection time.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING

from autopilot.api import EventKind, Mode
from autopilot.health.faults import ANY_MODE_TRIGGERS, GCS_SILENT, FaultMonitor
from mavlink_dialect.enums import (MAV_SEVERITY_CRITICAL, MAV_SEVERITY_EMERGENCY, MAV_SEVERITY_NOTICE,
                                   MAV_SEVERITY_WARNING)

if TYPE_CHECKING:
    from autopilot.core import AutopilotCore

HEALTH_PERIOD_S = 0.05
# GCS_LOSS_ACTION values (params.py)
LINK_LOSS_CARRY_ON, LINK_LOSS_FAULT, LINK_LOSS_HOLD, LINK_LOSS_RETURN, LINK_LOSS_LOITER = 0, 1, 2, 3, 4
WAITING_FOR_GPS = "waiting for GPS"


class HealthSupervisor:
    def __init__(self) -> None:
        self.faults = FaultMonitor()
        self.active_triggers: frozenset[str] = frozenset()
        self.fault_reasons: tuple[str, ...] = ()
        self.rc_override = False
        self.estop_latched = False
        self.gcs_last_t: float | None = None   # None: no ground station heard yet, none to lose
        self._next_check_t = -math.inf

    def step(self, v: AutopilotCore, t: float) -> None:
        if t >= self._next_check_t:
            self._next_check_t = t + HEALTH_PERIOD_S
            self.check(v, t)
        rc_manual = v.sensors.rc_manual(t, v.settings.limits.node_timeout)
        if rc_manual != self.rc_override:
            self._change_rc_override(v, t, rc_manual)

    def check(self, v: AutopilotCore, t: float) -> None:
        # During RC override the actuators follow the RC node, not our (unsent) orders: no lag check then.
        ours = not self.rc_override
        triggers = self.faults.triggers(t, v.sensors, v.settings.limits, v.est.last_fix_t, self.gcs_last_t,
                                        self.estop_latched, v.rudder_cmd if ours else None,
                                        v.throttle_cmd if ours else None)
        link_loss_faults = v.settings.gcs_loss_action == LINK_LOSS_FAULT
        if triggers != self.active_triggers:
            for name in sorted(triggers - self.active_triggers):
                if name == GCS_SILENT and not link_loss_faults:
                    self._link_lost(v, t)
                    continue
                # critical only where it stops the boat; e.g. "prop lost" in Manual is not
                faults_now = v.mode.is_autopilot_mode or name in ANY_MODE_TRIGGERS
                v.event(t, EventKind.FAULT_TRIGGERED, f"Fault trigger: {name}",
                        MAV_SEVERITY_CRITICAL if faults_now else MAV_SEVERITY_WARNING, trigger=name)
            for name in sorted(self.active_triggers - triggers):
                text = "Ground station heard again" if name == GCS_SILENT and not link_loss_faults \
                    else f"Fault cleared: {name}"
                v.event(t, EventKind.FAULT_CLEARED, text, MAV_SEVERITY_NOTICE, trigger=name)
            self.active_triggers = triggers
        if v.mode.mode is Mode.FAULT or not triggers:
            return
        causes = triggers if v.mode.is_autopilot_mode else triggers & ANY_MODE_TRIGGERS
        if not link_loss_faults:
            causes = causes - {GCS_SILENT}
        if causes:
            self.fault_reasons = tuple(sorted(causes))
            v.switch_mode(t, Mode.FAULT, f"Fault: {', '.join(self.fault_reasons)}", MAV_SEVERITY_EMERGENCY)

    def _link_lost(self, v: AutopilotCore, t: float) -> None:
        """GCS_LOSS_ACTION other than Fault: carry on, hold, return or loiter (ArduPilot Rover's GCS failsafe,
        which also leaves a boat alone that is already holding or returning)."""
        action = v.settings.gcs_loss_action
        lost = f"Ground station silent {v.settings.limits.gcs_timeout:g} s"
        if action == LINK_LOSS_CARRY_ON or v.mode.mode in (Mode.HOLD, Mode.LOITER, Mode.RETURN, Mode.FAULT):
            v.event(t, EventKind.FAULT_TRIGGERED, f"{lost}: carrying on in {v.mode.mode.value}",
                    MAV_SEVERITY_WARNING, trigger=GCS_SILENT)
            return
        v.event(t, EventKind.FAULT_TRIGGERED, lost, MAV_SEVERITY_WARNING, trigger=GCS_SILENT)
        if action in (LINK_LOSS_RETURN, LINK_LOSS_LOITER):
            mode, doing, text = (Mode.RETURN, "return", "returning home") if action == LINK_LOSS_RETURN \
                else (Mode.LOITER, "keep station", "keeping station")
            going = v.switch_mode(t, mode, f"Ground station lost: {text}", MAV_SEVERITY_WARNING)
            if going.accepted:
                return
            v.switch_mode(t, Mode.HOLD, f"Ground station lost: cannot {doing} ({going.reason}); holding",
                          MAV_SEVERITY_WARNING)
            return
        v.switch_mode(t, Mode.HOLD, "Ground station lost: holding", MAV_SEVERITY_WARNING)

    def _change_rc_override(self, v: AutopilotCore, t: float, manual: bool) -> None:
        self.rc_override = manual
        if manual:
            text = "RC override: the RC transmitter drives the actuators"
        else:
            text = "RC released: the autopilot drives the actuators again"
            v.output.forget()  # resend our orders at once
        v.event(t, EventKind.RC_OVERRIDE, text, MAV_SEVERITY_WARNING, active=manual)

    def readiness(self, v: AutopilotCore, t: float) -> str:
        """Why the boat cannot navigate now, arming aside ("" when it can): what a ground station
        shows as not ready and what an autopilot mode's refusal says."""
        reasons = []
        est = v.est
        missing = self.faults.core_missing(v.sensors, t, v.settings.limits.sensor_timeout)
        if est.last_fix_t is None:
            reasons.append(WAITING_FOR_GPS)
            missing = [name for name in missing if name != "gps"]
        if missing:
            reasons.append(f"core subsystems not ready: {', '.join(missing)}")
        if est.last_fix_t is not None and not est.position_fix and "gps" not in missing:
            reasons.append("no GPS position fix")
        blocking = self.active_triggers
        if v.settings.gcs_loss_action != LINK_LOSS_FAULT:
            blocking = blocking - {GCS_SILENT}
        if blocking:
            reasons.append(f"fault triggers active: {', '.join(sorted(blocking))}")
        return "; ".join(reasons)
