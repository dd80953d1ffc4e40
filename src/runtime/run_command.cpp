#include "runtime/run_command.h"

#include <pthread.h>
#include <signal.h>

#include <chrono>
#include <map>
#include <memory>
#include <cstdio>
#include <stdexcept>
#include <thread>

#include "io/endpoint_spec.h"
#include "io/io_error.h"
#include "runtime/ardupilot_launcher.h"
#include "runtime/px4_launcher.h"

namespace hilsim::runtime {
namespace {

double number(const std::string& flag, const std::string& v, double lo, double hi) {
  std::size_t used = 0;
  double d = 0;
  try {
    d = std::stod(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size() || d < lo || d > hi)
    throw std::invalid_argument(flag + ": expected a number in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                                "], got '" + v + "'");
  return d;
}

// a PX4 whose startup script never says it returned (an old build, a
// different log text) is not held longer than this
constexpr double kPx4StartupTimeoutS = 30;

}  // namespace

void StartupSpeedHold::hold(SessionControl& control) {
  const double speed = control.speed.load();
  if (speed > 0 && speed <= 1) return;
  held_.emplace_back(&control, speed);
  control.speed.store(1.0);
}

void StartupSpeedHold::release() {
  for (auto& [control, speed] : held_) {
    double expected = 1.0;
    control->speed.compare_exchange_strong(expected, speed);
  }
  held_.clear();
}

std::vector<std::string> colocated_vehicles(const Scenario& scenario, bool px4, bool ardupilot) {
  std::vector<std::string> out;
  for (const VehicleConfig& v : scenario.vehicles) {
    const bool launched =
        (px4 && v.link.kind == LinkKind::kPx4SitlTcp) || (ardupilot && v.link.kind == LinkKind::kArduPilotJson);
    if (launched && v.sync.value_or(scenario.sync) == SyncMode::kLockstep) out.push_back(v.name);
  }
  return out;
}

RunCommand parse_run_args(const std::vector<std::string>& args) {
  RunCommand c;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw std::invalid_argument(a + ": missing value");
      return args[++i];
    };
    if (a == "--timing-log")
      c.options.timing_dir = value();
    else if (a == "--speed")
      c.options.speed = number(a, value(), 0, 1e6);
    else if (a == "--duration")
      c.options.duration_s = number(a, value(), 0, 1e7);
    else if (a == "--tlog")
      c.options.tlog = value();
    else if (a == "--no-realtime")
      c.options.realtime = false;
    else if (a == "--no-colocate")
      c.colocate = false;
    else if (a == "--busy-poll")
      c.options.busy_poll = true;
    else if (a == "--quiet")
      c.options.quiet = true;
    else if (a == "--stats")
      c.stats_interval_s = number(a, value(), 0.1, 86400);
    else if (a == "--observe") {
      const std::string& spec = value();
      io::parse_endpoint_spec(spec);  // a bad spec fails here, naming itself
      c.options.observe.push_back(spec);
    } else if (a == "--px4")
      c.px4_build = value();
    else if (a == "--px4-out")
      c.px4_out = value();
    else if (a == "--ardupilot")
      c.ardupilot_dir = value();
    else if (a == "--ardupilot-out")
      c.ardupilot_out = value();
    else if (a == "--web")
      c.web = value();
    else if (a == "--web-readonly")
      c.web_readonly = true;
    else if (a == "--web-token") {
      c.web_token = value();
      if (c.web_token.size() < 8) throw std::invalid_argument("--web-token: expected at least 8 characters");
    } else if (a.rfind("--", 0) == 0)
      throw std::invalid_argument("unknown option '" + a + "'");
    else if (c.scenario.empty())
      c.scenario = a;
    else
      throw std::invalid_argument("more than one scenario file given ('" + c.scenario + "', '" + a + "')");
  }
  if (c.scenario.empty()) throw std::invalid_argument("no scenario file given");
  if (c.web_readonly && c.web.empty()) throw std::invalid_argument("--web-readonly needs --web [ADDR:]PORT");
  if (!c.web_token.empty() && c.web.empty()) throw std::invalid_argument("--web-token needs --web [ADDR:]PORT");
  return c;
}

