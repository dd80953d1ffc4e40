#pragma once
// Fixed-memory latency histogram for the forwarding path: 1 µs buckets up
// to 1 ms, then 100 µs buckets up to 100 ms, and one overflow bucket.
// add() is O(1), allocation-free; percentiles are read from the buckets
// (bucket upper edge, so they never understate).
//
// Thread safety: none; one writer, read on the same thread.

#include <algorithm>
#include <array>
#include <cstdint>

#include "common/time.h"

namespace hilsim::router {

class LatencyHistogram {
 public:
  void add(TimeNs latency_ns) {
    if (latency_ns < 0) latency_ns = 0;
    const std::int64_t us = latency_ns / kNsPerUs;
    std::size_t b;
    if (us < kFine)
      b = static_cast<std::size_t>(us);
    else if (us < kCoarseEndUs)
      b = static_cast<std::size_t>(kFine + (us - kFine) / kCoarseUs);
    else
      b = kBuckets - 1;
    ++counts_[b];
    ++count_;
    sum_ns_ += latency_ns;
    max_ns_ = std::max(max_ns_, latency_ns);
  }
  std::uint64_t count() const { return count_; }
  double mean_us() const { return count_ ? static_cast<double>(sum_ns_) / static_cast<double>(count_) / 1e3 : 0.0; }
  double max_us() const { return static_cast<double>(max_ns_) / 1e3; }
  // q in [0, 1]
  double percentile_us(double q) const {
    if (count_ == 0) return 0.0;
    const auto rank = static_cast<std::uint64_t>(q * static_cast<double>(count_ - 1)) + 1;
    std::uint64_t seen = 0;
    for (std::size_t b = 0; b < kBuckets; ++b) {
      seen += counts_[b];
      if (seen >= rank) return std::min(upper_edge_us(b), max_us());
    }
    return max_us();
  }
  void merge(const LatencyHistogram& other) {
    for (std::size_t b = 0; b < kBuckets; ++b) counts_[b] += other.counts_[b];
    count_ += other.count_;
    sum_ns_ += other.sum_ns_;
    max_ns_ = std::max(max_ns_, other.max_ns_);
  }
  void clear() { *this = LatencyHistogram{}; }

 private:
  static constexpr std::int64_t kFine = 1000;  // 1 µs buckets below 1 ms
  static constexpr std::int64_t kCoarseUs = 100;  // then 100 µs buckets
  static constexpr std::int64_t kCoarseEndUs = 100000;
  static constexpr std::size_t kBuckets = static_cast<std::size_t>(kFine + (kCoarseEndUs - kFine) / kCoarseUs + 1);
  static double upper_edge_us(std::size_t b) {
    const auto i = static_cast<std::int64_t>(b);
    if (i < kFine) return static_cast<double>(i + 1);
    if (b < kBuckets - 1) return static_cast<double>(kFine + (i - kFine + 1) * kCoarseUs);
    return 1e9;
  }
  std::array<std::uint64_t, kBuckets> counts_{};
  std::uint64_t count_ = 0;
  std::int64_t sum_ns_ = 0;
  TimeNs max_ns_ = 0;
};

}  // namespace hilsim::router
