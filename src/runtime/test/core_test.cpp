#include "runtime/core.h"

#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <arpa/inet.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <thread>

#include "core_test_support.h"
#include "mavlink/encoder.h"
#include "mavlink/messages.h"
#include "px4_double.h"
#include "runtime/realtime.h"

namespace hilsim::runtime {
namespace {

using testing::Px4Double;
using testing::Px4DoubleOptions;

// the vehicles' ports come from the OS (`port: any`): no test can collide with another or with a PX4
std::string fleet_yaml(int vehicles, double duration_s, const std::string& extra = "") {
  return "scenario:\n  name: test\n  duration_s: " + std::to_string(duration_s) + "\n  realtime: false\n  seed: 3\n" +
         extra +
         "ground_stations: []\n"
         "vehicles:\n  - name: v\n    model: x500\n    count: " +
         std::to_string(vehicles) + "\n    companion: none\n    link: {kind: px4-sitl, port: any, timeout_s: 0.3}\n";
}

template <class Pred>
bool wait_for(Pred&& p, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!p()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

struct FleetRun {
  std::unique_ptr<FrameworkCore> core;
  std::vector<std::unique_ptr<Px4Double>> doubles;
};

FleetRun start_fleet(const std::string& yaml, int vehicles) {
  FleetRun r;
  RunOptions opts;
  opts.quiet = true;
  r.core = std::make_unique<FrameworkCore>(parse_scenario(yaml, "test.yaml"), opts);
  r.core->start();
  for (int i = 0; i < vehicles; ++i) {
    Px4DoubleOptions o;
    o.port = r.core->sessions()[static_cast<std::size_t>(i)]->bound_port();
    o.sysid = static_cast<std::uint8_t>(i + 1);
    r.doubles.push_back(std::make_unique<Px4Double>(o));
    r.doubles.back()->start();
  }
  return r;
}

TEST(FrameworkCore, OneVehicleLockstepFollowsThePx4Contract) {
  FleetRun r = start_fleet(fleet_yaml(1, 8.0), 1);
  ASSERT_TRUE(wait_for([&] { return r.core->sessions()[0]->finished(); }, 60)) << "never reached 8 s of sim time";
  r.core->stop();
  for (auto& d : r.doubles) d->stop();
  const VehicleSession& s = *r.core->sessions()[0];
  const Px4Double& px4 = *r.doubles[0];
  // 8 s at the 250 Hz IMU rate, one HIL_SENSOR each
  EXPECT_EQ(s.stats().exchanges, 2000u);
  EXPECT_GE(px4.sensors(), 1999u);
  // one answer per sensor after warm-up, and every one of them stepped the sim
  EXPECT_GE(px4.answers() + 40, px4.sensors());
  EXPECT_EQ(s.stats().stalls, 0u);
  EXPECT_EQ(px4.time_errors(), 0u);
  EXPECT_EQ(px4.crc_errors(), 0u);
  EXPECT_GT(px4.gps(), 70u);  // 10 Hz GPS
  EXPECT_GE(px4.ground_truth(), 990u);  // asked for every 5000 us -> every other exchange
  // the double's altitude hold flew it to ~5 m
  EXPECT_NEAR(-s.vehicle().truth().state.p_ned_m.z(), 5.0, 0.7);
  // a PX4 SITL link is not routed by default (PX4 serves its own MAVLink):
  // the heartbeats are counted and dropped
  EXPECT_GT(s.stats().not_routed, 5u);
  EXPECT_EQ(s.stats().to_router, 0u);
}

// Under a speed cap the shard sleeps to each exchange's mark and reads the
// answer then (one wake-up per exchange); the cap still holds: never faster.
TEST(FrameworkCore, SpeedCappedLockstepSleepsToEachMarkAndKeepsTheCap) {
  FleetRun r = start_fleet(fleet_yaml(1, 2.0, "  speed: 2\n"), 1);
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(wait_for([&] { return r.core->sessions()[0]->finished(); }, 60)) << "never reached 2 s of sim time";
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.core->stop();
  for (auto& d : r.doubles) d->stop();
  const VehicleSession& s = *r.core->sessions()[0];
  EXPECT_EQ(s.stats().exchanges, 500u);
  EXPECT_EQ(s.stats().stalls, 0u);
  // 2 s of sim at 2x take at least 1 s of wall time (a lower bound: a slow machine only adds)
  EXPECT_GE(wall_s, 1.0 - 0.02);
  // the double answers within the 2 ms mark, so most exchanges came from a quiet sleep
  // (about 490 of 500 here; half leaves room for a sanitizer build's slowness)
  ASSERT_EQ(r.core->shards().size(), 1u);
  EXPECT_GT(r.core->shards()[0]->quiet_sleeps(), 250u);
}

// RunOptions::colocate: each named vehicle's thread gets a CPU of its own
// choosing (the last allowed first), for the launcher to put its autopilot on
TEST(FrameworkCore, ColocatedVehiclesRunOnTheCpuTheyReport) {
  const std::vector<int> cpus = allowed_cpus();
  ASSERT_FALSE(cpus.empty());
  RunOptions opts;
  opts.quiet = true;
  opts.colocate = {"v1", "v3"};
  opts.realtime = true;  // where permitted: the priorities are checked too
  FrameworkCore core(parse_scenario(fleet_yaml(3, 0.5), "test.yaml"), opts);
  EXPECT_EQ(core.vehicle_cpu("v1"), cpus.back());
  EXPECT_EQ(core.vehicle_cpu("v3"), cpus[cpus.size() > 1 ? cpus.size() - 2 : 0]);
  EXPECT_EQ(core.vehicle_cpu("v2"), -1);
  core.start();
  ASSERT_EQ(core.shards().size(), 3u);
  for (const auto& shard : core.shards()) {
    ASSERT_TRUE(wait_for([&] { return shard->pinned_cpu() >= 0 || shard->sessions()[0]->name() == "v2"; }, 10));
    const std::string& name = shard->sessions()[0]->name();
    if (name != "v2") {
      EXPECT_EQ(shard->pinned_cpu(), core.vehicle_cpu(name)) << name;
    }
    // with its autopilot on the same CPU, at the autopilot's top priority (PX4's 99)
    if (shard->fifo()) {
      EXPECT_EQ(shard->priority(), name == "v2" ? priority_of(ThreadRole::kSim) : 99) << name;
    }
  }
  core.request_stop();
  core.stop();
  // a name the scenario lacks is refused by name
  opts.colocate = {"v9"};
  try {
    FrameworkCore bad(parse_scenario(fleet_yaml(1, 0.5), "test.yaml"), opts);
    FAIL() << "an unknown vehicle was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("'v9'"), std::string::npos) << e.what();
  }
}

// spread_ticks: simulator-driven vehicle k of n ticks at k/n of its period;
// aligned (the default) they all tick together
TEST(FrameworkCore, SpreadTicksPhaseTheSimulatorDrivenVehicles) {
  for (bool spread : {false, true}) {
    const std::string yaml =
        std::string("scenario: {name: p, sync: simulator-driven, realtime: false, spread_ticks: ") +
        (spread ? "true" : "false") +
        "}\nground_stations: []\nvehicles:\n  - {name: e, model: x500, count: 4, companion: "
        "none, link: {kind: none}}\n";
    RunOptions opts;
    opts.quiet = true;
    FrameworkCore core(parse_scenario(yaml, "p.yaml"), opts);
    ASSERT_EQ(core.sessions().size(), 4u);
    for (std::size_t k = 0; k < 4; ++k) {
      const VehicleSession& s = *core.sessions()[k];
      EXPECT_EQ(s.tick_phase_ns(), spread ? s.exchange_period_ns() * static_cast<TimeNs>(k) / 4 : 0)
          << "vehicle " << k << (spread ? " spread" : " aligned");
    }
  }
}

// A second client on a vehicle's port (a stray PX4, a test program) is
// refused: the autopilot that flies the vehicle keeps it, undisturbed.
TEST(FrameworkCore, SecondAutopilotOnTheSamePortIsRefused) {
  FleetRun r = start_fleet(fleet_yaml(1, 6.0), 1);
  const int port = r.core->sessions()[0]->bound_port();
  ASSERT_TRUE(wait_for([&] { return r.core->sessions()[0]->stats().exchanges > 250; }, 30));
  const int intruder = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  ASSERT_GE(intruder, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<std::uint16_t>(port));
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(connect(intruder, reinterpret_cast<const sockaddr*>(&to), sizeof to), 0);
  // it would command full throttle if it were heard
  mavlink::HilActuatorControls m;
  m.mode = 128;
  for (int i = 0; i < 4; ++i) m.controls[i] = 1.0f;
  const mavlink::Frame f = mavlink::pack(m, 1, 1, 0);
  (void)!send(intruder, f.data(), f.size(), MSG_NOSIGNAL);
  // the core closes it
  timeval tv{5, 0};
  setsockopt(intruder, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  char buf[64];
  const ssize_t n = recv(intruder, buf, sizeof buf, 0);
  const int err = errno;
  ::close(intruder);
  // closed: an orderly end of stream, or a reset (the core closed it with our frame unread)
  EXPECT_TRUE(n == 0 || (n < 0 && err == ECONNRESET))
      << "the second client was not closed: recv " << n << ", " << std::strerror(err);
  ASSERT_TRUE(wait_for([&] { return r.core->sessions()[0]->finished(); }, 60));
  r.core->stop();
  for (auto& d : r.doubles) d->stop();
  const VehicleSession& s = *r.core->sessions()[0];
  EXPECT_EQ(s.stats().refused_clients, 1u);
  EXPECT_EQ(s.stats().connects, 1u);
  EXPECT_EQ(s.stats().stalls, 0u);
  EXPECT_EQ(s.stats().exchanges, 1500u);
  // the double's altitude hold still flew it to ~5 m
  EXPECT_NEAR(-s.vehicle().truth().state.p_ned_m.z(), 5.0, 0.7);
}

TEST(FrameworkCore, LockstepIsDeterministic) {
  auto run = [] {
    FleetRun r = start_fleet(fleet_yaml(1, 4.0), 1);
    EXPECT_TRUE(wait_for([&] { return r.core->sessions()[0]->finished(); }, 60));
    r.core->stop();
    for (auto& d : r.doubles) d->stop();
    const auto& st = r.core->sessions()[0]->vehicle().truth().state;
    return std::vector<double>{st.p_ned_m.x(),   st.p_ned_m.y(),    st.p_ned_m.z(),
                               st.v_ned_m_s.z(), st.q_ned_body.w(), st.q_ned_body.x()};
  };
  const auto a = run(), b = run();
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0) << "z " << a[2] << " vs " << b[2];
}

// the speed cap changes when things happen on the wall clock, never what
// happens in sim time: uncapped, 2x and 4x give the same flight to the bit
TEST(FrameworkCore, LockstepResultsDoNotDependOnTheSpeedFactor) {
  auto run = [](const std::string& speed) {
    FleetRun r = start_fleet(fleet_yaml(1, 3.0, "  speed: " + speed + "\n"), 1);
    EXPECT_TRUE(wait_for([&] { return r.core->sessions()[0]->finished(); }, 60));
    r.core->stop();
    for (auto& d : r.doubles) d->stop();
    const VehicleSession& s = *r.core->sessions()[0];
    const auto& st = s.vehicle().truth().state;
    return std::vector<double>{
        st.p_ned_m.x(),    st.p_ned_m.y(),    st.p_ned_m.z(),    st.v_ned_m_s.z(),
        st.q_ned_body.w(), st.q_ned_body.x(), st.q_ned_body.z(), static_cast<double>(s.stats().exchanges)};
  };
  const auto uncapped = run("0"), x2 = run("2"), x4 = run("4");
  ASSERT_EQ(uncapped.size(), x2.size());
  EXPECT_GT(-uncapped[2], 0.5) << "the double did not climb: nothing to compare";
  EXPECT_EQ(std::memcmp(uncapped.data(), x2.data(), uncapped.size() * sizeof(double)), 0)
      << "z " << uncapped[2] << " uncapped vs " << x2[2] << " at 2x";
  EXPECT_EQ(std::memcmp(uncapped.data(), x4.data(), uncapped.size() * sizeof(double)), 0)
      << "z " << uncapped[2] << " uncapped vs " << x4[2] << " at 4x";
}

TEST(FrameworkCore, StalledAutopilotTimesOutAndRecovers) {
  FleetRun r = start_fleet(fleet_yaml(1, 0), 1);
  VehicleSession& s = *r.core->sessions()[0];
  Px4Double& px4 = *r.doubles[0];
  ASSERT_TRUE(wait_for([&] { return px4.answers() > 100; }, 30));
  EXPECT_EQ(s.state(), LinkState::kLocked);
  px4.stall();
  ASSERT_TRUE(wait_for([&] { return s.stats().stalls == 1; }, 10)) << "no stall detected";
  const std::uint64_t at_stall = s.stats().exchanges;
  // the core keeps stepping (at real-time pace) instead of deadlocking
  ASSERT_TRUE(wait_for([&] { return s.stats().exchanges > at_stall + 20; }, 10));
  px4.resume();
  ASSERT_TRUE(wait_for([&] { return s.stats().recoveries == 1; }, 10)) << "lockstep did not resume";
  const std::uint64_t answers = px4.answers();
  ASSERT_TRUE(wait_for([&] { return px4.answers() > answers + 100; }, 30));
  r.core->request_stop();
  r.core->stop();
  for (auto& d : r.doubles) d->stop();
  EXPECT_EQ(s.stats().stalls, 1u);
}

TEST(FrameworkCore, FifteenVehiclesInLockstep) {
  FleetRun r = start_fleet(fleet_yaml(15, 3.0), 15);
  ASSERT_TRUE(wait_for(
      [&] {
        for (auto& s : r.core->sessions())
          if (!s->finished()) return false;
        return true;
      },
      120));
  r.core->stop();
  for (auto& d : r.doubles) d->stop();
  for (int i = 0; i < 15; ++i) {
    const VehicleSession& s = *r.core->sessions()[static_cast<std::size_t>(i)];
    EXPECT_EQ(s.config().sysid, i + 1);
    EXPECT_EQ(s.stats().exchanges, 750u) << s.name();
    EXPECT_EQ(r.doubles[static_cast<std::size_t>(i)]->time_errors(), 0u);
    EXPECT_LT(s.vehicle().truth().state.p_ned_m.z(), -2.0) << s.name() << " did not climb";
  }
}

}  // namespace
}  // namespace hilsim::runtime

namespace hilsim::runtime {
namespace {

// a timing-log directory that cannot be written is refused before the run, not after it
TEST(FrameworkCore, AnUnwritableTimingLogDirectoryIsRefusedAtTheStart) {
  RunOptions opts;
  opts.quiet = true;
  opts.timing_dir = "/dev/full/logs";
  try {
    FrameworkCore core(parse_scenario(fleet_yaml(1, 1.0), "t.yaml"), opts);
    FAIL() << "expected an error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--timing-log /dev/full/logs: cannot write there"), std::string::npos)
        << e.what();
  }
}

TEST(FrameworkCore, TimingLogFeedsTheReport) {
  const std::string dir = ::testing::TempDir() + "/hilsim_timing_" + std::to_string(getpid());
  RunOptions opts;
  opts.quiet = true;
  opts.timing_dir = dir;
  auto core = std::make_unique<FrameworkCore>(parse_scenario(fleet_yaml(2, 2.0), "t.yaml"), opts);
  core->start();
  std::vector<std::unique_ptr<Px4Double>> doubles;
  for (int i = 0; i < 2; ++i) {
    Px4DoubleOptions o;
    o.port = core->sessions()[static_cast<std::size_t>(i)]->bound_port();
    o.sysid = static_cast<std::uint8_t>(i + 1);
    doubles.push_back(std::make_unique<Px4Double>(o));
    doubles.back()->start();
  }
  ASSERT_TRUE(wait_for([&] { return core->sessions()[0]->finished() && core->sessions()[1]->finished(); }, 60));
  core->stop();
  for (auto& d : doubles) d->stop();
  // one row per sensor message, with the answering actuator's arrival after warm-up
  std::ifstream in(dir + "/core_v1.csv");
  ASSERT_TRUE(in.good());
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "k,sim_time_us,t_act_rx_ns,t_step_start_ns,t_step_end_ns,t_sns_tx_ns,world_ns");
  int rows = 0, answered = 0;
  while (std::getline(in, line)) {
    ++rows;
    long long k, sim, act, s0, s1, tx;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lld,%lld,%lld,%lld,%lld,%lld", &k, &sim, &act, &s0, &s1, &tx), 6) << line;
    EXPECT_LE(s0, s1);
    EXPECT_LE(s1, tx);
    if (act > 0) {
      ++answered;
      EXPECT_GE(act, tx) << "an answer cannot arrive before its sensor message went out";
    }
  }
  EXPECT_EQ(rows, 500);
  EXPECT_GE(answered, 450);
  // and the report turns it into Table 1 rows
  const std::string cmd = std::string(HILSIM_PYTHON_FOR_TESTS) + " " + HILSIM_SOURCE_DIR +
                          "/tools/report/hilsim_report.py " + dir + " --warmup 10 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  EXPECT_EQ(pclose(p), 0) << out;
  EXPECT_NE(out.find("| 2 | core response |"), std::string::npos) << out;
}

}  // namespace
}  // namespace hilsim::runtime

