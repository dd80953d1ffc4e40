// Rendering a known scene with Mesa on the CPU (no display, no GPU): pixels
// where the camera model says, depth in metres, the same frame twice.
#include "render/renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <string>

#include "math/rotation.h"

namespace hilsim::render {
namespace {

world::VehicleEntry probe_at(const Vec3& p) {
  world::VehicleEntry e;
  e.name = "probe";
  e.shape = sim::load_collision_shape("x500");
  e.initial.p_ned_m = p;
  return e;
}

struct Scene {
  std::unique_ptr<world::World> world;
  std::unique_ptr<GlContext> gl;
  std::unique_ptr<SceneRenderer> renderer;
  explicit Scene(world::WorldConfig c, const Vec3& vehicle_at = Vec3(0, 0, -5)) {
    world = std::make_unique<world::World>(c, std::vector<world::VehicleEntry>{probe_at(vehicle_at)});
    gl = std::make_unique<GlContext>();
    renderer = std::make_unique<SceneRenderer>(*world, 640, 480);
  }
};

world::WorldConfig flat_with_red_box() {
  world::WorldConfig c;
  c.file = std::string(HILSIM_SOURCE_DIR) + "/worlds/flat.xml";
  world::ObjectSpec box;
  box.name = "red";
  box.size_m = Vec3(0.4, 0.4, 0.4);
  box.position_ned_m = Vec3(2.0, 1.5, -0.2);  // 2 m north, 1.5 m east of the vehicle's foot point
  box.rgba = {1, 0, 0, 1};
  c.objects.push_back(box);
  return c;
}

TEST(Renderer, ARedBoxAppearsWhereTheCameraModelProjectsIt) {
  Scene s(flat_with_red_box());
  CameraConfig cam = with_fov(CameraConfig{}, 60.0);
  cam.position_frd_m = Vec3(0, 0, 0.3);  // below the vehicle's geoms
  sim::RigidBodyState x;
  x.p_ned_m = Vec3(0, 0, -8);
  Frame f;
  s.renderer->render(cam, 0, 0, 0, x, f);
  ASSERT_EQ(f.rgb.size(), 640u * 480u * 3u);
  // the red pixels' bounding box against the box's 8 corners projected by the camera model
  int umin = 9999, umax = -1, vmin = 9999, vmax = -1, n = 0;
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) {
      const std::uint8_t* p = &f.rgb[(static_cast<std::size_t>(v) * 640 + static_cast<std::size_t>(u)) * 3];
      if (p[0] > 80 && p[0] > 2 * p[1] && p[0] > 2 * p[2]) {  // red, under any lighting
        umin = std::min(umin, u), umax = std::max(umax, u), vmin = std::min(vmin, v), vmax = std::max(vmax, v);
        ++n;
      }
    }
  ASSERT_GT(n, 50) << "no red box in the image";
  double pu0 = 1e9, pu1 = -1e9, pv0 = 1e9, pv1 = -1e9;
  for (double dn : {-0.2, 0.2})
    for (double de : {-0.2, 0.2})
      for (double d : {-0.4, 0.0}) {
        const auto q =
            project(cam, f.camera_p_ned_m, f.camera_q_ned_cam.toRotationMatrix(), Vec3(2.0 + dn, 1.5 + de, d));
        ASSERT_TRUE(q);
        pu0 = std::min(pu0, q->x()), pu1 = std::max(pu1, q->x()), pv0 = std::min(pv0, q->y()),
        pv1 = std::max(pv1, q->y());
      }
  // pixel u covers [u, u + 1)
  EXPECT_NEAR(umin, pu0, 2.0);
  EXPECT_NEAR(umax + 1, pu1, 2.0);
  EXPECT_NEAR(vmin, pv0, 2.0);
  EXPECT_NEAR(vmax + 1, pv1, 2.0);
  EXPECT_EQ(f.sim_time_ns, 0);
  EXPECT_EQ(f.frame_id, 1u);
}

TEST(Renderer, ADistortedLensBendsTheBoxWhereItsModelSays) {
  world::WorldConfig c = flat_with_red_box();
  c.objects[0].position_ned_m = Vec3(3.5, 4.0, -0.2);  // out towards a corner, where the lens bends most
  Scene s(c);
  CameraConfig cam = with_fov(CameraConfig{}, 60.0);
  cam.position_frd_m = Vec3(0, 0, 0.3);
  cam.distortion = {-0.30, 0.08, 0.001, -0.002};
  cam.depth = DepthFormat::kFloat32;
  sim::RigidBodyState x;
  x.p_ned_m = Vec3(0, 0, -8);
  Frame f;
  s.renderer->render(cam, 0, 0, 0, x, f);
  int umin = 9999, umax = -1, vmin = 9999, vmax = -1;
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) {
      const std::uint8_t* p = &f.rgb[(static_cast<std::size_t>(v) * 640 + static_cast<std::size_t>(u)) * 3];
      if (p[0] > 80 && p[0] > 2 * p[1] && p[0] > 2 * p[2])
        umin = std::min(umin, u), umax = std::max(umax, u), vmin = std::min(vmin, v), vmax = std::max(vmax, v);
    }
  ASSERT_GE(umax, 0) << "no red box in the image";
  auto bounds = [&](const CameraConfig& model) {
    Eigen::Vector4d b(1e9, -1e9, 1e9, -1e9);
    for (double dn : {-0.2, 0.2})
      for (double de : {-0.2, 0.2})
        for (double d : {-0.4, 0.0}) {
          const auto q =
              project(model, f.camera_p_ned_m, f.camera_q_ned_cam.toRotationMatrix(), Vec3(3.5 + dn, 4.0 + de, d));
          b = Eigen::Vector4d(std::min(b[0], q->x()), std::max(b[1], q->x()), std::min(b[2], q->y()),
                              std::max(b[3], q->y()));
        }
    return b;
  };
  const Eigen::Vector4d lens = bounds(cam);
  CameraConfig pinhole = cam;
  pinhole.distortion = {};
  const Eigen::Vector4d ideal = bounds(pinhole);
  EXPECT_GT(std::abs(ideal[0] - lens[0]), 15.0) << "the lens must move the box visibly for this test to mean anything";
  EXPECT_NEAR(umin, lens[0], 2.0);
  EXPECT_NEAR(umax + 1, lens[1], 2.0);
  EXPECT_NEAR(vmin, lens[2], 2.0);
  EXPECT_NEAR(vmax + 1, lens[3], 2.0);
  // the frame says which lens it was made with; depth still along the optical axis
  EXPECT_EQ(f.distortion, cam.distortion);
  EXPECT_NEAR(f.depth_m[240 * 640 + 320], 7.7, 0.08);
  EXPECT_NEAR(f.depth_m[5 * 640 + 5], 7.7, 0.08) << "a level floor is at one depth, corners too";
}

