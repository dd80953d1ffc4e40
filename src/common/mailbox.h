#pragma once
// Latest-value mailbox: one writer publishes a value, one reader takes the
// newest one. Older values are overwritten, never queued: this is what the
// sim thread wants from, e.g., the world's contact reports or the actuator
// command held between HITL updates. Implemented as a triple buffer, so
// neither side ever waits or takes a lock. T must be copyable.
//
// Thread safety: one writer thread (write) and one reader thread (read).

#include <atomic>
#include <cstdint>

namespace hilsim {

template <typename T>
class Mailbox {
 public:
  Mailbox() = default;
  explicit Mailbox(const T& initial) {
    for (auto& b : buffers_) b = initial;
  }

  // writer: publish a new value
  void write(const T& value) {
    buffers_[back_] = value;
    // swap back with the middle slot, marking it fresh
    const std::uint8_t prev = middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = prev & kIndex;
    ++writes_;
  }

  // reader: copy the newest value into `out`; returns true if it is new since
  // the last read (out is then updated), false if nothing new was written
  bool read(T& out) {
    if ((middle_.load(std::memory_order_relaxed) & kFresh) != 0) {
      const std::uint8_t prev = middle_.exchange(front_, std::memory_order_acq_rel);
      front_ = prev & kIndex;
      out = buffers_[front_];
      return true;
    }
    return false;
  }
  // reader: the newest value, whether new or not
  const T& latest() {
    if ((middle_.load(std::memory_order_relaxed) & kFresh) != 0) {
      const std::uint8_t prev = middle_.exchange(front_, std::memory_order_acq_rel);
      front_ = prev & kIndex;
    }
    return buffers_[front_];
  }
  // writer-side count of values published (for statistics)
  std::uint64_t writes() const { return writes_; }

 private:
  static constexpr std::uint8_t kFresh = 0x4;
  static constexpr std::uint8_t kIndex = 0x3;
  T buffers_[3]{};
  std::uint8_t back_ = 0;  // owned by the writer
  std::uint8_t front_ = 1;  // owned by the reader
  std::atomic<std::uint8_t> middle_{2};
  std::uint64_t writes_ = 0;
};

}  // namespace hilsim
