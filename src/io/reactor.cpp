#include "io/reactor.h"

#include <sys/eventfd.h>
#include <sys/timerfd.h>
#include <unistd.h>

#include <cerrno>
#include <utility>

#include "io/clock.h"
#include "io/io_error.h"

namespace hilsim::io {

namespace {

timespec to_timespec(TimeNs t_ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t_ns / kNsPerS);
  ts.tv_nsec = static_cast<long>(t_ns % kNsPerS);
  return ts;
}

}  // namespace

// one timerfd; periodic (period_ns > 0), one-shot, or standby (one-shot, kept)
class Reactor::Timer final : public Pollable {
 public:
  Timer(Reactor& reactor, TimerId id, TimeNs period_ns, std::function<void()> callback, bool standby = false)
      : reactor_(reactor), id_(id), period_ns_(period_ns), standby_(standby), callback_(std::move(callback)) {
    fd_ = timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC);
    if (fd_ < 0) throw_errno("reactor timer", "timerfd_create", errno);
  }
  ~Timer() override {
    if (fd_ >= 0) close(fd_);
  }

  void arm(TimeNs first_ns) {
    itimerspec spec{};
    // an absolute deadline of 0 would disarm the timer; 1 ns is already past
    spec.it_value = to_timespec(first_ns > 0 ? first_ns : 1);
    spec.it_interval = to_timespec(period_ns_);
    if (timerfd_settime(fd_, TFD_TIMER_ABSTIME, &spec, nullptr) != 0)
      throw_errno("reactor timer", "timerfd_settime", errno);
  }

  void disarm() {
    itimerspec spec{};  // a zero it_value disarms
    if (timerfd_settime(fd_, 0, &spec, nullptr) != 0) throw_errno("reactor timer", "timerfd_settime", errno);
  }

  bool standby() const { return standby_; }

  int fd() const override { return fd_; }

  void handle_read() override {
    std::uint64_t expirations = 0;
    if (read(fd_, &expirations, sizeof expirations) != static_cast<ssize_t>(sizeof expirations)) return;
    if (expirations > 1) reactor_.timer_overruns_ += expirations - 1;
    // a one-shot timer is retired before its callback, which may then add or
    // cancel timers freely; this object lives until the end of the batch
    if (period_ns_ == 0 && !standby_) reactor_.cancel_timer(id_);
    callback_();
  }

 private:
  Reactor& reactor_;
  TimerId id_;
  TimeNs period_ns_;
  bool standby_;
  std::function<void()> callback_;
  int fd_ = -1;
};

Reactor::Reactor() {
  epoll_fd_ = epoll_create1(EPOLL_CLOEXEC);
  if (epoll_fd_ < 0) throw_errno("reactor", "epoll_create1", errno);
  wakeup_fd_ = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (wakeup_fd_ < 0) {
    const int err = errno;
    close(epoll_fd_);
    throw_errno("reactor", "eventfd", err);
  }
  // the wakeup fd is marked by a null data pointer
  epoll_event ev{};
  ev.events = EPOLLIN;
  ev.data.ptr = nullptr;
  if (epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, wakeup_fd_, &ev) != 0) {
    const int err = errno;
    close(wakeup_fd_);
    close(epoll_fd_);
    throw_errno("reactor", "epoll_ctl(eventfd)", err);
  }
}

Reactor::~Reactor() {
  timers_.clear();
  destroy_retired();
  close(wakeup_fd_);
  close(epoll_fd_);
}

void Reactor::add(Pollable& p, bool want_write) {
  epoll_event ev{};
  ev.events = EPOLLIN | (want_write ? EPOLLOUT : 0u);
  ev.data.ptr = &p;
  if (epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, p.fd(), &ev) != 0)
    throw_errno("reactor", "epoll_ctl(add fd " + std::to_string(p.fd()) + ")", errno);
}

bool Reactor::set_want_write(Pollable& p, bool want_write) {
  epoll_event ev{};
  ev.events = EPOLLIN | (want_write ? EPOLLOUT : 0u);
  ev.data.ptr = &p;
  return epoll_ctl(epoll_fd_, EPOLL_CTL_MOD, p.fd(), &ev) == 0;
}

void Reactor::remove(Pollable& p) {
  if (p.fd() >= 0) {
    epoll_event ev{};
    epoll_ctl(epoll_fd_, EPOLL_CTL_DEL, p.fd(), &ev);
  }
  // events still to be dispatched in this batch must not reach it
  for (int i = 0; i < batch_size_; ++i) {
    if (events_[static_cast<std::size_t>(i)].data.ptr == &p) {
      events_[static_cast<std::size_t>(i)].data.ptr = nullptr;
      events_[static_cast<std::size_t>(i)].events = 0;
    }
  }
}

