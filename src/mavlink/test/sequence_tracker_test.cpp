#include "mavlink/sequence_tracker.h"

#include <gtest/gtest.h>

namespace hilsim::mavlink {
namespace {

TEST(SequenceTracker, CountsGapsAcrossWrap) {
  SequenceTracker t;
  EXPECT_EQ(t.observe(1, 1, 250), 0u);  // first frame: nothing known lost
  EXPECT_EQ(t.observe(1, 1, 251), 0u);
  EXPECT_EQ(t.observe(1, 1, 254), 2u);  // 252, 253 lost
  EXPECT_EQ(t.observe(1, 1, 1), 2u);  // 255, 0 lost across the wrap
  EXPECT_EQ(t.observe(1, 1, 2), 0u);
  const SequenceStats s = t.stats(1, 1);
  EXPECT_EQ(s.received, 5u);
  EXPECT_EQ(s.lost, 4u);
  EXPECT_EQ(s.duplicates, 0u);
}

TEST(SequenceTracker, StreamsAreIndependent) {
  SequenceTracker t;
  for (int i = 0; i < 10; ++i) t.observe(1, 1, static_cast<std::uint8_t>(i));
  for (int i = 0; i < 10; i += 2) t.observe(2, 1, static_cast<std::uint8_t>(i));
  t.observe(1, 2, 0);
  EXPECT_EQ(t.stats(1, 1).lost, 0u);
  EXPECT_EQ(t.stats(2, 1).lost, 4u);
  EXPECT_EQ(t.stats(2, 1).received, 5u);
  EXPECT_EQ(t.stats(1, 2).received, 1u);
  EXPECT_EQ(t.stats(3, 3).received, 0u);
  EXPECT_EQ(t.total().received, 16u);
  EXPECT_EQ(t.total().lost, 4u);
}

TEST(SequenceTracker, DuplicateIsNotALoss) {
  SequenceTracker t;
  t.observe(5, 5, 10);
  EXPECT_EQ(t.observe(5, 5, 10), 0u);
  EXPECT_EQ(t.stats(5, 5).duplicates, 1u);
  EXPECT_EQ(t.stats(5, 5).lost, 0u);
  t.reset();
  EXPECT_EQ(t.stats(5, 5).received, 0u);
  EXPECT_EQ(t.total().received, 0u);
}

TEST(SequenceTracker, FullWrapWithoutLoss) {
  SequenceTracker t;
  for (int i = 0; i < 1000; ++i) t.observe(255, 255, static_cast<std::uint8_t>(i));
  EXPECT_EQ(t.stats(255, 255).received, 1000u);
  EXPECT_EQ(t.stats(255, 255).lost, 0u);
}

}  // namespace
}  // namespace hilsim::mavlink
