#include "runtime/vehicle_session.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include <sys/statvfs.h>

#include "io/clock.h"
#include "io/io_error.h"
#include "mavlink/enums.h"
#include "math/rotation.h"

namespace hilsim::runtime {
namespace {

constexpr TimeNs kWatchdogPeriodNs = 50 * kNsPerMs;
constexpr TimeNs kPausePollNs = 10 * kNsPerMs;
constexpr int kMaxSubsteps = 100000;

TimeNs exchange_period_for(const VehicleConfig& config, const SessionOptions& options, const sim::Vehicle& v) {
  // one exchange = sim steps until the IMU's next sample
  const double imu_rate = v.sensor_suite().config().imu.rate_hz;
  TimeNs p = period_ns(imu_rate > 0 ? imu_rate : v.sim_rate_hz());
  // a board, and the simulator's own loop, send at the link's rate
  if (config.link.kind == LinkKind::kPx4HitlSerial || options.sync == SyncMode::kSimulatorDriven)
    p = std::max(p, period_ns(config.link.hitl_rate_hz));
  return p;
}

LockstepConfig lockstep_config(const VehicleConfig& config, TimeNs exchange_period_ns) {
  LockstepConfig c;
  c.exchange_period_ns = exchange_period_ns;
  c.stall_timeout_ns = s_to_ns(config.link.timeout_s);
  c.warmup_period_ns = s_to_ns(config.link.warmup_period_s);
  return c;
}

}  // namespace

namespace {
// the router queues hold whole frames (~300 bytes each way): an engine-only
// vehicle, which says nothing on MAVLink, does not need room for bursts
std::size_t router_queue_frames(const VehicleConfig& c) {
  const bool talks = c.link.kind != LinkKind::kNone || !c.cameras.empty() || c.world_sensors.defined();
  return talks ? 1024 : 16;
}
}  // namespace

VehicleSession::VehicleSession(const VehicleConfig& config, std::unique_ptr<sim::Vehicle> vehicle,
                               const SessionOptions& options)
    : config_(config),
      options_(options),
      vehicle_(std::move(vehicle)),
      link_(make_autopilot_link(config, vehicle_->model().actuator_count())),
      router_link_(config.name, router_queue_frames(config)),
      timing_(options.timing_rows),
      truth_(options.truth_rows),
      exchange_period_ns_(exchange_period_for(config, options, *vehicle_)),
      lockstep_(lockstep_config(config, exchange_period_ns_)),
      world_messages_(static_cast<std::uint8_t>(config.sysid)) {
  if (options.timing_rows > 0) impacts_.reserve(4096);
  try {
    check_fault_motors(config.faults, vehicle_->model().actuator_count());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("vehicle '" + config.name + "': " + e.what());
  }
  faults_ = FaultSchedule(config.faults);
  control_.speed.store(options_.speed);
  applied_speed_ = options_.speed;
  publish_view(0);  // viewers see the vehicle where it starts, before its first exchange
}

VehicleSession::~VehicleSession() { unbind(); }

void VehicleSession::unbind() {
  if (!reactor_) return;
  for (io::TimerId* t : {&free_run_timer_, &watchdog_timer_, &paced_timer_, &pause_timer_}) {
    if (*t != io::kNoTimer) reactor_->cancel_timer(*t);
    *t = io::kNoTimer;
  }
  link_.reset();
  reactor_ = nullptr;
}

TimeNs VehicleSession::now_ns() const {
  // the reactor's clock; before bind() only the constructor runs, which reads none
  return reactor_ ? reactor_->now_ns() : io::monotonic_now_ns();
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
  const LinkState before = state_.load(std::memory_order_relaxed);
  if (s == before) return;
  log("%s -> %s (%s) at sim t=%.3f s", to_string(before), to_string(s), why, ns_to_s(vehicle_->time_ns()));
  state_.store(s, std::memory_order_relaxed);
}

void VehicleSession::bind(io::Reactor& reactor) {
  reactor_ = &reactor;
  watchdog_timer_ = reactor.add_timer(kWatchdogPeriodNs, [this] { watchdog(reactor_->now_ns()); });
  paced_timer_ = reactor.add_standby_timer([this] {
    paced_waiting_ = false;
    paced_exchange_ = true;  // the viewers' L_sim leaves the cap's deliberate wait out
    exchange();
    paced_exchange_ = false;
  });
  pause_timer_ = reactor.add_standby_timer([this] {
    if (holding_) step_or_hold();
  });
  if (!link_ && options_.sync == SyncMode::kLockstep) {
    // no autopilot: the vehicle steps at real-time pace with its actuators at rest
    ++stats_.connects;
    lockstep_.link_up();
    start_free_running(exchange_period_ns_);
    set_state(LinkState::kFreeRunning, "no autopilot link");
    return;
  }
  if (!link_) {
    on_link_up();  // the simulator's loop drives it
    return;
  }
  try {
    link_->open(reactor, *this);
  } catch (const std::exception& e) {
    throw io::IoError("vehicle '" + config_.name + "': " + e.what());
  }
}

void VehicleSession::note_refused_clients() {
  // a second autopilot on this vehicle's port was turned away
  const std::uint64_t refused = link_ ? link_->stats().refused_clients : 0;
  if (refused > stats_.refused_clients) {
    log("refused %llu more autopilot connection(s) on port %d: the vehicle already has one",
        static_cast<unsigned long long>(refused - stats_.refused_clients), bound_port());
    stats_.refused_clients = refused;
  }
}

void VehicleSession::on_link_up() {
  ++stats_.connects;
  log("autopilot link up (%s, %s)", to_string(config_.link.kind), to_string(options_.sync));
  switch (options_.sync) {
    case SyncMode::kLockstep:
      // step freely until the first actuator message (PX4 waits for HIL_SENSOR to start),
      // at the warm-up pace (not the real-time pace of a vehicle whose autopilot was gone)
      stop_free_running();
      lockstep_.link_up();
      start_free_running(lockstep_.free_run_period_ns());
      set_state(lockstep_.state(), "waiting for the first actuator message");
      break;
    case SyncMode::kBoardDriven:
      set_state(LinkState::kLocked, "the autopilot drives the steps");
      if (!link_ || !link_->autopilot_starts()) exchange();  // a board needs one sensor message to start
      break;
    case SyncMode::kSimulatorDriven:
      set_state(LinkState::kLocked, "simulator drives the steps");
      break;
  }
}

void VehicleSession::on_link_down() {
  ++stats_.disconnects;
  stop_free_running();
  held_ = sim::ActuatorInput{};  // a lost autopilot leaves the motors off
  lockstep_.link_down();
  set_state(LinkState::kWaiting, "autopilot link down");
  if (options_.sync == SyncMode::kLockstep && !finished()) {
    // the vehicle does not freeze where its autopilot died: it goes on at
    // real-time pace with the motors off (falls, lands, lies there) until an
    // autopilot connects again and lockstep resumes from there
    log("stepping on at real-time pace with the motors off until an autopilot connects");
    start_free_running(exchange_period_ns_);
  }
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
    exchange();
  });
}

