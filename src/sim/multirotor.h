#pragma once
// Multirotor: a built-in DynamicsModel for any number of rotors in any
// geometry (quad, hexa, octo, coaxial, tilted).
//
// Per rotor i (position r_i and thrust axis a_i in body FRD, spin s_i):
//   speed command   ω_cmd = ω_min + (ω_max - ω_min) u_i   when armed, u_i in [0, 1]
//                   (or thrust-linearised, see MotorParams::thrust_model_factor)
//                   ω_cmd = 0                              when disarmed
//     (armed with u_i = 0 idles at ω_min, as an ESC does; PX4 sends all
//     zeros unless armed and about 0.001 at armed idle. A non-finite u_i is
//     read as 0, values outside [0, 1] are clamped.)
//   motor lag       first order towards ω_cmd with τ_up when speeding up and
//                   τ_down when slowing down; the exponential is exact and the
//                   integrator sees the speed at each stage time.
//   thrust          F_i = k_F ω_i² σ along a_i, σ = ρ / ρ_ref
//   reaction torque -s_i k_M F_i a_i, with s_i = +1 for a rotor turning
//                   counter-clockwise seen from above (its angular velocity
//                   points along a_i, i.e. up) and -1 for clockwise. The body
//                   feels the opposite of the torque that drives the rotor, so
//                   a CCW rotor pushes the body clockwise seen from above, which
//                   is a positive yaw (+z in FRD). Hence PX4 quad-X speeds up
//                   its CCW motors 1 and 2 (front-right, rear-left) to yaw right.
//   rotor drag      -c_rd ω_i σ v_perp,i at r_i, where v_perp,i is the rotor's
//                   air-relative velocity (v_body - wind + ω × r_i) with its
//                   component along a_i removed (the Gazebo motor model's
//                   "rotor drag").
// Body:
//   aerodynamic drag  -σ (c_lin ⊙ v_air + c_quad ⊙ |v_air| ⊙ v_air) in body axes
//                     and -σ c_ang ⊙ ω, with v_air = v - wind.
//   ground contact    GroundContact spring-dampers against env.ground_z_ned_m.
//                     While a contact point may touch, a step is split into
//                     n sub-steps with n = ceil(dt * rate / 1.5), rate being
//                     the contact's fastest damping mode at rest
//                     (GroundContact::resting_damping_rate_s): stiff feet stay
//                     inside the integrator's stability region, so a vehicle
//                     at rest has no numerical rocking that a gyro would see.
//                     In flight a step is one integrator step.
//   external wrench   added as given (force NED, torque body).
// Battery (off by default): open-circuit voltage V_oc = V_full - k Q_used
// (floored at V_empty), terminal voltage V = V_oc - R I, current
// I = I_idle + Σ k_M F_i ω_i / (η V) taken from the previous step. Motor speed
// commands scale by V / V_nominal, so thrust scales by (V / V_nominal)².
//
// Actuator channels: controls[i] drives rotors[i], in the autopilot's motor
// order (PX4: motor 1 is controls[0]).
// Units: SI; ω in rad/s. Model/state split: MultirotorParams is constant,
// MultirotorState changes each step. step() allocates nothing.
// Thread safety: none; one owner thread.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/dynamics_model.h"
#include "sim/ground_contact.h"
#include "sim/rigid_body.h"

