#pragma once
// LandingDetector: landed / in-air state of a multirotor from the estimate
// and the thrust setpoint, as PX4's MulticopterLandDetector:
//   ground contact  descending was asked for, yet the vertical speed is
//                   below LNDMC_Z_VEL_MAX and below half the descent asked
//                   for, and the horizontal below LNDMC_XY_VEL_MAX, for
//                   0.35 s (the controller then ramps the thrust down);
//   maybe landed    ground contact and a low thrust setpoint (below
//                   MPC_THR_MIN + LNDMC_LOW_T_THR (hover - MPC_THR_MIN));
//   landed          maybe landed held for LNDMC_TRIG_TIME.
// A landed vehicle is in the air again once the thrust setpoint is above
// 70 % of hover and it climbs (0.2 m/s up, or 0.3 m above where it landed).
// Disarmed means landed.
//
// Units: SI, seconds. Hot path, allocates nothing. Thread safety: none.

#include "math/types.h"

namespace hilsim::autopilot {

struct LandingDetectorParams {
  double z_vel_max_m_s = 0.25;  // LNDMC_Z_VEL_MAX
  double xy_vel_max_m_s = 1.5;  // LNDMC_XY_VEL_MAX
  double trigger_time_s = 1.0;  // LNDMC_TRIG_TIME
  double low_thrust_threshold = 0.3;  // LNDMC_LOW_T_THR
  double ground_contact_time_s = 0.35;
};

struct LandingDetectorInput {
  double t_s = 0.0;
  bool armed = false;
  Vec3 v_ned_m_s = Vec3::Zero();
  double z_ned_m = 0.0;
  double thrust_sp = 0.0;  // normalised
  double hover_thrust = 0.5;
  double thrust_min = 0.12;
  bool descent_requested = false;  // a landing or a downward setpoint
  double descent_sp_m_s = 0.0;  // the descent speed asked for (down positive)
};

class LandingDetector {
 public:
  void set_params(const LandingDetectorParams& params) { params_ = params; }
  void update(const LandingDetectorInput& in);
  // force a state (e.g. landed at start-up)
  void set_landed(bool landed, double z_ned_m);

  bool landed() const { return landed_; }
  bool maybe_landed() const { return maybe_landed_; }
  bool ground_contact() const { return ground_contact_; }

 private:
  LandingDetectorParams params_;
  bool landed_ = true;
  bool maybe_landed_ = false;
  bool ground_contact_ = false;
  double contact_since_s_ = -1.0;
  double maybe_since_s_ = -1.0;
  double landed_z_m_ = 0.0;
};

}  // namespace hilsim::autopilot