void VehicleSession::stop_free_running() {
  if (free_run_timer_ != io::kNoTimer && reactor_) reactor_->cancel_timer(free_run_timer_);
  free_run_timer_ = io::kNoTimer;
}

void VehicleSession::watchdog(TimeNs now) {
  if (options_.sync != SyncMode::kLockstep || finished()) return;
  if (!lockstep_.check_stall(now, paced_waiting_ || holding_)) return;
  ++stats_.stalls;
  log("autopilot stalled: no HIL_ACTUATOR_CONTROLS for %.3f s; stepping at real-time pace until it answers",
      config_.link.timeout_s);
  set_state(lockstep_.state(), "autopilot stalled");
  start_free_running(lockstep_.free_run_period_ns());
}

bool VehicleSession::accept_input(TimeNs rx_ns) {
  if (!link_cut(rx_ns)) return true;
  ++stats_.cut_frames;
  return false;
}

void VehicleSession::on_autopilot_mavlink(const mavlink::Frame& f, TimeNs rx_ns) {
  if (!config_.link.route_mavlink) {
    ++stats_.not_routed;
    return;
  }
  // a companion behind the autopilot (forwarded to us) asking the vehicle's cameras
  if (camera_mavlink_ &&
      camera_mavlink_->handle(f, vehicle_->time_ns(), [&](const mavlink::Frame& r) { send_to_autopilot(r); }))
    return;
  if (router_link_.post(f, rx_ns)) ++stats_.to_router;
}

