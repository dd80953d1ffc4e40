#include "sim/ground_contact.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "math/rotation.h"

namespace hilsim::sim {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("ground contact: " + what);
}

}  // namespace

GroundContact::GroundContact(const GroundContactParams& params) : params_(params) {
  require(static_cast<int>(params.points_body_m.size()) <= GroundContactParams::kMaxPoints,
          "at most " + std::to_string(GroundContactParams::kMaxPoints) + " contact points, got " +
              std::to_string(params.points_body_m.size()));
  require(params.stiffness_n_m > 0 && std::isfinite(params.stiffness_n_m), "stiffness_n_m must be positive");
  require(params.damping_n_s_m >= 0 && std::isfinite(params.damping_n_s_m), "damping_n_s_m must be >= 0");
  require(params.friction_coefficient >= 0 && std::isfinite(params.friction_coefficient),
          "friction_coefficient must be >= 0");
  require(params.viscous_friction_n_s_m >= 0 && std::isfinite(params.viscous_friction_n_s_m),
          "viscous_friction_n_s_m must be >= 0");
  require(params.slip_velocity_m_s > 0 && std::isfinite(params.slip_velocity_m_s),
          "slip_velocity_m_s must be positive");
  for (const Vec3& p : params.points_body_m) {
    require(p.allFinite(), "contact points must be finite");
    clearance_m_ = std::max(clearance_m_, p.z());
    reach_m_ = std::max(reach_m_, p.norm());
  }
  slip2_ = params.slip_velocity_m_s * params.slip_velocity_m_s;
  inv_slip_ = 1.0 / params.slip_velocity_m_s;
}

GroundContactResult GroundContact::evaluate(const RigidBodyState& x, const Mat3& R, double ground_z) const {
  GroundContactResult out;
  // no point reaches further than reach_m_ from the centre: nothing to do in flight
  if (x.p_ned_m.z() + reach_m_ < ground_z) return out;
  const GroundContactParams& c = params_;
  // written out in scalars: this runs at every integrator stage of every vehicle
  const double pz = x.p_ned_m.z();
  const double vn = x.v_ned_m_s.x(), ve = x.v_ned_m_s.y(), vd = x.v_ned_m_s.z();
  const Vec3 omega_ned = R * x.omega_body_rad_s;
  const double wn = omega_ned.x(), we = omega_ned.y(), wd = omega_ned.z();
  double fn_sum = 0, fe_sum = 0, fd_sum = 0, tn = 0, te = 0, td = 0;
  for (const Vec3& r_body : c.points_body_m) {
    // depth needs only the down row of R; the rest only for touching points
    const double rd = R(2, 0) * r_body.x() + R(2, 1) * r_body.y() + R(2, 2) * r_body.z();
    const double depth = pz + rd - ground_z;
    if (depth < 0.0) continue;
    out.touching = true;
    out.max_penetration_m = std::max(out.max_penetration_m, depth);
    const double rn = R(0, 0) * r_body.x() + R(0, 1) * r_body.y() + R(0, 2) * r_body.z();
    const double re = R(1, 0) * r_body.x() + R(1, 1) * r_body.y() + R(1, 2) * r_body.z();

    // point velocity v + ω × r, in NED
    const double pvn = vn + we * rd - wd * re;
    const double pve = ve + wd * rn - wn * rd;
    const double pvd = vd + wn * re - we * rn;
    const double f_normal = std::max(0.0, c.stiffness_n_m * depth + c.damping_n_s_m * pvd);

    // below the slip speed Coulomb friction is linear in v_t (no sqrt or divide)
    const double vt2 = pvn * pvn + pve * pve;
    const double inv_v = vt2 < slip2_ ? inv_slip_ : 1.0 / std::sqrt(vt2);
    const double k_t = c.friction_coefficient * f_normal * inv_v + c.viscous_friction_n_s_m;
    const double fn = -k_t * pvn, fe = -k_t * pve, fd = -f_normal;

    // force and its moment r × f about the centre of mass, in NED
    fn_sum += fn;
    fe_sum += fe;
    fd_sum += fd;
    tn += re * fd - rd * fe;
    te += rd * fn - rn * fd;
    td += rn * fe - re * fn;
  }
  if (out.touching) {
    out.force_ned_n = Vec3(fn_sum, fe_sum, fd_sum);
    out.torque_body_n_m = R.transpose() * Vec3(tn, te, td);
  }
  return out;
}

