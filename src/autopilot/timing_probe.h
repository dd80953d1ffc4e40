#pragma once
// TimingProbe: the board-side timing log of paper §7.1 (Fig. 16). Per
// control cycle k it records, on its own monotonic clock:
//   t_sns  sensor message received (the newest one the cycle used)
//   t_c    control output computed
//   t_cs   actuator message handed to the link
// and writes them to DIR/board_<name>.csv as
//   k,t_sns_ns,t_c_ns,t_cs_ns
// the format tools/report/hilsim_report.py reads (L_sim = t_sns(k+1) - t_cs(k),
// T_sns = t_sns(k+1) - t_sns(k)).
//
// Rows go into a preallocated single-producer queue; record() never
// allocates, takes no lock and never touches the file. A writer thread of
// the probe's own drains the queue to the file every 20 ms, so the control
// loop never waits on I/O. A row that finds the queue full is dropped and
// counted (dropped()), never waited for. flush() waits (at most 2 s) until
// the writer has written every row recorded so far; the destructor writes
// the rest. The file is created (truncated) with its header at
// construction; an unwritable path throws std::runtime_error naming it.
//
// Thread safety: one thread records and flushes (the control loop); the
// counters may be read from any thread.

#include <cstddef>
#include <cstdint>
#include <atomic>
#include <cstdio>
#include <string>
#include <thread>

#include "common/spsc_queue.h"
#include "common/time.h"

namespace hilsim::autopilot {

class TimingProbe {
 public:
  using Clock = TimeNs (*)();

  struct Row {
    std::uint64_t k = 0;
    TimeNs t_sns_ns = 0;
    TimeNs t_c_ns = 0;
    TimeNs t_cs_ns = 0;
  };

  // path of the CSV for one board: DIR/board_<name>.csv
  static std::string csv_path(const std::string& dir, const std::string& name);

  // opens `path` (truncating it) and writes the header; the queue holds
  // `capacity` rows (rounded up to a power of two, at least 2); clock
  // defaults to CLOCK_MONOTONIC
  explicit TimingProbe(const std::string& path, std::size_t capacity = 65536, Clock clock = nullptr);
  ~TimingProbe();
  TimingProbe(const TimingProbe&) = delete;
  TimingProbe& operator=(const TimingProbe&) = delete;

  // the probe's clock, in ns
  TimeNs now_ns() const { return clock_(); }

  // one control cycle; k counts from 0 in call order
  void record(TimeNs t_sns_ns, TimeNs t_c_ns, TimeNs t_cs_ns);

  // waits until every row recorded so far is in the file (at most 2 s)
  void flush();

  const std::string& path() const { return path_; }
  std::uint64_t cycles() const { return next_k_.load(std::memory_order_relaxed); }
  // recorded, not yet written
  std::uint64_t buffered() const { return cycles() - dropped() - written(); }
  std::uint64_t written() const { return written_.load(std::memory_order_acquire); }
  std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }
  std::uint64_t write_errors() const { return write_errors_.load(std::memory_order_relaxed); }

 private:
  void drain();  // writer thread

  std::string path_;
  std::FILE* file_ = nullptr;
  Clock clock_;
  SpscQueue<Row> queue_;
  std::atomic<std::uint64_t> next_k_{0}, dropped_{0}, written_{0}, write_errors_{0};
  std::atomic<bool> stop_{false};
  std::thread writer_;
};

}  // namespace hilsim::autopilot
