#include "autopilot/telemetry.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "math/rotation.h"
#include "mavlink/enums.h"

namespace hilsim::autopilot {

namespace {

using namespace hilsim::mavlink;

constexpr std::uint32_t kIdHeartbeat = Heartbeat::kId;
constexpr std::uint32_t kIdSysStatus = SysStatus::kId;
constexpr std::uint32_t kIdGpsRaw = GpsRawInt::kId;
constexpr std::uint32_t kIdAttitude = Attitude::kId;
constexpr std::uint32_t kIdAttitudeQ = AttitudeQuaternion::kId;
constexpr std::uint32_t kIdLocalPos = LocalPositionNed::kId;
constexpr std::uint32_t kIdGlobalPos = GlobalPositionInt::kId;
constexpr std::uint32_t kIdMissionCurrent = MissionCurrent::kId;
constexpr std::uint32_t kIdPosTarget = PositionTargetLocalNed::kId;
constexpr std::uint32_t kIdVersion = AutopilotVersion::kId;
constexpr std::uint32_t kIdHome = HomePosition::kId;
constexpr std::uint32_t kIdExtState = ExtendedSysState::kId;

// MISSION_STATE (common.xml)
constexpr std::uint8_t kMissionStateNoMission = 1;
constexpr std::uint8_t kMissionStateNotStarted = 2;
constexpr std::uint8_t kMissionStateActive = 3;
constexpr std::uint8_t kMissionStatePaused = 4;
constexpr std::uint8_t kMissionStateComplete = 5;

std::uint32_t time_boot_ms(std::uint64_t t_us) { return static_cast<std::uint32_t>(t_us / 1000); }

std::int32_t deg_e7(double deg) { return static_cast<std::int32_t>(std::llround(deg * 1e7)); }
std::int32_t mm(double m) {
  const double v = std::clamp(m * 1000.0, -2147483647.0, 2147483647.0);
  return static_cast<std::int32_t>(std::llround(v));
}
std::int16_t cm_s(double m_s) {
  return static_cast<std::int16_t>(std::llround(std::clamp(m_s * 100.0, -32767.0, 32767.0)));
}
// heading in centidegrees [0, 36000)
std::uint16_t cdeg_heading(double rad) {
  double deg = std::fmod(rad * kRadToDeg, 360.0);
  if (deg < 0) deg += 360.0;
  long v = std::lround(deg * 100.0);
  if (v >= 36000) v -= 36000;
  return static_cast<std::uint16_t>(v);
}
std::uint16_t u16_clamped(double v) {
  if (!std::isfinite(v)) return std::numeric_limits<std::uint16_t>::max();
  return static_cast<std::uint16_t>(std::llround(std::clamp(v, 0.0, 65535.0)));
}

// default rates in Hz per profile, in stream_ids() order; 0 = off
struct ProfileRates {
  std::array<double, TelemetryStreams::kStreamCount> hz;
};
//                                   HB  SYS GPS  ATT  ATTQ LPOS GPOS MCUR PTGT VER HOME EXT
constexpr ProfileRates kGcsRates{{{1.0, 1.0, 1.0, 20.0, 5.0, 5.0, 5.0, 1.0, 1.0, 0.0, 0.5, 1.0}}};
constexpr ProfileRates kOnboardRates{{{1.0, 1.0, 1.0, 50.0, 50.0, 30.0, 10.0, 1.0, 5.0, 0.0, 0.5, 5.0}}};
constexpr ProfileRates kSimulatorRates{{{1.0, 1.0, 1.0, 10.0, 0.0, 0.0, 5.0, 1.0, 0.0, 0.0, 0.5, 1.0}}};

const ProfileRates& rates_of(LinkProfile p) {
  switch (p) {
    case LinkProfile::kGcs:
      return kGcsRates;
    case LinkProfile::kOnboard:
      return kOnboardRates;
    case LinkProfile::kSimulator:
      break;
  }
  return kSimulatorRates;
}

}  // namespace

std::uint32_t px4_custom_mode(FlightMode mode) {
  auto encode = [](std::uint32_t main, std::uint32_t sub) { return (main << 16) | (sub << 24); };
  switch (mode) {
    case FlightMode::kManual:
      return encode(kPx4MainManual, 0);
    case FlightMode::kAltitude:
      return encode(kPx4MainAltctl, 0);
    case FlightMode::kPosition:
      return encode(kPx4MainPosctl, 0);
    case FlightMode::kHold:
      return encode(kPx4MainAuto, kPx4AutoLoiter);
    case FlightMode::kTakeoff:
      return encode(kPx4MainAuto, kPx4AutoTakeoff);
    case FlightMode::kMission:
      return encode(kPx4MainAuto, kPx4AutoMission);
    case FlightMode::kReturn:
      return encode(kPx4MainAuto, kPx4AutoRtl);
    case FlightMode::kLand:
      return encode(kPx4MainAuto, kPx4AutoLand);
    case FlightMode::kOffboard:
      return encode(kPx4MainOffboard, 0);
    case FlightMode::kPrecisionLand:
      return encode(kPx4MainAuto, kPx4AutoPrecland);
  }
  return encode(kPx4MainAuto, kPx4AutoLoiter);
}

bool flight_mode_from_px4(std::uint8_t main_mode, std::uint8_t sub_mode, FlightMode* mode) {
  FlightMode m{};
  switch (main_mode) {
    case kPx4MainManual:
      m = FlightMode::kManual;
      break;
    case kPx4MainAltctl:
      m = FlightMode::kAltitude;
      break;
    case kPx4MainPosctl:
      m = FlightMode::kPosition;
      break;
    case kPx4MainOffboard:
      m = FlightMode::kOffboard;
      break;
    case kPx4MainAuto:
      switch (sub_mode) {
        case kPx4AutoReady:  // PX4 treats AUTO.READY like a hold
        case kPx4AutoLoiter:
          m = FlightMode::kHold;
          break;
        case kPx4AutoTakeoff:
          m = FlightMode::kTakeoff;
          break;
        case kPx4AutoMission:
          m = FlightMode::kMission;
          break;
        case kPx4AutoRtl:
          m = FlightMode::kReturn;
          break;
        case kPx4AutoLand:
          m = FlightMode::kLand;
          break;
        case kPx4AutoPrecland:
          m = FlightMode::kPrecisionLand;
          break;
        default:
          return false;
      }
      break;
    default:
      return false;
  }
  *mode = m;
  return true;
}

std::uint8_t px4_base_mode(const Status& status, bool hil) {
  std::uint8_t b = MAV_MODE_FLAG_CUSTOM_MODE_ENABLED;
  if (status.armed) b |= MAV_MODE_FLAG_SAFETY_ARMED;
  if (hil) b |= MAV_MODE_FLAG_HIL_ENABLED;
  switch (status.mode) {
    case FlightMode::kManual:
    case FlightMode::kAltitude:
      b |= MAV_MODE_FLAG_MANUAL_INPUT_ENABLED | MAV_MODE_FLAG_STABILIZE_ENABLED;
      break;
    case FlightMode::kPosition:
      b |= MAV_MODE_FLAG_MANUAL_INPUT_ENABLED | MAV_MODE_FLAG_STABILIZE_ENABLED | MAV_MODE_FLAG_GUIDED_ENABLED;
      break;
    case FlightMode::kHold:
    case FlightMode::kTakeoff:
    case FlightMode::kMission:
    case FlightMode::kReturn:
    case FlightMode::kLand:
    case FlightMode::kOffboard:
    case FlightMode::kPrecisionLand:
      b |= MAV_MODE_FLAG_AUTO_ENABLED | MAV_MODE_FLAG_STABILIZE_ENABLED | MAV_MODE_FLAG_GUIDED_ENABLED;
      break;
  }
  return b;
}

std::uint8_t mav_type_for_motors(int motor_count) {
  switch (motor_count) {
    case 3:
      return MAV_TYPE_TRICOPTER;
    case 4:
      return MAV_TYPE_QUADROTOR;
    case 6:
      return MAV_TYPE_HEXAROTOR;
    case 8:
      return MAV_TYPE_OCTOROTOR;
    case 10:
      return MAV_TYPE_DECAROTOR;
    case 12:
      return MAV_TYPE_DODECAROTOR;
    default:
      return MAV_TYPE_GENERIC_MULTIROTOR;
  }
}

std::uint64_t autopilot_capabilities() {
  return MAV_PROTOCOL_CAPABILITY_PARAM_FLOAT | MAV_PROTOCOL_CAPABILITY_MISSION_INT |
         MAV_PROTOCOL_CAPABILITY_COMMAND_INT | MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_BYTEWISE |
         MAV_PROTOCOL_CAPABILITY_SET_POSITION_TARGET_LOCAL_NED | MAV_PROTOCOL_CAPABILITY_MAVLINK2;
}

Heartbeat make_heartbeat(const Status& status, const VehicleIdentity& id) {
  Heartbeat m;
  m.type = id.mav_type;
  m.autopilot = MAV_AUTOPILOT_PX4;
  m.base_mode = px4_base_mode(status, id.hil);
  m.custom_mode = px4_custom_mode(status.mode);
  m.system_status = status.armed ? MAV_STATE_ACTIVE : MAV_STATE_STANDBY;
  m.mavlink_version = 3;
  return m;
}

SysStatus make_sys_status(const Status& status) {
  SysStatus m;
  m.onboard_control_sensors_present = status.sensors_present_bits;
  m.onboard_control_sensors_enabled = status.sensors_present_bits;
  m.onboard_control_sensors_health = status.sensors_health_bits;
  m.load = static_cast<std::uint16_t>(std::llround(std::clamp(status.load_pct, 0.0, 100.0) * 10.0));
  m.voltage_battery = status.battery_voltage_v < 0 ? std::numeric_limits<std::uint16_t>::max()
                                                   : u16_clamped(status.battery_voltage_v * 1000.0);
  m.current_battery = -1;
  m.battery_remaining = static_cast<std::int8_t>(std::clamp(status.battery_remaining_pct, -1, 100));
  return m;
}

ExtendedSysState make_extended_sys_state(const Status& status) {
  ExtendedSysState m;
  m.vtol_state = MAV_VTOL_STATE_UNDEFINED;
  m.landed_state = static_cast<std::uint8_t>(status.landed);
  return m;
}

Attitude make_attitude(const Status& status, std::uint64_t t_us) {
  const EulerAngles e = euler_from_quat(status.estimate.q_ned_body);
  Attitude m;
  m.time_boot_ms = time_boot_ms(t_us);
  m.roll = static_cast<float>(e.roll_rad);
  m.pitch = static_cast<float>(e.pitch_rad);
  m.yaw = static_cast<float>(e.yaw_rad);
  m.rollspeed = static_cast<float>(status.estimate.omega_body_rad_s.x());
  m.pitchspeed = static_cast<float>(status.estimate.omega_body_rad_s.y());
  m.yawspeed = static_cast<float>(status.estimate.omega_body_rad_s.z());
  return m;
}

AttitudeQuaternion make_attitude_quaternion(const Status& status, std::uint64_t t_us) {
  const Quat& q = status.estimate.q_ned_body;
  AttitudeQuaternion m;
  m.time_boot_ms = time_boot_ms(t_us);
  m.q1 = static_cast<float>(q.w());
  m.q2 = static_cast<float>(q.x());
  m.q3 = static_cast<float>(q.y());
  m.q4 = static_cast<float>(q.z());
  m.rollspeed = static_cast<float>(status.estimate.omega_body_rad_s.x());
  m.pitchspeed = static_cast<float>(status.estimate.omega_body_rad_s.y());
  m.yawspeed = static_cast<float>(status.estimate.omega_body_rad_s.z());
  return m;
}

LocalPositionNed make_local_position(const Status& status, std::uint64_t t_us) {
  const Estimate& e = status.estimate;
  LocalPositionNed m;
  m.time_boot_ms = time_boot_ms(t_us);
  m.x = static_cast<float>(e.p_ned_m.x());
  m.y = static_cast<float>(e.p_ned_m.y());
  m.z = static_cast<float>(e.p_ned_m.z());
  m.vx = static_cast<float>(e.v_ned_m_s.x());
  m.vy = static_cast<float>(e.v_ned_m_s.y());
  m.vz = static_cast<float>(e.v_ned_m_s.z());
  return m;
}

GlobalPositionInt make_global_position(const Status& status, std::uint64_t t_us) {
  const Estimate& e = status.estimate;
  GlobalPositionInt m;
  m.time_boot_ms = time_boot_ms(t_us);
  m.lat = deg_e7(e.lat_deg);
  m.lon = deg_e7(e.lon_deg);
  m.alt = mm(e.alt_msl_m);
  m.relative_alt = status.home_set ? mm(e.alt_msl_m - status.home_alt_msl_m) : mm(-e.p_ned_m.z());
  m.vx = cm_s(e.v_ned_m_s.x());
  m.vy = cm_s(e.v_ned_m_s.y());
  m.vz = cm_s(e.v_ned_m_s.z());
  m.hdg = e.attitude_valid ? cdeg_heading(euler_from_quat(e.q_ned_body).yaw_rad)
                           : std::numeric_limits<std::uint16_t>::max();
  return m;
}

GpsRawInt make_gps_raw(const GpsInput* gps) {
  GpsRawInt m;
  constexpr std::uint16_t kUnknown16 = std::numeric_limits<std::uint16_t>::max();
  if (gps == nullptr) {
    m.fix_type = GPS_FIX_TYPE_NO_GPS;
    m.eph = m.epv = m.vel = m.cog = kUnknown16;
    m.satellites_visible = std::numeric_limits<std::uint8_t>::max();
    return m;
  }
  m.time_usec = gps->t_us;
  m.fix_type = static_cast<std::uint8_t>(std::clamp(gps->fix_type, 0, 8));
  m.lat = deg_e7(gps->lat_deg);
  m.lon = deg_e7(gps->lon_deg);
  m.alt = mm(gps->alt_msl_m);
  m.eph = u16_clamped(gps->eph_m * 100.0);
  m.epv = u16_clamped(gps->epv_m * 100.0);
  const double vn = gps->v_ned_m_s.x(), ve = gps->v_ned_m_s.y();
  const double speed = std::hypot(vn, ve);
  m.vel = u16_clamped(speed * 100.0);
  m.cog = speed > 0.1 ? cdeg_heading(std::atan2(ve, vn)) : kUnknown16;
  m.satellites_visible = static_cast<std::uint8_t>(std::clamp(gps->satellites, 0, 254));
  m.alt_ellipsoid = 0;
  m.h_acc = static_cast<std::uint32_t>(std::llround(std::clamp(gps->eph_m, 0.0, 4e6) * 1000.0));
  m.v_acc = static_cast<std::uint32_t>(std::llround(std::clamp(gps->epv_m, 0.0, 4e6) * 1000.0));
  return m;
}

HomePosition make_home_position(const Status& status, std::uint64_t t_us) {
  HomePosition m;
  m.latitude = deg_e7(status.home_lat_deg);
  m.longitude = deg_e7(status.home_lon_deg);
  m.altitude = mm(status.home_alt_msl_m);
  m.x = static_cast<float>(status.home_ned_m.x());
  m.y = static_cast<float>(status.home_ned_m.y());
  m.z = static_cast<float>(status.home_ned_m.z());
  m.q = {1.0f, 0.0f, 0.0f, 0.0f};
  m.time_usec = t_us;
  return m;
}

MissionCurrent make_mission_current(const Status& status) {
  MissionCurrent m;
  m.seq = static_cast<std::uint16_t>(std::max(0, status.mission_current));
  m.total = static_cast<std::uint16_t>(std::max(0, status.mission_count));
  const bool in_mission = status.mode == FlightMode::kMission;
  if (status.mission_count == 0) {
    m.mission_state = kMissionStateNoMission;
  } else if (status.mission_finished) {
    m.mission_state = kMissionStateComplete;
  } else if (in_mission) {
    m.mission_state = kMissionStateActive;
  } else if (status.mission_current == 0) {
    m.mission_state = kMissionStateNotStarted;
  } else {
    m.mission_state = kMissionStatePaused;
  }
  m.mission_mode = in_mission ? 1 : 2;
  return m;
}

PositionTargetLocalNed make_position_target(const Status& status, std::uint64_t t_us) {
  PositionTargetLocalNed m;
  m.time_boot_ms = time_boot_ms(t_us);
  m.coordinate_frame = MAV_FRAME_LOCAL_NED;
  m.type_mask = POSITION_TARGET_TYPEMASK_AX_IGNORE | POSITION_TARGET_TYPEMASK_AY_IGNORE |
                POSITION_TARGET_TYPEMASK_AZ_IGNORE | POSITION_TARGET_TYPEMASK_YAW_RATE_IGNORE;
  m.x = static_cast<float>(status.position_setpoint_ned_m.x());
  m.y = static_cast<float>(status.position_setpoint_ned_m.y());
  m.z = static_cast<float>(status.position_setpoint_ned_m.z());
  m.vx = static_cast<float>(status.velocity_setpoint_ned_m_s.x());
  m.vy = static_cast<float>(status.velocity_setpoint_ned_m_s.y());
  m.vz = static_cast<float>(status.velocity_setpoint_ned_m_s.z());
  m.yaw = static_cast<float>(status.yaw_setpoint_rad);
  return m;
}

AutopilotVersion make_autopilot_version(const VehicleIdentity& id) {
  AutopilotVersion m;
  m.capabilities = autopilot_capabilities();
  m.flight_sw_version = id.flight_sw_version;
  m.middleware_sw_version = id.flight_sw_version;
  m.os_sw_version = 0;
  m.board_version = 0;
  // "hilsim" + sysid, so each instance has its own uid
  m.uid = id.uid != 0 ? id.uid : (0x48494C53494D0000ull | id.sysid);
  const char tag[8] = {'h', 'i', 'l', 's', 'i', 'm', '0', '1'};
  for (std::size_t i = 0; i < 8; ++i) m.flight_custom_version[i] = static_cast<std::uint8_t>(tag[i]);
  return m;
}

bool write_telemetry(std::uint32_t msgid, const TelemetryInput& in, const VehicleIdentity& id, LinkOutbox& out) {
  const Status& s = *in.status;
  switch (msgid) {
    case kIdHeartbeat:
      out.send(make_heartbeat(s, id));
      return true;
    case kIdSysStatus:
      out.send(make_sys_status(s));
      return true;
    case kIdExtState:
      out.send(make_extended_sys_state(s));
      return true;
    case kIdAttitude:
      if (!s.estimate.attitude_valid) return false;
      out.send(make_attitude(s, in.t_us));
      return true;
    case kIdAttitudeQ:
      if (!s.estimate.attitude_valid) return false;
      out.send(make_attitude_quaternion(s, in.t_us));
      return true;
    case kIdLocalPos:
      if (!s.estimate.position_valid) return false;
      out.send(make_local_position(s, in.t_us));
      return true;
    case kIdGlobalPos:
      if (!s.estimate.position_valid || !s.estimate.origin_valid) return false;
      out.send(make_global_position(s, in.t_us));
      return true;
    case kIdGpsRaw:
      out.send(make_gps_raw(in.gps));
      return true;
    case kIdHome:
      if (!s.home_set) return false;
      out.send(make_home_position(s, in.t_us));
      return true;
    case kIdMissionCurrent:
      out.send(make_mission_current(s));
      return true;
    case kIdPosTarget:
      if (!s.armed) return false;
      out.send(make_position_target(s, in.t_us));
      return true;
    case kIdVersion:
      out.send(make_autopilot_version(id));
      return true;
    default:
      return false;
  }
}

const std::array<std::uint32_t, TelemetryStreams::kStreamCount>& TelemetryStreams::stream_ids() {
  static constexpr std::array<std::uint32_t, kStreamCount> kIds{
      kIdHeartbeat, kIdSysStatus,      kIdGpsRaw,    kIdAttitude, kIdAttitudeQ, kIdLocalPos,
      kIdGlobalPos, kIdMissionCurrent, kIdPosTarget, kIdVersion,  kIdHome,      kIdExtState};
  return kIds;
}

bool TelemetryStreams::streamable(std::uint32_t msgid) {
  const auto& ids = stream_ids();
  return std::find(ids.begin(), ids.end(), msgid) != ids.end();
}

std::int64_t TelemetryStreams::default_interval_us(LinkProfile profile, std::uint32_t msgid) {
  const auto& ids = stream_ids();
  const auto it = std::find(ids.begin(), ids.end(), msgid);
  if (it == ids.end()) return -1;
  const double hz = rates_of(profile).hz[static_cast<std::size_t>(it - ids.begin())];
  return hz > 0 ? static_cast<std::int64_t>(std::llround(1e6 / hz)) : -1;
}

TelemetryStreams::TelemetryStreams(LinkProfile profile) : profile_(profile) {
  const auto& ids = stream_ids();
  for (std::size_t i = 0; i < kStreamCount; ++i) {
    entries_[i].msgid = ids[i];
    entries_[i].interval_us = default_interval_us(profile, ids[i]);
    entries_[i].next_due_us = 0;
  }
}

TelemetryStreams::Entry* TelemetryStreams::find(std::uint32_t msgid) {
  for (Entry& e : entries_) {
    if (e.msgid == msgid) return &e;
  }
  return nullptr;
}

const TelemetryStreams::Entry* TelemetryStreams::find(std::uint32_t msgid) const {
  for (const Entry& e : entries_) {
    if (e.msgid == msgid) return &e;
  }
  return nullptr;
}

bool TelemetryStreams::set_interval(std::uint32_t msgid, std::int64_t interval_us, std::uint64_t t_us) {
  Entry* e = find(msgid);
  if (e == nullptr || interval_us < -1) return false;
  const std::int64_t next = interval_us == 0 ? default_interval_us(profile_, msgid) : interval_us;
  const bool was_on = e->interval_us > 0;
  e->interval_us = next;
  if (next > 0 && (!was_on || e->next_due_us > t_us + static_cast<std::uint64_t>(next))) e->next_due_us = t_us;
  return true;
}

std::int64_t TelemetryStreams::interval_us(std::uint32_t msgid) const {
  const Entry* e = find(msgid);
  return e == nullptr ? -1 : e->interval_us;
}

}  // namespace hilsim::autopilot
