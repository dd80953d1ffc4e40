#pragma once
// Endpoint: one link to MAVLink peers, seen as opaque byte frames. The base
// of every UDP, TCP and serial endpoint; the router holds Endpoints and
// knows nothing of sockets.
//
// Output: send() takes ONE whole frame and either queues it in the
// endpoint's bounded transmit queue (fixed frame and byte capacity,
// preallocated, no allocation per send) or refuses it (returns false and
// counts why). It never blocks and never writes part of a frame without the
// rest: a stream endpoint keeps the unsent remainder of a started frame at
// the front of its queue until it is written. A queued frame is written at
// once when the fd accepts it, else when the fd becomes writable.
// Batches: between cork() and uncork() send() only queues, and uncork()
// writes the batch with as few system calls as the kind allows (one writev
// for a stream, one sendmmsg for a UDP client): a simulator's per-exchange
// burst (HIL_GPS, HIL_SENSOR, SYSTEM_TIME...) then costs one syscall, not
// one per message. TxBatch does the pair for a scope.
//
// Input: the receiver gets, on the reactor thread, one call per datagram
// (UDP) or whatever bytes one read() returned (TCP, serial; frames may be
// split or joined). `from` is the endpoint the bytes came in on: for a
// TcpServerEndpoint that is the accepted client's TcpConnection, so a
// stream parser can be kept per connection.
//
// Link events: the link handler hears kUp/kDown when connected() changes
// (TCP client connects or loses its server, a TCP server gains or loses a
// client -- reported with the client's TcpConnection --, a UDP server learns
// its first peer, a serial device is opened or fails).
//
// Endpoints register themselves with the Reactor given to their constructor
// and deregister in their destructor; the Reactor must outlive them.
// Do not destroy an endpoint from inside its own callbacks.
//
// Thread safety: none; every call on the reactor thread.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "common/time.h"
#include "io/pollable.h"
#include "io/tx_queue.h"

namespace hilsim::io {

class Reactor;

// Counters since construction. tx_frames/tx_bytes count each copy handed to
// the OS: a frame sent to three UDP peers counts three. For a
// TcpServerEndpoint every counter is the sum over its clients (current and
// gone), except tx_dropped_no_peer, which counts send() with no client.
struct EndpointStats {
  std::uint64_t rx_bytes = 0;  // bytes received
  std::uint64_t rx_packets = 0;  // datagrams (UDP) or reads (stream) delivered
  std::uint64_t tx_bytes = 0;  // bytes handed to the OS
  std::uint64_t tx_frames = 0;  // frames completely handed to the OS
  std::uint64_t tx_queued = 0;  // frames accepted by send()
  std::uint64_t tx_dropped_full = 0;  // refused: queue full (or frame larger than the queue)
  std::uint64_t tx_dropped_no_peer = 0;  // refused: not connected / no peer learned yet
  std::uint64_t tx_discarded = 0;  // accepted, then thrown away because the link closed
  std::uint64_t tx_errors = 0;  // write errors (and empty frames)
  std::uint64_t rx_errors = 0;  // read errors, bad datagrams, failed accepts
  std::uint64_t refused_clients = 0;  // TCP server: clients beyond tcp_max_clients, closed at once
};

// Settings shared by all endpoints; each kind uses the fields named for it.
struct EndpointConfig {
  std::size_t tx_queue_frames = 256;
  std::size_t tx_queue_bytes = 64 * 1024;
  std::size_t rx_buffer_bytes = 64 * 1024;  // one read / one datagram at most
  int socket_send_buffer_bytes = 0;  // SO_SNDBUF; 0: OS default
  int socket_receive_buffer_bytes = 0;  // SO_RCVBUF; 0: OS default
  // UDP server
  std::size_t udp_max_peers = 16;  // a new peer beyond this replaces the least recently seen
  TimeNs udp_peer_timeout_ns = 0;  // forget peers silent this long; 0: never
  // TCP server
  std::size_t tcp_max_clients = 16;  // further clients are accepted and closed at once (refused_clients)
  // TCP client and serial: reconnect / reopen back-off, doubling from min to max
  TimeNs reconnect_min_ns = 50 * kNsPerMs;
  TimeNs reconnect_max_ns = 2 * kNsPerS;
  TimeNs connect_timeout_ns = 2 * kNsPerS;  // TCP client: give up a pending connect
};

enum class LinkEvent { kUp, kDown };

class Endpoint : public Pollable {
 public:
  using Receiver = std::function<void(Endpoint& from, const std::uint8_t* data, std::size_t len)>;
  using LinkHandler = std::function<void(Endpoint& link, LinkEvent event)>;

