#include "autopilot/flight_controller.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "autopilot/commander.h"
#include "autopilot/control_cascade.h"
#include "autopilot/estimator.h"
#include "autopilot/flight_context.h"
#include "autopilot/navigator.h"
#include "autopilot/parameter_table.h"
#include "common/config.h"

namespace hilsim::autopilot {

// The parts, in the order a cycle runs them: estimator -> commander (landed
// state, failsafes) -> navigator (the mode's demand) -> control cascade.
struct FlightController::Impl {
  explicit Impl(const FlightControllerConfig& cfg)
      : config(cfg),
        airframe(cfg.airframe),
        estimator({}, cfg.magnetic_decimal_year),
        events(clock),
        cascade(airframe, s),
        navigator(s, clock, events, estimator, home),
        commander(s, clock, events, estimator, navigator, cascade, home) {
    declare_parameters(params, airframe);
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
    cascade.set_hover_thrust(s.hover_thrust);
    status.mode = FlightMode::kHold;
    status.landed = LandedState::kOnGround;
  }

  void apply_parameters();
  void on_parameter_changed(const Parameter& p) {
    if (p.name == "MPC_THR_HOVER") cascade.set_hover_thrust(p.value);
    apply_parameters();
  }
  // what commands change, visible at once
  CommandOutcome after_command(CommandOutcome r) {
    status.armed = commander.armed();
    status.mode = commander.mode();
    return r;
  }
  void fill_status();

