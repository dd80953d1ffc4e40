#include "runtime/timing_log.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

namespace hilsim::runtime {
namespace {

TEST(TimingLog, RingKeepsTheNewestRowsAndWritesCsv) {
  TimingLog log(3);
  for (std::uint64_t k = 0; k < 5; ++k) {
    TimingRecord* r = log.begin(k);
    ASSERT_NE(r, nullptr);
    r->sim_time_us = 4000 * k;
    r->t_sns_tx_ns = static_cast<TimeNs>(1000 + k);
  }
  log.last()->t_act_rx_ns = 77;
  EXPECT_EQ(log.rows_written(), 5u);
  EXPECT_EQ(log.rows_overwritten(), 2u);
  const std::string path = ::testing::TempDir() + "/core_t.csv";
  log.write_csv(path);
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(),
            "k,sim_time_us,t_act_rx_ns,t_step_start_ns,t_step_end_ns,t_sns_tx_ns,world_ns\n"
            "2,8000,0,0,0,1002,0\n3,12000,0,0,0,1003,0\n4,16000,77,0,0,1004,0\n");
  EXPECT_FALSE(TimingLog(0).enabled());
  EXPECT_THROW(log.write_csv("/nonexistent/x.csv"), std::runtime_error);
}

TEST(TruthTrack, SamplesAtItsIntervalAndWritesCsv) {
  TruthTrack track(100, 20000);
  int recorded = 0;
  for (std::uint64_t t = 0; t <= 100000; t += 4000) {  // 250 Hz steps for 0.1 s
    if (!track.due(t)) continue;
    TruthSample s;
    s.sim_time_us = t;
    s.p_ned_m[2] = -0.5f * static_cast<float>(recorded);
    s.on_ground = recorded == 0;
    track.record(s);
    ++recorded;
  }
  EXPECT_EQ(recorded, 6);  // 0, 20, 40, 60, 80, 100 ms
  const std::string path = ::testing::TempDir() + "/truth_t.csv";
  track.write_csv(path);
  std::ifstream in(path);
  std::string header, first, line, last;
  std::getline(in, header);
  std::getline(in, first);
  while (std::getline(in, line)) last = line;
  EXPECT_EQ(header, "sim_time_us,north_m,east_m,down_m,vn_m_s,ve_m_s,vd_m_s,qw,qx,qy,qz,on_ground");
  EXPECT_EQ(first.substr(0, 2), "0,");
  EXPECT_EQ(first.back(), '1');
  EXPECT_EQ(last.substr(0, 23), "100000,0.0000,0.0000,-2");
  EXPECT_FALSE(TruthTrack().enabled());
  EXPECT_FALSE(TruthTrack().due(0));
}

}  // namespace
}  // namespace hilsim::runtime

namespace hilsim::runtime {
namespace {

TEST(TimingLog, WorldTimeColumnAndImpactsFile) {
  TimingLog log(4);
  TimingRecord* r = log.begin(0);
  ASSERT_NE(r, nullptr);
  r->world_ns = 1234;
  const std::string path = ::testing::TempDir() + "/core_w.csv";
  log.write_csv(path);
  std::ifstream in(path);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  EXPECT_NE(header.find(",world_ns"), std::string::npos) << header;
  EXPECT_EQ(row.substr(row.rfind(',') + 1), "1234");

  ImpactRecord imp;
  imp.sim_time_us = 24940000;
  imp.approach_m_s = 4.51;
  imp.l_impact_sim_ns = 4000000;
  imp.l_impact_wall_ns = 3944600;
  std::snprintf(imp.obstacle.data(), imp.obstacle.size(), "wall_east");
  const std::string ipath = ::testing::TempDir() + "/impacts_w.csv";
  write_impacts_csv(ipath, {imp});
  std::ifstream iin(ipath);
  std::getline(iin, header);
  std::getline(iin, row);
  EXPECT_EQ(header, "sim_time_us,obstacle,approach_m_s,l_impact_sim_ns,l_impact_wall_ns");
  EXPECT_EQ(row, "24940000,wall_east,4.5100,4000000,3944600");
}

}  // namespace
}  // namespace hilsim::runtime
