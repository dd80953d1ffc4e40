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
//   real time  it never waits: a request finds the queue full only when the
//              renderer is behind, and is then dropped (counted).
//
// Thread safety: on_step() from each vehicle's own thread (one per vehicle);
// stats() from any thread (relaxed counters).

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "common/relaxed_counter.h"
#include "common/spsc_queue.h"
#include "render/camera_model.h"
#include "sim/vehicle_state.h"
#include "world/world.h"

namespace hilsim::camera {
class ShmFrameWriter;
class UdpFrameSender;
}  // namespace hilsim::camera

namespace hilsim::runtime {

struct CameraStats {
  RelaxedCounter frames, dropped, render_ns_total, render_ns_max, latency_ns_total, latency_ns_max;
};

class CameraService {
 public:
  // cameras[v]: vehicle v's cameras; starts the render thread, which makes
  // its GL context; throws render::RenderError (no EGL) or std::runtime_error
  CameraService(const world::World& world, std::vector<std::vector<render::CameraConfig>> cameras,
                std::vector<std::string> vehicle_names, double sim_rate_hz);
  ~CameraService();
  CameraService(const CameraService&) = delete;
  CameraService& operator=(const CameraService&) = delete;

  // after vehicle v's step k (state x at t); with wait, returns when the frames are out.
  // gimbal_rpy_deg (optional, one per camera, NaN x = none): commanded gimbal
  // angles (a stabilized gimbal at that roll/pitch/relative yaw) for this frame
  void on_step(std::size_t vehicle, std::uint64_t step, TimeNs t_ns, const sim::RigidBodyState& x, bool wait,
               const Vec3* gimbal_rpy_deg = nullptr);
  bool any(std::size_t vehicle) const { return !cameras_[vehicle].empty(); }
  const CameraStats& stats(std::size_t vehicle, std::size_t camera) const;
  const std::vector<render::CameraConfig>& cameras(std::size_t vehicle) const { return cameras_[vehicle]; }
  const std::string& gl_renderer() const { return gl_renderer_; }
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
  };
  struct Sink;
  void run(std::atomic<int>* ready, std::string* error);

  const world::World& world_;
  std::vector<std::vector<render::CameraConfig>> cameras_;
  std::vector<std::string> names_;
  double sim_rate_hz_;
  std::vector<std::unique_ptr<SpscQueue<Request>>> queues_;  // per vehicle
  std::vector<std::vector<std::unique_ptr<Sink>>> sinks_;  // [vehicle][camera]
  std::vector<std::vector<std::unique_ptr<CameraStats>>> stats_;
  std::unique_ptr<std::atomic<std::uint64_t>[]> requested_, done_;  // per vehicle
  std::atomic<std::uint64_t> pending_{0};
  std::atomic<bool> stop_{false};
  std::string gl_renderer_;
  std::thread thread_;
};

}  // namespace hilsim::runtime
