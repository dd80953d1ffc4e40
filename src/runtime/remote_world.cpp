#include "runtime/remote_world.h"

#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "io/clock.h"
#include "io/socket_address.h"

namespace hilsim::runtime {
namespace {

namespace p = world::proto;

std::pair<std::string, std::uint16_t> split_address(const std::string& a) {
  const auto colon = a.rfind(':');
  if (colon == std::string::npos) throw std::runtime_error("world address '" + a + "': expected host:port");
  const long port = std::strtol(a.c_str() + colon + 1, nullptr, 10);
  if (port <= 0 || port > 65535) throw std::runtime_error("world address '" + a + "': bad port");
  return {a.substr(0, colon), static_cast<std::uint16_t>(port)};
}

int connected_udp(const std::string& host, std::uint16_t port) {
  const sockaddr_in addr = io::resolve_ipv4(host, port, "world");
  const int fd = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0 || connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    const int e = errno;
    if (fd >= 0) close(fd);
    throw std::runtime_error("world " + host + ":" + std::to_string(port) + ": " + std::strerror(e));
  }
  return fd;
}

// one datagram within timeout_s, or 0
std::size_t recv_within(int fd, std::uint8_t* buf, std::size_t cap, double timeout_s) {
  pollfd pfd{fd, POLLIN, 0};
  if (poll(&pfd, 1, static_cast<int>(timeout_s * 1000.0) + 1) <= 0) return 0;
  const ssize_t n = recv(fd, buf, cap, 0);
  return n > 0 ? static_cast<std::size_t>(n) : 0;
}

}  // namespace

std::unique_ptr<RemoteWorldLink> connect_vehicle(const std::string& control_address, const p::CreateVehicle& request,
                                                 double connect_timeout_s, double reply_timeout_s) {
  const auto [host, port] = split_address(control_address);
  const int ctl = connected_udp(host, port);
  std::uint8_t out[p::kMaxDatagram], in[p::kMaxDatagram + 1];
  const std::size_t n = p::encode(out, 1, request);
  if (n == 0) {
    close(ctl);
    throw std::runtime_error("world: the CREATE_VEHICLE request for '" + request.name + "' does not fit a datagram");
  }
  const TimeNs deadline = io::monotonic_now_ns() + s_to_ns(connect_timeout_s);
  // a world that is still starting answers a later try (UDP: requests are idempotent)
  while (io::monotonic_now_ns() < deadline) {
    (void)send(ctl, out, n, 0);
    const std::size_t k = recv_within(ctl, in, sizeof in, 0.2);
    if (k == 0) continue;
    const auto h = p::decode_header(in, k);
    if (!h || h->seq != 1) continue;
    if (h->type == p::Type::kError) {
      const auto e = p::decode_error(in, k);
      close(ctl);
      throw std::runtime_error("world " + control_address + ": " + (e ? e->text : std::string("error")));
    }
    const auto created = h->type == p::Type::kVehicleCreated ? p::decode_vehicle_created(in, k) : std::nullopt;
    if (!created) continue;
    close(ctl);
    const int fd = connected_udp(host, created->channel_port);
    std::unique_ptr<RemoteWorldLink> link(new RemoteWorldLink(fd, h->vehicle, reply_timeout_s, 0.0));
    link->host_ = host;
    link->control_port_ = port;
    link->request_ = request;
    // the world's top surface under the start (asked from high above), before
    // the vehicle is put on it
    const Vec3 above(request.p_ned_m.x(), request.p_ned_m.y(), -500.0);
    link->exchange(0, sim::RigidBodyState{above, Vec3::Zero(), request.q_ned_body, Vec3::Zero()}, true);
    return link;
  }
  close(ctl);
  throw std::runtime_error("world " + control_address + ": no answer to CREATE_VEHICLE for '" + request.name +
                           "' within " + std::to_string(connect_timeout_s) + " s (is hilsim-world running?)");
}

WorldControl::WorldControl(const std::string& control_address, double timeout_s)
    : address_(control_address), timeout_s_(timeout_s) {
  const auto [host, port] = split_address(control_address);
  fd_ = connected_udp(host, port);
}

WorldControl::~WorldControl() {
  if (fd_ >= 0) close(fd_);
}

