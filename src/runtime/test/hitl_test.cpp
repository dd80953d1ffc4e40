// HITL: a vehicle on a px4-hitl link over a pseudo-terminal. The core opens
// the slave as its serial device; a fake PX4 board plays on the master the
// way a real one does on USB (shared/reference/px4-interface.md, "HITL"):
// HIL_ACTUATOR_CONTROLS at its own 200 Hz with its own clock, flags 0,
// mode 129, HEARTBEAT at 1 Hz, and a SET_MESSAGE_INTERVAL asking for
// HIL_STATE_QUATERNION, which the simulator must ignore in HITL.
#include "runtime/core.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <pty.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <thread>

#include "core_test_support.h"
#include "io/clock.h"
#include "mavlink/encoder.h"
#include "mavlink/messages.h"
#include "mavlink/parser.h"
#include "runtime/px4_hil_link.h"

namespace hilsim::runtime {
namespace {

using testing::wait_for;

// a pseudo-terminal; the master is raw and non-blocking
struct Pty {
  Pty() {
    char name[256] = {};
    if (openpty(&master, &slave, name, nullptr, nullptr) != 0) throw std::runtime_error("openpty failed");
    path = name;
    termios tio{};
    tcgetattr(master, &tio);
    cfmakeraw(&tio);
    tcsetattr(master, TCSANOW, &tio);
    fcntl(master, F_SETFL, fcntl(master, F_GETFL) | O_NONBLOCK);
  }
  ~Pty() {
    if (master >= 0) close(master);
    close(slave);
  }
  int master = -1, slave = -1;
  std::string path;
};

struct BoardOptions {
  std::uint8_t sysid = 1;
  float throttle = 0;  // all four motors
  bool stream = true;  // false: one HIL_ACTUATOR_CONTROLS at start, then silence
  double actuator_rate_hz = 200;
  std::uint64_t unplug_at_us = 0;  // close the port at this HIL_SENSOR time (0: never)
};

// A PX4 board in HITL mode on the pty master: streams actuators on its own
// clock, counts what the simulator sends. Runs its own thread; counters are atomics.
class FakeBoard {
 public:
  FakeBoard(int fd, BoardOptions options) : fd_(fd), options_(options) {}
  ~FakeBoard() { stop(); }
  void start() {
    thread_ = std::thread([this] { run(); });
  }
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  // read what is still in the pty until it stays quiet (after the core stopped)
  void drain_then_stop() {
    draining_ = true;
    stop();
  }

  std::atomic<std::uint64_t> sensors{0}, ground_truth{0}, gps{0}, other{0}, crc_errors{0};
  std::atomic<std::uint64_t> foreign_sysid{0};  // simulator frames not from the vehicle's system id
  std::atomic<std::uint64_t> period_errors{0};  // HIL_SENSOR time steps other than the expected one
  std::atomic<std::uint64_t> actuators_sent{0}, heartbeats_sent{0}, write_failures{0};
  std::atomic<std::uint64_t> expected_step_us{4000};
  std::atomic<std::uint64_t> first_time_us{0}, last_time_us{0};
  std::atomic<bool> unplugged{false};  // the board closed its end (the pty master)

