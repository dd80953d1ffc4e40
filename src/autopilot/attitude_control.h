#pragma once
// AttitudeControl: quaternion attitude P controller of the cascade, as PX4's
// mc_att_control: the tilt (reduced attitude, aligning the thrust axis) is
// corrected first and the yaw part of the error is weighted by
// MC_YAW_WEIGHT, so a large yaw error never costs tilt authority; the rate
// setpoint is P times the error (2 vec(q_err)), the yaw gain divided by the
// weight so small yaw errors see MC_YAW_P, plus the yaw-rate
// feed-forward turned into body axes, clamped to the rate limits.
//
// Units: rad, rad/s. Hot path, allocates nothing. Thread safety: none.

#include "math/types.h"

namespace hilsim::autopilot {

struct AttitudeControlParams {
  Vec3 p = Vec3(6.5, 6.5, 2.8);  // MC_ROLL_P, MC_PITCH_P, MC_YAW_P (1/s)
  double yaw_weight = 0.4;  // MC_YAW_WEIGHT
  Vec3 rate_max_rad_s = Vec3(220.0, 220.0, 200.0) * kDegToRad;  // MC_ROLLRATE_MAX ...
};

class AttitudeControl {
 public:
  void set_params(const AttitudeControlParams& params) { params_ = params; }
  const AttitudeControlParams& params() const { return params_; }

  // body rate setpoint for attitude q towards q_sp; yaw_rate_ff_rad_s is about NED z
  Vec3 update(const Quat& q_ned_body, const Quat& q_sp_ned_body, double yaw_rate_ff_rad_s) const;

 private:
  AttitudeControlParams params_;
};

}  // namespace hilsim::autopilot
