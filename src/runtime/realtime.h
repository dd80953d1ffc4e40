#pragma once
// Real-time scheduling for the core's threads when the system permits it:
// SCHED_FIFO at a role's priority, CPU affinity, and mlockall once per
// process. When not permitted (no CAP_SYS_NICE, container limits), the
// thread keeps the normal scheduler and one clear warning is printed per
// process — never an error.
//
// Priorities (paper §4.1): sim > inflow > SE > GS; the log writer below them
// all, yet above the normal scheduler (a fleet's autopilot processes must not
// starve it: its rows wait in rings that only hold minutes).
//
// Thread safety: call from the thread being configured; the warning is once per process.

#include <string>
#include <vector>

namespace hilsim::runtime {

// kSimColocated: a sim thread that shares its CPU with its lockstep
// autopilot's process, at that autopilot's own top priority (PX4's threads
// run at SCHED_FIFO 99): the autopilot woken by the sensors waits until the
// exchange is done instead of preempting hilsim inside its send and handing
// the CPU back before hilsim sleeps -- one address-space switch less per
// exchange (measured within this VM's noise, docs/performance.md)
enum class ThreadRole { kSim, kSimColocated, kInflow, kSyntheticEnvironment, kGroundStation, kLog };

struct RealtimeResult {
  bool fifo = false;  // SCHED_FIFO in effect
  bool pinned = false;  // affinity set
  bool locked = false;  // memory locked (process-wide)
};

int priority_of(ThreadRole role);
// cpu < 0: no affinity; cpu >= 0 pins the thread there even without
// `realtime`. Names the thread (pthread_setname_np, 15 chars).
// fifo false: memory lock and affinity only, normal scheduling -- for a thread
// that never sleeps (busy polling): at SCHED_FIFO the kernel's RT throttle
// (sched_rt_runtime_us: 950 ms of every 1000 by default) would stop it for
// 50 ms each second, and it would starve the rest of its CPU until then
// the CPUs the calling thread may run on (sched_getaffinity), ascending; empty if unknown
std::vector<int> allowed_cpus();

RealtimeResult configure_current_thread(ThreadRole role, const std::string& name, bool realtime, int cpu = -1,
                                        bool fifo = true);

}  // namespace hilsim::runtime
