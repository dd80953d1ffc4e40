#include "common/relaxed_counter.h"

#include <gtest/gtest.h>

#include <thread>

namespace hilsim {
namespace {

TEST(RelaxedCounter, CountsAndReadsAsANumber) {
  RelaxedCounter c;
  EXPECT_EQ(c, 0u);
  ++c;
  c += 4;
  EXPECT_EQ(c.value(), 5u);
  EXPECT_GT(c, 4u);
  c = 2;
  EXPECT_EQ(static_cast<std::uint64_t>(c), 2u);
}

// one writer, one reader at the same time: the reader sees a value that
// never goes backwards and ends at the writer's total (tsan-clean by design)
TEST(RelaxedCounter, ReaderSeesAMonotonicValueWhileTheWriterCounts) {
  RelaxedCounter c;
  constexpr std::uint64_t kN = 200000;
  std::thread writer([&] {
    for (std::uint64_t i = 0; i < kN; ++i) ++c;
  });
  std::uint64_t last = 0;
  bool monotonic = true;
  while (last < kN) {
    const std::uint64_t v = c.value();
    monotonic = monotonic && v >= last;
    last = v;
  }
  writer.join();
  EXPECT_TRUE(monotonic);
  EXPECT_EQ(c.value(), kN);
}

}  // namespace
}  // namespace hilsim
