// The ground-station side of the core: what 15 PX4 instances say on their
// simulator links reaches a real, independent ground-station parser
// (node-mavlink, test/node/gcs_listen.js), and a command a ground station
// targets at one system reaches that vehicle only.
#include "runtime/core.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdio>
#include <map>
#include <set>
#include <stdexcept>

#include "core_test_support.h"
#include "mavlink/encoder.h"
#include "mavlink/messages.h"
#include "mavlink/parser.h"
#include "px4_double.h"

namespace hilsim::runtime {
namespace {

using testing::all_finished;
using testing::json_number;
using testing::Px4DoubleFleet;
using testing::Px4DoubleOptions;
using testing::wait_for;

constexpr int kVehicles = 15;

// the vehicles' simulator ports come from the OS (`port: any`), and so do the test's own endpoints
std::string fleet_yaml(double duration_s, const std::string& ground_stations, const std::string& endpoints,
                       bool route = true) {
  return "scenario: {name: gcs, duration_s: " + std::to_string(duration_s) +
         ", realtime: false, seed: 4}\n"
         "ground_stations: [" +
         ground_stations + "]\nendpoints: [" + endpoints +
         "]\n"
         "vehicles:\n  - name: v\n    model: x500\n    count: " +
         std::to_string(kVehicles) +
         "\n    companion: none\n    link: {kind: px4-sitl, route_mavlink: " + (route ? "true" : "false") +
         ", port: any}\n";
}

std::vector<Px4DoubleOptions> px4_fleet(const FrameworkCore& core) {
  std::vector<Px4DoubleOptions> v;
  for (int i = 0; i < kVehicles; ++i) {
    Px4DoubleOptions o;
    o.port = core.sessions()[static_cast<std::size_t>(i)]->bound_port();
    o.sysid = static_cast<std::uint8_t>(i + 1);
    v.push_back(o);
  }
  return v;
}

// {"1":4,"2":4,...} after `"key":` as sysid -> count; false when malformed
bool json_int_map(const std::string& text, const std::string& key, std::map<int, long>& out) {
  const std::size_t at = text.find("\"" + key + "\":{");
  if (at == std::string::npos) return false;
  const char* p = text.c_str() + at + key.size() + 4;
  while (*p != '}') {
    if (*p == ',') ++p;
    if (*p != '"') return false;
    char* end = nullptr;
    const long k = std::strtol(p + 1, &end, 10);
    if (end[0] != '"' || end[1] != ':') return false;
    p = end + 2;
    out[static_cast<int>(k)] = std::strtol(p, &end, 10);
    if (end == p) return false;
    p = end;
  }
  return true;
}

TEST(GroundStation, NodeMavlinkHearsFifteenPx4Heartbeats) {
  // node-mavlink is the independent parser: missing tools are a failure, not a skip
  const std::string dir = HILSIM_SOURCE_DIR "/test/node";
  ASSERT_EQ(access((dir + "/gcs_listen.js").c_str(), R_OK), 0) << dir << "/gcs_listen.js missing";
  ASSERT_EQ(access((dir + "/node_modules/node-mavlink").c_str(), R_OK), 0)
      << "node-mavlink is not installed: run `npm ci` in " << dir;
  // listen first (the core's UDP ground-station link is a client to it), on a port the OS picks
  const std::string cmd = "cd '" + dir + "' && exec node gcs_listen.js 0 5 2>&1";
  std::FILE* gcs = popen(cmd.c_str(), "r");
  ASSERT_NE(gcs, nullptr) << "cannot run " << cmd;
  char line[65536];
  ASSERT_NE(std::fgets(line, sizeof line, gcs), nullptr) << "gcs_listen.js printed nothing (is node installed?)";
  const std::string listening = line;
  const int gcs_port = static_cast<int>(json_number(listening, "listening").value_or(0));
  ASSERT_GT(gcs_port, 0) << "gcs_listen.js: " << listening;

  RunOptions opts;
  opts.quiet = true;
  FrameworkCore core(parse_scenario(fleet_yaml(3.0, "udp:127.0.0.1:" + std::to_string(gcs_port), ""), "gcs.yaml"),
                     opts);
  Px4DoubleFleet px4(px4_fleet(core));
  core.start();
  px4.start();
  const bool done = wait_for([&] { return all_finished(core); }, 60);
  core.stop();
  px4.stop();
  // the listener prints its result when its 5 s are up
  std::string result;
  while (std::fgets(line, sizeof line, gcs)) result += line;
  const int status = pclose(gcs);
  ASSERT_TRUE(done) << "the fleet never reached 3 s of sim time";
  ASSERT_EQ(status, 0) << "gcs_listen.js failed: " << result;

  std::map<int, long> heartbeats, messages;
  ASSERT_TRUE(json_int_map(result, "heartbeats", heartbeats)) << result;
  ASSERT_TRUE(json_int_map(result, "messages", messages)) << result;
  EXPECT_EQ(json_number(result, "crcErrors").value_or(-1), 0) << result;
  // 15 distinct systems 1..15, each heard at connect and at 1 s and 2 s of sim time at least
  ASSERT_EQ(heartbeats.size(), static_cast<std::size_t>(kVehicles)) << result;
  long total = 0;
  for (int sysid = 1; sysid <= kVehicles; ++sysid) {
    EXPECT_GE(heartbeats[sysid], 3) << "sysid " << sysid << ": " << result;
    total += heartbeats[sysid];
  }
  // HIL traffic (sensors, actuators, the ground-truth request) never reaches the ground station
  EXPECT_EQ(messages.size(), 1u) << result;
  EXPECT_EQ(messages[0], total) << result;
  std::uint64_t to_router = 0;
  for (const auto& s : core.sessions()) to_router += s->stats().to_router;
  EXPECT_EQ(static_cast<std::uint64_t>(total), to_router);
}

// PX4 SITL serves its own MAVLink ports; by default hilsim does not speak
// for it on 14550: a ground station answering the first sender it hears
// (pymavlink's udpin and many scripts) must find PX4 itself, not hilsim
TEST(GroundStation, Px4SitlLinkIsNotRelayedUnlessAsked) {
  RunOptions opts;
  opts.quiet = true;
  FrameworkCore core(parse_scenario(fleet_yaml(0, "", "udp-server:127.0.0.1:0", /*route=*/false), "gcs.yaml"), opts);
  const int server_port = core.endpoint_port(0);
  ASSERT_GT(server_port, 0);
  Px4DoubleFleet px4(px4_fleet(core));
  core.start();
  px4.start();
  int gcs_fd = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  ASSERT_GE(gcs_fd, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<std::uint16_t>(server_port));
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  mavlink::Heartbeat hb;
  hb.type = 6;
  hb.mavlink_version = 3;
  const mavlink::Frame f = mavlink::pack(hb, 255, 190, 0);
  (void)!sendto(gcs_fd, f.data(), f.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
  // the doubles send heartbeats on their simulator links every sim second
  ASSERT_TRUE(wait_for(
      [&] {
        std::uint64_t dropped = 0;
        for (const auto& s : core.sessions()) dropped += s->stats().not_routed;
        return dropped >= 2 * static_cast<std::uint64_t>(kVehicles);
      },
      30))
      << "the doubles' heartbeats never arrived";
  timeval tv{0, 300000};
  setsockopt(gcs_fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  char buf[512];
  const ssize_t n = recv(gcs_fd, buf, sizeof buf, 0);
  core.request_stop();
  core.stop();
  px4.stop();
  ::close(gcs_fd);
  EXPECT_LT(n, 0) << "hilsim relayed " << n << " bytes of the vehicle's MAVLink to the ground station";
  for (const auto& s : core.sessions()) {
    EXPECT_EQ(s->stats().to_router, 0u);
    EXPECT_EQ(s->stats().from_router, 0u);
  }
  for (std::size_t i = 0; i < px4.size(); ++i) EXPECT_EQ(px4.autopilot(i).commands(), 0u);
}

// a ground station on a UDP socket, talking to the core's udp-server endpoint
class GcsSocket {
 public:
  explicit GcsSocket(int server_port) {
    fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(server_port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (fd_ < 0 || connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0)
      throw std::runtime_error("udp connect");
  }
  ~GcsSocket() { close(fd_); }
  void send(const mavlink::Frame& f) { (void)!::send(fd_, f.data(), f.size(), 0); }
  // read for up to timeout_ms; returns the sysids heard in HEARTBEATs
  void listen(std::set<int>& heartbeat_sysids, int timeout_ms) {
    std::uint8_t buf[2048];
    pollfd p{fd_, POLLIN, 0};
    if (poll(&p, 1, timeout_ms) <= 0) return;
    const ssize_t n = recv(fd_, buf, sizeof buf, 0);
    if (n <= 0) return;
    parser_.feed(buf, static_cast<std::size_t>(n), [&](const mavlink::Frame& f) {
      if (f.msgid == mavlink::Heartbeat::kId) heartbeat_sysids.insert(f.sysid);
    });
  }

 private:
  int fd_ = -1;
  mavlink::Parser parser_;
};

// PX4 SITL's extra MAVLink instance for hilsim (`hilsim run --px4`, or
// --observe for a PX4 started by hand) fills the vehicle list and is heard
// by nothing else: the GCS already has PX4's own link
TEST(GroundStation, AnObservedStreamFillsTheVehicleListAndIsNotRouted) {
  RunOptions opts;
  opts.quiet = true;
  opts.observe = {"px4-telemetry=udp-server:127.0.0.1:0"};
  FrameworkCore core(parse_scenario("scenario: {name: obs, realtime: false}\n"
                                    "ground_stations: [udp-server:127.0.0.1:0]\n"
                                    "vehicles:\n  - {name: uav, model: iris, companion: none,"
                                    " link: {kind: px4-sitl, port: any}}\n",
                                    "obs.yaml"),
                     opts);
  ASSERT_GT(core.observe_port(0), 0);
  core.start();
  GcsSocket gcs(core.endpoint_port(0));
  mavlink::Heartbeat ghb;
  ghb.type = 6;
  ghb.mavlink_version = 3;
  gcs.send(mavlink::pack(ghb, 255, 190, 0));  // the ground station is now a peer the router could send to
  int px4_fd = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  ASSERT_GE(px4_fd, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(core.observe_port(0));
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  mavlink::Heartbeat hb;
  hb.type = 2;
  hb.autopilot = 12;  // MAV_AUTOPILOT_PX4
  hb.base_mode = 128 | 1;  // armed, custom mode
  hb.custom_mode = (4u << 16) | (3u << 24);  // AUTO.LOITER
  hb.system_status = 4;
  hb.mavlink_version = 3;
  mavlink::SysStatus st;
  st.voltage_battery = 15800;
  st.battery_remaining = 87;
  for (std::uint8_t seq = 0; seq < 3; ++seq)
    for (const mavlink::Frame& f : {mavlink::pack(hb, 1, 1, seq), mavlink::pack(st, 1, 1, seq)})
      (void)!sendto(px4_fd, f.data(), f.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
  const bool heard = wait_for([&] { return core.telemetry().read(0).heartbeats >= 3; }, 10);
  std::set<int> relayed;
  gcs.listen(relayed, 300);
  const VehicleTelemetry t = core.telemetry().read(0);
  core.request_stop();
  core.stop();
  ::close(px4_fd);
  ASSERT_TRUE(heard) << "the observed heartbeats never reached the vehicle list";
  EXPECT_TRUE(t.armed);
  EXPECT_STREQ(t.mode.data(), "HOLD");
  EXPECT_EQ(t.battery_remaining_pct, 87);
  EXPECT_NEAR(t.battery_v, 15.8, 1e-3);
  EXPECT_TRUE(relayed.empty()) << "the observed stream was relayed to the ground station";
}

mavlink::Frame gcs_command(std::uint8_t target_system, std::uint8_t seq) {
  mavlink::CommandLong c;
  c.target_system = target_system;
  c.target_component = target_system == 0 ? 0 : 1;
  c.command = 512;  // MAV_CMD_REQUEST_MESSAGE
  c.param1 = 148;  // AUTOPILOT_VERSION
  return mavlink::pack(c, 255, 190, seq);
}

TEST(GroundStation, TargetedCommandReachesOnlyItsVehicle) {
  RunOptions opts;
  opts.quiet = true;
  FrameworkCore core(parse_scenario(fleet_yaml(0, "", "udp-server:127.0.0.1:0"), "gcs.yaml"), opts);
  const int server_port = core.endpoint_port(0);
  ASSERT_GT(server_port, 0);
  Px4DoubleFleet px4(px4_fleet(core));
  core.start();
  px4.start();

  // announce the ground station, then wait until every vehicle's heartbeat came through
  // (the router has then learned where each system lives)
  GcsSocket gcs(server_port);
  mavlink::Heartbeat hb;
  hb.type = 6;  // GCS
  hb.autopilot = 8;
  hb.mavlink_version = 3;
  std::uint8_t seq = 0;
  gcs.send(mavlink::pack(hb, 255, 190, seq++));
  std::set<int> heard;
  ASSERT_TRUE(wait_for(
      [&] {
        gcs.listen(heard, 20);
        return heard.size() == static_cast<std::size_t>(kVehicles);
      },
      30))
      << "heard heartbeats from " << heard.size() << " of " << kVehicles << " systems";

  // a command for system 7, then a broadcast one: per-link order means any copy of the
  // first that went astray arrives before the second
  gcs.send(gcs_command(7, seq++));
  ASSERT_TRUE(wait_for([&] { return px4.autopilot(6).commands() == 1; }, 10)) << "#7 never got its command";
  gcs.send(gcs_command(0, seq++));
  ASSERT_TRUE(wait_for(
      [&] {
        for (std::size_t i = 0; i < px4.size(); ++i)
          if (px4.autopilot(i).commands() < (i == 6 ? 2u : 1u)) return false;
        return true;
      },
      10))
      << "the broadcast command did not reach every vehicle";
  core.request_stop();
  core.stop();
  px4.stop();
  for (std::size_t i = 0; i < px4.size(); ++i) {
    if (i == 6) {
      EXPECT_EQ(px4.autopilot(i).commands(), 2u) << "double #7";
    } else {
      EXPECT_EQ(px4.autopilot(i).commands(), 1u) << "double #" << i + 1 << " got a command meant for #7";
    }
    EXPECT_EQ(px4.autopilot(i).crc_errors(), 0u);
  }
}

}  // namespace
}  // namespace hilsim::runtime
