#include "runtime/lockstep_clock.h"

#include <gtest/gtest.h>

namespace hilsim::runtime {
namespace {

// a fake clock: the test says what time it is
constexpr TimeNs kT0 = 1000 * kNsPerS;

LockstepConfig config_250hz() {
  LockstepConfig c;
  c.exchange_period_ns = 4 * kNsPerMs;
  c.stall_timeout_ns = kNsPerS;
  c.warmup_period_ns = 20 * kNsPerMs;
  return c;
}

TEST(LockstepClock, EngagesOnTheAnswerToTheLastSensorMessage) {
  LockstepClock c(config_250hz());
  EXPECT_EQ(c.state(), LinkState::kWaiting);
  c.link_up();
  EXPECT_EQ(c.state(), LinkState::kFreeRunning);
  EXPECT_EQ(c.free_run_period_ns(), 20 * kNsPerMs);  // warm-up pace
  c.sensor_sent(4000);
  c.sensor_sent(8000);
  c.sensor_sent(12000);
  // an answer from the future is never taken
  EXPECT_EQ(c.on_answer(16000, kT0), AnswerVerdict::kStale);
  // free-running: an answer up to two periods old engages
  EXPECT_EQ(c.on_answer(4000, kT0), AnswerVerdict::kEngaged);
  EXPECT_EQ(c.state(), LinkState::kLocked);
  // locked: only the newest
  c.sensor_sent(16000);
  EXPECT_EQ(c.on_answer(12000, kT0 + kNsPerMs), AnswerVerdict::kStale);
  EXPECT_EQ(c.on_answer(16000, kT0 + kNsPerMs), AnswerVerdict::kStep);
}

TEST(LockstepClock, TooOldAnAnswerDoesNotEngage) {
  LockstepClock c(config_250hz());
  c.link_up();
  for (std::uint64_t t = 4000; t <= 20000; t += 4000) c.sensor_sent(t);
  EXPECT_EQ(c.on_answer(8000, kT0), AnswerVerdict::kStale);  // 12 ms old > 2 periods
  EXPECT_EQ(c.state(), LinkState::kFreeRunning);
  EXPECT_EQ(c.on_answer(12000, kT0), AnswerVerdict::kEngaged);  // 8 ms: within the window
}

TEST(LockstepClock, StallsAfterTheTimeoutAndRecovers) {
  LockstepClock c(config_250hz());
  c.link_up();
  c.sensor_sent(4000);
  ASSERT_EQ(c.on_answer(4000, kT0), AnswerVerdict::kEngaged);
  EXPECT_FALSE(c.check_stall(kT0 + kNsPerS, false));  // exactly the timeout: not yet
  // a held exchange (speed cap, pause) is not the autopilot's silence
  EXPECT_FALSE(c.check_stall(kT0 + 2 * kNsPerS, true));
  EXPECT_EQ(c.state(), LinkState::kLocked);
  EXPECT_TRUE(c.check_stall(kT0 + kNsPerS + 1, false));
  EXPECT_EQ(c.state(), LinkState::kStalled);
  EXPECT_EQ(c.stalls(), 1u);
  EXPECT_EQ(c.free_run_period_ns(), 4 * kNsPerMs);  // real-time pace while stalled
  EXPECT_FALSE(c.check_stall(kT0 + 3 * kNsPerS, false));  // declared once
  // stepping on: the sensor time moves, a recent answer resumes lockstep
  c.sensor_sent(8000);
  c.sensor_sent(12000);
  EXPECT_EQ(c.on_answer(12000, kT0 + 3 * kNsPerS), AnswerVerdict::kResumed);
  EXPECT_EQ(c.recoveries(), 1u);
  EXPECT_EQ(c.state(), LinkState::kLocked);
  EXPECT_FALSE(c.check_stall(kT0 + 3 * kNsPerS + kNsPerS / 2, false));
}

TEST(LockstepClock, LinkDownWaitsAndComesBackFreeRunning) {
  LockstepClock c(config_250hz());
  c.link_up();
  c.sensor_sent(4000);
  c.on_answer(4000, kT0);
  c.link_down();
  EXPECT_EQ(c.state(), LinkState::kWaiting);
  EXPECT_FALSE(c.check_stall(kT0 + 10 * kNsPerS, false));  // no stall without a link
  c.link_up();
  EXPECT_EQ(c.state(), LinkState::kFreeRunning);
  EXPECT_EQ(c.free_run_period_ns(), 20 * kNsPerMs);
}

TEST(LockstepClock, SpeedCapPacesSimTimeAgainstWallTime) {
  LockstepClock c(config_250hz());
  c.link_up();
  c.sensor_sent(100000);  // sim 0.1 s
  ASSERT_EQ(c.on_answer(100000, kT0), AnswerVerdict::kEngaged);  // pace starts here
  EXPECT_EQ(c.due_ns(0), 0);  // no cap
  c.sensor_sent(300000);  // 0.2 s of sim time later
  EXPECT_EQ(c.due_ns(1.0), kT0 + 200 * kNsPerMs);
  EXPECT_EQ(c.due_ns(2.0), kT0 + 100 * kNsPerMs);
  EXPECT_EQ(c.due_ns(0.5), kT0 + 400 * kNsPerMs);
  // a pause of 5 s: pacing restarts from the release, not from before it
  c.restart_pacing(kT0 + 5 * kNsPerS, true);
  c.sensor_sent(304000);
  EXPECT_EQ(c.due_ns(1.0), kT0 + 5 * kNsPerS + 4 * kNsPerMs);
  // and the pause did not count as the autopilot's silence
  EXPECT_FALSE(c.check_stall(kT0 + 5 * kNsPerS + kNsPerS / 2, false));
}

TEST(LockstepClock, AStateHasAName) {
  EXPECT_STREQ(to_string(LinkState::kWaiting), "waiting");
  EXPECT_STREQ(to_string(LinkState::kFreeRunning), "free-running");
  EXPECT_STREQ(to_string(LinkState::kLocked), "locked");
  EXPECT_STREQ(to_string(LinkState::kStalled), "stalled");
}

}  // namespace
}  // namespace hilsim::runtime
