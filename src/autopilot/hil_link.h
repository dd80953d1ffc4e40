#pragma once
// HilLink: the autopilot's end of the MAVLink HIL link to a simulator, as
// PX4's simulator_mavlink module behaves (reference/px4-interface.md).
// Logic only: frames in, frames into a LinkOutbox; no sockets, no clock.
//
// In:  HIL_SENSOR (instance `sensor_instance` only; a group counts only when
//      all its fields_updated bits are set: accel 0x007 + gyro 0x038 -> on_imu,
//      mag 0x1C0 -> on_mag, baro 0x1A00 (abs_pressure, pressure_alt,
//      temperature) -> on_baro), HIL_GPS -> on_gps, DISTANCE_SENSOR facing down
//      (PITCH_270) -> on_range. HIL_OPTICAL_FLOW is decoded and counted (the
//      FlightController has no flow input). HIL_STATE_QUATERNION (ground truth)
//      is swallowed: the flight software never sees it.
// Out: HIL_ACTUATOR_CONTROLS: time_usec given by the caller (in lockstep the
//      HIL_SENSOR's), controls[0..motor_count) = outputs clamped to [0, 1] in PX4
//      motor order, the rest 0; mode = MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | armed 128;
//      flags = HIL_ACTUATOR_CONTROLS_FLAGS_LOCKSTEP in lockstep, else 0.
//      On connect: HEARTBEAT (MAV_AUTOPILOT_PX4, the airframe's MAV_TYPE) and,
//      unless HITL, COMMAND_LONG SET_MESSAGE_INTERVAL(HIL_STATE_QUATERNION, 5000 us).
//
// Sensor time stamps (t_us of the FlightController inputs):
//   lockstep      HIL_SENSOR.time_usec is the autopilot's clock; GPS and range
//                 samples get the newest HIL_SENSOR time (their arrival time)
//   board-driven, HITL   the caller's stamp_us (the board's clock at receipt)
//
// Thread safety: none; the control loop's thread.

#include <array>
#include <cstdint>

#include "autopilot/flight_controller.h"
#include "autopilot/mavlink_services_outbox.h"
#include "mavlink/frame.h"

namespace hilsim::autopilot {

enum class HilMode { kLockstep, kBoardDriven, kHitl };
const char* to_string(HilMode mode);

struct HilLinkConfig {
  HilMode mode = HilMode::kLockstep;
  std::uint8_t mav_type = 2;  // MAV_TYPE_QUADROTOR
  int sensor_instance = 0;  // HIL_SENSOR / HIL_GPS id used
  std::uint32_t ground_truth_interval_us = 5000;  // asked for on connect (not in HITL)
};

class HilLink {
 public:
  HilLink(FlightController& controller, const HilLinkConfig& config);

  // what consume() found in a frame
  struct Consumed {
    bool hil = false;  // a simulator message (consumed here, not for the services)
    bool imu = false;  // an IMU sample went to the controller: a control cycle is due
    std::uint64_t sensor_time_us = 0;  // t_us given to the controller
  };

  // HEARTBEAT (+ ground-truth interval request) for a fresh connection
  void on_connect(LinkOutbox& out) const;
  // hand a simulator message to the controller; stamp_us is the board's clock
  // at receipt (used outside lockstep)
  Consumed consume(const mavlink::Frame& frame, std::uint64_t stamp_us);
  // one HIL_ACTUATOR_CONTROLS
  void send_actuators(std::uint64_t time_usec, const std::array<double, 16>& outputs, LinkOutbox& out);
  // lockstep in one call: consume, and for an IMU sample run update() at its
  // time and answer with the actuators stamped with the same time_usec
  Consumed step(const mavlink::Frame& frame, std::uint64_t stamp_us, LinkOutbox& out);

  // the newest HIL_GPS sample (null before the first)
  const GpsInput* last_gps() const { return have_gps_ ? &gps_ : nullptr; }
  // lockstep: the newest HIL_SENSOR time (the autopilot's clock); 0 before the first
  std::uint64_t sim_time_us() const { return sim_time_us_; }
  bool have_sensor() const { return have_sensor_; }
  const HilLinkConfig& config() const { return config_; }

  struct Counters {
    std::uint64_t hil_sensor = 0, imu = 0, mag = 0, baro = 0, gps = 0, range = 0, flow = 0, ground_truth = 0;
    std::uint64_t other_instance = 0;  // sensors of an instance not used
    std::uint64_t time_regressions = 0;  // HIL_SENSOR time_usec going backwards
    std::uint64_t actuators_sent = 0;
  };
  const Counters& counters() const { return counters_; }

 private:
  FlightController& fc_;
  HilLinkConfig config_;
  std::uint64_t sim_time_us_ = 0;
  bool have_sensor_ = false;
  GpsInput gps_{};
  bool have_gps_ = false;
  Counters counters_;
};

}  // namespace hilsim::autopilot
