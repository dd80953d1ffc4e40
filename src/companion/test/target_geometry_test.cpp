// The pad's position from its image, against a pinhole projection written
// here from the camera convention (x optical axis, y right, z down in the
// image) with Eigen's AngleAxis, independent of the code under test.
#include "companion/target_geometry.h"

#include <gtest/gtest.h>

#include <cmath>

namespace hilsim::companion {
namespace {

const CameraIntrinsics kK{554.3, 554.3, 320.0, 240.0};

// what a camera with attitude R_ned_cam at c_ned sees of a pad of radius r at pad_ned (facing up)
PadDetection seen(const Mat3& R_ned_cam, const Vec3& c_ned, const Vec3& pad_ned, double r) {
  const Vec3 x = R_ned_cam.transpose() * (pad_ned - c_ned);
  PadDetection d;
  d.found = true;
  d.u = kK.cx + kK.fx * x.y() / x.x();
  d.v = kK.cy + kK.fy * x.z() / x.x();
  d.outer_a_px = d.outer_b_px = kK.fx * r / x.x();
  d.edges = 5;
  d.confidence = 1;
  return d;
}

Mat3 nadir_at_heading(double yaw_rad) {
  return (Eigen::AngleAxisd(yaw_rad, Vec3::UnitZ()) * Eigen::AngleAxisd(-kPi / 2, Vec3::UnitY())).toRotationMatrix();
}

TEST(TargetGeometry, NadirCameraImageRightIsEastAndDownIsSouth) {
  const CameraMount mount;  // stabilized, pitch -90
  const Mat3 R = camera_rotation_ned(mount, Quat::Identity());
  EXPECT_NEAR((R.col(0) - Vec3(0, 0, 1)).norm(), 0, 1e-12);  // optical axis down
  EXPECT_NEAR((R.col(1) - Vec3(0, 1, 0)).norm(), 0, 1e-12);  // image right east
  EXPECT_NEAR((R.col(2) - Vec3(-1, 0, 0)).norm(), 0, 1e-12);  // image down south
}

TEST(TargetGeometry, PadPositionFromAStabilizedGimbalUnderTiltAndHeading) {
  const CameraMount mount;
  const Vec3 pad(1.0, 2.0, -0.002);
  for (double yaw : {0.0, 0.7, -2.5}) {
    for (double tilt : {0.0, 0.12}) {
      const Quat q = Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(tilt, Vec3::UnitY()) *
                          Eigen::AngleAxisd(-0.5 * tilt, Vec3::UnitX()));
      const Vec3 p(-1.0, 4.0, -12.0);
      const Vec3 cam = p + q * mount.position_frd_m;
      const PadDetection d =
          seen(nadir_at_heading(std::atan2((q * Vec3::UnitX()).y(), (q * Vec3::UnitX()).x())), cam, pad, 1.0);
      const std::optional<Vec3> got = pad_in_local_ned_m(d, kK, mount, 1.0, p, q);
      ASSERT_TRUE(got);
      EXPECT_NEAR((*got - pad).norm(), 0.0, 1e-6) << "yaw " << yaw << " tilt " << tilt;
    }
  }
}

TEST(TargetGeometry, PadPositionFromAFixedMountFollowsTheVehicleTilt) {
  CameraMount mount;
  mount.stabilized = false;
  mount.rpy_deg = Vec3(0, -90, 0);
  const Quat q(Eigen::AngleAxisd(0.4, Vec3::UnitZ()) * Eigen::AngleAxisd(0.15, Vec3::UnitY()));
  const Vec3 p(0.5, -0.5, -6.0), pad(0.0, 0.0, 0.0);
  const Mat3 R = q.toRotationMatrix() * Eigen::AngleAxisd(-kPi / 2, Vec3::UnitY()).toRotationMatrix();
  const PadDetection d = seen(R, p + q * mount.position_frd_m, pad, 1.0);
  const std::optional<Vec3> got = pad_in_local_ned_m(d, kK, mount, 1.0, p, q);
  ASSERT_TRUE(got);
  EXPECT_NEAR((*got - pad).norm(), 0.0, 1e-6);
  // the same pixels read as if the gimbal held the camera level are wrong by about h tan(tilt)
  const std::optional<Vec3> wrong = pad_in_local_ned_m(d, kK, CameraMount{}, 1.0, p, q);
  EXPECT_GT((*wrong - pad).norm(), 0.5);
}

TEST(TargetGeometry, DistanceScalesWithThePadsApparentSize) {
  PadDetection d;
  d.found = true;
  d.u = 320;
  d.v = 240;
  d.outer_a_px = 55.43;
  d.outer_b_px = 50;
  const std::optional<Vec3> t = pad_in_camera_m(d, kK, 1.0);
  ASSERT_TRUE(t);
  EXPECT_NEAR(t->x(), 10.0, 1e-3);
  EXPECT_NEAR(t->y(), 0.0, 1e-12);
  d.found = false;
  EXPECT_FALSE(pad_in_camera_m(d, kK, 1.0));
  d.found = true;
  d.outer_a_px = d.outer_b_px = 0;
  EXPECT_FALSE(pad_in_camera_m(d, kK, 1.0));
}

}  // namespace
}  // namespace hilsim::companion
