// hilsim: the framework core's command line.
//   hilsim validate SCENARIO.yaml      check a scenario, print what it would start
//   hilsim run SCENARIO.yaml [...]     run it (see `hilsim run --help`)
//   hilsim route ENDPOINT... [...]     standalone MAVLink router
//   hilsim report DIR... [--out D]     timing logs -> Table 1 and PNG figures
#include <unistd.h>

#include <cstdio>
#include <functional>
#include <memory>
#include <cstring>
#include <string>
#include <vector>

#include "common/data_dirs.h"
#include "io/crash_report.h"
#include "router/route_command.h"
#include "runtime/core.h"
#include "runtime/run_command.h"
#include "runtime/scenario.h"
#include "web/web_server.h"

namespace {

int usage(FILE* out) {
  std::fputs(
      "usage: hilsim COMMAND [ARGS]\n"
      "  run SCENARIO.yaml [...]  run a scenario: vehicles, autopilot links, router (see hilsim run --help)\n"
      "  validate SCENARIO.yaml   check a scenario file and print the vehicles it defines\n"
      "  route ENDPOINT...        standalone MAVLink router (see hilsim route --help)\n"
      "  report DIR... [--out D]  turn --timing-log directories into Table 1 and PNG figures\n",
      out);
  return out == stderr ? 2 : 0;
}

int cmd_validate(int argc, char** argv) {
  if (argc != 1) {
    std::fputs("usage: hilsim validate SCENARIO.yaml\n", stderr);
    return 2;
  }
  try {
    const hilsim::runtime::Scenario sc = hilsim::runtime::load_scenario(argv[0]);
    // build every vehicle (model preset, sensors, environment) without opening links
    for (const auto& v : sc.vehicles) {
      try {
        const auto vehicle = hilsim::runtime::make_vehicle(sc, v);
        hilsim::runtime::check_fault_motors(v.faults, vehicle->model().actuator_count());
      } catch (const std::exception& e) {
        throw hilsim::ConfigError(sc.file + ": vehicle '" + v.name + "': " + e.what());
      }
    }
    std::shared_ptr<hilsim::world::World> world;
    if (sc.has_world) world = hilsim::runtime::make_world(sc);
    std::printf("%s: ok — scenario '%s', %zu vehicle(s), %.0f Hz, %s\n", argv[0], sc.name.c_str(), sc.vehicles.size(),
                sc.sim_rate_hz, hilsim::runtime::to_string(sc.sync));
    if (world)
      std::printf("  world %s: %zu obstacle geoms, %zu objects, %zu sound sources, %zu areas\n",
                  sc.world.file.empty() ? "(flat floor)" : sc.world.file.c_str(), world->obstacle_count(),
                  world->object_count(), sc.world.sounds.size(), sc.world.areas.size());
    for (const auto& v : sc.vehicles)
      std::printf("  %-12s sysid %3d  model %-8s link %-14s port %5d  pose N %.1f E %.1f\n", v.name.c_str(), v.sysid,
                  v.model.c_str(), hilsim::runtime::to_string(v.link.kind), v.link.port, v.pose.north_m, v.pose.east_m);
    for (const auto& v : sc.vehicles) {
      for (const auto& f : v.faults) std::printf("  %-12s fault %s\n", v.name.c_str(), describe(f).c_str());
      if (v.link.impair.in.any() || v.link.impair.out.any())
        std::printf("  %-12s autopilot link impaired: in %s; out %s\n", v.name.c_str(),
                    v.link.impair.in.describe().c_str(), v.link.impair.out.describe().c_str());
    }
    for (const auto& g : sc.ground_stations)
      if (g.impair.in.any() || g.impair.out.any())
        std::printf("  %s impaired: in %s; out %s\n", g.spec.c_str(), g.impair.in.describe().c_str(),
                    g.impair.out.describe().c_str());
    return 0;
  } catch (const hilsim::ConfigError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}

int cmd_report(int argc, char** argv) {
  std::vector<char*> args;
  std::string python = HILSIM_PYTHON, script = hilsim::find_data_file("tools", "report/hilsim_report.py");
  if (script.empty()) {
    std::fprintf(stderr, "error: tools/report/hilsim_report.py not found in %s\n",
                 hilsim::describe_data_dirs("tools").c_str());
    return 1;
  }
  args.push_back(python.data());
  args.push_back(script.data());
  for (int i = 0; i < argc; ++i) args.push_back(argv[i]);
  args.push_back(nullptr);
  execv(python.c_str(), args.data());
  std::fprintf(stderr, "error: cannot run %s: %s\n", python.c_str(), std::strerror(errno));
  return 1;
}

}  // namespace

// `hilsim run --web`: the live view beside the running core
std::function<void()> start_web(hilsim::runtime::FrameworkCore& core, const hilsim::runtime::RunCommand& cmd) {
  if (cmd.web.empty()) return {};
  hilsim::web::WebOptions o = hilsim::web::parse_web_address(cmd.web);
  o.readonly = cmd.web_readonly;
  o.token = cmd.web_token;
  auto server = std::make_shared<hilsim::web::WebServer>(core, o);
  server->start();
  std::fprintf(stderr, "hilsim: live view at %s%s\n", server->url().c_str(), o.readonly ? " (read-only)" : "");
  return [server] { server->stop(); };
}

int main(int argc, char** argv) {
  hilsim::io::install_crash_report("hilsim");
  if (argc < 2) return usage(stderr);
  const std::string cmd = argv[1];
  if (cmd == "-h" || cmd == "--help" || cmd == "help") return usage(stdout);
  if (cmd == "validate") return cmd_validate(argc - 2, argv + 2);
  if (cmd == "run") return hilsim::runtime::run_main(argc - 2, argv + 2, {start_web});
  if (cmd == "report") return cmd_report(argc - 2, argv + 2);
  if (cmd == "route") return hilsim::router::route_main(argc - 2, argv + 2);
  std::fprintf(stderr, "hilsim: unknown command '%s'\n", cmd.c_str());
  return usage(stderr);
}
