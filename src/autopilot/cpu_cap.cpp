#include "autopilot/cpu_cap.h"

#include <time.h>

#include <cerrno>
#include <cmath>
#include <stdexcept>
#include <string>

#include "io/clock.h"

namespace hilsim::autopilot {

CpuCap::CpuCap(double percent, TimeNs spin_ns) : percent_(percent), spin_ns_(spin_ns) {
  if (!(percent > 0.0 && percent <= 100.0)) {
    throw std::invalid_argument("--cpu-cap: " + std::to_string(percent) + " is not a percentage in (0, 100]");
  }
}

TimeNs CpuCap::extra_ns(TimeNs compute_ns) const {
  if (!enabled() || compute_ns <= 0) return 0;
  return static_cast<TimeNs>(std::llround(static_cast<double>(compute_ns) * (100.0 / percent_ - 1.0)));
}

bool CpuCap::overruns(TimeNs compute_ns, TimeNs period_ns) const {
  return period_ns > 0 && compute_ns + extra_ns(compute_ns) > period_ns;
}

void CpuCap::wait_until(TimeNs deadline_ns) const {
  // sleep the bulk, spin the rest
  const TimeNs sleep_until = deadline_ns - spin_ns_;
  if (sleep_until > io::monotonic_now_ns()) {
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(sleep_until / kNsPerS);
    ts.tv_nsec = static_cast<long>(sleep_until % kNsPerS);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {}
  }
  while (io::monotonic_now_ns() < deadline_ns) {}
}

}  // namespace hilsim::autopilot
