#pragma once
// Px4HilLink: PX4's simulator interface (shared/reference/px4-interface.md):
// MAVLink HIL messages over one of
//   px4-sitl      a TCP server on 4560+i; PX4 connects. One autopilot per
//                 vehicle: a second client is refused and counted, never
//                 takes over or disturbs the vehicle the first one flies
//   px4-sitl-udp  UDP to PX4's port (PX4 binds and answers the sender)
//   px4-hitl      a board on a serial device, reopened with back-off when
//                 unplugged
// In: HIL_ACTUATOR_CONTROLS (to the session), SET_MESSAGE_INTERVAL for
// HIL_STATE_QUATERNION (answered here: the simulator's ground truth), any
// other MAVLink (to the session, for the router). Out per exchange:
// HIL_GPS, DISTANCE_SENSOR, HIL_OPTICAL_FLOW (when updated),
// HIL_STATE_QUATERNION (when asked, never in HITL), SYSTEM_TIME (1 Hz of sim
// time), HIL_SENSOR last.
//
// Thread safety: none; the reactor's thread.

#include <memory>
#include <string>

#include "router/mavlink_endpoint.h"
#include "runtime/autopilot_link.h"

namespace hilsim::runtime {

class Px4HilLink final : public AutopilotLink {
 public:
  Px4HilLink(const VehicleConfig& config);

  void open(io::Reactor& reactor, AutopilotLinkListener& listener) override;
  int send_sensors(const SensorExchange& exchange) override;
  void hold_sends() override {
    if (link_) link_->endpoint().cork();
  }
  void release_sends() override {
    if (link_) link_->endpoint().uncork();
  }
  bool carries_mavlink() const override { return true; }
  bool send_mavlink(const mavlink::Frame& frame) override;
  std::size_t tx_queue_depth() const override { return link_ ? link_->endpoint().tx_queue_depth() : 0; }
  std::string impairment_summary() const override;
  // the link's impairments each way (nullptr: that way is not impaired)
  const router::ImpairedPath* rx_impaired() const { return link_ ? link_->rx_impaired() : nullptr; }
  const router::ImpairedPath* tx_impaired() const { return link_ ? link_->tx_impaired() : nullptr; }
  void drain_tx(TimeNs deadline_ns) override {
    if (link_) link_->endpoint().drain_tx(deadline_ns);
  }
  bool autopilot_starts() const override { return false; }
  std::uint16_t bound_port() const override { return bound_port_; }
  const AutopilotLinkStats& stats() const override;

  // the parser's counters (malformed bytes, CRC errors)
  const mavlink::ParserCounters* parser_counters() const { return link_ ? &link_->parser_counters() : nullptr; }
  // 0: HIL_STATE_QUATERNION not requested
  std::uint64_t ground_truth_interval_us() const { return ground_truth_interval_us_; }

 private:
  void on_frame(const mavlink::Frame& frame, TimeNs rx_ns);
  bool send(const mavlink::Frame& frame) { return link_->send(frame); }

  VehicleConfig config_;
  std::string name_;
  HilPublisher publisher_;
  AutopilotLinkListener* listener_ = nullptr;
  std::unique_ptr<router::MavlinkEndpoint> link_;
  std::uint16_t bound_port_ = 0;
  std::uint64_t ground_truth_interval_us_ = 0;
  std::uint64_t next_ground_truth_us_ = 0;
  std::uint64_t next_system_time_us_ = 0;
  mutable AutopilotLinkStats stats_;
};

}  // namespace hilsim::runtime
