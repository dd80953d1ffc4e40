#include "io/tx_queue.h"

#include <gtest/gtest.h>

#include <vector>

namespace hilsim::io {
namespace {

std::vector<std::uint8_t> pattern(std::size_t len, std::uint8_t seed) {
  std::vector<std::uint8_t> v(len);
  for (std::size_t i = 0; i < len; ++i) v[i] = static_cast<std::uint8_t>(seed + i * 7);
  return v;
}

std::vector<std::uint8_t> gather(const iovec* iov, int count) {
  std::vector<std::uint8_t> out;
  for (int i = 0; i < count; ++i) {
    const auto* p = static_cast<const std::uint8_t*>(iov[i].iov_base);
    out.insert(out.end(), p, p + iov[i].iov_len);
  }
  return out;
}

TEST(TxQueue, RefusesWhenFramesOrBytesRunOut) {
  TxQueue q(3, 100);
  const auto f = pattern(30, 1);
  EXPECT_TRUE(q.push(f.data(), 30));
  EXPECT_TRUE(q.push(f.data(), 30));
  EXPECT_TRUE(q.push(f.data(), 30));
  EXPECT_FALSE(q.push(f.data(), 1));  // 3 frames
  EXPECT_EQ(q.frames(), 3u);
  q.pop();
  EXPECT_TRUE(q.push(f.data(), 11));  // a free frame slot again, 71 of 100 bytes
  EXPECT_EQ(q.frames(), 3u);
  EXPECT_EQ(q.pending_bytes(), 71u);
}

TEST(TxQueue, ByteLimitIsExact) {
  TxQueue q(10, 100);
  const auto f = pattern(40, 2);
  EXPECT_TRUE(q.push(f.data(), 40));
  EXPECT_TRUE(q.push(f.data(), 40));
  EXPECT_FALSE(q.push(f.data(), 21));
  EXPECT_TRUE(q.push(f.data(), 20));
  EXPECT_EQ(q.pending_bytes(), 100u);
  EXPECT_FALSE(q.push(f.data(), 1));
  EXPECT_FALSE(q.push(f.data(), 0));  // empty frames are refused
  const auto big = pattern(101, 3);
  TxQueue empty(10, 100);
  EXPECT_FALSE(empty.push(big.data(), big.size()));
  TxQueue none(0, 0);
  EXPECT_FALSE(none.push(f.data(), 1));
}

TEST(TxQueue, FramesSurviveWrapAround) {
  TxQueue q(4, 64);
  std::vector<std::vector<std::uint8_t>> expected;
  std::uint8_t seed = 0;
  // push and pop frames of awkward sizes many times round the ring
  for (int round = 0; round < 200; ++round) {
    const std::size_t len = 5 + static_cast<std::size_t>(round * 13) % 27;
    auto f = pattern(len, seed++);
    while (!q.push(f.data(), f.size())) {
      iovec iov[2];
      const int n = q.peek_front(iov);
      ASSERT_GT(n, 0);
      ASSERT_EQ(gather(iov, n), expected.front());
      ASSERT_EQ(q.front_length(), expected.front().size());
      q.pop();
      expected.erase(expected.begin());
    }
    expected.push_back(f);
  }
  EXPECT_EQ(q.frames(), expected.size());
  EXPECT_EQ(q.clear(), expected.size());
  EXPECT_TRUE(q.empty());
}

TEST(TxQueue, PeekFramesGivesEachQueuedFrameWholeAcrossTheWrap) {
  TxQueue q(8, 64);
  std::vector<std::vector<std::uint8_t>> expected;
  std::uint8_t seed = 0;
  for (int round = 0; round < 100; ++round) {
    // fill, then read the whole queue in batches of 3 as a sendmmsg writer does
    for (;;) {
      auto f = pattern(5 + static_cast<std::size_t>(round * 11 + seed) % 19, seed);
      if (!q.push(f.data(), f.size())) break;
      expected.push_back(f);
      ++seed;
    }
    while (!q.empty()) {
      iovec iov[6];
      int counts[3];
      const std::size_t n = q.peek_frames(iov, counts, 3);
      ASSERT_EQ(n, std::min<std::size_t>(3, q.frames()));
      for (std::size_t i = 0; i < n; ++i) {
        ASSERT_GE(counts[i], 1);
        ASSERT_LE(counts[i], 2);
        ASSERT_EQ(gather(iov + 2 * i, counts[i]), expected[i]);
      }
      for (std::size_t i = 0; i < n; ++i) q.pop();
      expected.erase(expected.begin(), expected.begin() + static_cast<std::ptrdiff_t>(n));
    }
  }
  iovec iov[2];
  int count = 0;
  EXPECT_EQ(q.peek_frames(iov, &count, 1), 0u);
}

TEST(TxQueue, PartialConsumeKeepsTheRestOfTheFrontFrame) {
  TxQueue q(8, 50);
  const auto a = pattern(20, 10);
  const auto b = pattern(25, 50);
  ASSERT_TRUE(q.push(a.data(), a.size()));
  ASSERT_TRUE(q.push(b.data(), b.size()));
  EXPECT_EQ(q.consume_bytes(7), 0u);
  EXPECT_EQ(q.front_offset(), 7u);
  EXPECT_EQ(q.pending_bytes(), 38u);
  iovec iov[2];
  std::vector<std::uint8_t> rest(a.begin() + 7, a.end());
  rest.insert(rest.end(), b.begin(), b.end());
  EXPECT_EQ(gather(iov, q.peek_bytes(iov)), rest);
  // 13 finish frame a, 5 more start frame b
  EXPECT_EQ(q.consume_bytes(18), 1u);
  EXPECT_EQ(q.frames(), 1u);
  EXPECT_EQ(q.front_offset(), 5u);
  // a new frame wraps in the ring behind the started one
  const auto c = pattern(24, 90);
  EXPECT_TRUE(q.push(c.data(), c.size()));
  std::vector<std::uint8_t> rest2(b.begin() + 5, b.end());
  rest2.insert(rest2.end(), c.begin(), c.end());
  EXPECT_EQ(gather(iov, q.peek_bytes(iov)), rest2);
  EXPECT_EQ(q.consume_bytes(1000), 2u);
  EXPECT_TRUE(q.empty());
  EXPECT_EQ(q.peek_bytes(iov), 0);
}

}  // namespace
}  // namespace hilsim::io
