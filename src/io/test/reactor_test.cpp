#include "io/reactor.h"

#include <gtest/gtest.h>
#include <sys/socket.h>
#include <unistd.h>

#include <memory>
#include <thread>

#include "io/clock.h"
#include "io/io_error.h"

namespace hilsim::io {
namespace {

class TestPipe final : public Pollable {
 public:
  TestPipe() {
    if (pipe(fds_) != 0) throw std::runtime_error("pipe");
  }
  ~TestPipe() override {
    if (destroyed != nullptr) *destroyed = true;
    close(fds_[0]);
    close(fds_[1]);
  }
  int fd() const override { return fds_[0]; }
  void handle_read() override {
    char buf[64];
    [[maybe_unused]] const ssize_t n = read(fds_[0], buf, sizeof buf);
    ++reads;
    if (on_read) on_read();
  }
  void handle_canwrite() override { ++writes; }
  void poke() { ASSERT_EQ(write(fds_[1], "x", 1), 1); }

  int reads = 0;
  int writes = 0;
  bool* destroyed = nullptr;
  std::function<void()> on_read;

 private:
  int fds_[2]{};
};

// one end of a Unix socket pair: writable at once, readable when the other end writes
class TestSocket final : public Pollable {
 public:
  TestSocket() {
    if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK, 0, fds_) != 0) throw std::runtime_error("socketpair");
  }
  ~TestSocket() override {
    close(fds_[0]);
    close(fds_[1]);
  }
  int fd() const override { return fds_[0]; }
  void handle_read() override {
    char buf[64];
    [[maybe_unused]] const ssize_t n = read(fds_[0], buf, sizeof buf);
    ++reads;
  }
  void handle_canwrite() override { ++writes; }
  void handle_error() override { ++errors; }
  void poke() { ASSERT_EQ(write(fds_[1], "x", 1), 1); }
  void hang_up() {
    close(fds_[1]);
    fds_[1] = socket(AF_UNIX, SOCK_STREAM, 0);  // keep the destructor simple
  }

  int reads = 0;
  int writes = 0;
  int errors = 0;

 private:
  int fds_[2]{};
};

TEST(Reactor, WriteInterestTurnsOnAndOff) {
  Reactor reactor;
  TestSocket s;
  reactor.add(s, true);
  EXPECT_EQ(reactor.run_once(1000), 1);
  EXPECT_EQ(s.writes, 1);
  EXPECT_EQ(s.reads, 0);
  // level-triggered: writable again next time
  reactor.run_once(0);
  EXPECT_EQ(s.writes, 2);
  EXPECT_TRUE(reactor.set_want_write(s, false));
  EXPECT_EQ(reactor.run_once(0), 0);
  EXPECT_EQ(s.writes, 2);
  s.poke();
  EXPECT_EQ(reactor.run_once(1000), 1);
  EXPECT_EQ(s.reads, 1);
  EXPECT_EQ(s.writes, 2);
  reactor.remove(s);
  // an fd that is not registered cannot change interest
  EXPECT_FALSE(reactor.set_want_write(s, true));
}

TEST(Reactor, HangUpReachesHandleError) {
  Reactor reactor;
  TestSocket s;
  reactor.add(s);
  s.hang_up();
  EXPECT_EQ(reactor.run_once(1000), 1);
  EXPECT_EQ(s.reads, 1);  // end of stream is readable
  EXPECT_EQ(s.errors, 1);
  reactor.remove(s);
}

TEST(Reactor, AddingTwiceThrows) {
  Reactor reactor;
  TestPipe p;
  reactor.add(p);
  EXPECT_THROW(reactor.add(p), IoError);
}

TEST(Reactor, PollableRemovedEarlierInBatchIsNotCalled) {
  Reactor reactor;
  TestPipe a, b;
  reactor.add(a);
  reactor.add(b);
  // whichever runs first removes the other, which must then not be called
  a.on_read = [&] { reactor.remove(b); };
  b.on_read = [&] { reactor.remove(a); };
  a.poke();
  b.poke();
  EXPECT_EQ(reactor.run_once(1000), 1);
  EXPECT_EQ(a.reads + b.reads, 1);
}

TEST(Reactor, RetiredPollableLivesUntilTheEndOfTheBatch) {
  Reactor reactor;
  bool destroyed = false;
  auto owned = std::make_unique<TestPipe>();
  TestPipe* p = owned.get();
  p->destroyed = &destroyed;
  reactor.add(*p);
  bool destroyed_inside = true;
  p->on_read = [&] {
    reactor.retire(std::move(owned));
    destroyed_inside = destroyed;
  };
  p->poke();
  reactor.run_once(1000);
  EXPECT_FALSE(destroyed_inside);
  EXPECT_TRUE(destroyed);
}

TEST(Reactor, PeriodicTimerFiresOncePerPeriod) {
  // 10 ms period, stopped by a one-shot at 105 ms: 10 expiries (+-1 for scheduling)
  Reactor reactor;
  int calls = 0;
  reactor.add_timer(10 * kNsPerMs, [&] { ++calls; });
  reactor.add_oneshot_timer(105 * kNsPerMs, [&] { reactor.stop(); });
  reactor.run();
  const std::uint64_t expiries = static_cast<std::uint64_t>(calls) + reactor.timer_overruns();
  EXPECT_GE(expiries, 9u);
  EXPECT_LE(expiries, 11u);
  EXPECT_GE(calls, 1);
}

