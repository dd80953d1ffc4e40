#include "autopilot/commander.h"

#include <gtest/gtest.h>

#include "autopilot/estimator.h"

namespace hilsim::autopilot {
namespace {

// the parts wired as FlightController wires them, with an estimator that has had no data
struct Parts {
  Airframe airframe = Airframe::quad_x();
  FlightSettings settings;
  FlightClock clock;
  Estimator estimator;
  EventQueue events{clock};
  Home home;
  ControlCascade cascade{airframe, settings};
  Navigator navigator{settings, clock, events, estimator, home};
  Commander commander{settings, clock, events, estimator, navigator, cascade, home};
};

TEST(Commander, PreArmChecksNameTheMissingSensor) {
  Parts p;
  p.clock.last_update_us = 1000000;
  const CommandOutcome r = p.commander.arm(false);
  EXPECT_EQ(r.result, CommandResult::kTemporarilyRejected);
  EXPECT_EQ(r.reason, "Arming denied: no accelerometer/gyro data");
  EXPECT_FALSE(p.commander.armed());
  // the IMU is there, the magnetometer is not
  p.clock.last_imu_us = 1000000;
  EXPECT_EQ(p.commander.arm(false).reason, "Arming denied: no magnetometer data");
  p.commander.on_mag(1000000);
  EXPECT_EQ(p.commander.arm(false).reason, "Arming denied: no barometer data");
}

TEST(Commander, ForcedArmAndDisarmQueueEvents) {
  Parts p;
  ASSERT_TRUE(p.commander.arm(true).accepted());
  EXPECT_TRUE(p.commander.armed());
  EXPECT_TRUE(p.commander.disarm(false).accepted());  // on the ground: allowed
  EXPECT_FALSE(p.commander.armed());
  const std::vector<Event> ev = p.events.take();
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[0].kind, Event::kArmed);
  EXPECT_EQ(ev[1].kind, Event::kDisarmed);
}

TEST(Commander, ModesThatNeedAPositionAreRefusedWithoutOne) {
  Parts p;
  EXPECT_EQ(p.commander.hold().reason, "Hold denied: no position estimate");
  EXPECT_EQ(p.commander.set_mode(FlightMode::kOffboard).reason, "Offboard denied: no setpoints");
  EXPECT_EQ(p.commander.takeoff(5.0).reason, "Takeoff denied: not armed");
  EXPECT_EQ(p.commander.return_to_launch().reason, "Return denied: no home position");
  // landing needs no position: always taken
  EXPECT_TRUE(p.commander.land().accepted());
  EXPECT_EQ(p.commander.mode(), FlightMode::kLand);
}

TEST(Commander, ManualControlLostWithoutAPositionLands) {
  Parts p;
  p.clock.last_update_us = p.clock.last_imu_us = 2000000;
  ManualInput m;
  p.navigator.on_manual(m);
  ASSERT_TRUE(p.commander.set_mode(FlightMode::kManual).accepted());  // stabilised: no position needed
  p.clock.last_update_us = 3000000;  // 1 s without MANUAL_CONTROL (COM_RC_LOSS_T 0.5 s)
  p.commander.failsafes();
  EXPECT_EQ(p.commander.mode(), FlightMode::kLand);
  const std::vector<Event> ev = p.events.take();
  ASSERT_FALSE(ev.empty());
  EXPECT_EQ(ev.back().text, "Manual control lost: landing");
  EXPECT_EQ(ev.back().severity, kSeverityCritical);
}

TEST(Commander, HealthBitsFollowTheSensors) {
  Parts p;
  std::uint32_t present = 0, health = 0;
  bool ok = true;
  p.commander.sensor_status(&present, &health, &ok);
  EXPECT_EQ(present & mavlink::MAV_SYS_STATUS_SENSOR_3D_MAG, 0u);
  EXPECT_FALSE(ok);
  p.clock.last_update_us = p.clock.last_imu_us = 1000000;
  p.commander.on_mag(1000000);
  p.commander.on_baro(1000000);
  p.commander.sensor_status(&present, &health, &ok);
  EXPECT_NE(present & mavlink::MAV_SYS_STATUS_SENSOR_3D_MAG, 0u);
  EXPECT_NE(health & mavlink::MAV_SYS_STATUS_SENSOR_3D_GYRO, 0u);
  EXPECT_NE(health & mavlink::MAV_SYS_STATUS_SENSOR_ABSOLUTE_PRESSURE, 0u);
  EXPECT_EQ(health & mavlink::MAV_SYS_STATUS_SENSOR_GPS, 0u);
}

}  // namespace
}  // namespace hilsim::autopilot
