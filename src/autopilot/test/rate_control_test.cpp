#include "autopilot/rate_control.h"

#include <gtest/gtest.h>

namespace hilsim::autopilot {
namespace {

TEST(RateControlTest, ProportionalOnErrorAndFeedForward) {
  RateControl rc;
  RateControlParams p;
  p.i.setZero();
  p.d.setZero();
  p.ff = Vec3(0.5, 0.0, 0.0);
  rc.set_params(p);
  const Vec3 out = rc.update(Vec3(1.0, 0.0, -0.5), Vec3(0.2, 0.0, 0.0), 0.004, true);
  EXPECT_NEAR(out.x(), p.p.x() * 0.8 + 0.5 * 1.0, 1e-12);
  EXPECT_NEAR(out.y(), 0.0, 1e-12);
  EXPECT_NEAR(out.z(), p.p.z() * -0.5, 1e-12);
}

TEST(RateControlTest, DerivativeActsOnTheMeasurementOnly) {
  RateControl rc;
  RateControlParams p;
  p.i.setZero();
  rc.set_params(p);
  rc.update(Vec3::Zero(), Vec3::Zero(), 0.004, true);
  // a setpoint step gives only the P term: no derivative kick
  const Vec3 step = rc.update(Vec3(1.0, 0, 0), Vec3::Zero(), 0.004, true);
  EXPECT_NEAR(step.x(), p.p.x(), 1e-12);
  // a measured rate increase is damped
  const Vec3 damped = rc.update(Vec3(1.0, 0, 0), Vec3(0.1, 0, 0), 0.004, true);
  EXPECT_LT(damped.x(), p.p.x() * 0.9);
}

TEST(RateControlTest, IntegratorClampsAndFreezesWhenSaturated) {
  RateControl rc;
  RateControlParams p;
  p.p.setZero();
  p.d.setZero();
  p.i = Vec3(10.0, 10.0, 10.0);
  p.integrator_limit = Vec3(1.0, 1.0, 1.0);
  rc.set_params(p);
  for (int i = 0; i < 1000; ++i) rc.update(Vec3(1.0, 0, 0), Vec3::Zero(), 0.004, true);
  EXPECT_NEAR(rc.integral().x(), 1.0, 1e-12);
  rc.reset_integral();
  rc.set_saturation(true, false);
  for (int i = 0; i < 10; ++i) rc.update(Vec3(1.0, 0, 1.0), Vec3::Zero(), 0.004, true);
  EXPECT_NEAR(rc.integral().x(), 0.04, 1e-12);  // the first step starts it; growth then stops
  EXPECT_NEAR(rc.integral().z(), 0.4, 1e-12);  // yaw not saturated
  // shrinking is still allowed
  rc.update(Vec3(-1.0, 0, 0), Vec3::Zero(), 0.004, true);
  EXPECT_NEAR(rc.integral().x(), 0.0, 1e-12);
  // on the ground the integrator holds
  rc.update(Vec3(5.0, 5.0, 5.0), Vec3::Zero(), 0.004, false);
  EXPECT_NEAR(rc.integral().z(), 0.4, 1e-12);
}

}  // namespace
}  // namespace hilsim::autopilot