std::size_t WorldControl::request(const std::uint8_t* out, std::size_t n, std::uint32_t seq) {
  if (n == 0) throw std::runtime_error("world " + address_ + ": the request does not fit a datagram");
  const TimeNs deadline = io::monotonic_now_ns() + s_to_ns(timeout_s_);
  while (io::monotonic_now_ns() < deadline) {
    (void)send(fd_, out, n, 0);
    const std::size_t k = recv_within(fd_, in_, sizeof in_, 0.2);
    if (k == 0) continue;
    const auto h = p::decode_header(in_, k);
    if (!h || h->seq != seq) continue;
    if (h->type == p::Type::kError) {
      const auto e = p::decode_error(in_, k);
      throw std::runtime_error("world " + address_ + ": " + (e ? e->text : std::string("error")));
    }
    return k;
  }
  throw std::runtime_error("world " + address_ + ": no answer within " + std::to_string(timeout_s_) + " s");
}

void WorldControl::expect_ack(std::size_t n, const char* what) {
  const auto h = p::decode_header(in_, n);
  if (!h || h->type != p::Type::kAck) throw std::runtime_error("world " + address_ + ": " + what + ": no ACK");
}

p::WorldInfo WorldControl::hello() {
  std::uint8_t out[p::kMaxDatagram];
  const std::uint32_t seq = ++seq_;
  const std::size_t k = request(out, p::encode_hello(out, seq), seq);
  const auto info = p::decode_world_info(in_, k);
  if (!info) throw std::runtime_error("world " + address_ + ": bad WORLD_INFO");
  return *info;
}

void WorldControl::create_object(const std::string& yaml) {
  std::uint8_t out[p::kMaxDatagram];
  const std::uint32_t seq = ++seq_;
  expect_ack(request(out, p::encode_text(out, p::Type::kCreateObject, seq, 0, yaml), seq), "CREATE_OBJECT");
}
void WorldControl::delete_object(const std::string& name) {
  std::uint8_t out[p::kMaxDatagram];
  const std::uint32_t seq = ++seq_;
  expect_ack(request(out, p::encode_text(out, p::Type::kDeleteObject, seq, 0, name), seq), "DELETE_OBJECT");
}
void WorldControl::load_world(const std::string& yaml) {
  std::uint8_t out[p::kMaxDatagram];
  const std::uint32_t seq = ++seq_;
  expect_ack(request(out, p::encode_text(out, p::Type::kLoadWorld, seq, 0, yaml), seq), "LOAD_WORLD");
}
void WorldControl::set_sensors(std::uint16_t vehicle, const std::string& yaml) {
  std::uint8_t out[p::kMaxDatagram];
  const std::uint32_t seq = ++seq_;
  expect_ack(request(out, p::encode_text(out, p::Type::kSetSensors, seq, vehicle, yaml), seq), "SET_SENSORS");
}
void WorldControl::drive(const p::DriveObject& pose) {
  std::uint8_t out[p::kMaxDatagram];
  const std::uint32_t seq = ++seq_;
  expect_ack(request(out, p::encode(out, seq, pose), seq), "DRIVE_OBJECT");
}

RemoteWorldLink::RemoteWorldLink(int fd, std::uint16_t id, double timeout_s, double ground_z)
    : fd_(fd), id_(id), timeout_s_(timeout_s), ground_z_(ground_z) {}

RemoteWorldLink::~RemoteWorldLink() {
  if (fd_ >= 0) close(fd_);
  if (control_fd_ >= 0) close(control_fd_);
}

void RemoteWorldLink::try_reconnect() {
  const TimeNs now = io::monotonic_now_ns();
  if (now >= next_retry_ns_) {
    next_retry_ns_ = now + kRetryPeriodNs;
    if (control_fd_ < 0) {
      try {
        control_fd_ = connected_udp(host_, control_port_);
      } catch (const std::runtime_error&) {
        return;  // the next second
      }
    }
    std::uint8_t out[p::kMaxDatagram];
    const std::size_t n = p::encode(out, 1, request_);
    if (n > 0) (void)send(control_fd_, out, n, 0);
  }
  if (control_fd_ < 0) return;
  std::uint8_t in[p::kMaxDatagram + 1];
  for (;;) {
    const ssize_t k = recv(control_fd_, in, sizeof in, 0);
    if (k <= 0) return;  // nothing yet (or refused: nobody listens); never waits
    const auto h = p::decode_header(in, static_cast<std::size_t>(k));
    if (!h || h->seq != 1 || h->type != p::Type::kVehicleCreated) continue;
    const auto created = p::decode_vehicle_created(in, static_cast<std::size_t>(k));
    if (!created) continue;
    int fd = -1;
    try {
      fd = connected_udp(host_, created->channel_port);
    } catch (const std::runtime_error&) {
      return;
    }
    close(fd_);
    fd_ = fd;
    id_ = h->vehicle;
    close(control_fd_);
    control_fd_ = -1;
    lost_ = false;
    timeouts_in_a_row_ = 0;
    ++stats_.reconnects;
    return;
  }
}

