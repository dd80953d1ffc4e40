#pragma once
// Mixer: body torques and collective thrust -> per-rotor commands in [0, 1]
// in PX4 motor order, for any planar multirotor (quad-X, hexa-X, ...).
//
// The control effectiveness B (4 x n) maps rotor thrusts f (N) to
// (torque_x, torque_y, torque_z, thrust) with, per rotor,
//   torque = r_i x a_i - s_i k_M a_i,   thrust = -a_i.z
// and the allocation is its pseudo-inverse. Saturation is handled as PX4's
// sequential desaturation without airmode:
//   1. thrust + roll/pitch; lower the collective (never raise it) to clear
//      rotors above full thrust;
//   2. scale roll/pitch down until every rotor is within [f_min, f_max];
//   3. add yaw, scaled down until every rotor stays within the limits.
// Roll/pitch therefore win over yaw, and at zero thrust there is no torque
// authority (no airmode). Thrusts become commands through the airframe's
// thrust curve (u from sqrt(F / k_F)).
//
// Units: N m, N. Hot path: mix() allocates nothing.
// Thread safety: none (const after construction; mix() is const).

#include <array>

#include "autopilot/airframe.h"
#include "math/types.h"

namespace hilsim::autopilot {

struct MixerResult {
  double roll_pitch_scale = 1.0;  // fraction of the roll/pitch torque delivered
  double yaw_scale = 1.0;  // fraction of the yaw torque delivered
  double thrust_n = 0.0;  // collective delivered (before the final clamp)
  bool saturated() const { return roll_pitch_scale < 1.0 || yaw_scale < 1.0; }
};

class Mixer {
 public:
  static constexpr int kMaxRotors = Airframe::kMaxRotors;

  // throws std::invalid_argument when the geometry cannot produce all four axes
  explicit Mixer(const Airframe& airframe);

  int rotor_count() const { return n_; }
  // torque (body FRD, N m) and collective thrust (N, along -z body) -> commands
  // u[0..n) in [0, 1]; the other entries of `u` are left untouched
  MixerResult mix(const Vec3& torque_body_n_m, double thrust_n, std::array<double, 16>& u) const;
  // per-rotor thrusts (N) of the last stage, before the thrust curve
  MixerResult mix_thrusts(const Vec3& torque_body_n_m, double thrust_n, std::array<double, kMaxRotors>& f_n) const;

  // effectiveness column of rotor i: (torque x, y, z per N, thrust per N)
  Vec4 effectiveness(int rotor) const { return effectiveness_[static_cast<std::size_t>(rotor)]; }
  double rotor_thrust_max_n() const { return f_max_; }
  double rotor_thrust_min_n() const { return f_min_; }
  const Airframe& airframe() const { return airframe_; }

 private:
  Airframe airframe_;
  int n_ = 0;
  double f_min_ = 0.0, f_max_ = 0.0;
  std::array<Vec4, kMaxRotors> effectiveness_{};  // column i of B
  std::array<Vec4, kMaxRotors> allocation_{};  // row i of B+ (rotor i's share of each axis)
};

}  // namespace hilsim::autopilot
