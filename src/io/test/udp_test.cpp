#include "io/udp.h"

#include <gtest/gtest.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "io/io_error.h"
#include "io/reactor.h"
#include "io/test/io_test_util.h"

namespace hilsim::io {
namespace {

using test::run_until;

const std::uint8_t* bytes(const std::string& s) { return reinterpret_cast<const std::uint8_t*>(s.data()); }

struct Inbox {
  std::vector<std::string> datagrams;
  Endpoint::Receiver receiver() {
    return [this](Endpoint&, const std::uint8_t* d, std::size_t n) {
      datagrams.emplace_back(reinterpret_cast<const char*>(d), n);
    };
  }
};

TEST(Udp, ServerLearnsTwoPeersAndRepliesToBoth) {
  Reactor reactor;
  UdpServerEndpoint server(reactor, "gcs", "127.0.0.1", 0);
  ASSERT_NE(server.local_port(), 0);
  EXPECT_EQ(server.description(), "udp-server 127.0.0.1:" + std::to_string(server.local_port()));
  Inbox server_in, a_in, b_in;
  server.set_receiver(server_in.receiver());
  int ups = 0;
  server.set_link_handler([&](Endpoint& link, LinkEvent e) {
    EXPECT_EQ(&link, &server);
    if (e == LinkEvent::kUp) ++ups;
  });
  UdpClientEndpoint a(reactor, "a", "127.0.0.1", server.local_port());
  UdpClientEndpoint b(reactor, "b", "127.0.0.1", server.local_port());
  a.set_receiver(a_in.receiver());
  b.set_receiver(b_in.receiver());

  ASSERT_TRUE(a.send(bytes("from-a"), 6));
  ASSERT_TRUE(b.send(bytes("from-b"), 6));
  ASSERT_TRUE(run_until(reactor, [&] { return server_in.datagrams.size() == 2; }));
  std::sort(server_in.datagrams.begin(), server_in.datagrams.end());
  EXPECT_EQ(server_in.datagrams, (std::vector<std::string>{"from-a", "from-b"}));
  EXPECT_EQ(server.peer_count(), 2u);
  EXPECT_EQ(ups, 1);
  auto peers = server.peer_addresses();
  std::sort(peers.begin(), peers.end());
  std::vector<std::string> expected{"127.0.0.1:" + std::to_string(a.local_port()),
                                    "127.0.0.1:" + std::to_string(b.local_port())};
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(peers, expected);

  ASSERT_TRUE(server.send(bytes("reply"), 5));
  ASSERT_TRUE(run_until(reactor, [&] { return a_in.datagrams.size() == 1 && b_in.datagrams.size() == 1; }));
  EXPECT_EQ(a_in.datagrams[0], "reply");
  EXPECT_EQ(b_in.datagrams[0], "reply");
  // one send, two copies
  EXPECT_EQ(server.stats().tx_queued, 1u);
  EXPECT_EQ(server.stats().tx_frames, 2u);
  EXPECT_EQ(server.stats().tx_bytes, 10u);
  EXPECT_EQ(server.stats().rx_packets, 2u);
  EXPECT_EQ(server.stats().rx_bytes, 12u);
}

TEST(Udp, ClientRoundTripKeepsDatagramBoundaries) {
  Reactor reactor;
  UdpServerEndpoint server(reactor, "srv", "127.0.0.1", 0);
  server.set_receiver([](Endpoint& e, const std::uint8_t* d, std::size_t n) { e.send(d, n); });  // echo
  UdpClientEndpoint client(reactor, "cli", "127.0.0.1", server.local_port());
  Inbox in;
  client.set_receiver(in.receiver());
  const std::vector<std::string> sent{std::string(1, 'x'), std::string(200, 'y'), std::string(1000, 'z')};
  for (const auto& s : sent) ASSERT_TRUE(client.send(bytes(s), s.size()));
  ASSERT_TRUE(run_until(reactor, [&] { return in.datagrams.size() == 3; }));
  EXPECT_EQ(in.datagrams, sent);
  EXPECT_EQ(client.stats().tx_frames, 3u);
  EXPECT_EQ(client.stats().rx_bytes, 1201u);
}

TEST(Udp, CorkedClientSendsTheBatchAtUncorkAsSeparateDatagrams) {
  Reactor reactor;
  UdpServerEndpoint server(reactor, "srv", "127.0.0.1", 0);
  Inbox in;
  server.set_receiver(in.receiver());
  UdpClientEndpoint client(reactor, "cli", "127.0.0.1", server.local_port());
  // more than one sendmmsg's worth, of different sizes, in order
  std::vector<std::string> sent;
  for (int i = 0; i < 40; ++i) sent.push_back(std::to_string(i) + std::string(static_cast<std::size_t>(i * 7), 'q'));
  {
    TxBatch batch(client);
    {
      TxBatch nested(client);  // nesting: only the outer end writes
      for (const auto& s : sent) ASSERT_TRUE(client.send(bytes(s), s.size()));
    }
    EXPECT_EQ(client.stats().tx_frames, 0u);
    EXPECT_EQ(client.tx_queue_depth(), sent.size());
    run_until(
        reactor, [] { return false; }, 20 * kNsPerMs);
    EXPECT_TRUE(in.datagrams.empty()) << "a corked endpoint wrote before uncork";
  }
  EXPECT_EQ(client.tx_queue_depth(), 0u);
  ASSERT_TRUE(run_until(reactor, [&] { return in.datagrams.size() == sent.size(); }));
  EXPECT_EQ(in.datagrams, sent);
  EXPECT_EQ(client.stats().tx_frames, sent.size());
  // after the batch, sends go out at once again
  ASSERT_TRUE(client.send(bytes("after"), 5));
  EXPECT_EQ(client.tx_queue_depth(), 0u);
  ASSERT_TRUE(run_until(reactor, [&] { return in.datagrams.size() == sent.size() + 1; }));
  EXPECT_EQ(in.datagrams.back(), "after");
}

TEST(Udp, NewPeerBeyondTheLimitReplacesTheLeastRecentlySeen) {
  Reactor reactor;
  EndpointConfig cfg;
  cfg.udp_max_peers = 2;
  UdpServerEndpoint server(reactor, "srv", "127.0.0.1", 0, cfg);
  int received = 0;
  server.set_receiver([&](Endpoint&, const std::uint8_t*, std::size_t) { ++received; });
  UdpClientEndpoint c1(reactor, "c1", "127.0.0.1", server.local_port());
  UdpClientEndpoint c2(reactor, "c2", "127.0.0.1", server.local_port());
  UdpClientEndpoint c3(reactor, "c3", "127.0.0.1", server.local_port());
  Inbox in1, in2, in3;
  c1.set_receiver(in1.receiver());
  c2.set_receiver(in2.receiver());
  c3.set_receiver(in3.receiver());
  // one after the other, so c1 is the least recently seen
  int expected = 0;
  for (UdpClientEndpoint* c : {&c1, &c2, &c3}) {
    ASSERT_TRUE(c->send(bytes("hi"), 2));
    ++expected;
    ASSERT_TRUE(run_until(reactor, [&] { return received == expected; }));
  }
  EXPECT_EQ(server.peer_count(), 2u);
  ASSERT_TRUE(server.send(bytes("all"), 3));
  ASSERT_TRUE(run_until(reactor, [&] { return in2.datagrams.size() == 1 && in3.datagrams.size() == 1; }));
  reactor.run_once(20);
  EXPECT_TRUE(in1.datagrams.empty());
}

TEST(Udp, SilentPeersAreForgottenAfterTheTimeout) {
  Reactor reactor;
  EndpointConfig cfg;
  cfg.udp_peer_timeout_ns = 30 * kNsPerMs;
  UdpServerEndpoint server(reactor, "srv", "127.0.0.1", 0, cfg);
  UdpClientEndpoint client(reactor, "cli", "127.0.0.1", server.local_port());
  ASSERT_TRUE(client.send(bytes("hi"), 2));
  ASSERT_TRUE(run_until(reactor, [&] { return server.peer_count() == 1; }));
  ASSERT_TRUE(run_until(reactor, [&] { return server.peer_count() == 0; }));
  EXPECT_FALSE(server.connected());
  EXPECT_FALSE(server.send(bytes("x"), 1));
  EXPECT_EQ(server.stats().tx_dropped_no_peer, 1u);
}

TEST(Udp, ClientBindsAConfiguredLocalPort) {
  Reactor reactor;
  UdpServerEndpoint server(reactor, "srv", "127.0.0.1", 0);
  // a free UDP port: bind one and let it go
  std::uint16_t port = 0;
  {
    UdpServerEndpoint probe(reactor, "probe", "127.0.0.1", 0);
    port = probe.local_port();
  }
  UdpClientEndpoint client(reactor, "cli", "127.0.0.1", server.local_port(), {}, port);
  EXPECT_EQ(client.local_port(), port);
  ASSERT_TRUE(client.send(bytes("hi"), 2));
  ASSERT_TRUE(run_until(reactor, [&] { return server.peer_count() == 1; }));
  EXPECT_EQ(server.peer_addresses().at(0), "127.0.0.1:" + std::to_string(port));
}

TEST(Udp, BindConflictNamesEndpointAddressAndError) {
  Reactor reactor;
  UdpServerEndpoint first(reactor, "first", "127.0.0.1", 0);
  const std::string port = std::to_string(first.local_port());
  try {
    UdpServerEndpoint second(reactor, "second", "127.0.0.1", first.local_port());
    FAIL() << "no exception";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()),
              "endpoint 'second' (udp-server 127.0.0.1:" + port + "): bind: " + std::strerror(EADDRINUSE));
  }
  EXPECT_THROW(UdpClientEndpoint(reactor, "c", "127.0.0.1", 0), IoError);
}

TEST(Udp, UnreachablePeerIsCountedNotThrown) {
  Reactor reactor;
  std::uint16_t port = 0;
  {
    UdpServerEndpoint probe(reactor, "probe", "127.0.0.1", 0);
    port = probe.local_port();
  }
  UdpClientEndpoint client(reactor, "cli", "127.0.0.1", port);
  // each send draws an ICMP port-unreachable, seen by the next call
  ASSERT_TRUE(run_until(reactor, [&] {
    const std::uint8_t x = 1;
    client.send(&x, 1);
    return client.stats().tx_errors > 0;
  }));
  EXPECT_GT(client.stats().tx_frames, 0u);
  EXPECT_TRUE(client.connected());
}

}  // namespace
}  // namespace hilsim::io
