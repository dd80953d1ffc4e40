#pragma once
// The MAVLink camera protocol for a vehicle's simulated cameras, so a ground
// station discovers them as it discovers a real drone's (QGroundControl):
// each camera is component 100 + i (MAV_COMP_ID_CAMERA..) of the vehicle's
// system, sends a HEARTBEAT (MAV_TYPE_CAMERA) once a second of sim time, and
// answers MAV_CMD_REQUEST_MESSAGE for CAMERA_INFORMATION (259) and
// VIDEO_STREAM_INFORMATION (269) — also the older
// MAV_CMD_REQUEST_CAMERA_INFORMATION (521) and
// MAV_CMD_REQUEST_VIDEO_STREAM_INFORMATION (2504) — with a COMMAND_ACK and
// the message; the stream URI is udp://0.0.0.0:PORT of the camera's video.
// Gimbal: MAV_CMD_DO_GIMBAL_MANAGER_PITCHYAW (1000: pitch, yaw in degrees,
// yaw relative to the heading) and MAV_CMD_DO_MOUNT_CONTROL (205: pitch,
// roll, yaw) to a camera point it (a stabilized gimbal from then on), moving
// at most `kSlewDegPerS` per second of sim time, pitch within [-120, 30]
// and roll within +-45 degrees. Other commands to a camera are acknowledged
// UNSUPPORTED. Needs hilsim to route the vehicle's MAVLink (link.route_mavlink).
//
// Thread safety: none; the vehicle's thread.

#include <cstdint>
#include <vector>

#include "common/time.h"
#include "mavlink/frame.h"
#include "math/types.h"
#include "render/camera_model.h"

namespace hilsim::runtime {

class CameraMavlink {
 public:
  static constexpr std::uint8_t kFirstComponent = 100;  // MAV_COMP_ID_CAMERA
  static constexpr double kSlewDegPerS = 90.0;
  CameraMavlink(std::uint8_t sysid, std::vector<render::CameraConfig> cameras);

  // the gimbals' angles after dt of sim time (one Vec3 per camera; x NaN: never commanded)
  const Vec3* gimbal_step(double dt_s);

  // heartbeats due at sim time t (one per camera per second)
  template <class Post>
  void tick(TimeNs t_ns, Post&& post) {
    if (cameras_.empty() || (next_heartbeat_ns_ >= 0 && t_ns < next_heartbeat_ns_)) return;
    next_heartbeat_ns_ = t_ns + kNsPerS;
    for (std::size_t i = 0; i < cameras_.size(); ++i) post(heartbeat(i));
  }
  // a frame from the router: true when it was for one of the cameras (answered through post)
  template <class Post>
  bool handle(const mavlink::Frame& f, TimeNs t_ns, Post&& post) {
    int camera = -1;
    mavlink::Frame replies[2];
    const int n = answer(f, t_ns, &camera, replies);
    if (camera < 0) return false;
    for (int i = 0; i < n; ++i) post(replies[i]);
    return true;
  }

 private:
  mavlink::Frame heartbeat(std::size_t camera);
  int answer(const mavlink::Frame& f, TimeNs t_ns, int* camera, mavlink::Frame* replies);
  std::uint8_t sysid_;
  std::vector<render::CameraConfig> cameras_;
  std::vector<std::uint8_t> seq_;
  std::vector<Vec3> gimbal_now_, gimbal_target_;
  TimeNs next_heartbeat_ns_ = -1;
};

}  // namespace hilsim::runtime
