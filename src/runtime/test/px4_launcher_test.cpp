#include "runtime/px4_launcher.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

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

// a stand-in PX4 build: bin/px4 is a shell script that records how it was
// started (arguments, working directory, environment) and then runs until killed
class FakePx4Build : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("hilsim_px4_launcher_" + std::to_string(::getpid()));
    fs::create_directories(root_ / "build" / "bin");
    fs::create_directories(root_ / "build" / "etc");
    const fs::path px4 = root_ / "build" / "bin" / "px4";
    std::ofstream(px4)
        << "#!/bin/sh\n"
           "echo \"args $*\"\necho \"cwd $(pwd)\"\n"
           "echo \"autostart $PX4_SYS_AUTOSTART model $PX4_SIM_MODEL fac ${PX4_PARAM_THR_MDL_FAC:-none}\"\n"
           "echo \"speed ${PX4_SIM_SPEED_FACTOR:-unset}\"\n"
           "grep Cpus_allowed_list /proc/self/status\n"
           "[ -L etc ] && echo etc-linked\n"
           "trap 'echo terminated; exit 0' TERM\n"
           "while true; do sleep 0.05; done\n";
    fs::permissions(px4, fs::perms::owner_all);
  }
  void TearDown() override { fs::remove_all(root_); }
  // replace bin/px4 with another script
  void fake_px4(const std::string& script) {
    const fs::path px4 = root_ / "build" / "bin" / "px4";
    std::ofstream(px4) << script;
    fs::permissions(px4, fs::perms::owner_all);
  }
  Px4LaunchOptions options() const {
    Px4LaunchOptions o;
    o.build_dir = (root_ / "build").string();
    o.out_dir = (root_ / "out").string();
    return o;
  }
  static std::string read(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  fs::path root_;
};

// the Cpus_allowed_list line of a /proc/.../status file
std::string cpus_allowed(const std::string& status_path) {
  std::ifstream st(status_path);
  std::string line;
  while (std::getline(st, line))
    if (line.rfind("Cpus_allowed_list", 0) == 0) return line;
  return "";
}

Scenario fleet_of(int n, const std::string& model) {
  return parse_scenario("scenario: {name: t}\nvehicles:\n  - {name: uav, model: " + model +
                            ", count: " + std::to_string(n) + ", companion: none, link: {kind: px4-sitl}}\n",
                        "fleet.yaml");
}

