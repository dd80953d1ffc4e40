#include "autopilot/flight_controller.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "autopilot/attitude_control.h"
#include "autopilot/estimator.h"
#include "autopilot/hover_thrust_estimator.h"
#include "autopilot/landing_detector.h"
#include "autopilot/mission_executor.h"
#include "autopilot/mixer.h"
#include "autopilot/position_control.h"
#include "autopilot/precision_landing.h"
#include "autopilot/rate_control.h"
#include "common/config.h"
#include "math/rotation.h"

namespace hilsim::autopilot {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// MAV_SYS_STATUS_SENSOR bits
namespace sensor_bit {
constexpr std::uint32_t kGyro = 1u << 0;
constexpr std::uint32_t kAccel = 1u << 1;
constexpr std::uint32_t kMag = 1u << 2;
constexpr std::uint32_t kAbsPressure = 1u << 3;
constexpr std::uint32_t kGps = 1u << 5;
constexpr std::uint32_t kLaserPosition = 1u << 8;
constexpr std::uint32_t kAngularRate = 1u << 10;
constexpr std::uint32_t kAttitude = 1u << 11;
constexpr std::uint32_t kYawPosition = 1u << 12;
constexpr std::uint32_t kZAltitude = 1u << 13;
constexpr std::uint32_t kXyPosition = 1u << 14;
constexpr std::uint32_t kMotorOutputs = 1u << 15;
constexpr std::uint32_t kAhrs = 1u << 21;
constexpr std::uint32_t kPrearmCheck = 1u << 28;
}  // namespace sensor_bit

// MAV_SEVERITY
constexpr int kCritical = 2;
constexpr int kWarning = 4;
constexpr int kNotice = 5;
constexpr int kInfo = 6;

// POSITION_TARGET_TYPEMASK bits
constexpr std::uint16_t kIgnoreX = 1, kIgnoreY = 2, kIgnoreZ = 4, kIgnoreVx = 8, kIgnoreVy = 16, kIgnoreVz = 32,
                        kIgnoreAx = 64, kIgnoreAy = 128, kIgnoreAz = 256, kIgnoreYaw = 1024, kIgnoreYawRate = 2048;

double seconds(std::uint64_t t_us) { return static_cast<double>(t_us) * 1e-6; }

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

}  // namespace

const char* to_string(FlightMode mode) {
  switch (mode) {
    case FlightMode::kManual:
      return "Manual";
    case FlightMode::kAltitude:
      return "Altitude";
    case FlightMode::kPosition:
      return "Position";
    case FlightMode::kHold:
      return "Hold";
    case FlightMode::kTakeoff:
      return "Takeoff";
    case FlightMode::kMission:
      return "Mission";
    case FlightMode::kReturn:
      return "Return";
    case FlightMode::kLand:
      return "Land";
    case FlightMode::kOffboard:
      return "Offboard";
    case FlightMode::kPrecisionLand:
      return "Precision land";
  }
  return "?";
}

// ---------------------------------------------------------------------------

struct FlightController::Impl {
  // settings read from the parameters (apply_parameters)
  struct Settings {
    double xy_vel_max = 12.0, xy_cruise = 5.0, z_vel_up = 3.0, z_vel_dn = 1.5;
    double tilt_land_rad = 12.0 * kDegToRad;
    double hover_thrust = 0.5;
    bool use_hover_estimator = true;
    HoverThrustEstimatorParams hte;
    double land_speed = 0.7, land_alt1 = 10.0, land_alt2 = 5.0, land_alt3 = 1.0, land_crawl = 0.3;
    double takeoff_speed = 1.5, takeoff_ramp_s = 1.0;
    double vel_manual = 10.0, man_tilt_rad = 35.0 * kDegToRad, man_yaw_rate = 150.0 * kDegToRad, hold_dz = 0.1;
    double yaw_rate_auto = 45.0 * kDegToRad;
    double takeoff_alt = 2.5;
    double rtl_return_alt = 60.0, rtl_descend_alt = 30.0, rtl_land_delay = 0.0;
    double acc_rad = 2.0;
    double disarm_land_s = 2.0, disarm_preflight_s = 10.0;
    double offboard_timeout_s = 0.5, manual_timeout_s = 0.5;
    bool arm_without_gps = false;
  };

  enum class RtlPhase { kClimb, kReturn, kDescend, kLoiter, kLand };

  struct Offboard {
    Vec3 p = Vec3::Constant(kNaN), v = Vec3::Constant(kNaN), a = Vec3::Constant(kNaN);
    double yaw = kNaN, yaw_rate = kNaN;
    std::uint64_t rx_us = 0;
    bool valid = false;
  };

  // what the navigation asks of the controllers in one cycle
  struct Demand {
    enum class Kind { kIdle, kPosition, kAttitude } kind = Kind::kIdle;
    PositionSetpoint sp;
    bool wants_air = false;
    // attitude modes (manual / altitude): stick attitude; thrust from the sticks or the altitude loop
    bool altitude_loop = false;
    Quat q = Quat::Identity();
    double thrust = 0.0;
    double yaw_rate_ff = 0.0;
  };

  explicit Impl(const FlightControllerConfig& cfg)
      : config(cfg), airframe(cfg.airframe), mixer(cfg.airframe), estimator({}, cfg.magnetic_decimal_year) {
    declare_parameters();
    // the airframe file's overrides, then the user's parameter file
    for (const auto& [name, value] : airframe.parameters) {
      std::string error;
      if (!params.set(name, value, &error)) {
        throw ConfigError("airframe '" + airframe.name + "' (" + airframe.source + "): " + error);
      }
    }
    params.on_change([this](const Parameter& p) { on_parameter_changed(p); });
    if (!config.parameter_file.empty()) params.load_file(config.parameter_file);
    apply_parameters();
    hover_thrust = s.hover_thrust;
    events.reserve(64);
    status.mode = FlightMode::kHold;
    status.landed = LandedState::kOnGround;
    land_detector.set_landed(true, 0.0);
  }

  void declare_parameters();
  void apply_parameters();
  void on_parameter_changed(const Parameter& p) {
    if (p.name == "MPC_THR_HOVER") hover_thrust = p.value;
    apply_parameters();
  }

  // time of the newest sensor data or control cycle
  std::uint64_t now_us() const { return std::max(last_update_us, last_imu_us); }
  bool fresh(std::uint64_t t_us, double max_age_s) const {
    return t_us != 0 && now_us() >= t_us && seconds(now_us() - t_us) <= max_age_s;
  }
  bool fresh_or_newer(std::uint64_t t_us, double max_age_s) const {
    return t_us != 0 && (t_us >= now_us() || seconds(now_us() - t_us) <= max_age_s);
  }

  void push_event(Event::Kind kind, int severity, std::string text, int seq = -1) {
    Event e;
    e.kind = kind;
    e.severity = severity;
    e.text = std::move(text);
    e.seq = seq;
    e.t_us = now_us();
    events.push_back(std::move(e));
  }
  void status_text(int severity, std::string text) { push_event(Event::kStatusText, severity, std::move(text)); }

  // mode entry helpers
  void enter_mode(FlightMode m) {
    mode = m;
    status.mode = m;
    nav_kind_prev = NavCommand::Kind::kNone;
    nav_seq_prev = -2;
  }
  void begin_hold(bool latch_here) {
    hold_latched = latch_here;
    hold_point = estimator.p_ned_m();
    hold_speed = s.xy_cruise;
  }
  void begin_land() {
    land_hold_z = estimator.p_ned_m().z();
    land_descending = false;
  }
  // land where the vehicle is
  void start_land() {
    enter_mode(FlightMode::kLand);
    hold_point = estimator.p_ned_m();
    begin_land();
  }
  void begin_rtl() {
    const Vec3 p = estimator.p_ned_m();
    rtl_phase = RtlPhase::kClimb;
    rtl_start = p;
    rtl_alt_z = std::min(p.z(), home_ned.z() - s.rtl_return_alt);
    rtl_phase_since_s = t_s;
  }

  // why arming is refused, or null (a static string: no allocation, so it can run every cycle)
  const char* arming_refusal() const;
  void do_arm(const char* how);
  void do_disarm(const std::string& why);
  void set_home();

  // per-cycle pieces
  void update_sensor_status();
  Demand navigate(double dt);
  void hold_demand(Demand& d, double dt);
  void land_demand(Demand& d, const Vec3& point, bool goto_first, bool descend, double dt, double descent_scale = 1.0);
  void rtl_demand(Demand& d, double dt);
  void mission_demand(Demand& d, double dt);
  void offboard_demand(Demand& d, double dt);
  void manual_demand(Demand& d, double dt);
  void precland_demand(Demand& d, double dt);
  double descent_speed() const;
  void yaw_towards(double target_yaw, double dt);
  void control(const Demand& d, double dt);
  void fill_status();

  FlightControllerConfig config;
  Airframe airframe;
  Mixer mixer;
  ParameterSet params;
  Settings s;
  Estimator estimator;
  RateControl rate_control;
  AttitudeControl attitude_control;
  PositionControl position_control;
  LandingDetector land_detector;
  MissionExecutor mission;
  LandingTargetFilter target_filter;
  PrecisionLanding precland;

  Status status;
  std::array<double, 16> outputs{};
  std::vector<Event> events;

  // sensors
  std::uint64_t last_imu_us = 0, last_mag_us = 0, last_baro_us = 0, last_gps_us = 0, last_range_us = 0;
  GpsInput last_gps;
  bool range_present = false;

  // time
  std::uint64_t last_update_us = 0;
  double t_s = 0.0;
  int status_divider = 0;

  // arming and landing
  bool armed = false;
  double armed_at_s = 0.0;
  bool flown_since_arm = false;
  bool landed = true;
  double landed_since_s = 0.0;
  bool takeoff_in_progress = false;
  double takeoff_ramp = 0.0;
  double touchdown_ramp = 1.0;
  double touchdown_thrust = 0.0;
  bool descent_requested = false;

