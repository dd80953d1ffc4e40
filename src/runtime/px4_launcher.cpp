#include "runtime/px4_launcher.h"

#include <sched.h>
#include <signal.h>

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "common/config.h"
#include "common/data_dirs.h"
#include "runtime/child_process.h"

namespace hilsim::runtime {

namespace fs = std::filesystem;

std::vector<std::pair<std::string, std::string>> read_px4_env_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot read the PX4 environment file");
  std::vector<std::pair<std::string, std::string>> out;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    const std::size_t start = line.find_first_not_of(" \t");
    if (start == std::string::npos || line[start] == '#') continue;
    const std::size_t eq = line.find('=');
    const std::string key = eq == std::string::npos ? "" : line.substr(start, eq - start);
    bool ok = !key.empty();
    for (char c : key) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
    if (!ok) throw ConfigError(path + ":" + std::to_string(n) + ": expected NAME=VALUE, got '" + line + "'");
    out.emplace_back(key, line.substr(eq + 1));
  }
  return out;
}

constexpr const char* kPx4TelemetryStreamsOff[] = {
    "ALTITUDE",    "ATTITUDE", "EXTENDED_SYS_STATE", "GLOBAL_POSITION_INT", "HOME_POSITION", "NAMED_VALUE_FLOAT",
    "RC_CHANNELS", "VFR_HUD",  "LINK_NODE_STATUS"};

void write_telemetry_rc(const std::string& path, const std::string& px4_rc, int local_port, int remote_port) {
  std::ofstream out(path);
  const std::string u = std::to_string(local_port);
  // PX4's own links first, unchanged; then one low-rate link for hilsim
  out << "#!/bin/sh\n"
         "# written by hilsim run --px4: PX4's MAVLink links, then one for hilsim's vehicle list\n"
         ". "
      << px4_rc << "\n"
      << "mavlink start -u " << u << " -o " << remote_port << " -r 20000 -m minimal\n"
      << "mavlink stream -u " << u << " -s SYS_STATUS -r 1\n"
      << "mavlink stream -u " << u << " -s GPS_RAW_INT -r 1\n";
  // the list reads HEARTBEAT, SYS_STATUS, GPS_RAW_INT and STATUSTEXT: the
  // minimal mode's other streams off (ATTITUDE at 10 Hz, GLOBAL_POSITION_INT
  // at 5 Hz...), each datagram one more wake-up of hilsim's router thread
  for (const char* stream : kPx4TelemetryStreamsOff) out << "mavlink stream -u " << u << " -s " << stream << " -r 0\n";
  if (!out.flush()) throw std::runtime_error(path + ": cannot write PX4's MAVLink start file");
}

Px4Launcher::Px4Launcher(const Scenario& scenario, const Px4LaunchOptions& options) : options_(options) {
  const fs::path build(options.build_dir);
  if (!fs::is_regular_file(build / "bin" / "px4") || !fs::is_directory(build / "etc")) {
    throw ConfigError("--px4 " + options.build_dir +
                      ": not a PX4 SITL build (expected bin/px4 and etc/, e.g. PX4-Autopilot/build/px4_sitl_default)");
  }
  for (const VehicleConfig& v : scenario.vehicles) {
    if (v.link.kind != LinkKind::kPx4SitlTcp) continue;
    const int expected = 4560 + v.instance;
    if (v.sysid != v.instance + 1) {
      throw ConfigError(scenario.file + ": vehicle '" + v.name + "': --px4 starts PX4 -i " +
                        std::to_string(v.instance) + ", which sets MAV_SYS_ID " + std::to_string(v.instance + 1) +
                        ", but the vehicle's sysid is " + std::to_string(v.sysid));
    }
    if (v.link.port != 0 && v.link.port != expected) {
      throw ConfigError(scenario.file + ": vehicle '" + v.name + "': --px4 starts PX4 -i " +
                        std::to_string(v.instance) + ", which connects to TCP " + std::to_string(expected) +
                        ", but the link port is " + std::to_string(v.link.port));
    }
    Px4Instance p;
    p.vehicle = v.name;
    p.instance = v.instance;
    p.work_dir = (fs::path(options.out_dir) / v.name).string();
    p.log_path = (fs::path(p.work_dir) / "px4.log").string();
    const std::string model = fs::path(v.model).stem().string();
    if (auto it = options.cpus.find(v.name); it != options.cpus.end()) p.cpu = it->second;
    p.env_file = find_data_file("scenarios", "px4/" + model + ".env");
    if (!p.env_file.empty()) read_px4_env_file(p.env_file);  // bad lines fail now, not in the child
    instances_.push_back(p);
  }
  if (instances_.empty()) throw ConfigError(scenario.file + ": --px4: no vehicle has a px4-sitl link");
}

