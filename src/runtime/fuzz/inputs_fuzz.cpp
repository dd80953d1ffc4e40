// libFuzzer target for what the core reads from users and autopilots; the
// first byte picks the input:
//   'S' a scenario file (YAML): parse_scenario, faults and impairments included
//   'F' one fault entry as the control API gets it (JSON is YAML): parse_fault
//   'A' an ArduPilot SITL servo packet (JSON link): parse_servo_packet
//   other: a byte stream from a PX4 simulator link: every frame through
//       decode_actuator_controls (HIL_ACTUATOR_CONTROLS)
// A rejection is a ConfigError (naming file, line and key) or an empty
// optional; anything else escaping -- another exception, a crash -- is a bug.
// (cmake --preset fuzz: runtime_inputs_fuzz; ctest: fuzz_smoke.runtime_inputs_fuzz)
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <algorithm>
#include <cstdlib>
#include <string>

#include "common/config.h"
#include "mavlink/parser.h"
#include "runtime/ardupilot_json.h"
#include "runtime/fault_schedule.h"
#include "runtime/hil_messages.h"
#include "runtime/scenario.h"

namespace {

void check(bool ok) {
  if (!ok) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hilsim;
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  switch (data[0]) {
    case 'S':
      // a world (MuJoCo, files) is the world parser's to fuzz; here the scenario's own keys
      if (text.find("world") != std::string::npos) return 0;
      try {
        const runtime::Scenario sc = runtime::parse_scenario(text, "fuzz.yaml");
        check(!sc.vehicles.empty());
        for (const auto& v : sc.vehicles)
          for (const auto& f : v.faults) check(f.at_s >= 0 && f.duration_s >= 0 && std::isfinite(f.value));
      } catch (const ConfigError&) {}
      return 0;
    case 'F':
      try {
        const runtime::FaultSpec f = runtime::parse_fault(ConfigNode::load_string(text, "request"), false, -1, 8);
        check(f.motor >= 0 && f.motor < 8);
        check(f.vector.allFinite() && f.vector2.allFinite());
      } catch (const ConfigError&) {}
      return 0;
    case 'A': {
      // a sequence of datagrams, each as long as a 16-channel packet (the last one shorter),
      // through the frame tracking of the JSON link
      runtime::ArduPilotJsonProtocol proto;
      for (std::size_t at = 1; at < size; at += 40) {
        const auto p = runtime::parse_servo_packet(data + at, std::min<std::size_t>(40, size - at));
        if (!p) continue;
        check(p->channels == 16 || p->channels == 32);
        const runtime::FrameDecision d = proto.on_packet(*p);
        check(std::isfinite(d.dt_s) && d.dt_s >= 0);
        const sim::ActuatorInput u = runtime::ArduPilotJsonProtocol::actuators_from_pwm(*p, 8);
        for (double c : u.controls) check(c >= 0 && c <= 1);
      }
      return 0;
    }
    default: {
      mavlink::Parser parser;
      parser.feed(data + 1, size - 1, [](const mavlink::Frame& f) {
        if (const auto cmd = runtime::decode_actuator_controls(f))
          for (double c : cmd->input.controls) check(c >= -1 && c <= 1);  // a NaN never reaches the model
      });
      return 0;
    }
  }
}
