// libFuzzer target for what the reference autopilot reads from ground
// stations and companions, and from its parameter file. First byte:
//   'P' a parameter file: ParameterSet::load_string on the autopilot's own
//       table (a rejection is a runtime_error naming the line)
//   other: records [len][msgid][link+flags][payload...] packed as valid
//       MAVLink 2 frames of a known message (so the CRC does not stop them),
//       sent to MavlinkServices on the GCS or the onboard link with time
//       moving on: commands, mission upload/download, parameter protocol,
//       offboard setpoints, landing targets, all at once
// Must never crash, hang or throw.
// (cmake --preset fuzz: autopilot_inputs_fuzz; ctest: fuzz_smoke.autopilot_inputs_fuzz)
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <stdexcept>
#include <string>

#include "autopilot/flight_controller.h"
#include "autopilot/mavlink_services.h"
#include "mavlink/encoder.h"
#include "mavlink/message_table.h"
#include "mavlink/parser.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hilsim;
  using namespace hilsim::autopilot;
  if (size == 0) return 0;
  FlightController fc{FlightControllerConfig{}};
  if (data[0] == 'P') {
    try {
      fc.parameters().load_string(std::string(reinterpret_cast<const char*>(data + 1), size - 1), "fuzz.params");
    } catch (const std::runtime_error&) {}
    return 0;
  }
  MavlinkServicesConfig cfg;
  MavlinkServices services(fc, cfg);
  const int gcs = services.add_link("gcs", LinkProfile::kGcs);
  const int onboard = services.add_link("onboard", LinkProfile::kOnboard);
  const std::span<const mavlink::MessageInfo> table = mavlink::message_table();
  mavlink::Parser parser;
  std::uint64_t t_us = 1000000;
  std::uint8_t seq = 0;
  std::uint64_t packed_frames = 0;
  std::size_t at = 1;
  while (at + 3 <= size) {
    const std::size_t len = data[at];
    // the byte is a message id where one exists (76 COMMAND_LONG, 44 MISSION_COUNT, ...), else a table index
    const mavlink::MessageInfo* known = mavlink::message_info(data[at + 1]);
    const mavlink::MessageInfo& info = known ? *known : table[data[at + 1] % table.size()];
    const std::uint8_t flags = data[at + 2];
    at += 3;
    const std::size_t n = std::min({len, size - at, static_cast<std::size_t>(info.max_len)});
    const mavlink::RawMessageSpec spec{info.msgid, info.crc_extra, info.max_len};
    // from a GCS (255/190) or a companion (our system, component 191)
    const bool from_gcs = (flags & 1) == 0;
    const mavlink::Frame packed =
        mavlink::encode_frame(spec, data + at, n, from_gcs ? 255 : cfg.identity.sysid, from_gcs ? 190 : 191, seq++);
    at += n;
    ++packed_frames;
    parser.feed(packed.data(), packed.size(),
                [&](const mavlink::Frame& f) { services.handle(from_gcs ? gcs : onboard, f, t_us); });
    // time moves on: streams, timeouts, retries
    t_us += 1000 * (1 + (flags >> 4));
    if (flags & 2) services.update(t_us);
    services.outbox(gcs).clear();
    services.outbox(onboard).clear();
  }
  for (int i = 0; i < 10; ++i) services.update(t_us += 4000);
  // the harness's own check: every record reached the services as a valid frame
  if (services.counters().frames_in != packed_frames) std::abort();
  return 0;
}
