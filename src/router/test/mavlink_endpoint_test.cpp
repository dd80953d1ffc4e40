#include "router/mavlink_endpoint.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <vector>

#include "io/tcp.h"
#include "io/udp.h"
#include "mavlink/encoder.h"

namespace hilsim::router {
namespace {

mavlink::Frame heartbeat(std::uint8_t seq) {
  const std::uint8_t payload[9] = {0, 0, 0, 0, 2, 12, 0, 3, 3};
  return mavlink::encode_frame(0, payload, sizeof payload, 1, 1, seq);
}

sockaddr_in loopback(std::uint16_t port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  return a;
}

void pump(io::Reactor& r, int rounds = 10) {
  for (int i = 0; i < rounds; ++i) r.run_once(5);
}

struct Seen {
  std::vector<std::uint8_t> seqs;
  std::vector<TimeNs> rx;
};

TEST(MavlinkEndpoint, DeliversWholeFramesWithTheReceiveTimeAndCountsGarbage) {
  io::Reactor reactor;
  Seen seen;
  MavlinkEndpoint ep(reactor, std::make_unique<io::UdpServerEndpoint>(reactor, "t", "127.0.0.1", 0),
                     [&](const mavlink::Frame& f, TimeNs rx_ns) {
                       seen.seqs.push_back(f.seq);
                       seen.rx.push_back(rx_ns);
                     });
  const auto port = static_cast<io::UdpServerEndpoint&>(ep.endpoint()).local_port();
  const int fd = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  const sockaddr_in to = loopback(port);
  auto send_bytes = [&](const std::uint8_t* d, std::size_t n) {
    ASSERT_EQ(sendto(fd, d, n, 0, reinterpret_cast<const sockaddr*>(&to), sizeof to), static_cast<ssize_t>(n));
  };
  int reads = 0;
  ep.set_after_read([&] { ++reads; });
  const TimeNs before = reactor.now_ns();
  // a frame split over two datagrams, garbage, then a whole frame
  const mavlink::Frame a = heartbeat(7), b = heartbeat(8);
  send_bytes(a.data(), 5);
  pump(reactor);
  send_bytes(a.data() + 5, a.size() - 5);
  const std::uint8_t junk[6] = {0x01, 0x02, 0x03, 0x04, 0x05, 0x06};
  send_bytes(junk, sizeof junk);
  send_bytes(b.data(), b.size());
  pump(reactor);
  ASSERT_EQ(seen.seqs, (std::vector<std::uint8_t>{7, 8}));
  EXPECT_GE(seen.rx[0], before);
  EXPECT_LE(seen.rx[1], reactor.now_ns());
  EXPECT_EQ(ep.parser_counters().frames_ok, 2u);
  EXPECT_EQ(ep.parser_counters().garbage_bytes, sizeof junk);
  EXPECT_EQ(reads, 4);  // one per datagram

  // a closed gate drops the bytes unparsed
  ep.set_input_gate([](TimeNs) { return false; });
  send_bytes(a.data(), a.size());
  pump(reactor);
  EXPECT_EQ(seen.seqs.size(), 2u);
  ep.set_input_gate(nullptr);

  // frames out reach the sender
  EXPECT_TRUE(ep.send(heartbeat(9)));
  pump(reactor);
  pollfd p{fd, POLLIN, 0};
  ASSERT_GT(poll(&p, 1, 500), 0);
  std::uint8_t buf[300];
  const ssize_t n = recv(fd, buf, sizeof buf, 0);
  EXPECT_EQ(n, static_cast<ssize_t>(heartbeat(9).size()));
  close(fd);
}

TEST(MavlinkEndpoint, AnImpairedLinkDelaysEachWayAndLosesWhatItIsTold) {
  // in: 30 ms late, with the release time as the receive time; out: half lost
  io::Reactor reactor;
  Seen seen;
  MavlinkEndpoint ep(reactor, std::make_unique<io::UdpServerEndpoint>(reactor, "t", "127.0.0.1", 0),
                     [&](const mavlink::Frame& f, TimeNs rx_ns) {
                       seen.seqs.push_back(f.seq);
                       seen.rx.push_back(rx_ns);
                     });
  ImpairmentConfig in, out;
  in.latency_ms = 30;
  out.loss_pct = 50;
  out.seed = 9;
  ep.impair(in, out);
  ASSERT_NE(ep.rx_impaired(), nullptr);
  ASSERT_NE(ep.tx_impaired(), nullptr);
  const auto port = static_cast<io::UdpServerEndpoint&>(ep.endpoint()).local_port();
  const int fd = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  const sockaddr_in to = loopback(port);
  const mavlink::Frame a = heartbeat(1);
  const TimeNs sent = reactor.now_ns();
  ASSERT_EQ(sendto(fd, a.data(), a.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to),
            static_cast<ssize_t>(a.size()));
  pump(reactor, 3);  // 15 ms at most: read and held, not delivered
  EXPECT_TRUE(seen.seqs.empty()) << "a frame 30 ms late came early";
  for (int i = 0; i < 20 && seen.seqs.empty(); ++i) reactor.run_once(10);
  ASSERT_EQ(seen.seqs, std::vector<std::uint8_t>{1});
  EXPECT_GE(seen.rx[0] - sent, 30 * kNsPerMs);
  EXPECT_EQ(ep.rx_impaired()->counters().delivered, 1u);

  // out: 400 frames, about half reach the peer (the endpoint learned it from the frame above)
  for (int i = 0; i < 400; ++i) EXPECT_TRUE(ep.send(heartbeat(static_cast<std::uint8_t>(i))));
  pump(reactor);
  int got = 0;
  std::uint8_t buf[300];
  while (true) {
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, 50) <= 0) break;
    if (recv(fd, buf, sizeof buf, 0) > 0) ++got;
  }
  const ImpairmentCounters& k = ep.tx_impaired()->counters();
  EXPECT_EQ(k.frames, 400u);
  EXPECT_EQ(static_cast<std::uint64_t>(got), k.delivered);
  EXPECT_EQ(k.lost + k.delivered, 400u);
  EXPECT_NEAR(got, 200, 60);  // 6 sigma of a fair coin over 400
  EXPECT_NE(ep.tx_impaired()->summary("out").find("impaired out (loss 50 %): 400 frames"), std::string::npos)
      << ep.tx_impaired()->summary("out");
  close(fd);
}

