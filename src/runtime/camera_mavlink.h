#pragma once
// The MAVLink camera and gimbal protocols for a vehicle's simulated cameras,
// so a ground station discovers and points them as it does a real drone's
// (QGroundControl): each camera is component 100 + i (MAV_COMP_ID_CAMERA..)
// of the vehicle's system and the gimbal manager of its own gimbal (the
// gimbal device id is the same component).
//
// Camera: a HEARTBEAT (MAV_TYPE_CAMERA) once a second of sim time;
// MAV_CMD_REQUEST_MESSAGE for CAMERA_INFORMATION (259) and
// VIDEO_STREAM_INFORMATION (269) — also the older
// MAV_CMD_REQUEST_CAMERA_INFORMATION (521) and
// MAV_CMD_REQUEST_VIDEO_STREAM_INFORMATION (2504) — answered with a
// COMMAND_ACK and the message; the stream URI is udp://0.0.0.0:PORT.
//
// Gimbal (protocol v2, plus the older DO_MOUNT_CONTROL):
//   GIMBAL_MANAGER_SET_ATTITUDE (282)  a quaternion (roll and pitch held in
//       the Earth frame; yaw relative to the heading, or fixed to North with
//       GIMBAL_MANAGER_FLAGS_YAW_LOCK / _YAW_IN_EARTH_FRAME), or with q NaN
//       angular rates, which move the target for kRateHoldS of sim time
//       after each message (a stick that stops sending stops the gimbal);
//       _NEUTRAL / _RETRACT: back to the camera's configured attitude
//   MAV_CMD_DO_GIMBAL_MANAGER_PITCHYAW (1000)  pitch, yaw in degrees (or
//       rates in deg/s when the angles are NaN), param5 the same flags
//   MAV_CMD_DO_MOUNT_CONTROL (205)  pitch, roll, yaw in degrees
//   MAV_CMD_DO_GIMBAL_MANAGER_CONFIGURE (1001)  who is in primary control
//   MAV_CMD_REQUEST_MESSAGE (280)  GIMBAL_MANAGER_INFORMATION: the axes, the
//       limits (roll +-45, pitch -120..30, yaw any) and the lock/follow modes
//   GIMBAL_MANAGER_STATUS (281) and GIMBAL_DEVICE_ATTITUDE_STATUS (285,
//       yaw in the vehicle frame with delta_yaw = the heading) at 5 Hz of sim
//       time for every camera on a gimbal (configured stabilized, or
//       commanded: a fixed mount becomes a stabilized gimbal when pointed)
// The gimbal moves at most kSlewDegPerS per second of sim time on each axis.
//
// Images and video (the camera protocol's capture side):
//   MAV_CMD_IMAGE_START_CAPTURE (2000)  param2 interval s, param3 how many
//       (0: until stopped), param4 the sequence number of a single capture (a
//       repeated number is acknowledged, not taken twice): the camera's next
//       frames are kept as JPEG files (runtime/camera_service.h) and each is
//       announced with CAMERA_IMAGE_CAPTURED (263: geotag, camera attitude,
//       file:// URL, index from 0); an interval shorter than the frame period
//       takes every frame
//   MAV_CMD_IMAGE_STOP_CAPTURE (2001)
//   MAV_CMD_SET_CAMERA_MODE (530)  image or video mode (images in both)
//   MAV_CMD_VIDEO_START_STREAMING / _STOP_STREAMING (2502 / 2503)  the RTP stream
//   MAV_CMD_REQUEST_MESSAGE for CAMERA_SETTINGS (260), STORAGE_INFORMATION
//       (261: the capture directory's file system), CAMERA_CAPTURE_STATUS
//       (262) and CAMERA_IMAGE_CAPTURED (263: param2 the index, -1 all;
//       param3 0 that one, -1 all after it, else the last index) — also the
//       older MAV_CMD_REQUEST_CAMERA_SETTINGS / _STORAGE_INFORMATION /
//       _CAMERA_CAPTURE_STATUS (522 / 525 / 527)
// Other commands to a camera are acknowledged UNSUPPORTED. Needs hilsim to
// route the vehicle's MAVLink (link.route_mavlink).
//
// Thread safety: none; the vehicle's thread.

#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "common/time.h"
#include "mavlink/frame.h"
#include "math/types.h"
#include "render/camera_model.h"
#include "runtime/camera_service.h"

namespace hilsim::mavlink {
struct CommandLong;
}  // namespace hilsim::mavlink

namespace hilsim::runtime {

class CameraMavlink {
 public:
  static constexpr std::uint8_t kFirstComponent = 100;  // MAV_COMP_ID_CAMERA
  static constexpr double kSlewDegPerS = 90.0;
  static constexpr double kRateHoldS = 0.5;
  static constexpr double kRollLimitDeg = 45.0, kPitchMinDeg = -120.0, kPitchMaxDeg = 30.0;
  // storage: the capture directory's size, used and free MiB (statvfs), or NaN when unknown
  struct Storage {
    double total_mib = NAN, used_mib = NAN, free_mib = NAN;
  };
  using StorageProbe = std::function<Storage(const std::string& dir)>;
  CameraMavlink(std::uint8_t sysid, std::vector<render::CameraConfig> cameras, StorageProbe storage = {});

