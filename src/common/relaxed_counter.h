#pragma once
// RelaxedCounter: a statistics counter that one thread writes and any
// thread may read while it runs (a test polling a session, the summary
// printer). Relaxed atomic: no ordering is implied, a read sees some recent
// value; with one writer the increment is a plain load and store (no locked
// instruction on the hot path).
//
// Thread safety: one writing thread; any number of readers.

#include <atomic>
#include <cstdint>

namespace hilsim {

class RelaxedCounter {
 public:
  RelaxedCounter() = default;
  RelaxedCounter(const RelaxedCounter&) = delete;
  RelaxedCounter& operator=(const RelaxedCounter&) = delete;

  // writer thread only
  RelaxedCounter& operator++() {
    v_.store(v_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    return *this;
  }
  RelaxedCounter& operator+=(std::uint64_t d) {
    v_.store(v_.load(std::memory_order_relaxed) + d, std::memory_order_relaxed);
    return *this;
  }
  RelaxedCounter& operator=(std::uint64_t x) {
    v_.store(x, std::memory_order_relaxed);
    return *this;
  }
  // any thread
  std::uint64_t value() const { return v_.load(std::memory_order_relaxed); }
  operator std::uint64_t() const { return value(); }  // NOLINT: reads like the plain counter it replaces

 private:
  std::atomic<std::uint64_t> v_{0};
};

}  // namespace hilsim
