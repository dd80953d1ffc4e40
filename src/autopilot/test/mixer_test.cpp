#include "autopilot/mixer.h"

#include <gtest/gtest.h>

#include <numeric>

namespace hilsim::autopilot {
namespace {

constexpr double kHoverThrustN = 2.064 * kStandardGravity;

TEST(MixerTest, HoverGivesEqualCommands) {
  const Mixer mixer(Airframe::quad_x());
  std::array<double, 16> u{};
  const MixerResult r = mixer.mix(Vec3::Zero(), kHoverThrustN, u);
  for (int i = 1; i < 4; ++i) EXPECT_NEAR(u[i], u[0], 1e-12);
  const Airframe a = Airframe::quad_x();
  EXPECT_NEAR(u[0], a.command_from_thrust(kHoverThrustN / 4.0), 1e-9);
  EXPECT_FALSE(r.saturated());
  for (int i = 4; i < 16; ++i) EXPECT_EQ(u[i], 0.0);
}

// PX4 quad-X: M1 front-right CCW, M2 rear-left CCW, M3 front-left CW, M4 rear-right CW
TEST(MixerTest, RollRightRaisesTheLeftMotors) {
  const Mixer mixer(Airframe::quad_x());
  std::array<double, 16> u0{}, u{};
  mixer.mix(Vec3::Zero(), kHoverThrustN, u0);
  mixer.mix(Vec3(0.5, 0, 0), kHoverThrustN, u);  // +x torque: roll right, left side up
  EXPECT_GT(u[1], u0[1]);  // rear-left
  EXPECT_GT(u[2], u0[2]);  // front-left
  EXPECT_LT(u[0], u0[0]);  // front-right
  EXPECT_LT(u[3], u0[3]);  // rear-right
}

TEST(MixerTest, PitchUpRaisesTheFrontMotors) {
  const Mixer mixer(Airframe::quad_x());
  std::array<double, 16> u0{}, u{};
  mixer.mix(Vec3::Zero(), kHoverThrustN, u0);
  mixer.mix(Vec3(0, 0.5, 0), kHoverThrustN, u);  // +y torque: nose up
  EXPECT_GT(u[0], u0[0]);
  EXPECT_GT(u[2], u0[2]);
  EXPECT_LT(u[1], u0[1]);
  EXPECT_LT(u[3], u0[3]);
}

TEST(MixerTest, YawRightSpeedsUpTheCcwMotors) {
  const Mixer mixer(Airframe::quad_x());
  std::array<double, 16> u0{}, u{};
  mixer.mix(Vec3::Zero(), kHoverThrustN, u0);
  mixer.mix(Vec3(0, 0, 0.1), kHoverThrustN, u);
  EXPECT_GT(u[0], u0[0]);
  EXPECT_GT(u[1], u0[1]);
  EXPECT_LT(u[2], u0[2]);
  EXPECT_LT(u[3], u0[3]);
}

TEST(MixerTest, DeliversTheAskedWrenchWhenUnsaturated) {
  const Airframe airframe = Airframe::quad_x();
  const Mixer mixer(airframe);
  const Vec3 torque(0.3, -0.2, 0.05);
  std::array<double, Mixer::kMaxRotors> f{};
  const MixerResult r = mixer.mix_thrusts(torque, kHoverThrustN, f);
  EXPECT_FALSE(r.saturated());
  Vec4 wrench = Vec4::Zero();
  for (int i = 0; i < 4; ++i) wrench += mixer.effectiveness(i) * f[i];
  EXPECT_NEAR(wrench(0), torque.x(), 1e-9);
  EXPECT_NEAR(wrench(1), torque.y(), 1e-9);
  EXPECT_NEAR(wrench(2), torque.z(), 1e-9);
  EXPECT_NEAR(wrench(3), kHoverThrustN, 1e-9);
}

TEST(MixerTest, SaturationKeepsRollOverYaw) {
  const Mixer mixer(Airframe::quad_x());
  std::array<double, Mixer::kMaxRotors> f{};
  // a large roll and yaw at hover: roll/pitch is delivered in full, yaw is cut
  const Vec3 torque(1.2, 0.0, 0.4);
  const MixerResult r = mixer.mix_thrusts(torque, kHoverThrustN, f);
  EXPECT_DOUBLE_EQ(r.roll_pitch_scale, 1.0);
  EXPECT_LT(r.yaw_scale, 1.0);
  for (int i = 0; i < 4; ++i) {
    EXPECT_GE(f[i], mixer.rotor_thrust_min_n() - 1e-12);
    EXPECT_LE(f[i], mixer.rotor_thrust_max_n() + 1e-12);
  }
  Vec4 wrench = Vec4::Zero();
  for (int i = 0; i < 4; ++i) wrench += mixer.effectiveness(i) * f[i];
  EXPECT_NEAR(wrench(0), 1.2, 1e-9);
  EXPECT_LT(wrench(2), 0.4);
}

TEST(MixerTest, FullThrustLowersCollectiveToKeepAttitudeAuthority) {
  const Mixer mixer(Airframe::quad_x());
  std::array<double, Mixer::kMaxRotors> f{};
  const double full = 4.0 * mixer.rotor_thrust_max_n();
  const MixerResult r = mixer.mix_thrusts(Vec3(0.5, 0, 0), full, f);
  EXPECT_DOUBLE_EQ(r.roll_pitch_scale, 1.0);
  EXPECT_LT(r.thrust_n, full);
  Vec4 wrench = Vec4::Zero();
  for (int i = 0; i < 4; ++i) wrench += mixer.effectiveness(i) * f[i];
  EXPECT_NEAR(wrench(0), 0.5, 1e-9);
}

TEST(MixerTest, NoAirmodeAtZeroThrust) {
  const Mixer mixer(Airframe::quad_x());
  std::array<double, 16> u{};
  const MixerResult r = mixer.mix(Vec3(0.5, 0.5, 0.1), 0.0, u);
  EXPECT_DOUBLE_EQ(r.roll_pitch_scale, 0.0);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(u[i], 0.0, 1e-12);
}

TEST(MixerTest, HexaOrderAndRoll) {
  const Mixer mixer(Airframe::hexa_x());
  ASSERT_EQ(mixer.rotor_count(), 6);
  std::array<double, 16> u0{}, u{};
  const double hover = 2.5 * kStandardGravity;
  mixer.mix(Vec3::Zero(), hover, u0);
  mixer.mix(Vec3(0.5, 0, 0), hover, u);
  // hex-X: 1 right, 2 left, 3 front-left, 4 rear-right, 5 front-right, 6 rear-left
  EXPECT_LT(u[0], u0[0]);
  EXPECT_GT(u[1], u0[1]);
  EXPECT_GT(u[2], u0[2]);
  EXPECT_LT(u[3], u0[3]);
  EXPECT_LT(u[4], u0[4]);
  EXPECT_GT(u[5], u0[5]);
}

TEST(MixerTest, RejectsDegenerateGeometry) {
  Airframe a = Airframe::quad_x();
  for (RotorGeometry& r : a.rotors) r.spin = 1;  // no yaw authority
  EXPECT_THROW(Mixer{a}, std::invalid_argument);
}

}  // namespace
}  // namespace hilsim::autopilot
