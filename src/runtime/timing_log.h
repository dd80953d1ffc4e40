#pragma once
// Per-message timing at the framework core (paper §7): for each sensor
// message sent to the autopilot, the monotonic times of the actuator message
// that answered the previous one, of the step, and of the send. Kept in a
// preallocated ring (no allocation on the hot path; when full, the oldest
// rows are overwritten and counted) and streamed as CSV while the run goes on
// (CsvRingStream: a killed or crashed run keeps all but its last moments, and
// a run longer than the ring loses nothing as long as the stream keeps up):
//   k,sim_time_us,t_act_rx_ns,t_step_start_ns,t_step_end_ns,t_sns_tx_ns,world_ns
// `hilsim report DIR` reads these files (core_<vehicle>.csv).
//
// Thread safety: one writer (the vehicle's thread); one streaming thread
// (CsvRingStream) may read the finished rows while it writes; write_csv()
// after the writer stopped.

#include <array>
#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/time.h"

namespace hilsim::runtime {

struct TimingRecord {
  std::uint64_t k = 0;
  std::uint64_t sim_time_us = 0;
  TimeNs t_act_rx_ns = 0;  // actuator that answered sensor message k (0: none)
  TimeNs t_step_start_ns = 0;
  TimeNs t_step_end_ns = 0;
  TimeNs t_sns_tx_ns = 0;  // sensor message k handed to the OS
  TimeNs world_ns = 0;  // spent on the world in this exchange (T_se: contacts, rays, world sensors, protocol)
};

// one collision as the core felt it: found after a step, its reaction applied
// from the next one (L_impact, paper Figs. 21-23)
struct ImpactRecord {
  std::uint64_t sim_time_us = 0;  // when the contact was found
  double approach_m_s = 0;
  std::int64_t l_impact_sim_ns = 0;  // sim time from the impact to the step applying its reaction
  std::int64_t l_impact_wall_ns = 0;  // wall time from finding it to applying the reaction
  std::array<char, 32> obstacle{};
};

// A ring of rows one thread writes. Alone, it keeps the newest rows (the
// oldest are overwritten and counted). With a reader streaming it
// (start_streaming() before the writer starts) it is a single-producer
// single-consumer queue: the writer fills only slots the reader has
// released and drops a new row when the reader is a whole ring behind
// (counted: dropped()), so no slot is ever read and written at once.
// The writer never waits.
template <class Row>
class RowRing {
 public:
  explicit RowRing(std::size_t capacity) : rows_(capacity) {}
  bool enabled() const { return !rows_.empty(); }
  std::size_t capacity() const { return rows_.size(); }
  std::uint64_t rows_written() const { return begun_.load(std::memory_order_relaxed); }
  std::uint64_t rows_overwritten() const {
    const std::uint64_t n = rows_written();
    return !streaming_ && n > rows_.size() ? n - rows_.size() : 0;
  }
  std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }

  // the writer: the slot for the next row; nullptr when streaming and the reader is a ring behind
  Row* claim() {
    const std::uint64_t n = begun_.load(std::memory_order_relaxed);
    if (streaming_ && n - released_.load(std::memory_order_acquire) >= rows_.size()) {
      dropped_.store(dropped_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
      return nullptr;
    }
    begun_.store(n + 1, std::memory_order_relaxed);
    return &rows_[n % rows_.size()];
  }
  // the writer: rows [0, complete_rows) are final
  void publish(std::uint64_t complete_rows) { complete_.store(complete_rows, std::memory_order_release); }

  // the reader's side (one thread): streaming is announced before the writer starts
  void start_streaming() const { streaming_ = true; }
  std::uint64_t complete() const { return complete_.load(std::memory_order_acquire); }
  // the reader is done with rows [0, n): their slots go back to the writer
  void release(std::uint64_t n) const { released_.store(n, std::memory_order_release); }
  std::uint64_t oldest() const { return rows_overwritten(); }  // the first row still in the ring
  const Row& at(std::uint64_t i) const { return rows_[i % rows_.size()]; }

 private:
  std::vector<Row> rows_;
  std::atomic<std::uint64_t> begun_{0}, complete_{0}, dropped_{0};
  // the reader's state on the ring (a const view can stream it)
  mutable std::atomic<std::uint64_t> released_{0};
  mutable bool streaming_ = false;
};

class TimingLog {
 public:
  explicit TimingLog(std::size_t capacity = 0) : ring_(capacity) {}

  bool enabled() const { return ring_.enabled(); }
  // start a new row for sensor message k; returns it for filling in. The row
  // before it is final from here on (its answer and its send time are in).
  TimingRecord* begin(std::uint64_t k) {
    if (!ring_.enabled()) return nullptr;
    ring_.publish(ring_.rows_written());
    last_ = ring_.claim();  // null: the stream is a ring behind, this row is dropped (counted)
    if (last_) {
      *last_ = TimingRecord{};
      last_->k = k;
    }
    return last_;
  }
  // the row of the last sensor message (to add its answer's arrival time)
  TimingRecord* last() { return last_; }
  // the writer has stopped: its last row is final too
  void finish() { ring_.publish(ring_.rows_written()); }
  std::uint64_t rows_written() const { return ring_.rows_written(); }
  std::uint64_t rows_overwritten() const { return ring_.rows_overwritten(); }
  const RowRing<TimingRecord>& ring() const { return ring_; }

