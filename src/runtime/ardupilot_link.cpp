#include "runtime/ardupilot_link.h"

namespace hilsim::runtime {

ArduPilotJsonLink::ArduPilotJsonLink(const VehicleConfig& config, int actuator_count)
    : config_(config.link), name_(config.name), actuator_count_(actuator_count) {}

void ArduPilotJsonLink::open(io::Reactor& reactor, AutopilotLinkListener& listener) {
  reactor_ = &reactor;
  listener_ = &listener;
  endpoint_ = std::make_unique<io::UdpServerEndpoint>(reactor, name_ + "-ardupilot", config_.host,
                                                      static_cast<std::uint16_t>(config_.port));
  bound_port_ = endpoint_->local_port();
  endpoint_->set_receiver([this](io::Endpoint&, const std::uint8_t* d, std::size_t n) { on_datagram(d, n); });
}

void ArduPilotJsonLink::on_datagram(const std::uint8_t* data, std::size_t len) {
  const TimeNs rx_ns = reactor_->now_ns();
  if (!listener_->accept_input(rx_ns)) return;
  const auto packet = parse_servo_packet(data, len);
  if (!packet) {
    ++stats_.invalid_packets;
    return;
  }
  const FrameDecision d = protocol_.on_packet(*packet);
  if (d.action == FrameAction::kInvalid) {
    ++stats_.invalid_packets;
    return;
  }
  if (d.action == FrameAction::kRepeat) {
    ++stats_.repeated_frames;
    if (reply_len_ > 0) endpoint_->send(reinterpret_cast<const std::uint8_t*>(reply_), reply_len_);
    return;
  }
  if (d.action == FrameAction::kRestart) {
    listener_->link_log("ArduPilot restarted (frame_count went back): vehicle reset");
    listener_->on_autopilot_restart();
  }
  // a connectionless link is up with its first frame
  if (!up_) {
    up_ = true;
    listener_->on_link_up();
  }
  ActuatorCommand cmd;
  cmd.input = ArduPilotJsonProtocol::actuators_from_pwm(*packet, actuator_count_);
  cmd.frame_dt_s = d.dt_s;  // honour frame_rate: 1 / frame_rate of physics per frame
  listener_->on_actuators(cmd, rx_ns);
}

int ArduPilotJsonLink::send_sensors(const SensorExchange& x) {
  const sim::Vehicle& v = *x.vehicle;
  const sim::KinematicSample& truth = v.truth();
  const sim::SensorOutputs& s = v.sensors();
  JsonState js;
  js.timestamp_s = ns_to_s(v.time_ns());
  js.gyro_body_rad_s = s.imu.gyro_frd_rad_s;
  js.accel_body_m_s2 = s.imu.accel_frd_m_s2;
  js.p_ned_m = truth.state.p_ned_m;
  js.q_ned_body = truth.state.q_ned_body;
  js.v_ned_m_s = truth.state.v_ned_m_s;
  if (v.sensor_suite().rangefinder() && s.range.valid) js.rangefinder_m = s.range.distance_m;
  reply_len_ = ArduPilotJsonProtocol::format_state(js, reply_, sizeof reply_);
  if (reply_len_ == 0 || !endpoint_->send(reinterpret_cast<const std::uint8_t*>(reply_), reply_len_)) return 1;
  return 0;
}

}  // namespace hilsim::runtime
