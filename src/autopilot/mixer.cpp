#include "autopilot/mixer.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace hilsim::autopilot {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

Mixer::Mixer(const Airframe& airframe) : airframe_(airframe) {
  airframe_.validate();
  n_ = airframe_.rotor_count();
  f_min_ = airframe_.rotor_thrust_min_n();
  f_max_ = airframe_.rotor_thrust_max_n();

  // effectiveness B (4 x n) and its pseudo-inverse (n x 4)
  Eigen::MatrixXd b(4, n_);
  for (int i = 0; i < n_; ++i) {
    const RotorGeometry& r = airframe_.rotors[static_cast<std::size_t>(i)];
    const Vec3 torque = r.position_body_m.cross(r.axis_body) - r.spin * airframe_.moment_coefficient_m * r.axis_body;
    effectiveness_[static_cast<std::size_t>(i)] = Vec4(torque.x(), torque.y(), torque.z(), -r.axis_body.z());
    b.col(i) = effectiveness_[static_cast<std::size_t>(i)];
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(b, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd s = svd.singularValues();
  if (s.size() < 4 || s(3) < 1e-9 * s(0)) {
    throw std::invalid_argument("airframe '" + airframe_.name +
                                "': rotor geometry cannot control roll, pitch, yaw and thrust");
  }
  const Eigen::MatrixXd pinv = svd.matrixV() * s.cwiseInverse().asDiagonal() * svd.matrixU().transpose();
  for (int i = 0; i < n_; ++i) allocation_[static_cast<std::size_t>(i)] = pinv.row(i).transpose();
}

MixerResult Mixer::mix_thrusts(const Vec3& torque_body_n_m, double thrust_n, std::array<double, kMaxRotors>& f) const {
  MixerResult result;
  std::array<double, kMaxRotors> t{}, c{}, rp{}, yaw{};
  // the collective can be at most what the rotors give together
  const double thrust = std::clamp(std::isfinite(thrust_n) ? thrust_n : 0.0, 0.0, kInf);
  for (int i = 0; i < n_; ++i) {
    const Vec4& a = allocation_[static_cast<std::size_t>(i)];
    c[i] = a(3);
    t[i] = a(3) * thrust;
    rp[i] = a(0) * torque_body_n_m.x() + a(1) * torque_body_n_m.y();
    yaw[i] = a(2) * torque_body_n_m.z();
  }

  // 1. lower the collective (never raise it) so thrust alone fits, then so thrust + roll/pitch fits at the top
  double k = 0.0;
  for (int i = 0; i < n_; ++i) {
    if (c[i] > 0.0 && t[i] > f_max_) k = std::min(k, (f_max_ - t[i]) / c[i]);
  }
  for (int i = 0; i < n_; ++i) t[i] += k * c[i];
  double k_top = 0.0, k_floor = -kInf;  // k_floor: lowest shift keeping every rotor above f_min
  for (int i = 0; i < n_; ++i) {
    if (c[i] <= 0.0) continue;
    const double fi = t[i] + rp[i];
    if (fi > f_max_) k_top = std::min(k_top, (f_max_ - fi) / c[i]);
    k_floor = std::max(k_floor, (f_min_ - fi) / c[i]);
  }
  // do not push the low rotors below the floor: split the difference when both bind
  double k2 = k_top;
  if (k_top < k_floor) k2 = std::min(0.0, 0.5 * (k_top + k_floor));
  for (int i = 0; i < n_; ++i) t[i] += k2 * c[i];
  result.thrust_n = thrust + k + k2;

  // 2. scale roll/pitch into the limits around the collective
  double s = 1.0;
  for (int i = 0; i < n_; ++i) {
    const double base = std::clamp(t[i], f_min_, f_max_);
    if (rp[i] > 0.0) s = std::min(s, (f_max_ - base) / rp[i]);
    if (rp[i] < 0.0) s = std::min(s, (f_min_ - base) / rp[i]);
  }
  s = std::clamp(s, 0.0, 1.0);
  result.roll_pitch_scale = s;
  for (int i = 0; i < n_; ++i) f[i] = std::clamp(t[i] + s * rp[i], f_min_, f_max_);

  // 3. yaw last, scaled to fit what is left
  double sy = 1.0;
  for (int i = 0; i < n_; ++i) {
    if (yaw[i] > 0.0) sy = std::min(sy, (f_max_ - f[i]) / yaw[i]);
    if (yaw[i] < 0.0) sy = std::min(sy, (f_min_ - f[i]) / yaw[i]);
  }
  sy = std::clamp(sy, 0.0, 1.0);
  result.yaw_scale = sy;
  for (int i = 0; i < n_; ++i) f[i] = std::clamp(f[i] + sy * yaw[i], f_min_, f_max_);
  return result;
}

MixerResult Mixer::mix(const Vec3& torque_body_n_m, double thrust_n, std::array<double, 16>& u) const {
  std::array<double, kMaxRotors> f{};
  const MixerResult result = mix_thrusts(torque_body_n_m, thrust_n, f);
  for (int i = 0; i < n_; ++i) u[static_cast<std::size_t>(i)] = airframe_.command_from_thrust(f[i]);
  return result;
}

}  // namespace hilsim::autopilot