  // image capture: camera i renders a frame at sim time t; the index of the
  // image to keep from it, or -1
  std::int32_t take_capture(std::size_t i, TimeNs t_ns);
  bool video_streaming(std::size_t i) const { return capture_[i].streaming; }
  // an image the render thread wrote (or failed to): CAMERA_IMAGE_CAPTURED, kept for re-requests
  template <class Post>
  void captured(const CapturedImage& image, Post&& post) {
    if (image.camera >= cameras_.size()) return;
    capture_[image.camera].taken.push_back(image);  // rare (images), not on the step's path
    post(captured_message(image.camera, image));
  }

  // the gimbals' angles at sim time t, dt after the last step, for a vehicle
  // heading (deg): one (roll, pitch, yaw relative to the heading) per camera,
  // x NaN: never commanded
  const Vec3* gimbal_step(TimeNs t_ns, double dt_s, double heading_deg);

  // heartbeats (1 Hz) and gimbal status (5 Hz) due at sim time t
  template <class Post>
  void tick(TimeNs t_ns, Post&& post) {
    if (cameras_.empty()) return;
    if (next_heartbeat_ns_ < 0 || t_ns >= next_heartbeat_ns_) {
      next_heartbeat_ns_ = t_ns + kNsPerS;
      for (std::size_t i = 0; i < cameras_.size(); ++i) post(heartbeat(i));
    }
    if (next_status_ns_ < 0 || t_ns >= next_status_ns_) {
      next_status_ns_ = t_ns + kNsPerS / 5;
      for (std::size_t i = 0; i < cameras_.size(); ++i) {
        if (!on_gimbal(i)) continue;
        post(manager_status(i, t_ns));
        post(device_attitude(i, t_ns));
      }
    }
  }
  // a frame from the router: true when it was for one of the cameras (answered through post)
  template <class Post>
  bool handle(const mavlink::Frame& f, TimeNs t_ns, Post&& post) {
    int camera = -1;
    mavlink::Frame replies[2];
    resend_ = {};
    const int n = answer(f, t_ns, &camera, replies);
    if (camera < 0) return false;
    for (int i = 0; i < n; ++i) post(replies[i]);
    // CAMERA_IMAGE_CAPTURED asked for again: every kept image in the range
    if (resend_.camera >= 0)
      for (const CapturedImage& im : capture_[static_cast<std::size_t>(resend_.camera)].taken)
        if (im.index >= resend_.first && im.index <= resend_.last)
          post(captured_message(static_cast<std::size_t>(resend_.camera), im));
    return true;
  }

  // for tests and the web view: where gimbal i points now, and who controls it
  Vec3 gimbal_now_deg(std::size_t i) const { return gimbal_now_[i]; }
  bool on_gimbal(std::size_t i) const { return cameras_[i].stabilized || std::isfinite(gimbal_target_[i].x()); }

 private:
  struct Control {
    bool yaw_earth = false;  // yaw fixed to North (target_yaw_earth_deg), not following the heading
    double yaw_earth_deg = 0;
    Vec3 rate_deg_s = Vec3::Zero();  // rate control: roll, pitch, yaw
    TimeNs rate_until_ns = -1;
    std::uint8_t primary_sysid = 0, primary_compid = 0, secondary_sysid = 0, secondary_compid = 0;
    std::uint32_t flags = 0;  // GIMBAL_MANAGER_FLAGS last applied
  };
  struct Capture {
    std::int32_t remaining = 0;  // images still to take; -1: until stopped
    double interval_s = 0;
    TimeNs next_ns = 0;
    std::int32_t count = 0;  // images taken so far: the next one's index
    std::int32_t last_sequence = 0;  // param4 of the last single capture
    std::uint8_t mode = 0;  // CAMERA_MODE
    bool streaming = true;
    std::vector<CapturedImage> taken;
  };
  struct Resend {
    int camera = -1;
    std::int32_t first = 0, last = -1;
  };
  mavlink::Frame captured_message(std::size_t camera, const CapturedImage& image);
  // the capture side's commands and requests: replies written, -1 when c is none of them
  int answer_capture(const mavlink::CommandLong& c, const mavlink::Frame& f, TimeNs t_ns, std::size_t i,
                     mavlink::Frame* replies);
  mavlink::Frame heartbeat(std::size_t camera);
  mavlink::Frame manager_status(std::size_t camera, TimeNs t_ns);
  mavlink::Frame device_attitude(std::size_t camera, TimeNs t_ns);
  int answer(const mavlink::Frame& f, TimeNs t_ns, int* camera, mavlink::Frame* replies);
  int answer_command(const mavlink::Frame& f, TimeNs t_ns, int* camera, mavlink::Frame* replies);
  bool set_attitude(const mavlink::Frame& f, TimeNs t_ns, int* camera);
  Vec3 neutral_deg(std::size_t camera) const;
  // point camera i: angles in degrees (roll, pitch NaN: keep; yaw NaN: keep), with the manager flags
  void point(std::size_t camera, double roll, double pitch, double yaw, std::uint32_t flags);
  std::uint8_t sysid_;
  std::vector<render::CameraConfig> cameras_;
  std::vector<std::uint8_t> seq_;
  std::vector<Vec3> gimbal_now_, gimbal_target_;
  std::vector<Control> control_;
  std::vector<Capture> capture_;
  StorageProbe storage_;
  Resend resend_;
  TimeNs next_heartbeat_ns_ = -1, next_status_ns_ = -1;
  TimeNs now_ns_ = 0;  // sim time of the last step
  double heading_deg_ = 0;  // the vehicle's, at the last step
};

}  // namespace hilsim::runtime