TEST(Renderer, RandomizedLooksChangeTheNamedGeomOnlyAndRepeatForTheSeed) {
  // the mean colour of the box's pixels and of a patch of floor, for a randomization seed (or none)
  auto look = [](std::optional<std::uint64_t> seed, std::vector<std::uint8_t>* rgb = nullptr) {
    world::WorldConfig c = flat_with_red_box();
    c.objects[0].rgba = {0.6f, 0.5f, 0.4f, 1};
    if (seed) c.randomize = world::RandomizeSpec{*seed, {"re*"}, 0.5, false};
    Scene s(c);
    CameraConfig cam = with_fov(CameraConfig{}, 60.0);
    cam.position_frd_m = Vec3(0, 0, 0.3);
    sim::RigidBodyState x;
    x.p_ned_m = Vec3(0, 0, -8);
    Frame f;
    s.renderer->render(cam, 0, 0, 0, x, f);
    if (rgb) *rgb = f.rgb;
    // the box's centre pixel (2 m N, 1.5 m E at 7.7 m: v 240 - 108, u 320 + 81) and a floor pixel
    const auto px = [&](int u, int v) {
      const std::uint8_t* p = &f.rgb[(static_cast<std::size_t>(v) * 640 + static_cast<std::size_t>(u)) * 3];
      return Vec3(p[0], p[1], p[2]);
    };
    const auto q = project(cam, f.camera_p_ned_m, f.camera_q_ned_cam.toRotationMatrix(), Vec3(2.0, 1.5, -0.4));
    return std::make_pair(px(static_cast<int>(q->x()), static_cast<int>(q->y())), px(100, 400));
  };
  const auto plain = look(std::nullopt);
  std::vector<std::uint8_t> a1, a2;
  const auto one = look(1, &a1), two = look(2), again = look(1, &a2);
  EXPECT_EQ(again.first, one.first);
  EXPECT_GT((one.first - plain.first).norm(), 8.0) << "seed 1 changes the box's colour";
  EXPECT_GT((two.first - one.first).norm(), 8.0) << "another seed, another colour";
  EXPECT_EQ((one.second - plain.second).norm(), 0.0) << "the floor is not listed: unchanged";
  EXPECT_TRUE(a1 == a2) << "the same seed gives the same frame";
}

