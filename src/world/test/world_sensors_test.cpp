#include "world/world_sensors.h"

#include <gtest/gtest.h>

#include <cmath>

#include "math/rotation.h"

namespace hilsim::world {
namespace {

std::string world_file(const std::string& name) { return std::string(HILSIM_SOURCE_DIR) + "/worlds/" + name; }

struct Rig {
  std::unique_ptr<World> world;
  std::unique_ptr<VehicleWorld> view;
  explicit Rig(WorldConfig c) {
    VehicleEntry e;
    e.name = "a";
    e.shape = sim::load_collision_shape("x500");
    world = std::make_unique<World>(c, std::vector<VehicleEntry>{e});
    view = world->make_view(0);
  }
};

sim::RigidBodyState at(const Vec3& p, double yaw_deg = 0) {
  sim::RigidBodyState x;
  x.p_ned_m = p;
  x.q_ned_body = quat_from_euler({0, 0, yaw_deg * kDegToRad});
  return x;
}

WorldConfig obstacles() {
  WorldConfig c;
  c.file = world_file("obstacles.xml");
  return c;
}

TEST(WorldSensors, ForwardRangefinderSeesTheWallAndTurnsWithTheVehicle) {
  Rig rig(obstacles());
  WorldSensorsConfig c;
  RangeBeamConfig b;
  b.noise_m = 0;
  b.rate_hz = 50;
  c.ranges.push_back(b);
  WorldSensors s(c, 250, *rig.world);
  // 10 m south of wall_north's face (24.8 m), facing north
  const auto& o = s.update(0, 0, at(Vec3(14.8, 0, -3)), *rig.view);
  ASSERT_TRUE(o.ranges[0].updated);
  ASSERT_TRUE(o.ranges[0].valid);
  EXPECT_NEAR(o.ranges[0].distance_m, 10.0, 1e-6);
  // facing south-west: nothing within 20 m
  EXPECT_FALSE(s.update(5, 0, at(Vec3(14.8, 0, -3), 225), *rig.view).ranges[0].valid);
  // a 50 Hz sensor fires on every 5th step of 250
  EXPECT_FALSE(s.update(6, 0, at(Vec3(14.8, 0, -3)), *rig.view).ranges[0].updated);
}

TEST(WorldSensors, AnUltrasoundConeFindsAPoleASingleRayMisses) {
  Rig rig(obstacles());
  WorldSensorsConfig c;
  RangeBeamConfig narrow;
  narrow.noise_m = 0;
  narrow.rate_hz = 250;
  narrow.direction_frd = Vec3(-1, 0, 0);  // facing south (the vehicle faces north)
  RangeBeamConfig cone = narrow;
  cone.cone_deg = 30;
  cone.rays = 32;
  cone.ultrasound = true;
  c.ranges = {narrow, cone};
  WorldSensors s(c, 250, *rig.world);
  // pole_2 at N = -15, E = 0 (radius 0.15); the vehicle 5 m north and 1 m east of it
  const auto& o = s.update(0, 0, at(Vec3(-10, 1, -4)), *rig.view);
  EXPECT_FALSE(o.ranges[0].valid) << "the single ray passes 1 m beside the pole";
  ASSERT_TRUE(o.ranges[1].valid) << "the 30 degree cone reaches 1.3 m aside at 5 m";
  EXPECT_NEAR(o.ranges[1].distance_m, 5.0, 0.25);
}

TEST(WorldSensors, LidarSectorsAndAreaEventsAndMicrophoneAndDetector) {
  WorldConfig wc = obstacles();
  AreaSpec a;
  a.name = "zone";
  a.center_ned_m = Vec3(0, 0, -3);
  a.size_m = Vec3(4, 4, 4);
  wc.areas.push_back(a);
  SoundSpec snd;
  snd.name = "beacon";
  snd.position_ned_m = Vec3(0, 10, -3);
  snd.power_w = 1.0;
  wc.sounds.push_back(snd);
  ObjectSpec mine;
  mine.name = "m1";
  mine.shape = ObjectSpec::Shape::kSphere;
  mine.size_m = Vec3(0.1, 0, 0);
  mine.position_ned_m = Vec3(1, 1, -0.1);
  mine.tag = "mine";
  mine.collide = false;
  wc.objects.push_back(mine);
  Rig rig(wc);
  WorldSensorsConfig c;
  c.lidar.enabled = true;
  c.lidar.beams = 72;
  c.lidar.noise_m = 0;
  c.lidar.rate_hz = 250;
  c.microphone.enabled = true;
  c.microphone.noise_fraction = 0;
  c.microphone.rate_hz = 250;
  c.areas.enabled = true;
  c.areas.rate_hz = 250;
  c.detector.enabled = true;
  c.detector.tag = "mine";
  c.detector.range_m = 4;
  c.detector.rate_hz = 250;
  WorldSensors s(c, 250, *rig.world);
  const auto& o = s.update(0, 0, at(Vec3(0, 0, -3)), *rig.view);
  // sector 36 looks straight ahead (north): wall_north's face at 24.8 m
  ASSERT_TRUE(o.lidar_updated);
  EXPECT_NEAR(o.lidar_m[36], 24.8, 0.05);
  // east (sector 54): wall_east's face at 19.8 m
  EXPECT_NEAR(o.lidar_m[54], 19.8, 0.05);
  EXPECT_TRUE(o.areas_updated);
  EXPECT_EQ(o.inside, 1u);
  EXPECT_EQ(o.entered, 1u);
  EXPECT_NEAR(o.sound_w_m2[0], 1.0 / (4 * kPi * 100.0), 1e-9);
  ASSERT_TRUE(o.detected);
  EXPECT_NEAR(o.detector_distance_m, std::sqrt(1 + 1 + 2.9 * 2.9), 1e-9);
  // out of the zone: one exit event, then none
  EXPECT_EQ(s.update(1, 0, at(Vec3(5, 0, -3)), *rig.view).left, 1u);
  EXPECT_EQ(s.update(2, 0, at(Vec3(5, 0, -3)), *rig.view).left, 0u);
  EXPECT_FALSE(s.outputs().detected);
}

TEST(WorldSensors, ALayeredLidarSeesWhatALevelScanPassesOver) {
  Rig rig(obstacles());
  WorldSensorsConfig c;
  c.lidar.enabled = true;
  c.lidar.beams = 72;
  c.lidar.noise_m = 0;
  c.lidar.rate_hz = 250;
  WorldSensors level(c, 250, *rig.world);
  c.lidar.layers = 16;
  c.lidar.vertical_fov_deg = 30;
  WorldSensors layered(c, 250, *rig.world);
  // 6 m above the floor, 10 m west of wall_east (4 m high): the level beam passes over it
  const auto x = at(Vec3(0, 10, -6));
  EXPECT_LT(level.update(0, 0, x, *rig.view).lidar_m[54], 0.0);
  const double d = layered.update(0, 0, x, *rig.view).lidar_m[54];
  ASSERT_GT(d, 0.0);
  EXPECT_NEAR(d, std::hypot(9.8, 2.0), 0.5) << "the lower layers reach the wall's top edge";
}

TEST(WorldSensors, ConfigErrorsNameTheKey) {
  const ConfigNode bad = ConfigNode::load_string("ranges:\n  - {rate_hz: 7}\n", "v.yaml");
  try {
    read_world_sensors_config(bad, 250);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("v.yaml:2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("whole multiple"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_world_sensors_config(ConfigNode::load_string("detector: {range_m: 2}\n", "v.yaml"), 250),
               ConfigError);
}

}  // namespace
}  // namespace hilsim::world
