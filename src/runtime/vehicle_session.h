#pragma once
// VehicleSession: one simulated vehicle joined to its control software.
// It owns the sim::Vehicle, the autopilot link (runtime/autopilot_link.h:
// PX4's MAVLink HIL over TCP/UDP/serial, ArduPilot's JSON physics link) and
// the synchronization with it, and it carries everything else the autopilot
// says to the Data Router through a QueueLink.
//
// Synchronization (paper §4, Fig. 7):
//   lockstep          sensor k out -> wait for the actuator answering k
//                     (same time_usec) -> step -> sensor k+1; the state
//                     machine, its stall watchdog and the speed cap are
//                     runtime/lockstep_clock.h. Before the first answer and
//                     while the autopilot is stalled the vehicle steps on a
//                     timer so neither side deadlocks.
//   board-driven      every actuator message triggers a step and the next
//                     sensor message at once (a HITL board; ArduPilot's
//                     frames, each 1/frame_rate of sim time).
//   simulator-driven  the owner's precise periodic loop ticks the session at
//                     the exchange period; actuators are held between
//                     updates (zero-order hold). A tick is split:
//                     prepare_tick() steps and queues the messages ahead of
//                     the deadline, commit_tick() sends them on it, so the
//                     step's own duration does not move the send.
// One exchange = the sim steps until the IMU produces a sample (sub-steps
// = sim rate / IMU rate), or the time the autopilot asked for; then the
// link sends the exchange in its protocol.
//
// Clock: the reactor's (bind()); nothing reads another.
// Thread safety: everything runs on the thread that owns the reactor given
// to bind(), except the QueueLink's router side (the ground-station thread),
// stats() and view() (atomics, a SeqLock) and control() (atomics).

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "common/mailbox.h"
#include "common/relaxed_counter.h"
#include "common/seqlock.h"
#include "common/spsc_queue.h"
#include "io/reactor.h"
#include "router/queue_link.h"
#include "runtime/autopilot_link.h"
#include "runtime/camera_mavlink.h"
#include "runtime/camera_service.h"
#include "runtime/lockstep_clock.h"
#include "runtime/remote_world.h"
#include "runtime/scenario.h"
#include "runtime/session_control.h"
#include "runtime/synthetic_environment.h"
#include "runtime/timing_log.h"
#include "runtime/world_messages.h"
#include "sim/vehicle.h"
#include "world/contact_reaction.h"
#include "world/world.h"

namespace hilsim::runtime {

struct SessionOptions {
  SyncMode sync = SyncMode::kLockstep;
  double speed = 0;  // lockstep real-time factor cap (0: unlimited)
  double duration_s = 0;  // sim seconds; 0: until stopped
  std::size_t timing_rows = 0;  // timing-log capacity (0: off)
  std::size_t truth_rows = 0;  // truth-track capacity at 50 Hz of sim time (0: off)
  std::uint64_t start_unix_us = 0;  // SYSTEM_TIME base
  bool quiet = false;  // no log lines (tests)
  // called once on the session's thread when it reaches duration_s (the core's
  // wait() wakes on it instead of polling)
  std::function<void()> on_finished;
};

// Counters of one session. The session thread writes them; any thread may
// read them while it runs (relaxed atomics, common/relaxed_counter.h).
struct SessionStats {
  RelaxedCounter exchanges;  // sensor messages sent
  RelaxedCounter actuators;  // actuator commands: HIL_ACTUATOR_CONTROLS, new ArduPilot frames
  RelaxedCounter stale_actuators;  // answers to an older sensor message (applied, no step)
  RelaxedCounter stalls, recoveries, connects, disconnects;
  RelaxedCounter to_router;  // frames handed to the Data Router
  RelaxedCounter from_router;  // frames the router sent to the autopilot
  RelaxedCounter not_routed;  // other MAVLink on a link that is not routed (route_mavlink off)
  RelaxedCounter refused_clients;  // second autopilots turned away from the vehicle's TCP port
  RelaxedCounter send_failures;  // the link refused a sensor frame
  // (what the link itself counts — bad input, repeated frames — is in link()->stats())
  RelaxedCounter period_overruns;  // simulator-driven ticks that came late by > 1 period
  // the in-process world (src/world)
  RelaxedCounter contact_steps;  // steps that ended touching an obstacle
  RelaxedCounter impacts;  // contact episodes begun
  RelaxedCounter broken_rotors;  // rotor discs broken by strikes (preset rotor_strike_breaks_rotor)
  RelaxedCounter world_ns;  // CPU spent in world queries (collide + reaction), ns
  RelaxedCounter lost_events;  // collision events the log queue had no room for
  RelaxedCounter world_messages;  // world sensor and collision MAVLink messages sent
  // faults and controls (runtime/session_control.h)
  RelaxedCounter gps_dropped;  // HIL_GPS not sent while the GPS is lost
  RelaxedCounter cut_frames;  // frames not sent or not read while the link is cut
  RelaxedCounter faults_started;  // scheduled or requested faults that began (runtime/fault_schedule.h)
  RelaxedCounter paused_holds;  // autopilot answers held by a pause
};

class VehicleSession final : private AutopilotLinkListener {
 public:
  VehicleSession(const VehicleConfig& config, std::unique_ptr<sim::Vehicle> vehicle, const SessionOptions& options);
  ~VehicleSession();
  VehicleSession(const VehicleSession&) = delete;
  VehicleSession& operator=(const VehicleSession&) = delete;

