#include "world/world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "math/rotation.h"
#include "world/test/world_test_support.h"

namespace hilsim::world {
namespace {

using test_support::world_file;
using test_support::x500_at;

WorldConfig config_for(const std::string& file) {
  WorldConfig c;
  c.file = world_file(file);
  return c;
}

TEST(World, GroundIsTheFloorOrWhatStandsOnIt) {
  const World w(config_for("obstacles.xml"), {x500_at("a", Vec3(0, 0, -5))});
  auto view = w.make_view(0);
  EXPECT_NEAR(view->ground_z_ned_m(0, 0), 0.0, 1e-9);
  // the platform: 1.5 m high at 8 m south, 15 m east
  EXPECT_NEAR(view->ground_z_ned_m(-8, 15), -1.5, 1e-9);
  // below a point under the building's roof edge the first surface is the floor
  EXPECT_NEAR(view->ground_z_below_ned_m(Vec3(-8, 15, -1.0)), 0.0, 1e-9);
  EXPECT_NEAR(view->ground_z_below_ned_m(Vec3(-8, 15, -3.0)), -1.5, 1e-9);
  // the vehicle's own geoms are never its ground
  view->set_vehicle_state(0, sim::RigidBodyState{Vec3(0, 0, -5), Vec3::Zero(), Quat::Identity(), Vec3::Zero()});
  EXPECT_NEAR(view->ground_z_below_ned_m(Vec3(0, 0, -5.1)), 0.0, 1e-9);
  EXPECT_EQ(w.geom_label(view->last_hit_geom()), "floor");
}

TEST(World, VehicleInAWallHasContactsPushingItOut) {
  const World w(config_for("obstacles.xml"), {x500_at("a", Vec3(0, 0, -5))});
  auto view = w.make_view(0);
  // wall_north spans north 24.8..25.2 m, 0..6 m up; put the front rotor tips into it
  sim::RigidBodyState x;
  x.p_ned_m = Vec3(24.55, 0, -3);
  view->set_time(0);
  view->set_vehicle_state(0, x);
  ASSERT_GT(view->collide(), 0);
  for (int i = 0; i < view->contact_count(); ++i) {
    const WorldContact& c = view->contacts()[i];
    EXPECT_EQ(w.geom_label(c.obstacle_geom), "wall_north");
    EXPECT_NEAR(c.normal_ned.x(), -1.0, 1e-4) << "the wall pushes south";
    EXPECT_GT(c.depth_m, 0.0);
    EXPECT_LT(c.depth_m, 0.2);
  }
  // clear of the wall: nothing
  x.p_ned_m = Vec3(23.5, 0, -3);
  view->set_vehicle_state(0, x);
  EXPECT_EQ(view->collide(), 0);
  // standing on its feet on the floor: the geoms stay clear of it
  x.p_ned_m = Vec3(0, 0, -0.2);
  view->set_vehicle_state(0, x);
  EXPECT_EQ(view->collide(), 0);
  // lying on its back: the rotor discs are in the floor
  x.p_ned_m = Vec3(0, 0, -0.02);
  x.q_ned_body = quat_from_euler({kPi, 0, 0});
  view->set_vehicle_state(0, x);
  ASSERT_GT(view->collide(), 0);
  EXPECT_NEAR(view->contacts()[0].normal_ned.z(), -1.0, 1e-4) << "the floor pushes up";
}

TEST(World, MissingOrMalformedWorldFilesAreNamed) {
  WorldConfig c;
  c.file = "/nonexistent/world.xml";
  try {
    World w(c, {});
    FAIL();
  } catch (const WorldError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/world.xml"), std::string::npos) << e.what();
  }
  const std::string bad = testing::TempDir() + "/bad_world.xml";
  std::ofstream(bad) << "<mujoco><worldbody><geom type=\"box\" size=\"1 1\"/></worldbody></mujoco>\n";
  c.file = bad;
  try {
    World w(c, {});
    FAIL();
  } catch (const WorldError& e) {
    EXPECT_NE(std::string(e.what()).find("bad_world.xml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("MuJoCo"), std::string::npos) << e.what();
  }
}

TEST(World, ScenarioObjectsArePlacedAndMoveOnSimTime) {
  WorldConfig c = config_for("flat.xml");
  ObjectSpec box;
  box.name = "crate";
  box.size_m = Vec3(2, 2, 1);
  box.position_ned_m = Vec3(5, 0, -0.5);
  c.objects.push_back(box);
  ObjectSpec car;
  car.name = "car";
  car.size_m = Vec3(4, 2, 1.5);
  car.position_ned_m = Vec3(0, 0, -0.75);
  car.motion.type = ObjectMotion::Type::kPath;
  car.motion.waypoints_ned_m = {Vec3(0, 20, -0.75), Vec3(10, 20, -0.75), Vec3(10, 30, -0.75)};
  car.motion.speed_m_s = 2.0;
  car.motion.loop = true;
  c.objects.push_back(car);
  const World w(c, {x500_at("a", Vec3(0, 0, -5))});
  auto view = w.make_view(0);
  EXPECT_NEAR(view->ground_z_ned_m(5, 0), -1.0, 1e-9);  // the crate's top
  EXPECT_EQ(w.geom_label(view->last_hit_geom()), "crate");

  // 7 s at 2 m/s: 14 m along the path, 4 m up the second leg
  view->set_time(s_to_ns(7.0));
  const PoseStamp p = w.object_pose(1, s_to_ns(7.0));
  EXPECT_NEAR((p.p_ned_m - Vec3(10, 24, -0.75)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((p.v_ned_m_s - Vec3(0, 2, 0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(view->ground_z_ned_m(10, 24), -1.5, 1e-9) << "rays see the car where it is now";
  EXPECT_NEAR(view->ground_z_ned_m(0, 20), 0.0, 1e-9) << "and not where it started";
  // a second world, the same instant: the same place, bit for bit
  const World w2(c, {x500_at("a", Vec3(0, 0, -5))});
  const PoseStamp p2 = w2.object_pose(1, s_to_ns(7.0));
  EXPECT_EQ(p.p_ned_m, p2.p_ned_m);
  // closing leg back to the start: length 10 + 10 + sqrt(200)
  const double loop_s = (20.0 + std::sqrt(200.0)) / 2.0;
  EXPECT_NEAR((w.object_pose(1, s_to_ns(loop_s)).p_ned_m - Vec3(0, 20, -0.75)).norm(), 0.0, 1e-6);
}

TEST(World, SoundFallsWithDistanceSquaredAndBehindAWall) {
  WorldConfig c = config_for("obstacles.xml");
  SoundSpec s;
  s.name = "siren";
  s.position_ned_m = Vec3(30, 0, -3);  // north of wall_north
  s.power_w = 0.01;
  s.occlusion_factor = 0.1;
  c.sounds.push_back(s);
  SoundSpec open = s;
  open.name = "open";
  open.position_ned_m = Vec3(0, 0, -10);
  c.sounds.push_back(open);
  const World w(c, {x500_at("a", Vec3(0, 0, -5))});
  auto view = w.make_view(0);
  const double i1 = view->sound_intensity_w_m2(1, Vec3(0, 3, -10));
  const double i2 = view->sound_intensity_w_m2(1, Vec3(0, 3 * std::sqrt(2.0), -10));
  EXPECT_NEAR(i1, 0.01 / (4 * kPi * 9), 1e-12);
  EXPECT_NEAR(i2 / i1, 0.5, 1e-9);
  // siren at 5 m: over the wall (8 m up) it is heard in full, through it a tenth
  const double over = view->sound_intensity_w_m2(0, Vec3(30, 0, -8) + Vec3(-3, 0, 0) * 0 + Vec3(0, 4, 0));
  EXPECT_NEAR(over, 0.01 / (4 * kPi * (25.0 + 16.0)), 1e-9);
  const double through = view->sound_intensity_w_m2(0, Vec3(20, 0, -3));
  EXPECT_NEAR(through, 0.1 * 0.01 / (4 * kPi * 100.0), 1e-12);
}

TEST(World, AreasAndTaggedObjects) {
  WorldConfig c = config_for("flat.xml");
  AreaSpec a;
  a.name = "pad";
  a.center_ned_m = Vec3(10, 0, -1);
  a.size_m = Vec3(4, 4, 2);
  c.areas.push_back(a);
  ObjectSpec mine;
  mine.name = "mine_1";
  mine.shape = ObjectSpec::Shape::kCylinder;
  mine.size_m = Vec3(0.15, 0, 0.08);
  mine.position_ned_m = Vec3(3, 4, -0.04);
  mine.tag = "mine";
  c.objects.push_back(mine);
  const World w(c, {x500_at("a", Vec3(0, 0, -5))});
  auto view = w.make_view(0);
  EXPECT_TRUE(view->inside_area(0, Vec3(11.9, -1.9, -0.1)));
  EXPECT_FALSE(view->inside_area(0, Vec3(12.1, 0, -1)));
  EXPECT_FALSE(view->inside_area(0, Vec3(10, 0, -2.5)));
  ASSERT_TRUE(view->nearest_tagged_m("mine", Vec3(0, 0, -0.04)).has_value());
  EXPECT_NEAR(*view->nearest_tagged_m("mine", Vec3(0, 0, -0.04)), 5.0, 1e-9);
  EXPECT_FALSE(view->nearest_tagged_m("gold", Vec3::Zero()).has_value());
}

TEST(World, TerrainHeightFieldFromAPng) {
  WorldConfig c = config_for("flat.xml");
  c.terrain.heightmap = world_file("slope.png");
  c.terrain.size_x_m = 40;
  c.terrain.size_y_m = 40;
  c.terrain.height_m = 4;
  const World w(c, {x500_at("a", Vec3(0, 0, -5))});
  auto view = w.make_view(0);
  // the image's top row is the north edge: 4 m high at +20 m, 0 at -20 m
  EXPECT_NEAR(view->ground_z_ned_m(-19.9, 0), -0.02, 0.03);
  EXPECT_NEAR(view->ground_z_ned_m(0, 5), -2.0, 0.03);
  EXPECT_NEAR(view->ground_z_ned_m(10, -5), -3.0, 0.03);
  // a sloped ray hits the slope too
  const auto r = view->raycast(Vec3(0, 0, -10), Vec3(0, 0, 1), 50);
  ASSERT_TRUE(r.has_value());
  EXPECT_NEAR(*r, 8.0, 0.03);
}

TEST(World, OtherVehiclesCollideOnlyWhenAsked) {
  WorldConfig c = config_for("flat.xml");
  const std::vector<VehicleEntry> two = {x500_at("a", Vec3(0, 0, -5)), x500_at("b", Vec3(0, 0.5, -5))};
  {
    const World w(c, two);
    auto a = w.make_view(0);
    a->set_vehicle_state(0, sim::RigidBodyState{Vec3(0, 0, -5), Vec3::Zero(), Quat::Identity(), Vec3::Zero()});
    EXPECT_EQ(a->collide(), 0);
  }
  c.vehicle_collisions = true;
  const World w(c, two);
  auto a = w.make_view(0);
  auto b = w.make_view(1);
  b->set_vehicle_state(0, sim::RigidBodyState{Vec3(0, 0.5, -5), Vec3(0, -1, 0), Quat::Identity(), Vec3::Zero()});
  a->set_time(0);
  a->set_vehicle_state(0, sim::RigidBodyState{Vec3(0, 0, -5), Vec3::Zero(), Quat::Identity(), Vec3::Zero()});
  ASSERT_GT(a->collide(), 0);
  EXPECT_EQ(w.geom_label(a->contacts()[0].obstacle_geom), "vehicle b");
  EXPECT_LT(a->contacts()[0].normal_ned.y(), -0.5) << "b, east of a, pushes it west";
  EXPECT_NEAR(a->contacts()[0].obstacle_velocity_ned_m_s.y(), -1.0, 1e-9);
}

}  // namespace
}  // namespace hilsim::world

namespace hilsim::world {
namespace {

// a unit cube as a binary STL, written by the test
std::string write_cube_stl() {
  const std::string path = testing::TempDir() + "/cube.stl";
  std::ofstream out(path, std::ios::binary);
  const float v[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  const int f[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                        {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  const char header[80] = {};
  out.write(header, 80);
  const std::uint32_t n = 12;
  out.write(reinterpret_cast<const char*>(&n), 4);
  for (const auto& t : f) {
    const float normal[3] = {0, 0, 0};
    out.write(reinterpret_cast<const char*>(normal), 12);
    for (int k : t) out.write(reinterpret_cast<const char*>(v[k]), 12);
    const std::uint16_t attr = 0;
    out.write(reinterpret_cast<const char*>(&attr), 2);
  }
  return path;
}

TEST(World, MeshObjectsFromAnStlFileAreSolidAndScaled) {
  WorldConfig c = config_for("flat.xml");
  ObjectSpec m;
  m.name = "block";
  m.shape = ObjectSpec::Shape::kMesh;
  m.mesh_file = write_cube_stl();
  m.mesh_scale = 2.0;  // a 2 m cube, its corner at the object's origin, z up
  m.position_ned_m = Vec3(10, 10, 0);
  c.objects.push_back(m);
  const World w(c, {x500_at("a", Vec3(0, 0, -5))});
  auto view = w.make_view(0);
  // the cube spans north 10..12 (FLU y is west: east 8..10), 2 m high
  EXPECT_NEAR(view->ground_z_ned_m(11, 9), -2.0, 1e-6);
  EXPECT_EQ(w.geom_label(view->last_hit_geom()), "block");
  EXPECT_NEAR(view->ground_z_ned_m(11, 11), 0.0, 1e-6);
  // a vehicle in it has contacts
  view->set_vehicle_state(0, sim::RigidBodyState{Vec3(11, 9, -1.2), Vec3::Zero(), Quat::Identity(), Vec3::Zero()});
  EXPECT_GT(view->collide(), 0);
}

}  // namespace
}  // namespace hilsim::world
