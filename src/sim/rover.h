#pragma once
// Rover: a differential-drive ground vehicle, the second (heterogeneous)
// built-in DynamicsModel. It rolls on the ground plane without slip: the
// body stays level at z = ground_z - ride_height, heading follows the wheels.
//
// Actuator channels (PX4 differential rover order, reversible motors):
//   controls[0] = left wheel, controls[1] = right wheel, each in [-1, 1]
//   (+1 full speed forward, -1 full reverse); disarmed means both stop.
//   Non-finite commands read as 0; values outside [-1, 1] are clamped.
// Per wheel: speed command ω_cmd = u ω_max with ω_max = max_speed / r_wheel,
// first-order lag with time constant τ (exact exponential per step).
// Kinematics (left wheel at y = -track/2 in FRD):
//   forward speed  v = r_wheel (ω_L + ω_R) / 2
//   yaw rate       ψ' = r_wheel (ω_L - ω_R) / track     (left faster -> turns right, +yaw)
// Position integrates the mean wheel speeds over the step along the exact arc.
// Wind and the external wrench are ignored (a rover this light is pushed by
// neither in this model).
// Units: SI. Thread safety: none; one owner thread.

#include <string>

#include "sim/dynamics_model.h"

namespace hilsim::sim {

struct RoverParams {
  std::string name = "rover";
  double track_width_m = 0.3;  // distance between the wheel contact lines
  double wheel_radius_m = 0.06;
  double max_speed_m_s = 2.0;  // ground speed of a wheel at command 1
  double motor_time_constant_s = 0.1;
  double ride_height_m = 0.06;  // body origin above the ground
};

struct RoverState {
  RigidBodyState body;
  double wheel_left_rad_s = 0.0;
  double wheel_right_rad_s = 0.0;
};

class Rover final : public DynamicsModel {
 public:
  // throws std::invalid_argument naming the bad field
  explicit Rover(RoverParams params);

  void reset(const RigidBodyState& initial) override;
  void step(const ActuatorInput& input, const EnvironmentSample& env, const ExternalWrench& external,
            double dt_s) override;
  const KinematicSample& sample() const override { return sample_; }
  std::string_view name() const override { return params_.name; }
  int actuator_count() const override { return 2; }
  double ground_clearance_m() const override { return params_.ride_height_m; }

  const RoverParams& params() const { return params_; }
  const RoverState& state() const { return state_; }

 private:
  RoverParams params_;
  double wheel_max_rad_s_ = 0.0;
  RoverState state_;
  KinematicSample sample_;
  double lag_dt_s_ = -1.0;
  double decay_ = 0.0, mean_factor_ = 0.0;
};

}  // namespace hilsim::sim