  // create the link endpoint on `reactor` (the owning thread's); throws io::IoError naming the vehicle
  void bind(io::Reactor& reactor);
  // leave the reactor before it is destroyed: timers cancelled, the link
  // closed (link() is null after this); the counters and logs stay readable
  void unbind();
  // simulator-driven: step and queue this tick's messages; then send them (on the deadline)
  void prepare_tick();
  void commit_tick();
  // write what the router queued for the autopilot
  void drain_from_router();
  // the cameras after a step: gimbals, captures, frames due (lockstep: rendered before it returns)
  void step_cameras(const sim::RigidBodyState& st);
  void note_refused_clients();
  // lockstep under a speed cap: the wall time before which this session will
  // not exchange, whatever arrives (the cap holds the next exchange till then);
  // 0 when it may have to act on input at any moment. A shard whose sessions
  // are all quiet sleeps to that time and then reads what came, instead of
  // waking once for the autopilot's answer and again for the pacing timer.
  TimeNs quiet_until_ns() const;
  // lockstep under a speed cap may run this far (wall time) ahead of the cap
  // before it waits: at high speed factors one wake-up then serves several
  // exchanges (up to 2 at 8x, 8 at 32x) instead of one each. The cap holds over any
  // window longer than this; a ground station cannot tell a millisecond.
  static constexpr TimeNs kPaceAheadNs = kNsPerMs;

