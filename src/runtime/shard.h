#pragma once
// Shard: one thread that owns a set of vehicle sessions and their links on
// its own epoll reactor (paper Fig. 8; the sharded executor of BRIEF §2).
// With the "threads" executor every vehicle gets its own shard (a thread
// per vehicle, at the sim priority); with "sharded", a few shards each own
// many vehicles, so 100+ vehicles run on 2 cores.
//
// Event shards (lockstep, board-driven): the thread waits in epoll; an
// actuator message is parsed and triggers the step and the sensor reply on
// the same thread — no hand-off between an inflow and a sim thread, which
// is where latency would come from. Optionally the thread busy-polls
// instead of blocking (lowest latency, one core per shard). When every
// session is held by a lockstep speed cap, the thread sleeps to the first
// one's mark instead (see VehicleSession::quiet_until_ns).
// Periodic shards (simulator-driven): an absolute-time loop
// (clock_nanosleep TIMER_ABSTIME to shortly before the deadline, then a
// short spin) ticks each vehicle at its exchange period and serves its
// link's input between ticks (actuators are held: zero-order hold).
//
// Thread safety: start/request_stop/join/notify from the owner (main or
// ground-station) thread; everything else runs on the shard's thread.

#include <atomic>
#include <exception>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "io/event_notifier.h"
#include "io/reactor.h"
#include "runtime/vehicle_session.h"

namespace hilsim::runtime {

struct ShardOptions {
  std::string name = "shard";
  bool realtime = true;
  int cpu = -1;
  // shares `cpu` with a lockstep autopilot process: runs at ThreadRole::kSimColocated
  bool colocated = false;
  bool busy_poll = false;  // event shards: spin instead of blocking in epoll
  TimeNs spin_ns = 100 * kNsPerUs;  // periodic shards: spin this long before each deadline
};

class Shard {
 public:
  // binds every session's link on this shard's reactor now (errors surface here)
  Shard(ShardOptions options, std::vector<VehicleSession*> sessions);
  ~Shard();
  Shard(const Shard&) = delete;
  Shard& operator=(const Shard&) = delete;

  // periodic shards: the common time the ticks count from (before start(); 0: the thread's start)
  void set_epoch_ns(TimeNs epoch) { epoch_ns_ = epoch; }
  void start();
  void request_stop();
  void join();
  // the router queued frames for one of this shard's vehicles
  void notify_outgoing() { notifier_->notify(); }

  bool all_finished() const;
  const std::vector<VehicleSession*>& sessions() const { return sessions_; }
  const ShardOptions& options() const { return options_; }
  // periodic shards: how late the ticks were (ns), for the summary
  double mean_lateness_us() const;
  double max_lateness_us() const;
  std::uint64_t overruns() const { return overruns_.load(); }
  // event shards: sleeps taken because every session was held by its speed cap
  std::uint64_t quiet_sleeps() const { return quiet_sleeps_.load(std::memory_order_relaxed); }
  // the thread runs at SCHED_FIFO (set once it started)
  bool fifo() const { return fifo_.load(); }
  // the one CPU the thread may run on, read back from the kernel once it
  // started (ShardOptions::cpu); -1 when it may run on several
  int pinned_cpu() const { return pinned_cpu_.load(); }
  // the SCHED_FIFO priority its thread runs at (0: normal scheduling or not started)
  int priority() const { return priority_.load(); }

 private:
  void run();
  void run_periodic();
  void run_paced();
  TimeNs quiet_until_ns() const;

  ShardOptions options_;
  std::vector<VehicleSession*> sessions_;
  io::Reactor reactor_;
  std::unique_ptr<io::EventNotifier> notifier_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  bool periodic_ = false;
  TimeNs epoch_ns_ = 0;
  std::atomic<std::uint64_t> overruns_{0};
  std::atomic<std::int64_t> lateness_sum_ns_{0}, lateness_max_ns_{0};
  std::atomic<std::uint64_t> ticks_{0};
  std::atomic<std::uint64_t> quiet_sleeps_{0};
  std::atomic<bool> fifo_{false};
  std::atomic<int> pinned_cpu_{-1};
  std::atomic<int> priority_{0};
};

}  // namespace hilsim::runtime
