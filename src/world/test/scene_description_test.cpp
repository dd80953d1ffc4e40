#include "world/scene_description.h"

#include <gtest/gtest.h>

#include <string>

#include "world/test/world_test_support.h"

namespace hilsim::world {
namespace {

using test_support::world_file;
using test_support::x500_at;

const SceneGeom* find(const SceneDescription& d, const std::string& name) {
  for (const SceneGeom& g : d.geoms)
    if (g.name == name) return &g;
  return nullptr;
}

// the landing field as its MJCF writes it: pad texture, crate pose, colours
TEST(SceneDescription, LandingFieldAsTheWorldFileWritesIt) {
  WorldConfig c;
  c.file = world_file("landing.xml");
  const World w(c, {x500_at("a", Vec3(0, 0, -5)), x500_at("b", Vec3(3, 0, -5))});
  const SceneDescription d = describe(w);
  for (const SceneGeom& g : d.geoms) EXPECT_EQ(g.name.rfind("vehicle", 0), std::string::npos) << g.name;

  const SceneGeom* floor = find(d, "floor");
  ASSERT_NE(floor, nullptr);
  EXPECT_EQ(floor->type, SceneGeom::Type::kPlane);
  EXPECT_NEAR(floor->size[0], 500.0, 1e-9);
  ASSERT_GE(floor->texture, 0);
  EXPECT_FLOAT_EQ(floor->texrepeat[0], 100.0f);

  const SceneGeom* pad = find(d, "pad");
  ASSERT_NE(pad, nullptr);
  EXPECT_FALSE(pad->collides);
  EXPECT_NEAR(pad->pos[2], 0.002, 1e-9);
  ASSERT_GE(pad->texture, 0);
  ASSERT_LT(pad->texture, static_cast<int>(d.textures.size()));
  const SceneTexture& t = d.textures[static_cast<std::size_t>(pad->texture)];
  ASSERT_GT(t.width, 0);
  EXPECT_EQ(t.rgb.size(), static_cast<std::size_t>(t.width * t.height * 3));
  // the pad's centre is black and its outer band is black: the middle pixel is dark
  const std::size_t mid = (static_cast<std::size_t>(t.height / 2) * t.width + t.width / 2) * 3;
  EXPECT_LT(t.rgb[mid], 60);

  // crate_2: 0.6 x 0.3 x 0.3 half extents at (-5, -6, 0.3) turned 20 deg about z
  const SceneGeom* crate = find(d, "crate_2");
  ASSERT_NE(crate, nullptr);
  EXPECT_EQ(crate->type, SceneGeom::Type::kBox);
  EXPECT_NEAR(crate->size[0], 0.6, 1e-9);
  EXPECT_NEAR(crate->pos[0], -5.0, 1e-9);
  EXPECT_NEAR(crate->pos[1], -6.0, 1e-9);
  EXPECT_NEAR(crate->quat[0], std::cos(10.0 * kDegToRad), 1e-6);
  EXPECT_NEAR(crate->quat[3], std::sin(10.0 * kDegToRad), 1e-6);
  EXPECT_NEAR(crate->rgba[0], 0.6f, 1e-6);
}

// scenario objects: their geoms in the body frame and marked with the object
TEST(SceneDescription, ObjectsAndTerrainAreDescribed) {
  WorldConfig c;
  c.file = world_file("flat.xml");
  ObjectSpec car;
  car.name = "car";
  car.size_m = Vec3(4, 2, 1.5);
  car.position_ned_m = Vec3(10, 20, -0.75);
  car.rgba = {0.9, 0.1, 0.1, 1.0};
  car.driven = true;
  c.objects.push_back(car);
  c.terrain.heightmap = world_file("slope.png");
  c.terrain.size_x_m = 40;
  c.terrain.size_y_m = 40;
  c.terrain.height_m = 4;
  const World w(c, {x500_at("a", Vec3(0, 0, -5))});
  const SceneDescription d = describe(w);
  const SceneGeom* g = find(d, "car");
  ASSERT_NE(g, nullptr);
  EXPECT_EQ(g->object, 0);
  EXPECT_NEAR(g->pos[0], 0.0, 1e-9) << "in the object's own frame";
  EXPECT_NEAR(g->size[0] * 2, 4.0, 1e-6);  // half extents; NED north is ENU y: 4 m long along x of the body
  EXPECT_NEAR(g->rgba[0], 0.9f, 1e-6);
  bool terrain = false;
  for (const SceneGeom& s : d.geoms)
    if (s.type == SceneGeom::Type::kHfield) {
      terrain = true;
      ASSERT_GE(s.hfield, 0);
      const SceneHfield& h = d.hfields[static_cast<std::size_t>(s.hfield)];
      EXPECT_EQ(h.heights.size(), static_cast<std::size_t>(h.nrow * h.ncol));
      EXPECT_NEAR(h.size[2], 4.0, 1e-9);
    }
  EXPECT_TRUE(terrain);
}

}  // namespace
}  // namespace hilsim::world
