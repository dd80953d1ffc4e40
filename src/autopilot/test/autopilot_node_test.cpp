#include "autopilot/autopilot_node.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/tcp.h"
#include "io/udp.h"
#include "mavlink/encoder.h"
#include "mavlink/messages.h"

namespace hilsim::autopilot {
namespace {

NodeOptions parse(std::vector<const char*> args) {
  args.insert(args.begin(), "hilsim-autopilot");
  return parse_node_options(static_cast<int>(args.size()), args.data());
}

TEST(NodeOptions, DefaultsAreThoseOfPx4Instances) {
  const NodeOptions o = parse({"-i", "2"});
  EXPECT_EQ(o.instance, 2);
  EXPECT_EQ(o.mode, HilMode::kLockstep);
  EXPECT_EQ(o.hil, "tcp:127.0.0.1:4562");
  EXPECT_EQ(o.gcs, "udp:127.0.0.1:14550");
  EXPECT_EQ(o.gcs_local_port, 18572);
  EXPECT_EQ(o.offboard, "udp:127.0.0.1:14542");
  EXPECT_EQ(o.offboard_local_port, 14582);
  EXPECT_EQ(o.params_path, "hilsim-autopilot-2.params");
  EXPECT_EQ(o.name, "vehicle2");
  EXPECT_EQ(o.model, "x500");
  EXPECT_EQ(o.cpu_cap_pct, 100.0);
}

TEST(NodeOptions, HitlAndModes) {
  NodeOptions o = parse({"--hitl", "serial:/dev/ttyACM0:921600"});
  EXPECT_EQ(o.mode, HilMode::kHitl);
  EXPECT_EQ(o.hil, "serial:/dev/ttyACM0:921600");
  o = parse({"--hil", "udp:127.0.0.1:4560", "--mode", "board-driven", "--rate", "400", "--cpu-cap", "20"});
  EXPECT_EQ(o.mode, HilMode::kBoardDriven);
  EXPECT_EQ(o.rate_hz, 400.0);
  EXPECT_EQ(o.cpu_cap_pct, 20.0);
  o = parse({"--gcs", "none", "--params", "none", "--timing-log", "/tmp/t", "--name", "uav1"});
  EXPECT_EQ(o.gcs, "none");
  EXPECT_EQ(o.timing_dir, "/tmp/t");
  EXPECT_EQ(o.name, "uav1");
}

TEST(NodeOptions, BadOptionsNameThemselves) {
  auto message = [](std::vector<const char*> args) {
    try {
      parse(std::move(args));
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({"--cpu-cap", "0"}).find("--cpu-cap"), std::string::npos);
  EXPECT_NE(message({"-i", "x"}).find("-i"), std::string::npos);
  EXPECT_NE(message({"--frobnicate"}).find("--frobnicate"), std::string::npos);
  EXPECT_NE(message({"--mode", "fast"}).find("--mode"), std::string::npos);
  EXPECT_NE(message({"--hil", "tcp:127.0.0.1:99999"}).find("99999"), std::string::npos);
  EXPECT_NE(message({"--hil", "tcp:127.0.0.1:4560", "--hitl", "serial:/dev/null:9600"}).find("--hitl"),
            std::string::npos);
  EXPECT_NE(message({"--model"}).find("missing value"), std::string::npos);
}

std::string read_all(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The program's loop over real loopback sockets: a test simulator (TCP
// server) feeds HIL_SENSOR in lockstep and reads the answers.
TEST(AutopilotNode, LockstepOverLoopbackTcp) {
  io::Reactor sim_reactor;
  io::TcpServerEndpoint sim(sim_reactor, "sim", "127.0.0.1", 0);
  mavlink::Parser parser;
  std::vector<mavlink::HilActuatorControls> actuators;
  int heartbeats = 0, interval_requests = 0;
  sim.set_receiver([&](io::Endpoint&, const std::uint8_t* data, std::size_t len) {
    parser.feed(data, len, [&](const mavlink::Frame& f) {
      mavlink::HilActuatorControls a;
      mavlink::CommandLong c;
      if (mavlink::unpack(f, a)) actuators.push_back(a);
      if (f.msgid == mavlink::Heartbeat::kId) ++heartbeats;
      if (mavlink::unpack(f, c) && c.command == 511 && c.param1 == 115.0f) ++interval_requests;
    });
  });

  const std::string dir = ::testing::TempDir();
  const std::string port = std::to_string(sim.local_port());
  const std::string hil = "tcp:127.0.0.1:" + port;
  const NodeOptions o = parse({"-i", "0", "--hil", hil.c_str(), "--gcs", "none", "--offboard", "none", "--params",
                               "none", "--quiet", "--timing-log", dir.c_str(), "--name", "nodetest"});
  constexpr int kSteps = 40;
  {
    AutopilotNode node(o);
    auto pump = [&] {
      sim_reactor.run_once(1);
      node.reactor().run_once(1);
    };
    for (int i = 0; i < 2000 && !sim.connected(); ++i) pump();
    ASSERT_TRUE(sim.connected());
    for (int i = 0; i < 50 && interval_requests == 0; ++i) pump();
    EXPECT_EQ(interval_requests, 1);
    EXPECT_GE(heartbeats, 1);

    std::uint8_t seq = 0;
    for (int k = 0; k < kSteps; ++k) {
      mavlink::HilSensor s;
      s.time_usec = 4000 * static_cast<std::uint64_t>(k + 1);
      s.zacc = -9.81f;
      s.abs_pressure = 955.0f;
      s.temperature = 15.0f;
      s.fields_updated = 0x1FFF;
      const mavlink::Frame f = mavlink::pack(s, 1, 200, seq++);
      ASSERT_TRUE(sim.send(f.data(), f.size()));
      // lockstep: wait for the answer before the next step
      const std::size_t want = static_cast<std::size_t>(k) + 1;
      for (int i = 0; i < 2000 && actuators.size() < want; ++i) pump();
      ASSERT_EQ(actuators.size(), want) << "no answer to step " << k;
      EXPECT_EQ(actuators.back().time_usec, s.time_usec);
      EXPECT_EQ(actuators.back().flags, 1u);
    }
    EXPECT_EQ(node.now_us(), 4000u * kSteps);
  }
  // one timing row per control cycle, t_sns <= t_c <= t_cs
  std::istringstream csv(read_all(dir + "/board_nodetest.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "k,t_sns_ns,t_c_ns,t_cs_ns");
  int rows = 0;
  while (std::getline(csv, line)) {
    long long k = 0, sns = 0, c = 0, cs = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lld,%lld,%lld,%lld", &k, &sns, &c, &cs), 4) << line;
    EXPECT_EQ(k, rows);
    EXPECT_GT(sns, 0);
    EXPECT_LE(sns, c);
    EXPECT_LE(c, cs);
    ++rows;
  }
  EXPECT_EQ(rows, kSteps);
}

// PARAM_SET is saved to the instance's file, and the next start loads it.
TEST(AutopilotNode, ParametersSurviveARestart) {
  const std::string path = ::testing::TempDir() + "/hilsim-autopilot-test.params";
  std::remove(path.c_str());
  io::Reactor r;
  io::UdpServerEndpoint sim(r, "sim", "127.0.0.1", 0);  // somewhere for the HIL link to point
  const std::string hil = "udp:127.0.0.1:" + std::to_string(sim.local_port());
  const NodeOptions o =
      parse({"--hil", hil.c_str(), "--gcs", "none", "--offboard", "none", "--params", path.c_str(), "--quiet"});
  std::string name;
  float target = 0;
  {
    AutopilotNode node(o);
    const Parameter& p = node.controller().parameters().at(0);
    name = p.name;
    target = p.min + 0.25f * (p.max - p.min);
    ASSERT_NE(target, p.value);
    mavlink::ParamSet set;
    set.target_system = 1;
    set.target_component = 1;
    std::copy_n(name.begin(), std::min<std::size_t>(name.size(), 16), set.param_id.begin());
    set.param_value = target;
    set.param_type = 9;
    node.services().handle(0, mavlink::pack(set, 255, 190, 0), 0);
    EXPECT_EQ(node.controller().parameters().get(name), target);
  }
  EXPECT_NE(read_all(path).find(name + " "), std::string::npos);
  AutopilotNode again(o);
  EXPECT_EQ(again.controller().parameters().get(name), target);
  std::remove(path.c_str());
}

// PX4's mavlink -f: a companion's request to the vehicle's camera goes down
// the simulator link, the camera's answer comes back up to the companion;
// what is for the autopilot alone stays with it; --forward off keeps the
// links apart.
void forwarding_run(bool forward, int* at_sim_for_camera, int* at_sim_for_autopilot, int* at_companion_info) {
  io::Reactor r;
  io::TcpServerEndpoint sim(r, "sim", "127.0.0.1", 0);
  io::UdpServerEndpoint companion(r, "companion", "127.0.0.1", 0);
  mavlink::Parser sim_parser, companion_parser;
  sim.set_receiver([&](io::Endpoint&, const std::uint8_t* data, std::size_t len) {
    sim_parser.feed(data, len, [&](const mavlink::Frame& f) {
      mavlink::CommandLong c;
      if (!mavlink::unpack(f, c) || f.compid != 191) return;
      if (c.target_component == 100) ++*at_sim_for_camera;
      if (c.target_component == 1) ++*at_sim_for_autopilot;
    });
  });
  companion.set_receiver([&](io::Endpoint&, const std::uint8_t* data, std::size_t len) {
    companion_parser.feed(data, len, [&](const mavlink::Frame& f) {
      if (f.msgid == mavlink::CameraInformation::kId && f.compid == 100) ++*at_companion_info;
    });
  });
  const std::string hil = "tcp:127.0.0.1:" + std::to_string(sim.local_port());
  const std::string offboard = "udp:127.0.0.1:" + std::to_string(companion.local_port());
  const NodeOptions o =
      parse({"--hil", hil.c_str(), "--gcs", "none", "--offboard", offboard.c_str(), "--offboard-local-port", "0",
             "--params", "none", "--quiet", "--forward", forward ? "on" : "off"});
  AutopilotNode node(o);
  auto pump = [&](int n) {
    for (int i = 0; i < n; ++i) {
      r.run_once(1);
      node.reactor().run_once(1);
    }
  };
  for (int i = 0; i < 2000 && !sim.connected(); ++i) pump(1);
  ASSERT_TRUE(sim.connected());
  // one lockstep step, so the autopilot speaks on its links and the companion knows where it is
  mavlink::HilSensor step;
  step.time_usec = 4000;
  step.zacc = -9.81f;
  step.fields_updated = 0x1FFF;
  const mavlink::Frame sf = mavlink::pack(step, 1, 200, 0);
  ASSERT_TRUE(sim.send(sf.data(), sf.size()));
  for (int i = 0; i < 2000 && companion.peer_count() == 0; ++i) pump(1);
  ASSERT_EQ(companion.peer_count(), 1u);

  mavlink::CommandLong ask;
  ask.target_system = 1;
  ask.target_component = 100;  // the camera
  ask.command = 512;
  ask.param1 = 259;
  const mavlink::Frame to_camera = mavlink::pack(ask, 1, 191, 0);
  ask.target_component = 1;  // the autopilot itself
  ask.param1 = 148;
  const mavlink::Frame to_autopilot = mavlink::pack(ask, 1, 191, 1);
  ASSERT_TRUE(companion.send(to_camera.data(), to_camera.size()));
  ASSERT_TRUE(companion.send(to_autopilot.data(), to_autopilot.size()));
  mavlink::CameraInformation info;
  info.focal_length = 4.0f;
  const mavlink::Frame answer = mavlink::pack(info, 1, 100, 0);
  pump(200);
  ASSERT_TRUE(sim.send(answer.data(), answer.size()));
  pump(200);
}

TEST(AutopilotNode, ForwardsBetweenItsLinksAsPx4Does) {
  int camera = 0, autopilot = 0, info = 0;
  forwarding_run(true, &camera, &autopilot, &info);
  EXPECT_EQ(camera, 1);
  EXPECT_EQ(autopilot, 0);
  EXPECT_EQ(info, 1);
  camera = autopilot = info = 0;
  forwarding_run(false, &camera, &autopilot, &info);
  EXPECT_EQ(camera, 0);
  EXPECT_EQ(autopilot, 0);
  EXPECT_EQ(info, 0);
}

}  // namespace
}  // namespace hilsim::autopilot
