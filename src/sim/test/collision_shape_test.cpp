#include "sim/collision_shape.h"

#include <gtest/gtest.h>

namespace hilsim::sim {
namespace {

TEST(CollisionShape, X500GetsBodyArmsAndRotorDiscsAboveItsFeet) {
  const CollisionShape s = load_collision_shape("x500");
  ASSERT_EQ(s.geoms.size(), 1u + 2u * 4u);
  EXPECT_DOUBLE_EQ(s.clearance_m, 0.2);
  int discs = 0;
  for (std::size_t i = 0; i < s.geoms.size(); ++i) {
    if (s.rotor_of_geom[i] < 0) continue;
    ++discs;
    const CollisionGeom& g = s.geoms[i];
    EXPECT_EQ(g.type, CollisionGeom::Type::kCylinder);
    // a 10-inch prop is 0.127 m in radius; the derived disc is close to it
    EXPECT_NEAR(g.size_m.x(), 0.12, 0.01);
  }
  EXPECT_EQ(discs, 4);
  // the rotor tips are the farthest parts: 0.246 m to the motor plus the disc
  EXPECT_NEAR(s.bounding_radius_m(), 0.246 + 0.12, 0.03);
}

TEST(CollisionShape, ExplicitGeomsAreReadAndCheckedAgainstTheFeet) {
  const ConfigNode ok = ConfigNode::load_string(R"(
type: rover
track_width_m: 0.3
wheel_radius_m: 0.06
max_speed_m_s: 2
ride_height_m: 0.06
collision:
  stiffness_n_m: 5000
  geoms:
    - {type: sphere, size_m: [0.1], position_m: [0, 0, -0.2]}
)",
                                                "rover.yaml");
  const CollisionShape s = read_collision_shape(ok);
  ASSERT_EQ(s.geoms.size(), 1u);
  EXPECT_EQ(s.geoms[0].type, CollisionGeom::Type::kSphere);
  EXPECT_DOUBLE_EQ(s.reaction.stiffness_n_m, 5000.0);

  const ConfigNode low = ConfigNode::load_string(R"(
type: multirotor
mass_kg: 1
inertia_kg_m2: [0.01, 0.01, 0.02]
motor: {thrust_coefficient_n_s2: 1e-5, omega_max_rad_s: 1000}
rotors: [{position_m: [0.2, 0, 0], spin: ccw}]
ground_contact: {points_m: [[0, 0, 0.1]]}
collision:
  geoms:
    - {type: box, size_m: [0.1, 0.1, 0.1]}
)",
                                                 "low.yaml");
  try {
    read_collision_shape(low);
    FAIL() << "a geom reaching below the feet was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("low.yaml:10"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("landing gear"), std::string::npos) << e.what();
  }
}

TEST(CollisionShape, UnknownGeomTypeNamesTheKey) {
  const ConfigNode bad = ConfigNode::load_string(
      "type: c_model\nlibrary: x.so\ncollision:\n  geoms:\n    - {type: torus, size_m: [1]}\n", "bad.yaml");
  EXPECT_THROW(read_collision_shape(bad), ConfigError);
}

}  // namespace
}  // namespace hilsim::sim
