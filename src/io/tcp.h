#pragma once
// TCP endpoints (IPv4, TCP_NODELAY on every connection).
//
// TcpServerEndpoint listens on HOST:PORT (port 0: the OS picks; see
// local_port()). Design: the server KEEPS its clients. Each accepted client
// is a TcpConnection (an Endpoint with its own transmit queue and stats)
// owned by the server:
//   - server.send() queues the frame on every client (true if at least one
//     took it); a client that does not read fills only its own queue.
//   - the server's receiver is called with the TcpConnection the bytes came
//     from, so a parser can be kept per connection; conn.send() answers that
//     client only.
//   - the server's link handler hears kUp with the new TcpConnection when a
//     client is accepted and kDown when it disconnects. After kDown the
//     TcpConnection is destroyed at the end of the reactor's current batch:
//     drop every reference to it in the kDown handler.
//   - server.stats() sums its clients' counters (current and gone).
//
// TcpClientEndpoint connects to HOST:PORT without blocking and keeps
// trying: after a failed connect, a connect that takes longer than
// config.connect_timeout_ns, or a lost connection, it waits
// config.reconnect_min_ns, doubling up to config.reconnect_max_ns, then tries
// again (the wait resets after a connection is made). Waits are reactor
// one-shot timers. While not connected send() is refused (tx_dropped_no_peer).
//
// Thread safety: none; reactor thread only.

#include <netinet/in.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "io/reactor.h"
#include "io/stream_endpoint.h"

namespace hilsim::io {

class TcpServerEndpoint;

// One accepted client of a TcpServerEndpoint; made and owned by the server.
class TcpConnection final : public StreamEndpoint {
 public:
  // made by the server, which then hands it the accepted fd
  TcpConnection(TcpServerEndpoint& server, std::string name, const sockaddr_in& peer);
  ~TcpConnection() override;

  // "a.b.c.d:port" of the client
  const std::string& peer_address() const { return peer_address_; }

 protected:
  void on_closed() override;

 private:
  TcpServerEndpoint* server_;  // cleared when the server lets go of this connection
  std::string peer_address_;
  friend class TcpServerEndpoint;
};

class TcpServerEndpoint final : public Endpoint {
 public:
  // throws IoError naming the endpoint and address (bad host, bind/listen failure)
  TcpServerEndpoint(Reactor& reactor, std::string name, const std::string& host, std::uint16_t port,
                    const EndpointConfig& config = {});
  ~TcpServerEndpoint() override;

  // the listening socket; readable when a client is waiting to be accepted
  int fd() const override { return fd_; }
  void handle_read() override;
  void handle_error() override;

  bool send(const std::uint8_t* frame, std::size_t len) override;
  // a batch holds every client's writes
  void cork() override;
  void uncork() override;
  bool connected() const override { return !clients_.empty(); }
  const EndpointStats& stats() const override;
  // the fullest client queue
  std::size_t tx_queue_depth() const override;
  // every client's queue
  bool drain_tx(TimeNs deadline_ns) override;

  std::uint16_t local_port() const override { return local_port_; }
  std::size_t client_count() const { return clients_.size(); }
  // the connected clients, oldest first (valid until the next reactor batch)
  std::vector<TcpConnection*> clients() const;

 protected:
  void flush_tx() override {}

 private:
  friend class TcpConnection;
  void on_client_closed(TcpConnection& conn);
  void sweep_closed();
  static void add_stats(EndpointStats& sum, const EndpointStats& s);

  int fd_ = -1;
  std::uint16_t local_port_ = 0;
  std::vector<std::unique_ptr<TcpConnection>> clients_;
  int broadcasting_ = 0;  // > 0 while send() walks clients_
  bool closed_pending_ = false;
  std::uint64_t next_client_number_ = 1;
  EndpointStats closed_stats_;  // counters of clients already gone
  mutable EndpointStats sum_stats_;
};

class TcpClientEndpoint final : public StreamEndpoint {
 public:
  // throws IoError naming the endpoint and address for a bad host; an
  // unreachable server is not an error (it keeps retrying)
  TcpClientEndpoint(Reactor& reactor, std::string name, const std::string& host, std::uint16_t port,
                    const EndpointConfig& config = {});
  ~TcpClientEndpoint() override;

  void handle_read() override;
  void handle_canwrite() override;
  void handle_error() override;

  // connect attempts so far, and how many of them succeeded
  std::uint64_t connect_attempts() const { return connect_attempts_; }
  std::uint64_t connections_made() const { return connections_made_; }
  // the wait before the next attempt
  TimeNs current_backoff_ns() const { return backoff_ns_; }

 protected:
  void on_closed() override;

 private:
  void start_connect();
  void finish_connect();
  void connect_failed();
  void schedule_reconnect();
  void cancel_timers();

  sockaddr_in peer_{};
  bool connecting_ = false;
  TimeNs backoff_ns_ = 0;
  TimerId reconnect_timer_ = kNoTimer;
  TimerId connect_timeout_timer_ = kNoTimer;
  std::uint64_t connect_attempts_ = 0;
  std::uint64_t connections_made_ = 0;
};

}  // namespace hilsim::io
