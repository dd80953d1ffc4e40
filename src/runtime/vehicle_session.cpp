#include "runtime/vehicle_session.h"

#include <cstring>

#include "mavlink/enums.h"

#include <cmath>
#include <cstdarg>
#include <cstdio>

#include "io/clock.h"
#include "io/serial.h"
#include "io/tcp.h"
#include "io/udp.h"
#include "mavlink/encoder.h"
#include "mavlink/messages.h"
#include "sim/imu.h"

namespace hilsim::runtime {
namespace {

constexpr TimeNs kWatchdogPeriodNs = 50 * kNsPerMs;
constexpr int kMaxSubsteps = 100000;

}  // namespace

const char* to_string(LinkState s) {
  switch (s) {
    case LinkState::kWaiting:
      return "waiting";
    case LinkState::kFreeRunning:
      return "free-running";
    case LinkState::kLocked:
      return "locked";
    case LinkState::kStalled:
      return "stalled";
  }
  return "?";
}

VehicleSession::VehicleSession(const VehicleConfig& config, std::unique_ptr<sim::Vehicle> vehicle,
                               const SessionOptions& options)
    : config_(config),
      options_(options),
      vehicle_(std::move(vehicle)),
      publisher_(static_cast<std::uint8_t>(config.sysid)),
      router_link_(config.name, 1024),
      timing_(options.timing_rows),
      truth_(options.truth_rows),
      world_messages_(static_cast<std::uint8_t>(config.sysid)) {
  if (options.timing_rows > 0) impacts_.reserve(4096);
  // one exchange = sim steps until the IMU's next sample
  const double imu_rate = vehicle_->sensor_suite().config().imu.rate_hz;
  exchange_period_ns_ = period_ns(imu_rate > 0 ? imu_rate : vehicle_->sim_rate_hz());
  if (config_.link.kind == LinkKind::kPx4HitlSerial || options_.sync == SyncMode::kSimulatorDriven)
    exchange_period_ns_ = std::max(exchange_period_ns_, period_ns(config_.link.hitl_rate_hz));
  control_.speed.store(options_.speed);
  applied_speed_ = options_.speed;
  publish_view(0);  // viewers see the vehicle where it starts, before its first exchange
}

VehicleSession::~VehicleSession() {
  if (reactor_) {
    for (io::TimerId t : {free_run_timer_, watchdog_timer_, paced_timer_, pause_timer_})
      if (t != io::kNoTimer) reactor_->cancel_timer(t);
  }
}

void VehicleSession::log(const char* fmt, ...) const {
  if (options_.quiet) return;
  char line[512];
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(line, sizeof line, fmt, ap);
  va_end(ap);
  std::fprintf(stderr, "hilsim: [%s] %s\n", config_.name.c_str(), line);
}

void VehicleSession::set_state(LinkState s, const char* why) {
  if (s == state_) return;
  log("%s -> %s (%s) at sim t=%.3f s", to_string(state_), to_string(s), why, ns_to_s(vehicle_->time_ns()));
  state_ = s;
}

void VehicleSession::bind(io::Reactor& reactor) {
  reactor_ = &reactor;
  const auto& l = config_.link;
  const auto port = static_cast<std::uint16_t>(l.port);
  auto receiver = [this](io::Endpoint&, const std::uint8_t* d, std::size_t n) {
    on_bytes(d, n, io::monotonic_now_ns());
  };
  switch (l.kind) {
    case LinkKind::kPx4SitlTcp: {
      // one autopilot per vehicle: a second client (a stray PX4 or test
      // program on the same port) is refused and counted, and never takes
      // over or disturbs the vehicle the first one flies
      io::EndpointConfig ec;
      ec.tcp_max_clients = 1;
      auto server = std::make_unique<io::TcpServerEndpoint>(reactor, config_.name + "-px4", l.host, port, ec);
      bound_port_ = server->local_port();
      server->set_link_handler([this](io::Endpoint&, io::LinkEvent ev) {
        if (ev == io::LinkEvent::kUp)
          on_link_up();
        else
          on_link_down();
      });
      link_ = std::move(server);
      break;
    }
    case LinkKind::kPx4SitlUdp:
      link_ = std::make_unique<io::UdpClientEndpoint>(reactor, config_.name + "-px4", l.host, port);
      break;
    case LinkKind::kPx4HitlSerial:
      link_ = std::make_unique<io::SerialEndpoint>(reactor, config_.name + "-hitl", l.device,
                                                   static_cast<std::uint32_t>(l.baud));
      // an unplugged board must not leave its last command on the motors; it is reopened with back-off
      link_->set_link_handler([this](io::Endpoint&, io::LinkEvent ev) {
        if (ev == io::LinkEvent::kUp)
          on_link_up();
        else
          on_link_down();
      });
      break;
    case LinkKind::kArduPilotJson: {
      auto server = std::make_unique<io::UdpServerEndpoint>(reactor, config_.name + "-ardupilot", l.host, port);
      bound_port_ = server->local_port();
      link_ = std::move(server);
      link_->set_receiver([this](io::Endpoint&, const std::uint8_t* d, std::size_t n) {
        on_servo_datagram(d, n, io::monotonic_now_ns());
      });
      break;
    }
    case LinkKind::kNone:
      break;
  }
  if (link_ && l.kind != LinkKind::kArduPilotJson) link_->set_receiver(receiver);
  watchdog_timer_ = reactor.add_timer(kWatchdogPeriodNs, [this] { watchdog(reactor_->now_ns()); });
  // links without a connection handshake are up at once
  if (l.kind == LinkKind::kPx4SitlUdp || l.kind == LinkKind::kPx4HitlSerial || l.kind == LinkKind::kNone) on_link_up();
}

void VehicleSession::note_refused_clients() {
  // a second autopilot on this vehicle's port was turned away (tcp_max_clients 1)
  const std::uint64_t refused = link_ ? link_->stats().refused_clients : 0;
  if (refused > stats_.refused_clients) {
    log("refused %llu more autopilot connection(s) on port %d: the vehicle already has one",
        static_cast<unsigned long long>(refused - stats_.refused_clients), bound_port_);
    stats_.refused_clients = refused;
  }
}

void VehicleSession::on_link_up() {
  ++stats_.connects;
  log("autopilot link up (%s, %s)", to_string(config_.link.kind), to_string(options_.sync));
  switch (options_.sync) {
    case SyncMode::kLockstep:
      if (config_.link.kind == LinkKind::kNone) {
        // no autopilot: the vehicle steps at real-time pace with its actuators at rest
        start_free_running(exchange_period_ns_);
        set_state(LinkState::kFreeRunning, "no autopilot link");
        break;
      }
      // step freely until the first actuator message (PX4 waits for HIL_SENSOR to start);
      // a relaxed warm-up pace lets even a slow autopilot answer the message it got
      start_free_running(std::max(exchange_period_ns_, s_to_ns(config_.link.warmup_period_s)));
      set_state(LinkState::kFreeRunning, "waiting for the first actuator message");
      break;
    case SyncMode::kBoardDriven:
      set_state(LinkState::kLocked, "board drives the steps");
      exchange(0);  // the board needs one sensor message to start
      break;
    case SyncMode::kSimulatorDriven:
      set_state(LinkState::kLocked, "simulator drives the steps");
      break;
  }
}

void VehicleSession::on_link_down() {
  ++stats_.disconnects;
  stop_free_running();
  parser_.reset();
  held_ = sim::ActuatorInput{};  // a lost autopilot leaves the motors off
  set_state(LinkState::kWaiting, "autopilot link down");
}

void VehicleSession::start_free_running(TimeNs period) {
  if (free_run_timer_ != io::kNoTimer || !reactor_) return;
  free_run_timer_ = reactor_->add_timer(period, [this] {
    if (held_by_pause()) {
      if (!holding_) {
        holding_ = true;
        ++stats_.paused_holds;
        publish_view(last_sns_tx_ns_);  // viewers see the pause
      }
      return;
    }
    holding_ = false;
    exchange(0);
  });
}

void VehicleSession::stop_free_running() {
  if (free_run_timer_ != io::kNoTimer && reactor_) reactor_->cancel_timer(free_run_timer_);
  free_run_timer_ = io::kNoTimer;
}

void VehicleSession::watchdog(TimeNs now_ns) {
  if (options_.sync != SyncMode::kLockstep || state_ != LinkState::kLocked) return;
  const TimeNs timeout = s_to_ns(config_.link.timeout_s);
  if (now_ns - last_answer_ns_ > timeout && paced_timer_ == io::kNoTimer && !holding_ && !finished()) {
    ++stats_.stalls;
    log("autopilot stalled: no HIL_ACTUATOR_CONTROLS for %.3f s; stepping at real-time pace until it answers",
        config_.link.timeout_s);
    set_state(LinkState::kStalled, "autopilot stalled");
    start_free_running(exchange_period_ns_);
  }
}

void VehicleSession::on_bytes(const std::uint8_t* data, std::size_t len, TimeNs rx_ns) {
  if (link_cut(rx_ns)) {
    ++stats_.cut_frames;
    return;
  }
  parser_.feed(data, len, [&](const mavlink::Frame& f) { on_frame(f, rx_ns); });
}

void VehicleSession::on_frame(const mavlink::Frame& f, TimeNs rx_ns) {
  if (auto cmd = decode_actuator_controls(f)) {
    on_actuators(*cmd, rx_ns);
    return;
  }
  mavlink::CommandLong c;
  if (mavlink::unpack(f, c) && c.command == mavlink::MAV_CMD_SET_MESSAGE_INTERVAL &&
      static_cast<std::uint32_t>(c.param1) == mavlink::HilStateQuaternion::kId) {
    // PX4 asks the simulator for ground truth; it is not for the router
    if (config_.link.send_ground_truth && c.param2 > 0) {
      ground_truth_interval_us_ = static_cast<std::uint64_t>(c.param2);
      log("ground truth (HIL_STATE_QUATERNION) every %llu us",
          static_cast<unsigned long long>(ground_truth_interval_us_));
    } else {
      ground_truth_interval_us_ = 0;
    }
    return;
  }
  if (!config_.link.route_mavlink) {
    ++stats_.not_routed;
    return;
  }
  if (router_link_.post(f, rx_ns)) ++stats_.to_router;
}

void VehicleSession::on_actuators(const ActuatorCommand& cmd, TimeNs rx_ns) {
  ++stats_.actuators;
  held_ = cmd.input;
  if (finished()) return;
  switch (options_.sync) {
    case SyncMode::kLockstep: {
      // locked: only the answer to the last sensor message steps; while free-running,
      // any recent answer engages lockstep (a slow autopilot may lag one tick behind)
      const std::uint64_t window_us = state_ == LinkState::kLocked ? 0 : 2 * ns_to_us(exchange_period_ns_);
      if (cmd.time_usec > last_sensor_time_us_ || cmd.time_usec + window_us < last_sensor_time_us_) {
        // answer to an earlier sensor message: hold it, don't step
        ++stats_.stale_actuators;
        return;
      }
      if (state_ != LinkState::kLocked) {
        stop_free_running();
        const bool first = stats_.recoveries == 0 && stats_.stalls == 0;
        if (!first) ++stats_.recoveries;
        set_state(LinkState::kLocked,
                  first ? "first actuator message: lockstep engaged" : "autopilot answered again: lockstep resumed");
        wall_start_ns_ = rx_ns;
        sim_start_us_ = last_sensor_time_us_;
      }
      last_answer_ns_ = rx_ns;
      last_act_rx_ns_ = rx_ns;
      if (TimingRecord* r = timing_.last(); r && r->t_act_rx_ns == 0) r->t_act_rx_ns = rx_ns;
      step_or_hold(rx_ns);
      break;
    }
    case SyncMode::kBoardDriven:
      last_answer_ns_ = rx_ns;
      last_act_rx_ns_ = rx_ns;
      if (TimingRecord* r = timing_.last(); r && r->t_act_rx_ns == 0) r->t_act_rx_ns = rx_ns;
      exchange(rx_ns);
      break;
    case SyncMode::kSimulatorDriven:
      break;  // held until the next tick
  }
}

bool VehicleSession::held_by_pause() const {
  if (options_.sync != SyncMode::kLockstep || !control_.paused.load(std::memory_order_relaxed)) return false;
  return last_sensor_time_us_ >= control_.step_until_us.load(std::memory_order_relaxed);
}

void VehicleSession::step_or_hold(TimeNs rx_ns) {
  if (held_by_pause()) {
    if (!holding_) ++stats_.paused_holds;
    holding_ = true;
    held_rx_ns_ = rx_ns;
    if (pause_timer_ == io::kNoTimer)
      pause_timer_ = reactor_->add_oneshot_timer(10 * kNsPerMs, [this] {
        pause_timer_ = io::kNoTimer;
        if (holding_) step_or_hold(held_rx_ns_);
      });
    publish_view(last_sns_tx_ns_);  // viewers see the pause
    return;
  }
  const double speed = control_.speed.load(std::memory_order_relaxed);
  const bool resumed = holding_;
  if (resumed || speed != applied_speed_) {
    // resumed or a new cap: pace from here, not from before the pause
    holding_ = false;
    applied_speed_ = speed;
    wall_start_ns_ = io::monotonic_now_ns();
    sim_start_us_ = last_sensor_time_us_;
    // the pause was not the autopilot's silence: the watchdog counts from the resume
    if (resumed) last_answer_ns_ = wall_start_ns_;
  }
  if (speed > 0) {
    // real-time factor cap: do not run ahead of wall time * speed
    const double sim_elapsed_s = static_cast<double>(last_sensor_time_us_ - sim_start_us_) * 1e-6;
    const TimeNs due = wall_start_ns_ + s_to_ns(sim_elapsed_s / speed);
    const TimeNs now = io::monotonic_now_ns();
    if (due > now + 20 * kNsPerUs) {
      paced_timer_ = reactor_->add_oneshot_timer(due - now, [this, rx_ns] {
        paced_timer_ = io::kNoTimer;
        paced_exchange_ = true;  // the viewers' L_sim leaves the cap's deliberate wait out
        exchange(rx_ns);
        paced_exchange_ = false;
      });
      return;
    }
  }
  paced_exchange_ = resumed;  // after a pause, L_sim counts from the release too
  exchange(rx_ns);
  paced_exchange_ = false;
}

void VehicleSession::apply_controls() {
  // a link cut that has run out is cleared, so the send paths stop reading the clock for it
  if (TimeNs until = control_.link_cut_until_ns.load(std::memory_order_relaxed);
      until > 0 && !link_cut(io::monotonic_now_ns()))
    control_.link_cut_until_ns.compare_exchange_strong(until, 0, std::memory_order_relaxed);
  const std::uint32_t motors = control_.failed_motors.load(std::memory_order_relaxed);
  if (motors != applied_motors_) {
    for (int i = 0; i < 32; ++i)
      if (((motors ^ applied_motors_) >> i) & 1u) {
        const bool failed = ((motors >> i) & 1u) != 0;
        if (vehicle_->set_actuator_failed(i, failed)) log("fault: motor %d %s", i + 1, failed ? "failed" : "restored");
      }
    applied_motors_ = motors;
  }
  const float noise = control_.noise_scale.load(std::memory_order_relaxed);
  if (noise != applied_noise_) {
    vehicle_->set_sensor_noise_scale(noise);
    applied_noise_ = noise;
    log("fault: sensor noise x%.3g", static_cast<double>(noise));
  }
  const std::uint32_t gust = control_.gust_seq.load(std::memory_order_acquire);
  if (gust != applied_gust_seq_) {
    applied_gust_seq_ = gust;
    const Vec3 peak(control_.gust_n.load(std::memory_order_relaxed), control_.gust_e.load(std::memory_order_relaxed),
                    control_.gust_d.load(std::memory_order_relaxed));
    const double duration = control_.gust_duration_s.load(std::memory_order_relaxed);
    vehicle_->command_gust(vehicle_->time_ns(), peak, duration);
    log("fault: wind gust %.1f m/s for %.1f s", peak.norm(), duration);
  }
}

void VehicleSession::publish_view(TimeNs sns_tx_ns) {
  const sim::KinematicSample& k = vehicle_->truth();
  ViewSample v;
  v.sim_time_us = last_sensor_time_us_;
  for (int i = 0; i < 3; ++i) {
    v.p_ned_m[i] = static_cast<float>(k.state.p_ned_m(i));
    v.v_ned_m_s[i] = static_cast<float>(k.state.v_ned_m_s(i));
    v.wind_ned_m_s[i] = static_cast<float>(vehicle_->environment_sample().wind_ned_m_s(i));
  }
  v.q_ned_body[0] = static_cast<float>(k.state.q_ned_body.w());
  v.q_ned_body[1] = static_cast<float>(k.state.q_ned_body.x());
  v.q_ned_body[2] = static_cast<float>(k.state.q_ned_body.y());
  v.q_ned_body[3] = static_cast<float>(k.state.q_ned_body.z());
  for (int i = 0; i < 8; ++i) v.motors[i] = static_cast<float>(held_.controls[static_cast<std::size_t>(i)]);
  v.armed = held_.armed;
  v.paused = holding_;
  v.link_state = static_cast<std::uint8_t>(state_);
  v.impacts = stats_.impacts;
  const TimeNs from = paced_exchange_ ? exchange_t0_ns_ : last_act_rx_ns_;
  v.l_sim_ns = last_act_rx_ns_ > 0 && sns_tx_ns >= from ? sns_tx_ns - from : -1;
  v.t_sns_ns = last_sns_tx_ns_ > 0 && sns_tx_ns > last_sns_tx_ns_ ? sns_tx_ns - last_sns_tx_ns_ : -1;
  view_.write(v);
}

void VehicleSession::on_tick(TimeNs /*now_ns*/) {
  if (!finished()) exchange(0);
}

void VehicleSession::exchange(TimeNs /*trigger_rx_ns*/) {
  if (finished()) return;
  apply_controls();
  const TimeNs t0 = io::monotonic_now_ns();
  exchange_t0_ns_ = t0;
  // sub-steps until the IMU's next sample; gather what the sensors updated on the way
  std::uint32_t fields = 0;
  bool gps = false, range = false, flow = false;
  for (int i = 0; i < kMaxSubsteps; ++i) {
    step_vehicle();
    const sim::SensorOutputs& s = vehicle_->sensors();
    fields |= s.updated;
    gps = gps || s.gps_updated;
    range = range || s.range_updated;
    flow = flow || s.optical_flow_updated;
    if (s.imu_updated()) break;
  }
  const TimeNs t1 = io::monotonic_now_ns();
  const std::uint64_t time_usec = static_cast<std::uint64_t>(vehicle_->time_ns() / kNsPerUs);
  const sim::SensorOutputs& s = vehicle_->sensors();

  if (gps) {
    if (control_.gps_lost.load(std::memory_order_relaxed))
      ++stats_.gps_dropped;
    else
      send_frame(publisher_.hil_gps(s.gps, time_usec));
  }
  if (range) send_frame(publisher_.distance_sensor(s.range, time_usec));
  if (flow) send_frame(publisher_.hil_optical_flow(s.optical_flow, time_usec));
  if (ground_truth_interval_us_ > 0 && time_usec >= next_ground_truth_us_) {
    const sim::KinematicSample& truth = vehicle_->truth();
    const sim::EnvironmentSample& env = vehicle_->environment_sample();
    send_frame(publisher_.hil_state_quaternion(truth, vehicle_->environment().geodesy(),
                                               sim::specific_force_frd_m_s2(truth, env.gravity_ned_m_s2),
                                               env.wind_ned_m_s, env.air_density_kg_m3, time_usec));
    next_ground_truth_us_ = time_usec + ground_truth_interval_us_;
  }
  if (time_usec >= next_system_time_us_) {
    send_frame(publisher_.system_time(options_.start_unix_us + time_usec, time_usec));
    next_system_time_us_ = time_usec + 1000000;
  }
  const mavlink::Frame sensor = publisher_.hil_sensor(s, fields, time_usec);
  send_frame(sensor);
  const TimeNs t2 = io::monotonic_now_ns();

  if (TimingRecord* r = timing_.begin(exchange_k_)) {
    r->sim_time_us = time_usec;
    r->t_step_start_ns = t0;
    r->t_step_end_ns = t1;
    r->t_sns_tx_ns = t2;
    r->world_ns = exchange_world_ns_;
  }
  exchange_world_ns_ = 0;
  record_truth();
  last_sensor_time_us_ = time_usec;
  ++exchange_k_;
  ++stats_.exchanges;
  publish_view(t2);
  last_sns_tx_ns_ = t2;
  if ((exchange_k_ & 255u) == 0) note_refused_clients();
  drain_from_router();
  if (options_.duration_s > 0 && ns_to_s(vehicle_->time_ns()) >= options_.duration_s - 1e-9) {
    finished_.store(true, std::memory_order_release);
    stop_free_running();
    log("reached the scenario duration (%.3f s of sim time)", options_.duration_s);
  }
}

void VehicleSession::attach_world(std::unique_ptr<world::VehicleWorld> view, const sim::CollisionShape& shape,
                                  const world::WorldSensorsConfig& sensors) {
  coupling_ = std::make_unique<world::WorldCoupling>(std::move(view), shape, 1.0 / vehicle_->sim_rate_hz());
  if (shape.reaction.rotor_strike_breaks_rotor) rotor_of_geom_ = shape.rotor_of_geom;
  coupling_->before_step(vehicle_->time_ns());
  coupling_->after_step(vehicle_->time_ns(), vehicle_->truth().state);
  const world::World& w = coupling_->view().world();
  world_sensors_ = std::make_unique<world::WorldSensors>(sensors, vehicle_->sim_rate_hz(), w);
  // names built once: nothing is formatted on the sim thread but collision texts
  for (const world::SoundSpec& snd : w.config().sounds) sound_names_.push_back(("snd_" + snd.name).substr(0, 10));
  for (const world::AreaSpec& a : w.config().areas) {
    area_names_.push_back(("area_" + a.name).substr(0, 10));
    area_texts_[0].push_back("area '" + a.name + "': left");
    area_texts_[1].push_back("area '" + a.name + "': entered");
  }
}

void VehicleSession::post_to_router(const mavlink::Frame& f) {
  // only where hilsim routes the vehicle's MAVLink: a PX4 SITL serves its own
  // links, and a ground station must not take hilsim for the vehicle
  if (!config_.link.route_mavlink) {
    ++stats_.not_routed;
    return;
  }
  if (router_link_.post(f, io::monotonic_now_ns())) ++stats_.world_messages;
}

void VehicleSession::emit_world_sensors(const sim::RigidBodyState& x) {
  emit_world_outputs(world_sensors_->config(),
                     world_sensors_->update(vehicle_->step_index(), vehicle_->time_ns(), x, coupling_->view()));
}

void VehicleSession::attach_remote_world(std::unique_ptr<RemoteWorldLink> link,
                                         const world::WorldSensorsConfig& sensors) {
  remote_ = std::move(link);
  remote_sensors_ = sensors;
  // the server's sound and area names are its own: numbered here
  for (std::size_t i = 0; i < world::WorldSensorOutputs::kMaxSounds; ++i)
    sound_names_.push_back("snd_" + std::to_string(i));
  for (std::size_t i = 0; i < world::WorldSensorOutputs::kMaxAreas; ++i) {
    area_names_.push_back("area_" + std::to_string(i));
    area_texts_[0].push_back("area " + std::to_string(i) + ": left");
    area_texts_[1].push_back("area " + std::to_string(i) + ": entered");
  }
}

void VehicleSession::record_truth() {
  const std::uint64_t t_us = static_cast<std::uint64_t>(vehicle_->time_ns() / kNsPerUs);
  if (!truth_.due(t_us)) return;
  const sim::KinematicSample& k = vehicle_->truth();
  TruthSample s;
  s.sim_time_us = t_us;
  for (int i = 0; i < 3; ++i) {
    s.p_ned_m[i] = static_cast<float>(k.state.p_ned_m(i));
    s.v_ned_m_s[i] = static_cast<float>(k.state.v_ned_m_s(i));
  }
  s.q_ned_body[0] = static_cast<float>(k.state.q_ned_body.w());
  s.q_ned_body[1] = static_cast<float>(k.state.q_ned_body.x());
  s.q_ned_body[2] = static_cast<float>(k.state.q_ned_body.y());
  s.q_ned_body[3] = static_cast<float>(k.state.q_ned_body.z());
  s.on_ground = k.on_ground;
  truth_.record(s);
}

void VehicleSession::note_reaction_applied(TimeNs now_ns) {
  if (pending_impact_ < 0) return;
  ImpactRecord& r = impacts_[static_cast<std::size_t>(pending_impact_)];
  r.l_impact_sim_ns = vehicle_->period_ns();  // found at the end of step k, applied over step k + 1
  r.l_impact_wall_ns = now_ns - pending_impact_wall_ns_;
  pending_impact_ = -1;
}

void VehicleSession::note_collision(const world::CollisionEvent& ev) {
  if (!collision_events_.push(ev)) ++stats_.lost_events;
  if (!ev.begin) return;
  ++stats_.impacts;
  if (impacts_.size() < impacts_.capacity()) {
    ImpactRecord r;
    r.sim_time_us = static_cast<std::uint64_t>(ev.sim_time_ns / kNsPerUs);
    r.approach_m_s = ev.approach_speed_m_s;
    r.obstacle = ev.obstacle;
    impacts_.push_back(r);  // within the reserved capacity: no allocation
    pending_impact_ = static_cast<int>(impacts_.size() - 1);
    pending_impact_wall_ns_ = io::monotonic_now_ns();
  }
  // the ground station hears of a hit, at most once a second of sim time
  if (last_collision_text_ns_ < 0 || ev.sim_time_ns - last_collision_text_ns_ >= kNsPerS) {
    last_collision_text_ns_ = ev.sim_time_ns;
    char text[128];  // STATUSTEXT keeps the first 50 bytes
    std::snprintf(text, sizeof text, "collision: hit '%s' %.1f m/s", ev.obstacle.data(), ev.approach_speed_m_s);
    post_to_router(world_messages_.status_text(4, text));  // MAV_SEVERITY_WARNING
  }
}

void VehicleSession::emit_world_outputs(const world::WorldSensorsConfig& c, const world::WorldSensorOutputs& o) {
  const std::uint64_t t_us = static_cast<std::uint64_t>(o.t_ns / kNsPerUs);
  for (std::size_t i = 0; i < c.ranges.size(); ++i) {
    if (!o.ranges[i].updated) continue;
    const mavlink::Frame f = world_messages_.range(static_cast<int>(i), c.ranges[i], o.ranges[i], t_us);
    post_to_router(f);
    // the autopilot's simulator interface takes DISTANCE_SENSOR too (PX4 collision prevention)
    if (config_.link.kind != LinkKind::kArduPilotJson) send_frame(f);
  }
  if (o.lidar_updated) post_to_router(world_messages_.obstacle_distance(c.lidar, o, t_us));
  if (o.microphone_updated)
    for (std::size_t i = 0; i < sound_names_.size() && i < o.sound_w_m2.size(); ++i)
      post_to_router(world_messages_.named_float(sound_names_[i], o.sound_w_m2[i], t_us));
  if (o.areas_updated && (o.entered | o.left) != 0) {
    for (std::size_t i = 0; i < area_names_.size() && i < 32; ++i) {
      const std::uint32_t bit = 1u << i;
      if (((o.entered | o.left) & bit) == 0) continue;
      const bool in = (o.inside & bit) != 0;
      post_to_router(world_messages_.named_int(area_names_[i], in ? 1 : 0, t_us));
      post_to_router(world_messages_.status_text(6, area_texts_[in ? 1 : 0][i].c_str()));  // MAV_SEVERITY_INFO
    }
  }
  if (o.detector_updated) {
    static const std::string kDist = "det_dist", kStrength = "det_str";
    post_to_router(world_messages_.named_float(kDist, o.detected ? o.detector_distance_m : -1.0, t_us));
    post_to_router(world_messages_.named_float(kStrength, o.detector_strength, t_us));
  }
}

void VehicleSession::step_vehicle() {
  if (remote_) {
    note_reaction_applied(io::monotonic_now_ns());
    vehicle_->step(held_, remote_->wrench());
    const TimeNs t0 = io::monotonic_now_ns();
    const sim::RigidBodyState& st = vehicle_->truth().state;
    // lockstep waits for the world's answer to this pose: no wall-clock dependence
    remote_->exchange(vehicle_->time_ns(), st, options_.sync == SyncMode::kLockstep);
    if (remote_->contacts() > 0) ++stats_.contact_steps;
    for (int i = 0; i < remote_->event_count(); ++i) note_collision(remote_->event(i));
    if (remote_->sensors_updated()) emit_world_outputs(remote_sensors_, remote_->sensors());
    const TimeNs dt_world = io::monotonic_now_ns() - t0;
    stats_.world_ns += static_cast<std::uint64_t>(dt_world);
    exchange_world_ns_ += dt_world;
    return;
  }
  if (coupling_) {
    // moving objects where they are at the end of this step; the reaction
    // found after the last step acts over this one (impact latency: one period)
    sim::ExternalWrench w = coupling_->before_step(vehicle_->time_ns() + vehicle_->period_ns());
    if (world_) {
      reaction_in_.read(external_);
      w.force_ned_n += external_.force_ned_n;
      w.torque_body_n_m += external_.torque_body_n_m;
    }
    note_reaction_applied(io::monotonic_now_ns());
    vehicle_->step(held_, w);
    const TimeNs t0 = io::monotonic_now_ns();
    const sim::RigidBodyState& st = vehicle_->truth().state;
    const int n = coupling_->after_step(vehicle_->time_ns(), st);
    if (n > 0) ++stats_.contact_steps;
    // a rotor disc that strikes anything breaks, when the preset says so
    for (int i = 0; i < n && !rotor_of_geom_.empty(); ++i) {
      const world::WorldContact& c = coupling_->view().contacts()[i];
      const int rotor = static_cast<std::size_t>(c.vehicle_geom) < rotor_of_geom_.size()
                            ? rotor_of_geom_[static_cast<std::size_t>(c.vehicle_geom)]
                            : -1;
      if (rotor < 0 || !vehicle_->set_actuator_failed(rotor, true)) continue;
      rotor_of_geom_[static_cast<std::size_t>(c.vehicle_geom)] = -1;  // broken once
      world::CollisionEvent ev;
      ev.sim_time_ns = vehicle_->time_ns();
      ev.begin = false;
      ev.obstacle_geom = c.obstacle_geom;
      ev.broken_rotor = rotor;
      const std::string& name = coupling_->view().world().geom_name(c.obstacle_geom);
      std::memcpy(ev.obstacle.data(), name.data(), std::min(name.size(), ev.obstacle.size() - 1));
      if (!collision_events_.push(ev)) ++stats_.lost_events;
      ++stats_.broken_rotors;
    }
    const world::ContactReaction& r = coupling_->reaction();
    for (int i = 0; i < r.event_count(); ++i) {
      world::CollisionEvent ev = r.events()[i];
      const std::string& name = coupling_->view().world().geom_name(ev.obstacle_geom);
      std::memcpy(ev.obstacle.data(), name.data(), std::min(name.size(), ev.obstacle.size() - 1));
      note_collision(ev);
    }
    if (world_sensors_->any()) emit_world_sensors(st);
    const TimeNs dt_world = io::monotonic_now_ns() - t0;
    stats_.world_ns += static_cast<std::uint64_t>(dt_world);
    exchange_world_ns_ += dt_world;
    if (camera_mavlink_ && config_.link.route_mavlink)
      camera_mavlink_->tick(vehicle_->time_ns(), [&](const mavlink::Frame& hb) { post_to_router(hb); });
    if (cameras_ && cameras_->any(camera_index_))
      cameras_->on_step(camera_index_, vehicle_->step_index(), vehicle_->time_ns(), st,
                        options_.sync == SyncMode::kLockstep,
                        camera_mavlink_ ? camera_mavlink_->gimbal_step(1.0 / vehicle_->sim_rate_hz()) : nullptr);
    if (world_)
      pose_out_.write(PoseReport{vehicle_->time_ns(), st.p_ned_m, st.v_ned_m_s, st.q_ned_body, st.omega_body_rad_s});
    return;
  }
  if (!world_) {
    vehicle_->step(held_);
    return;
  }
  // the newest reaction the world reported, then this step's pose back to it
  reaction_in_.read(external_);
  vehicle_->step(held_, external_);
  const sim::RigidBodyState& st = vehicle_->truth().state;
  pose_out_.write(PoseReport{vehicle_->time_ns(), st.p_ned_m, st.v_ned_m_s, st.q_ned_body, st.omega_body_rad_s});
}

void VehicleSession::send_frame(const mavlink::Frame& f) {
  if (control_.link_cut_until_ns.load(std::memory_order_relaxed) > 0 && link_cut(io::monotonic_now_ns())) {
    ++stats_.cut_frames;
    return;
  }
  if (!link_ || !link_->send(f.data(), f.size())) ++stats_.send_failures;
}

void VehicleSession::drain_from_router() {
  // priority lane: router traffic may fill only part of the link's queue, so
  // HIL frames (sensors) always find room; the rest waits in the QueueLink
  constexpr std::size_t kRouterBacklogFrames = 32;
  // a cut link: frames wait in the QueueLink until it is back
  const bool cut = control_.link_cut_until_ns.load(std::memory_order_relaxed) > 0 && link_cut(io::monotonic_now_ns());
  while (const mavlink::Frame* f = router_link_.peek_outgoing()) {
    // commands to the vehicle's cameras are answered here, not passed to the autopilot
    if (camera_mavlink_ &&
        camera_mavlink_->handle(*f, vehicle_->time_ns(), [&](const mavlink::Frame& r) { post_to_router(r); })) {
      router_link_.pop_outgoing();
      ++stats_.from_router;
      continue;
    }
    if (link_ && link_->tx_queue_depth() >= kRouterBacklogFrames) break;
    if (cut) break;
    if (link_ && config_.link.kind != LinkKind::kArduPilotJson) link_->send(f->data(), f->size());
    router_link_.pop_outgoing();
    ++stats_.from_router;
  }
}

void VehicleSession::on_servo_datagram(const std::uint8_t* data, std::size_t len, TimeNs rx_ns) {
  if (link_cut(rx_ns)) {
    ++stats_.cut_frames;
    return;
  }
  const auto packet = parse_servo_packet(data, len);
  if (!packet) {
    ++stats_.invalid_packets;
    return;
  }
  const FrameDecision d = ardupilot_.on_packet(*packet);
  if (d.action == FrameAction::kInvalid) {
    ++stats_.invalid_packets;
    return;
  }
  ++stats_.actuators;
  if (d.action == FrameAction::kRepeat) {
    if (json_reply_len_ > 0) link_->send(reinterpret_cast<const std::uint8_t*>(json_reply_), json_reply_len_);
    return;
  }
  if (d.action == FrameAction::kRestart) {
    log("ArduPilot restarted (frame_count went back): vehicle reset");
    vehicle_->reset();
  }
  if (state_ != LinkState::kLocked) {
    ++stats_.connects;
    set_state(LinkState::kLocked, "first servo packet");
  }
  if (finished()) return;
  if (TimingRecord* r = timing_.last(); r && r->t_act_rx_ns == 0) r->t_act_rx_ns = rx_ns;
  held_ = ArduPilotJsonLink::actuators_from_pwm(*packet, vehicle_->model().actuator_count());
  // honour frame_rate: step the physics by 1 / frame_rate per frame
  const int substeps = std::max(1, static_cast<int>(std::lround(d.dt_s * vehicle_->sim_rate_hz())));
  const TimeNs t0 = io::monotonic_now_ns();
  for (int i = 0; i < substeps; ++i) step_vehicle();
  const TimeNs t1 = io::monotonic_now_ns();
  const sim::KinematicSample& truth = vehicle_->truth();
  const sim::SensorOutputs& s = vehicle_->sensors();
  JsonState js;
  js.timestamp_s = ns_to_s(vehicle_->time_ns());
  js.gyro_body_rad_s = s.imu.gyro_frd_rad_s;
  js.accel_body_m_s2 = s.imu.accel_frd_m_s2;
  js.p_ned_m = truth.state.p_ned_m;
  js.q_ned_body = truth.state.q_ned_body;
  js.v_ned_m_s = truth.state.v_ned_m_s;
  if (vehicle_->sensor_suite().rangefinder() && s.range.valid) js.rangefinder_m = s.range.distance_m;
  json_reply_len_ = ArduPilotJsonLink::format_state(js, json_reply_, sizeof json_reply_);
  if (json_reply_len_ == 0 || !link_->send(reinterpret_cast<const std::uint8_t*>(json_reply_), json_reply_len_))
    ++stats_.send_failures;
  const TimeNs t2 = io::monotonic_now_ns();
  if (TimingRecord* r = timing_.begin(exchange_k_)) {
    r->sim_time_us = static_cast<std::uint64_t>(vehicle_->time_ns() / kNsPerUs);
    r->t_step_start_ns = t0;
    r->t_step_end_ns = t1;
    r->t_sns_tx_ns = t2;
    r->world_ns = exchange_world_ns_;
  }
  exchange_world_ns_ = 0;
  record_truth();
  ++exchange_k_;
  ++stats_.exchanges;
  if (options_.duration_s > 0 && ns_to_s(vehicle_->time_ns()) >= options_.duration_s - 1e-9) {
    finished_.store(true, std::memory_order_release);
    log("reached the scenario duration (%.3f s of sim time)", options_.duration_s);
  }
}

}  // namespace hilsim::runtime
