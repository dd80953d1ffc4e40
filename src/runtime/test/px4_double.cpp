#include "px4_double.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>

#include "mavlink/encoder.h"
#include "mavlink/messages.h"

namespace hilsim::runtime::testing {
namespace {

mavlink::Heartbeat px4_heartbeat() {
  mavlink::Heartbeat hb;
  hb.type = 2;
  hb.autopilot = 12;
  hb.base_mode = 1 | 128;
  hb.system_status = 4;
  hb.mavlink_version = 3;
  return hb;
}

// a TCP connection to host:port with TCP_NODELAY, or -1 (nobody listens yet)
int connect_tcp(const std::string& host, std::uint16_t port) {
  const int fd = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return -1;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  inet_pton(AF_INET, host.c_str(), &a.sin_addr);
  if (connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    close(fd);
    return -1;
  }
  int one = 1;
  setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  return fd;
}

}  // namespace

void Px4Autopilot::on_connect(const Sender& send) {
  if (options_.send_via_link) send(mavlink::pack(px4_heartbeat(), options_.sysid, 1, seq_++));
  mavlink::CommandLong interval;
  interval.command = 511;
  interval.param1 = 115;
  interval.param2 = 5000;
  send(mavlink::pack(interval, options_.sysid, 1, seq_++));
}

void Px4Autopilot::on_bytes(const std::uint8_t* data, std::size_t len, const Sender& send) {
  parser_.feed(data, len, [&](const mavlink::Frame& f) { on_frame(f, send); });
  crc_errors_ = parser_.counters().crc_errors;
}

void Px4Autopilot::on_frame(const mavlink::Frame& f, const Sender& send) {
  if (f.msgid == mavlink::HilGps::kId) ++gps_;
  if (f.msgid == mavlink::HilStateQuaternion::kId) ++ground_truth_;
  mavlink::CommandLong c;
  if (mavlink::unpack(f, c)) {
    last_command_target_ = c.target_system;
    ++commands_;
    return;
  }
  mavlink::HilSensor s;
  if (!mavlink::unpack(f, s)) return;
  if (f.sysid != options_.sysid) ++foreign_sensors_;
  const std::uint64_t k = ++sensors_;
  if (s.time_usec <= last_time_ && last_time_ != 0) ++time_errors_;
  const double dt = last_time_ ? static_cast<double>(s.time_usec - last_time_) * 1e-6 : 0.004;
  last_time_ = s.time_usec;
  // altitude from the barometer, vertical speed by a filtered difference
  // (the barometer updates at its own rate: differentiate only fresh samples)
  const double alt = s.pressure_alt;
  baro_dt_ += dt;
  if ((s.fields_updated & 0x800u) != 0) {
    if (!have_alt0_) {
      alt0_ = alt;
      have_alt0_ = true;
    }
    if (have_alt_prev_) vz_ = 0.9 * vz_ + 0.1 * (alt - alt_prev_) / baro_dt_;
    alt_prev_ = alt;
    have_alt_prev_ = true;
    baro_dt_ = 0;
  }
  if (k <= static_cast<std::uint64_t>(options_.warmup_sensors) || stalled_ || !have_alt0_) return;
  const double err = options_.target_alt_m - (alt - alt0_);
  const double u = std::clamp(options_.hover_throttle + 0.04 * err - 0.08 * vz_, 0.0, 1.0);
  mavlink::HilActuatorControls a;
  a.time_usec = s.time_usec;
  a.mode = 129;
  a.flags = 1;
  for (int m = 0; m < 4; ++m) a.controls[static_cast<std::size_t>(m)] = static_cast<float>(u);
  send(mavlink::pack(a, options_.sysid, 1, seq_++));
  ++answers_;
  if (options_.send_via_link && s.time_usec >= last_hb_time_ + 1000000) {
    send(mavlink::pack(px4_heartbeat(), options_.sysid, 1, seq_++));
    last_hb_time_ = s.time_usec;
  }
}

Px4Double::Px4Double(Px4DoubleOptions options) : autopilot_(std::move(options)) {}
Px4Double::~Px4Double() { stop(); }

void Px4Double::start() {
  thread_ = std::thread([this] { run(); });
}

void Px4Double::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void Px4Double::run() {
  int fd = -1;
  // PX4 retries the connect until the simulator listens
  while (!stop_) {
    fd = connect_tcp(autopilot_.options().host, autopilot_.options().port);
    if (fd >= 0) break;
    usleep(2000);
  }
  if (fd < 0) return;
  connected_ = true;
  const Px4Autopilot::Sender send = [fd](const mavlink::Frame& f) {
    (void)!::send(fd, f.data(), f.size(), MSG_NOSIGNAL);
  };
  autopilot_.on_connect(send);
  std::uint8_t buf[8192];
  while (!stop_) {
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, 20) <= 0) continue;
    const ssize_t n = recv(fd, buf, sizeof buf, 0);
    if (n <= 0) break;
    autopilot_.on_bytes(buf, static_cast<std::size_t>(n), send);
  }
  connected_ = false;
  close(fd);
}

Px4DoubleFleet::Px4DoubleFleet(const std::vector<Px4DoubleOptions>& options) {
  for (const Px4DoubleOptions& o : options) autopilots_.push_back(std::make_unique<Px4Autopilot>(o));
}

Px4DoubleFleet::~Px4DoubleFleet() { stop(); }

void Px4DoubleFleet::start() {
  thread_ = std::thread([this] { run(); });
}

void Px4DoubleFleet::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void Px4DoubleFleet::run() {
  const std::size_t n = autopilots_.size();
  std::vector<int> fds(n, -1);
  std::vector<pollfd> polled;
  std::vector<std::size_t> which;
  std::uint8_t buf[8192];
  while (!stop_) {
    // connect whoever is not connected yet (PX4 retries until the simulator listens)
    for (std::size_t i = 0; i < n; ++i) {
      if (fds[i] != -1) continue;  // connected, or done (-2)
      fds[i] = connect_tcp(autopilots_[i]->options().host, autopilots_[i]->options().port);
      if (fds[i] < 0) {
        fds[i] = -1;
        continue;
      }
      ++connected_;
      const int fd = fds[i];
      autopilots_[i]->on_connect(
          [fd](const mavlink::Frame& f) { (void)!::send(fd, f.data(), f.size(), MSG_NOSIGNAL); });
    }
    polled.clear();
    which.clear();
    for (std::size_t i = 0; i < n; ++i)
      if (fds[i] >= 0) {
        polled.push_back({fds[i], POLLIN, 0});
        which.push_back(i);
      }
    const bool all = std::none_of(fds.begin(), fds.end(), [](int fd) { return fd == -1; });
    if (polled.empty()) {
      usleep(2000);
      continue;
    }
    if (poll(polled.data(), polled.size(), all ? 20 : 2) <= 0) continue;
    for (std::size_t k = 0; k < polled.size(); ++k) {
      if ((polled[k].revents & (POLLIN | POLLHUP | POLLERR)) == 0) continue;
      const std::size_t i = which[k];
      const int fd = fds[i];
      const ssize_t got = recv(fd, buf, sizeof buf, 0);
      if (got <= 0) {
        // the simulator went away: this instance is done
        close(fd);
        fds[i] = -2;
        continue;
      }
      autopilots_[i]->on_bytes(buf, static_cast<std::size_t>(got),
                               [fd](const mavlink::Frame& f) { (void)!::send(fd, f.data(), f.size(), MSG_NOSIGNAL); });
    }
  }
  for (int fd : fds)
    if (fd >= 0) close(fd);
}

}  // namespace hilsim::runtime::testing
