#pragma once
// Precision landing on a LANDING_TARGET, as PX4's landing_target_estimator
// and navigator precland:
//
// LandingTargetFilter: the target's position in the local NED frame, one
// Kalman filter per axis for a (nearly) static target: random-walk process
// noise (it absorbs the slow drift of the vehicle's own estimate) and a
// measurement variance of (LTEST_MEAS_UNC x max(distance, 1 m))^2.
//
// PrecisionLanding: the phases
//   kSearch              no target yet: hold, up to PLD_SRCH_TOUT, then fall back;
//   kHorizontalApproach  fly at the present altitude to above the target,
//                        until within PLD_HACC_RAD and slow;
//   kDescend             descend while the horizontal setpoint follows the
//                        target, at full speed within PLD_HACC_RAD / 4 of it,
//                        slowing to a stop at PLD_HACC_RAD / 2 (a gust waits
//                        at the present height); target lost for PLD_BTOUT:
//                        fall back; drifting outside 2 PLD_HACC_RAD: back to
//                        the approach;
//   kFinalApproach       below PLD_FAPPR_ALT above ground: keep descending on
//                        the last target position, no target needed;
//   kFallback            ordinary landing where the vehicle is.
// The vertical part (descent speeds, touchdown) is the flight controller's
// landing; this class gives the horizontal point and whether to descend.
//
// Units: SI, seconds. Hot path, allocates nothing. Thread safety: none.

#include "math/types.h"

namespace hilsim::autopilot {

struct LandingTargetFilterParams {
  double measurement_uncertainty = 0.02;  // LTEST_MEAS_UNC (m per m of distance, 1 sigma)
  double position_drift_m_s = 0.05;  // random walk of the target in the local frame (m/sqrt(s))
};

class LandingTargetFilter {
 public:
  void set_params(const LandingTargetFilterParams& params) { params_ = params; }
  // a measured target position (local NED) at distance_m from the vehicle
  void update(const Vec3& target_ned_m, double distance_m, double t_s);
  void reset() { initialised_ = false; }

  bool seen() const { return initialised_; }
  // seen within `timeout_s` of t_s
  bool valid(double t_s, double timeout_s) const { return initialised_ && t_s - last_t_s_ <= timeout_s; }
  const Vec3& position_ned_m() const { return x_; }
  const Vec3& variance() const { return var_; }
  double last_measurement_s() const { return last_t_s_; }

 private:
  LandingTargetFilterParams params_;
  bool initialised_ = false;
  Vec3 x_ = Vec3::Zero();
  Vec3 var_ = Vec3::Zero();
  double last_t_s_ = 0.0;
};

struct PrecisionLandingParams {
  double target_timeout_s = 5.0;  // PLD_BTOUT
  double acceptance_radius_m = 0.2;  // PLD_HACC_RAD
  double final_approach_alt_m = 0.1;  // PLD_FAPPR_ALT
  double search_timeout_s = 10.0;  // PLD_SRCH_TOUT
};

class PrecisionLanding {
 public:
  enum class Phase { kIdle, kSearch, kHorizontalApproach, kDescend, kFinalApproach, kFallback };

  void set_params(const PrecisionLandingParams& params) { params_ = params; }
  // begin at the present position; `required` (PRECISION_LAND_MODE 2) keeps searching
  void start(const Vec3& p_ned_m, double t_s, bool required);
  void stop() { phase_ = Phase::kIdle; }

  struct Output {
    Vec3 p_xy_ned_m = Vec3::Zero();  // horizontal setpoint (z unused)
    bool descend = false;  // false: hold the altitude
    double descent_scale = 1.0;  // fraction of the landing descent speed
  };
  Output update(const Vec3& p_ned_m, const Vec3& v_ned_m_s, double distance_to_ground_m, double t_s,
                const LandingTargetFilter& target);

  Phase phase() const { return phase_; }
  bool active() const { return phase_ != Phase::kIdle; }

 private:
  PrecisionLandingParams params_;
  Phase phase_ = Phase::kIdle;
  bool required_ = false;
  double phase_since_s_ = 0.0;
  Vec3 hold_ned_m_ = Vec3::Zero();
  Vec3 last_target_ned_m_ = Vec3::Zero();
};

const char* to_string(PrecisionLanding::Phase phase);

}  // namespace hilsim::autopilot