Px4Launcher::~Px4Launcher() { stop(); }

bool Px4Launcher::started_up() {
  bool all = true;
  for (Px4Instance& p : instances_) {
    if (!p.started_up && p.pid > 0) {
      std::ifstream in(p.log_path);
      std::string line;
      while (!p.started_up && std::getline(in, line))
        p.started_up = line.find("Startup script returned") != std::string::npos;
    }
    all = all && p.started_up;
  }
  return all;
}

void Px4Launcher::start() {
  const fs::path build = fs::absolute(options_.build_dir);
  for (Px4Instance& p : instances_) {
    fs::create_directories(p.work_dir);
    const fs::path etc = fs::path(p.work_dir) / "etc";
    std::error_code ec;
    fs::remove(etc, ec);
    fs::create_directory_symlink(build / "etc", etc);
    ChildSpec c;
    c.env.emplace_back("PX4_SYS_AUTOSTART", options_.autostart);
    c.env.emplace_back("PX4_SIM_MODEL", options_.sim_model);
    if (options_.speed_factor > 0) {
      char speed[32];
      std::snprintf(speed, sizeof speed, "%g", options_.speed_factor);
      c.env.emplace_back("PX4_SIM_SPEED_FACTOR", speed);
    }
    if (!p.env_file.empty())
      for (auto& kv : read_px4_env_file(p.env_file)) c.env.push_back(kv);
    if (options_.telemetry_port > 0) {
      p.rc_dir = fs::absolute(fs::path(p.work_dir) / "hilsim-rc").string();
      fs::create_directories(p.rc_dir);
      write_telemetry_rc(p.rc_dir + "/px4-rc.mavlink", (build / "etc" / "init.d-posix" / "px4-rc.mavlink").string(),
                         px4_telemetry_local_port(p.instance), options_.telemetry_port);
      const char* path = std::getenv("PATH");
      c.env.emplace_back("PATH", p.rc_dir + ":" + (path ? path : "/usr/bin:/bin"));
    }
    c.argv = {(build / "bin" / "px4").string(), "-d", "-i", std::to_string(p.instance), (build / "etc").string()};
    c.work_dir = p.work_dir;
    c.log_path = p.log_path;
    c.cpu = p.cpu;
    p.pid = spawn_child(c);
  }
}

int Px4Launcher::release_background_threads() {
  // every CPU this process may use (hilsim's own affinity)
  cpu_set_t all;
  if (sched_getaffinity(0, sizeof all, &all) != 0 || CPU_COUNT(&all) < 2) return 0;
  int released = 0;
  for (const Px4Instance& p : instances_) {
    if (p.cpu < 0 || p.pid <= 0) continue;
    std::error_code ec;
    for (const auto& task : fs::directory_iterator("/proc/" + std::to_string(p.pid) + "/task", ec)) {
      // stat: "tid (comm) state ..."; after the comm, field 40 is rt_priority, 41 the policy
      std::ifstream in(task.path() / "stat");
      std::string stat;
      std::getline(in, stat);
      const std::size_t close = stat.rfind(')');
      if (close == std::string::npos) continue;
      std::istringstream fields(stat.substr(close + 2));
      std::vector<std::string> f{std::istream_iterator<std::string>(fields), {}};
      if (f.size() < 39) continue;
      const int rt_priority = std::atoi(f[37].c_str());
      const int policy = std::atoi(f[38].c_str());
      const bool chain = (policy == SCHED_FIFO || policy == SCHED_RR) && rt_priority >= kPx4LockstepPriority;
      if (chain) continue;
      const pid_t tid = static_cast<pid_t>(std::atoi(task.path().filename().c_str()));
      if (sched_setaffinity(tid, sizeof all, &all) == 0) ++released;
    }
  }
  return released;
}

int Px4Launcher::exited() {
  int n = 0;
  for (Px4Instance& p : instances_) n += child_exited(p.pid) ? 1 : 0;
  return n;
}

void Px4Launcher::stop() {
  std::vector<pid_t*> pids;
  for (Px4Instance& p : instances_) pids.push_back(&p.pid);
  stop_children(pids, SIGTERM, 3000);
}

}  // namespace hilsim::runtime