TEST(Renderer, DepthOfThePlaneBelowReadsItsDistance) {
  world::WorldConfig c;
  c.file = std::string(HILSIM_SOURCE_DIR) + "/worlds/flat.xml";
  Scene s(c);
  CameraConfig cam = with_fov(CameraConfig{}, 60.0);
  cam.position_frd_m = Vec3(0, 0, 0.3);
  cam.depth = DepthFormat::kFloat32;
  sim::RigidBodyState x;
  x.p_ned_m = Vec3(0, 0, -5.3);  // camera 5 m above the floor
  Frame f;
  s.renderer->render(cam, 0, 0, 0, x, f);
  ASSERT_EQ(f.depth_m.size(), 640u * 480u);
  const float centre = f.depth_m[240 * 640 + 320];
  EXPECT_NEAR(centre, 5.0, 0.05) << "within 1 %";
  // along the optical axis, a level plane is at the same depth everywhere
  EXPECT_NEAR(f.depth_m[10 * 640 + 10], 5.0, 0.05);
}

TEST(Renderer, TheSameStateGivesTheSameFrameBitForBit) {
  world::WorldConfig c;
  c.file = std::string(HILSIM_SOURCE_DIR) + "/worlds/landing.xml";
  Scene s(c, Vec3(-2, -6, -12));
  CameraConfig cam = with_fov(CameraConfig{}, 70.0);
  cam.stabilized = true;
  sim::RigidBodyState x;
  x.p_ned_m = Vec3(-2, -6, -12);
  x.q_ned_body = quat_from_euler({0.05, -0.1, 0.3});
  Frame a, b;
  s.renderer->render(cam, 0, 0, s_to_ns(3.0), x, a);
  s.renderer->render(cam, 0, 0, s_to_ns(3.0), x, b);
  EXPECT_EQ(a.rgb, b.rgb);
  // and the pad (black and white) is in view
  int dark = 0, bright = 0;
  for (std::size_t i = 0; i < a.rgb.size(); i += 3) {
    dark += a.rgb[i] < 40 && a.rgb[i + 1] < 40 ? 1 : 0;
    bright += a.rgb[i] > 200 && a.rgb[i + 1] > 200 && a.rgb[i + 2] > 200 ? 1 : 0;
  }
  EXPECT_GT(dark, 100);
  EXPECT_GT(bright, 100);
}

TEST(Renderer, SensorNoiseIsPartOfTheFrameAndRepeatsForTheSameState) {
  world::WorldConfig c;
  c.file = std::string(HILSIM_SOURCE_DIR) + "/worlds/landing.xml";
  Scene s(c, Vec3(-2, -6, -12));
  CameraConfig cam = with_fov(CameraConfig{}, 60.0);
  cam.stabilized = true;
  sim::RigidBodyState x;
  x.p_ned_m = Vec3(-2, -6, -12);
  Frame clean, a, b, later;
  s.renderer->render(cam, 0, 0, s_to_ns(3.0), x, clean);
  cam.noise_std = 5.0;
  s.renderer->render(cam, 0, 0, s_to_ns(3.0), x, a);
  s.renderer->render(cam, 0, 0, s_to_ns(3.0), x, b);
  s.renderer->render(cam, 0, 0, s_to_ns(3.1), x, later);
  EXPECT_EQ(a.rgb, b.rgb);  // lockstep determinism holds with noise
  EXPECT_NE(a.rgb, clean.rgb);
  EXPECT_NE(a.rgb, later.rgb);  // each frame its own noise
  double sq = 0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) {
    const double d = static_cast<double>(a.rgb[i]) - clean.rgb[i];
    sq += d * d;
  }
  EXPECT_NEAR(std::sqrt(sq / static_cast<double>(a.rgb.size())), 5.0, 0.5);  // less where clamped
}

// the lighting presets change what the camera sees: darker at night and at
// dusk, no sun shadow under an overcast sky, distant things fade in fog
double mean_grey(const Frame& f) {
  double sum = 0;
  for (std::uint8_t c : f.rgb) sum += c;
  return sum / static_cast<double>(f.rgb.size());
}