void VehicleSession::on_autopilot_restart() {
  vehicle_->reset();
  // the reset repaired the model: its faults are put back at the next exchange
  applied_motors_ = 0;
  faults_reapply_ = true;
}

void VehicleSession::on_actuators(const ActuatorCommand& cmd, TimeNs rx_ns) {
  ++stats_.actuators;
  held_ = cmd.input;
  if (finished()) return;
  switch (options_.sync) {
    case SyncMode::kLockstep: {
      const AnswerVerdict v = lockstep_.on_answer(cmd.time_usec, rx_ns);
      if (v == AnswerVerdict::kStale) {
        // answer to an earlier sensor message: hold it, don't step
        ++stats_.stale_actuators;
        return;
      }
      if (v == AnswerVerdict::kEngaged || v == AnswerVerdict::kResumed) {
        stop_free_running();
        if (v == AnswerVerdict::kResumed) ++stats_.recoveries;
        set_state(lockstep_.state(), v == AnswerVerdict::kEngaged ? "first actuator message: lockstep engaged"
                                                                  : "autopilot answered again: lockstep resumed");
      }
      last_act_rx_ns_ = rx_ns;
      if (TimingRecord* r = timing_.last(); r && r->t_act_rx_ns == 0) r->t_act_rx_ns = rx_ns;
      step_or_hold();
      break;
    }
    case SyncMode::kBoardDriven:
      last_act_rx_ns_ = rx_ns;
      if (TimingRecord* r = timing_.last(); r && r->t_act_rx_ns == 0) r->t_act_rx_ns = rx_ns;
      exchange(cmd.frame_dt_s);
      break;
    case SyncMode::kSimulatorDriven:
      break;  // held until the next tick
  }
}

bool VehicleSession::held_by_pause() const {
  if (options_.sync != SyncMode::kLockstep || !control_.paused.load(std::memory_order_relaxed)) return false;
  return lockstep_.last_sensor_us() >= control_.step_until_us.load(std::memory_order_relaxed);
}

void VehicleSession::step_or_hold() {
  if (held_by_pause()) {
    if (!holding_) ++stats_.paused_holds;
    holding_ = true;
    reactor_->arm_timer_at(pause_timer_, now_ns() + kPausePollNs);
    publish_view(last_sns_tx_ns_);  // viewers see the pause
    return;
  }
  const double speed = control_.speed.load(std::memory_order_relaxed);
  const bool resumed = holding_;
  if (resumed || speed != applied_speed_) {
    // resumed or a new cap: pace from here, not from before the pause; the
    // pause was not the autopilot's silence: the watchdog counts from the resume
    holding_ = false;
    applied_speed_ = speed;
    lockstep_.restart_pacing(now_ns(), resumed);
  }
  if (speed > 0) {
    // real-time factor cap: do not run ahead of wall time * speed
    const TimeNs due = lockstep_.due_ns(speed);
    if (due > now_ns() + kPaceAheadNs) {
      paced_waiting_ = true;
      reactor_->arm_timer_at(paced_timer_, due);
      return;
    }
  }
  paced_exchange_ = resumed;  // after a pause, L_sim counts from the release too
  exchange();
  paced_exchange_ = false;
}

TimeNs VehicleSession::quiet_until_ns() const {
  if (options_.sync != SyncMode::kLockstep || finished() || holding_ || lockstep_.state() != LinkState::kLocked)
    return 0;
  const double speed = control_.speed.load(std::memory_order_relaxed);
  if (speed <= 0 || speed != applied_speed_ || control_.paused.load(std::memory_order_relaxed)) return 0;
  return lockstep_.due_ns(speed);
}