 private:
  void send(const mavlink::Frame& f) {
    if (write(fd_, f.data(), f.size()) != static_cast<ssize_t>(f.size())) ++write_failures;
  }
  void ask_for_ground_truth() {
    mavlink::CommandLong c;
    c.command = 511;
    c.param1 = 115;
    c.param2 = 5000;
    send(mavlink::pack(c, options_.sysid, 1, seq_++));
  }
  void send_actuators(std::uint64_t board_time_us) {
    mavlink::HilActuatorControls a;
    a.time_usec = board_time_us;
    a.mode = 129;
    a.flags = 0;
    for (int m = 0; m < 4; ++m) a.controls[static_cast<std::size_t>(m)] = options_.throttle;
    send(mavlink::pack(a, options_.sysid, 1, seq_++));
    ++actuators_sent;
  }
  void send_heartbeat() {
    mavlink::Heartbeat hb;
    hb.type = 2;
    hb.autopilot = 12;
    hb.base_mode = 1 | 128;
    hb.system_status = 4;
    hb.mavlink_version = 3;
    send(mavlink::pack(hb, options_.sysid, 1, seq_++));
    ++heartbeats_sent;
  }
  void on_frame(const mavlink::Frame& f) {
    if (f.sysid != options_.sysid) ++foreign_sysid;
    mavlink::HilSensor s;
    if (mavlink::unpack(f, s)) {
      if (sensors++ == 0) {
        first_time_us = s.time_usec;
        ask_for_ground_truth();  // PX4 asks again once the simulator talks
      } else if (s.time_usec - last_time_us != expected_step_us) {
        ++period_errors;
      }
      last_time_us = s.time_usec;
      if (options_.unplug_at_us > 0 && s.time_usec >= options_.unplug_at_us && !unplugged) {
        // the USB cable is pulled: the device goes away
        close(fd_);
        unplugged = true;
      }
      return;
    }
    if (f.msgid == mavlink::HilStateQuaternion::kId)
      ++ground_truth;
    else if (f.msgid == mavlink::HilGps::kId)
      ++gps;
    else
      ++other;
  }
  void run() {
    const TimeNs t0 = io::monotonic_now_ns();
    auto board_us = [t0] { return static_cast<std::uint64_t>((io::monotonic_now_ns() - t0) / kNsPerUs); };
    const TimeNs period = static_cast<TimeNs>(1e9 / options_.actuator_rate_hz);
    TimeNs next_act = t0, next_hb = t0;
    send_heartbeat();
    ask_for_ground_truth();
    if (!options_.stream) send_actuators(board_us());
    std::uint8_t buf[4096];
    int quiet_polls = 0;
    bool stopping = false;
    while (true) {
      if (stop_ && !stopping) {
        stopping = true;
        quiet_polls = 0;  // count quiet 20 ms polls from here
      }
      if (stopping && (!draining_ || quiet_polls >= 5 || unplugged)) break;
      if (unplugged) {
        usleep(1000);
        continue;
      }
      const TimeNs now = io::monotonic_now_ns();
      if (!stop_ && options_.stream && now >= next_act) {
        send_actuators(board_us());
        next_act += period;
        if (next_act < now) next_act = now + period;  // late: re-anchor, no burst
      }
      if (!stop_ && now >= next_hb) {
        if (now > t0) send_heartbeat();
        next_hb += kNsPerS;
      }
      pollfd p{fd_, POLLIN, 0};
      const int wait_ms = stop_ ? 20 : 1;
      if (poll(&p, 1, wait_ms) <= 0 || (p.revents & POLLIN) == 0) {
        ++quiet_polls;
        continue;
      }
      const ssize_t n = read(fd_, buf, sizeof buf);
      if (n <= 0) {
        ++quiet_polls;
        continue;
      }
      quiet_polls = 0;
      parser_.feed(buf, static_cast<std::size_t>(n), [&](const mavlink::Frame& f) {
        if (!unplugged) on_frame(f);
      });
      crc_errors = parser_.counters().crc_errors;
    }
  }

