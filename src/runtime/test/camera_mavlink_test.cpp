// The cameras' MAVLink side as a ground station or companion sees it:
// gimbal protocol v2 (set attitude by quaternion or rates, Earth-frame yaw
// lock, neutral, configure, information and status) at the gimbal's slew rate.
#include "runtime/camera_mavlink.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "mavlink/encoder.h"
#include "mavlink/enums.h"
#include "mavlink/messages.h"
#include "math/rotation.h"

namespace hilsim::runtime {
namespace {

constexpr double kRad = M_PI / 180.0;
constexpr double kRateHz = 250.0;

render::CameraConfig stabilized_camera() {
  render::CameraConfig c;
  c.name = "down";
  c.stabilized = true;
  c.gimbal_rpy_deg = Vec3(0, -90, 0);
  return c;
}

struct Rig {
  CameraMavlink cams{3, {stabilized_camera(), render::CameraConfig{}}};
  TimeNs t_ns = 0;
  std::vector<mavlink::Frame> out;
  void run(double seconds, double heading_deg = 0) {
    const int n = static_cast<int>(std::lround(seconds * kRateHz));
    for (int k = 0; k < n; ++k) {
      t_ns += static_cast<TimeNs>(kNsPerS / kRateHz);
      cams.gimbal_step(t_ns, 1.0 / kRateHz, heading_deg);
      cams.tick(t_ns, [&](const mavlink::Frame& f) { out.push_back(f); });
    }
  }
  bool send(const mavlink::Frame& f) {
    return cams.handle(f, t_ns, [&](const mavlink::Frame& r) { out.push_back(r); });
  }
  mavlink::Frame set_attitude(double roll, double pitch, double yaw, std::uint32_t flags, std::uint8_t comp = 100) {
    mavlink::GimbalManagerSetAttitude m;
    m.target_system = 3;
    m.target_component = comp;
    m.flags = flags;
    const Quat q = quat_from_euler({roll * kRad, pitch * kRad, yaw * kRad});
    m.q = {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z())};
    m.angular_velocity_x = m.angular_velocity_y = m.angular_velocity_z = NAN;
    return mavlink::pack(m, 255, 190, 0);
  }
  mavlink::Frame command(std::uint16_t cmd, std::array<float, 7> p, std::uint8_t comp = 100) {
    mavlink::CommandLong c;
    c.target_system = 3;
    c.target_component = comp;
    c.command = cmd;
    c.param1 = p[0];
    c.param2 = p[1];
    c.param3 = p[2];
    c.param4 = p[3];
    c.param5 = p[4];
    c.param6 = p[5];
    c.param7 = p[6];
    return mavlink::pack(c, 255, 190, 0);
  }
  template <class M>
  std::vector<M> received() const {
    std::vector<M> v;
    for (const mavlink::Frame& f : out) {
      M m;
      if (mavlink::unpack(f, m)) v.push_back(m);
    }
    return v;
  }
};

TEST(CameraGimbal, SetAttitudeMovesAtTheSlewRateToTheQuaternionsAngles) {
  Rig r;
  r.run(0.1);
  ASSERT_TRUE(r.send(r.set_attitude(0, -45, 30, 0)));
  r.run(0.1);  // 9 degrees at most in 0.1 s
  EXPECT_NEAR(r.cams.gimbal_now_deg(0).y(), -90 + 9, 1e-6);
  EXPECT_NEAR(r.cams.gimbal_now_deg(0).z(), 9, 1e-6);
  r.run(1.0);
  EXPECT_NEAR(r.cams.gimbal_now_deg(0).y(), -45, 1e-3);
  EXPECT_NEAR(r.cams.gimbal_now_deg(0).z(), 30, 1e-3);
  // beyond the limits: clamped
  r.send(r.set_attitude(80, 60, 0, 0));
  r.run(2.0);
  EXPECT_NEAR(r.cams.gimbal_now_deg(0).x(), CameraMavlink::kRollLimitDeg, 1e-3);
  EXPECT_NEAR(r.cams.gimbal_now_deg(0).y(), CameraMavlink::kPitchMaxDeg, 1e-3);
  // for another gimbal device: taken as the camera's, but nothing moves
  r.send(r.set_attitude(0, -10, 0, 0));
  mavlink::GimbalManagerSetAttitude other;
  ASSERT_TRUE(mavlink::unpack(r.set_attitude(0, -80, 0, 0), other));
  other.gimbal_device_id = 154;
  EXPECT_TRUE(r.send(mavlink::pack(other, 255, 190, 0)));
  r.run(2.0);
  EXPECT_NEAR(r.cams.gimbal_now_deg(0).y(), -10, 1e-3);
  // another system's camera: not ours
  mavlink::GimbalManagerSetAttitude foreign = other;
  foreign.target_system = 9;
  EXPECT_FALSE(r.send(mavlink::pack(foreign, 255, 190, 0)));
}

TEST(CameraGimbal, YawLockHoldsNorthWhileTheVehicleTurns) {
  Rig r;
  r.run(0.1, 30);
  r.send(r.set_attitude(0, -30, 90, mavlink::GIMBAL_MANAGER_FLAGS_YAW_LOCK));
  r.run(2.0, 30);
  EXPECT_NEAR(r.cams.gimbal_now_deg(0).z(), 60, 1e-3);  // 90 from North = 60 from a 30 degree heading
  r.run(2.0, -20);
  EXPECT_NEAR(r.cams.gimbal_now_deg(0).z(), 110, 1e-3);
  // back to following the heading (vehicle frame), then neutral
  r.send(r.set_attitude(0, -30, 0, mavlink::GIMBAL_MANAGER_FLAGS_YAW_IN_VEHICLE_FRAME));
  r.run(2.0, 45);
  EXPECT_NEAR(r.cams.gimbal_now_deg(0).z(), 0, 1e-3);
  r.send(r.set_attitude(0, 0, 0, mavlink::GIMBAL_MANAGER_FLAGS_NEUTRAL));
  r.run(2.0, 45);
  EXPECT_NEAR(r.cams.gimbal_now_deg(0).y(), -90, 1e-3);
}

TEST(CameraGimbal, RatesMoveTheGimbalOnlyWhileMessagesKeepComing) {
  Rig r;
  r.run(0.1);
  mavlink::GimbalManagerSetAttitude m;
  ASSERT_TRUE(mavlink::unpack(r.set_attitude(0, 0, 0, 0), m));
  m.q = {NAN, NAN, NAN, NAN};
  m.angular_velocity_y = static_cast<float>(20 * kRad);  // pitch up 20 deg/s
  r.send(mavlink::pack(m, 255, 190, 0));
  r.run(0.3);
  EXPECT_NEAR(r.cams.gimbal_now_deg(0).y(), -90 + 6, 0.1);
  r.run(2.0);  // no more messages: it stopped kRateHoldS after the last
  EXPECT_NEAR(r.cams.gimbal_now_deg(0).y(), -90 + 20 * CameraMavlink::kRateHoldS, 0.1);
  // DO_GIMBAL_MANAGER_PITCHYAW with NaN angles: its rates (deg/s)
  r.send(r.command(mavlink::MAV_CMD_DO_GIMBAL_MANAGER_PITCHYAW, {NAN, NAN, 0, 40, 0, 0, 0}));
  r.run(2.0);
  EXPECT_NEAR(r.cams.gimbal_now_deg(0).z(), 40 * CameraMavlink::kRateHoldS, 0.1);
  const auto acks = r.received<mavlink::CommandAck>();
  ASSERT_EQ(acks.size(), 1u);
  EXPECT_EQ(acks[0].result, 0);
}

TEST(CameraGimbal, InformationStatusAndControlAsAGroundStationSeesThem) {
  Rig r;
  r.send(r.command(mavlink::MAV_CMD_REQUEST_MESSAGE, {280, 0, 0, 0, 0, 0, 0}));
  const auto info = r.received<mavlink::GimbalManagerInformation>();
  ASSERT_EQ(info.size(), 1u);
  EXPECT_EQ(info[0].gimbal_device_id, 100);
  EXPECT_TRUE(info[0].cap_flags & mavlink::GIMBAL_MANAGER_CAP_FLAGS_HAS_YAW_LOCK);
  EXPECT_NEAR(info[0].pitch_min, -120 * kRad, 1e-6);
  EXPECT_NEAR(info[0].roll_max, 45 * kRad, 1e-6);

  // who controls it: the sender (-2), then released by another (-3): no, it is not theirs
  r.send(r.command(mavlink::MAV_CMD_DO_GIMBAL_MANAGER_CONFIGURE, {-2, -2, -1, -1, 0, 0, 0}));
  mavlink::CommandLong release;
  ASSERT_TRUE(
      mavlink::unpack(r.command(mavlink::MAV_CMD_DO_GIMBAL_MANAGER_CONFIGURE, {-3, -3, -1, -1, 0, 0, 0}), release));
  r.send(mavlink::pack(release, 254, 191, 0));
  r.out.clear();
  r.send(r.set_attitude(0, -60, 0, 0));
  r.run(1.0, 25);
  const auto status = r.received<mavlink::GimbalManagerStatus>();
  const auto attitude = r.received<mavlink::GimbalDeviceAttitudeStatus>();
  // 5 Hz, for the gimbal only (the second camera is a fixed mount never pointed)
  EXPECT_EQ(status.size(), 5u);
  EXPECT_EQ(attitude.size(), 5u);
  ASSERT_FALSE(status.empty());
  EXPECT_EQ(status.back().primary_control_sysid, 255);
  EXPECT_EQ(status.back().primary_control_compid, 190);
  EXPECT_EQ(status.back().gimbal_device_id, 100);
  ASSERT_FALSE(attitude.empty());
  const auto& a = attitude.back();
  EXPECT_TRUE(a.flags & mavlink::GIMBAL_DEVICE_FLAGS_YAW_IN_VEHICLE_FRAME);
  const EulerAngles e = euler_from_quat(Quat(a.q[0], a.q[1], a.q[2], a.q[3]));
  EXPECT_NEAR(e.pitch_rad / kRad, r.cams.gimbal_now_deg(0).y(), 0.5);  // sampled up to a step before
  EXPECT_NEAR(a.delta_yaw, 25 * kRad, 1e-6);
  // the fixed camera joins once pointed
  EXPECT_FALSE(r.cams.on_gimbal(1));
  r.send(r.command(mavlink::MAV_CMD_DO_MOUNT_CONTROL, {-30, 0, 0, 0, 0, 0, 0}, 101));
  EXPECT_TRUE(r.cams.on_gimbal(1));
}

}  // namespace
}  // namespace hilsim::runtime