namespace hilsim::sim {

struct RotorParams {
  static constexpr int kSpinCcw = 1;  // counter-clockwise seen from above
  static constexpr int kSpinCw = -1;  // clockwise seen from above
  Vec3 position_body_m = Vec3::Zero();
  Vec3 axis_body = Vec3(0, 0, -1);  // thrust direction (unit; up is -z in FRD)
  int spin = kSpinCcw;
};

struct MotorParams {
  double thrust_coefficient_n_s2 = 8.54858e-6;  // k_F: F = k_F ω²  (N per (rad/s)²)
  double moment_coefficient_m = 0.016;  // k_M: reaction torque per thrust (N m / N)
  double omega_min_rad_s = 150.0;  // armed, command 0
  double omega_max_rad_s = 1000.0;  // command 1
  double time_constant_up_s = 0.0125;
  double time_constant_down_s = 0.025;
  double rotor_drag_coefficient = 8.06e-5;  // c_rd: N per (rad/s · m/s)
  // ESC command law. Negative (default): speed linear in the command,
  // ω = ω_min + (ω_max − ω_min) u. In [0, 1]: thrust-linearising ESC with
  // PX4's THR_MDL_FAC form, F/F_max = (1 − f) u + f u², i.e.
  // ω = max(ω_min, ω_max sqrt((1 − f) u + f u²)) — f = 0 is thrust linear in
  // the command, as jMAVSim's and PX4's none_iris airframe assume.
  double thrust_model_factor = -1.0;
};

struct BodyDragParams {
  Vec3 linear_n_s_m = Vec3::Zero();  // per body axis, N per m/s
  Vec3 quadratic_n_s2_m2 = Vec3::Zero();  // per body axis, N per (m/s)²
  Vec3 angular_n_m_s_rad = Vec3::Zero();  // per body axis, N m per rad/s
};

struct BatteryParams {
  bool enabled = false;
  double voltage_full_v = 16.8;
  double voltage_nominal_v = 16.8;  // voltage at which k_F and ω_max hold
  double voltage_empty_v = 13.2;  // floor of the open-circuit voltage
  double voltage_drop_v_per_ah = 0.7;  // k: open-circuit drop per Ah drawn
  double internal_resistance_ohm = 0.02;
  double efficiency = 0.7;  // shaft power / electrical power
  double idle_current_a = 0.5;
};

struct MultirotorParams {
  static constexpr int kMaxRotors = 12;
  std::string name = "multirotor";
  RigidBodyParams body;
  std::vector<RotorParams> rotors;  // 1..kMaxRotors, in actuator channel order
  MotorParams motor;
  BodyDragParams drag;
  GroundContactParams ground_contact;
  BatteryParams battery;
  Integrator integrator = Integrator::kRk4;
  double reference_density_kg_m3 = 1.225;  // ρ_ref: density the coefficients hold at
};

struct MultirotorState {
  RigidBodyState body;
  std::array<double, MultirotorParams::kMaxRotors> rotor_omega_rad_s{};
  double battery_used_ah = 0.0;
  double battery_current_a = 0.0;
  double battery_voltage_v = 0.0;  // terminal voltage (V_full after reset)
};

class Multirotor final : public DynamicsModel {
 public:
  // throws std::invalid_argument naming the bad field
  explicit Multirotor(MultirotorParams params);

  void reset(const RigidBodyState& initial) override;
  void step(const ActuatorInput& input, const EnvironmentSample& env, const ExternalWrench& external,
            double dt_s) override;
  const KinematicSample& sample() const override { return sample_; }
  std::string_view name() const override { return params_.name; }
  int actuator_count() const override { return rotor_count_; }
  double ground_clearance_m() const override { return contact_.clearance_m(); }
  // a failed rotor stops at once and gives no thrust or torque (cleared by reset())
  bool set_actuator_failed(int channel, bool failed) override;
  bool rotor_failed(int channel) const { return (failed_rotors_ >> channel) & 1u; }
  // a weak rotor: its speed command times sqrt(scale), so thrust and drag
  // torque are `scale` of a healthy one's (cleared by reset())
  bool set_actuator_efficiency(int channel, double thrust_scale) override;

  const MultirotorParams& params() const { return params_; }
  const MultirotorState& state() const { return state_; }
  // replace the whole state (e.g. start in hover with rotors spinning);
  // sample() is refreshed with the rotors' speeds and a still-air standard environment
  void set_state(const MultirotorState& state);

  // rotor speed command before the battery's scaling
  double commanded_omega_rad_s(double u, bool armed) const;

  // total wrench at a state with given rotor speeds (what the integrator
  // sees); `contact` receives the ground contact evaluation when non-null
  Wrench wrench(const RigidBodyState& x, const std::array<double, MultirotorParams::kMaxRotors>& omega_rad_s,
                const EnvironmentSample& env, const ExternalWrench& external,
                GroundContactResult* contact = nullptr) const;

 private:
  struct RotorConst {
    Vec3 position_body_m;
    Vec3 axis_body;
    Vec3 torque_per_thrust_m;  // r × a - s k_M a
  };
  void refresh_sample(const EnvironmentSample& env, const ExternalWrench& external);

  MultirotorParams params_;
  std::uint32_t failed_rotors_ = 0;  // bit i: rotor i broken
  std::array<double, MultirotorParams::kMaxRotors> speed_factor_{};  // sqrt of each rotor's thrust scale
  RigidBody body_;
  GroundContact contact_;
  int rotor_count_ = 0;
  bool all_axes_up_ = true;  // every thrust axis is exactly -z (fast path)
  std::array<RotorConst, MultirotorParams::kMaxRotors> rotor_{};
  MultirotorState state_;
  KinematicSample sample_;
  // motor lag decay factors for the last dt (and its contact sub-step), kept
  // so exp() runs only when dt changes
  double lag_dt_s_ = -1.0;
  double decay_up_half_ = 0.0, decay_down_half_ = 0.0;
  double decay_up_sub_half_ = 0.0, decay_down_sub_half_ = 0.0;
  double contact_rate_s_ = 0.0;  // fastest resting contact damping mode (1/s)
  int contact_substeps_ = 1;  // sub-steps per step while a contact may touch

 public:
  // sub-steps a step of the last dt takes near the ground (1 in flight)
  int contact_substeps() const { return contact_substeps_; }
};

}  // namespace hilsim::sim
