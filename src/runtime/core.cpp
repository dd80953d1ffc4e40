#include "runtime/core.h"

#include <sys/resource.h>
#include <sys/stat.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <thread>

#include "io/clock.h"
#include "math/rotation.h"
#include "router/tlog.h"
#include "runtime/realtime.h"
#include "sim/collision_shape.h"
#include "sim/model_preset.h"
#include "sim/sensor_config.h"

namespace hilsim::runtime {

namespace {

// where the scenario puts a vehicle (z = 0: on the ground, which Vehicle finds)
sim::RigidBodyState scenario_pose(const VehicleConfig& vc) {
  sim::RigidBodyState x;
  x.p_ned_m = Vec3(vc.pose.north_m, vc.pose.east_m, vc.pose.down_m);
  x.q_ned_body = quat_from_euler({0, 0, vc.pose.yaw_deg * kDegToRad});
  return x;
}

}  // namespace

std::unique_ptr<sim::Vehicle> make_vehicle(const Scenario& sc, const VehicleConfig& vc, const sim::WorldQuery* world) {
  sim::VehicleSetup setup;
  setup.name = vc.name;
  setup.sim_rate_hz = sc.sim_rate_hz;
  setup.initial = scenario_pose(vc);
  setup.start_on_ground = vc.pose.down_m == 0.0;
  setup.environment = sim::read_environment_config(sc.environment);
  setup.environment.origin = {sc.origin.lat_deg, sc.origin.lon_deg, sc.origin.alt_m};
  // each vehicle feels its own gusts and turbulence, reproducibly
  setup.environment.seed = Rng::derive_seed(sc.seed, 2 * static_cast<std::uint64_t>(vc.instance) + 1);
  ConfigNode sensors = vc.sensors;
  setup.sensors = sim::read_sensor_suite_config(sensors, sc.sim_rate_hz);
  if (!sensors.has("seed")) setup.sensors.seed = Rng::derive_seed(sc.seed, 2 * static_cast<std::uint64_t>(vc.instance));
  const bool imu_rate_given = sensors.has("imu") && sensors["imu"].has("rate_hz");
  // ArduPilot samples the IMU every physics frame
  if (vc.link.kind == LinkKind::kArduPilotJson && !imu_rate_given) setup.sensors.imu.rate_hz = sc.sim_rate_hz;
  // simulator-driven (HITL by default): one IMU sample per tick at link.rate_hz, so sim time keeps wall pace
  const bool hitl = vc.link.kind == LinkKind::kPx4HitlSerial;
  const SyncMode sync = vc.sync.value_or(hitl ? SyncMode::kSimulatorDriven : sc.sync);
  if ((hitl || sync == SyncMode::kSimulatorDriven) && vc.link.kind != LinkKind::kArduPilotJson && !imu_rate_given)
    setup.sensors.imu.rate_hz = vc.link.hitl_rate_hz;
  return std::make_unique<sim::Vehicle>(sim::load_model(vc.model), setup, world);
}

std::shared_ptr<world::World> make_world(const Scenario& sc, std::vector<sim::CollisionShape>* shapes) {
  // one MuJoCo model for the world, every vehicle a body in it
  std::vector<world::VehicleEntry> entries;
  for (const VehicleConfig& vc : sc.vehicles) {
    world::VehicleEntry e;
    try {
      e.shape = sim::load_collision_shape(vc.model);
    } catch (const ConfigError& err) {
      throw ConfigError(sc.file + ": vehicle '" + vc.name + "': " + err.what());
    }
    e.name = vc.name;
    e.initial = scenario_pose(vc);
    if (shapes) shapes->push_back(e.shape);
    entries.push_back(std::move(e));
  }
  try {
    return std::make_shared<world::World>(sc.world, entries);
  } catch (const world::WorldError& e) {
    throw ConfigError(sc.file + ": world: " + e.what());
  }
}

FrameworkCore::FrameworkCore(const Scenario& scenario, const RunOptions& options)
    : scenario_(scenario), options_(options) {
  const TimeNs t_build_ns = io::monotonic_now_ns();
  if (!options_.timing_dir.empty()) {
    // found out now, not after an hour of flying
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::create_directories(options_.timing_dir, ec);
    const fs::path probe = fs::path(options_.timing_dir) / ".hilsim-write-test";
    std::FILE* f = ec ? nullptr : std::fopen(probe.c_str(), "w");
    if (!f || std::fclose(f) != 0)
      throw ConfigError("--timing-log " + options_.timing_dir +
                        ": cannot write there: " + (ec ? ec.message() : std::string(std::strerror(errno))));
    fs::remove(probe, ec);
  }
  SessionOptions so;
  so.speed = options_.speed.value_or(scenario_.speed);
  so.duration_s = options_.duration_s.value_or(scenario_.duration_s);
  so.quiet = options_.quiet;
  so.start_unix_us = router::unix_time_us();
  if (!options_.timing_dir.empty()) {
    // the rings only buffer: the main thread streams them to disk twice a second
    // (pump_logs), so two minutes of rows at the IMU rate are plenty (a stream that
    // falls that far behind drops rows and says so), and a long run or a large
    // fleet costs no more memory than a short one (it used to hold the whole run)
    const double secs = std::min(so.duration_s > 0 ? so.duration_s : 120.0, 120.0);
    so.timing_rows = static_cast<std::size_t>(secs * 1000.0 + 1000.0);
    so.truth_rows = static_cast<std::size_t>(secs * 50.0 + 100.0);
  }
  const bool realtime = options_.realtime.value_or(scenario_.realtime);

  std::vector<sim::CollisionShape> shapes;
  const bool remote_world = scenario_.has_world && !scenario_.world.address.empty();
  if (scenario_.has_world && !remote_world) world_ = make_world(scenario_, &shapes);

  for (const VehicleConfig& vc : scenario_.vehicles) {
    SessionOptions vo = so;
    vo.sync = vc.sync.value_or(scenario_.sync);
    if (vc.link.kind == LinkKind::kPx4HitlSerial && !vc.sync) vo.sync = SyncMode::kSimulatorDriven;
    if (vc.link.kind == LinkKind::kArduPilotJson) vo.sync = SyncMode::kBoardDriven;
    try {
      std::unique_ptr<world::VehicleWorld> view = world_ ? world_->make_view(sessions_.size()) : nullptr;
      std::unique_ptr<RemoteWorldLink> remote;
      if (remote_world) {
        world::proto::CreateVehicle req;
        req.name = vc.name;
        req.model = vc.model;
        req.p_ned_m = scenario_pose(vc).p_ned_m;
        req.q_ned_body = scenario_pose(vc).q_ned_body;
        if (vc.world_sensors.defined()) {
          YAML::Emitter e;
          e << vc.world_sensors.yaml();
          req.world_sensors_yaml = e.c_str();
        }
        try {
          remote = connect_vehicle(scenario_.world.address, req);
        } catch (const std::runtime_error& e) {
          throw ConfigError(scenario_.file + ": vehicle '" + vc.name + "': " + e.what());
        }
      }
      const sim::WorldQuery* query = view ? static_cast<const sim::WorldQuery*>(view.get()) : remote.get();
      vo.on_finished = [this] { wake_waiter(); };
      sessions_.push_back(std::make_unique<VehicleSession>(vc, make_vehicle(scenario_, vc, query), vo));
      if (remote)
        sessions_.back()->attach_remote_world(
            std::move(remote), world::read_world_sensors_config(vc.world_sensors, scenario_.sim_rate_hz));
      if (view) {
        world::WorldSensorsConfig wsc = world::read_world_sensors_config(vc.world_sensors, scenario_.sim_rate_hz);
        if (!vc.world_sensors.has("seed"))
          wsc.seed = Rng::derive_seed(scenario_.seed, 1000 + static_cast<std::uint64_t>(vc.instance));
        sessions_.back()->attach_world(std::move(view), shapes[sessions_.size() - 1], wsc);
      }
    } catch (const ConfigError& e) {
      throw ConfigError(scenario_.file + ": vehicle '" + vc.name + "': " + e.what());
    } catch (const std::invalid_argument& e) {
      throw ConfigError(scenario_.file + ": vehicle '" + vc.name + "': " + e.what());
    }
  }

  // cameras: one render thread for them all (in-process world only)
  bool any_camera = false;
  for (const VehicleConfig& vc : scenario_.vehicles) any_camera = any_camera || !vc.cameras.empty();
  if (any_camera) {
    if (!world_) throw ConfigError(scenario_.file + ": cameras need the world in-process (world: {file: ...})");
    std::vector<std::vector<render::CameraConfig>> cams;
    std::vector<std::string> names;
    for (const VehicleConfig& vc : scenario_.vehicles) {
      cams.push_back(vc.cameras);
      names.push_back(vc.name);
    }
    try {
      // with a timing log, every frame's times (the run's length at the fastest camera's rate)
      double fastest_hz = 0;
      for (const auto& list : cams)
        for (const auto& c : list) fastest_hz = std::max(fastest_hz, c.rate_hz);
      const std::size_t rows = options_.timing_dir.empty()
                                   ? 0
                                   : static_cast<std::size_t>(std::min(
                                         1.0e6, (so.duration_s > 0 ? so.duration_s : 600.0) * fastest_hz + 100.0));
      cameras_ = std::make_unique<CameraService>(*world_, cams, names, scenario_.sim_rate_hz, rows);
    } catch (const std::exception& e) {
      throw ConfigError(scenario_.file + ": " + e.what());
    }
    for (std::size_t i = 0; i < sessions_.size(); ++i) sessions_[i]->attach_cameras(cameras_.get(), i);
  }

  if (scenario_.spread_ticks) {
    // vehicle k of n simulator-driven vehicles ticks at k/n of its period
    std::vector<VehicleSession*> driven;
    for (auto& s : sessions_)
      if (s->sync() == SyncMode::kSimulatorDriven) driven.push_back(s.get());
    for (std::size_t k = 0; k < driven.size(); ++k)
      driven[k]->set_tick_phase_ns(driven[k]->exchange_period_ns() * static_cast<TimeNs>(k) /
                                   static_cast<TimeNs>(driven.size()));
  }

  // shards: one per vehicle (threads) or a few each owning many (sharded);
  // simulator-driven and event-driven vehicles never share a shard
  std::vector<std::vector<VehicleSession*>> groups;
  if (scenario_.executor == ExecutorKind::kThreads) {
    for (auto& s : sessions_) groups.push_back({s.get()});
  } else {
    const int n = std::max(1, scenario_.shards);
    std::vector<std::vector<VehicleSession*>> periodic(static_cast<std::size_t>(n)),
        events(static_cast<std::size_t>(n));
    std::size_t ip = 0, ie = 0;
    for (auto& s : sessions_) {
      if (s->sync() == SyncMode::kSimulatorDriven)
        periodic[ip++ % periodic.size()].push_back(s.get());
      else
        events[ie++ % events.size()].push_back(s.get());
    }
    for (auto* set : {&periodic, &events})
      for (auto& g : *set)
        if (!g.empty()) groups.push_back(std::move(g));
  }
  for (const std::string& name : options_.colocate)
    if (session(name) == nullptr) throw ConfigError("colocate: no vehicle named '" + name + "' in the scenario");
  const std::vector<int> cpus = allowed_cpus();
  std::size_t colocated = 0;
  for (std::size_t i = 0; i < groups.size(); ++i) {
    ShardOptions o;
    for (const VehicleSession* v : groups[i]) {
      if (cpus.empty() ||
          std::find(options_.colocate.begin(), options_.colocate.end(), v->name()) == options_.colocate.end())
        continue;
      if (o.cpu < 0) o.cpu = cpus[cpus.size() - 1 - colocated++ % cpus.size()];
      vehicle_cpus_.emplace_back(v->name(), o.cpu);
      o.colocated = true;
    }
    o.name =
        scenario_.executor == ExecutorKind::kThreads ? "sim-" + groups[i][0]->name() : "shard-" + std::to_string(i);
    o.realtime = realtime;
    o.busy_poll = options_.busy_poll;
    o.spin_ns = static_cast<TimeNs>(scenario_.spin_us * 1e3);
    shards_.push_back(std::make_unique<Shard>(o, groups[i]));
  }

  GroundStationOptions go;
  go.realtime = realtime;
  go.tlog = options_.tlog;
  gs_ = std::make_unique<GroundStation>(go);
  std::vector<int> sysids;
  for (const auto& s : sessions_) sysids.push_back(s->config().sysid);
  telemetry_ = std::make_unique<TelemetryBoard>(sysids);
  gs_->set_telemetry_board(telemetry_.get());
  auto attach = [&](const RouterEndpointConfig& e, router::AttachOptions a) {
    a.impair_in = e.impair.in;
    a.impair_out = e.impair.out;
    a.signing = e.signing;
    if (!options_.quiet && (a.impair_in.any() || a.impair_out.any()))
      std::fprintf(stderr, "hilsim: endpoint %s impaired: in %s; out %s\n", e.spec.c_str(),
                   a.impair_in.describe().c_str(), a.impair_out.describe().c_str());
    return gs_->add_endpoint(e.spec, a);
  };
  for (const RouterEndpointConfig& e : scenario_.ground_stations) endpoint_ports_.push_back(attach(e, {}));
  for (const RouterEndpointConfig& e : scenario_.endpoints) endpoint_ports_.push_back(attach(e, {}));
  for (const std::string& spec : options_.observe) {
    router::AttachOptions a;
    a.observe_only = true;
    observe_ports_.push_back(gs_->add_endpoint(spec, a));
  }
  for (auto& shard : shards_)
    for (VehicleSession* s : shard->sessions()) {
      // PX4 SITL serves its own MAVLink: the router stays out of its way;
      // an engine-only vehicle past system id 255 has no MAVLink identity
      if (!s->config().link.route_mavlink || s->config().sysid == 0) continue;
      // an autopilot hears ground stations and companions, not the other
      // vehicles' telemetry (as each PX4 instance's own links)
      for (const auto& other : sessions_)
        if (other.get() != s && other->config().sysid != s->config().sysid)
          s->router_link().out_filter.block_source(static_cast<std::uint8_t>(other->config().sysid));
      gs_->add_vehicle(s->router_link(), *shard);
      if (!s->config().companion.empty() && s->config().companion != "none") {
        // a companion hears its own vehicle only, as PX4's offboard link
        router::AttachOptions a;
        a.out_filter.allow_source(static_cast<std::uint8_t>(s->config().sysid));
        attach({s->config().companion, s->config().companion_impair, s->config().companion_signing}, a);
      }
    }
  build_s_ = ns_to_s(io::monotonic_now_ns() - t_build_ns);
}

FrameworkCore::~FrameworkCore() { stop(); }

double FrameworkCore::elapsed_s() const { return ns_to_s(io::monotonic_now_ns() - t_start_ns_); }

namespace {

double process_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

void sleep_until(TimeNs t_ns) {
  timespec ts{static_cast<time_t>(t_ns / kNsPerS), static_cast<long>(t_ns % kNsPerS)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {}
}

}  // namespace

int FrameworkCore::vehicle_cpu(const std::string& name) const {
  for (const auto& [vehicle, cpu] : vehicle_cpus_)
    if (vehicle == name) return cpu;
  return -1;
}

VehicleSession* FrameworkCore::session(const std::string& name) const {
  for (const auto& s : sessions_)
    if (s->name() == name) return s.get();
  return nullptr;
}

void FrameworkCore::start() {
  t_start_ns_ = io::monotonic_now_ns();
  cpu_at_start_s_ = process_cpu_s();
  if (options_.world) {
    // the SE thread: poses out, reactions in, through latest-value mailboxes
    for (std::size_t i = 0; i < sessions_.size(); ++i) {
      sessions_[i]->enable_world();
      options_.world->add_vehicle(i, sessions_[i]->name(), sessions_[i]->config().model);
    }
    const bool realtime = options_.realtime.value_or(scenario_.realtime);
    se_thread_ = std::thread([this, realtime] {
      configure_current_thread(ThreadRole::kSyntheticEnvironment, "hilsim-se", realtime);
      const TimeNs period = options_.world->period_ns();
      TimeNs next = io::monotonic_now_ns() + period;
      PoseReport pose;
      while (!se_stop_.load(std::memory_order_acquire)) {
        sleep_until(next);
        next += period;
        for (std::size_t i = 0; i < sessions_.size(); ++i)
          if (sessions_[i]->pose_out().read(pose)) sessions_[i]->reaction_in().write(options_.world->exchange(i, pose));
        se_cycles_.fetch_add(1, std::memory_order_relaxed);
      }
    });
  }
  if (!options_.timing_dir.empty()) {
    // the timing and truth logs grow on disk while the run goes on: a run that is
    // killed or crashes keeps them up to its last half second
    for (auto& s : sessions_) {
      LogStreams& ls = log_streams_.emplace_back();
      attempt_log([&] {
        ls.core = std::make_unique<CsvRingStream<TimingLog>>(s->timing(),
                                                             options_.timing_dir + "/core_" + s->name() + ".csv");
      });
      attempt_log([&] {
        ls.truth = std::make_unique<CsvRingStream<TruthTrack>>(s->truth_track(),
                                                               options_.timing_dir + "/truth_" + s->name() + ".csv");
      });
    }
    // its own thread, above every normally scheduled process: on a machine full
    // of autopilots (100 here on 2 cores) the main thread got too little CPU to
    // format 30,000 rows a second, fell a ring behind and dropped truth rows
    const bool realtime = options_.realtime.value_or(scenario_.realtime);
    log_thread_ = std::thread([this, realtime] {
      configure_current_thread(ThreadRole::kLog, "hilsim-log", realtime);
      // four times a second; stop() wakes it at once
      std::unique_lock<std::mutex> lock(wait_mutex_);
      while (!log_stop_.load(std::memory_order_acquire)) {
        wait_cv_.wait_for(lock, std::chrono::milliseconds(250));
        if (log_stop_.load(std::memory_order_acquire)) break;
        lock.unlock();
        pump_logs();
        lock.lock();
      }
    });
  }
  gs_->start();
  // periodic shards tick from one epoch, a little ahead so every thread is up by then
  const TimeNs epoch = io::monotonic_now_ns() + 20 * kNsPerMs;
  for (auto& s : shards_) s->set_epoch_ns(epoch);
  for (auto& s : shards_) s->start();
  started_ = true;
}

template <class F>
void FrameworkCore::attempt_log(F&& write) {
  try {
    write();
  } catch (const std::exception& e) {
    ++log_errors_;
    std::fprintf(stderr, "hilsim: %s; the other logs are still written\n", e.what());
  }
}

void FrameworkCore::pump_logs() {
  // a stream whose file failed (a full disk) has closed it and says so once; the others go on
  for (LogStreams& ls : log_streams_) {
    if (ls.core && ls.core->open()) attempt_log([&] { ls.core->pump(); });
    if (ls.truth && ls.truth->open()) attempt_log([&] { ls.truth->pump(); });
  }
}

void FrameworkCore::drain_collision_events() {
  world::CollisionEvent ev;
  for (const auto& s : sessions_) {
    while (s->pop_collision_event(ev)) {
      if (options_.quiet) continue;
      const std::string what = ev.obstacle[0] != 0 ? std::string(ev.obstacle.data())
                               : world_            ? world_->geom_label(ev.obstacle_geom)
                                                   : std::string("?");
      if (ev.broken_rotor >= 0)
        std::fprintf(stderr, "hilsim: [%s] collision: rotor %d broken by '%s' at sim t=%.3f s\n", s->name().c_str(),
                     ev.broken_rotor + 1, what.c_str(), ns_to_s(ev.sim_time_ns));
      else if (ev.begin)
        std::fprintf(stderr,
                     "hilsim: [%s] collision: hit '%s' at sim t=%.3f s, %.2f m/s, normal NED (%.2f, %.2f, %.2f)\n",
                     s->name().c_str(), what.c_str(), ns_to_s(ev.sim_time_ns), ev.approach_speed_m_s, ev.normal_ned.x(),
                     ev.normal_ned.y(), ev.normal_ned.z());
      else
        std::fprintf(stderr, "hilsim: [%s] collision: clear of '%s' at sim t=%.3f s, impulse %.3f N s\n",
                     s->name().c_str(), what.c_str(), ns_to_s(ev.sim_time_ns), ev.impulse_n_s);
    }
  }
}

void FrameworkCore::request_stop() {
  stop_requested_.store(true);
  wake_waiter();
}

void FrameworkCore::wake_waiter() {
  {
    std::lock_guard<std::mutex> lock(wait_mutex_);
    ++wake_seq_;
  }
  wait_cv_.notify_all();
}

void FrameworkCore::wait(const std::function<void()>& on_pass) {
  const bool timed = options_.duration_s.value_or(scenario_.duration_s) > 0;
  std::unique_lock<std::mutex> lock(wait_mutex_);
  std::uint64_t seen = wake_seq_;
  while (!stop_requested()) {
    lock.unlock();
    drain_collision_events();
    if (on_pass) on_pass();
    bool all = timed;
    for (auto& s : shards_) all = all && s->all_finished();
    lock.lock();
    if (all) break;
    // woken when a vehicle finishes or a stop is asked for; otherwise four
    // times a second for the collision prints (on a real-time run this
    // thread's wake-ups were a twentieth of the simulator's CPU at 20 a second)
    wait_cv_.wait_for(lock, std::chrono::milliseconds(250), [&] { return wake_seq_ != seen || stop_requested(); });
    seen = wake_seq_;
  }
}

void FrameworkCore::stop() {
  if (!started_ || stopped_) return;
  stopped_ = true;
  for (auto& s : shards_) s->request_stop();
  for (auto& s : shards_) s->join();
  se_stop_.store(true);
  if (se_thread_.joinable()) se_thread_.join();
  drain_collision_events();
  gs_->request_stop();
  gs_->join();
  log_stop_.store(true, std::memory_order_release);
  wake_waiter();
  if (log_thread_.joinable()) log_thread_.join();  // the rest is written below, on this thread
  wall_s_ = ns_to_s(io::monotonic_now_ns() - t_start_ns_);
  run_cpu_s_ = process_cpu_s() - cpu_at_start_s_;
  if (!options_.timing_dir.empty()) {
    // one file that cannot be written (a full disk) does not cost the others
    for (std::size_t i = 0; i < sessions_.size(); ++i) {
      VehicleSession& s = *sessions_[i];
      s.finish_logs();  // its thread has stopped
      if (i < log_streams_.size()) {
        LogStreams& ls = log_streams_[i];
        if (ls.core && ls.core->open()) attempt_log([&] { ls.core->close(); });
        if (ls.truth && ls.truth->open()) attempt_log([&] { ls.truth->close(); });
        const std::uint64_t lost = (ls.core ? ls.core->lost() : 0) + (ls.truth ? ls.truth->lost() : 0);
        if (lost > 0)
          std::fprintf(stderr, "hilsim: [%s] %llu timing/truth rows dropped: the log stream fell a whole ring behind\n",
                       s.name().c_str(), static_cast<unsigned long long>(lost));
      }
      if (scenario_.has_world)
        attempt_log([&] { write_impacts_csv(options_.timing_dir + "/impacts_" + s.name() + ".csv", s.impacts()); });
    }
    log_streams_.clear();
    if (cameras_) attempt_log([&] { cameras_->write_timing_csv(options_.timing_dir); });
  }
}

void FrameworkCore::print_summary(std::FILE* out) const {
  std::fprintf(out, "hilsim: scenario '%s': %zu vehicle(s), %zu thread(s) + ground station, %.2f s wall\n",
               scenario_.name.c_str(), sessions_.size(), shards_.size(), wall_s_);
  std::fprintf(out, "  %-12s %-16s %-10s %10s %9s %8s %7s %7s %9s %9s\n", "vehicle", "sync", "state", "exchanges",
               "sim s", "speed x", "stalls", "stale", "to GS", "from GS");
  for (const auto& s : sessions_) {
    const SessionStats& st = s->stats();
    const double sim_s = ns_to_s(s->vehicle().time_ns());
    std::fprintf(out, "  %-12s %-16s %-10s %10llu %9.2f %8.1f %7llu %7llu %9llu %9llu\n", s->name().c_str(),
                 to_string(s->sync()), to_string(s->state()), static_cast<unsigned long long>(st.exchanges), sim_s,
                 wall_s_ > 0 ? sim_s / wall_s_ : 0.0, static_cast<unsigned long long>(st.stalls),
                 static_cast<unsigned long long>(st.stale_actuators), static_cast<unsigned long long>(st.to_router),
                 static_cast<unsigned long long>(st.from_router));
  }
  // what the run cost: a user sizing a machine reads this line
  double vehicle_sim_s = 0;
  for (const auto& s : sessions_) vehicle_sim_s += ns_to_s(s->vehicle().time_ns());
  const double vehicles = static_cast<double>(sessions_.size());
  std::fprintf(out,
               "  resources: start-up %.2f s (vehicles built, links bound), CPU %.2f s in the run = %.1f %% of a "
               "core, %.3f ms per vehicle per simulated second; peak memory %.0f MiB (%.0f KiB / vehicle)\n",
               build_s_, run_cpu_s_, wall_s_ > 0 ? 100.0 * run_cpu_s_ / wall_s_ : 0.0,
               vehicle_sim_s > 0 ? 1e3 * run_cpu_s_ / vehicle_sim_s : 0.0, peak_rss_mib(),
               vehicles > 0 ? peak_rss_mib() * 1024.0 / vehicles : 0.0);
  for (const auto& s : sessions_) {
    // an impaired autopilot link: what the impairment did, each way
    const std::string lines = s->link() ? s->link()->impairment_summary() : std::string();
    for (std::size_t at = 0; at < lines.size();) {
      const std::size_t end = lines.find('\n', at);
      std::fprintf(out, "  %-12s autopilot link %s\n", s->name().c_str(), lines.substr(at, end - at).c_str());
      at = end == std::string::npos ? lines.size() : end + 1;
    }
  }
  if (gs_) {
    // every router endpoint: what came in (and was refused), what went out, what a lossy link did
    const std::string eps = gs_->format_endpoint_stats();
    if (!eps.empty()) std::fprintf(out, "  router endpoints:\n%s", eps.c_str());
  }
  if (cameras_) {
    std::fprintf(out, "  cameras (rendered by %s):\n", cameras_->gl_renderer().c_str());
    for (std::size_t v = 0; v < sessions_.size(); ++v)
      for (std::size_t c = 0; c < cameras_->cameras(v).size(); ++c) {
        const render::CameraConfig& cc = cameras_->cameras(v)[c];
        const CameraStats& cs = cameras_->stats(v, c);
        const double n = static_cast<double>(cs.frames);
        std::fprintf(out,
                     "  %-12s %-8s %dx%d %.0f Hz: %llu frames (%.1f/s wall), %llu dropped, render %.1f ms mean, "
                     "latency %.1f ms mean %.1f max\n",
                     sessions_[v]->name().c_str(), cc.name.c_str(), cc.width, cc.height, cc.rate_hz,
                     static_cast<unsigned long long>(cs.frames), wall_s_ > 0 ? n / wall_s_ : 0.0,
                     static_cast<unsigned long long>(cs.dropped),
                     n > 0 ? static_cast<double>(cs.render_ns_total) / n / 1e6 : 0.0,
                     n > 0 ? static_cast<double>(cs.latency_ns_total) / n / 1e6 : 0.0,
                     static_cast<double>(cs.latency_ns_max) / 1e6);
        if (cs.images > 0 || cs.image_failures > 0)
          std::fprintf(out, "  %-12s %-8s %llu images in %s, %llu failed\n", "", cc.name.c_str(),
                       static_cast<unsigned long long>(cs.images), cc.capture_dir.c_str(),
                       static_cast<unsigned long long>(cs.image_failures));
      }
  }
  if (scenario_.has_world) {
    if (world_)
      std::fprintf(out, "  world: %s, %zu obstacle geoms, %zu objects\n",
                   scenario_.world.file.empty() ? "flat floor" : scenario_.world.file.c_str(), world_->obstacle_count(),
                   world_->object_count());
    else
      std::fprintf(out, "  world: hilsim-world at %s\n", scenario_.world.address.c_str());
    for (const auto& s : sessions_) {
      const SessionStats& st = s->stats();
      const double steps = static_cast<double>(s->vehicle().step_index());
      std::fprintf(out, "  %-12s impacts %llu, steps in contact %llu, world %.2f us/step", s->name().c_str(),
                   static_cast<unsigned long long>(st.impacts), static_cast<unsigned long long>(st.contact_steps),
                   steps > 0 ? static_cast<double>(st.world_ns) / steps / 1000.0 : 0.0);
      if (const RemoteWorldLink* r = s->remote_world()) {
        const RemoteWorldStats& rs = r->stats();
        const double n = static_cast<double>(rs.reactions);
        std::fprintf(out, " (round trip %.1f us, server %.2f us, %llu timeouts, %llu rejected, lost %llu, back %llu)",
                     n > 0 ? static_cast<double>(rs.round_trip_ns_total) / n / 1000.0 : 0.0,
                     n > 0 ? static_cast<double>(rs.server_ns_total) / n / 1000.0 : 0.0,
                     static_cast<unsigned long long>(rs.timeouts), static_cast<unsigned long long>(rs.rejected),
                     static_cast<unsigned long long>(rs.lost), static_cast<unsigned long long>(rs.reconnects));
      }
      std::fprintf(out, "\n");
    }
  }
  for (const auto& sh : shards_)
    if (sh->mean_lateness_us() > 0 || sh->overruns() > 0)
      std::fprintf(out, "  %s: tick lateness mean %.1f us, max %.1f us, overruns %llu\n", sh->options().name.c_str(),
                   sh->mean_lateness_us(), sh->max_lateness_us(), static_cast<unsigned long long>(sh->overruns()));
}

}  // namespace hilsim::runtime
