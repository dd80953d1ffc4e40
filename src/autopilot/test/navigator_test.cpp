#include "autopilot/navigator.h"

#include <gtest/gtest.h>

#include "autopilot/estimator.h"

namespace hilsim::autopilot {
namespace {

struct Nav {
  FlightSettings settings;
  FlightClock clock;
  Estimator estimator;  // no data: at the origin
  EventQueue events{clock};
  Home home;
  Navigator navigator{settings, clock, events, estimator, home};
};

TEST(Navigator, TakeoffClimbsToItsHeightThenAsksForHold) {
  Nav n;
  n.navigator.begin_takeoff(-0.1);  // 10 cm above the origin: within reach at once
  std::optional<FlightMode> next;
  FlightDemand d = n.navigator.navigate(FlightMode::kTakeoff, true, 0.004, &next);
  EXPECT_EQ(d.kind, FlightDemand::Kind::kPosition);
  EXPECT_TRUE(d.wants_air);
  EXPECT_DOUBLE_EQ(d.sp.p_ned_m.z(), -0.1);
  EXPECT_DOUBLE_EQ(d.sp.speed_up_max_m_s, n.settings.takeoff_speed);
  EXPECT_FALSE(next);  // still on the ground
  d = n.navigator.navigate(FlightMode::kTakeoff, false, 0.004, &next);
  ASSERT_TRUE(next);
  EXPECT_EQ(*next, FlightMode::kHold);
  EXPECT_EQ(n.events.take().back().text, "Takeoff complete");
}

TEST(Navigator, HoldBrakesThenHoldsWhereItStopped) {
  Nav n;
  n.navigator.begin_hold(false);
  std::optional<FlightMode> next;
  const FlightDemand d = n.navigator.navigate(FlightMode::kHold, false, 0.004, &next);
  EXPECT_EQ(d.kind, FlightDemand::Kind::kPosition);
  // at rest: latched at once, a position setpoint where the vehicle is
  EXPECT_TRUE(d.sp.p_ned_m.allFinite());
  EXPECT_NEAR(d.sp.p_ned_m.norm(), 0.0, 1e-9);
  // landed: nothing asked
  const FlightDemand idle = n.navigator.navigate(FlightMode::kHold, true, 0.004, &next);
  EXPECT_EQ(idle.kind, FlightDemand::Kind::kIdle);
}

TEST(Navigator, OffboardSetpointsGoStaleAfterTheTimeout) {
  Nav n;
  n.clock.last_update_us = 1000000;
  EXPECT_FALSE(n.navigator.offboard_fresh());
  PositionTarget t;
  t.frame = 1;  // MAV_FRAME_LOCAL_NED
  t.type_mask = 0b0000'1111'1111'1000;  // position only (velocity, acceleration, yaw, yaw rate ignored)
  t.p_ned_m = Vec3(3, 4, -5);
  n.navigator.on_position_target(t);
  EXPECT_TRUE(n.navigator.offboard_fresh());
  n.navigator.begin_offboard();
  std::optional<FlightMode> next;
  const FlightDemand d = n.navigator.navigate(FlightMode::kOffboard, false, 0.004, &next);
  EXPECT_EQ(d.sp.p_ned_m, Vec3(3, 4, -5));
  EXPECT_TRUE(d.wants_air);  // the target is above
  n.clock.last_update_us = 1000000 + 600000;  // COM_OF_LOSS_T 0.5 s
  EXPECT_FALSE(n.navigator.offboard_fresh());
}

TEST(Navigator, ManualStabilisedScalesTheThrottleAroundHover) {
  Nav n;
  n.navigator.set_thrust_range(0.1, 0.5, 0.9);
  ManualInput m;
  m.z = 0.75;  // three quarters: half way from hover to max
  n.navigator.on_manual(m);
  std::optional<FlightMode> next;
  const FlightDemand d = n.navigator.navigate(FlightMode::kManual, false, 0.004, &next);
  EXPECT_EQ(d.kind, FlightDemand::Kind::kAttitude);
  EXPECT_NEAR(d.thrust, 0.7, 1e-12);
}

}  // namespace
}  // namespace hilsim::autopilot
