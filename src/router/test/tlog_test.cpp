#include "router/tlog.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <vector>

#include "mavlink/encoder.h"
#include "mavlink/parser.h"

namespace hilsim::router {
namespace {

TEST(Tlog, BigEndianTimestampThenRawFrame) {
  const std::string path = ::testing::TempDir() + "/hilsim_tlog_test.tlog";
  const std::uint8_t payload[9] = {0, 0, 0, 0, 2, 12, 1, 3, 3};
  const mavlink::Frame hb = mavlink::encode_frame(0, payload, 9, 1, 1, 0);
  {
    TlogWriter w(path);
    w.write(hb, 0x0102030405060708ull);
    w.write(hb, 0x0102030405060709ull);
    EXPECT_EQ(w.frames(), 2u);
  }
  std::ifstream in(path, std::ios::binary);
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_EQ(bytes.size(), 2 * (8 + hb.size()));
  EXPECT_EQ(bytes[0], 0x01);
  EXPECT_EQ(bytes[7], 0x08);
  EXPECT_EQ(bytes[8], 0xFD);
  // what follows each stamp parses back to the same frame
  mavlink::Parser p;
  int frames = 0;
  p.feed(bytes.data() + 8, hb.size(), [&](const mavlink::Frame& f) {
    EXPECT_EQ(f.msgid, 0u);
    ++frames;
  });
  EXPECT_EQ(frames, 1);
  EXPECT_THROW(TlogWriter("/nonexistent-dir/x.tlog"), std::runtime_error);
  std::remove(path.c_str());
}

// a full disk (/dev/full refuses every write with ENOSPC): the writer says why
// once and stops, never throws, and counts what it could not keep
TEST(Tlog, AFullDiskStopsTheLogWithAReason) {
  TlogWriter w("/dev/full");
  const std::uint8_t payload[9] = {0, 0, 0, 0, 2, 12, 0, 3, 3};
  const mavlink::Frame hb = mavlink::encode_frame(0, payload, 9, 1, 1, 0);
  for (int i = 0; i < 20000; ++i) w.write(hb, 1);
  EXPECT_FALSE(w.flush());
  ASSERT_TRUE(w.failed());
  EXPECT_NE(w.error().find("'/dev/full' failed: No space left on device"), std::string::npos) << w.error();
  EXPECT_GT(w.errors(), 0u);
  EXPECT_EQ(w.frames() + w.errors(), 20000u);
}

}  // namespace
}  // namespace hilsim::router
