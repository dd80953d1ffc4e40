#include "router/link_impairment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "io/clock.h"
#include "io/reactor.h"
#include "io/udp.h"
#include "mavlink/encoder.h"
#include "mavlink/parser.h"
#include "router/endpoint_link.h"

namespace hilsim::router {
namespace {

struct Copy {
  std::uint64_t frame;
  TimeNs release_ns;
};

// offer n frames of `bytes`, one every `gap_ns`, and collect the copies' release times
std::vector<Copy> run(const ImpairmentConfig& c, int n, std::size_t bytes = 40, TimeNs gap_ns = kNsPerMs) {
  LinkImpairment imp(c);
  std::vector<Copy> out;
  for (int i = 0; i < n; ++i) {
    std::array<TimeNs, 2> due{};
    const int k = imp.admit(static_cast<TimeNs>(i) * gap_ns, bytes, 0, due);
    for (int j = 0; j < k; ++j) out.push_back({static_cast<std::uint64_t>(i), due[static_cast<std::size_t>(j)]});
  }
  return out;
}

TEST(LinkImpairment, LossAndDuplicatesAtTheirRatesAndTheSameSeedGivesTheSameRun) {
  ImpairmentConfig c;
  c.loss_pct = 5;
  c.duplicate_pct = 2;
  c.seed = 11;
  const int n = 100000;
  const std::vector<Copy> a = run(c, n);
  LinkImpairment imp(c);
  std::array<TimeNs, 2> due{};
  for (int i = 0; i < n; ++i) imp.admit(0, 40, 0, due);
  const double lost = static_cast<double>(imp.counters().lost) / n;
  const double dup = static_cast<double>(imp.counters().duplicated) / n;
  // binomial: 5 % of 1e5 has a standard deviation of 0.07 %; these bounds are 6 sigma
  EXPECT_NEAR(lost, 0.05, 0.0042);
  EXPECT_NEAR(dup, 0.02 * 0.95, 0.0027);
  EXPECT_EQ(static_cast<std::uint64_t>(a.size()), n - imp.counters().lost + imp.counters().duplicated);
  const std::vector<Copy> b = run(c, n);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    ASSERT_TRUE(a[i].frame == b[i].frame && a[i].release_ns == b[i].release_ns);
  c.seed = 12;
  const std::vector<Copy> other = run(c, n);
  EXPECT_NE(other.size(), a.size()) << "another seed, other losses";
}

TEST(LinkImpairment, LatencyAndJitterKeepTheOrderReorderBreaksIt) {
  ImpairmentConfig c;
  c.latency_ms = 40;
  c.jitter_ms = 10;
  const std::vector<Copy> a = run(c, 5000);
  ASSERT_EQ(a.size(), 5000u);
  TimeNs last = 0, max_delay = 0;
  for (const Copy& x : a) {
    const TimeNs sent = static_cast<TimeNs>(x.frame) * kNsPerMs;
    EXPECT_GE(x.release_ns - sent, 40 * kNsPerMs);
    max_delay = std::max(max_delay, x.release_ns - sent);
    EXPECT_GE(x.release_ns, last) << "jitter alone never reorders";
    last = x.release_ns;
  }
  // frames 1 ms apart with up to 10 ms of jitter: order costs a little more than 50 ms at worst
  EXPECT_LT(max_delay, 61 * kNsPerMs);
  EXPECT_GT(max_delay, 48 * kNsPerMs);
  c.reorder_pct = 10;
  LinkImpairment imp(c);
  std::vector<Copy> b;
  for (int i = 0; i < 5000; ++i) {
    std::array<TimeNs, 2> due{};
    if (imp.admit(static_cast<TimeNs>(i) * kNsPerMs, 40, 0, due)) b.push_back({static_cast<std::uint64_t>(i), due[0]});
  }
  int overtaken = 0;
  for (std::size_t i = 1; i < b.size(); ++i) overtaken += b[i].release_ns < b[i - 1].release_ns;
  EXPECT_GT(overtaken, 300);
  EXPECT_NEAR(static_cast<double>(imp.counters().reordered) / 5000, 0.10, 0.03);
}

TEST(LinkImpairment, ABandwidthCapQueuesFramesAndOverflowDrops) {
  ImpairmentConfig c;
  c.rate_kbps = 57.6;  // a 57600 baud radio, 8 bits a byte (no start/stop bits counted)
  // 100 frames of 72 bytes at once: 72 * 8 / 57600 = 10 ms each, the last leaves at 1 s
  const std::vector<Copy> a = run(c, 100, 72, 0);
  ASSERT_EQ(a.size(), 100u);
  EXPECT_EQ(a.front().release_ns, 10 * kNsPerMs);
  EXPECT_EQ(a.back().release_ns, 1000 * kNsPerMs);
  LinkImpairment imp(c);
  std::array<TimeNs, 2> due{};
  EXPECT_EQ(imp.admit(0, 72, c.max_queue_frames, due), 0) << "a full radio buffer drops";
  EXPECT_EQ(imp.counters().overflow, 1u);
}

mavlink::Frame heartbeat(std::uint8_t seq) {
  const std::uint8_t payload[9] = {0, 0, 0, 0, 2, 12, 0, 3, 3};
  return mavlink::encode_frame(0, payload, sizeof payload, 1, 1, seq);
}

TEST(ImpairedPath, HoldsFramesTillDueOnTheReactorAndKeepsTheirOrder) {
  io::Reactor reactor;
  ImpairmentConfig c;
  c.latency_ms = 30;
  c.jitter_ms = 5;
  std::vector<std::uint8_t> seqs;
  std::vector<TimeNs> late_ns;
  TimeNs first_push = 0;
  ImpairedPath path(reactor, c, [&](const mavlink::Frame& f, TimeNs due_ns) {
    seqs.push_back(f.seq);
    late_ns.push_back(reactor.now_ns() - due_ns);
  });
  first_push = reactor.now_ns();
  for (std::uint8_t i = 0; i < 50; ++i) path.push(heartbeat(i));
  EXPECT_EQ(path.in_flight(), 50u);
  EXPECT_TRUE(seqs.empty()) << "nothing before its latency";
  const TimeNs end = io::monotonic_now_ns() + 2 * kNsPerS;
  while (seqs.size() < 50 && io::monotonic_now_ns() < end) reactor.run_once(5);
  ASSERT_EQ(seqs.size(), 50u);
  for (std::uint8_t i = 0; i < 50; ++i) EXPECT_EQ(seqs[i], i);
  for (TimeNs l : late_ns) EXPECT_GE(l, 0) << "never before it is due";
  EXPECT_GE(reactor.now_ns() - first_push, 30 * kNsPerMs);
  EXPECT_EQ(path.counters().delivered, 50u);
  EXPECT_EQ(path.in_flight(), 0u);
}

// a ground-station endpoint with 30 % loss each way, through the hub: the
// router sees 70 % of what the GCS sent, the GCS 70 % of what the router sent
TEST(EndpointHub, AnImpairedEndpointLosesFramesBothWays) {
  io::Reactor reactor;
  Router router;
  EndpointHub hub(router);
  AttachOptions lossy;
  lossy.impair_in.loss_pct = 30;
  lossy.impair_in.seed = 3;
  lossy.impair_out.loss_pct = 30;
  lossy.impair_out.seed = 4;
  auto& gcs_side = hub.attach(std::make_unique<io::UdpServerEndpoint>(reactor, "gcs", "127.0.0.1", 0), lossy);
  auto& veh_side = hub.attach(std::make_unique<io::UdpServerEndpoint>(reactor, "veh", "127.0.0.1", 0));
  io::UdpClientEndpoint gcs(reactor, "g", "127.0.0.1", gcs_side.local_port());
  io::UdpClientEndpoint veh(reactor, "v", "127.0.0.1", veh_side.local_port());
  int at_gcs = 0, at_veh = 0;
  mavlink::Parser pg, pv;
  gcs.set_receiver([&](io::Endpoint&, const std::uint8_t* d, std::size_t n) {
    pg.feed(d, n, [&](const mavlink::Frame& f) { at_gcs += f.sysid == 1; });
  });
  veh.set_receiver([&](io::Endpoint&, const std::uint8_t* d, std::size_t n) {
    pv.feed(d, n, [&](const mavlink::Frame& f) { at_veh += f.sysid == 255; });
  });
  auto pump = [&](int ms) {
    const TimeNs end = io::monotonic_now_ns() + ms * kNsPerMs;
    while (io::monotonic_now_ns() < end) reactor.run_once(2);
  };
  // both peers say hello until the router's UDP servers know them
  const std::uint8_t hb[9] = {0, 0, 0, 0, 6, 8, 0, 4, 3};
  const mavlink::Frame from_gcs = mavlink::encode_frame(0, hb, sizeof hb, 255, 190, 0);
  for (int i = 0; i < 20 && (at_veh == 0 || veh_side.stats().rx_packets == 0); ++i) {
    gcs.send(from_gcs.data(), from_gcs.size());
    veh.send(heartbeat(0).data(), heartbeat(0).size());
    pump(10);
  }
  at_gcs = at_veh = 0;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    gcs.send(from_gcs.data(), from_gcs.size());
    const mavlink::Frame hbv = heartbeat(static_cast<std::uint8_t>(i));
    veh.send(hbv.data(), hbv.size());
    if (i % 50 == 49) pump(5);
  }
  pump(200);
  EXPECT_NEAR(at_veh / static_cast<double>(n), 0.70, 0.05);
  EXPECT_NEAR(at_gcs / static_cast<double>(n), 0.70, 0.05);
  const std::string stats = hub.format_stats();
  EXPECT_NE(stats.find("impaired in (loss 30 %)"), std::string::npos) << stats;
  EXPECT_NE(stats.find("impaired out (loss 30 %)"), std::string::npos) << stats;
}

}  // namespace
}  // namespace hilsim::router
