#include "router/router.h"

#include <gtest/gtest.h>

#include <vector>

#include "mavlink/encoder.h"

namespace hilsim::router {
namespace {

using mavlink::Frame;

// a link that records what it was sent
class FakeLink final : public Link {
 public:
  explicit FakeLink(std::string name, bool accept = true) : Link(std::move(name)), accept_(accept) {}
  bool send_frame(const Frame& f) override {
    if (!accept_) return false;
    sent.push_back(f);
    return true;
  }
  std::vector<Frame> sent;

 private:
  bool accept_;
};

Frame heartbeat(std::uint8_t sysid, std::uint8_t compid) {
  const std::uint8_t payload[9] = {0, 0, 0, 0, 2, 12, 0, 3, 3};
  return mavlink::encode_frame(0, payload, sizeof payload, sysid, compid, 0);
}

Frame command_long(std::uint8_t from_sys, std::uint8_t from_comp, std::uint8_t target_sys, std::uint8_t target_comp) {
  std::uint8_t payload[33] = {};
  payload[28] = 0x90;  // MAV_CMD_COMPONENT_ARM_DISARM = 400
  payload[29] = 0x01;
  payload[30] = target_sys;
  payload[31] = target_comp;
  return mavlink::encode_frame(76, payload, sizeof payload, from_sys, from_comp, 1);
}

Frame system_time(std::uint8_t sysid, std::uint32_t boot_ms) {
  std::uint8_t payload[12] = {};
  payload[0] = 1;  // non-zero unix time
  for (int i = 0; i < 4; ++i) payload[8 + i] = static_cast<std::uint8_t>(boot_ms >> (8 * i));
  return mavlink::encode_frame(2, payload, sizeof payload, sysid, 1, 0);
}

bool same_bytes(const Frame& a, const Frame& b) {
  return a.raw_len == b.raw_len && std::equal(a.raw.begin(), a.raw.begin() + a.raw_len, b.raw.begin());
}

class RouterTest : public ::testing::Test {
 protected:
  RouterTest() : router([] { return TimeNs{0}; }) {
    router.add_link(px4);
    router.add_link(gcs);
    router.add_link(companion);
    // the autopilot, the ground station and the companion announce themselves
    router.route(px4, heartbeat(1, 1));
    router.route(gcs, heartbeat(255, 190));
    router.route(companion, heartbeat(1, 191));
    px4.sent.clear();
    gcs.sent.clear();
    companion.sent.clear();
  }
  Router router;
  FakeLink px4{"px4"}, gcs{"gcs"}, companion{"companion"};
};

TEST_F(RouterTest, BroadcastGoesEverywhereButTheSourceUnchanged) {
  const Frame hb = heartbeat(1, 1);
  router.route(px4, hb);
  EXPECT_TRUE(px4.sent.empty());
  ASSERT_EQ(gcs.sent.size(), 1u);
  ASSERT_EQ(companion.sent.size(), 1u);
  EXPECT_TRUE(same_bytes(gcs.sent[0], hb));
  EXPECT_EQ(router.counters().broadcast, 4u);
}

TEST_F(RouterTest, TargetedOnlyWhereTheTargetWasHeard) {
  // GCS commands the autopilot 1/1: only px4's link
  router.route(gcs, command_long(255, 190, 1, 1));
  EXPECT_EQ(px4.sent.size(), 1u);
  EXPECT_TRUE(companion.sent.empty());
  EXPECT_TRUE(gcs.sent.empty());
  // target component 0 = every component of system 1: px4 and the companion
  router.route(gcs, command_long(255, 190, 1, 0));
  EXPECT_EQ(px4.sent.size(), 2u);
  EXPECT_EQ(companion.sent.size(), 1u);
  // the companion's component 191 lives only behind its link
  router.route(gcs, command_long(255, 190, 1, 191));
  EXPECT_EQ(companion.sent.size(), 2u);
  EXPECT_EQ(px4.sent.size(), 2u);
}

TEST_F(RouterTest, UnknownTargetIsDroppedAndCounted) {
  router.route(gcs, command_long(255, 190, 42, 1));
  EXPECT_TRUE(px4.sent.empty());
  EXPECT_TRUE(companion.sent.empty());
  EXPECT_EQ(router.counters().unknown_target, 1u);
  // a component not yet heard of a known system still reaches that system's links
  router.route(gcs, command_long(255, 190, 1, 100));
  EXPECT_EQ(px4.sent.size() + companion.sent.size(), 2u);
}

TEST_F(RouterTest, NeverBackToTheSource) {
  // px4 sends a command targeted at itself (sysid 1 heard on px4): nothing goes back
  router.route(px4, command_long(1, 1, 1, 1));
  EXPECT_TRUE(px4.sent.empty());
  EXPECT_TRUE(gcs.sent.empty());
}

TEST_F(RouterTest, UnknownMessageIdForwardedAsBroadcastUnchanged) {
  std::uint8_t payload[4] = {1, 2, 3, 4};
  const Frame f = mavlink::encode_frame(mavlink::RawMessageSpec{60000, 0, 4}, payload, 4, 1, 1, 9);
  mavlink::Frame unknown = f;
  unknown.crc_checked = false;  // as the parser delivers an unknown id
  router.route(px4, unknown);
  ASSERT_EQ(gcs.sent.size(), 1u);
  EXPECT_TRUE(same_bytes(gcs.sent[0], f));
  EXPECT_EQ(router.counters().unknown_msgid, 1u);
}

TEST_F(RouterTest, RebootForgetsLearnedRoutes) {
  router.route(px4, system_time(1, 50000));
  EXPECT_TRUE(router.heard_on(companion, 1));
  // boot clock goes back: system 1 rebooted; only the link it spoke on now is kept
  router.route(px4, system_time(1, 300));
  EXPECT_EQ(router.counters().reboots_detected, 1u);
  EXPECT_TRUE(router.heard_on(px4, 1));
  EXPECT_FALSE(router.heard_on(companion, 1));
}

TEST_F(RouterTest, RemovedLinkLosesItsRoutes) {
  router.remove_link(companion);
  EXPECT_FALSE(router.heard_on(companion, 1, 191));
  EXPECT_FALSE(router.knows(1, 191));
  router.route(gcs, heartbeat(255, 190));
  EXPECT_TRUE(companion.sent.empty());
}

TEST_F(RouterTest, FiltersAndRefusals) {
  gcs.out_filter.block_msgid(0);  // no heartbeats to the GCS
  router.route(px4, heartbeat(1, 1));
  EXPECT_TRUE(gcs.sent.empty());
  EXPECT_EQ(gcs.stats.tx_filtered, 1u);
  EXPECT_EQ(companion.sent.size(), 1u);

  companion.in_filter.allow_source(77);  // companion may only speak as system 77
  router.route(companion, heartbeat(1, 191));
  EXPECT_EQ(companion.stats.rx_filtered, 1u);

  FakeLink full("full", false);
  router.add_link(full);
  router.route(px4, heartbeat(1, 1));
  EXPECT_EQ(full.stats.tx_dropped, 1u);
}

TEST(Router, SysidZeroIsInvalidAsSource) {
  Router router;
  FakeLink a("a"), b("b");
  router.add_link(a);
  router.add_link(b);
  router.route(a, heartbeat(0, 1));
  EXPECT_TRUE(b.sent.empty());
  EXPECT_EQ(router.counters().invalid_source, 1u);
  EXPECT_THROW(router.add_link(a), std::invalid_argument);
}

TEST(Router, AnObserveOnlyLinkIsTappedButNeitherForwardedNorSentTo) {
  Router router;
  FakeLink gcs("gcs"), px4("px4"), tap("px4-telemetry");
  tap.observe_only = true;
  router.add_link(gcs);
  router.add_link(px4);
  router.add_link(tap);
  std::vector<std::uint8_t> tapped;
  router.set_tap([&](const Link& from, const Frame& f) {
    if (&from == &tap) tapped.push_back(f.sysid);
  });
  // the same vehicle heard on its own link and on the observe-only one
  router.route(px4, heartbeat(1, 1));
  router.route(tap, heartbeat(1, 1));
  EXPECT_EQ(gcs.sent.size(), 1u) << "the observe-only copy must not reach the ground station";
  EXPECT_EQ(tapped, std::vector<std::uint8_t>{1});
  EXPECT_EQ(router.counters().observed_only, 1u);
  EXPECT_EQ(router.counters().routed, 1u);
  // nothing is sent to it: neither broadcasts nor frames targeted at a system heard only there
  router.route(gcs, heartbeat(255, 190));
  router.route(tap, heartbeat(7, 1));
  router.route(gcs, command_long(255, 190, 7, 1));
  EXPECT_TRUE(tap.sent.empty());
  EXPECT_FALSE(router.knows(7));
  EXPECT_EQ(router.counters().unknown_target, 1u);
  EXPECT_NE(router.format_stats().find("observed only 2"), std::string::npos) << router.format_stats();
}

TEST(LatencyHistogram, Percentiles) {
  LatencyHistogram h;
  for (int i = 1; i <= 100; ++i) h.add(i * kNsPerUs);
  EXPECT_EQ(h.count(), 100u);
  EXPECT_NEAR(h.percentile_us(0.5), 51, 1.0);
  EXPECT_NEAR(h.percentile_us(0.99), 100, 1.0);
  EXPECT_DOUBLE_EQ(h.max_us(), 100.0);
  h.add(5 * kNsPerMs);
  EXPECT_LE(h.percentile_us(1.0), 5100.0);
  EXPECT_GE(h.percentile_us(1.0), 5000.0);
}

}  // namespace
}  // namespace hilsim::router
