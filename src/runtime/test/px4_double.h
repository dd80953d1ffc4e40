#pragma once
// A test double of the PX4 side of the simulator link, following the
// lockstep contract of shared/reference/px4-interface.md: TCP client to
// 4560+i, HEARTBEAT and SET_MESSAGE_INTERVAL(HIL_STATE_QUATERNION, 5000 us)
// on connect, no answers during warm-up, then exactly one
// HIL_ACTUATOR_CONTROLS per HIL_SENSOR with the same time_usec, mode 129
// (armed), flags 1 (lockstep). Its "controller" is a deterministic
// altitude hold on the barometer (all motors equal), enough to fly a
// vehicle up and hold it. It can stall (stop answering) on request.
//
// Px4Autopilot is that protocol for one connection without any I/O;
// Px4Double runs one on its own thread and TCP socket; Px4DoubleFleet
// serves many connections from one thread with poll() (cheaper than a
// thread per vehicle for large fleets).
//
// Thread safety: the doubles run their own thread; the counters are atomics.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "mavlink/frame.h"
#include "mavlink/parser.h"

namespace hilsim::runtime::testing {

struct Px4DoubleOptions {
  std::string host = "127.0.0.1";
  std::uint16_t port = 4560;
  std::uint8_t sysid = 1;
  int warmup_sensors = 36;  // PX4 answers after ~36 HIL_SENSORs
  double target_alt_m = 5.0;  // above the start (pressure altitude)
  double hover_throttle = 0.73;  // x500 in hilsim's thrust model (m g = 4 kF w^2)
  bool send_via_link = true;  // heartbeats on the simulator link
};

// The PX4 protocol of one connection: frames in, answers out (no sockets).
class Px4Autopilot {
 public:
  using Sender = std::function<void(const mavlink::Frame&)>;
  explicit Px4Autopilot(Px4DoubleOptions options) : options_(std::move(options)) {}

  const Px4DoubleOptions& options() const { return options_; }
  // what PX4 sends once the link is up
  void on_connect(const Sender& send);
  // bytes from the simulator; answers go out through send
  void on_bytes(const std::uint8_t* data, std::size_t len, const Sender& send);

  void stall() { stalled_ = true; }
  void resume() { stalled_ = false; }

  std::uint64_t sensors() const { return sensors_.load(); }
  std::uint64_t answers() const { return answers_.load(); }
  std::uint64_t gps() const { return gps_.load(); }
  std::uint64_t ground_truth() const { return ground_truth_.load(); }
  std::uint64_t crc_errors() const { return crc_errors_.load(); }
  // time_usec mismatches: an answer whose HIL_SENSOR time went backwards
  std::uint64_t time_errors() const { return time_errors_.load(); }
  // HIL_SENSOR frames carrying another vehicle's system id
  std::uint64_t foreign_sensors() const { return foreign_sensors_.load(); }
  // COMMAND_LONG frames received (what a ground station sent through the router)
  std::uint64_t commands() const { return commands_.load(); }
  // target_system of the last COMMAND_LONG received
  std::uint8_t last_command_target() const { return last_command_target_.load(); }

 private:
  void on_frame(const mavlink::Frame& f, const Sender& send);

  Px4DoubleOptions options_;
  mavlink::Parser parser_;
  std::uint8_t seq_ = 0;
  double alt0_ = 0, alt_prev_ = 0, vz_ = 0, baro_dt_ = 0;
  bool have_alt0_ = false, have_alt_prev_ = false;
  std::uint64_t last_time_ = 0, last_hb_time_ = 0;
  std::atomic<bool> stalled_{false};
  std::atomic<std::uint64_t> sensors_{0}, answers_{0}, gps_{0}, ground_truth_{0}, crc_errors_{0}, time_errors_{0},
      foreign_sensors_{0}, commands_{0};
  std::atomic<std::uint8_t> last_command_target_{0};
};

class Px4Double {
 public:
  explicit Px4Double(Px4DoubleOptions options);
  ~Px4Double();
  void start();
  void stop();
  // stop answering until resume(): the core must time out, not deadlock
  void stall() { autopilot_.stall(); }
  void resume() { autopilot_.resume(); }

  const Px4Autopilot& autopilot() const { return autopilot_; }
  std::uint64_t sensors() const { return autopilot_.sensors(); }
  std::uint64_t answers() const { return autopilot_.answers(); }
  std::uint64_t gps() const { return autopilot_.gps(); }
  std::uint64_t ground_truth() const { return autopilot_.ground_truth(); }
  std::uint64_t crc_errors() const { return autopilot_.crc_errors(); }
  std::uint64_t commands() const { return autopilot_.commands(); }
  bool connected() const { return connected_.load(); }
  std::uint64_t time_errors() const { return autopilot_.time_errors(); }

 private:
  void run();
  Px4Autopilot autopilot_;
  std::thread thread_;
  std::atomic<bool> stop_{false}, connected_{false};
};

// N PX4 instances served by one thread: one TCP connection each, poll() over all.
class Px4DoubleFleet {
 public:
  explicit Px4DoubleFleet(const std::vector<Px4DoubleOptions>& options);
  ~Px4DoubleFleet();
  void start();
  void stop();

  std::size_t size() const { return autopilots_.size(); }
  const Px4Autopilot& autopilot(std::size_t i) const { return *autopilots_[i]; }
  std::size_t connected() const { return connected_.load(); }

 private:
  void run();
  std::vector<std::unique_ptr<Px4Autopilot>> autopilots_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<std::size_t> connected_{0};
};

}  // namespace hilsim::runtime::testing
