#include "runtime/ardupilot_launcher.h"

#include <signal.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "common/config.h"
#include "common/data_dirs.h"
#include "runtime/child_process.h"
#include "sim/model_preset.h"

namespace hilsim::runtime {

namespace fs = std::filesystem;

namespace {

// "multirotor" or "rover": which ArduPilot vehicle flies the preset
std::string preset_type(const Scenario& scenario, const VehicleConfig& v) {
  const std::string path = sim::find_model_preset(v.model, sim::default_model_search_path());
  if (path.empty()) throw ConfigError(scenario.file + ": vehicle '" + v.name + "': model '" + v.model + "' not found");
  return ConfigNode::load_file(path).get_string("type", "multirotor");
}

std::string fixed(double x, int digits) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", digits, x);
  return buf;
}

}  // namespace

ArduPilotLauncher::ArduPilotLauncher(const Scenario& scenario, const ArduPilotLaunchOptions& options)
    : options_(options) {
  const fs::path dir = fs::absolute(options.dir);
  for (const VehicleConfig& v : scenario.vehicles) {
    if (v.link.kind != LinkKind::kArduPilotJson) continue;
    const std::string type = preset_type(scenario, v);
    if (type != "multirotor" && type != "rover")
      throw ConfigError(scenario.file + ": vehicle '" + v.name +
                        "': --ardupilot flies multirotor and rover presets, not '" + type + "'");
    const std::string program = type == "rover" ? "ardurover" : "arducopter";
    const fs::path bin = dir / "build" / "sitl" / "bin" / program;
    if (!fs::is_regular_file(bin))
      throw ConfigError("--ardupilot " + options.dir + ": no " + bin.string() +
                        " (in the checkout: ./waf configure --board sitl && ./waf " +
                        (type == "rover" ? "rover" : "copter") + ")");
    const fs::path defaults =
        dir / "Tools" / "autotest" / "default_params" / (type == "rover" ? "rover.parm" : "copter.parm");
    if (!fs::is_regular_file(defaults))
      throw ConfigError("--ardupilot " + options.dir + ": no " + defaults.string() + " (not an ArduPilot checkout?)");
    const int expected = 9002 + 10 * v.instance;
    if (v.link.port != expected)
      throw ConfigError(scenario.file + ": vehicle '" + v.name + "': --ardupilot starts ArduPilot -I " +
                        std::to_string(v.instance) + ", which sends to UDP " + std::to_string(expected) +
                        ", but the link port is " +
                        (v.link.port == 0 ? std::string("'any'") : std::to_string(v.link.port)));
    ArduPilotInstance a;
    a.vehicle = v.name;
    if (auto it = options.cpus.find(v.name); it != options.cpus.end()) a.cpu = it->second;
    a.instance = v.instance;
    a.sysid = v.sysid;
    if (a.sysid < 1 || a.sysid > 255)
      throw ConfigError(scenario.file + ": vehicle '" + v.name + "': ArduPilot needs a system id 1..255");
    a.work_dir = fs::absolute(fs::path(options.out_dir) / v.name).string();
    a.log_path = (fs::path(a.work_dir) / (program + ".log")).string();
    a.mavlink_tcp_port = 5760 + 10 * v.instance;
    std::string files = defaults.string();
    const std::string model = fs::path(v.model).stem().string();
    const std::string preset_parm = find_data_file("scenarios", "ardupilot/" + model + ".parm");
    if (!preset_parm.empty()) files += "," + fs::absolute(preset_parm).string();
    files += "," + (fs::path(a.work_dir) / "hilsim.parm").string();
    const double cap = options.speed >= 0 ? options.speed : scenario.speed;
    const double speedup = cap > 0 ? cap : 1.0;
    a.argv = {bin.string(), "--model", "JSON:" + v.link.host, "-I", std::to_string(v.instance), "--speedup",
              fixed(speedup, 3), "--home",
              fixed(scenario.origin.lat_deg, 7) + "," + fixed(scenario.origin.lon_deg, 7) + "," +
                  fixed(scenario.origin.alt_m, 2) + "," + fixed(v.pose.yaw_deg, 1),
              "--defaults", files,
              // SERIAL0 stays TCP 5760 + 10 N, but the boot does not wait for a
              // ground station on it (SITL's default is tcp:0:wait): the fleet
              // flies its scenario, and a GCS connects when it likes
              "--serial0", "tcp:0"};
    if (options.telemetry_port > 0) {
      a.argv.push_back("--serial2");
      a.argv.push_back("udpclient:127.0.0.1:" + std::to_string(options.telemetry_port));
    }
    instances_.push_back(a);
  }
  if (instances_.empty()) throw ConfigError(scenario.file + ": --ardupilot: no vehicle has an ardupilot-json link");
}

ArduPilotLauncher::~ArduPilotLauncher() { stop(); }

void ArduPilotLauncher::start() {
  for (ArduPilotInstance& a : instances_) {
    fs::create_directories(a.work_dir);
    const fs::path parm = fs::path(a.work_dir) / "hilsim.parm";
    {
      std::ofstream out(parm);
      out << "# written by hilsim run --ardupilot for vehicle '" << a.vehicle << "'\n"
          << "SYSID_THISMAV " << a.sysid << "\n";
      if (options_.telemetry_port > 0)
        out << "# SERIAL2: MAVLink 2 to hilsim's vehicle list, SYS_STATUS and GPS_RAW_INT at 2 Hz\n"
               "SERIAL2_PROTOCOL 2\nSR2_EXT_STAT 2\n";
      if (!out) throw std::runtime_error(parm.string() + ": cannot write");
    }
    ChildSpec c;
    c.argv = a.argv;
    c.work_dir = a.work_dir;
    c.log_path = a.log_path;
    c.cpu = a.cpu;
    a.pid = spawn_child(c);
  }
}

int ArduPilotLauncher::exited() {
  int n = 0;
  for (ArduPilotInstance& a : instances_) n += child_exited(a.pid) ? 1 : 0;
  return n;
}

void ArduPilotLauncher::stop() {
  std::vector<pid_t*> pids;
  for (ArduPilotInstance& a : instances_) pids.push_back(&a.pid);
  stop_children(pids, 0, 0);  // SIGTERM is ignored by ArduPilot SITL
}

}  // namespace hilsim::runtime
