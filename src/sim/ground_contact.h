#pragma once
// Ground and obstacle contact as spring-dampers.
//
// GroundContact: a set of contact points fixed in the body (landing-gear feet,
// corners under the frame) pushed out of the ground plane z = ground_z_ned_m
// (EnvironmentSample). Per point, with penetration d = z_point - ground_z > 0
// and point velocity v (NED):
//   normal   F_n = max(0, k d + c v_z)            (pushes only, never pulls)
//   friction F_t = -(mu F_n / max(|v_t|, v_slip) + c_t) v_t
// Coulomb friction is regularised below v_slip so it is a smooth damper at
// rest: a vehicle standing on flat ground feels no tangential force and does
// not creep; a steady side force F (wind) makes it creep at about
// F v_slip / (mu m g), a few millimetres per second. Forces act at the points, so they also give torques.
//
// contact_reaction_wrench(): turns a contact reported by the synthetic world
// (hit normal + normal impulse over an interval, paper §5.1) into a
// spring-damper reaction wrench for the vehicle model.
//
// Units: m, m/s, N, N/m, N s/m. Frames: points in body FRD about the centre
// of mass; forces in NED; torques in body FRD.
// Thread safety: GroundContact is immutable after construction; functions are pure.

#include <vector>

#include "sim/rigid_body.h"

namespace hilsim::sim {

struct GroundContactParams {
  std::vector<Vec3> points_body_m;  // at most kMaxPoints
  double stiffness_n_m = 3000.0;  // per point
  double damping_n_s_m = 80.0;  // per point, along the normal
  double friction_coefficient = 0.6;  // Coulomb mu
  double viscous_friction_n_s_m = 1.0;  // per point, tangential
  double slip_velocity_m_s = 0.05;  // Coulomb regularisation speed

  static constexpr int kMaxPoints = 16;
};

// the contact wrench at one instant
struct GroundContactResult {
  Vec3 force_ned_n = Vec3::Zero();
  Vec3 torque_body_n_m = Vec3::Zero();
  bool touching = false;  // any point at or below the ground
  double max_penetration_m = 0.0;  // deepest point below the ground, >= 0
};

class GroundContact {
 public:
  // throws std::invalid_argument naming the bad field
  explicit GroundContact(const GroundContactParams& params);

  const GroundContactParams& params() const { return params_; }

  // R_ned_body must be the rotation of x.q_ned_body (passed in to share it)
  GroundContactResult evaluate(const RigidBodyState& x, const Mat3& R_ned_body, double ground_z_ned_m) const;

  // height of the lowest point below the body origin with the body level (>= 0)
  double clearance_m() const { return clearance_m_; }
  // largest distance of a contact point from the centre of mass
  double reach_m() const { return reach_m_; }
  // the could-touch test evaluate() starts with: false means no force at this height
  bool may_touch(double p_down_m, double ground_z_ned_m) const { return p_down_m + reach_m_ >= ground_z_ned_m; }

  // The fastest decay rate (1/s) of the contact's damping for a body of this
  // mass and inertia resting level on its lowest points: the largest
  // eigenvalue of M^-1/2 D M^-1/2, with D the linearised damping (normal
  // damping, Coulomb friction below the slip speed, viscous friction) seen by
  // (v, omega). An explicit integrator needs h * rate below its stability
  // limit (RK4: 2.78, Euler: 2), or the resting body falls into a numerical
  // limit cycle: the attitude stays put while the angular rate, and so a
  // simulated gyro, reads a steady false rotation.
  double resting_damping_rate_s(double mass_kg, const Mat3& inertia_body_kg_m2, double gravity_m_s2) const;

 private:
  GroundContactParams params_;
  double clearance_m_ = 0.0;
  double reach_m_ = 0.0;  // largest distance of a point from the centre of mass
  double slip2_ = 0.0, inv_slip_ = 0.0;
};

// A contact reported by the synthetic world.
struct ContactReport {
  Vec3 normal_ned = Vec3(0, 0, -1);  // unit, from the obstacle towards the vehicle
  Vec3 point_ned_m = Vec3::Zero();  // where the contact acts
  double normal_impulse_n_s = 0.0;  // impulse the world's solver applied along the normal
  double interval_s = 0.0;  // interval the impulse was accumulated over (> 0)
  double penetration_m = 0.0;  // depth when the world reports it, else 0
};

struct ContactReactionParams {
  double stiffness_n_m = 5000.0;  // on the reported penetration
  double damping_n_s_m = 100.0;  // on the approach speed along the normal
};

// Reaction along the normal, never pulling:
//   F_n = max(0, J / interval + k * penetration + c * v_approach)
// with v_approach = -(v_point . n) the contact point's speed into the obstacle.
// The impulse term is the mean force the world applied; the spring-damper
// terms keep pushing while the vehicle stays inside the obstacle. The torque
// is about the centre of mass, in body axes. A report with a non-unit normal
// is normalised; a zero normal or a non-positive interval gives no impulse term.
ExternalWrench contact_reaction_wrench(const ContactReport& contact, const RigidBodyState& x,
                                       const ContactReactionParams& params = {});

}  // namespace hilsim::sim