  const std::string& name() const { return config_.name; }
  const VehicleConfig& config() const { return config_; }
  SyncMode sync() const { return options_.sync; }
  // any thread (a relaxed atomic: a status for logs and viewers, not a handshake)
  LinkState state() const { return state_.load(std::memory_order_relaxed); }
  bool finished() const { return finished_.load(std::memory_order_acquire); }
  TimeNs exchange_period_ns() const { return exchange_period_ns_; }
  // simulator-driven: where in the period this vehicle's ticks fall (before start)
  void set_tick_phase_ns(TimeNs phase) { tick_phase_ns_ = phase; }
  TimeNs tick_phase_ns() const { return tick_phase_ns_; }
  const sim::Vehicle& vehicle() const { return *vehicle_; }
  const SessionStats& stats() const { return stats_; }
  const TimingLog& timing() const { return timing_; }
  // after the vehicle's thread stopped: its last timing row is final too
  void finish_logs() { timing_.finish(); }
  const TruthTrack& truth_track() const { return truth_; }
  // collisions with their L_impact (kept while the timing log is on, up to 4096)
  const std::vector<ImpactRecord>& impacts() const { return impacts_; }
  router::QueueLink& router_link() { return router_link_; }
  // commands from other threads (pause, speed, faults), acted on within an exchange
  SessionControl& control() { return control_; }
  const SessionControl& control() const { return control_; }
  // the newest state for viewers (any thread)
  ViewSample view() const { return view_.read(); }
  // the in-process world: this vehicle's view (the Vehicle was built with it as
  // its WorldQuery); contacts are found after every step and their reaction
  // acts over the next one
  // world sensors (if any) sample it on their steps and go out as MAVLink
  // (runtime/world_messages.h) to the router, range beams also to the autopilot
  void attach_world(std::unique_ptr<world::VehicleWorld> view, const sim::CollisionShape& shape,
                    const world::WorldSensorsConfig& sensors = {});
  const world::WorldSensors* world_sensors() const { return world_sensors_.get(); }
  // a world served by hilsim-world: the Vehicle was built with `link` as its
  // WorldQuery; poses go out after every step, in lockstep waiting for the answer
  void attach_remote_world(std::unique_ptr<RemoteWorldLink> link, const world::WorldSensorsConfig& sensors = {});
  const RemoteWorldLink* remote_world() const { return remote_.get(); }
  // cameras: after each step, due cameras get this step's state (lockstep waits for the frames)
  void attach_cameras(CameraService* service, std::size_t index);
  const world::VehicleWorld* world_view() const { return coupling_ ? &coupling_->view() : nullptr; }
  // collision events for the log (read by the controlling thread)
  bool pop_collision_event(world::CollisionEvent& out) { return collision_events_.try_pop(out); }
  // the reaction acting over the next step
  const world::WorldCoupling* world_coupling() const { return coupling_.get(); }
  // synthetic environment: the SE thread reads poses and writes reactions here
  void enable_world() { world_ = true; }
  Mailbox<PoseReport>& pose_out() { return pose_out_; }
  Mailbox<sim::ExternalWrench>& reaction_in() { return reaction_in_; }
  // port the link listens on (after bind; for port 0 in tests)
  std::uint16_t bound_port() const { return link_ ? link_->bound_port() : 0; }
  // the autopilot link (nullptr for `link: none`)
  const AutopilotLink* link() const { return link_.get(); }
  // the shard stops: the link writes what it still holds (a board reading
  // slowly gets the run's last exchange), until deadline_ns at most; owning thread
  void drain_link(TimeNs deadline_ns) {
    if (link_) link_->drain_tx(deadline_ns);
  }

 private:
  // AutopilotLinkListener
  void on_link_up() override;
  void on_link_down() override;
  bool accept_input(TimeNs rx_ns) override;
  void on_actuators(const ActuatorCommand& cmd, TimeNs rx_ns) override;
  void on_autopilot_mavlink(const mavlink::Frame& frame, TimeNs rx_ns) override;
  void on_autopilot_restart() override;
  void link_log(const char* line) override { log("%s", line); }

  TimeNs now_ns() const;
  // step to the next IMU sample (or frame_dt_s of sim time) and send the exchange
  void exchange(double frame_dt_s = 0);
  // a MAVLink frame to the autopilot, unless the link is cut
  void send_to_autopilot(const mavlink::Frame& frame);
  void start_free_running(TimeNs period_ns);
  void stop_free_running();
  void watchdog(TimeNs now_ns);
  void set_state(LinkState s, const char* why);
  void log(const char* fmt, ...) const __attribute__((format(printf, 2, 3)));

  VehicleConfig config_;
  SessionOptions options_;
  std::unique_ptr<sim::Vehicle> vehicle_;
  std::unique_ptr<AutopilotLink> link_;
  router::QueueLink router_link_;
  TimingLog timing_;
  TruthTrack truth_;

  io::Reactor* reactor_ = nullptr;
  io::TimerId free_run_timer_ = io::kNoTimer;
  io::TimerId watchdog_timer_ = io::kNoTimer;
  // standby timers, armed when needed: no timer is created per exchange
  io::TimerId paced_timer_ = io::kNoTimer;  // the speed cap's wait
  io::TimerId pause_timer_ = io::kNoTimer;  // polls a pause for its release
  bool paced_waiting_ = false;