  ~Endpoint() override;

  const std::string& name() const { return name_; }
  // "udp-server 127.0.0.1:14550", "tcp 127.0.0.1:40112 -> tcp-server 127.0.0.1:5760", "serial /dev/ttyACM0 921600"
  const std::string& description() const { return description_; }

  // queue one whole frame; false if refused (see EndpointStats)
  virtual bool send(const std::uint8_t* frame, std::size_t len);
  // hold writes until uncork() (nesting counts); uncork() writes what was queued
  virtual void cork() { ++corked_; }
  virtual void uncork();
  void set_receiver(Receiver receiver) { receiver_ = std::move(receiver); }
  void set_link_handler(LinkHandler handler) { link_handler_ = std::move(handler); }

  virtual const EndpointStats& stats() const { return stats_; }
  // the local port a server or bound client has (the OS's pick for port 0); 0 when it has none
  virtual std::uint16_t local_port() const { return 0; }
  // a peer is there to send to
  virtual bool connected() const = 0;
  // frames waiting in the transmit queue now (capacity: config().tx_queue_frames)
  virtual std::size_t tx_queue_depth() const { return tx_.frames(); }
  // for a link that is about to stop: write what is queued, waiting for the
  // fd to take it until deadline_ns (monotonic) at most -- a slow reader still
  // gets a run's last frames. true when nothing is left queued.
  virtual bool drain_tx(TimeNs deadline_ns);

  const EndpointConfig& config() const { return config_; }
  Reactor& reactor() const { return reactor_; }

 protected:
  Endpoint(Reactor& reactor, std::string name, const EndpointConfig& config);

  // write queued frames until the queue is empty or the fd would block;
  // then arm_write(!tx_.empty()) as appropriate
  virtual void flush_tx() = 0;

  // register / deregister fd() with the reactor (write interest as armed)
  void register_fd();
  void unregister_fd();
  bool registered() const { return registered_; }
  // set or clear EPOLLOUT interest (no syscall when unchanged)
  void arm_write(bool on);
  bool write_armed() const { return write_armed_; }
  int corked() const { return corked_; }
  // count and hand received bytes to the receiver
  void deliver(const std::uint8_t* data, std::size_t len);
  void notify_link(Endpoint& link, LinkEvent event);
  // throw away everything queued (link closed); counts tx_discarded
  void discard_tx();

  void set_description(std::string d) { description_ = std::move(d); }
  const Receiver& receiver() const { return receiver_; }
  const LinkHandler& link_handler() const { return link_handler_; }

  Reactor& reactor_;
  EndpointConfig config_;
  TxQueue tx_;
  EndpointStats stats_;
  std::vector<std::uint8_t> rx_buffer_;

 private:
  std::string name_;
  std::string description_;
  Receiver receiver_;
  LinkHandler link_handler_;
  bool registered_ = false;
  bool write_armed_ = false;
  int corked_ = 0;
};

// cork() for a scope: the sends inside go out together when it ends
class TxBatch {
 public:
  explicit TxBatch(Endpoint& endpoint) : endpoint_(endpoint) { endpoint_.cork(); }
  ~TxBatch() { endpoint_.uncork(); }
  TxBatch(const TxBatch&) = delete;
  TxBatch& operator=(const TxBatch&) = delete;

 private:
  Endpoint& endpoint_;
};

}  // namespace hilsim::io