  static const char* csv_header();  // with its newline
  static void write_row(std::FILE* f, const TimingRecord& r);
  // the whole ring at once (after the writer stopped); throws std::runtime_error naming the file
  void write_csv(const std::string& path) const;

 private:
  RowRing<TimingRecord> ring_;
  TimingRecord* last_ = nullptr;
};

// impacts_<vehicle>.csv: sim_time_us,obstacle,approach_m_s,l_impact_sim_ns,l_impact_wall_ns
void write_impacts_csv(const std::string& path, const std::vector<ImpactRecord>& impacts);

// The vehicle's true state at a fixed rate of sim time, for results that are
// judged against the truth (the case study's landing error, flight paths):
// a preallocated ring like TimingLog's, written as truth_<vehicle>.csv:
//   sim_time_us,north_m,east_m,down_m,vn_m_s,ve_m_s,vd_m_s,qw,qx,qy,qz,on_ground
struct TruthSample {
  std::uint64_t sim_time_us = 0;
  float p_ned_m[3] = {0, 0, 0};
  float v_ned_m_s[3] = {0, 0, 0};
  float q_ned_body[4] = {1, 0, 0, 0};  // w, x, y, z
  bool on_ground = false;
};

class TruthTrack {
 public:
  TruthTrack(std::size_t capacity = 0, std::uint64_t interval_us = 20000)
      : ring_(capacity), interval_us_(interval_us) {}
  bool enabled() const { return ring_.enabled(); }
  // whether a sample is due at this sim time (the first, then every interval)
  bool due(std::uint64_t sim_time_us) const {
    return enabled() && (ring_.rows_written() == 0 || sim_time_us >= next_due_us_);
  }
  void record(const TruthSample& s) {
    if (!ring_.enabled()) return;
    if (TruthSample* row = ring_.claim()) {
      *row = s;
      ring_.publish(ring_.rows_written());
    }
    next_due_us_ = s.sim_time_us + interval_us_;
  }
  std::uint64_t rows_written() const { return ring_.rows_written(); }
  std::uint64_t rows_overwritten() const { return ring_.rows_overwritten(); }
  const RowRing<TruthSample>& ring() const { return ring_; }

  static const char* csv_header();
  static void write_row(std::FILE* f, const TruthSample& r);
  // throws std::runtime_error naming the file
  void write_csv(const std::string& path) const;

 private:
  RowRing<TruthSample> ring_;
  std::uint64_t interval_us_;
  std::uint64_t next_due_us_ = 0;
};

// Streams a ring's final rows to its CSV file from another thread (the core's
// main thread, twice a second): the header at open, then whatever is new at
// each pump(), flushed, so the file on disk is never more than one pump
// behind. Made before the writer starts (it puts the ring in streaming mode).
// Rows the writer had to drop because the stream was a ring behind are
// counted (lost()), never made up. Not thread-safe itself: one thread pumps.
template <class Log>
class CsvRingStream {
 public:
  // throws std::runtime_error naming the file
  CsvRingStream(const Log& log, std::string path) : log_(log), path_(std::move(path)) {
    f_ = std::fopen(path_.c_str(), "w");
    if (!f_) throw std::runtime_error("timing log: cannot create '" + path_ + "': " + std::strerror(errno));
    std::fputs(Log::csv_header(), f_);
    check();
    log_.ring().start_streaming();
  }
  ~CsvRingStream() {
    if (f_) std::fclose(f_);
  }
  CsvRingStream(const CsvRingStream&) = delete;
  CsvRingStream& operator=(const CsvRingStream&) = delete;

  // writes the rows finished since the last pump; throws std::runtime_error on a failed write
  void pump() {
    if (!f_) return;
    const auto& ring = log_.ring();
    const std::uint64_t end = ring.complete();
    for (; next_ < end; ++next_) Log::write_row(f_, ring.at(next_));
    ring.release(next_);
    check();
  }
  // the writer has stopped (a TimingLog finish()ed): the rest, then the file is closed
  void close() {
    pump();
    if (f_ && std::fclose(f_) != 0) {
      f_ = nullptr;
      throw std::runtime_error("timing log: write to '" + path_ + "' failed");
    }
    f_ = nullptr;
  }
  bool open() const { return f_ != nullptr; }  // false once a write failed
  std::uint64_t streamed() const { return next_; }
  std::uint64_t lost() const { return log_.ring().dropped(); }

 private:
  void check() {
    if (std::fflush(f_) != 0 || std::ferror(f_)) {
      const int e = errno;
      std::fclose(f_);
      f_ = nullptr;
      throw std::runtime_error("timing log: write to '" + path_ + "' failed: " + std::strerror(e));
    }
  }
  const Log& log_;
  std::string path_;
  std::FILE* f_ = nullptr;
  std::uint64_t next_ = 0;
};

}  // namespace hilsim::runtime