int run_main(int argc, char** argv, const RunHooks& hooks) {
  const std::vector<std::string> args(argv, argv + argc);
  if (!args.empty() && (args[0] == "--help" || args[0] == "-h")) {
    std::puts(
        "usage: hilsim run SCENARIO.yaml [--timing-log DIR] [--speed X] [--duration S] [--tlog FILE]\n"
        "                  [--no-realtime] [--busy-poll] [--quiet] [--stats S] [--observe ENDPOINT]...\n"
        "                  [--px4 PX4_BUILD_DIR [--px4-out DIR]]\n"
        "                  [--ardupilot ARDUPILOT_DIR [--ardupilot-out DIR]] [--no-colocate]\n"
        "                  [--web [ADDR:]PORT [--web-readonly] [--web-token TOKEN]]\n"
        "  --web PORT  serve the live 3D view and control API (loopback unless ADDR is given; docs/web.md)\n"
        "  --observe ENDPOINT  hear a vehicle's MAVLink there (e.g. udp-server:127.0.0.1:14601) for the vehicle\n"
        "              list and the tlog, never routed or answered (for an autopilot that serves its own links)\n"
        "  --px4 DIR   start one unmodified PX4 SITL per px4-sitl vehicle (DIR: "
        "PX4-Autopilot/build/px4_sitl_default),\n"
        "              as px4 -d -i N with PX4_SYS_AUTOSTART=10016 and the preset's "
        "share/hilsim/scenarios/px4/MODEL.env;\n"
        "              each gets one more MAVLink instance (UDP 17570+N) aimed at an --observe endpoint;\n"
        "              logs in DIR/<vehicle>/px4.log under --px4-out (default out/px4); stopped with the run\n"
        "  --ardupilot DIR  start one unmodified ArduPilot SITL per ardupilot-json vehicle (DIR: an ArduPilot\n"
        "              checkout with build/sitl/bin/arducopter) with -I N, its SITL defaults, the preset's\n"
        "              share/hilsim/scenarios/ardupilot/MODEL.parm and SYSID_THISMAV; MAVLink on TCP 5760+10N;\n"
        "              working directories under --ardupilot-out (default out/ardupilot); killed with the run\n"
        "  --no-colocate  a launched lockstep autopilot and its vehicle's thread otherwise share one CPU\n"
        "              (they take turns: no cross-CPU wake-up per exchange; docs/performance.md)");
    return 0;
  }
  RunCommand cmd;
  try {
    cmd = parse_run_args(args);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hilsim run: error: %s\n", e.what());
    return 2;
  }
  // signals go to a watcher thread; every other thread has them blocked. A
  // shell starts background jobs with SIGINT ignored, and an ignored signal
  // that arrives before it is blocked is lost: `hilsim run ... & kill -INT $!`
  // would never stop it. Taken back to the default first (before the block,
  // a Ctrl-C simply ends the process; after it, the run stops cleanly).
  ::signal(SIGINT, SIG_DFL);
  ::signal(SIGTERM, SIG_DFL);
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  try {
    const Scenario sc = load_scenario(cmd.scenario);
    // PX4 SITL serves its own MAVLink; the launcher gives each PX4 one more
    // instance aimed here, heard for the vehicle list and never routed
    // (ArduPilot: its SERIAL2 as a UDP client of another)
    std::size_t px4_tap = 0, ardupilot_tap = 0;
    if (!cmd.px4_build.empty()) {
      px4_tap = cmd.options.observe.size();
      cmd.options.observe.push_back("px4-telemetry=udp-server:127.0.0.1:0");
    }
    if (!cmd.ardupilot_dir.empty()) {
      ardupilot_tap = cmd.options.observe.size();
      cmd.options.observe.push_back("ardupilot-telemetry=udp-server:127.0.0.1:0");
    }
    if (cmd.colocate) cmd.options.colocate = colocated_vehicles(sc, !cmd.px4_build.empty(), !cmd.ardupilot_dir.empty());
    FrameworkCore core(sc, cmd.options);
    std::map<std::string, int> cpus;
    for (const std::string& v : cmd.options.colocate)
      if (core.vehicle_cpu(v) >= 0) cpus[v] = core.vehicle_cpu(v);
    std::fprintf(stderr, "hilsim: running '%s' (%zu vehicle(s), %s, %.0f Hz)%s\n", sc.name.c_str(), sc.vehicles.size(),
                 to_string(sc.sync), sc.sim_rate_hz,
                 cmd.options.duration_s.value_or(sc.duration_s) > 0 ? "" : " until stopped (Ctrl-C)");
    std::unique_ptr<Px4Launcher> px4;
    if (!cmd.px4_build.empty()) {
      Px4LaunchOptions po;
      po.build_dir = cmd.px4_build;
      po.out_dir = cmd.px4_out;
      po.telemetry_port = core.observe_port(px4_tap);
      po.speed_factor = cmd.options.speed.value_or(sc.speed);
      po.cpus = cpus;
      px4 = std::make_unique<Px4Launcher>(sc, po);
    }
    std::unique_ptr<ArduPilotLauncher> ardupilot;
    if (!cmd.ardupilot_dir.empty()) {
      ArduPilotLaunchOptions ao;
      ao.dir = cmd.ardupilot_dir;
      ao.out_dir = cmd.ardupilot_out;
      if (cmd.options.speed) ao.speed = *cmd.options.speed;
      ao.telemetry_port = core.observe_port(ardupilot_tap);
      ao.cpus = cpus;
      ardupilot = std::make_unique<ArduPilotLauncher>(sc, ao);
    }
    std::thread watcher([&] {
      int sig = 0;
      sigwait(&set, &sig);
      if (sig != 0) core.request_stop();
    });
    core.start();
    StartupSpeedHold startup_hold;
    if (px4) {
      for (const Px4Instance& p : px4->instances())
        if (VehicleSession* v = core.session(p.vehicle); v && v->sync() == SyncMode::kLockstep)
          startup_hold.hold(v->control());
      // the core listens first; PX4 connects to it
      px4->start();
      for (const Px4Instance& p : px4->instances())
        std::fprintf(stderr, "hilsim: PX4 -i %d for '%s' (pid %d%s%s), log %s\n", p.instance, p.vehicle.c_str(),
                     static_cast<int>(p.pid),
                     p.cpu < 0 ? "" : (", on CPU " + std::to_string(p.cpu) + " with its vehicle").c_str(),
                     p.env_file.empty() ? "" : (", parameters " + p.env_file).c_str(), p.log_path.c_str());
    }
    if (ardupilot) {
      ardupilot->start();
      for (const ArduPilotInstance& a : ardupilot->instances())
        std::fprintf(stderr,
                     "hilsim: ArduPilot -I %d for '%s' (pid %d%s, sysid %d, MAVLink tcp:127.0.0.1:%d), log %s\n",
                     a.instance, a.vehicle.c_str(), static_cast<int>(a.pid),
                     a.cpu < 0 ? "" : (", on CPU " + std::to_string(a.cpu) + " with its vehicle").c_str(), a.sysid,
                     a.mavlink_tcp_port, a.log_path.c_str());
    }
    std::function<void()> stop_hooks;
    if (hooks.started) {
      try {
        stop_hooks = hooks.started(core, cmd);
      } catch (...) {
        core.request_stop();
        if (px4) px4->stop();
        if (ardupilot) ardupilot->stop();
        core.stop();
        pthread_kill(watcher.native_handle(), SIGTERM);
        watcher.join();
        throw;
      }
    }
    bool px4_up = px4 == nullptr;
    core.wait([&] {
      if (px4_up) return;
      const bool up = px4->started_up();
      if (!up && core.elapsed_s() < kPx4StartupTimeoutS) return;
      px4_up = true;
      px4->release_background_threads();
      if (!startup_hold.holding()) return;
      startup_hold.release();
      std::fprintf(stderr,
                   up ? "hilsim: PX4 started up: running at the scenario's speed\n"
                      : "hilsim: PX4's startup script has not returned after %.0f s: running at the "
                        "scenario's speed anyway\n",
                   kPx4StartupTimeoutS);
    });
    if (stop_hooks) stop_hooks();
    if (px4) px4->stop();
    if (ardupilot) ardupilot->stop();
    core.stop();
    pthread_kill(watcher.native_handle(), SIGTERM);  // release the watcher if no signal came
    watcher.join();
    core.print_summary(stdout);
    if (!cmd.options.timing_dir.empty())
      std::printf("timing logs: %s (run `hilsim report %s`)\n", cmd.options.timing_dir.c_str(),
                  cmd.options.timing_dir.c_str());
    return 0;
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "hilsim run: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hilsim run: error: %s\n", e.what());
    return 1;
  }
}

}  // namespace hilsim::runtime
