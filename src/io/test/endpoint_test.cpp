#include "io/endpoint.h"

#include <gtest/gtest.h>
#include <sys/socket.h>
#include <unistd.h>

#include <numeric>
#include <string>
#include <vector>

#include "io/socket_address.h"
#include "io/tcp.h"
#include "io/test/io_test_util.h"
#include "io/udp.h"

namespace hilsim::io {
namespace {

using test::make_test_frame;
using test::run_until;
using test::TestFrameReader;

std::uint32_t burst_frame_length(std::uint32_t seq) { return 8 + (seq * 37) % 300; }

TEST(Endpoint, FullQueueRefusesWholeFramesAndNeverSplitsOne) {
  Reactor reactor;
  EndpointConfig small;
  small.tx_queue_frames = 64;
  small.tx_queue_bytes = 16 * 1024;
  small.socket_send_buffer_bytes = 8 * 1024;
  small.socket_receive_buffer_bytes = 8 * 1024;
  TcpServerEndpoint server(reactor, "srv", "127.0.0.1", 0, small);
  TestFrameReader reader;
  server.set_receiver([&](Endpoint&, const std::uint8_t* d, std::size_t n) { reader.feed(d, n); });
  TcpClientEndpoint client(reactor, "cli", "127.0.0.1", server.local_port(), small);
  ASSERT_TRUE(run_until(reactor, [&] { return client.connected() && server.client_count() == 1; }));

  // a burst with the reactor not running: kernel buffers fill, then the queue
  std::vector<std::uint32_t> accepted;
  std::uint64_t refused = 0, accepted_bytes = 0;
  for (std::uint32_t seq = 0; seq < 5000; ++seq) {
    const auto frame = make_test_frame(seq, burst_frame_length(seq));
    if (client.send(frame.data(), frame.size())) {
      accepted.push_back(seq);
      accepted_bytes += frame.size();
    } else {
      ++refused;
    }
  }
  EXPECT_GT(refused, 0u);
  EXPECT_GT(client.tx_queue_depth(), 0u);
  EXPECT_EQ(client.stats().tx_dropped_full, refused);
  EXPECT_EQ(client.stats().tx_queued, accepted.size());
  EXPECT_EQ(accepted.size() + refused, 5000u);

  // drain: exactly the accepted frames arrive, each whole, in order
  ASSERT_TRUE(run_until(reactor, [&] { return reader.sequences.size() >= accepted.size(); }));
  EXPECT_EQ(reader.corrupt, 0);
  EXPECT_EQ(reader.partial_bytes(), 0u);
  EXPECT_EQ(reader.sequences, accepted);
  EXPECT_EQ(client.stats().tx_frames, accepted.size());
  EXPECT_EQ(client.stats().tx_bytes, accepted_bytes);
  EXPECT_EQ(server.stats().rx_bytes, accepted_bytes);
  EXPECT_EQ(client.tx_queue_depth(), 0u);
}

std::uint16_t local_port_of(int fd) {
  sockaddr_in addr{};
  socklen_t len = sizeof addr;
  getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  return ntohs(addr.sin_port);
}

TEST(Endpoint, DeadPeerFillsOnlyItsOwnQueue) {
  // the mavlink-router failure that must not happen: one client that never
  // reads must not slow down the others on the same reactor
  Reactor reactor;
  EndpointConfig cfg;
  cfg.tx_queue_frames = 128;
  cfg.tx_queue_bytes = 32 * 1024;
  cfg.socket_send_buffer_bytes = 16 * 1024;
  TcpServerEndpoint server(reactor, "gcs", "127.0.0.1", 0, cfg);

  // a client that connects and never reads
  const int dead = socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(dead, 0);
  const int small = 4096;
  setsockopt(dead, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
  const sockaddr_in addr = resolve_ipv4("127.0.0.1", server.local_port(), "test");
  ASSERT_EQ(connect(dead, reinterpret_cast<const sockaddr*>(&addr), sizeof addr), 0);
  const std::string dead_address = "127.0.0.1:" + std::to_string(local_port_of(dead));

  TcpClientEndpoint live(reactor, "live", "127.0.0.1", server.local_port());
  TestFrameReader live_reader;
  live.set_receiver([&](Endpoint&, const std::uint8_t* d, std::size_t n) { live_reader.feed(d, n); });
  ASSERT_TRUE(run_until(reactor, [&] { return server.client_count() == 2 && live.connected(); }));

  // and a UDP echo pair on the same reactor
  UdpServerEndpoint udp_server(reactor, "udp-srv", "127.0.0.1", 0);
  UdpClientEndpoint udp_client(reactor, "udp-cli", "127.0.0.1", udp_server.local_port());
  udp_server.set_receiver([](Endpoint& e, const std::uint8_t* d, std::size_t n) { e.send(d, n); });
  int udp_echoes = 0;
  udp_client.set_receiver([&](Endpoint&, const std::uint8_t*, std::size_t) { ++udp_echoes; });

  constexpr int kRounds = 1000;
  constexpr int kPerRound = 10;
  std::uint32_t seq = 0;
  for (int round = 0; round < kRounds; ++round) {
    for (int k = 0; k < kPerRound; ++k) {
      const auto frame = make_test_frame(seq++, 200);
      ASSERT_TRUE(server.send(frame.data(), frame.size()));  // the live client always takes it
    }
    const std::uint8_t ping[8] = {1, 2, 3, 4, 5, 6, 7, 8};
    ASSERT_TRUE(udp_client.send(ping, sizeof ping));
    ASSERT_TRUE(run_until(reactor, [&] { return live_reader.sequences.size() == seq && udp_echoes == round + 1; }))
        << "live endpoints stalled in round " << round;
  }

  std::vector<std::uint32_t> all(seq);
  std::iota(all.begin(), all.end(), 0u);
  EXPECT_EQ(live_reader.sequences, all);
  EXPECT_EQ(live_reader.corrupt, 0);
  EXPECT_EQ(udp_echoes, kRounds);

  const TcpConnection* dead_conn = nullptr;
  const TcpConnection* live_conn = nullptr;
  for (const TcpConnection* c : server.clients()) (c->peer_address() == dead_address ? dead_conn : live_conn) = c;
  ASSERT_NE(dead_conn, nullptr);
  ASSERT_NE(live_conn, nullptr);
  EXPECT_GT(dead_conn->stats().tx_dropped_full, 0u);
  EXPECT_GT(dead_conn->tx_queue_depth(), 0u);  // still stuck: it never reads
  EXPECT_LT(dead_conn->stats().tx_frames, seq);
  EXPECT_EQ(live_conn->stats().tx_dropped_full, 0u);
  EXPECT_EQ(live_conn->stats().tx_frames, seq);
  EXPECT_EQ(server.stats().tx_dropped_full, dead_conn->stats().tx_dropped_full);
  close(dead);
}

TEST(Endpoint, RefusesWithoutPeerEmptyAndOversizedFrames) {
  Reactor reactor;
  EndpointConfig cfg;
  cfg.tx_queue_bytes = 100;
  UdpServerEndpoint server(reactor, "srv", "127.0.0.1", 0, cfg);
  const std::uint8_t frame[200] = {};
  // no peer learned yet
  EXPECT_FALSE(server.send(frame, 10));
  EXPECT_EQ(server.stats().tx_dropped_no_peer, 1u);
  EXPECT_FALSE(server.connected());

  UdpClientEndpoint client(reactor, "cli", "127.0.0.1", server.local_port(), cfg);
  EXPECT_TRUE(client.connected());
  EXPECT_FALSE(client.send(frame, 0));
  EXPECT_EQ(client.stats().tx_errors, 1u);
  EXPECT_FALSE(client.send(frame, 101));  // larger than the whole queue
  EXPECT_EQ(client.stats().tx_dropped_full, 1u);
  EXPECT_TRUE(client.send(frame, 100));
  EXPECT_EQ(client.stats().tx_queued, 1u);
  EXPECT_EQ(client.name(), "cli");
}

}  // namespace
}  // namespace hilsim::io
