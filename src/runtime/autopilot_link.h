#pragma once
// AutopilotLink: how a vehicle session talks to its control software, one
// implementation per simulator interface an autopilot speaks:
//
//   Px4HilLink       PX4's simulator interface: MAVLink HIL messages over a
//                    TCP server (4560+i, PX4 connects), UDP to PX4's port, or
//                    a serial board (HITL); px4_hil_link.h
//   ArduPilotJsonLink  ArduPilot SITL's JSON physics link: servo packets in,
//                    one JSON line out per frame (UDP 9002+10i); ardupilot_link.h
//
// A link owns its endpoint and its wire protocol and nothing of the
// synchronization: it tells the session what the autopilot said (an
// AutopilotLinkListener) and sends what one exchange produced
// (SensorExchange) in its own format. The session (vehicle_session.h) owns
// the steps, the lockstep clock and the faults.
//
// Thread safety: none; the thread whose reactor the link was opened on.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "common/time.h"
#include "io/reactor.h"
#include "mavlink/frame.h"
#include "runtime/hil_messages.h"
#include "runtime/scenario.h"
#include "sim/vehicle.h"

namespace hilsim::runtime {

// What one exchange produced, after the steps.
struct SensorExchange {
  std::uint64_t time_usec = 0;  // sim time of the newest sample
  const sim::Vehicle* vehicle = nullptr;  // sensors, truth and environment now
  std::uint32_t updated = 0;  // sim::sensor_updated bits since the last exchange
  bool gps = false, range = false, flow = false;  // new samples (gps false while a GPS fault holds it back)
  std::uint64_t unix_time_us = 0;  // wall-clock time of time_usec, for SYSTEM_TIME
};

// The session's side: called by the link on its reactor's thread.
class AutopilotLinkListener {
 public:
  virtual void on_link_up() = 0;
  virtual void on_link_down() = 0;
  // false: input is being dropped now (a link-cut fault); the link reads and discards it
  virtual bool accept_input(TimeNs rx_ns) = 0;
  // motor commands; cmd.frame_dt_s > 0 asks for exactly that much sim time
  virtual void on_actuators(const ActuatorCommand& cmd, TimeNs rx_ns) = 0;
  // any other MAVLink from the autopilot (for the Data Router)
  virtual void on_autopilot_mavlink(const mavlink::Frame& frame, TimeNs rx_ns) = 0;
  // the autopilot restarted its clock (ArduPilot's frame_count went back): reset the vehicle
  virtual void on_autopilot_restart() = 0;
  virtual void link_log(const char* line) = 0;

 protected:
  ~AutopilotLinkListener() = default;
};

// Counters a link keeps (read on its thread).
struct AutopilotLinkStats {
  std::uint64_t invalid_packets = 0;  // input that did not parse (servo packets; MAVLink counts in parser())
  std::uint64_t refused_clients = 0;  // second autopilots turned away from a TCP port
  std::uint64_t repeated_frames = 0;  // frames the autopilot sent again (answered with the last reply)
};

class AutopilotLink {
 public:
  virtual ~AutopilotLink() = default;

  // create the endpoint on `reactor`; links without a handshake (UDP,
  // serial) report on_link_up() before this returns. Throws io::IoError.
  virtual void open(io::Reactor& reactor, AutopilotLinkListener& listener) = 0;
  // send what one exchange produced; returns the number of messages the link refused
  virtual int send_sensors(const SensorExchange& exchange) = 0;
  // between hold_sends() and release_sends() what is sent waits and then
  // leaves together (a simulator-driven tick computes ahead of its deadline
  // and sends on it); links without a queue ignore them
  virtual void hold_sends() {}
  virtual void release_sends() {}
  // whether the link carries MAVLink to the autopilot (router traffic, DISTANCE_SENSOR)
  virtual bool carries_mavlink() const = 0;
  // false when refused or when the link carries no MAVLink
  virtual bool send_mavlink(const mavlink::Frame& frame) = 0;
  // messages waiting in the endpoint's transmit queue
  virtual std::size_t tx_queue_depth() const = 0;
  // the link stops: write what is still queued, until deadline_ns at most (Endpoint::drain_tx)
  virtual void drain_tx(TimeNs /*deadline_ns*/) {}
  // what the link's impairments did, a line per way ("impaired in (...): N frames, lost K, ..."); empty: none
  virtual std::string impairment_summary() const { return {}; }
  // a board needs one sensor message before it sends its first actuator message
  // (PX4 HITL); ArduPilot starts the exchange itself
  virtual bool autopilot_starts() const = 0;
  // the port the link listens on (0 for none or a client)
  virtual std::uint16_t bound_port() const { return 0; }
  virtual const AutopilotLinkStats& stats() const = 0;
};

// the link a vehicle's configuration names; nullptr for `link: none`.
// `actuator_count`: the model's actuators (ArduPilot's PWM channels to read)
std::unique_ptr<AutopilotLink> make_autopilot_link(const VehicleConfig& config, int actuator_count);

}  // namespace hilsim::runtime
