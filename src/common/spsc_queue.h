#pragma once
// Bounded lock-free single-producer/single-consumer queue.
// Used wherever data crosses threads on a hot path (router lanes, sim thread
// <-> inflow thread). Capacity is a power of two fixed at construction; no
// allocation after that. push() fails (returns false) when full, so the
// producer decides what to drop; it never blocks.
//
// Thread safety: exactly one thread may call push(), exactly one other thread
// may call pop()/front()/size(). Anything else is a data race.

#include <atomic>
#include <cstddef>
#include <memory>
#include <new>
#include <optional>
#include <stdexcept>
#include <utility>

namespace hilsim {

inline constexpr std::size_t kCacheLine = 64;

template <typename T>
class SpscQueue {
 public:
  explicit SpscQueue(std::size_t capacity) {
    if (capacity < 2 || (capacity & (capacity - 1)) != 0)
      throw std::invalid_argument("SpscQueue capacity must be a power of two >= 2");
    mask_ = capacity - 1;
    slots_ = std::make_unique<T[]>(capacity);
  }
  SpscQueue(const SpscQueue&) = delete;
  SpscQueue& operator=(const SpscQueue&) = delete;

  std::size_t capacity() const { return mask_ + 1; }

  // producer side
  bool push(const T& value) {
    return emplace_with([&](T& slot) { slot = value; });
  }
  bool push(T&& value) {
    return emplace_with([&](T& slot) { slot = std::move(value); });
  }
  // fill the slot in place (avoids a copy of large frames); `fill(T&)`
  template <typename Fill>
  bool emplace_with(Fill&& fill) {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - cached_tail_ > mask_) {
      cached_tail_ = tail_.load(std::memory_order_acquire);
      if (head - cached_tail_ > mask_) return false;
    }
    fill(slots_[head & mask_]);
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  // consumer side: pointer to the oldest element or nullptr; valid until pop()
  T* front() {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == cached_head_) {
      cached_head_ = head_.load(std::memory_order_acquire);
      if (tail == cached_head_) return nullptr;
    }
    return &slots_[tail & mask_];
  }
  void pop() { tail_.store(tail_.load(std::memory_order_relaxed) + 1, std::memory_order_release); }
  bool try_pop(T& out) {
    T* f = front();
    if (!f) return false;
    out = std::move(*f);
    pop();
    return true;
  }
  // approximate from either side
  std::size_t size() const { return head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire); }
  bool empty() const { return size() == 0; }

 private:
  std::unique_ptr<T[]> slots_;
  std::size_t mask_ = 0;
  alignas(kCacheLine) std::atomic<std::size_t> head_{0};
  std::size_t cached_tail_ = 0;  // producer's view of tail
  alignas(kCacheLine) std::atomic<std::size_t> tail_{0};
  std::size_t cached_head_ = 0;  // consumer's view of head
};

}  // namespace hilsim
