#include "autopilot/timing_probe.h"

#include <cerrno>
#include <cinttypes>
#include <cstring>
#include <stdexcept>

#include "io/clock.h"

namespace hilsim::autopilot {

std::string TimingProbe::csv_path(const std::string& dir, const std::string& name) {
  std::string p = dir;
  if (!p.empty() && p.back() != '/') p += '/';
  return p + "board_" + name + ".csv";
}

TimingProbe::TimingProbe(const std::string& path, std::size_t capacity, Clock clock)
    : path_(path), clock_(clock != nullptr ? clock : &io::monotonic_now_ns), rows_(capacity > 0 ? capacity : 1) {
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) {
    throw std::runtime_error("timing probe: cannot create '" + path + "': " + std::strerror(errno));
  }
  if (std::fputs("k,t_sns_ns,t_c_ns,t_cs_ns\n", file_) < 0) ++write_errors_;
  std::fflush(file_);
}

TimingProbe::~TimingProbe() {
  flush();
  std::fclose(file_);
}

void TimingProbe::record(TimeNs t_sns_ns, TimeNs t_c_ns, TimeNs t_cs_ns) {
  rows_[used_++] = Row{next_k_++, t_sns_ns, t_c_ns, t_cs_ns};
  if (used_ == rows_.size()) flush();
}

void TimingProbe::flush() {
  for (std::size_t i = 0; i < used_; ++i) {
    const Row& r = rows_[i];
    if (std::fprintf(file_, "%" PRIu64 ",%" PRId64 ",%" PRId64 ",%" PRId64 "\n", r.k, r.t_sns_ns, r.t_c_ns, r.t_cs_ns) <
        0) {
      ++write_errors_;
    }
  }
  used_ = 0;
  if (std::fflush(file_) != 0) ++write_errors_;
}

}  // namespace hilsim::autopilot
