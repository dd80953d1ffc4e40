#include "router/router.h"

#include <cstdio>
#include <stdexcept>

#include "io/clock.h"
#include "mavlink/message_table.h"

namespace hilsim::router {
namespace {

constexpr std::uint32_t kMsgSystemTime = 2;
constexpr std::uint32_t kMsgCommandAck = 77;
constexpr std::uint16_t kCmdRebootShutdown = 246;

std::uint32_t read_u32(const std::uint8_t* p, std::size_t len, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < 4; ++i)
    if (at + i < len) v |= static_cast<std::uint32_t>(p[at + i]) << (8 * i);
  return v;
}

}  // namespace

Router::Router(std::function<TimeNs()> clock)
    : clock_(clock ? std::move(clock) : std::function<TimeNs()>(&io::monotonic_now_ns)),
      slots_(kMaxLinks, nullptr),
      by_system_(256),
      by_component_(256),
      last_boot_ms_(256, 0) {}

void Router::add_link(Link& link) {
  if (link.index_ >= 0) throw std::invalid_argument("router: link '" + link.name() + "' added twice");
  for (std::size_t i = 0; i < kMaxLinks; ++i)
    if (!slots_[i]) {
      slots_[i] = &link;
      link.index_ = static_cast<int>(i);
      if (!link.observe_only) active_.set(i);  // routes are learned only from frames it forwards
      return;
    }
  throw std::length_error("router: more than " + std::to_string(kMaxLinks) + " links");
}

void Router::remove_link(Link& link) {
  if (link.index_ < 0) return;
  const auto i = static_cast<std::size_t>(link.index_);
  // forget every route through it
  for (std::size_t s = 0; s < 256; ++s) {
    by_system_[s].reset(i);
    if (by_component_[s])
      for (auto& set : *by_component_[s]) set.reset(i);
  }
  active_.reset(i);
  slots_[i] = nullptr;
  link.index_ = -1;
}

std::vector<Link*> Router::links() const {
  std::vector<Link*> out;
  for (Link* l : slots_)
    if (l) out.push_back(l);
  return out;
}

bool Router::knows(std::uint8_t sysid, std::uint8_t compid) const {
  if (compid == 0) return by_system_[sysid].any();
  return by_component_[sysid] && (*by_component_[sysid])[compid].any();
}

bool Router::heard_on(const Link& link, std::uint8_t sysid, std::uint8_t compid) const {
  if (link.index_ < 0) return false;
  const auto i = static_cast<std::size_t>(link.index_);
  if (compid == 0) return by_system_[sysid].test(i);
  return by_component_[sysid] && (*by_component_[sysid])[compid].test(i);
}

void Router::forget_system(std::uint8_t sysid) {
  by_system_[sysid].reset();
  if (by_component_[sysid])
    for (auto& set : *by_component_[sysid]) set.reset();
  ++counters_.reboots_detected;
}

void Router::learn(int link_index, const mavlink::Frame& f) {
  const auto i = static_cast<std::size_t>(link_index);
  // reboot: the system's boot clock went back, or it acknowledged a reboot command
  if (f.msgid == kMsgSystemTime && f.crc_checked) {
    const std::uint32_t boot_ms = read_u32(f.payload(), f.payload_len, 8);
    const std::uint32_t last = last_boot_ms_[f.sysid];
    if (last != 0 && boot_ms + 1000 < last) forget_system(f.sysid);
    last_boot_ms_[f.sysid] = boot_ms == 0 ? 1 : boot_ms;
  } else if (f.msgid == kMsgCommandAck && f.crc_checked && f.payload_len >= 3) {
    const std::uint16_t cmd = static_cast<std::uint16_t>(f.payload()[0] | (f.payload()[1] << 8));
    if (cmd == kCmdRebootShutdown && f.payload()[2] == 0) {
      forget_system(f.sysid);
      last_boot_ms_[f.sysid] = 0;
    }
  }
  by_system_[f.sysid].set(i);
  if (!by_component_[f.sysid]) by_component_[f.sysid] = std::make_unique<std::array<LinkSet, 256>>();
  (*by_component_[f.sysid])[f.compid].set(i);
}

