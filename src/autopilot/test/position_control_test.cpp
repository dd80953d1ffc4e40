#include "autopilot/position_control.h"

#include <gtest/gtest.h>

#include "math/rotation.h"

namespace hilsim::autopilot {
namespace {

PositionSetpoint at(const Vec3& p, double yaw = 0.0) {
  PositionSetpoint sp;
  sp.p_ned_m = p;
  sp.yaw_rad = yaw;
  return sp;
}

TEST(PositionControlTest, HoverAtTheSetpointIsLevelAtHoverThrust) {
  PositionControl pc;
  pc.set_hover_thrust(0.6);
  const PositionControlOutput out =
      pc.update(at(Vec3(1, 2, -10), 0.7), Vec3(1, 2, -10), Vec3::Zero(), Vec3::Zero(), 0.004, true);
  EXPECT_NEAR(out.thrust, 0.6, 1e-9);
  const EulerAngles e = euler_from_quat(out.q_sp);
  EXPECT_NEAR(e.roll_rad, 0.0, 1e-9);
  EXPECT_NEAR(e.pitch_rad, 0.0, 1e-9);
  EXPECT_NEAR(e.yaw_rad, 0.7, 1e-9);
}

TEST(PositionControlTest, PositionErrorTiltsTowardsTheTarget) {
  PositionControl pc;
  pc.set_hover_thrust(0.5);
  PositionControlOutput out;
  for (int i = 0; i < 100; ++i)
    out = pc.update(at(Vec3(10, 0, 0)), Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 0.004, true);
  // north is ahead: nose down (negative pitch), thrust up to keep the height
  EXPECT_LT(euler_from_quat(out.q_sp).pitch_rad, -0.05);
  EXPECT_GT(out.thrust, 0.5);
  EXPECT_GT(out.v_sp_ned_m_s.x(), 0.0);
}

TEST(PositionControlTest, VelocitySetpointIsLimitedAndSlewed) {
  PositionControl pc;
  PositionSetpoint sp = at(Vec3(1000, 0, -1000));
  sp.speed_xy_max_m_s = 4.0;
  sp.speed_up_max_m_s = 2.0;
  PositionControlOutput out = pc.update(sp, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 0.004, true);
  // one step: MPC_ACC_HOR * dt
  EXPECT_NEAR(out.v_sp_ned_m_s.x(), pc.params().acc_hor_m_s2 * 0.004, 1e-9);
  for (int i = 0; i < 2000; ++i) out = pc.update(sp, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 0.004, true);
  EXPECT_NEAR(out.v_sp_ned_m_s.x(), 4.0, 1e-9);
  EXPECT_NEAR(out.v_sp_ned_m_s.z(), -2.0, 1e-9);
}

TEST(PositionControlTest, BrakingBoundAvoidsOvershoot) {
  PositionControl pc;
  PositionSetpoint sp = at(Vec3(0.5, 0, 0));
  sp.speed_xy_max_m_s = 10.0;
  pc.reset(Vec3::Zero());
  PositionControlOutput out;
  for (int i = 0; i < 1000; ++i) out = pc.update(sp, Vec3(0.5 - 0.02, 0, 0), Vec3::Zero(), Vec3::Zero(), 0.004, true);
  // 2 cm away: sqrt(a d) is below the P term's limit only far away; here P rules
  EXPECT_NEAR(out.v_sp_ned_m_s.x(), std::min(pc.params().xy_p * 0.02, std::sqrt(pc.params().acc_hor_m_s2 * 0.02)),
              1e-9);
}

TEST(PositionControlTest, TiltAndThrustLimits) {
  PositionControl pc;
  PositionSetpoint sp;
  sp.v_ned_m_s = Vec3(50, 0, -50);  // far beyond what the loop can deliver
  sp.speed_xy_max_m_s = 50;
  sp.speed_up_max_m_s = 50;
  sp.tilt_max_rad = 0.3;
  PositionControlOutput out;
  for (int i = 0; i < 5000; ++i) out = pc.update(sp, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 0.004, true);
  const Vec3 z = out.q_sp * Vec3::UnitZ();
  EXPECT_NEAR(std::acos(z.z()), 0.3, 1e-6);
  EXPECT_DOUBLE_EQ(out.thrust, pc.params().thrust_max);
  EXPECT_TRUE(out.thrust_saturated);
  // the vertical integrator stopped growing at the limit
  EXPECT_GT(pc.integral().z(), -0.6 * kStandardGravity);
  const double iz = pc.integral().z();
  out = pc.update(sp, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 0.004, true);
  EXPECT_DOUBLE_EQ(pc.integral().z(), iz);
  // a lower thrust ceiling (takeoff / touchdown ramps)
  sp.thrust_max = 0.3;
  out = pc.update(sp, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 0.004, true);
  EXPECT_DOUBLE_EQ(out.thrust, 0.3);
}

TEST(PositionControlTest, IntegratorRemovesAConstantDisturbance) {
  // a point mass with a steady 1 m/s^2 push to the east, flown by the loop
  PositionControl pc;
  pc.set_hover_thrust(0.5);
  Vec3 p = Vec3::Zero(), v = Vec3::Zero();
  const double dt = 0.004;
  for (int i = 0; i < 10000; ++i) {
    const PositionControlOutput out = pc.update(at(Vec3::Zero()), p, v, Vec3::Zero(), dt, true);
    const Vec3 thrust_dir = -(out.q_sp * Vec3::UnitZ());
    const Vec3 a = thrust_dir * out.thrust / 0.5 * kStandardGravity + Vec3(0, 1.0, kStandardGravity);
    v += a * dt;
    p += v * dt;
  }
  EXPECT_LT(p.norm(), 0.01);
  EXPECT_LT(v.norm(), 0.01);
}

}  // namespace
}  // namespace hilsim::autopilot
