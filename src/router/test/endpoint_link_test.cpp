#include "router/endpoint_link.h"

#include <gtest/gtest.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <pty.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <arpa/inet.h>

#include <fcntl.h>

#include <map>
#include <vector>

#include "io/clock.h"
#include "io/reactor.h"
#include "io/serial.h"
#include "io/tcp.h"
#include "io/udp.h"
#include "mavlink/encoder.h"

namespace hilsim::router {
namespace {

using mavlink::Frame;

Frame heartbeat(std::uint8_t sysid, std::uint8_t compid, std::uint8_t seq = 0) {
  const std::uint8_t payload[9] = {0, 0, 0, 0, 2, 12, 0, 3, 3};
  return mavlink::encode_frame(0, payload, sizeof payload, sysid, compid, seq);
}

Frame command_long(std::uint8_t from_sys, std::uint8_t from_comp, std::uint8_t ts, std::uint8_t tc) {
  std::uint8_t payload[33] = {};
  payload[28] = 0x90;
  payload[29] = 0x01;
  payload[30] = ts;
  payload[31] = tc;
  return mavlink::encode_frame(76, payload, sizeof payload, from_sys, from_comp, 0);
}

Frame set_position_target(std::uint8_t from_sys, std::uint8_t from_comp, std::uint8_t ts, std::uint8_t tc) {
  std::uint8_t payload[53] = {};
  payload[50] = ts;
  payload[51] = tc;
  payload[52] = 1;
  return mavlink::encode_frame(84, payload, sizeof payload, from_sys, from_comp, 0);
}

// what a peer received, as (msgid, sysid) -> count
struct Inbox {
  mavlink::Parser parser;
  std::map<std::pair<std::uint32_t, int>, int> got;
  int total = 0;
  void feed(const std::uint8_t* d, std::size_t n) {
    parser.feed(d, n, [&](const Frame& f) {
      ++got[{f.msgid, f.sysid}];
      ++total;
    });
  }
  int count(std::uint32_t msgid, int sysid) const {
    auto it = got.find({msgid, sysid});
    return it == got.end() ? 0 : it->second;
  }
};

// raw fd (the master side of a pty) on the reactor
class RawFd final : public io::Pollable {
 public:
  RawFd(io::Reactor& r, int fd, Inbox& inbox) : reactor_(r), fd_(fd), inbox_(inbox) { reactor_.add(*this); }
  ~RawFd() override { reactor_.remove(*this); }
  int fd() const override { return fd_; }
  void handle_read() override {
    std::uint8_t buf[4096];
    const ssize_t n = ::read(fd_, buf, sizeof buf);
    if (n > 0) inbox_.feed(buf, static_cast<std::size_t>(n));
  }
  void write_frame(const Frame& f) { ASSERT_EQ(::write(fd_, f.data(), f.size()), static_cast<ssize_t>(f.size())); }