  // home
  bool home_set = false;
  Vec3 home_ned = Vec3::Zero();
  double home_lat = 0.0, home_lon = 0.0, home_alt = 0.0;

  // modes
  FlightMode mode = FlightMode::kHold;
  Vec3 hold_point = Vec3::Zero();
  bool hold_latched = false;
  double hold_speed = 5.0;
  double takeoff_target_z = 0.0;
  Vec3 takeoff_xy = Vec3::Zero();
  double land_hold_z = 0.0;
  bool land_descending = false;
  RtlPhase rtl_phase = RtlPhase::kClimb;
  Vec3 rtl_start = Vec3::Zero();
  double rtl_alt_z = 0.0;
  double rtl_phase_since_s = 0.0;
  NavCommand::Kind nav_kind_prev = NavCommand::Kind::kNone;
  int nav_seq_prev = -2;
  Offboard offboard;
  Vec3 offboard_hold = Vec3::Zero();
  ManualInput manual;
  std::uint64_t manual_rx_us = 0;
  bool manual_valid = false;
  bool manual_xy_latched = false, manual_z_latched = false;

  // control state
  double yaw_sp = 0.0;
  double yaw_rate_ff = 0.0;
  double hover_thrust = 0.5;
  HoverThrustEstimator hover_estimator;
  Vec3 a_filtered = Vec3::Zero();
  Quat q_sp = Quat::Identity();
  Vec3 rate_sp = Vec3::Zero();
  double thrust_sp = 0.0;
  double thrust_sp_prev = 0.0;  // the thrust that made this cycle's acceleration
  Vec3 pos_sp = Vec3::Zero(), vel_sp = Vec3::Zero();
};

// ---- parameters ----

void FlightController::Impl::declare_parameters() {
  auto real = [&](const char* name, double def, double min, double max, const char* desc) {
    params.add(name, static_cast<float>(def), ParamType::kReal32, static_cast<float>(min), static_cast<float>(max),
               desc);
  };
  auto integer = [&](const char* name, int def, int min, int max, const char* desc) {
    params.add(name, static_cast<float>(def), ParamType::kInt32, static_cast<float>(min), static_cast<float>(max),
               desc);
  };
  // rate loop (angular-acceleration units: the inertia makes them torques)
  real("MC_ROLLRATE_P", 18.0, 0.0, 100.0, "roll rate P ((rad/s^2)/(rad/s))");
  real("MC_ROLLRATE_I", 8.0, 0.0, 100.0, "roll rate I ((rad/s^2)/rad)");
  real("MC_ROLLRATE_D", 0.25, 0.0, 5.0, "roll rate D on measurement (s)");
  real("MC_ROLLRATE_FF", 0.0, 0.0, 10.0, "roll rate feed-forward (1/s)");
  real("MC_RR_INT_LIM", 10.0, 0.0, 100.0, "roll rate integrator limit (rad/s^2)");
  real("MC_PITCHRATE_P", 18.0, 0.0, 100.0, "pitch rate P ((rad/s^2)/(rad/s))");
  real("MC_PITCHRATE_I", 8.0, 0.0, 100.0, "pitch rate I ((rad/s^2)/rad)");
  real("MC_PITCHRATE_D", 0.25, 0.0, 5.0, "pitch rate D on measurement (s)");
  real("MC_PITCHRATE_FF", 0.0, 0.0, 10.0, "pitch rate feed-forward (1/s)");
  real("MC_PR_INT_LIM", 10.0, 0.0, 100.0, "pitch rate integrator limit (rad/s^2)");
  real("MC_YAWRATE_P", 8.0, 0.0, 100.0, "yaw rate P ((rad/s^2)/(rad/s))");
  real("MC_YAWRATE_I", 3.0, 0.0, 100.0, "yaw rate I ((rad/s^2)/rad)");
  real("MC_YAWRATE_D", 0.0, 0.0, 5.0, "yaw rate D on measurement (s)");
  real("MC_YAWRATE_FF", 0.0, 0.0, 10.0, "yaw rate feed-forward (1/s)");
  real("MC_YR_INT_LIM", 5.0, 0.0, 100.0, "yaw rate integrator limit (rad/s^2)");
  real("IMU_DGYRO_CUTOFF", 30.0, 5.0, 200.0, "rate D-term low-pass cutoff (Hz)");
  // attitude loop
  real("MC_ROLL_P", 6.5, 0.0, 12.0, "roll angle P (1/s)");
  real("MC_PITCH_P", 6.5, 0.0, 12.0, "pitch angle P (1/s)");
  real("MC_YAW_P", 2.8, 0.0, 5.0, "yaw angle P (1/s)");
  real("MC_YAW_WEIGHT", 0.4, 0.0, 1.0, "yaw weight in the attitude error (-)");
  real("MC_ROLLRATE_MAX", 220.0, 0.0, 1800.0, "max roll rate (deg/s)");
  real("MC_PITCHRATE_MAX", 220.0, 0.0, 1800.0, "max pitch rate (deg/s)");
  real("MC_YAWRATE_MAX", 200.0, 0.0, 1800.0, "max yaw rate (deg/s)");
  // position and velocity loops
  real("MPC_XY_P", 1.2, 0.0, 2.0, "horizontal position P (1/s)");
  real("MPC_Z_P", 1.0, 0.0, 2.0, "vertical position P (1/s)");
  real("MPC_XY_VEL_P_ACC", 3.0, 1.2, 5.0, "horizontal velocity P ((m/s^2)/(m/s))");
  real("MPC_XY_VEL_I_ACC", 1.5, 0.0, 60.0, "horizontal velocity I ((m/s^2)/m)");
  real("MPC_XY_VEL_D_ACC", 0.3, 0.0, 2.0, "horizontal velocity D (s)");
  real("MPC_Z_VEL_P_ACC", 4.0, 2.0, 15.0, "vertical velocity P ((m/s^2)/(m/s))");
  real("MPC_Z_VEL_I_ACC", 2.0, 0.2, 3.0, "vertical velocity I ((m/s^2)/m)");
  real("MPC_Z_VEL_D_ACC", 0.0, 0.0, 2.0, "vertical velocity D (s)");
  real("MPC_XY_VEL_MAX", 12.0, 0.0, 20.0, "max horizontal speed (m/s)");
  real("MPC_XY_CRUISE", 5.0, 0.0, 20.0, "auto-mode horizontal speed (m/s)");
  real("MPC_Z_VEL_MAX_UP", 3.0, 0.5, 8.0, "max climb speed (m/s)");
  real("MPC_Z_VEL_MAX_DN", 1.5, 0.5, 4.0, "max descent speed (m/s)");
  real("MPC_ACC_HOR", 3.0, 2.0, 15.0, "horizontal acceleration limit (m/s^2)");
  real("MPC_ACC_UP_MAX", 4.0, 2.0, 15.0, "upward acceleration limit (m/s^2)");
  real("MPC_ACC_DOWN_MAX", 3.0, 2.0, 15.0, "downward acceleration limit (m/s^2)");
  real("MPC_TILTMAX_AIR", 45.0, 20.0, 89.0, "max tilt in flight (deg)");
  real("MPC_TILTMAX_LND", 12.0, 10.0, 89.0, "max tilt on takeoff and landing (deg)");
  integer("SYS_AUTOSTART", airframe.id, 0, 9999999, "airframe id (informational: the airframe is chosen at start)");
  real("MPC_THR_HOVER", airframe.hover_thrust, 0.1, 0.9, "hover thrust (normalised; default from the airframe)");
  integer("MPC_USE_HTE", 1, 0, 1, "use the hover thrust estimator");
  real("HTE_HT_NOISE", 0.0036, 0.0001, 1.0, "hover thrust process noise (1/sqrt(s))");
  real("HTE_HT_ERR_INIT", 0.1, 0.0, 1.0, "hover thrust initial error (1 sigma)");
  real("HTE_ACC_GATE", 3.0, 1.0, 10.0, "hover thrust estimator acceleration gate (sigma)");
  real("HTE_THR_RANGE", 0.2, 0.0, 0.4, "hover thrust kept within MPC_THR_HOVER +/- this");
  real("HTE_VXY_THR", 10.0, 1.0, 20.0, "no hover thrust update above this horizontal speed (m/s)");
  real("HTE_VZ_THR", 2.0, 1.0, 10.0, "no hover thrust update above this vertical speed (m/s)");
  real("MPC_THR_MIN", 0.12, 0.05, 1.0, "min collective thrust in flight (normalised)");
  real("MPC_THR_MAX", 1.0, 0.0, 1.0, "max collective thrust (normalised)");
  real("MPC_LAND_SPEED", 0.7, 0.6, 2.0, "landing descent speed (m/s)");
  real("MPC_LAND_ALT1", 10.0, 0.0, 122.0, "slow down below this height when landing (m)");
  real("MPC_LAND_ALT2", 5.0, 0.0, 122.0, "land speed below this height (m)");
  real("MPC_LAND_ALT3", 1.0, 0.0, 122.0, "crawl below this height with a rangefinder (m)");
  real("MPC_LAND_CRWL", 0.3, 0.1, 1.0, "crawl descent speed (m/s)");
  real("MPC_TKO_SPEED", 1.5, 1.0, 5.0, "takeoff climb speed (m/s)");
  real("MPC_TKO_RAMP_T", 1.0, 0.0, 5.0, "takeoff thrust ramp time (s)");
  real("MPC_VEL_MANUAL", 10.0, 3.0, 20.0, "manual (position mode) max horizontal speed (m/s)");
  real("MPC_MAN_TILT_MAX", 35.0, 0.0, 90.0, "manual max tilt (deg)");
  real("MPC_MAN_Y_MAX", 150.0, 0.0, 400.0, "manual max yaw rate (deg/s)");
  real("MPC_HOLD_DZ", 0.1, 0.0, 1.0, "stick deadzone (-)");
  real("MPC_YAWRAUTO_MAX", 45.0, 0.0, 360.0, "auto-mode max yaw rate (deg/s)");
  // navigation
  real("MIS_TAKEOFF_ALT", 2.5, 0.0, 1000.0, "default takeoff altitude above home (m)");
  real("NAV_ACC_RAD", 2.0, 0.05, 200.0, "waypoint acceptance radius (m)");
  real("NAV_MC_ALT_RAD", 0.8, 0.05, 200.0, "waypoint vertical acceptance (m)");
  real("RTL_RETURN_ALT", 60.0, 0.0, 1000.0, "return altitude above home (m)");
  real("RTL_DESCEND_ALT", 30.0, 2.0, 1000.0, "descend to this height above home before landing (m)");
  real("RTL_LAND_DELAY", 0.0, -1.0, 300.0, "hover before landing at home (s; -1 forever)");
  // landing detection, arming
  real("LNDMC_Z_VEL_MAX", 0.25, 0.1, 10.0, "landed: max vertical speed (m/s)");
  real("LNDMC_XY_VEL_MAX", 1.5, 0.0, 10.0, "landed: max horizontal speed (m/s)");
  real("LNDMC_TRIG_TIME", 1.0, 0.1, 10.0, "landed: time the conditions must hold (s)");
  real("LNDMC_LOW_T_THR", 0.3, 0.1, 0.9, "landed: low-thrust fraction between min and hover (-)");
  real("COM_DISARM_LAND", 2.0, -1.0, 20.0, "auto-disarm after landing (s; <= 0 off)");
  real("COM_DISARM_PRFLT", 10.0, -1.0, 20.0, "auto-disarm when not taking off (s; <= 0 off)");
  real("COM_OF_LOSS_T", 0.5, 0.0, 60.0, "offboard setpoint timeout (s)");
  real("COM_RC_LOSS_T", 0.5, 0.0, 35.0, "manual control timeout (s)");
  integer("COM_ARM_WO_GPS", 0, 0, 1, "allow arming without GPS (manual modes)");
  // precision landing
  real("PLD_BTOUT", 5.0, 0.0, 50.0, "landing target timeout (s)");
  real("PLD_HACC_RAD", 0.2, 0.0, 10.0, "horizontal acceptance over the target (m)");
  real("PLD_FAPPR_ALT", 0.1, 0.0, 10.0, "final approach height (m)");
  real("PLD_SRCH_TOUT", 10.0, 0.0, 100.0, "landing target search timeout (s)");
  real("LTEST_MEAS_UNC", 0.02, 0.0001, 1.0, "target measurement uncertainty (m per m distance)");
  // estimator
  real("EKF2_GYR_NOISE", 0.015, 0.0001, 0.1, "gyro noise (rad/s)");
  real("EKF2_ACC_NOISE", 0.35, 0.01, 1.0, "accelerometer noise (m/s^2)");
  real("EKF2_GYR_B_NOISE", 1e-3, 0.0, 0.01, "gyro bias random walk (rad/s per sqrt(s))");
  real("EKF2_ACC_B_NOISE", 3e-3, 0.0, 0.1, "accel bias random walk (m/s^2 per sqrt(s))");
  real("EKF2_GPS_P_NOISE", 0.5, 0.01, 10.0, "GPS position noise floor (m)");
  real("EKF2_GPS_V_NOISE", 0.1, 0.01, 5.0, "GPS velocity noise (m/s)");
  real("EKF2_BARO_NOISE", 0.5, 0.01, 15.0, "barometric height noise (m)");
  real("EKF2_HEAD_NOISE", 0.3, 0.01, 1.0, "magnetic heading noise (rad)");
  real("EKF2_RNG_NOISE", 0.1, 0.01, 1.0, "rangefinder noise (m)");
  real("EKF2_GPS_DELAY", 0.0, 0.0, 500.0, "GPS measurement delay (ms)");
  real("EKF2_GPS_P_GATE", 5.0, 1.0, 10.0, "GPS position innovation gate (sigma)");
  real("EKF2_GPS_V_GATE", 5.0, 1.0, 10.0, "GPS velocity innovation gate (sigma)");
  real("EKF2_BARO_GATE", 5.0, 1.0, 10.0, "baro innovation gate (sigma)");
  real("EKF2_HDG_GATE", 5.0, 1.0, 10.0, "heading innovation gate (sigma)");
  real("EKF2_RNG_GATE", 5.0, 1.0, 10.0, "rangefinder innovation gate (sigma)");
  real("EKF2_REQ_EPH", 3.0, 2.0, 100.0, "required GPS eph (m)");
  real("EKF2_REQ_EPV", 5.0, 2.0, 100.0, "required GPS epv (m)");
  integer("EKF2_REQ_NSATS", 6, 4, 12, "required GPS satellites");
  real("EKF2_REQ_GPS_H", 1.0, 0.1, 30.0, "GPS checks must pass this long (s)");
  integer("EKF2_HGT_REF", 0, 0, 1, "height reference: 0 baro, 1 GPS");
  integer("EKF2_RNG_CTRL", 1, 0, 1, "rangefinder height aiding: 0 off, 1 conditional");
  real("EKF2_RNG_A_HMAX", 5.0, 1.0, 10.0, "max height for rangefinder aiding (m)");
  real("EKF2_NOAID_TOUT", 5.0, 0.5, 10.0, "position invalid after this long without GPS (s)");
  real("EKF2_GPS_RST_T", 1.5, 0.2, 5.0, "reset velocity and position to the GPS after its fusion failed this long (s)");
}

