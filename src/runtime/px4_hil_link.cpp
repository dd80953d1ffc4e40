#include "runtime/px4_hil_link.h"

#include <cstdio>
#include <stdexcept>

#include "io/serial.h"
#include "io/tcp.h"
#include "io/udp.h"
#include "mavlink/encoder.h"
#include "mavlink/enums.h"
#include "mavlink/messages.h"

namespace hilsim::runtime {

Px4HilLink::Px4HilLink(const VehicleConfig& config)
    : config_(config), name_(config.name), publisher_(static_cast<std::uint8_t>(config.sysid)) {}

void Px4HilLink::open(io::Reactor& reactor, AutopilotLinkListener& listener) {
  listener_ = &listener;
  const LinkConfig& l = config_.link;
  const auto port = static_cast<std::uint16_t>(l.port);
  std::unique_ptr<io::Endpoint> endpoint;
  bool up_at_open = false;
  switch (l.kind) {
    case LinkKind::kPx4SitlTcp: {
      io::EndpointConfig ec;
      ec.tcp_max_clients = 1;
      auto server = std::make_unique<io::TcpServerEndpoint>(reactor, name_ + "-px4", l.host, port, ec);
      bound_port_ = server->local_port();
      endpoint = std::move(server);
      break;
    }
    case LinkKind::kPx4SitlUdp:
      endpoint = std::make_unique<io::UdpClientEndpoint>(reactor, name_ + "-px4", l.host, port);
      up_at_open = true;
      break;
    case LinkKind::kPx4HitlSerial:
      endpoint =
          std::make_unique<io::SerialEndpoint>(reactor, name_ + "-hitl", l.device, static_cast<std::uint32_t>(l.baud));
      up_at_open = true;
      break;
    default:
      throw std::logic_error("Px4HilLink: not a PX4 link kind: " + std::string(to_string(l.kind)));
  }
  link_ = std::make_unique<router::MavlinkEndpoint>(
      reactor, std::move(endpoint), [this](const mavlink::Frame& f, TimeNs rx_ns) { on_frame(f, rx_ns); });
  link_->set_input_gate([this](TimeNs rx_ns) { return listener_->accept_input(rx_ns); });
  if (l.impair.in.any() || l.impair.out.any()) {
    link_->impair(l.impair.in, l.impair.out);
    const std::string line =
        "autopilot link impaired: " + (l.impair.in.any() ? "in " + l.impair.in.describe() : std::string("in none")) +
        "; " + (l.impair.out.any() ? "out " + l.impair.out.describe() : std::string("out none"));
    listener_->link_log(line.c_str());
  }
  link_->set_link_handler([this](io::Endpoint&, io::LinkEvent ev) {
    if (ev == io::LinkEvent::kUp)
      listener_->on_link_up();
    else
      listener_->on_link_down();
  });
  if (up_at_open) listener_->on_link_up();
}

std::string Px4HilLink::impairment_summary() const {
  std::string out;
  if (!link_) return out;
  if (const router::ImpairedPath* p = link_->rx_impaired()) out += p->summary("in") + "\n";
  if (const router::ImpairedPath* p = link_->tx_impaired()) out += p->summary("out") + "\n";
  return out;
}

const AutopilotLinkStats& Px4HilLink::stats() const {
  stats_.refused_clients = link_ ? link_->endpoint().stats().refused_clients : 0;
  return stats_;
}

void Px4HilLink::on_frame(const mavlink::Frame& f, TimeNs rx_ns) {
  if (auto cmd = decode_actuator_controls(f)) {
    listener_->on_actuators(*cmd, rx_ns);
    return;
  }
  mavlink::CommandLong c;
  if (mavlink::unpack(f, c) && c.command == mavlink::MAV_CMD_SET_MESSAGE_INTERVAL &&
      static_cast<std::uint32_t>(c.param1) == mavlink::HilStateQuaternion::kId) {
    // PX4 asks the simulator for ground truth; it is not for the router
    if (config_.link.send_ground_truth && c.param2 > 0) {
      ground_truth_interval_us_ = static_cast<std::uint64_t>(c.param2);
      char line[96];
      std::snprintf(line, sizeof line, "ground truth (HIL_STATE_QUATERNION) every %llu us",
                    static_cast<unsigned long long>(ground_truth_interval_us_));
      listener_->link_log(line);
    } else {
      ground_truth_interval_us_ = 0;
    }
    return;
  }
  listener_->on_autopilot_mavlink(f, rx_ns);
}

int Px4HilLink::send_sensors(const SensorExchange& x) {
  if (!link_) return 0;
  // the exchange's messages leave in one write (TCP, serial) or one sendmmsg (UDP)
  io::TxBatch batch(link_->endpoint());
  int refused = 0;
  auto out = [&](const mavlink::Frame& f) {
    if (!send(f)) ++refused;
  };
  const sim::Vehicle& v = *x.vehicle;
  const sim::SensorOutputs& s = v.sensors();
  if (x.gps) out(publisher_.hil_gps(s.gps, x.time_usec));
  if (x.range) out(publisher_.distance_sensor(s.range, x.time_usec));
  if (x.flow) out(publisher_.hil_optical_flow(s.optical_flow, x.time_usec));
  if (ground_truth_interval_us_ > 0 && x.time_usec >= next_ground_truth_us_) {
    const sim::KinematicSample& truth = v.truth();
    const sim::EnvironmentSample& env = v.environment_sample();
    out(publisher_.hil_state_quaternion(truth, v.environment().geodesy(),
                                        sim::specific_force_frd_m_s2(truth, env.gravity_ned_m_s2), env.wind_ned_m_s,
                                        env.air_density_kg_m3, x.time_usec));
    next_ground_truth_us_ = x.time_usec + ground_truth_interval_us_;
  }
  if (x.time_usec >= next_system_time_us_) {
    out(publisher_.system_time(x.unix_time_us, x.time_usec));
    next_system_time_us_ = x.time_usec + 1000000;
  }
  // HIL_SENSOR last: PX4's lockstep answers it
  out(publisher_.hil_sensor(s, x.updated, x.time_usec));
  return refused;
}

bool Px4HilLink::send_mavlink(const mavlink::Frame& f) { return link_ && send(f); }

}  // namespace hilsim::runtime
