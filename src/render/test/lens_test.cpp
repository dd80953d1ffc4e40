// The lens model against OpenCV's own projection, and the remap that turns a
// rendered pinhole image into the distorted lens's image.
#include "render/lens.h"

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>

namespace hilsim::render {
namespace {

CameraConfig lens_camera() {
  CameraConfig c = with_fov(CameraConfig{}, 60.0);
  c.distortion = {-0.30, 0.08, 0.001, -0.002};
  return c;
}

TEST(Lens, ProjectionAgreesWithOpenCvsProjectPoints) {
  const CameraConfig c = lens_camera();
  // OpenCV's camera frame is x right, y down, z forward; ours is x forward, y right, z down
  const std::vector<cv::Point3d> pts = {{0.1, 0.2, 1.0}, {-0.4, 0.3, 1.0}, {0.5, -0.35, 1.0}, {0.0, 0.0, 2.0}};
  std::vector<cv::Point2d> cv_px;
  // OpenCV counts pixels from the first pixel's centre: its cx is ours minus half a pixel
  const cv::Matx33d K(c.fx, 0, c.cx - 0.5, 0, c.fy, c.cy - 0.5, 0, 0, 1);
  const cv::Vec4d D(c.distortion[0], c.distortion[1], c.distortion[2], c.distortion[3]);
  cv::projectPoints(pts, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D, cv_px);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto ours = project(c, Vec3::Zero(), Mat3::Identity(), Vec3(pts[i].z, pts[i].x, pts[i].y));
    ASSERT_TRUE(ours);
    EXPECT_NEAR(ours->x(), cv_px[i].x + 0.5, 1e-6);
    EXPECT_NEAR(ours->y(), cv_px[i].y + 0.5, 1e-6);
  }
}

TEST(Lens, TheRemapSamplesThePinholePixelOfEachRay) {
  const CameraConfig c = lens_camera();
  const LensRemap r = make_lens_remap(c);
  ASSERT_EQ(r.map_x.size(), static_cast<std::size_t>(c.width * c.height));
  // barrel distortion sees beyond the pinhole's corners: a shorter focal length
  EXPECT_LT(r.pinhole.fx, c.fx);
  EXPECT_EQ(r.pinhole.fx, r.pinhole.fy);
  EXPECT_FALSE(r.pinhole.distorted());
  for (int v : {0, 100, 239, 479})
    for (int u : {0, 50, 320, 639}) {
      const std::size_t i = static_cast<std::size_t>(v * c.width + u);
      // every sample inside the pinhole image
      EXPECT_GE(r.map_x[i], 0.0f);
      EXPECT_LE(r.map_x[i], static_cast<float>(c.width - 1));
      EXPECT_GE(r.map_y[i], 0.0f);
      EXPECT_LE(r.map_y[i], static_cast<float>(c.height - 1));
      // the ray through the sampled pinhole point lands on this pixel's centre through the lens
      const Eigen::Vector2d ray((r.map_x[i] + 0.5 - r.pinhole.cx) / r.pinhole.fx,
                                (r.map_y[i] + 0.5 - r.pinhole.cy) / r.pinhole.fy);
      const Eigen::Vector2d d = distort_normalized(c, ray);
      EXPECT_NEAR(c.cx + c.fx * d.x(), u + 0.5, 1e-3);
      EXPECT_NEAR(c.cy + c.fy * d.y(), v + 0.5, 1e-3);
    }
}

TEST(Lens, ALensThatFoldsOverIsRefused) {
  CameraConfig c = with_fov(CameraConfig{}, 120.0);
  c.distortion = {-1.0, 0.0, 0.0, 0.0};  // r (1 - r²) turns back at r = 0.58, inside a 120 degree view
  EXPECT_THROW(make_lens_remap(c), std::invalid_argument);
}

}  // namespace
}  // namespace hilsim::render