namespace hilsim::runtime {
namespace {

// a world whose "floor" pushes the vehicle up with 1.5 m g: a contact reaction
// reported through the SE thread must move a vehicle whose motors are off
class LiftingWorld final : public SyntheticEnvironment {
 public:
  sim::ExternalWrench exchange(std::size_t, const PoseReport& pose) override {
    ++calls;
    last_time_ns = pose.sim_time_ns;
    sim::ExternalWrench w;
    w.force_ned_n = Vec3(0, 0, -1.5 * 2.064 * kStandardGravity);
    return w;
  }
  TimeNs period_ns() const override { return 5 * kNsPerMs; }
  std::atomic<int> calls{0};
  std::atomic<TimeNs> last_time_ns{0};
};

TEST(FrameworkCore, SyntheticEnvironmentReactionsReachTheVehicle) {
  const std::string yaml =
      "scenario: {name: se, duration_s: 1.0, realtime: false, speed: 1.0}\n"
      "ground_stations: []\n"
      "vehicles:\n  - {name: v, model: x500, companion: none, link: {kind: none}}\n";
  auto world = std::make_shared<LiftingWorld>();
  RunOptions opts;
  opts.quiet = true;
  opts.world = world;
  FrameworkCore core(parse_scenario(yaml, "se.yaml"), opts);
  core.start();
  // with no autopilot the vehicle steps at real-time pace
  ASSERT_TRUE(wait_for([&] { return core.sessions()[0]->finished(); }, 20));
  core.stop();
  EXPECT_GT(core.se_cycles(), 20u);
  EXPECT_GT(world->last_time_ns.load(), 0);
  // the vehicle left the ground with its motors off
  EXPECT_LT(core.sessions()[0]->vehicle().truth().state.p_ned_m.z(), -0.5);
}

TEST(FrameworkCore, WithoutAWorldNoSeThreadRuns) {
  const std::string yaml =
      "scenario: {name: se, duration_s: 0.2, realtime: false}\n"
      "ground_stations: []\n"
      "vehicles:\n  - {name: v, model: x500, companion: none, link: {kind: none}}\n";
  RunOptions opts;
  opts.quiet = true;
  FrameworkCore core(parse_scenario(yaml, "se.yaml"), opts);
  core.start();
  core.wait();
  core.stop();
  EXPECT_EQ(core.se_cycles(), 0u);
  EXPECT_NEAR(core.sessions()[0]->vehicle().truth().state.p_ned_m.z(), -0.198, 0.05);  // resting
}

}  // namespace
}  // namespace hilsim::runtime
