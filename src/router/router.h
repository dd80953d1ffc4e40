#pragma once
// The Data Router (paper §3.1, Fig. 6): forwards MAVLink frames between
// links by the MAVLink routing rules, never modifying or re-signing them.
//
// Rules (mavlink.io "Routing"):
//   - every frame teaches the router that (sysid, compid) lives behind the
//     link it came from;
//   - broadcast (target_system 0, or a message without target fields, or an
//     unknown msgid) goes to every link but the source;
//   - a targeted frame goes only to the link(s) where its target system
//     (and, if target_component != 0, that component) was heard; an unknown
//     target is dropped and counted;
//   - a frame is never sent back to the link it came from;
//   - each link's filters decide what it accepts (in) and receives (out);
//   - a system that reboots (SYSTEM_TIME's time_boot_ms goes back, or it
//     acknowledges MAV_CMD_PREFLIGHT_REBOOT_SHUTDOWN) and a link that goes
//     down lose their learned routes.
//
// The router owns no sockets and no threads: the caller feeds it frames
// (route()) on the thread that owns it — the ground-station thread in the
// framework core, the main loop in `hilsim route`. Links are anything that
// can take a frame: an io endpoint (EndpointLink) or a lock-free queue to
// another thread (QueueLink). Forwarding allocates nothing and takes no lock.
//
// Thread safety: single-threaded.

#include <array>
#include <bitset>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "common/time.h"
#include "mavlink/frame.h"
#include "router/filter.h"
#include "router/latency_histogram.h"

namespace hilsim::router {

inline constexpr std::size_t kMaxLinks = 512;

struct LinkStats {
  std::uint64_t rx_frames = 0;  // frames that came in on this link
  std::uint64_t rx_filtered = 0;  // refused by the link's in-filter
  std::uint64_t tx_frames = 0;  // frames handed to the link
  std::uint64_t tx_filtered = 0;  // withheld by the link's out-filter
  std::uint64_t tx_dropped = 0;  // the link refused them (queue full, no peer)
};

// Something frames come in on and go out to.
class Link {
 public:
  virtual ~Link() = default;
  // queue one frame for sending; false when the link refused it
  virtual bool send_frame(const mavlink::Frame& frame) = 0;
  virtual std::string description() const { return name_; }

  const std::string& name() const { return name_; }
  Filter in_filter, out_filter;
  // heard, never forwarded or sent to: its frames reach the tap (the tlog,
  // the vehicle list) and stop there (a second telemetry stream of a vehicle
  // that already has its own links, e.g. PX4 SITL's extra instance for hilsim)
  bool observe_only = false;
  LinkStats stats;
  // set by the router while the link is added
  int router_index() const { return index_; }

 protected:
  explicit Link(std::string name) : name_(std::move(name)) {}

 private:
  friend class Router;
  std::string name_;
  int index_ = -1;
};

struct RouterCounters {
  std::uint64_t routed = 0;  // frames routed (came in and passed the in-filter)
  std::uint64_t broadcast = 0;
  std::uint64_t targeted = 0;
  std::uint64_t unknown_target = 0;  // targeted at a system never heard: dropped
  std::uint64_t unknown_msgid = 0;  // forwarded as broadcast, unchanged
  std::uint64_t reboots_detected = 0;
  std::uint64_t invalid_source = 0;  // sysid 0 as source: dropped
  std::uint64_t observed_only = 0;  // from observe-only links: tapped, not forwarded
};

class Router {
 public:
  // `clock` stamps the end of forwarding for the latency statistics; the
  // default reads CLOCK_MONOTONIC
  explicit Router(std::function<TimeNs()> clock = {});

  // not owned; must stay alive until remove_link(); throws std::length_error past kMaxLinks
  void add_link(Link& link);
  // forget the link and every route learned through it
  void remove_link(Link& link);

  // route one frame that arrived on `from` at monotonic time rx_ns
  void route(Link& from, const mavlink::Frame& frame, TimeNs rx_ns = 0);

  // called for every frame that passed the in-filter (e.g. the tlog writer)
  void set_tap(std::function<void(const Link&, const mavlink::Frame&)> tap) { tap_ = std::move(tap); }

  // where (sysid, compid) was heard; compid 0 = any component of sysid
  bool knows(std::uint8_t sysid, std::uint8_t compid = 0) const;
  bool heard_on(const Link& link, std::uint8_t sysid, std::uint8_t compid = 0) const;
  std::vector<Link*> links() const;
  const RouterCounters& counters() const { return counters_; }
  const LatencyHistogram& latency() const { return latency_; }
  // one line per link plus totals and latency percentiles
  std::string format_stats() const;

 private:
  using LinkSet = std::bitset<kMaxLinks>;
  void learn(int link_index, const mavlink::Frame& frame);
  void forget_system(std::uint8_t sysid);
  void forward(const LinkSet& targets, int source, const mavlink::Frame& frame);

  std::function<TimeNs()> clock_;
  std::vector<Link*> slots_;  // by index; nullptr = free
  LinkSet active_;
  std::vector<LinkSet> by_system_;  // [sysid]
  // [sysid][compid], made the first time a system is heard (not per frame)
  std::vector<std::unique_ptr<std::array<LinkSet, 256>>> by_component_;
  std::vector<std::uint32_t> last_boot_ms_;  // [sysid] from SYSTEM_TIME, 0 = none yet
  std::function<void(const Link&, const mavlink::Frame&)> tap_;
  RouterCounters counters_;
  LatencyHistogram latency_;
};

}  // namespace hilsim::router
