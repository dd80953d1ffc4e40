#pragma once
// The companion computer's side of its vehicle's MAVLink stream (the
// autopilot's onboard link, UDP 14540+i): what the autopilot says of itself
// (armed, mode, landed state, mission progress, status texts) and its
// estimate of position and attitude, kept as a short history so a camera
// frame can be paired with the estimate at the time it was taken; and the
// messages a companion sends: HEARTBEAT (MAV_TYPE_ONBOARD_CONTROLLER),
// LANDING_TARGET, SET_POSITION_TARGET_LOCAL_NED, COMMAND_LONG and
// SET_MESSAGE_INTERVAL requests; and a camera's calibration from its
// CAMERA_INFORMATION (MAVLink camera protocol, a component of the vehicle's
// system reached through the autopilot's forwarding).
//
// Time: the autopilot's boot time (time_boot_ms of its messages). In a
// lockstep simulation that is the simulation clock, which also stamps the
// camera frames.
//
// No I/O: frames in, frames out. Thread safety: none (one thread).

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mavlink/frame.h"
#include "companion/target_geometry.h"
#include "math/types.h"

namespace hilsim::companion {

struct VehicleEstimate {
  std::uint64_t t_us = 0;  // autopilot time
  Vec3 p_ned_m = Vec3::Zero();
  Vec3 v_ned_m_s = Vec3::Zero();
  Quat q_ned_body = Quat::Identity();
};

struct VehicleTelemetry {
  bool heard = false;  // a HEARTBEAT from an autopilot
  std::uint8_t sysid = 0;
  std::uint8_t compid = 0;  // the autopilot's component (its heartbeat's)
  std::uint8_t autopilot = 0;  // MAV_AUTOPILOT
  bool armed = false;
  std::uint32_t custom_mode = 0;  // PX4: main mode << 16 | sub mode << 24
  std::uint8_t landed_state = 0;  // MAV_LANDED_STATE (0 unknown, 1 on ground, 2 in air, 3 taking off, 4 landing)
  int mission_seq = -1, mission_total = 0;
  std::uint64_t time_us = 0;  // newest autopilot time heard
  std::uint64_t heartbeats = 0, frames = 0;
};

// PX4 custom modes (main, sub) as a companion needs them
inline constexpr std::uint32_t px4_mode(std::uint32_t main, std::uint32_t sub = 0) {
  return (main << 16) | (sub << 24);
}
inline constexpr std::uint32_t kPx4ModeOffboard = px4_mode(6);
inline constexpr std::uint32_t kPx4ModeMission = px4_mode(4, 4);
inline constexpr std::uint32_t kPx4ModeLoiter = px4_mode(4, 3);
inline constexpr std::uint32_t kPx4ModeLand = px4_mode(4, 6);
inline constexpr std::uint32_t kPx4ModePrecland = px4_mode(4, 9);

class VehicleLink {
 public:
  // our own identity: the vehicle's system id once heard, this component id
  explicit VehicleLink(std::uint8_t compid = 191);

  void handle(const mavlink::Frame& frame);
  const VehicleTelemetry& telemetry() const { return telemetry_; }
  // the estimate at autopilot time t_us: position and velocity interpolated
  // between the samples around it, attitude the nearest sample; nullopt
  // until both have been heard or when t_us is more than 0.5 s from them
  std::optional<VehicleEstimate> estimate_at(std::uint64_t t_us) const;
  std::optional<VehicleEstimate> latest() const;
  // STATUSTEXTs since the last call
  std::vector<std::string> take_status_texts();
  // the calibration from the CAMERA_INFORMATION of camera component
  // `compid` (asked with request_camera_information): fx, fy from the focal
  // length over the sensor size times the resolution; the message has no
  // principal point, so cx, cy are the image centre. nullopt until heard or
  // when its fields make no pinhole (zero or non-finite).
  const std::optional<CameraIntrinsics>& camera_intrinsics() const { return camera_intrinsics_; }
  std::uint16_t camera_width() const { return camera_width_; }
  std::uint16_t camera_height() const { return camera_height_; }

  mavlink::Frame heartbeat();
  mavlink::Frame landing_target(std::uint64_t t_us, const Vec3& target_ned_m, double distance_m, double size_rad);
  mavlink::Frame position_target(std::uint64_t t_us, const Vec3& p_ned_m, double yaw_rad);
  mavlink::Frame command(std::uint16_t command, const std::array<float, 7>& params);
  mavlink::Frame set_mode_px4(std::uint32_t custom_mode);
  mavlink::Frame message_interval(std::uint32_t msgid, double hz);
  // MAV_CMD_REQUEST_MESSAGE(CAMERA_INFORMATION) to component `compid` of the vehicle
  mavlink::Frame request_camera_information(std::uint8_t compid);

 private:
  // we speak as part of the vehicle's system (1 until it is heard)
  std::uint8_t own_sysid() const { return telemetry_.sysid == 0 ? 1 : telemetry_.sysid; }
  mavlink::Frame command_to(std::uint8_t compid, std::uint16_t command, const std::array<float, 7>& params);
  static constexpr std::size_t kHistory = 128;
  struct Attitude {
    std::uint64_t t_us = 0;
    Quat q = Quat::Identity();
  };
  struct Position {
    std::uint64_t t_us = 0;
    Vec3 p = Vec3::Zero(), v = Vec3::Zero();
  };
  std::uint8_t compid_;
  std::uint8_t seq_ = 0;
  VehicleTelemetry telemetry_;
  std::array<Attitude, kHistory> attitudes_{};
  std::array<Position, kHistory> positions_{};
  std::size_t n_att_ = 0, n_pos_ = 0;  // samples written (ring index = n % kHistory)
  std::vector<std::string> texts_;
  std::uint8_t camera_compid_ = 0;
  std::optional<CameraIntrinsics> camera_intrinsics_;
  std::uint16_t camera_width_ = 0, camera_height_ = 0;
};

}  // namespace hilsim::companion
