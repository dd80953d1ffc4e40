#include "sim/multirotor.h"

#include <gtest/gtest.h>

#include <cmath>

#include "math/rotation.h"
#include "sim/model_preset.h"

namespace hilsim::sim {
namespace {

// x500 numbers from the PX4 parameter table, built here independently of the preset file
MultirotorParams x500_params() {
  MultirotorParams p;
  p.name = "x500-test";
  p.body.mass_kg = 2.064;
  p.body.inertia_body_kg_m2 = Vec3(0.02167, 0.02167, 0.04).asDiagonal();
  p.motor.thrust_coefficient_n_s2 = 8.54858e-6;
  p.motor.moment_coefficient_m = 0.016;
  p.motor.omega_min_rad_s = 150;
  p.motor.omega_max_rad_s = 1000;
  p.motor.time_constant_up_s = 0.0125;
  p.motor.time_constant_down_s = 0.025;
  p.motor.rotor_drag_coefficient = 8.06e-5;
  const double a = 0.174;
  // PX4 quad-X: M1 front-right CCW, M2 rear-left CCW, M3 front-left CW, M4 rear-right CW
  p.rotors = {{Vec3(a, a, 0), Vec3(0, 0, -1), RotorParams::kSpinCcw},
              {Vec3(-a, -a, 0), Vec3(0, 0, -1), RotorParams::kSpinCcw},
              {Vec3(a, -a, 0), Vec3(0, 0, -1), RotorParams::kSpinCw},
              {Vec3(-a, a, 0), Vec3(0, 0, -1), RotorParams::kSpinCw}};
  p.drag.quadratic_n_s2_m2 = Vec3(0.05, 0.05, 0.1);
  p.ground_contact.points_body_m = {Vec3(0.12, 0.12, 0.2), Vec3(-0.12, 0.12, 0.2), Vec3(0.12, -0.12, 0.2),
                                    Vec3(-0.12, -0.12, 0.2)};
  return p;
}

// m g = N k_F ω²  ->  ω_hover, and the command that asks for it
double hover_omega(const MultirotorParams& p) {
  return std::sqrt(p.body.mass_kg * kStandardGravity /
                   (static_cast<double>(p.rotors.size()) * p.motor.thrust_coefficient_n_s2));
}
double hover_command(const MultirotorParams& p) {
  return (hover_omega(p) - p.motor.omega_min_rad_s) / (p.motor.omega_max_rad_s - p.motor.omega_min_rad_s);
}

ActuatorInput all_motors(double u, int n = 4) {
  ActuatorInput in;
  in.armed = true;
  for (int i = 0; i < n; ++i) in.controls[static_cast<std::size_t>(i)] = u;
  return in;
}

// airborne at 10 m with every rotor at `omega`
void start_in_air(Multirotor& m, double omega) {
  MultirotorState s;
  s.body.p_ned_m = Vec3(0, 0, -10);
  for (int i = 0; i < m.actuator_count(); ++i) s.rotor_omega_rad_s[static_cast<std::size_t>(i)] = omega;
  m.set_state(s);
}

TEST(Multirotor, HoversAtTheAnalyticHoverCommand) {
  const MultirotorParams p = x500_params();
  Multirotor m(p);
  const double u = hover_command(p);
  EXPECT_NEAR(u, 0.7286, 1e-3);  // (sqrt(2.064 g / (4 k_F)) - 150) / 850
  start_in_air(m, hover_omega(p));
  const EnvironmentSample env;
  const ActuatorInput in = all_motors(u);
  for (int i = 0; i < 250; ++i) {  // 1 s at 250 Hz
    m.step(in, env, {}, 0.004);
    ASSERT_LT(std::abs(m.sample().a_ned_m_s2.z()), 0.01 * kStandardGravity) << "step " << i;
  }
  EXPECT_NEAR(m.sample().state.p_ned_m.z(), -10.0, 0.005);
  EXPECT_LT(m.sample().state.p_ned_m.head<2>().norm(), 1e-9);
  EXPECT_LT(m.sample().state.omega_body_rad_s.norm(), 1e-9);
  EXPECT_FALSE(m.sample().on_ground);
}

TEST(Multirotor, SemiImplicitEulerAlsoHovers) {
  MultirotorParams p = x500_params();
  p.integrator = Integrator::kSemiImplicitEuler;
  Multirotor m(p);
  start_in_air(m, hover_omega(p));
  for (int i = 0; i < 1000; ++i) m.step(all_motors(hover_command(p)), {}, {}, 0.001);
  EXPECT_NEAR(m.sample().state.p_ned_m.z(), -10.0, 0.005);
}

TEST(Multirotor, ReactionTorqueOfCcwRotorsYawsRight) {
  // a CCW rotor (seen from above) is driven CCW by its motor; the body feels the
  // opposite torque, clockwise seen from above: +z in FRD, a positive yaw
  const MultirotorParams p = x500_params();
  Multirotor m(p);
  const double w0 = hover_omega(p);
  std::array<double, MultirotorParams::kMaxRotors> w{};
  w = {w0 + 50, w0 + 50, w0, w0};  // the two CCW rotors (M1, M2) faster
  RigidBodyState x;
  x.p_ned_m = Vec3(0, 0, -10);
  const Wrench wr = m.wrench(x, w, {}, {});
  const double kf = p.motor.thrust_coefficient_n_s2;
  const double f_fast = kf * (w0 + 50) * (w0 + 50), f_slow = kf * w0 * w0;
  EXPECT_NEAR(wr.torque_body_n_m.z(), p.motor.moment_coefficient_m * 2 * (f_fast - f_slow), 1e-9);
  EXPECT_GT(wr.torque_body_n_m.z(), 0.0);
  // M1 and M2 sit diagonally opposite: no roll or pitch
  EXPECT_NEAR(wr.torque_body_n_m.x(), 0.0, 1e-12);
  EXPECT_NEAR(wr.torque_body_n_m.y(), 0.0, 1e-12);

  // the same through the actuator channels: after 0.5 s the body yaws right
  start_in_air(m, w0);
  ActuatorInput in = all_motors(hover_command(p));
  in.controls[0] += 0.05;
  in.controls[1] += 0.05;
  in.controls[2] -= 0.05;
  in.controls[3] -= 0.05;
  for (int i = 0; i < 125; ++i) m.step(in, {}, {}, 0.004);
  EXPECT_GT(m.sample().state.omega_body_rad_s.z(), 0.1);
  EXPECT_GT(euler_from_quat(m.sample().state.q_ned_body).yaw_rad, 0.01);
  EXPECT_LT(std::abs(m.sample().state.omega_body_rad_s.x()), 1e-6);
}

TEST(Multirotor, FrontRightMotorUpRollsLeftAndPitchesUp) {
  const MultirotorParams p = x500_params();
  Multirotor m(p);
  const double w0 = hover_omega(p);
  std::array<double, MultirotorParams::kMaxRotors> w{};
  w = {w0 + 40, w0, w0, w0};
  RigidBodyState x;
  x.p_ned_m = Vec3(0, 0, -10);
  const Wrench wr = m.wrench(x, w, {}, {});
  const double df = p.motor.thrust_coefficient_n_s2 * ((w0 + 40) * (w0 + 40) - w0 * w0);
  // r × F with r = (a, a, 0), F = (0, 0, -ΔF): τ = (-a ΔF, a ΔF, 0), plus the reaction torque
  EXPECT_NEAR(wr.torque_body_n_m.x(), -0.174 * df, 1e-9);
  EXPECT_NEAR(wr.torque_body_n_m.y(), 0.174 * df, 1e-9);
  EXPECT_NEAR(wr.torque_body_n_m.z(), p.motor.moment_coefficient_m * df, 1e-9);

  start_in_air(m, w0);
  ActuatorInput in = all_motors(hover_command(p));
  in.controls[0] += 0.05;
  for (int i = 0; i < 50; ++i) m.step(in, {}, {}, 0.004);
  const EulerAngles e = euler_from_quat(m.sample().state.q_ned_body);
  EXPECT_LT(e.roll_rad, -0.01);
  EXPECT_GT(e.pitch_rad, 0.01);
  EXPECT_NEAR(e.roll_rad, -e.pitch_rad, 3e-3);  // symmetric frame: about equal and opposite
}

TEST(Multirotor, MotorLagReaches63PercentAtTauUpAndIsSlowerDown) {
  MultirotorParams p = x500_params();
  Multirotor m(p);
  // spin up from rest to full command
  start_in_air(m, 0.0);
  const int n_up = 25;  // 25 * 0.5 ms = τ_up
  for (int i = 0; i < n_up; ++i) m.step(all_motors(1.0), {}, {}, 0.0005);
  EXPECT_NEAR(m.state().rotor_omega_rad_s[0] / 1000.0, 1.0 - std::exp(-1.0), 1e-9);

  // spin down from full to stop (disarmed) for τ_up: less than 63 % of the way
  start_in_air(m, 1000.0);
  for (int i = 0; i < n_up; ++i) m.step(ActuatorInput{}, {}, {}, 0.0005);
  const double fraction_down_at_tau_up = 1.0 - m.state().rotor_omega_rad_s[0] / 1000.0;
  EXPECT_LT(fraction_down_at_tau_up, 0.5);
  // and 63 % at τ_down
  for (int i = 0; i < n_up; ++i) m.step(ActuatorInput{}, {}, {}, 0.0005);
  EXPECT_NEAR(m.state().rotor_omega_rad_s[0] / 1000.0, std::exp(-1.0), 1e-9);
}

TEST(Multirotor, CommandMapArmingAndBadInputs) {
  const Multirotor m(x500_params());
  EXPECT_DOUBLE_EQ(m.commanded_omega_rad_s(0.0, false), 0.0);
  EXPECT_DOUBLE_EQ(m.commanded_omega_rad_s(0.8, false), 0.0);
  EXPECT_DOUBLE_EQ(m.commanded_omega_rad_s(0.0, true), 150.0);  // armed idle spin
  EXPECT_DOUBLE_EQ(m.commanded_omega_rad_s(0.001, true), 150.85);
  EXPECT_DOUBLE_EQ(m.commanded_omega_rad_s(1.0, true), 1000.0);
  EXPECT_DOUBLE_EQ(m.commanded_omega_rad_s(1.7, true), 1000.0);
  EXPECT_DOUBLE_EQ(m.commanded_omega_rad_s(-0.5, true), 150.0);
  EXPECT_DOUBLE_EQ(m.commanded_omega_rad_s(std::nan(""), true), 150.0);
}

TEST(Multirotor, RotorAndBodyDragOpposeAirRelativeVelocity) {
  const MultirotorParams p = x500_params();
  const Multirotor m(p);
  const double w0 = hover_omega(p);
  std::array<double, MultirotorParams::kMaxRotors> w{};
  w = {w0, w0, w0, w0};
  RigidBodyState x;
  x.p_ned_m = Vec3(0, 0, -10);
  EnvironmentSample env;
  env.wind_ned_m_s = Vec3(-5, 0, 0);  // 5 m/s wind from the north: air flows south past the body
  const Wrench wr = m.wrench(x, w, env, {});
  // air-relative velocity (5, 0, 0): rotor drag 4 c ω 5 plus quadratic 0.05 * 25
  const double expected = -(4 * p.motor.rotor_drag_coefficient * w0 * 5.0 + 0.05 * 25.0);
  EXPECT_NEAR(wr.force_ned_n.x(), expected, 1e-9);
  EXPECT_NEAR(wr.force_ned_n.y(), 0.0, 1e-12);
  // rotor drag acts in the rotor plane at the CoM height: no pitching moment here
  EXPECT_NEAR(wr.torque_body_n_m.y(), 0.0, 1e-9);
  // vertical airspeed is along the rotor axis: rotor drag ignores it, body drag does not
  env.wind_ned_m_s = Vec3(0, 0, -2);
  const Wrench up = m.wrench(x, w, env, {});
  EXPECT_NEAR(up.force_ned_n.z() - m.wrench(x, w, {}, {}).force_ned_n.z(), -0.1 * 4.0, 1e-9);
}

TEST(Multirotor, ThrustScalesWithAirDensity) {
  const MultirotorParams p = x500_params();
  const Multirotor m(p);
  std::array<double, MultirotorParams::kMaxRotors> w{};
  w = {600, 600, 600, 600};
  RigidBodyState x;
  x.p_ned_m = Vec3(0, 0, -10);
  EnvironmentSample thin;
  thin.air_density_kg_m3 = 0.6125;
  const double g_force = p.body.mass_kg * kStandardGravity;
  const double thrust_sea = g_force - m.wrench(x, w, {}, {}).force_ned_n.z();
  const double thrust_thin = g_force - m.wrench(x, w, thin, {}).force_ned_n.z();
  EXPECT_NEAR(thrust_sea, 4 * p.motor.thrust_coefficient_n_s2 * 600 * 600, 1e-9);
  EXPECT_NEAR(thrust_thin, 0.5 * thrust_sea, 1e-9);
}

TEST(Multirotor, ExternalWrenchIsApplied) {
  MultirotorParams p = x500_params();
  p.drag.quadratic_n_s2_m2 = Vec3::Zero();
  Multirotor m(p);
  start_in_air(m, 0.0);
  ExternalWrench push;
  push.force_ned_n = Vec3(2.064, 0, 0);
  m.step(ActuatorInput{}, {}, push, 0.004);
  EXPECT_NEAR(m.sample().a_ned_m_s2.x(), 1.0, 1e-9);
  EXPECT_NEAR(m.sample().a_ned_m_s2.z(), kStandardGravity, 1e-9);  // free fall, rotors stopped
}

TEST(Multirotor, BatterySagSlowsTheRotors) {
  MultirotorParams p = x500_params();
  p.battery.enabled = true;
  Multirotor m(p);
  start_in_air(m, hover_omega(p));
  MultirotorState s = m.state();
  s.battery_voltage_v = p.battery.voltage_full_v;
  m.set_state(s);
  const ActuatorInput in = all_motors(hover_command(p));
  double charge_ah = 0.0;
  for (int i = 0; i < 750; ++i) {  // 3 s
    charge_ah += m.state().battery_current_a * 0.004 / 3600.0;
    m.step(in, {}, {}, 0.004);
  }
  const MultirotorState& b = m.state();
  // hover draws a few hundred watts: ~20 A at 16 V
  EXPECT_GT(b.battery_current_a, 10.0);
  EXPECT_LT(b.battery_current_a, 40.0);
  EXPECT_NEAR(b.battery_used_ah, charge_ah, 1e-12);
  // V = V_full - k Q - R I
  EXPECT_NEAR(b.battery_voltage_v,
              p.battery.voltage_full_v - p.battery.voltage_drop_v_per_ah * b.battery_used_ah -
                  p.battery.internal_resistance_ohm * b.battery_current_a,
              1e-9);
  EXPECT_LT(b.battery_voltage_v, p.battery.voltage_full_v - 0.3);
  // rotor speed follows V / V_nominal, so the hover command no longer holds altitude
  EXPECT_NEAR(b.rotor_omega_rad_s[0] / hover_omega(p), b.battery_voltage_v / p.battery.voltage_nominal_v, 2e-3);
  EXPECT_GT(m.sample().state.p_ned_m.z(), -10.0 + 0.5);
  EXPECT_FALSE(m.sample().on_ground);
}

TEST(Multirotor, TiltedRotorThrustDirection) {
  MultirotorParams p = x500_params();
  p.rotors = {{Vec3(0, 0, 0), Vec3(1, 0, 0), RotorParams::kSpinCcw}};  // a pusher
  p.ground_contact.points_body_m.clear();
  const Multirotor m(p);
  std::array<double, MultirotorParams::kMaxRotors> w{};
  w[0] = 500;
  const Wrench wr = m.wrench(RigidBodyState{}, w, {}, {});
  const double f = p.motor.thrust_coefficient_n_s2 * 500 * 500;
  EXPECT_NEAR(wr.force_ned_n.x(), f, 1e-9);
  // CCW about the thrust axis -> reaction torque about -axis
  EXPECT_NEAR(wr.torque_body_n_m.x(), -p.motor.moment_coefficient_m * f, 1e-12);
}

TEST(Multirotor, RejectsBadParametersAndSteps) {
  MultirotorParams p = x500_params();
  p.rotors.clear();
  EXPECT_THROW(Multirotor{p}, std::invalid_argument);
  p = x500_params();
  p.motor.omega_max_rad_s = 100;  // below omega_min
  EXPECT_THROW(Multirotor{p}, std::invalid_argument);
  p = x500_params();
  p.rotors[2].spin = 0;
  EXPECT_THROW(Multirotor{p}, std::invalid_argument);
  Multirotor m(x500_params());
  EXPECT_THROW(m.step(ActuatorInput{}, {}, {}, 0.0), std::invalid_argument);
  EXPECT_THROW(m.step(ActuatorInput{}, {}, {}, std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace hilsim::sim

namespace hilsim::sim {
namespace {

// an x500 at 10 m with every motor at 0.73 (about hover), for the fault tests
struct HoveringX500 {
  Multirotor m{
      read_multirotor_params(hilsim::ConfigNode::load_file(find_model_preset("x500", default_model_search_path())))};
  RigidBodyState x;
  ActuatorInput u;
  HoveringX500() {
    x.p_ned_m = Vec3(0, 0, -10);
    m.reset(x);
    u.armed = true;
    for (int i = 0; i < 4; ++i) u.controls[static_cast<std::size_t>(i)] = 0.73;
  }
};

TEST(Multirotor, AFailedRotorStopsAndStaysStoppedUntilReset) {
  HoveringX500 h;
  Multirotor& m = h.m;
  const RigidBodyState& x = h.x;
  const ActuatorInput& u = h.u;
  for (int k = 0; k < 50; ++k) m.step(u, EnvironmentSample{}, {}, 0.004);
  ASSERT_GT(m.state().rotor_omega_rad_s[1], 700.0);
  EXPECT_TRUE(m.set_actuator_failed(1, true));
  EXPECT_FALSE(m.set_actuator_failed(7, true)) << "an x500 has four rotors";
  for (int k = 0; k < 50; ++k) m.step(u, EnvironmentSample{}, {}, 0.004);
  EXPECT_EQ(m.state().rotor_omega_rad_s[1], 0.0);
  EXPECT_GT(m.state().rotor_omega_rad_s[0], 700.0);
  // a quad with a rotor gone rolls/pitches away
  EXPECT_GT(m.state().body.omega_body_rad_s.norm(), 1.0);
  m.reset(x);
  EXPECT_FALSE(m.rotor_failed(1));
}

TEST(Multirotor, AWeakRotorGivesItsShareOfThrust) {
  HoveringX500 h;
  Multirotor& m = h.m;
  const RigidBodyState& x = h.x;
  const ActuatorInput& u = h.u;
  EXPECT_FALSE(m.set_actuator_efficiency(4, 0.5)) << "an x500 has four rotors";
  EXPECT_FALSE(m.set_actuator_efficiency(0, 1.5));
  EXPECT_TRUE(m.set_actuator_efficiency(2, 0.64));
  for (int k = 0; k < 200; ++k) m.step(u, EnvironmentSample{}, {}, 0.004);
  const auto& w = m.state().rotor_omega_rad_s;
  // thrust ~ omega^2: 64 % of the thrust is 80 % of the speed
  EXPECT_NEAR(w[2] / w[0], 0.8, 1e-3);
  EXPECT_NEAR(w[1] / w[0], 1.0, 1e-9);
  m.reset(x);
  for (int k = 0; k < 200; ++k) m.step(u, EnvironmentSample{}, {}, 0.004);
  EXPECT_NEAR(m.state().rotor_omega_rad_s[2] / m.state().rotor_omega_rad_s[0], 1.0, 1e-9) << "reset repairs it";
}

}  // namespace
}  // namespace hilsim::sim
