#pragma once
// From a pad seen in an image to the pad's position in the vehicle's local
// NED frame — the paper's Fig. 14, P_t = P_v + R T — using only what a
// companion computer knows: the camera's calibration, how the camera is
// mounted (a fixed mount, or a gimbal that holds its pitch and roll in the
// Earth frame, as the companion commanded it), the pad's printed size, and
// the autopilot's own estimate of the vehicle's position and attitude.
//
// Frames: camera x along the optical axis, y right, z down in the image;
// pixel (u, v) from the top-left corner of the top-left pixel, so a camera
// point (x, y, z) is seen at u = cx + fx y / x, v = cy + fy z / x (the
// convention of docs/protocols/camera.md). The pad's distance along the
// optical axis comes from its apparent size: x = f R / a, with a the
// ellipse's semi-major axis (a circle seen at an angle keeps its major
// axis, so this holds under tilt to first order).
//
// Thread safety: pure functions.

#include <optional>

#include "companion/pad_detector.h"
#include "math/types.h"

namespace hilsim::companion {

struct CameraIntrinsics {
  double fx = 0, fy = 0, cx = 0, cy = 0;  // pixels
};

struct CameraMount {
  Vec3 position_frd_m = Vec3(0, 0, 0.1);  // camera centre in the body frame
  bool stabilized = true;  // gimbal: rpy held in the Earth frame, yaw relative to the heading
  Vec3 rpy_deg = Vec3(0, -90, 0);  // the mount (fixed) or the gimbal's commanded angles
};

// camera attitude in NED (columns: the camera axes) for a vehicle attitude
Mat3 camera_rotation_ned(const CameraMount& mount, const Quat& q_ned_body);

// the pad centre in the camera frame (m); nullopt when the detection has no size
std::optional<Vec3> pad_in_camera_m(const PadDetection& d, const CameraIntrinsics& k, double pad_radius_m);

// the pad centre in the local NED frame for a vehicle estimate (P_t = P_v + R T)
std::optional<Vec3> pad_in_local_ned_m(const PadDetection& d, const CameraIntrinsics& k, const CameraMount& mount,
                                       double pad_radius_m, const Vec3& p_ned_m, const Quat& q_ned_body);

}  // namespace hilsim::companion
