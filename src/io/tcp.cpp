#include "io/tcp.h"

#include <netinet/tcp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>

#include "io/io_error.h"
#include "io/socket_address.h"

namespace hilsim::io {

namespace {

constexpr int kListenBacklog = 16;
constexpr int kMaxAcceptsPerEvent = 16;

std::string context_of(const std::string& name, const char* kind, const std::string& host, std::uint16_t port) {
  return "endpoint '" + name + "' (" + kind + " " + (host.empty() ? kDefaultHost : host) + ":" + std::to_string(port) +
         ")";
}

void set_int_option(int fd, int level, int option, int value) { setsockopt(fd, level, option, &value, sizeof value); }

void apply_buffer_sizes(int fd, const EndpointConfig& config) {
  if (config.socket_send_buffer_bytes > 0) set_int_option(fd, SOL_SOCKET, SO_SNDBUF, config.socket_send_buffer_bytes);
  if (config.socket_receive_buffer_bytes > 0)
    set_int_option(fd, SOL_SOCKET, SO_RCVBUF, config.socket_receive_buffer_bytes);
}

// a loopback connect to a free port can meet itself (source port == destination port)
bool is_self_connected(int fd) {
  sockaddr_in local{}, peer{};
  socklen_t local_len = sizeof local, peer_len = sizeof peer;
  if (getsockname(fd, reinterpret_cast<sockaddr*>(&local), &local_len) != 0) return false;
  if (getpeername(fd, reinterpret_cast<sockaddr*>(&peer), &peer_len) != 0) return false;
  return same_address(local, peer);
}

}  // namespace

// ---------------------------------------------------------------- connection

TcpConnection::TcpConnection(TcpServerEndpoint& server, std::string name, const sockaddr_in& peer)
    : StreamEndpoint(server.reactor(), std::move(name), server.config(), true),
      server_(&server),
      peer_address_(format_address(peer)) {
  set_description("tcp " + peer_address_ + " -> " + server.description());
}

TcpConnection::~TcpConnection() = default;

void TcpConnection::on_closed() {
  if (server_ != nullptr) server_->on_client_closed(*this);
}

// ---------------------------------------------------------------- server

TcpServerEndpoint::TcpServerEndpoint(Reactor& reactor, std::string name, const std::string& host, std::uint16_t port,
                                     const EndpointConfig& config)
    : Endpoint(reactor, std::move(name), config) {
  const std::string context = context_of(this->name(), "tcp-server", host, port);
  const sockaddr_in addr = resolve_ipv4(host, port, context);
  fd_ = socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw_errno(context, "socket", errno);
  // restart on the same port while old connections are in TIME_WAIT
  set_int_option(fd_, SOL_SOCKET, SO_REUSEADDR, 1);
  // accepted sockets inherit these
  apply_buffer_sizes(fd_, config_);
  set_int_option(fd_, IPPROTO_TCP, TCP_NODELAY, 1);
  const char* failed = nullptr;
  if (bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0)
    failed = "bind";
  else if (listen(fd_, kListenBacklog) != 0)
    failed = "listen";
  if (failed != nullptr) {
    const int err = errno;
    close(fd_);
    throw_errno(context, failed, err);
  }
  local_port_ = bound_port(fd_);
  sockaddr_in bound = addr;
  bound.sin_port = htons(local_port_);
  set_description("tcp-server " + format_address(bound));
  clients_.reserve(config_.tcp_max_clients);
  try {
    register_fd();
  } catch (...) {
    close(fd_);
    throw;
  }
}

TcpServerEndpoint::~TcpServerEndpoint() {
  unregister_fd();
  close(fd_);
  for (auto& c : clients_) c->server_ = nullptr;
  clients_.clear();
}

void TcpServerEndpoint::handle_read() {
  for (int i = 0; i < kMaxAcceptsPerEvent; ++i) {
    sockaddr_in peer{};
    socklen_t peer_len = sizeof peer;
    const int cfd = accept4(fd_, reinterpret_cast<sockaddr*>(&peer), &peer_len, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (cfd < 0) {
      if (errno == EINTR || errno == ECONNABORTED) continue;
      if (errno != EAGAIN && errno != EWOULDBLOCK) ++stats_.rx_errors;
      return;
    }
    if (clients_.size() >= config_.tcp_max_clients) {
      ++stats_.refused_clients;
      close(cfd);
      continue;
    }
    set_int_option(cfd, IPPROTO_TCP, TCP_NODELAY, 1);
    if (config_.socket_send_buffer_bytes > 0)
      set_int_option(cfd, SOL_SOCKET, SO_SNDBUF, config_.socket_send_buffer_bytes);

    auto conn = std::make_unique<TcpConnection>(*this, name() + "#" + std::to_string(next_client_number_++), peer);
    // the connection reports through the server's receiver and link handler
    conn->set_receiver([this](Endpoint& from, const std::uint8_t* data, std::size_t len) {
      if (receiver()) receiver()(from, data, len);
    });
    conn->set_link_handler([this](Endpoint& link, LinkEvent event) { notify_link(link, event); });
    TcpConnection& ref = *conn;
    for (int k = 0; k < corked(); ++k) conn->cork();  // joins a batch in progress
    clients_.push_back(std::move(conn));
    try {
      ref.open_stream(cfd);
    } catch (const IoError&) {
      // could not register: give up this client
      ++stats_.rx_errors;
      ref.close_stream();
    }
  }
}

void TcpServerEndpoint::handle_error() {
  int err = 0;
  socklen_t len = sizeof err;
  getsockopt(fd_, SOL_SOCKET, SO_ERROR, &err, &len);
  ++stats_.rx_errors;
}

bool TcpServerEndpoint::send(const std::uint8_t* frame, std::size_t len) {
  if (len == 0 || frame == nullptr) {
    ++stats_.tx_errors;
    return false;
  }
  if (clients_.empty()) {
    ++stats_.tx_dropped_no_peer;
    return false;
  }
  // a client that closes while we walk the list is swept afterwards
  bool taken = false;
  ++broadcasting_;
  for (std::size_t i = 0; i < clients_.size(); ++i) {
    TcpConnection& c = *clients_[i];
    if (c.connected() && c.send(frame, len)) taken = true;
  }
  --broadcasting_;
  if (broadcasting_ == 0 && closed_pending_) sweep_closed();
  return taken;
}

void TcpServerEndpoint::cork() {
  Endpoint::cork();
  for (auto& c : clients_) c->cork();
}

void TcpServerEndpoint::uncork() {
  ++broadcasting_;
  for (std::size_t i = 0; i < clients_.size(); ++i) clients_[i]->uncork();
  --broadcasting_;
  if (broadcasting_ == 0 && closed_pending_) sweep_closed();
  Endpoint::uncork();
}

void TcpServerEndpoint::on_client_closed(TcpConnection& /*conn*/) {
  closed_pending_ = true;
  if (broadcasting_ == 0) sweep_closed();
}

void TcpServerEndpoint::sweep_closed() {
  closed_pending_ = false;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < clients_.size(); ++i) {
    if (clients_[i]->connected()) {
      if (kept != i) clients_[kept] = std::move(clients_[i]);
      ++kept;
      continue;
    }
    // the connection may be running its own handler: the reactor destroys it after the batch
    EndpointStats gone = clients_[i]->stats();
    gone.tx_dropped_no_peer = 0;
    add_stats(closed_stats_, gone);
    clients_[i]->server_ = nullptr;
    reactor_.retire(std::move(clients_[i]));
  }
  clients_.resize(kept);
}

void TcpServerEndpoint::add_stats(EndpointStats& sum, const EndpointStats& s) {
  sum.rx_bytes += s.rx_bytes;
  sum.rx_packets += s.rx_packets;
  sum.tx_bytes += s.tx_bytes;
  sum.tx_frames += s.tx_frames;
  sum.tx_queued += s.tx_queued;
  sum.tx_dropped_full += s.tx_dropped_full;
  sum.tx_dropped_no_peer += s.tx_dropped_no_peer;
  sum.tx_discarded += s.tx_discarded;
  sum.tx_errors += s.tx_errors;
  sum.rx_errors += s.rx_errors;
  sum.refused_clients += s.refused_clients;
}

const EndpointStats& TcpServerEndpoint::stats() const {
  sum_stats_ = stats_;
  add_stats(sum_stats_, closed_stats_);
  for (const auto& c : clients_) {
    // a client's own no-peer drops (sends after it closed) are not the server's
    EndpointStats s = c->stats();
    s.tx_dropped_no_peer = 0;
    add_stats(sum_stats_, s);
  }
  return sum_stats_;
}

std::size_t TcpServerEndpoint::tx_queue_depth() const {
  std::size_t most = 0;
  for (const auto& c : clients_) most = std::max(most, c->tx_queue_depth());
  return most;
}

bool TcpServerEndpoint::drain_tx(TimeNs deadline_ns) {
  bool all = true;
  for (const auto& c : clients_) all = c->drain_tx(deadline_ns) && all;
  return all;
}

std::vector<TcpConnection*> TcpServerEndpoint::clients() const {
  std::vector<TcpConnection*> out;
  out.reserve(clients_.size());
  for (const auto& c : clients_) out.push_back(c.get());
  return out;
}

// ---------------------------------------------------------------- client

TcpClientEndpoint::TcpClientEndpoint(Reactor& reactor, std::string name, const std::string& host, std::uint16_t port,
                                     const EndpointConfig& config)
    : StreamEndpoint(reactor, std::move(name), config, true) {
  const std::string context = context_of(this->name(), "tcp", host, port);
  if (port == 0) throw IoError(context + ": server port must not be 0");
  peer_ = resolve_ipv4(host, port, context);
  set_description("tcp " + format_address(peer_));
  backoff_ns_ = std::max<TimeNs>(config_.reconnect_min_ns, 1);
  start_connect();
}

TcpClientEndpoint::~TcpClientEndpoint() { cancel_timers(); }

void TcpClientEndpoint::cancel_timers() {
  if (reconnect_timer_ != kNoTimer) reactor_.cancel_timer(reconnect_timer_);
  if (connect_timeout_timer_ != kNoTimer) reactor_.cancel_timer(connect_timeout_timer_);
  reconnect_timer_ = connect_timeout_timer_ = kNoTimer;
}

void TcpClientEndpoint::start_connect() {
  ++connect_attempts_;
  const int fd = socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    ++stats_.tx_errors;
    schedule_reconnect();
    return;
  }
  set_int_option(fd, IPPROTO_TCP, TCP_NODELAY, 1);
  apply_buffer_sizes(fd, config_);
  const int rc = connect(fd, reinterpret_cast<const sockaddr*>(&peer_), sizeof peer_);
  if (rc != 0 && errno != EINPROGRESS) {
    // refused at once: nobody listens yet
    close(fd);
    schedule_reconnect();
    return;
  }
  fd_ = fd;
  connecting_ = true;
  // writable means the connect finished, one way or the other
  arm_write(true);
  try {
    register_fd();
    if (config_.connect_timeout_ns > 0)
      connect_timeout_timer_ = reactor_.add_oneshot_timer(config_.connect_timeout_ns, [this] {
        connect_timeout_timer_ = kNoTimer;
        if (connecting_) connect_failed();
      });
  } catch (const IoError&) {
    ++stats_.tx_errors;
    connect_failed();
  }
}

