#pragma once
// Px4Launcher: `hilsim run SCENARIO --px4 BUILD_DIR` — one unmodified PX4
// SITL process per vehicle with a px4-sitl link, started as PX4's own
// sitl_multiple_run.sh starts them:
//   working directory  OUT/<vehicle>/ (parameters, logs, mission store), with
//                      an `etc` link to BUILD_DIR/etc
//   command            BUILD_DIR/bin/px4 -d -i N BUILD_DIR/etc
//   environment        PX4_SYS_AUTOSTART (default 10016), PX4_SIM_MODEL
//                      (default none_iris), and the PX4_PARAM_<NAME> lines
//                      of the preset's parameter file share/hilsim/scenarios/
//                      px4/<model>.env when there is one (x500.env)
//                      PX4_SIM_SPEED_FACTOR (the scenario's speed cap)
//   CPU                pinned to its vehicle's CPU in the core when given one
//                      (lockstep: the two take turns, FrameworkCore's colocate)
//   output             OUT/<vehicle>/px4.log (stdout and stderr)
//   telemetry          with a telemetry port P: one more PX4 MAVLink instance
//                      (`mavlink start -u 17570+N -o P -m minimal`, plus
//                      SYS_STATUS and GPS_RAW_INT at 1 Hz) aimed at hilsim's
//                      observe-only endpoint, for the vehicle list. It goes in
//                      through PX4's own hook: rcS sources px4-rc.mavlink from
//                      PATH, so OUT/<vehicle>/hilsim-rc/px4-rc.mavlink (PX4's
//                      file, then that line) is put first on the PATH.
// PX4 instance N connects to TCP 4560+N, so each vehicle's link port must be
// 4560 + its instance (the default), and PX4 sets MAV_SYS_ID N+1, so the
// vehicle's system id must be N+1 (the default). stop() sends SIGTERM to each PX4's
// process group, waits up to 3 s, then SIGKILL: nothing is left running.
//
// Thread safety: one owner thread.

#include <sys/types.h>

#include <map>
#include <string>
#include <vector>

#include "runtime/scenario.h"

namespace hilsim::runtime {

struct Px4LaunchOptions {
  std::string build_dir;  // PX4-Autopilot/build/px4_sitl_default
  std::string out_dir = "out/px4";  // one working directory per vehicle below it
  std::string autostart = "10016";  // PX4_SYS_AUTOSTART
  std::string sim_model = "none_iris";  // PX4_SIM_MODEL
  int telemetry_port = 0;  // UDP port on 127.0.0.1 for the extra MAVLink instance; 0: none
  double speed_factor = 0;  // PX4_SIM_SPEED_FACTOR (the scenario's speed cap); <= 0: not set
  // vehicle -> the CPU its PX4 runs on, the CPU of its thread in the core
  // (FrameworkCore::vehicle_cpu); a vehicle not named here runs anywhere
  std::map<std::string, int> cpus;
};

// PX4 instance N's local UDP port for that instance (clear of PX4's own
// 14540+N, 14580+N, 18570+N, 13030+N, 14280+N for N < 1000)
inline int px4_telemetry_local_port(int instance) { return 17570 + instance; }

struct Px4Instance {
  std::string vehicle;
  int instance = 0;
  std::string work_dir, log_path, env_file;  // env_file empty: none for this model
  std::string rc_dir;  // the PATH entry with hilsim's px4-rc.mavlink; empty: no telemetry instance
  pid_t pid = -1;  // the px4 process while it runs; also its process group (the start script's shell and helpers)
  int cpu = -1;  // the CPU it is pinned to; -1: none
  bool started_up = false;  // its log said its startup script returned (started_up())
};

class Px4Launcher {
 public:
  // checks the build (bin/px4, etc/) and every vehicle's link; throws
  // ConfigError naming the vehicle or the missing file
  Px4Launcher(const Scenario& scenario, const Px4LaunchOptions& options);
  ~Px4Launcher();
  Px4Launcher(const Px4Launcher&) = delete;
  Px4Launcher& operator=(const Px4Launcher&) = delete;

  void start();  // throws std::runtime_error when a process cannot be started
  void stop();
  const std::vector<Px4Instance>& instances() const { return instances_; }
  // instances whose process has exited (checked without waiting)
  int exited();
  // true once every instance's startup script (rcS) has returned, as its log
  // says ("Startup script returned ..."); reads the logs of those not there yet
  bool started_up();
  // a co-located PX4 (cpu >= 0) is one process pinned to its vehicle's CPU;
  // once it has started up, the threads outside its lockstep chain (below
  // SCHED_FIFO kPx4LockstepPriority: MAVLink, logger, navigator, dataman, the
  // shell) get every CPU back. At the speed PX4 can reach, the chain and
  // hilsim keep that CPU busy, and the MAVLink threads (FIFO 50) pinned
  // there got no time at all: no ground-station link at 32x. Returns how
  // many threads it released.
  int release_background_threads();
  static constexpr int kPx4LockstepPriority = 80;

 private:
  Px4LaunchOptions options_;
  std::vector<Px4Instance> instances_;
};

// PX4's px4-rc.mavlink (sourced), then the telemetry instance (see above)
void write_telemetry_rc(const std::string& path, const std::string& px4_rc, int local_port, int remote_port);

// KEY=VALUE lines of a PX4 environment file (comments and blanks skipped);
// throws ConfigError naming the file and line of anything else
std::vector<std::pair<std::string, std::string>> read_px4_env_file(const std::string& path);

}  // namespace hilsim::runtime
