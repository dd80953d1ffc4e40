#pragma once
// ArduPilotLauncher: `hilsim run SCENARIO --ardupilot ARDUPILOT_DIR` — one
// unmodified ArduPilot SITL process per vehicle with an ardupilot-json link,
// started as ArduPilot's sim_vehicle.py starts one with `-f JSON`:
//   working directory  OUT/<vehicle>/ (eeprom.bin, logs/, terrain)
//   command            DIR/build/sitl/bin/arducopter (ardurover for a rover
//                      preset) --model JSON:HOST -I N --speedup S
//                      --home LAT,LON,ALT,YAW --defaults FILES --serial0 tcp:0
//                      (SERIAL0 on TCP 5760 + 10 N without SITL's default
//                      `wait`: it boots with no ground station connected)
//   defaults           DIR/Tools/autotest/default_params/copter.parm (rover.parm),
//                      then share/hilsim/scenarios/ardupilot/<model>.parm when
//                      there is one (iris.parm: the X frame), then
//                      OUT/<vehicle>/hilsim.parm, written here: SYSID_THISMAV =
//                      the vehicle's system id, so a fleet's vehicles differ
//   home               the scenario's origin: hilsim reports positions NED
//                      from it, and ArduPilot places them relative to --home
//   speedup            the scenario's speed cap (1 when uncapped: ArduPilot
//                      paces itself on this link)
//   telemetry          with a telemetry port P: SERIAL2 as a UDP client of
//                      127.0.0.1:P (`--serial2 udpclient:127.0.0.1:P`,
//                      SERIAL2_PROTOCOL 2, SR2_EXT_STAT 2 in hilsim.parm), an
//                      observe-only endpoint of hilsim's router, for the
//                      vehicle list (SERIAL2's TCP 5763+10N is then not served)
//   CPU                pinned to its vehicle's CPU in the core when given one
//   output             OUT/<vehicle>/arducopter.log
// Instance N sends its servo packets to UDP 9002 + 10 N and serves its
// MAVLink on TCP 5760 + 10 N (SERIAL0), so each vehicle's link port must be
// 9002 + 10 × its instance (the default). ArduPilot SITL ignores SIGTERM;
// stop() kills each process group.
//
// Thread safety: one owner thread.

#include <sys/types.h>

#include <map>
#include <string>
#include <vector>

#include "runtime/scenario.h"

namespace hilsim::runtime {

struct ArduPilotLaunchOptions {
  std::string dir;  // an ArduPilot checkout with build/sitl/bin/arducopter
  std::string out_dir = "out/ardupilot";
  double speed = -1;  // ArduPilot's --speedup; < 0: the scenario's speed cap (1 when uncapped)
  int telemetry_port = 0;  // UDP port on 127.0.0.1 for SERIAL2; 0: none
  // vehicle -> the CPU its ArduPilot runs on, its thread's CPU in the core
  // (FrameworkCore::vehicle_cpu); a vehicle not named here runs anywhere
  std::map<std::string, int> cpus;
};

struct ArduPilotInstance {
  std::string vehicle;
  int instance = 0;
  int sysid = 1;
  std::string work_dir, log_path;
  std::vector<std::string> argv;  // the whole command line
  int mavlink_tcp_port = 5760;  // SERIAL0, where a ground station connects
  pid_t pid = -1;  // while it runs; also its process group
  int cpu = -1;  // the CPU it is pinned to; -1: none
};

class ArduPilotLauncher {
 public:
  // checks the checkout (the binary, the defaults) and every vehicle's
  // link; throws ConfigError naming the vehicle or the missing file
  ArduPilotLauncher(const Scenario& scenario, const ArduPilotLaunchOptions& options);
  ~ArduPilotLauncher();
  ArduPilotLauncher(const ArduPilotLauncher&) = delete;
  ArduPilotLauncher& operator=(const ArduPilotLauncher&) = delete;

  void start();  // throws std::runtime_error when a process cannot be started
  void stop();
  const std::vector<ArduPilotInstance>& instances() const { return instances_; }
  int exited();  // instances whose process has exited (checked without waiting)

 private:
  ArduPilotLaunchOptions options_;
  std::vector<ArduPilotInstance> instances_;
};

}  // namespace hilsim::runtime