void TcpClientEndpoint::finish_connect() {
  int err = 0;
  socklen_t len = sizeof err;
  if (getsockopt(fd_, SOL_SOCKET, SO_ERROR, &err, &len) != 0) err = errno;
  if (err != 0 || is_self_connected(fd_)) {
    connect_failed();
    return;
  }
  connecting_ = false;
  if (connect_timeout_timer_ != kNoTimer) reactor_.cancel_timer(connect_timeout_timer_);
  connect_timeout_timer_ = kNoTimer;
  backoff_ns_ = std::max<TimeNs>(config_.reconnect_min_ns, 1);
  ++connections_made_;
  open_stream(fd_);
}

void TcpClientEndpoint::connect_failed() {
  connecting_ = false;
  if (connect_timeout_timer_ != kNoTimer) reactor_.cancel_timer(connect_timeout_timer_);
  connect_timeout_timer_ = kNoTimer;
  unregister_fd();
  arm_write(false);
  if (fd_ >= 0) close(fd_);
  fd_ = -1;
  schedule_reconnect();
}

void TcpClientEndpoint::schedule_reconnect() {
  if (reconnect_timer_ != kNoTimer) return;
  const TimeNs delay = backoff_ns_;
  backoff_ns_ = std::min(backoff_ns_ * 2, std::max(config_.reconnect_max_ns, config_.reconnect_min_ns));
  try {
    reconnect_timer_ = reactor_.add_oneshot_timer(delay, [this] {
      reconnect_timer_ = kNoTimer;
      start_connect();
    });
  } catch (const IoError&) {
    ++stats_.tx_errors;
  }
}

void TcpClientEndpoint::on_closed() { schedule_reconnect(); }

void TcpClientEndpoint::handle_read() {
  if (!connecting_) StreamEndpoint::handle_read();
}

void TcpClientEndpoint::handle_canwrite() {
  if (connecting_)
    finish_connect();
  else
    StreamEndpoint::handle_canwrite();
}

void TcpClientEndpoint::handle_error() {
  if (connecting_)
    finish_connect();  // reads SO_ERROR and fails
  else
    StreamEndpoint::handle_error();
}

}  // namespace hilsim::io