void FlightController::Impl::apply_parameters() {
  auto g = [&](const char* name) { return static_cast<double>(params.get(name)); };
  RateControlParams rc;
  rc.p = Vec3(g("MC_ROLLRATE_P"), g("MC_PITCHRATE_P"), g("MC_YAWRATE_P"));
  rc.i = Vec3(g("MC_ROLLRATE_I"), g("MC_PITCHRATE_I"), g("MC_YAWRATE_I"));
  rc.d = Vec3(g("MC_ROLLRATE_D"), g("MC_PITCHRATE_D"), g("MC_YAWRATE_D"));
  rc.ff = Vec3(g("MC_ROLLRATE_FF"), g("MC_PITCHRATE_FF"), g("MC_YAWRATE_FF"));
  rc.integrator_limit = Vec3(g("MC_RR_INT_LIM"), g("MC_PR_INT_LIM"), g("MC_YR_INT_LIM"));
  rc.d_cutoff_hz = g("IMU_DGYRO_CUTOFF");
  rate_control.set_params(rc);

  AttitudeControlParams ac;
  ac.p = Vec3(g("MC_ROLL_P"), g("MC_PITCH_P"), g("MC_YAW_P"));
  ac.yaw_weight = g("MC_YAW_WEIGHT");
  ac.rate_max_rad_s = Vec3(g("MC_ROLLRATE_MAX"), g("MC_PITCHRATE_MAX"), g("MC_YAWRATE_MAX")) * kDegToRad;
  attitude_control.set_params(ac);

  PositionControlParams pc;
  pc.xy_p = g("MPC_XY_P");
  pc.z_p = g("MPC_Z_P");
  pc.xy_vel_p = g("MPC_XY_VEL_P_ACC");
  pc.xy_vel_i = g("MPC_XY_VEL_I_ACC");
  pc.xy_vel_d = g("MPC_XY_VEL_D_ACC");
  pc.z_vel_p = g("MPC_Z_VEL_P_ACC");
  pc.z_vel_i = g("MPC_Z_VEL_I_ACC");
  pc.z_vel_d = g("MPC_Z_VEL_D_ACC");
  pc.tilt_max_rad = g("MPC_TILTMAX_AIR") * kDegToRad;
  pc.thrust_min = g("MPC_THR_MIN");
  pc.thrust_max = g("MPC_THR_MAX");
  pc.acc_hor_m_s2 = g("MPC_ACC_HOR");
  pc.acc_up_m_s2 = g("MPC_ACC_UP_MAX");
  pc.acc_down_m_s2 = g("MPC_ACC_DOWN_MAX");
  position_control.set_params(pc);

  s.xy_vel_max = g("MPC_XY_VEL_MAX");
  s.xy_cruise = std::min(g("MPC_XY_CRUISE"), s.xy_vel_max);
  s.z_vel_up = g("MPC_Z_VEL_MAX_UP");
  s.z_vel_dn = g("MPC_Z_VEL_MAX_DN");
  s.tilt_land_rad = g("MPC_TILTMAX_LND") * kDegToRad;
  s.hover_thrust = g("MPC_THR_HOVER");
  s.use_hover_estimator = params.get("MPC_USE_HTE") != 0.0f;
  s.hte.hover_thrust = s.hover_thrust;
  s.hte.process_noise = g("HTE_HT_NOISE");
  s.hte.initial_error = g("HTE_HT_ERR_INIT");
  s.hte.gate_sigma = g("HTE_ACC_GATE");
  s.hte.range = g("HTE_THR_RANGE");
  s.hte.max_horizontal_speed_m_s = g("HTE_VXY_THR");
  s.hte.max_vertical_speed_m_s = g("HTE_VZ_THR");
  s.land_speed = g("MPC_LAND_SPEED");
  s.land_alt1 = g("MPC_LAND_ALT1");
  s.land_alt2 = g("MPC_LAND_ALT2");
  s.land_alt3 = g("MPC_LAND_ALT3");
  s.land_crawl = g("MPC_LAND_CRWL");
  s.takeoff_speed = g("MPC_TKO_SPEED");
  s.takeoff_ramp_s = g("MPC_TKO_RAMP_T");
  s.vel_manual = g("MPC_VEL_MANUAL");
  s.man_tilt_rad = g("MPC_MAN_TILT_MAX") * kDegToRad;
  s.man_yaw_rate = g("MPC_MAN_Y_MAX") * kDegToRad;
  s.hold_dz = g("MPC_HOLD_DZ");
  s.yaw_rate_auto = g("MPC_YAWRAUTO_MAX") * kDegToRad;
  s.takeoff_alt = g("MIS_TAKEOFF_ALT");
  s.acc_rad = g("NAV_ACC_RAD");
  s.rtl_return_alt = g("RTL_RETURN_ALT");
  s.rtl_descend_alt = g("RTL_DESCEND_ALT");
  s.rtl_land_delay = g("RTL_LAND_DELAY");
  s.disarm_land_s = g("COM_DISARM_LAND");
  s.disarm_preflight_s = g("COM_DISARM_PRFLT");
  s.offboard_timeout_s = g("COM_OF_LOSS_T");
  s.manual_timeout_s = g("COM_RC_LOSS_T");
  s.arm_without_gps = params.get("COM_ARM_WO_GPS") != 0.0f;

  MissionParams mp;
  mp.acceptance_radius_m = s.acc_rad;
  mp.alt_acceptance_m = g("NAV_MC_ALT_RAD");
  mp.takeoff_alt_m = s.takeoff_alt;
  mission.set_params(mp);

  LandingDetectorParams ld;
  ld.z_vel_max_m_s = g("LNDMC_Z_VEL_MAX");
  ld.xy_vel_max_m_s = g("LNDMC_XY_VEL_MAX");
  ld.trigger_time_s = g("LNDMC_TRIG_TIME");
  ld.low_thrust_threshold = g("LNDMC_LOW_T_THR");
  land_detector.set_params(ld);

  PrecisionLandingParams pl;
  pl.target_timeout_s = g("PLD_BTOUT");
  pl.acceptance_radius_m = g("PLD_HACC_RAD");
  pl.final_approach_alt_m = g("PLD_FAPPR_ALT");
  pl.search_timeout_s = g("PLD_SRCH_TOUT");
  precland.set_params(pl);
  LandingTargetFilterParams tf;
  tf.measurement_uncertainty = g("LTEST_MEAS_UNC");
  target_filter.set_params(tf);

  EstimatorParams ep;
  ep.gyro_noise_rad_s = g("EKF2_GYR_NOISE");
  ep.accel_noise_m_s2 = g("EKF2_ACC_NOISE");
  ep.gyro_bias_noise_rad_s2 = g("EKF2_GYR_B_NOISE");
  ep.accel_bias_noise_m_s3 = g("EKF2_ACC_B_NOISE");
  ep.gps_pos_noise_m = g("EKF2_GPS_P_NOISE");
  ep.gps_vel_noise_m_s = g("EKF2_GPS_V_NOISE");
  ep.baro_noise_m = g("EKF2_BARO_NOISE");
  ep.heading_noise_rad = g("EKF2_HEAD_NOISE");
  ep.range_noise_m = g("EKF2_RNG_NOISE");
  ep.gps_delay_s = g("EKF2_GPS_DELAY") * 1e-3;
  ep.gps_pos_gate = g("EKF2_GPS_P_GATE");
  ep.gps_vel_gate = g("EKF2_GPS_V_GATE");
  ep.baro_gate = g("EKF2_BARO_GATE");
  ep.heading_gate = g("EKF2_HDG_GATE");
  ep.range_gate = g("EKF2_RNG_GATE");
  ep.require_eph_m = g("EKF2_REQ_EPH");
  ep.require_epv_m = g("EKF2_REQ_EPV");
  ep.require_satellites = static_cast<int>(params.get("EKF2_REQ_NSATS"));
  ep.require_gps_hold_s = g("EKF2_REQ_GPS_H");
  ep.height_from_gps = params.get("EKF2_HGT_REF") == 1.0f;
  ep.range_aid = params.get("EKF2_RNG_CTRL") == 1.0f;
  ep.range_aid_max_height_m = g("EKF2_RNG_A_HMAX");
  ep.no_aid_timeout_s = g("EKF2_NOAID_TOUT");
  ep.gps_reset_timeout_s = g("EKF2_GPS_RST_T");
  estimator.set_params(ep);

  hover_estimator.set_params(s.hte);
  if (!s.use_hover_estimator) hover_thrust = s.hover_thrust;
}

