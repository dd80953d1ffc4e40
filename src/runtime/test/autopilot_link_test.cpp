// The autopilot links on their own, against raw loopback sockets playing the
// autopilot: what reaches the session (a recording listener) and what goes
// out on the wire.
#include "runtime/autopilot_link.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <string>
#include <vector>

#include "mavlink/encoder.h"
#include "mavlink/messages.h"
#include "mavlink/parser.h"
#include "runtime/ardupilot_link.h"
#include "runtime/core.h"
#include "runtime/px4_hil_link.h"

namespace hilsim::runtime {
namespace {

struct Recorder final : AutopilotLinkListener {
  int ups = 0, downs = 0, restarts = 0;
  bool accept = true;
  std::vector<ActuatorCommand> actuators;
  std::vector<std::uint32_t> other_msgids;
  std::vector<std::string> lines;
  void on_link_up() override { ++ups; }
  void on_link_down() override { ++downs; }
  bool accept_input(TimeNs) override { return accept; }
  void on_actuators(const ActuatorCommand& cmd, TimeNs) override { actuators.push_back(cmd); }
  void on_autopilot_mavlink(const mavlink::Frame& f, TimeNs) override { other_msgids.push_back(f.msgid); }
  void on_autopilot_restart() override { ++restarts; }
  void link_log(const char* line) override { lines.emplace_back(line); }
};

// a UDP socket on 127.0.0.1 (port 0: the OS picks)
struct Peer {
  int fd = -1;
  std::uint16_t port = 0;
  Peer() {
    fd = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) throw std::runtime_error("bind");
    socklen_t n = sizeof a;
    getsockname(fd, reinterpret_cast<sockaddr*>(&a), &n);
    port = ntohs(a.sin_port);
  }
  ~Peer() { close(fd); }
  void send_to(std::uint16_t to, const std::uint8_t* d, std::size_t n) const {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(to);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    (void)!sendto(fd, d, n, 0, reinterpret_cast<sockaddr*>(&a), sizeof a);
  }
  // datagrams that arrive within timeout_ms of each other; remembers the sender
  std::uint16_t from_port = 0;
  std::vector<std::string> receive_all(int timeout_ms = 300) {
    std::vector<std::string> out;
    pollfd p{fd, POLLIN, 0};
    while (poll(&p, 1, timeout_ms) > 0) {
      char buf[4096];
      sockaddr_in a{};
      socklen_t alen = sizeof a;
      const ssize_t n = recvfrom(fd, buf, sizeof buf, 0, reinterpret_cast<sockaddr*>(&a), &alen);
      if (n <= 0) break;
      from_port = ntohs(a.sin_port);
      out.emplace_back(buf, static_cast<std::size_t>(n));
      timeout_ms = 50;
    }
    return out;
  }
};

void send_frame(const Peer& peer, std::uint16_t to, const mavlink::Frame& f) { peer.send_to(to, f.data(), f.size()); }

void pump(io::Reactor& r, int rounds = 20) {
  for (int i = 0; i < rounds; ++i) r.run_once(5);
}

Scenario scenario_with(const std::string& link) {
  return parse_scenario(
      "scenario: {name: t, sim_rate_hz: 500, realtime: false}\nground_stations: []\n"
      "vehicles:\n  - {name: v, model: x500, companion: none, link: " +
          link + "}\n",
      "test");
}

std::vector<std::uint32_t> msgids_of(const std::vector<std::string>& datagrams) {
  std::vector<std::uint32_t> ids;
  mavlink::Parser p;
  for (const std::string& d : datagrams)
    p.feed(reinterpret_cast<const std::uint8_t*>(d.data()), d.size(),
           [&](const mavlink::Frame& f) { ids.push_back(f.msgid); });
  return ids;
}

TEST(Px4HilLink, SendsAnExchangeAndDeliversWhatPx4Says) {
  Peer px4;
  const Scenario sc = scenario_with("{kind: px4-sitl-udp, port: " + std::to_string(px4.port) + "}");
  auto vehicle = make_vehicle(sc, sc.vehicles[0], nullptr);
  io::Reactor reactor;  // before the link: the link's endpoint leaves it on destruction
  auto link = make_autopilot_link(sc.vehicles[0], vehicle->model().actuator_count());
  ASSERT_NE(dynamic_cast<Px4HilLink*>(link.get()), nullptr);
  Recorder rec;
  link->open(reactor, rec);
  EXPECT_EQ(rec.ups, 1);  // UDP has no handshake: up at once
  EXPECT_TRUE(link->carries_mavlink());
  EXPECT_FALSE(link->autopilot_starts());

  // one exchange: GPS new, SYSTEM_TIME due (first), HIL_SENSOR last
  sim::ActuatorInput idle;
  vehicle->step(idle);
  SensorExchange x;
  x.vehicle = vehicle.get();
  x.time_usec = 2500;
  x.updated = vehicle->sensors().updated;
  x.gps = true;
  EXPECT_EQ(link->send_sensors(x), 0);
  pump(reactor);
  std::vector<std::uint32_t> ids = msgids_of(px4.receive_all());
  ASSERT_EQ(ids.size(), 3u);
  EXPECT_EQ(ids[0], mavlink::HilGps::kId);
  EXPECT_EQ(ids[1], mavlink::SystemTime::kId);
  EXPECT_EQ(ids.back(), mavlink::HilSensor::kId);

  // PX4 answers: actuators to the session, the ground-truth request taken here, a heartbeat for the router
  std::uint8_t seq = 0;
  mavlink::HilActuatorControls a;
  a.time_usec = 2500;
  a.mode = 129;
  a.controls[0] = 0.5f;
  mavlink::CommandLong interval;
  interval.command = 511;  // MAV_CMD_SET_MESSAGE_INTERVAL
  interval.param1 = 115;  // HIL_STATE_QUATERNION
  interval.param2 = 5000;
  mavlink::Heartbeat hb;
  const std::uint16_t link_port = px4.from_port;
  ASSERT_NE(link_port, 0);
  send_frame(px4, link_port, mavlink::pack(a, 1, 1, seq++));
  send_frame(px4, link_port, mavlink::pack(interval, 1, 1, seq++));
  send_frame(px4, link_port, mavlink::pack(hb, 1, 1, seq++));
  pump(reactor);
  ASSERT_EQ(rec.actuators.size(), 1u);
  EXPECT_EQ(rec.actuators[0].time_usec, 2500u);
  EXPECT_TRUE(rec.actuators[0].input.armed);
  EXPECT_FLOAT_EQ(static_cast<float>(rec.actuators[0].input.controls[0]), 0.5f);
  EXPECT_EQ(rec.actuators[0].frame_dt_s, 0.0);  // PX4: step to the next IMU sample
  ASSERT_EQ(rec.other_msgids.size(), 1u);  // the interval request is the simulator's, not the router's
  EXPECT_EQ(rec.other_msgids[0], mavlink::Heartbeat::kId);
  auto* px4_link = dynamic_cast<Px4HilLink*>(link.get());
  EXPECT_EQ(px4_link->ground_truth_interval_us(), 5000u);

  // asked for: ground truth goes out with the next exchange; SYSTEM_TIME not due again within 1 s
  x.time_usec = 5000;
  x.gps = false;
  EXPECT_EQ(link->send_sensors(x), 0);
  pump(reactor);
  ids = msgids_of(px4.receive_all());
  ASSERT_EQ(ids.size(), 2u);
  EXPECT_EQ(ids[0], mavlink::HilStateQuaternion::kId);
  EXPECT_EQ(ids[1], mavlink::HilSensor::kId);

  // input refused by the session (a link cut): read and dropped
  rec.accept = false;
  a.time_usec = 5000;
  send_frame(px4, link_port, mavlink::pack(a, 1, 1, seq++));
  pump(reactor);
  EXPECT_EQ(rec.actuators.size(), 1u);
  // MAVLink to the autopilot
  EXPECT_TRUE(link->send_mavlink(mavlink::pack(hb, 255, 190, 0)));
  pump(reactor);
  ids = msgids_of(px4.receive_all());
  ASSERT_EQ(ids.size(), 1u);
  EXPECT_EQ(ids[0], mavlink::Heartbeat::kId);
}

// one servo packet as ArduPilot SITL sends it: 16 channels, little-endian
std::vector<std::uint8_t> servo_packet(std::uint32_t frame_count, std::uint16_t pwm, std::uint16_t frame_rate) {
  std::vector<std::uint8_t> b(8 + 32, 0);
  auto u16 = [&](std::size_t at, std::uint16_t v) {
    b[at] = static_cast<std::uint8_t>(v & 0xff);
    b[at + 1] = static_cast<std::uint8_t>(v >> 8);
  };
  u16(0, 18458);
  u16(2, frame_rate);
  for (int i = 0; i < 4; ++i) b[4 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(frame_count >> (8 * i));
  for (int ch = 0; ch < 16; ++ch) u16(8 + 2 * static_cast<std::size_t>(ch), ch < 4 ? pwm : 1500);
  return b;
}

TEST(ArduPilotJsonLink, FramesBecomeCommandsAndEachGetsOneJsonLine) {
  const Scenario sc = scenario_with("{kind: ardupilot-json, port: 0}");
  auto vehicle = make_vehicle(sc, sc.vehicles[0], nullptr);
  io::Reactor reactor;
  auto link = make_autopilot_link(sc.vehicles[0], vehicle->model().actuator_count());
  ASSERT_NE(dynamic_cast<ArduPilotJsonLink*>(link.get()), nullptr);
  Recorder rec;
  link->open(reactor, rec);
  ASSERT_NE(link->bound_port(), 0);
  EXPECT_EQ(rec.ups, 0);  // up with the first frame
  EXPECT_FALSE(link->carries_mavlink());
  EXPECT_FALSE(link->send_mavlink(mavlink::pack(mavlink::Heartbeat{}, 1, 1, 0)));
  EXPECT_TRUE(link->autopilot_starts());

  Peer sitl;
  auto send = [&](const std::vector<std::uint8_t>& b) { sitl.send_to(link->bound_port(), b.data(), b.size()); };
  send(servo_packet(1, 1500, 400));
  pump(reactor);
  EXPECT_EQ(rec.ups, 1);
  ASSERT_EQ(rec.actuators.size(), 1u);
  EXPECT_DOUBLE_EQ(rec.actuators[0].frame_dt_s, 1.0 / 400);
  EXPECT_NEAR(rec.actuators[0].input.controls[0], 0.5, 1e-9);  // (1500 - 1000) / 1000
  // the session steps, then the link answers the sender with one JSON line
  sim::ActuatorInput idle;
  vehicle->step(idle);
  SensorExchange x;
  x.vehicle = vehicle.get();
  EXPECT_EQ(link->send_sensors(x), 0);
  std::vector<std::string> replies = sitl.receive_all();
  ASSERT_EQ(replies.size(), 1u);
  EXPECT_EQ(replies[0].front(), '{');
  EXPECT_EQ(replies[0].back(), '\n');
  EXPECT_NE(replies[0].find("\"imu\":"), std::string::npos);
  // the same frame again: the same reply, no command
  send(servo_packet(1, 1500, 400));
  pump(reactor);
  replies = sitl.receive_all();
  ASSERT_EQ(replies.size(), 1u);
  EXPECT_EQ(rec.actuators.size(), 1u);
  EXPECT_EQ(link->stats().repeated_frames, 1u);
  // garbage is counted and dropped
  const std::uint8_t junk[5] = {1, 2, 3, 4, 5};
  sitl.send_to(link->bound_port(), junk, sizeof junk);
  send(servo_packet(2, 1500, 0));  // frame_rate 0
  pump(reactor);
  EXPECT_EQ(link->stats().invalid_packets, 2u);
  EXPECT_EQ(rec.actuators.size(), 1u);
  // frame_count went back: ArduPilot restarted
  send(servo_packet(5, 1500, 400));
  send(servo_packet(1, 1500, 400));
  pump(reactor);
  EXPECT_EQ(rec.restarts, 1);
  EXPECT_EQ(rec.actuators.size(), 3u);
  EXPECT_EQ(rec.ups, 1);
}

TEST(AutopilotLink, NoneMeansNoLink) {
  const Scenario sc = scenario_with("{kind: none}");
  EXPECT_EQ(make_autopilot_link(sc.vehicles[0], 4), nullptr);
}

}  // namespace
}  // namespace hilsim::runtime
