#pragma once
// Child processes started in their own process group, with their output
// in a log file: the autopilot SITL launchers (px4_launcher.h,
// ardupilot_launcher.h). A group because PX4 runs its start script in a
// shell with helpers, and all of it must go at stop.
//
// Thread safety: one owner thread. Everything the child needs is built
// before fork(): after it, in this multi-threaded process, the child only
// makes async-signal-safe calls.

#include <sys/types.h>

#include <string>
#include <utility>
#include <vector>

namespace hilsim::runtime {

struct ChildSpec {
  std::vector<std::string> argv;  // argv[0] is the executable's path
  std::vector<std::pair<std::string, std::string>> env;  // added to (or replacing in) this process's environment
  std::string work_dir;  // must exist
  std::string log_path;  // stdout and stderr, truncated; stdin is /dev/null
  int cpu = -1;  // >= 0: the child and all it starts run on this CPU only (set before exec); -1: inherited
};

// returns the child's pid, which is also its process group; throws
// std::runtime_error naming the log file or the failing call
pid_t spawn_child(const ChildSpec& spec);

// true once `pid` has exited (reaped without waiting); -1 counts as exited
bool child_exited(pid_t& pid);

// stops every group: `first_signal` (SIGTERM; 0 for none), up to `grace_ms`
// for the leaders to exit, then SIGKILL to whatever of each group is left;
// reaps the leaders and sets each pid to -1
void stop_children(std::vector<pid_t*> pids, int first_signal, int grace_ms);

}  // namespace hilsim::runtime