// ---- arming ----

const char* FlightController::Impl::arming_refusal() const {
  if (!fresh(last_imu_us, 0.1)) return "Arming denied: no accelerometer/gyro data";
  if (!fresh(last_mag_us, 0.5)) return "Arming denied: no magnetometer data";
  if (!fresh(last_baro_us, 0.5)) return "Arming denied: no barometer data";
  if (!estimator.aligned() || !estimator.attitude_valid()) return "Arming denied: attitude estimate not valid";
  const bool gps_needed = !s.arm_without_gps || needs_position(mode);
  if (gps_needed) {
    if (!fresh(last_gps_us, 1.0)) return "Arming denied: no GPS data";
    if (last_gps.fix_type < 3) return "Arming denied: GPS fix too low";
    const EstimatorParams& ep = estimator.params();
    if (last_gps.satellites < ep.require_satellites) return "Arming denied: not enough GPS satellites";
    if (last_gps.eph_m > ep.require_eph_m) return "Arming denied: GPS horizontal error too high";
    if (last_gps.epv_m > ep.require_epv_m) return "Arming denied: GPS vertical error too high";
    if (!estimator.converged()) return "Arming denied: estimate not converged";
  }
  return nullptr;
}

void FlightController::Impl::set_home() {
  if (!estimator.origin_valid()) return;
  home_ned = estimator.p_ned_m();
  const geo::GeodeticPosition g = estimator.geodetic_from_ned(home_ned);
  home_lat = g.lat_deg;
  home_lon = g.lon_deg;
  home_alt = g.alt_m;
  home_set = true;
}

void FlightController::Impl::do_arm(const char* how) {
  armed = true;
  armed_at_s = t_s;
  flown_since_arm = false;
  landed = true;
  land_detector.set_landed(true, estimator.p_ned_m().z());
  takeoff_in_progress = false;
  rate_control.reset();
  position_control.reset(Vec3::Zero());
  yaw_sp = estimator.yaw_rad();
  if (estimator.position_valid()) set_home();
  begin_hold(true);
  status.armed = true;
  push_event(Event::kArmed, kInfo, std::string("Armed by ") + how);
}

void FlightController::Impl::do_disarm(const std::string& why) {
  armed = false;
  takeoff_in_progress = false;
  outputs.fill(0.0);
  status.armed = false;
  push_event(Event::kDisarmed, kInfo, why);
}

// ---- navigation ----

void FlightController::Impl::yaw_towards(double target, double dt) {
  const double step = s.yaw_rate_auto * dt;
  const double err = wrap_pi(target - yaw_sp);
  const double d = std::clamp(err, -step, step);
  yaw_sp = wrap_pi(yaw_sp + d);
  yaw_rate_ff = dt > 0.0 ? d / dt : 0.0;
}

double FlightController::Impl::descent_speed() const {
  const double h = estimator.distance_to_ground_m();
  if (estimator.range_fresh() && h < s.land_alt3) return s.land_crawl;
  if (h > s.land_alt1) return std::max(s.z_vel_dn, s.land_speed);
  if (h > s.land_alt2 && s.land_alt1 > s.land_alt2) {
    const double f = (h - s.land_alt2) / (s.land_alt1 - s.land_alt2);
    return s.land_speed + f * (std::max(s.z_vel_dn, s.land_speed) - s.land_speed);
  }
  return s.land_speed;
}

void FlightController::Impl::hold_demand(Demand& d, double dt) {
  const Vec3 p = estimator.p_ned_m();
  d.kind = Demand::Kind::kPosition;
  if (!hold_latched) {
    // brake, then hold where the vehicle stopped
    d.sp.v_ned_m_s = Vec3::Zero();
    if (estimator.v_ned_m_s().norm() < 0.3) {
      hold_latched = true;
      hold_point = p;
    }
  }
  if (hold_latched) d.sp.p_ned_m = hold_point;
  d.sp.speed_xy_max_m_s = hold_speed;
  (void)dt;
}

void FlightController::Impl::land_demand(Demand& d, const Vec3& point, bool goto_first, bool descend, double dt,
                                         double descent_scale) {
  const Vec3 p = estimator.p_ned_m();
  d.kind = Demand::Kind::kPosition;
  const double dist = std::hypot(point.x() - p.x(), point.y() - p.y());
  if (!land_descending && goto_first && dist > 1.0) {
    d.sp.p_ned_m = Vec3(point.x(), point.y(), land_hold_z);
    d.sp.speed_xy_max_m_s = s.xy_cruise;
    if (dist > 2.0) yaw_towards(std::atan2(point.y() - p.y(), point.x() - p.x()), dt);
    return;
  }
  d.sp.p_ned_m = Vec3(point.x(), point.y(), kNaN);
  d.sp.speed_xy_max_m_s = s.xy_cruise;
  if (descend) {
    land_descending = true;
    d.sp.v_ned_m_s = Vec3(kNaN, kNaN, descent_speed() * std::clamp(descent_scale, 0.0, 1.0));
    d.sp.speed_down_max_m_s = std::max(s.z_vel_dn, s.land_speed);
    d.sp.tilt_max_rad = estimator.distance_to_ground_m() < 1.0 ? s.tilt_land_rad : kNaN;
  } else {
    d.sp.p_ned_m.z() = land_hold_z;
  }
}