TEST(MavlinkEndpoint, ANewConnectionStartsWithAnEmptyParser) {
  io::Reactor reactor;
  Seen seen;
  std::vector<io::LinkEvent> events;
  MavlinkEndpoint ep(reactor, std::make_unique<io::TcpServerEndpoint>(reactor, "t", "127.0.0.1", 0),
                     [&](const mavlink::Frame& f, TimeNs) { seen.seqs.push_back(f.seq); });
  ep.set_link_handler([&](io::Endpoint&, io::LinkEvent e) { events.push_back(e); });
  const auto port = static_cast<io::TcpServerEndpoint&>(ep.endpoint()).local_port();
  const sockaddr_in to = loopback(port);
  auto connect_client = [&] {
    const int fd = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    EXPECT_EQ(connect(fd, reinterpret_cast<const sockaddr*>(&to), sizeof to), 0);
    pump(reactor);
    return fd;
  };
  // half a frame, then the connection drops
  int fd = connect_client();
  const mavlink::Frame a = heartbeat(1), b = heartbeat(2);
  ASSERT_EQ(write(fd, a.data(), 8), 8);
  pump(reactor);
  close(fd);
  pump(reactor);
  // the next connection's frame is read from its first byte, not glued to the old half
  fd = connect_client();
  ASSERT_EQ(write(fd, b.data(), b.size()), static_cast<ssize_t>(b.size()));
  pump(reactor);
  close(fd);
  pump(reactor);
  EXPECT_EQ(seen.seqs, (std::vector<std::uint8_t>{2}));
  EXPECT_EQ(events, (std::vector<io::LinkEvent>{io::LinkEvent::kUp, io::LinkEvent::kDown, io::LinkEvent::kUp,
                                                io::LinkEvent::kDown}));
}

}  // namespace
}  // namespace hilsim::router
