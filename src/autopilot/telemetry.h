#pragma once
// Telemetry: what the autopilot tells a ground station about itself, as
// PX4 says it — the PX4 custom_mode / base_mode encoding of flight modes,
// builders for the streamed messages (HEARTBEAT, SYS_STATUS, ATTITUDE, ...)
// from the FlightController's Status, and TelemetryStreams, the per-link
// schedule of periodic messages that SET_MESSAGE_INTERVAL changes.
//
// PX4 custom_mode = main_mode << 16 | sub_mode << 24:
//   MANUAL 1, ALTCTL 2, POSCTL 3, AUTO 4 (sub: READY 1, TAKEOFF 2, LOITER 3,
//   MISSION 4, RTL 5, LAND 6, PRECLAND 9), ACRO 5, OFFBOARD 6, STABILIZED 7.
//
// Times: t_us is the autopilot's clock (in lockstep the simulator's
// HIL_SENSOR time); time_boot_ms fields are t_us / 1000.
// Thread safety: none; the services' thread.

#include <array>
#include <cstddef>
#include <cstdint>

#include "autopilot/flight_controller.h"
#include "autopilot/mavlink_services_outbox.h"
#include "mavlink/messages.h"

namespace hilsim::autopilot {

// PX4 main modes (custom_mode bits 16..23)
enum Px4MainMode : std::uint8_t {
  kPx4MainManual = 1,
  kPx4MainAltctl = 2,
  kPx4MainPosctl = 3,
  kPx4MainAuto = 4,
  kPx4MainAcro = 5,
  kPx4MainOffboard = 6,
  kPx4MainStabilized = 7,
};
// PX4 AUTO sub modes (custom_mode bits 24..31)
enum Px4AutoMode : std::uint8_t {
  kPx4AutoReady = 1,
  kPx4AutoTakeoff = 2,
  kPx4AutoLoiter = 3,
  kPx4AutoMission = 4,
  kPx4AutoRtl = 5,
  kPx4AutoLand = 6,
  kPx4AutoPrecland = 9,
};

std::uint32_t px4_custom_mode(FlightMode mode);
// the FlightMode of a PX4 main/sub mode; false when hilsim has none for it
bool flight_mode_from_px4(std::uint8_t main_mode, std::uint8_t sub_mode, FlightMode* mode);
// HEARTBEAT base_mode as PX4 sets it: custom mode enabled, armed, and the
// manual-input / stabilize / guided / auto flags of the mode (+ HIL in HITL)
std::uint8_t px4_base_mode(const Status& status, bool hil);
// MAV_TYPE for a multirotor with this many motors (quad 2, hexa 13, octo 14)
std::uint8_t mav_type_for_motors(int motor_count);

// who the autopilot is (AUTOPILOT_VERSION, HEARTBEAT)
struct VehicleIdentity {
  std::uint8_t sysid = 1;
  std::uint8_t compid = 1;
  std::uint8_t mav_type = 2;  // MAV_TYPE_QUADROTOR
  bool hil = false;  // HITL: MAV_MODE_FLAG_HIL_ENABLED in base_mode
  // the PX4 version whose interface this follows (major.minor.patch, release type 255)
  std::uint32_t flight_sw_version = (1u << 24) | (15u << 16) | (0u << 8) | 255u;
  std::uint64_t uid = 0;  // 0: derived from sysid
};

// capabilities announced in AUTOPILOT_VERSION
std::uint64_t autopilot_capabilities();

// what the message builders read
struct TelemetryInput {
  const Status* status = nullptr;
  const GpsInput* gps = nullptr;  // newest raw GPS sample, null before the first
  std::uint64_t t_us = 0;
};

mavlink::Heartbeat make_heartbeat(const Status& status, const VehicleIdentity& id);
mavlink::SysStatus make_sys_status(const Status& status);
mavlink::ExtendedSysState make_extended_sys_state(const Status& status);
mavlink::Attitude make_attitude(const Status& status, std::uint64_t t_us);
mavlink::AttitudeQuaternion make_attitude_quaternion(const Status& status, std::uint64_t t_us);
mavlink::LocalPositionNed make_local_position(const Status& status, std::uint64_t t_us);
mavlink::GlobalPositionInt make_global_position(const Status& status, std::uint64_t t_us);
mavlink::GpsRawInt make_gps_raw(const GpsInput* gps);
mavlink::HomePosition make_home_position(const Status& status, std::uint64_t t_us);
mavlink::MissionCurrent make_mission_current(const Status& status);
mavlink::PositionTargetLocalNed make_position_target(const Status& status, std::uint64_t t_us);
mavlink::AutopilotVersion make_autopilot_version(const VehicleIdentity& id);

// Packs message `msgid` from the input into `out`. False when the message
// is not one the autopilot produces, or has nothing to say yet (no home, no
// position estimate, no attitude estimate).
bool write_telemetry(std::uint32_t msgid, const TelemetryInput& in, const VehicleIdentity& id, LinkOutbox& out);

// Default stream rates per kind of link (keep modest; QGC asks for more if it wants):
//   kGcs        (like PX4's normal GCS link): HEARTBEAT 1, SYS_STATUS 1, EXTENDED_SYS_STATE 1,
//               ATTITUDE 20, ATTITUDE_QUATERNION 5, LOCAL_POSITION_NED 5, GLOBAL_POSITION_INT 5,
//               GPS_RAW_INT 1, HOME_POSITION 0.5, MISSION_CURRENT 1, POSITION_TARGET_LOCAL_NED 1 Hz
//   kOnboard    (offboard / companion link): HEARTBEAT 1, SYS_STATUS 1, EXTENDED_SYS_STATE 5,
//               ATTITUDE 50, ATTITUDE_QUATERNION 50, LOCAL_POSITION_NED 30, GLOBAL_POSITION_INT 10,
//               GPS_RAW_INT 1, HOME_POSITION 0.5, MISSION_CURRENT 1, POSITION_TARGET_LOCAL_NED 5 Hz
//   kSimulator  (the SITL simulator link: hilsim's core routes it to its ground stations too):
//               HEARTBEAT 1, SYS_STATUS 1, EXTENDED_SYS_STATE 1, ATTITUDE 10, GLOBAL_POSITION_INT 5,
//               GPS_RAW_INT 1, HOME_POSITION 0.5, MISSION_CURRENT 1 Hz
enum class LinkProfile { kGcs, kOnboard, kSimulator };

// One link's schedule of periodic messages.
class TelemetryStreams {
 public:
  static constexpr std::size_t kStreamCount = 12;
  // the message ids that can be streamed (and requested once)
  static const std::array<std::uint32_t, kStreamCount>& stream_ids();
  static bool streamable(std::uint32_t msgid);
  // the profile's default interval; -1 when off by default or not streamable
  static std::int64_t default_interval_us(LinkProfile profile, std::uint32_t msgid);

