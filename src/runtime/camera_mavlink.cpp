#include "runtime/camera_mavlink.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "mavlink/encoder.h"
#include "mavlink/messages.h"

namespace hilsim::runtime {
namespace {

constexpr std::uint16_t kRequestMessage = 512, kRequestCameraInformation = 521, kRequestVideoStreamInformation = 2504;
constexpr std::uint16_t kGimbalManagerPitchYaw = 1000, kMountControl = 205;
constexpr std::uint32_t kCameraInformation = 259, kVideoStreamInformation = 269;

template <std::size_t N, class T>
void copy_text(std::array<T, N>& out, const std::string& s) {
  out.fill(0);
  std::memcpy(out.data(), s.data(), std::min(N - 1, s.size()));
}

}  // namespace

CameraMavlink::CameraMavlink(std::uint8_t sysid, std::vector<render::CameraConfig> cameras)
    : sysid_(sysid),
      cameras_(std::move(cameras)),
      seq_(cameras_.size(), 0),
      gimbal_now_(cameras_.size(), Vec3::Constant(std::nan(""))),
      gimbal_target_(cameras_.size(), Vec3::Constant(std::nan(""))) {}

const Vec3* CameraMavlink::gimbal_step(double dt_s) {
  const double max_step = kSlewDegPerS * dt_s;
  for (std::size_t i = 0; i < cameras_.size(); ++i) {
    if (!std::isfinite(gimbal_target_[i].x())) continue;
    if (!std::isfinite(gimbal_now_[i].x())) {
      // the first command starts from where the camera looks now
      const render::CameraConfig& c = cameras_[i];
      gimbal_now_[i] = c.stabilized ? c.gimbal_rpy_deg : c.rpy_deg;
    }
    for (int k = 0; k < 3; ++k) {
      const double d = gimbal_target_[i][k] - gimbal_now_[i][k];
      gimbal_now_[i][k] += std::clamp(d, -max_step, max_step);
    }
  }
  return gimbal_now_.data();
}

mavlink::Frame CameraMavlink::heartbeat(std::size_t i) {
  mavlink::Heartbeat h;
  h.type = 30;  // MAV_TYPE_CAMERA
  h.autopilot = 8;  // MAV_AUTOPILOT_INVALID
  h.base_mode = 0;
  h.custom_mode = 0;
  h.system_status = 4;  // MAV_STATE_ACTIVE
  return mavlink::pack(h, sysid_, static_cast<std::uint8_t>(kFirstComponent + i), seq_[i]++);
}

int CameraMavlink::answer(const mavlink::Frame& f, TimeNs t_ns, int* camera, mavlink::Frame* replies) {
  mavlink::CommandLong c;
  if (!mavlink::unpack(f, c)) return 0;
  if (c.target_system != sysid_ || c.target_component < kFirstComponent ||
      c.target_component >= kFirstComponent + cameras_.size())
    return 0;
  const std::size_t i = c.target_component - kFirstComponent;
  *camera = static_cast<int>(i);
  const render::CameraConfig& cam = cameras_[i];
  const std::uint8_t comp = c.target_component;
  if (c.command == kGimbalManagerPitchYaw || c.command == kMountControl) {
    const bool pitchyaw = c.command == kGimbalManagerPitchYaw;
    const double pitch = c.param1, roll = pitchyaw ? 0.0 : c.param2, yaw = pitchyaw ? c.param2 : c.param3;
    mavlink::CommandAck ack;
    ack.command = c.command;
    ack.target_system = f.sysid;
    ack.target_component = f.compid;
    const bool ok = std::isfinite(pitch) && std::isfinite(roll) && std::isfinite(yaw);
    ack.result = ok ? 0 : 2;  // MAV_RESULT_ACCEPTED : MAV_RESULT_DENIED
    if (ok)
      gimbal_target_[i] =
          Vec3(std::clamp(roll, -45.0, 45.0), std::clamp(pitch, -120.0, 30.0), std::remainder(yaw, 360.0));
    replies[0] = mavlink::pack(ack, sysid_, c.target_component, seq_[i]++);
    return 1;
  }
  std::uint32_t wanted = 0;
  if (c.command == kRequestMessage) wanted = static_cast<std::uint32_t>(std::lround(c.param1));
  if (c.command == kRequestCameraInformation) wanted = kCameraInformation;
  if (c.command == kRequestVideoStreamInformation) wanted = kVideoStreamInformation;
  const bool can = wanted == kCameraInformation || (wanted == kVideoStreamInformation && !cam.video.empty());
  mavlink::CommandAck ack;
  ack.command = c.command;
  ack.result = can ? 0 : 3;  // MAV_RESULT_ACCEPTED : MAV_RESULT_UNSUPPORTED
  ack.target_system = f.sysid;
  ack.target_component = f.compid;
  replies[0] = mavlink::pack(ack, sysid_, comp, seq_[i]++);
  if (!can) return 1;
  const std::uint32_t t_ms = static_cast<std::uint32_t>(t_ns / kNsPerMs);
  if (wanted == kCameraInformation) {
    mavlink::CameraInformation m;
    m.time_boot_ms = t_ms;
    copy_text(m.vendor_name, "hilsim");
    copy_text(m.model_name, cam.name);
    m.firmware_version = 1;
    // a 1/2.3" sensor (6.17 mm wide) with the camera's focal lengths in pixels:
    // fx = focal_length / sensor_size_h * resolution_h, fy likewise (the
    // principal point has no field: a receiver takes the image centre)
    const double focal_mm = cam.fx * 6.17 / cam.width;
    m.sensor_size_h = 6.17f;
    m.sensor_size_v = static_cast<float>(focal_mm * cam.height / cam.fy);
    m.focal_length = static_cast<float>(focal_mm);
    m.resolution_h = static_cast<std::uint16_t>(cam.width);
    m.resolution_v = static_cast<std::uint16_t>(cam.height);
    m.flags = cam.video.empty() ? 0u : 256u;  // CAMERA_CAP_FLAGS_HAS_VIDEO_STREAM
    replies[1] = mavlink::pack(m, sysid_, comp, seq_[i]++);
  } else {
    mavlink::VideoStreamInformation m;
    m.stream_id = 1;
    m.count = 1;
    m.type = 1;  // VIDEO_STREAM_TYPE_RTPUDP
    m.flags = 1;  // VIDEO_STREAM_STATUS_FLAGS_RUNNING
    m.framerate = static_cast<float>(cam.rate_hz);
    m.resolution_h = static_cast<std::uint16_t>(cam.width);
    m.resolution_v = static_cast<std::uint16_t>(cam.height);
    m.bitrate = static_cast<std::uint32_t>(cam.video_bitrate_kbps) * 1000u;
    m.hfov = static_cast<std::uint16_t>(std::lround(2.0 * std::atan(0.5 * cam.width / cam.fx) * 180.0 / M_PI));
    copy_text(m.name, cam.name);
    copy_text(m.uri, "udp://0.0.0.0:" + cam.video.substr(cam.video.rfind(':') + 1));
    m.encoding = 1;  // VIDEO_STREAM_ENCODING_H264
    replies[1] = mavlink::pack(m, sysid_, comp, seq_[i]++);
  }
  return 2;
}

}  // namespace hilsim::runtime
