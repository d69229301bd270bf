"""The autopilot's functional core: `AutopilotCore` implements `autopilot.api.VehicleCore`.

One `step(t, frames)` per control period: decode the CAN frames into the sensor state, estimate
position/velocity/yaw rate (thesis §4.2-4.3), check health, let the current mode decide the actuator
demand (L2+ guidance in Auto and Return, §4.4), and return the actuator frames. No clock, no I/O.
"""
from __future__ import annotations

import math
from typing import Sequence

import can

from autopilot.actuators import THROTTLE_FULL_SCALE, UNSENT, ActuatorOutput, rudder_calibration_frame
from autopilot.api import (
    ActiveLeg, BatteryState, CommandResult, Event, EventKind, MissionFrame, MissionItem, MissionState, Mode, NodeReport,
    ParameterTable, Refusal, RudderRaw, SubsystemHealth, TokimecGps, VehicleSnapshot,
)
from autopilot.estimation.estimator import Estimate, Estimator, EstimatorSettings
from autopilot.guidance.l2plus import aim_point, lateral_acceleration
from autopilot.guidance.corner_plan import LEG_MARGIN_M, CornerManoeuvre, corner_plan
from autopilot.guidance.rudder import rudder_command
from autopilot.guidance.turns import (anticipated_switch_distance, capture_acceleration, heading_change,
                                      min_turn_radius, port_turn)
from autopilot.guidance.speed import SpeedController
from autopilot.health.faults import ANY_MODE_TRIGGERS, GCS_SILENT, FaultMonitor, HealthLimits
from autopilot.mission.sequencer import Action, ActionKind, MissionSequencer
from autopilot.mission.store import (
    CMD_NAV_RETURN_TO_LAUNCH, CMD_NAV_WAYPOINT, DEFAULT_CAPACITY, GLOBAL_FRAMES, NO_CHANGE, SPEED_TYPE_GROUND,
    Mission,
)
from autopilot.modes.behaviours import NEUTRAL, Demand, make_modes
from autopilot.params import ParameterStore
from autopilot.sensing.battery import ACTUATOR_BANK
from autopilot.sensing.sensor_state import GNSS_MODE_2D, GNSS_MODE_3D, NEVER, SUBSYSTEMS, SensorState
from canbus.frames import BusDecoder
from mavlink_dialect.enums import (MAV_SEVERITY_CRITICAL as SEVERITY_CRITICAL, MAV_SEVERITY_EMERGENCY as SEVERITY_EMERGENCY,
                                   MAV_SEVERITY_INFO as SEVERITY_INFO, MAV_SEVERITY_NOTICE as SEVERITY_NOTICE,
                                   MAV_SEVERITY_WARNING as SEVERITY_WARNING)

NOMINAL_DT = 0.01
# Fault triggers are evaluated at 20 Hz (all their thresholds are >= 0.5 s; an e-stop request acts at
# once), which adds at most 0.05 s to each documented detection time.
HEALTH_PERIOD_S = 0.05
MAX_DT = 0.1        # a longer gap (a stalled shell) is integrated as this, not extrapolated blindly
# Planned corners (guidance/corner_plan.py) are looked up within this distance of the corner and start
# only from steady tracking.
CORNER_LOOKOUT_M = 40.0
CORNER_MAX_OFFSET_M = 2.0
CORNER_MAX_COURSE_OFFSET = math.radians(15.0)
STATION_DRIFT_FACTOR = 2.0   # Guided keeps station within this many WP_SWITCH_DIST of its point
_MISSION_UNDER_WAY = frozenset({MissionState.ACTIVE, MissionState.PAUSED, MissionState.COMPLETE})
# GCS_LOSS_ACTION values (params.py)
LINK_LOSS_CARRY_ON, LINK_LOSS_FAULT, LINK_LOSS_HOLD, LINK_LOSS_RETURN = 0, 1, 2, 3
WAITING_FOR_GPS = "waiting for GPS"


def item_number(seq: int) -> int:
    """How operators count mission items in texts: from 1, as QGC's Plan view and Mission Planner number
    them (their item 0 is home), whatever the MAVLink identity's sequence numbers are."""
    return seq + 1


class _Gains:
    """The parameters the step uses, copied into attributes whenever the table changes (speed)."""

    def __init__(self, params: ParameterTable) -> None:
        g = params.get
        self.wheelbase = g("WHEELBASE")
        self.t_star, self.m_star = g("L2_TSTAR"), g("L2_MSTAR")
        self.tan_intercept = math.tan(math.radians(g("L2_INTERCEPT")))
        self.k_yaw_rate = g("YAW_RATE_K")
        self.max_rudder = math.radians(g("RUDDER_MAX"))
        self.init_point = g("INIT_POINT_DIST")
        self.switch_dist = g("WP_SWITCH_DIST")
        self.anticipate = g("WP_ANTICIPATE") >= 0.5
        self.turn_lead = g("TURN_LEAD")
        self.capture_time = g("TURN_CAPTURE")
        self.min_turn_radius = min_turn_radius(self.wheelbase, self.max_rudder)
        # the tabled plans use the full +-45 deg of the rudder
        self.corner_plans = g("CORNER_PLAN") >= 0.5 and self.max_rudder >= math.radians(45.0) - 1e-9
        self.corner_lead = g("CORNER_LEAD")
        self.loop = g("MIS_END_ACTION") >= 0.5
        self.mission_throttle = g("MIS_THROTTLE")
        self.spd_kp, self.spd_ki, self.spd_ff, self.spd_max = g("SPD_KP"), g("SPD_KI"), g("SPD_FF"), g("SPD_MAX")
        self.man_timeout = g("MAN_TIMEOUT")
        self.gcs_loss_action = int(g("GCS_LOSS_ACTION"))
        self.limits = HealthLimits(
            sensor_timeout=g("SENSOR_TIMEOUT"), node_timeout=g("NODE_TIMEOUT"),
            gps_bad_timeout=g("GPS_BAD_TIMEOUT"), gcs_timeout=g("GCS_TIMEOUT"), stall_time=g("STALL_TIME"),
            stall_rudder_error=math.radians(g("STALL_RUD_ERR")), stall_prop_rpm=g("STALL_PROP_RPM"))
        self.estimation = EstimatorSettings(
            lever_arm=g("LEVER_ARM_EN") >= 0.5, antenna_x=g("GPS_OFFSET_X"), antenna_y=g("GPS_OFFSET_Y"),
            imu_cutoff_hz=g("IMU_LPF_HZ"), gps_bad_timeout=g("GPS_BAD_TIMEOUT"),
            startup_fixes=int(g("GPS_STARTUP_FIX")), slew_limit_mps=g("GPS_SLEW_LIMIT"))
        self.goto_max_dist = g("GOTO_MAX_DIST")


