// The sharded executor: a few threads each owning many vehicles. 30
// lockstep vehicles on 2 shards against 30 PX4 doubles served by one
// thread; and simulator-driven and lockstep vehicles in one core, which
// must never share a shard (a periodic loop would tick the lockstep one).
#include "runtime/core.h"

#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>

#include <set>

#include "core_test_support.h"
#include "px4_double.h"

namespace hilsim::runtime {
namespace {

using testing::all_finished;
using testing::Px4DoubleFleet;
using testing::Px4DoubleOptions;
using testing::summary_text;
using testing::wait_for;

// one PX4 double per vehicle, on the port the OS gave it (`port: any`)
std::vector<Px4DoubleOptions> px4_fleet(const FrameworkCore& core, int count) {
  std::vector<Px4DoubleOptions> v;
  for (int i = 0; i < count; ++i) {
    Px4DoubleOptions o;
    o.port = core.sessions()[static_cast<std::size_t>(i)]->bound_port();
    o.sysid = static_cast<std::uint8_t>(i + 1);
    v.push_back(o);
  }
  return v;
}

TEST(ShardedExecutor, ThirtyLockstepVehiclesOnTwoShards) {
  constexpr int kVehicles = 30;
  const std::string yaml =
      "scenario: {name: sharded, duration_s: 2, realtime: false, seed: 8, executor: sharded, shards: 2}\n"
      "ground_stations: []\n"
      "vehicles:\n  - name: v\n    model: x500\n    count: 30\n    companion: none\n"
      "    link: {kind: px4-sitl, port: any, timeout_s: 0.5}\n";
  RunOptions opts;
  opts.quiet = true;
  FrameworkCore core(parse_scenario(yaml, "sharded.yaml"), opts);
  Px4DoubleFleet px4(px4_fleet(core, kVehicles));
  core.start();
  px4.start();
  ASSERT_TRUE(wait_for([&] { return all_finished(core); }, 60)) << "not every vehicle reached 2 s of sim time";
  core.stop();
  px4.stop();
  EXPECT_EQ(px4.connected(), static_cast<std::size_t>(kVehicles));
  const std::string summary = summary_text(core);
  EXPECT_NE(summary.find("30 vehicle(s), 2 thread(s)"), std::string::npos) << summary;

  std::set<int> sysids;
  for (int i = 0; i < kVehicles; ++i) {
    const VehicleSession& s = *core.sessions()[static_cast<std::size_t>(i)];
    const testing::Px4Autopilot& ap = px4.autopilot(static_cast<std::size_t>(i));
    sysids.insert(s.config().sysid);
    EXPECT_EQ(s.config().sysid, i + 1);
    // 2 s at 250 Hz, in lockstep all the way
    EXPECT_EQ(s.stats().exchanges, 500u) << s.name();
    EXPECT_EQ(s.stats().stalls, 0u) << s.name();
    EXPECT_EQ(s.stats().stale_actuators, 0u) << s.name();
    EXPECT_GE(ap.sensors(), 499u) << s.name();
    EXPECT_GE(ap.answers() + 40, ap.sensors()) << s.name();
    EXPECT_EQ(ap.time_errors(), 0u) << s.name();
    EXPECT_EQ(ap.crc_errors(), 0u) << s.name();
    // each double heard its own vehicle only
    EXPECT_EQ(ap.foreign_sensors(), 0u) << s.name();
    EXPECT_LT(s.vehicle().truth().state.p_ned_m.z(), -0.5) << s.name() << " did not climb";
  }
  EXPECT_EQ(sysids.size(), static_cast<std::size_t>(kVehicles));
}

// --busy-poll: a shard that never sleeps must not be SCHED_FIFO (the kernel's
// RT throttle would take 50 ms of every second from it); the same run without
// busy polling is, where the process may use SCHED_FIFO
TEST(ShardedExecutor, ABusyPollingShardRunsAtNormalPriority) {
  const std::string yaml =
      "scenario: {name: spin, duration_s: 0.2, seed: 8, executor: sharded, shards: 1}\n"
      "ground_stations: []\n"
      "vehicles:\n  - {name: v, model: x500, companion: none, link: {kind: px4-sitl, port: any, timeout_s: 0.5}}\n";
  bool fifo[2] = {true, false};
  for (bool busy : {true, false}) {
    RunOptions opts;
    opts.quiet = true;
    opts.realtime = true;
    opts.busy_poll = busy;
    FrameworkCore core(parse_scenario(yaml, "spin.yaml"), opts);
    Px4DoubleFleet px4(px4_fleet(core, 1));
    core.start();
    px4.start();
    ASSERT_TRUE(wait_for([&] { return all_finished(core); }, 30));
    core.stop();
    px4.stop();
    ASSERT_EQ(core.shards().size(), 1u);
    fifo[busy ? 0 : 1] = core.shards()[0]->fifo();
    EXPECT_EQ(core.sessions()[0]->stats().exchanges, 50u) << (busy ? "busy-polling" : "blocking");
  }
  EXPECT_FALSE(fifo[0]) << "a busy-polling shard ran at SCHED_FIFO";
  sched_param sp{};
  sp.sched_priority = 1;
  const bool permitted = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0;
  sp.sched_priority = 0;
  pthread_setschedparam(pthread_self(), SCHED_OTHER, &sp);
  if (permitted) {
    EXPECT_TRUE(fifo[1]) << "the blocking shard should run at SCHED_FIFO here";
  }
}

TEST(ShardedExecutor, SimulatorDrivenAndLockstepNeverShareAShard) {
  // one shard asked for, yet the two kinds of vehicle must get one thread each
  const std::string yaml =
      "scenario: {name: mixed, duration_s: 2, realtime: false, seed: 8, executor: sharded, shards: 1}\n"
      "ground_stations: []\n"
      "vehicles:\n"
      "  - name: locked\n    model: x500\n    companion: none\n"
      "    link: {kind: px4-sitl, port: any}\n"
      "  - name: ticked\n    model: x500\n    companion: none\n    sync: simulator-driven\n"
      "    link: {kind: px4-sitl, port: any}\n";
  RunOptions opts;
  opts.quiet = true;
  FrameworkCore core(parse_scenario(yaml, "mixed.yaml"), opts);
  const VehicleSession& locked = *core.session("locked");
  const VehicleSession& ticked = *core.session("ticked");
  EXPECT_EQ(locked.sync(), SyncMode::kLockstep);
  EXPECT_EQ(ticked.sync(), SyncMode::kSimulatorDriven);
  Px4DoubleFleet px4(px4_fleet(core, 2));
  core.start();
  px4.start();
  ASSERT_TRUE(wait_for([&] { return all_finished(core); }, 30));
  // let the doubles read what is on the wire
  wait_for([&] { return px4.autopilot(0).sensors() >= 500 && px4.autopilot(1).sensors() >= 500; }, 5);
  core.stop();
  px4.stop();
  const std::string summary = summary_text(core);
  EXPECT_NE(summary.find("2 vehicle(s), 2 thread(s)"), std::string::npos) << summary;
  // only the periodic shard ticks (shards are numbered periodic first)
  EXPECT_NE(summary.find("shard-0: tick lateness"), std::string::npos) << summary;
  EXPECT_EQ(summary.find("shard-1: tick lateness"), std::string::npos) << summary;

  EXPECT_EQ(locked.stats().exchanges, 500u);
  EXPECT_EQ(ticked.stats().exchanges, 500u);
  // the lockstep vehicle stepped only on its autopilot's answers: no tick came in between
  EXPECT_EQ(locked.stats().stale_actuators, 0u);
  EXPECT_EQ(locked.stats().stalls, 0u);
  EXPECT_EQ(locked.state(), LinkState::kLocked);
  EXPECT_EQ(px4.autopilot(0).time_errors(), 0u);
  EXPECT_GE(px4.autopilot(0).answers() + 40, px4.autopilot(0).sensors());
  // the simulator-driven one took the actuators its autopilot sent and held them
  EXPECT_GT(ticked.stats().actuators, 0u);
  EXPECT_EQ(ticked.stats().stale_actuators, 0u);
  // every tick sent one HIL_SENSOR; the board-less ticks before its double had connected went
  // nowhere (simulator-driven does not wait for a board), a few at most even on a slow machine
  EXPECT_LE(px4.autopilot(1).sensors(), 500u);
  EXPECT_GE(px4.autopilot(1).sensors(), 490u);
}

}  // namespace
}  // namespace hilsim::runtime
