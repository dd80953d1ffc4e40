#pragma once
// RigidBody: 6-DOF rigid-body equations of motion and their fixed-step
// integration, shared by the built-in vehicle models.
//
//   p' = v                                  (NED, m)
//   v' = F_ned / m                          (F includes gravity: m g)
//   q' = 1/2 q ⊗ (0, ω)                     (q_ned_body, ω in body FRD)
//   ω' = I⁻¹ (τ_body - ω × I ω)             (Euler's equations, full inertia)
//
// The wrench is given by a callback evaluated at each integrator stage, so
// forces that depend on the state (drag, contact) are integrated to full
// order. The callback receives the stage state (its quaternion normalised)
// and the point of the step the stage sits at (start, middle or end), so
// models with exactly known actuator trajectories (motor lag) can use them.
// RK4 (default) evaluates it four times per step; semi-implicit Euler once,
// at the start (velocities first, then positions and attitude from them).
//
// Model/state split: RigidBodyParams is the constant model, RigidBodyState
// (vehicle_state.h) the per-step state; step() is state' = f(params, state).
// Thread safety: a RigidBody is immutable after construction; all methods are
// const and may be called from any thread.

#include <cmath>

#include "math/integrator.h"
#include "sim/vehicle_state.h"

namespace hilsim::sim {

struct RigidBodyParams {
  double mass_kg = 1.0;
  // inertia about the centre of mass in body FRD axes; symmetric positive definite
  Mat3 inertia_body_kg_m2 = Mat3::Identity() * 0.01;
};

// total force and torque on the body at one instant
struct Wrench {
  Vec3 force_ned_n = Vec3::Zero();
  Vec3 torque_body_n_m = Vec3::Zero();
};

// time derivative of a RigidBodyState
struct RigidBodyDerivative {
  Vec3 v_ned_m_s = Vec3::Zero();
  Vec3 a_ned_m_s2 = Vec3::Zero();
  Vec4 q_dot = Vec4::Zero();  // (w, x, y, z) per second
  Vec3 angular_accel_body_rad_s2 = Vec3::Zero();
};

// where inside a step an integrator stage is evaluated (RK4 uses all three)
enum class StagePoint { kStart, kMid, kEnd };

// x + h * dx, component-wise (the quaternion as a plain 4-vector)
RigidBodyState add_scaled(const RigidBodyState& x, const RigidBodyDerivative& dx, double h);

class RigidBody {
 public:
  // throws std::invalid_argument for a non-positive mass or an inertia that is
  // not symmetric positive definite
  explicit RigidBody(const RigidBodyParams& params);

  const RigidBodyParams& params() const { return params_; }

  // state derivative under a wrench; uses q as given (normalise it first)
  RigidBodyDerivative derivative(const RigidBodyState& x, const Wrench& w) const;

  // one fixed step of length dt_s. `wrench(const RigidBodyState&, StagePoint)`
  // returns the Wrench at a stage. The result has a unit quaternion.
  template <typename WrenchFn>
  RigidBodyState step(const RigidBodyState& x, double dt_s, Integrator method, WrenchFn&& wrench) const;

 private:
  RigidBodyParams params_;
  Mat3 inertia_inv_;
  double mass_inv_;
};

// ---- implementation of the template ----

template <typename WrenchFn>
RigidBodyState RigidBody::step(const RigidBodyState& x, double h, Integrator method, WrenchFn&& wrench) const {
  if (method == Integrator::kSemiImplicitEuler) {
    // velocities first, then positions from the new velocities (symplectic Euler)
    const RigidBodyDerivative d = derivative(x, wrench(x, StagePoint::kStart));
    RigidBodyState out = x;
    out.v_ned_m_s += h * d.a_ned_m_s2;
    out.omega_body_rad_s += h * d.angular_accel_body_rad_s2;
    out.p_ned_m += h * out.v_ned_m_s;
    const Vec3 half = 0.5 * h * out.omega_body_rad_s;
    const double angle = half.norm();
    const double k = angle < 1e-9 ? 1.0 - angle * angle / 6.0 : std::sin(angle) / angle;
    const Quat dq(std::cos(angle), k * half.x(), k * half.y(), k * half.z());
    out.q_ned_body = (x.q_ned_body * dq).normalized();
    return out;
  }

  // classic RK4; each stage sees a normalised quaternion (the exact solution
  // stays on the unit sphere, so this keeps fourth order)
  auto eval = [&](RigidBodyState s, StagePoint at) {
    s.q_ned_body.normalize();
    return derivative(s, wrench(s, at));
  };
  const RigidBodyDerivative k1 = eval(x, StagePoint::kStart);
  const RigidBodyDerivative k2 = eval(add_scaled(x, k1, 0.5 * h), StagePoint::kMid);
  const RigidBodyDerivative k3 = eval(add_scaled(x, k2, 0.5 * h), StagePoint::kMid);
  const RigidBodyDerivative k4 = eval(add_scaled(x, k3, h), StagePoint::kEnd);
  RigidBodyState out;
  const double h6 = h / 6.0;
  out.p_ned_m = x.p_ned_m + h6 * (k1.v_ned_m_s + 2.0 * (k2.v_ned_m_s + k3.v_ned_m_s) + k4.v_ned_m_s);
  out.v_ned_m_s = x.v_ned_m_s + h6 * (k1.a_ned_m_s2 + 2.0 * (k2.a_ned_m_s2 + k3.a_ned_m_s2) + k4.a_ned_m_s2);
  const Vec4 dq = h6 * (k1.q_dot + 2.0 * (k2.q_dot + k3.q_dot) + k4.q_dot);
  out.q_ned_body =
      Quat(x.q_ned_body.w() + dq[0], x.q_ned_body.x() + dq[1], x.q_ned_body.y() + dq[2], x.q_ned_body.z() + dq[3]);
  out.omega_body_rad_s =
      x.omega_body_rad_s +
      h6 * (k1.angular_accel_body_rad_s2 + 2.0 * (k2.angular_accel_body_rad_s2 + k3.angular_accel_body_rad_s2) +
            k4.angular_accel_body_rad_s2);
  out.q_ned_body.normalize();
  return out;
}

}  // namespace hilsim::sim