class AutopilotCore:
    """SeaSlug onboard brain as a plain object stepped with explicit time."""

    def __init__(self, params: ParameterTable | None = None, *, mission_capacity: int = DEFAULT_CAPACITY) -> None:
        self.params: ParameterTable = params if params is not None else ParameterStore()
        self.events: list[Event] = []
        self.estimator = Estimator(self._event)
        self._gains_revision = None
        self._refresh_gains()
        self.mission = Mission(mission_capacity, min_spacing=lambda: self.params.get("WP_SWITCH_DIST"),
                               guard=self._mission_change_guard, max_speed=lambda: self.params.get("SPD_MAX"))
        self.decoder = BusDecoder()
        self.sensors = SensorState()
        self.speed_controller = SpeedController()
        self.faults = FaultMonitor()
        self.sequencer = MissionSequencer()
        self.output = ActuatorOutput()
        self.modes = make_modes()
        self.mode = self.modes[Mode.MANUAL]
        self.t = 0.0
        self._started = False
        # inputs from the ground station
        self.gcs_last_t: float | None = None   # None: no ground station heard yet, none to lose
        self.manual_rudder = self.manual_throttle = 0.0
        self.manual_t = -math.inf
        self.estop_latched = False
        self.armed = True
        # guidance outputs
        self.aim = (math.nan, math.nan)
        self.steer_leg: tuple[float, float, float, float] | None = None  # wp0 n, e, wp1 n, e being followed
        self.crosstrack = math.nan
        self.distance_to_wp = math.nan
        self.target_bearing = math.nan
        self.a_cmd = 0.0
        self.aim_behind = False
        self.capture_until = -math.inf  # until then the turn onto the new leg is captured (turns.py)
        self.corner: CornerManoeuvre | None = None  # a planned corner being flown (corner_plan.py)
        self.rudder_cmd: float | None = None
        self.throttle_cmd: float | None = None
        self.speed_setpoint: float | None = None              # m/s; None: the mission throttle, fixed
        self.speed_over_ground = False
        self.mission_throttle_override: float | None = None   # a mission item's throttle, replacing the parameter's
        self.return_leg: tuple[float, float, float, float] | None = None
        self.goto_target: tuple[float, float] | None = None
        self.goto_origin = (math.nan, math.nan)
        self.goto_arrived = False
        self.next_start_seq: int | None = None   # a waypoint chosen to start the next Auto from
        self.sequence_revision = -1              # the mission revision the sequencer was started on
        self.mission_interrupted = False         # Auto was left with the mission under way
        # health
        self.active_triggers: frozenset[str] = frozenset()
        self.fault_reasons: tuple[str, ...] = ()
        self.rc_override = False
        # mission progress as reported: the item it is at, whether it is finished, for which upload
        self.mission_seq = -1
        self.mission_complete = False
        self.mission_returning = False  # in Return because the mission's RTL item asked for it
        self._progress_revision = -1
        self._pending: list[can.Message] = []
        self._next_health_t = -math.inf

    # ------------------------------------------------------------------ the step
    def step(self, t: float, frames: Sequence[can.Message]) -> list[can.Message]:
        dt = t - self.t if self._started else NOMINAL_DT
        dt = MAX_DT if dt > MAX_DT else (0.0 if dt < 0.0 else dt)
        self.t, self._started = t, True
        revision = getattr(self.params, "revision", None)
        if revision is None or revision != self._gains_revision:  # gains are copied only when a parameter changed
            self._refresh_gains()
        news = self.sensors.apply_frames(t, frames, self.decoder.decode)
        self.estimator.step(t, dt, self.sensors, news)
        if t >= self._next_health_t:
            self._next_health_t = t + HEALTH_PERIOD_S
            self._check_health(t)
        rc_manual = self.sensors.rc_manual(t, self._g.limits.node_timeout)
        if rc_manual != self.rc_override:
            self._change_rc_override(t, rc_manual)
        demand = self.mode.update(self, t)
        if not self.armed and self.mode.mode is not Mode.FAULT:
            demand = NEUTRAL
        self.rudder_cmd, self.throttle_cmd = demand.rudder, demand.throttle
        out, self._pending = self._pending, []
        if not self.rc_override:
            self.output.frames(t, demand.rudder, demand.throttle, out)
        return out

    def _refresh_gains(self) -> None:
        self._g = _Gains(self.params)
        self._gains_revision = getattr(self.params, "revision", None)
        self.estimator.configure(self._g.estimation)

    @property
    def est(self) -> Estimate:
        """The latest estimate (the last step's, or as a request since has moved the frame or home)."""
        return self.estimator.estimate

    # ------------------------------------------------------------------ health, faults, RC override
    def _check_health(self, t: float) -> None:
        # During RC override the actuators follow the RC node, not our (unsent) orders: no lag check then.
        ours = not self.rc_override
        triggers = self.faults.triggers(t, self.sensors, self._g.limits, self.est.last_fix_t, self.gcs_last_t,
                                        self.estop_latched, self.rudder_cmd if ours else None,
                                        self.throttle_cmd if ours else None)
        link_loss_faults = self._g.gcs_loss_action == LINK_LOSS_FAULT
        if triggers != self.active_triggers:
            for name in sorted(triggers - self.active_triggers):
                if name == GCS_SILENT and not link_loss_faults:
                    self._link_lost(t)
                    continue
                # critical only where it stops the boat; e.g. "prop lost" in Manual is not
                faults_now = self.mode.is_autopilot_mode or name in ANY_MODE_TRIGGERS
                self._event(t, EventKind.FAULT_TRIGGERED, f"Fault trigger: {name}",
                            SEVERITY_CRITICAL if faults_now else SEVERITY_WARNING, trigger=name)
            for name in sorted(self.active_triggers - triggers):
                text = "Ground station heard again" if name == GCS_SILENT and not link_loss_faults \
                    else f"Fault cleared: {name}"
                self._event(t, EventKind.FAULT_CLEARED, text, SEVERITY_NOTICE, trigger=name)
            self.active_triggers = triggers
        if self.mode.mode is Mode.FAULT or not triggers:
            return
        causes = triggers if self.mode.is_autopilot_mode else triggers & ANY_MODE_TRIGGERS
        if not link_loss_faults:
            causes = causes - {GCS_SILENT}
        if causes:
            self.fault_reasons = tuple(sorted(causes))
            self._switch_mode(t, Mode.FAULT, f"Fault: {', '.join(self.fault_reasons)}", SEVERITY_EMERGENCY)

    def _link_lost(self, t: float) -> None:
        """GCS_LOSS_ACTION other than Fault: carry on, hold or return (ArduPilot Rover's GCS failsafe,
        which also leaves a boat alone that is already holding or returning)."""
        action = self._g.gcs_loss_action
        lost = f"Ground station silent {self._g.limits.gcs_timeout:g} s"
        if action == LINK_LOSS_CARRY_ON or self.mode.mode in (Mode.HOLD, Mode.RETURN, Mode.FAULT):
            self._event(t, EventKind.FAULT_TRIGGERED, f"{lost}: carrying on in {self.mode.mode.value}",
                        SEVERITY_WARNING, trigger=GCS_SILENT)
            return
        self._event(t, EventKind.FAULT_TRIGGERED, lost, SEVERITY_WARNING, trigger=GCS_SILENT)
        if action == LINK_LOSS_RETURN:
            going = self._switch_mode(t, Mode.RETURN, "Ground station lost: returning home", SEVERITY_WARNING)
            if going.accepted:
                return
            self._switch_mode(t, Mode.HOLD, f"Ground station lost: cannot return ({going.reason}); holding",
                              SEVERITY_WARNING)
            return
        self._switch_mode(t, Mode.HOLD, "Ground station lost: holding", SEVERITY_WARNING)

    def _change_rc_override(self, t: float, manual: bool) -> None:
        self.rc_override = manual
        if manual:
            text = "RC override: the RC transmitter drives the actuators"
        else:
            text = "RC released: the autopilot drives the actuators again"
            self.output.forget()  # resend our orders at once
        self._event(t, EventKind.RC_OVERRIDE, text, SEVERITY_WARNING, active=manual)

    # ------------------------------------------------------------------ what modes call (modes.Vehicle)
    def manual_demand(self, t: float) -> Demand:
        if t - self.manual_t > self._g.man_timeout:
            return NEUTRAL
        return Demand(self.manual_rudder * self._g.max_rudder, self.manual_throttle)

    def measured_rudder(self) -> float:
        return self.sensors.rudder_angle_rad

    def readiness(self, t: float) -> str:
        """Why the boat cannot navigate now, arming aside ("" when it can): what a ground station
        shows as not ready and what an Auto refusal says."""
        reasons = []
        missing = self.faults.core_missing(self.sensors, t, self._g.limits.sensor_timeout)
        if self.est.last_fix_t is None:
            reasons.append(WAITING_FOR_GPS)
            missing = [name for name in missing if name != "gps"]
        if missing:
            reasons.append(f"core subsystems not ready: {', '.join(missing)}")
        if self.est.last_fix_t is not None and not self.est.position_fix and "gps" not in missing:
            reasons.append("no GPS position fix")
        blocking = self.active_triggers
        if self._g.gcs_loss_action != LINK_LOSS_FAULT:
            blocking = blocking - {GCS_SILENT}
        if blocking:
            reasons.append(f"fault triggers active: {', '.join(sorted(blocking))}")
        return "; ".join(reasons)

    def auto_readiness(self, t: float, require_armed: bool = True) -> str:
        reason = self.readiness(t)
        if not reason and require_armed and not self.armed:
            reason = "actuators are disabled (disarmed)"
        return reason

    def begin_mission(self, t: float) -> str:
        interrupted, self.mission_interrupted = self.mission_interrupted, False
        if self.sequencer.active and not interrupted:
            return ""   # start_mission began it just before entering Auto
        if interrupted and self.next_start_seq is None and self.sequence_revision == self.mission.revision:
            # A mission left for Hold, Guided or Manual resumes at its current waypoint, on its leg.
            self._apply_actions(t, self.sequencer.jump_to(self.sequencer.current_seq, (self.est.north, self.est.east),
                                                          self._g.loop))
            return ""
        first, self.next_start_seq = self.next_start_seq or 0, None
        self.sequencer.stop()
        return self._start_sequence(t, first)

    def follow_mission(self, t: float) -> Demand:
        if not self.sequencer.active:
            return NEUTRAL
        leg = self.sequencer.leg()
        wp0_n, wp0_e, wp1_n, wp1_e = leg
        demand = self._steer(wp0_n, wp0_e, wp1_n, wp1_e, capture=t < self.capture_until)
        switch_distance: float | None = None   # None: by distance to the waypoint
        if self.corner is None:
            self.corner, wait = self._plan_corner(t, leg)
            if wait:
                switch_distance = 0.0   # the planned corner starts farther on; it switches legs itself
        if self.corner is not None:
            rudder, switch = self.corner.step(t, leg, self.sensors.yaw)
            if rudder is None:
                self.corner = None
            else:
                demand = Demand(rudder, demand.throttle)
                switch_distance = math.inf if switch else 0.0
        if switch_distance is None:
            switch_distance = self._switch_distance(wp0_n, wp0_e, wp1_n, wp1_e)
        actions = self.sequencer.update(self.est.north, self.est.east, switch_distance, self._g.loop)
        if actions:
            if any(action.kind is ActionKind.REACHED for action in actions):
                self.capture_until = t + self._g.capture_time
            self._apply_actions(t, actions)
        return demand

    def _plan_corner(self, t: float, leg: tuple[float, float, float, float]) -> tuple[CornerManoeuvre | None, bool]:
        """(a planned corner starting now, or None; whether to hold off switching until its start).

        A plan starts where its table says (metres before the corner, allowing CORNER_LEAD for the age of
        the position estimate and the rudder's delay), if the boat is then tracking the leg steadily and
        both legs have room for it; otherwise the corner is turned by anticipation and capture.
        """
        g = self._g
        wp0_n, wp0_e, wp1_n, wp1_e = leg
        length = math.hypot(wp1_n - wp0_n, wp1_e - wp0_e)
        if not g.corner_plans or not self.est.position_fix or length < LEG_MARGIN_M:
            return None, False
        t_n, t_e = (wp1_n - wp0_n) / length, (wp1_e - wp0_e) / length
        to_go = (wp1_n - self.est.north) * t_n + (wp1_e - self.est.east) * t_e - self.est.ground_speed * g.corner_lead
        following = self.sequencer.following_waypoint() if to_go <= CORNER_LOOKOUT_M else None
        if following is None:
            return None, False
        plan = corner_plan(port_turn((wp0_n, wp0_e), (wp1_n, wp1_e), following), self.est.ground_speed, g.wheelbase)
        if plan is None or not plan.fits(length, math.hypot(following[0] - wp1_n, following[1] - wp1_e)):
            return None, False
        if to_go > plan.departure_m:
            return None, True
        course_offset = math.remainder(math.atan2(self.est.v_east, self.est.v_north) - math.atan2(t_e, t_n), math.tau)
        if abs(self.crosstrack) > CORNER_MAX_OFFSET_M or abs(course_offset) > CORNER_MAX_COURSE_OFFSET:
            return None, False
        return CornerManoeuvre(plan, t, leg, (wp1_n, wp1_e, following[0], following[1])), False

    def _switch_distance(self, wp0_n: float, wp0_e: float, wp1_n: float, wp1_e: float) -> float:
        """WP_SWITCH_DIST, or farther out where the turn onto the next leg must begin (at most half the leg)."""
        g = self._g
        following = self.sequencer.following_waypoint() if g.anticipate else None
        if following is None:
            return g.switch_dist
        turn = heading_change((wp0_n, wp0_e), (wp1_n, wp1_e), following)
        anticipated = anticipated_switch_distance(turn, self.est.ground_speed, g.min_turn_radius, g.turn_lead)
        return max(g.switch_dist, min(anticipated, 0.5 * math.hypot(wp1_n - wp0_n, wp1_e - wp0_e)))

    def begin_return(self, t: float) -> str:
        if self.est.home is None or self.estimator.frame is None:
            return "no home position"
        home_n, home_e = self.estimator.frame.to_local(*self.est.home)
        self.return_leg = (self.est.north, self.est.east, home_n, home_e)
        self._event(t, EventKind.INFO, "Returning home", SEVERITY_NOTICE)
        return ""

    def follow_return(self, t: float) -> Demand:
        if self.return_leg is None:
            return NEUTRAL
        wp0_n, wp0_e, home_n, home_e = self.return_leg
        if math.hypot(home_n - wp0_n, home_e - wp0_e) < self._g.switch_dist or \
                math.hypot(home_n - self.est.north, home_e - self.est.east) <= self._g.switch_dist:
            if self.mission_returning:
                self.mission_complete = True
                self._event(t, EventKind.MISSION_COMPLETE, "Mission complete: home reached", SEVERITY_INFO,
                            loop=False)
            self._switch_mode(t, Mode.HOLD, "Home reached; holding", SEVERITY_NOTICE)
            return NEUTRAL
        return self._steer(wp0_n, wp0_e, home_n, home_e)

    def follow_guided(self, t: float) -> Demand:
        """Steer to the go-to point; there, keep station: drift with the actuators neutral and go back
        when the boat has drifted twice WP_SWITCH_DIST away (a boat cannot stand still)."""
        if self.goto_target is None:
            return NEUTRAL
        target_n, target_e = self.goto_target
        distance = math.hypot(target_n - self.est.north, target_e - self.est.east)
        if self.goto_arrived:
            if distance <= STATION_DRIFT_FACTOR * self._g.switch_dist:
                return NEUTRAL
            self.goto_arrived = False
            self.goto_origin = (self.est.north, self.est.east)
            self._event(t, EventKind.INFO, f"Drifted {distance:.0f} m from the go-to point; going back",
                        SEVERITY_INFO)
        elif distance <= self._g.switch_dist:
            self.goto_arrived = True
            self.aim = (math.nan, math.nan)
            self.crosstrack = self.a_cmd = 0.0
            self._event(t, EventKind.INFO, "Reached the go-to point; keeping station", SEVERITY_NOTICE)
            return NEUTRAL
        return self._steer(self.goto_origin[0], self.goto_origin[1], target_n, target_e)

    # ------------------------------------------------------------------ guidance (thesis §4.4)
    def _steer(self, wp0_n: float, wp0_e: float, wp1_n: float, wp1_e: float, capture: bool = False) -> Demand:
        """Rudder and throttle for the leg wp0 -> wp1; `capture`: the boat is turning onto it (turns.py)."""
        g = self._g
        self.steer_leg = (wp0_n, wp0_e, wp1_n, wp1_e)
        if not self.est.position_fix:
            self.a_cmd = 0.0
            return Demand(0.0, self._throttle())
        if math.hypot(wp1_n - wp0_n, wp1_e - wp0_e) < 1e-6:
            wp0_n, wp0_e = self.est.north, self.est.east  # degenerate leg: head straight for the target
            if math.hypot(wp1_n - wp0_n, wp1_e - wp0_e) < 1e-6:
                return Demand(0.0, self._throttle())
        aim = aim_point(self.est.north, self.est.east, wp0_n, wp0_e, wp1_n, wp1_e,
                        self.est.ground_speed, g.t_star, g.m_star, g.tan_intercept)
        self.aim = (aim.north, aim.east)
        self.crosstrack = aim.crosstrack
        self.distance_to_wp = math.hypot(wp1_n - self.est.north, wp1_e - self.est.east)
        self.target_bearing = math.atan2(wp1_e - self.est.east, wp1_n - self.est.north)
        self.a_cmd, self.aim_behind = lateral_acceleration(self.est.north, self.est.east, self.est.v_north, self.est.v_east,
                                                           aim.north, aim.east, self.aim_behind)
        if capture and not self.aim_behind:
            length = math.hypot(wp1_n - wp0_n, wp1_e - wp0_e)
            a_capture = capture_acceleration(aim.crosstrack, self.est.v_north, self.est.v_east,
                                             (wp1_n - wp0_n) / length, (wp1_e - wp0_e) / length)
            if abs(a_capture) > abs(self.a_cmd):
                self.a_cmd = a_capture
        water = self.sensors.water_speed_mps
        rudder = rudder_command(self.a_cmd, self.est.yaw_rate, self.est.ground_speed,
                                self.est.ground_speed if math.isnan(water) else water,
                                g.wheelbase, g.k_yaw_rate, g.max_rudder)
        return Demand(rudder, self._throttle())

    def _throttle(self) -> float:
        g = self._g
        if self.speed_setpoint is not None:
            measured = self.est.ground_speed if self.speed_over_ground else self.sensors.water_speed_mps
            return self.speed_controller.throttle(self.speed_setpoint, measured, NOMINAL_DT,
                                                  g.spd_kp, g.spd_ki, g.spd_ff)
        if self.mission_throttle_override is not None:
            return self.mission_throttle_override
        return g.mission_throttle

    # ------------------------------------------------------------------ missions
    def _mission_change_guard(self) -> str:
        if self.mode.is_autopilot_mode:
            return f"the mission cannot change in {self.mode.mode.value} mode"
        return ""

    def _resolve_points(self, items: tuple[MissionItem, ...]) -> list[tuple[float, float] | None]:
        assert self.estimator.frame is not None
        points: list[tuple[float, float] | None] = []
        for item in items:
            if item.command != CMD_NAV_WAYPOINT:
                points.append(None)
            elif item.frame in GLOBAL_FRAMES:
                points.append(self.estimator.frame.to_local(item.x, item.y))
            elif item.frame == MissionFrame.LOCAL_OFFSET_NED:
                points.append((self.est.north + item.x, self.est.east + item.y))
            else:
                points.append((item.x, item.y))
        return points

    def _start_sequence(self, t: float, first_seq: int) -> str:
        items = self.mission.items()
        if not any(item.command in (CMD_NAV_WAYPOINT, CMD_NAV_RETURN_TO_LAUNCH) for item in items[first_seq:]):
            return "the mission has no waypoint to go to"
        if self.estimator.frame is None:
            return "no GPS position fix yet"
        if self.est.home is not None:
            self.estimator.reorigin(*self.est.home, self.sensors.yaw)  # local frame and LOCAL_NED items are relative to home
        points = self._resolve_points(items)
        self.speed_setpoint = None
        self.mission_throttle_override = None
        self.speed_controller.reset()
        self.capture_until = -math.inf
        self.corner = None
        self.mission_complete = self.mission_returning = False
        self._progress_revision = self.mission.revision
        actions = self.sequencer.start(items, points, (self.est.north, self.est.east), first_seq, self._g.loop,
                                       self._g.init_point)
        self.sequence_revision = self.mission.revision
        self.mission_interrupted = False
        self._apply_actions(t, actions)
        return ""

    def _apply_actions(self, t: float, actions: list[Action]) -> None:
        for action in actions:
            if action.kind in (ActionKind.CURRENT, ActionKind.RETURN):
                self.mission_seq = action.seq
            if action.kind is ActionKind.CURRENT:
                self._event(t, EventKind.MISSION_CURRENT, f"Heading to waypoint {item_number(action.seq)}", SEVERITY_INFO,
                            seq=action.seq)
            elif action.kind is ActionKind.REACHED:
                self._event(t, EventKind.WAYPOINT_REACHED, f"Reached waypoint {item_number(action.seq)}", SEVERITY_INFO,
                            seq=action.seq)
            elif action.kind is ActionKind.SPEED:
                self._apply_speed_item(t, action.item)
            elif action.kind is ActionKind.RETURN:
                going = self._switch_mode(t, Mode.RETURN, f"Mission item {item_number(action.seq)}: return to launch",
                                          SEVERITY_NOTICE)
                self.mission_returning = going.accepted
                if not going.accepted:
                    self._switch_mode(t, Mode.HOLD, f"Mission item {item_number(action.seq)}: cannot return "
                                      f"({going.reason}); holding", SEVERITY_WARNING)
            elif action.kind is ActionKind.COMPLETE:
                if action.loop:
                    self._event(t, EventKind.MISSION_COMPLETE, "Mission complete; starting over", SEVERITY_INFO,
                                loop=True)
                else:
                    self.mission_complete = True
                    self._event(t, EventKind.MISSION_COMPLETE, "Mission complete; holding", SEVERITY_INFO, loop=False)
                    self._switch_mode(t, Mode.HOLD, "Mission complete", SEVERITY_INFO)

    def _apply_speed_item(self, t: float, item: MissionItem) -> None:
        if item.param2 != NO_CHANGE:
            self._set_speed_setpoint(item.param2, item.param1 == SPEED_TYPE_GROUND)
        if item.param3 != NO_CHANGE:
            self.mission_throttle_override = item.param3 / 100.0
            self.speed_setpoint = None
        self._event(t, EventKind.INFO, f"Mission item {item_number(item.seq)}: speed {item.param2:g} m/s, "
                    f"throttle {item.param3:g} %", SEVERITY_INFO, seq=item.seq)

    def _set_speed_setpoint(self, speed: float, ground: bool) -> None:
        if self.speed_setpoint != speed or self.speed_over_ground != ground:
            self.speed_controller.reset()
        self.speed_setpoint, self.speed_over_ground = speed, ground

    # ------------------------------------------------------------------ modes
    def _switch_mode(self, t: float, mode: Mode, text: str, severity: int = SEVERITY_INFO) -> CommandResult:
        new = self.modes[mode]
        result = new.enter(self, t)
        if not result.accepted:
            return result
        old = self.mode
        old.exit(self, t)
        if old.mode is Mode.AUTO and mode is not Mode.AUTO:
            self.corner = None
            self.mission_interrupted = self.sequencer.active
        if old.mode is Mode.GUIDED and mode is not Mode.GUIDED:
            self.goto_target = None
        if old.mode is Mode.RETURN:
            self.mission_returning = False
        if old.is_autopilot_mode and not new.is_autopilot_mode:
            self.aim = (math.nan, math.nan)
            self.steer_leg = None
            self.crosstrack = self.distance_to_wp = self.target_bearing = math.nan
            self.a_cmd = 0.0
        self.mode = new
        self.output.forget()  # the new mode's first orders go out at once
        self._event(t, EventKind.MODE_CHANGED, text, severity, mode=mode.value, previous=old.mode.value)
        return result

    # ------------------------------------------------------------------ VehicleCore requests
    def request_mode(self, t: float, mode: Mode) -> CommandResult:
        if mode is self.mode.mode:
            return CommandResult.ok()
        if mode is Mode.FAULT:
            return self._refuse(t, Refusal.DENIED, "Fault is entered by the autopilot, not requested")
        if self.mode.mode is Mode.FAULT and mode is not Mode.MANUAL:
            return self._refuse(t, Refusal.DENIED, "leave Fault by switching to Manual first")
        leaving_fault = self.mode.mode is Mode.FAULT
        result = self._switch_mode(t, mode, f"Mode {mode.value}")
        if not result.accepted:
            return self._refuse(t, result.refusal, result.reason)
        if leaving_fault:
            self.fault_reasons = ()
            self.estop_latched = False
            self.armed = True
            self.output.request_drive_fault_clear()  # a stalled drive latches its fault
        return result

    def start_mission(self, t: float, first_seq: int = 0, resume: bool = False) -> CommandResult:
        """Start at `first_seq`; with `resume`, a mission left for Hold, Guided or Manual goes on at its
        current waypoint instead (ArduPilot's MISSION_START with MIS_RESTART 0, what QGC's button sends)."""
        if resume and self.mode.mode is not Mode.AUTO and self.mission_interrupted and self.next_start_seq is None \
                and self.sequence_revision == self.mission.revision:
            result = self._switch_mode(t, Mode.AUTO, "Mode auto (mission resumed)")
            return result if result.accepted else self._refuse(t, result.refusal, result.reason)
        items = self.mission.items()
        if not 0 <= first_seq < max(len(items), 1) or not items:
            return self._refuse(t, Refusal.INVALID, f"no mission item {first_seq} (mission has {len(items)})")
        if self.mode.mode is Mode.FAULT:
            return self._refuse(t, Refusal.DENIED, "leave Fault by switching to Manual first")
        reason = self.auto_readiness(t)
        if reason:
            return self._refuse(t, Refusal.TEMPORARILY_REJECTED, reason)
        self.next_start_seq = None
        if self.mode.mode is Mode.AUTO:
            reason = self._start_sequence(t, first_seq)
            return self._refuse(t, Refusal.TEMPORARILY_REJECTED, reason) if reason else CommandResult.ok()
        self.sequencer.stop()
        reason = self._start_sequence(t, first_seq)
        if reason:
            return self._refuse(t, Refusal.TEMPORARILY_REJECTED, reason)
        result = self._switch_mode(t, Mode.AUTO, "Mode auto (mission start)")
        if not result.accepted:
            self.sequencer.stop()
            return self._refuse(t, result.refusal, result.reason)
        return result

    def set_current_waypoint(self, t: float, seq: int) -> CommandResult:
        items = self.mission.items()
        if not 0 <= seq < len(items):
            return self._refuse(t, Refusal.INVALID, f"no mission item {seq} (mission has {len(items)})")
        if self.sequencer.active and self.mode.mode is Mode.AUTO:
            self._apply_actions(t, self.sequencer.jump_to(seq, (self.est.north, self.est.east), self._g.loop))
        else:
            self.next_start_seq = seq  # used when Auto is next entered
            self._event(t, EventKind.MISSION_CURRENT, f"Waypoint {item_number(seq)} will be first", SEVERITY_INFO, seq=seq)
        return CommandResult.ok()

    def set_manual_input(self, t: float, rudder: float, throttle: float) -> CommandResult:
        for name, value in (("rudder", rudder), ("throttle", throttle)):
            if not isinstance(value, (int, float)) or not math.isfinite(value) or not -1.0 <= value <= 1.0:
                return self._refuse(t, Refusal.INVALID, f"manual {name} {value!r} outside -1..1")
        self.manual_rudder, self.manual_throttle, self.manual_t = float(rudder), float(throttle), t
        return CommandResult.ok()

    def note_gcs_heartbeat(self, t: float) -> None:
        self.gcs_last_t = t

    def set_actuators_enabled(self, t: float, enabled: bool) -> CommandResult:
        if enabled == self.armed:
            return CommandResult.ok()
        if enabled and self.mode.mode is Mode.FAULT:
            return self._refuse(t, Refusal.DENIED, "leave Fault by switching to Manual first")
        self.armed = enabled
        self._event(t, EventKind.INFO, "Actuators enabled" if enabled else "Actuators disabled", SEVERITY_NOTICE)
        if not enabled and self.mode.is_autopilot_mode:
            self._switch_mode(t, Mode.HOLD, "Disarmed: holding", SEVERITY_NOTICE)
        return CommandResult.ok()

    def emergency_stop(self, t: float) -> CommandResult:
        self.estop_latched = True
        self._check_health(t)
        if self.mode.mode is not Mode.FAULT:
            self.fault_reasons = ("emergency stop",)
            self._switch_mode(t, Mode.FAULT, "Fault: emergency stop", SEVERITY_EMERGENCY)
        return CommandResult.ok()

    def set_speed(self, t: float, speed_mps: float, ground: bool = False) -> CommandResult:
        if not isinstance(speed_mps, (int, float)) or math.isnan(speed_mps) or speed_mps <= 0.0:
            self.speed_setpoint = None
            self._event(t, EventKind.INFO, "Speed control off: fixed mission throttle", SEVERITY_INFO)
            return CommandResult.ok()
        if not math.isfinite(speed_mps) or speed_mps > self._g.spd_max:
            return self._refuse(t, Refusal.INVALID, f"speed {speed_mps} m/s above SPD_MAX {self._g.spd_max:g}")
        self._set_speed_setpoint(float(speed_mps), ground)
        self._event(t, EventKind.INFO, f"Speed setpoint {speed_mps:g} m/s "
                    f"({'ground' if ground else 'water'})", SEVERITY_INFO)
        return CommandResult.ok()

    def set_home(self, t: float, lat_deg: float | None, lon_deg: float | None) -> CommandResult:
        if lat_deg is None and lon_deg is None:
            if not self.est.position_fix or self.estimator.frame is None:
                return self._refuse(t, Refusal.TEMPORARILY_REJECTED, "no GPS position fix to use as home")
            lat_deg, lon_deg = self.estimator.frame.to_global(self.est.north, self.est.east)
        elif lat_deg is None or lon_deg is None:
            return self._refuse(t, Refusal.INVALID, "home needs both latitude and longitude")
        if not (math.isfinite(lat_deg) and math.isfinite(lon_deg)) or abs(lat_deg) > 90 or abs(lon_deg) > 180 \
                or (lat_deg == 0.0 and lon_deg == 0.0):
            return self._refuse(t, Refusal.INVALID, f"home {lat_deg}, {lon_deg} is not a valid position")
        self.estimator.set_home(float(lat_deg), float(lon_deg))
        self._event(t, EventKind.INFO, f"Home set to {lat_deg:.7f}, {lon_deg:.7f}", SEVERITY_INFO)
        return CommandResult.ok()

    def reposition(self, t: float, lat_deg: float, lon_deg: float) -> CommandResult:
        if not (isinstance(lat_deg, (int, float)) and isinstance(lon_deg, (int, float))) or \
                not (math.isfinite(lat_deg) and math.isfinite(lon_deg)) or abs(lat_deg) > 90 or abs(lon_deg) > 180:
            return self._refuse(t, Refusal.INVALID, f"reposition target {lat_deg}, {lon_deg} is not a position")
        if self.mode.mode is Mode.FAULT:
            return self._refuse(t, Refusal.DENIED, "leave Fault by switching to Manual first")
        reason = self.auto_readiness(t)
        if reason:
            return self._refuse(t, Refusal.TEMPORARILY_REJECTED, reason)
        target = self.estimator.frame.to_local(lat_deg, lon_deg)
        distance = math.hypot(target[0] - self.est.north, target[1] - self.est.east)
        if distance > self._g.goto_max_dist:
            return self._refuse(t, Refusal.DENIED, f"go-to point is {distance:.0f} m away, farther than "
                                f"GOTO_MAX_DIST {self._g.goto_max_dist:g} m")
        if self.mode.mode is not Mode.GUIDED:
            result = self._switch_mode(t, Mode.GUIDED, "Mode guided (go to)")
            if not result.accepted:
                return self._refuse(t, result.refusal, result.reason)
        self.goto_target, self.goto_origin, self.goto_arrived = target, (self.est.north, self.est.east), False
        self._event(t, EventKind.INFO, f"Going to {lat_deg:.7f}, {lon_deg:.7f} ({distance:.0f} m), "
                    "then keeping station", SEVERITY_INFO)
        return CommandResult.ok()

    def start_rudder_calibration(self, t: float) -> CommandResult:
        if self.mode.is_autopilot_mode:
            return self._refuse(t, Refusal.DENIED, f"rudder calibration is refused in {self.mode.mode.value} mode")
        if self.rc_override:
            return self._refuse(t, Refusal.TEMPORARILY_REJECTED, "the RC transmitter drives the actuators")
        self._pending.append(rudder_calibration_frame())
        self._event(t, EventKind.INFO, "Rudder calibration started", SEVERITY_NOTICE)
        return CommandResult.ok()

    # ------------------------------------------------------------------ reporting
    def drain_events(self) -> list[Event]:
        events, self.events = self.events, []
        return events

    def _event(self, t: float, kind: EventKind, text: str, severity: int = SEVERITY_INFO, **data) -> None:
        self.events.append(Event(t, kind, text, severity, data))

    def _refuse(self, t: float, refusal: Refusal | None, reason: str) -> CommandResult:
        self._event(t, EventKind.REFUSAL, reason, SEVERITY_WARNING)
        return CommandResult.refused(refusal or Refusal.DENIED, reason)

    def snapshot(self) -> VehicleSnapshot:
        s, t, g = self.sensors, self.t, self._g
        timeout = g.limits.sensor_timeout
        if self.estimator.frame is not None and not math.isnan(self.est.north):
            lat, lon = self.estimator.frame.to_global(self.est.north, self.est.east)
        else:
            lat = lon = math.nan
        mission_state = self._mission_state()
        fix_type = 3 if s.gnss_mode == GNSS_MODE_3D else 2 if s.gnss_mode == GNSS_MODE_2D else 0
        rates = (s.rate_x, s.rate_y, s.rate_z)
        batteries = (BatteryState("actuators", s.battery_v, s.battery_a,
                                  ACTUATOR_BANK.state_of_charge(s.battery_v, s.battery_a)),) \
            if not math.isnan(s.battery_v) else ()
        return VehicleSnapshot(
            t=t, mode=self.mode.mode, actuators_enabled=self.armed and self.mode.actuators_live,
            fault_reasons=self.fault_reasons if self.mode.mode is Mode.FAULT else (),
            rc_override=self.rc_override, lat_deg=lat, lon_deg=lon, north_m=self.est.north, east_m=self.est.east,
            position_fix=self.est.position_fix, gps_fix_type=fix_type, satellites=s.satellites, hdop=s.hdop,
            heading_rad=s.yaw, roll_rad=s.roll, pitch_rad=s.pitch, yaw_rate_rps=self.est.yaw_rate,
            body_rates_rps=rates, course_rad=self.est.course, ground_speed_mps=self.est.ground_speed,
            water_speed_mps=s.water_speed_mps, rudder_angle_rad=s.rudder_angle_rad,
            rudder_command_rad=self.rudder_cmd if self.rudder_cmd is not None else math.nan,
            throttle_command=self.throttle_cmd if self.throttle_cmd is not None else 0.0,
            prop_rpm=s.prop_rpm, home=self.est.home, mission_current=self.sequencer.current_seq,
            mission_count=len(self.mission.items()), crosstrack_m=self.crosstrack,
            distance_to_waypoint_m=self.distance_to_wp, target_bearing_rad=self.target_bearing,
            aim_point_ne=self.aim, lateral_accel_cmd=self.a_cmd,
            speed_setpoint_mps=math.nan if self.speed_setpoint is None else self.speed_setpoint,
            health={name: SubsystemHealth(s.enabled(name, t, timeout), s.active(name, t, timeout))
                    for name in SUBSYSTEMS},
            batteries=batteries, wind_speed_mps=s.wind_speed_mps, wind_direction_rad=s.wind_dir_rad,
            water_depth_m=s.water_depth_m, water_temp_c=s.water_temp_c,
            gps_unix_time_us=s.gps_time_us + round((t - s.gps_time_t) * 1e6) if s.gps_time_us else 0,
            gps_new_data=(1 if s.gps_fix_t == t else 0) | (2 if s.gps_vel_t == t else 0)
            | (4 if s.gps_dop_t == t else 0),
            active_leg=self._active_leg(), active_faults=tuple(sorted(self.active_triggers)),
            nodes={node: NodeReport(n.status, n.errors, n.cpu_load, n.temperature, n.voltage, n.t,
                                    t - n.t <= g.limits.node_timeout) for node, n in s.nodes.items()},
            rudder_raw=_rudder_raw(s.rudder_details), accel_mps2=(s.accel_x, s.accel_y, s.accel_z),
            tokimec_gps=TokimecGps(s.tok_lat, s.tok_lon, s.tok_est_lat, s.tok_est_lon, s.tok_course, s.tok_speed,
                                   s.tok_mag_bearing, s.tok_status) if s.tok_gps_t != NEVER else None,
            solar_voltage_v=s.solar_v, solar_current_a=s.solar_a, air_temp_c=s.air_temp_c,
            air_pressure_pa=s.air_pressure_pa, air_humidity_pct=s.air_humidity_ratio * 100.0,
            drive_throttle=self._drive_throttle(), not_ready=self.readiness(t),
            mission_state=mission_state,
            mission_seq=self.mission_seq if mission_state in _MISSION_UNDER_WAY else self.next_start_seq or 0,
        )

    def _mission_state(self) -> MissionState:
        if not self.mission.items():
            return MissionState.NO_MISSION
        if self._progress_revision != self.mission.revision:
            return MissionState.NOT_STARTED   # this upload never ran
        if self.mission_complete:
            return MissionState.COMPLETE
        following = self.mode.mode is Mode.AUTO and self.sequencer.active
        if following or self.mission_returning:
            return MissionState.ACTIVE
        return MissionState.PAUSED

    def _active_leg(self) -> ActiveLeg | None:
        if self.steer_leg is None or self.estimator.frame is None:
            return None
        from_n, from_e, to_n, to_e = self.steer_leg
        return ActiveLeg(from_n, from_e, to_n, to_e, *self.estimator.frame.to_global(from_n, from_e),
                         *self.estimator.frame.to_global(to_n, to_e))

    def _drive_throttle(self) -> float:
        """What the ACS300 was last ordered: by the RC node while it overrides, else by this core."""
        if self.rc_override:
            return self.sensors.rc_throttle_raw / THROTTLE_FULL_SCALE
        counts = self.output.throttle_counts
        return math.nan if counts == UNSENT else counts / THROTTLE_FULL_SCALE


def _rudder_raw(fields: dict | None) -> RudderRaw | None:
    if fields is None:
        return None
    return RudderRaw(int(fields["pot_adc"]), int(fields["port_limit_adc"]), int(fields["starboard_limit_adc"]),
                     bool(fields["port_limit_hit"]), bool(fields["starboard_limit_hit"]), bool(fields["enabled"]),
                     bool(fields["calibrated"]), bool(fields["calibrating"]))