  TimeNs exchange_period_ns_ = 0;
  TimeNs tick_phase_ns_ = 0;
  LockstepClock lockstep_;
  std::atomic<LinkState> state_{LinkState::kWaiting};  // published; the lockstep clock's in lockstep
  sim::ActuatorInput held_;  // zero-order hold of the last command
  std::uint64_t exchange_k_ = 0;
  std::atomic<bool> finished_{false};
  SessionStats stats_;
  // controls (session_control.h): what the session thread has applied so far
  SessionControl control_;
  SeqLock<ViewSample> view_;
  void apply_controls();
  bool link_cut(TimeNs now_ns) const {
    return faults_cut_ || control_.link_cut_until_ns.load(std::memory_order_relaxed) > now_ns;
  }
  // the same, reading the clock only while a timed cut is set
  bool link_cut_now() const {
    return faults_cut_ || (control_.link_cut_until_ns.load(std::memory_order_relaxed) > 0 && link_cut(now_ns()));
  }
  // the scenario's faults and those asked for at run time, on the sim clock
  FaultSchedule faults_;
  bool faults_cut_ = false;  // a scheduled link cut holds
  bool faults_reapply_ = false;  // the model was reset: put its faults back
  // lockstep: step now, or hold the answer while paused (polled every 10 ms)
  void step_or_hold();
  bool held_by_pause() const;
  void publish_view(TimeNs sns_tx_ns);
  bool holding_ = false;
  bool tick_held_ = false;  // between prepare_tick() and commit_tick()
  double applied_speed_ = 0;
  std::uint32_t applied_motors_ = 0;
  std::uint32_t applied_clear_seq_ = 0;
  float applied_noise_ = 1.0f;
  std::uint32_t applied_gust_seq_ = 0;
  TimeNs last_sns_tx_ns_ = 0;
  TimeNs last_act_rx_ns_ = 0;
  TimeNs exchange_t0_ns_ = 0;
  bool paced_exchange_ = false;  // this exchange was held (speed cap, pause) and released
  // synthetic environment (only with a world)
  void step_vehicle();
  bool world_ = false;
  Mailbox<PoseReport> pose_out_;
  Mailbox<sim::ExternalWrench> reaction_in_;
  sim::ExternalWrench external_;
  std::unique_ptr<world::WorldCoupling> coupling_;
  std::unique_ptr<world::WorldSensors> world_sensors_;
  WorldMessages world_messages_;
  std::vector<std::string> sound_names_, area_names_, area_texts_[2];
  TimeNs last_collision_text_ns_ = -1;
  void emit_world_sensors(const sim::RigidBodyState& x);
  void emit_world_outputs(const world::WorldSensorsConfig& c, const world::WorldSensorOutputs& o);
  void note_collision(const world::CollisionEvent& ev);
  std::unique_ptr<RemoteWorldLink> remote_;
  bool remote_lost_ = false;
  CameraService* cameras_ = nullptr;
  std::unique_ptr<CameraMavlink> camera_mavlink_;
  std::vector<CameraControl> camera_control_;  // per camera, refilled at each step
  std::size_t camera_index_ = 0;
  std::vector<int> rotor_of_geom_;  // the collision shape's rotor discs, when strikes break rotors
  TimeNs exchange_world_ns_ = 0;  // world time in the exchange being built
  std::vector<ImpactRecord> impacts_;  // reserved when timing is on
  int pending_impact_ = -1;  // impacts_ index found after the last step, reaction not applied yet
  TimeNs pending_impact_wall_ns_ = 0;
  void record_truth();  // a truth-track sample when one is due
  void note_reaction_applied(TimeNs now_ns);
  world::WorldSensorsConfig remote_sensors_;
  void post_to_router(const mavlink::Frame& f);
  SpscQueue<world::CollisionEvent> collision_events_{256};
};

}  // namespace hilsim::runtime
