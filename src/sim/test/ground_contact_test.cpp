#include "sim/ground_contact.h"

#include <gtest/gtest.h>

#include <cstdio>

#include <cmath>

#include "common/config.h"
#include "sim/model_preset.h"
#include "sim/multirotor.h"

namespace hilsim::sim {
namespace {

GroundContactParams four_feet() {
  GroundContactParams p;
  p.points_body_m = {Vec3(0.1, 0.1, 0.2), Vec3(-0.1, 0.1, 0.2), Vec3(0.1, -0.1, 0.2), Vec3(-0.1, -0.1, 0.2)};
  p.stiffness_n_m = 1000.0;
  p.damping_n_s_m = 20.0;
  p.friction_coefficient = 0.5;
  p.viscous_friction_n_s_m = 0.0;
  p.slip_velocity_m_s = 0.01;
  return p;
}

TEST(GroundContact, SpringForceFromPenetration) {
  const GroundContact contact(four_feet());
  EXPECT_DOUBLE_EQ(contact.clearance_m(), 0.2);
  RigidBodyState x;
  x.p_ned_m = Vec3(0, 0, -0.2 + 0.003);  // 3 mm into the ground at z = 0
  const auto r = contact.evaluate(x, Mat3::Identity(), 0.0);
  EXPECT_TRUE(r.touching);
  EXPECT_NEAR(r.max_penetration_m, 0.003, 1e-12);
  EXPECT_NEAR(r.force_ned_n.z(), -4 * 1000.0 * 0.003, 1e-9);
  EXPECT_NEAR(r.force_ned_n.head<2>().norm(), 0.0, 1e-12);
  EXPECT_NEAR(r.torque_body_n_m.norm(), 0.0, 1e-12);  // symmetric feet
  // above the ground: nothing
  x.p_ned_m.z() = -0.25;
  const auto air = contact.evaluate(x, Mat3::Identity(), 0.0);
  EXPECT_FALSE(air.touching);
  EXPECT_EQ(air.force_ned_n, Vec3::Zero());
}

TEST(GroundContact, NeverPullsWhileLeaving) {
  const GroundContact contact(four_feet());
  RigidBodyState x;
  x.p_ned_m = Vec3(0, 0, -0.2 + 0.001);
  x.v_ned_m_s = Vec3(0, 0, -1.0);  // moving up fast: k d + c v < 0
  const auto r = contact.evaluate(x, Mat3::Identity(), 0.0);
  EXPECT_TRUE(r.touching);
  EXPECT_EQ(r.force_ned_n, Vec3::Zero());
}

TEST(GroundContact, FrictionOpposesSlidingAndIsBoundedByCoulomb) {
  const GroundContact contact(four_feet());
  RigidBodyState x;
  x.p_ned_m = Vec3(0, 0, -0.2 + 0.005);
  x.v_ned_m_s = Vec3(2.0, 0.0, 0.0);  // sliding north, well above the slip speed
  const auto r = contact.evaluate(x, Mat3::Identity(), 0.0);
  const double normal = 4 * 1000.0 * 0.005;
  EXPECT_NEAR(r.force_ned_n.x(), -0.5 * normal, 1e-9);
  EXPECT_NEAR(r.force_ned_n.y(), 0.0, 1e-12);
  // friction at the feet below the centre of mass pitches the nose down (sliding forward)
  EXPECT_LT(r.torque_body_n_m.y(), 0.0);
}

TEST(GroundContact, OffCentreContactMakesTorque) {
  GroundContactParams p = four_feet();
  p.points_body_m = {Vec3(0.0, 0.3, 0.2)};  // one foot on the right
  const GroundContact contact(p);
  RigidBodyState x;
  x.p_ned_m = Vec3(0, 0, -0.2 + 0.01);
  const auto r = contact.evaluate(x, Mat3::Identity(), 0.0);
  // an upward push on the right side rolls the body left: τx = y F_z = 0.3 * (-10) = -3
  EXPECT_NEAR(r.torque_body_n_m.x(), 0.3 * (-1000.0 * 0.01), 1e-9);
}

TEST(GroundContact, RejectsBadParameters) {
  GroundContactParams p = four_feet();
  p.stiffness_n_m = 0.0;
  EXPECT_THROW(GroundContact{p}, std::invalid_argument);
  p = four_feet();
  p.points_body_m.assign(GroundContactParams::kMaxPoints + 1, Vec3::Zero());
  EXPECT_THROW(GroundContact{p}, std::invalid_argument);
}

TEST(ContactReaction, ImpulseBecomesForceAlongNormal) {
  RigidBodyState x;
  x.p_ned_m = Vec3(0, 0, -5);
  ContactReport c;
  c.normal_ned = Vec3(-2, 0, 0);  // wall in front (north), pushing south; not unit
  c.point_ned_m = Vec3(0.3, 0.0, -5.1);  // ahead and a little above the centre
  c.normal_impulse_n_s = 0.5;
  c.interval_s = 0.01;
  ContactReactionParams params;
  params.stiffness_n_m = 1000;
  params.damping_n_s_m = 0;
  const ExternalWrench w = contact_reaction_wrench(c, x, params);
  EXPECT_TRUE(w.force_ned_n.isApprox(Vec3(-50.0, 0, 0)));
  // torque about the centre: r × F = (0.3, 0, -0.1) × (-50, 0, 0) = (0, 5, 0)
  EXPECT_TRUE(w.torque_body_n_m.isApprox(Vec3(0, 5.0, 0)));
}

TEST(ContactReaction, SpringDamperOnPenetrationAndApproachAndNoPull) {
  RigidBodyState x;
  x.v_ned_m_s = Vec3(1.0, 0, 0);  // flying north into the wall
  ContactReport c;
  c.normal_ned = Vec3(-1, 0, 0);
  c.point_ned_m = Vec3(0.2, 0, 0);
  c.penetration_m = 0.01;
  ContactReactionParams params;
  params.stiffness_n_m = 2000;
  params.damping_n_s_m = 30;
  EXPECT_TRUE(contact_reaction_wrench(c, x, params).force_ned_n.isApprox(Vec3(-(20.0 + 30.0), 0, 0)));
  // moving away quickly: the damper would pull, so the reaction is zero
  x.v_ned_m_s = Vec3(-2.0, 0, 0);
  EXPECT_EQ(contact_reaction_wrench(c, x, params).force_ned_n, Vec3::Zero());
  // a zero normal gives nothing
  c.normal_ned = Vec3::Zero();
  EXPECT_EQ(contact_reaction_wrench(c, x, params).force_ned_n, Vec3::Zero());
}

// ---- whole-vehicle behaviour on the ground (x500 preset) ----

Multirotor x500(Integrator integrator = Integrator::kRk4) {
  const ConfigNode root = ConfigNode::load_file(std::string(HILSIM_SOURCE_DIR) + "/models/presets/x500.yaml");
  MultirotorParams p = read_multirotor_params(root);
  p.integrator = integrator;
  return Multirotor(p);
}

class DropTest : public ::testing::TestWithParam<Integrator> {};

INSTANTIATE_TEST_SUITE_P(BothIntegrators, DropTest,
                         ::testing::Values(Integrator::kRk4, Integrator::kSemiImplicitEuler));

TEST_P(DropTest, DroppedFromHalfMetreSettlesWithoutSinking) {
  Multirotor m = x500(GetParam());
  RigidBodyState s;
  s.p_ned_m = Vec3(0, 0, -m.ground_clearance_m() - 0.5);
  m.reset(s);
  const ActuatorInput off;
  const EnvironmentSample env;
  double deepest = 0;
  for (int i = 0; i < 750; ++i) {  // 3 s at 250 Hz
    m.step(off, env, {}, 0.004);
    deepest = std::max(deepest, m.sample().state.p_ned_m.z() + m.ground_clearance_m());
  }
  const double penetration = m.sample().state.p_ned_m.z() + m.ground_clearance_m();
  EXPECT_TRUE(m.sample().on_ground);
  EXPECT_GT(penetration, 0.0);
  EXPECT_LT(penetration, 0.005);
  EXPECT_LT(deepest, 0.1);  // never went through the ground
  EXPECT_LT(m.sample().state.v_ned_m_s.norm(), 1e-3);
  // and stays: another 2 s change nothing
  const Vec3 p_settled = m.sample().state.p_ned_m;
  for (int i = 0; i < 500; ++i) m.step(off, env, {}, 0.004);
  EXPECT_LT((m.sample().state.p_ned_m - p_settled).norm(), 1e-4);
  EXPECT_NEAR(m.sample().a_ned_m_s2.norm(), 0.0, 1e-3);
}

TEST(GroundContactVehicle, AtRestWithMotorsOffNeitherDriftsNorSinks) {
  Multirotor m = x500();
  RigidBodyState s;
  // static penetration: m g / (4 k)
  const double static_pen = m.params().body.mass_kg * kStandardGravity / (4 * m.params().ground_contact.stiffness_n_m);
  s.p_ned_m = Vec3(5, -3, -m.ground_clearance_m() + static_pen);
  s.q_ned_body = Quat(Eigen::AngleAxisd(1.0, Vec3::UnitZ()));
  m.reset(s);
  const EnvironmentSample env;
  for (int i = 0; i < 2500; ++i) m.step(ActuatorInput{}, env, {}, 0.004);  // 10 s
  EXPECT_LT((m.sample().state.p_ned_m - s.p_ned_m).norm(), 1e-6);
  EXPECT_LT(m.sample().state.q_ned_body.angularDistance(s.q_ned_body), 1e-9);
  EXPECT_TRUE(m.sample().on_ground);
  // the accelerometer would read -g: the true acceleration is zero
  EXPECT_LT(m.sample().a_ned_m_s2.norm(), 1e-6);
}

// A vehicle resting on its feet in a steady wind (which pushes and pitches it)
// must come to rest: the angular rate, which a gyro reads, goes to zero.
// Regression: at 250 Hz the x500's feet damp its pitch faster than RK4 can
// follow (h * rate = 7), and the resting body fell into a numerical limit
// cycle with a steady 0.07 rad/s false pitch rate and no attitude change; an
// estimator took it for gyro bias and lost its position after takeoff.
class RestInWind : public ::testing::TestWithParam<std::tuple<const char*, Integrator>> {};

INSTANTIATE_TEST_SUITE_P(PresetsAndIntegrators, RestInWind,
                         ::testing::Combine(::testing::Values("x500", "iris", "hexa"),
                                            ::testing::Values(Integrator::kRk4, Integrator::kSemiImplicitEuler)));

TEST_P(RestInWind, AngularRateSettlesToZero) {
  const ConfigNode root =
      ConfigNode::load_file(std::string(HILSIM_SOURCE_DIR) + "/models/presets/" + std::get<0>(GetParam()) + ".yaml");
  MultirotorParams p = read_multirotor_params(root);
  p.integrator = std::get<1>(GetParam());
  Multirotor m(p);
  RigidBodyState s;
  s.p_ned_m = Vec3(0, 0, -m.ground_clearance_m());
  m.reset(s);
  EnvironmentSample env;
  env.wind_ned_m_s = Vec3(4.0, 1.5, 0.0);
  double late_max_rate = 0.0;
  for (int i = 0; i < 2500; ++i) {  // 10 s at 250 Hz
    m.step(ActuatorInput{}, env, {}, 0.004);
    if (i >= 1250) late_max_rate = std::max(late_max_rate, m.sample().state.omega_body_rad_s.norm());
  }
  std::printf("[rest in wind] %s: %d contact sub-steps, max |omega| over the last 5 s %.2e rad/s\n",
              std::get<0>(GetParam()), m.contact_substeps(), late_max_rate);
  EXPECT_TRUE(m.sample().on_ground);
  EXPECT_LT(late_max_rate, 1e-4);
  // the regularised Coulomb friction lets a steady side force creep the body
  // at F / (mu F_n / v_slip): millimetres per second, documented in ground_contact.h
  EXPECT_LT(m.sample().state.v_ned_m_s.norm(), 0.01);
}

TEST(GroundContact, RestingDampingRateMatchesASinglePointByHand) {
  // one foot straight below the centre of mass: the normal damper acts on the
  // vertical translation alone, c / m
  GroundContactParams c;
  c.points_body_m = {Vec3(0, 0, 0.1)};
  c.damping_n_s_m = 50.0;
  c.friction_coefficient = 0.0;
  c.viscous_friction_n_s_m = 0.0;
  const GroundContact contact(c);
  EXPECT_NEAR(contact.resting_damping_rate_s(2.0, Mat3::Identity() * 0.02, kStandardGravity), 25.0, 1e-9);
}

TEST(GroundContactVehicle, TakesOffFromRestAndLandsAgain) {
  Multirotor m = x500();
  RigidBodyState s;
  s.p_ned_m = Vec3(0, 0, -m.ground_clearance_m());
  m.reset(s);
  const EnvironmentSample env;
  for (int i = 0; i < 250; ++i) m.step(ActuatorInput{}, env, {}, 0.004);  // settle
  // full-ish throttle for 1 s: climbs
  ActuatorInput up;
  up.armed = true;
  for (int k = 0; k < 4; ++k) up.controls[k] = 0.9;
  for (int i = 0; i < 250; ++i) m.step(up, env, {}, 0.004);
  EXPECT_FALSE(m.sample().on_ground);
  EXPECT_LT(m.sample().state.p_ned_m.z(), -m.ground_clearance_m() - 1.0);
  EXPECT_LT(m.sample().state.q_ned_body.angularDistance(Quat::Identity()), 1e-3);
  // idle: falls back and comes to rest on the ground, not under it
  ActuatorInput idle;
  idle.armed = true;
  for (int i = 0; i < 1500; ++i) m.step(idle, env, {}, 0.004);
  EXPECT_TRUE(m.sample().on_ground);
  const double penetration = m.sample().state.p_ned_m.z() + m.ground_clearance_m();
  EXPECT_GT(penetration, 0.0);
  EXPECT_LT(penetration, 0.005);
}

}  // namespace
}  // namespace hilsim::sim