void FlightController::Impl::rtl_demand(Demand& d, double dt) {
  const Vec3 p = estimator.p_ned_m();
  const double reach_alt = 0.8;
  d.kind = Demand::Kind::kPosition;
  d.sp.speed_xy_max_m_s = s.xy_cruise;
  auto next = [&](RtlPhase phase) {
    rtl_phase = phase;
    rtl_phase_since_s = t_s;
  };
  switch (rtl_phase) {
    case RtlPhase::kClimb:
      if (std::abs(p.z() - rtl_alt_z) < reach_alt) {
        next(RtlPhase::kReturn);
        break;
      }
      d.sp.p_ned_m = Vec3(rtl_start.x(), rtl_start.y(), rtl_alt_z);
      return;
    case RtlPhase::kReturn:
      if (std::hypot(home_ned.x() - p.x(), home_ned.y() - p.y()) < std::min(s.acc_rad, 1.0) &&
          estimator.v_ned_m_s().norm() < 0.5) {
        next(RtlPhase::kDescend);
        break;
      }
      d.sp.p_ned_m = Vec3(home_ned.x(), home_ned.y(), rtl_alt_z);
      if (std::hypot(home_ned.x() - p.x(), home_ned.y() - p.y()) > 2.0) {
        yaw_towards(std::atan2(home_ned.y() - p.y(), home_ned.x() - p.x()), dt);
      }
      return;
    default:
      break;
  }
  const double descend_z = std::max(rtl_alt_z, home_ned.z() - s.rtl_descend_alt);
  if (rtl_phase == RtlPhase::kDescend) {
    if (std::abs(p.z() - descend_z) < reach_alt) {
      next(RtlPhase::kLoiter);
    } else {
      d.sp.p_ned_m = Vec3(home_ned.x(), home_ned.y(), descend_z);
      return;
    }
  }
  if (rtl_phase == RtlPhase::kLoiter) {
    if (s.rtl_land_delay >= 0.0 && t_s - rtl_phase_since_s >= s.rtl_land_delay) {
      next(RtlPhase::kLand);
      begin_land();
    } else {
      d.sp.p_ned_m = Vec3(home_ned.x(), home_ned.y(), descend_z);
      return;
    }
  }
  land_demand(d, home_ned, true, true, dt);
}

void FlightController::Impl::precland_demand(Demand& d, double dt) {
  const PrecisionLanding::Phase before = precland.phase();
  const PrecisionLanding::Output out =
      precland.update(estimator.p_ned_m(), estimator.v_ned_m_s(), estimator.distance_to_ground_m(), t_s, target_filter);
  if (precland.phase() != before) {
    if (precland.phase() == PrecisionLanding::Phase::kFallback) {
      status_text(kWarning, "Precision landing: no landing target, landing normally");
    } else {
      status_text(kInfo, std::string("Precision landing: ") + to_string(precland.phase()));
    }
  }
  land_demand(d, out.p_xy_ned_m, false, out.descend, dt, out.descent_scale);
}

void FlightController::Impl::mission_demand(Demand& d, double dt) {
  MissionContext ctx;
  ctx.t_s = t_s;
  ctx.p_ned_m = estimator.p_ned_m();
  ctx.landed = landed;
  ctx.frame.geodesy = estimator.geodesy();
  ctx.frame.home_alt_msl_m = home_alt;
  ctx.frame.home_ned_m = home_ned;
  ctx.frame.current_ned_m = ctx.p_ned_m;
  MissionStepEvents ev;
  const NavCommand nav = mission.update(ctx, &ev);
  if (ev.skipped >= 0) status_text(kWarning, "Mission item " + std::to_string(ev.skipped) + ": " + ev.skipped_why);
  if (ev.reached >= 0) push_event(Event::kMissionItemReached, kInfo, "Mission item reached", ev.reached);
  if (ev.current >= 0)
    push_event(Event::kMissionCurrent, kInfo, "Mission item " + std::to_string(ev.current), ev.current);
  if (ev.finished) status_text(kInfo, landed ? "Mission finished, landed" : "Mission finished, loitering");

  const bool entering = nav.kind != nav_kind_prev || nav.seq != nav_seq_prev;
  nav_kind_prev = nav.kind;
  nav_seq_prev = nav.seq;
  const Vec3 p = estimator.p_ned_m();
  switch (nav.kind) {
    case NavCommand::Kind::kNone:
      if (landed) {
        d.kind = Demand::Kind::kIdle;
      } else {
        if (entering) begin_hold(false);
        hold_demand(d, dt);
      }
      return;
    case NavCommand::Kind::kTakeoff:
      d.kind = Demand::Kind::kPosition;
      d.sp.p_ned_m = nav.p_ned_m;
      d.sp.speed_up_max_m_s = s.takeoff_speed;
      d.wants_air = true;
      return;
    case NavCommand::Kind::kGoto: {
      d.kind = Demand::Kind::kPosition;
      d.sp.p_ned_m = nav.p_ned_m;
      d.sp.speed_xy_max_m_s = std::isfinite(nav.speed_m_s) ? std::min(nav.speed_m_s, s.xy_vel_max) : s.xy_cruise;
      d.wants_air = true;
      const double dist = std::hypot(nav.p_ned_m.x() - p.x(), nav.p_ned_m.y() - p.y());
      if (std::isfinite(nav.yaw_rad)) {
        yaw_towards(nav.yaw_rad, dt);
      } else if (dist > 2.0) {
        yaw_towards(std::atan2(nav.p_ned_m.y() - p.y(), nav.p_ned_m.x() - p.x()), dt);
      }
      return;
    }
    case NavCommand::Kind::kLoiter:
      d.kind = Demand::Kind::kPosition;
      d.sp.p_ned_m = nav.p_ned_m;
      d.sp.speed_xy_max_m_s = s.xy_cruise;
      if (std::isfinite(nav.yaw_rad)) yaw_towards(nav.yaw_rad, dt);
      return;
    case NavCommand::Kind::kLand:
      if (entering) {
        begin_land();
        target_filter.reset();
        if (nav.precision_land > 0)
          precland.start(p, t_s, nav.precision_land == 2);
        else
          precland.stop();
      }
      if (precland.active()) {
        // fly to the item first, then look for the target
        if (!land_descending && std::hypot(nav.p_ned_m.x() - p.x(), nav.p_ned_m.y() - p.y()) > 1.0 &&
            precland.phase() == PrecisionLanding::Phase::kSearch && !target_filter.valid(t_s, 1.0)) {
          land_demand(d, nav.p_ned_m, true, false, dt);
          return;
        }
        precland_demand(d, dt);
        return;
      }
      land_demand(d, nav.p_ned_m, true, true, dt);
      return;
    case NavCommand::Kind::kReturn:
      if (entering) begin_rtl();
      rtl_demand(d, dt);
      return;
  }
}

void FlightController::Impl::offboard_demand(Demand& d, double dt) {
  const Vec3 p = estimator.p_ned_m();
  d.kind = Demand::Kind::kPosition;
  for (int i = 0; i < 3; ++i) {
    d.sp.p_ned_m(i) = offboard.p(i);
    d.sp.v_ned_m_s(i) = offboard.v(i);
    d.sp.a_ned_m_s2(i) = std::isfinite(offboard.a(i)) ? offboard.a(i) : 0.0;
    // an axis with neither position nor velocity holds where offboard began
    if (!std::isfinite(offboard.p(i)) && !std::isfinite(offboard.v(i))) d.sp.p_ned_m(i) = offboard_hold(i);
  }
  d.sp.speed_xy_max_m_s = s.xy_vel_max;
  if (std::isfinite(offboard.yaw)) {
    yaw_sp = wrap_pi(offboard.yaw);
    yaw_rate_ff = std::isfinite(offboard.yaw_rate) ? offboard.yaw_rate : 0.0;
  } else if (std::isfinite(offboard.yaw_rate)) {
    yaw_sp = wrap_pi(yaw_sp + offboard.yaw_rate * dt);
    yaw_rate_ff = offboard.yaw_rate;
  }
  const bool up_p = std::isfinite(d.sp.p_ned_m.z()) && d.sp.p_ned_m.z() < p.z() - 0.3;
  const bool up_v = std::isfinite(d.sp.v_ned_m_s.z()) && d.sp.v_ned_m_s.z() < -0.2;
  d.wants_air = up_p || up_v;
}

void FlightController::Impl::manual_demand(Demand& d, double dt) {
  auto dz = [&](double v) {
    const double a = std::abs(v);
    if (a <= s.hold_dz) return 0.0;
    return std::copysign((a - s.hold_dz) / (1.0 - s.hold_dz), v);
  };
  const double x = dz(std::clamp(manual.x, -1.0, 1.0));
  const double y = dz(std::clamp(manual.y, -1.0, 1.0));
  const double r = dz(std::clamp(manual.r, -1.0, 1.0));
  const double throttle = std::clamp(manual.z, 0.0, 1.0);
  const double climb = dz(2.0 * (throttle - 0.5));  // up positive
  const Vec3 p = estimator.p_ned_m();
  const Vec3 v = estimator.v_ned_m_s();

  yaw_sp = wrap_pi(yaw_sp + r * s.man_yaw_rate * dt);
  yaw_rate_ff = r * s.man_yaw_rate;

  if (mode == FlightMode::kManual) {
    // stabilised: stick tilt and throttle, hover thrust at mid stick
    d.kind = Demand::Kind::kAttitude;
    d.q = quat_from_euler({y * s.man_tilt_rad, -x * s.man_tilt_rad, yaw_sp});
    const double thr_min = position_control.params().thrust_min;
    const double thr_max = position_control.params().thrust_max;
    d.thrust = throttle < 0.5 ? thr_min + (hover_thrust - thr_min) * throttle / 0.5
                              : hover_thrust + (thr_max - hover_thrust) * (throttle - 0.5) / 0.5;
    d.wants_air = throttle > 0.15;
    return;
  }

  // vertical: climb rate from the stick, altitude held when centred
  d.kind = mode == FlightMode::kAltitude ? Demand::Kind::kAttitude : Demand::Kind::kPosition;
  if (climb != 0.0) {
    manual_z_latched = false;
    d.sp.v_ned_m_s.z() = -climb * (climb > 0.0 ? s.z_vel_up : s.z_vel_dn);
  } else {
    if (!manual_z_latched && std::abs(v.z()) < 0.3) {
      manual_z_latched = true;
      hold_point.z() = p.z();
    }
    if (manual_z_latched)
      d.sp.p_ned_m.z() = hold_point.z();
    else
      d.sp.v_ned_m_s.z() = 0.0;
  }
  d.wants_air = throttle > 0.65;

  if (mode == FlightMode::kAltitude) {
    d.altitude_loop = true;
    d.q = quat_from_euler({y * s.man_tilt_rad, -x * s.man_tilt_rad, yaw_sp});
    // no horizontal control: follow the present velocity so the loop asks no tilt
    d.sp.v_ned_m_s.x() = v.x();
    d.sp.v_ned_m_s.y() = v.y();
    return;
  }
  // position mode: stick = velocity in the heading frame, position held when centred
  if (x != 0.0 || y != 0.0) {
    manual_xy_latched = false;
    const double c = std::cos(yaw_sp), sn = std::sin(yaw_sp);
    d.sp.v_ned_m_s.x() = (c * x - sn * y) * s.vel_manual;
    d.sp.v_ned_m_s.y() = (sn * x + c * y) * s.vel_manual;
  } else {
    if (!manual_xy_latched && std::hypot(v.x(), v.y()) < 0.3) {
      manual_xy_latched = true;
      hold_point.x() = p.x();
      hold_point.y() = p.y();
    }
    if (manual_xy_latched) {
      d.sp.p_ned_m.x() = hold_point.x();
      d.sp.p_ned_m.y() = hold_point.y();
    } else {
      d.sp.v_ned_m_s.x() = 0.0;
      d.sp.v_ned_m_s.y() = 0.0;
    }
  }
  d.sp.speed_xy_max_m_s = s.vel_manual;
}

