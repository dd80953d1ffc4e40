<?xml version="1.0"?>
<!--
  The MAVLink messages hilsim reads and writes as typed C++ structs.
  Written for hilsim in MAVLink's message-definition schema; the layouts
  (field names, types, order, extensions) are those of MAVLink's common.xml,
  standard.xml and minimal.xml, the descriptions are our own short notes.
  tools/mavgen/mavgen.py turns this file into mavlink/messages.h at build time;
  tools/mavgen/table_from_reference.py check-xml compares it with the reference.
  Fields are in XML order; <extensions/> starts the MAVLink 2 extension fields.
-->
<mavlink>
  <version>3</version>
  <dialect>0</dialect>
  <messages>
    <message id="0" name="HEARTBEAT">
      <description>Presence and state of a system or component, sent at about 1 Hz.</description>
      <field type="uint8_t" name="type" enum="MAV_TYPE">Vehicle or component type.</field>
      <field type="uint8_t" name="autopilot" enum="MAV_AUTOPILOT">Autopilot family; MAV_AUTOPILOT_INVALID for non-autopilots.</field>
      <field type="uint8_t" name="base_mode" enum="MAV_MODE_FLAG" display="bitmask">Mode flags (armed, custom mode enabled, ...).</field>
      <field type="uint32_t" name="custom_mode">Autopilot-specific mode.</field>
      <field type="uint8_t" name="system_status" enum="MAV_STATE">System state.</field>
      <field type="uint8_t_mavlink_version" name="mavlink_version">Protocol version, 3 for MAVLink 2.</field>
    </message>
    <message id="1" name="SYS_STATUS">
      <description>General system health: sensors, load, battery, link errors.</description>
      <field type="uint32_t" name="onboard_control_sensors_present" enum="MAV_SYS_STATUS_SENSOR" display="bitmask">Sensors present.</field>
      <field type="uint32_t" name="onboard_control_sensors_enabled" enum="MAV_SYS_STATUS_SENSOR" display="bitmask">Sensors enabled.</field>
      <field type="uint32_t" name="onboard_control_sensors_health" enum="MAV_SYS_STATUS_SENSOR" display="bitmask">Sensors healthy (1) or in error (0).</field>
      <field type="uint16_t" name="load" units="d%">Main loop load, 0..1000.</field>
      <field type="uint16_t" name="voltage_battery" units="mV">Battery voltage, UINT16_MAX if unknown.</field>
      <field type="int16_t" name="current_battery" units="cA">Battery current, -1 if unknown.</field>
      <field type="int8_t" name="battery_remaining" units="%">Remaining battery energy, -1 if unknown.</field>
      <field type="uint16_t" name="drop_rate_comm" units="c%">Dropped packets on all links.</field>
      <field type="uint16_t" name="errors_comm">Communication errors on all links.</field>
      <field type="uint16_t" name="errors_count1">Autopilot-specific error counter.</field>
      <field type="uint16_t" name="errors_count2">Autopilot-specific error counter.</field>
      <field type="uint16_t" name="errors_count3">Autopilot-specific error counter.</field>
      <field type="uint16_t" name="errors_count4">Autopilot-specific error counter.</field>
      <extensions/>
      <field type="uint32_t" name="onboard_control_sensors_present_extended" enum="MAV_SYS_STATUS_SENSOR_EXTENDED" display="bitmask">More sensors present.</field>
      <field type="uint32_t" name="onboard_control_sensors_enabled_extended" enum="MAV_SYS_STATUS_SENSOR_EXTENDED" display="bitmask">More sensors enabled.</field>
      <field type="uint32_t" name="onboard_control_sensors_health_extended" enum="MAV_SYS_STATUS_SENSOR_EXTENDED" display="bitmask">More sensors healthy.</field>
    </message>
    <message id="2" name="SYSTEM_TIME">
      <description>Wall time and boot time of the sender.</description>
      <field type="uint64_t" name="time_unix_usec" units="us">Unix time.</field>
      <field type="uint32_t" name="time_boot_ms" units="ms">Time since boot.</field>
    </message>
    <message id="20" name="PARAM_REQUEST_READ">
      <description>Ask for one parameter by name (param_index -1) or by index.</description>
      <field type="uint8_t" name="target_system">Target system.</field>
      <field type="uint8_t" name="target_component">Target component.</field>
      <field type="char[16]" name="param_id">Parameter name, NUL-terminated if shorter than 16.</field>
      <field type="int16_t" name="param_index">Parameter index, or -1 to use param_id.</field>
    </message>
    <message id="21" name="PARAM_REQUEST_LIST">
      <description>Ask for all parameters.</description>
      <field type="uint8_t" name="target_system">Target system.</field>
      <field type="uint8_t" name="target_component">Target component.</field>
    </message>
    <message id="22" name="PARAM_VALUE">
      <description>One parameter's value, sent on request or after a change.</description>
      <field type="char[16]" name="param_id">Parameter name, NUL-terminated if shorter than 16.</field>
      <field type="float" name="param_value">Value (integers are stored bytewise or cast, per autopilot).</field>
      <field type="uint8_t" name="param_type" enum="MAV_PARAM_TYPE">Type of the value.</field>
      <field type="uint16_t" name="param_count">Number of parameters.</field>
      <field type="uint16_t" name="param_index">Index of this parameter.</field>
    </message>
    <message id="23" name="PARAM_SET">
      <description>Set one parameter; answered with PARAM_VALUE.</description>
      <field type="uint8_t" name="target_system">Target system.</field>
      <field type="uint8_t" name="target_component">Target component.</field>
      <field type="char[16]" name="param_id">Parameter name, NUL-terminated if shorter than 16.</field>
      <field type="float" name="param_value">New value.</field>
      <field type="uint8_t" name="param_type" enum="MAV_PARAM_TYPE">Type of the value.</field>
    </message>
    <message id="24" name="GPS_RAW_INT">
      <description>Raw GNSS receiver output.</description>
      <field type="uint64_t" name="time_usec" units="us">Timestamp (Unix or since boot).</field>
      <field type="uint8_t" name="fix_type" enum="GPS_FIX_TYPE">Fix type.</field>
      <field type="int32_t" name="lat" units="degE7">Latitude (WGS84).</field>
      <field type="int32_t" name="lon" units="degE7">Longitude (WGS84).</field>
      <field type="int32_t" name="alt" units="mm">Altitude above mean sea level.</field>
      <field type="uint16_t" name="eph">HDOP * 100, UINT16_MAX if unknown.</field>
      <field type="uint16_t" name="epv">VDOP * 100, UINT16_MAX if unknown.</field>
      <field type="uint16_t" name="vel" units="cm/s">Ground speed, UINT16_MAX if unknown.</field>
      <field type="uint16_t" name="cog" units="cdeg">Course over ground, UINT16_MAX if unknown.</field>
      <field type="uint8_t" name="satellites_visible">Satellites visible, UINT8_MAX if unknown.</field>
      <extensions/>
      <field type="int32_t" name="alt_ellipsoid" units="mm">Altitude above the WGS84 ellipsoid.</field>
      <field type="uint32_t" name="h_acc" units="mm">Horizontal position uncertainty.</field>
      <field type="uint32_t" name="v_acc" units="mm">Vertical position uncertainty.</field>
      <field type="uint32_t" name="vel_acc" units="mm/s">Speed uncertainty.</field>
      <field type="uint32_t" name="hdg_acc" units="degE5">Heading uncertainty.</field>
      <field type="uint16_t" name="yaw" units="cdeg">Yaw from north; 0 unavailable, 36000 for north.</field>
    </message>
    <message id="30" name="ATTITUDE">
      <description>Attitude as Euler angles (aircraft convention).</description>
      <field type="uint32_t" name="time_boot_ms" units="ms">Time since boot.</field>
      <field type="float" name="roll" units="rad">Roll, -pi..pi.</field>
      <field type="float" name="pitch" units="rad">Pitch, -pi..pi.</field>
      <field type="float" name="yaw" units="rad">Yaw, -pi..pi.</field>
      <field type="float" name="rollspeed" units="rad/s">Roll rate.</field>
      <field type="float" name="pitchspeed" units="rad/s">Pitch rate.</field>
      <field type="float" name="yawspeed" units="rad/s">Yaw rate.</field>
    </message>
    <message id="31" name="ATTITUDE_QUATERNION">
      <description>Attitude as a quaternion (w, x, y, z), NED to FRD body.</description>
      <field type="uint32_t" name="time_boot_ms" units="ms">Time since boot.</field>
      <field type="float" name="q1">Quaternion w.</field>
      <field type="float" name="q2">Quaternion x.</field>
      <field type="float" name="q3">Quaternion y.</field>
      <field type="float" name="q4">Quaternion z.</field>
      <field type="float" name="rollspeed" units="rad/s">Roll rate.</field>
      <field type="float" name="pitchspeed" units="rad/s">Pitch rate.</field>
      <field type="float" name="yawspeed" units="rad/s">Yaw rate.</field>
      <extensions/>
      <field type="float[4]" name="repr_offset_q">Display rotation offset (w, x, y, z), zeros if unused.</field>
    </message>
    <message id="32" name="LOCAL_POSITION_NED">
      <description>Position and velocity in the local NED frame.</description>
      <field type="uint32_t" name="time_boot_ms" units="ms">Time since boot.</field>
      <field type="float" name="x" units="m">North.</field>
      <field type="float" name="y" units="m">East.</field>
      <field type="float" name="z" units="m">Down.</field>
      <field type="float" name="vx" units="m/s">North velocity.</field>
      <field type="float" name="vy" units="m/s">East velocity.</field>
      <field type="float" name="vz" units="m/s">Down velocity.</field>
    </message>
    <message id="33" name="GLOBAL_POSITION_INT">
      <description>Fused global position, scaled integers.</description>
      <field type="uint32_t" name="time_boot_ms" units="ms">Time since boot.</field>
      <field type="int32_t" name="lat" units="degE7">Latitude.</field>
      <field type="int32_t" name="lon" units="degE7">Longitude.</field>
      <field type="int32_t" name="alt" units="mm">Altitude above mean sea level.</field>
      <field type="int32_t" name="relative_alt" units="mm">Altitude above home.</field>
      <field type="int16_t" name="vx" units="cm/s">North velocity.</field>
      <field type="int16_t" name="vy" units="cm/s">East velocity.</field>
      <field type="int16_t" name="vz" units="cm/s">Down velocity.</field>
      <field type="uint16_t" name="hdg" units="cdeg">Heading, UINT16_MAX if unknown.</field>
    </message>
    <message id="42" name="MISSION_CURRENT">
      <description>Sequence number of the active mission item and mission state.</description>
      <field type="uint16_t" name="seq">Active item.</field>
      <extensions/>
      <field type="uint16_t" name="total">Number of items.</field>
      <field type="uint8_t" name="mission_state" enum="MISSION_STATE">Mission state machine state.</field>
      <field type="uint8_t" name="mission_mode">0 unknown, 1 in mission mode, 2 suspended.</field>
      <field type="uint32_t" name="mission_id">Id of the mission plan, 0 if unsupported.</field>
      <field type="uint32_t" name="fence_id">Id of the fence plan, 0 if unsupported.</field>
      <field type="uint32_t" name="rally_points_id">Id of the rally plan, 0 if unsupported.</field>
    </message>
    <message id="43" name="MISSION_REQUEST_LIST">
      <description>Start a mission download; answered with MISSION_COUNT.</description>
      <field type="uint8_t" name="target_system">Target system.</field>
      <field type="uint8_t" name="target_component">Target component.</field>
      <extensions/>
      <field type="uint8_t" name="mission_type" enum="MAV_MISSION_TYPE">Mission type.</field>
    </message>
    <message id="44" name="MISSION_COUNT">
      <description>Number of items; starts an upload or answers a list request.</description>
      <field type="uint8_t" name="target_system">Target system.</field>
      <field type="uint8_t" name="target_component">Target component.</field>
      <field type="uint16_t" name="count">Number of items.</field>
      <extensions/>
      <field type="uint8_t" name="mission_type" enum="MAV_MISSION_TYPE">Mission type.</field>
      <field type="uint32_t" name="opaque_id">Plan id on download, 0 if unsupported.</field>
    </message>
    <message id="45" name="MISSION_CLEAR_ALL">
      <description>Delete all items of a mission type.</description>
      <field type="uint8_t" name="target_system">Target system.</field>
      <field type="uint8_t" name="target_component">Target component.</field>
      <extensions/>
      <field type="uint8_t" name="mission_type" enum="MAV_MISSION_TYPE">Mission type.</field>
    </message>
    <message id="46" name="MISSION_ITEM_REACHED">
      <description>A mission item has been reached.</description>
      <field type="uint16_t" name="seq">Reached item.</field>
    </message>
    <message id="47" name="MISSION_ACK">
      <description>Result of a mission transaction.</description>
      <field type="uint8_t" name="target_system">Target system.</field>
      <field type="uint8_t" name="target_component">Target component.</field>
      <field type="uint8_t" name="type" enum="MAV_MISSION_RESULT">Result.</field>
      <extensions/>
      <field type="uint8_t" name="mission_type" enum="MAV_MISSION_TYPE">Mission type.</field>
      <field type="uint32_t" name="opaque_id">Plan id after upload, 0 if unsupported.</field>
    </message>
    <message id="51" name="MISSION_REQUEST_INT">
      <description>Ask for one mission item as MISSION_ITEM_INT.</description>
      <field type="uint8_t" name="target_system">Target system.</field>
      <field type="uint8_t" name="target_component">Target component.</field>
      <field type="uint16_t" name="seq">Requested item.</field>
      <extensions/>
      <field type="uint8_t" name="mission_type" enum="MAV_MISSION_TYPE">Mission type.</field>
    </message>
    <message id="69" name="MANUAL_CONTROL">
      <description>Joystick-style manual input; axes normalised to -1000..1000.</description>
      <field type="uint8_t" name="target">System to control.</field>
      <field type="int16_t" name="x">Pitch / forward axis, INT16_MAX if invalid.</field>
      <field type="int16_t" name="y">Roll / lateral axis, INT16_MAX if invalid.</field>
      <field type="int16_t" name="z">Thrust axis, INT16_MAX if invalid.</field>
      <field type="int16_t" name="r">Yaw axis, INT16_MAX if invalid.</field>
      <field type="uint16_t" name="buttons">Buttons 0..15, 1 = pressed.</field>
      <extensions/>
      <field type="uint16_t" name="buttons2">Buttons 16..31, 1 = pressed.</field>
      <field type="uint8_t" name="enabled_extensions">Which of s, t, aux1..aux6 are valid (bits 0..7).</field>
      <field type="int16_t" name="s">Pitch-only axis.</field>
      <field type="int16_t" name="t">Roll-only axis.</field>
      <field type="int16_t" name="aux1">Auxiliary axis 1.</field>
      <field type="int16_t" name="aux2">Auxiliary axis 2.</field>
      <field type="int16_t" name="aux3">Auxiliary axis 3.</field>
      <field type="int16_t" name="aux4">Auxiliary axis 4.</field>
      <field type="int16_t" name="aux5">Auxiliary axis 5.</field>
      <field type="int16_t" name="aux6">Auxiliary axis 6.</field>
    </message>
    <message id="73" name="MISSION_ITEM_INT">
      <description>One mission item with scaled integer position.</description>
      <field type="uint8_t" name="target_system">Target system.</field>
      <field type="uint8_t" name="target_component">Target component.</field>
      <field type="uint16_t" name="seq">Item sequence number.</field>
      <field type="uint8_t" name="frame" enum="MAV_FRAME">Coordinate frame.</field>
      <field type="uint16_t" name="command" enum="MAV_CMD">Command.</field>
      <field type="uint8_t" name="current">1 if this is the current item.</field>
      <field type="uint8_t" name="autocontinue">1 to continue to the next item.</field>
      <field type="float" name="param1">Command parameter 1.</field>
      <field type="float" name="param2">Command parameter 2.</field>
      <field type="float" name="param3">Command parameter 3.</field>
      <field type="float" name="param4">Command parameter 4.</field>
      <field type="int32_t" name="x">Latitude degE7 (global) or x m * 1e4 (local).</field>
      <field type="int32_t" name="y">Longitude degE7 (global) or y m * 1e4 (local).</field>
      <field type="float" name="z">Altitude or z, metres.</field>
      <extensions/>
      <field type="uint8_t" name="mission_type" enum="MAV_MISSION_TYPE">Mission type.</field>
    </message>
    <message id="75" name="COMMAND_INT">
      <description>Command with scaled integer position parameters.</description>
      <field type="uint8_t" name="target_system">Target system.</field>
      <field type="uint8_t" name="target_component">Target component.</field>
      <field type="uint8_t" name="frame" enum="MAV_FRAME">Coordinate frame of x, y, z.</field>
      <field type="uint16_t" name="command" enum="MAV_CMD">Command.</field>
      <field type="uint8_t" name="current">Unused.</field>
      <field type="uint8_t" name="autocontinue">Unused.</field>
      <field type="float" name="param1">Parameter 1.</field>
      <field type="float" name="param2">Parameter 2.</field>
      <field type="float" name="param3">Parameter 3.</field>
      <field type="float" name="param4">Parameter 4.</field>
      <field type="int32_t" name="x">Parameter 5: latitude degE7 or local x m * 1e4.</field>
      <field type="int32_t" name="y">Parameter 6: longitude degE7 or local y m * 1e4.</field>
      <field type="float" name="z">Parameter 7: altitude or z, metres.</field>
    </message>
    <message id="76" name="COMMAND_LONG">
      <description>Command with seven float parameters; answered with COMMAND_ACK.</description>
      <field type="uint8_t" name="target_system">Target system.</field>
      <field type="uint8_t" name="target_component">Target component, 0 for all.</field>
      <field type="uint16_t" name="command" enum="MAV_CMD">Command.</field>
      <field type="uint8_t" name="confirmation">0 first transmission, then 1..255 for retries.</field>
      <field type="float" name="param1">Parameter 1.</field>
      <field type="float" name="param2">Parameter 2.</field>
      <field type="float" name="param3">Parameter 3.</field>
      <field type="float" name="param4">Parameter 4.</field>
      <field type="float" name="param5">Parameter 5.</field>
      <field type="float" name="param6">Parameter 6.</field>
      <field type="float" name="param7">Parameter 7.</field>
    </message>
    <message id="77" name="COMMAND_ACK">
      <description>Result of a command.</description>
      <field type="uint16_t" name="command" enum="MAV_CMD">Acknowledged command.</field>
      <field type="uint8_t" name="result" enum="MAV_RESULT">Result.</field>
      <extensions/>
      <field type="uint8_t" name="progress" units="%">Progress while in progress, UINT8_MAX if unknown.</field>
      <field type="int32_t" name="result_param2">Command-specific extra result.</field>
      <field type="uint8_t" name="target_system">System that sent the command.</field>
      <field type="uint8_t" name="target_component">Component that sent the command.</field>
    </message>
    <message id="84" name="SET_POSITION_TARGET_LOCAL_NED">
      <description>Offboard setpoint in a local frame; type_mask says which parts to ignore.</description>
      <field type="uint32_t" name="time_boot_ms" units="ms">Time since boot.</field>
      <field type="uint8_t" name="target_system">Target system.</field>
      <field type="uint8_t" name="target_component">Target component.</field>
      <field type="uint8_t" name="coordinate_frame" enum="MAV_FRAME">Frame of the setpoint.</field>
      <field type="uint16_t" name="type_mask" enum="POSITION_TARGET_TYPEMASK" display="bitmask">Ignored dimensions.</field>
      <field type="float" name="x" units="m">Position x.</field>
      <field type="float" name="y" units="m">Position y.</field>
      <field type="float" name="z" units="m">Position z (down in NED).</field>
      <field type="float" name="vx" units="m/s">Velocity x.</field>
      <field type="float" name="vy" units="m/s">Velocity y.</field>
      <field type="float" name="vz" units="m/s">Velocity z.</field>
      <field type="float" name="afx" units="m/s/s">Acceleration (or force) x.</field>
      <field type="float" name="afy" units="m/s/s">Acceleration (or force) y.</field>
      <field type="float" name="afz" units="m/s/s">Acceleration (or force) z.</field>
      <field type="float" name="yaw" units="rad">Yaw setpoint.</field>
      <field type="float" name="yaw_rate" units="rad/s">Yaw rate setpoint.</field>
    </message>
    <message id="85" name="POSITION_TARGET_LOCAL_NED">
      <description>The local setpoint the controller is following.</description>
      <field type="uint32_t" name="time_boot_ms" units="ms">Time since boot.</field>
      <field type="uint8_t" name="coordinate_frame" enum="MAV_FRAME">Frame of the setpoint.</field>
      <field type="uint16_t" name="type_mask" enum="POSITION_TARGET_TYPEMASK" display="bitmask">Ignored dimensions.</field>
      <field type="float" name="x" units="m">Position x.</field>
      <field type="float" name="y" units="m">Position y.</field>
      <field type="float" name="z" units="m">Position z (down in NED).</field>
      <field type="float" name="vx" units="m/s">Velocity x.</field>
      <field type="float" name="vy" units="m/s">Velocity y.</field>
      <field type="float" name="vz" units="m/s">Velocity z.</field>
      <field type="float" name="afx" units="m/s/s">Acceleration (or force) x.</field>
      <field type="float" name="afy" units="m/s/s">Acceleration (or force) y.</field>
      <field type="float" name="afz" units="m/s/s">Acceleration (or force) z.</field>
      <field type="float" name="yaw" units="rad">Yaw setpoint.</field>
      <field type="float" name="yaw_rate" units="rad/s">Yaw rate setpoint.</field>
    </message>
    <message id="93" name="HIL_ACTUATOR_CONTROLS">
      <description>Actuator outputs of an autopilot running against a simulator.</description>
      <field type="uint64_t" name="time_usec" units="us">Timestamp (Unix or since boot).</field>
      <field type="float[16]" name="controls">Normalised outputs, -1..1 (motors 0..1).</field>
      <field type="uint8_t" name="mode" enum="MAV_MODE_FLAG" display="bitmask">System mode, including armed.</field>
      <field type="uint64_t" name="flags" enum="HIL_ACTUATOR_CONTROLS_FLAGS" display="bitmask">Flags, bit 0 = lockstep.</field>
    </message>
    <message id="107" name="HIL_SENSOR">
      <description>Simulated IMU, magnetometer and barometer sample.</description>
      <field type="uint64_t" name="time_usec" units="us">Timestamp (Unix or since boot).</field>
      <field type="float" name="xacc" units="m/s/s">Specific force, body x.</field>
      <field type="float" name="yacc" units="m/s/s">Specific force, body y.</field>
      <field type="float" name="zacc" units="m/s/s">Specific force, body z.</field>
      <field type="float" name="xgyro" units="rad/s">Angular rate, body x.</field>
      <field type="float" name="ygyro" units="rad/s">Angular rate, body y.</field>
      <field type="float" name="zgyro" units="rad/s">Angular rate, body z.</field>
      <field type="float" name="xmag" units="gauss">Magnetic field, body x.</field>
      <field type="float" name="ymag" units="gauss">Magnetic field, body y.</field>
      <field type="float" name="zmag" units="gauss">Magnetic field, body z.</field>
      <field type="float" name="abs_pressure" units="hPa">Static pressure.</field>
      <field type="float" name="diff_pressure" units="hPa">Differential (airspeed) pressure.</field>
      <field type="float" name="pressure_alt">Pressure altitude, m.</field>
      <field type="float" name="temperature" units="degC">Temperature.</field>
      <field type="uint32_t" name="fields_updated" enum="HIL_SENSOR_UPDATED_FLAGS" display="bitmask">Fields that are new in this sample.</field>
      <extensions/>
      <field type="uint8_t" name="id">Sensor instance, from 0.</field>
    </message>
    <message id="111" name="TIMESYNC">
      <description>Time synchronisation request (tc1 = 0) or reply.</description>
      <field type="int64_t" name="tc1" units="ns">Responder's time in a reply, 0 in a request.</field>
      <field type="int64_t" name="ts1" units="ns">Requester's time, echoed in the reply.</field>
      <extensions/>
      <field type="uint8_t" name="target_system">Target system, 0 for broadcast.</field>
      <field type="uint8_t" name="target_component">Target component, 0 for broadcast.</field>
    </message>
    <message id="113" name="HIL_GPS">
      <description>Simulated GNSS receiver output.</description>
      <field type="uint64_t" name="time_usec" units="us">Timestamp (Unix or since boot).</field>
      <field type="uint8_t" name="fix_type">0-1 no fix, 2 2D, 3 3D.</field>
      <field type="int32_t" name="lat" units="degE7">Latitude (WGS84).</field>
      <field type="int32_t" name="lon" units="degE7">Longitude (WGS84).</field>
      <field type="int32_t" name="alt" units="mm">Altitude above mean sea level.</field>
      <field type="uint16_t" name="eph">HDOP * 100, UINT16_MAX if unknown.</field>
      <field type="uint16_t" name="epv">VDOP * 100, UINT16_MAX if unknown.</field>
      <field type="uint16_t" name="vel" units="cm/s">Ground speed, UINT16_MAX if unknown.</field>
      <field type="int16_t" name="vn" units="cm/s">North velocity.</field>
      <field type="int16_t" name="ve" units="cm/s">East velocity.</field>
      <field type="int16_t" name="vd" units="cm/s">Down velocity.</field>
      <field type="uint16_t" name="cog" units="cdeg">Course over ground, UINT16_MAX if unknown.</field>
      <field type="uint8_t" name="satellites_visible">Satellites visible, UINT8_MAX if unknown.</field>
      <extensions/>
      <field type="uint8_t" name="id">Receiver instance, from 0.</field>
      <field type="uint16_t" name="yaw" units="cdeg">Yaw from north; 0 unavailable, 36000 for north.</field>
    </message>
    <message id="114" name="HIL_OPTICAL_FLOW">
      <description>Simulated optical flow sensor, integrated over an interval.</description>
      <field type="uint64_t" name="time_usec" units="us">Timestamp (Unix or since boot).</field>
      <field type="uint8_t" name="sensor_id">Sensor id.</field>
      <field type="uint32_t" name="integration_time_us" units="us">Integration interval.</field>
      <field type="float" name="integrated_x" units="rad">Flow about the sensor x axis.</field>
      <field type="float" name="integrated_y" units="rad">Flow about the sensor y axis.</field>
      <field type="float" name="integrated_xgyro" units="rad">Integrated rotation about x.</field>
      <field type="float" name="integrated_ygyro" units="rad">Integrated rotation about y.</field>
      <field type="float" name="integrated_zgyro" units="rad">Integrated rotation about z.</field>
      <field type="int16_t" name="temperature" units="cdegC">Temperature.</field>
      <field type="uint8_t" name="quality">Flow quality, 0 invalid .. 255 best.</field>
      <field type="uint32_t" name="time_delta_distance_us" units="us">Age of the distance sample.</field>
      <field type="float" name="distance" units="m">Distance to the flow field, negative if unknown.</field>
    </message>
    <message id="115" name="HIL_STATE_QUATERNION">
      <description>Simulated vehicle state (for autopilots that take the true state).</description>
      <field type="uint64_t" name="time_usec" units="us">Timestamp (Unix or since boot).</field>
      <field type="float[4]" name="attitude_quaternion">Attitude (w, x, y, z).</field>
      <field type="float" name="rollspeed" units="rad/s">Body roll rate.</field>
      <field type="float" name="pitchspeed" units="rad/s">Body pitch rate.</field>
      <field type="float" name="yawspeed" units="rad/s">Body yaw rate.</field>
      <field type="int32_t" name="lat" units="degE7">Latitude.</field>
      <field type="int32_t" name="lon" units="degE7">Longitude.</field>
      <field type="int32_t" name="alt" units="mm">Altitude.</field>
      <field type="int16_t" name="vx" units="cm/s">North velocity.</field>
      <field type="int16_t" name="vy" units="cm/s">East velocity.</field>
      <field type="int16_t" name="vz" units="cm/s">Down velocity.</field>
      <field type="uint16_t" name="ind_airspeed" units="cm/s">Indicated airspeed.</field>
      <field type="uint16_t" name="true_airspeed" units="cm/s">True airspeed.</field>
      <field type="int16_t" name="xacc" units="mG">Acceleration x.</field>
      <field type="int16_t" name="yacc" units="mG">Acceleration y.</field>
      <field type="int16_t" name="zacc" units="mG">Acceleration z.</field>
    </message>
    <message id="132" name="DISTANCE_SENSOR">
      <description>Range finder reading.</description>
      <field type="uint32_t" name="time_boot_ms" units="ms">Time since boot.</field>
      <field type="uint16_t" name="min_distance" units="cm">Shortest measurable distance.</field>
      <field type="uint16_t" name="max_distance" units="cm">Longest measurable distance.</field>
      <field type="uint16_t" name="current_distance" units="cm">Measured distance.</field>
      <field type="uint8_t" name="type" enum="MAV_DISTANCE_SENSOR">Sensor technology.</field>
      <field type="uint8_t" name="id">Sensor id.</field>
      <field type="uint8_t" name="orientation" enum="MAV_SENSOR_ORIENTATION">Direction the sensor faces.</field>
      <field type="uint8_t" name="covariance" units="cm^2">Measurement variance, UINT8_MAX if unknown.</field>
      <extensions/>
      <field type="float" name="horizontal_fov" units="rad">Horizontal field of view, 0 if unknown.</field>
      <field type="float" name="vertical_fov" units="rad">Vertical field of view, 0 if unknown.</field>
      <field type="float[4]" name="quaternion">Sensor orientation in the body frame (w, x, y, z), zeros if unused.</field>
      <field type="uint8_t" name="signal_quality" units="%">Signal quality, 0 unknown.</field>
    </message>
    <message id="148" name="AUTOPILOT_VERSION">
      <description>Software and hardware versions and protocol capabilities.</description>
      <field type="uint64_t" name="capabilities" enum="MAV_PROTOCOL_CAPABILITY" display="bitmask">Capability flags.</field>
      <field type="uint32_t" name="flight_sw_version">Flight software version.</field>
      <field type="uint32_t" name="middleware_sw_version">Middleware version.</field>
      <field type="uint32_t" name="os_sw_version">Operating system version.</field>
      <field type="uint32_t" name="board_version">Board version.</field>
      <field type="uint8_t[8]" name="flight_custom_version">Custom version, e.g. git hash bytes.</field>
      <field type="uint8_t[8]" name="middleware_custom_version">Custom version, e.g. git hash bytes.</field>
      <field type="uint8_t[8]" name="os_custom_version">Custom version, e.g. git hash bytes.</field>
      <field type="uint16_t" name="vendor_id">Board vendor id.</field>
      <field type="uint16_t" name="product_id">Product id.</field>
      <field type="uint64_t" name="uid">Hardware UID, 0 if none.</field>
      <extensions/>
      <field type="uint8_t[18]" name="uid2">Longer hardware UID, zeros if none.</field>
    </message>
    <message id="149" name="LANDING_TARGET">
      <description>Position of a landing target relative to the vehicle.</description>
      <field type="uint64_t" name="time_usec" units="us">Timestamp (Unix or since boot).</field>
      <field type="uint8_t" name="target_num">Target id.</field>
      <field type="uint8_t" name="frame" enum="MAV_FRAME">Frame of x, y, z.</field>
      <field type="float" name="angle_x" units="rad">Angular offset in the image, x.</field>
      <field type="float" name="angle_y" units="rad">Angular offset in the image, y.</field>
      <field type="float" name="distance" units="m">Distance to the target.</field>
      <field type="float" name="size_x" units="rad">Angular size, x.</field>
      <field type="float" name="size_y" units="rad">Angular size, y.</field>
      <extensions/>
      <field type="float" name="x" units="m">Target position x.</field>
      <field type="float" name="y" units="m">Target position y.</field>
      <field type="float" name="z" units="m">Target position z.</field>
      <field type="float[4]" name="q">Target orientation (w, x, y, z).</field>
      <field type="uint8_t" name="type" enum="LANDING_TARGET_TYPE">Kind of target.</field>
      <field type="uint8_t" name="position_valid" enum="MAV_BOOL">x, y, z, q and type are valid.</field>
    </message>
    <message id="242" name="HOME_POSITION">
      <description>Home position, global and local.</description>
      <field type="int32_t" name="latitude" units="degE7">Latitude.</field>
      <field type="int32_t" name="longitude" units="degE7">Longitude.</field>
      <field type="int32_t" name="altitude" units="mm">Altitude above mean sea level.</field>
      <field type="float" name="x" units="m">Local x.</field>
      <field type="float" name="y" units="m">Local y.</field>
      <field type="float" name="z" units="m">Local z (down).</field>
      <field type="float[4]" name="q">Surface normal and heading at takeoff (w, x, y, z).</field>
      <field type="float" name="approach_x" units="m">End of the approach vector, x.</field>
      <field type="float" name="approach_y" units="m">End of the approach vector, y.</field>
      <field type="float" name="approach_z" units="m">End of the approach vector, z.</field>
      <extensions/>
      <field type="uint64_t" name="time_usec" units="us">Timestamp (Unix or since boot).</field>
    </message>
    <message id="245" name="EXTENDED_SYS_STATE">
      <description>VTOL and landed state.</description>
      <field type="uint8_t" name="vtol_state" enum="MAV_VTOL_STATE">VTOL state.</field>
      <field type="uint8_t" name="landed_state" enum="MAV_LANDED_STATE">Landed state.</field>
    </message>
    <message id="251" name="NAMED_VALUE_FLOAT">
      <description>A named float value (e.g. a world sensor reading).</description>
      <field type="uint32_t" name="time_boot_ms" units="ms">Time since boot.</field>
      <field type="char[10]" name="name">Name of the value.</field>
      <field type="float" name="value">Value.</field>
    </message>
    <message id="252" name="NAMED_VALUE_INT">
      <description>A named integer value (e.g. an area trigger's state).</description>
      <field type="uint32_t" name="time_boot_ms" units="ms">Time since boot.</field>
      <field type="char[10]" name="name">Name of the value.</field>
      <field type="int32_t" name="value">Value.</field>
    </message>
    <message id="253" name="STATUSTEXT">
      <description>Human-readable status message.</description>
      <field type="uint8_t" name="severity" enum="MAV_SEVERITY">Severity.</field>
      <field type="char[50]" name="text">UTF-8 text, NUL-terminated only if shorter than 50.</field>
      <extensions/>
      <field type="uint16_t" name="id">Id joining the chunks of one long message, 0 for a single chunk.</field>
      <field type="uint8_t" name="chunk_seq">Chunk index, from 0.</field>
    </message>
    <message id="259" name="CAMERA_INFORMATION">
      <description>Static description of a camera.</description>
      <field type="uint32_t" name="time_boot_ms" units="ms">Time since boot.</field>
      <field type="uint8_t[32]" name="vendor_name">Vendor name.</field>
      <field type="uint8_t[32]" name="model_name">Model name.</field>
      <field type="uint32_t" name="firmware_version">Firmware version (dev, patch, minor, major bytes).</field>
      <field type="float" name="focal_length" units="mm">Focal length, NaN if unknown.</field>
      <field type="float" name="sensor_size_h" units="mm">Sensor width, NaN if unknown.</field>
      <field type="float" name="sensor_size_v" units="mm">Sensor height, NaN if unknown.</field>
      <field type="uint16_t" name="resolution_h" units="pix">Image width, 0 if unknown.</field>
      <field type="uint16_t" name="resolution_v" units="pix">Image height, 0 if unknown.</field>
      <field type="uint8_t" name="lens_id">Lens id, 0 if unknown.</field>
      <field type="uint32_t" name="flags" enum="CAMERA_CAP_FLAGS" display="bitmask">Capabilities.</field>
      <field type="uint16_t" name="cam_definition_version">Camera definition file version, 0 if none.</field>
      <field type="char[140]" name="cam_definition_uri">Camera definition file URI.</field>
      <extensions/>
      <field type="uint8_t" name="gimbal_device_id">Associated gimbal, 0 if none.</field>
      <field type="uint8_t" name="camera_device_id">Camera id behind an autopilot (1-6), 0 for a MAVLink camera.</field>
    </message>
    <message id="260" name="CAMERA_SETTINGS">
      <description>A camera's mode and settings.</description>
      <field type="uint32_t" name="time_boot_ms" units="ms">Time since boot.</field>
      <field type="uint8_t" name="mode_id" enum="CAMERA_MODE">Image, video or survey mode.</field>
      <extensions/>
      <field type="float" name="zoomLevel">Zoom, 0-100 or NaN when not known.</field>
      <field type="float" name="focusLevel">Focus, 0-100 or NaN when not known.</field>
      <field type="uint8_t" name="camera_device_id">Camera id behind an autopilot (1-6), 0 for a MAVLink camera.</field>
    </message>
    <message id="261" name="STORAGE_INFORMATION">
      <description>Where a camera stores its images: capacity and state.</description>
      <field type="uint32_t" name="time_boot_ms" units="ms">Time since boot.</field>
      <field type="uint8_t" name="storage_id">Storage index, from 1.</field>
      <field type="uint8_t" name="storage_count">How many storages.</field>
      <field type="uint8_t" name="status" enum="STORAGE_STATUS">Empty, unformatted, ready or not supported.</field>
      <field type="float" name="total_capacity" units="MiB">Total size.</field>
      <field type="float" name="used_capacity" units="MiB">Used.</field>
      <field type="float" name="available_capacity" units="MiB">Free.</field>
      <field type="float" name="read_speed" units="MiB/s">Read speed.</field>
      <field type="float" name="write_speed" units="MiB/s">Write speed.</field>
      <extensions/>
      <field type="uint8_t" name="type" enum="STORAGE_TYPE">Kind of medium.</field>
      <field type="char[32]" name="name">Name of the storage.</field>
      <field type="uint8_t" name="storage_usage" enum="STORAGE_USAGE_FLAG">What it is used for (photos, video).</field>
    </message>
    <message id="262" name="CAMERA_CAPTURE_STATUS">
      <description>Whether a camera is taking images or video, and how many.</description>
      <field type="uint32_t" name="time_boot_ms" units="ms">Time since boot.</field>
      <field type="uint8_t" name="image_status">0 idle, 1 capturing, 2 interval set but idle, 3 interval capturing.</field>
      <field type="uint8_t" name="video_status">0 idle, 1 recording.</field>
      <field type="float" name="image_interval" units="s">Interval between images.</field>
      <field type="uint32_t" name="recording_time_ms" units="ms">Time since video recording started.</field>
      <field type="float" name="available_capacity" units="MiB">Free storage.</field>
      <extensions/>
      <field type="int32_t" name="image_count">Images taken.</field>
      <field type="uint8_t" name="camera_device_id">Camera id behind an autopilot (1-6), 0 for a MAVLink camera.</field>
    </message>
    <message id="263" name="CAMERA_IMAGE_CAPTURED">
      <description>An image was taken: where, when and where it is stored.</description>
      <field type="uint32_t" name="time_boot_ms" units="ms">Time since boot.</field>
      <field type="uint64_t" name="time_utc" units="us">UTC time of the capture, 0 when not known.</field>
      <field type="uint8_t" name="camera_id">Deprecated, 0.</field>
      <field type="int32_t" name="lat" units="degE7">Latitude where taken.</field>
      <field type="int32_t" name="lon" units="degE7">Longitude where taken.</field>
      <field type="int32_t" name="alt" units="mm">Altitude above mean sea level.</field>
      <field type="int32_t" name="relative_alt" units="mm">Altitude above the home position.</field>
      <field type="float[4]" name="q">Camera attitude (w, x, y, z), NED.</field>
      <field type="int32_t" name="image_index">Index of the image in this capture sequence, from 0.</field>
      <field type="int8_t" name="capture_result">1 taken, 0 failed.</field>
      <field type="char[205]" name="file_url">Where the image is, a URL.</field>
    </message>
    <message id="269" name="VIDEO_STREAM_INFORMATION">
      <description>Description of a video stream.</description>
      <field type="uint8_t" name="stream_id">Stream id, from 1.</field>
      <field type="uint8_t" name="count">Number of streams.</field>
      <field type="uint8_t" name="type" enum="VIDEO_STREAM_TYPE">Stream transport.</field>
      <field type="uint16_t" name="flags" enum="VIDEO_STREAM_STATUS_FLAGS" display="bitmask">Status flags.</field>
      <field type="float" name="framerate" units="Hz">Frame rate.</field>
      <field type="uint16_t" name="resolution_h" units="pix">Width.</field>
      <field type="uint16_t" name="resolution_v" units="pix">Height.</field>
      <field type="uint32_t" name="bitrate" units="bits/s">Bit rate.</field>
      <field type="uint16_t" name="rotation" units="deg">Clockwise image rotation.</field>
      <field type="uint16_t" name="hfov" units="deg">Horizontal field of view.</field>
      <field type="char[32]" name="name">Stream name.</field>
      <field type="char[160]" name="uri">Stream URI or port.</field>
      <extensions/>
      <field type="uint8_t" name="encoding" enum="VIDEO_STREAM_ENCODING">Encoding.</field>
      <field type="uint8_t" name="camera_device_id">Camera id behind an autopilot (1-6), 0 for a MAVLink camera.</field>
    </message>
    <message id="280" name="GIMBAL_MANAGER_INFORMATION">
      <description>What a gimbal manager can do: capabilities and angle limits.</description>
      <field type="uint32_t" name="time_boot_ms" units="ms">Time since boot.</field>
      <field type="uint32_t" name="cap_flags" enum="GIMBAL_MANAGER_CAP_FLAGS" display="bitmask">Capabilities.</field>
      <field type="uint8_t" name="gimbal_device_id">Gimbal device managed (component id, or 1-6).</field>
      <field type="float" name="roll_min" units="rad">Lowest roll (positive: right).</field>
      <field type="float" name="roll_max" units="rad">Highest roll.</field>
      <field type="float" name="pitch_min" units="rad">Lowest pitch (positive: up).</field>
      <field type="float" name="pitch_max" units="rad">Highest pitch.</field>
      <field type="float" name="yaw_min" units="rad">Lowest yaw (positive: right).</field>
      <field type="float" name="yaw_max" units="rad">Highest yaw.</field>
    </message>
    <message id="281" name="GIMBAL_MANAGER_STATUS">
      <description>A gimbal manager's flags and who controls it, at a low rate.</description>
      <field type="uint32_t" name="time_boot_ms" units="ms">Time since boot.</field>
      <field type="uint32_t" name="flags" enum="GIMBAL_MANAGER_FLAGS" display="bitmask">Flags applied now.</field>
      <field type="uint8_t" name="gimbal_device_id">Gimbal device managed.</field>
      <field type="uint8_t" name="primary_control_sysid">System in primary control, 0 none.</field>
      <field type="uint8_t" name="primary_control_compid">Component in primary control, 0 none.</field>
      <field type="uint8_t" name="secondary_control_sysid">System in secondary control, 0 none.</field>
      <field type="uint8_t" name="secondary_control_compid">Component in secondary control, 0 none.</field>
    </message>
    <message id="282" name="GIMBAL_MANAGER_SET_ATTITUDE">
      <description>Point a gimbal: an attitude quaternion and/or angular rates (NaN where unused).</description>
      <field type="uint8_t" name="target_system">Target system.</field>
      <field type="uint8_t" name="target_component">Target component.</field>
      <field type="uint32_t" name="flags" enum="GIMBAL_MANAGER_FLAGS" display="bitmask">Flags to use.</field>
      <field type="uint8_t" name="gimbal_device_id">Gimbal device addressed, 0 all.</field>
      <field type="float[4]" name="q">Attitude w, x, y, z; NaN for rate control.</field>
      <field type="float" name="angular_velocity_x" units="rad/s">Roll rate, NaN unused.</field>
      <field type="float" name="angular_velocity_y" units="rad/s">Pitch rate (positive up), NaN unused.</field>
      <field type="float" name="angular_velocity_z" units="rad/s">Yaw rate (positive right), NaN unused.</field>
    </message>
    <message id="285" name="GIMBAL_DEVICE_ATTITUDE_STATUS">
      <description>A gimbal device's attitude, at a low rate.</description>
      <field type="uint8_t" name="target_system">Target system, 0 broadcast.</field>
      <field type="uint8_t" name="target_component">Target component, 0 broadcast.</field>
      <field type="uint32_t" name="time_boot_ms" units="ms">Time since boot.</field>
      <field type="uint16_t" name="flags" enum="GIMBAL_DEVICE_FLAGS" display="bitmask">Flags set now.</field>
      <field type="float[4]" name="q">Attitude w, x, y, z, in the frame the flags say.</field>
      <field type="float" name="angular_velocity_x" units="rad/s">Roll rate, NaN unknown.</field>
      <field type="float" name="angular_velocity_y" units="rad/s">Pitch rate, NaN unknown.</field>
      <field type="float" name="angular_velocity_z" units="rad/s">Yaw rate, NaN unknown.</field>
      <field type="uint32_t" name="failure_flags" enum="GIMBAL_DEVICE_ERROR_FLAGS" display="bitmask">Failures, 0 none.</field>
      <extensions/>
      <field type="float" name="delta_yaw" units="rad">Yaw between the Earth-frame and vehicle-frame quaternions.</field>
      <field type="float" name="delta_yaw_velocity" units="rad/s">Its rate.</field>
      <field type="uint8_t" name="gimbal_device_id">Device id when the manager sends this for a non-MAVLink gimbal, else 0.</field>
    </message>
    <message id="330" name="OBSTACLE_DISTANCE">
      <description>Obstacle distances around the vehicle, in sectors of a circle.</description>
      <field type="uint64_t" name="time_usec" units="us">Timestamp.</field>
      <field type="uint8_t" name="sensor_type" enum="MAV_DISTANCE_SENSOR">Sensor technology.</field>
      <field type="uint16_t[72]" name="distances" units="cm">Distance per sector; max_distance + 1: nothing there; UINT16_MAX: unknown or unused.</field>
      <field type="uint8_t" name="increment" units="deg">Sector width, integer degrees (0: see increment_f).</field>
      <field type="uint16_t" name="min_distance" units="cm">Shortest measurable distance.</field>
      <field type="uint16_t" name="max_distance" units="cm">Longest measurable distance.</field>
      <extensions/>
      <field type="float" name="increment_f" units="deg">Sector width, precise; used when non-zero.</field>
      <field type="float" name="angle_offset" units="deg">Angle of the first sector's centre from the frame's forward axis, positive clockwise.</field>
      <field type="uint8_t" name="frame" enum="MAV_FRAME">Frame of the angles: MAV_FRAME_BODY_FRD or MAV_FRAME_LOCAL_NED.</field>
    </message>
  </messages>
</mavlink>