void VehicleSession::apply_controls() {
  // a link cut that has run out is cleared, so the send paths stop reading the clock for it
  if (TimeNs until = control_.link_cut_until_ns.load(std::memory_order_relaxed); until > 0 && until <= now_ns())
    control_.link_cut_until_ns.compare_exchange_strong(until, 0, std::memory_order_relaxed);
  // faults on the sim clock: asked for at run time (start now unless they say when), then the schedule
  const TimeNs t_sim = vehicle_->time_ns();
  if (const std::uint32_t clear = control_.clear_faults_seq.load(std::memory_order_acquire);
      clear != applied_clear_seq_) {
    applied_clear_seq_ = clear;
    faults_.clear_active(ns_to_s(t_sim));
    faults_reapply_ = true;
  }
  FaultSpec request;
  while (control_.fault_requests.try_pop(request)) {
    if (request.at_s < 0) request.at_s = ns_to_s(t_sim);
    faults_.add(request);
  }
  const bool faults_changed = faults_.advance(t_sim, [&](const FaultSpec& f, bool started) {
    if (started) {
      ++stats_.faults_started;
      if (f.kind == FaultKind::kWindGust) vehicle_->command_gust(t_sim, f.vector, f.duration_s);
    }
    log("fault: %s %s at sim t=%.3f s", to_string(f.kind), started ? "begins" : "ends", ns_to_s(t_sim));
  });
  const FaultState& fs = faults_.state();
  if (faults_changed || faults_reapply_) {
    faults_reapply_ = false;
    vehicle_->set_sensor_faults(fs.sensors);
    vehicle_->set_wind_shift(fs.wind_shift_ned_m_s);
    const int n = std::min<int>(vehicle_->model().actuator_count(), static_cast<int>(fs.thrust_scale.size()));
    for (int i = 0; i < n; ++i) vehicle_->set_actuator_efficiency(i, fs.thrust_scale[static_cast<std::size_t>(i)]);
    faults_cut_ = fs.link_cut;
  }
  const std::uint32_t motors = control_.failed_motors.load(std::memory_order_relaxed) | fs.failed_motors;
  if (motors != applied_motors_) {
    for (int i = 0; i < 32; ++i)
      if (((motors ^ applied_motors_) >> i) & 1u) {
        const bool failed = ((motors >> i) & 1u) != 0;
        if (vehicle_->set_actuator_failed(i, failed)) log("fault: motor %d %s", i + 1, failed ? "failed" : "restored");
      }
    applied_motors_ = motors;
  }
  const float noise = control_.noise_scale.load(std::memory_order_relaxed) * static_cast<float>(fs.noise_scale);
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
  v.sim_time_us = lockstep_.last_sensor_us();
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
  v.link_state = static_cast<std::uint8_t>(state_.load(std::memory_order_relaxed));
  v.impacts = stats_.impacts;
  const TimeNs from = paced_exchange_ ? exchange_t0_ns_ : last_act_rx_ns_;
  v.l_sim_ns = last_act_rx_ns_ > 0 && sns_tx_ns >= from ? sns_tx_ns - from : -1;
  v.t_sns_ns = last_sns_tx_ns_ > 0 && sns_tx_ns > last_sns_tx_ns_ ? sns_tx_ns - last_sns_tx_ns_ : -1;
  view_.write(v);
}

void VehicleSession::prepare_tick() {
  if (finished()) return;
  if (link_) link_->hold_sends();
  tick_held_ = true;
  exchange();
}

void VehicleSession::commit_tick() {
  if (!tick_held_) return;
  tick_held_ = false;
  if (link_) link_->release_sends();
  // the messages left now, not when they were queued
  const TimeNs sent = now_ns();
  if (TimingRecord* r = timing_.last()) r->t_sns_tx_ns = sent;
  publish_view(sent);
  last_sns_tx_ns_ = sent;
}