FlightController::Impl::Demand FlightController::Impl::navigate(double dt) {
  Demand d;
  d.sp.speed_xy_max_m_s = s.xy_cruise;
  d.sp.speed_up_max_m_s = s.z_vel_up;
  d.sp.speed_down_max_m_s = s.z_vel_dn;
  yaw_rate_ff = 0.0;

  // failsafes
  if (armed && needs_position(mode) && mode != FlightMode::kPosition && !estimator.position_valid() && !landed) {
    status_text(kCritical, "Failsafe: no position estimate, landing");
    start_land();
  }
  if (mode == FlightMode::kOffboard && (!offboard.valid || !fresh_or_newer(offboard.rx_us, s.offboard_timeout_s))) {
    status_text(kWarning, "Offboard setpoints lost: holding position");
    enter_mode(FlightMode::kHold);
    begin_hold(false);
  }
  const bool manual_mode =
      mode == FlightMode::kManual || mode == FlightMode::kAltitude || mode == FlightMode::kPosition;
  if (manual_mode && (!manual_valid || !fresh_or_newer(manual_rx_us, s.manual_timeout_s))) {
    if (estimator.position_valid()) {
      status_text(kWarning, "Manual control lost: holding position");
      enter_mode(FlightMode::kHold);
      begin_hold(false);
    } else {
      status_text(kCritical, "Manual control lost: landing");
      start_land();
    }
  }

  switch (mode) {
    case FlightMode::kHold:
      if (landed) return d;
      hold_demand(d, dt);
      break;
    case FlightMode::kTakeoff: {
      const Vec3 p = estimator.p_ned_m();
      d.kind = Demand::Kind::kPosition;
      d.sp.p_ned_m = Vec3(takeoff_xy.x(), takeoff_xy.y(), takeoff_target_z);
      d.sp.speed_up_max_m_s = s.takeoff_speed;
      d.wants_air = true;
      if (!landed && std::abs(p.z() - takeoff_target_z) < 0.3) {
        enter_mode(FlightMode::kHold);
        hold_latched = true;
        hold_point = Vec3(takeoff_xy.x(), takeoff_xy.y(), takeoff_target_z);
        hold_speed = s.xy_cruise;
        status_text(kInfo, "Takeoff complete");
      }
      break;
    }
    case FlightMode::kMission:
      mission_demand(d, dt);
      break;
    case FlightMode::kReturn:
      if (landed) return d;
      rtl_demand(d, dt);
      break;
    case FlightMode::kLand:
      if (landed) return d;
      if (estimator.position_valid()) {
        land_demand(d, Vec3(hold_point.x(), hold_point.y(), 0.0), false, true, dt);
      } else {
        // no position: level descent, velocity damped as well as the estimate allows
        d.kind = Demand::Kind::kPosition;
        d.sp.v_ned_m_s = Vec3(0.0, 0.0, descent_speed());
      }
      break;
    case FlightMode::kPrecisionLand:
      if (landed) return d;
      precland_demand(d, dt);
      break;
    case FlightMode::kOffboard:
      offboard_demand(d, dt);
      break;
    case FlightMode::kManual:
    case FlightMode::kAltitude:
    case FlightMode::kPosition:
      manual_demand(d, dt);
      break;
  }
  d.sp.yaw_rad = yaw_sp;
  d.sp.yaw_rate_rad_s = yaw_rate_ff;
  return d;
}

// ---- control ----

void FlightController::Impl::control(const Demand& demand, double dt) {
  const Vec3 p = estimator.p_ned_m();
  const Vec3 v = estimator.v_ned_m_s();
  const Quat q = estimator.q_ned_body();
  const Vec3 omega = estimator.omega_body_rad_s();

  // on the ground: idle, unless the mode wants to take off
  if (landed && !(demand.wants_air && demand.kind != Demand::Kind::kIdle)) {
    takeoff_in_progress = false;
    rate_control.reset();
    position_control.reset(Vec3::Zero());
    yaw_sp = estimator.yaw_rad();
    thrust_sp = 0.0;
    q_sp = q;
    rate_sp.setZero();
    vel_sp.setZero();
    pos_sp = p;
    descent_requested = false;
    for (int i = 0; i < mixer.rotor_count(); ++i) outputs[static_cast<std::size_t>(i)] = 0.0;
    return;
  }
  if (landed && !takeoff_in_progress) {
    takeoff_in_progress = true;
    takeoff_ramp = s.takeoff_ramp_s > 0.0 ? 0.0 : 1.0;
    position_control.reset(Vec3::Zero());
    rate_control.reset();
  }
  if (takeoff_in_progress) {
    takeoff_ramp = std::min(1.0, takeoff_ramp + (s.takeoff_ramp_s > 0.0 ? dt / s.takeoff_ramp_s : 1.0));
    if (!landed) takeoff_in_progress = false;
  }

  const bool integrate = !landed;
  PositionSetpoint sp = demand.sp;
  if (takeoff_in_progress) {
    sp.thrust_max = std::max(takeoff_ramp * position_control.params().thrust_max, 0.0);
    sp.tilt_max_rad = s.tilt_land_rad;
  }
  // touchdown: once the ground holds the vehicle, ramp the thrust down for the landing detector
  if (land_detector.ground_contact() && descent_requested) {
    if (touchdown_ramp >= 1.0) touchdown_thrust = std::max(thrust_sp, position_control.params().thrust_min);
    touchdown_ramp = std::max(0.0, touchdown_ramp - dt / 1.0);
    sp.thrust_max = std::min(std::isfinite(sp.thrust_max) ? sp.thrust_max : 1.0, touchdown_thrust * touchdown_ramp);
    sp.tilt_max_rad = s.tilt_land_rad;
  } else {
    touchdown_ramp = 1.0;
  }

  // filtered acceleration for the velocity D term and the hover estimate
  const double alpha = dt / (1.0 / (2.0 * kPi * 5.0) + dt);
  a_filtered += alpha * (estimator.a_ned_m_s2() - a_filtered);

  double thrust = 0.0;
  if (demand.kind == Demand::Kind::kPosition || demand.altitude_loop) {
    const PositionControlOutput out = position_control.update(sp, p, v, a_filtered, dt, integrate);
    thrust = out.thrust;
    q_sp = out.q_sp;
    vel_sp = out.v_sp_ned_m_s;
    pos_sp = sp.p_ned_m;
    descent_requested = out.v_sp_ned_m_s.z() > 0.15;
    if (demand.altitude_loop) {
      // stick tilt, thrust from the altitude loop projected onto it
      q_sp = demand.q;
      const double cos_tilt = std::max((demand.q * Vec3::UnitZ()).z(), 0.5);
      thrust = std::clamp(out.thrust * out.q_sp.toRotationMatrix()(2, 2) / cos_tilt,
                          position_control.params().thrust_min, position_control.params().thrust_max);
    }
  } else {
    q_sp = demand.q;
    thrust = demand.thrust;
    descent_requested = demand.thrust < 0.5 * hover_thrust;
    vel_sp = v;
    pos_sp = p;
  }
  thrust_sp = thrust;

  // hover thrust estimate (PX4's mc_hover_thrust_estimator): in the air, not
  // while taking off or touching down, from the thrust's vertical part and the
  // vertical acceleration it gave
  if (s.use_hover_estimator && !landed && !takeoff_in_progress && touchdown_ramp >= 1.0) {
    const double vertical = thrust_sp_prev * q.toRotationMatrix()(2, 2);
    hover_estimator.update(vertical, estimator.a_ned_m_s2().z(), v.z(), std::hypot(v.x(), v.y()), dt);
    hover_thrust = hover_estimator.hover_thrust();
  }
  thrust_sp_prev = thrust;
  position_control.set_hover_thrust(hover_thrust);

  // attitude and rate loops, mixer
  rate_sp = attitude_control.update(q, q_sp, demand.sp.yaw_rate_rad_s);
  const Vec3 alpha_sp = rate_control.update(rate_sp, omega, dt, integrate);
  const Vec3& j = airframe.rate_loop_inertia_kg_m2;
  const Vec3 j_omega = j.cwiseProduct(omega);
  const Vec3 torque = j.cwiseProduct(alpha_sp) + omega.cross(j_omega);
  const MixerResult mix = mixer.mix(torque, thrust * airframe.max_collective_thrust_n(), outputs);
  rate_control.set_saturation(mix.roll_pitch_scale < 1.0, mix.yaw_scale < 1.0);
}

