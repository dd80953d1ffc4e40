// Framework-core timing benchmark (paper §7.1, Table 1): measures, at the
// "board" (an emulated autopilot on the other side of loopback TCP, as the
// paper measured at the Raspberry Pi's pins):
//   L_sim = t_sns(k+1) - t_cs(k)   board-driven: actuator sent -> next sensor received
//   T_sns = t_sns(k+1) - t_sns(k)  simulator-driven at a requested 4 ms period, twice: when the
//                                  board's thread read the message, and when the board's kernel
//                                  received it (SO_TIMESTAMPNS: the bytes at the board's socket,
//                                  as the paper's logic analyser saw them at the board's pins,
//                                  without the emulated board thread's own scheduling)
//   lockstep speed                 sim seconds per wall second, 1 vehicle, instant answers
//   fleet capacity                 N vehicles in lockstep (sharded), aggregate real-time factor
//   lockstep CPU                   the core's CPU per simulated second under a speed cap of 1 and 8
//                                  and uncapped, against a board that blocks in poll() and answers
//                                  every HIL_SENSOR at once (as PX4 SITL does): the PX4-less twin of
//                                  scripts/bench_px4_cpu.sh; with the board on the vehicle's CPU (as
//                                  `hilsim run --px4` places PX4) and anywhere
//
//   machine stalls                 what the machine takes from a thread that never sleeps: one
//                                  busy loop per CPU at SCHED_FIFO (no system call) counts the
//                                  gaps between its clock reads; a gap there is the hypervisor or
//                                  an interrupt, and bounds what any T_sns can be on the machine
//
//   hilsim-bench-core [--seconds S] [--out DIR] [--spin-us US] [--spread] [--only lsim|tsns|lockstep|cpu|stalls]
// With --out, writes board_<vehicle>.csv timing logs per case (for `hilsim report`).
#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "common/stats.h"
#include "io/clock.h"
#include "mavlink/encoder.h"
#include "mavlink/messages.h"
#include "mavlink/parser.h"
#include "runtime/core.h"

using namespace hilsim;