TEST(Reactor, AbsoluteTimerKeepsItsPhase) {
  // first expiry at an absolute time; every call sees now >= first + k * period
  Reactor reactor;
  const TimeNs first = reactor.now_ns() + 20 * kNsPerMs;
  const TimeNs period = 5 * kNsPerMs;
  std::vector<TimeNs> seen;
  reactor.add_timer_at(first, period, [&] {
    seen.push_back(reactor.now_ns());
    if (seen.size() == 4) reactor.stop();
  });
  reactor.run();
  ASSERT_EQ(seen.size(), 4u);
  for (std::size_t k = 0; k < seen.size(); ++k) EXPECT_GE(seen[k], first + static_cast<TimeNs>(k) * period);
}

TEST(Reactor, OneShotFiresOnceAndCancelWorksFromCallbacks) {
  Reactor reactor;
  int oneshot = 0;
  int periodic = 0;
  reactor.add_oneshot_timer(1 * kNsPerMs, [&] { ++oneshot; });
  TimerId self = kNoTimer;
  self = reactor.add_timer(2 * kNsPerMs, [&] {
    ++periodic;
    if (periodic == 3) {
      EXPECT_TRUE(reactor.cancel_timer(self));
    }
  });
  const TimerId never = reactor.add_oneshot_timer(kNsPerS, [&] { ADD_FAILURE() << "cancelled timer fired"; });
  EXPECT_EQ(reactor.timer_count(), 3u);
  EXPECT_TRUE(reactor.cancel_timer(never));
  EXPECT_FALSE(reactor.cancel_timer(never));
  EXPECT_FALSE(reactor.cancel_timer(kNoTimer));
  const TimeNs until = monotonic_now_ns() + 30 * kNsPerMs;
  while (monotonic_now_ns() < until) reactor.run_once(5);
  EXPECT_EQ(oneshot, 1);
  EXPECT_EQ(periodic, 3);
  EXPECT_EQ(reactor.timer_count(), 0u);
}

TEST(Reactor, StandbyTimerFiresOncePerArmAndIsKept) {
  Reactor reactor;
  int fired = 0;
  TimerId t = kNoTimer;
  t = reactor.add_standby_timer([&] {
    ++fired;
    if (fired < 3) {
      EXPECT_TRUE(reactor.arm_timer_at(t, reactor.now_ns() + kNsPerMs));  // re-armed from its own callback
    }
  });
  EXPECT_EQ(reactor.timer_count(), 1u);
  // disarmed until armed: nothing fires
  for (int i = 0; i < 3; ++i) reactor.run_once(5);
  EXPECT_EQ(fired, 0);
  ASSERT_TRUE(reactor.arm_timer_at(t, reactor.now_ns() + kNsPerMs));
  const TimeNs until = monotonic_now_ns() + 40 * kNsPerMs;
  while (monotonic_now_ns() < until) reactor.run_once(5);
  EXPECT_EQ(fired, 3);  // once per arm, never periodic
  EXPECT_EQ(reactor.timer_count(), 1u);  // still there, one timerfd for every wait
  // a disarmed timer does not fire
  ASSERT_TRUE(reactor.arm_timer_at(t, reactor.now_ns() + 5 * kNsPerMs));
  ASSERT_TRUE(reactor.disarm_timer(t));
  const TimeNs until2 = monotonic_now_ns() + 20 * kNsPerMs;
  while (monotonic_now_ns() < until2) reactor.run_once(5);
  EXPECT_EQ(fired, 3);
  // a deadline in the past fires at the next dispatch
  ASSERT_TRUE(reactor.arm_timer_at(t, reactor.now_ns() - kNsPerMs));
  reactor.run_once(50);
  EXPECT_EQ(fired, 4);
  // only standby timers can be armed
  const TimerId periodic = reactor.add_timer(kNsPerS, [] {});
  EXPECT_FALSE(reactor.arm_timer_at(periodic, reactor.now_ns()));
  EXPECT_FALSE(reactor.disarm_timer(periodic));
  EXPECT_FALSE(reactor.arm_timer_at(kNoTimer, reactor.now_ns()));
  EXPECT_TRUE(reactor.cancel_timer(t));
  EXPECT_FALSE(reactor.arm_timer_at(t, reactor.now_ns()));
}

TEST(Reactor, TimerCallbackMayAddTimers) {
  Reactor reactor;
  int chain = 0;
  std::function<void()> next = [&] {
    if (++chain < 5)
      reactor.add_oneshot_timer(kNsPerMs, next);
    else
      reactor.stop();
  };
  reactor.add_oneshot_timer(kNsPerMs, next);
  reactor.run();
  EXPECT_EQ(chain, 5);
}

TEST(Reactor, BadTimerPeriodThrows) {
  Reactor reactor;
  EXPECT_THROW(reactor.add_timer(0, [] {}), IoError);
  EXPECT_THROW(reactor.add_timer_at(reactor.now_ns(), -1, [] {}), IoError);
}

TEST(Reactor, StopFromAnotherThread) {
  Reactor reactor;
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    reactor.stop();
  });
  reactor.run();  // returns only because of stop()
  stopper.join();
  EXPECT_FALSE(reactor.stop_requested());
}

TEST(Reactor, StopBeforeRunReturnsAtOnceAndRunCanBeRepeated) {
  Reactor reactor;
  int ticks = 0;
  reactor.stop();
  EXPECT_TRUE(reactor.stop_requested());
  reactor.add_timer(kNsPerMs, [&] { ++ticks; });
  reactor.run();
  EXPECT_EQ(ticks, 0);
  // a second run goes until the next stop
  reactor.add_oneshot_timer(10 * kNsPerMs, [&] { reactor.stop(); });
  reactor.run();
  EXPECT_GT(ticks, 0);
}

}  // namespace
}  // namespace hilsim::io
