#pragma once
// Telemetry log in QGroundControl's .tlog format: for every frame, an
// 8-byte big-endian timestamp (microseconds since the Unix epoch) followed
// by the raw frame bytes. QGroundControl and MAVProxy replay these files.
//
// A write that fails (a full disk, a removed device) stops the log for good:
// failed() turns true and error() says why, once, for the owner to report;
// every frame after it is counted in errors(), the frames before it stay in
// the file, readable.
//
// Thread safety: none; the router's thread.

#include <cstdint>
#include <cstdio>
#include <string>

#include "mavlink/frame.h"

namespace hilsim::router {

class TlogWriter {
 public:
  // throws std::runtime_error naming the file when it cannot be created
  explicit TlogWriter(const std::string& path);
  ~TlogWriter();
  TlogWriter(const TlogWriter&) = delete;
  TlogWriter& operator=(const TlogWriter&) = delete;

  void write(const mavlink::Frame& frame, std::uint64_t unix_time_us);
  // false when it failed (now or before)
  bool flush();
  std::uint64_t frames() const { return frames_; }
  std::uint64_t errors() const { return errors_; }
  bool failed() const { return !error_.empty(); }
  // "tlog: writing 'x.tlog' failed: No space left on device"
  const std::string& error() const { return error_; }

 private:
  void fail(int err);

  std::string path_;
  std::FILE* file_ = nullptr;
  std::uint64_t frames_ = 0, errors_ = 0;
  std::string error_;
};

// the current wall-clock time in microseconds (the tlog's time base)
std::uint64_t unix_time_us();

}  // namespace hilsim::router