void FlightController::Impl::update_sensor_status() {
  using namespace sensor_bit;
  std::uint32_t present = kGyro | kAccel | kAngularRate | kAttitude | kYawPosition | kZAltitude | kXyPosition |
                          kMotorOutputs | kAhrs | kPrearmCheck;
  std::uint32_t health = kAngularRate | kAttitude | kYawPosition | kZAltitude | kXyPosition | kMotorOutputs;
  if (last_mag_us) present |= kMag;
  if (last_baro_us) present |= kAbsPressure;
  if (last_gps_us) present |= kGps;
  if (range_present) present |= kLaserPosition;
  if (fresh(last_imu_us, 0.1)) health |= kGyro | kAccel;
  if (fresh(last_mag_us, 0.5)) health |= kMag;
  if (fresh(last_baro_us, 0.5)) health |= kAbsPressure;
  if (fresh(last_gps_us, 1.0) && last_gps.fix_type >= 3) health |= kGps;
  if (fresh(last_range_us, 0.5)) health |= kLaserPosition;
  if (estimator.attitude_valid()) health |= kAhrs;
  const bool arm_ok = armed || arming_refusal() == nullptr;
  if (arm_ok) health |= kPrearmCheck;
  status.sensors_present_bits = present;
  status.sensors_health_bits = health;
  status.sensors_ok = (health & (kGyro | kAccel | kMag | kAbsPressure)) == (kGyro | kAccel | kMag | kAbsPressure) &&
                      estimator.attitude_valid();
}

void FlightController::Impl::fill_status() {
  status.armed = armed;
  status.mode = mode;
  if (!landed) {
    status.landed = descent_requested && (mode == FlightMode::kLand || mode == FlightMode::kPrecisionLand ||
                                          mode == FlightMode::kReturn || mode == FlightMode::kMission)
                        ? LandedState::kLanding
                        : LandedState::kInAir;
    if (takeoff_in_progress || mode == FlightMode::kTakeoff) status.landed = LandedState::kTakeoff;
  } else {
    status.landed = takeoff_in_progress ? LandedState::kTakeoff : LandedState::kOnGround;
  }
  Estimate& e = status.estimate;
  e.p_ned_m = estimator.p_ned_m();
  e.v_ned_m_s = estimator.v_ned_m_s();
  e.q_ned_body = estimator.q_ned_body();
  e.omega_body_rad_s = estimator.omega_body_rad_s();
  e.attitude_valid = estimator.attitude_valid();
  e.position_valid = estimator.position_valid();
  e.origin_valid = estimator.origin_valid();
  e.eph_m = estimator.eph_m();
  e.epv_m = estimator.epv_m();
  e.distance_to_ground_m = estimator.distance_to_ground_m();
  // geodetic conversions at 25 Hz (about a microsecond each)
  if (e.origin_valid && (status_divider++ % 10 == 0)) {
    const geo::GeodeticPosition g = estimator.geodetic_from_ned(e.p_ned_m);
    e.lat_deg = g.lat_deg;
    e.lon_deg = g.lon_deg;
    e.alt_msl_m = g.alt_m;
    const geo::Geodesy* geo = estimator.geodesy();
    e.origin_lat_deg = geo->origin().lat_deg;
    e.origin_lon_deg = geo->origin().lon_deg;
    e.origin_alt_msl_m = geo->origin().alt_m;
  }
  status.home_set = home_set;
  status.home_lat_deg = home_lat;
  status.home_lon_deg = home_lon;
  status.home_alt_msl_m = home_alt;
  status.home_ned_m = home_ned;
  status.mission_current = mission.current();
  status.mission_count = mission.count();
  status.mission_finished = mission.finished();
  status.t_us = last_update_us;
  status.position_setpoint_ned_m = pos_sp;
  status.velocity_setpoint_ned_m_s = vel_sp;
  status.yaw_setpoint_rad = yaw_sp;
  status.attitude_setpoint = q_sp;
  status.rate_setpoint_body_rad_s = rate_sp;
  status.thrust_setpoint = thrust_sp;
  status.hover_thrust = hover_thrust;
  status.landing_target_valid = target_filter.valid(t_s, 1.0);
  status.landing_target_ned_m = target_filter.position_ned_m();
}

// ---------------------------------------------------------------------------

FlightController::FlightController(const FlightControllerConfig& config) : impl_(std::make_unique<Impl>(config)) {}
FlightController::~FlightController() = default;
FlightController::FlightController(FlightController&&) noexcept = default;
FlightController& FlightController::operator=(FlightController&&) noexcept = default;

void FlightController::on_imu(const ImuInput& imu) {
  impl_->last_imu_us = imu.t_us;
  impl_->estimator.on_imu(imu);
}

void FlightController::on_mag(const MagInput& mag) {
  impl_->last_mag_us = mag.t_us;
  impl_->estimator.on_mag(mag);
}

void FlightController::on_baro(const BaroInput& baro) {
  impl_->last_baro_us = baro.t_us;
  impl_->estimator.on_baro(baro);
}

void FlightController::on_gps(const GpsInput& gps) {
  impl_->last_gps_us = gps.t_us;
  impl_->last_gps = gps;
  impl_->estimator.on_gps(gps);
  // home at the first position, until arming sets it again
  if (!impl_->home_set && impl_->estimator.position_valid()) impl_->set_home();
}

void FlightController::on_range(const RangeInput& range) {
  impl_->range_present = true;
  if (range.valid) impl_->last_range_us = range.t_us;
  impl_->estimator.on_range(range);
}

const std::array<double, 16>& FlightController::update(std::uint64_t t_us) {
  Impl& m = *impl_;
  double dt = m.last_update_us == 0 || t_us <= m.last_update_us ? 0.004 : seconds(t_us - m.last_update_us);
  dt = std::clamp(dt, 0.0005, 0.02);
  m.last_update_us = t_us;
  m.t_s = seconds(t_us);

  m.update_sensor_status();

  // landed state
  LandingDetectorInput ld;
  ld.t_s = m.t_s;
  ld.armed = m.armed;
  ld.v_ned_m_s = m.estimator.v_ned_m_s();
  ld.z_ned_m = m.estimator.p_ned_m().z();
  ld.thrust_sp = m.thrust_sp;
  ld.hover_thrust = m.hover_thrust;
  ld.thrust_min = m.position_control.params().thrust_min;
  ld.descent_requested = m.descent_requested;
  ld.descent_sp_m_s = m.vel_sp.z();
  m.land_detector.update(ld);
  const bool was_landed = m.landed;
  m.landed = m.land_detector.landed();
  if (m.armed && was_landed && !m.landed) {
    m.flown_since_arm = true;
    m.status_text(kInfo, "Takeoff detected");
  }
  if (m.armed && !was_landed && m.landed) {
    m.landed_since_s = m.t_s;
    m.push_event(Event::kLanded, kInfo, "Landing detected");
  }
  m.estimator.set_on_ground(m.landed);

  // auto-disarm
  if (m.armed && m.landed && !m.takeoff_in_progress) {
    if (m.flown_since_arm && m.s.disarm_land_s > 0.0 && m.t_s - m.landed_since_s >= m.s.disarm_land_s) {
      m.do_disarm("Disarmed by auto disarm on land");
    } else if (!m.flown_since_arm && m.s.disarm_preflight_s > 0.0 && m.t_s - m.armed_at_s >= m.s.disarm_preflight_s) {
      m.do_disarm("Disarmed by auto disarm: no takeoff");
    }
  }

  if (!m.armed || !m.estimator.aligned()) {
    m.outputs.fill(0.0);
    m.thrust_sp = 0.0;
    m.descent_requested = false;
    m.rate_control.reset();
    m.position_control.reset(Vec3::Zero());
    m.yaw_sp = m.estimator.yaw_rad();
    m.q_sp = m.estimator.q_ned_body();
    m.fill_status();
    return m.outputs;
  }

  const Impl::Demand demand = m.navigate(dt);
  m.control(demand, dt);
  m.fill_status();
  return m.outputs;
}

int FlightController::motor_count() const { return impl_->mixer.rotor_count(); }

CommandOutcome FlightController::arm(bool force) {
  Impl& m = *impl_;
  if (m.armed) return {};
  if (!force) {
    if (const char* why = m.arming_refusal()) return {CommandResult::kTemporarilyRejected, why};
  }
  m.do_arm(force ? "external command (forced)" : "external command");
  return {};
}

CommandOutcome FlightController::disarm(bool force) {
  Impl& m = *impl_;
  if (!m.armed) return {};
  if (!m.landed && !force) return {CommandResult::kDenied, "Disarming denied: not landed"};
  m.do_disarm(force ? "Disarmed by external command (forced)" : "Disarmed by external command");
  return {};
}

CommandOutcome FlightController::takeoff(double altitude_rel_m) {
  Impl& m = *impl_;
  if (!m.armed) return {CommandResult::kTemporarilyRejected, "Takeoff denied: not armed"};
  if (!m.estimator.position_valid())
    return {CommandResult::kTemporarilyRejected, "Takeoff denied: no position estimate"};
  const double alt = std::isfinite(altitude_rel_m) ? altitude_rel_m : m.s.takeoff_alt;
  if (alt <= 0.0) return {CommandResult::kDenied, "Takeoff denied: altitude must be above home"};
  const Vec3 p = m.estimator.p_ned_m();
  m.takeoff_xy = p;
  m.takeoff_target_z = m.home_ned.z() - alt;
  m.enter_mode(FlightMode::kTakeoff);
  m.status_text(kInfo, "Takeoff to " + std::to_string(static_cast<int>(std::lround(alt))) + " m");
  return {};
}

