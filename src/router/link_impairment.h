#pragma once
// Link impairments: what a lossy radio or a congested network does to a
// MAVLink link, applied to whole frames on a router link, in either
// direction (a GCS's Wi-Fi, a companion's serial radio). Seeded and
// reproducible: the same seed and the same frame sequence give the same
// losses, copies and delays.
//
//   loss_pct       each frame lost with this probability
//   duplicate_pct  each frame (kept) arrives twice, the copy 0..1 ms later
//   latency_ms     a fixed delay
//   jitter_ms      plus a uniform 0..jitter delay; frames keep their order
//                  (a serial link or a TCP stream does not reorder)...
//   reorder_pct    ...except these, held back by latency + jitter + 10 ms
//                  more, so that later frames overtake them
//   rate_kbps      a bandwidth cap: each frame occupies the link for its
//                  bits / rate, frames queue behind it; 0: unlimited
//   max_queue_frames frames in flight at most; beyond, a frame is dropped
//                  (counted as overflow: a full radio buffer)
//
// LinkImpairment decides (pure, no clock: it is given the time); ImpairedPath
// holds the delayed frames on a reactor timer and hands each to its sink
// when due. Neither allocates after construction.
//
// Thread safety: none; the reactor's thread.

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "common/time.h"
#include "io/reactor.h"
#include "mavlink/frame.h"

namespace hilsim::router {

struct ImpairmentConfig {
  double loss_pct = 0;
  double duplicate_pct = 0;
  double reorder_pct = 0;
  double latency_ms = 0;
  double jitter_ms = 0;
  double rate_kbps = 0;
  std::size_t max_queue_frames = 512;
  std::uint64_t seed = 1;

  bool any() const {
    return loss_pct > 0 || duplicate_pct > 0 || reorder_pct > 0 || latency_ms > 0 || jitter_ms > 0 || rate_kbps > 0;
  }
  // "loss 5 %, latency 40 ms + 0..10 ms" (for logs)
  std::string describe() const;
};

struct ImpairmentCounters {
  std::uint64_t frames = 0;  // offered
  std::uint64_t lost = 0;  // by loss_pct
  std::uint64_t overflow = 0;  // dropped: max_queue_frames in flight
  std::uint64_t duplicated = 0;
  std::uint64_t reordered = 0;
  std::uint64_t delivered = 0;  // copies handed to the sink
};

class LinkImpairment {
 public:
  explicit LinkImpairment(const ImpairmentConfig& config);

  // one frame of `bytes` offered at now_ns with `in_flight` frames already
  // held: fills release_ns with the times its copies are due (0, 1 or 2
  // of them) and returns how many
  int admit(TimeNs now_ns, std::size_t bytes, std::size_t in_flight, std::array<TimeNs, 2>& release_ns);

  const ImpairmentConfig& config() const { return config_; }
  ImpairmentCounters& counters() { return counters_; }
  const ImpairmentCounters& counters() const { return counters_; }

 private:
  double uniform();  // [0, 1), from a fixed generator (the same on every platform)

  ImpairmentConfig config_;
  std::uint64_t state_;
  TimeNs last_release_ns_ = 0;  // in-order frames never leave before this
  TimeNs link_free_ns_ = 0;  // the bandwidth cap: when the link has sent what it holds
  ImpairmentCounters counters_;
};

class ImpairedPath {
 public:
  using Sink = std::function<void(const mavlink::Frame& frame, TimeNs release_ns)>;

  ImpairedPath(io::Reactor& reactor, const ImpairmentConfig& config, Sink sink);
  ~ImpairedPath();
  ImpairedPath(const ImpairedPath&) = delete;
  ImpairedPath& operator=(const ImpairedPath&) = delete;

  // offer one frame now: lost, passed on at once, or held until due
  void push(const mavlink::Frame& frame);
  std::size_t in_flight() const { return heap_.size(); }
  const ImpairmentCounters& counters() const { return impairment_.counters(); }
  const ImpairmentConfig& config() const { return impairment_.config(); }
  // "impaired in (loss 5 %): 23 frames, lost 3, overflow 0, duplicated 1, reordered 0, delivered 21"
  std::string summary(const char* way) const;

 private:
  struct Held {
    TimeNs due_ns;
    std::uint64_t order;  // ties leave in the order they came
    std::uint32_t slot;
  };
  void release_due();
  void arm();

  io::Reactor& reactor_;
  LinkImpairment impairment_;
  Sink sink_;
  std::vector<mavlink::Frame> slots_;
  std::vector<std::uint32_t> free_;
  std::vector<Held> heap_;  // min-heap on (due, order)
  std::uint64_t next_order_ = 0;
  io::TimerId timer_ = io::kNoTimer;
};

}  // namespace hilsim::router
