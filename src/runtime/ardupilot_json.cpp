#include "runtime/ardupilot_json.h"

#include <algorithm>
#include <cstdio>
#include <cstring>

namespace hilsim::runtime {
namespace {

std::uint16_t read_u16(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] | (p[1] << 8)); }
std::uint32_t read_u32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

}  // namespace

std::optional<ServoPacket> parse_servo_packet(const std::uint8_t* data, std::size_t len) {
  if (len < 8) return std::nullopt;
  ServoPacket p;
  const std::uint16_t magic = read_u16(data);
  if (magic == kArduPilotMagic16)
    p.channels = 16;
  else if (magic == kArduPilotMagic32)
    p.channels = 32;
  else
    return std::nullopt;
  if (len != 8 + 2 * static_cast<std::size_t>(p.channels)) return std::nullopt;
  p.frame_rate_hz = read_u16(data + 2);
  p.frame_count = read_u32(data + 4);
  for (int i = 0; i < p.channels; ++i) p.pwm[static_cast<std::size_t>(i)] = read_u16(data + 8 + 2 * i);
  return p;
}

FrameDecision ArduPilotJsonProtocol::on_packet(const ServoPacket& packet) {
  FrameDecision d;
  if (packet.frame_rate_hz == 0) {
    ++stats_.invalid;
    return d;
  }
  d.dt_s = 1.0 / packet.frame_rate_hz;
  if (!last_frame_) {
    d.action = FrameAction::kStep;
  } else if (packet.frame_count == *last_frame_) {
    // SITL re-sends its last frame about once a second while it waits
    ++stats_.repeats;
    d.action = FrameAction::kRepeat;
    return d;
  } else if (packet.frame_count < *last_frame_) {
    ++stats_.restarts;
    d.action = FrameAction::kRestart;
  } else {
    d.action = FrameAction::kStep;
    d.missed_frames = packet.frame_count - *last_frame_ - 1;
    stats_.missed += d.missed_frames;
  }
  last_frame_ = packet.frame_count;
  ++stats_.frames;
  return d;
}

sim::ActuatorInput ArduPilotJsonProtocol::actuators_from_pwm(const ServoPacket& packet, int motor_count) {
  sim::ActuatorInput in;
  const int n = std::min({motor_count, packet.channels, sim::ActuatorInput::kMaxChannels});
  bool any = false;
  for (int i = 0; i < n; ++i) {
    const double u = (static_cast<double>(packet.pwm[static_cast<std::size_t>(i)]) - 1000.0) / 1000.0;
    in.controls[static_cast<std::size_t>(i)] = std::clamp(u, 0.0, 1.0);
    any = any || u > 0.0;
  }
  // ArduPilot sends PWM only while the motors may turn; no arming flag on this link
  in.armed = any;
  return in;
}

std::size_t ArduPilotJsonProtocol::format_state(const JsonState& s, char* out, std::size_t capacity) {
  int n = std::snprintf(out, capacity,
                        "{\"timestamp\":%.6f,\"imu\":{\"gyro\":[%.7g,%.7g,%.7g],\"accel_body\":[%.7g,%.7g,%.7g]},"
                        "\"position\":[%.6f,%.6f,%.6f],\"quaternion\":[%.9g,%.9g,%.9g,%.9g],"
                        "\"velocity\":[%.6g,%.6g,%.6g]",
                        s.timestamp_s, s.gyro_body_rad_s.x(), s.gyro_body_rad_s.y(), s.gyro_body_rad_s.z(),
                        s.accel_body_m_s2.x(), s.accel_body_m_s2.y(), s.accel_body_m_s2.z(), s.p_ned_m.x(),
                        s.p_ned_m.y(), s.p_ned_m.z(), s.q_ned_body.w(), s.q_ned_body.x(), s.q_ned_body.y(),
                        s.q_ned_body.z(), s.v_ned_m_s.x(), s.v_ned_m_s.y(), s.v_ned_m_s.z());
  if (n < 0 || static_cast<std::size_t>(n) >= capacity) return 0;
  std::size_t len = static_cast<std::size_t>(n);
  auto append = [&](const char* fmt, double v) {
    const int m = std::snprintf(out + len, capacity - len, fmt, v);
    if (m > 0 && len + static_cast<std::size_t>(m) < capacity) len += static_cast<std::size_t>(m);
  };
  if (s.rangefinder_m) append(",\"rng_1\":%.4f", *s.rangefinder_m);
  if (s.airspeed_m_s) append(",\"airspeed\":%.4f", *s.airspeed_m_s);
  if (len + 3 > capacity) return 0;
  out[len++] = '}';
  out[len++] = '\n';
  out[len] = '\0';
  return len;
}

}  // namespace hilsim::runtime
