#include "companion/target_geometry.h"

#include <cmath>

#include "math/rotation.h"

namespace hilsim::companion {
namespace {

Mat3 rot_deg(const Vec3& rpy_deg) {
  return quat_from_euler({rpy_deg.x() * kDegToRad, rpy_deg.y() * kDegToRad, rpy_deg.z() * kDegToRad})
      .toRotationMatrix();
}

}  // namespace

Mat3 camera_rotation_ned(const CameraMount& mount, const Quat& q_ned_body) {
  const Mat3 R = q_ned_body.normalized().toRotationMatrix();
  if (!mount.stabilized) return R * rot_deg(mount.rpy_deg);
  const double heading_deg = std::atan2(R(1, 0), R(0, 0)) * kRadToDeg;
  return rot_deg(Vec3(mount.rpy_deg.x(), mount.rpy_deg.y(), mount.rpy_deg.z() + heading_deg));
}

std::optional<Vec3> pad_in_camera_m(const PadDetection& d, const CameraIntrinsics& k, double pad_radius_m) {
  const double a_px = std::max(d.outer_a_px, d.outer_b_px);
  if (!d.found || !(a_px > 0.5) || !(k.fx > 0) || !(k.fy > 0) || !(pad_radius_m > 0)) return std::nullopt;
  const double depth_m = 0.5 * (k.fx + k.fy) * pad_radius_m / a_px;
  return Vec3(depth_m, depth_m * (d.u - k.cx) / k.fx, depth_m * (d.v - k.cy) / k.fy);
}

std::optional<Vec3> pad_in_local_ned_m(const PadDetection& d, const CameraIntrinsics& k, const CameraMount& mount,
                                       double pad_radius_m, const Vec3& p_ned_m, const Quat& q_ned_body) {
  const std::optional<Vec3> t_cam = pad_in_camera_m(d, k, pad_radius_m);
  if (!t_cam) return std::nullopt;
  const Vec3 camera_ned_m = p_ned_m + q_ned_body.normalized() * mount.position_frd_m;
  return camera_ned_m + camera_rotation_ned(mount, q_ned_body) * *t_cam;
}

}  // namespace hilsim::companion
