#pragma once
// Sequence lock: one writer publishes a value, any number of readers take a
// consistent copy of the newest one. The writer never waits; a reader that
// overlaps a write retries (a write is a few dozen stores, so it rarely
// does). Used where many threads read one latest value, e.g. the pose of a
// world object that every vehicle's sim thread collides with.
//
// The payload is copied through relaxed atomic words, so concurrent reads
// and writes are well defined; T must be bitwise copyable: trivially
// destructible plain data (Eigen's fixed-size vectors and quaternions are,
// though they declare copy constructors).
//
// Thread safety: one writer thread at a time (write), any readers (read).

#include <atomic>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace hilsim {

template <typename T>
class SeqLock {
  static_assert(std::is_trivially_destructible_v<T> && std::is_default_constructible_v<T>,
                "SeqLock holds bitwise-copyable values");
  static constexpr std::size_t kWords = (sizeof(T) + 7) / 8;

 public:
  SeqLock() { write(T{}); }
  explicit SeqLock(const T& initial) { write(initial); }

  void write(const T& value) {
    std::uint64_t words[kWords] = {};
    std::memcpy(words, static_cast<const void*>(&value), sizeof(T));
    const std::uint64_t s = seq_.load(std::memory_order_relaxed);
    seq_.store(s + 1, std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_release);
    for (std::size_t i = 0; i < kWords; ++i) data_[i].store(words[i], std::memory_order_relaxed);
    seq_.store(s + 2, std::memory_order_release);
  }

  T read() const {
    std::uint64_t words[kWords];
    for (;;) {
      const std::uint64_t s0 = seq_.load(std::memory_order_acquire);
      if (s0 & 1u) continue;
      for (std::size_t i = 0; i < kWords; ++i) words[i] = data_[i].load(std::memory_order_relaxed);
      std::atomic_thread_fence(std::memory_order_acquire);
      if (seq_.load(std::memory_order_relaxed) == s0) break;
    }
    T out;
    std::memcpy(static_cast<void*>(&out), words, sizeof(T));
    return out;
  }

  // writes so far
  std::uint64_t version() const { return seq_.load(std::memory_order_acquire) / 2; }

 private:
  std::atomic<std::uint64_t> seq_{0};
  std::atomic<std::uint64_t> data_[kWords]{};
};

}  // namespace hilsim
