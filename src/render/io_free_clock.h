#pragma once
// The renderer times itself (Frame::render_ns, a statistic, never a
// decision): a monotonic clock read kept in this one place.
#include <time.h>

#include "common/time.h"

namespace hilsim::render {
inline TimeNs render_clock_ns() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<TimeNs>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}
}  // namespace hilsim::render
