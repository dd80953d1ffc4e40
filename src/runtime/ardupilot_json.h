#pragma once
// ArduPilot SITL's JSON physics link, the simulator side (the "JSON" backend
// of SIM_JSON). ArduPilot sends a binary servo packet per physics frame; the
// simulator steps by 1/frame_rate and answers with one compact JSON line.
// This class is the protocol only — no sockets: the runtime feeds it the
// datagrams and sends what it returns to the packet's sender.
//
// Servo packet (little-endian): uint16 magic (18458, or 29569 for 32
// channels), uint16 frame_rate (Hz), uint32 frame_count, uint16 pwm[16|32].
// Reply keys: timestamp (s), imu.gyro (rad/s, body), imu.accel_body (m/s²,
// specific force, body FRD), position (m, NED), quaternion (w x y z),
// velocity (m/s, NED), optional rng_1 (m) and airspeed (m/s). ArduPilot's
// parser reads exactly `"key":` then the value: no space after colons.
//
// Thread safety: none; owned by the thread serving the link.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "math/types.h"
#include "sim/vehicle_state.h"

namespace hilsim::runtime {

inline constexpr std::uint16_t kArduPilotMagic16 = 18458;
inline constexpr std::uint16_t kArduPilotMagic32 = 29569;

struct ServoPacket {
  std::uint16_t frame_rate_hz = 0;
  std::uint32_t frame_count = 0;
  int channels = 16;
  std::array<std::uint16_t, 32> pwm{};
};

// parse a datagram; nullopt for a wrong size or magic (the caller counts it)
std::optional<ServoPacket> parse_servo_packet(const std::uint8_t* data, std::size_t len);

// What the simulator should do with a packet.
enum class FrameAction {
  kStep,  // new frame: step by dt and reply
  kRepeat,  // same frame_count again: reply with the last state, don't step
  kRestart,  // frame_count went back: ArduPilot restarted; reset and step
  kInvalid,  // malformed or frame_rate 0
};

struct FrameDecision {
  FrameAction action = FrameAction::kInvalid;
  double dt_s = 0;
  std::uint32_t missed_frames = 0;  // gap since the previous frame_count
};

// The state reported back to ArduPilot for one frame.
struct JsonState {
  double timestamp_s = 0;
  Vec3 gyro_body_rad_s = Vec3::Zero();
  Vec3 accel_body_m_s2 = Vec3::Zero();
  Vec3 p_ned_m = Vec3::Zero();
  Quat q_ned_body = Quat::Identity();
  Vec3 v_ned_m_s = Vec3::Zero();
  std::optional<double> rangefinder_m;
  std::optional<double> airspeed_m_s;
};

class ArduPilotJsonProtocol {
 public:
  struct Stats {
    std::uint64_t frames = 0, repeats = 0, restarts = 0, missed = 0, invalid = 0;
  };

  // classify a packet and track frame_count; see FrameAction
  FrameDecision on_packet(const ServoPacket& packet);
  // motors from PWM: (pwm - 1000) / 1000 clamped to [0, 1]; ArduCopter's quad-X
  // order equals PX4's (1 front-right CCW, 2 rear-left CCW, 3 front-left CW, 4 rear-right CW)
  static sim::ActuatorInput actuators_from_pwm(const ServoPacket& packet, int motor_count);
  // write the reply line (newline-terminated, compact JSON) into out; returns its length
  static std::size_t format_state(const JsonState& state, char* out, std::size_t capacity);

  const Stats& stats() const { return stats_; }

 private:
  std::optional<std::uint32_t> last_frame_;
  Stats stats_;
};

}  // namespace hilsim::runtime
