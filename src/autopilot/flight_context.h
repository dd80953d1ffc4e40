#pragma once
// What the flight software's parts share within one FlightController: the
// settings read from the parameters, the sensor clock, the event queue, and
// the navigator's demand on the control cascade. Each part (Commander,
// Navigator, ControlCascade) takes these by reference from the
// FlightController that owns them; none owns another part.
//
// Thread safety: none; the FlightController's thread.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "autopilot/flight_types.h"
#include "autopilot/hover_thrust_estimator.h"
#include "autopilot/position_control.h"
#include "math/types.h"
#include "mavlink/enums.h"

namespace hilsim::autopilot {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// MAV_SEVERITY, as the events carry it
inline constexpr int kSeverityCritical = mavlink::MAV_SEVERITY_CRITICAL;
inline constexpr int kSeverityWarning = mavlink::MAV_SEVERITY_WARNING;
inline constexpr int kSeverityNotice = mavlink::MAV_SEVERITY_NOTICE;
inline constexpr int kSeverityInfo = mavlink::MAV_SEVERITY_INFO;

inline double seconds(std::uint64_t t_us) { return static_cast<double>(t_us) * 1e-6; }

// modes that fly on the position estimate
bool needs_position(FlightMode mode);

// settings the parts read, copied from the parameters on every change
// (FlightController::apply_parameters; the names are PX4's parameters)
struct FlightSettings {
  double xy_vel_max = 12.0, xy_cruise = 5.0, z_vel_up = 3.0, z_vel_dn = 1.5;  // MPC_XY_VEL_MAX, _CRUISE, Z_VEL_MAX_*
  double tilt_land_rad = 12.0 * kDegToRad;  // MPC_TILTMAX_LND
  double hover_thrust = 0.5;  // MPC_THR_HOVER
  bool use_hover_estimator = true;  // MPC_USE_HTE
  HoverThrustEstimatorParams hte;
  double land_speed = 0.7, land_alt1 = 10.0, land_alt2 = 5.0, land_alt3 = 1.0, land_crawl = 0.3;  // MPC_LAND_*
  double takeoff_speed = 1.5, takeoff_ramp_s = 1.0;  // MPC_TKO_SPEED, MPC_TKO_RAMP_T
  double vel_manual = 10.0, man_tilt_rad = 35.0 * kDegToRad, man_yaw_rate = 150.0 * kDegToRad, hold_dz = 0.1;
  double yaw_rate_auto = 45.0 * kDegToRad;  // MPC_YAWRAUTO_MAX
  double takeoff_alt = 2.5;  // MIS_TAKEOFF_ALT
  double rtl_return_alt = 60.0, rtl_descend_alt = 30.0, rtl_land_delay = 0.0;  // RTL_*
  double acc_rad = 2.0;  // NAV_ACC_RAD
  double disarm_land_s = 2.0, disarm_preflight_s = 10.0;  // COM_DISARM_LAND, COM_DISARM_PRFLT
  double offboard_timeout_s = 0.5, manual_timeout_s = 0.5;  // COM_OF_LOSS_T, COM_RC_LOSS_T
  bool arm_without_gps = false;  // COM_ARM_WO_GPS
};

// the sensor clock: the newest sensor sample or control cycle, in microseconds
struct FlightClock {
  std::uint64_t last_update_us = 0, last_imu_us = 0;
  double t_s = 0.0;  // of the control cycle being run
  std::uint64_t now_us() const { return std::max(last_update_us, last_imu_us); }
  bool fresh(std::uint64_t t_us, double max_age_s) const {
    return t_us != 0 && now_us() >= t_us && seconds(now_us() - t_us) <= max_age_s;
  }
  bool fresh_or_newer(std::uint64_t t_us, double max_age_s) const {
    return t_us != 0 && (t_us >= now_us() || seconds(now_us() - t_us) <= max_age_s);
  }
};

// events for the MAVLink services; queued only on state changes (the hot path allocates nothing)
class EventQueue {
 public:
  explicit EventQueue(const FlightClock& clock) : clock_(clock) { events_.reserve(64); }
  void push(Event::Kind kind, int severity, std::string text, int seq = -1) {
    Event e;
    e.kind = kind;
    e.severity = severity;
    e.text = std::move(text);
    e.seq = seq;
    e.t_us = clock_.now_us();
    events_.push_back(std::move(e));
  }
  void status_text(int severity, std::string text) { push(Event::kStatusText, severity, std::move(text)); }
  std::vector<Event> take() {
    if (events_.empty()) return {};  // the usual case: nothing allocated
    std::vector<Event> out;
    out.swap(events_);
    events_.reserve(64);
    return out;
  }

 private:
  const FlightClock& clock_;
  std::vector<Event> events_;
};

// home: where the vehicle armed (or its first position)
struct Home {
  bool set = false;
  Vec3 ned_m = Vec3::Zero();
  double lat_deg = 0.0, lon_deg = 0.0, alt_msl_m = 0.0;
};

// what the navigator asks of the control cascade in one cycle
struct FlightDemand {
  enum class Kind { kIdle, kPosition, kAttitude } kind = Kind::kIdle;
  PositionSetpoint sp;
  bool wants_air = false;
  // attitude modes (manual / altitude): stick attitude; thrust from the sticks or the altitude loop
  bool altitude_loop = false;
  Quat q = Quat::Identity();
  double thrust = 0.0;
};

}  // namespace hilsim::autopilot