double GroundContact::resting_damping_rate_s(double mass_kg, const Mat3& inertia, double gravity_m_s2) const {
  const GroundContactParams& c = params_;
  // the points the body rests on: the lowest ones (within 1 cm), sharing the weight
  int resting = 0;
  for (const Vec3& r : c.points_body_m) resting += r.z() >= clearance_m_ - 0.01 ? 1 : 0;
  if (resting == 0 || !(mass_kg > 0.0)) return 0.0;
  const double f_normal = mass_kg * gravity_m_s2 / resting;
  const double k_t = c.friction_coefficient * f_normal / c.slip_velocity_m_s + c.viscous_friction_n_s_m;
  // D = sum J' C J over the resting points, J: (v, omega) -> point velocity v + omega x r
  Eigen::Matrix<double, 6, 6> d = Eigen::Matrix<double, 6, 6>::Zero();
  for (const Vec3& r : c.points_body_m) {
    if (r.z() < clearance_m_ - 0.01) continue;
    Eigen::Matrix<double, 3, 6> j;
    j.leftCols<3>() = Mat3::Identity();
    j.rightCols<3>() = -skew(r);
    const Vec3 damping(k_t, k_t, c.damping_n_s_m);
    d += j.transpose() * damping.asDiagonal() * j;
  }
  // symmetric scaling by the mass matrix (diag(m, m, m) and the inertia)
  Eigen::Matrix<double, 6, 6> m_inv_sqrt = Eigen::Matrix<double, 6, 6>::Zero();
  m_inv_sqrt.topLeftCorner<3, 3>() = Mat3::Identity() / std::sqrt(mass_kg);
  const Eigen::SelfAdjointEigenSolver<Mat3> inertia_eig(inertia);
  m_inv_sqrt.bottomRightCorner<3, 3>() = inertia_eig.eigenvectors() *
                                         inertia_eig.eigenvalues().cwiseSqrt().cwiseInverse().asDiagonal() *
                                         inertia_eig.eigenvectors().transpose();
  const Eigen::Matrix<double, 6, 6> a = m_inv_sqrt * d * m_inv_sqrt;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(0.5 * (a + a.transpose()));
  return eig.eigenvalues().maxCoeff();
}

ExternalWrench contact_reaction_wrench(const ContactReport& contact, const RigidBodyState& x,
                                       const ContactReactionParams& params) {
  ExternalWrench w;
  const double n_norm = contact.normal_ned.norm();
  if (!(n_norm > 1e-9) || !std::isfinite(n_norm)) return w;
  const Vec3 n = contact.normal_ned / n_norm;

  const Mat3 R = x.q_ned_body.normalized().toRotationMatrix();
  const Vec3 r_ned = contact.point_ned_m - x.p_ned_m;
  const Vec3 r_body = R.transpose() * r_ned;
  const Vec3 v_pt = x.v_ned_m_s + R * x.omega_body_rad_s.cross(r_body);
  const double v_approach = -v_pt.dot(n);

  double f = params.stiffness_n_m * std::max(0.0, contact.penetration_m) + params.damping_n_s_m * v_approach;
  if (contact.interval_s > 0.0 && std::isfinite(contact.normal_impulse_n_s)) {
    f += std::max(0.0, contact.normal_impulse_n_s) / contact.interval_s;
  }
  f = std::max(0.0, f);
  if (!std::isfinite(f)) return w;

  w.force_ned_n = f * n;
  w.torque_body_n_m = r_body.cross(R.transpose() * w.force_ned_n);
  return w;
}

}  // namespace hilsim::sim
