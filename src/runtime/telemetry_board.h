#pragma once
// TelemetryBoard: what the Data Router hears each vehicle say about itself —
// armed state and flight mode (HEARTBEAT), battery (SYS_STATUS), GPS fix
// (GPS_RAW_INT) and its STATUSTEXTs — kept as a latest-value board for
// viewers (the web view's vehicle list), the way a ground station shows it.
//
// Flight mode names: PX4's custom_mode (main_mode << 16 | sub_mode << 24)
// when the heartbeat says MAV_AUTOPILOT_PX4, ArduCopter's mode numbers for
// MAV_AUTOPILOT_ARDUPILOTMEGA; otherwise "custom N".
//
// Thread safety: observe() on one thread (the ground-station thread: the
// router's tap); read() and pop_text() from one other thread (each entry a
// SeqLock, texts an SPSC queue: a full queue drops the newest, counted).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "common/relaxed_counter.h"
#include "common/seqlock.h"
#include "common/spsc_queue.h"
#include "common/time.h"
#include "mavlink/frame.h"

namespace hilsim::runtime {

struct VehicleTelemetry {
  std::uint64_t heartbeats = 0;
  TimeNs last_heartbeat_ns = 0;  // monotonic, 0: never
  std::uint8_t autopilot = 0, type = 0, base_mode = 0, system_status = 0;
  std::uint32_t custom_mode = 0;
  bool armed = false;
  std::array<char, 24> mode{};  // NUL-terminated
  std::int8_t battery_remaining_pct = -1;
  float battery_v = -1;
  std::int16_t gps_fix = -1;  // GPS_FIX_TYPE, -1: no GPS_RAW_INT yet
  std::int16_t satellites = -1;
  std::uint64_t texts = 0;
  std::array<char, 51> last_text{};
  std::uint8_t last_severity = 0;
};

struct StatusTextEntry {
  std::uint8_t sysid = 0;
  std::uint8_t severity = 0;
  TimeNs t_ns = 0;
  std::array<char, 51> text{};
};

// the flight mode's name as a ground station shows it
std::string flight_mode_name(std::uint8_t autopilot, std::uint8_t base_mode, std::uint32_t custom_mode);

class TelemetryBoard {
 public:
  // one entry per vehicle, found by its system id
  explicit TelemetryBoard(const std::vector<int>& sysids);

  void observe(const mavlink::Frame& frame, TimeNs now_ns);
  VehicleTelemetry read(std::size_t index) const { return entries_[index].read(); }
  bool pop_text(StatusTextEntry& out) { return texts_.try_pop(out); }
  std::uint64_t dropped_texts() const { return dropped_texts_; }

 private:
  int index_of(std::uint8_t sysid) const;
  std::vector<int> sysids_;
  std::vector<VehicleTelemetry> working_;  // the observer's copies
  std::unique_ptr<SeqLock<VehicleTelemetry>[]> entries_;
  SpscQueue<StatusTextEntry> texts_{256};
  RelaxedCounter dropped_texts_;
};

}  // namespace hilsim::runtime
