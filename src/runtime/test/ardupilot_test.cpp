// ArduPilot SITL's JSON physics link through the whole core: a client
// double sends binary servo packets over UDP as SITL does (magic 18458,
// frame_rate, frame_count, pwm[16]) and reads the JSON line of each reply
// the way ArduPilot's parser does (shared/reference/px4-interface.md).
#include "runtime/core.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <stdexcept>

#include "core_test_support.h"

namespace hilsim::runtime {
namespace {

using testing::json_number;
using testing::json_vec3;

// ArduPilot SITL's side of the link: a UDP client to the physics port
class SitlClient {
 public:
  explicit SitlClient(std::uint16_t port) {
    fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (fd_ < 0 || connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0)
      throw std::runtime_error("udp connect");
  }
  ~SitlClient() { close(fd_); }

  // one servo packet: 16 channels, little-endian
  void send(std::uint32_t frame_count, std::uint16_t pwm_motors, std::uint16_t frame_rate = 1200) {
    std::uint8_t b[8 + 32] = {};
    auto u16 = [&](std::size_t at, std::uint16_t v) {
      b[at] = static_cast<std::uint8_t>(v & 0xff);
      b[at + 1] = static_cast<std::uint8_t>(v >> 8);
    };
    u16(0, 18458);
    u16(2, frame_rate);
    for (int i = 0; i < 4; ++i) b[4 + i] = static_cast<std::uint8_t>(frame_count >> (8 * i));
    for (int ch = 0; ch < 16; ++ch) u16(8 + 2 * static_cast<std::size_t>(ch), ch < 4 ? pwm_motors : 1500);
    (void)!::send(fd_, b, sizeof b, 0);
  }
  // the next reply datagram, empty when none came within timeout_ms
  std::string receive(int timeout_ms = 3000) {
    pollfd p{fd_, POLLIN, 0};
    if (poll(&p, 1, timeout_ms) <= 0) return {};
    char buf[2048];
    const ssize_t n = recv(fd_, buf, sizeof buf, 0);
    return n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string();
  }
  // send one frame and return its reply
  std::string step(std::uint32_t frame_count, std::uint16_t pwm_motors, std::uint16_t frame_rate = 1200) {
    send(frame_count, pwm_motors, frame_rate);
    return receive();
  }