  FlightControllerConfig config;
  Airframe airframe;
  ParameterSet params;
  FlightSettings s;
  FlightClock clock;
  Estimator estimator;
  EventQueue events;
  Home home;
  ControlCascade cascade;
  Navigator navigator;
  Commander commander;
  Status status;
  int status_divider = 0;
};

// ---- parameters ----

void FlightController::Impl::apply_parameters() {
  auto g = [&](const char* name) { return static_cast<double>(params.get(name)); };
  RateControlParams rc;
  rc.p = Vec3(g("MC_ROLLRATE_P"), g("MC_PITCHRATE_P"), g("MC_YAWRATE_P"));
  rc.i = Vec3(g("MC_ROLLRATE_I"), g("MC_PITCHRATE_I"), g("MC_YAWRATE_I"));
  rc.d = Vec3(g("MC_ROLLRATE_D"), g("MC_PITCHRATE_D"), g("MC_YAWRATE_D"));
  rc.ff = Vec3(g("MC_ROLLRATE_FF"), g("MC_PITCHRATE_FF"), g("MC_YAWRATE_FF"));
  rc.integrator_limit = Vec3(g("MC_RR_INT_LIM"), g("MC_PR_INT_LIM"), g("MC_YR_INT_LIM"));
  rc.d_cutoff_hz = g("IMU_DGYRO_CUTOFF");
  cascade.rate_control().set_params(rc);

  AttitudeControlParams ac;
  ac.p = Vec3(g("MC_ROLL_P"), g("MC_PITCH_P"), g("MC_YAW_P"));
  ac.yaw_weight = g("MC_YAW_WEIGHT");
  ac.rate_max_rad_s = Vec3(g("MC_ROLLRATE_MAX"), g("MC_PITCHRATE_MAX"), g("MC_YAWRATE_MAX")) * kDegToRad;
  cascade.attitude_control().set_params(ac);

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
  cascade.position_control().set_params(pc);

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
  navigator.mission().set_params(mp);

  LandingDetectorParams ld;
  ld.z_vel_max_m_s = g("LNDMC_Z_VEL_MAX");
  ld.xy_vel_max_m_s = g("LNDMC_XY_VEL_MAX");
  ld.trigger_time_s = g("LNDMC_TRIG_TIME");
  ld.low_thrust_threshold = g("LNDMC_LOW_T_THR");
  commander.landing_detector().set_params(ld);

  PrecisionLandingParams pl;
  pl.target_timeout_s = g("PLD_BTOUT");
  pl.acceptance_radius_m = g("PLD_HACC_RAD");
  pl.final_approach_alt_m = g("PLD_FAPPR_ALT");
  pl.search_timeout_s = g("PLD_SRCH_TOUT");
  navigator.precision_landing().set_params(pl);
  LandingTargetFilterParams tf;
  tf.measurement_uncertainty = g("LTEST_MEAS_UNC");
  navigator.target_filter().set_params(tf);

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

  cascade.apply_settings();
}

void FlightController::Impl::fill_status() {
  const bool landed = commander.landed();
  const FlightMode mode = commander.mode();
  const CascadeSetpoints& sp = cascade.setpoints();
  status.armed = commander.armed();
  status.mode = mode;
  if (!landed) {
    status.landed = sp.descent_requested && (mode == FlightMode::kLand || mode == FlightMode::kPrecisionLand ||
                                             mode == FlightMode::kReturn || mode == FlightMode::kMission)
                        ? LandedState::kLanding
                        : LandedState::kInAir;
    if (cascade.takeoff_in_progress() || mode == FlightMode::kTakeoff) status.landed = LandedState::kTakeoff;
  } else {
    status.landed = cascade.takeoff_in_progress() ? LandedState::kTakeoff : LandedState::kOnGround;
  }
  commander.sensor_status(&status.sensors_present_bits, &status.sensors_health_bits, &status.sensors_ok);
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
  status.home_set = home.set;
  status.home_lat_deg = home.lat_deg;
  status.home_lon_deg = home.lon_deg;
  status.home_alt_msl_m = home.alt_msl_m;
  status.home_ned_m = home.ned_m;
  status.mission_current = navigator.mission().current();
  status.mission_count = navigator.mission().count();
  status.mission_finished = navigator.mission().finished();
  status.t_us = clock.last_update_us;
  status.position_setpoint_ned_m = sp.p_ned_m;
  status.velocity_setpoint_ned_m_s = sp.v_ned_m_s;
  status.yaw_setpoint_rad = navigator.yaw_setpoint_rad();
  status.attitude_setpoint = sp.q_ned_body;
  status.rate_setpoint_body_rad_s = sp.rate_body_rad_s;
  status.thrust_setpoint = sp.thrust;
  status.hover_thrust = cascade.hover_thrust();
  status.landing_target_valid = navigator.target_filter().valid(clock.t_s, 1.0);
  status.landing_target_ned_m = navigator.target_filter().position_ned_m();
}

// ---------------------------------------------------------------------------

FlightController::FlightController(const FlightControllerConfig& config) : impl_(std::make_unique<Impl>(config)) {}
FlightController::~FlightController() = default;
FlightController::FlightController(FlightController&&) noexcept = default;
FlightController& FlightController::operator=(FlightController&&) noexcept = default;

void FlightController::on_imu(const ImuInput& imu) {
  impl_->clock.last_imu_us = imu.t_us;
  impl_->estimator.on_imu(imu);
}

void FlightController::on_mag(const MagInput& mag) {
  impl_->commander.on_mag(mag.t_us);
  impl_->estimator.on_mag(mag);
}

void FlightController::on_baro(const BaroInput& baro) {
  impl_->commander.on_baro(baro.t_us);
  impl_->estimator.on_baro(baro);
}

void FlightController::on_gps(const GpsInput& gps) {
  impl_->estimator.on_gps(gps);
  impl_->commander.on_gps(gps);
}

void FlightController::on_range(const RangeInput& range) {
  impl_->commander.on_range(range);
  impl_->estimator.on_range(range);
}

const std::array<double, 16>& FlightController::update(std::uint64_t t_us) {
  Impl& m = *impl_;
  double dt =
      m.clock.last_update_us == 0 || t_us <= m.clock.last_update_us ? 0.004 : seconds(t_us - m.clock.last_update_us);
  dt = std::clamp(dt, 0.0005, 0.02);
  m.clock.last_update_us = t_us;
  m.clock.t_s = seconds(t_us);

  m.commander.update_landed_state();
  m.estimator.set_on_ground(m.commander.landed());

  if (!m.commander.armed() || !m.estimator.aligned()) {
    m.cascade.disarmed(m.estimator);
    m.navigator.reset_yaw(m.estimator.yaw_rad());
    m.fill_status();
    return m.cascade.outputs();
  }

  m.commander.failsafes();
  const PositionControlParams& pc = m.cascade.position_control().params();
  m.navigator.set_thrust_range(pc.thrust_min, m.cascade.hover_thrust(), pc.thrust_max);
  std::optional<FlightMode> next;
  const FlightDemand demand = m.navigator.navigate(m.commander.mode(), m.commander.landed(), dt, &next);
  if (next) m.commander.mode_finished(*next);
  if (!m.cascade.update(demand, m.estimator, m.commander.landed(), m.commander.landing_detector().ground_contact(), dt))
    m.navigator.reset_yaw(m.estimator.yaw_rad());  // idle on the ground: the yaw setpoint follows the vehicle
  m.fill_status();
  return m.cascade.outputs();
}

int FlightController::motor_count() const { return impl_->cascade.motor_count(); }

CommandOutcome FlightController::arm(bool force) { return impl_->after_command(impl_->commander.arm(force)); }
CommandOutcome FlightController::disarm(bool force) { return impl_->after_command(impl_->commander.disarm(force)); }
CommandOutcome FlightController::takeoff(double altitude_rel_m) {
  return impl_->after_command(impl_->commander.takeoff(altitude_rel_m));
}
CommandOutcome FlightController::land() { return impl_->after_command(impl_->commander.land()); }
CommandOutcome FlightController::return_to_launch() {
  return impl_->after_command(impl_->commander.return_to_launch());
}
CommandOutcome FlightController::hold() { return impl_->after_command(impl_->commander.hold()); }
CommandOutcome FlightController::start_mission(int first_item) {
  return impl_->after_command(impl_->commander.start_mission(first_item));
}
CommandOutcome FlightController::set_mode(FlightMode mode) {
  return impl_->after_command(impl_->commander.set_mode(mode));
}
CommandOutcome FlightController::reposition(double lat_deg, double lon_deg, double alt_msl_m) {
  return impl_->after_command(impl_->commander.reposition(lat_deg, lon_deg, alt_msl_m));
}
void FlightController::set_mission(std::vector<MissionItem> items) {
  impl_->commander.set_mission(std::move(items));
  impl_->after_command({});
}
const std::vector<MissionItem>& FlightController::mission() const { return impl_->navigator.mission().items(); }
CommandOutcome FlightController::set_current_mission_item(int seq) {
  return impl_->after_command(impl_->commander.set_current_mission_item(seq));
}

void FlightController::on_position_target(const PositionTarget& target) { impl_->navigator.on_position_target(target); }
void FlightController::on_landing_target(const LandingTargetInput& target) {
  impl_->navigator.on_landing_target(target);
}
void FlightController::on_manual(const ManualInput& manual) { impl_->navigator.on_manual(manual); }

const Estimator& FlightController::estimator() const { return impl_->estimator; }
const Status& FlightController::status() const { return impl_->status; }
std::vector<Event> FlightController::take_events() { return impl_->events.take(); }
ParameterSet& FlightController::parameters() { return impl_->params; }
const ParameterSet& FlightController::parameters() const { return impl_->params; }

}  // namespace hilsim::autopilot
