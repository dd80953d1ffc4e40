#include "autopilot/mavlink_services.h"

#include <gtest/gtest.h>

#include <cstring>
#include <set>
#include <string>

#include "mavlink/enums.h"
#include "services_test_util.h"

namespace hilsim::autopilot {
namespace {

using namespace hilsim::mavlink;
using testing::messages;

std::array<char, 16> id_of(const std::string& name) {
  std::array<char, 16> id{};
  std::memcpy(id.data(), name.data(), std::min<std::size_t>(name.size(), 16));
  return id;
}

std::string text_of(const Statustext& s) {
  std::size_t n = 0;
  while (n < s.text.size() && s.text[n] != '\0') ++n;
  return std::string(s.text.data(), n);
}

class ServicesTest : public ::testing::Test {
 protected:
  ServicesTest() {
    MavlinkServicesConfig cfg;
    cfg.identity.sysid = 3;  // instance 2
    services = std::make_unique<MavlinkServices>(fc, cfg);
    gcs_link = services->add_link("gcs", LinkProfile::kGcs);
    offboard_link = services->add_link("offboard", LinkProfile::kOnboard);
  }

  LinkOutbox& gcs_out() { return services->outbox(gcs_link); }
  template <class T>
  void send(const T& msg, std::uint64_t t_us = 0) {
    services->handle(gcs_link, gcs.frame(msg), t_us);
  }
  CommandLong command(std::uint16_t cmd, float p1 = 0, float p2 = 0) {
    CommandLong c;
    c.target_system = 3;
    c.target_component = 1;
    c.command = cmd;
    c.param1 = p1;
    c.param2 = p2;
    return c;
  }
  // step the services over [from, to) at 250 Hz
  void run(std::uint64_t from_us, std::uint64_t to_us) {
    for (std::uint64_t t = from_us; t < to_us; t += 4000) services->update(t);
  }

