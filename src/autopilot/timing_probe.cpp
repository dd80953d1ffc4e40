#include "autopilot/timing_probe.h"

#include <cerrno>
#include <cinttypes>
#include <chrono>
#include <cstring>
#include <stdexcept>

#include "io/clock.h"

namespace hilsim::autopilot {

std::string TimingProbe::csv_path(const std::string& dir, const std::string& name) {
  std::string p = dir;
  if (!p.empty() && p.back() != '/') p += '/';
  return p + "board_" + name + ".csv";
}

namespace {

std::size_t queue_capacity(std::size_t rows) {
  std::size_t c = 2;
  while (c < rows) c <<= 1;
  return c;
}

}  // namespace

TimingProbe::TimingProbe(const std::string& path, std::size_t capacity, Clock clock)
    : path_(path), clock_(clock != nullptr ? clock : &io::monotonic_now_ns), queue_(queue_capacity(capacity)) {
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) {
    throw std::runtime_error("timing probe: cannot create '" + path + "': " + std::strerror(errno));
  }
  if (std::fputs("k,t_sns_ns,t_c_ns,t_cs_ns\n", file_) < 0) write_errors_.fetch_add(1, std::memory_order_relaxed);
  std::fflush(file_);
  writer_ = std::thread([this] {
    while (!stop_.load(std::memory_order_acquire)) {
      drain();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    drain();
  });
}

TimingProbe::~TimingProbe() {
  stop_.store(true, std::memory_order_release);
  writer_.join();
  std::fclose(file_);
}

void TimingProbe::record(TimeNs t_sns_ns, TimeNs t_c_ns, TimeNs t_cs_ns) {
  const std::uint64_t k = next_k_.load(std::memory_order_relaxed);
  if (!queue_.push(Row{k, t_sns_ns, t_c_ns, t_cs_ns})) dropped_.fetch_add(1, std::memory_order_relaxed);
  next_k_.store(k + 1, std::memory_order_relaxed);
}

void TimingProbe::drain() {
  std::uint64_t n = 0;
  Row r;
  while (queue_.try_pop(r)) {
    if (std::fprintf(file_, "%" PRIu64 ",%" PRId64 ",%" PRId64 ",%" PRId64 "\n", r.k, r.t_sns_ns, r.t_c_ns, r.t_cs_ns) <
        0) {
      write_errors_.fetch_add(1, std::memory_order_relaxed);
    }
    ++n;
  }
  if (n == 0) return;
  if (std::fflush(file_) != 0) write_errors_.fetch_add(1, std::memory_order_relaxed);
  written_.fetch_add(n, std::memory_order_release);
}

void TimingProbe::flush() {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (buffered() > 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

}  // namespace hilsim::autopilot
