#include "render/camera_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "math/rotation.h"

namespace hilsim::render {
namespace {

TEST(CameraModel, ADownwardCameraProjectsTheGroundBelowToTheImageCentre) {
  const CameraConfig c = with_fov(CameraConfig{}, 60.0);
  EXPECT_NEAR(c.fy, 240.0 / std::tan(30.0 * kDegToRad), 1e-9);
  const Quat level = Quat::Identity();
  const Vec3 p(0, 0, -10);
  const Mat3 R = camera_rotation_ned(c, level);
  const Vec3 cam = camera_position_ned(c, p, level);
  EXPECT_NEAR((cam - Vec3(0, 0, -9.9)).norm(), 0, 1e-12);
  const auto centre = project(c, cam, R, Vec3(0, 0, 0));
  ASSERT_TRUE(centre);
  EXPECT_NEAR(centre->x(), 320, 1e-9);
  EXPECT_NEAR(centre->y(), 240, 1e-9);
  // looking down with the vehicle's nose north, north is up in the image and east to the right
  const auto north = project(c, cam, R, Vec3(1, 0, 0));
  const auto east = project(c, cam, R, Vec3(0, 1, 0));
  EXPECT_LT(north->y(), 240);
  EXPECT_NEAR(north->x(), 320, 1e-9);
  EXPECT_GT(east->x(), 320);
  EXPECT_NEAR((north->y() - 240) * -9.9, c.fy, 1e-6);
  EXPECT_FALSE(project(c, cam, R, Vec3(0, 0, -20)).has_value()) << "above the camera is behind it";
}

TEST(CameraModel, AStabilizedGimbalIgnoresRollAndPitchButFollowsTheHeading) {
  CameraConfig c = with_fov(CameraConfig{}, 60.0);
  c.stabilized = true;
  c.gimbal_rpy_deg = Vec3(0, -90, 0);
  const Quat tilted = quat_from_euler({0.3, -0.2, 0.5});
  const Mat3 R = camera_rotation_ned(c, tilted);
  EXPECT_NEAR((R * Vec3::UnitX() - Vec3(0, 0, 1)).norm(), 0, 1e-9) << "still straight down";
  // image "up" points along the heading (yaw 0.5 rad)
  const Vec3 up = R * Vec3(0, 0, -1);
  EXPECT_NEAR(std::atan2(up.y(), up.x()), 0.5, 1e-9);
  c.stabilized = false;
  EXPECT_GT((camera_rotation_ned(c, tilted) * Vec3::UnitX() - Vec3(0, 0, 1)).norm(), 0.1);
}

TEST(CameraModel, ConfigReadsIntrinsicsAndRejectsBadOnes) {
  const CameraConfig c =
      read_camera_config(ConfigNode::load_string(
                             "{name: down, width: 320, height: 240, fx: 300, cx: 150, cy: 110, rate_hz: 25}", "c.yaml"),
                         250);
  EXPECT_EQ(c.width, 320);
  EXPECT_EQ(c.fy, 300);
  EXPECT_EQ(c.cx, 150);
  EXPECT_THROW(read_camera_config(ConfigNode::load_string("{fx: 300, fy: 310}", "c.yaml"), 250), ConfigError);
  EXPECT_THROW(read_camera_config(ConfigNode::load_string("{rate_hz: 700}", "c.yaml"), 250), ConfigError);
  EXPECT_THROW(read_cameras(ConfigNode::load_string("[{name: a}, {name: a}]", "c.yaml"), 250), ConfigError);
  EXPECT_EQ(read_camera_config(ConfigNode::load_string("{noise_std: 4}", "c.yaml"), 250).noise_std, 4.0);
  EXPECT_THROW(read_camera_config(ConfigNode::load_string("{noise_std: -1}", "c.yaml"), 250), ConfigError);
  // the lens and the capture settings
  const CameraConfig lens = read_camera_config(
      ConfigNode::load_string("{distortion: [-0.2, 0.05, 0.001, 0], capture_dir: shots, jpeg_quality: 75}", "c.yaml"),
      250);
  EXPECT_TRUE(lens.distorted());
  EXPECT_DOUBLE_EQ(lens.distortion[0], -0.2);
  EXPECT_EQ(lens.capture_dir, "shots");
  EXPECT_EQ(lens.jpeg_quality, 75);
  EXPECT_FALSE(read_camera_config(ConfigNode::load_string("{}", "c.yaml"), 250).distorted());
  for (const char* bad : {"{distortion: [0.1, 0.2]}", "{distortion: [3, 0, 0, 0]}", "{jpeg_quality: 0}"}) {
    try {
      read_camera_config(ConfigNode::load_string(bad, "c.yaml"), 250);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("c.yaml:1:"), std::string::npos) << e.what();
    }
  }
}

TEST(CameraModel, PixelNoiseHasItsStandardDeviationAndRepeatsForTheSameSeed) {
  std::vector<std::uint8_t> a(640 * 480 * 3, 128), b = a, c = a;
  add_pixel_noise(a.data(), a.size(), 6.0, 42);
  add_pixel_noise(b.data(), b.size(), 6.0, 42);
  add_pixel_noise(c.data(), c.size(), 6.0, 43);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  double sum = 0, sq = 0;
  for (std::uint8_t v : a) {
    sum += v;
    sq += (v - 128.0) * (v - 128.0);
  }
  const double n = static_cast<double>(a.size());
  EXPECT_NEAR(sum / n, 128.0, 0.1);
  EXPECT_NEAR(std::sqrt(sq / n), 6.0, 0.15);  // rounding to whole levels adds 1/12 of a level^2
  // clamped at the ends, never wrapped
  std::vector<std::uint8_t> dark(4096, 2), none(4096, 77);
  add_pixel_noise(dark.data(), dark.size(), 20.0, 1);
  int zeros = 0;
  for (std::uint8_t v : dark) zeros += v == 0 ? 1 : 0;
  EXPECT_GT(zeros, 1500);  // about half the deviates are below -2
  for (std::uint8_t v : dark) EXPECT_LT(v, 120);
  add_pixel_noise(none.data(), none.size(), 0.0, 1);
  EXPECT_EQ(none, std::vector<std::uint8_t>(4096, 77));
}

TEST(CameraModel, FifteenHertzAtTwoHundredFiftyTakesFifteenFramesASecondAtTheStepsAfterEachTick) {
  int frames = 0;
  std::uint64_t first = 0;
  for (std::uint64_t k = 1; k <= 250; ++k)
    if (camera_due(15, 250, k)) {
      if (!first) first = k;
      ++frames;
    }
  EXPECT_EQ(frames, 15);
  EXPECT_EQ(first, 17u) << "1/15 s = 16.67 steps: the first frame after step 17 (68 ms)";
  for (std::uint64_t k = 1; k <= 250; ++k) EXPECT_EQ(camera_due(25, 250, k), k % 10 == 0);
}

}  // namespace
}  // namespace hilsim::render
