#include "sim/rigid_body.h"

#include <Eigen/Eigenvalues>
#include <stdexcept>
#include <string>

namespace hilsim::sim {

RigidBodyState add_scaled(const RigidBodyState& x, const RigidBodyDerivative& dx, double h) {
  RigidBodyState out;
  out.p_ned_m = x.p_ned_m + h * dx.v_ned_m_s;
  out.v_ned_m_s = x.v_ned_m_s + h * dx.a_ned_m_s2;
  out.q_ned_body = Quat(x.q_ned_body.w() + h * dx.q_dot[0], x.q_ned_body.x() + h * dx.q_dot[1],
                        x.q_ned_body.y() + h * dx.q_dot[2], x.q_ned_body.z() + h * dx.q_dot[3]);
  out.omega_body_rad_s = x.omega_body_rad_s + h * dx.angular_accel_body_rad_s2;
  return out;
}

RigidBody::RigidBody(const RigidBodyParams& params) : params_(params) {
  if (!(params.mass_kg > 0.0) || !std::isfinite(params.mass_kg)) {
    throw std::invalid_argument("rigid body: mass must be positive and finite, got " + std::to_string(params.mass_kg) +
                                " kg");
  }
  const Mat3& inertia = params.inertia_body_kg_m2;
  if (!inertia.allFinite() || (inertia - inertia.transpose()).cwiseAbs().maxCoeff() > 1e-12 * inertia.norm()) {
    throw std::invalid_argument("rigid body: inertia matrix must be finite and symmetric");
  }
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(inertia);
  const Vec3 principal = eig.eigenvalues();  // ascending
  if (!(principal.x() > 0.0)) {
    throw std::invalid_argument("rigid body: inertia matrix must be positive definite (smallest principal moment " +
                                std::to_string(principal.x()) + " kg m^2)");
  }
  // a physical body obeys the triangle inequality between principal moments
  if (principal.x() + principal.y() < principal.z() * (1.0 - 1e-9)) {
    throw std::invalid_argument("rigid body: principal moments of inertia violate I1 + I2 >= I3");
  }
  inertia_inv_ = inertia.inverse();
  mass_inv_ = 1.0 / params.mass_kg;
}

RigidBodyDerivative RigidBody::derivative(const RigidBodyState& x, const Wrench& w) const {
  RigidBodyDerivative d;
  d.v_ned_m_s = x.v_ned_m_s;
  d.a_ned_m_s2 = mass_inv_ * w.force_ned_n;

  // q' = 1/2 q ⊗ (0, ω), written out in (w, x, y, z) order
  const Quat& q = x.q_ned_body;
  const Vec3& om = x.omega_body_rad_s;
  d.q_dot =
      0.5 * Vec4(-q.x() * om.x() - q.y() * om.y() - q.z() * om.z(), q.w() * om.x() + q.y() * om.z() - q.z() * om.y(),
                 q.w() * om.y() - q.x() * om.z() + q.z() * om.x(), q.w() * om.z() + q.x() * om.y() - q.y() * om.x());

  // Euler's equations with the gyroscopic term
  const Vec3 h_body = params_.inertia_body_kg_m2 * om;
  d.angular_accel_body_rad_s2 = inertia_inv_ * (w.torque_body_n_m - om.cross(h_body));
  return d;
}

}  // namespace hilsim::sim
