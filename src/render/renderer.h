#pragma once
// Offscreen rendering of the synthetic world with MuJoCo's renderer (mjr_*)
// in an OpenGL context from EGL: surfaceless Mesa (llvmpipe) on a CPU-only
// machine, the GPU where the EGL driver offers one. No display is needed.
//
// A SceneRenderer has its own copy of the world's model (so its offscreen
// buffer can be sized for its cameras) and its own mjData: it poses every
// vehicle (the camera's own from the exact state it is given, the others
// from the world's pose board) and every object at the frame's sim time,
// then renders the camera's view: its pose from the vehicle and the mount
// or gimbal, its frustum from the intrinsics (render/camera_model.h).
// Pixels come back top row first (MuJoCo reads bottom-up); depth is turned
// from the depth buffer into metres along the optical axis.
//
// Thread safety: a GlContext is current on the thread that made it
// current; a SceneRenderer must be built and used on that thread.

#include <array>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/time.h"
#include "render/camera_model.h"
#include "sim/vehicle_state.h"
#include "world/world.h"

struct mjModel_;
struct mjData_;

namespace hilsim::render {

class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// one rendered image and where and when it was seen from
struct Frame {
  std::uint64_t frame_id = 0;
  TimeNs sim_time_ns = 0;
  std::uint16_t camera = 0, vehicle = 0;
  Vec3 vehicle_p_ned_m = Vec3::Zero();
  Quat vehicle_q_ned_body = Quat::Identity();
  Vec3 camera_p_ned_m = Vec3::Zero();
  Quat camera_q_ned_cam = Quat::Identity();
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  std::array<double, 4> distortion{};  // the camera's lens, k1 k2 p1 p2 (the image is distorted with it)
  std::vector<std::uint8_t> rgb;  // width * height * 3, top row first
  std::vector<float> depth_m;  // width * height along the optical axis (when the camera has depth); far: +inf
  TimeNs render_ns = 0;  // wall time the render took
};

class GlContext {
 public:
  // an EGL context made current on the calling thread; throws RenderError
  // saying what is missing (no EGL display, no desktop OpenGL)
  GlContext();
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;
  const std::string& renderer_name() const { return renderer_; }

 private:
  void* display_ = nullptr;
  void* context_ = nullptr;
  std::string renderer_;
};

class SceneRenderer {
 public:
  // with a GlContext current on this thread; max_width/height: the largest camera
  SceneRenderer(const world::World& world, int max_width, int max_height);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  // the view of `camera` on `vehicle` at state x, sim time t; fills `out`
  // (its buffers are reused: no allocation once they have their size)
  void render(const CameraConfig& camera, std::uint16_t camera_index, std::size_t vehicle, TimeNs t_ns,
              const sim::RigidBodyState& x, Frame& out);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hilsim::render
