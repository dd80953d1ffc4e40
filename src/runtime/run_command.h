#pragma once
// `hilsim run SCENARIO.yaml [OPTIONS]`: start the framework core for a
// scenario, run it until its duration (sim time) or SIGINT/SIGTERM, print
// a per-vehicle summary, write timing logs.
//
//   --timing-log DIR   write core_<vehicle>.csv (see `hilsim report`)
//   --speed X          lockstep real-time factor cap (1 = real time, 0 = unlimited)
//   --duration S       override the scenario's duration (sim seconds; 0 = until stopped)
//   --tlog FILE        every frame the Data Router routed, in QGroundControl's .tlog format
//   --no-realtime      don't try SCHED_FIFO / mlockall
//   --busy-poll        event-driven shards spin instead of blocking (lowest latency, burns a core each;
//                      at normal priority: a never-sleeping SCHED_FIFO thread meets the RT throttle)
//   --quiet            no per-vehicle log lines
//   --stats S          print the router's statistics every S seconds
//   --observe SPEC     an observe-only router endpoint (vehicle list, tlog; core.h RunOptions::observe)
//   --px4 BUILD_DIR    start one unmodified PX4 SITL per px4-sitl vehicle (px4_launcher.h),
//                      working directories and logs under --px4-out (default out/px4)
//   --px4-out DIR
//   --ardupilot DIR    start one unmodified ArduPilot SITL per ardupilot-json vehicle
//                      (ardupilot_launcher.h), under --ardupilot-out (default out/ardupilot)
//   --ardupilot-out DIR
//   --no-colocate      with --px4/--ardupilot: leave each lockstep autopilot and its
//                      vehicle's thread unpinned (by default they share one CPU: RunOptions::colocate)
//   --web [ADDR:]PORT  serve the live view (src/web, added by the hilsim program through RunHooks)
//   --web-readonly     the view's control API refuses commands
//   --web-token T      control needs T (beyond loopback a random one is made anyway)

#include <functional>
#include <string>
#include <vector>

#include "runtime/core.h"

namespace hilsim::runtime {

struct RunCommand {
  std::string scenario;
  RunOptions options;
  double stats_interval_s = 0;
  std::string px4_build;  // --px4: launch PX4 SITL instances
  std::string px4_out = "out/px4";  // --px4-out
  std::string ardupilot_dir;  // --ardupilot: launch ArduPilot SITL instances
  std::string ardupilot_out = "out/ardupilot";  // --ardupilot-out
  bool colocate = true;  // --no-colocate turns it off
  std::string web;  // --web ADDR:PORT (empty: no view)
  bool web_readonly = false;
  std::string web_token;
};

// What the program adds around a run from layers above runtime (the web
// view): `started` is called once the core runs and returns what stops it
// (called before the core stops). Throwing from it ends the run with the error.
struct RunHooks {
  std::function<std::function<void()>(FrameworkCore&, const RunCommand&)> started;
};

// Launched PX4s start up at real time: PX4's startup script waits on
// simulated time (`mavlink start` gives its new instance 100 ms of it, 3 ms of
// wall time at 32x), and on a busy 2-core machine PX4 came up without any
// MAVLink link in about one start in three at 32x. hold() caps a lockstep
// session that would run faster than real time (or uncapped) at 1x until
// release(), which gives each its speed back unless something else (the web
// view) changed it meanwhile.
class StartupSpeedHold {
 public:
  void hold(SessionControl& control);
  void release();
  bool holding() const { return !held_.empty(); }

 private:
  std::vector<std::pair<SessionControl*, double>> held_;
};

// the vehicles whose autopilot this run launches (px4-sitl with --px4,
// ardupilot-json with --ardupilot) and that run in lockstep: each shares a
// CPU with its autopilot (RunOptions::colocate)
std::vector<std::string> colocated_vehicles(const Scenario& scenario, bool px4, bool ardupilot);

// throws std::invalid_argument naming the bad argument
RunCommand parse_run_args(const std::vector<std::string>& args);
int run_main(int argc, char** argv, const RunHooks& hooks = {});

}  // namespace hilsim::runtime
