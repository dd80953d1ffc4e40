#pragma once
// The flight software's shared vocabulary: sensor inputs as the HIL link
// delivers them, commands and their outcomes, modes, mission items, events
// for the MAVLink services and the published status. The commander,
// navigator, control cascade and services include this, not each other.
//
// Frames and units: local NED (origin = first good GPS fix), body FRD, SI
// units, times in microseconds of the sensor clock (HIL time_usec).
// Thread safety: plain values.

#include <cstdint>
#include <limits>
#include <string>

#include "math/types.h"

namespace hilsim::autopilot {

// sensor inputs, as the HIL link delivers them (HIL_SENSOR / HIL_GPS / DISTANCE_SENSOR)
struct ImuInput {
  std::uint64_t t_us = 0;
  Vec3 accel_frd_m_s2 = Vec3::Zero();  // specific force (at rest z = -9.81)
  Vec3 gyro_frd_rad_s = Vec3::Zero();
};
struct MagInput {
  std::uint64_t t_us = 0;
  Vec3 field_frd_gauss = Vec3::Zero();
};
struct BaroInput {
  std::uint64_t t_us = 0;
  double pressure_hpa = 1013.25;
  double temperature_c = 15.0;
  double pressure_alt_m = 0.0;  // ISA pressure altitude
};
struct GpsInput {
  std::uint64_t t_us = 0;
  double lat_deg = 0.0, lon_deg = 0.0, alt_msl_m = 0.0;
  Vec3 v_ned_m_s = Vec3::Zero();
  int fix_type = 0;  // GPS_FIX_TYPE: 3 = 3D
  double eph_m = 99.0, epv_m = 99.0;
  int satellites = 0;
};
struct RangeInput {  // downward distance sensor (orientation PITCH_270)
  std::uint64_t t_us = 0;
  double distance_m = 0.0;
  bool valid = false;
};
// LANDING_TARGET: position (frame MAV_FRAME_BODY_FRD / BODY_NED: body-frame
// offset of the target from the vehicle; LOCAL_OFFSET_NED: NED offset;
// LOCAL_NED: target position in the local frame), or, when !position_valid,
// the angles of the target off the optical axis of a downward camera aligned
// with the body (angle_x towards body x = forward, angle_y towards body
// y = right; p_body = distance * normalise(tan ax, tan ay, 1)) and the
// distance to it.
struct LandingTargetInput {
  std::uint64_t t_us = 0;
  bool position_valid = false;
  Vec3 p_m = Vec3::Zero();
  int frame = 12;  // MAV_FRAME
  double angle_x_rad = 0.0, angle_y_rad = 0.0, distance_m = 0.0;
};
// SET_POSITION_TARGET_LOCAL_NED, already decoded (type_mask bits as MAVLink's POSITION_TARGET_TYPEMASK)
struct PositionTarget {
  std::uint64_t t_us = 0;
  int frame = 1;  // MAV_FRAME_LOCAL_NED, LOCAL_OFFSET_NED (7), BODY_NED (8), BODY_OFFSET_NED (9)
  std::uint16_t type_mask = 0;
  Vec3 p_ned_m = Vec3::Zero(), v_ned_m_s = Vec3::Zero(), a_ned_m_s2 = Vec3::Zero();
  double yaw_rad = 0.0, yaw_rate_rad_s = 0.0;
};
// MANUAL_CONTROL normalised: x forward (pitch), y right (roll), r yaw right in
// [-1, 1]; z throttle in [0, 1] (0.5 = hold altitude in altitude/position mode)
struct ManualInput {
  std::uint64_t t_us = 0;
  double x = 0.0, y = 0.0, z = 0.5, r = 0.0;
};

enum class FlightMode {
  kManual,
  kAltitude,
  kPosition,
  kHold,
  kTakeoff,
  kMission,
  kReturn,
  kLand,
  kOffboard,
  kPrecisionLand
};
enum class LandedState { kUndefined, kOnGround, kInAir, kTakeoff, kLanding };  // = MAV_LANDED_STATE values

const char* to_string(FlightMode mode);

struct MissionItem {  // MISSION_ITEM_INT as stored
  std::uint16_t seq = 0;
  std::uint16_t command = 16;  // MAV_CMD
  int frame = 6;  // MAV_FRAME (GLOBAL_RELATIVE_ALT_INT)
  double param1 = 0.0, param2 = 0.0, param3 = 0.0;
  double param4 = std::numeric_limits<double>::quiet_NaN();  // NAV_WAYPOINT yaw (deg); NaN: along the track
  double lat_deg = 0.0, lon_deg = 0.0;  // for local frames: x, y (m)
  double alt_m = 0.0;  // for LOCAL_NED: z (m, down)
  bool autocontinue = true;
};

enum class CommandResult { kAccepted, kTemporarilyRejected, kDenied, kUnsupported, kFailed };  // = MAV_RESULT
struct CommandOutcome {
  CommandResult result = CommandResult::kAccepted;
  std::string reason;  // -> STATUSTEXT on refusal
  bool accepted() const { return result == CommandResult::kAccepted; }
};

// events the services turn into MAVLink (STATUSTEXT, MISSION_ITEM_REACHED, ...)
struct Event {
  enum Kind { kStatusText, kMissionItemReached, kMissionCurrent, kLanded, kDisarmed, kArmed } kind = kStatusText;
  int severity = 6;  // MAV_SEVERITY (6 info, 4 warning, 3 error, 2 critical)
  std::string text;
  int seq = -1;  // mission item for kMissionItemReached / kMissionCurrent
  std::uint64_t t_us = 0;
};

struct Estimate {  // the estimator's output (never ground truth)
  Vec3 p_ned_m = Vec3::Zero(), v_ned_m_s = Vec3::Zero();
  Quat q_ned_body = Quat::Identity();
  Vec3 omega_body_rad_s = Vec3::Zero();  // bias-corrected gyro
  bool attitude_valid = false, position_valid = false;
  double lat_deg = 0.0, lon_deg = 0.0, alt_msl_m = 0.0;  // from the local estimate + origin
  // added: the local frame's origin, accuracy and distance to ground
  bool origin_valid = false;
  double origin_lat_deg = 0.0, origin_lon_deg = 0.0, origin_alt_msl_m = 0.0;
  double eph_m = 99.0, epv_m = 99.0;  // 1-sigma horizontal / vertical position error
  double distance_to_ground_m = 0.0;  // rangefinder when valid, else height above home
};

struct Status {
  bool armed = false;
  FlightMode mode = FlightMode::kHold;
  LandedState landed = LandedState::kOnGround;
  Estimate estimate;
  bool home_set = false;
  double home_lat_deg = 0.0, home_lon_deg = 0.0, home_alt_msl_m = 0.0;
  Vec3 home_ned_m = Vec3::Zero();
  int mission_current = 0;
  int mission_count = 0;
  bool mission_finished = false;
  double battery_voltage_v = -1.0;  // no battery input: unknown (< 0)
  int battery_remaining_pct = -1;  // -1: unknown
  double load_pct = 0.0;
  bool sensors_ok = false;
  std::uint32_t sensors_present_bits = 0, sensors_health_bits = 0;  // MAV_SYS_STATUS_SENSOR
  // added: the time of the last update and the setpoints of the cascade
  // (POSITION_TARGET_LOCAL_NED / ATTITUDE_TARGET feedback)
  std::uint64_t t_us = 0;
  Vec3 position_setpoint_ned_m = Vec3::Zero();
  Vec3 velocity_setpoint_ned_m_s = Vec3::Zero();
  double yaw_setpoint_rad = 0.0;
  Quat attitude_setpoint = Quat::Identity();
  Vec3 rate_setpoint_body_rad_s = Vec3::Zero();
  double thrust_setpoint = 0.0;  // normalised collective [0, 1]
  double hover_thrust = 0.0;  // in use: MPC_THR_HOVER or the hover thrust estimate
  bool landing_target_valid = false;
  Vec3 landing_target_ned_m = Vec3::Zero();
};

}  // namespace hilsim::autopilot
