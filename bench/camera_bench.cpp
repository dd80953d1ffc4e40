// hilsim-bench-camera: frames/s of one camera rendering worlds/landing.xml
// offscreen (EGL; Mesa llvmpipe on a CPU-only machine), per resolution, with
// and without shadows and depth — render + readback, as a frame costs the
// render thread — and with a distorted lens; then what a frame costs after
// that: H.264 encoding (the video stream's own GStreamer elements, one frame
// in, its access unit out), glass to glass over loopback (frame pushed ->
// RTP/UDP -> decoded by a GStreamer receiver) and a geotagged JPEG capture.
// Prints Markdown tables (docs/performance.md).
//   hilsim-bench-camera [--seconds S]
#include <gst/app/gstappsink.h>
#include <gst/app/gstappsrc.h>
#include <gst/gst.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "math/rotation.h"
#include "render/renderer.h"
#include "runtime/image_capture.h"
#include "runtime/video_stream.h"
#include "world/world.h"

namespace {

double now_ms() {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Stats {
  double mean = 0, p50 = 0, p99 = 0, max = 0;
};
Stats stats(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  for (double x : v) s.mean += x / static_cast<double>(v.size());
  s.p50 = v[v.size() / 2];
  s.p99 = v[std::min(v.size() - 1, static_cast<std::size_t>(0.99 * static_cast<double>(v.size())))];
  s.max = v.back();
  return s;
}

GstElement* launch(const std::string& text) {
  GError* err = nullptr;
  GstElement* p = gst_parse_launch(text.c_str(), &err);
  if (!p || err) {
    std::fprintf(stderr, "bench: %s: %s\n", text.c_str(), err ? err->message : "?");
    std::exit(1);
  }
  return p;
}

void set_caps(GstElement* pipeline, int w, int h) {
  GstElement* src = gst_bin_get_by_name(GST_BIN(pipeline), "src");
  GstCaps* caps = gst_caps_new_simple("video/x-raw", "format", G_TYPE_STRING, "RGB", "width", G_TYPE_INT, w, "height",
                                      G_TYPE_INT, h, "framerate", GST_TYPE_FRACTION, 15, 1, nullptr);
  gst_app_src_set_caps(GST_APP_SRC(src), caps);
  gst_caps_unref(caps);
  gst_object_unref(src);
}

void push(GstElement* pipeline, const std::vector<std::uint8_t>& rgb, int k) {
  GstElement* src = gst_bin_get_by_name(GST_BIN(pipeline), "src");
  GstBuffer* buf = gst_buffer_new_allocate(nullptr, rgb.size(), nullptr);
  gst_buffer_fill(buf, 0, rgb.data(), rgb.size());
  GST_BUFFER_PTS(buf) = static_cast<GstClockTime>(k) * GST_SECOND / 15;
  gst_app_src_push_buffer(GST_APP_SRC(src), buf);
  gst_object_unref(src);
}

// push each frame and wait for what comes out of `sink` (an encoded access
// unit, or a decoded frame after the network): ms per frame
std::vector<double> one_in_one_out(GstElement* pipeline, GstElement* sink_pipeline,
                                   const std::vector<std::vector<std::uint8_t>>& frames, int n) {
  GstElement* sink = gst_bin_get_by_name(GST_BIN(sink_pipeline), "sink");
  std::vector<double> ms;
  for (int k = 0; k < n; ++k) {
    const double t0 = now_ms();
    push(pipeline, frames[static_cast<std::size_t>(k) % frames.size()], k);
    GstSample* s = gst_app_sink_try_pull_sample(GST_APP_SINK(sink), GST_SECOND);
    const double t1 = now_ms();
    if (!s) continue;  // lost (UDP) or held back by the encoder
    gst_sample_unref(s);
    if (k >= 10) ms.push_back(t1 - t0);  // past the encoder's start-up
  }
  gst_object_unref(sink);
  return ms;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace hilsim;
  double seconds = 2.0;
  if (argc == 3 && std::string(argv[1]) == "--seconds") seconds = std::atof(argv[2]);
  world::WorldConfig wc;
  wc.file = world::find_world_file("landing.xml", "");
  world::VehicleEntry e;
  e.name = "cam";
  e.shape = sim::load_collision_shape("x500");
  e.initial.p_ned_m = Vec3(-2, -6, -12);
  const world::World w(wc, {e});
  render::GlContext gl;
  render::SceneRenderer renderer(w, 1280, 720);
  std::printf("renderer: %s\n\n", gl.renderer_name().c_str());
  std::printf("| resolution | depth | frames/s | ms/frame |\n|---|---|---|---|\n");
  // frames/s of camera c over a slowly turning vehicle (after one frame that makes the buffers / lens map)
  auto frames_per_second = [&](const render::CameraConfig& c) {
    render::Frame f;
    sim::RigidBodyState x;
    x.p_ned_m = e.initial.p_ned_m;
    renderer.render(c, 0, 0, 0, x, f);
    int n = 0;
    const auto t0 = std::chrono::steady_clock::now();
    double el = 0;
    while (el < seconds) {
      x.q_ned_body = quat_from_euler({0.02 * std::sin(n * 0.1), 0.02 * std::cos(n * 0.1), 0.01 * n});
      renderer.render(c, 0, 0, static_cast<TimeNs>(n + 1) * 66666667, x, f);
      ++n;
      el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    return n / el;
  };
  const int sizes[][2] = {{320, 240}, {400, 300}, {640, 480}, {1280, 720}};
  for (const auto& sz : sizes) {
    for (bool depth : {false, true}) {
      render::CameraConfig c;
      c.width = sz[0];
      c.height = sz[1];
      c = render::with_fov(c, 60.0);
      c.stabilized = true;
      c.depth = depth ? render::DepthFormat::kFloat32 : render::DepthFormat::kNone;
      const double fps = frames_per_second(c);
      std::printf("| %dx%d | %s | %.1f | %.2f |\n", sz[0], sz[1], depth ? "float32" : "—", fps, 1e3 / fps);
      std::fflush(stdout);
    }
  }
  // a distorted lens: the pinhole render plus a remap
  render::CameraConfig lens = render::with_fov(render::CameraConfig{}, 60.0);
  lens.stabilized = true;
  lens.distortion = {-0.3, 0.08, 0.001, -0.002};
  const double lens_fps = frames_per_second(lens);
  std::printf("| 640x480, lens k1 -0.3 | — | %.1f | %.2f |\n", lens_fps, 1e3 / lens_fps);

  // what a frame costs after rendering, per resolution: frames of the landing world as they come
  runtime::VideoStream::init();
  std::printf(
      "\n| resolution | H.264 encode ms (mean / p99) | glass to glass ms, loopback RTP (mean / p99 / max) "
      "| JPEG capture ms (mean) |\n|---|---|---|---|\n");
  int port = 15600;
  for (const auto& sz : sizes) {
    render::CameraConfig c;
    c.width = sz[0];
    c.height = sz[1];
    c = render::with_fov(c, 60.0);
    c.stabilized = true;
    std::vector<std::vector<std::uint8_t>> frames;
    render::Frame f;
    sim::RigidBodyState x;
    x.p_ned_m = e.initial.p_ned_m;
    for (int k = 0; k < 30; ++k) {
      x.p_ned_m = e.initial.p_ned_m + Vec3(0.05 * k, 0.02 * k, 0);
      x.q_ned_body = quat_from_euler({0.0, 0.0, 0.02 * k});
      renderer.render(c, 0, 0, static_cast<TimeNs>(k) * 66666667, x, f);
      frames.push_back(f.rgb);
    }
    const int n = std::max(60, static_cast<int>(seconds * 30));
    // encode only: the stream's own encoder, into an appsink
    GstElement* enc = launch("appsrc name=src format=time ! " + runtime::VideoStream::encoder_description(2000) +
                             " ! appsink name=sink sync=false max-buffers=1000");
    set_caps(enc, sz[0], sz[1]);
    gst_element_set_state(enc, GST_STATE_PLAYING);
    const Stats se = stats(one_in_one_out(enc, enc, frames, n));
    gst_element_set_state(enc, GST_STATE_NULL);
    gst_object_unref(enc);
    // glass to glass: encoder, RTP over loopback UDP, a receiver's depayloader and decoder
    ++port;
    GstElement* rx = launch("udpsrc port=" + std::to_string(port) +
                            " caps=\"application/x-rtp,media=video,encoding-name=H264,payload=96,clock-rate=90000\""
                            " ! rtph264depay ! avdec_h264 ! appsink name=sink sync=false max-buffers=1000");
    gst_element_set_state(rx, GST_STATE_PLAYING);
    GstElement* tx = launch("appsrc name=src format=time ! " + runtime::VideoStream::encoder_description(2000) + " ! " +
                            runtime::VideoStream::payloader_description() +
                            " ! udpsink host=127.0.0.1 sync=false port=" + std::to_string(port));
    set_caps(tx, sz[0], sz[1]);
    gst_element_set_state(tx, GST_STATE_PLAYING);
    const Stats sg = stats(one_in_one_out(tx, rx, frames, n));
    gst_element_set_state(tx, GST_STATE_NULL);
    gst_element_set_state(rx, GST_STATE_NULL);
    gst_object_unref(tx);
    gst_object_unref(rx);
    // a geotagged JPEG, as MAV_CMD_IMAGE_START_CAPTURE writes it
    const std::string dir = (std::filesystem::temp_directory_path() / "hilsim-bench-capture").string();
    std::vector<double> jpeg;
    for (int k = 0; k < 20; ++k) {
      const double t0 = now_ms();
      runtime::write_geotagged_jpeg(runtime::capture_path(dir, "bench", "cam", k),
                                    frames[static_cast<std::size_t>(k)].data(), sz[0], sz[1], 90, "cam", "bench",
                                    runtime::Geotag{47.4, 8.5, 500, 0, 0, 0});
      jpeg.push_back(now_ms() - t0);
    }
    std::filesystem::remove_all(dir);
    std::printf("| %dx%d | %.2f / %.2f | %.2f / %.2f / %.2f | %.2f |\n", sz[0], sz[1], se.mean, se.p99, sg.mean, sg.p99,
                sg.max, stats(jpeg).mean);
    std::fflush(stdout);
  }
  return 0;
}
