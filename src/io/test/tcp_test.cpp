#include "io/tcp.h"

#include <gtest/gtest.h>

#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "io/io_error.h"
#include "io/reactor.h"
#include "io/test/io_test_util.h"

namespace hilsim::io {
namespace {

using test::free_tcp_port;
using test::run_until;

const std::uint8_t* bytes(const std::string& s) { return reinterpret_cast<const std::uint8_t*>(s.data()); }

// everything a server heard, per connection
struct ServerLog {
  std::map<Endpoint*, std::string> data;
  std::vector<Endpoint*> ups, downs;
  void attach(TcpServerEndpoint& server) {
    server.set_receiver([this](Endpoint& from, const std::uint8_t* d, std::size_t n) {
      data[&from].append(reinterpret_cast<const char*>(d), n);
    });
    server.set_link_handler([this](Endpoint& link, LinkEvent e) {
      (e == LinkEvent::kUp ? ups : downs).push_back(&link);
      if (e == LinkEvent::kDown) data.erase(&link);  // drop references in kDown
    });
  }
};

struct Text {
  std::string text;
  Endpoint::Receiver receiver() {
    return
        [this](Endpoint&, const std::uint8_t* d, std::size_t n) { text.append(reinterpret_cast<const char*>(d), n); };
  }
};

TEST(Tcp, ServerWithTwoClientsDataBothWays) {
  Reactor reactor;
  TcpServerEndpoint server(reactor, "srv", "127.0.0.1", 0);
  ASSERT_NE(server.local_port(), 0);
  ServerLog log;
  log.attach(server);
  TcpClientEndpoint a(reactor, "a", "127.0.0.1", server.local_port());
  TcpClientEndpoint b(reactor, "b", "127.0.0.1", server.local_port());
  Text a_in, b_in;
  a.set_receiver(a_in.receiver());
  b.set_receiver(b_in.receiver());
  ASSERT_TRUE(run_until(reactor, [&] { return a.connected() && b.connected() && server.client_count() == 2; }));
  EXPECT_EQ(log.ups.size(), 2u);

  ASSERT_TRUE(a.send(bytes("hello from a"), 12));
  ASSERT_TRUE(b.send(bytes("hello from b"), 12));
  ASSERT_TRUE(run_until(reactor, [&] {
    return log.data.size() == 2 && log.data.begin()->second.size() == 12 && log.data.rbegin()->second.size() == 12;
  }));
  // each connection answers its own client only
  for (auto& [conn, text] : log.data) {
    const std::string reply = "re: " + text;
    ASSERT_TRUE(conn->send(bytes(reply), reply.size()));
  }
  ASSERT_TRUE(run_until(reactor, [&] { return a_in.text.size() == 16 && b_in.text.size() == 16; }));
  EXPECT_EQ(a_in.text, "re: hello from a");
  EXPECT_EQ(b_in.text, "re: hello from b");

  // a broadcast reaches both
  ASSERT_TRUE(server.send(bytes("!"), 1));
  ASSERT_TRUE(run_until(reactor, [&] { return a_in.text.size() == 17 && b_in.text.size() == 17; }));
  EXPECT_EQ(a_in.text.back(), '!');
  EXPECT_EQ(b_in.text.back(), '!');
  EXPECT_EQ(server.stats().rx_bytes, 24u);
  EXPECT_EQ(server.stats().tx_bytes, 34u);
  EXPECT_EQ(a.stats().tx_frames, 1u);
  EXPECT_EQ(a.connections_made(), 1u);
}

TEST(Tcp, ABatchHoldsEveryClientsWritesUntilItEnds) {
  Reactor reactor;
  TcpServerEndpoint server(reactor, "srv", "127.0.0.1", 0);
  TcpClientEndpoint a(reactor, "a", "127.0.0.1", server.local_port());
  TcpClientEndpoint b(reactor, "b", "127.0.0.1", server.local_port());
  Text a_in, b_in;
  a.set_receiver(a_in.receiver());
  b.set_receiver(b_in.receiver());
  ASSERT_TRUE(run_until(reactor, [&] { return a.connected() && b.connected() && server.client_count() == 2; }));
  {
    TxBatch batch(server);
    ASSERT_TRUE(server.send(bytes("one,"), 4));
    ASSERT_TRUE(server.send(bytes("two,"), 4));
    ASSERT_TRUE(server.send(bytes("three"), 5));
    EXPECT_EQ(server.stats().tx_frames, 0u);
    run_until(
        reactor, [] { return false; }, 20 * kNsPerMs);
    EXPECT_TRUE(a_in.text.empty() && b_in.text.empty()) << "a corked server wrote before the batch ended";
  }
  EXPECT_EQ(server.stats().tx_frames, 6u);  // three frames to each client, written at the batch's end
  ASSERT_TRUE(run_until(reactor, [&] { return a_in.text.size() == 13 && b_in.text.size() == 13; }));
  EXPECT_EQ(a_in.text, "one,two,three");
  EXPECT_EQ(b_in.text, "one,two,three");
  // a client's own batch, the same
  {
    TxBatch batch(a);
    ASSERT_TRUE(a.send(bytes("x"), 1));
    EXPECT_EQ(a.tx_queue_depth(), 1u);
  }
  EXPECT_EQ(a.tx_queue_depth(), 0u);
  EXPECT_EQ(a.stats().tx_frames, 1u);
}

TEST(Tcp, DisconnectedClientIsRemovedCleanly) {
  Reactor reactor;
  TcpServerEndpoint server(reactor, "srv", "127.0.0.1", 0);
  ServerLog log;
  log.attach(server);
  auto a = std::make_unique<TcpClientEndpoint>(reactor, "a", "127.0.0.1", server.local_port());
  TcpClientEndpoint b(reactor, "b", "127.0.0.1", server.local_port());
  ASSERT_TRUE(run_until(reactor, [&] { return a->connected() && b.connected() && server.client_count() == 2; }));
  ASSERT_TRUE(a->send(bytes("abc"), 3));
  ASSERT_TRUE(run_until(reactor, [&] { return server.stats().rx_bytes == 3; }));

  a.reset();
  ASSERT_TRUE(run_until(reactor, [&] { return server.client_count() == 1; }));
  ASSERT_EQ(log.downs.size(), 1u);
  EXPECT_TRUE(log.downs[0] == log.ups[0] || log.downs[0] == log.ups[1]);
  // the gone client's counters stay in the sum
  EXPECT_EQ(server.stats().rx_bytes, 3u);
  // the remaining client still works
  Text b_in;
  b.set_receiver(b_in.receiver());
  ASSERT_TRUE(server.send(bytes("still here"), 10));
  ASSERT_TRUE(run_until(reactor, [&] { return b_in.text == "still here"; }));
  reactor.run_once(0);  // the retired connection is destroyed after a batch
}

TEST(Tcp, ClientReconnectsAfterServerRestart) {
  Reactor reactor;
  EndpointConfig cfg;
  cfg.reconnect_min_ns = 10 * kNsPerMs;
  cfg.reconnect_max_ns = 40 * kNsPerMs;
  auto server = std::make_unique<TcpServerEndpoint>(reactor, "srv", "127.0.0.1", 0);
  const std::uint16_t port = server->local_port();
  TcpClientEndpoint client(reactor, "cli", "127.0.0.1", port, cfg);
  std::vector<LinkEvent> events;
  client.set_link_handler([&](Endpoint&, LinkEvent e) { events.push_back(e); });
  ASSERT_TRUE(run_until(reactor, [&] { return client.connected(); }));

  server.reset();
  ASSERT_TRUE(run_until(reactor, [&] { return !client.connected(); }));
  EXPECT_FALSE(client.send(bytes("lost"), 4));
  EXPECT_EQ(client.stats().tx_dropped_no_peer, 1u);
  // let it fail a few times against the closed port
  const std::uint64_t attempts = client.connect_attempts();
  ASSERT_TRUE(run_until(reactor, [&] { return client.connect_attempts() >= attempts + 2; }));
  EXPECT_FALSE(client.connected());

  server = std::make_unique<TcpServerEndpoint>(reactor, "srv2", "127.0.0.1", port);
  Text in;
  server->set_receiver(in.receiver());
  ASSERT_TRUE(run_until(reactor, [&] { return client.connected(); }));
  ASSERT_TRUE(client.send(bytes("back"), 4));
  ASSERT_TRUE(run_until(reactor, [&] { return in.text == "back"; }));
  EXPECT_EQ(client.connections_made(), 2u);
  EXPECT_EQ(events, (std::vector<LinkEvent>{LinkEvent::kUp, LinkEvent::kDown, LinkEvent::kUp}));
  EXPECT_EQ(client.current_backoff_ns(), cfg.reconnect_min_ns);  // reset by the connection
}

TEST(Tcp, BackoffDoublesUpToTheMaximum) {
  Reactor reactor;
  EndpointConfig cfg;
  cfg.reconnect_min_ns = 5 * kNsPerMs;
  cfg.reconnect_max_ns = 20 * kNsPerMs;
  TcpClientEndpoint client(reactor, "cli", "127.0.0.1", free_tcp_port(), cfg);
  // waits seen between attempts: 5 (first attempt pending), 10, 20, 20, ...
  std::vector<TimeNs> seen{client.current_backoff_ns()};
  ASSERT_TRUE(run_until(reactor, [&] {
    if (client.current_backoff_ns() != seen.back()) seen.push_back(client.current_backoff_ns());
    return client.connect_attempts() >= 6;
  }));
  if (seen.front() == 5 * kNsPerMs) seen.erase(seen.begin());
  EXPECT_EQ(seen, (std::vector<TimeNs>{10 * kNsPerMs, 20 * kNsPerMs}));
  EXPECT_EQ(client.connections_made(), 0u);
}

TEST(Tcp, ClientsBeyondTheLimitAreClosed) {
  Reactor reactor;
  EndpointConfig cfg;
  cfg.tcp_max_clients = 1;
  TcpServerEndpoint server(reactor, "srv", "127.0.0.1", 0, cfg);
  TcpClientEndpoint a(reactor, "a", "127.0.0.1", server.local_port());
  ASSERT_TRUE(run_until(reactor, [&] { return server.client_count() == 1 && a.connected(); }));
  EndpointConfig no_retry;
  no_retry.reconnect_min_ns = no_retry.reconnect_max_ns = 10 * kNsPerS;
  TcpClientEndpoint b(reactor, "b", "127.0.0.1", server.local_port(), no_retry);
  std::vector<LinkEvent> b_events;
  b.set_link_handler([&](Endpoint&, LinkEvent e) { b_events.push_back(e); });
  // b's connect completes in the kernel, then the server closes it
  ASSERT_TRUE(run_until(reactor, [&] { return b_events.size() == 2; }));
  EXPECT_EQ(b_events, (std::vector<LinkEvent>{LinkEvent::kUp, LinkEvent::kDown}));
  EXPECT_EQ(server.client_count(), 1u);
  EXPECT_EQ(server.stats().refused_clients, 1u);
  EXPECT_EQ(server.stats().rx_errors, 0u);
}

TEST(Tcp, ListenConflictNamesEndpointAddressAndError) {
  Reactor reactor;
  TcpServerEndpoint first(reactor, "first", "127.0.0.1", 0);
  const std::string port = std::to_string(first.local_port());
  try {
    TcpServerEndpoint second(reactor, "second", "127.0.0.1", first.local_port());
    FAIL() << "no exception";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()),
              "endpoint 'second' (tcp-server 127.0.0.1:" + port + "): bind: " + std::strerror(EADDRINUSE));
  }
  EXPECT_THROW(TcpClientEndpoint(reactor, "c", "127.0.0.1", 0), IoError);
  EXPECT_THROW(TcpClientEndpoint(reactor, "c", "no such host", 1), IoError);
}

}  // namespace
}  // namespace hilsim::io
