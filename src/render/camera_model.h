#pragma once
// A simulated camera's model: what it sees (resolution, intrinsics), where it
// sits on the vehicle and how it points (a fixed mount, or a gimbal that
// holds an Earth-frame attitude), and what it delivers (RGB, depth), and the
// pinhole geometry that goes with it — pure math, no rendering.
//
// Frames: the camera frame is x along the optical axis, y right, z down in
// the image (FRD-like, so a mount of rpy (0, -90, 0) deg looks straight
// down). Pixel (u, v): u to the right, v down, origin at the top-left
// corner of the top-left pixel; a camera point (x, y, z) projects to
//   u = cx + fx y / x,   v = cy + fy z / x.
//
// Scenario keys, per vehicle (`cameras:`):
//   - {name: down, width: 640, height: 480, fov_deg: 60 (vertical) | fx/fy/cx/cy,
//      rate_hz: 15 (any, up to the sim rate), position_frd_m: [0, 0, 0.1], rpy_deg: [0, -90, 0],
//      gimbal: {mode: fixed | stabilized, pitch_deg: -90, roll_deg: 0, yaw_deg: 0 (relative to the heading)},
//      depth: none | float32 | uint16_mm, near_m: 0.05, far_m: 300,
//      noise_std: 0 (grey levels of Gaussian pixel noise, per channel),
//      distortion: [k1, k2, p1, p2] (default none),
//      shm: true, udp: 127.0.0.1:5700, video: 127.0.0.1:5600, video_bitrate_kbps: 2000,
//      capture_dir: captures (MAVLink image capture: JPEG files), jpeg_quality: 90}
//
// Thread safety: plain values and pure functions.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/config.h"
#include "math/types.h"

namespace hilsim::render {

enum class DepthFormat { kNone, kFloat32, kUint16Mm };

struct CameraConfig {
  std::string name = "camera";
  int width = 640, height = 480;
  double fx = 0, fy = 0, cx = 0, cy = 0;  // pixels (from fov_deg when not given)
  double rate_hz = 15.0;
  Vec3 position_frd_m = Vec3(0, 0, 0.1);
  Vec3 rpy_deg = Vec3(0, -90, 0);  // mount, body axes (fixed mode)
  bool stabilized = false;  // gimbal: hold gimbal_rpy_deg in NED, yaw relative to the vehicle's heading
  Vec3 gimbal_rpy_deg = Vec3(0, -90, 0);
  DepthFormat depth = DepthFormat::kNone;
  double near_m = 0.05, far_m = 300.0;
  double noise_std = 0.0;  // sensor noise, grey levels (1 sigma) per channel; 0: none
  std::array<double, 4> distortion{};  // k1 k2 p1 p2; all 0: an ideal pinhole
  bool distorted() const { return distortion != std::array<double, 4>{}; }
  // delivery (runtime/camera_service.h): the shared-memory ring
  // /hilsim-VEHICLE-NAME (and -depth), and/or chunked UDP frames to host:port
  bool shm = true;
  std::string udp;
  // RTP/H.264 video for ground stations (runtime/video_stream.h): host:port, empty = none
  std::string video;
  int video_bitrate_kbps = 2000;
  // images taken on MAV_CMD_IMAGE_START_CAPTURE (runtime/image_capture.h)
  std::string capture_dir = "captures";
  int jpeg_quality = 90;
};

// vertical field of view -> focal length in pixels (square pixels, centred)
CameraConfig with_fov(CameraConfig c, double vertical_fov_deg);
// whether a camera at rate_hz takes a frame after sim step `step` (>= 1):
// at the first step at or after each multiple of 1 / rate_hz, so a rate that
// does not divide the sim rate (15 Hz at 250 Hz) has frames up to one sim
// period late, each stamped with its exact sim time
bool camera_due(double rate_hz, double sim_rate_hz, std::uint64_t step);
// throws ConfigError naming file, line and key
CameraConfig read_camera_config(const ConfigNode& node, double sim_rate_hz);
std::vector<CameraConfig> read_cameras(const ConfigNode& list, double sim_rate_hz);

// Gaussian sensor noise of `std_grey` levels on every byte of an 8-bit image,
// clamped to 0..255, the same for the same seed (a lockstep run stays bit
// for bit the same): samples from a fixed table of normal deviates, read
// from seed-dependent offsets, so it costs an add per byte
void add_pixel_noise(std::uint8_t* data, std::size_t n, double std_grey, std::uint64_t seed);

// camera attitude in NED for a vehicle attitude (mount or gimbal)
Mat3 camera_rotation_ned(const CameraConfig& c, const Quat& q_ned_body);
Vec3 camera_position_ned(const CameraConfig& c, const Vec3& p_ned_m, const Quat& q_ned_body);

// the lens model d above on normalized image coordinates (y / x, z / x)
Eigen::Vector2d distort_normalized(const CameraConfig& c, const Eigen::Vector2d& ab);
// pixel of a NED point (through the lens model), nullopt when behind the camera
std::optional<Eigen::Vector2d> project(const CameraConfig& c, const Vec3& cam_p_ned, const Mat3& R_ned_cam,
                                       const Vec3& point_ned);

}  // namespace hilsim::render
