#include "io/udp.h"

#include <arpa/inet.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>

#include "io/io_error.h"
#include "io/reactor.h"
#include "io/socket_address.h"

namespace hilsim::io {

namespace {

// datagrams read per readable event before giving other fds their turn
constexpr int kMaxDatagramsPerEvent = 32;

std::string context_of(const std::string& name, const char* kind, const std::string& host, std::uint16_t port) {
  return "endpoint '" + name + "' (" + kind + " " + (host.empty() ? kDefaultHost : host) + ":" + std::to_string(port) +
         ")";
}

int open_udp_socket(const EndpointConfig& config, const std::string& context) {
  const int fd = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) throw_errno(context, "socket", errno);
  if (config.socket_send_buffer_bytes > 0)
    setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &config.socket_send_buffer_bytes, sizeof(int));
  if (config.socket_receive_buffer_bytes > 0)
    setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &config.socket_receive_buffer_bytes, sizeof(int));
  return fd;
}

[[noreturn]] void close_and_throw(int fd, const std::string& context, const char* call) {
  const int err = errno;
  close(fd);
  throw_errno(context, call, err);
}

}  // namespace

// ---------------------------------------------------------------- server

UdpServerEndpoint::UdpServerEndpoint(Reactor& reactor, std::string name, const std::string& host, std::uint16_t port,
                                     const EndpointConfig& config)
    : Endpoint(reactor, std::move(name), config) {
  const std::string context = context_of(this->name(), "udp-server", host, port);
  const sockaddr_in addr = resolve_ipv4(host, port, context);
  fd_ = open_udp_socket(config_, context);
  if (bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) close_and_throw(fd_, context, "bind");
  local_port_ = bound_port(fd_);
  sockaddr_in bound = addr;
  bound.sin_port = htons(local_port_);
  set_description("udp-server " + format_address(bound));
  peers_.reserve(config_.udp_max_peers);
  try {
    register_fd();
  } catch (...) {
    close(fd_);
    throw;
  }
}

UdpServerEndpoint::~UdpServerEndpoint() {
  unregister_fd();
  close(fd_);
}

bool UdpServerEndpoint::peer_alive(const Peer& p, TimeNs now_ns) const {
  return config_.udp_peer_timeout_ns <= 0 || now_ns - p.last_seen_ns <= config_.udp_peer_timeout_ns;
}

bool UdpServerEndpoint::connected() const { return peer_count() > 0; }

std::size_t UdpServerEndpoint::peer_count() const {
  if (config_.udp_peer_timeout_ns <= 0) return peers_.size();
  const TimeNs now = reactor_.now_ns();
  std::size_t n = 0;
  for (const Peer& p : peers_) n += peer_alive(p, now) ? 1 : 0;
  return n;
}

std::vector<std::string> UdpServerEndpoint::peer_addresses() const {
  std::vector<std::string> out;
  const TimeNs now = reactor_.now_ns();
  for (const Peer& p : peers_)
    if (peer_alive(p, now)) out.push_back(format_address(p.addr));
  return out;
}

void UdpServerEndpoint::learn_peer(const sockaddr_in& from, TimeNs now_ns) {
  if (config_.udp_max_peers == 0) return;
  for (Peer& p : peers_) {
    if (same_address(p.addr, from)) {
      p.last_seen_ns = now_ns;
      return;
    }
  }
  if (peers_.size() < config_.udp_max_peers) {
    peers_.push_back(Peer{from, now_ns});
  } else {
    // replace the least recently seen peer
    Peer* oldest = &peers_.front();
    for (Peer& p : peers_)
      if (p.last_seen_ns < oldest->last_seen_ns) oldest = &p;
    *oldest = Peer{from, now_ns};
  }
  if (!announced_up_) {
    announced_up_ = true;
    notify_link(*this, LinkEvent::kUp);
  }
}

