#include "runtime/camera_service.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "camera_client/frame_format.h"
#include "camera_client/shm_ring.h"
#include "camera_client/udp_frames.h"
#include "io/clock.h"
#include "render/renderer.h"
#include "runtime/realtime.h"
#include "runtime/video_stream.h"

namespace hilsim::runtime {

struct CameraService::Sink {
  std::unique_ptr<camera::ShmFrameWriter> shm, shm_depth;
  std::unique_ptr<camera::UdpFrameSender> udp;
  std::unique_ptr<VideoStream> video;
  render::CameraConfig config;  // this frame's (a commanded gimbal changes it)
  render::Frame frame;
  std::vector<std::uint8_t> depth_bytes;
};

std::string CameraService::shm_name(const std::string& vehicle, const std::string& camera, bool depth) {
  return "/hilsim-" + vehicle + "-" + camera + (depth ? "-depth" : "");
}

CameraService::CameraService(const world::World& world, std::vector<std::vector<render::CameraConfig>> cameras,
                             std::vector<std::string> vehicle_names, double sim_rate_hz)
    : world_(world), cameras_(std::move(cameras)), names_(std::move(vehicle_names)), sim_rate_hz_(sim_rate_hz) {
  const std::size_t n = cameras_.size();
  requested_ = std::make_unique<std::atomic<std::uint64_t>[]>(n);
  done_ = std::make_unique<std::atomic<std::uint64_t>[]>(n);
  for (std::size_t v = 0; v < n; ++v) {
    queues_.push_back(std::make_unique<SpscQueue<Request>>(8));
    sinks_.emplace_back();
    stats_.emplace_back();
    for (const render::CameraConfig& c : cameras_[v]) {
      auto s = std::make_unique<Sink>();
      const std::size_t px = static_cast<std::size_t>(c.width) * static_cast<std::size_t>(c.height);
      if (c.shm) {
        s->shm = std::make_unique<camera::ShmFrameWriter>(shm_name(names_[v], c.name), px * 3);
        if (c.depth != render::DepthFormat::kNone)
          s->shm_depth = std::make_unique<camera::ShmFrameWriter>(shm_name(names_[v], c.name, true), px * 4);
      }
      if (!c.udp.empty()) {
        const auto colon = c.udp.rfind(':');
        s->udp = std::make_unique<camera::UdpFrameSender>(
            c.udp.substr(0, colon), static_cast<std::uint16_t>(std::stoi(c.udp.substr(colon + 1))));
      }
      if (!c.video.empty()) {
        const auto colon = c.video.rfind(':');
        s->video = std::make_unique<VideoStream>(c.video.substr(0, colon),
                                                 static_cast<std::uint16_t>(std::stoi(c.video.substr(colon + 1))),
                                                 c.width, c.height, c.rate_hz, c.video_bitrate_kbps);
      }
      sinks_[v].push_back(std::move(s));
      stats_[v].push_back(std::make_unique<CameraStats>());
    }
  }
  std::atomic<int> ready{0};
  std::string error;
  thread_ = std::thread([this, &ready, &error] { run(&ready, &error); });
  while (ready.load() == 0) ready.wait(0);
  if (ready.load() < 0) {
    thread_.join();
    throw render::RenderError(error);
  }
}

CameraService::~CameraService() {
  stop_.store(true);
  pending_.fetch_add(1);
  pending_.notify_all();
  if (thread_.joinable()) thread_.join();
}

const CameraStats& CameraService::stats(std::size_t vehicle, std::size_t camera) const {
  return *stats_[vehicle][camera];
}

void CameraService::on_step(std::size_t v, std::uint64_t step, TimeNs t_ns, const sim::RigidBodyState& x, bool wait,
                            const Vec3* gimbal_rpy_deg) {
  std::uint64_t queued = 0;
  for (std::size_t c = 0; c < cameras_[v].size(); ++c) {
    if (!render::camera_due(cameras_[v][c].rate_hz, sim_rate_hz_, step)) continue;
    Request r;
    r.camera = static_cast<std::uint16_t>(c);
    r.t_ns = t_ns;
    r.queued_ns = io::monotonic_now_ns();
    r.x = x;
    r.gimbal = gimbal_rpy_deg && std::isfinite(gimbal_rpy_deg[c].x());
    if (r.gimbal) r.gimbal_rpy_deg = gimbal_rpy_deg[c];
    if (!queues_[v]->push(r)) {
      ++stats_[v][c]->dropped;  // the renderer is behind: this tick's frame is not made
      continue;
    }
    ++queued;
  }
  if (queued == 0) return;
  const std::uint64_t target = requested_[v].fetch_add(queued) + queued;
  pending_.fetch_add(1, std::memory_order_release);
  pending_.notify_one();
  if (!wait) return;
  // synchronous camera: this vehicle's sim waits for its frames
  for (std::uint64_t d = done_[v].load(std::memory_order_acquire); d < target; d = done_[v].load()) done_[v].wait(d);
}

void CameraService::run(std::atomic<int>* ready, std::string* error) {
  configure_current_thread(ThreadRole::kSyntheticEnvironment, "hilsim-render", false);
  std::unique_ptr<render::GlContext> gl;
  std::unique_ptr<render::SceneRenderer> renderer;
  try {
    int w = 16, h = 16;
    for (const auto& list : cameras_)
      for (const auto& c : list) w = std::max(w, c.width), h = std::max(h, c.height);
    gl = std::make_unique<render::GlContext>();
    gl_renderer_ = gl->renderer_name();
    renderer = std::make_unique<render::SceneRenderer>(world_, w, h);
  } catch (const std::exception& e) {
    *error = std::string("cameras: ") + e.what();
    ready->store(-1);
    ready->notify_all();
    return;
  }
  ready->store(1);
  ready->notify_all();
  Request r;
  while (!stop_.load(std::memory_order_acquire)) {
    const std::uint64_t gen = pending_.load(std::memory_order_acquire);
    bool any = false;
    for (std::size_t v = 0; v < queues_.size(); ++v) {
      while (queues_[v]->try_pop(r)) {
        any = true;
        const render::CameraConfig& configured = cameras_[v][r.camera];
        Sink& s = *sinks_[v][r.camera];
        render::CameraConfig& c = s.config;
        c = configured;
        if (r.gimbal) {
          // a commanded gimbal holds its angles in the Earth frame
          c.stabilized = true;
          c.gimbal_rpy_deg = r.gimbal_rpy_deg;
        }
        renderer->render(c, r.camera, v, r.t_ns, r.x, s.frame);
        const render::Frame& f = s.frame;
        camera::FrameHeader h;
        h.format = camera::PixelFormat::kRgb8;
        h.vehicle = static_cast<std::uint16_t>(v);
        h.camera = r.camera;
        h.width = static_cast<std::uint32_t>(f.width);
        h.height = static_cast<std::uint32_t>(f.height);
        h.stride = h.width * 3;
        h.payload_bytes = h.stride * h.height;
        h.frame_id = f.frame_id;
        h.sim_time_ns = f.sim_time_ns;
        h.wall_time_ns = camera::wall_clock_ns();
        h.intrinsics = {f.fx, f.fy, f.cx, f.cy};
        h.vehicle_p_ned_m = {f.vehicle_p_ned_m.x(), f.vehicle_p_ned_m.y(), f.vehicle_p_ned_m.z()};
        h.vehicle_q = {f.vehicle_q_ned_body.w(), f.vehicle_q_ned_body.x(), f.vehicle_q_ned_body.y(),
                       f.vehicle_q_ned_body.z()};
        h.camera_p_ned_m = {f.camera_p_ned_m.x(), f.camera_p_ned_m.y(), f.camera_p_ned_m.z()};
        h.camera_q = {f.camera_q_ned_cam.w(), f.camera_q_ned_cam.x(), f.camera_q_ned_cam.y(), f.camera_q_ned_cam.z()};
        h.name = c.name;
        if (s.shm) s.shm->write(h, f.rgb.data());
        if (s.udp) s.udp->send(h, f.rgb.data());
        if (s.video) s.video->push(f.rgb.data(), f.sim_time_ns);
        if (s.shm_depth && !f.depth_m.empty()) {
          camera::FrameHeader d = h;
          if (c.depth == render::DepthFormat::kFloat32) {
            d.format = camera::PixelFormat::kDepthF32;
            d.stride = d.width * 4;
            d.payload_bytes = d.stride * d.height;
            s.depth_bytes.resize(d.payload_bytes);
            std::memcpy(s.depth_bytes.data(), f.depth_m.data(), d.payload_bytes);
          } else {
            d.format = camera::PixelFormat::kDepthU16Mm;
            d.stride = d.width * 2;
            d.payload_bytes = d.stride * d.height;
            s.depth_bytes.resize(d.payload_bytes);
            for (std::size_t i = 0; i < f.depth_m.size(); ++i) {
              const float m = f.depth_m[i];
              const std::uint16_t mm =
                  std::isfinite(m) ? static_cast<std::uint16_t>(std::min(65535.0f, std::round(m * 1000.0f))) : 0;
              std::memcpy(s.depth_bytes.data() + 2 * i, &mm, 2);
            }
          }
          s.shm_depth->write(d, s.depth_bytes.data());
        }
        CameraStats& st = *stats_[v][r.camera];
        ++st.frames;
        st.render_ns_total += static_cast<std::uint64_t>(f.render_ns);
        if (static_cast<std::uint64_t>(f.render_ns) > st.render_ns_max)
          st.render_ns_max = static_cast<std::uint64_t>(f.render_ns);
        const std::uint64_t lat = static_cast<std::uint64_t>(io::monotonic_now_ns() - r.queued_ns);
        st.latency_ns_total += lat;
        if (lat > st.latency_ns_max) st.latency_ns_max = lat;
        done_[v].fetch_add(1, std::memory_order_release);
        done_[v].notify_all();
      }
    }
    if (!any) pending_.wait(gen, std::memory_order_acquire);
  }
}

}  // namespace hilsim::runtime
