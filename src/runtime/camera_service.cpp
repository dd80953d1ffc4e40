#include "runtime/camera_service.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "camera_client/frame_format.h"
#include "camera_client/shm_ring.h"
#include "camera_client/udp_frames.h"
#include "io/clock.h"
#include "render/renderer.h"
#include "runtime/image_capture.h"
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
                             std::vector<std::string> vehicle_names, double sim_rate_hz, std::size_t timing_rows)
    : world_(world),
      cameras_(std::move(cameras)),
      names_(std::move(vehicle_names)),
      sim_rate_hz_(sim_rate_hz),
      timing_rows_(timing_rows) {
  const std::size_t n = cameras_.size();
  requested_ = std::make_unique<std::atomic<std::uint64_t>[]>(n);
  done_ = std::make_unique<std::atomic<std::uint64_t>[]>(n);
  for (std::size_t v = 0; v < n; ++v) {
    queues_.push_back(std::make_unique<SpscQueue<Request>>(8));
    captured_.push_back(std::make_unique<SpscQueue<CapturedImage>>(64));
    sinks_.emplace_back();
    stats_.emplace_back();
    timing_.emplace_back(cameras_[v].size(), std::vector<FrameTiming>(timing_rows_));
    timing_next_.emplace_back(cameras_[v].size(), 0);
    in_flight_.emplace_back();
    for (std::size_t c = 0; c < cameras_[v].size(); ++c) in_flight_[v].push_back(std::make_unique<std::atomic<int>>(0));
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
                            const CameraControl* control) {
  std::uint64_t queued = 0;
  for (std::size_t c = 0; c < cameras_[v].size(); ++c) {
    if (!render::camera_due(cameras_[v][c].rate_hz, sim_rate_hz_, step)) continue;
    Request r;
    r.camera = static_cast<std::uint16_t>(c);
    r.t_ns = t_ns;
    r.queued_ns = io::monotonic_now_ns();
    r.x = x;
    if (control) {
      const CameraControl& k = control[c];
      r.gimbal = std::isfinite(k.gimbal_rpy_deg.x());
      if (r.gimbal) r.gimbal_rpy_deg = k.gimbal_rpy_deg;
      r.video = k.video;
      r.capture_index = k.capture_index;
      r.capture_where = k.capture_where;
      r.capture_rel_alt_m = k.capture_rel_alt_m;
    }
    // real time: at most kMaxInFlight frames of a camera queued or being rendered;
    // a renderer that falls behind drops ticks rather than letting latency grow
    std::atomic<int>& in_flight = *in_flight_[v][c];
    if (!wait && in_flight.load(std::memory_order_acquire) >= kMaxInFlight) {
      ++stats_[v][c]->dropped;
      continue;
    }
    in_flight.fetch_add(1, std::memory_order_acq_rel);
    if (!queues_[v]->push(r)) {
      in_flight.fetch_sub(1, std::memory_order_acq_rel);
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

void CameraService::write_timing_csv(const std::string& dir) {
  // the render thread finishes what is queued; its writes are seen after the acquire
  for (std::size_t v = 0; v < cameras_.size(); ++v)
    for (std::uint64_t d = done_[v].load(std::memory_order_acquire); d < requested_[v].load(); d = done_[v].load())
      done_[v].wait(d);
  for (std::size_t v = 0; v < cameras_.size(); ++v)
    for (std::size_t c = 0; c < cameras_[v].size(); ++c) {
      const std::string path = dir + "/camera_" + names_[v] + "_" + cameras_[v][c].name + ".csv";
      std::FILE* out = std::fopen(path.c_str(), "w");
      if (!out) throw std::runtime_error("timing log: cannot write " + path + ": " + std::strerror(errno));
      std::fprintf(out,
                   "frame_id,sim_time_us,width,height,t_step_ns,t_render_start_ns,t_render_end_ns,t_published_ns\n");
      const std::uint64_t n = timing_next_[v][c];
      const std::uint64_t first = n > timing_rows_ ? n - timing_rows_ : 0;
      for (std::uint64_t k = first; k < n; ++k) {
        const FrameTiming& t = timing_[v][c][k % timing_rows_];
        std::fprintf(out, "%llu,%lld,%d,%d,%lld,%lld,%lld,%lld\n", static_cast<unsigned long long>(t.frame_id),
                     static_cast<long long>(t.sim_time_ns / 1000), cameras_[v][c].width, cameras_[v][c].height,
                     static_cast<long long>(t.step_ns), static_cast<long long>(t.render_start_ns),
                     static_cast<long long>(t.render_end_ns), static_cast<long long>(t.published_ns));
      }
      if (std::fclose(out) != 0) throw std::runtime_error("timing log: cannot write " + path);
    }
}

void CameraService::capture(std::size_t v, const Request& r, const render::Frame& f, const render::CameraConfig& c) {
  CapturedImage out;
  out.camera = r.camera;
  out.index = r.capture_index;
  out.sim_time_ns = f.sim_time_ns;
  out.utc_us = camera::wall_clock_ns() / 1000;
  out.where = r.capture_where;
  out.rel_alt_m = r.capture_rel_alt_m;
  out.q_ned_cam = f.camera_q_ned_cam;
  CameraStats& st = *stats_[v][r.camera];
  std::error_code ec;
  const std::string path =
      std::filesystem::absolute(capture_path(c.capture_dir, names_[v], c.name, r.capture_index), ec).string();
  // the heading the image looks at: the optical axis, or the image's top when looking straight down
  const Mat3 R = f.camera_q_ned_cam.toRotationMatrix();
  const Vec3 look = std::abs(R(2, 0)) < 0.99 ? Vec3(R.col(0)) : Vec3(-R.col(2));
  Geotag tag;
  tag.lat_deg = r.capture_where.lat_deg;
  tag.lon_deg = r.capture_where.lon_deg;
  tag.alt_amsl_m = r.capture_where.alt_m;
  tag.heading_deg = std::atan2(look.y(), look.x()) * 180.0 / M_PI;
  tag.sim_time_ns = f.sim_time_ns;
  tag.utc_us = out.utc_us;
  char description[160];
  std::snprintf(description, sizeof description, "%s/%s image %d at sim time %.6f s", names_[v].c_str(), c.name.c_str(),
                r.capture_index, static_cast<double>(f.sim_time_ns) * 1e-9);
  try {
    write_geotagged_jpeg(path, f.rgb.data(), f.width, f.height, c.jpeg_quality, c.name, description, tag);
    out.ok = true;
    ++st.images;
    const std::string url = "file://" + path;
    std::memcpy(out.url.data(), url.data(), std::min(url.size(), out.url.size() - 1));
  } catch (const CaptureError& e) {
    ++st.image_failures;
    std::fprintf(stderr, "hilsim: %s\n", e.what());
  }
  // the vehicle's thread reads these at its next step; 64 unread means it is gone
  if (!captured_[v]->push(out)) ++st.image_failures;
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
        const TimeNs render_start_ns = io::monotonic_now_ns();
        renderer->render(c, r.camera, v, r.t_ns, r.x, s.frame);
        const TimeNs render_end_ns = io::monotonic_now_ns();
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
        for (std::size_t k = 0; k < 4; ++k) h.distortion[k] = static_cast<float>(f.distortion[k]);
        h.vehicle_p_ned_m = {f.vehicle_p_ned_m.x(), f.vehicle_p_ned_m.y(), f.vehicle_p_ned_m.z()};
        h.vehicle_q = {f.vehicle_q_ned_body.w(), f.vehicle_q_ned_body.x(), f.vehicle_q_ned_body.y(),
                       f.vehicle_q_ned_body.z()};
        h.camera_p_ned_m = {f.camera_p_ned_m.x(), f.camera_p_ned_m.y(), f.camera_p_ned_m.z()};
        h.camera_q = {f.camera_q_ned_cam.w(), f.camera_q_ned_cam.x(), f.camera_q_ned_cam.y(), f.camera_q_ned_cam.z()};
        h.name = c.name;
        if (s.shm) s.shm->write(h, f.rgb.data());
        if (s.udp) s.udp->send(h, f.rgb.data());
        const TimeNs published_ns = io::monotonic_now_ns();
        if (timing_rows_ > 0) {
          timing_[v][r.camera][timing_next_[v][r.camera]++ % timing_rows_] =
              FrameTiming{f.frame_id, f.sim_time_ns, r.queued_ns, render_start_ns, render_end_ns, published_ns};
        }
        if (s.video && r.video) s.video->push(f.rgb.data(), f.sim_time_ns);
        if (r.capture_index >= 0) capture(v, r, f, c);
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
        in_flight_[v][r.camera]->fetch_sub(1, std::memory_order_acq_rel);
        done_[v].fetch_add(1, std::memory_order_release);
        done_[v].notify_all();
      }
    }
    if (!any) pending_.wait(gen, std::memory_order_acquire);
  }
}

}  // namespace hilsim::runtime
