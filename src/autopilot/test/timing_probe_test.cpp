#include "autopilot/timing_probe.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace hilsim::autopilot {
namespace {

std::string read_all(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TimeNs fake_now() { return 42; }

TEST(TimingProbe, CsvPathFollowsTheReportsNaming) {
  EXPECT_EQ(TimingProbe::csv_path("/tmp/run", "vehicle0"), "/tmp/run/board_vehicle0.csv");
  EXPECT_EQ(TimingProbe::csv_path("/tmp/run/", "uav"), "/tmp/run/board_uav.csv");
}

TEST(TimingProbe, HeaderMatchesWhatTheReportReads) {
  // the reader: tools/report/hilsim_report.py documents and parses these columns
  const std::string report = read_all(std::string(HILSIM_SOURCE_DIR) + "/tools/report/hilsim_report.py");
  ASSERT_NE(report.find("k,t_sns_ns,t_c_ns,t_cs_ns"), std::string::npos);
  for (const char* col : {"\"t_sns_ns\"", "\"t_cs_ns\""}) EXPECT_NE(report.find(col), std::string::npos) << col;
  const std::string path = ::testing::TempDir() + "/board_header.csv";
  { TimingProbe probe(path); }
  EXPECT_EQ(read_all(path), "k,t_sns_ns,t_c_ns,t_cs_ns\n");
}

TEST(TimingProbe, RowsReachTheFileFromTheWriterThread) {
  const std::string path = ::testing::TempDir() + "/board_rows.csv";
  {
    TimingProbe probe(path, 3, &fake_now);
    EXPECT_EQ(probe.now_ns(), 42);
    probe.record(1000, 1500, 1600);
    probe.record(5000, 5400, 5450);
    probe.record(9000, 9300, 9310);
    // the control thread did not write: flush() waits for the writer thread
    probe.flush();
    EXPECT_EQ(probe.buffered(), 0u);
    EXPECT_EQ(probe.written(), 3u);
    EXPECT_EQ(read_all(path), "k,t_sns_ns,t_c_ns,t_cs_ns\n0,1000,1500,1600\n1,5000,5400,5450\n2,9000,9300,9310\n");
    probe.record(13000, 13250, 1700000000123456789);
    EXPECT_EQ(probe.cycles(), 4u);
  }
  // the destructor writes what is left
  EXPECT_EQ(read_all(path),
            "k,t_sns_ns,t_c_ns,t_cs_ns\n0,1000,1500,1600\n1,5000,5400,5450\n2,9000,9300,9310\n"
            "3,13000,13250,1700000000123456789\n");
}

// a burst larger than the queue: rows are dropped and counted, never waited
// for, and every row either reaches the file or is counted as dropped
TEST(TimingProbe, AFullQueueDropsAndCountsNeverBlocks) {
  const std::string path = ::testing::TempDir() + "/board_burst.csv";
  TimingProbe probe(path, 4, &fake_now);
  for (int i = 0; i < 20000; ++i) probe.record(i, i + 1, i + 2);
  probe.flush();
  EXPECT_EQ(probe.cycles(), 20000u);
  EXPECT_GT(probe.dropped(), 0u);
  EXPECT_EQ(probe.written() + probe.dropped(), 20000u);
  EXPECT_EQ(probe.write_errors(), 0u);
}

TEST(TimingProbe, UnwritablePathIsAnError) {
  try {
    TimingProbe probe("/nonexistent-dir-hilsim/board_x.csv");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir-hilsim/board_x.csv"), std::string::npos);
  }
}

}  // namespace
}  // namespace hilsim::autopilot