void VehicleSession::exchange(double frame_dt_s) {
  if (finished()) return;
  apply_controls();
  const TimeNs t0 = now_ns();
  exchange_t0_ns_ = t0;
  // sub-steps until the IMU's next sample (or the autopilot's frame time);
  // gather what the sensors updated on the way
  const int frame_steps =
      frame_dt_s > 0 ? std::max(1, static_cast<int>(std::lround(frame_dt_s * vehicle_->sim_rate_hz()))) : 0;
  SensorExchange x;
  x.vehicle = vehicle_.get();
  for (int i = 0; i < kMaxSubsteps; ++i) {
    step_vehicle();
    const sim::SensorOutputs& s = vehicle_->sensors();
    x.updated |= s.updated;
    x.gps = x.gps || s.gps_updated;
    x.range = x.range || s.range_updated;
    x.flow = x.flow || s.optical_flow_updated;
    if (frame_steps > 0 ? i + 1 >= frame_steps : s.imu_updated()) break;
  }
  const TimeNs t1 = now_ns();
  x.time_usec = static_cast<std::uint64_t>(vehicle_->time_ns() / kNsPerUs);
  x.unix_time_us = options_.start_unix_us + x.time_usec;
  if (x.gps && (faults_.state().gps_lost || control_.gps_lost.load(std::memory_order_relaxed))) {
    x.gps = false;
    ++stats_.gps_dropped;
  }
  if (link_) {
    if (link_cut(t1))
      ++stats_.cut_frames;
    else
      stats_.send_failures += static_cast<std::uint64_t>(link_->send_sensors(x));
  }
  const TimeNs t2 = now_ns();

  if (TimingRecord* r = timing_.begin(exchange_k_)) {
    r->sim_time_us = x.time_usec;
    r->t_step_start_ns = t0;
    r->t_step_end_ns = t1;
    r->t_sns_tx_ns = t2;
    r->world_ns = exchange_world_ns_;
  }
  exchange_world_ns_ = 0;
  record_truth();
  lockstep_.sensor_sent(x.time_usec);
  ++exchange_k_;
  ++stats_.exchanges;
  if (!tick_held_) {
    publish_view(t2);
    last_sns_tx_ns_ = t2;
  }
  if ((exchange_k_ & 255u) == 0) note_refused_clients();
  drain_from_router();
  if (options_.duration_s > 0 && ns_to_s(vehicle_->time_ns()) >= options_.duration_s - 1e-9) {
    finished_.store(true, std::memory_order_release);
    stop_free_running();
    log("reached the scenario duration (%.3f s of sim time)", options_.duration_s);
    if (options_.on_finished) options_.on_finished();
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
  if (router_link_.post(f, now_ns())) ++stats_.world_messages;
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
    pending_impact_wall_ns_ = now_ns();
  }
  // the ground station hears of a hit, at most once a second of sim time
  if (last_collision_text_ns_ < 0 || ev.sim_time_ns - last_collision_text_ns_ >= kNsPerS) {
    last_collision_text_ns_ = ev.sim_time_ns;
    char text[128];  // STATUSTEXT keeps the first 50 bytes
    std::snprintf(text, sizeof text, "collision: hit '%s' %.1f m/s", ev.obstacle.data(), ev.approach_speed_m_s);
    post_to_router(world_messages_.status_text(mavlink::MAV_SEVERITY_WARNING, text));
  }
}

