#pragma once
// The types every part of the Simulation Engine shares: the rigid-body state,
// what the environment tells a model at one instant, the actuator input and
// external (contact) wrench a model receives, and the kinematic sample the
// sensors read after each step.
//
// Frames: world is NED on the local tangent plane at the scenario origin
// (origin = (0,0,0), z down, ground plane at z = 0 unless a WorldQuery says
// otherwise); body is FRD. q_ned_body rotates body vectors into NED.
// Units are SI unless the name says otherwise.

#include <array>
#include <cstdint>

#include "math/types.h"

namespace hilsim::sim {

struct RigidBodyState {
  Vec3 p_ned_m = Vec3::Zero();
  Vec3 v_ned_m_s = Vec3::Zero();
  Quat q_ned_body = Quat::Identity();
  Vec3 omega_body_rad_s = Vec3::Zero();
};

// What the environment gives a dynamics model at the vehicle's position.
struct EnvironmentSample {
  Vec3 gravity_ned_m_s2 = Vec3(0, 0, kStandardGravity);
  Vec3 wind_ned_m_s = Vec3::Zero();
  double air_density_kg_m3 = 1.225;
  double ground_z_ned_m = 0.0;  // height of the ground under the vehicle (NED z)
};

// Actuator commands as the autopilot sends them: motors in [0, 1], other
// outputs in [-1, 1], in the autopilot's channel order (PX4: motor 1 first).
struct ActuatorInput {
  static constexpr int kMaxChannels = 16;
  std::array<double, kMaxChannels> controls{};
  bool armed = false;
};

// Force/torque from outside the model, e.g. a contact reported by the
// synthetic world (normal + impulse turned into a spring-damper reaction).
struct ExternalWrench {
  Vec3 force_ned_n = Vec3::Zero();
  Vec3 torque_body_n_m = Vec3::Zero();
};

// What sensors read after a step: the state and the true acceleration.
// The accelerometer measures specific force R_body_ned * (a_ned - g_ned).
struct KinematicSample {
  RigidBodyState state;
  Vec3 a_ned_m_s2 = Vec3::Zero();  // dv/dt in NED (includes gravity's effect)
  Vec3 angular_accel_body_rad_s2 = Vec3::Zero();
  bool on_ground = false;
};

}  // namespace hilsim::sim
