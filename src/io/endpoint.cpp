#include "io/endpoint.h"

#include <poll.h>

#include <algorithm>
#include <cerrno>
#include <utility>

#include "io/reactor.h"

namespace hilsim::io {

Endpoint::Endpoint(Reactor& reactor, std::string name, const EndpointConfig& config)
    : reactor_(reactor),
      config_(config),
      tx_(config.tx_queue_frames, config.tx_queue_bytes),
      rx_buffer_(config.rx_buffer_bytes > 0 ? config.rx_buffer_bytes : 1),
      name_(std::move(name)) {}

Endpoint::~Endpoint() {
  if (registered_) reactor_.remove(*this);
}

bool Endpoint::send(const std::uint8_t* frame, std::size_t len) {
  if (len == 0 || frame == nullptr) {
    ++stats_.tx_errors;
    return false;
  }
  if (!connected()) {
    ++stats_.tx_dropped_no_peer;
    return false;
  }
  if (!tx_.push(frame, len)) {
    ++stats_.tx_dropped_full;
    return false;
  }
  ++stats_.tx_queued;
  // while waiting for EPOLLOUT a write would only block; in a batch, uncork() writes
  if (!write_armed_ && corked_ == 0) flush_tx();
  return true;
}

void Endpoint::uncork() {
  if (corked_ > 0 && --corked_ > 0) return;
  if (!write_armed_ && !tx_.empty()) flush_tx();
}

bool Endpoint::drain_tx(TimeNs deadline_ns) {
  for (;;) {
    flush_tx();  // a cork does not hold a final drain
    if (tx_.empty() || !connected() || fd() < 0) return tx_.empty();
    const TimeNs left_ns = deadline_ns - reactor_.now_ns();
    if (left_ns <= 0) return false;
    pollfd p{fd(), POLLOUT, 0};
    const int wait_ms = static_cast<int>(std::clamp<TimeNs>(left_ns / kNsPerMs, 1, 1000));
    if (poll(&p, 1, wait_ms) < 0 && errno != EINTR) return false;
  }
}

void Endpoint::register_fd() {
  if (registered_) return;
  reactor_.add(*this, write_armed_);
  registered_ = true;
}

void Endpoint::unregister_fd() {
  if (!registered_) return;
  reactor_.remove(*this);
  registered_ = false;
}

void Endpoint::arm_write(bool on) {
  if (on == write_armed_) return;
  if (registered_ && !reactor_.set_want_write(*this, on)) {
    ++stats_.tx_errors;
    return;
  }
  write_armed_ = on;
}

void Endpoint::deliver(const std::uint8_t* data, std::size_t len) {
  stats_.rx_bytes += len;
  ++stats_.rx_packets;
  if (receiver_) receiver_(*this, data, len);
}

void Endpoint::notify_link(Endpoint& link, LinkEvent event) {
  if (link_handler_) link_handler_(link, event);
}

void Endpoint::discard_tx() { stats_.tx_discarded += tx_.clear(); }

}  // namespace hilsim::io