void VehicleSession::emit_world_outputs(const world::WorldSensorsConfig& c, const world::WorldSensorOutputs& o) {
  const std::uint64_t t_us = static_cast<std::uint64_t>(o.t_ns / kNsPerUs);
  for (std::size_t i = 0; i < c.ranges.size(); ++i) {
    if (!o.ranges[i].updated) continue;
    const mavlink::Frame f = world_messages_.range(static_cast<int>(i), c.ranges[i], o.ranges[i], t_us);
    post_to_router(f);
    // the autopilot's simulator interface takes DISTANCE_SENSOR too (PX4 collision prevention)
    if (link_ && link_->carries_mavlink()) send_to_autopilot(f);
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
      post_to_router(world_messages_.status_text(mavlink::MAV_SEVERITY_INFO, area_texts_[in ? 1 : 0][i].c_str()));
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
    note_reaction_applied(now_ns());
    vehicle_->step(held_, remote_->wrench());
    const TimeNs t0 = now_ns();
    const sim::RigidBodyState& st = vehicle_->truth().state;
    // lockstep waits for the world's answer to this pose: no wall-clock dependence
    remote_->exchange(vehicle_->time_ns(), st, options_.sync == SyncMode::kLockstep);
    if (remote_->lost() != remote_lost_) {
      remote_lost_ = remote_->lost();
      if (remote_lost_)
        log("world lost: no reaction for %d steps; stepping on without contacts, asking for the vehicle again "
            "every second (sim t=%.3f s)",
            RemoteWorldLink::kLostAfterTimeouts, ns_to_s(vehicle_->time_ns()));
      else
        log("world back: the vehicle's channel answers again (sim t=%.3f s)", ns_to_s(vehicle_->time_ns()));
    }
    if (remote_->contacts() > 0) ++stats_.contact_steps;
    for (int i = 0; i < remote_->event_count(); ++i) note_collision(remote_->event(i));
    if (remote_->sensors_updated()) emit_world_outputs(remote_sensors_, remote_->sensors());
    const TimeNs dt_world = now_ns() - t0;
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
    note_reaction_applied(now_ns());
    vehicle_->step(held_, w);
    const TimeNs t0 = now_ns();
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
    const TimeNs dt_world = now_ns() - t0;
    stats_.world_ns += static_cast<std::uint64_t>(dt_world);
    exchange_world_ns_ += dt_world;
    if (camera_mavlink_ && config_.link.route_mavlink)
      camera_mavlink_->tick(vehicle_->time_ns(), [&](const mavlink::Frame& hb) { post_to_router(hb); });
    if (cameras_ && cameras_->any(camera_index_)) step_cameras(st);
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

void VehicleSession::attach_cameras(CameraService* service, std::size_t index) {
  cameras_ = service;
  camera_index_ = index;
  // STORAGE_INFORMATION / CAMERA_CAPTURE_STATUS: the capture directory's file system
  // (asked for by a ground station now and then, not at every step)
  auto storage = [](const std::string& dir) {
    CameraMavlink::Storage s;
    struct statvfs fs {};
    std::error_code ec;
    std::filesystem::path p = std::filesystem::absolute(dir, ec);
    while (!p.empty() && !std::filesystem::exists(p, ec) && p != p.parent_path()) p = p.parent_path();
    if (statvfs(p.c_str(), &fs) != 0) return s;
    const double mib = static_cast<double>(fs.f_frsize) / (1024.0 * 1024.0);
    s.total_mib = static_cast<double>(fs.f_blocks) * mib;
    s.free_mib = static_cast<double>(fs.f_bavail) * mib;
    s.used_mib = s.total_mib - static_cast<double>(fs.f_bfree) * mib;
    return s;
  };
  camera_mavlink_ =
      std::make_unique<CameraMavlink>(static_cast<std::uint8_t>(config_.sysid), service->cameras(index), storage);
  camera_control_.assign(service->cameras(index).size(), CameraControl{});
}

void VehicleSession::step_cameras(const sim::RigidBodyState& st) {
  const TimeNs t = vehicle_->time_ns();
  const std::uint64_t step = vehicle_->step_index();
  const std::vector<render::CameraConfig>& cams = cameras_->cameras(camera_index_);
  const double heading_deg = euler_from_quat(st.q_ned_body).yaw_rad * 180.0 / M_PI;
  const Vec3* gimbals = camera_mavlink_->gimbal_step(t, 1.0 / vehicle_->sim_rate_hz(), heading_deg);
  for (std::size_t i = 0; i < cams.size(); ++i) {
    CameraControl& k = camera_control_[i];
    k.gimbal_rpy_deg = gimbals[i];
    k.video = camera_mavlink_->video_streaming(i);
    k.capture_index = cameras_->due(camera_index_, i, step) ? camera_mavlink_->take_capture(i, t) : -1;
    if (k.capture_index >= 0) {
      const Vec3 p = render::camera_position_ned(cams[i], st.p_ned_m, st.q_ned_body);
      k.capture_where = vehicle_->environment().geodesy().geodetic_from_ned(p);
      k.capture_rel_alt_m = -p.z();
    }
  }
  cameras_->on_step(camera_index_, step, t, st, options_.sync == SyncMode::kLockstep, camera_control_.data());
  // images written (at once in lockstep, a little later in real time): announced to the ground stations
  CapturedImage image;
  while (cameras_->pop_captured(camera_index_, image))
    camera_mavlink_->captured(image, [&](const mavlink::Frame& m) {
      if (config_.link.route_mavlink) post_to_router(m);
    });
}

void VehicleSession::send_to_autopilot(const mavlink::Frame& f) {
  if (link_cut_now()) {
    ++stats_.cut_frames;
    return;
  }
  if (!link_->send_mavlink(f)) ++stats_.send_failures;
}

void VehicleSession::drain_from_router() {
  // priority lane: router traffic may fill only part of the link's queue, so
  // HIL frames (sensors) always find room; the rest waits in the QueueLink
  constexpr std::size_t kRouterBacklogFrames = 32;
  // a cut link: frames wait in the QueueLink until it is back
  const bool cut = link_cut_now();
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
    // a link without MAVLink (ArduPilot's JSON) drops them
    if (link_) link_->send_mavlink(*f);
    router_link_.pop_outgoing();
    ++stats_.from_router;
  }
}

}  // namespace hilsim::runtime
