#include "runtime/timing_log.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace hilsim::runtime {

const char* TimingLog::csv_header() {
  return "k,sim_time_us,t_act_rx_ns,t_step_start_ns,t_step_end_ns,t_sns_tx_ns,world_ns\n";
}

void TimingLog::write_row(std::FILE* f, const TimingRecord& r) {
  std::fprintf(f, "%llu,%llu,%lld,%lld,%lld,%lld,%lld\n", static_cast<unsigned long long>(r.k),
               static_cast<unsigned long long>(r.sim_time_us), static_cast<long long>(r.t_act_rx_ns),
               static_cast<long long>(r.t_step_start_ns), static_cast<long long>(r.t_step_end_ns),
               static_cast<long long>(r.t_sns_tx_ns), static_cast<long long>(r.world_ns));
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
  std::fprintf(f, "%llu,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.6f,%.6f,%.6f,%.6f,%d\n",
               static_cast<unsigned long long>(r.sim_time_us), r.p_ned_m[0], r.p_ned_m[1], r.p_ned_m[2], r.v_ned_m_s[0],
               r.v_ned_m_s[1], r.v_ned_m_s[2], r.q_ned_body[0], r.q_ned_body[1], r.q_ned_body[2], r.q_ned_body[3],
               r.on_ground ? 1 : 0);
}

void TruthTrack::write_csv(const std::string& path) const {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("truth track: cannot create '" + path + "': " + std::strerror(errno));
  std::fputs(csv_header(), f);
  for (std::uint64_t i = ring_.oldest(); i < ring_.rows_written(); ++i) write_row(f, ring_.at(i));
  if (std::fclose(f) != 0) throw std::runtime_error("truth track: write to '" + path + "' failed");
}

}  // namespace hilsim::runtime
