#pragma once
// ControlCascade: PX4's multicopter control as one step per IMU sample —
// position/velocity (PositionControl) -> attitude (AttitudeControl) -> rate
// (RateControl) -> torques through the airframe's rate-loop inertia ->
// Mixer — with what a flight stack does around it: idle on the ground, the
// takeoff thrust ramp (MPC_TKO_RAMP_T), the touchdown thrust ramp for the
// landing detector, and the hover thrust estimate (MPC_USE_HTE).
//
// In: the navigator's FlightDemand and the estimate (never ground truth).
// Out: motor commands in [0, 1] in PX4 order and the setpoints for the
// status (POSITION_TARGET_LOCAL_NED / ATTITUDE_TARGET feedback).
// Hot path: allocates nothing. Thread safety: none.

#include <array>

#include "autopilot/airframe.h"
#include "autopilot/attitude_control.h"
#include "autopilot/flight_context.h"
#include "autopilot/hover_thrust_estimator.h"
#include "autopilot/mixer.h"
#include "autopilot/position_control.h"
#include "autopilot/rate_control.h"

namespace hilsim::autopilot {

class Estimator;

struct CascadeSetpoints {
  Vec3 p_ned_m = Vec3::Zero(), v_ned_m_s = Vec3::Zero();
  Quat q_ned_body = Quat::Identity();
  Vec3 rate_body_rad_s = Vec3::Zero();
  double thrust = 0.0;  // normalised collective [0, 1]
  bool descent_requested = false;  // the vehicle is being asked down (landing detector input)
};

class ControlCascade {
 public:
  ControlCascade(const Airframe& airframe, const FlightSettings& settings);

  // one control cycle, armed; false when it idles on the ground (nothing asks for air)
  bool update(const FlightDemand& demand, const Estimator& estimator, bool landed, bool ground_contact, double dt);
  // disarmed or not aligned: motors off, loops reset
  void disarmed(const Estimator& estimator);
  // armed: the rate and position loops start afresh
  void reset_loops();
  void motors_off() { outputs_.fill(0.0); }

  const std::array<double, 16>& outputs() const { return outputs_; }
  int motor_count() const { return mixer_.rotor_count(); }
  const CascadeSetpoints& setpoints() const { return sp_; }
  bool takeoff_in_progress() const { return takeoff_in_progress_; }
  // in use: MPC_THR_HOVER or the hover thrust estimate
  double hover_thrust() const { return hover_thrust_; }
  void set_hover_thrust(double t) { hover_thrust_ = t; }
  // after a parameter change
  void apply_settings();

  RateControl& rate_control() { return rate_control_; }
  AttitudeControl& attitude_control() { return attitude_control_; }
  PositionControl& position_control() { return position_control_; }
  const PositionControl& position_control() const { return position_control_; }
  HoverThrustEstimator& hover_estimator() { return hover_estimator_; }

 private:
  const Airframe& airframe_;
  const FlightSettings& s_;
  Mixer mixer_;
  RateControl rate_control_;
  AttitudeControl attitude_control_;
  PositionControl position_control_;
  HoverThrustEstimator hover_estimator_;
  std::array<double, 16> outputs_{};
  CascadeSetpoints sp_;
  bool takeoff_in_progress_ = false;
  double takeoff_ramp_ = 0.0;
  double touchdown_ramp_ = 1.0;
  double touchdown_thrust_ = 0.0;
  double hover_thrust_ = 0.5;
  double thrust_prev_ = 0.0;  // the thrust that made this cycle's acceleration
  Vec3 a_filtered_ = Vec3::Zero();
};

}  // namespace hilsim::autopilot
