#include "runtime/run_command.h"

#include <gtest/gtest.h>

namespace hilsim::runtime {
namespace {

// which vehicles share a CPU with the autopilot the run launches: only those
// it launches, and only in lockstep (where the two take turns)
TEST(RunCommand, ColocatesTheLaunchedLockstepAutopilotsOnly) {
  const Scenario sc = parse_scenario(
      "scenario: {name: t, sync: lockstep}\n"
      "vehicles:\n"
      "  - {name: px4, model: iris, companion: none, link: {kind: px4-sitl}}\n"
      "  - {name: px4_driven, model: iris, companion: none, sync: simulator-driven, link: {kind: px4-sitl, port: "
      "4561}}\n"
      "  - {name: copter, model: iris, companion: none, link: {kind: ardupilot-json}}\n"
      "  - {name: engine, model: iris, companion: none, link: {kind: none}}\n",
      "t.yaml");
  EXPECT_EQ(colocated_vehicles(sc, true, false), std::vector<std::string>{"px4"});
  EXPECT_EQ(colocated_vehicles(sc, false, true), std::vector<std::string>{"copter"});
  EXPECT_EQ(colocated_vehicles(sc, true, true), (std::vector<std::string>{"px4", "copter"}));
  EXPECT_TRUE(colocated_vehicles(sc, false, false).empty());
}

// launched PX4s start up at real time: faster (or uncapped) sessions are
// held at 1x and get their speed back; one at or under 1x, or one whose speed
// was changed meanwhile (the web view), keeps its own
TEST(RunCommand, StartupSpeedHoldCapsFastSessionsAtRealTimeUntilReleased) {
  SessionControl fast, uncapped, slow, changed;
  fast.speed.store(32);
  uncapped.speed.store(0);
  slow.speed.store(0.5);
  changed.speed.store(8);
  StartupSpeedHold hold;
  EXPECT_FALSE(hold.holding());
  for (SessionControl* c : {&fast, &uncapped, &slow, &changed}) hold.hold(*c);
  EXPECT_TRUE(hold.holding());
  EXPECT_EQ(fast.speed.load(), 1.0);
  EXPECT_EQ(uncapped.speed.load(), 1.0);
  EXPECT_EQ(slow.speed.load(), 0.5);
  EXPECT_EQ(changed.speed.load(), 1.0);
  changed.speed.store(4);  // a viewer set it during the start-up
  hold.release();
  EXPECT_FALSE(hold.holding());
  EXPECT_EQ(fast.speed.load(), 32.0);
  EXPECT_EQ(uncapped.speed.load(), 0.0);
  EXPECT_EQ(slow.speed.load(), 0.5);
  EXPECT_EQ(changed.speed.load(), 4.0);
}

TEST(RunCommand, NoColocateTurnsItOff) {
  EXPECT_TRUE(parse_run_args({"s.yaml", "--px4", "/b"}).colocate);
  EXPECT_FALSE(parse_run_args({"s.yaml", "--px4", "/b", "--no-colocate"}).colocate);
}

}  // namespace
}  // namespace hilsim::runtime
