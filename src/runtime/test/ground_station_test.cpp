// The ground-station thread on its own: it routes what a vehicle's thread
// posts, and it sleeps while nothing is posted (no polling tick).
#include "runtime/ground_station.h"

#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "io/clock.h"
#include "mavlink/encoder.h"
#include "mavlink/messages.h"
#include "mavlink/parser.h"

namespace hilsim::runtime {
namespace {

// a UDP socket on a port from the OS, where the ground station sends
struct Listener {
  int fd = socket(AF_INET, SOCK_DGRAM, 0);
  std::uint16_t port = 0;
  Listener() {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
    socklen_t len = sizeof a;
    getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
    port = ntohs(a.sin_port);
  }
  ~Listener() { close(fd); }
  // heartbeats heard within the limit (the limit is a safety net, not a timing assertion)
  int count_heartbeats(int want, int limit_ms = 5000) {
    mavlink::Parser parser;
    int n = 0;
    const TimeNs deadline = io::monotonic_now_ns() + limit_ms * kNsPerMs;
    while (n < want && io::monotonic_now_ns() < deadline) {
      pollfd p{fd, POLLIN, 0};
      if (poll(&p, 1, 50) <= 0) continue;
      std::uint8_t buf[2048];
      const ssize_t got = recv(fd, buf, sizeof buf, 0);
      if (got > 0)
        parser.feed(buf, static_cast<std::size_t>(got), [&](const mavlink::Frame& f) {
          if (f.msgid == mavlink::Heartbeat::kId) ++n;
        });
    }
    return n;
  }
};

mavlink::Frame heartbeat(std::uint8_t seq) {
  mavlink::Heartbeat hb;
  hb.type = 2;
  hb.autopilot = 12;
  return mavlink::pack(hb, 1, 1, seq);
}

TEST(GroundStation, RoutesWhatAVehiclePostsAndSleepsWhileNothingIs) {
  Listener gcs;
  GroundStationOptions o;
  o.realtime = false;
  GroundStation station(o);
  station.add_endpoint("udp:127.0.0.1:" + std::to_string(gcs.port));
  router::QueueLink link("v1", 256);
  Shard shard(ShardOptions{}, {});
  station.add_vehicle(link, shard);
  station.start();

  // idle: however long it waits, the thread makes only its start-up pass
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_LE(station.passes(), 1u) << "an idle ground station woke to route";

  // a burst from the vehicle's thread is routed, in far fewer passes than frames
  for (int i = 0; i < 50; ++i) ASSERT_TRUE(link.post(heartbeat(static_cast<std::uint8_t>(i)), io::monotonic_now_ns()));
  EXPECT_EQ(gcs.count_heartbeats(50), 50);
  const std::uint64_t after_burst = station.passes();
  EXPECT_GE(after_burst, 2u);
  EXPECT_LT(after_burst, 50u);

  // posts spaced out are each routed (the bell rings again after every pass;
  // a post can also ride on a pass still draining, so no pass count is asserted)
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(link.post(heartbeat(static_cast<std::uint8_t>(100 + i)), io::monotonic_now_ns()));
    EXPECT_EQ(gcs.count_heartbeats(1), 1) << "post " << i << " was not routed";
  }
  // and idle again (after a pass that may still be due at the period mark): no more passes
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const std::uint64_t settled = station.passes();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(station.passes(), settled);
  station.request_stop();
  station.join();
}

}  // namespace
}  // namespace hilsim::runtime
