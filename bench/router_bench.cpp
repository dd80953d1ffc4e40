// Router benchmark: forwarding latency (receipt on one loopback socket ->
// send on another, measured inside the router) and throughput (frames/s
// routed by the one router thread), for 1 and 50 destination endpoints.
//
//   hilsim-bench-router [--frames N] [--seconds S]
//
// The load generator runs on a second thread with its own sockets; the
// router thread runs the same EndpointHub/Router code as `hilsim route`.
// Prints a Markdown table; figures go in docs/performance.md.
#include <pthread.h>
#include <sched.h>
#include <sys/socket.h>
#include <netinet/in.h>
#include <arpa/inet.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "io/clock.h"
#include "io/reactor.h"
#include "io/udp.h"
#include "mavlink/encoder.h"
#include "router/endpoint_link.h"

using namespace hilsim;

namespace {

mavlink::Frame frame_for(std::uint32_t msgid, std::uint8_t sysid, std::uint8_t target, std::uint8_t seq) {
  if (msgid == 0) {
    const std::uint8_t hb[9] = {0, 0, 0, 0, 2, 12, 0, 3, 3};
    return mavlink::encode_frame(0, hb, 9, sysid, 1, seq);
  }
  std::uint8_t cmd[33] = {};
  cmd[0] = seq;
  cmd[28] = 0x90;
  cmd[29] = 0x01;
  cmd[30] = target;
  cmd[31] = 1;
  return mavlink::encode_frame(76, cmd, 33, sysid, 190, seq);
}

double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

int udp_socket_to(std::uint16_t port) {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  int big = 4 << 20;
  setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &big, sizeof big);
  return fd;
}

struct Result {
  double p50_us, p99_us, max_us, mean_us, frames_per_s_cpu, frames_per_s_wall;
  std::uint64_t routed, sent;
};

// destinations: `dests` UDP client sockets that registered with the router
// (each as its own system `10+i`); traffic: broadcast heartbeats or commands
// targeted round-robin at the destinations' systems
Result run_case(int dests, bool targeted, int frames, bool paced) {
  io::Reactor reactor;
  router::Router rt;
  router::EndpointHub hub(rt);
  io::EndpointConfig cfg;
  cfg.tx_queue_frames = 4096;
  cfg.tx_queue_bytes = 1 << 20;
  cfg.socket_receive_buffer_bytes = 8 << 20;
  auto& src = static_cast<io::UdpServerEndpoint&>(
      hub.attach(std::make_unique<io::UdpServerEndpoint>(reactor, "src", "127.0.0.1", 0, cfg)));
  std::vector<int> sinks;
  for (int i = 0; i < dests; ++i) {
    auto& ep = static_cast<io::UdpServerEndpoint&>(
        hub.attach(std::make_unique<io::UdpServerEndpoint>(reactor, "dst" + std::to_string(i), "127.0.0.1", 0, cfg)));
    const int fd = udp_socket_to(ep.local_port());
    int big = 8 << 20;
    setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &big, sizeof big);
    const mavlink::Frame hello = frame_for(0, static_cast<std::uint8_t>(10 + i), 0, 0);
    send(fd, hello.data(), hello.size(), 0);
    sinks.push_back(fd);
  }
  const int gen = udp_socket_to(src.local_port());
  const mavlink::Frame hello = frame_for(0, 1, 0, 0);
  send(gen, hello.data(), hello.size(), 0);
  for (int i = 0; i < 50; ++i) reactor.run_once(2);
  const_cast<router::LatencyHistogram&>(rt.latency()).clear();
  const std::uint64_t routed0 = rt.counters().routed;

  // prebuilt frames so the generator costs little
  std::vector<mavlink::Frame> pool;
  for (int i = 0; i < 256; ++i)
    pool.push_back(
        frame_for(targeted ? 76 : 0, 1, static_cast<std::uint8_t>(10 + i % dests), static_cast<std::uint8_t>(i)));
  std::atomic<bool> done{false};
  std::thread generator([&] {
    for (int i = 0; i < frames; ++i) {
      const mavlink::Frame& f = pool[static_cast<std::size_t>(i) & 255];
      while (send(gen, f.data(), f.size(), 0) < 0) std::this_thread::yield();
      if (paced) {
        // one frame every 20 us: latency without queueing behind a flood
        const TimeNs until = io::monotonic_now_ns() + 20 * kNsPerUs;
        while (io::monotonic_now_ns() < until) {}
      }
    }
    done = true;
  });
  const double cpu0 = thread_cpu_s();
  const TimeNs wall0 = io::monotonic_now_ns();
  TimeNs idle_since = 0;
  for (;;) {
    const int n = reactor.run_once(1);
    if (n == 0 && done) {
      if (idle_since == 0) idle_since = io::monotonic_now_ns();
      if (io::monotonic_now_ns() - idle_since > 50 * kNsPerMs) break;
    } else {
      idle_since = 0;
    }
  }
  const double cpu = thread_cpu_s() - cpu0;
  const double wall = ns_to_s(io::monotonic_now_ns() - wall0 - 50 * kNsPerMs);
  generator.join();
  Result r{};
  r.routed = rt.counters().routed - routed0;
  r.sent = static_cast<std::uint64_t>(frames);
  r.p50_us = rt.latency().percentile_us(0.5);
  r.p99_us = rt.latency().percentile_us(0.99);
  r.max_us = rt.latency().max_us();
  r.mean_us = rt.latency().mean_us();
  r.frames_per_s_cpu = static_cast<double>(r.routed) / cpu;
  r.frames_per_s_wall = static_cast<double>(r.routed) / wall;
  for (int fd : sinks) close(fd);
  close(gen);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 200000;
  for (int i = 1; i + 1 < argc; ++i)
    if (!std::strcmp(argv[i], "--frames")) frames = std::atoi(argv[++i]);
  std::printf("# hilsim router benchmark (%d frames per case, loopback UDP)\n\n", frames);
  std::printf(
      "| destinations | traffic | load | p50 us | p99 us | max us | mean us | routed | frames/s (router CPU) | "
      "frames/s (wall) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  struct Case {
    int dests;
    bool targeted;
    bool paced;
  };
  for (const Case c : {Case{1, false, true}, Case{1, false, false}, Case{50, true, true}, Case{50, true, false},
                       Case{50, false, true}}) {
    const int n = c.paced ? std::min(frames, 50000) : frames;
    const Result r = run_case(c.dests, c.targeted, n, c.paced);
    std::printf("| %d | %s | %s | %.1f | %.1f | %.1f | %.2f | %llu/%llu | %.0f | %.0f |\n", c.dests,
                c.targeted ? "targeted" : "broadcast", c.paced ? "paced 50k/s" : "flood", r.p50_us, r.p99_us, r.max_us,
                r.mean_us, static_cast<unsigned long long>(r.routed), static_cast<unsigned long long>(r.sent),
                r.frames_per_s_cpu, r.frames_per_s_wall);
    std::fflush(stdout);
  }
  return 0;
}