void UdpServerEndpoint::handle_read() {
  // datagrams in batches, one recvmmsg per batch: the receive buffer is
  // split into slots of at least 4 KiB (a MAVLink frame is at most 280 bytes)
  constexpr std::size_t kMaxBatch = 16;
  const std::size_t slots = std::clamp<std::size_t>(rx_buffer_.size() / 4096, 1, kMaxBatch);
  const std::size_t slot_len = rx_buffer_.size() / slots;
  mmsghdr msgs[kMaxBatch];
  iovec iov[kMaxBatch];
  sockaddr_in from[kMaxBatch];
  for (int received = 0; received < kMaxDatagramsPerEvent;) {
    for (std::size_t i = 0; i < slots; ++i) {
      iov[i] = iovec{rx_buffer_.data() + i * slot_len, slot_len};
      msgs[i] = mmsghdr{};
      msgs[i].msg_hdr.msg_name = &from[i];
      msgs[i].msg_hdr.msg_namelen = sizeof from[i];
      msgs[i].msg_hdr.msg_iov = &iov[i];
      msgs[i].msg_hdr.msg_iovlen = 1;
    }
    const int n = recvmmsg(fd_, msgs, static_cast<unsigned>(slots), MSG_DONTWAIT, nullptr);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno != EAGAIN && errno != EWOULDBLOCK) ++stats_.rx_errors;
      return;
    }
    const TimeNs now = reactor_.now_ns();
    for (int k = 0; k < n; ++k) {
      // a datagram larger than its slot was cut: drop it
      if ((msgs[k].msg_hdr.msg_flags & MSG_TRUNC) != 0 || from[k].sin_family != AF_INET) {
        ++stats_.rx_errors;
        continue;
      }
      learn_peer(from[k], now);
      deliver(static_cast<const std::uint8_t*>(iov[k].iov_base), msgs[k].msg_len);
    }
    received += n;
    if (static_cast<std::size_t>(n) < slots) return;
  }
}

void UdpServerEndpoint::handle_canwrite() { flush_tx(); }

void UdpServerEndpoint::handle_error() {
  int err = 0;
  socklen_t len = sizeof err;
  getsockopt(fd_, SOL_SOCKET, SO_ERROR, &err, &len);
  if (err != 0) ++stats_.tx_errors;
}

void UdpServerEndpoint::flush_tx() {
  const TimeNs now = reactor_.now_ns();
  while (!tx_.empty()) {
    iovec iov[2];
    msghdr msg{};
    msg.msg_iov = iov;
    msg.msg_iovlen = static_cast<std::size_t>(tx_.peek_front(iov));
    const std::size_t len = tx_.front_length();
    bool any_peer = false;
    // send the front frame to each peer; resume at next_peer_ after EAGAIN
    for (; next_peer_ < peers_.size(); ++next_peer_) {
      Peer& peer = peers_[next_peer_];
      if (!peer_alive(peer, now)) continue;
      any_peer = true;
      msg.msg_name = &peer.addr;
      msg.msg_namelen = sizeof peer.addr;
      ssize_t n;
      do {
        n = sendmsg(fd_, &msg, MSG_NOSIGNAL);
      } while (n < 0 && errno == EINTR);
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
        arm_write(true);
        return;
      }
      if (n < 0) {
        ++stats_.tx_errors;
        continue;
      }
      stats_.tx_bytes += len;
      ++stats_.tx_frames;
    }
    if (!any_peer && peer_count() == 0) ++stats_.tx_discarded;
    tx_.pop();
    next_peer_ = 0;
  }
  arm_write(false);
}

// ---------------------------------------------------------------- client

