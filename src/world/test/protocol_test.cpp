#include "world/protocol.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>

#include "math/random.h"

namespace hilsim::world::proto {
namespace {

using Buf = std::array<std::uint8_t, kMaxDatagram>;

TEST(WorldProtocol, PoseAndReactionRoundTripBitForBit) {
  Buf b;
  Pose p;
  p.sim_time_ns = 123456789012;
  p.p_ned_m = Vec3(1.25, -2.5, -10.125);
  p.v_ned_m_s = Vec3(0.1, 0.2, 0.3);
  p.q_ned_body = Quat(0.9, 0.1, -0.3, 0.2).normalized();
  p.omega_body_rad_s = Vec3(-1e-3, 2e-3, 3e-3);
  const std::size_t n = encode(b.data(), 42, 7, p);
  ASSERT_EQ(n, kHeaderSize + 8 + 13 * 8);
  const auto h = decode_header(b.data(), n);
  ASSERT_TRUE(h);
  EXPECT_EQ(h->type, Type::kPose);
  EXPECT_EQ(h->vehicle, 7);
  EXPECT_EQ(h->seq, 42u);
  const auto q = decode_pose(b.data(), n);
  ASSERT_TRUE(q);
  EXPECT_EQ(q->sim_time_ns, p.sim_time_ns);
  EXPECT_EQ(q->p_ned_m, p.p_ned_m);
  EXPECT_EQ(q->q_ned_body.coeffs(), p.q_ned_body.coeffs());
  // the first bytes are the magic "HSWP" and version 1
  EXPECT_EQ(b[0], 'H');
  EXPECT_EQ(b[1], 'S');
  EXPECT_EQ(b[2], 'W');
  EXPECT_EQ(b[3], 'P');
  EXPECT_EQ(b[4], 1);

  Reaction r;
  r.sim_time_ns = p.sim_time_ns;
  r.force_ned_n = Vec3(-50, 0, 1);
  r.ground_z_below_ned_m = -1.5;
  r.contacts = 3;
  r.events = 1;
  const std::size_t m = encode(b.data(), 42, 7, r);
  const auto rr = decode_reaction(b.data(), m);
  ASSERT_TRUE(rr);
  EXPECT_EQ(rr->force_ned_n, r.force_ned_n);
  EXPECT_EQ(rr->ground_z_below_ned_m, -1.5);
  EXPECT_EQ(rr->contacts, 3);
}

TEST(WorldProtocol, ControlMessagesRoundTrip) {
  Buf b;
  CreateVehicle c;
  c.name = "uav1";
  c.model = "x500";
  c.p_ned_m = Vec3(1, 2, 0);
  c.world_sensors_yaml = "lidar: {beams: 36}\n";
  auto n = encode(b.data(), 1, c);
  auto cc = decode_create_vehicle(b.data(), n);
  ASSERT_TRUE(cc);
  EXPECT_EQ(cc->name, "uav1");
  EXPECT_EQ(cc->model, "x500");
  EXPECT_EQ(cc->world_sensors_yaml, c.world_sensors_yaml);
  Event e;
  e.obstacle = "wall_east";
  e.normal_ned = Vec3(0, 1, 0);
  e.approach_speed_m_s = 4.5;
  n = encode(b.data(), 2, 3, e);
  auto ee = decode_event(b.data(), n);
  ASSERT_TRUE(ee);
  EXPECT_EQ(ee->obstacle, "wall_east");
  EXPECT_TRUE(ee->begin);
  Error err{4, "no such preset 'x900'"};
  n = encode(b.data(), 3, err);
  auto er = decode_error(b.data(), n);
  ASSERT_TRUE(er);
  EXPECT_EQ(er->text, err.text);
}

TEST(WorldProtocol, SensorsCarryOnlyWhatFired) {
  Buf b;
  WorldSensorsConfig c;
  c.ranges.resize(2);
  c.lidar.enabled = true;
  c.lidar.beams = 8;
  WorldSensorOutputs o;
  o.t_ns = 5;
  o.ranges[1].updated = true;
  o.ranges[1].valid = true;
  o.ranges[1].distance_m = 3.25;
  o.lidar_updated = true;
  o.lidar_m[3] = 12.5;
  o.areas_updated = true;
  o.inside = o.entered = 2;
  const std::size_t n = encode_sensors(b.data(), 9, 1, c, 0, 2, o);
  WorldSensorOutputs d;
  std::size_t ranges = 0, beams = 0;
  ASSERT_TRUE(decode_sensors(b.data(), n, d, &ranges, &beams));
  EXPECT_EQ(ranges, 2u);
  EXPECT_EQ(beams, 8u);
  EXPECT_FALSE(d.ranges[0].updated);
  EXPECT_TRUE(d.ranges[1].valid);
  EXPECT_EQ(d.ranges[1].distance_m, 3.25);
  EXPECT_FLOAT_EQ(static_cast<float>(d.lidar_m[3]), 12.5f);
  EXPECT_EQ(d.entered, 2u);
  EXPECT_FALSE(d.microphone_updated);
}

TEST(WorldProtocol, MalformedDatagramsAreRejectedWithAReason) {
  Buf b;
  Pose p;
  const std::size_t n = encode(b.data(), 1, 0, p);
  Rejection why;
  EXPECT_FALSE(decode_header(b.data(), 10, &why));
  EXPECT_EQ(why, Rejection::kTooShort);
  EXPECT_FALSE(decode_header(b.data(), n - 1, &why));
  EXPECT_EQ(why, Rejection::kBadLength);
  Buf bad = b;
  bad[0] = 'X';
  EXPECT_FALSE(decode_header(bad.data(), n, &why));
  EXPECT_EQ(why, Rejection::kBadMagic);
  bad = b;
  bad[4] = 2;
  EXPECT_FALSE(decode_header(bad.data(), n, &why));
  EXPECT_EQ(why, Rejection::kBadVersion);
  bad = b;
  bad[5] = 99;
  EXPECT_FALSE(decode_header(bad.data(), n, &why));
  EXPECT_EQ(why, Rejection::kUnknownType);
  // a NaN position or a quaternion that is not a rotation
  Pose nan = p;
  nan.p_ned_m.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(decode_pose(b.data(), encode(b.data(), 1, 0, nan)));
  Pose skew = p;
  skew.q_ned_body = Quat(2, 0, 0, 0);
  EXPECT_FALSE(decode_pose(b.data(), encode(b.data(), 1, 0, skew)));
  // a pose payload read as a reaction: wrong length
  EXPECT_FALSE(decode_reaction(b.data(), n));
}

TEST(WorldProtocol, RandomBytesNeverCrashTheDecoders) {
  Rng rng(7);
  Buf b;
  int accepted = 0;
  for (int i = 0; i < 200000; ++i) {
    // half start from a valid header, so payload decoders are reached
    std::size_t n = static_cast<std::size_t>(rng.uniform(0, 300));
    for (std::size_t k = 0; k < n; ++k) b[k] = static_cast<std::uint8_t>(rng.next_u64());
    if (i % 2 == 0 && n >= kHeaderSize) {
      const Type types[] = {Type::kPose, Type::kReaction, Type::kEvent, Type::kSensors, Type::kCreateVehicle};
      encode_hello(b.data(), 0);
      b[5] = static_cast<std::uint8_t>(types[i / 2 % 5]);
      b[12] = static_cast<std::uint8_t>(n - kHeaderSize);
      b[13] = static_cast<std::uint8_t>((n - kHeaderSize) >> 8);
    }
    const auto h = decode_header(b.data(), n);
    if (!h) continue;
    WorldSensorOutputs o;
    const bool ok = decode_pose(b.data(), n).has_value() || decode_reaction(b.data(), n).has_value() ||
                    decode_event(b.data(), n).has_value() || decode_create_vehicle(b.data(), n).has_value() ||
                    decode_sensors(b.data(), n, o);
    accepted += ok ? 1 : 0;
  }
  EXPECT_GE(accepted, 0);
}

}  // namespace
}  // namespace hilsim::world::proto
