#include "autopilot/commander.h"

#include <cmath>
#include <limits>

#include "autopilot/estimator.h"
#include "mavlink/enums.h"

namespace hilsim::autopilot {
namespace {

// MAV_SYS_STATUS_SENSOR bits (mavlink/enums.h)
namespace sensor_bit {
constexpr std::uint32_t kGyro = mavlink::MAV_SYS_STATUS_SENSOR_3D_GYRO;
constexpr std::uint32_t kAccel = mavlink::MAV_SYS_STATUS_SENSOR_3D_ACCEL;
constexpr std::uint32_t kMag = mavlink::MAV_SYS_STATUS_SENSOR_3D_MAG;
constexpr std::uint32_t kAbsPressure = mavlink::MAV_SYS_STATUS_SENSOR_ABSOLUTE_PRESSURE;
constexpr std::uint32_t kGps = mavlink::MAV_SYS_STATUS_SENSOR_GPS;
constexpr std::uint32_t kLaserPosition = mavlink::MAV_SYS_STATUS_SENSOR_LASER_POSITION;
constexpr std::uint32_t kAngularRate = mavlink::MAV_SYS_STATUS_SENSOR_ANGULAR_RATE_CONTROL;
constexpr std::uint32_t kAttitude = mavlink::MAV_SYS_STATUS_SENSOR_ATTITUDE_STABILIZATION;
constexpr std::uint32_t kYawPosition = mavlink::MAV_SYS_STATUS_SENSOR_YAW_POSITION;
constexpr std::uint32_t kZAltitude = mavlink::MAV_SYS_STATUS_SENSOR_Z_ALTITUDE_CONTROL;
constexpr std::uint32_t kXyPosition = mavlink::MAV_SYS_STATUS_SENSOR_XY_POSITION_CONTROL;
constexpr std::uint32_t kMotorOutputs = mavlink::MAV_SYS_STATUS_SENSOR_MOTOR_OUTPUTS;
constexpr std::uint32_t kAhrs = mavlink::MAV_SYS_STATUS_SENSOR_AHRS;
constexpr std::uint32_t kPrearmCheck = mavlink::MAV_SYS_STATUS_SENSOR_PREARM_CHECK;
}  // namespace sensor_bit

}  // namespace

bool needs_position(FlightMode mode) {
  switch (mode) {
    case FlightMode::kManual:
    case FlightMode::kAltitude:
    case FlightMode::kLand:
      return false;
    default:
      return true;
  }
}

Commander::Commander(const FlightSettings& settings, const FlightClock& clock, EventQueue& events,
                     const Estimator& estimator, Navigator& navigator, ControlCascade& cascade, Home& home)
    : s_(settings), clock_(clock), events_(events), est_(estimator), nav_(navigator), cascade_(cascade), home_(home) {
  land_detector_.set_landed(true, 0.0);
}

void Commander::on_gps(const GpsInput& gps) {
  last_gps_us_ = gps.t_us;
  last_gps_ = gps;
  // home at the first position, until arming sets it again
  if (!home_.set && est_.position_valid()) set_home();
}

void Commander::on_range(const RangeInput& range) {
  range_present_ = true;
  if (range.valid) last_range_us_ = range.t_us;
}

void Commander::enter_mode(FlightMode m) {
  mode_ = m;
  nav_.on_mode_entered();
}

// land where the vehicle is
void Commander::start_land() {
  enter_mode(FlightMode::kLand);
  nav_.start_land_here();
}

void Commander::update_landed_state() {
  const CascadeSetpoints& sp = cascade_.setpoints();
  LandingDetectorInput ld;
  ld.t_s = clock_.t_s;
  ld.armed = armed_;
  ld.v_ned_m_s = est_.v_ned_m_s();
  ld.z_ned_m = est_.p_ned_m().z();
  ld.thrust_sp = sp.thrust;
  ld.hover_thrust = cascade_.hover_thrust();
  ld.thrust_min = cascade_.position_control().params().thrust_min;
  ld.descent_requested = sp.descent_requested;
  ld.descent_sp_m_s = sp.v_ned_m_s.z();
  land_detector_.update(ld);
  const bool was_landed = landed_;
  landed_ = land_detector_.landed();
  if (armed_ && was_landed && !landed_) {
    flown_since_arm_ = true;
    events_.status_text(kSeverityInfo, "Takeoff detected");
  }
  if (armed_ && !was_landed && landed_) {
    landed_since_s_ = clock_.t_s;
    events_.push(Event::kLanded, kSeverityInfo, "Landing detected");
  }
  // auto-disarm
  if (armed_ && landed_ && !cascade_.takeoff_in_progress()) {
    if (flown_since_arm_ && s_.disarm_land_s > 0.0 && clock_.t_s - landed_since_s_ >= s_.disarm_land_s) {
      do_disarm("Disarmed by auto disarm on land");
    } else if (!flown_since_arm_ && s_.disarm_preflight_s > 0.0 && clock_.t_s - armed_at_s_ >= s_.disarm_preflight_s) {
      do_disarm("Disarmed by auto disarm: no takeoff");
    }
  }
}

void Commander::failsafes() {
  if (armed_ && needs_position(mode_) && mode_ != FlightMode::kPosition && !est_.position_valid() && !landed_) {
    events_.status_text(kSeverityCritical, "Failsafe: no position estimate, landing");
    start_land();
  }
  if (mode_ == FlightMode::kOffboard && !nav_.offboard_fresh()) {
    events_.status_text(kSeverityWarning, "Offboard setpoints lost: holding position");
    enter_mode(FlightMode::kHold);
    nav_.begin_hold(false);
  }
  const bool manual_mode =
      mode_ == FlightMode::kManual || mode_ == FlightMode::kAltitude || mode_ == FlightMode::kPosition;
  if (manual_mode && !nav_.manual_fresh()) {
    if (est_.position_valid()) {
      events_.status_text(kSeverityWarning, "Manual control lost: holding position");
      enter_mode(FlightMode::kHold);
      nav_.begin_hold(false);
    } else {
      events_.status_text(kSeverityCritical, "Manual control lost: landing");
      start_land();
    }
  }
}

const char* Commander::arming_refusal() const {
  if (!clock_.fresh(clock_.last_imu_us, 0.1)) return "Arming denied: no accelerometer/gyro data";
  if (!clock_.fresh(last_mag_us_, 0.5)) return "Arming denied: no magnetometer data";
  if (!clock_.fresh(last_baro_us_, 0.5)) return "Arming denied: no barometer data";
  if (!est_.aligned() || !est_.attitude_valid()) return "Arming denied: attitude estimate not valid";
  const bool gps_needed = !s_.arm_without_gps || needs_position(mode_);
  if (gps_needed) {
    if (!clock_.fresh(last_gps_us_, 1.0)) return "Arming denied: no GPS data";
    if (last_gps_.fix_type < 3) return "Arming denied: GPS fix too low";
    const EstimatorParams& ep = est_.params();
    if (last_gps_.satellites < ep.require_satellites) return "Arming denied: not enough GPS satellites";
    if (last_gps_.eph_m > ep.require_eph_m) return "Arming denied: GPS horizontal error too high";
    if (last_gps_.epv_m > ep.require_epv_m) return "Arming denied: GPS vertical error too high";
    if (!est_.converged()) return "Arming denied: estimate not converged";
  }
  return nullptr;
}

void Commander::set_home() {
  if (!est_.origin_valid()) return;
  home_.ned_m = est_.p_ned_m();
  const geo::GeodeticPosition g = est_.geodetic_from_ned(home_.ned_m);
  home_.lat_deg = g.lat_deg;
  home_.lon_deg = g.lon_deg;
  home_.alt_msl_m = g.alt_m;
  home_.set = true;
}

void Commander::do_arm(const char* how) {
  armed_ = true;
  armed_at_s_ = clock_.t_s;
  flown_since_arm_ = false;
  landed_ = true;
  land_detector_.set_landed(true, est_.p_ned_m().z());
  cascade_.reset_loops();
  nav_.reset_yaw(est_.yaw_rad());
  if (est_.position_valid()) set_home();
  nav_.begin_hold(true);
  events_.push(Event::kArmed, kSeverityInfo, std::string("Armed by ") + how);
}

void Commander::do_disarm(const std::string& why) {
  armed_ = false;
  cascade_.reset_loops();
  cascade_.motors_off();
  events_.push(Event::kDisarmed, kSeverityInfo, why);
}

void Commander::sensor_status(std::uint32_t* present_bits, std::uint32_t* health_bits, bool* sensors_ok) const {
  using namespace sensor_bit;
  std::uint32_t present = kGyro | kAccel | kAngularRate | kAttitude | kYawPosition | kZAltitude | kXyPosition |
                          kMotorOutputs | kAhrs | kPrearmCheck;
  std::uint32_t health = kAngularRate | kAttitude | kYawPosition | kZAltitude | kXyPosition | kMotorOutputs;
  if (last_mag_us_) present |= kMag;
  if (last_baro_us_) present |= kAbsPressure;
  if (last_gps_us_) present |= kGps;
  if (range_present_) present |= kLaserPosition;
  if (clock_.fresh(clock_.last_imu_us, 0.1)) health |= kGyro | kAccel;
  if (clock_.fresh(last_mag_us_, 0.5)) health |= kMag;
  if (clock_.fresh(last_baro_us_, 0.5)) health |= kAbsPressure;
  if (clock_.fresh(last_gps_us_, 1.0) && last_gps_.fix_type >= 3) health |= kGps;
  if (clock_.fresh(last_range_us_, 0.5)) health |= kLaserPosition;
  if (est_.attitude_valid()) health |= kAhrs;
  const bool arm_ok = armed_ || arming_refusal() == nullptr;
  if (arm_ok) health |= kPrearmCheck;
  *present_bits = present;
  *health_bits = health;
  *sensors_ok = (health & (kGyro | kAccel | kMag | kAbsPressure)) == (kGyro | kAccel | kMag | kAbsPressure) &&
                est_.attitude_valid();
}

CommandOutcome Commander::arm(bool force) {
  if (armed_) return {};
  if (!force) {
    if (const char* why = arming_refusal()) return {CommandResult::kTemporarilyRejected, why};
  }
  do_arm(force ? "external command (forced)" : "external command");
  return {};
}

CommandOutcome Commander::disarm(bool force) {
  if (!armed_) return {};
  if (!landed_ && !force) return {CommandResult::kDenied, "Disarming denied: not landed"};
  do_disarm(force ? "Disarmed by external command (forced)" : "Disarmed by external command");
  return {};
}

CommandOutcome Commander::takeoff(double altitude_rel_m) {
  if (!armed_) return {CommandResult::kTemporarilyRejected, "Takeoff denied: not armed"};
  if (!est_.position_valid()) return {CommandResult::kTemporarilyRejected, "Takeoff denied: no position estimate"};
  const double alt = std::isfinite(altitude_rel_m) ? altitude_rel_m : s_.takeoff_alt;
  if (alt <= 0.0) return {CommandResult::kDenied, "Takeoff denied: altitude must be above home"};
  nav_.begin_takeoff(home_.ned_m.z() - alt);
  enter_mode(FlightMode::kTakeoff);
  events_.status_text(kSeverityInfo, "Takeoff to " + std::to_string(static_cast<int>(std::lround(alt))) + " m");
  return {};
}

CommandOutcome Commander::land() {
  if (mode_ != FlightMode::kLand) start_land();
  return {};
}

CommandOutcome Commander::return_to_launch() {
  if (!home_.set) return {CommandResult::kTemporarilyRejected, "Return denied: no home position"};
  if (!est_.position_valid()) return {CommandResult::kTemporarilyRejected, "Return denied: no position estimate"};
  enter_mode(FlightMode::kReturn);
  nav_.begin_rtl();
  return {};
}

CommandOutcome Commander::hold() {
  if (!est_.position_valid()) return {CommandResult::kTemporarilyRejected, "Hold denied: no position estimate"};
  enter_mode(FlightMode::kHold);
  nav_.begin_hold(false);
  return {};
}

CommandOutcome Commander::start_mission(int first_item) {
  if (!est_.position_valid()) return {CommandResult::kTemporarilyRejected, "Mission denied: no position estimate"};
  MissionFrame frame;
  frame.geodesy = est_.geodesy();
  frame.home_alt_msl_m = home_.alt_msl_m;
  frame.home_ned_m = home_.ned_m;
  frame.current_ned_m = est_.p_ned_m();
  std::string error;
  if (!nav_.mission().start(first_item, frame, &error)) return {CommandResult::kDenied, error};
  enter_mode(FlightMode::kMission);
  events_.push(Event::kMissionCurrent, kSeverityInfo, "Mission started", first_item);
  return {};
}

CommandOutcome Commander::set_mode(FlightMode mode) {
  if (mode == mode_ && mode != FlightMode::kMission) return {};
  switch (mode) {
    case FlightMode::kHold:
      return hold();
    case FlightMode::kTakeoff:
      return takeoff(std::numeric_limits<double>::quiet_NaN());
    case FlightMode::kMission:
      return start_mission(nav_.mission().finished() ? 0 : nav_.mission().current());
    case FlightMode::kReturn:
      return return_to_launch();
    case FlightMode::kLand:
      return land();
    case FlightMode::kPrecisionLand:
      if (!est_.position_valid()) {
        return {CommandResult::kTemporarilyRejected, "Precision land denied: no position estimate"};
      }
      enter_mode(FlightMode::kPrecisionLand);
      nav_.begin_precision_land();
      return {};
    case FlightMode::kOffboard:
      if (!nav_.offboard_fresh()) {
        return {CommandResult::kTemporarilyRejected, "Offboard denied: no setpoints"};
      }
      if (!est_.position_valid()) return {CommandResult::kTemporarilyRejected, "Offboard denied: no position estimate"};
      enter_mode(FlightMode::kOffboard);
      nav_.begin_offboard();
      return {};
    case FlightMode::kPosition:
      if (!est_.position_valid())
        return {CommandResult::kTemporarilyRejected, "Position mode denied: no position estimate"};
      [[fallthrough]];
    case FlightMode::kAltitude:
    case FlightMode::kManual:
      if (!nav_.manual_fresh()) {
        return {CommandResult::kTemporarilyRejected, "Mode denied: no manual control input"};
      }
      enter_mode(mode);
      nav_.begin_manual();
      return {};
  }
  return {CommandResult::kUnsupported, "Mode not supported"};
}

CommandOutcome Commander::reposition(double lat_deg, double lon_deg, double alt_msl_m) {
  if (!est_.position_valid() || !est_.origin_valid()) {
    return {CommandResult::kTemporarilyRejected, "Reposition denied: no position estimate"};
  }
  if (!armed_ || landed_) return {CommandResult::kTemporarilyRejected, "Reposition denied: not flying"};
  const Vec3 p = est_.p_ned_m();
  const geo::GeodeticPosition here = est_.geodetic_from_ned(p);
  const geo::GeodeticPosition target{std::isfinite(lat_deg) ? lat_deg : here.lat_deg,
                                     std::isfinite(lon_deg) ? lon_deg : here.lon_deg,
                                     std::isfinite(alt_msl_m) ? alt_msl_m : here.alt_m};
  enter_mode(FlightMode::kHold);
  nav_.hold_at(est_.geodesy()->ned_from_geodetic(target));
  return {};
}

void Commander::set_mission(std::vector<MissionItem> items) {
  const bool flying_it = mode_ == FlightMode::kMission;
  nav_.mission().set_items(std::move(items));
  if (flying_it) {
    events_.status_text(kSeverityNotice, "Mission replaced: holding position");
    enter_mode(FlightMode::kHold);
    nav_.begin_hold(false);
  }
}

CommandOutcome Commander::set_current_mission_item(int seq) {
  if (!nav_.mission().set_current(seq))
    return {CommandResult::kDenied, "Mission item " + std::to_string(seq) + " out of range"};
  events_.push(Event::kMissionCurrent, kSeverityInfo, "Mission item " + std::to_string(seq), seq);
  return {};
}

}  // namespace hilsim::autopilot
