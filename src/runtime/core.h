#pragma once
// FrameworkCore: the running `hilsim` — a scenario's vehicles (model,
// environment, sensors, autopilot link), their shards, the ground-station
// thread with the Data Router, and the timing logs. One process serves N
// vehicles (paper §3–4).
//
//   FrameworkCore core(load_scenario("x500.yaml"), RunOptions{});
//   core.start();
//   core.wait();          // until the scenario's duration or request_stop()
//   core.stop();          // joins threads, writes timing logs
//   core.print_summary(stdout);
//
// Thread safety: start/wait/stop/request_stop from one controlling thread;
// request_stop may also be called from a signal-watching thread.

#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "runtime/camera_service.h"
#include "runtime/ground_station.h"
#include "runtime/scenario.h"
#include "runtime/shard.h"
#include "runtime/synthetic_environment.h"
#include "runtime/vehicle_session.h"

namespace hilsim::runtime {

struct RunOptions {
  std::string timing_dir;  // --timing-log DIR: write core_<vehicle>.csv there
  std::optional<double> speed;  // --speed: overrides the scenario's
  std::optional<double> duration_s;
  std::string tlog;  // --tlog FILE
  bool quiet = false;  // no per-vehicle log lines
  std::optional<bool> realtime;
  bool busy_poll = false;  // event shards spin instead of blocking
  // the synthetic world; null: none (no SE thread runs)
  std::shared_ptr<SyntheticEnvironment> world;
  // --observe: endpoints whose MAVLink the router hears (vehicle list, tlog)
  // but never forwards or sends to (router::Link::observe_only)
  std::vector<std::string> observe;
  // vehicles whose autopilot process the caller pins to the CPU the vehicle's
  // thread gets here (vehicle_cpu()). In lockstep the two take turns and never
  // run at once, so one CPU serves both, and each exchange wakes the other
  // side on its own CPU instead of another one's (on this VM that cut the
  // simulator's CPU per exchange by a third and PX4's by three quarters:
  // docs/performance.md). The k-th such thread gets the k-th of the process's
  // allowed CPUs, from the last down (CPU 0 takes most device interrupts).
  std::vector<std::string> colocate;
};

class FrameworkCore {
 public:
  // builds vehicles and binds every link; throws ConfigError / io::IoError naming what failed
  FrameworkCore(const Scenario& scenario, const RunOptions& options);
  ~FrameworkCore();

  void start();
  // until every vehicle reached the duration (if set) or request_stop();
  // on_pass, if given, runs on this thread at every wake-up (4 times a second or more)
  void wait(const std::function<void()>& on_pass = {});
  void request_stop();  // also wakes wait()
  bool stop_requested() const { return stop_requested_.load(); }
  void stop();

  void print_summary(std::FILE* out) const;
  const std::vector<std::unique_ptr<VehicleSession>>& sessions() const { return sessions_; }
  const std::vector<std::unique_ptr<Shard>>& shards() const { return shards_; }
  // the local port of the scenario's i-th router endpoint (ground_stations first, then endpoints):
  // the OS's pick for a `udp-server:HOST:0`; 0 for one without a port of its own
  std::uint16_t endpoint_port(std::size_t i) const { return i < endpoint_ports_.size() ? endpoint_ports_[i] : 0; }
  // the local port of the i-th --observe endpoint (the OS's pick for port 0)
  std::uint16_t observe_port(std::size_t i) const { return i < observe_ports_.size() ? observe_ports_[i] : 0; }
  VehicleSession* session(const std::string& name) const;
  // the CPU a RunOptions::colocate vehicle's thread runs on; -1 for any other
  int vehicle_cpu(const std::string& name) const;
  const Scenario& scenario() const { return scenario_; }
  double wall_seconds() const { return wall_s_; }
  // the in-process world (null without a `world:` section)
  const world::World* world() const { return world_.get(); }
  // the same, for the one thread that drives the driven objects (the web view)
  world::World* mutable_world() { return world_.get(); }
  const CameraService* cameras() const { return cameras_.get(); }
  // log the vehicles' collision events (wait() does this four times a second)
  void drain_collision_events();
  // what the router hears each vehicle say (armed, mode, battery, GPS, texts), in session order
  TelemetryBoard& telemetry() { return *telemetry_; }
  // wall seconds since start() (call after start(), from any thread)
  double elapsed_s() const;
  // SE-thread cycles so far (0 without a world)
  std::uint64_t se_cycles() const { return se_cycles_.load(); }
  // stream the timing and truth rows finished since the last call to their files
  // (the log thread does this four times a second; one thread at a time)
  void pump_logs();

 private:
  // the files of --timing-log that grow while the run goes on
  struct LogStreams {
    std::unique_ptr<CsvRingStream<TimingLog>> core;
    std::unique_ptr<CsvRingStream<TruthTrack>> truth;
  };
  // runs `write`; a failure is counted and printed, the other logs go on
  template <class F>
  void attempt_log(F&& write);
  Scenario scenario_;
  RunOptions options_;
  std::shared_ptr<world::World> world_;  // outlives the sessions' views
  std::unique_ptr<CameraService> cameras_;  // outlives the sessions (a lockstep step may wait on it)
  std::vector<std::unique_ptr<VehicleSession>> sessions_;
  std::vector<std::unique_ptr<Shard>> shards_;
  std::vector<std::pair<std::string, int>> vehicle_cpus_;  // colocated vehicles and their CPU
  std::vector<std::uint16_t> endpoint_ports_;
  std::vector<std::uint16_t> observe_ports_;
  std::unique_ptr<TelemetryBoard> telemetry_;  // outlives gs_
  std::unique_ptr<GroundStation> gs_;
  std::thread se_thread_;
  std::atomic<bool> se_stop_{false};
  std::atomic<std::uint64_t> se_cycles_{0};
  std::atomic<bool> stop_requested_{false};
  bool started_ = false, stopped_ = false;
  TimeNs t_start_ns_ = 0;
  double wall_s_ = 0;
  int log_errors_ = 0;  // timing-log files that could not be written
  std::vector<LogStreams> log_streams_;  // per session (empty without --timing-log)
  std::thread log_thread_;  // streams them (pump_logs) until log_stop_
  std::atomic<bool> log_stop_{false};
  // wait() and the log thread sleep on this; wake_waiter() rouses them (a
  // vehicle finished, a stop asked for) -- no polling at a fixed rate
  void wake_waiter();
  std::mutex wait_mutex_;
  std::condition_variable wait_cv_;
  std::uint64_t wake_seq_ = 0;  // guarded by wait_mutex_
  double build_s_ = 0;  // the constructor: vehicles built, links bound (start-up time)
  double cpu_at_start_s_ = 0, run_cpu_s_ = 0;  // the process's CPU, from start() to stop()
};

// one vehicle as the scenario describes it (model, pose, environment, sensors)
// the scenario's world with its vehicles' bodies (the scenario must have a
// `world:` section); `shapes`, if given, receives each vehicle's collision
// shape in scenario order. Throws ConfigError naming the file and the cause.
std::shared_ptr<world::World> make_world(const Scenario& scenario, std::vector<sim::CollisionShape>* shapes = nullptr);
// (`world`, optional: the vehicle's view of the synthetic world, which must outlive it)
std::unique_ptr<sim::Vehicle> make_vehicle(const Scenario& scenario, const VehicleConfig& vc,
                                           const sim::WorldQuery* world = nullptr);

}  // namespace hilsim::runtime
