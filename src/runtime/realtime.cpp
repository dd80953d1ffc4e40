#include "runtime/realtime.h"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <mutex>

namespace hilsim::runtime {
namespace {

std::once_flag g_lock_once;
std::atomic<bool> g_locked{false};
std::atomic<bool> g_warned{false};

void warn_once(const char* what, int err) {
  if (!g_warned.exchange(true))
    std::fprintf(stderr,
                 "hilsim: warning: real-time scheduling not available (%s: %s); running with the normal "
                 "scheduler — timing figures will be noisier (run as root or grant CAP_SYS_NICE/CAP_IPC_LOCK)\n",
                 what, std::strerror(err));
}

}  // namespace

int priority_of(ThreadRole role) {
  switch (role) {
    case ThreadRole::kSimColocated:
      return 99;
    case ThreadRole::kSim:
      return 80;
    case ThreadRole::kInflow:
      return 70;
    case ThreadRole::kSyntheticEnvironment:
      return 60;
    case ThreadRole::kGroundStation:
      return 50;
    case ThreadRole::kLog:
      return 10;
  }
  return 1;
}

std::vector<int> allowed_cpus() {
  std::vector<int> out;
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0) return out;
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &set)) out.push_back(c);
  return out;
}

RealtimeResult configure_current_thread(ThreadRole role, const std::string& name, bool realtime, int cpu, bool fifo) {
  RealtimeResult r;
  pthread_setname_np(pthread_self(), name.substr(0, 15).c_str());
  // affinity is no privilege and not only for timing: a lockstep vehicle
  // shares its CPU with its autopilot process (RunOptions::colocate)
  if (cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    r.pinned = pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
  }
  if (!realtime) return r;
  std::call_once(g_lock_once, [] {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0)
      g_locked = true;
    else
      warn_once("mlockall", errno);
  });
  r.locked = g_locked;
  if (fifo) {
    sched_param sp{};
    sp.sched_priority = priority_of(role);
    const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
    if (err == 0)
      r.fifo = true;
    else
      warn_once("SCHED_FIFO", err);
  }
  return r;
}

}  // namespace hilsim::runtime
