#include "router/tlog.h"

#include <cerrno>
#include <cstring>
#include <ctime>
#include <stdexcept>

namespace hilsim::router {

TlogWriter::TlogWriter(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) throw std::runtime_error("tlog: cannot create '" + path + "': " + std::strerror(errno));
  // a large buffer: one write syscall per ~1000 frames
  std::setvbuf(file_, nullptr, _IOFBF, 256 * 1024);
}

TlogWriter::~TlogWriter() {
  if (file_) std::fclose(file_);
}

void TlogWriter::fail(int err) {
  if (error_.empty()) error_ = "tlog: writing '" + path_ + "' failed: " + std::strerror(err);
  // what was written before stays readable; nothing more is tried
  if (file_) std::fclose(file_);
  file_ = nullptr;
}

void TlogWriter::write(const mavlink::Frame& frame, std::uint64_t unix_us) {
  if (!file_) {
    ++errors_;
    return;
  }
  std::uint8_t stamp[8];
  for (int i = 0; i < 8; ++i) stamp[i] = static_cast<std::uint8_t>(unix_us >> (56 - 8 * i));
  if (std::fwrite(stamp, 1, 8, file_) != 8 || std::fwrite(frame.data(), 1, frame.size(), file_) != frame.size()) {
    ++errors_;
    fail(errno);
  } else {
    ++frames_;
  }
}

bool TlogWriter::flush() {
  if (file_ && std::fflush(file_) != 0) fail(errno);
  return !failed();
}

std::uint64_t unix_time_us() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000ull + static_cast<std::uint64_t>(ts.tv_nsec) / 1000;
}

}  // namespace hilsim::router