CommandOutcome FlightController::land() {
  Impl& m = *impl_;
  if (m.mode != FlightMode::kLand) m.start_land();
  return {};
}

CommandOutcome FlightController::return_to_launch() {
  Impl& m = *impl_;
  if (!m.home_set) return {CommandResult::kTemporarilyRejected, "Return denied: no home position"};
  if (!m.estimator.position_valid())
    return {CommandResult::kTemporarilyRejected, "Return denied: no position estimate"};
  m.enter_mode(FlightMode::kReturn);
  m.begin_rtl();
  return {};
}

CommandOutcome FlightController::hold() {
  Impl& m = *impl_;
  if (!m.estimator.position_valid()) return {CommandResult::kTemporarilyRejected, "Hold denied: no position estimate"};
  m.enter_mode(FlightMode::kHold);
  m.begin_hold(false);
  return {};
}

CommandOutcome FlightController::start_mission(int first_item) {
  Impl& m = *impl_;
  if (!m.estimator.position_valid())
    return {CommandResult::kTemporarilyRejected, "Mission denied: no position estimate"};
  MissionFrame frame;
  frame.geodesy = m.estimator.geodesy();
  frame.home_alt_msl_m = m.home_alt;
  frame.home_ned_m = m.home_ned;
  frame.current_ned_m = m.estimator.p_ned_m();
  std::string error;
  if (!m.mission.start(first_item, frame, &error)) return {CommandResult::kDenied, error};
  m.enter_mode(FlightMode::kMission);
  m.push_event(Event::kMissionCurrent, kInfo, "Mission started", first_item);
  return {};
}

CommandOutcome FlightController::set_mode(FlightMode mode) {
  Impl& m = *impl_;
  if (mode == m.mode && mode != FlightMode::kMission) return {};
  switch (mode) {
    case FlightMode::kHold:
      return hold();
    case FlightMode::kTakeoff:
      return takeoff(std::numeric_limits<double>::quiet_NaN());
    case FlightMode::kMission:
      return start_mission(m.mission.finished() ? 0 : m.mission.current());
    case FlightMode::kReturn:
      return return_to_launch();
    case FlightMode::kLand:
      return land();
    case FlightMode::kPrecisionLand:
      if (!m.estimator.position_valid()) {
        return {CommandResult::kTemporarilyRejected, "Precision land denied: no position estimate"};
      }
      m.enter_mode(FlightMode::kPrecisionLand);
      m.begin_land();
      m.precland.start(m.estimator.p_ned_m(), m.t_s, false);
      return {};
    case FlightMode::kOffboard:
      if (!m.offboard.valid || !m.fresh_or_newer(m.offboard.rx_us, m.s.offboard_timeout_s)) {
        return {CommandResult::kTemporarilyRejected, "Offboard denied: no setpoints"};
      }
      if (!m.estimator.position_valid())
        return {CommandResult::kTemporarilyRejected, "Offboard denied: no position estimate"};
      m.enter_mode(FlightMode::kOffboard);
      m.offboard_hold = m.estimator.p_ned_m();
      return {};
    case FlightMode::kPosition:
      if (!m.estimator.position_valid())
        return {CommandResult::kTemporarilyRejected, "Position mode denied: no position estimate"};
      [[fallthrough]];
    case FlightMode::kAltitude:
    case FlightMode::kManual:
      if (!m.manual_valid || !m.fresh_or_newer(m.manual_rx_us, m.s.manual_timeout_s)) {
        return {CommandResult::kTemporarilyRejected, "Mode denied: no manual control input"};
      }
      m.enter_mode(mode);
      m.hold_point = m.estimator.p_ned_m();
      m.manual_xy_latched = m.manual_z_latched = false;
      return {};
  }
  return {CommandResult::kUnsupported, "Mode not supported"};
}

CommandOutcome FlightController::reposition(double lat_deg, double lon_deg, double alt_msl_m) {
  Impl& m = *impl_;
  if (!m.estimator.position_valid() || !m.estimator.origin_valid()) {
    return {CommandResult::kTemporarilyRejected, "Reposition denied: no position estimate"};
  }
  if (!m.armed || m.landed) return {CommandResult::kTemporarilyRejected, "Reposition denied: not flying"};
  const Vec3 p = m.estimator.p_ned_m();
  const geo::GeodeticPosition here = m.estimator.geodetic_from_ned(p);
  const geo::GeodeticPosition target{std::isfinite(lat_deg) ? lat_deg : here.lat_deg,
                                     std::isfinite(lon_deg) ? lon_deg : here.lon_deg,
                                     std::isfinite(alt_msl_m) ? alt_msl_m : here.alt_m};
  m.enter_mode(FlightMode::kHold);
  m.hold_point = m.estimator.geodesy()->ned_from_geodetic(target);
  m.hold_latched = true;
  m.hold_speed = m.s.xy_cruise;
  return {};
}

void FlightController::set_mission(std::vector<MissionItem> items) {
  Impl& m = *impl_;
  const bool flying_it = m.mode == FlightMode::kMission;
  m.mission.set_items(std::move(items));
  if (flying_it) {
    m.status_text(kNotice, "Mission replaced: holding position");
    m.enter_mode(FlightMode::kHold);
    m.begin_hold(false);
  }
}

const std::vector<MissionItem>& FlightController::mission() const { return impl_->mission.items(); }

CommandOutcome FlightController::set_current_mission_item(int seq) {
  Impl& m = *impl_;
  if (!m.mission.set_current(seq))
    return {CommandResult::kDenied, "Mission item " + std::to_string(seq) + " out of range"};
  m.push_event(Event::kMissionCurrent, kInfo, "Mission item " + std::to_string(seq), seq);
  return {};
}

void FlightController::on_position_target(const PositionTarget& target) {
  Impl& m = *impl_;
  const Vec3 p_now = m.estimator.p_ned_m();
  const double yaw = m.estimator.yaw_rad();
  Mat3 r = Mat3::Identity();
  Vec3 p_base = Vec3::Zero();
  switch (target.frame) {
    case mav_frame::kLocalNed:
      break;
    case mav_frame::kLocalOffsetNed:
      p_base = p_now;
      break;
    case mav_frame::kBodyNed:
    case mav_frame::kBodyOffsetNed:
      p_base = p_now;
      r = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
      break;
    default:
      return;  // unsupported frame: ignored
  }
  const std::uint16_t mask = target.type_mask;
  Impl::Offboard o;
  const Vec3 p = p_base + r * target.p_ned_m;
  const Vec3 v = r * target.v_ned_m_s;
  const Vec3 a = r * target.a_ned_m_s2;
  const std::uint16_t ignore_p[3] = {kIgnoreX, kIgnoreY, kIgnoreZ};
  const std::uint16_t ignore_v[3] = {kIgnoreVx, kIgnoreVy, kIgnoreVz};
  const std::uint16_t ignore_a[3] = {kIgnoreAx, kIgnoreAy, kIgnoreAz};
  for (int i = 0; i < 3; ++i) {
    if (!(mask & ignore_p[i])) o.p(i) = p(i);
    if (!(mask & ignore_v[i])) o.v(i) = v(i);
    if (!(mask & ignore_a[i])) o.a(i) = a(i);
  }
  if (!(mask & kIgnoreYaw)) o.yaw = target.yaw_rad;
  if (!(mask & kIgnoreYawRate)) o.yaw_rate = target.yaw_rate_rad_s;
  o.rx_us = m.now_us();
  o.valid = true;
  m.offboard = o;
}

void FlightController::on_landing_target(const LandingTargetInput& target) {
  Impl& m = *impl_;
  if (!m.estimator.aligned()) return;
  // the vehicle's state when the measurement was taken (within the last half second)
  const std::uint64_t now = m.now_us();
  const std::uint64_t t = target.t_us <= now && target.t_us + 500000 >= now ? target.t_us : now;
  Vec3 p_vehicle;
  Quat q_vehicle;
  m.estimator.past_state(t, &p_vehicle, &q_vehicle);
  Vec3 target_ned;
  double distance = 0.0;
  if (target.position_valid) {
    switch (target.frame) {
      case mav_frame::kLocalNed:
        target_ned = target.p_m;
        distance = (target_ned - p_vehicle).norm();
        break;
      case mav_frame::kLocalOffsetNed:
        target_ned = p_vehicle + target.p_m;
        distance = target.p_m.norm();
        break;
      case mav_frame::kBodyFrd:
      case mav_frame::kBodyNed:
      case mav_frame::kBodyOffsetNed:
        target_ned = p_vehicle + q_vehicle * target.p_m;
        distance = target.p_m.norm();
        break;
      default:
        return;
    }
  } else {
    if (!(target.distance_m > 0.0) || !std::isfinite(target.angle_x_rad) || !std::isfinite(target.angle_y_rad)) return;
    const Vec3 dir = Vec3(std::tan(target.angle_x_rad), std::tan(target.angle_y_rad), 1.0).normalized();
    target_ned = p_vehicle + q_vehicle * (dir * target.distance_m);
    distance = target.distance_m;
  }
  if (!target_ned.allFinite()) return;
  m.target_filter.update(target_ned, distance, seconds(now));
}

void FlightController::on_manual(const ManualInput& manual) {
  Impl& m = *impl_;
  m.manual = manual;
  m.manual_rx_us = m.now_us();
  m.manual_valid = true;
}

const Estimator& FlightController::estimator() const { return impl_->estimator; }
const Status& FlightController::status() const { return impl_->status; }

std::vector<Event> FlightController::take_events() {
  // nothing queued (the usual case): nothing allocated
  if (impl_->events.empty()) return {};
  std::vector<Event> out;
  out.swap(impl_->events);
  impl_->events.reserve(64);
  return out;
}

ParameterSet& FlightController::parameters() { return impl_->params; }
const ParameterSet& FlightController::parameters() const { return impl_->params; }

}  // namespace hilsim::autopilot