 private:
  io::Reactor& reactor_;
  int fd_;
  Inbox& inbox_;
};

template <class Pred>
bool run_until(io::Reactor& reactor, Pred&& done, int timeout_ms = 3000) {
  const TimeNs end = io::monotonic_now_ns() + timeout_ms * kNsPerMs;
  while (!done() && io::monotonic_now_ns() < end) reactor.run_once(5);
  // let stragglers (which must not exist) arrive too
  for (int i = 0; i < 5; ++i) reactor.run_once(2);
  return done();
}

TEST(EndpointHub, ThreeVehiclesGroundStationAndCompanionOverUdpTcpAndSerial) {
  io::Reactor reactor;
  Router router;
  EndpointHub hub(router);

  // the router's side
  auto& v1 = static_cast<io::UdpServerEndpoint&>(
      hub.attach(std::make_unique<io::UdpServerEndpoint>(reactor, "veh1", "127.0.0.1", 0)));
  auto& v2 = static_cast<io::TcpServerEndpoint&>(
      hub.attach(std::make_unique<io::TcpServerEndpoint>(reactor, "veh2", "127.0.0.1", 0)));
  int master = -1, slave = -1;
  ASSERT_EQ(openpty(&master, &slave, nullptr, nullptr, nullptr), 0);
  char slave_name[128];
  ASSERT_EQ(ttyname_r(slave, slave_name, sizeof slave_name), 0);
  termios raw{};
  tcgetattr(master, &raw);
  cfmakeraw(&raw);
  tcsetattr(master, TCSANOW, &raw);
  fcntl(master, F_SETFL, fcntl(master, F_GETFL) | O_NONBLOCK);
  hub.attach(std::make_unique<io::SerialEndpoint>(reactor, "veh3", slave_name, 921600));
  auto& gcs = static_cast<io::UdpServerEndpoint&>(
      hub.attach(std::make_unique<io::UdpServerEndpoint>(reactor, "gcs", "127.0.0.1", 0)));
  auto& comp = static_cast<io::UdpServerEndpoint&>(
      hub.attach(std::make_unique<io::UdpServerEndpoint>(reactor, "companion", "127.0.0.1", 0)));

  // the peers: three fake autopilots, a ground station and a companion
  Inbox in1, in2, in3, in_gcs, in_comp;
  io::UdpClientEndpoint ap1(reactor, "ap1", "127.0.0.1", v1.local_port());
  io::TcpClientEndpoint ap2(reactor, "ap2", "127.0.0.1", v2.local_port());
  RawFd ap3(reactor, master, in3);
  io::UdpClientEndpoint gs(reactor, "gs", "127.0.0.1", gcs.local_port());
  io::UdpClientEndpoint cc(reactor, "cc", "127.0.0.1", comp.local_port());
  ap1.set_receiver([&](io::Endpoint&, const std::uint8_t* d, std::size_t n) { in1.feed(d, n); });
  ap2.set_receiver([&](io::Endpoint&, const std::uint8_t* d, std::size_t n) { in2.feed(d, n); });
  gs.set_receiver([&](io::Endpoint&, const std::uint8_t* d, std::size_t n) { in_gcs.feed(d, n); });
  cc.set_receiver([&](io::Endpoint&, const std::uint8_t* d, std::size_t n) { in_comp.feed(d, n); });
  ASSERT_TRUE(run_until(reactor, [&] { return ap2.connected(); }));

  auto send = [](io::Endpoint& e, const Frame& f) { ASSERT_TRUE(e.send(f.data(), f.size())); };
  // UDP servers learn their peers from the first datagram: let everyone say hello once
  send(ap1, heartbeat(1, 1));
  send(gs, heartbeat(255, 190));
  send(cc, heartbeat(1, 191));
  ASSERT_TRUE(
      run_until(reactor, [&] { return v1.peer_count() == 1 && gcs.peer_count() == 1 && comp.peer_count() == 1; }));
  for (Inbox* in : {&in1, &in2, &in3, &in_gcs, &in_comp}) {
    in->got.clear();
    in->total = 0;
  }

  send(ap1, heartbeat(1, 1));
  send(ap2, heartbeat(2, 1));
  ap3.write_frame(heartbeat(3, 1));
  send(gs, heartbeat(255, 190));
  send(cc, heartbeat(1, 191));
  // each heartbeat is broadcast to the four other links
  ASSERT_TRUE(run_until(reactor, [&] {
    return in_gcs.total == 4 && in1.total == 4 && in2.total == 4 && in3.total == 4 && in_comp.total == 4;
  }));
  for (int s : {1, 2, 3}) EXPECT_EQ(in_gcs.count(0, s), s == 1 ? 2 : 1) << "gcs heard system " << s;
  EXPECT_EQ(in1.count(0, 255), 1);
  EXPECT_EQ(in3.count(0, 255), 1);
  EXPECT_EQ(in2.count(0, 1), 2);  // autopilot 1 and the companion (also system 1)

  // targeted traffic reaches its target only
  send(gs, command_long(255, 190, 2, 1));  // GCS -> vehicle 2
  send(cc, set_position_target(1, 191, 1, 1));  // companion -> vehicle 1
  send(gs, command_long(255, 190, 3, 1));  // GCS -> vehicle 3 (serial)
  send(gs, command_long(255, 190, 9, 1));  // nobody: dropped
  ASSERT_TRUE(run_until(reactor, [&] { return in2.total == 5 && in1.total == 5 && in3.total == 5; }));
  EXPECT_EQ(in2.count(76, 255), 1);
  EXPECT_EQ(in1.count(84, 1), 1);
  EXPECT_EQ(in3.count(76, 255), 1);
  EXPECT_EQ(in1.count(76, 255), 0);
  EXPECT_EQ(in_comp.total, 4);
  EXPECT_EQ(in_gcs.total, 4);
  EXPECT_EQ(router.counters().unknown_target, 1u);

  // the autopilot's answer goes to the GCS alone
  std::uint8_t ack[3] = {0x90, 0x01, 0};
  const Frame ack_frame = mavlink::encode_frame(77, ack, 3, 2, 1, 1);
  send(ap2, ack_frame);
  ASSERT_TRUE(run_until(reactor, [&] { return in_gcs.total == 5; }));
  EXPECT_EQ(in_gcs.count(77, 2), 1);
  close(master);
}

TEST(EndpointHub, DeadTcpPeerDoesNotDelayOthers) {
  io::Reactor reactor;
  Router router;
  EndpointHub hub(router);
  io::EndpointConfig small;
  small.tx_queue_frames = 64;
  small.socket_send_buffer_bytes = 4096;
  auto& tcp = static_cast<io::TcpServerEndpoint&>(
      hub.attach(std::make_unique<io::TcpServerEndpoint>(reactor, "dead", "127.0.0.1", 0, small)));
  auto& src = static_cast<io::UdpServerEndpoint&>(
      hub.attach(std::make_unique<io::UdpServerEndpoint>(reactor, "src", "127.0.0.1", 0)));
  auto& gcs = static_cast<io::UdpServerEndpoint&>(
      hub.attach(std::make_unique<io::UdpServerEndpoint>(reactor, "gcs", "127.0.0.1", 0)));

  // a TCP client that connects and never reads
  const int dead = socket(AF_INET, SOCK_STREAM, 0);
  int rcv = 4096;
  setsockopt(dead, SOL_SOCKET, SO_RCVBUF, &rcv, sizeof rcv);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(tcp.local_port());
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(connect(dead, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  ASSERT_TRUE(run_until(reactor, [&] { return tcp.client_count() == 1; }));

  Inbox in_gcs;
  io::UdpClientEndpoint ap(reactor, "ap", "127.0.0.1", src.local_port());
  io::UdpClientEndpoint gs(reactor, "gs", "127.0.0.1", gcs.local_port());
  gs.set_receiver([&](io::Endpoint&, const std::uint8_t* d, std::size_t n) { in_gcs.feed(d, n); });
  const Frame hello = heartbeat(255, 190);
  gs.send(hello.data(), hello.size());
  ASSERT_TRUE(run_until(reactor, [&] { return gcs.peer_count() == 1; }));

  // a flood from the autopilot: the GCS must get every frame, the dead client drops
  constexpr int kFrames = 5000;
  for (int i = 0; i < kFrames; ++i) {
    const Frame f = heartbeat(1, 1, static_cast<std::uint8_t>(i));
    ASSERT_TRUE(ap.send(f.data(), f.size()));
    if (i % 20 == 19) reactor.run_once(0);
  }
  ASSERT_TRUE(run_until(
      reactor, [&] { return in_gcs.total == kFrames; }, 5000))
      << in_gcs.total;
  EXPECT_GT(tcp.stats().tx_dropped_full, 0u);
  EXPECT_EQ(in_gcs.parser.counters().crc_errors, 0u);
  close(dead);
}

TEST(EndpointHub, GarbageIsCountedAndDropped) {
  io::Reactor reactor;
  Router router;
  EndpointHub hub(router);
  auto& a = static_cast<io::UdpServerEndpoint&>(
      hub.attach(std::make_unique<io::UdpServerEndpoint>(reactor, "a", "127.0.0.1", 0)));
  auto& b = static_cast<io::UdpServerEndpoint&>(
      hub.attach(std::make_unique<io::UdpServerEndpoint>(reactor, "b", "127.0.0.1", 0)));
  io::UdpClientEndpoint pa(reactor, "pa", "127.0.0.1", a.local_port());
  io::UdpClientEndpoint pb(reactor, "pb", "127.0.0.1", b.local_port());
  Inbox inb;
  pb.set_receiver([&](io::Endpoint&, const std::uint8_t* d, std::size_t n) { inb.feed(d, n); });
  const Frame hb = heartbeat(9, 1);
  pb.send(hb.data(), hb.size());
  ASSERT_TRUE(run_until(reactor, [&] { return b.peer_count() == 1; }));
  Frame corrupt = heartbeat(1, 1);
  corrupt.raw[12] ^= 0xFF;  // break the CRC
  pa.send(corrupt.data(), corrupt.size());
  const std::uint8_t junk[7] = {1, 2, 3, 0xFD, 0xFD, 9, 9};
  pa.send(junk, sizeof junk);
  const Frame good = heartbeat(1, 1);
  pa.send(good.data(), good.size());
  ASSERT_TRUE(run_until(reactor, [&] { return inb.total == 1; }));
  EXPECT_GE(hub.parser_totals().crc_errors, 1u);
  EXPECT_GT(hub.parser_totals().garbage_bytes, 0u);
}

}  // namespace
}  // namespace hilsim::router
