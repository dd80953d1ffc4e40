#include "autopilot/telemetry.h"

#include <gtest/gtest.h>

#include "math/rotation.h"
#include "mavlink/enums.h"
#include "services_test_util.h"

namespace hilsim::autopilot {
namespace {

using namespace hilsim::mavlink;

TEST(Px4Modes, CustomModeEncodingMatchesPx4) {
  // main << 16 | sub << 24, values from PX4's px4_custom_mode.h
  EXPECT_EQ(px4_custom_mode(FlightMode::kManual), 0x00010000u);
  EXPECT_EQ(px4_custom_mode(FlightMode::kAltitude), 0x00020000u);
  EXPECT_EQ(px4_custom_mode(FlightMode::kPosition), 0x00030000u);
  EXPECT_EQ(px4_custom_mode(FlightMode::kTakeoff), 0x02040000u);
  EXPECT_EQ(px4_custom_mode(FlightMode::kHold), 0x03040000u);
  EXPECT_EQ(px4_custom_mode(FlightMode::kMission), 0x04040000u);
  EXPECT_EQ(px4_custom_mode(FlightMode::kReturn), 0x05040000u);
  EXPECT_EQ(px4_custom_mode(FlightMode::kLand), 0x06040000u);
  EXPECT_EQ(px4_custom_mode(FlightMode::kPrecisionLand), 0x09040000u);
  EXPECT_EQ(px4_custom_mode(FlightMode::kOffboard), 0x00060000u);
}

TEST(Px4Modes, EveryModeDecodesBackToItself) {
  for (FlightMode m : {FlightMode::kManual, FlightMode::kAltitude, FlightMode::kPosition, FlightMode::kHold,
                       FlightMode::kTakeoff, FlightMode::kMission, FlightMode::kReturn, FlightMode::kLand,
                       FlightMode::kOffboard, FlightMode::kPrecisionLand}) {
    const std::uint32_t c = px4_custom_mode(m);
    FlightMode back{};
    ASSERT_TRUE(flight_mode_from_px4(static_cast<std::uint8_t>(c >> 16), static_cast<std::uint8_t>(c >> 24), &back))
        << to_string(m);
    EXPECT_EQ(back, m) << to_string(m);
  }
  FlightMode out{};
  EXPECT_FALSE(flight_mode_from_px4(kPx4MainAcro, 0, &out));
  EXPECT_FALSE(flight_mode_from_px4(kPx4MainAuto, 7, &out));  // AUTO.RTGS: none here
  EXPECT_FALSE(flight_mode_from_px4(0, 0, &out));
}

TEST(Px4Modes, BaseModeFlagsAsPx4SetsThem) {
  Status s;
  s.mode = FlightMode::kMission;
  s.armed = false;
  EXPECT_EQ(px4_base_mode(s, false), MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | MAV_MODE_FLAG_AUTO_ENABLED |
                                         MAV_MODE_FLAG_STABILIZE_ENABLED | MAV_MODE_FLAG_GUIDED_ENABLED);
  s.armed = true;
  EXPECT_TRUE(px4_base_mode(s, false) & MAV_MODE_FLAG_SAFETY_ARMED);
  s.mode = FlightMode::kManual;
  EXPECT_EQ(px4_base_mode(s, false), MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | MAV_MODE_FLAG_SAFETY_ARMED |
                                         MAV_MODE_FLAG_MANUAL_INPUT_ENABLED | MAV_MODE_FLAG_STABILIZE_ENABLED);
  EXPECT_TRUE(px4_base_mode(s, true) & MAV_MODE_FLAG_HIL_ENABLED);
}

TEST(Px4Modes, HeartbeatIsHonest) {
  Status s;
  s.mode = FlightMode::kLand;
  VehicleIdentity id;
  id.mav_type = mav_type_for_motors(6);
  const Heartbeat hb = make_heartbeat(s, id);
  EXPECT_EQ(hb.type, MAV_TYPE_HEXAROTOR);
  EXPECT_EQ(hb.autopilot, MAV_AUTOPILOT_PX4);
  EXPECT_EQ(hb.custom_mode, 0x06040000u);
  EXPECT_EQ(hb.system_status, MAV_STATE_STANDBY);
  s.armed = true;
  EXPECT_EQ(make_heartbeat(s, id).system_status, MAV_STATE_ACTIVE);
  EXPECT_EQ(mav_type_for_motors(4), MAV_TYPE_QUADROTOR);
  EXPECT_EQ(mav_type_for_motors(8), MAV_TYPE_OCTOROTOR);
}

TEST(TelemetryBuilders, AttitudeAndPositionFromTheEstimate) {
  Status s;
  s.estimate.attitude_valid = true;
  s.estimate.position_valid = true;
  s.estimate.origin_valid = true;
  s.estimate.q_ned_body = quat_from_euler({0.1, -0.2, 1.5});
  s.estimate.p_ned_m = Vec3(1, 2, -10);
  s.estimate.v_ned_m_s = Vec3(0.5, -0.25, 1.0);
  s.estimate.lat_deg = 47.3977420;
  s.estimate.lon_deg = 8.5455940;
  s.estimate.alt_msl_m = 498.0;
  s.home_set = true;
  s.home_alt_msl_m = 488.0;
  const Attitude a = make_attitude(s, 12345678);
  EXPECT_EQ(a.time_boot_ms, 12345u);
  EXPECT_NEAR(a.roll, 0.1, 1e-6);
  EXPECT_NEAR(a.pitch, -0.2, 1e-6);
  EXPECT_NEAR(a.yaw, 1.5, 1e-6);
  const GlobalPositionInt g = make_global_position(s, 0);
  EXPECT_EQ(g.lat, 473977420);
  EXPECT_EQ(g.lon, 85455940);
  EXPECT_EQ(g.alt, 498000);
  EXPECT_EQ(g.relative_alt, 10000);
  EXPECT_EQ(g.vx, 50);
  EXPECT_EQ(g.vy, -25);
  EXPECT_EQ(g.vz, 100);
  EXPECT_NEAR(g.hdg, 1.5 * kRadToDeg * 100, 1.0);
  const LocalPositionNed l = make_local_position(s, 0);
  EXPECT_FLOAT_EQ(l.z, -10.0f);
}

TEST(TelemetryBuilders, NothingToSayYetIsNotSent) {
  Status s;  // no estimate, no home
  VehicleIdentity id;
  LinkOutbox out(1, 1);
  const TelemetryInput in{&s, nullptr, 0};
  EXPECT_FALSE(write_telemetry(Attitude::kId, in, id, out));
  EXPECT_FALSE(write_telemetry(HomePosition::kId, in, id, out));
  EXPECT_FALSE(write_telemetry(GlobalPositionInt::kId, in, id, out));
  EXPECT_FALSE(write_telemetry(HilStateQuaternion::kId, in, id, out));  // not ours to send
  EXPECT_TRUE(out.empty());
  EXPECT_TRUE(write_telemetry(GpsRawInt::kId, in, id, out));
  const auto gps = testing::messages<GpsRawInt>(out);
  ASSERT_EQ(gps.size(), 1u);
  EXPECT_EQ(gps[0].fix_type, GPS_FIX_TYPE_NO_GPS);
}

TEST(TelemetryBuilders, AutopilotVersionAnnouncesTheProtocols) {
  VehicleIdentity id;
  id.sysid = 3;
  const AutopilotVersion v = make_autopilot_version(id);
  for (std::uint64_t cap :
       {MAV_PROTOCOL_CAPABILITY_MISSION_INT, MAV_PROTOCOL_CAPABILITY_COMMAND_INT, MAV_PROTOCOL_CAPABILITY_MAVLINK2,
        MAV_PROTOCOL_CAPABILITY_SET_POSITION_TARGET_LOCAL_NED, MAV_PROTOCOL_CAPABILITY_PARAM_FLOAT}) {
    EXPECT_TRUE(v.capabilities & cap) << cap;
  }
  EXPECT_FALSE(v.capabilities & MAV_PROTOCOL_CAPABILITY_MISSION_FENCE);
  EXPECT_NE(v.uid, make_autopilot_version(VehicleIdentity{}).uid);  // per instance
}

TEST(TelemetryBuilders, MissionCurrentState) {
  Status s;
  EXPECT_EQ(make_mission_current(s).mission_state, 1);  // NO_MISSION
  s.mission_count = 4;
  s.mission_current = 2;
  s.mode = FlightMode::kMission;
  MissionCurrent m = make_mission_current(s);
  EXPECT_EQ(m.seq, 2);
  EXPECT_EQ(m.total, 4);
  EXPECT_EQ(m.mission_state, 3);  // ACTIVE
  EXPECT_EQ(m.mission_mode, 1);
  s.mission_finished = true;
  EXPECT_EQ(make_mission_current(s).mission_state, 5);  // COMPLETE
}

// count the stream's emissions over [0, duration) stepped every step_us
int count_emits(TelemetryStreams& st, std::uint32_t msgid, std::uint64_t from_us, std::uint64_t to_us,
                std::uint64_t step_us = 4000) {
  int n = 0;
  for (std::uint64_t t = from_us; t < to_us; t += step_us) {
    st.poll(t, [&](std::uint32_t id) { n += id == msgid ? 1 : 0; });
  }
  return n;
}

TEST(TelemetryStreams, DefaultRatesPerProfile) {
  TelemetryStreams gcs(LinkProfile::kGcs);
  EXPECT_EQ(gcs.interval_us(Heartbeat::kId), 1000000);
  EXPECT_EQ(gcs.interval_us(Attitude::kId), 50000);
  EXPECT_EQ(gcs.interval_us(AutopilotVersion::kId), -1);
  TelemetryStreams sim(LinkProfile::kSimulator);
  EXPECT_EQ(sim.interval_us(Heartbeat::kId), 1000000);
  EXPECT_EQ(sim.interval_us(Attitude::kId), 100000);
  EXPECT_EQ(sim.interval_us(AttitudeQuaternion::kId), -1);
  // 10 s at 250 Hz: ATTITUDE 20 Hz -> 200, HEARTBEAT -> 10
  EXPECT_EQ(count_emits(gcs, Attitude::kId, 0, 10000000), 200);
  TelemetryStreams gcs2(LinkProfile::kGcs);
  EXPECT_EQ(count_emits(gcs2, Heartbeat::kId, 0, 10000000), 10);
}

TEST(TelemetryStreams, SetMessageIntervalSemantics) {
  TelemetryStreams st(LinkProfile::kGcs);
  EXPECT_EQ(count_emits(st, SysStatus::kId, 0, 5000000), 5);
  ASSERT_TRUE(st.set_interval(SysStatus::kId, 100000, 5000000));  // 10 Hz
  EXPECT_EQ(count_emits(st, SysStatus::kId, 5000000, 10000000), 50);
  ASSERT_TRUE(st.set_interval(SysStatus::kId, -1, 10000000));  // off
  EXPECT_EQ(count_emits(st, SysStatus::kId, 10000000, 15000000), 0);
  ASSERT_TRUE(st.set_interval(SysStatus::kId, 0, 15000000));  // default again: 1 Hz
  EXPECT_EQ(st.interval_us(SysStatus::kId), 1000000);
  EXPECT_EQ(count_emits(st, SysStatus::kId, 15000000, 20000000), 5);
  // an off-by-default stream can be turned on
  ASSERT_TRUE(st.set_interval(AutopilotVersion::kId, 500000, 20000000));
  EXPECT_EQ(count_emits(st, AutopilotVersion::kId, 20000000, 22000000), 4);
  EXPECT_FALSE(st.set_interval(HilStateQuaternion::kId, 5000, 0));
  EXPECT_FALSE(st.set_interval(SysStatus::kId, -2, 0));
}

}  // namespace
}  // namespace hilsim::autopilot