  FlightController fc{FlightControllerConfig{}};
  std::unique_ptr<MavlinkServices> services;
  int gcs_link = -1, offboard_link = -1;
  testing::TestGcs gcs;
};

TEST_F(ServicesTest, QgcConnectSequence) {
  // 1. the GCS heartbeat; the vehicle's heartbeat comes from its 1 Hz stream
  Heartbeat gcs_hb;
  gcs_hb.type = MAV_TYPE_GCS;
  gcs_hb.autopilot = MAV_AUTOPILOT_INVALID;
  send(gcs_hb);
  services->update(0);
  const auto hb = messages<Heartbeat>(gcs_out());
  ASSERT_EQ(hb.size(), 1u);
  EXPECT_EQ(hb[0].autopilot, MAV_AUTOPILOT_PX4);
  EXPECT_EQ(hb[0].type, MAV_TYPE_QUADROTOR);
  EXPECT_TRUE(hb[0].base_mode & MAV_MODE_FLAG_CUSTOM_MODE_ENABLED);
  EXPECT_EQ(hb[0].custom_mode, px4_custom_mode(fc.status().mode));
  EXPECT_EQ(gcs_out().frames()[0].sysid, 3);
  EXPECT_EQ(gcs_out().frames()[0].compid, 1);
  gcs_out().clear();

  // 2. AUTOPILOT_VERSION via REQUEST_MESSAGE, and via the older 520
  send(command(MAV_CMD_REQUEST_MESSAGE, static_cast<float>(AutopilotVersion::kId)), 4000);
  auto ver = messages<AutopilotVersion>(gcs_out());
  auto ack = messages<CommandAck>(gcs_out());
  ASSERT_EQ(ver.size(), 1u);
  EXPECT_TRUE(ver[0].capabilities & MAV_PROTOCOL_CAPABILITY_MISSION_INT);
  EXPECT_TRUE(ver[0].capabilities & MAV_PROTOCOL_CAPABILITY_MAVLINK2);
  ASSERT_EQ(ack.size(), 1u);
  EXPECT_EQ(ack[0].command, MAV_CMD_REQUEST_MESSAGE);
  EXPECT_EQ(ack[0].result, MAV_RESULT_ACCEPTED);
  EXPECT_EQ(ack[0].target_system, 255);
  EXPECT_EQ(ack[0].target_component, 190);
  gcs_out().clear();
  send(command(MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES, 1), 8000);
  EXPECT_EQ(messages<AutopilotVersion>(gcs_out()).size(), 1u);
  gcs_out().clear();
  // PROTOCOL_VERSION (300) is not something this autopilot sends
  send(command(MAV_CMD_REQUEST_MESSAGE, 300), 8000);
  ack = messages<CommandAck>(gcs_out());
  ASSERT_EQ(ack.size(), 1u);
  EXPECT_EQ(ack[0].result, MAV_RESULT_UNSUPPORTED);
  gcs_out().clear();
  // a message id no uint32 holds, asked for and given an interval (found by autopilot_inputs_fuzz:
  // the float was converted before it was checked): refused, no undefined conversion
  for (const std::uint16_t cmd : {MAV_CMD_REQUEST_MESSAGE, MAV_CMD_SET_MESSAGE_INTERVAL}) {
    send(command(cmd, 1.3e10f), 8000);
    ack = messages<CommandAck>(gcs_out());
    ASSERT_EQ(ack.size(), 1u);
    EXPECT_NE(ack[0].result, MAV_RESULT_ACCEPTED);
    gcs_out().clear();
  }

  // 3. the whole parameter list, every index once with the right count
  ParamRequestList list;
  list.target_system = 3;
  list.target_component = 1;
  send(list, 12000);
  run(12000, 2000000);
  const auto values = messages<ParamValue>(gcs_out());
  const std::size_t n = fc.parameters().size();
  ASSERT_GT(n, 0u);
  ASSERT_EQ(values.size(), n);
  std::set<int> indices;
  for (const ParamValue& v : values) {
    EXPECT_EQ(v.param_count, n);
    indices.insert(v.param_index);
    EXPECT_EQ(ParameterProtocol::param_name(v.param_id), fc.parameters().at(v.param_index).name);
  }
  EXPECT_EQ(indices.size(), n);
  EXPECT_EQ(*indices.rbegin(), static_cast<int>(n) - 1);
  // nothing on the other link: the list goes to who asked
  EXPECT_EQ(messages<ParamValue>(services->outbox(offboard_link)).size(), 0u);

  // 4. the mission list: empty
  gcs_out().clear();
  MissionRequestList ml;
  ml.target_system = 3;
  ml.target_component = 1;
  send(ml, 2000000);
  const auto mc = messages<MissionCount>(gcs_out());
  ASSERT_EQ(mc.size(), 1u);
  EXPECT_EQ(mc[0].count, 0);
}

TEST_F(ServicesTest, ParamSetIsAppliedEchoedAndReported) {
  const Parameter& p = fc.parameters().at(0);
  ASSERT_EQ(p.type, ParamType::kReal32) << p.name;  // the test sets a float
  const std::string name = p.name;
  const float target = p.min + 0.5f * (p.max - p.min);
  int changed = 0;
  services->on_parameter_changed([&](const Parameter& q) {
    ++changed;
    EXPECT_EQ(q.name, name);
  });
  ParamSet set;
  set.target_system = 3;
  set.target_component = 1;
  set.param_id = id_of(name);
  set.param_value = target;
  set.param_type = MAV_PARAM_TYPE_REAL32;
  send(set);
  EXPECT_EQ(fc.parameters().get(name), target);
  EXPECT_EQ(changed, 1);
  for (int link : {gcs_link, offboard_link}) {
    const auto v = messages<ParamValue>(services->outbox(link));
    ASSERT_EQ(v.size(), 1u) << link;
    EXPECT_EQ(ParameterProtocol::param_name(v[0].param_id), name);
    EXPECT_EQ(v[0].param_value, target);
    EXPECT_EQ(v[0].param_index, 0);
  }
  gcs_out().clear();
  services->outbox(offboard_link).clear();

  // out of range: refused, answered with the unchanged value and the reason
  set.param_value = p.max + 1000.0f;
  send(set);
  EXPECT_EQ(fc.parameters().get(name), target);
  EXPECT_EQ(changed, 1);
  const auto v = messages<ParamValue>(gcs_out());
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].param_value, target);
  const auto st = messages<Statustext>(gcs_out());
  ASSERT_GE(st.size(), 1u);
  EXPECT_NE(text_of(st[0]).find(name.substr(0, 8)), std::string::npos) << text_of(st[0]);
  EXPECT_TRUE(services->outbox(offboard_link).empty());

