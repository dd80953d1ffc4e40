#include "runtime/px4_launcher.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <thread>

#include "common/config.h"
#include "common/data_dirs.h"

extern char** environ;

namespace hilsim::runtime {

namespace fs = std::filesystem;

std::vector<std::pair<std::string, std::string>> read_px4_env_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot read the PX4 environment file");
  std::vector<std::pair<std::string, std::string>> out;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    const std::size_t start = line.find_first_not_of(" \t");
    if (start == std::string::npos || line[start] == '#') continue;
    const std::size_t eq = line.find('=');
    const std::string key = eq == std::string::npos ? "" : line.substr(start, eq - start);
    bool ok = !key.empty();
    for (char c : key) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
    if (!ok) throw ConfigError(path + ":" + std::to_string(n) + ": expected NAME=VALUE, got '" + line + "'");
    out.emplace_back(key, line.substr(eq + 1));
  }
  return out;
}

Px4Launcher::Px4Launcher(const Scenario& scenario, const Px4LaunchOptions& options) : options_(options) {
  const fs::path build(options.build_dir);
  if (!fs::is_regular_file(build / "bin" / "px4") || !fs::is_directory(build / "etc")) {
    throw ConfigError("--px4 " + options.build_dir +
                      ": not a PX4 SITL build (expected bin/px4 and etc/, e.g. PX4-Autopilot/build/px4_sitl_default)");
  }
  for (const VehicleConfig& v : scenario.vehicles) {
    if (v.link.kind != LinkKind::kPx4SitlTcp) continue;
    const int expected = 4560 + v.instance;
    if (v.link.port != 0 && v.link.port != expected) {
      throw ConfigError(scenario.file + ": vehicle '" + v.name + "': --px4 starts PX4 -i " +
                        std::to_string(v.instance) + ", which connects to TCP " + std::to_string(expected) +
                        ", but the link port is " + std::to_string(v.link.port));
    }
    Px4Instance p;
    p.vehicle = v.name;
    p.instance = v.instance;
    p.work_dir = (fs::path(options.out_dir) / v.name).string();
    p.log_path = (fs::path(p.work_dir) / "px4.log").string();
    const std::string model = fs::path(v.model).stem().string();
    p.env_file = find_data_file("scenarios", "px4/" + model + ".env");
    if (!p.env_file.empty()) read_px4_env_file(p.env_file);  // bad lines fail now, not in the child
    instances_.push_back(p);
  }
  if (instances_.empty()) throw ConfigError(scenario.file + ": --px4: no vehicle has a px4-sitl link");
}

Px4Launcher::~Px4Launcher() { stop(); }

void Px4Launcher::start() {
  const fs::path build = fs::absolute(options_.build_dir);
  for (Px4Instance& p : instances_) {
    fs::create_directories(p.work_dir);
    const fs::path etc = fs::path(p.work_dir) / "etc";
    std::error_code ec;
    fs::remove(etc, ec);
    fs::create_directory_symlink(build / "etc", etc);
    std::vector<std::pair<std::string, std::string>> env;
    env.emplace_back("PX4_SYS_AUTOSTART", options_.autostart);
    env.emplace_back("PX4_SIM_MODEL", options_.sim_model);
    if (!p.env_file.empty())
      for (auto& kv : read_px4_env_file(p.env_file)) env.push_back(kv);
    const std::string exe = (build / "bin" / "px4").string();
    const std::string etc_arg = (build / "etc").string();
    const std::string instance = std::to_string(p.instance);
    // everything the child needs is built here: after fork() in this
    // multi-threaded process the child may only make async-signal-safe calls
    std::vector<std::string> env_strings;
    for (char** e = environ; e != nullptr && *e != nullptr; ++e) {
      const std::string entry = *e;
      const std::string key = entry.substr(0, entry.find('='));
      bool overridden = false;
      for (const auto& kv : env) overridden = overridden || kv.first == key;
      if (!overridden) env_strings.push_back(entry);
    }
    for (const auto& [k, v] : env) env_strings.push_back(k + "=" + v);
    std::vector<char*> envp;
    for (std::string& e : env_strings) envp.push_back(e.data());
    envp.push_back(nullptr);
    std::string arg0 = exe, arg_d = "-d", arg_i = "-i", arg_n = instance, arg_etc = etc_arg;
    char* argv[] = {arg0.data(), arg_d.data(), arg_i.data(), arg_n.data(), arg_etc.data(), nullptr};
    const std::string work_dir = p.work_dir;
    const int log_fd = ::open(p.log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (log_fd < 0) throw std::runtime_error(p.log_path + ": " + std::strerror(errno));
    const int null_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
    const pid_t pid = fork();
    if (pid < 0) {
      ::close(log_fd);
      if (null_fd >= 0) ::close(null_fd);
      throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
    }
    if (pid == 0) {
      // the child: its own process group (PX4 runs its start script in a shell)
      setpgid(0, 0);
      sigset_t none;
      sigemptyset(&none);
      sigprocmask(SIG_SETMASK, &none, nullptr);
      dup2(log_fd, STDOUT_FILENO);
      dup2(log_fd, STDERR_FILENO);
      if (null_fd >= 0) dup2(null_fd, STDIN_FILENO);
      if (chdir(work_dir.c_str()) != 0) _exit(126);
      execve(argv[0], argv, envp.data());
      _exit(127);
    }
    if (null_fd >= 0) ::close(null_fd);
    ::close(log_fd);
    setpgid(pid, pid);
    p.pid = pid;
    p.pgid = pid;
  }
}

int Px4Launcher::exited() {
  int n = 0;
  for (Px4Instance& p : instances_) {
    if (p.pid <= 0) {
      ++n;
      continue;
    }
    int status = 0;
    if (waitpid(p.pid, &status, WNOHANG) == p.pid) {
      p.pid = -1;
      ++n;
    }
  }
  return n;
}

void Px4Launcher::stop() {
  for (const Px4Instance& p : instances_)
    if (p.pgid > 0) kill(-p.pgid, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  while (exited() < static_cast<int>(instances_.size()) && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (Px4Instance& p : instances_) {
    if (p.pgid > 0) kill(-p.pgid, SIGKILL);  // whatever of the group is left
    if (p.pid > 0) waitpid(p.pid, nullptr, 0);
    p.pid = p.pgid = -1;
  }
}

}  // namespace hilsim::runtime
