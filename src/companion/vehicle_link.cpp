#include "companion/vehicle_link.h"

#include <cmath>
#include <cstring>

#include "mavlink/encoder.h"
#include "mavlink/enums.h"
#include "mavlink/messages.h"

namespace hilsim::companion {
namespace {

constexpr std::uint8_t kMavTypeOnboardController = 18;
constexpr std::uint64_t kMaxGapUs = 500000;

std::uint64_t udiff(std::uint64_t a, std::uint64_t b) { return a > b ? a - b : b - a; }

}  // namespace

VehicleLink::VehicleLink(std::uint8_t compid) : compid_(compid) {}

void VehicleLink::handle(const mavlink::Frame& f) {
  ++telemetry_.frames;
  if (telemetry_.heard && f.sysid != telemetry_.sysid) return;  // another vehicle's
  if (f.msgid == mavlink::CameraInformation::kId) {
    mavlink::CameraInformation m;
    if (camera_compid_ == 0 || f.compid != camera_compid_ || !mavlink::unpack(f, m)) return;
    const double fx = m.focal_length / m.sensor_size_h * m.resolution_h;
    const double fy = m.focal_length / m.sensor_size_v * m.resolution_v;
    if (!(std::isfinite(fx) && std::isfinite(fy) && fx > 0 && fy > 0)) return;
    camera_intrinsics_ = CameraIntrinsics{fx, fy, 0.5 * m.resolution_h, 0.5 * m.resolution_v};
    camera_width_ = m.resolution_h;
    camera_height_ = m.resolution_v;
    return;
  }
  // the rest is the autopilot's own (its forwarding also brings cameras' and ground stations')
  if (telemetry_.heard && f.compid != telemetry_.compid) return;
  switch (f.msgid) {
    case mavlink::Heartbeat::kId: {
      mavlink::Heartbeat m;
      mavlink::unpack(f, m);
      if (m.autopilot == mavlink::MAV_AUTOPILOT_INVALID || m.type == mavlink::MAV_TYPE_GCS) return;
      telemetry_.heard = true;
      telemetry_.sysid = f.sysid;
      telemetry_.compid = f.compid;
      telemetry_.autopilot = m.autopilot;
      telemetry_.armed = (m.base_mode & mavlink::MAV_MODE_FLAG_SAFETY_ARMED) != 0;
      telemetry_.custom_mode = m.custom_mode;
      ++telemetry_.heartbeats;
      return;
    }
    case mavlink::AttitudeQuaternion::kId: {
      mavlink::AttitudeQuaternion m;
      mavlink::unpack(f, m);
      Attitude& a = attitudes_[n_att_ % kHistory];
      a.t_us = std::uint64_t{m.time_boot_ms} * 1000;
      a.q = Quat(m.q1, m.q2, m.q3, m.q4).normalized();
      if (!a.q.coeffs().allFinite()) return;
      ++n_att_;
      telemetry_.time_us = std::max(telemetry_.time_us, a.t_us);
      return;
    }
    case mavlink::LocalPositionNed::kId: {
      mavlink::LocalPositionNed m;
      mavlink::unpack(f, m);
      Position& p = positions_[n_pos_ % kHistory];
      p.t_us = std::uint64_t{m.time_boot_ms} * 1000;
      p.p = Vec3(m.x, m.y, m.z);
      p.v = Vec3(m.vx, m.vy, m.vz);
      if (!p.p.allFinite() || !p.v.allFinite()) return;
      ++n_pos_;
      telemetry_.time_us = std::max(telemetry_.time_us, p.t_us);
      return;
    }
    case mavlink::ExtendedSysState::kId: {
      mavlink::ExtendedSysState m;
      mavlink::unpack(f, m);
      telemetry_.landed_state = m.landed_state;
      return;
    }
    case mavlink::MissionCurrent::kId: {
      mavlink::MissionCurrent m;
      mavlink::unpack(f, m);
      telemetry_.mission_seq = m.seq;
      telemetry_.mission_total = m.total;
      return;
    }
    case mavlink::Statustext::kId: {
      mavlink::Statustext m;
      mavlink::unpack(f, m);
      const std::size_t n = strnlen(m.text.data(), m.text.size());
      if (texts_.size() < 64) texts_.emplace_back(m.text.data(), n);
      return;
    }
    default:
      return;
  }
}

std::optional<VehicleEstimate> VehicleLink::estimate_at(std::uint64_t t_us) const {
  if (n_att_ == 0 || n_pos_ == 0) return std::nullopt;
  // position: the samples on either side of t_us (newest first)
  const std::size_t np = std::min(n_pos_, kHistory);
  const Position* after = nullptr;
  const Position* before = nullptr;
  for (std::size_t i = 0; i < np; ++i) {
    const Position& p = positions_[(n_pos_ - 1 - i) % kHistory];
    if (p.t_us >= t_us) {
      after = &p;
    } else {
      before = &p;
      break;
    }
  }
  VehicleEstimate e;
  e.t_us = t_us;
  if (before && after && after->t_us > before->t_us) {
    const double w = static_cast<double>(t_us - before->t_us) / static_cast<double>(after->t_us - before->t_us);
    e.p_ned_m = before->p + w * (after->p - before->p);
    e.v_ned_m_s = before->v + w * (after->v - before->v);
  } else {
    const Position* p = before ? before : after;
    if (!p || udiff(p->t_us, t_us) > kMaxGapUs) return std::nullopt;
    // newer than every sample: carry the newest forward at its velocity
    const double dt = (static_cast<double>(t_us) - static_cast<double>(p->t_us)) * 1e-6;
    e.p_ned_m = p->p + (before ? dt : 0.0) * p->v;
    e.v_ned_m_s = p->v;
  }
  const std::size_t na = std::min(n_att_, kHistory);
  std::uint64_t best = ~std::uint64_t{0};
  for (std::size_t i = 0; i < na; ++i) {
    const Attitude& a = attitudes_[(n_att_ - 1 - i) % kHistory];
    const std::uint64_t d = udiff(a.t_us, t_us);
    if (d < best) {
      best = d;
      e.q_ned_body = a.q;
    }
    if (a.t_us < t_us) break;  // older ones are only farther
  }
  if (best > kMaxGapUs) return std::nullopt;
  return e;
}

std::optional<VehicleEstimate> VehicleLink::latest() const { return estimate_at(telemetry_.time_us); }

std::vector<std::string> VehicleLink::take_status_texts() {
  std::vector<std::string> out;
  out.swap(texts_);
  return out;
}

mavlink::Frame VehicleLink::heartbeat() {
  mavlink::Heartbeat m;
  m.type = kMavTypeOnboardController;
  m.autopilot = mavlink::MAV_AUTOPILOT_INVALID;
  m.system_status = mavlink::MAV_STATE_ACTIVE;
  return mavlink::pack(m, own_sysid(), compid_, seq_++);
}

mavlink::Frame VehicleLink::landing_target(std::uint64_t t_us, const Vec3& target_ned_m, double distance_m,
                                           double size_rad) {
  mavlink::LandingTarget m;
  m.time_usec = t_us;
  m.frame = mavlink::MAV_FRAME_LOCAL_NED;
  m.distance = static_cast<float>(distance_m);
  m.size_x = m.size_y = static_cast<float>(size_rad);
  m.x = static_cast<float>(target_ned_m.x());
  m.y = static_cast<float>(target_ned_m.y());
  m.z = static_cast<float>(target_ned_m.z());
  m.q = {1, 0, 0, 0};
  m.type = mavlink::LANDING_TARGET_TYPE_VISION_FIDUCIAL;
  m.position_valid = 1;
  return mavlink::pack(m, own_sysid(), compid_, seq_++);
}

mavlink::Frame VehicleLink::position_target(std::uint64_t t_us, const Vec3& p_ned_m, double yaw_rad) {
  mavlink::SetPositionTargetLocalNed m;
  m.time_boot_ms = static_cast<std::uint32_t>(t_us / 1000);
  m.target_system = telemetry_.sysid;
  m.target_component = 1;
  m.coordinate_frame = mavlink::MAV_FRAME_LOCAL_NED;
  m.type_mask = 0x0DF8;  // position and yaw only: velocity, acceleration and yaw rate ignored
  m.x = static_cast<float>(p_ned_m.x());
  m.y = static_cast<float>(p_ned_m.y());
  m.z = static_cast<float>(p_ned_m.z());
  m.yaw = static_cast<float>(yaw_rad);
  return mavlink::pack(m, own_sysid(), compid_, seq_++);
}

mavlink::Frame VehicleLink::command(std::uint16_t cmd, const std::array<float, 7>& p) {
  return command_to(telemetry_.compid == 0 ? 1 : telemetry_.compid, cmd, p);
}

mavlink::Frame VehicleLink::command_to(std::uint8_t compid, std::uint16_t cmd, const std::array<float, 7>& p) {
  mavlink::CommandLong m;
  m.target_system = telemetry_.sysid;
  m.target_component = compid;
  m.command = cmd;
  m.param1 = p[0];
  m.param2 = p[1];
  m.param3 = p[2];
  m.param4 = p[3];
  m.param5 = p[4];
  m.param6 = p[5];
  m.param7 = p[6];
  return mavlink::pack(m, own_sysid(), compid_, seq_++);
}

mavlink::Frame VehicleLink::set_mode_px4(std::uint32_t custom_mode) {
  const float main = static_cast<float>((custom_mode >> 16) & 0xFF);
  const float sub = static_cast<float>((custom_mode >> 24) & 0xFF);
  return command(mavlink::MAV_CMD_DO_SET_MODE, {1.0f /* custom mode enabled */, main, sub, 0, 0, 0, 0});
}

mavlink::Frame VehicleLink::request_camera_information(std::uint8_t compid) {
  camera_compid_ = compid;
  return command_to(compid, mavlink::MAV_CMD_REQUEST_MESSAGE,
                    {static_cast<float>(mavlink::CameraInformation::kId), 0, 0, 0, 0, 0, 0});
}

mavlink::Frame VehicleLink::message_interval(std::uint32_t msgid, double hz) {
  return command(mavlink::MAV_CMD_SET_MESSAGE_INTERVAL,
                 {static_cast<float>(msgid), static_cast<float>(hz > 0 ? 1e6 / hz : -1.0), 0, 0, 0, 0, 0});
}

}  // namespace hilsim::companion