namespace {

enum class BoardMode { kBoardDriven, kPassive, kLockstepEcho, kLockstepEchoBlocking };

double cpu_seconds(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

// N emulated autopilot boards on one thread (poll), each a TCP client of the core
class Boards {
 public:
  Boards(int n, int base_port, BoardMode mode, TimeNs period_ns) : mode_(mode), period_ns_(period_ns) {
    for (int i = 0; i < n; ++i)
      conns_.push_back(std::make_unique<Conn>(base_port + i, static_cast<std::uint8_t>(i + 1)));
  }
  // cpu >= 0: the boards' thread runs there only (with its vehicle's thread, RunOptions::colocate)
  void start(int cpu = -1) {
    thread_ = std::thread([this, cpu] {
      if (cpu >= 0) {
        cpu_set_t set;
        CPU_ZERO(&set);
        CPU_SET(cpu, &set);
        pthread_setaffinity_np(pthread_self(), sizeof set, &set);
      }
      run();
    });
  }
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  // per-board samples in microseconds
  std::vector<double> latency_us, tsns_us;
  std::vector<double> tsns_wire_us;  // from the kernel's receive stamps; pairs with both stamps only
  std::size_t unstamped = 0;  // messages read together with a later one (one stamp per read)
  void write_csv(const std::string& dir) const {
    for (const auto& c : conns_) {
      const std::string path = dir + "/board_v" + std::to_string(c->sysid) + ".csv";
      std::FILE* f = std::fopen(path.c_str(), "w");
      if (!f) continue;
      std::fputs("k,t_sns_ns,t_c_ns,t_cs_ns\n", f);
      for (std::size_t k = 0; k < c->t_sns.size(); ++k)
        std::fprintf(f, "%zu,%lld,%lld,%lld\n", k, static_cast<long long>(c->t_sns[k]),
                     static_cast<long long>(k < c->t_cs.size() ? c->t_cs[k] : 0),
                     static_cast<long long>(k < c->t_cs.size() ? c->t_cs[k] : 0));
      std::fclose(f);
    }
  }

 private:
  struct Conn {
    Conn(int port_, std::uint8_t sysid_) : port(port_), sysid(sysid_) {}
    int port;
    std::uint8_t sysid;
    int fd = -1;
    mavlink::Parser parser;
    std::uint64_t last_time_usec = 0;
    TimeNs next_send = 0;
    std::uint8_t seq = 0;
    std::vector<TimeNs> t_sns, t_cs;  // per sensor message k: received; actuator sent after it
    std::vector<TimeNs> t_wire;  // per sensor message k: the kernel's receive stamp (CLOCK_REALTIME), 0: none
  };

  void connect_all() {
    for (auto& c : conns_) {
      while (!stop_) {
        c->fd = socket(AF_INET, SOCK_STREAM, 0);
        sockaddr_in a{};
        a.sin_family = AF_INET;
        a.sin_port = htons(static_cast<std::uint16_t>(c->port));
        a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        if (connect(c->fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0) break;
        close(c->fd);
        usleep(1000);
      }
      int one = 1;
      setsockopt(c->fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
      setsockopt(c->fd, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one);
      c->t_sns.reserve(200000);
      c->t_wire.reserve(200000);
      c->t_cs.reserve(200000);
    }
  }

  void send_actuator(Conn& c, std::uint64_t time_usec) {
    mavlink::HilActuatorControls a;
    a.time_usec = time_usec;
    a.mode = 129;
    a.flags = echoes() ? 1 : 0;
    for (int m = 0; m < 4; ++m) a.controls[static_cast<std::size_t>(m)] = 0.5f;
    const mavlink::Frame f = mavlink::pack(a, c.sysid, 1, c.seq++);
    (void)!::send(c.fd, f.data(), f.size(), MSG_NOSIGNAL);
    c.t_cs.resize(c.t_sns.size(), 0);
    if (!c.t_cs.empty()) c.t_cs.back() = io::monotonic_now_ns();
  }

  void run() {
    // The paper's boards were separate machines whose pins a logic analyser
    // read. Here the emulated boards busy-poll their sockets (normal
    // priority), so the figures hold the core's latency, not this thread's
    // wake-up latency; the core's own threads keep their real-time priority.
    connect_all();
    std::vector<pollfd> fds;
    for (auto& c : conns_) fds.push_back({c->fd, POLLIN, 0});
    const TimeNs t0 = io::monotonic_now_ns();
    for (std::size_t i = 0; i < conns_.size(); ++i)
      conns_[i]->next_send = t0 + period_ns_ + static_cast<TimeNs>(i) * period_ns_ / static_cast<TimeNs>(conns_.size());
    std::uint8_t buf[16384];
    while (!stop_) {
      // blocking: a board that sleeps between messages like PX4 (for the CPU case)
      poll(fds.data(), fds.size(), mode_ == BoardMode::kLockstepEchoBlocking ? 20 : 0);
      const TimeNs now = io::monotonic_now_ns();
      for (std::size_t i = 0; i < conns_.size(); ++i) {
        Conn& c = *conns_[i];
        if (fds[i].revents & POLLIN) {
          iovec iov{buf, sizeof buf};
          alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec))];
          msghdr msg{};
          msg.msg_iov = &iov;
          msg.msg_iovlen = 1;
          msg.msg_control = control;
          msg.msg_controllen = sizeof control;
          const ssize_t n = recvmsg(c.fd, &msg, MSG_DONTWAIT);
          const TimeNs rx = io::monotonic_now_ns();
          TimeNs wire = 0;  // the last segment's arrival: the stamp of this read's last message
          for (cmsghdr* cm = CMSG_FIRSTHDR(&msg); cm; cm = CMSG_NXTHDR(&msg, cm))
            if (cm->cmsg_level == SOL_SOCKET && cm->cmsg_type == SCM_TIMESTAMPNS) {
              timespec ts{};
              std::memcpy(&ts, CMSG_DATA(cm), sizeof ts);
              wire = static_cast<TimeNs>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
            }
          const std::size_t before = c.t_sns.size();
          if (n > 0)
            c.parser.feed(buf, static_cast<std::size_t>(n), [&](const mavlink::Frame& f) {
              mavlink::HilSensor s;
              if (!mavlink::unpack(f, s)) return;
              c.t_sns.push_back(rx);
              c.t_wire.push_back(0);
              c.last_time_usec = s.time_usec;
              if (echoes()) send_actuator(c, s.time_usec);
            });
          if (c.t_sns.size() > before) {
            c.t_wire.back() = wire;
            unstamped += c.t_sns.size() - before - 1;
          }
        }
        // board-driven: the board's own timer sends the actuator, which triggers the step
        if (mode_ == BoardMode::kBoardDriven && now >= c.next_send && !c.t_sns.empty()) {
          send_actuator(c, c.last_time_usec);
          c.next_send += period_ns_;
        }
      }
    }
    for (auto& c : conns_) {
      for (std::size_t k = 0; k + 1 < c->t_sns.size() && k < c->t_cs.size(); ++k)
        if (c->t_cs[k] > 0 && c->t_sns[k + 1] > c->t_cs[k])
          latency_us.push_back(static_cast<double>(c->t_sns[k + 1] - c->t_cs[k]) / 1e3);
      for (std::size_t k = 1; k < c->t_sns.size(); ++k)
        tsns_us.push_back(static_cast<double>(c->t_sns[k] - c->t_sns[k - 1]) / 1e3);
      for (std::size_t k = 1; k < c->t_wire.size(); ++k)
        if (c->t_wire[k] > 0 && c->t_wire[k - 1] > 0)
          tsns_wire_us.push_back(static_cast<double>(c->t_wire[k] - c->t_wire[k - 1]) / 1e3);
      close(c->fd);
    }
    cpu_s = cpu_seconds(CLOCK_THREAD_CPUTIME_ID);
  }
  bool echoes() const { return mode_ == BoardMode::kLockstepEcho || mode_ == BoardMode::kLockstepEchoBlocking; }

 public:
  double cpu_s = 0;  // this thread's CPU, after stop()

 private:
  BoardMode mode_;
  TimeNs period_ns_;
  std::vector<std::unique_ptr<Conn>> conns_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
};

double g_spin_us = 100;  // --spin-us: the simulator-driven loop's spin before each deadline
bool g_spread = false;  // --spread: vehicle k of n ticks at k/n of the period

std::string scenario_yaml(int n, const char* sync, const char* executor, int port, double duration, double speed = 0) {
  return std::string("scenario:\n  name: bench\n  realtime: true\n  spread_ticks: ") + (g_spread ? "true" : "false") +
         "\n  spin_us: " + std::to_string(g_spin_us) + "\n  speed: " + std::to_string(speed) + "\n  sync: " + sync +
         "\n  executor: " + executor + "\n  shards: 2\n  duration_s: " + std::to_string(duration) +
         "\nground_stations: []\nvehicles:\n  - name: v\n    model: x500\n    count: " + std::to_string(n) +
         "\n    companion: none\n    sensors: {gps: {rate_hz: 10}}\n    link: {kind: px4-sitl, port: " +
         std::to_string(port) + ", timeout_s: 5, warmup_period_s: 0.004}\n";
}

void print_row(const char* label, int n, const std::vector<double>& xs_us, int skip) {
  std::vector<double> v(xs_us.begin() + std::min<std::size_t>(xs_us.size(), static_cast<std::size_t>(skip)),
                        xs_us.end());
  const Summary s = summarize(v);
  std::printf("| %s | %d | %.4f | %.4f | %.4f | %.4f | %.4f | %zu |\n", label, n, s.mean / 1e3, s.stddev / 1e3,
              s.p50 / 1e3, s.p99 / 1e3, s.max / 1e3, s.count);
  std::fflush(stdout);
}

// T_sns without the periods that a machine stall touched (more than 0.5 ms off the
// requested period: the VM's gaps, see machine_stalls): std in ms and how many were left out
void print_stall_free(const char* label, int n, const std::vector<double>& xs_us, int skip, double period_us) {
  std::vector<double> v;
  std::size_t out = 0;
  for (std::size_t i = std::min<std::size_t>(xs_us.size(), static_cast<std::size_t>(skip)); i < xs_us.size(); ++i) {
    if (std::abs(xs_us[i] - period_us) <= 500.0)
      v.push_back(xs_us[i]);
    else
      ++out;
  }
  const Summary s = summarize(v);
  std::printf("| %s, without %zu period(s) > 0.5 ms off | %d | %.4f | %.4f | %.4f | %.4f | %.4f | %zu |\n", label, out,
              n, s.mean / 1e3, s.stddev / 1e3, s.p50 / 1e3, s.p99 / 1e3, s.max / 1e3, s.count);
  std::fflush(stdout);
}

struct CaseResult {
  std::vector<double> latency_us, tsns_us, tsns_wire_us;
  std::size_t unstamped = 0;
  double sim_s = 0, wall_s = 0;
  double core_cpu_s = 0;  // the process's CPU from start to stop, less the boards' thread
};

CaseResult run_case(int n, const char* sync, const char* executor, BoardMode mode, double seconds, int port,
                    const std::string& out_dir, const std::string& name, double speed = 0, bool colocate = false) {
  runtime::RunOptions opts;
  opts.quiet = true;
  const runtime::Scenario sc =
      runtime::parse_scenario(scenario_yaml(n, sync, executor, port, seconds, speed), "bench.yaml");
  if (colocate) opts.colocate = {sc.vehicles[0].name};
  runtime::FrameworkCore core(sc, opts);
  Boards boards(n, port, mode, 4 * kNsPerMs);
  const double cpu0 = cpu_seconds(CLOCK_PROCESS_CPUTIME_ID);
  core.start();
  boards.start(colocate ? core.vehicle_cpu(sc.vehicles[0].name) : -1);
  core.wait();
  boards.stop();
  core.stop();
  CaseResult r;
  r.core_cpu_s = cpu_seconds(CLOCK_PROCESS_CPUTIME_ID) - cpu0 - boards.cpu_s;
  r.latency_us = boards.latency_us;
  r.tsns_us = boards.tsns_us;
  r.tsns_wire_us = boards.tsns_wire_us;
  r.unstamped = boards.unstamped;
  r.sim_s = ns_to_s(core.sessions()[0]->vehicle().time_ns());
  r.wall_s = core.wall_seconds();
  if (!out_dir.empty()) {
    const std::string d = out_dir + "/" + name;
    mkdir(out_dir.c_str(), 0755);
    mkdir(d.c_str(), 0755);
    boards.write_csv(d);
  }
  return r;
}

// one busy loop per CPU for `seconds`: gaps over 0.1 / 0.5 / 1 ms and the largest. At
// SCHED_FIFO it runs under the kernel's RT throttle (sched_rt_runtime_us: 50 ms of every
// second taken back from a thread that never sleeps), so those gaps are not counted: it
// pauses 100 ms at each second's turn of CLOCK_MONOTONIC's second and skips that window
void machine_stalls(double seconds) {
  const int cpus = static_cast<int>(std::thread::hardware_concurrency());
  std::vector<std::thread> threads;
  std::vector<std::string> rows(static_cast<std::size_t>(cpus));
  for (int cpu = 0; cpu < cpus; ++cpu)
    threads.emplace_back([cpu, seconds, &rows] {
      cpu_set_t set;
      CPU_ZERO(&set);
      CPU_SET(cpu, &set);
      pthread_setaffinity_np(pthread_self(), sizeof set, &set);
      sched_param sp{};
      sp.sched_priority = 40;
      const bool fifo = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0;
      const TimeNs t_end = io::monotonic_now_ns() + static_cast<TimeNs>(seconds * 1e9);
      long g100 = 0, g500 = 0, g1000 = 0;
      TimeNs worst = 0, busy = 0;
      TimeNs last = io::monotonic_now_ns();
      while (last < t_end) {
        // sleep over the throttle's window (the last 100 ms of each wall second of the loop)
        if (fifo && (last % kNsPerS) > 900 * kNsPerMs) {
          const TimeNs wake = (last / kNsPerS + 1) * kNsPerS;
          timespec ts{static_cast<time_t>(wake / kNsPerS), 0};
          clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
          last = io::monotonic_now_ns();
          continue;
        }
        const TimeNs t = io::monotonic_now_ns();
        const TimeNs gap = t - last;
        busy += gap;
        if (gap > 100 * kNsPerUs) ++g100;
        if (gap > 500 * kNsPerUs) ++g500;
        if (gap > kNsPerMs) ++g1000;
        worst = std::max(worst, gap);
        last = t;
      }
      char line[200];
      std::snprintf(line, sizeof line, "| %d (%s) | %.1f | %ld | %ld | %ld | %.3f |\n", cpu,
                    fifo ? "SCHED_FIFO" : "normal", ns_to_s(busy), g100, g500, g1000, static_cast<double>(worst) / 1e6);
      rows[static_cast<std::size_t>(cpu)] = line;
    });
  for (auto& t : threads) t.join();
  std::printf(
      "\n| machine stalls: CPU | busy-loop s | gaps > 0.1 ms | > 0.5 ms | > 1 ms | largest ms |\n"
      "|---|---|---|---|---|---|\n");
  for (const auto& r : rows) std::fputs(r.c_str(), stdout);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 20;
  std::string out, only;  // --only lsim|tsns|lockstep|cpu
  for (int i = 1; i < argc; ++i) {
    const bool has_value = i + 1 < argc;
    if (!std::strcmp(argv[i], "--spread")) {
      g_spread = true;
    } else if (has_value && !std::strcmp(argv[i], "--seconds")) {
      seconds = std::atof(argv[++i]);
    } else if (has_value && !std::strcmp(argv[i], "--out")) {
      out = argv[++i];
    } else if (has_value && !std::strcmp(argv[i], "--spin-us")) {
      g_spin_us = std::atof(argv[++i]);
    } else if (has_value && !std::strcmp(argv[i], "--only")) {
      only = argv[++i];
    } else {
      std::fprintf(stderr, "hilsim-bench-core: unknown or incomplete option '%s'\n", argv[i]);
      return 2;
    }
  }
  const auto want = [&](const char* part) { return only.empty() || only == part; };
  const int port = 61000;  // above the ephemeral port range
  if (only == "stalls") {
    machine_stalls(seconds);
    return 0;
  }
  std::printf("# hilsim framework-core timing (loopback TCP, emulated boards on one thread)\n\n");
  std::printf(
      "| measure | vehicles | mean ms | std ms | p50 ms | p99 ms | max ms | samples "
      "|\n|---|---|---|---|---|---|---|---|\n");
  for (int n : {1, 3, 15}) {
    if (!want("lsim")) break;
    const CaseResult r = run_case(n, "board-driven", "threads", BoardMode::kBoardDriven, seconds, port, out,
                                  "board_driven_" + std::to_string(n));
    print_row("L_sim board-driven", n, r.latency_us, 50);
  }
  for (auto [n, executor] : {std::pair{1, "threads"}, std::pair{15, "threads"}, std::pair{15, "sharded"}}) {
    if (!want("tsns")) break;
    const std::string ex = executor;
    const CaseResult r = run_case(n, "simulator-driven", executor, BoardMode::kPassive, seconds, port, out,
                                  "simulator_driven_" + std::to_string(n) + (ex == "sharded" ? "_sharded" : ""));
    print_row(ex == "sharded" ? "T_sns simulator-driven (4 ms), 2 shards" : "T_sns simulator-driven (4 ms)", n,
              r.tsns_us, 50);
    const std::string wire =
        std::string(ex == "sharded" ? "T_sns at the board's socket, 2 shards" : "T_sns at the board's socket") + " (" +
        std::to_string(r.unstamped) + " read in pairs)";
    print_row(wire.c_str(), n, r.tsns_wire_us, 50);
    print_stall_free(ex == "sharded" ? "T_sns at the board's socket, 2 shards" : "T_sns at the board's socket", n,
                     r.tsns_wire_us, 50, 4000.0);
  }
  std::printf(
      "\n| lockstep case | vehicles | sim s | wall s | real-time factor (per vehicle) |\n|---|---|---|---|---|\n");
  for (auto [n, executor] : {std::pair{1, "threads"}, std::pair{15, "threads"}, std::pair{100, "sharded"}}) {
    if (!want("lockstep")) break;
    const double sim_seconds = n == 1 ? 60.0 : 10.0;
    const CaseResult r = run_case(n, "lockstep", executor, BoardMode::kLockstepEcho, sim_seconds, port, "", "");
    std::printf("| %s | %d | %.1f | %.2f | %.1fx |\n", executor, n, r.sim_s, r.wall_s, r.sim_s / r.wall_s);
    std::fflush(stdout);
  }
  std::printf(
      "\n| lockstep CPU, 1 vehicle, board answers at once | speed cap | real-time factor | core CPU %% of a core | "
      "core CPU %% per simulated second |\n|---|---|---|---|---|\n");
  // the board on the vehicle's CPU (as `hilsim run --px4` puts PX4), then anywhere
  for (bool colocate : {true, false})
    for (double speed : {1.0, 8.0, 0.0}) {
      if (!want("cpu")) break;
      const double sim_seconds = speed == 1.0 ? std::min(seconds, 20.0) : 60.0;
      const CaseResult r = run_case(1, "lockstep", "threads", BoardMode::kLockstepEchoBlocking, sim_seconds, port, "",
                                    "", speed, colocate);
      const std::string cap = speed > 0 ? std::to_string(static_cast<int>(speed)) + "x" : std::string("none");
      std::printf("| %s | %s | %.2f | %.2f | %.3f |\n", colocate ? "one CPU" : "anywhere", cap.c_str(),
                  r.sim_s / r.wall_s, 100.0 * r.core_cpu_s / r.wall_s, 100.0 * r.core_cpu_s / r.sim_s);
      std::fflush(stdout);
    }
  return 0;
}
