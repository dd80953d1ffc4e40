#include "runtime/child_process.h"

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace hilsim::runtime {

pid_t spawn_child(const ChildSpec& spec) {
  if (spec.argv.empty()) throw std::runtime_error("spawn_child: no program");
  std::vector<std::string> env_strings;
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) {
    const std::string entry = *e;
    const std::string key = entry.substr(0, entry.find('='));
    bool overridden = false;
    for (const auto& kv : spec.env) overridden = overridden || kv.first == key;
    if (!overridden) env_strings.push_back(entry);
  }
  for (const auto& [k, v] : spec.env) env_strings.push_back(k + "=" + v);
  std::vector<char*> envp;
  for (std::string& e : env_strings) envp.push_back(e.data());
  envp.push_back(nullptr);
  std::vector<std::string> args = spec.argv;
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const int log_fd = ::open(spec.log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log_fd < 0) throw std::runtime_error(spec.log_path + ": " + std::strerror(errno));
  const int null_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  const char* work_dir = spec.work_dir.c_str();
  cpu_set_t cpus;
  CPU_ZERO(&cpus);
  if (spec.cpu >= 0) CPU_SET(spec.cpu, &cpus);
  const pid_t pid = fork();
  if (pid < 0) {
    const int err = errno;
    ::close(log_fd);
    if (null_fd >= 0) ::close(null_fd);
    throw std::runtime_error(std::string("fork: ") + std::strerror(err));
  }
  if (pid == 0) {
    setpgid(0, 0);
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);  // the core's threads block SIGINT/SIGTERM; the child must not
    dup2(log_fd, STDOUT_FILENO);
    dup2(log_fd, STDERR_FILENO);
    if (null_fd >= 0) dup2(null_fd, STDIN_FILENO);
    if (chdir(work_dir) != 0) _exit(126);
    if (spec.cpu >= 0 && sched_setaffinity(0, sizeof cpus, &cpus) != 0) {
      static const char kMsg[] = "hilsim: cannot pin this process to its vehicle's CPU (sched_setaffinity)\n";
      (void)!write(STDERR_FILENO, kMsg, sizeof kMsg - 1);
      _exit(125);
    }
    execve(argv[0], argv.data(), envp.data());
    _exit(127);
  }
  if (null_fd >= 0) ::close(null_fd);
  ::close(log_fd);
  setpgid(pid, pid);  // also here: no race with a kill(-pid) right after
  return pid;
}

bool child_exited(pid_t& pid) {
  if (pid <= 0) return true;
  int status = 0;
  if (waitpid(pid, &status, WNOHANG) == pid) {
    pid = -1;
    return true;
  }
  return false;
}

void stop_children(std::vector<pid_t*> pids, int first_signal, int grace_ms) {
  std::vector<pid_t> groups;
  for (pid_t* p : pids) groups.push_back(*p);
  if (first_signal != 0) {
    for (pid_t g : groups)
      if (g > 0) kill(-g, first_signal);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(grace_ms);
    for (;;) {
      bool all = true;
      for (pid_t* p : pids) all = child_exited(*p) && all;
      if (all || std::chrono::steady_clock::now() >= deadline) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  for (std::size_t i = 0; i < pids.size(); ++i) {
    if (groups[i] > 0) kill(-groups[i], SIGKILL);  // whatever of the group is left
    if (*pids[i] > 0) waitpid(*pids[i], nullptr, 0);
    *pids[i] = -1;
  }
}

}  // namespace hilsim::runtime