std::optional<double> RemoteWorldLink::raycast(const Vec3& origin, const Vec3& dir, double max_range_m) const {
  // the reported ground as a level plane
  return sim::FlatGround(ground_z_).raycast(origin, dir, max_range_m);
}

void RemoteWorldLink::exchange(TimeNs t_ns, const sim::RigidBodyState& x, bool wait) {
  event_count_ = 0;
  sensors_updated_ = false;
  if (lost_) {
    try_reconnect();
    if (lost_) return;  // no world: no contacts, no wait
  }
  p::Pose pose{t_ns, x.p_ned_m, x.v_ned_m_s, x.q_ned_body, x.omega_body_rad_s};
  std::uint8_t out[p::kMaxDatagram];
  const std::size_t n = p::encode(out, ++seq_, id_, pose);
  if (send(fd_, out, n, 0) == static_cast<ssize_t>(n)) ++stats_.poses_sent;
  receive(seq_, wait);
}

void RemoteWorldLink::on_datagram(const std::uint8_t* d, std::size_t n, std::uint32_t want_seq, bool* got) {
  const auto h = p::decode_header(d, n);
  if (!h) {
    ++stats_.rejected;
    return;
  }
  if (h->seq < want_seq && h->type == p::Type::kReaction) ++stats_.stale;  // late, but still the newest news
  switch (h->type) {
    case p::Type::kReaction: {
      const auto r = p::decode_reaction(d, n);
      if (!r) {
        ++stats_.rejected;
        return;
      }
      ++stats_.reactions;
      wrench_.force_ned_n = r->force_ned_n;
      wrench_.torque_body_n_m = r->torque_body_n_m;
      ground_z_ = r->ground_z_below_ned_m;
      contacts_ = r->contacts;
      stats_.server_ns_total += r->server_ns;
      if (h->seq == want_seq) *got = true;
      return;
    }
    case p::Type::kEvent: {
      const auto e = p::decode_event(d, n);
      if (!e) {
        ++stats_.rejected;
        return;
      }
      ++stats_.events;
      if (event_count_ >= kMaxEvents) return;
      world::CollisionEvent& ev = events_[event_count_++];
      ev = world::CollisionEvent{};
      ev.sim_time_ns = e->sim_time_ns;
      ev.begin = e->begin;
      ev.normal_ned = e->normal_ned;
      ev.approach_speed_m_s = e->approach_speed_m_s;
      ev.impulse_n_s = e->impulse_n_s;
      std::memcpy(ev.obstacle.data(), e->obstacle.data(), std::min(e->obstacle.size(), ev.obstacle.size() - 1));
      return;
    }
    case p::Type::kSensors:
      if (p::decode_sensors(d, n, sensors_)) {
        sensors_updated_ = true;
        ++stats_.sensors;
      } else {
        ++stats_.rejected;
      }
      return;
    default:
      ++stats_.rejected;
  }
}

void RemoteWorldLink::receive(std::uint32_t want_seq, bool wait) {
  std::uint8_t buf[p::kMaxDatagram + 1];
  bool got = false;
  const TimeNs t0 = io::monotonic_now_ns();
  const TimeNs deadline = t0 + s_to_ns(timeout_s_);
  for (;;) {
    const ssize_t n = recv(fd_, buf, sizeof buf, 0);
    if (n > 0) {
      on_datagram(buf, static_cast<std::size_t>(n), want_seq, &got);
      continue;  // drain: events and sensors follow their reaction
    }
    if (!wait || got) break;
    const TimeNs now = io::monotonic_now_ns();
    if (now >= deadline) {
      ++stats_.timeouts;
      if (++timeouts_in_a_row_ >= kLostAfterTimeouts && !host_.empty()) {
        // gone: step on without it (no reaction, no contacts) and ask for the vehicle again
        lost_ = true;
        ++stats_.lost;
        wrench_ = sim::ExternalWrench{};
        contacts_ = 0;
        next_retry_ns_ = now;
      }
      break;
    }
    pollfd pfd{fd_, POLLIN, 0};
    (void)poll(&pfd, 1, static_cast<int>((deadline - now) / kNsPerMs) + 1);
  }
  if (got) timeouts_in_a_row_ = 0;
  if (wait && got) stats_.round_trip_ns_total += static_cast<std::uint64_t>(io::monotonic_now_ns() - t0);
}

}  // namespace hilsim::runtime