  // read it back by name
  gcs_out().clear();
  ParamRequestRead read;
  read.target_system = 3;
  read.param_index = -1;
  read.param_id = id_of(name);
  send(read);
  ASSERT_EQ(messages<ParamValue>(gcs_out()).size(), 1u);
  EXPECT_EQ(messages<ParamValue>(gcs_out())[0].param_value, target);
}

TEST_F(ServicesTest, ArmRefusedGivesAckAndStatustext) {
  send(command(MAV_CMD_COMPONENT_ARM_DISARM, 1));
  const auto ack = messages<CommandAck>(gcs_out());
  ASSERT_EQ(ack.size(), 1u);
  EXPECT_EQ(ack[0].command, MAV_CMD_COMPONENT_ARM_DISARM);
  // no sensor data yet: the controller refuses (temporarily), and says why
  EXPECT_EQ(ack[0].result, MAV_RESULT_TEMPORARILY_REJECTED);
  EXPECT_EQ(ack[0].target_system, 255);
  EXPECT_EQ(ack[0].target_component, 190);
  const auto st = messages<Statustext>(gcs_out());
  ASSERT_EQ(st.size(), 1u);
  EXPECT_EQ(st[0].severity, MAV_SEVERITY_CRITICAL);
  EXPECT_FALSE(fc.status().armed);
  const CommandOutcome direct = fc.arm();  // the same refusal, asked directly
  EXPECT_EQ(static_cast<int>(direct.result), static_cast<int>(ack[0].result));
  EXPECT_EQ(text_of(st[0]), direct.reason.substr(0, 50));
  // unknown commands: UNSUPPORTED and no STATUSTEXT
  gcs_out().clear();
  send(command(31000));
  ASSERT_EQ(messages<CommandAck>(gcs_out()).size(), 1u);
  EXPECT_EQ(messages<CommandAck>(gcs_out())[0].result, MAV_RESULT_UNSUPPORTED);
  EXPECT_TRUE(messages<Statustext>(gcs_out()).empty());
}

TEST_F(ServicesTest, FramesForOthersAreIgnored) {
  CommandLong c = command(MAV_CMD_REQUEST_MESSAGE, 148);
  c.target_system = 7;
  send(c);
  c.target_system = 3;
  c.target_component = 100;  // a camera
  send(c);
  EXPECT_TRUE(gcs_out().empty());
  EXPECT_EQ(services->counters().not_for_us, 2u);
  // broadcast is for everyone
  c.target_system = 0;
  c.target_component = 0;
  send(c);
  EXPECT_EQ(messages<CommandAck>(gcs_out()).size(), 1u);
  // our own frames echoed back by a router
  testing::TestGcs self(3, 1);
  services->handle(gcs_link, self.frame(command(MAV_CMD_REQUEST_MESSAGE, 148)), 0);
  EXPECT_EQ(services->counters().not_for_us, 3u);
}

TEST(Forwarding, WhatIsNotForTheAutopilotAloneIsForwarded) {
  VehicleIdentity self;
  self.sysid = 3;
  self.compid = 1;
  auto frame = [](std::uint8_t sys, std::uint8_t comp, std::uint8_t target_sys, std::uint8_t target_comp) {
    CommandLong c;
    c.command = MAV_CMD_REQUEST_MESSAGE;
    c.target_system = target_sys;
    c.target_component = target_comp;
    return mavlink::pack(c, sys, comp, 0);
  };
  EXPECT_FALSE(should_forward(frame(3, 191, 3, 1), self));  // the companion to the autopilot
  EXPECT_TRUE(should_forward(frame(3, 191, 3, 100), self));  // the companion to the camera
  EXPECT_TRUE(should_forward(frame(255, 190, 3, 0), self));  // to every component of ours
  EXPECT_TRUE(should_forward(frame(255, 190, 0, 0), self));  // broadcast
  EXPECT_TRUE(should_forward(frame(255, 190, 7, 1), self));  // another vehicle
  EXPECT_FALSE(should_forward(frame(3, 1, 0, 0), self));  // our own, echoed back
  Heartbeat hb;  // no target fields: broadcast
  EXPECT_TRUE(should_forward(mavlink::pack(hb, 3, 191, 0), self));
}

