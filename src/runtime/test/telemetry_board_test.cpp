#include "runtime/telemetry_board.h"

#include <gtest/gtest.h>

#include <cstring>

#include "mavlink/encoder.h"
#include "mavlink/enums.h"
#include "mavlink/messages.h"

namespace hilsim::runtime {
namespace {

mavlink::Frame heartbeat(std::uint8_t sysid, bool armed, std::uint32_t custom_mode, std::uint8_t compid = 1) {
  mavlink::Heartbeat m;
  m.type = 2;
  m.autopilot = mavlink::MAV_AUTOPILOT_PX4;
  m.base_mode = static_cast<std::uint8_t>(1 | (armed ? mavlink::MAV_MODE_FLAG_SAFETY_ARMED : 0));
  m.custom_mode = custom_mode;
  return mavlink::pack(m, sysid, compid, 0);
}

TEST(TelemetryBoard, NamesFlightModesAsAGroundStationDoes) {
  EXPECT_EQ(flight_mode_name(mavlink::MAV_AUTOPILOT_PX4, 1, 4u << 16 | 4u << 24), "MISSION");
  EXPECT_EQ(flight_mode_name(mavlink::MAV_AUTOPILOT_PX4, 1, 4u << 16 | 3u << 24), "HOLD");
  EXPECT_EQ(flight_mode_name(mavlink::MAV_AUTOPILOT_PX4, 1, 6u << 16), "OFFBOARD");
  EXPECT_EQ(flight_mode_name(mavlink::MAV_AUTOPILOT_ARDUPILOTMEGA, 1, 4), "GUIDED");
  EXPECT_EQ(flight_mode_name(0, 0, 77), "custom 77");
}

TEST(TelemetryBoard, KeepsEachVehiclesArmedStateModeAndTexts) {
  TelemetryBoard board({1, 2});
  board.observe(heartbeat(2, true, 4u << 16 | 2u << 24), 1000);
  board.observe(heartbeat(2, false, 0, 100), 1001);  // a camera component's heartbeat is not the vehicle's
  board.observe(heartbeat(9, true, 0), 1002);  // not in the scenario
  const VehicleTelemetry t = board.read(1);
  EXPECT_EQ(t.heartbeats, 1u);
  EXPECT_TRUE(t.armed);
  EXPECT_STREQ(t.mode.data(), "TAKEOFF");
  EXPECT_EQ(board.read(0).heartbeats, 0u);

  mavlink::GpsRawInt g;
  g.fix_type = 3;
  g.satellites_visible = 12;
  board.observe(mavlink::pack(g, 1, 1, 0), 2000);
  mavlink::SysStatus b;
  b.battery_remaining = 87;
  b.voltage_battery = 16200;
  board.observe(mavlink::pack(b, 1, 1, 0), 2001);
  mavlink::Statustext s;
  s.severity = 2;
  s.text.fill(0);
  std::memcpy(s.text.data(), "Failsafe: no position estimate", 30);
  board.observe(mavlink::pack(s, 1, 1, 0), 2002);
  const VehicleTelemetry a = board.read(0);
  EXPECT_EQ(a.gps_fix, 3);
  EXPECT_EQ(a.satellites, 12);
  EXPECT_EQ(a.battery_remaining_pct, 87);
  EXPECT_NEAR(a.battery_v, 16.2f, 1e-4f);
  EXPECT_STREQ(a.last_text.data(), "Failsafe: no position estimate");
  StatusTextEntry e;
  ASSERT_TRUE(board.pop_text(e));
  EXPECT_EQ(e.sysid, 1);
  EXPECT_EQ(e.severity, 2);
  EXPECT_STREQ(e.text.data(), "Failsafe: no position estimate");
  EXPECT_FALSE(board.pop_text(e));
}

}  // namespace
}  // namespace hilsim::runtime
