#include "world/contact_reaction.h"

#include <gtest/gtest.h>

namespace hilsim::world {
namespace {

WorldContact wall_contact(double depth) {
  WorldContact c;
  c.point_ned_m = Vec3(0.3, 0, 0);
  c.normal_ned = Vec3(-1, 0, 0);
  c.depth_m = depth;
  c.obstacle_geom = 7;
  return c;
}

sim::CollisionShape shape_without_caps() {
  sim::CollisionShape s;
  s.reaction.stiffness_n_m = 1000;
  s.reaction.damping_n_s_m = 10;
  s.reaction.friction_coefficient = 0.5;
  s.reaction.tangential_damping_n_s_m = 1e6;
  return s;
}

TEST(ContactReaction, SpringDamperAlongTheNormalWithTorqueAtThePoint) {
  ContactReaction r(shape_without_caps(), 0.004);
  sim::RigidBodyState x;
  x.v_ned_m_s = Vec3(2, 0, 0);  // into the wall
  const WorldContact c = wall_contact(0.01);
  const sim::ExternalWrench w = r.evaluate(0, &c, 1, x);
  EXPECT_NEAR(w.force_ned_n.x(), -(1000 * 0.01 + 10 * 2), 1e-9);
  EXPECT_NEAR(w.force_ned_n.y(), 0, 1e-12);
  // the point is on the body x axis, the force along it: no torque
  EXPECT_NEAR(w.torque_body_n_m.norm(), 0, 1e-12);
  ASSERT_EQ(r.event_count(), 1);
  EXPECT_TRUE(r.events()[0].begin);
  EXPECT_NEAR(r.events()[0].approach_speed_m_s, 2.0, 1e-12);

  // moving away fast: the damper never pulls
  x.v_ned_m_s = Vec3(-5, 0, 0);
  EXPECT_NEAR(r.evaluate(1, &c, 1, x).force_ned_n.norm(), 0.0, 1e-12);
  // no contact: the episode ends with its impulse
  EXPECT_NEAR(r.evaluate(2, nullptr, 0, x).force_ned_n.norm(), 0.0, 1e-12);
  ASSERT_EQ(r.event_count(), 1);
  EXPECT_FALSE(r.events()[0].begin);
  EXPECT_NEAR(r.events()[0].impulse_n_s, 30 * 0.004, 1e-12);
  EXPECT_EQ(r.impacts(), 1u);
}

TEST(ContactReaction, FrictionOpposesSlidingAndIsBoundedByMu) {
  ContactReaction r(shape_without_caps(), 0.004);
  sim::RigidBodyState x;
  x.v_ned_m_s = Vec3(0, 3, 0);  // sliding east along the wall
  WorldContact c = wall_contact(0.02);
  c.point_ned_m = Vec3::Zero();
  const sim::ExternalWrench w = r.evaluate(0, &c, 1, x);
  EXPECT_NEAR(w.force_ned_n.x(), -20.0, 1e-9);
  EXPECT_NEAR(w.force_ned_n.y(), -0.5 * 20.0, 1e-9);
}

TEST(ContactReaction, AGeomPairsPointsShareItsStiffnessAndCapsKeepAnExplicitStepStable) {
  sim::CollisionShape s = shape_without_caps();
  ContactReaction r(s, 0.004);
  sim::RigidBodyState x;
  WorldContact two[2] = {wall_contact(0.01), wall_contact(0.01)};
  two[0].point_ned_m = Vec3(0.3, 0.1, 0);
  two[1].point_ned_m = Vec3(0.3, -0.1, 0);
  EXPECT_NEAR(r.evaluate(0, two, 2, x).force_ned_n.x(), -1000 * 0.01, 1e-9);

  // a 0.1 kg body cannot carry k = 1e6 N/m at 250 Hz: k is held at m / (4 dt^2)
  s.reaction.stiffness_n_m = 1e6;
  s.mass_kg = 0.1;
  s.inertia_body_kg_m2 = Mat3::Identity();
  ContactReaction capped(s, 0.004);
  WorldContact c = wall_contact(0.01);
  c.point_ned_m = Vec3::Zero();
  EXPECT_NEAR(capped.evaluate(0, &c, 1, x).force_ned_n.x(), -0.1 / (4 * 0.004 * 0.004) * 0.01, 1e-6);
}

}  // namespace
}  // namespace hilsim::world
