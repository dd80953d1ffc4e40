#include "io/clock.h"

#include <gtest/gtest.h>

#include <chrono>

namespace hilsim::io {
namespace {

TEST(Clock, IsMonotonicAndAgreesWithSteadyClock) {
  // on Linux steady_clock is CLOCK_MONOTONIC: a reading taken between two of ours lies between them
  const TimeNs before = monotonic_now_ns();
  const TimeNs steady =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
  const TimeNs after = monotonic_now_ns();
  EXPECT_LE(before, steady);
  EXPECT_LE(steady, after);
  TimeNs last = monotonic_now_ns();
  for (int i = 0; i < 1000; ++i) {
    const TimeNs now = monotonic_now_ns();
    ASSERT_GE(now, last);
    last = now;
  }
}

}  // namespace
}  // namespace hilsim::io
