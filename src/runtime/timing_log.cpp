#include "runtime/timing_log.h"

#include <charconv>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace hilsim::runtime {
namespace {

// a CSV line built with to_chars and written with one fwrite: a fleet's logs
// are tens of thousands of rows a second, and printf's format parsing was most
// of their cost; the digits are the same as printf's (%llu, %lld, %.Nf)
class CsvLine {
 public:
  template <class T>
  CsvLine& integer(T v) {
    sep();
    at_ = std::to_chars(at_, end_, v).ptr;
    return *this;
  }
  CsvLine& fixed(double v, int digits) {
    sep();
    at_ = std::to_chars(at_, end_, v, std::chars_format::fixed, digits).ptr;
    return *this;
  }
  void write(std::FILE* f) {
    *at_++ = '\n';
    std::fwrite(buf_, 1, static_cast<std::size_t>(at_ - buf_), f);
  }

 private:
  void sep() {
    if (at_ != buf_) *at_++ = ',';
  }
  char buf_[512];
  char* at_ = buf_;
  char* end_ = buf_ + sizeof buf_ - 2;  // room for the separator and the newline
};

}  // namespace

const char* TimingLog::csv_header() {
  return "k,sim_time_us,t_act_rx_ns,t_step_start_ns,t_step_end_ns,t_sns_tx_ns,world_ns\n";
}

void TimingLog::write_row(std::FILE* f, const TimingRecord& r) {
  CsvLine()
      .integer(r.k)
      .integer(r.sim_time_us)
      .integer(r.t_act_rx_ns)
      .integer(r.t_step_start_ns)
      .integer(r.t_step_end_ns)
      .integer(r.t_sns_tx_ns)
      .integer(r.world_ns)
      .write(f);
}

void TimingLog::write_csv(const std::string& path) const {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("timing log: cannot create '" + path + "': " + std::strerror(errno));
  std::fputs(csv_header(), f);
  for (std::uint64_t i = ring_.oldest(); i < ring_.rows_written(); ++i) write_row(f, ring_.at(i));
  if (std::fclose(f) != 0) throw std::runtime_error("timing log: write to '" + path + "' failed");
}

void write_impacts_csv(const std::string& path, const std::vector<ImpactRecord>& impacts) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("timing log: cannot create '" + path + "': " + std::strerror(errno));
  std::fputs("sim_time_us,obstacle,approach_m_s,l_impact_sim_ns,l_impact_wall_ns\n", f);
  for (const ImpactRecord& r : impacts)
    std::fprintf(f, "%llu,%s,%.4f,%lld,%lld\n", static_cast<unsigned long long>(r.sim_time_us), r.obstacle.data(),
                 r.approach_m_s, static_cast<long long>(r.l_impact_sim_ns), static_cast<long long>(r.l_impact_wall_ns));
  if (std::fclose(f) != 0) throw std::runtime_error("timing log: write to '" + path + "' failed");
}

const char* TruthTrack::csv_header() {
  return "sim_time_us,north_m,east_m,down_m,vn_m_s,ve_m_s,vd_m_s,qw,qx,qy,qz,on_ground\n";
}

void TruthTrack::write_row(std::FILE* f, const TruthSample& r) {
  CsvLine line;
  line.integer(r.sim_time_us);
  for (float x : r.p_ned_m) line.fixed(x, 4);
  for (float v : r.v_ned_m_s) line.fixed(v, 4);
  for (float q : r.q_ned_body) line.fixed(q, 6);
  line.integer(r.on_ground ? 1 : 0).write(f);
}

void TruthTrack::write_csv(const std::string& path) const {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("truth track: cannot create '" + path + "': " + std::strerror(errno));
  std::fputs(csv_header(), f);
  for (std::uint64_t i = ring_.oldest(); i < ring_.rows_written(); ++i) write_row(f, ring_.at(i));
  if (std::fclose(f) != 0) throw std::runtime_error("truth track: write to '" + path + "' failed");
}

}  // namespace hilsim::runtime