UdpClientEndpoint::UdpClientEndpoint(Reactor& reactor, std::string name, const std::string& host, std::uint16_t port,
                                     const EndpointConfig& config, std::uint16_t local_port)
    : Endpoint(reactor, std::move(name), config) {
  const std::string context = context_of(this->name(), "udp", host, port);
  if (port == 0) throw IoError(context + ": peer port must not be 0");
  const sockaddr_in peer = resolve_ipv4(host, port, context);
  fd_ = open_udp_socket(config_, context);
  if (local_port != 0) {
    // a loopback peer is reached from 127.0.0.1; others from any local address
    sockaddr_in local{};
    local.sin_family = AF_INET;
    local.sin_port = htons(local_port);
    const bool loopback = (ntohl(peer.sin_addr.s_addr) >> 24) == 127;
    local.sin_addr.s_addr = htonl(loopback ? INADDR_LOOPBACK : INADDR_ANY);
    if (bind(fd_, reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0)
      close_and_throw(fd_, context + " local port " + std::to_string(local_port), "bind");
  }
  if (connect(fd_, reinterpret_cast<const sockaddr*>(&peer), sizeof peer) != 0)
    close_and_throw(fd_, context, "connect");
  local_port_ = bound_port(fd_);
  set_description("udp " + format_address(peer) + " from port " + std::to_string(local_port_));
  try {
    register_fd();
  } catch (...) {
    close(fd_);
    throw;
  }
}

UdpClientEndpoint::~UdpClientEndpoint() {
  unregister_fd();
  close(fd_);
}

void UdpClientEndpoint::handle_read() {
  for (int i = 0; i < kMaxDatagramsPerEvent; ++i) {
    const ssize_t n = recv(fd_, rx_buffer_.data(), rx_buffer_.size(), MSG_TRUNC);
    if (n < 0) {
      if (errno == EINTR) continue;
      // an ICMP port-unreachable for an earlier send: the peer is not up
      if (errno == ECONNREFUSED) {
        ++stats_.tx_errors;
        continue;
      }
      if (errno != EAGAIN && errno != EWOULDBLOCK) ++stats_.rx_errors;
      return;
    }
    if (static_cast<std::size_t>(n) > rx_buffer_.size()) {
      ++stats_.rx_errors;
      continue;
    }
    deliver(rx_buffer_.data(), static_cast<std::size_t>(n));
  }
}

void UdpClientEndpoint::handle_canwrite() { flush_tx(); }

void UdpClientEndpoint::handle_error() {
  // reading SO_ERROR clears it (level-triggered EPOLLERR stops)
  int err = 0;
  socklen_t len = sizeof err;
  getsockopt(fd_, SOL_SOCKET, SO_ERROR, &err, &len);
  if (err == ECONNREFUSED)
    ++stats_.tx_errors;
  else if (err != 0)
    ++stats_.rx_errors;
}

void UdpClientEndpoint::flush_tx() {
  // one sendmmsg for everything queued (a batch), up to kBatch datagrams per call
  constexpr std::size_t kBatch = 16;
  iovec iov[2 * kBatch];
  int counts[kBatch];
  mmsghdr msgs[kBatch];
  int refused_retries = 0;
  while (!tx_.empty()) {
    const std::size_t n = tx_.peek_frames(iov, counts, kBatch);
    for (std::size_t i = 0; i < n; ++i) {
      msgs[i] = {};
      msgs[i].msg_hdr.msg_iov = iov + 2 * i;
      msgs[i].msg_hdr.msg_iovlen = static_cast<std::size_t>(counts[i]);
    }
    const int sent = sendmmsg(fd_, msgs, static_cast<unsigned>(n), MSG_NOSIGNAL);
    if (sent < 0) {
      if (errno == EINTR) continue;
      if (errno == EAGAIN || errno == EWOULDBLOCK) {
        arm_write(true);
        return;
      }
      // a pending ICMP error is reported once by the next send; try that frame again
      if (errno == ECONNREFUSED) {
        ++stats_.tx_errors;
        if (++refused_retries < 3) continue;
      }
      // the front frame failed: count it, drop it, go on with the rest
      ++stats_.tx_errors;
      ++stats_.tx_discarded;
      tx_.pop();
      refused_retries = 0;
      continue;
    }
    refused_retries = 0;
    for (int i = 0; i < sent; ++i) {
      stats_.tx_bytes += msgs[i].msg_len;
      ++stats_.tx_frames;
      tx_.pop();
    }
  }
  arm_write(false);
}

}  // namespace hilsim::io
