#include "runtime/telemetry_board.h"

#include <algorithm>
#include <cstring>

#include "mavlink/encoder.h"
#include "mavlink/enums.h"
#include "mavlink/messages.h"

namespace hilsim::runtime {
namespace {

template <std::size_t N>
void copy_text(std::array<char, N>& out, const char* text, std::size_t len) {
  out.fill(0);
  std::memcpy(out.data(), text, std::min(len, N - 1));
}

const char* px4_mode(std::uint32_t custom_mode) {
  const std::uint8_t main = static_cast<std::uint8_t>(custom_mode >> 16);
  const std::uint8_t sub = static_cast<std::uint8_t>(custom_mode >> 24);
  switch (main) {
    case 1:
      return "MANUAL";
    case 2:
      return "ALTCTL";
    case 3:
      return "POSCTL";
    case 4:
      switch (sub) {
        case 1:
          return "AUTO_READY";
        case 2:
          return "TAKEOFF";
        case 3:
          return "HOLD";
        case 4:
          return "MISSION";
        case 5:
          return "RTL";
        case 6:
          return "LAND";
        case 8:
          return "FOLLOW";
        case 9:
          return "PRECLAND";
        default:
          return "AUTO";
      }
    case 5:
      return "ACRO";
    case 6:
      return "OFFBOARD";
    case 7:
      return "STABILIZED";
    case 8:
      return "RATTITUDE";
    default:
      return nullptr;
  }
}

const char* copter_mode(std::uint32_t custom_mode) {
  switch (custom_mode) {
    case 0:
      return "STABILIZE";
    case 1:
      return "ACRO";
    case 2:
      return "ALT_HOLD";
    case 3:
      return "AUTO";
    case 4:
      return "GUIDED";
    case 5:
      return "LOITER";
    case 6:
      return "RTL";
    case 7:
      return "CIRCLE";
    case 9:
      return "LAND";
    case 16:
      return "POSHOLD";
    case 17:
      return "BRAKE";
    case 21:
      return "SMART_RTL";
    default:
      return nullptr;
  }
}

}  // namespace

std::string flight_mode_name(std::uint8_t autopilot, std::uint8_t base_mode, std::uint32_t custom_mode) {
  constexpr std::uint8_t kCustomModeEnabled = 0x01;  // MAV_MODE_FLAG_CUSTOM_MODE_ENABLED
  const char* name = nullptr;
  if ((base_mode & kCustomModeEnabled) != 0 || custom_mode != 0) {
    if (autopilot == mavlink::MAV_AUTOPILOT_PX4) name = px4_mode(custom_mode);
    if (autopilot == mavlink::MAV_AUTOPILOT_ARDUPILOTMEGA) name = copter_mode(custom_mode);
  }
  return name ? name : "custom " + std::to_string(custom_mode);
}

TelemetryBoard::TelemetryBoard(const std::vector<int>& sysids)
    : sysids_(sysids), working_(sysids.size()), entries_(new SeqLock<VehicleTelemetry>[sysids.size()]) {}

int TelemetryBoard::index_of(std::uint8_t sysid) const {
  for (std::size_t i = 0; i < sysids_.size(); ++i)
    if (sysids_[i] == sysid) return static_cast<int>(i);
  return -1;
}

void TelemetryBoard::observe(const mavlink::Frame& f, TimeNs now_ns) {
  // the autopilot's own component only: cameras (100+) and others say their own things
  if (f.compid != mavlink::MAV_COMP_ID_AUTOPILOT1) return;
  if (f.msgid != mavlink::Heartbeat::kId && f.msgid != mavlink::SysStatus::kId && f.msgid != mavlink::GpsRawInt::kId &&
      f.msgid != mavlink::Statustext::kId)
    return;
  const int i = index_of(f.sysid);
  if (i < 0) return;
  VehicleTelemetry& t = working_[static_cast<std::size_t>(i)];
  switch (f.msgid) {
    case mavlink::Heartbeat::kId: {
      mavlink::Heartbeat m;
      if (!mavlink::unpack(f, m)) return;
      ++t.heartbeats;
      t.last_heartbeat_ns = now_ns;
      t.autopilot = m.autopilot;
      t.type = m.type;
      t.base_mode = m.base_mode;
      t.custom_mode = m.custom_mode;
      t.system_status = m.system_status;
      t.armed = (m.base_mode & mavlink::MAV_MODE_FLAG_SAFETY_ARMED) != 0;
      const std::string name = flight_mode_name(m.autopilot, m.base_mode, m.custom_mode);
      copy_text(t.mode, name.data(), name.size());
      break;
    }
    case mavlink::SysStatus::kId: {
      mavlink::SysStatus m;
      if (!mavlink::unpack(f, m)) return;
      t.battery_remaining_pct = m.battery_remaining;
      t.battery_v = m.voltage_battery == 0xFFFF ? -1.0f : static_cast<float>(m.voltage_battery) * 1e-3f;
      break;
    }
    case mavlink::GpsRawInt::kId: {
      mavlink::GpsRawInt m;
      if (!mavlink::unpack(f, m)) return;
      t.gps_fix = m.fix_type;
      t.satellites = m.satellites_visible == 0xFF ? -1 : m.satellites_visible;
      break;
    }
    case mavlink::Statustext::kId: {
      mavlink::Statustext m;
      if (!mavlink::unpack(f, m)) return;
      const std::size_t n = strnlen(m.text.data(), m.text.size());
      ++t.texts;
      t.last_severity = m.severity;
      copy_text(t.last_text, m.text.data(), n);
      StatusTextEntry e;
      e.sysid = f.sysid;
      e.severity = m.severity;
      e.t_ns = now_ns;
      copy_text(e.text, m.text.data(), n);
      if (!texts_.push(e)) ++dropped_texts_;
      break;
    }
    default:
      return;
  }
  entries_[static_cast<std::size_t>(i)].write(t);
}

}  // namespace hilsim::runtime
