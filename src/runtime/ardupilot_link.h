#pragma once
// ArduPilotJsonLink: ArduPilot SITL's JSON physics link on a UDP server
// (9002+10i): each servo packet is one physics frame. A new frame becomes
// an actuator command asking for 1/frame_rate of sim time; the same
// frame_count again is answered with the last reply (no step); a
// frame_count that went back means ArduPilot restarted (the vehicle is
// reset). The reply to each frame is one JSON line (ardupilot_json.h) sent
// to the packet's sender. The link carries no MAVLink: ArduPilot serves its
// own MAVLink ports (TCP 5760+10i).
//
// Thread safety: none; the reactor's thread.

#include <memory>
#include <string>

#include "io/udp.h"
#include "runtime/ardupilot_json.h"
#include "runtime/autopilot_link.h"

namespace hilsim::runtime {

class ArduPilotJsonLink final : public AutopilotLink {
 public:
  ArduPilotJsonLink(const VehicleConfig& config, int actuator_count);

  void open(io::Reactor& reactor, AutopilotLinkListener& listener) override;
  int send_sensors(const SensorExchange& exchange) override;
  bool carries_mavlink() const override { return false; }
  bool send_mavlink(const mavlink::Frame&) override { return false; }
  std::size_t tx_queue_depth() const override { return endpoint_ ? endpoint_->tx_queue_depth() : 0; }
  void drain_tx(TimeNs deadline_ns) override {
    if (endpoint_) endpoint_->drain_tx(deadline_ns);
  }
  bool autopilot_starts() const override { return true; }
  std::uint16_t bound_port() const override { return bound_port_; }
  const AutopilotLinkStats& stats() const override { return stats_; }
  const ArduPilotJsonProtocol& protocol() const { return protocol_; }

 private:
  void on_datagram(const std::uint8_t* data, std::size_t len);

  LinkConfig config_;
  std::string name_;
  int actuator_count_;
  ArduPilotJsonProtocol protocol_;
  io::Reactor* reactor_ = nullptr;
  AutopilotLinkListener* listener_ = nullptr;
  std::unique_ptr<io::UdpServerEndpoint> endpoint_;
  std::uint16_t bound_port_ = 0;
  bool up_ = false;
  AutopilotLinkStats stats_;
  // the last reply, sent again for a repeated frame
  char reply_[1024]{};
  std::size_t reply_len_ = 0;
};

}  // namespace hilsim::runtime
