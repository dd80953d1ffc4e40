#include "autopilot/control_cascade.h"

#include <gtest/gtest.h>

#include "autopilot/estimator.h"

namespace hilsim::autopilot {
namespace {

struct Cascade {
  Airframe airframe = Airframe::quad_x();
  FlightSettings settings;
  ControlCascade cascade{airframe, settings};
  Estimator estimator;
};

double sum_motors(const ControlCascade& c) {
  double s = 0;
  for (int i = 0; i < c.motor_count(); ++i) s += c.outputs()[static_cast<std::size_t>(i)];
  return s;
}

TEST(ControlCascade, IdlesOnTheGroundUnlessTheDemandWantsAir) {
  Cascade t;
  FlightDemand hold;
  hold.kind = FlightDemand::Kind::kPosition;
  hold.wants_air = false;
  EXPECT_FALSE(t.cascade.update(hold, t.estimator, true, true, 0.004));
  EXPECT_EQ(sum_motors(t.cascade), 0.0);
  EXPECT_FALSE(t.cascade.takeoff_in_progress());
  EXPECT_EQ(t.cascade.setpoints().thrust, 0.0);
}

TEST(ControlCascade, TakeoffRampsTheThrustUp) {
  Cascade t;
  t.settings.takeoff_ramp_s = 1.0;
  FlightDemand climb;
  climb.kind = FlightDemand::Kind::kPosition;
  climb.wants_air = true;
  climb.sp.p_ned_m = Vec3(0, 0, -10);
  ASSERT_TRUE(t.cascade.update(climb, t.estimator, true, true, 0.004));
  EXPECT_TRUE(t.cascade.takeoff_in_progress());
  // 4 ms into a 1 s ramp: at most 0.4 % of full thrust, however far the target is
  EXPECT_LE(t.cascade.setpoints().thrust, 0.004 * 1.0 + 1e-9);
  for (int i = 0; i < 250; ++i) t.cascade.update(climb, t.estimator, true, true, 0.004);
  EXPECT_GT(t.cascade.setpoints().thrust, 0.5);  // the ramp is done: the position loop asks for a climb
  EXPECT_GT(sum_motors(t.cascade), 0.0);
  // in the air the ramp ends
  t.cascade.update(climb, t.estimator, false, false, 0.004);
  EXPECT_FALSE(t.cascade.takeoff_in_progress());
}

TEST(ControlCascade, DisarmedMeansMotorsOff) {
  Cascade t;
  FlightDemand climb;
  climb.kind = FlightDemand::Kind::kPosition;
  climb.wants_air = true;
  climb.sp.p_ned_m = Vec3(0, 0, -10);
  for (int i = 0; i < 300; ++i) t.cascade.update(climb, t.estimator, true, true, 0.004);
  ASSERT_GT(sum_motors(t.cascade), 0.0);
  t.cascade.disarmed(t.estimator);
  EXPECT_EQ(sum_motors(t.cascade), 0.0);
  EXPECT_EQ(t.cascade.setpoints().thrust, 0.0);
}

TEST(ControlCascade, HoverThrustFollowsTheParameterWithoutTheEstimator) {
  Cascade t;
  t.settings.use_hover_estimator = false;
  t.settings.hover_thrust = 0.37;
  t.cascade.set_hover_thrust(0.6);
  t.cascade.apply_settings();
  EXPECT_DOUBLE_EQ(t.cascade.hover_thrust(), 0.37);
}

}  // namespace
}  // namespace hilsim::autopilot