Frame landing_view(const std::string& lighting, double height_m, std::optional<double> solar_hours = std::nullopt) {
  world::WorldConfig c;
  c.file = std::string(HILSIM_SOURCE_DIR) + "/worlds/landing.xml";
  c.lighting = lighting;
  c.solar_hours = solar_hours;  // June 21st at 47.4 N unless set
  Scene s(c, Vec3(-2, -3, -height_m));
  CameraConfig cam = with_fov(CameraConfig{}, 60.0);
  cam.stabilized = true;
  sim::RigidBodyState x;
  x.p_ned_m = Vec3(-2, -3, -height_m);
  Frame f;
  s.renderer->render(cam, 0, 0, 0, x, f);
  return f;
}

TEST(Renderer, LightingPresetsChangeTheImage) {
  const double noon = mean_grey(landing_view("noon", 12));
  const double dusk = mean_grey(landing_view("dusk", 12));
  const double night = mean_grey(landing_view("night", 12));
  EXPECT_LT(dusk, 0.9 * noon);
  EXPECT_LT(night, 0.3 * noon);
  // fog: from 60 m up the ground is mostly fog colour (0.75 grey = 191)
  const double fog_far = mean_grey(landing_view("fog", 60));
  const double noon_far = mean_grey(landing_view("noon", 60));
  EXPECT_GT(fog_far, 170.0);
  EXPECT_GT(std::abs(fog_far - noon_far), 20.0);
  std::printf("mean grey at 12 m: noon %.1f, dusk %.1f, night %.1f; at 60 m: noon %.1f, fog %.1f\n", noon, dusk, night,
              noon_far, fog_far);
}

TEST(Renderer, AtNightTheVehiclesLandingLightLightsTheGroundUnderIt) {
  // open grass 4 m below, away from the pad and the crates: the middle of the image against its corners
  auto centre_over_corner = [](const std::string& lighting) {
    world::WorldConfig c;
    c.file = std::string(HILSIM_SOURCE_DIR) + "/worlds/landing.xml";
    c.lighting = lighting;
    Scene s(c, Vec3(20, -20, -4));
    CameraConfig cam = with_fov(CameraConfig{}, 60.0);
    cam.stabilized = true;
    sim::RigidBodyState x;
    x.p_ned_m = Vec3(20, -20, -4);
    Frame f;
    s.renderer->render(cam, 0, 0, 0, x, f);
    auto patch = [&](int u0, int v0) {
      double sum = 0;
      for (int v = v0; v < v0 + 40; ++v)
        for (int u = u0; u < u0 + 40; ++u)
          for (int k = 0; k < 3; ++k)
            sum += f.rgb[(static_cast<std::size_t>(v) * 640 + static_cast<std::size_t>(u)) * 3 + k];
      return sum / (40.0 * 40.0 * 3.0);
    };
    const double corners = 0.25 * (patch(0, 0) + patch(600, 0) + patch(0, 440) + patch(600, 440));
    return patch(300, 220) / std::max(corners, 1.0);
  };
  const double night = centre_over_corner("night"), noon = centre_over_corner("noon");
  std::printf("centre / corner brightness: night %.2f, noon %.2f\n", night, noon);
  EXPECT_GT(night, 1.5) << "a pool of light under the vehicle";
  EXPECT_LT(noon, 1.3) << "by day the lights are off";
}

TEST(Renderer, TheTimeOfDayMovesTheSunAndTheLight) {
  // June 21st at 47.4 N: the sun 66 degrees up at 12:00, 15 at 19:00, below the horizon at 21:30
  const double noon = mean_grey(landing_view("as-is", 12, 12.0));
  const double evening = mean_grey(landing_view("as-is", 12, 19.0));
  const double late = mean_grey(landing_view("as-is", 12, 21.5));
  const double midnight = mean_grey(landing_view("as-is", 12, 0.0));
  EXPECT_GT(noon, evening + 10);
  EXPECT_GT(evening, late + 10);
  EXPECT_GE(late, midnight);
  EXPECT_NEAR(midnight, mean_grey(landing_view("night", 12)), 2.0) << "after dark: moonlight, as the night preset";
  std::printf("mean grey at 12 m on June 21st: 12:00 %.1f, 19:00 %.1f, 21:30 %.1f, 00:00 %.1f\n", noon, evening, late,
              midnight);
}

}  // namespace
}  // namespace hilsim::render
