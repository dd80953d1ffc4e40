// The pad detector on images the simulator renders of worlds/landing.xml
// (Mesa on the CPU): found where the camera model puts the pad's centre,
// from 1 m to 20 m, tilted, and not fooled by the distractors.
#include "companion/pad_detector.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "math/rotation.h"
#include "render/renderer.h"

namespace hilsim::companion {
namespace {

struct Field {
  std::unique_ptr<world::World> world;
  std::unique_ptr<render::GlContext> gl;
  std::unique_ptr<render::SceneRenderer> renderer;
  Field() {
    world::WorldConfig c;
    c.file = std::string(HILSIM_SOURCE_DIR) + "/worlds/landing.xml";
    world::VehicleEntry e;
    e.name = "uav";
    e.shape = sim::load_collision_shape("x500");
    world = std::make_unique<world::World>(c, std::vector<world::VehicleEntry>{e});
    gl = std::make_unique<render::GlContext>();
    renderer = std::make_unique<render::SceneRenderer>(*world, 640, 480);
  }
  render::Frame view(const Vec3& p, const EulerAngles& att, bool stabilized = true) {
    render::CameraConfig cam = render::with_fov(render::CameraConfig{}, 60.0);
    cam.stabilized = stabilized;
    sim::RigidBodyState x;
    x.p_ned_m = p;
    x.q_ned_body = quat_from_euler(att);
    render::Frame f;
    renderer->render(cam, 0, 0, 0, x, f);
    return f;
  }
};

Field& field() {
  static Field f;
  return f;
}

void expect_pad_at_its_projection(const Vec3& p, const EulerAngles& att, bool stabilized, double tol_px) {
  render::Frame f = field().view(p, att, stabilized);
  render::CameraConfig cam = render::with_fov(render::CameraConfig{}, 60.0);
  const auto want = render::project(cam, f.camera_p_ned_m, f.camera_q_ned_cam.toRotationMatrix(), Vec3(0, 0, -0.002));
  ASSERT_TRUE(want);
  PadDetector d;
  const PadDetection got = d.detect(f.rgb.data(), f.width, f.height, f.width * 3);
  ASSERT_TRUE(got.found) << "no pad seen from " << p.transpose();
  EXPECT_NEAR(got.u, want->x(), tol_px) << "from " << p.transpose();
  EXPECT_NEAR(got.v, want->y(), tol_px) << "from " << p.transpose();
  EXPECT_GE(got.edges, 3);
  EXPECT_GT(got.confidence, 0.5);
}

TEST(PadDetector, FindsThePadCentreFromOneToTwentyMetres) {
  for (double h : {1.5, 3.0, 6.0, 12.0, 20.0}) expect_pad_at_its_projection(Vec3(0.2, -0.3, -h - 0.1), {}, true, 1.5);
}

TEST(PadDetector, CentreWithinOnePixelAtTenMetres) {
  // the figure: a known pad pose, 10 m, the centre within 1 px
  for (const Vec3& p : {Vec3(0, 0, -10.1), Vec3(0.7, -1.1, -10.1), Vec3(-2.5, 1.5, -10.1)})
    expect_pad_at_its_projection(p, {0, 0, 0.4}, true, 1.0);
}

TEST(PadDetector, FindsItOffCentreAndWithAFixedCameraOnATiltedVehicle) {
  // the case study's start: 2 m N, 6 m E of the pad... here 2 m S, 3 m W, 12 m up
  expect_pad_at_its_projection(Vec3(-2, -3, -12), {0, 0, 0.7}, true, 1.5);
  // no gimbal: the camera tilts with a vehicle rolled 8 degrees and pitched 5
  expect_pad_at_its_projection(Vec3(1, 1, -8), {8 * kDegToRad, -5 * kDegToRad, 0.3}, false, 2.0);
}

TEST(PadDetector, CloseToThePadItTracksTheInnerRingsWithAnExpectedSize) {
  PadDetector d;
  render::CameraConfig cam = render::with_fov(render::CameraConfig{}, 60.0);
  // camera height over the pad: the outer rings are cut off; at 0.5 m the
  // vehicle's shadow lies across the white ring
  for (double h : {1.2, 0.8, 0.5}) {
    const Vec3 p(0.05, -0.04, -h - 0.1 - 0.002);
    render::Frame f = field().view(p, {});
    const auto want = render::project(cam, f.camera_p_ned_m, f.camera_q_ned_cam.toRotationMatrix(), Vec3(0, 0, -0.002));
    ASSERT_TRUE(want);
    if (h < 1.0) {
      EXPECT_FALSE(d.detect(f.rgb.data(), f.width, f.height, f.width * 3).found) << "no hint, " << h << " m";
    }
    // a tracker's expectation, 20 % off
    const double expected = 1.2 * cam.fx * 1.0 / h;
    const PadDetection got = d.detect(f.rgb.data(), f.width, f.height, f.width * 3, expected);
    ASSERT_TRUE(got.found) << "from " << h << " m";
    EXPECT_NEAR(got.u, want->x(), 2.0) << h << " m";
    EXPECT_NEAR(got.v, want->y(), 2.0) << h << " m";
    EXPECT_NEAR(got.outer_a_px, cam.fx / h, 0.05 * cam.fx / h) << h << " m";  // the scale: the pad's distance
    EXPECT_GT(got.confidence, 0.5);
    // an expectation twice too large finds nothing that fits
    EXPECT_FALSE(d.detect(f.rgb.data(), f.width, f.height, f.width * 3, 2.5 * cam.fx / h).found) << h << " m";
  }
}

TEST(PadDetector, FindsThePadUnderEveryLightingPreset) {
  // each preset in its own world (the renderer takes the lighting from it),
  // in the GL context the other tests made current
  field();
  for (const char* preset : world::kLightingPresets) {
    world::WorldConfig c;
    c.file = std::string(HILSIM_SOURCE_DIR) + "/worlds/landing.xml";
    c.lighting = preset;
    world::VehicleEntry e;
    e.name = "uav";
    e.shape = sim::load_collision_shape("x500");
    world::World w(c, std::vector<world::VehicleEntry>{e});
    render::SceneRenderer r(w, 640, 480);
    render::CameraConfig cam = render::with_fov(render::CameraConfig{}, 60.0);
    cam.stabilized = true;
    PadDetector d;
    for (const Vec3& p : {Vec3(-2, -6, -12.1), Vec3(0.3, -0.2, -3.1)}) {
      sim::RigidBodyState x;
      x.p_ned_m = p;
      x.q_ned_body = quat_from_euler({0, 0, 0.5});
      render::Frame f;
      r.render(cam, 0, 0, 0, x, f);
      const auto want =
          render::project(cam, f.camera_p_ned_m, f.camera_q_ned_cam.toRotationMatrix(), Vec3(0, 0, -0.002));
      const PadDetection got = d.detect(f.rgb.data(), f.width, f.height, f.width * 3);
      ASSERT_TRUE(got.found) << preset << " from " << p.transpose();
      EXPECT_NEAR(got.u, want->x(), 1.5) << preset << " from " << p.transpose();
      EXPECT_NEAR(got.v, want->y(), 1.5) << preset << " from " << p.transpose();
    }
  }
}

TEST(PadDetector, FindsThePadInANoisyImage) {
  // sensor noise of 8 grey levels (render/camera_model.h), from 12 m and 3 m
  for (const Vec3& p : {Vec3(-2, -6, -12.1), Vec3(0.3, -0.2, -3.1)}) {
    render::Frame f = field().view(p, {});
    render::CameraConfig cam = render::with_fov(render::CameraConfig{}, 60.0);
    const auto want = render::project(cam, f.camera_p_ned_m, f.camera_q_ned_cam.toRotationMatrix(), Vec3(0, 0, -0.002));
    render::add_pixel_noise(f.rgb.data(), f.rgb.size(), 8.0, 5);
    PadDetector d;
    const PadDetection got = d.detect(f.rgb.data(), f.width, f.height, f.width * 3);
    ASSERT_TRUE(got.found) << "from " << p.transpose();
    EXPECT_NEAR(got.u, want->x(), 1.5) << "from " << p.transpose();
    EXPECT_NEAR(got.v, want->y(), 1.5) << "from " << p.transpose();
  }
}

TEST(PadDetector, TheDistractorsAreNotAPad) {
  PadDetector d;
  // over the black disc (7 m W, 5 m N) and the white mat (6 m S, 6 m E), the pad out of view
  for (const Vec3& p : {Vec3(5, -7, -3), Vec3(-6, 6, -3)}) {
    render::Frame f = field().view(p, {});
    const PadDetection got = d.detect(f.rgb.data(), f.width, f.height, f.width * 3);
    EXPECT_FALSE(got.found) << "a pad seen over " << p.transpose() << " at " << got.u << ", " << got.v;
  }
}

TEST(PadDetector, MeasuredTimePerFrame) {
  render::Frame f = field().view(Vec3(-2, -3, -12), {});
  PadDetector d;
  const auto t0 = std::chrono::steady_clock::now();
  int found = 0;
  for (int i = 0; i < 20; ++i) found += d.detect(f.rgb.data(), f.width, f.height, f.width * 3).found ? 1 : 0;
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / 20;
  EXPECT_EQ(found, 20);
  RecordProperty("ms_per_640x480_frame", std::to_string(ms));
  std::printf("pad detector: %.2f ms per 640x480 frame\n", ms);
}

}  // namespace
}  // namespace hilsim::companion
