#include "runtime/timing_log.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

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

TEST(TruthTrack, RowsHavePrintfsDigits) {
  // rows are formatted without printf (a fleet writes tens of thousands a
  // second); the file must read as printf's %.4f / %.6f / %lld would write it
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<float> pos(-5000.0f, 5000.0f), unit(-1.0f, 1.0f);
  std::uniform_int_distribution<std::int64_t> ns(-4'000'000'000'000'000'000, 4'000'000'000'000'000'000);
  const std::string path = ::testing::TempDir() + "/digits.csv";
  std::string expected;
  std::FILE* f = std::fopen(path.c_str(), "w");
  ASSERT_NE(f, nullptr);
  char line[512];
  for (int i = 0; i < 2000; ++i) {
    TruthSample t;
    t.sim_time_us = static_cast<std::uint64_t>(i) * 20000u;
    for (float& x : t.p_ned_m) x = i == 0 ? -0.00001f : pos(rng);
    for (float& v : t.v_ned_m_s) v = unit(rng) * 30.0f;
    for (float& q : t.q_ned_body) q = unit(rng);
    t.on_ground = i % 3 == 0;
    TruthTrack::write_row(f, t);
    std::snprintf(line, sizeof line, "%llu,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.6f,%.6f,%.6f,%.6f,%d\n",
                  static_cast<unsigned long long>(t.sim_time_us), t.p_ned_m[0], t.p_ned_m[1], t.p_ned_m[2],
                  t.v_ned_m_s[0], t.v_ned_m_s[1], t.v_ned_m_s[2], t.q_ned_body[0], t.q_ned_body[1], t.q_ned_body[2],
                  t.q_ned_body[3], t.on_ground ? 1 : 0);
    expected += line;
    TimingRecord r;
    r.k = static_cast<std::uint64_t>(i) * 7919u;
    r.sim_time_us = t.sim_time_us;
    r.t_act_rx_ns = ns(rng);
    r.t_step_start_ns = i;
    r.t_step_end_ns = -i;
    r.t_sns_tx_ns = ns(rng);
    r.world_ns = 0;
    TimingLog::write_row(f, r);
    std::snprintf(line, sizeof line, "%llu,%llu,%lld,%lld,%lld,%lld,%lld\n", static_cast<unsigned long long>(r.k),
                  static_cast<unsigned long long>(r.sim_time_us), static_cast<long long>(r.t_act_rx_ns),
                  static_cast<long long>(r.t_step_start_ns), static_cast<long long>(r.t_step_end_ns),
                  static_cast<long long>(r.t_sns_tx_ns), static_cast<long long>(r.world_ns));
    expected += line;
  }
  std::fclose(f);
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), expected);
  EXPECT_NE(expected.find(",-0.0000,"), std::string::npos) << "a tiny negative keeps its sign, as printf writes it";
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

namespace hilsim::runtime {
namespace {

std::vector<std::string> file_lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

// what a killed run leaves: the rows streamed so far are on disk before close
TEST(CsvRingStream, RowsReachTheFileWhileTheRunGoesOnAndTheLastOneAtTheEnd) {
  TimingLog log(16);
  const std::string path = ::testing::TempDir() + "/core_stream.csv";
  CsvRingStream<TimingLog> stream(log, path);
  EXPECT_EQ(file_lines(path).size(), 1u) << "the header at once";
  for (std::uint64_t k = 0; k < 3; ++k) log.begin(k)->t_sns_tx_ns = static_cast<TimeNs>(100 + k);
  stream.pump();
  // rows 0 and 1 are final; row 2 may still get its answer's arrival time
  auto lines = file_lines(path);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[2], "1,0,0,0,0,101,0");
  log.last()->t_act_rx_ns = 55;
  log.finish();  // the writer stopped
  stream.close();
  lines = file_lines(path);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[3], "2,0,55,0,0,102,0");
  EXPECT_EQ(stream.streamed(), 3u);
  EXPECT_EQ(stream.lost(), 0u);
}

TEST(CsvRingStream, WhenTheStreamFallsARingBehindNewRowsAreDroppedAndCounted) {
  TruthTrack track(4, 1);
  const std::string path = ::testing::TempDir() + "/truth_stream.csv";
  CsvRingStream<TruthTrack> stream(track, path);
  auto record = [&](std::uint64_t t) {
    TruthSample s;
    s.sim_time_us = t;
    track.record(s);
  };
  for (std::uint64_t t = 1; t <= 10; ++t) record(t);  // no pump: rows 5..10 find no free slot
  EXPECT_EQ(stream.lost(), 6u);
  stream.pump();
  record(11);  // the slots are free again
  stream.close();
  EXPECT_EQ(stream.streamed(), 5u);
  const auto lines = file_lines(path);
  ASSERT_EQ(lines.size(), 6u);
  EXPECT_EQ(lines[1].substr(0, 2), "1,");
  EXPECT_EQ(lines[4].substr(0, 2), "4,");
  EXPECT_EQ(lines[5].substr(0, 3), "11,");
}

// the vehicle's thread records while another streams: every row arrives once, in
// order, or is counted as dropped (never torn); under TSan in CI
TEST(CsvRingStream, AWriterThreadAndAStreamingThreadNeverShareARow) {
  TruthTrack track(64, 1);
  const std::string path = ::testing::TempDir() + "/truth_threads.csv";
  CsvRingStream<TruthTrack> stream(track, path);
  constexpr std::uint64_t kRows = 20000;
  std::atomic<bool> done{false};
  std::thread writer([&] {
    for (std::uint64_t t = 1; t <= kRows; ++t) {
      TruthSample s;
      s.sim_time_us = t;
      for (float& p : s.p_ned_m) p = static_cast<float>(t);  // a torn row would mix two rows' values
      track.record(s);
      if (t % 16 == 0) std::this_thread::yield();
    }
    done.store(true);
  });
  while (!done.load()) stream.pump();
  writer.join();
  stream.close();
  EXPECT_EQ(stream.streamed() + stream.lost(), kRows);
  std::uint64_t prev = 0;
  const auto lines = file_lines(path);
  ASSERT_EQ(lines.size(), stream.streamed() + 1);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    std::uint64_t t = 0;
    float n = 0, e = 0, d = 0;
    ASSERT_EQ(std::sscanf(lines[i].c_str(), "%lu,%f,%f,%f", &t, &n, &e, &d), 4) << lines[i];
    EXPECT_GT(t, prev) << "in order, each once";
    EXPECT_EQ(n, static_cast<float>(t)) << "row " << i << " torn: " << lines[i];
    EXPECT_EQ(d, static_cast<float>(t)) << "row " << i << " torn: " << lines[i];
    prev = t;
  }
}

TEST(CsvRingStream, AFileThatCannotBeWrittenIsNamedAndClosed) {
  EXPECT_THROW(CsvRingStream<TimingLog>(TimingLog(4), "/nonexistent/core.csv"), std::runtime_error);
  TimingLog log(4);
  try {
    CsvRingStream<TimingLog> full(log, "/dev/full");  // a full disk: the header's flush fails
    FAIL() << "a full disk was not noticed";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/full"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hilsim::runtime