TEST_F(FakePx4Build, StartsOnePx4PerVehicleAndStopsThemAll) {
  Px4LaunchOptions o;
  o.build_dir = (root_ / "build").string();
  o.out_dir = (root_ / "out").string();
  Px4Launcher launcher(fleet_of(3, "x500"), o);
  ASSERT_EQ(launcher.instances().size(), 3u);
  launcher.start();
  // each has written its first lines
  for (const Px4Instance& p : launcher.instances()) {
    for (int i = 0; i < 100 && read(p.log_path).find("etc-linked") == std::string::npos; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_EQ(launcher.exited(), 0);
  launcher.stop();
  EXPECT_EQ(launcher.exited(), 3);
  for (const Px4Instance& p : launcher.instances()) {
    const std::string log = read(p.log_path);
    const fs::path build = fs::absolute(root_ / "build");
    EXPECT_NE(log.find("args -d -i " + std::to_string(p.instance) + " " + (build / "etc").string()), std::string::npos)
        << log;
    EXPECT_NE(log.find("cwd " + fs::absolute(p.work_dir).string()), std::string::npos) << log;
    // PX4's none_iris airframe, and the x500's PX4 parameters from share/hilsim/scenarios/px4/x500.env
    EXPECT_NE(log.find("autostart 10016 model none_iris fac 0.69"), std::string::npos) << log;
    EXPECT_NE(log.find("etc-linked"), std::string::npos) << log;
    EXPECT_NE(log.find("terminated"), std::string::npos) << "not stopped with SIGTERM: " << log;
  }
  EXPECT_NE(launcher.instances()[2].work_dir.find("uav3"), std::string::npos);
}

// in lockstep PX4 and its vehicle's thread take turns: the launcher puts each
// PX4 (and all it starts) on the CPU the core gave that vehicle, and tells it
// the scenario's speed factor
TEST_F(FakePx4Build, EachPx4RunsOnItsVehiclesCpuAtTheScenariosSpeed) {
  const std::vector<int> cpus = allowed_cpus();
  ASSERT_FALSE(cpus.empty());
  Px4LaunchOptions o;
  o.build_dir = (root_ / "build").string();
  o.out_dir = (root_ / "out").string();
  o.speed_factor = 8;
  o.cpus = {{"uav1", cpus.back()}};  // uav2 not co-located
  Px4Launcher launcher(fleet_of(2, "iris"), o);
  ASSERT_EQ(launcher.instances()[0].cpu, cpus.back());
  ASSERT_EQ(launcher.instances()[1].cpu, -1);
  launcher.start();
  for (const Px4Instance& p : launcher.instances())
    for (int i = 0; i < 100 && read(p.log_path).find("Cpus_allowed_list") == std::string::npos; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
  launcher.stop();
  const std::string pinned = read(launcher.instances()[0].log_path);
  const std::string free = read(launcher.instances()[1].log_path);
  EXPECT_NE(pinned.find("Cpus_allowed_list:\t" + std::to_string(cpus.back()) + "\n"), std::string::npos) << pinned;
  EXPECT_NE(pinned.find("speed 8\n"), std::string::npos) << pinned;
  // the other runs wherever this process may
  EXPECT_NE(free.find(cpus_allowed("/proc/self/status") + "\n"), std::string::npos) << free;
}

// once started, a co-located PX4's threads outside the lockstep chain (here
// the fake's one thread, normally scheduled) may run on every CPU again
TEST_F(FakePx4Build, ReleasedBackgroundThreadsRunAnywhere) {
  const std::vector<int> cpus = allowed_cpus();
  if (cpus.size() < 2) GTEST_SKIP() << "one CPU: nothing to release";
  Px4LaunchOptions o = options();
  o.cpus = {{"uav1", cpus.back()}};
  Px4Launcher launcher(fleet_of(2, "iris"), o);
  launcher.start();
  // the fake is running (pinned before its exec) once it has printed its CPUs
  for (const Px4Instance& p : launcher.instances())
    for (int i = 0; i < 100 && read(p.log_path).find("Cpus_allowed_list") == std::string::npos; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const std::string status = "/proc/" + std::to_string(launcher.instances()[0].pid) + "/status";
  EXPECT_EQ(cpus_allowed(status), "Cpus_allowed_list:\t" + std::to_string(cpus.back()));
  EXPECT_EQ(launcher.release_background_threads(), 1) << "one thread in the co-located fake, none in the other";
  EXPECT_EQ(cpus_allowed(status), cpus_allowed("/proc/self/status"));
  launcher.stop();
}

// started_up() is what PX4's log says of its startup script: not before the
// line, for every instance after it
TEST_F(FakePx4Build, StartedUpOnceEveryPx4sStartupScriptReturned) {
  fake_px4(
      "#!/bin/sh\n"
      "echo 'INFO  [init] starting'\n"
      "while [ ! -e \"$(dirname \"$0\")/go\" ]; do sleep 0.02; done\n"
      "echo 'INFO  [px4] Startup script returned successfully'\n"
      "trap 'exit 0' TERM\n"
      "while true; do sleep 0.05; done\n");
  Px4Launcher launcher(fleet_of(2, "iris"), options());
  EXPECT_FALSE(launcher.started_up()) << "not started yet";
  launcher.start();
  for (int i = 0; i < 100 && read(launcher.instances()[1].log_path).find("starting") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_FALSE(launcher.started_up()) << "the startup script is still running";
  std::ofstream(root_ / "build" / "bin" / "go") << "\n";
  bool up = false;
  for (int i = 0; i < 150 && !up; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    up = launcher.started_up();
  }
  EXPECT_TRUE(up);
  EXPECT_TRUE(launcher.instances()[0].started_up && launcher.instances()[1].started_up);
  launcher.stop();
}

TEST_F(FakePx4Build, IrisNeedsNoParameterFile) {
  Px4LaunchOptions o;
  o.build_dir = (root_ / "build").string();
  o.out_dir = (root_ / "out").string();
  Px4Launcher launcher(fleet_of(1, "iris"), o);
  EXPECT_EQ(launcher.instances()[0].env_file, "");
}

// PX4's rcS sources px4-rc.mavlink by name, so the shell finds it on PATH:
// the fake PX4 does the same, with `mavlink` a function that echoes its arguments
TEST_F(FakePx4Build, TheTelemetryInstanceGoesInThroughPx4sOwnMavlinkStartFile) {
  fs::create_directories(root_ / "build" / "etc" / "init.d-posix");
  std::ofstream(root_ / "build" / "etc" / "init.d-posix" / "px4-rc.mavlink") << "echo px4-own-links $px4_instance\n";
  fake_px4(
      "#!/bin/sh\n"
      "px4_instance=$3\n"
      "mavlink() { echo \"mavlink $*\"; }\n"
      ". px4-rc.mavlink\n"
      "echo rc-done\n"
      "trap 'exit 0' TERM\n"
      "while true; do sleep 0.05; done\n");
  Px4LaunchOptions o = options();
  o.telemetry_port = 45123;
  Px4Launcher launcher(fleet_of(2, "iris"), o);
  launcher.start();
  for (const Px4Instance& p : launcher.instances())
    for (int i = 0; i < 100 && read(p.log_path).find("rc-done") == std::string::npos; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
  launcher.stop();
  for (const Px4Instance& p : launcher.instances()) {
    const std::string log = read(p.log_path);
    const std::string u = std::to_string(17570 + p.instance);
    EXPECT_NE(log.find("px4-own-links " + std::to_string(p.instance)), std::string::npos) << log;
    EXPECT_NE(log.find("mavlink start -u " + u + " -o 45123 -r 20000 -m minimal"), std::string::npos) << log;
    EXPECT_NE(log.find("mavlink stream -u " + u + " -s SYS_STATUS -r 1"), std::string::npos) << log;
    // what the vehicle list does not read is off: PX4 sends it no ATTITUDE at 10 Hz
    EXPECT_NE(log.find("mavlink stream -u " + u + " -s ATTITUDE -r 0"), std::string::npos) << log;
    EXPECT_NE(log.find("mavlink stream -u " + u + " -s GLOBAL_POSITION_INT -r 0"), std::string::npos) << log;
    EXPECT_EQ(log.find("-s HEARTBEAT -r 0"), std::string::npos) << log;
    EXPECT_LT(log.find("px4-own-links"), log.find("mavlink start")) << "PX4's own links come first: " << log;
  }
}

TEST_F(FakePx4Build, WithoutATelemetryPortPx4sMavlinkStartFileIsUntouched) {
  Px4LaunchOptions o;
  o.build_dir = (root_ / "build").string();
  o.out_dir = (root_ / "out").string();
  Px4Launcher launcher(fleet_of(1, "iris"), o);
  launcher.start();
  launcher.stop();
  EXPECT_EQ(launcher.instances()[0].rc_dir, "");
  EXPECT_FALSE(fs::exists(root_ / "out" / "uav" / "hilsim-rc"));
}

TEST_F(FakePx4Build, RefusesASystemIdPx4WillNotUse) {
  Px4LaunchOptions o;
  o.build_dir = (root_ / "build").string();
  const Scenario sc = parse_scenario(
      "scenario: {name: t}\nvehicles:\n  - {name: uav, model: iris, sysid: 7, companion: none, link: {kind: "
      "px4-sitl}}\n",
      "one.yaml");
  try {
    Px4Launcher l(sc, o);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("vehicle 'uav'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("MAV_SYS_ID 1"), std::string::npos) << e.what();
  }
}

TEST(Px4Launcher, RefusesWhatCannotWork) {
  Px4LaunchOptions o;
  o.build_dir = "/nonexistent/px4_sitl_default";
  try {
    Px4Launcher l(fleet_of(1, "x500"), o);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("not a PX4 SITL build"), std::string::npos);
  }
}

TEST(Px4Launcher, EnvFileErrorsNameTheLine) {
  const fs::path f = fs::temp_directory_path() / "hilsim_bad.env";
  std::ofstream(f) << "# comment\nPX4_PARAM_A=1\n\nthis is not an assignment\n";
  try {
    read_px4_env_file(f.string());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(":4:"), std::string::npos) << e.what();
  }
  fs::remove(f);
}

}  // namespace
}  // namespace hilsim::runtime
