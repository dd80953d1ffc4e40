#pragma once
// A running core for the web tests: one x500 without an autopilot (it steps
// freely at real-time pace in lockstep mode), on the flat world with a
// driven box and a fixed crate; no ground-station endpoint (ground_stations: []).
#include <chrono>
#include <memory>
#include <string>
#include <thread>

#include "runtime/core.h"
#include "runtime/scenario.h"

namespace hilsim::web::testing {

inline std::string web_test_yaml(const std::string& sync = "lockstep") {
  return "scenario: {name: web-test, sim_rate_hz: 250, sync: " + sync + ", seed: 3}\n" +
         "vehicles:\n"
         "  - {name: alpha, model: x500, pose: {north_m: 1.0, east_m: 2.0}, link: {kind: none}}\n"
         "ground_stations: []\n"
         "world:\n"
         "  file: " +
         std::string(HILSIM_SOURCE_DIR) + "/worlds/flat.xml\n" +
         "  objects:\n"
         "    - {name: cart, shape: box, size_m: [1, 1, 1], position_ned_m: [5, 0, -0.5], driven: true}\n"
         "    - {name: crate, shape: box, size_m: [1, 1, 1], position_ned_m: [-5, 0, -0.5]}\n";
}

struct RunningCore {
  explicit RunningCore(const std::string& yaml = web_test_yaml()) {
    runtime::RunOptions o;
    o.quiet = true;
    o.realtime = false;
    core = std::make_unique<runtime::FrameworkCore>(runtime::parse_scenario(yaml, "web-test.yaml"), o);
    core->start();
  }
  ~RunningCore() {
    core->request_stop();
    core->stop();
  }
  runtime::VehicleSession& alpha() { return *core->sessions()[0]; }
  // wall-clock wait until `done` holds (at most `timeout_s`)
  template <typename F>
  bool wait_for(F done, double timeout_s = 5.0) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < end) {
      if (done()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return done();
  }
  std::unique_ptr<runtime::FrameworkCore> core;
};

}  // namespace hilsim::web::testing
