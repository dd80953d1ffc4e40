#include "common/seqlock.h"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

namespace hilsim {
namespace {

struct Triple {
  double a = 0, b = 0, c = 0;
};

TEST(SeqLock, ReadersNeverSeeATornValue) {
  SeqLock<Triple> lock;
  std::atomic<bool> stop{false};
  std::atomic<long> torn{0}, reads{0};
  std::vector<std::thread> readers;
  for (int r = 0; r < 2; ++r) {
    readers.emplace_back([&] {
      while (!stop.load()) {
        const Triple t = lock.read();
        if (t.b != 2 * t.a || t.c != 3 * t.a) ++torn;
        ++reads;
      }
    });
  }
  // keep writing until the readers have overlapped many writes (a loaded
  // machine may start them late)
  int i = 0;
  while (i < 200000 || reads.load() < 20000) {
    ++i;
    lock.write({double(i), 2.0 * i, 3.0 * i});
  }
  stop = true;
  for (auto& t : readers) t.join();
  EXPECT_EQ(torn.load(), 0);
  EXPECT_EQ(lock.read().a, double(i));
  EXPECT_EQ(lock.version(), static_cast<std::uint64_t>(i) + 1);  // the constructor's write counts
}

}  // namespace
}  // namespace hilsim