namespace hilsim::runtime {
namespace {

// the capture side: which frames are kept, and what a ground station is told
struct CaptureRig : Rig {
  // frames at 15 Hz of a 250 Hz sim (as CameraService::due says); the images kept
  std::vector<std::pair<TimeNs, std::int32_t>> frames(double seconds) {
    std::vector<std::pair<TimeNs, std::int32_t>> kept;
    const int n = static_cast<int>(std::lround(seconds * kRateHz));
    for (int k = 0; k < n; ++k) {
      t_ns += static_cast<TimeNs>(kNsPerS / kRateHz);
      ++step;
      cams.gimbal_step(t_ns, 1.0 / kRateHz, 0);
      if (!render::camera_due(15.0, kRateHz, step)) continue;
      const std::int32_t index = cams.take_capture(0, t_ns);
      if (index < 0) continue;
      kept.emplace_back(t_ns, index);
      CapturedImage im;
      im.camera = 0;
      im.index = index;
      im.sim_time_ns = t_ns;
      im.where = {47.397742, 8.545594, 488.0};
      im.rel_alt_m = 10.0;
      im.ok = true;
      std::snprintf(im.url.data(), im.url.size(), "file:///tmp/x_%04d.jpg", index);
      cams.captured(im, [&](const mavlink::Frame& r) { out.push_back(r); });
    }
    return kept;
  }
  std::uint64_t step = 0;
};

TEST(CameraCapture, ASingleCaptureKeepsTheNextFrameAndIsNotRepeatedOnARetransmit) {
  CaptureRig r;
  r.frames(0.5);
  EXPECT_TRUE(r.frames(0.5).empty()) << "no capture asked for";
  ASSERT_TRUE(r.send(r.command(mavlink::MAV_CMD_IMAGE_START_CAPTURE, {0, 0, 1, 7, 0, 0, 0})));
  ASSERT_EQ(r.received<mavlink::CommandAck>().back().result, 0);
  const TimeNs asked = r.t_ns;
  const auto kept = r.frames(1.0);
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_EQ(kept[0].second, 0) << "indices count from 0";
  EXPECT_LE(kept[0].first - asked, kNsPerS / 15 + kNsPerS / 250) << "the next frame";
  const auto captured = r.received<mavlink::CameraImageCaptured>();
  ASSERT_EQ(captured.size(), 1u);
  EXPECT_EQ(captured[0].image_index, 0);
  EXPECT_EQ(captured[0].capture_result, 1);
  EXPECT_EQ(captured[0].lat, 473977420);
  EXPECT_EQ(captured[0].lon, 85455940);
  EXPECT_EQ(captured[0].alt, 488000);
  EXPECT_EQ(captured[0].relative_alt, 10000);
  EXPECT_STREQ(captured[0].file_url.data(), "file:///tmp/x_0000.jpg");
  // the same command again (a lost ACK): acknowledged, not taken twice
  ASSERT_TRUE(r.send(r.command(mavlink::MAV_CMD_IMAGE_START_CAPTURE, {0, 0, 1, 7, 0, 0, 0})));
  EXPECT_EQ(r.received<mavlink::CommandAck>().back().result, 0);
  EXPECT_TRUE(r.frames(1.0).empty());
  // a new sequence number is a new image
  ASSERT_TRUE(r.send(r.command(mavlink::MAV_CMD_IMAGE_START_CAPTURE, {0, 0, 1, 8, 0, 0, 0})));
  const auto again = r.frames(1.0);
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again[0].second, 1);
}

TEST(CameraCapture, AnIntervalCaptureTakesAnImageEveryIntervalUntilStoppedOrCounted) {
  CaptureRig r;
  ASSERT_TRUE(r.send(r.command(mavlink::MAV_CMD_IMAGE_START_CAPTURE, {0, 0.5f, 0, 0, 0, 0, 0})));
  auto kept = r.frames(2.0);
  ASSERT_GE(kept.size(), 4u);
  ASSERT_LE(kept.size(), 5u);
  for (std::size_t i = 1; i < kept.size(); ++i) {
    EXPECT_GE(kept[i].first - kept[i - 1].first, kNsPerS / 2);
    EXPECT_LE(kept[i].first - kept[i - 1].first, kNsPerS / 2 + kNsPerS / 15 + kNsPerS / 250);
  }
  // the status a ground station polls: interval capture under way, the count so far
  ASSERT_TRUE(r.send(r.command(512, {262, 0, 0, 0, 0, 0, 0})));
  auto status = r.received<mavlink::CameraCaptureStatus>();
  ASSERT_EQ(status.size(), 1u);
  EXPECT_EQ(status[0].image_status, 3);
  EXPECT_FLOAT_EQ(status[0].image_interval, 0.5f);
  EXPECT_EQ(status[0].image_count, static_cast<std::int32_t>(kept.size()));
  ASSERT_TRUE(r.send(r.command(mavlink::MAV_CMD_IMAGE_STOP_CAPTURE, {0, 0, 0, 0, 0, 0, 0})));
  EXPECT_TRUE(r.frames(1.0).empty());
  ASSERT_TRUE(r.send(r.command(512, {262, 0, 0, 0, 0, 0, 0})));
  EXPECT_EQ(r.received<mavlink::CameraCaptureStatus>().back().image_status, 0);
  // three images at the frame rate (interval 0), then it stops by itself
  ASSERT_TRUE(r.send(r.command(mavlink::MAV_CMD_IMAGE_START_CAPTURE, {0, 0, 3, 0, 0, 0, 0})));
  kept = r.frames(1.0);
  ASSERT_EQ(kept.size(), 3u);
  EXPECT_LE(kept[2].first - kept[0].first, 2 * (kNsPerS / 15 + kNsPerS / 250));
  // another sensor id than 0 / 1 / the component: refused
  ASSERT_TRUE(r.send(r.command(mavlink::MAV_CMD_IMAGE_START_CAPTURE, {5, 0, 1, 0, 0, 0, 0})));
  EXPECT_EQ(r.received<mavlink::CommandAck>().back().result, 2);
}

TEST(CameraCapture, CapturedImagesCanBeAskedForAgainByIndex) {
  CaptureRig r;
  ASSERT_TRUE(r.send(r.command(mavlink::MAV_CMD_IMAGE_START_CAPTURE, {0, 0, 4, 0, 0, 0, 0})));
  ASSERT_EQ(r.frames(1.0).size(), 4u);
  r.out.clear();
  ASSERT_TRUE(r.send(r.command(512, {263, 2, 0, 0, 0, 0, 0})));  // image 2 alone
  auto im = r.received<mavlink::CameraImageCaptured>();
  ASSERT_EQ(im.size(), 1u);
  EXPECT_EQ(im[0].image_index, 2);
  r.out.clear();
  ASSERT_TRUE(r.send(r.command(512, {263, 1, -1, 0, 0, 0, 0})));  // 1 and all after it
  im = r.received<mavlink::CameraImageCaptured>();
  ASSERT_EQ(im.size(), 3u);
  EXPECT_EQ(im[0].image_index, 1);
  EXPECT_EQ(im[2].image_index, 3);
  r.out.clear();
  ASSERT_TRUE(r.send(r.command(512, {263, 9, 0, 0, 0, 0, 0})));  // never taken
  EXPECT_EQ(r.received<mavlink::CommandAck>().back().result, 2);
  EXPECT_TRUE(r.received<mavlink::CameraImageCaptured>().empty());
}

TEST(CameraCapture, SettingsStorageModesAndTheStreamAnswerAsACameraDoes) {
  CameraMavlink cams{3, {render::CameraConfig{}}, [](const std::string& dir) {
                       EXPECT_EQ(dir, "captures");
                       return CameraMavlink::Storage{1000.0, 250.0, 750.0};
                     }};
  std::vector<mavlink::Frame> out;
  Rig helper;
  auto send = [&](std::uint16_t cmd, std::array<float, 7> p) {
    cams.handle(helper.command(cmd, p), 0, [&](const mavlink::Frame& f) { out.push_back(f); });
  };
  auto last = [&]<class M>(M m) {
    for (auto it = out.rbegin(); it != out.rend(); ++it)
      if (mavlink::unpack(*it, m)) return m;
    ADD_FAILURE() << "no reply of that message";
    return m;
  };
  send(512, {260, 0, 0, 0, 0, 0, 0});
  EXPECT_EQ(last(mavlink::CameraSettings{}).mode_id, mavlink::CAMERA_MODE_IMAGE);
  send(mavlink::MAV_CMD_SET_CAMERA_MODE, {0, 1, 0, 0, 0, 0, 0});
  EXPECT_EQ(last(mavlink::CommandAck{}).result, 0);
  send(mavlink::MAV_CMD_REQUEST_CAMERA_SETTINGS, {1, 0, 0, 0, 0, 0, 0});
  EXPECT_EQ(last(mavlink::CameraSettings{}).mode_id, mavlink::CAMERA_MODE_VIDEO);
  send(mavlink::MAV_CMD_SET_CAMERA_MODE, {0, 7, 0, 0, 0, 0, 0});
  EXPECT_EQ(last(mavlink::CommandAck{}).result, 2) << "no such mode";
  send(512, {261, 0, 0, 0, 0, 0, 0});
  const mavlink::StorageInformation s = last(mavlink::StorageInformation{});
  EXPECT_EQ(s.status, mavlink::STORAGE_STATUS_READY);
  EXPECT_FLOAT_EQ(s.total_capacity, 1000.0f);
  EXPECT_FLOAT_EQ(s.available_capacity, 750.0f);
  EXPECT_STREQ(s.name.data(), "captures");
  // the information says what the camera can do
  send(512, {259, 0, 0, 0, 0, 0, 0});
  const mavlink::CameraInformation info = last(mavlink::CameraInformation{});
  EXPECT_TRUE(info.flags & mavlink::CAMERA_CAP_FLAGS_CAPTURE_IMAGE);
  EXPECT_FALSE(info.flags & mavlink::CAMERA_CAP_FLAGS_HAS_VIDEO_STREAM) << "this camera has no video";
  // a camera without video refuses to stream; one with video stops and starts
  send(mavlink::MAV_CMD_VIDEO_STOP_STREAMING, {0, 0, 0, 0, 0, 0, 0});
  EXPECT_EQ(last(mavlink::CommandAck{}).result, 3);
  render::CameraConfig v;
  v.video = "127.0.0.1:5600";
  CameraMavlink video{3, {v}};
  video.handle(helper.command(mavlink::MAV_CMD_VIDEO_STOP_STREAMING, {0, 0, 0, 0, 0, 0, 0}), 0,
               [&](const mavlink::Frame& f) { out.push_back(f); });
  EXPECT_EQ(last(mavlink::CommandAck{}).result, 0);
  EXPECT_FALSE(video.video_streaming(0));
  video.handle(helper.command(512, {269, 0, 0, 0, 0, 0, 0}), 0, [&](const mavlink::Frame& f) { out.push_back(f); });
  EXPECT_EQ(last(mavlink::VideoStreamInformation{}).flags, 0) << "not running";
  video.handle(helper.command(mavlink::MAV_CMD_VIDEO_START_STREAMING, {0, 0, 0, 0, 0, 0, 0}), 0,
               [&](const mavlink::Frame& f) { out.push_back(f); });
  EXPECT_TRUE(video.video_streaming(0));
}

}  // namespace
}  // namespace hilsim::runtime