TEST_F(ServicesTest, SetMessageIntervalChangesOneLinksRate) {
  auto sys_status_count = [&](int link) { return messages<SysStatus>(services->outbox(link)).size(); };
  run(0, 5000000);
  EXPECT_EQ(sys_status_count(gcs_link), 5u);  // 1 Hz default
  EXPECT_EQ(sys_status_count(offboard_link), 5u);
  gcs_out().clear();
  services->outbox(offboard_link).clear();
  send(command(MAV_CMD_SET_MESSAGE_INTERVAL, static_cast<float>(SysStatus::kId), 200000.0f), 5000000);  // 5 Hz
  ASSERT_EQ(messages<CommandAck>(gcs_out()).size(), 1u);
  EXPECT_EQ(messages<CommandAck>(gcs_out())[0].result, MAV_RESULT_ACCEPTED);
  run(5000000, 10000000);
  EXPECT_EQ(sys_status_count(gcs_link), 25u);
  EXPECT_EQ(sys_status_count(offboard_link), 5u);  // the other link keeps its rate
  gcs_out().clear();
  send(command(MAV_CMD_SET_MESSAGE_INTERVAL, static_cast<float>(SysStatus::kId), -1.0f), 10000000);  // off
  run(10000000, 15000000);
  EXPECT_EQ(sys_status_count(gcs_link), 0u);
  EXPECT_EQ(messages<Heartbeat>(gcs_out()).size(), 5u);  // the others go on
  gcs_out().clear();
  send(command(MAV_CMD_SET_MESSAGE_INTERVAL, static_cast<float>(HilStateQuaternion::kId), 5000.0f), 15000000);
  EXPECT_EQ(messages<CommandAck>(gcs_out())[0].result, MAV_RESULT_UNSUPPORTED);
}

