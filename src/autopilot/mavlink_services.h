#pragma once
// MavlinkServices: everything a ground station or companion needs from the
// autopilot over MAVLink, per link, without sockets: frames in (with the
// autopilot's time), frames out in one LinkOutbox per link.
//
//   links        add_link(name, profile): GCS, offboard, the simulator link (a router
//                may bring ground stations through it too)
//   HEARTBEAT    1 Hz per link (MAV_AUTOPILOT_PX4, PX4 custom_mode; telemetry.h)
//   streams      per-link TelemetryStreams; SET_MESSAGE_INTERVAL (511) sets a rate
//                (-1 off, 0 default), REQUEST_MESSAGE (512) sends one now,
//                REQUEST_AUTOPILOT_CAPABILITIES (520) sends AUTOPILOT_VERSION
//   parameters   ParameterProtocol; a PARAM_SET that is applied is echoed with the
//                value actually set on every link and reported to on_parameter_changed
//                (the node saves the file); a refused one is answered with the
//                unchanged value and a STATUSTEXT giving the reason
//   missions     MissionProtocol (+ MISSION_SET_CURRENT, id 41, decoded by hand: it is
//                not in the message set); MISSION_ITEM_REACHED / MISSION_CURRENT from
//                the controller's events on every link
//   commands     COMMAND_LONG / COMMAND_INT -> CommandHandler -> COMMAND_ACK to the
//                sender (+ STATUSTEXT with the reason of a refusal)
//   setpoints    SET_POSITION_TARGET_LOCAL_NED, LANDING_TARGET, MANUAL_CONTROL -> the
//                controller (time-stamped with the autopilot's t_us at receipt)
//   TIMESYNC     requests (tc1 = 0) answered with tc1 = the autopilot's clock in ns
//   STATUSTEXT   controller events and refusals, on every link; texts longer than
//                50 characters are sent in chunks (id, chunk_seq)
//
// Frames addressed to another system or component are ignored (target 0 =
// broadcast is accepted), as are our own frames echoed back by a router.
// Time: t_us is the autopilot's clock (lockstep: the simulator's HIL_SENSOR
// time), so everything here is deterministic for a given frame sequence.
// Hot path: update() allocates nothing in steady state (outboxes are reserved).
// Thread safety: none; the autopilot's loop thread.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "autopilot/command_handler.h"
#include "autopilot/flight_controller.h"
#include "autopilot/mavlink_services_outbox.h"
#include "autopilot/mission_protocol.h"
#include "autopilot/parameter_protocol.h"
#include "autopilot/telemetry.h"
#include "mavlink/frame.h"

namespace hilsim::autopilot {

struct MavlinkServicesConfig {
  VehicleIdentity identity;
  ParameterProtocol::Config params;
  MissionProtocolConfig mission;
  std::size_t outbox_reserve_frames = 256;
};

// MAVLink forwarding as PX4's `mavlink start -f`: a frame that one link
// brought and that is not for the autopilot alone (broadcast, for another
// system, or for another component of ours: a camera, a companion) goes out
// on the others too. Our own frames echoed back are never forwarded.
bool should_forward(const mavlink::Frame& frame, const VehicleIdentity& self);

class MavlinkServices {
 public:
  using ParameterChanged = std::function<void(const Parameter&)>;
  using Logger = std::function<void(std::string_view line)>;

  MavlinkServices(FlightController& controller, const MavlinkServicesConfig& config);

  // a new link; returns its index (0, 1, ...)
  int add_link(std::string name, LinkProfile profile);
  int link_count() const { return static_cast<int>(links_.size()); }
  const std::string& link_name(int link) const { return links_.at(static_cast<std::size_t>(link)).name; }

  // one frame received on `link` at autopilot time t_us
  void handle(int link, const mavlink::Frame& frame, std::uint64_t t_us);
  // periodic work at t_us: controller events, streams, parameter lists, mission timeouts
  void update(std::uint64_t t_us);

  // frames waiting to go out on `link`; the caller sends them and clears the box
  LinkOutbox& outbox(int link) { return links_.at(static_cast<std::size_t>(link)).out; }
  TelemetryStreams& streams(int link) { return links_.at(static_cast<std::size_t>(link)).streams; }

  // the newest raw GPS sample, for GPS_RAW_INT
  void on_gps_sample(const GpsInput& gps) {
    gps_ = gps;
    have_gps_ = true;
  }
  // STATUSTEXT on one link, or on all when link < 0
  void statustext(int severity, std::string_view text, int link = -1);

  // a ground station's clock for the mission protocol's timeouts (MissionProtocol::set_peer_clock)
  void set_peer_clock(MissionProtocol::PeerClock clock) { mission_.set_peer_clock(std::move(clock)); }

  void on_parameter_changed(ParameterChanged callback) { param_changed_ = std::move(callback); }
  // protocol events worth a log line (mission uploaded, parameter set, command refused, ...)
  void set_logger(Logger logger) { logger_ = std::move(logger); }

  // the controller events the last update() turned into MAVLink
  const std::vector<Event>& last_events() const { return events_; }

  const VehicleIdentity& identity() const { return config_.identity; }
  const MissionProtocol& mission() const { return mission_; }
  const ParameterProtocol& parameters() const { return params_; }

  struct Counters {
    std::uint64_t frames_in = 0;
    std::uint64_t not_for_us = 0;  // addressed to another system/component, or our own echo
    std::uint64_t unhandled = 0;  // messages the services do not act on
    std::uint64_t commands = 0;
    std::uint64_t commands_refused = 0;
  };
  const Counters& counters() const { return counters_; }

 private:
  struct Link {
    std::string name;
    LinkProfile profile;
    TelemetryStreams streams;
    LinkOutbox out;
    bool peer_seen = false;
  };

  void handle_command(int link, const CommandRequest& request, std::uint8_t sysid, std::uint8_t compid,
                      std::uint64_t t_us);
  void handle_param_set(int link, const mavlink::ParamSet& msg);
  void handle_set_current(int link, const mavlink::Frame& frame);
  // MISSION_CURRENT on every link; seq >= 0 overrides the status's current item
  void broadcast_mission_current(int seq);
  void log(std::string_view line);
  TelemetryInput telemetry_input(std::uint64_t t_us) const;

  FlightController& fc_;
  MavlinkServicesConfig config_;
  ParameterProtocol params_;
  MissionProtocol mission_;
  CommandHandler commands_;
  std::vector<Link> links_;
  GpsInput gps_{};
  bool have_gps_ = false;
  std::uint64_t now_us_ = 0;
  std::uint16_t statustext_id_ = 0;
  std::vector<Event> events_;
  ParameterChanged param_changed_;
  Logger logger_;
  Counters counters_;
};

}  // namespace hilsim::autopilot
