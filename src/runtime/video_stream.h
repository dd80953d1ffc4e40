#pragma once
// RTP/H.264 video of a camera for ground stations (QGroundControl shows a
// UDP 5600 stream as it shows a real drone's), encoded with GStreamer:
//   appsrc (RGB) ! videoconvert ! x264enc tune=zerolatency speed-preset=ultrafast
//     ! rtph264pay config-interval=1 pt=96 ! udpsink host=H port=P sync=false
// The frame's sim time is its timestamp. push() never blocks the render
// thread: the source keeps at most two frames and drops the oldest.
//
// Thread safety: push() from one thread (the render thread).

#include <cstdint>
#include <memory>
#include <string>

#include "common/time.h"

namespace hilsim::runtime {

class VideoStream {
 public:
  // throws std::runtime_error naming what is missing (a GStreamer element, the address)
  VideoStream(const std::string& host, std::uint16_t port, int width, int height, double rate_hz, int bitrate_kbps);
  ~VideoStream();
  VideoStream(const VideoStream&) = delete;
  VideoStream& operator=(const VideoStream&) = delete;
  // one RGB frame (width * height * 3, top row first); false when GStreamer refused it
  bool push(const std::uint8_t* rgb, TimeNs sim_time_ns);
  std::uint64_t frames() const { return frames_; }
  // the pipeline's parts, for benchmarks that time them: RGB -> H.264, H.264 -> RTP
  static std::string encoder_description(int bitrate_kbps);
  static std::string payloader_description();
  static void init();  // gst_init once per process

 private:
  void* pipeline_ = nullptr;
  void* appsrc_ = nullptr;
  std::size_t bytes_ = 0;
  std::uint64_t frames_ = 0;
  TimeNs first_ns_ = -1;
};

}  // namespace hilsim::runtime
