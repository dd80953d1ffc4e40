#include "runtime/video_stream.h"

#include <gst/app/gstappsrc.h>
#include <gst/gst.h>

#include <cmath>
#include <cstring>
#include <mutex>
#include <stdexcept>

namespace hilsim::runtime {
namespace {

void init_gstreamer() {
  static std::once_flag once;
  std::call_once(once, [] { gst_init(nullptr, nullptr); });
}

}  // namespace

std::string VideoStream::encoder_description(int bitrate_kbps) {
  return "videoconvert ! x264enc tune=zerolatency speed-preset=ultrafast key-int-max=15 bitrate=" +
         std::to_string(bitrate_kbps);
}

std::string VideoStream::payloader_description() { return "rtph264pay config-interval=1 pt=96"; }

void VideoStream::init() { init_gstreamer(); }

VideoStream::VideoStream(const std::string& host, std::uint16_t port, int width, int height, double rate_hz,
                         int bitrate_kbps)
    : bytes_(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3) {
  init_gstreamer();
  const std::string text = "appsrc name=src is-live=true format=time max-buffers=2 leaky-type=downstream ! " +
                           encoder_description(bitrate_kbps) + " ! " + payloader_description() +
                           " ! udpsink host=" + host + " port=" + std::to_string(port) + " sync=false";
  GError* err = nullptr;
  GstElement* p = gst_parse_launch(text.c_str(), &err);
  if (!p || err) {
    const std::string why = err ? err->message : "unknown";
    if (err) g_error_free(err);
    if (p) gst_object_unref(p);
    throw std::runtime_error("video: cannot build the GStreamer pipeline (" + why +
                             "; install gstreamer1.0-plugins-base, -good and -ugly for x264enc)");
  }
  GstElement* src = gst_bin_get_by_name(GST_BIN(p), "src");
  const int fps_n = static_cast<int>(std::lround(rate_hz * 1000.0));
  GstCaps* caps =
      gst_caps_new_simple("video/x-raw", "format", G_TYPE_STRING, "RGB", "width", G_TYPE_INT, width, "height",
                          G_TYPE_INT, height, "framerate", GST_TYPE_FRACTION, fps_n, 1000, nullptr);
  gst_app_src_set_caps(GST_APP_SRC(src), caps);
  gst_caps_unref(caps);
  if (gst_element_set_state(p, GST_STATE_PLAYING) == GST_STATE_CHANGE_FAILURE) {
    gst_object_unref(src);
    gst_object_unref(p);
    throw std::runtime_error("video: the GStreamer pipeline to " + host + ":" + std::to_string(port) +
                             " does not start");
  }
  pipeline_ = p;
  appsrc_ = src;
}

VideoStream::~VideoStream() {
  if (appsrc_) {
    gst_app_src_end_of_stream(GST_APP_SRC(static_cast<GstElement*>(appsrc_)));
    gst_object_unref(static_cast<GstElement*>(appsrc_));
  }
  if (pipeline_) {
    gst_element_set_state(static_cast<GstElement*>(pipeline_), GST_STATE_NULL);
    gst_object_unref(static_cast<GstElement*>(pipeline_));
  }
}

bool VideoStream::push(const std::uint8_t* rgb, TimeNs sim_time_ns) {
  GstBuffer* buf = gst_buffer_new_allocate(nullptr, bytes_, nullptr);
  GstMapInfo map;
  if (!gst_buffer_map(buf, &map, GST_MAP_WRITE)) {
    gst_buffer_unref(buf);
    return false;
  }
  std::memcpy(map.data, rgb, bytes_);
  gst_buffer_unmap(buf, &map);
  if (first_ns_ < 0) first_ns_ = sim_time_ns;
  GST_BUFFER_PTS(buf) = static_cast<GstClockTime>(sim_time_ns - first_ns_);
  const bool ok = gst_app_src_push_buffer(GST_APP_SRC(static_cast<GstElement*>(appsrc_)), buf) == GST_FLOW_OK;
  if (ok) ++frames_;
  return ok;
}

}  // namespace hilsim::runtime
