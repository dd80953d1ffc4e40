// libFuzzer target for the web view's control API (POST /api/sim, /api/fault,
// /api/drive; docs/web.md): any body, on any target, against a core with one
// vehicle and a driven object. Every request must be answered -- 200 or a 4xx
// / 503 with a JSON {"error": ...} body -- never throw, crash or hang.
// The first byte picks the target.
// (cmake --preset fuzz: control_api_fuzz; ctest: fuzz_smoke.control_api_fuzz)
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "runtime/core.h"
#include "runtime/scenario.h"
#include "web/control_api.h"

namespace {

void check(bool ok) {
  if (!ok) std::abort();
}

hilsim::runtime::FrameworkCore& core() {
  static std::unique_ptr<hilsim::runtime::FrameworkCore> c = [] {
    hilsim::runtime::RunOptions o;
    o.quiet = true;
    o.realtime = false;
    const std::string yaml =
        "scenario: {name: fuzz, sim_rate_hz: 250, sync: lockstep}\n"
        "vehicles:\n  - {name: alpha, model: " HILSIM_SOURCE_DIR
        "/models/presets/x500.yaml, link: {kind: none}}\n"
        "ground_stations: []\n"
        "world:\n  objects:\n"
        "    - {name: cart, shape: box, size_m: [1, 1, 1], position_ned_m: [5, 0, -0.5], driven: true}\n";
    return std::make_unique<hilsim::runtime::FrameworkCore>(hilsim::runtime::parse_scenario(yaml, "fuzz.yaml"), o);
  }();
  return *c;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hilsim;
  if (size == 0) return 0;
  static web::ControlApi api(core(), false);
  static web::ControlApi readonly(core(), true);
  static const char* targets[] = {"/api/sim", "/api/fault", "/api/drive", "/api/nothing", "/"};
  const std::string target = targets[data[0] % 5];
  const std::string body(reinterpret_cast<const char*>(data + 1), size - 1);
  web::ControlApi& which = (data[0] & 0x80) ? readonly : api;
  const web::ApiResponse r = which.post(target, body);
  check(r.status == 200 || (r.status >= 400 && r.status < 500) || r.status == 503);
  const nlohmann::json j = nlohmann::json::parse(r.body, nullptr, false);
  check(!j.is_discarded() && j.is_object());
  check(r.status == 200 ? j.contains("ok") : j.contains("error"));
  if (&which == &readonly) check(r.status != 200);
  api.tick(static_cast<double>(data[0]) * 0.01);
  // the requests the session would take: drained here, as its thread would
  runtime::FaultSpec f;
  while (core().sessions()[0]->control().fault_requests.try_pop(f)) check(f.motor >= 0);
  return 0;
}
