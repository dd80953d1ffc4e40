#include "router/link_impairment.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace hilsim::router {
namespace {

TimeNs ms_to_ns(double ms) { return static_cast<TimeNs>(std::llround(ms * 1e6)); }

bool heap_later(const auto& a, const auto& b) { return a.due_ns != b.due_ns ? a.due_ns > b.due_ns : a.order > b.order; }

}  // namespace

std::string ImpairmentConfig::describe() const {
  std::string s;
  char part[80];
  auto add = [&](const char* text) { s += (s.empty() ? "" : ", ") + std::string(text); };
  if (loss_pct > 0) std::snprintf(part, sizeof part, "loss %.3g %%", loss_pct), add(part);
  if (jitter_ms > 0)
    std::snprintf(part, sizeof part, "latency %.3g ms + 0..%.3g ms", latency_ms, jitter_ms), add(part);
  else if (latency_ms > 0)
    std::snprintf(part, sizeof part, "latency %.3g ms", latency_ms), add(part);
  if (duplicate_pct > 0) std::snprintf(part, sizeof part, "duplicates %.3g %%", duplicate_pct), add(part);
  if (reorder_pct > 0) std::snprintf(part, sizeof part, "reordered %.3g %%", reorder_pct), add(part);
  if (rate_kbps > 0) std::snprintf(part, sizeof part, "%.4g kbit/s", rate_kbps), add(part);
  return s.empty() ? "none" : s;
}

LinkImpairment::LinkImpairment(const ImpairmentConfig& config)
    : config_(config), state_(config.seed * 0x9E3779B97F4A7C15ull + 0x2545F4914F6CDD1Dull) {}

double LinkImpairment::uniform() {
  // splitmix64: fixed arithmetic, so a seed means the same losses everywhere
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

int LinkImpairment::admit(TimeNs now_ns, std::size_t bytes, std::size_t in_flight, std::array<TimeNs, 2>& release_ns) {
  ++counters_.frames;
  // the draws are made whether or not they matter, so one setting does not shift another's sequence
  const double u_loss = uniform(), u_jitter = uniform(), u_reorder = uniform(), u_dup = uniform(), u_dup_t = uniform();
  if (u_loss * 100.0 < config_.loss_pct) {
    ++counters_.lost;
    return 0;
  }
  if (in_flight >= config_.max_queue_frames) {
    ++counters_.overflow;
    return 0;
  }
  TimeNs t = now_ns;
  if (config_.rate_kbps > 0) {
    // on the wire after what is ahead of it, for its own length
    const TimeNs busy =
        static_cast<TimeNs>(std::llround(static_cast<double>(bytes) * 8.0 / (config_.rate_kbps * 1e3) * 1e9));
    link_free_ns_ = std::max(link_free_ns_, now_ns) + busy;
    t = link_free_ns_;
  }
  t += ms_to_ns(config_.latency_ms + u_jitter * config_.jitter_ms);
  if (u_reorder * 100.0 < config_.reorder_pct) {
    ++counters_.reordered;
    t = std::max(t, last_release_ns_) + ms_to_ns(config_.jitter_ms + 10.0);  // later frames pass it
  } else {
    t = std::max(t, last_release_ns_);  // in order
    last_release_ns_ = t;
  }
  release_ns[0] = t;
  if (u_dup * 100.0 < config_.duplicate_pct && in_flight + 1 < config_.max_queue_frames) {
    ++counters_.duplicated;
    release_ns[1] = t + ms_to_ns(u_dup_t);
    return 2;
  }
  return 1;
}

std::string ImpairedPath::summary(const char* way) const {
  const ImpairmentCounters& k = counters();
  char line[320];
  std::snprintf(line, sizeof line,
                "impaired %s (%s): %llu frames, lost %llu, overflow %llu, duplicated %llu, reordered %llu, delivered "
                "%llu",
                way, config().describe().c_str(), static_cast<unsigned long long>(k.frames),
                static_cast<unsigned long long>(k.lost), static_cast<unsigned long long>(k.overflow),
                static_cast<unsigned long long>(k.duplicated), static_cast<unsigned long long>(k.reordered),
                static_cast<unsigned long long>(k.delivered));
  return line;
}

ImpairedPath::ImpairedPath(io::Reactor& reactor, const ImpairmentConfig& config, Sink sink)
    : reactor_(reactor), impairment_(config), sink_(std::move(sink)) {
  const std::size_t n = std::max<std::size_t>(config.max_queue_frames, 2);
  slots_.resize(n);
  free_.reserve(n);
  for (std::size_t i = n; i-- > 0;) free_.push_back(static_cast<std::uint32_t>(i));
  heap_.reserve(n);
  timer_ = reactor_.add_standby_timer([this] { release_due(); });
}

ImpairedPath::~ImpairedPath() {
  if (timer_ != io::kNoTimer) reactor_.cancel_timer(timer_);
}

void ImpairedPath::push(const mavlink::Frame& frame) {
  const TimeNs now = reactor_.now_ns();
  std::array<TimeNs, 2> due{};
  const int copies = impairment_.admit(now, frame.size(), heap_.size(), due);
  for (int i = 0; i < copies; ++i) {
    if (due[static_cast<std::size_t>(i)] <= now && heap_.empty()) {
      ++impairment_.counters().delivered;
      sink_(frame, now);
      continue;
    }
    if (free_.empty()) {
      ++impairment_.counters().overflow;
      continue;
    }
    const std::uint32_t slot = free_.back();
    free_.pop_back();
    slots_[slot] = frame;
    heap_.push_back({due[static_cast<std::size_t>(i)], next_order_++, slot});
    std::push_heap(heap_.begin(), heap_.end(), [](const Held& a, const Held& b) { return heap_later(a, b); });
  }
  arm();
}

void ImpairedPath::release_due() {
  const TimeNs now = reactor_.now_ns();
  auto later = [](const Held& a, const Held& b) { return heap_later(a, b); };
  while (!heap_.empty() && heap_.front().due_ns <= now) {
    std::pop_heap(heap_.begin(), heap_.end(), later);
    const Held h = heap_.back();
    heap_.pop_back();
    ++impairment_.counters().delivered;
    sink_(slots_[h.slot], h.due_ns);
    free_.push_back(h.slot);
  }
  arm();
}

void ImpairedPath::arm() {
  if (heap_.empty())
    reactor_.disarm_timer(timer_);
  else
    reactor_.arm_timer_at(timer_, heap_.front().due_ns);
}

}  // namespace hilsim::router
