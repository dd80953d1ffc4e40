#pragma once
// A router link to another thread, through two lock-free SPSC queues of
// whole frames. In the framework core each vehicle's autopilot connection
// is served by the vehicle's own thread; its non-HIL traffic reaches the
// ground-station thread's router through a QueueLink, and frames the router
// sends to that autopilot come back the same way. Neither side blocks:
// a full queue drops the frame and counts it.
//
// Wake-up: with a Doorbell set, post() rings it when it finds the bell
// quiet, so the router thread sleeps until there is traffic instead of
// polling; a burst of posts rings once (the router thread quiets the bell
// before it drains, so a post after that rings again and nothing waits).
//
// Thread safety: the router thread calls send_frame() and drain(); the peer
// thread calls post() and pop_outgoing(). Nothing else is shared.

#include <atomic>
#include <cstddef>

#include "common/spsc_queue.h"
#include "common/time.h"
#include "mavlink/frame.h"
#include "router/router.h"

namespace hilsim::router {

// shared by many QueueLinks; ring() wakes the router thread (e.g. an eventfd write)
class Doorbell {
 public:
  virtual ~Doorbell() = default;
  // peer thread: rings only when the bell is quiet (one wake-up per burst)
  void press() {
    if (!pressed_.exchange(true, std::memory_order_acq_rel)) ring();
  }
  // router thread: before draining; a press after this rings again
  void quiet() { pressed_.store(false, std::memory_order_release); }
  bool pressed() const { return pressed_.load(std::memory_order_acquire); }

 protected:
  virtual void ring() = 0;

 private:
  std::atomic<bool> pressed_{false};
};

class QueueLink final : public Link {
 public:
  explicit QueueLink(std::string name, std::size_t capacity = 256)
      : Link(std::move(name)), to_peer_(capacity), from_peer_(capacity) {}

  // router thread: queue a frame for the peer thread
  bool send_frame(const mavlink::Frame& frame) override { return to_peer_.push(frame); }
  // router thread: route everything the peer posted; returns how many
  std::size_t drain(Router& router, std::size_t max = 1024) {
    std::size_t n = 0;
    while (n < max) {
      Item* item = from_peer_.front();
      if (!item) break;
      router.route(*this, item->frame, item->rx_ns);
      from_peer_.pop();
      ++n;
    }
    return n;
  }

  // peer thread: hand a received frame to the router (rx_ns: when it arrived)
  bool post(const mavlink::Frame& frame, TimeNs rx_ns) {
    const bool ok = from_peer_.emplace_with([&](Item& item) {
      item.frame = frame;
      item.rx_ns = rx_ns;
    });
    if (!ok) ++post_dropped_;
    if (doorbell_) doorbell_->press();
    return ok;
  }
  // before the peer thread starts: the bell post() presses (not owned)
  void set_doorbell(Doorbell* bell) { doorbell_ = bell; }
  // peer thread: the next frame the router sent, or nullptr; call pop_outgoing() when done
  const mavlink::Frame* peek_outgoing() { return to_peer_.front(); }
  void pop_outgoing() { to_peer_.pop(); }
  // peer-thread counter of frames refused by a full queue
  std::uint64_t post_dropped() const { return post_dropped_; }

 private:
  struct Item {
    mavlink::Frame frame;
    TimeNs rx_ns = 0;
  };
  SpscQueue<mavlink::Frame> to_peer_;
  SpscQueue<Item> from_peer_;
  std::uint64_t post_dropped_ = 0;
  Doorbell* doorbell_ = nullptr;
};

}  // namespace hilsim::router
