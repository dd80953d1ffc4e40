#pragma once
// PositionControl: the outer loops of the cascade, as PX4's mc_pos_control:
//   position P -> velocity setpoint (plus feed-forward), limited to the
//   mode's horizontal speed, MPC_Z_VEL_MAX_UP / _DN, and a braking-distance
//   bound sqrt(a d) so a position step is reached without overshoot; the
//   velocity setpoint is slew-limited by MPC_ACC_HOR / MPC_ACC_UP_MAX /
//   MPC_ACC_DOWN_MAX;
//   velocity PID (D on the measured acceleration) -> acceleration setpoint;
//   acceleration -> thrust direction (gravity taken as standard for the
//   tilt, limited to MPC_TILTMAX_AIR) and collective thrust scaled so that
//   the hover thrust gives 1 g, divided by the tilt's cosine;
//   thrust direction + yaw -> attitude setpoint.
// Anti-windup: the velocity integrators follow what the limits let through
// (tracking back-calculation horizontally, freezing vertically at the
// thrust limits).
//
// Setpoints: a NaN position axis is not position-controlled; a NaN velocity
// axis has no feed-forward (and is braked to zero without a position).
// Units: SI, NED; thrust normalised (fraction of full collective thrust).
// Hot path, allocates nothing. Thread safety: none.

#include <cmath>
#include <limits>

#include "math/types.h"

namespace hilsim::autopilot {

struct PositionControlParams {
  double xy_p = 1.2;  // MPC_XY_P (1/s)
  double z_p = 1.0;  // MPC_Z_P
  double xy_vel_p = 3.0;  // MPC_XY_VEL_P_ACC (1/s)
  double xy_vel_i = 1.5;  // MPC_XY_VEL_I_ACC (1/s^2)
  double xy_vel_d = 0.3;  // MPC_XY_VEL_D_ACC (-)
  double z_vel_p = 4.0;  // MPC_Z_VEL_P_ACC
  double z_vel_i = 2.0;  // MPC_Z_VEL_I_ACC
  double z_vel_d = 0.0;  // MPC_Z_VEL_D_ACC
  double tilt_max_rad = 45.0 * kDegToRad;  // MPC_TILTMAX_AIR
  double thrust_min = 0.12;  // MPC_THR_MIN
  double thrust_max = 1.0;  // MPC_THR_MAX
  double acc_hor_m_s2 = 3.0;  // MPC_ACC_HOR
  double acc_up_m_s2 = 4.0;  // MPC_ACC_UP_MAX
  double acc_down_m_s2 = 3.0;  // MPC_ACC_DOWN_MAX
};

struct PositionSetpoint {
  static constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  Vec3 p_ned_m = Vec3::Constant(kNone);
  Vec3 v_ned_m_s = Vec3::Constant(kNone);  // feed-forward
  Vec3 a_ned_m_s2 = Vec3::Zero();  // feed-forward
  double yaw_rad = 0.0;
  double yaw_rate_rad_s = 0.0;  // feed-forward about NED z
  double speed_xy_max_m_s = 5.0;  // this mode's horizontal limit
  double speed_up_max_m_s = 3.0;
  double speed_down_max_m_s = 1.5;
  double tilt_max_rad = kNone;  // NaN: the parameter
  double thrust_max = kNone;  // NaN: the parameter (takeoff / touchdown ramps lower it)
};

struct PositionControlOutput {
  Vec3 v_sp_ned_m_s = Vec3::Zero();  // after limits and slew
  Vec3 a_sp_ned_m_s2 = Vec3::Zero();  // asked of the thrust
  Quat q_sp = Quat::Identity();
  double thrust = 0.0;  // normalised collective
  bool thrust_saturated = false;
};

class PositionControl {
 public:
  void set_params(const PositionControlParams& params) { params_ = params; }
  const PositionControlParams& params() const { return params_; }
  void set_hover_thrust(double hover) { hover_thrust_ = std::clamp(hover, 0.05, 0.95); }
  double hover_thrust() const { return hover_thrust_; }

  PositionControlOutput update(const PositionSetpoint& sp, const Vec3& p_ned_m, const Vec3& v_ned_m_s,
                               const Vec3& a_ned_m_s2, double dt_s, bool integrate);
  // start again from the present velocity (mode switch, takeoff)
  void reset(const Vec3& v_ned_m_s) {
    v_sp_prev_ = v_ned_m_s;
    integral_.setZero();
  }
  void reset_integral() { integral_.setZero(); }
  const Vec3& integral() const { return integral_; }

 private:
  PositionControlParams params_;
  double hover_thrust_ = 0.5;
  Vec3 v_sp_prev_ = Vec3::Zero();
  Vec3 integral_ = Vec3::Zero();  // velocity integrator (m/s^2)
};

// attitude whose body z axis is body_z_ned and whose heading is yaw
Quat attitude_from_body_z(const Vec3& body_z_ned, double yaw_rad);

}  // namespace hilsim::autopilot