void Reactor::retire(std::unique_ptr<Pollable> p) {
  if (!p) return;
  remove(*p);
  retired_.push_back(std::move(p));
}

TimerId Reactor::add_timer(TimeNs period_ns, std::function<void()> callback) {
  if (period_ns <= 0) throw IoError("reactor: add_timer: period must be > 0 ns, got " + std::to_string(period_ns));
  return add_timer_impl(now_ns() + period_ns, period_ns, std::move(callback));
}

TimerId Reactor::add_timer_at(TimeNs first_ns, TimeNs period_ns, std::function<void()> callback) {
  if (period_ns <= 0) throw IoError("reactor: add_timer_at: period must be > 0 ns, got " + std::to_string(period_ns));
  return add_timer_impl(first_ns, period_ns, std::move(callback));
}

TimerId Reactor::add_oneshot_timer(TimeNs delay_ns, std::function<void()> callback) {
  return add_timer_impl(now_ns() + (delay_ns > 0 ? delay_ns : 0), 0, std::move(callback));
}

TimerId Reactor::add_standby_timer(std::function<void()> callback) {
  const TimerId id = next_timer_id_++;
  auto timer = std::make_unique<Timer>(*this, id, 0, std::move(callback), true);
  add(*timer);
  timers_.emplace(id, std::move(timer));
  return id;
}

bool Reactor::arm_timer_at(TimerId id, TimeNs deadline_ns) {
  auto it = timers_.find(id);
  if (it == timers_.end() || !it->second->standby()) return false;
  it->second->arm(deadline_ns);
  return true;
}

bool Reactor::disarm_timer(TimerId id) {
  auto it = timers_.find(id);
  if (it == timers_.end() || !it->second->standby()) return false;
  it->second->disarm();
  return true;
}

TimerId Reactor::add_timer_impl(TimeNs first_ns, TimeNs period_ns, std::function<void()> callback) {
  const TimerId id = next_timer_id_++;
  auto timer = std::make_unique<Timer>(*this, id, period_ns, std::move(callback));
  timer->arm(first_ns);
  add(*timer);
  timers_.emplace(id, std::move(timer));
  return id;
}

bool Reactor::cancel_timer(TimerId id) {
  auto it = timers_.find(id);
  if (it == timers_.end()) return false;
  // the timer may be running its own callback: destroy it after the batch
  retire(std::move(it->second));
  timers_.erase(it);
  return true;
}

void Reactor::destroy_retired() {
  // one at a time: a destructor may retire something else
  while (!retired_.empty()) {
    std::unique_ptr<Pollable> p = std::move(retired_.back());
    retired_.pop_back();
    p.reset();
  }
}

void Reactor::drain_wakeup() {
  std::uint64_t value = 0;
  while (read(wakeup_fd_, &value, sizeof value) > 0) {}
}

int Reactor::run_once(int timeout_ms) {
  const int n = epoll_wait(epoll_fd_, events_.data(), kMaxEvents, timeout_ms);
  if (n <= 0) {
    destroy_retired();
    return 0;  // timeout or EINTR
  }
  batch_size_ = n;
  int dispatched = 0;
  for (int i = 0; i < n; ++i) {
    epoll_event& ev = events_[static_cast<std::size_t>(i)];
    const std::uint32_t flags = ev.events;
    if (flags == 0) continue;  // removed earlier in this batch
    if (ev.data.ptr == nullptr) {
      drain_wakeup();
      ++dispatched;
      continue;
    }
    ++dispatched;
    // re-read the pointer before each handler: the previous one may have removed it
    if (flags & EPOLLIN) static_cast<Pollable*>(ev.data.ptr)->handle_read();
    if ((flags & EPOLLOUT) && ev.data.ptr != nullptr) static_cast<Pollable*>(ev.data.ptr)->handle_canwrite();
    if ((flags & (EPOLLERR | EPOLLHUP)) && ev.data.ptr != nullptr) static_cast<Pollable*>(ev.data.ptr)->handle_error();
  }
  batch_size_ = 0;
  destroy_retired();
  return dispatched;
}

void Reactor::run() {
  while (!stop_requested()) run_once(-1);
  stop_requested_.store(false, std::memory_order_release);
}

void Reactor::stop() noexcept {
  stop_requested_.store(true, std::memory_order_release);
  const std::uint64_t one = 1;
  // async-signal-safe; a full counter (EAGAIN) still wakes the loop
  [[maybe_unused]] const ssize_t r = write(wakeup_fd_, &one, sizeof one);
}

TimeNs Reactor::now_ns() const { return monotonic_now_ns(); }

}  // namespace hilsim::io