  explicit TelemetryStreams(LinkProfile profile);

  // SET_MESSAGE_INTERVAL semantics: interval_us > 0 sets the interval,
  // -1 turns the stream off, 0 restores the default. A stream that is
  // (re)started is first sent at the next poll at or after t_us.
  // False (nothing changed) when msgid is not streamable or interval_us < -1.
  bool set_interval(std::uint32_t msgid, std::int64_t interval_us, std::uint64_t t_us);
  // the interval now in force; -1 when off or not streamable
  std::int64_t interval_us(std::uint32_t msgid) const;

  // calls emit(msgid) once for every stream due at t_us, in stream_ids() order
  template <class F>
  void poll(std::uint64_t t_us, F&& emit) {
    for (Entry& e : entries_) {
      if (e.interval_us <= 0 || t_us < e.next_due_us) continue;
      emit(e.msgid);
      e.next_due_us += static_cast<std::uint64_t>(e.interval_us);
      // fell behind (slow caller or a jump in time): restart the phase from now
      if (e.next_due_us <= t_us) e.next_due_us = t_us + static_cast<std::uint64_t>(e.interval_us);
    }
  }

 private:
  struct Entry {
    std::uint32_t msgid = 0;
    std::int64_t interval_us = -1;  // -1 off
    std::uint64_t next_due_us = 0;
  };
  Entry* find(std::uint32_t msgid);
  const Entry* find(std::uint32_t msgid) const;

  LinkProfile profile_;
  std::array<Entry, kStreamCount> entries_{};
};

}  // namespace hilsim::autopilot
