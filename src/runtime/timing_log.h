#pragma once
// Per-message timing at the framework core (paper §7): for each sensor
// message sent to the autopilot, the monotonic times of the actuator message
// that answered the previous one, of the step, and of the send. Kept in a
// preallocated ring (no allocation on the hot path; when full, the oldest
// rows are overwritten and counted) and written as CSV when the run ends:
//   k,sim_time_us,t_act_rx_ns,t_step_start_ns,t_step_end_ns,t_sns_tx_ns
// `hilsim report DIR` reads these files (core_<vehicle>.csv).
//
// Thread safety: one writer (the vehicle's thread); write_csv() after it stopped.

#include <array>
#include <cstdint>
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

class TimingLog {
 public:
  explicit TimingLog(std::size_t capacity = 0) : rows_(capacity) {}

  bool enabled() const { return !rows_.empty(); }
  // start a new row for sensor message k; returns it for filling in
  TimingRecord* begin(std::uint64_t k) {
    if (rows_.empty()) return nullptr;
    TimingRecord& r = rows_[next_ % rows_.size()];
    r = TimingRecord{};
    r.k = k;
    last_ = &r;
    ++next_;
    return &r;
  }
  // the row of the last sensor message (to add its answer's arrival time)
  TimingRecord* last() { return last_; }
  std::uint64_t rows_written() const { return next_; }
  std::uint64_t rows_overwritten() const { return next_ > rows_.size() ? next_ - rows_.size() : 0; }

  // throws std::runtime_error naming the file
  void write_csv(const std::string& path) const;

 private:
  std::vector<TimingRecord> rows_;
  std::uint64_t next_ = 0;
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
      : rows_(capacity), interval_us_(interval_us) {}
  bool enabled() const { return !rows_.empty(); }
  // whether a sample is due at this sim time (the first, then every interval)
  bool due(std::uint64_t sim_time_us) const { return enabled() && (next_ == 0 || sim_time_us >= next_due_us_); }
  void record(const TruthSample& s) {
    if (rows_.empty()) return;
    rows_[next_ % rows_.size()] = s;
    ++next_;
    next_due_us_ = s.sim_time_us + interval_us_;
  }
  std::uint64_t rows_written() const { return next_; }
  // throws std::runtime_error naming the file
  void write_csv(const std::string& path) const;

 private:
  std::vector<TruthSample> rows_;
  std::uint64_t interval_us_;
  std::uint64_t next_ = 0;
  std::uint64_t next_due_us_ = 0;
};

}  // namespace hilsim::runtime
