#include "companion/vehicle_link.h"

#include <gtest/gtest.h>

#include "mavlink/encoder.h"
#include "mavlink/enums.h"
#include "mavlink/messages.h"

namespace hilsim::companion {
namespace {

mavlink::Frame heartbeat(std::uint8_t sysid, std::uint8_t autopilot, bool armed, std::uint32_t mode) {
  mavlink::Heartbeat m;
  m.type = 2;
  m.autopilot = autopilot;
  m.base_mode = armed ? 0x80 | 1 : 1;
  m.custom_mode = mode;
  return mavlink::pack(m, sysid, 1, 0);
}
mavlink::Frame position(std::uint8_t sysid, std::uint32_t ms, const Vec3& p, const Vec3& v) {
  mavlink::LocalPositionNed m;
  m.time_boot_ms = ms;
  m.x = static_cast<float>(p.x());
  m.y = static_cast<float>(p.y());
  m.z = static_cast<float>(p.z());
  m.vx = static_cast<float>(v.x());
  m.vy = static_cast<float>(v.y());
  m.vz = static_cast<float>(v.z());
  return mavlink::pack(m, sysid, 1, 0);
}
mavlink::Frame attitude(std::uint8_t sysid, std::uint32_t ms, const Quat& q) {
  mavlink::AttitudeQuaternion m;
  m.time_boot_ms = ms;
  m.q1 = static_cast<float>(q.w());
  m.q2 = static_cast<float>(q.x());
  m.q3 = static_cast<float>(q.y());
  m.q4 = static_cast<float>(q.z());
  return mavlink::pack(m, sysid, 1, 0);
}

TEST(VehicleLink, FollowsItsAutopilotAndIgnoresOthers) {
  VehicleLink link;
  mavlink::Heartbeat gcs;
  gcs.type = mavlink::MAV_TYPE_GCS;
  gcs.autopilot = mavlink::MAV_AUTOPILOT_INVALID;
  link.handle(mavlink::pack(gcs, 255, 190, 0));
  EXPECT_FALSE(link.telemetry().heard);
  link.handle(heartbeat(7, mavlink::MAV_AUTOPILOT_PX4, true, kPx4ModeMission));
  link.handle(heartbeat(9, mavlink::MAV_AUTOPILOT_PX4, false, kPx4ModeLand));
  EXPECT_TRUE(link.telemetry().heard);
  EXPECT_EQ(link.telemetry().sysid, 7);
  EXPECT_TRUE(link.telemetry().armed);
  EXPECT_EQ(link.telemetry().custom_mode, kPx4ModeMission);
  mavlink::MissionCurrent mc;
  mc.seq = 3;
  mc.total = 4;
  link.handle(mavlink::pack(mc, 7, 1, 0));
  EXPECT_EQ(link.telemetry().mission_seq, 3);
  EXPECT_EQ(link.telemetry().mission_total, 4);
  mavlink::Statustext st;
  std::snprintf(st.text.data(), st.text.size(), "Landing at current position");
  link.handle(mavlink::pack(st, 7, 1, 0));
  const std::vector<std::string> texts = link.take_status_texts();
  ASSERT_EQ(texts.size(), 1u);
  EXPECT_EQ(texts[0], "Landing at current position");
}

TEST(VehicleLink, EstimateAtAFramesTimeInterpolatesThePosition) {
  VehicleLink link;
  EXPECT_FALSE(link.latest());
  link.handle(heartbeat(1, mavlink::MAV_AUTOPILOT_PX4, true, 0));
  const Quat q1(Eigen::AngleAxisd(0.1, Vec3::UnitZ())), q2(Eigen::AngleAxisd(0.3, Vec3::UnitZ()));
  link.handle(position(1, 1000, Vec3(0, 0, -10), Vec3(1, 0, 0)));
  link.handle(attitude(1, 1000, q1));
  link.handle(position(1, 1100, Vec3(0.1, 0, -10), Vec3(1, 0, 0)));
  link.handle(attitude(1, 1090, q2));
  const std::optional<VehicleEstimate> mid = link.estimate_at(1050000);
  ASSERT_TRUE(mid);
  EXPECT_NEAR(mid->p_ned_m.x(), 0.05, 1e-6);
  EXPECT_NEAR(mid->q_ned_body.angularDistance(q2), 0.0, 1e-6);  // 1090 is nearer than 1000
  // newer than every sample: carried forward at the velocity
  const std::optional<VehicleEstimate> ahead = link.estimate_at(1200000);
  ASSERT_TRUE(ahead);
  EXPECT_NEAR(ahead->p_ned_m.x(), 0.2, 1e-6);
  EXPECT_FALSE(link.estimate_at(3000000));  // 1.9 s after the newest: no estimate
}

TEST(VehicleLink, LandingTargetAndSetpointFramesCarryTheTargetInLocalNed) {
  VehicleLink link(191);
  link.handle(heartbeat(3, mavlink::MAV_AUTOPILOT_PX4, true, 0));
  const mavlink::Frame f = link.landing_target(123456, Vec3(1.5, -2.0, 0.1), 11.0, 0.18);
  EXPECT_EQ(f.sysid, 3);
  EXPECT_EQ(f.compid, 191);
  mavlink::LandingTarget lt;
  ASSERT_TRUE(mavlink::unpack(f, lt));
  EXPECT_EQ(lt.time_usec, 123456u);
  EXPECT_EQ(lt.frame, mavlink::MAV_FRAME_LOCAL_NED);
  EXPECT_EQ(lt.position_valid, 1);
  EXPECT_FLOAT_EQ(lt.x, 1.5f);
  EXPECT_FLOAT_EQ(lt.y, -2.0f);
  EXPECT_FLOAT_EQ(lt.distance, 11.0f);
  mavlink::SetPositionTargetLocalNed sp;
  ASSERT_TRUE(mavlink::unpack(link.position_target(2000000, Vec3(1, 2, -3), 0.5), sp));
  EXPECT_EQ(sp.target_system, 3);
  EXPECT_EQ(sp.time_boot_ms, 2000u);
  EXPECT_EQ(sp.type_mask & 0x7, 0);  // position used
  EXPECT_EQ(sp.type_mask & 0x38, 0x38);  // velocity ignored
  EXPECT_FLOAT_EQ(sp.z, -3.0f);
  mavlink::CommandLong c;
  ASSERT_TRUE(mavlink::unpack(link.set_mode_px4(kPx4ModeOffboard), c));
  EXPECT_EQ(c.command, mavlink::MAV_CMD_DO_SET_MODE);
  EXPECT_FLOAT_EQ(c.param2, 6.0f);
}

// The camera's calibration from CAMERA_INFORMATION, asked of its own
// component; what other components say does not move the vehicle's state.
TEST(VehicleLink, CameraInformationGivesThePinholeOfTheCameraAskedFor) {
  VehicleLink link;
  link.handle(heartbeat(4, mavlink::MAV_AUTOPILOT_PX4, false, kPx4ModeLoiter));
  const mavlink::Frame ask = link.request_camera_information(100);
  mavlink::CommandLong c;
  ASSERT_TRUE(mavlink::unpack(ask, c));
  EXPECT_EQ(c.command, mavlink::MAV_CMD_REQUEST_MESSAGE);
  EXPECT_EQ(c.param1, static_cast<float>(mavlink::CameraInformation::kId));
  EXPECT_EQ(c.target_system, 4);
  EXPECT_EQ(c.target_component, 100);
  EXPECT_FALSE(link.camera_intrinsics());

  mavlink::CameraInformation info;
  info.focal_length = 4.0f;  // mm
  info.sensor_size_h = 6.4f;
  info.sensor_size_v = 4.0f;
  info.resolution_h = 640;
  info.resolution_v = 480;
  link.handle(mavlink::pack(info, 4, 101, 0));  // another camera: not the one asked
  link.handle(mavlink::pack(info, 5, 100, 0));  // another vehicle's
  EXPECT_FALSE(link.camera_intrinsics());
  link.handle(mavlink::pack(info, 4, 100, 0));
  ASSERT_TRUE(link.camera_intrinsics());
  EXPECT_DOUBLE_EQ(link.camera_intrinsics()->fx, 400.0);
  EXPECT_DOUBLE_EQ(link.camera_intrinsics()->fy, 480.0);
  EXPECT_DOUBLE_EQ(link.camera_intrinsics()->cx, 320.0);
  EXPECT_DOUBLE_EQ(link.camera_intrinsics()->cy, 240.0);
  EXPECT_EQ(link.camera_width(), 640);

  // a camera's heartbeat and a position from another component change nothing
  mavlink::Heartbeat cam;
  cam.type = 30;  // MAV_TYPE_CAMERA
  cam.autopilot = mavlink::MAV_AUTOPILOT_INVALID;
  link.handle(mavlink::pack(cam, 4, 100, 0));
  mavlink::LocalPositionNed p;
  p.time_boot_ms = 1000;
  link.handle(mavlink::pack(p, 4, 100, 0));
  EXPECT_FALSE(link.latest());
  EXPECT_EQ(link.telemetry().compid, 1);
  EXPECT_EQ(link.telemetry().custom_mode, kPx4ModeLoiter);

  // a message without a pinhole (zero sensor) is not a calibration
  VehicleLink other;
  other.handle(heartbeat(4, mavlink::MAV_AUTOPILOT_PX4, false, 0));
  (void)other.request_camera_information(100);
  info.sensor_size_h = 0;
  other.handle(mavlink::pack(info, 4, 100, 0));
  EXPECT_FALSE(other.camera_intrinsics());
}

}  // namespace
}  // namespace hilsim::companion
