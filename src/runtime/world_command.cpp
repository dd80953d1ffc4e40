#include "runtime/world_command.h"

#include <pthread.h>
#include <signal.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <thread>

#include "runtime/scenario.h"
#include "runtime/world_server.h"

namespace hilsim::runtime {
namespace {

int usage(std::FILE* out) {
  std::fputs(
      "usage: hilsim-world [--listen HOST:PORT] [--sim-rate HZ] [--quiet] WORLD\n"
      "  WORLD          a world file (e.g. obstacles.xml, found in share/hilsim/worlds) or a\n"
      "                 scenario .yaml whose world: section says what to serve\n"
      "  --listen       control port address (default 127.0.0.1:14700)\n"
      "  --sim-rate HZ  the clients' sim rate, for reactions and sensor timing (default 250,\n"
      "                 or the scenario's)\n",
      out);
  return out == stdout ? 0 : 2;
}

}  // namespace

int world_command(int argc, char** argv) {
  WorldServerOptions o;
  std::string what;
  bool rate_given = false;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") return usage(stdout);
    if (a == "--quiet") {
      o.quiet = true;
    } else if ((a == "--listen" || a == "--sim-rate") && i + 1 < argc) {
      const std::string v = argv[++i];
      if (a == "--sim-rate") {
        o.sim_rate_hz = std::atof(v.c_str());
        rate_given = true;
        if (!(o.sim_rate_hz >= 50 && o.sim_rate_hz <= 10000)) {
          std::fprintf(stderr, "hilsim-world: error: --sim-rate %s: expected 50..10000 Hz\n", v.c_str());
          return 2;
        }
      } else {
        const auto colon = v.rfind(':');
        const long port = colon == std::string::npos ? -1 : std::strtol(v.c_str() + colon + 1, nullptr, 10);
        if (port < 0 || port > 65535) {
          std::fprintf(stderr, "hilsim-world: error: --listen %s: expected HOST:PORT\n", v.c_str());
          return 2;
        }
        o.host = v.substr(0, colon);
        o.port = static_cast<std::uint16_t>(port);
      }
    } else if (!a.empty() && a[0] != '-' && what.empty()) {
      what = a;
    } else {
      return usage(stderr);
    }
  }
  if (what.empty()) return usage(stderr);
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  try {
    const std::string ext = std::filesystem::path(what).extension().string();
    if (ext == ".yaml" || ext == ".yml") {
      const Scenario sc = load_scenario(what);
      if (!sc.has_world) throw ConfigError(what + ": no world: section to serve");
      if (!sc.world.address.empty())
        throw ConfigError(what + ": its world is served elsewhere (" + sc.world.address + ")");
      o.world = sc.world;
      o.name = sc.name;
      if (!rate_given) o.sim_rate_hz = sc.sim_rate_hz;
    } else {
      o.world.file = world::find_world_file(what, std::filesystem::current_path().string());
      o.name = std::filesystem::path(o.world.file).stem().string();
    }
    WorldServer server(o);
    std::fprintf(stderr, "hilsim-world: serving '%s' (%s, %zu obstacle geoms, %zu objects) on udp %s:%u\n",
                 o.name.c_str(), o.world.file.empty() ? "flat floor" : o.world.file.c_str(),
                 server.world()->obstacle_count(), server.world()->object_count(), o.host.c_str(),
                 server.control_port());
    std::thread watcher([&] {
      int sig = 0;
      sigwait(&set, &sig);
      server.stop();
    });
    server.run();
    watcher.join();
    const WorldServerStats& s = server.stats();
    std::printf("hilsim-world: %zu vehicle(s), %llu datagrams, %llu poses, %llu rejected, %llu out of order\n",
                server.vehicle_count(), static_cast<unsigned long long>(s.datagrams),
                static_cast<unsigned long long>(s.poses), static_cast<unsigned long long>(s.rejected),
                static_cast<unsigned long long>(s.out_of_order));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hilsim-world: error: %s\n", e.what());
    return 1;
  }
}

}  // namespace hilsim::runtime