TEST_F(ServicesTest, MissionRoundTripWithALostItemClearAndSetCurrent) {
  const std::uint16_t n = 4;
  auto item = [](std::uint16_t seq) {
    MissionItemInt m;
    m.target_system = 3;
    m.target_component = 1;
    m.seq = seq;
    m.frame = MAV_FRAME_GLOBAL_RELATIVE_ALT_INT;
    m.command = seq == 0 ? MAV_CMD_NAV_TAKEOFF : MAV_CMD_NAV_WAYPOINT;
    m.autocontinue = 1;
    m.x = 473977420 + 1000 * seq;
    m.y = 85455940 - 700 * seq;
    m.z = 10.0f + seq;
    return m;
  };
  MissionCount count;
  count.target_system = 3;
  count.target_component = 1;
  count.count = n;
  std::uint64_t t = 1000000;
  send(count, t);
  bool lost_once = false;
  std::vector<MissionAck> acks;
  std::vector<MissionRequestInt> pending = messages<MissionRequestInt>(gcs_out());
  gcs_out().clear();
  // play the GCS: answer each request, but drop item 2 the first time
  for (int round = 0; round < 200 && acks.empty(); ++round) {
    for (const auto& r : pending) {
      if (r.seq == 2 && !lost_once) {
        lost_once = true;
        continue;
      }
      send(item(r.seq), t);
    }
    t += 50000;
    services->update(t);
    pending = messages<MissionRequestInt>(gcs_out());
    acks = messages<MissionAck>(gcs_out());
    gcs_out().clear();
  }
  ASSERT_TRUE(lost_once);
  ASSERT_EQ(acks.size(), 1u);
  EXPECT_EQ(acks[0].type, MAV_MISSION_ACCEPTED);
  EXPECT_EQ(services->mission().counters().rerequests, 1u);
  ASSERT_EQ(fc.mission().size(), n);

  // download and compare
  gcs_out().clear();
  MissionRequestList list;
  list.target_system = 3;
  send(list, t);
  ASSERT_EQ(messages<MissionCount>(gcs_out()).at(0).count, n);
  for (std::uint16_t s = 0; s < n; ++s) {
    MissionRequestInt r;
    r.target_system = 3;
    r.seq = s;
    send(r, t);
  }
  MissionAck done;
  done.target_system = 3;
  send(done, t);
  const auto items = messages<MissionItemInt>(gcs_out());
  ASSERT_EQ(items.size(), n);
  for (std::uint16_t s = 0; s < n; ++s) {
    const MissionItemInt want = item(s);
    EXPECT_EQ(items[s].seq, s);
    EXPECT_EQ(items[s].command, want.command);
    EXPECT_EQ(items[s].frame, want.frame);
    EXPECT_EQ(items[s].x, want.x);
    EXPECT_EQ(items[s].y, want.y);
    EXPECT_EQ(items[s].z, want.z);
    EXPECT_EQ(items[s].target_system, 255);
  }

  // set current: MISSION_SET_CURRENT (id 41, raw) and DO_SET_MISSION_CURRENT
  gcs_out().clear();
  services->handle(gcs_link, gcs.raw_frame(41, 28, {2, 0, 3, 1}), t);
  auto cur = messages<MissionCurrent>(gcs_out());
  ASSERT_EQ(cur.size(), 1u);
  EXPECT_EQ(cur[0].seq, 2);
  EXPECT_EQ(cur[0].total, n);
  const auto cur_offboard = messages<MissionCurrent>(services->outbox(offboard_link));
  ASSERT_FALSE(cur_offboard.empty());
  EXPECT_EQ(cur_offboard.back().seq, 2);
  gcs_out().clear();
  send(command(kMavCmdDoSetMissionCurrent, 1), t);
  EXPECT_EQ(messages<CommandAck>(gcs_out()).at(0).result, MAV_RESULT_ACCEPTED);
  EXPECT_EQ(messages<MissionCurrent>(gcs_out()).at(0).seq, 1);

  // clear
  gcs_out().clear();
  MissionClearAll clear;
  clear.target_system = 3;
  send(clear, t);
  EXPECT_EQ(messages<MissionAck>(gcs_out()).at(0).type, MAV_MISSION_ACCEPTED);
  EXPECT_TRUE(fc.mission().empty());
}

TEST_F(ServicesTest, TimesyncAnswersWithTheAutopilotClock) {
  Timesync req;
  req.tc1 = 0;
  req.ts1 = 123456789;
  send(req, 2500000);
  const auto r = messages<Timesync>(gcs_out());
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].tc1, 2500000000LL);
  EXPECT_EQ(r[0].ts1, 123456789);
  EXPECT_EQ(r[0].target_system, 255);
  gcs_out().clear();
  req.tc1 = 5;  // someone's reply: not answered
  send(req, 2500000);
  EXPECT_TRUE(gcs_out().empty());
}

TEST_F(ServicesTest, LongStatustextIsChunked) {
  const std::string text(120, 'x');
  services->statustext(MAV_SEVERITY_INFO, text, gcs_link);
  const auto st = messages<Statustext>(gcs_out());
  ASSERT_EQ(st.size(), 3u);
  EXPECT_NE(st[0].id, 0);
  EXPECT_EQ(st[1].id, st[0].id);
  EXPECT_EQ(st[2].chunk_seq, 2);
  EXPECT_EQ(text_of(st[0]) + text_of(st[1]) + text_of(st[2]), text);
  EXPECT_TRUE(services->outbox(offboard_link).empty());
  gcs_out().clear();
  services->statustext(MAV_SEVERITY_INFO, "short");
  EXPECT_EQ(messages<Statustext>(gcs_out()).at(0).id, 0);
  EXPECT_EQ(messages<Statustext>(services->outbox(offboard_link)).size(), 1u);
}

}  // namespace
}  // namespace hilsim::autopilot
