#pragma once
// CameraService: the vehicles' cameras (render/), rendered on a thread of
// their own and delivered to companion programs (camera_client/).
//
// A vehicle's sim thread calls on_step() after every step; a camera due at
// that step (render::camera_due) queues a request with the exact
// state and sim time. The render thread (its own EGL context) renders each
// request from that state — the other vehicles from the world's pose board,
// the objects at that sim time — and publishes the frame to the camera's
// shared-memory ring (/hilsim-VEHICLE-CAMERA, depth in ...-depth) and/or as
// UDP frames.
//
//   lockstep   the sim thread waits until its frame is published
//              ("synchronous camera"): frames are a function of the sim
//              state, so a lockstep run repeats bit for bit;
//   real time  it never waits: a camera with kMaxInFlight frames queued or
//              being rendered (the renderer is behind) drops the tick (counted),
//              so a frame is never more than two frame times old.
//
// A frame can also be taken as an image (MAV_CMD_IMAGE_START_CAPTURE, see
// runtime/camera_mavlink.h): the render thread writes it as a geotagged
// JPEG (runtime/image_capture.h) and reports it back through a queue the
// vehicle's thread reads (pop_captured), which sends CAMERA_IMAGE_CAPTURED.
//
// Thread safety: on_step() from each vehicle's own thread (one per vehicle);
// stats() from any thread (relaxed counters).

#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "common/relaxed_counter.h"
#include "common/spsc_queue.h"
#include "geo/geodesy.h"
#include "render/camera_model.h"
#include "sim/vehicle_state.h"
#include "world/world.h"

namespace hilsim::render {
struct Frame;
}  // namespace hilsim::render

namespace hilsim::camera {
class ShmFrameWriter;
class UdpFrameSender;
}  // namespace hilsim::camera

namespace hilsim::runtime {

struct CameraStats {
  RelaxedCounter frames, dropped, render_ns_total, render_ns_max, latency_ns_total, latency_ns_max;
  RelaxedCounter images, image_failures;
};

// what the MAVLink side asks of one camera for a frame
struct CameraControl {
  Vec3 gimbal_rpy_deg = Vec3::Constant(std::nan(""));  // commanded gimbal angles; x NaN: none
  std::int32_t capture_index = -1;  // keep this frame as image N (-1: no)
  geo::GeodeticPosition capture_where;  // the camera's position, for the geotag
  double capture_rel_alt_m = 0;  // above the scenario's origin
  bool video = true;  // the RTP stream (MAV_CMD_VIDEO_START/STOP_STREAMING)
};

// an image written (or not) by the render thread
struct CapturedImage {
  std::uint16_t camera = 0;
  std::int32_t index = 0;
  TimeNs sim_time_ns = 0;
  std::int64_t utc_us = 0;
  geo::GeodeticPosition where;
  double rel_alt_m = 0;
  Quat q_ned_cam = Quat::Identity();
  bool ok = false;
  std::array<char, 205> url{};  // file:///... (CAMERA_IMAGE_CAPTURED.file_url), NUL-terminated
};

class CameraService {
 public:
  // cameras[v]: vehicle v's cameras; starts the render thread, which makes
  // its GL context; throws render::RenderError (no EGL) or std::runtime_error
  // timing_rows > 0: keep that many frames' times per camera (write_timing_csv)
  CameraService(const world::World& world, std::vector<std::vector<render::CameraConfig>> cameras,
                std::vector<std::string> vehicle_names, double sim_rate_hz, std::size_t timing_rows = 0);
  ~CameraService();
  CameraService(const CameraService&) = delete;
  CameraService& operator=(const CameraService&) = delete;

  // after vehicle v's step k (state x at t); with wait, returns when the frames are out.
  // control (optional, one per camera): commanded gimbal angles (a stabilized
  // gimbal at that roll/pitch/relative yaw), an image to keep, the stream on/off
  void on_step(std::size_t vehicle, std::uint64_t step, TimeNs t_ns, const sim::RigidBodyState& x, bool wait,
               const CameraControl* control = nullptr);
  // whether camera c of a vehicle takes a frame after step k
  bool due(std::size_t vehicle, std::size_t camera, std::uint64_t step) const {
    return render::camera_due(cameras_[vehicle][camera].rate_hz, sim_rate_hz_, step);
  }
  // images the render thread has written for vehicle v (its own thread only)
  bool pop_captured(std::size_t vehicle, CapturedImage& out) { return captured_[vehicle]->try_pop(out); }
  bool any(std::size_t vehicle) const { return !cameras_[vehicle].empty(); }
  const CameraStats& stats(std::size_t vehicle, std::size_t camera) const;
  const std::vector<render::CameraConfig>& cameras(std::size_t vehicle) const { return cameras_[vehicle]; }
  const std::string& gl_renderer() const { return gl_renderer_; }
  // after the vehicles stopped: the frames still queued are finished, then
  // camera_<vehicle>_<camera>.csv per camera in dir (paper Figs. 20, 21, 24):
  //   frame_id,sim_time_us,width,height,t_step_ns,t_render_start_ns,t_render_end_ns,t_published_ns
  // (monotonic ns: the step whose state the frame shows ended, rendering began
  // and ended, the frame was in shared memory / sent). Throws std::runtime_error.
  void write_timing_csv(const std::string& dir);
  // shared-memory name of a camera's ring
  static std::string shm_name(const std::string& vehicle, const std::string& camera, bool depth = false);

 private:
  struct Request {
    std::uint16_t camera = 0;
    TimeNs t_ns = 0;
    TimeNs queued_ns = 0;
    sim::RigidBodyState x;
    bool gimbal = false;
    Vec3 gimbal_rpy_deg = Vec3::Zero();
    bool video = true;
    std::int32_t capture_index = -1;
    geo::GeodeticPosition capture_where;
    double capture_rel_alt_m = 0;
  };
  void capture(std::size_t vehicle, const Request& r, const render::Frame& f, const render::CameraConfig& c);
  struct Sink;
  struct FrameTiming {
    std::uint64_t frame_id = 0;
    TimeNs sim_time_ns = 0, step_ns = 0, render_start_ns = 0, render_end_ns = 0, published_ns = 0;
  };
  void run(std::atomic<int>* ready, std::string* error);

  const world::World& world_;
  std::vector<std::vector<render::CameraConfig>> cameras_;
  std::vector<std::string> names_;
  double sim_rate_hz_;
  std::vector<std::unique_ptr<SpscQueue<Request>>> queues_;  // per vehicle
  std::vector<std::unique_ptr<SpscQueue<CapturedImage>>> captured_;  // per vehicle, render thread -> vehicle
  std::vector<std::vector<std::unique_ptr<Sink>>> sinks_;  // [vehicle][camera]
  std::vector<std::vector<std::unique_ptr<CameraStats>>> stats_;
  std::size_t timing_rows_ = 0;
  std::vector<std::vector<std::vector<FrameTiming>>> timing_;  // [vehicle][camera]: a ring, render thread only
  std::vector<std::vector<std::uint64_t>> timing_next_;
  static constexpr int kMaxInFlight = 2;
  std::vector<std::vector<std::unique_ptr<std::atomic<int>>>> in_flight_;  // [vehicle][camera]
  std::unique_ptr<std::atomic<std::uint64_t>[]> requested_, done_;  // per vehicle
  std::atomic<std::uint64_t> pending_{0};
  std::atomic<bool> stop_{false};
  std::string gl_renderer_;
  std::thread thread_;
};

}  // namespace hilsim::runtime