  int fd_;
  BoardOptions options_;
  mavlink::Parser parser_;
  std::uint8_t seq_ = 0;
  std::thread thread_;
  std::atomic<bool> stop_{false}, draining_{false};
};

// a UDP socket on 127.0.0.1 (OS-picked port) standing in for a ground station
struct GroundStationSocket {
  GroundStationSocket() {
    fd = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (fd < 0 || bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) throw std::runtime_error("bind");
    socklen_t len = sizeof a;
    getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
    port = ntohs(a.sin_port);
  }
  ~GroundStationSocket() { close(fd); }
  // everything that arrived so far: heartbeats from `sysid`, and all frames
  void read_all(std::uint8_t sysid, std::uint64_t& heartbeats, std::uint64_t& frames, std::uint64_t& hil) {
    mavlink::Parser parser;
    std::uint8_t buf[2048];
    while (true) {
      pollfd p{fd, POLLIN, 0};
      if (poll(&p, 1, 50) <= 0) break;
      const ssize_t n = recv(fd, buf, sizeof buf, 0);
      if (n <= 0) break;
      parser.feed(buf, static_cast<std::size_t>(n), [&](const mavlink::Frame& f) {
        ++frames;
        if (f.msgid == mavlink::Heartbeat::kId && f.sysid == sysid) ++heartbeats;
        if (f.msgid == mavlink::HilActuatorControls::kId || f.msgid == mavlink::CommandLong::kId ||
            f.msgid == mavlink::HilSensor::kId)
          ++hil;
      });
    }
  }
  int fd = -1;
  std::uint16_t port = 0;
};

std::string hitl_yaml(const Pty& pty, int gs_port, double duration_s, const std::string& rate = "",
                      double sim_rate_hz = 250) {
  return "scenario: {name: hitl, duration_s: " + std::to_string(duration_s) +
         ", realtime: false, seed: 5, sim_rate_hz: " + std::to_string(sim_rate_hz) +
         "}\n"
         "ground_stations: [udp:127.0.0.1:" +
         std::to_string(gs_port) +
         "]\n"
         "vehicles:\n  - name: board\n    model: x500\n    companion: none\n"
         "    link: {kind: px4-hitl, device: " +
         pty.path + ", baud: 921600" + rate + "}\n";
}

struct HitlRun {
  std::uint64_t exchanges, actuators, stale, to_router, send_failures, disconnects;
  double z_m, sim_s, rest_z_m, vz_m_s;
  LinkState state;
};

HitlRun run_hitl(const std::string& yaml, FakeBoard& board) {
  RunOptions opts;
  opts.quiet = true;
  FrameworkCore core(parse_scenario(yaml, "hitl.yaml"), opts);
  const VehicleSession& s = *core.sessions()[0];
  EXPECT_EQ(s.sync(), SyncMode::kSimulatorDriven) << "a px4-hitl link is simulator-driven by default";
  board.start();
  core.start();
  EXPECT_TRUE(wait_for([&] { return s.finished(); }, 30)) << "the HITL vehicle never reached the duration";
  core.stop();
  board.drain_then_stop();
  const SessionStats& st = s.stats();
  const auto& truth = s.vehicle().truth().state;
  return {st.exchanges,
          st.actuators,
          st.stale_actuators,
          st.to_router,
          st.send_failures,
          st.disconnects,
          truth.p_ned_m.z(),
          ns_to_s(s.vehicle().time_ns()),
          -s.vehicle().model().ground_clearance_m(),
          truth.v_ned_m_s.z(),
          s.state()};
}

TEST(Hitl, SensorRateGroundTruthOffAndFullThrottleClimbs) {
  Pty pty;
  GroundStationSocket gs;
  BoardOptions bo;
  bo.throttle = 1.0f;
  FakeBoard board(pty.master, bo);
  const HitlRun r = run_hitl(hitl_yaml(pty, gs.port, 2.0), board);

  // HIL_SENSOR at the configured 250 Hz of sim time, every one of them at the board
  EXPECT_NEAR(r.sim_s, 2.0, 1e-9);
  EXPECT_EQ(r.exchanges, 500u);
  EXPECT_EQ(board.sensors.load(), r.exchanges);
  EXPECT_EQ(board.period_errors.load(), 0u) << "HIL_SENSOR time_usec must step by 4000 us";
  EXPECT_EQ(board.last_time_us.load() - board.first_time_us.load(), 499u * 4000u);
  EXPECT_EQ(r.send_failures, 0u);
  EXPECT_EQ(board.crc_errors.load(), 0u);
  EXPECT_EQ(board.write_failures.load(), 0u);
  EXPECT_EQ(board.foreign_sysid.load(), 0u);
  EXPECT_GT(board.gps.load(), 0u);
  // asked twice with SET_MESSAGE_INTERVAL(115), yet never sent in HITL
  EXPECT_EQ(board.ground_truth.load(), 0u);

  // the board's 200 Hz stream on its own clock was taken, never treated as stale
  EXPECT_GE(r.actuators, 100u);
  EXPECT_LE(r.actuators, board.actuators_sent.load());
  EXPECT_EQ(r.stale, 0u);
  EXPECT_LT(r.z_m, -3.0) << "full throttle must make the vehicle climb";

  // the board's HEARTBEATs went to the router and out to the ground station; HIL traffic did not
  EXPECT_GT(r.to_router, 0u);
  EXPECT_LE(r.to_router, board.heartbeats_sent.load());
  std::uint64_t heartbeats = 0, frames = 0, hil = 0;
  gs.read_all(bo.sysid, heartbeats, frames, hil);
  EXPECT_GT(heartbeats, 0u);
  EXPECT_EQ(heartbeats, r.to_router);
  EXPECT_EQ(hil, 0u) << "HIL frames and the SET_MESSAGE_INTERVAL must not reach the ground station";
}

TEST(Hitl, ZeroThrottleStaysOnTheGround) {
  Pty pty;
  GroundStationSocket gs;
  BoardOptions bo;
  bo.throttle = 0.0f;
  FakeBoard board(pty.master, bo);
  const HitlRun r = run_hitl(hitl_yaml(pty, gs.port, 1.0), board);
  EXPECT_EQ(r.exchanges, 250u);
  EXPECT_EQ(board.sensors.load(), 250u);
  EXPECT_GE(r.actuators, 50u);
  EXPECT_NEAR(r.z_m, r.rest_z_m, 0.02) << "zero throttle (armed) must keep it on the ground";
}

TEST(Hitl, OneCommandIsHeldUntilTheNext) {
  // a single full-throttle command, then silence: zero-order hold keeps the motors at it
  Pty pty;
  GroundStationSocket gs;
  BoardOptions bo;
  bo.throttle = 1.0f;
  bo.stream = false;
  FakeBoard board(pty.master, bo);
  const HitlRun r = run_hitl(hitl_yaml(pty, gs.port, 2.0), board);
  EXPECT_EQ(board.actuators_sent.load(), 1u);
  EXPECT_EQ(r.actuators, 1u);
  EXPECT_EQ(r.exchanges, 500u);
  EXPECT_LT(r.z_m, -3.0) << "the one command must be held for the whole run";
}

TEST(Hitl, ConfiguredRateSetsTheSensorPeriod) {
  // rate_hz 200 with a 1000 Hz simulation: HIL_SENSOR every 5000 us of sim time, 200 per sim second
  Pty pty;
  GroundStationSocket gs;
  FakeBoard board(pty.master, BoardOptions{});
  board.expected_step_us = 5000;
  const HitlRun r = run_hitl(hitl_yaml(pty, gs.port, 1.0, ", rate_hz: 200", 1000), board);
  EXPECT_NEAR(r.sim_s, 1.0, 1e-9);
  EXPECT_EQ(r.exchanges, 200u);
  EXPECT_EQ(board.sensors.load(), 200u);
  EXPECT_EQ(board.period_errors.load(), 0u);
}

TEST(Hitl, ALossyLateBoardLinkIsImpairedBothWays) {
  // the board behind a radio-grade link: 20 % of the frames lost each way,
  // 10 ms late; the simulator-driven vehicle steps on regardless
  Pty pty;
  GroundStationSocket gs;
  FakeBoard board(pty.master, BoardOptions{});
  RunOptions opts;
  opts.quiet = true;
  FrameworkCore core(
      parse_scenario(hitl_yaml(pty, gs.port, 2.0, ", impair: {loss_pct: 20, latency_ms: 10, seed: 4}"), "hitl.yaml"),
      opts);
  const VehicleSession& s = *core.sessions()[0];
  board.start();
  core.start();
  ASSERT_TRUE(wait_for([&] { return s.finished(); }, 30));
  core.stop();
  board.drain_then_stop();
  const auto* link = dynamic_cast<const Px4HilLink*>(s.link());
  ASSERT_NE(link, nullptr);
  ASSERT_NE(link->rx_impaired(), nullptr);
  ASSERT_NE(link->tx_impaired(), nullptr);
  EXPECT_EQ(s.stats().exchanges, 500u) << "a lossy link must not hold a simulator-driven vehicle";
  // out: 6 sigma of 500 HIL_SENSOR at 20 % loss is +-54
  EXPECT_NEAR(static_cast<double>(board.sensors.load()), 400.0, 54.0);
  const router::ImpairmentCounters& out = link->tx_impaired()->counters();
  EXPECT_GE(out.frames, 500u);
  EXPECT_EQ(out.lost + out.delivered + out.overflow + link->tx_impaired()->in_flight(), out.frames);
  EXPECT_NEAR(static_cast<double>(out.lost) / static_cast<double>(out.frames), 0.2, 0.06);
  // in: the board's 200 Hz actuators (and heartbeats), a fifth of them lost
  const router::ImpairmentCounters& in = link->rx_impaired()->counters();
  EXPECT_GE(in.frames, 300u);
  EXPECT_NEAR(static_cast<double>(in.lost) / static_cast<double>(in.frames), 0.2, 0.07);
  EXPECT_LE(s.stats().actuators, in.delivered);
  EXPECT_GE(s.stats().actuators, in.delivered / 2) << "what the impairment delivered must reach the session";
  std::printf("board got %llu of 500 HIL_SENSOR; the core stepped %llu actuator messages\n%s",
              static_cast<unsigned long long>(board.sensors.load()),
              static_cast<unsigned long long>(s.stats().actuators), link->impairment_summary().c_str());
  EXPECT_NE(link->impairment_summary().find("impaired in (loss 20 %, latency 10 ms)"), std::string::npos)
      << link->impairment_summary();
}

TEST(Hitl, UnpluggedBoardLeavesTheMotorsOff) {
  // full throttle for 1 s of sim time, then the board's port disappears: the held
  // command must not keep the motors running (the vehicle falls back, it does not climb on)
  Pty pty;
  GroundStationSocket gs;
  BoardOptions bo;
  bo.throttle = 1.0f;
  bo.unplug_at_us = 1000000;
  FakeBoard board(pty.master, bo);
  const HitlRun r = run_hitl(hitl_yaml(pty, gs.port, 2.0), board);
  ASSERT_TRUE(board.unplugged.load());
  pty.master = -1;  // the board closed it
  EXPECT_EQ(r.exchanges, 500u);
  EXPECT_EQ(r.disconnects, 1u);
  EXPECT_EQ(r.state, LinkState::kWaiting);
  // at full throttle it would climb at ~10 m/s by now; with the motors off it falls or lies on the ground
  EXPECT_GT(r.vz_m_s, -0.5) << "the vehicle kept climbing on a lost board's last command";
}

TEST(Hitl, ABoardPluggedBackInFliesAgain) {
  // the USB cable is pulled at 1 s and plugged back in: the device comes back
  // (here: the scenario's device path is a symlink, pointed at a new pty), the
  // core reopens it, and the board's commands reach the motors again
  char dir_template[] = "/tmp/hilsim-hitl-XXXXXX";
  ASSERT_NE(mkdtemp(dir_template), nullptr);
  const std::string dir = dir_template, link = dir + "/ttyACM0";
  auto first_pty = std::make_unique<Pty>();
  ASSERT_EQ(symlink(first_pty->path.c_str(), link.c_str()), 0);
  Pty shown_path;  // only for hitl_yaml's device: the symlink's path below
  shown_path.path = link;
  GroundStationSocket gs;
  BoardOptions first_options;
  first_options.throttle = 0.2f;  // on the ground
  first_options.unplug_at_us = 1000000;
  FakeBoard first(first_pty->master, first_options);
  RunOptions opts;
  opts.quiet = true;
  FrameworkCore core(parse_scenario(hitl_yaml(shown_path, gs.port, 6.0), "hitl.yaml"), opts);
  const VehicleSession& s = *core.sessions()[0];
  first.start();
  core.start();
  ASSERT_TRUE(wait_for([&] { return first.unplugged.load(); }, 10)) << "the first board never saw 1 s of sensors";
  first_pty->master = -1;  // the board closed it
  first_pty.reset();  // and the device is gone
  unlink(link.c_str());
  ASSERT_TRUE(wait_for([&] { return s.stats().disconnects >= 1; }, 5)) << "the core did not see the unplug";
  // plugged back in: a new device behind the same name, a board at full throttle
  auto second_pty = std::make_unique<Pty>();
  ASSERT_EQ(symlink(second_pty->path.c_str(), link.c_str()), 0);
  BoardOptions second_options;
  second_options.throttle = 1.0f;
  FakeBoard second(second_pty->master, second_options);
  second.start();
  EXPECT_TRUE(wait_for([&] { return s.finished(); }, 30)) << "the HITL vehicle never reached the duration";
  core.stop();
  second.drain_then_stop();
  first.stop();
  unlink(link.c_str());
  rmdir(dir.c_str());
  EXPECT_EQ(s.stats().disconnects, 1u);
  EXPECT_GT(second.sensors.load(), 250u) << "the reopened device got no sensors (at least 1 s of 5)";
  EXPECT_EQ(s.stats().connects, 2u) << "the link did not come back up";
  EXPECT_EQ(s.state(), LinkState::kLocked);
  // full throttle on the second board: climbing fast by the end
  EXPECT_LT(s.vehicle().truth().state.v_ned_m_s.z(), -2.0) << "the second board's commands did not reach the motors";
}

}  // namespace
}  // namespace hilsim::runtime
