#include "runtime/camera_mavlink.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "mavlink/encoder.h"
#include "mavlink/enums.h"
#include "mavlink/messages.h"
#include "math/rotation.h"

namespace hilsim::runtime {
namespace {

constexpr std::uint16_t kRequestMessage = 512, kRequestCameraInformation = 521, kRequestVideoStreamInformation = 2504;
constexpr std::uint32_t kCameraInformation = 259, kVideoStreamInformation = 269;
constexpr std::uint8_t kAccepted = 0, kDenied = 2, kUnsupported = 3;  // MAV_RESULT
constexpr double kDegPerRad = 180.0 / M_PI;

template <std::size_t N, class T>
void copy_text(std::array<T, N>& out, const std::string& s) {
  out.fill(0);
  std::memcpy(out.data(), s.data(), std::min(N - 1, s.size()));
}

bool yaw_in_earth_frame(std::uint32_t flags) {
  if (flags & mavlink::GIMBAL_MANAGER_FLAGS_YAW_IN_VEHICLE_FRAME) return false;
  return (flags & (mavlink::GIMBAL_MANAGER_FLAGS_YAW_IN_EARTH_FRAME | mavlink::GIMBAL_MANAGER_FLAGS_YAW_LOCK)) != 0;
}

}  // namespace

CameraMavlink::CameraMavlink(std::uint8_t sysid, std::vector<render::CameraConfig> cameras, StorageProbe storage)
    : sysid_(sysid),
      cameras_(std::move(cameras)),
      seq_(cameras_.size(), 0),
      gimbal_now_(cameras_.size(), Vec3::Constant(std::nan(""))),
      gimbal_target_(cameras_.size(), Vec3::Constant(std::nan(""))),
      control_(cameras_.size()),
      capture_(cameras_.size()),
      storage_(std::move(storage)) {}

std::int32_t CameraMavlink::take_capture(std::size_t i, TimeNs t_ns) {
  Capture& k = capture_[i];
  if (k.remaining == 0 || t_ns < k.next_ns) return -1;
  if (k.remaining > 0) --k.remaining;
  k.next_ns = t_ns + static_cast<TimeNs>(k.interval_s * 1e9);
  return k.count++;
}

mavlink::Frame CameraMavlink::captured_message(std::size_t i, const CapturedImage& im) {
  mavlink::CameraImageCaptured m;
  m.time_boot_ms = static_cast<std::uint32_t>(im.sim_time_ns / kNsPerMs);
  m.time_utc = static_cast<std::uint64_t>(im.utc_us);
  m.camera_id = 0;  // deprecated: the component says which camera
  m.lat = static_cast<std::int32_t>(std::lround(im.where.lat_deg * 1e7));
  m.lon = static_cast<std::int32_t>(std::lround(im.where.lon_deg * 1e7));
  m.alt = static_cast<std::int32_t>(std::lround(im.where.alt_m * 1000.0));
  m.relative_alt = static_cast<std::int32_t>(std::lround(im.rel_alt_m * 1000.0));
  m.q = {static_cast<float>(im.q_ned_cam.w()), static_cast<float>(im.q_ned_cam.x()),
         static_cast<float>(im.q_ned_cam.y()), static_cast<float>(im.q_ned_cam.z())};
  m.image_index = im.index;
  m.capture_result = im.ok ? 1 : 0;
  std::memcpy(m.file_url.data(), im.url.data(), std::min(m.file_url.size(), im.url.size()));
  m.file_url.back() = 0;
  return mavlink::pack(m, sysid_, static_cast<std::uint8_t>(kFirstComponent + i), seq_[i]++);
}

int CameraMavlink::answer_capture(const mavlink::CommandLong& c, const mavlink::Frame& f, TimeNs t_ns, std::size_t i,
                                  mavlink::Frame* replies) {
  const std::uint8_t comp = static_cast<std::uint8_t>(kFirstComponent + i);
  Capture& k = capture_[i];
  const render::CameraConfig& cam = cameras_[i];
  auto acked = [&](std::uint8_t result) {
    mavlink::CommandAck ack;
    ack.command = c.command;
    ack.result = result;
    ack.target_system = f.sysid;
    ack.target_component = f.compid;
    replies[0] = mavlink::pack(ack, sysid_, comp, seq_[i]++);
    return 1;
  };
  // param1 of the capture commands: 0 all sensors, or this camera's one sensor (1) or component id
  auto this_camera = [&](float id) {
    const long n = std::isfinite(id) ? std::lround(id) : 0;
    return n == 0 || n == 1 || n == comp;
  };
  const std::uint32_t t_ms = static_cast<std::uint32_t>(t_ns / kNsPerMs);
  switch (c.command) {
    case mavlink::MAV_CMD_IMAGE_START_CAPTURE: {
      if (!this_camera(c.param1)) return acked(kDenied);
      const double interval = std::isfinite(c.param2) ? c.param2 : 0.0;
      const long total = std::isfinite(c.param3) ? std::lround(c.param3) : -1;
      if (interval < 0 || total < 0) return acked(kDenied);
      if (total == 1) {
        // a retransmitted single capture (same sequence number) is not taken twice
        const long sequence = std::isfinite(c.param4) ? std::lround(c.param4) : 0;
        if (sequence > 0 && sequence == k.last_sequence) return acked(kAccepted);
        k.last_sequence = static_cast<std::int32_t>(sequence);
      }
      k.remaining = total == 0 ? -1 : static_cast<std::int32_t>(std::min(total, 100000L));
      k.interval_s = interval;
      k.next_ns = std::max(t_ns, now_ns_);
      return acked(kAccepted);
    }
    case mavlink::MAV_CMD_IMAGE_STOP_CAPTURE:
      if (!this_camera(c.param1)) return acked(kDenied);
      k.remaining = 0;
      return acked(kAccepted);
    case mavlink::MAV_CMD_SET_CAMERA_MODE: {
      const long mode = std::isfinite(c.param2) ? std::lround(c.param2) : -1;
      if (mode != mavlink::CAMERA_MODE_IMAGE && mode != mavlink::CAMERA_MODE_VIDEO) return acked(kDenied);
      k.mode = static_cast<std::uint8_t>(mode);
      return acked(kAccepted);
    }
    case mavlink::MAV_CMD_VIDEO_START_STREAMING:
    case mavlink::MAV_CMD_VIDEO_STOP_STREAMING:
      if (cam.video.empty()) return acked(kUnsupported);
      k.streaming = c.command == mavlink::MAV_CMD_VIDEO_START_STREAMING;
      return acked(kAccepted);
    default:
      break;
  }
  std::uint32_t wanted = 0;
  if (c.command == kRequestMessage) wanted = static_cast<std::uint32_t>(std::lround(c.param1));
  if (c.command == mavlink::MAV_CMD_REQUEST_CAMERA_SETTINGS) wanted = mavlink::CameraSettings::kId;
  if (c.command == mavlink::MAV_CMD_REQUEST_STORAGE_INFORMATION) wanted = mavlink::StorageInformation::kId;
  if (c.command == mavlink::MAV_CMD_REQUEST_CAMERA_CAPTURE_STATUS) wanted = mavlink::CameraCaptureStatus::kId;
  const Storage space = storage_ ? storage_(cam.capture_dir) : Storage{};
  if (wanted == mavlink::CameraSettings::kId) {
    acked(kAccepted);
    mavlink::CameraSettings m;
    m.time_boot_ms = t_ms;
    m.mode_id = k.mode;
    m.zoomLevel = NAN;
    m.focusLevel = NAN;
    replies[1] = mavlink::pack(m, sysid_, comp, seq_[i]++);
    return 2;
  }
  if (wanted == mavlink::StorageInformation::kId) {
    const long id = c.command == kRequestMessage && std::isfinite(c.param2) ? std::lround(c.param2) : 0;
    if (id != 0 && id != 1) return acked(kDenied);  // one storage: the capture directory
    acked(kAccepted);
    mavlink::StorageInformation m;
    m.time_boot_ms = t_ms;
    m.storage_id = 1;
    m.storage_count = 1;
    m.status = std::isfinite(space.total_mib) ? mavlink::STORAGE_STATUS_READY : mavlink::STORAGE_STATUS_NOT_SUPPORTED;
    m.total_capacity = static_cast<float>(space.total_mib);
    m.used_capacity = static_cast<float>(space.used_mib);
    m.available_capacity = static_cast<float>(space.free_mib);
    m.read_speed = m.write_speed = NAN;
    m.type = mavlink::STORAGE_TYPE_OTHER;
    copy_text(m.name, cam.capture_dir);
    m.storage_usage = mavlink::STORAGE_USAGE_FLAG_SET | mavlink::STORAGE_USAGE_FLAG_PHOTO;
    replies[1] = mavlink::pack(m, sysid_, comp, seq_[i]++);
    return 2;
  }
  if (wanted == mavlink::CameraCaptureStatus::kId) {
    acked(kAccepted);
    mavlink::CameraCaptureStatus m;
    m.time_boot_ms = t_ms;
    // 0 idle, 1 a capture under way, 3 interval capture under way
    m.image_status = k.remaining == 0 ? 0 : (k.interval_s > 0 && k.remaining != 1 ? 3 : 1);
    m.video_status = 0;
    m.image_interval = static_cast<float>(k.interval_s);
    m.recording_time_ms = 0;
    m.available_capacity = static_cast<float>(space.free_mib);
    m.image_count = k.count;
    replies[1] = mavlink::pack(m, sysid_, comp, seq_[i]++);
    return 2;
  }
  if (wanted == mavlink::CameraImageCaptured::kId) {
    // param2 the first index (-1: all), param3 0 just it, -1 all after it, else the last index
    const long first = std::isfinite(c.param2) ? std::lround(c.param2) : -1;
    const long range = std::isfinite(c.param3) ? std::lround(c.param3) : 0;
    resend_.camera = static_cast<int>(i);
    resend_.first = first < 0 ? 0 : static_cast<std::int32_t>(first);
    resend_.last = first < 0 || range == -1 ? INT32_MAX : range == 0 ? resend_.first : static_cast<std::int32_t>(range);
    const bool any = std::any_of(k.taken.begin(), k.taken.end(), [&](const CapturedImage& im) {
      return im.index >= resend_.first && im.index <= resend_.last;
    });
    if (!any) resend_.camera = -1;
    return acked(any ? kAccepted : kDenied);
  }
  return -1;
}

Vec3 CameraMavlink::neutral_deg(std::size_t i) const {
  const render::CameraConfig& c = cameras_[i];
  return c.stabilized ? c.gimbal_rpy_deg : c.rpy_deg;
}

const Vec3* CameraMavlink::gimbal_step(TimeNs t_ns, double dt_s, double heading_deg) {
  now_ns_ = t_ns;
  heading_deg_ = heading_deg;
  const double max_step = kSlewDegPerS * dt_s;
  for (std::size_t i = 0; i < cameras_.size(); ++i) {
    if (!std::isfinite(gimbal_target_[i].x())) continue;
    Control& k = control_[i];
    Vec3& target = gimbal_target_[i];
    if (k.rate_until_ns >= now_ns_) {
      target.x() = std::clamp(target.x() + k.rate_deg_s.x() * dt_s, -kRollLimitDeg, kRollLimitDeg);
      target.y() = std::clamp(target.y() + k.rate_deg_s.y() * dt_s, kPitchMinDeg, kPitchMaxDeg);
      if (k.yaw_earth)
        k.yaw_earth_deg = std::remainder(k.yaw_earth_deg + k.rate_deg_s.z() * dt_s, 360.0);
      else
        target.z() = std::remainder(target.z() + k.rate_deg_s.z() * dt_s, 360.0);
    }
    if (k.yaw_earth) target.z() = std::remainder(k.yaw_earth_deg - heading_deg, 360.0);
    // the first command starts from where the camera looks now
    if (!std::isfinite(gimbal_now_[i].x())) gimbal_now_[i] = neutral_deg(i);
    for (int a = 0; a < 3; ++a) {
      double d = target[a] - gimbal_now_[i][a];
      if (a == 2) d = std::remainder(d, 360.0);  // yaw the short way round
      gimbal_now_[i][a] += std::clamp(d, -max_step, max_step);
    }
    gimbal_now_[i].z() = std::remainder(gimbal_now_[i].z(), 360.0);
  }
  return gimbal_now_.data();
}

void CameraMavlink::point(std::size_t i, double roll, double pitch, double yaw, std::uint32_t flags) {
  Control& k = control_[i];
  Vec3& target = gimbal_target_[i];
  if (!std::isfinite(target.x())) target = std::isfinite(gimbal_now_[i].x()) ? gimbal_now_[i] : neutral_deg(i);
  k.flags = flags;
  k.rate_until_ns = -1;
  if (flags & (mavlink::GIMBAL_MANAGER_FLAGS_NEUTRAL | mavlink::GIMBAL_MANAGER_FLAGS_RETRACT)) {
    target = neutral_deg(i);
    k.yaw_earth = false;
    return;
  }
  if (std::isfinite(roll)) target.x() = std::clamp(roll, -kRollLimitDeg, kRollLimitDeg);
  if (std::isfinite(pitch)) target.y() = std::clamp(pitch, kPitchMinDeg, kPitchMaxDeg);
  k.yaw_earth = yaw_in_earth_frame(flags);
  if (std::isfinite(yaw)) {
    if (k.yaw_earth)
      k.yaw_earth_deg = std::remainder(yaw, 360.0);
    else
      target.z() = std::remainder(yaw, 360.0);
  } else if (k.yaw_earth) {
    k.yaw_earth_deg = std::remainder(target.z() + heading_deg_, 360.0);  // hold where it looks now
  }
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

mavlink::Frame CameraMavlink::manager_status(std::size_t i, TimeNs t_ns) {
  const Control& k = control_[i];
  mavlink::GimbalManagerStatus m;
  m.time_boot_ms = static_cast<std::uint32_t>(t_ns / kNsPerMs);
  m.flags = mavlink::GIMBAL_MANAGER_FLAGS_ROLL_LOCK | mavlink::GIMBAL_MANAGER_FLAGS_PITCH_LOCK |
            (k.yaw_earth ? std::uint32_t{mavlink::GIMBAL_MANAGER_FLAGS_YAW_LOCK} : 0u);
  m.gimbal_device_id = static_cast<std::uint8_t>(kFirstComponent + i);
  m.primary_control_sysid = k.primary_sysid;
  m.primary_control_compid = k.primary_compid;
  m.secondary_control_sysid = k.secondary_sysid;
  m.secondary_control_compid = k.secondary_compid;
  return mavlink::pack(m, sysid_, static_cast<std::uint8_t>(kFirstComponent + i), seq_[i]++);
}

mavlink::Frame CameraMavlink::device_attitude(std::size_t i, TimeNs t_ns) {
  const Vec3 a = std::isfinite(gimbal_now_[i].x()) ? gimbal_now_[i] : neutral_deg(i);
  mavlink::GimbalDeviceAttitudeStatus m;
  m.time_boot_ms = static_cast<std::uint32_t>(t_ns / kNsPerMs);
  m.flags =
      static_cast<std::uint16_t>(mavlink::GIMBAL_DEVICE_FLAGS_ROLL_LOCK | mavlink::GIMBAL_DEVICE_FLAGS_PITCH_LOCK |
                                 mavlink::GIMBAL_DEVICE_FLAGS_YAW_IN_VEHICLE_FRAME |
                                 (control_[i].yaw_earth ? std::uint32_t{mavlink::GIMBAL_DEVICE_FLAGS_YAW_LOCK} : 0u));
  // roll and pitch from the horizon, yaw from the heading; delta_yaw turns it to North
  const Quat q = quat_from_euler({a.x() / kDegPerRad, a.y() / kDegPerRad, a.z() / kDegPerRad});
  m.q = {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z())};
  m.angular_velocity_x = m.angular_velocity_y = m.angular_velocity_z = NAN;
  m.delta_yaw = static_cast<float>(heading_deg_ / kDegPerRad);
  m.delta_yaw_velocity = NAN;
  return mavlink::pack(m, sysid_, static_cast<std::uint8_t>(kFirstComponent + i), seq_[i]++);
}

bool CameraMavlink::set_attitude(const mavlink::Frame& f, TimeNs t_ns, int* camera) {
  mavlink::GimbalManagerSetAttitude m;
  if (!mavlink::unpack(f, m)) return false;
  if (m.target_system != sysid_ || m.target_component < kFirstComponent ||
      m.target_component >= kFirstComponent + cameras_.size())
    return false;
  const std::size_t i = m.target_component - kFirstComponent;
  *camera = static_cast<int>(i);
  if (m.gimbal_device_id != 0 && m.gimbal_device_id != m.target_component) return true;  // another gimbal
  const Quat q(m.q[0], m.q[1], m.q[2], m.q[3]);
  if (q.coeffs().allFinite() && q.norm() > 0.5) {
    const EulerAngles e = euler_from_quat(q.normalized());
    point(i, e.roll_rad * kDegPerRad, e.pitch_rad * kDegPerRad, e.yaw_rad * kDegPerRad, m.flags);
    return true;
  }
  // rate control: the target moves while messages keep coming
  point(i, NAN, NAN, NAN, m.flags);
  Control& k = control_[i];
  auto rate = [](float r) { return std::isfinite(r) ? static_cast<double>(r) * kDegPerRad : 0.0; };
  k.rate_deg_s = Vec3(rate(m.angular_velocity_x), rate(m.angular_velocity_y), rate(m.angular_velocity_z));
  k.rate_until_ns = std::max(t_ns, now_ns_) + static_cast<TimeNs>(kRateHoldS * 1e9);
  return true;
}

int CameraMavlink::answer(const mavlink::Frame& f, TimeNs t_ns, int* camera, mavlink::Frame* replies) {
  if (f.msgid == mavlink::GimbalManagerSetAttitude::kId) {
    set_attitude(f, t_ns, camera);
    return 0;
  }
  return answer_command(f, t_ns, camera, replies);
}

int CameraMavlink::answer_command(const mavlink::Frame& f, TimeNs t_ns, int* camera, mavlink::Frame* replies) {
  mavlink::CommandLong c;
  if (!mavlink::unpack(f, c)) return 0;
  if (c.target_system != sysid_ || c.target_component < kFirstComponent ||
      c.target_component >= kFirstComponent + cameras_.size())
    return 0;
  const std::size_t i = c.target_component - kFirstComponent;
  *camera = static_cast<int>(i);
  const render::CameraConfig& cam = cameras_[i];
  const std::uint8_t comp = c.target_component;
  mavlink::CommandAck ack;
  ack.command = c.command;
  ack.target_system = f.sysid;
  ack.target_component = f.compid;
  auto acked = [&](std::uint8_t result) {
    ack.result = result;
    replies[0] = mavlink::pack(ack, sysid_, comp, seq_[i]++);
    return 1;
  };
  if (c.command == mavlink::MAV_CMD_DO_GIMBAL_MANAGER_PITCHYAW) {
    // param1/2 pitch/yaw deg, param3/4 their rates deg/s (used when the angles are NaN), param5 flags
    const std::uint32_t flags = std::isfinite(c.param5) ? static_cast<std::uint32_t>(std::lround(c.param5)) : 0u;
    const bool angles = std::isfinite(c.param1) || std::isfinite(c.param2);
    const bool rates = std::isfinite(c.param3) || std::isfinite(c.param4);
    if (!angles && !rates && !(flags & (mavlink::GIMBAL_MANAGER_FLAGS_NEUTRAL | mavlink::GIMBAL_MANAGER_FLAGS_RETRACT)))
      return acked(kDenied);
    point(i, NAN, c.param1, c.param2, flags);
    if (!angles && rates) {
      Control& k = control_[i];
      k.rate_deg_s = Vec3(0, std::isfinite(c.param3) ? c.param3 : 0.0, std::isfinite(c.param4) ? c.param4 : 0.0);
      k.rate_until_ns = std::max(t_ns, now_ns_) + static_cast<TimeNs>(kRateHoldS * 1e9);
    }
    return acked(kAccepted);
  }
  if (c.command == mavlink::MAV_CMD_DO_MOUNT_CONTROL) {
    const double pitch = c.param1, roll = c.param2, yaw = c.param3;
    if (!(std::isfinite(pitch) && std::isfinite(roll) && std::isfinite(yaw))) return acked(kDenied);
    point(i, roll, pitch, yaw, 0);
    return acked(kAccepted);
  }
  if (c.command == mavlink::MAV_CMD_DO_GIMBAL_MANAGER_CONFIGURE) {
    // -1 leave, -2 the sender itself, -3 release if the sender holds it, else the id given
    Control& k = control_[i];
    auto assign = [&](float sys, float compid, std::uint8_t& to_sys, std::uint8_t& to_comp) {
      const long s = std::lround(sys), m = std::lround(compid);
      if (s == -1) return;
      if (s == -2) {
        to_sys = f.sysid;
        to_comp = f.compid;
      } else if (s == -3) {
        if (to_sys == f.sysid && to_comp == f.compid) to_sys = to_comp = 0;
      } else if (s >= 0 && s <= 255 && m >= 0 && m <= 255) {
        to_sys = static_cast<std::uint8_t>(s);
        to_comp = static_cast<std::uint8_t>(m);
      }
    };
    assign(c.param1, c.param2, k.primary_sysid, k.primary_compid);
    assign(c.param3, c.param4, k.secondary_sysid, k.secondary_compid);
    return acked(kAccepted);
  }
  if (const int n = answer_capture(c, f, t_ns, i, replies); n >= 0) return n;
  std::uint32_t wanted = 0;
  if (c.command == kRequestMessage) wanted = static_cast<std::uint32_t>(std::lround(c.param1));
  if (c.command == kRequestCameraInformation) wanted = kCameraInformation;
  if (c.command == kRequestVideoStreamInformation) wanted = kVideoStreamInformation;
  const bool can = wanted == kCameraInformation || wanted == mavlink::GimbalManagerInformation::kId ||
                   (wanted == kVideoStreamInformation && !cam.video.empty());
  acked(can ? kAccepted : kUnsupported);
  if (!can) return 1;
  const std::uint32_t t_ms = static_cast<std::uint32_t>(t_ns / kNsPerMs);
  if (wanted == mavlink::GimbalManagerInformation::kId) {
    mavlink::GimbalManagerInformation m;
    m.time_boot_ms = t_ms;
    m.cap_flags = mavlink::GIMBAL_MANAGER_CAP_FLAGS_HAS_NEUTRAL | mavlink::GIMBAL_MANAGER_CAP_FLAGS_HAS_ROLL_AXIS |
                  mavlink::GIMBAL_MANAGER_CAP_FLAGS_HAS_ROLL_LOCK | mavlink::GIMBAL_MANAGER_CAP_FLAGS_HAS_PITCH_AXIS |
                  mavlink::GIMBAL_MANAGER_CAP_FLAGS_HAS_PITCH_LOCK | mavlink::GIMBAL_MANAGER_CAP_FLAGS_HAS_YAW_AXIS |
                  mavlink::GIMBAL_MANAGER_CAP_FLAGS_HAS_YAW_FOLLOW | mavlink::GIMBAL_MANAGER_CAP_FLAGS_HAS_YAW_LOCK |
                  mavlink::GIMBAL_MANAGER_CAP_FLAGS_SUPPORTS_INFINITE_YAW |
                  mavlink::GIMBAL_MANAGER_CAP_FLAGS_SUPPORTS_YAW_IN_EARTH_FRAME;
    m.gimbal_device_id = comp;
    m.roll_min = static_cast<float>(-kRollLimitDeg / kDegPerRad);
    m.roll_max = static_cast<float>(kRollLimitDeg / kDegPerRad);
    m.pitch_min = static_cast<float>(kPitchMinDeg / kDegPerRad);
    m.pitch_max = static_cast<float>(kPitchMaxDeg / kDegPerRad);
    m.yaw_min = static_cast<float>(-M_PI);
    m.yaw_max = static_cast<float>(M_PI);
    replies[1] = mavlink::pack(m, sysid_, comp, seq_[i]++);
  } else if (wanted == kCameraInformation) {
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
    m.flags = mavlink::CAMERA_CAP_FLAGS_CAPTURE_IMAGE | mavlink::CAMERA_CAP_FLAGS_HAS_MODES |
              mavlink::CAMERA_CAP_FLAGS_CAN_CAPTURE_IMAGE_IN_VIDEO_MODE |
              (cam.video.empty() ? 0u : std::uint32_t{mavlink::CAMERA_CAP_FLAGS_HAS_VIDEO_STREAM});
    replies[1] = mavlink::pack(m, sysid_, comp, seq_[i]++);
  } else {
    mavlink::VideoStreamInformation m;
    m.stream_id = 1;
    m.count = 1;
    m.type = 1;  // VIDEO_STREAM_TYPE_RTPUDP
    m.flags = capture_[i].streaming ? 1 : 0;  // VIDEO_STREAM_STATUS_FLAGS_RUNNING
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
