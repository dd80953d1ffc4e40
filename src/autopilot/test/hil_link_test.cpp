#include "autopilot/hil_link.h"

#include <gtest/gtest.h>

#include "mavlink/enums.h"
#include "services_test_util.h"

namespace hilsim::autopilot {
namespace {

using namespace hilsim::mavlink;

HilSensor sensor(std::uint64_t t_us, std::uint32_t fields = 0x1FFF) {
  HilSensor m;
  m.time_usec = t_us;
  m.xacc = 0.01f;
  m.yacc = -0.02f;
  m.zacc = -9.81f;
  m.xgyro = 0.001f;
  m.xmag = 0.215f;
  m.ymag = 0.01f;
  m.zmag = 0.43f;
  m.abs_pressure = 955.0f;
  m.pressure_alt = 488.0f;
  m.temperature = 15.0f;
  m.fields_updated = fields;
  return m;
}

class HilLinkTest : public ::testing::Test {
 protected:
  FlightController fc{FlightControllerConfig{}};
  testing::TestGcs sim{1, 200};  // the simulator's frames
  LinkOutbox out{1, 1};
};

TEST_F(HilLinkTest, AnswersEveryHilSensorWithOneActuatorMessageOfTheSameTime) {
  HilLink link(fc, HilLinkConfig{});
  std::vector<std::uint64_t> times;
  for (int k = 0; k < 50; ++k) {
    const std::uint64_t t = 1000000 + 4000 * static_cast<std::uint64_t>(k) + (k % 3);  // not a round grid
    times.push_back(t);
    const auto c = link.step(sim.frame(sensor(t)), 0, out);
    EXPECT_TRUE(c.hil);
    EXPECT_TRUE(c.imu);
    EXPECT_EQ(link.sim_time_us(), t);
  }
  const auto acts = testing::messages<HilActuatorControls>(out);
  ASSERT_EQ(acts.size(), times.size());
  ASSERT_EQ(out.size(), times.size());  // nothing else on the link
  for (std::size_t k = 0; k < acts.size(); ++k) {
    EXPECT_EQ(acts[k].time_usec, times[k]);
    EXPECT_EQ(acts[k].flags, HIL_ACTUATOR_CONTROLS_FLAGS_LOCKSTEP);
    EXPECT_EQ(acts[k].mode, MAV_MODE_FLAG_CUSTOM_MODE_ENABLED);  // disarmed
    for (float u : acts[k].controls) EXPECT_EQ(u, 0.0f);  // disarmed: all zero
  }
  EXPECT_EQ(link.counters().imu, 50u);
  EXPECT_EQ(link.counters().mag, 50u);
  EXPECT_EQ(link.counters().baro, 50u);
}

TEST_F(HilLinkTest, SensorGroupsCountOnlyWhenComplete) {
  HilLink link(fc, HilLinkConfig{});
  // accel + gyro, mag missing z, baro missing temperature
  auto c = link.step(sim.frame(sensor(4000, 0x007 | 0x038 | 0x0C0 | 0x0A00)), 0, out);
  EXPECT_TRUE(c.imu);
  EXPECT_EQ(link.counters().mag, 0u);
  EXPECT_EQ(link.counters().baro, 0u);
  // mag + baro only: no IMU, so no control cycle and no answer
  c = link.step(sim.frame(sensor(8000, 0x1C0 | 0x1A00)), 0, out);
  EXPECT_FALSE(c.imu);
  EXPECT_EQ(link.counters().mag, 1u);
  EXPECT_EQ(link.counters().baro, 1u);
  EXPECT_EQ(testing::count<HilActuatorControls>(out), 1u);
  // another instance is not used
  HilSensor other = sensor(12000);
  other.id = 1;
  c = link.step(sim.frame(other), 0, out);
  EXPECT_FALSE(c.imu);
  EXPECT_EQ(link.counters().other_instance, 1u);
}

TEST_F(HilLinkTest, ConnectSendsHeartbeatAndAsksForGroundTruth) {
  HilLinkConfig cfg;
  cfg.mav_type = MAV_TYPE_HEXAROTOR;
  HilLink link(fc, cfg);
  link.on_connect(out);
  const auto hb = testing::messages<Heartbeat>(out);
  ASSERT_EQ(hb.size(), 1u);
  EXPECT_EQ(hb[0].autopilot, MAV_AUTOPILOT_PX4);
  EXPECT_EQ(hb[0].type, MAV_TYPE_HEXAROTOR);
  const auto cmd = testing::messages<CommandLong>(out);
  ASSERT_EQ(cmd.size(), 1u);
  EXPECT_EQ(cmd[0].command, MAV_CMD_SET_MESSAGE_INTERVAL);
  EXPECT_EQ(cmd[0].param1, 115.0f);
  EXPECT_EQ(cmd[0].param2, 5000.0f);
}

TEST_F(HilLinkTest, HitlStampsOnReceiptAndNeverAsksForGroundTruth) {
  HilLinkConfig cfg;
  cfg.mode = HilMode::kHitl;
  HilLink link(fc, cfg);
  link.on_connect(out);
  EXPECT_EQ(testing::count<CommandLong>(out), 0u);
  EXPECT_TRUE(testing::messages<Heartbeat>(out).at(0).base_mode & MAV_MODE_FLAG_HIL_ENABLED);
  out.clear();
  const auto c = link.consume(sim.frame(sensor(999999999)), 777);
  EXPECT_TRUE(c.imu);
  EXPECT_EQ(c.sensor_time_us, 777u);  // the board's clock, not the simulator's
  EXPECT_EQ(link.sim_time_us(), 0u);  // not a lockstep clock
  EXPECT_TRUE(out.empty());  // consume() alone sends nothing
  link.send_actuators(800, fc.update(800), out);
  const auto acts = testing::messages<HilActuatorControls>(out);
  ASSERT_EQ(acts.size(), 1u);
  EXPECT_EQ(acts[0].time_usec, 800u);
  EXPECT_EQ(acts[0].flags, 0u);
}

TEST_F(HilLinkTest, GpsRangeAndGroundTruth) {
  HilLink link(fc, HilLinkConfig{});
  link.step(sim.frame(sensor(20000)), 0, out);
  HilGps g;
  g.time_usec = 19000;
  g.fix_type = 3;
  g.lat = 473977420;
  g.lon = 85455940;
  g.alt = 488000;
  g.eph = 30;
  g.epv = 40;
  g.vn = 150;
  g.ve = -50;
  g.vd = 10;
  g.satellites_visible = 10;
  auto c = link.consume(sim.frame(g), 0);
  EXPECT_TRUE(c.hil);
  ASSERT_NE(link.last_gps(), nullptr);
  const GpsInput& in = *link.last_gps();
  EXPECT_EQ(in.t_us, 20000u);  // arrival on the lockstep clock
  EXPECT_NEAR(in.lat_deg, 47.397742, 1e-9);
  EXPECT_NEAR(in.alt_msl_m, 488.0, 1e-9);
  EXPECT_NEAR(in.eph_m, 0.3, 1e-12);
  EXPECT_NEAR(in.v_ned_m_s.x(), 1.5, 1e-12);
  EXPECT_NEAR(in.v_ned_m_s.y(), -0.5, 1e-12);
  EXPECT_EQ(in.satellites, 10);
  DistanceSensor d;
  d.current_distance = 250;
  d.min_distance = 10;
  d.max_distance = 4000;
  d.orientation = 25;
  link.consume(sim.frame(d), 0);
  d.orientation = 0;  // forward-facing: not the downward range
  link.consume(sim.frame(d), 0);
  EXPECT_EQ(link.counters().range, 1u);
  c = link.consume(sim.frame(HilStateQuaternion{}), 0);
  EXPECT_TRUE(c.hil);
  EXPECT_EQ(link.counters().ground_truth, 1u);
  c = link.consume(sim.frame(CommandLong{}), 0);
  EXPECT_FALSE(c.hil);  // for the services
}

}  // namespace
}  // namespace hilsim::autopilot
