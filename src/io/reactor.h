#pragma once
// Reactor: a level-triggered epoll loop with timerfd timers and an eventfd
// to stop it. One per io thread; no singleton.
//
//   Reactor reactor;
//   UdpServerEndpoint gcs(reactor, "gcs", "127.0.0.1", 14550);
//   reactor.add_timer(kNsPerS, [&] { send_heartbeat(); });
//   reactor.run();              // until stop()
//
// Dispatch order per ready fd: handle_read (EPOLLIN), handle_canwrite
// (EPOLLOUT), handle_error (EPOLLERR/EPOLLHUP); a Pollable removed by an
// earlier handler in the same batch is not called again.
//
// Timers are CLOCK_MONOTONIC timerfds armed with absolute deadlines, so a
// periodic timer does not drift: expiry k is at first + k * period. When the
// loop falls behind, missed expiries are coalesced into one callback and
// counted in timer_overruns().
//
// Thread safety: single-threaded. Everything except stop() and
// stop_requested() must be called on the thread that runs the loop.
// stop() may be called from any thread or from a signal handler.

#include <sys/epoll.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <unordered_map>
#include <vector>

#include "common/time.h"
#include "io/pollable.h"

namespace hilsim::io {

using TimerId = std::uint64_t;
inline constexpr TimerId kNoTimer = 0;

class Reactor {
 public:
  Reactor();  // throws IoError
  ~Reactor();
  Reactor(const Reactor&) = delete;
  Reactor& operator=(const Reactor&) = delete;

  // register p.fd() for reading (and writing if want_write); throws IoError
  // (e.g. the pollable is already registered or its fd is invalid)
  void add(Pollable& p, bool want_write = false);
  // change write interest; false (errno set) when epoll_ctl fails
  bool set_want_write(Pollable& p, bool want_write);
  // deregister; call before closing the fd. Safe from inside handlers and for
  // a pollable that is not registered.
  void remove(Pollable& p);
  // take ownership of a pollable and destroy it after the current dispatch
  // batch (at the end of run_once); removes it first. For objects that end
  // themselves from inside their own handlers (e.g. a closed TCP client).
  void retire(std::unique_ptr<Pollable> p);

  // periodic timer, first expiry at now + period_ns; throws IoError
  TimerId add_timer(TimeNs period_ns, std::function<void()> callback);
  // periodic timer with the first expiry at absolute monotonic time first_ns
  TimerId add_timer_at(TimeNs first_ns, TimeNs period_ns, std::function<void()> callback);
  // single expiry after delay_ns; the timer is gone after it fired
  TimerId add_oneshot_timer(TimeNs delay_ns, std::function<void()> callback);
  // a one-shot timer that is kept: disarmed until arm_timer_at(), and
  // disarmed again after each expiry, so a path that waits once per cycle
  // (a speed cap) re-arms one timerfd instead of creating one per wait
  TimerId add_standby_timer(std::function<void()> callback);
  // arm a standby timer for absolute monotonic time deadline_ns (a deadline
  // already past fires at the next dispatch); false when id is no standby timer
  bool arm_timer_at(TimerId id, TimeNs deadline_ns);
  // stop a standby timer from firing; false when id is no standby timer
  bool disarm_timer(TimerId id);
  // false when id is unknown (already fired one-shot, cancelled, kNoTimer).
  // Safe from inside any callback, including the timer's own.
  bool cancel_timer(TimerId id);
  std::size_t timer_count() const { return timers_.size(); }
  std::uint64_t timer_overruns() const { return timer_overruns_; }

  // wait up to timeout_ms (-1: forever, 0: poll) and dispatch one batch;
  // returns the number of events dispatched (0 on timeout or EINTR).
  // Not re-entrant: never call run_once()/run() from inside a handler.
  int run_once(int timeout_ms);
  // run_once(-1) until stop(); returns at once if stop() came before run()
  // and clears the request on return, so run() can be called again
  void run();
  // async-signal-safe, any thread
  void stop() noexcept;
  bool stop_requested() const noexcept { return stop_requested_.load(std::memory_order_acquire); }

  // the reactor's clock (CLOCK_MONOTONIC)
  TimeNs now_ns() const;

 private:
  class Timer;
  friend class Timer;
  TimerId add_timer_impl(TimeNs first_ns, TimeNs period_ns, std::function<void()> callback);
  void drain_wakeup();
  void destroy_retired();

  static constexpr int kMaxEvents = 64;
  int epoll_fd_ = -1;
  int wakeup_fd_ = -1;
  std::atomic<bool> stop_requested_{false};
  // the batch being dispatched; remove() clears entries that point at a removed pollable
  std::array<epoll_event, kMaxEvents> events_{};
  int batch_size_ = 0;
  std::vector<std::unique_ptr<Pollable>> retired_;
  std::unordered_map<TimerId, std::unique_ptr<Timer>> timers_;
  TimerId next_timer_id_ = 1;
  std::uint64_t timer_overruns_ = 0;
};

}  // namespace hilsim::io
