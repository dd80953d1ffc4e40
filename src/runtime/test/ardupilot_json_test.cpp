#include "runtime/ardupilot_json.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace hilsim::runtime {
namespace {

std::vector<std::uint8_t> servo_packet(std::uint16_t magic, std::uint16_t rate, std::uint32_t count,
                                       const std::vector<std::uint16_t>& pwm, int channels = 16) {
  std::vector<std::uint8_t> b;
  auto u16 = [&](std::uint16_t v) {
    b.push_back(static_cast<std::uint8_t>(v));
    b.push_back(static_cast<std::uint8_t>(v >> 8));
  };
  u16(magic);
  u16(rate);
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<std::uint8_t>(count >> (8 * i)));
  for (int i = 0; i < channels; ++i) u16(i < static_cast<int>(pwm.size()) ? pwm[static_cast<std::size_t>(i)] : 0);
  return b;
}

TEST(ArduPilotJson, ParsesServoPackets) {
  const auto b = servo_packet(kArduPilotMagic16, 1200, 77, {1000, 1500, 2000, 1100});
  const auto p = parse_servo_packet(b.data(), b.size());
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->frame_rate_hz, 1200);
  EXPECT_EQ(p->frame_count, 77u);
  EXPECT_EQ(p->pwm[1], 1500);
  const auto in = ArduPilotJsonProtocol::actuators_from_pwm(*p, 4);
  EXPECT_DOUBLE_EQ(in.controls[0], 0.0);
  EXPECT_DOUBLE_EQ(in.controls[1], 0.5);
  EXPECT_DOUBLE_EQ(in.controls[2], 1.0);
  EXPECT_NEAR(in.controls[3], 0.1, 1e-12);
  EXPECT_TRUE(in.armed);

  const auto b32 = servo_packet(kArduPilotMagic32, 400, 1, {1200}, 32);
  ASSERT_TRUE(parse_servo_packet(b32.data(), b32.size()).has_value());
  EXPECT_EQ(parse_servo_packet(b32.data(), b32.size())->channels, 32);
}

TEST(ArduPilotJson, RejectsWrongMagicOrSize) {
  auto b = servo_packet(1234, 1200, 1, {});
  EXPECT_FALSE(parse_servo_packet(b.data(), b.size()).has_value());
  b = servo_packet(kArduPilotMagic16, 1200, 1, {});
  EXPECT_FALSE(parse_servo_packet(b.data(), b.size() - 1).has_value());
  EXPECT_FALSE(parse_servo_packet(b.data(), 3).has_value());
}

TEST(ArduPilotJson, FrameCountRepeatGapAndRestart) {
  ArduPilotJsonProtocol link;
  ServoPacket p;
  p.frame_rate_hz = 1200;
  p.frame_count = 10;
  EXPECT_EQ(link.on_packet(p).action, FrameAction::kStep);
  EXPECT_NEAR(link.on_packet(p).dt_s, 1.0 / 1200, 1e-15);  // same count again
  EXPECT_EQ(link.stats().repeats, 1u);
  p.frame_count = 11;
  EXPECT_EQ(link.on_packet(p).action, FrameAction::kStep);
  p.frame_count = 15;
  const FrameDecision gap = link.on_packet(p);
  EXPECT_EQ(gap.action, FrameAction::kStep);
  EXPECT_EQ(gap.missed_frames, 3u);
  p.frame_count = 2;
  EXPECT_EQ(link.on_packet(p).action, FrameAction::kRestart);
  EXPECT_EQ(link.stats().restarts, 1u);
  p.frame_rate_hz = 0;
  EXPECT_EQ(link.on_packet(p).action, FrameAction::kInvalid);
}

TEST(ArduPilotJson, ReplyIsCompactJsonWithTheDocumentedKeys) {
  JsonState s;
  s.timestamp_s = 1.5;
  s.accel_body_m_s2 = Vec3(0, 0, -9.80665);
  s.p_ned_m = Vec3(1, 2, -3);
  s.rangefinder_m = 3.0;
  char buf[512];
  const std::size_t n = ArduPilotJsonProtocol::format_state(s, buf, sizeof buf);
  ASSERT_GT(n, 0u);
  const std::string line(buf, n);
  EXPECT_EQ(line.back(), '\n');
  EXPECT_EQ(line.find(": "), std::string::npos);  // ArduPilot's key scan needs no space after ':'
  for (const char* key :
       {"\"timestamp\":1.5", "\"gyro\":[", "\"accel_body\":[0,0,-9.80665]",
        "\"position\":[1.000000,2.000000,-3.000000]", "\"quaternion\":[1,0,0,0]", "\"velocity\":[", "\"rng_1\":3.0000"})
    EXPECT_NE(line.find(key), std::string::npos) << key << " in " << line;
  EXPECT_EQ(ArduPilotJsonProtocol::format_state(s, buf, 20), 0u);  // too small: nothing half-written is sent
}

}  // namespace
}  // namespace hilsim::runtime
