#include "math/rotation.h"

#include <cmath>

namespace hilsim {

Quat quat_from_euler(const EulerAngles& e) {
  const double cr = std::cos(0.5 * e.roll_rad), sr = std::sin(0.5 * e.roll_rad);
  const double cp = std::cos(0.5 * e.pitch_rad), sp = std::sin(0.5 * e.pitch_rad);
  const double cy = std::cos(0.5 * e.yaw_rad), sy = std::sin(0.5 * e.yaw_rad);
  return Quat(cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
              cr * cp * sy - sr * sp * cy);
}

EulerAngles euler_from_quat(const Quat& q) {
  EulerAngles e;
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  e.roll_rad = std::atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
  // clamp protects asin from rounding just past +-1 at gimbal lock
  const double s = std::fmax(-1.0, std::fmin(1.0, 2.0 * (w * y - z * x)));
  e.pitch_rad = std::asin(s);
  e.yaw_rad = std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
  return e;
}

Quat quat_exp_body(const Vec3& omega_body_rad_s, double dt_s) {
  const Vec3 half = 0.5 * dt_s * omega_body_rad_s;
  const double angle = half.norm();
  if (angle < 1e-12) return Quat(1.0, half.x(), half.y(), half.z()).normalized();
  const double k = std::sin(angle) / angle;
  return Quat(std::cos(angle), k * half.x(), k * half.y(), k * half.z());
}

Eigen::Vector4d quat_derivative(const Quat& q, const Vec3& w) {
  // q ⊗ (0, w) / 2 written out, (w, x, y, z) order
  return 0.5 *
         Eigen::Vector4d(-q.x() * w.x() - q.y() * w.y() - q.z() * w.z(), q.w() * w.x() + q.y() * w.z() - q.z() * w.y(),
                         q.w() * w.y() - q.x() * w.z() + q.z() * w.x(), q.w() * w.z() + q.x() * w.y() - q.y() * w.x());
}

double wrap_pi(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0) a += 2.0 * kPi;
  return a - kPi;
}

Mat3 skew(const Vec3& v) {
  Mat3 m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

}  // namespace hilsim
