<?xml version="1.0"?>
<!--
  SeaSlug MAVLink dialect: the thesis-era messages of Susurrus/Autoboat Code/Libs/MAVLink/seaslug.xml,
  moved from ids 150-182 (ardupilotmega's range: MAVSDK silently drops a foreign message on a taken
  id) to 42000 + the thesis id, so RUDDER_RAW 150 becomes 42150 and so on. Names and fields are the
  thesis ones, except:
  - RADIO is SEASLUG_RADIO (ardupilotmega defines RADIO; the legacy 3DR radio status is kept for old logs),
  - MAIN_POWER carries the six readings the firmware sent (electronics, actuator and solar V/I),
  - CONTROLLER_DATA is version 2: floats in SI for every control-tick quantity the datalogger records.
-->
<mavlink>
  <include>common.xml</include>
  <!-- development.xml: AVAILABLE_MODES / CURRENT_MODE (standard modes) are still there in pymavlink 2.4 -->
  <include>development.xml</include>
  <version>3</version>
  <dialect>0</dialect>
  <enums>
    <enum name="SEASLUG_MODE">
      <description>SeaSlug autopilot mode, as logged in CONTROLLER_DATA.mode.</description>
      <entry value="0" name="SEASLUG_MODE_MANUAL"><description>Rudder and throttle from the ground station or RC.</description></entry>
      <entry value="1" name="SEASLUG_MODE_HOLD"><description>Throttle neutral, rudder centred; the boat drifts.</description></entry>
      <entry value="2" name="SEASLUG_MODE_AUTO"><description>Follow the mission with the onboard controller.</description></entry>
      <entry value="3" name="SEASLUG_MODE_RETURN"><description>Return to the launch point (return-to-base protocol).</description></entry>
      <entry value="4" name="SEASLUG_MODE_FAULT"><description>A fault stopped autonomous control; actuators neutral.</description></entry>
      <entry value="5" name="SEASLUG_MODE_GUIDED"><description>Go to a point named by the ground station, then keep station there.</description></entry>
      <entry value="6" name="SEASLUG_MODE_LOITER"><description>Keep station within a radius of a point, bow into the estimated current.</description></entry>
    </enum>
    <enum name="SEASLUG_GPS_NEW_DATA" bitmask="true">
      <description>Which GPS quantities were new on this control tick (thesis newData bitfield).</description>
      <entry value="1" name="SEASLUG_GPS_NEW_DATA_POSITION"><description>New position.</description></entry>
      <entry value="2" name="SEASLUG_GPS_NEW_DATA_VELOCITY"><description>New velocity (SOG/COG).</description></entry>
      <entry value="4" name="SEASLUG_GPS_NEW_DATA_DOP"><description>New dilution of precision.</description></entry>
    </enum>
  </enums>
  <messages>
    <!-- 421xx: actuators -->
    <message id="42150" name="RUDDER_RAW">
      <description>This message encodes all of the raw rudder sensor data from the USV.</description>
      <field type="uint16_t" name="raw_position">The raw data from the position sensor, generally a potentiometer.</field>
      <field type="uint8_t" name="port_limit">Status of the rudder limit sensor, port side. 0 indicates off and 1 indicates that the limit is hit. If this sensor is inactive set to 0xFF.</field>
      <field type="uint8_t" name="center_limit">Status of the rudder limit sensor, center. 0 indicates off and 1 indicates that the limit is hit. If this sensor is inactive set to 0xFF.</field>
      <field type="uint8_t" name="starboard_limit">Status of the rudder limit sensor, starboard side. 0 indicates off and 1 indicates that the limit is hit. If this sensor is inactive set to 0xFF.</field>
      <field type="uint16_t" name="port_limit_val">Holds the raw value that indicates the port limit in ADC units. Used for mapping the raw ADC values into real units.</field>
      <field type="uint16_t" name="starboard_limit_val">Holds the raw value that indicates the starboard limit in ADC units. Used for mapping the raw ADC values into real units.</field>
    </message>
    <!-- 4216x: environment / physical sensors -->
    <message id="42160" name="WSO100">
      <description>Returns the raw wind/air sensor values from the WSO100.</description>
      <field type="float" name="speed" units="m/s">Wind speed in m/s.</field>
      <field type="float" name="direction" units="rad">Wind direction in rads east from north.</field>
      <field type="float" name="temperature" units="degC">Air temperature in degrees Celsius.</field>
      <field type="float" name="pressure" units="kPa">Air pressure in kilopascals (the thesis text said Pa; the firmware sent kPa).</field>
      <field type="float" name="humidity" units="%">Air humidity in %.</field>
    </message>
    <message id="42161" name="DST800">
      <description>Water-related measurements from the DST800.</description>
      <field type="float" name="speed" units="m/s">Water speed in m/s.</field>
      <field type="float" name="temperature" units="degC">Water temperature in degrees Celsius.</field>
      <field type="float" name="depth" units="m">Water depth in m (DST800 range is 100m). Invalid measurements are 0.0.</field>
    </message>
    <message id="42162" name="REVO_GS">
      <description>Attitude measurements from the Revolution GS compass.</description>
      <field type="float" name="heading" units="deg">Heading in degrees eastward from north</field>
      <field type="uint8_t" name="mag_status">Magnetometer status</field>
      <field type="float" name="pitch" units="deg">Pitch angle in degrees.</field>
      <field type="uint8_t" name="pitch_status">Pitch status</field>
      <field type="float" name="roll" units="deg">Roll angle in degrees.</field>
      <field type="uint8_t" name="roll_status">Roll status</field>
      <field type="float" name="dip" units="deg">Dip angle in degrees.</field>
      <field type="uint16_t" name="mag_horiz_comp">Horizontal component of the earth's magnetic field.</field>
    </message>
    <message id="42163" name="GPS200">
      <description>Various interesting fields from the GPS200 CAN stream.</description>
      <field type="float" name="magnetic_variation" units="deg">Magnetic variation for the current GPS location. In units of degrees.</field>
    </message>
    <message id="42164" name="DSP3000">
      <description>The z rotation rate as reported by the KVH DSP-3000 gyro.</description>
      <field type="float" name="z_rate" units="deg/s">Z-axis rotation rate in degrees/s, clockwise positive.</field>
    </message>
    <message id="42165" name="TOKIMEC">
      <description>Attitude measurements from the Tokimec WSAS-2GM IMU (raw integers as received).</description>
      <field type="int16_t" name="yaw">Yaw angle. Units are 2^-13 rads.</field>
      <field type="int16_t" name="pitch">Pitch angle. Units are 2^-13 rads.</field>
      <field type="int16_t" name="roll">Roll angle. Units are 2^-13 rads.</field>
      <field type="int16_t" name="x_angle_vel">Angular velocity around the X-axis. Units are 2^-12 rads/s.</field>
      <field type="int16_t" name="y_angle_vel">Angular velocity around the Y-axis. Units are 2^-12 rads/s.</field>
      <field type="int16_t" name="z_angle_vel">Angular velocity around the Z-axis. Units are 2^-12 rads/s.</field>
      <field type="int16_t" name="x_accel">Acceleration along the X-axis. Units are 2^-8 m/s^2.</field>
      <field type="int16_t" name="y_accel">Acceleration along the Y-axis. Units are 2^-8 m/s^2.</field>
      <field type="int16_t" name="z_accel">Acceleration along the Z-axis. Units are 2^-8 m/s^2.</field>
      <field type="int16_t" name="mag_bearing">Magnetic bearing. Units are 2^-13 rads.</field>
      <field type="int32_t" name="latitude">Raw GPS latitude. Units are 2^-29 rads.</field>
      <field type="int32_t" name="longitude">Raw GPS longitude. Units are 2^-29 rads.</field>
      <field type="int32_t" name="est_latitude">Estimated GPS latitude. Units are 2^-29 rads.</field>
      <field type="int32_t" name="est_longitude">Estimated GPS longitude. Units are 2^-29 rads.</field>
      <field type="int16_t" name="gps_heading">Raw GPS heading. Units are 2^-13 rads.</field>
      <field type="int16_t" name="gps_speed">Raw GPS speed. Units are 2^-6 m/s.</field>
      <field type="int16_t" name="status">Status bitfield. See Tokimec documentation.</field>
    </message>
    <message id="42166" name="SEASLUG_RADIO">
      <description>Legacy 3DR radio status (thesis RADIO, renamed: ardupilotmega defines RADIO). Kept to decode old logs; new radios send RADIO_STATUS.</description>
      <field type="uint8_t" name="rssi">local signal strength</field>
      <field type="uint8_t" name="remrssi">remote signal strength</field>
      <field type="uint8_t" name="txbuf" units="%">percentage free space in transmit buffer</field>
      <field type="uint8_t" name="noise">background noise level</field>
      <field type="uint8_t" name="remnoise">remote background noise level</field>
      <field type="uint16_t" name="rxerrors">receive errors</field>
      <field type="uint16_t" name="fixed">count of error corrected packets</field>
    </message>
    <!-- 4217x: system / status -->
    <message id="42171" name="BASIC_STATE">
      <description>This message holds all values of interest for a basic analysis of the autopilot performance (superseded by BASIC_STATE2).</description>
      <field type="float" name="commanded_auto_rudder_angle">Rudder angle commanded by the onboard autonomous controller, milliradians, positive to port.</field>
      <field type="float" name="commanded_primary_rudder_angle">Rudder angle commanded by the primary manual controller, milliradians, positive to port.</field>
      <field type="float" name="commanded_secondary_rudder_angle">Rudder angle commanded by the secondary/emergency manual controller, milliradians, positive to port.</field>
      <field type="float" name="rudder_angle" units="rad">The interpreted rudder angle in radians.</field>
      <field type="int16_t" name="commanded_auto_throttle">Throttle commanded by the onboard autonomous controller, 1/1023 of full scale, positive forward.</field>
      <field type="int16_t" name="commanded_primary_throttle">Throttle commanded by the primary manual controller, 1/1023 of full scale, positive forward.</field>
      <field type="int16_t" name="commanded_secondary_throttle">Throttle commanded by the secondary/emergency manual controller, 1/1023 of full scale, positive forward.</field>
      <field type="int16_t" name="prop_speed" units="rpm">Propeller speed, positive values mean the vessel will be propelled forward.</field>
      <field type="float" name="a_cmd" units="m/s/s">Lateral acceleration commanded by the onboard L2+ controller.</field>
      <field type="float" name="L2_north">North-coordinate of the L2 vector in mm.</field>
      <field type="float" name="L2_east">East-coordinate of the L2 vector in mm.</field>
    </message>
    <message id="42172" name="MAIN_POWER">
      <description>Voltage and current of the electronics and actuator battery banks and of the solar panel.</description>
      <field type="uint16_t" name="electronics_voltage" units="mV">Electronics battery bank voltage.</field>
      <field type="uint16_t" name="electronics_current" units="mA">Current drawn from the electronics battery bank.</field>
      <field type="uint16_t" name="actuator_voltage" units="mV">Actuator battery bank voltage.</field>
      <field type="uint16_t" name="actuator_current" units="mA">Current drawn from the actuator battery bank.</field>
      <field type="uint16_t" name="solar_voltage" units="mV">Solar panel voltage.</field>
      <field type="uint16_t" name="solar_current" units="mA">Solar panel current.</field>
    </message>
    <message id="42173" name="NODE_STATUS">
      <description>Display the status information of every node in the network.</description>
      <field type="uint16_t" name="hil_status">Status bitfield for the HIL node.</field>
      <field type="uint16_t" name="hil_errors">Reset bitfield for the HIL node.</field>
      <field type="int8_t" name="hil_temp" units="degC">Onboard temperature of the HIL node. INT8_MAX if unmeasured/invalid.</field>
      <field type="uint8_t" name="hil_load" units="%">Onboard CPU load of the HIL node. UINT8_MAX if unmeasured/invalid.</field>
      <field type="uint8_t" name="hil_voltage">Onboard unregulated voltage of the HIL node in units of .1V. UINT8_MAX if unmeasured/invalid.</field>
      <field type="uint16_t" name="imu_status">Status bitfield for the IMU node.</field>
      <field type="uint16_t" name="imu_errors">Reset bitfield for the IMU node.</field>
      <field type="int8_t" name="imu_temp" units="degC">Onboard temperature of the IMU node. INT8_MAX if unmeasured/invalid.</field>
      <field type="uint8_t" name="imu_load" units="%">Onboard CPU load of the IMU node. UINT8_MAX if unmeasured/invalid.</field>
      <field type="uint8_t" name="imu_voltage">Onboard unregulated voltage of the IMU node in units of .1V. UINT8_MAX if unmeasured/invalid.</field>
      <field type="uint16_t" name="power_status">Status bitfield for the power node.</field>
      <field type="uint16_t" name="power_errors">Reset bitfield for the power node.</field>
      <field type="int8_t" name="power_temp" units="degC">Onboard temperature of the power node. INT8_MAX if unmeasured/invalid.</field>
      <field type="uint8_t" name="power_load" units="%">Onboard CPU load of the power node. UINT8_MAX if unmeasured/invalid.</field>
      <field type="uint8_t" name="power_voltage">Onboard unregulated voltage of the power node in units of .1V. UINT8_MAX if unmeasured/invalid.</field>
      <field type="uint16_t" name="primary_status">Status bitfield for the primary node (bit 0: autonomous).</field>
      <field type="uint16_t" name="primary_errors">Reset/error bitfield for the primary node.</field>
      <field type="int8_t" name="primary_temp" units="degC">Onboard temperature of the primary node. INT8_MAX if unmeasured/invalid.</field>
      <field type="uint8_t" name="primary_load" units="%">Onboard CPU load of the primary node. UINT8_MAX if unmeasured/invalid.</field>
      <field type="uint8_t" name="primary_voltage">Onboard unregulated voltage of the primary node in units of .1V. UINT8_MAX if unmeasured/invalid.</field>
      <field type="uint16_t" name="rc_status">Status bitfield for the RC node.</field>
      <field type="uint16_t" name="rc_errors">Reset bitfield for the RC node.</field>
      <field type="int8_t" name="rc_temp" units="degC">Onboard temperature of the RC node. INT8_MAX if unmeasured/invalid.</field>
      <field type="uint8_t" name="rc_load" units="%">Onboard CPU load of the RC node. UINT8_MAX if unmeasured/invalid.</field>
      <field type="uint8_t" name="rc_voltage">Onboard unregulated voltage of the RC node in units of .1V. UINT8_MAX if unmeasured/invalid.</field>
      <field type="uint16_t" name="rudder_status">Status bitfield for the rudder node.</field>
      <field type="uint16_t" name="rudder_errors">Reset bitfield for the rudder node.</field>
      <field type="int8_t" name="rudder_temp" units="degC">Onboard temperature of the rudder node. INT8_MAX if unmeasured/invalid.</field>
      <field type="uint8_t" name="rudder_load" units="%">Onboard CPU load of the rudder node. UINT8_MAX if unmeasured/invalid.</field>
      <field type="uint8_t" name="rudder_voltage">Onboard unregulated voltage of the rudder node in units of .1V. UINT8_MAX if unmeasured/invalid.</field>
    </message>
    <message id="42174" name="WAYPOINT_STATUS">
      <description>The previous and the next waypoint. Useful for analyzing where the vessel should have been after a test.</description>
      <field type="float" name="last_wp_lat" units="deg">The latitude of the last waypoint (NaN if unknown).</field>
      <field type="float" name="last_wp_lon" units="deg">The longitude of the last waypoint (NaN if unknown).</field>
      <field type="float" name="last_wp_north" units="m">The north component of the local coordinates of the last waypoint.</field>
      <field type="float" name="last_wp_east" units="m">The east component of the local coordinates of the last waypoint.</field>
      <field type="float" name="next_wp_lat" units="deg">The latitude of the next waypoint (NaN if unknown).</field>
      <field type="float" name="next_wp_lon" units="deg">The longitude of the next waypoint (NaN if unknown).</field>
      <field type="float" name="next_wp_north" units="m">The north component of the local coordinates of the next waypoint.</field>
      <field type="float" name="next_wp_east" units="m">The east component of the local coordinates of the next waypoint.</field>
    </message>
    <message id="42175" name="BASIC_STATE2">
      <description>Rudder and throttle command mux summary: every source's command, the muxed output and the actual actuator state.</description>
      <field type="float" name="commanded_auto_rudder_angle">Rudder angle commanded by the onboard autonomous controller, milliradians, positive to port.</field>
      <field type="float" name="commanded_primary_rudder_angle">Rudder angle commanded by the primary manual controller, milliradians, positive to port.</field>
      <field type="float" name="commanded_secondary_rudder_angle">Rudder angle commanded by the secondary/emergency manual controller, milliradians, positive to port.</field>
      <field type="float" name="commanded_rudder_angle">Rudder angle command actually output to the vessel (the mux of the above), milliradians, positive to port.</field>
      <field type="float" name="rudder_angle" units="rad">The interpreted rudder angle in radians.</field>
      <field type="int16_t" name="commanded_auto_throttle">Throttle commanded by the onboard autonomous controller, 1/1023 of full scale, positive forward.</field>
      <field type="int16_t" name="commanded_primary_throttle">Throttle commanded by the primary manual controller, 1/1023 of full scale, positive forward.</field>
      <field type="int16_t" name="commanded_secondary_throttle">Throttle commanded by the secondary/emergency manual controller, 1/1023 of full scale, positive forward.</field>
      <field type="int16_t" name="commanded_throttle">Throttle command actually output to the vessel (the mux of the above), 1/1023 of full scale, positive forward.</field>
      <field type="int16_t" name="prop_speed" units="rpm">Propeller speed, positive values mean the vessel will be propelled forward.</field>
      <field type="float" name="a_cmd" units="m/s/s">Lateral acceleration commanded by the onboard L2+ controller.</field>
      <field type="float" name="L2_north">North-coordinate of the L2 vector in mm.</field>
      <field type="float" name="L2_east">East-coordinate of the L2 vector in mm.</field>
    </message>
    <message id="42176" name="WATER_CURRENT">
      <description>The water's drift of the boat (current plus wind leeway) as the autopilot estimates it from the GPS velocity over ground less the DST800 water speed along the Tokimec heading.</description>
      <field type="uint32_t" name="time_boot_ms" units="ms">Timestamp (milliseconds since system boot).</field>
      <field type="float" name="north" units="m/s">North component of the drift (the direction the water sets the boat to).</field>
      <field type="float" name="east" units="m/s">East component of the drift.</field>
      <field type="float" name="sigma" units="m/s">1-sigma uncertainty of each component.</field>
      <field type="uint8_t" name="valid">1 while the uncertainty is small enough for guidance to correct for the drift, else 0.</field>
    </message>
    <!-- 4218x: datalogger records -->
    <message id="42180" name="CONTROLLER_DATA">
      <description>Version 2 of the thesis' 100 Hz controller record, in SI floats: exactly the values fed to and produced by the control core on one tick, enough to replay it open loop.</description>
      <field type="uint32_t" name="time_boot_ms" units="ms">Timestamp (milliseconds since system boot) of the control tick.</field>
      <!-- Navigation -->
      <field type="float" name="last_wp_north" units="m">North component of the local coordinates of the last (starting) waypoint.</field>
      <field type="float" name="last_wp_east" units="m">East component of the local coordinates of the last (starting) waypoint.</field>
      <field type="float" name="next_wp_north" units="m">North component of the local coordinates of the next waypoint.</field>
      <field type="float" name="next_wp_east" units="m">East component of the local coordinates of the next waypoint.</field>
      <!-- IMU -->
      <field type="float" name="yaw" units="rad">IMU yaw (heading), east from north.</field>
      <field type="float" name="pitch" units="rad">IMU pitch.</field>
      <field type="float" name="roll" units="rad">IMU roll.</field>
      <field type="float" name="x_angle_vel" units="rad/s">Angular velocity around the body X-axis.</field>
      <field type="float" name="y_angle_vel" units="rad/s">Angular velocity around the body Y-axis.</field>
      <field type="float" name="z_angle_vel" units="rad/s">Angular velocity around the body Z-axis.</field>
      <field type="float" name="x_accel" units="m/s/s">Acceleration along the body X-axis.</field>
      <field type="float" name="y_accel" units="m/s/s">Acceleration along the body Y-axis.</field>
      <field type="float" name="z_accel" units="m/s/s">Acceleration along the body Z-axis.</field>
      <!-- DST800 -->
      <field type="float" name="water_speed" units="m/s">Forward water speed.</field>
      <!-- GPS -->
      <field type="uint8_t" name="new_gps_fix" enum="SEASLUG_GPS_NEW_DATA" display="bitmask">Which GPS quantities were new on this tick.</field>
      <field type="int32_t" name="lat" units="degE7">GPS latitude (WGS84). 0 if unknown.</field>
      <field type="int32_t" name="lon" units="degE7">GPS longitude (WGS84). 0 if unknown.</field>
      <field type="float" name="sog" units="m/s">GPS speed over ground.</field>
      <field type="float" name="cog" units="rad">GPS course over ground, 0 to 2*pi east from north.</field>
      <field type="float" name="hdop">GPS horizontal dilution of precision (NaN if unknown).</field>
      <!-- System -->
      <field type="uint8_t" name="reset">0 indicates the system is operating normally, 1 that the controller is held in reset.</field>
      <!-- Controller intermediates -->
      <field type="float" name="north" units="m">North component of the estimated vehicle position in the local tangent plane.</field>
      <field type="float" name="east" units="m">East component of the estimated vehicle position in the local tangent plane.</field>
      <field type="float" name="north_speed" units="m/s">North component of the estimated velocity.</field>
      <field type="float" name="east_speed" units="m/s">East component of the estimated velocity.</field>
      <field type="float" name="yaw_rate" units="rad/s">Yaw rate in the global frame, as used by the controller.</field>
      <field type="float" name="a_cmd" units="m/s/s">Lateral acceleration commanded by the L2+ (or PD) controller.</field>
      <field type="float" name="aim_point_n" units="m">North coordinate of the L2+ aim point.</field>
      <field type="float" name="aim_point_e" units="m">East coordinate of the L2+ aim point.</field>
      <field type="float" name="crosstrack" units="m">Signed crosstrack error to the current path segment (NaN without a segment).</field>
      <!-- Controller commands and actuators -->
      <field type="float" name="commanded_rudder_angle" units="rad">Rudder angle commanded on this tick, positive to port.</field>
      <field type="float" name="commanded_throttle">Throttle commanded on this tick, fraction of full scale -1..1, positive forward.</field>
      <field type="float" name="rudder_angle" units="rad">Actual (measured) rudder angle, positive to port.</field>
      <field type="float" name="throttle">Actual throttle reported by the drive, fraction of full scale -1..1, positive forward.</field>
      <field type="float" name="prop_speed" units="rpm">Propeller speed, positive forward (NaN if unmeasured).</field>
      <field type="uint8_t" name="mode" enum="SEASLUG_MODE">Autopilot mode on this tick.</field>
      <field type="uint32_t" name="fault_flags" display="bitmask">Active fault bits (thesis nodeErrors bitfield, firmware facts 3.2, plus SeaSlug health-check bits above bit 15).</field>
      <extensions/>
      <field type="float" name="current_north" units="m/s">North component of the estimated water drift (WATER_CURRENT.north).</field>
      <field type="float" name="current_east" units="m/s">East component of the estimated water drift.</field>
      <field type="float" name="current_sigma" units="m/s">1-sigma uncertainty of each drift component.</field>
    </message>
    <message id="42181" name="TOKIMEC_WITH_TIME">
      <description>Attitude measurements from the Tokimec WSAS-2GM IMU (timestamped, raw integers as received).</description>
      <field type="uint32_t" name="time_boot_ms" units="ms">Timestamp (milliseconds since system boot)</field>
      <field type="int16_t" name="yaw">Yaw angle. Units are 2^-13 rads.</field>
      <field type="int16_t" name="pitch">Pitch angle. Units are 2^-13 rads.</field>
      <field type="int16_t" name="roll">Roll angle. Units are 2^-13 rads.</field>
      <field type="int16_t" name="x_angle_vel">Angular velocity around the X-axis. Units are 2^-12 rads/s.</field>
      <field type="int16_t" name="y_angle_vel">Angular velocity around the Y-axis. Units are 2^-12 rads/s.</field>
      <field type="int16_t" name="z_angle_vel">Angular velocity around the Z-axis. Units are 2^-12 rads/s.</field>
      <field type="int16_t" name="x_accel">Acceleration along the X-axis. Units are 2^-8 m/s^2.</field>
      <field type="int16_t" name="y_accel">Acceleration along the Y-axis. Units are 2^-8 m/s^2.</field>
      <field type="int16_t" name="z_accel">Acceleration along the Z-axis. Units are 2^-8 m/s^2.</field>
      <field type="int16_t" name="mag_bearing">Magnetic bearing. Units are 2^-13 rads.</field>
      <field type="int32_t" name="latitude">Raw GPS latitude. Units are 2^-29 rads.</field>
      <field type="int32_t" name="longitude">Raw GPS longitude. Units are 2^-29 rads.</field>
      <field type="int32_t" name="est_latitude">Estimated GPS latitude. Units are 2^-29 rads.</field>
      <field type="int32_t" name="est_longitude">Estimated GPS longitude. Units are 2^-29 rads.</field>
      <field type="int16_t" name="gps_heading">Raw GPS heading. Units are 2^-13 rads.</field>
      <field type="int16_t" name="gps_speed">Raw GPS speed. Units are 2^-6 m/s.</field>
      <field type="int16_t" name="status">Status bitfield. See Tokimec documentation.</field>
    </message>
    <message id="42182" name="PARAM_VALUE_WITH_TIME">
      <description>Timestamped value of an onboard parameter, for the datalogger's parameter dumps.</description>
      <field type="uint32_t" name="time_boot_ms" units="ms">Timestamp (milliseconds since system boot)</field>
      <field type="char[16]" name="param_id">Onboard parameter id, NUL-terminated if shorter than 16 chars, not terminated if exactly 16.</field>
      <field type="float" name="param_value">Onboard parameter value</field>
      <field type="uint8_t" name="param_type" enum="MAV_PARAM_TYPE">Onboard parameter type.</field>
      <field type="uint16_t" name="param_count">Total number of onboard parameters</field>
      <field type="uint16_t" name="param_index">Index of this onboard parameter</field>
    </message>
    <!-- 4218x: datalogger records for replay -->
    <message id="42183" name="LOG_SETUP">
      <description>Datalogger record at the start of every log: how the autopilot's MAVLink services were set up, so that a replay builds the same ones.</description>
      <field type="uint8_t" name="system_id">MAVLink system id of the autopilot.</field>
      <field type="uint8_t" name="component_id">MAVLink component id of the autopilot.</field>
      <field type="char[16]" name="profile">Identity profile the autopilot presented: rover or generic.</field>
      <field type="char[16]" name="telemetry">Telemetry stream set: radio, satellite or full.</field>
    </message>
    <message id="42184" name="CONTROL_STEP">
      <description>Datalogger record, one per control step: the step's inputs (MAVLink messages handed to the services, CAN_FRAMEs handed to the core) precede it, what the step sent and its CONTROLLER_DATA follow it.</description>
      <field type="double" name="time_s" units="s">Step time, seconds since the autopilot started, exactly as the shell passed it to the core and the services.</field>
    </message>
  </messages>
</mavlink>
