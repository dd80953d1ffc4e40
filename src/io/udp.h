#pragma once
// UDP endpoints. Every datagram is one frame out and one receiver call in.
// The server reads datagrams in batches (recvmmsg) into slots of the
// receive buffer (rx_buffer_bytes / 16, at least 4 KiB): a larger datagram
// is dropped and counted in rx_errors.
//
// UdpServerEndpoint binds HOST:PORT (port 0: the OS picks; see local_port())
// and learns its peers from the datagrams it receives, as a GCS port does
// (QGroundControl on 14550): up to config.udp_max_peers peers with their
// last-seen time; a new peer beyond that replaces the least recently seen
// one; with config.udp_peer_timeout_ns > 0 silent peers are forgotten.
// send() queues one frame that is then sent to every learned peer; with no
// peer yet it is refused (tx_dropped_no_peer).
//
// UdpClientEndpoint sends to one fixed peer HOST:PORT from a connect()ed
// socket (local port ephemeral, or local_port if given) and only receives
// from that peer. It is always connected(); an ICMP "port unreachable" from
// a peer that is not up yet counts as a tx error.
//
// Thread safety: none; reactor thread only.

#include <netinet/in.h>

#include <cstdint>
#include <string>
#include <vector>

#include "io/endpoint.h"

namespace hilsim::io {

class UdpServerEndpoint final : public Endpoint {
 public:
  // throws IoError naming the endpoint and address (bad host, bind failure)
  UdpServerEndpoint(Reactor& reactor, std::string name, const std::string& host, std::uint16_t port,
                    const EndpointConfig& config = {});
  ~UdpServerEndpoint() override;

  int fd() const override { return fd_; }
  void handle_read() override;
  void handle_canwrite() override;
  void handle_error() override;
  bool connected() const override;

  std::uint16_t local_port() const override { return local_port_; }
  // learned peers not timed out
  std::size_t peer_count() const;
  // "a.b.c.d:port" of each learned peer (for logs and tests)
  std::vector<std::string> peer_addresses() const;

 protected:
  void flush_tx() override;

 private:
  struct Peer {
    sockaddr_in addr{};
    TimeNs last_seen_ns = 0;
  };
  bool peer_alive(const Peer& p, TimeNs now_ns) const;
  void learn_peer(const sockaddr_in& from, TimeNs now_ns);

  int fd_ = -1;
  std::uint16_t local_port_ = 0;
  std::vector<Peer> peers_;  // reserved to udp_max_peers at construction
  std::size_t next_peer_ = 0;  // peer index the front frame goes to next
  bool announced_up_ = false;
};

class UdpClientEndpoint final : public Endpoint {
 public:
  // throws IoError naming the endpoint and address (bad host, bind/connect failure)
  UdpClientEndpoint(Reactor& reactor, std::string name, const std::string& host, std::uint16_t port,
                    const EndpointConfig& config = {}, std::uint16_t local_port = 0);
  ~UdpClientEndpoint() override;

  int fd() const override { return fd_; }
  void handle_read() override;
  void handle_canwrite() override;
  void handle_error() override;
  bool connected() const override { return fd_ >= 0; }

  std::uint16_t local_port() const override { return local_port_; }

 protected:
  void flush_tx() override;

 private:
  int fd_ = -1;
  std::uint16_t local_port_ = 0;
};

}  // namespace hilsim::io
