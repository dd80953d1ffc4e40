#include "runtime/ardupilot_launcher.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "common/config.h"
#include "runtime/realtime.h"

namespace hilsim::runtime {
namespace {

namespace fs = std::filesystem;

// a stand-in ArduPilot checkout: build/sitl/bin/arducopter is a shell script
// that records how it was started and then, like the real one, ignores SIGTERM
class FakeArduPilot : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("hilsim_ap_launcher_" + std::to_string(::getpid()));
    fs::create_directories(root_ / "ap" / "build" / "sitl" / "bin");
    fs::create_directories(root_ / "ap" / "Tools" / "autotest" / "default_params");
    std::ofstream(root_ / "ap" / "Tools" / "autotest" / "default_params" / "copter.parm") << "FRAME_TYPE 0\n";
    const fs::path bin = root_ / "ap" / "build" / "sitl" / "bin" / "arducopter";
    std::ofstream(bin) << "#!/bin/sh\n"
                          "echo \"args $*\"\ngrep Cpus_allowed_list /proc/self/status\necho \"cwd $(pwd)\"\n"
                          "trap '' TERM\n"
                          "while true; do sleep 0.05; done\n";
    fs::permissions(bin, fs::perms::owner_all);
    o_.dir = (root_ / "ap").string();
    o_.out_dir = (root_ / "out").string();
  }
  void TearDown() override { fs::remove_all(root_); }
  static std::string read(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  fs::path root_;
  ArduPilotLaunchOptions o_;
};

Scenario copters(int n, const std::string& extra_link = "") {
  return parse_scenario(
      "scenario: {name: t, speed: 4, origin: {lat_deg: 47.5, lon_deg: 8.25, alt_m: 500}}\n"
      "vehicles:\n  - {name: copter, model: iris, count: " +
          std::to_string(n) + ", companion: none, link: {kind: ardupilot-json" + extra_link +
          "}}\nground_stations: []\n",
      "copters.yaml");
}

TEST_F(FakeArduPilot, StartsOneArduCopterPerVehicleWithItsInstanceSysidAndHomeAndKillsThem) {
  ArduPilotLauncher launcher(copters(3), o_);
  ASSERT_EQ(launcher.instances().size(), 3u);
  launcher.start();
  for (const ArduPilotInstance& a : launcher.instances())
    for (int i = 0; i < 100 && read(a.log_path).find("cwd") == std::string::npos; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(launcher.exited(), 0);
  launcher.stop();  // SIGTERM would not do: the script ignores it
  EXPECT_EQ(launcher.exited(), 3);
  for (const ArduPilotInstance& a : launcher.instances()) {
    const std::string log = read(a.log_path);
    const std::string n = std::to_string(a.instance);
    EXPECT_NE(log.find("--model JSON:127.0.0.1 -I " + n + " --speedup 4.000 --home 47.5000000,8.2500000,500.00,0.0"),
              std::string::npos)
        << log;
    EXPECT_NE(log.find("cwd " + a.work_dir), std::string::npos) << log;
    EXPECT_NE(log.find("--serial0 tcp:0"), std::string::npos) << "boots without waiting for a GCS: " << log;
    // ArduPilot's copter defaults, then the iris's X frame, then the vehicle's own file
    EXPECT_NE(log.find("default_params/copter.parm,"), std::string::npos) << log;
    EXPECT_NE(log.find("ardupilot/iris.parm," + a.work_dir + "/hilsim.parm"), std::string::npos) << log;
    EXPECT_NE(read(fs::path(a.work_dir) / "hilsim.parm").find("SYSID_THISMAV " + std::to_string(a.instance + 1) + "\n"),
              std::string::npos);
    EXPECT_EQ(a.mavlink_tcp_port, 5760 + 10 * a.instance);
  }
  EXPECT_EQ(launcher.instances()[2].sysid, 3);
}

// in lockstep ArduPilot and its vehicle's thread take turns: the one given a
// CPU runs there (and whatever it starts), the other where this process may
TEST_F(FakeArduPilot, AnArduPilotGivenItsVehiclesCpuRunsThere) {
  const std::vector<int> cpus = allowed_cpus();
  ASSERT_FALSE(cpus.empty());
  o_.cpus = {{"copter2", cpus.front()}};
  ArduPilotLauncher launcher(copters(2), o_);
  launcher.start();
  for (const ArduPilotInstance& a : launcher.instances())
    for (int i = 0; i < 100 && read(a.log_path).find("cwd") == std::string::npos; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
  launcher.stop();
  EXPECT_EQ(launcher.instances()[0].cpu, -1);
  const std::string pinned = read(launcher.instances()[1].log_path);
  EXPECT_NE(pinned.find("Cpus_allowed_list:\t" + std::to_string(cpus.front()) + "\n"), std::string::npos) << pinned;
  std::string all;
  for (int c : cpus) all += (all.empty() ? "" : ",") + std::to_string(c);
  if (cpus.size() > 1 && cpus.back() - cpus.front() + 1 == static_cast<int>(cpus.size()))
    all = std::to_string(cpus.front()) + "-" + std::to_string(cpus.back());
  const std::string free = read(launcher.instances()[0].log_path);
  EXPECT_NE(free.find("Cpus_allowed_list:\t" + all + "\n"), std::string::npos) << free;
}

TEST_F(FakeArduPilot, WithATelemetryPortSerial2SendsMavlinkThere) {
  o_.telemetry_port = 45124;
  ArduPilotLauncher launcher(copters(2), o_);
  launcher.start();
  launcher.stop();
  for (const ArduPilotInstance& a : launcher.instances()) {
    const std::size_t at = a.argv.size() - 2;
    EXPECT_EQ(a.argv[at], "--serial2");
    EXPECT_EQ(a.argv[at + 1], "udpclient:127.0.0.1:45124");
    const std::string parm = read(fs::path(a.work_dir) / "hilsim.parm");
    EXPECT_NE(parm.find("SERIAL2_PROTOCOL 2\n"), std::string::npos) << parm;
    EXPECT_NE(parm.find("SR2_EXT_STAT 2\n"), std::string::npos) << parm;
  }
  // and without one, SERIAL2 is left as ArduPilot has it
  o_.telemetry_port = 0;
  ArduPilotLauncher plain(copters(1), o_);
  for (const std::string& arg : plain.instances()[0].argv) EXPECT_EQ(arg.find("serial2"), std::string::npos);
}

TEST_F(FakeArduPilot, AnExplicitBasePortIsSpacedAsArduPilotsInstances) {
  // 9002, 9012, 9022: what -I 0, 1, 2 send to
  ArduPilotLauncher launcher(copters(3, ", port: 9002"), o_);
  EXPECT_EQ(launcher.instances().size(), 3u);
}

TEST_F(FakeArduPilot, RefusesWhatCannotWork) {
  auto error = [&](const Scenario& sc, ArduPilotLaunchOptions o) {
    try {
      ArduPilotLauncher l(sc, o);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  ArduPilotLaunchOptions o = o_;
  o.dir = (root_ / "nowhere").string();
  EXPECT_NE(error(copters(1), o).find("no " + (root_ / "nowhere").string() + "/build/sitl/bin/arducopter"),
            std::string::npos);
  // instance 0 sends to 9002: a link on another port never hears it
  EXPECT_NE(error(copters(1, ", port: 9100"), o_).find("which sends to UDP 9002, but the link port is 9100"),
            std::string::npos);
  EXPECT_NE(error(copters(1, ", port: any"), o_).find("but the link port is 'any'"), std::string::npos);
  const Scenario px4 = parse_scenario(
      "scenario: {name: t}\nvehicles:\n  - {name: v, model: iris, companion: none, link: {kind: px4-sitl}}\n",
      "p.yaml");
  EXPECT_NE(error(px4, o_).find("p.yaml: --ardupilot: no vehicle has an ardupilot-json link"), std::string::npos);
  fs::remove(root_ / "ap" / "Tools" / "autotest" / "default_params" / "copter.parm");
  EXPECT_NE(error(copters(1), o_).find("copter.parm (not an ArduPilot checkout?)"), std::string::npos);
}

TEST_F(FakeArduPilot, SpeedFromTheCommandLineWinsAndUncappedIsRealTime) {
  ArduPilotLaunchOptions o = o_;
  o.speed = 0;
  ArduPilotLauncher launcher(copters(1), o);
  const auto& argv = launcher.instances()[0].argv;
  ASSERT_GE(argv.size(), 7u);
  EXPECT_EQ(argv[5], "--speedup");
  EXPECT_EQ(argv[6], "1.000");
}

}  // namespace
}  // namespace hilsim::runtime