void Router::forward(const LinkSet& targets, int source, const mavlink::Frame& frame) {
  LinkSet set = targets & active_;
  if (source >= 0) set.reset(static_cast<std::size_t>(source));
  for (std::size_t i = set._Find_first(); i < kMaxLinks; i = set._Find_next(i)) {
    Link& to = *slots_[i];
    if (!to.out_filter.pass(frame)) {
      ++to.stats.tx_filtered;
      continue;
    }
    if (to.send_frame(frame))
      ++to.stats.tx_frames;
    else
      ++to.stats.tx_dropped;
  }
}

void Router::route(Link& from, const mavlink::Frame& frame, TimeNs rx_ns) {
  ++from.stats.rx_frames;
  if (frame.sysid == 0) {
    ++counters_.invalid_source;
    return;
  }
  if (!from.in_filter.pass(frame)) {
    ++from.stats.rx_filtered;
    return;
  }
  if (from.observe_only) {
    ++counters_.observed_only;
    if (tap_) tap_(from, frame);
    return;
  }
  ++counters_.routed;
  if (tap_) tap_(from, frame);
  learn(from.index_, frame);

  if (!frame.crc_checked) ++counters_.unknown_msgid;
  // unknown msgid: no target offsets known, so target_system() reads 0 = broadcast
  const std::uint8_t ts = mavlink::target_system(frame);
  const std::uint8_t tc = mavlink::target_component(frame);
  if (ts == 0) {
    ++counters_.broadcast;
    forward(active_, from.index_, frame);
  } else {
    const LinkSet& targets = (tc == 0 || !by_component_[ts]) ? by_system_[ts] : (*by_component_[ts])[tc];
    if (targets.none()) {
      // a component not heard yet may still live behind its system's link
      if (tc != 0 && by_system_[ts].any()) {
        ++counters_.targeted;
        forward(by_system_[ts], from.index_, frame);
      } else {
        ++counters_.unknown_target;
      }
    } else {
      ++counters_.targeted;
      forward(targets, from.index_, frame);
    }
  }
  if (rx_ns > 0) latency_.add(clock_() - rx_ns);
}

std::string Router::format_stats() const {
  std::string out;
  char line[320];
  for (const Link* l : slots_) {
    if (!l) continue;
    std::snprintf(
        line, sizeof line, "  %-20s rx %10llu  tx %10llu  dropped %8llu  filtered in/out %llu/%llu\n",
        l->name().c_str(), static_cast<unsigned long long>(l->stats.rx_frames),
        static_cast<unsigned long long>(l->stats.tx_frames), static_cast<unsigned long long>(l->stats.tx_dropped),
        static_cast<unsigned long long>(l->stats.rx_filtered), static_cast<unsigned long long>(l->stats.tx_filtered));
    out += line;
  }
  const std::string observed =
      counters_.observed_only ? ", observed only " + std::to_string(counters_.observed_only) : std::string();
  std::snprintf(
      line, sizeof line,
      "  routed %llu (broadcast %llu, targeted %llu, unknown target %llu, unknown msgid %llu, reboots %llu)"
      "%s\n"
      "  forwarding latency: p50 %.1f us  p99 %.1f us  max %.1f us  (%llu samples)\n",
      static_cast<unsigned long long>(counters_.routed), static_cast<unsigned long long>(counters_.broadcast),
      static_cast<unsigned long long>(counters_.targeted), static_cast<unsigned long long>(counters_.unknown_target),
      static_cast<unsigned long long>(counters_.unknown_msgid),
      static_cast<unsigned long long>(counters_.reboots_detected), observed.c_str(), latency_.percentile_us(0.5),
      latency_.percentile_us(0.99), latency_.max_us(), static_cast<unsigned long long>(latency_.count()));
  out += line;
  return out;
}

}  // namespace hilsim::router
