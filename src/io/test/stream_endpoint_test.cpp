#include "io/stream_endpoint.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "io/reactor.h"
#include "io/test/io_test_util.h"

namespace hilsim::io {
namespace {

using test::make_test_frame;
using test::run_until;
using test::TestFrameReader;

// a StreamEndpoint over one end of a Unix socket pair
class PairStream final : public StreamEndpoint {
 public:
  PairStream(Reactor& reactor, const EndpointConfig& config, int fd) : StreamEndpoint(reactor, "pair", config, true) {
    open_stream(fd);
  }
  bool armed() const { return write_armed(); }
  int closed_calls = 0;

 protected:
  void on_closed() override { ++closed_calls; }
};

struct SocketPair {
  SocketPair() {
    if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK, 0, fds) != 0) throw std::runtime_error("socketpair");
    const int small = 4096;
    setsockopt(fds[0], SOL_SOCKET, SO_SNDBUF, &small, sizeof small);
    setsockopt(fds[1], SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
  }
  ~SocketPair() {
    if (fds[1] >= 0) close(fds[1]);
  }
  int fds[2]{-1, -1};
};

TEST(StreamEndpoint, DeliversBytesAsTheyArrive) {
  Reactor reactor;
  SocketPair pair;
  PairStream stream(reactor, {}, pair.fds[0]);
  std::string got;
  stream.set_receiver([&](Endpoint& from, const std::uint8_t* d, std::size_t n) {
    EXPECT_EQ(&from, &stream);
    got.append(reinterpret_cast<const char*>(d), n);
  });
  ASSERT_EQ(write(pair.fds[1], "hello", 5), 5);
  ASSERT_TRUE(run_until(reactor, [&] { return got.size() == 5; }));
  EXPECT_EQ(got, "hello");
  EXPECT_EQ(stream.stats().rx_bytes, 5u);
  EXPECT_EQ(stream.stats().rx_packets, 1u);
}

TEST(StreamEndpoint, PartialWritesKeepTheRestOfTheFrame) {
  Reactor reactor;
  SocketPair pair;
  EndpointConfig cfg;
  cfg.tx_queue_frames = 32;
  cfg.tx_queue_bytes = 4000;
  PairStream stream(reactor, cfg, pair.fds[0]);

  // fill until refused; frame sizes that do not divide the buffers
  std::vector<std::uint32_t> accepted;
  std::uint32_t seq = 0;
  while (stream.stats().tx_dropped_full == 0) {
    const auto f = make_test_frame(seq, 97 + seq % 50);
    if (stream.send(f.data(), f.size())) accepted.push_back(seq);
    ++seq;
  }
  ASSERT_GT(stream.tx_queue_depth(), 0u);

  // read the far end in odd small chunks while the reactor flushes
  TestFrameReader reader;
  ASSERT_TRUE(run_until(reactor, [&] {
    std::uint8_t chunk[61];
    ssize_t n;
    while ((n = read(pair.fds[1], chunk, sizeof chunk)) > 0) reader.feed(chunk, static_cast<std::size_t>(n));
    return reader.sequences.size() == accepted.size();
  }));
  EXPECT_EQ(reader.sequences, accepted);
  EXPECT_EQ(reader.corrupt, 0);
  EXPECT_EQ(reader.partial_bytes(), 0u);
  EXPECT_EQ(stream.stats().tx_frames, accepted.size());
  EXPECT_FALSE(stream.armed());
}

TEST(StreamEndpoint, PeerCloseReportsDownAndDiscardsTheQueue) {
  Reactor reactor;
  SocketPair pair;
  PairStream stream(reactor, {}, pair.fds[0]);
  std::vector<LinkEvent> events;
  stream.set_link_handler([&](Endpoint&, LinkEvent e) { events.push_back(e); });
  // queue frames the far end will never read
  std::uint32_t seq = 0;
  while (stream.stats().tx_dropped_full == 0 && seq < 100000) {
    const auto f = make_test_frame(seq++, 200);
    stream.send(f.data(), f.size());
  }
  close(pair.fds[1]);
  pair.fds[1] = -1;
  ASSERT_TRUE(run_until(reactor, [&] { return !stream.connected(); }));
  EXPECT_EQ(events, std::vector<LinkEvent>{LinkEvent::kDown});
  EXPECT_EQ(stream.closed_calls, 1);
  EXPECT_EQ(stream.fd(), -1);
  EXPECT_EQ(stream.tx_queue_depth(), 0u);
  const EndpointStats s = stream.stats();
  EXPECT_GT(s.tx_discarded, 0u);
  EXPECT_EQ(s.tx_frames + s.tx_discarded, s.tx_queued);
  const std::uint8_t byte = 1;
  EXPECT_FALSE(stream.send(&byte, 1));
  EXPECT_EQ(stream.stats().tx_dropped_no_peer, 1u);
}

TEST(StreamEndpoint, DrainAtStopWritesEverythingASlowReaderTakes) {
  // a link about to close hands its peer what it still queues, not the OS's
  // buffer size worth: the reader here starts 50 ms late and reads in small pieces
  Reactor reactor;
  SocketPair pair;
  EndpointConfig cfg;
  cfg.tx_queue_frames = 64;
  cfg.tx_queue_bytes = 16000;
  PairStream stream(reactor, cfg, pair.fds[0]);
  std::vector<std::uint32_t> accepted;
  for (std::uint32_t seq = 0; stream.stats().tx_dropped_full == 0; ++seq) {
    const auto f = make_test_frame(seq, 150);
    if (stream.send(f.data(), f.size())) accepted.push_back(seq);
  }
  ASSERT_GT(stream.tx_queue_depth(), 10u) << "the socket buffer took everything: nothing left to drain";
  TestFrameReader reader;
  std::atomic<bool> stop_reading{false};
  std::thread far_end([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    std::uint8_t chunk[200];
    while (!stop_reading.load()) {
      const ssize_t n = read(pair.fds[1], chunk, sizeof chunk);
      if (n > 0)
        reader.feed(chunk, static_cast<std::size_t>(n));
      else
        std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  });
  const bool drained = stream.drain_tx(reactor.now_ns() + 5 * kNsPerS);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the reader takes the last bytes
  stop_reading = true;
  far_end.join();
  EXPECT_TRUE(drained);
  EXPECT_EQ(stream.tx_queue_depth(), 0u);
  EXPECT_EQ(reader.sequences, accepted);
  EXPECT_EQ(reader.corrupt, 0);
  EXPECT_EQ(stream.stats().tx_frames, accepted.size());
}

TEST(StreamEndpoint, DrainGivesUpAtItsDeadlineWhenNobodyReads) {
  Reactor reactor;
  SocketPair pair;
  PairStream stream(reactor, {}, pair.fds[0]);
  for (std::uint32_t seq = 0; stream.stats().tx_dropped_full == 0; ++seq) {
    const auto f = make_test_frame(seq, 200);
    stream.send(f.data(), f.size());
  }
  const std::size_t queued = stream.tx_queue_depth();
  ASSERT_GT(queued, 0u);
  const TimeNs t0 = reactor.now_ns();
  EXPECT_FALSE(stream.drain_tx(t0 + 30 * kNsPerMs));
  EXPECT_GE(reactor.now_ns() - t0, 30 * kNsPerMs);
  EXPECT_EQ(stream.tx_queue_depth(), queued)
      << "a drain that could not write must keep the queue (and the frames whole)";
  EXPECT_TRUE(stream.connected());
}

}  // namespace
}  // namespace hilsim::io
