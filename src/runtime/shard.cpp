#include "runtime/shard.h"

#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <algorithm>
#include <cstdio>

#include "io/clock.h"
#include "runtime/realtime.h"

namespace hilsim::runtime {
namespace {

void sleep_until_ns(TimeNs t_ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t_ns / kNsPerS);
  ts.tv_nsec = static_cast<long>(t_ns % kNsPerS);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {}
}

// shorter quiet spans are not slept (the session runs that far ahead of its
// cap: the answer is read at once); longer ones are slept in pieces (stop requests)
constexpr TimeNs kMinQuietSleepNs = VehicleSession::kPaceAheadNs;
constexpr TimeNs kMaxQuietSleepNs = 50 * kNsPerMs;
// how long a stopping shard waits for its links to take what they still queue
constexpr TimeNs kStopDrainNs = 100 * kNsPerMs;

}  // namespace

Shard::Shard(ShardOptions options, std::vector<VehicleSession*> sessions)
    : options_(std::move(options)), sessions_(std::move(sessions)) {
  for (VehicleSession* s : sessions_) {
    s->bind(reactor_);
    if (s->sync() == SyncMode::kSimulatorDriven) periodic_ = true;
  }
  notifier_ = std::make_unique<io::EventNotifier>(reactor_, [this] {
    for (VehicleSession* s : sessions_) s->drain_from_router();
  });
}

Shard::~Shard() {
  request_stop();
  join();
  // the sessions outlive this shard (the core owns them): their timers and
  // endpoints leave this reactor while it still exists
  for (VehicleSession* s : sessions_) s->unbind();
}

void Shard::start() {
  thread_ = std::thread([this] { run(); });
}

void Shard::request_stop() {
  stop_.store(true, std::memory_order_release);
  reactor_.stop();
}

void Shard::join() {
  if (thread_.joinable()) thread_.join();
}

bool Shard::all_finished() const {
  return std::all_of(sessions_.begin(), sessions_.end(), [](const VehicleSession* s) { return s->finished(); });
}

double Shard::mean_lateness_us() const {
  const auto n = ticks_.load();
  return n ? static_cast<double>(lateness_sum_ns_.load()) / static_cast<double>(n) / 1e3 : 0.0;
}
double Shard::max_lateness_us() const { return static_cast<double>(lateness_max_ns_.load()) / 1e3; }

void Shard::run() {
  // a busy-polling shard never sleeps: normal scheduling (realtime.h says why)
  const bool spins = !periodic_ && options_.busy_poll;
  const ThreadRole role = options_.colocated ? ThreadRole::kSimColocated : ThreadRole::kSim;
  fifo_.store(configure_current_thread(role, options_.name, options_.realtime, options_.cpu, !spins).fifo);
  // read back before pinned_cpu_, which tests wait for
  int policy = 0;
  sched_param sp{};
  if (pthread_getschedparam(pthread_self(), &policy, &sp) == 0 && policy == SCHED_FIFO)
    priority_.store(sp.sched_priority);
  if (const std::vector<int> cpus = allowed_cpus(); cpus.size() == 1) pinned_cpu_.store(cpus[0]);
  if (periodic_) {
    run_periodic();
  } else if (options_.busy_poll) {
    while (!stop_.load(std::memory_order_acquire)) reactor_.run_once(0);
  } else {
    run_paced();
  }
  // written, not thrown away at close: the last exchange of a run reaches its peer
  const TimeNs deadline = io::monotonic_now_ns() + kStopDrainNs;
  for (VehicleSession* s : sessions_) s->drain_link(deadline);
}

void Shard::run_paced() {
  while (!stop_.load(std::memory_order_acquire)) {
    // every session held by its speed cap: sleep to the first one's mark and
    // read what came then -- one wake-up per exchange, not one for the
    // answer and one for the pacing timer (jMAVSim's fixed-rate loop does the same)
    const TimeNs quiet = quiet_until_ns();
    const TimeNs now = io::monotonic_now_ns();
    if (quiet > now + kMinQuietSleepNs) {
      sleep_until_ns(std::min(quiet, now + kMaxQuietSleepNs));
      reactor_.run_once(0);
      quiet_sleeps_.fetch_add(1, std::memory_order_relaxed);
    } else {
      reactor_.run_once(100);
    }
  }
}

TimeNs Shard::quiet_until_ns() const {
  TimeNs first = 0;
  for (const VehicleSession* s : sessions_) {
    if (s->finished()) continue;
    const TimeNs t = s->quiet_until_ns();
    if (t == 0) return 0;
    if (first == 0 || t < first) first = t;
  }
  return first;
}

void Shard::run_periodic() {
  // every shard counts from the same epoch, so the vehicles' phases hold across threads
  const TimeNs start = epoch_ns_ > 0 ? epoch_ns_ : io::monotonic_now_ns();
  std::vector<TimeNs> next(sessions_.size());
  std::vector<std::size_t> due;
  due.reserve(sessions_.size());
  TimeNs prepare_estimate_ns = 0;
  for (std::size_t i = 0; i < sessions_.size(); ++i)
    next[i] = start + sessions_[i]->exchange_period_ns() + sessions_[i]->tick_phase_ns();
  while (!stop_.load(std::memory_order_acquire)) {
    const TimeNs deadline = *std::min_element(next.begin(), next.end());
    // serve input that arrived, then sleep to just before the deadline: the
    // spin, plus what stepping the due vehicles took lately
    reactor_.run_once(0);
    const TimeNs lead = options_.spin_ns + prepare_estimate_ns;
    if (deadline - io::monotonic_now_ns() > lead) sleep_until_ns(deadline - lead);
    reactor_.run_once(0);
    // step the due vehicles and queue their messages ahead of the deadline,
    // then spin to it and send them all on it: the step's own duration
    // (tens of us, varying) does not move the send time
    due.clear();
    const TimeNs t_prepare = io::monotonic_now_ns();
    for (std::size_t i = 0; i < sessions_.size(); ++i)
      if (next[i] <= deadline) {
        due.push_back(i);
        sessions_[i]->prepare_tick();
      }
    TimeNs now = io::monotonic_now_ns();
    // a slow average (1/16) with headroom (x1.5): a shard of many vehicles wakes early enough
    prepare_estimate_ns += ((now - t_prepare) * 3 / 2 - prepare_estimate_ns) / 16;
    while (now < deadline) now = io::monotonic_now_ns();
    for (std::size_t i : due) sessions_[i]->commit_tick();
    for (std::size_t i : due) {
      const TimeNs late = now - next[i];
      ticks_.fetch_add(1, std::memory_order_relaxed);
      lateness_sum_ns_.fetch_add(late, std::memory_order_relaxed);
      if (late > lateness_max_ns_.load(std::memory_order_relaxed)) lateness_max_ns_.store(late);
      const TimeNs period = sessions_[i]->exchange_period_ns();
      next[i] += period;
      if (next[i] + period < now) {
        // fell more than a period behind: count it and re-anchor rather than burst
        overruns_.fetch_add(1, std::memory_order_relaxed);
        next[i] = now + period;
      }
    }
  }
}

}  // namespace hilsim::runtime
