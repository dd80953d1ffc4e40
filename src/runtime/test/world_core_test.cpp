// The framework core with an in-process world: what the world's sensors
// report reaches the ground station as MAVLink, and a vehicle stands on
// the box it was spawned on.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <map>
#include <thread>

#include "core_test_support.h"
#include "mavlink/encoder.h"
#include "mavlink/messages.h"
#include "mavlink/parser.h"
#include "runtime/core.h"

namespace hilsim::runtime {
namespace {

// a UDP socket on 127.0.0.1:port, as a ground station listens
struct Listener {
  int fd = -1;
  explicit Listener(int port) {
    fd = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) ADD_FAILURE() << "bind " << port;
  }
  ~Listener() { close(fd); }
  template <class F>
  void drain(mavlink::Parser& p, F&& on_frame) {
    std::uint8_t buf[4096];
    for (;;) {
      const ssize_t n = recv(fd, buf, sizeof buf, 0);
      if (n <= 0) return;
      p.feed(buf, static_cast<std::size_t>(n), on_frame);
    }
  }
};

TEST(WorldCore, WorldSensorsReportToTheGroundStationAsMavlink) {
  const int port = testing::port_base();
  const std::string yaml =
      "scenario: {name: ws, duration_s: 1.0, realtime: false}\n"
      "ground_stations: [udp:127.0.0.1:" +
      std::to_string(port) +
      "]\n"
      "vehicles:\n"
      "  - name: v\n"
      "    model: x500\n"
      "    pose: {north_m: -8, east_m: 15}\n"  // on the platform
      "    companion: none\n"
      "    link: {kind: none, route_mavlink: true}\n"
      "    world_sensors:\n"
      "      ranges: [{name: front, direction_frd: [1, 0, 0], max_m: 40, rate_hz: 25, noise_m: 0}]\n"
      "      lidar: {beams: 36, rate_hz: 5, max_m: 40, noise_m: 0}\n"
      "      areas: {rate_hz: 25}\n"
      "world:\n"
      "  file: obstacles.xml\n"
      "  areas: [{name: deck, center_ned_m: [-8, 15, -2], size_m: [3, 3, 2]}]\n";
  Listener gcs(port);
  RunOptions opts;
  opts.quiet = true;
  FrameworkCore core(parse_scenario(yaml, "ws.yaml"), opts);
  // spawned on the platform's top (1.5 m), not the floor under it
  EXPECT_NEAR(core.sessions()[0]->vehicle().truth().state.p_ned_m.z(), -1.5 - 0.2, 0.01);
  core.start();
  mavlink::Parser parser;
  std::map<std::uint32_t, int> seen;
  double front_cm = -1;
  int obstacle_sectors = 0;
  std::string texts;
  auto on_frame = [&](const mavlink::Frame& f) {
    if (f.compid != 158) return;
    ++seen[f.msgid];
    mavlink::DistanceSensor d;
    if (mavlink::unpack(f, d) && d.id == 1) front_cm = d.current_distance;
    mavlink::ObstacleDistance o;
    if (mavlink::unpack(f, o)) {
      obstacle_sectors = 0;
      for (auto v : o.distances) obstacle_sectors += v != 65535 ? 1 : 0;
    }
    mavlink::Statustext t;
    if (mavlink::unpack(f, t)) texts += std::string(t.text.data(), strnlen(t.text.data(), t.text.size())) + ";";
  };
  ASSERT_TRUE(testing::wait_for(
      [&] {
        gcs.drain(parser, on_frame);
        return core.sessions()[0]->finished();
      },
      30));
  core.stop();
  gcs.drain(parser, on_frame);
  // 1 s of sim: 25 range readings, 5 scans, one area event (entered at start)
  EXPECT_GE(seen[mavlink::DistanceSensor::kId], 20);
  EXPECT_GE(seen[mavlink::ObstacleDistance::kId], 4);
  EXPECT_EQ(obstacle_sectors, 36);
  EXPECT_EQ(seen[mavlink::NamedValueInt::kId], 1);
  EXPECT_NE(texts.find("area 'deck': entered"), std::string::npos) << texts;
  // facing north along E = 15 nothing is within 40 m (wall_north ends at E = 10):
  // reported as max + 1 cm, as MAVLink says
  EXPECT_EQ(front_cm, 4001);
}

}  // namespace
}  // namespace hilsim::runtime