 private:
  int fd_ = -1;
};

double timestamp_of(const std::string& reply) { return json_number(reply, "timestamp").value_or(NAN); }

struct ArduPilotCore {
  // the physics port comes from the OS (`port: any`): see port()
  ArduPilotCore() {
    const std::string yaml =
        "scenario: {name: ardupilot, sim_rate_hz: 1200, realtime: false, seed: 9}\n"
        "ground_stations: []\n"
        "vehicles:\n  - name: copter\n    model: x500\n    companion: none\n"
        "    link: {kind: ardupilot-json, port: any}\n";
    RunOptions opts;
    opts.quiet = true;
    core = std::make_unique<FrameworkCore>(parse_scenario(yaml, "ardupilot.yaml"), opts);
    core->start();
  }
  ~ArduPilotCore() { stop(); }
  // the session's counters are read after this (they belong to the shard's thread while it runs)
  void stop() {
    core->request_stop();
    core->stop();
  }
  const VehicleSession& session() const { return *core->sessions()[0]; }
  std::uint16_t port() const { return session().bound_port(); }
  // NED z of the body origin resting on its landing gear
  double rest_z_m() const { return -session().vehicle().model().ground_clearance_m(); }
  std::unique_ptr<FrameworkCore> core;
};

TEST(ArduPilotJson, OneCompactReplyPerFrameAdvancingByTheFramePeriod) {
  ArduPilotCore c;
  SitlClient sitl(c.port());
  EXPECT_EQ(c.session().sync(), SyncMode::kBoardDriven);
  constexpr int kFrames = 600;
  double accel_z_sum = 0;
  int accel_n = 0, bad_lines = 0, spaced = 0, bad_time = 0;
  double z_max_abs = 0;
  for (int k = 1; k <= kFrames; ++k) {
    const std::string reply = sitl.step(static_cast<std::uint32_t>(k), 1000);
    ASSERT_FALSE(reply.empty()) << "no reply to frame " << k;
    // one newline-terminated JSON object per datagram
    if (reply.front() != '{' || reply.back() != '\n' || reply.find('\n') != reply.size() - 1 ||
        reply[reply.size() - 2] != '}')
      ++bad_lines;
    // ArduPilot's parser skips exactly `"key":`: no space may follow a colon
    if (reply.find(": ") != std::string::npos || reply.find(":\t") != std::string::npos) ++spaced;
    // physics time advances 1/1200 s per frame (printed to the microsecond)
    if (std::abs(timestamp_of(reply) - k / 1200.0) > 1.5e-6) ++bad_time;
    const auto accel = json_vec3(reply, "accel_body");
    const auto pos = json_vec3(reply, "position");
    ASSERT_TRUE(accel && pos && json_vec3(reply, "gyro") && json_vec3(reply, "velocity")) << reply;
    ASSERT_TRUE(reply.find("\"quaternion\":[") != std::string::npos) << reply;
    if (k > kFrames / 2) {
      accel_z_sum += (*accel)[2];
      ++accel_n;
    }
    z_max_abs = std::max(z_max_abs, std::abs((*pos)[2] - c.rest_z_m()));
  }
  EXPECT_EQ(bad_lines, 0);
  EXPECT_EQ(spaced, 0);
  EXPECT_EQ(bad_time, 0);
  // at rest on the ground: specific force straight up, z = -g
  EXPECT_NEAR(accel_z_sum / accel_n, -9.80665, 0.05);
  EXPECT_LT(z_max_abs, 0.05);
  // exactly one reply per frame: nothing else is pending
  EXPECT_TRUE(sitl.receive(100).empty());
  c.stop();
  EXPECT_EQ(c.session().stats().exchanges, static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(c.session().stats().actuators, static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(c.session().link()->stats().invalid_packets, 0u);
}

TEST(ArduPilotJson, RepeatedFrameGetsTheSameReplyWithoutStepping) {
  ArduPilotCore c;
  SitlClient sitl(c.port());
  std::string last;
  for (int k = 1; k <= 50; ++k) last = sitl.step(static_cast<std::uint32_t>(k), 1000);
  ASSERT_FALSE(last.empty());
  // SITL re-sends its last frame while it waits: same answer, no step
  const std::string again = sitl.step(50, 1000);
  EXPECT_EQ(again, last);
  const std::string again2 = sitl.step(50, 1000);
  EXPECT_EQ(again2, last);
  // the next new frame is one period on, not three
  const std::string next = sitl.step(51, 1000);
  EXPECT_NEAR(timestamp_of(next) - timestamp_of(last), 1.0 / 1200.0, 1.5e-6);
  EXPECT_TRUE(sitl.receive(100).empty());
  c.stop();
  EXPECT_EQ(c.session().stats().exchanges, 51u);
  EXPECT_EQ(c.session().stats().actuators, 51u);  // commands; the repeats were the link's to answer
  EXPECT_EQ(c.session().link()->stats().repeated_frames, 2u);
}

TEST(ArduPilotJson, FrameCountGoingBackResetsTheVehicle) {
  ArduPilotCore c;
  SitlClient sitl(c.port());
  // climb a little, then SITL restarts (frame_count starts over)
  std::string before;
  for (int k = 1000; k < 1000 + 1200; ++k) before = sitl.step(static_cast<std::uint32_t>(k), 2000);
  ASSERT_FALSE(before.empty());
  EXPECT_NEAR(timestamp_of(before), 1.0, 1e-5);
  ASSERT_LT((*json_vec3(before, "position"))[2], c.rest_z_m() - 0.5);
  const std::string after = sitl.step(1, 1000);
  ASSERT_FALSE(after.empty());
  // time starts over (one frame after the reset) and the vehicle is back at its start
  EXPECT_NEAR(timestamp_of(after), 1.0 / 1200.0, 1.5e-6);
  EXPECT_NEAR((*json_vec3(after, "position"))[2], c.rest_z_m(), 0.01);
  const std::string next = sitl.step(2, 1000);
  EXPECT_NEAR(timestamp_of(next), 2.0 / 1200.0, 1.5e-6);
}

TEST(ArduPilotJson, FullPwmOnAllMotorsClimbs) {
  ArduPilotCore c;
  SitlClient sitl(c.port());
  std::string reply;
  for (int k = 1; k <= 1200; ++k) reply = sitl.step(static_cast<std::uint32_t>(k), 2000);
  ASSERT_FALSE(reply.empty());
  const auto pos = json_vec3(reply, "position");
  const auto vel = json_vec3(reply, "velocity");
  ASSERT_TRUE(pos && vel);
  EXPECT_LT((*pos)[2], c.rest_z_m() - 1.0) << "PWM 2000 on the four motors must climb (NED z negative)";
  EXPECT_LT((*vel)[2], -1.0);
  // and straight up: no motor imbalance
  EXPECT_NEAR((*pos)[0], 0.0, 0.05);
  EXPECT_NEAR((*pos)[1], 0.0, 0.05);
}

TEST(ArduPilotJson, FrameRateSetsTheStep) {
  // SITL asks 400 Hz: every frame is three 1200 Hz physics steps
  ArduPilotCore c;
  SitlClient sitl(c.port());
  std::string reply;
  for (int k = 1; k <= 100; ++k) reply = sitl.step(static_cast<std::uint32_t>(k), 1000, 400);
  EXPECT_NEAR(timestamp_of(reply), 100 / 400.0, 1.5e-6);
}

}  // namespace
}  // namespace hilsim::runtime
