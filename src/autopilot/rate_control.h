#pragma once
// RateControl: body angular-rate PID of the multirotor cascade, as PX4's
// mc_rate_control: P and I on the rate error, D on the measured rate (its
// derivative low-passed, so a setpoint step does not kick), feed-forward on
// the setpoint, integrator clamped and frozen against mixer saturation.
//
// Output: angular acceleration setpoint (rad/s^2, body FRD); the flight
// controller turns it into torque with the airframe inertia (gains are
// therefore airframe-independent, unlike PX4's normalised-torque gains).
// Units: rad/s in, rad/s^2 out. Hot path, allocates nothing.
// Thread safety: none.

#include "math/types.h"

namespace hilsim::autopilot {

struct RateControlParams {
  Vec3 p = Vec3(18.0, 18.0, 8.0);  // MC_ROLLRATE_P ... (rad/s^2 per rad/s)
  Vec3 i = Vec3(8.0, 8.0, 3.0);  // MC_ROLLRATE_I ... (rad/s^2 per rad)
  Vec3 d = Vec3(0.25, 0.25, 0.0);  // MC_ROLLRATE_D ... (rad/s^2 per rad/s^2)
  Vec3 ff = Vec3::Zero();  // MC_ROLLRATE_FF ...
  Vec3 integrator_limit = Vec3(10.0, 10.0, 5.0);  // MC_RR_INT_LIM ... (rad/s^2)
  double d_cutoff_hz = 30.0;  // IMU_DGYRO_CUTOFF
};

class RateControl {
 public:
  void set_params(const RateControlParams& params) { params_ = params; }
  const RateControlParams& params() const { return params_; }

  // one step; `integrate` false holds the integrator (e.g. on the ground)
  Vec3 update(const Vec3& rate_sp_rad_s, const Vec3& rate_rad_s, double dt_s, bool integrate);
  // the mixer could not deliver roll/pitch or yaw in the last step
  void set_saturation(bool roll_pitch, bool yaw) {
    saturated_rp_ = roll_pitch;
    saturated_yaw_ = yaw;
  }
  void reset_integral() { integral_.setZero(); }
  void reset() {
    integral_.setZero();
    have_last_ = false;
    d_rate_.setZero();
  }
  const Vec3& integral() const { return integral_; }

 private:
  RateControlParams params_;
  Vec3 integral_ = Vec3::Zero();
  Vec3 last_rate_ = Vec3::Zero();
  Vec3 d_rate_ = Vec3::Zero();  // filtered derivative of the measured rate
  bool have_last_ = false;
  bool saturated_rp_ = false, saturated_yaw_ = false;
};

}  // namespace hilsim::autopilot
