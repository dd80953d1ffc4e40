#include "runtime/world_server.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdarg>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "common/config.h"
#include "io/clock.h"
#include "io/socket_address.h"
#include "sim/collision_shape.h"

namespace hilsim::runtime {
namespace {

int bind_udp(const std::string& host, std::uint16_t port, std::uint16_t* bound) {
  const sockaddr_in addr = io::resolve_ipv4(host, port, "hilsim-world");
  const int fd = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) throw std::runtime_error(std::string("hilsim-world: socket: ") + std::strerror(errno));
  if (bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    const int e = errno;
    close(fd);
    throw std::runtime_error("hilsim-world: cannot bind udp " + host + ":" + std::to_string(port) + ": " +
                             std::strerror(e));
  }
  *bound = io::bound_port(fd);
  return fd;
}

}  // namespace

WorldServer::WorldServer(const WorldServerOptions& options) : options_(options) {
  control_fd_ = bind_udp(options_.host, options_.port, &control_port_);
  rebuild();
}

WorldServer::~WorldServer() {
  for (auto& v : vehicles_)
    if (v->fd >= 0) close(v->fd);
  if (control_fd_ >= 0) close(control_fd_);
}

void WorldServer::log(const char* fmt, ...) const {
  if (options_.quiet) return;
  char line[512];
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(line, sizeof line, fmt, ap);
  va_end(ap);
  std::fprintf(stderr, "hilsim-world: %s\n", line);
}

void WorldServer::rebuild() {
  std::vector<world::VehicleEntry> entries;
  for (const auto& v : vehicles_) entries.push_back(v->entry);
  // the MuJoCo model is compiled with its bodies: a new vehicle means a new model
  for (auto& v : vehicles_) v->view.reset();
  world_ = std::make_unique<world::World>(options_.world, entries);
  for (std::size_t i = 0; i < vehicles_.size(); ++i) {
    Vehicle& v = *vehicles_[i];
    v.view = world_->make_view(i);
    if (!v.reaction) v.reaction = std::make_unique<world::ContactReaction>(v.entry.shape, 1.0 / options_.sim_rate_hz);
    v.sensors = std::make_unique<world::WorldSensors>(v.sensors_config, options_.sim_rate_hz, *world_);
  }
}

void WorldServer::reply(int fd, const void* to, unsigned to_len, const std::uint8_t* d, std::size_t n) {
  if (n == 0) return;
  if (sendto(fd, d, n, 0, static_cast<const sockaddr*>(to), to_len) == static_cast<ssize_t>(n)) ++stats_.replies;
}

void WorldServer::send_error(const void* to, unsigned to_len, std::uint32_t seq, std::uint16_t code,
                             const std::string& text) {
  std::uint8_t buf[world::proto::kMaxDatagram];
  reply(control_fd_, to, to_len, buf, world::proto::encode(buf, seq, world::proto::Error{code, text}));
  ++stats_.errors_sent;
  log("error sent: %s", text.c_str());
}

void WorldServer::on_control(const std::uint8_t* d, std::size_t n, const void* from, unsigned from_len) {
  namespace p = world::proto;
  p::Rejection why;
  const auto h = p::decode_header(d, n, &why);
  if (!h) {
    ++stats_.rejected;
    return;
  }
  std::uint8_t out[p::kMaxDatagram];
  switch (h->type) {
    case p::Type::kHello: {
      p::WorldInfo info;
      info.name = options_.name;
      info.vehicles = static_cast<std::uint16_t>(vehicles_.size());
      info.objects = static_cast<std::uint16_t>(world_->object_count());
      info.obstacle_geoms = static_cast<std::uint32_t>(world_->obstacle_count());
      reply(control_fd_, from, from_len, out, p::encode(out, h->seq, info));
      return;
    }
    case p::Type::kCreateVehicle: {
      const auto c = p::decode_create_vehicle(d, n);
      if (!c) {
        ++stats_.rejected;
        return;
      }
      for (std::size_t i = 0; i < vehicles_.size(); ++i) {
        if (vehicles_[i]->name != c->name) continue;
        // a client's retry: the same answer again
        reply(control_fd_, from, from_len, out,
              p::encode(out, h->seq, static_cast<std::uint16_t>(i), p::VehicleCreated{vehicles_[i]->port}));
        return;
      }
      auto v = std::make_unique<Vehicle>();
      v->name = c->name;
      v->model = c->model;
      try {
        v->entry.name = c->name;
        v->entry.shape = sim::load_collision_shape(c->model);
        v->entry.initial.p_ned_m = c->p_ned_m;
        v->entry.initial.q_ned_body = c->q_ned_body;
        const ConfigNode sensors = c->world_sensors_yaml.empty()
                                       ? ConfigNode()
                                       : ConfigNode::load_string(c->world_sensors_yaml, "world_sensors of " + c->name);
        v->sensors_config = world::read_world_sensors_config(sensors, options_.sim_rate_hz);
        v->fd = bind_udp(options_.host, 0, &v->port);
      } catch (const std::exception& e) {
        send_error(from, from_len, h->seq, 1, "vehicle '" + c->name + "': " + e.what());
        return;
      }
      vehicles_.push_back(std::move(v));
      try {
        rebuild();
      } catch (const std::exception& e) {
        close(vehicles_.back()->fd);
        vehicles_.pop_back();
        rebuild();
        send_error(from, from_len, h->seq, 2, e.what());
        return;
      }
      const std::uint16_t id = static_cast<std::uint16_t>(vehicles_.size() - 1);
      log("vehicle %u '%s' (%s) on channel udp %s:%u", id, c->name.c_str(), c->model.c_str(), options_.host.c_str(),
          vehicles_.back()->port);
      reply(control_fd_, from, from_len, out, p::encode(out, h->seq, id, p::VehicleCreated{vehicles_.back()->port}));
      return;
    }
    case p::Type::kDeleteVehicle: {
      if (h->vehicle >= vehicles_.size()) {
        send_error(from, from_len, h->seq, 3, "no vehicle " + std::to_string(h->vehicle));
        return;
      }
      // ids stay stable: a deleted vehicle keeps its slot, parked far away
      Vehicle& v = *vehicles_[h->vehicle];
      if (v.fd >= 0) close(v.fd);
      v.fd = -1;
      v.has_peer = false;
      v.view->set_vehicle_state(0, sim::RigidBodyState{Vec3(0, 0, -1e5), Vec3::Zero(), Quat::Identity(), Vec3::Zero()});
      log("vehicle %u '%s' deleted", h->vehicle, v.name.c_str());
      reply(control_fd_, from, from_len, out, p::encode_ack(out, h->seq, h->vehicle));
      return;
    }
    case p::Type::kDriveObject: {
      const auto m = p::decode_drive_object(d, n);
      if (!m) {
        ++stats_.rejected;
        return;
      }
      const int i = world_->object_index(m->name);
      if (i < 0 || !world_->object(static_cast<std::size_t>(i)).driven) {
        send_error(from, from_len, h->seq, 4, "no driven object '" + m->name + "'");
        return;
      }
      world_->drive_object(static_cast<std::size_t>(i), world::PoseStamp{m->sim_time_ns, m->p_ned_m, m->q_ned_body,
                                                                         m->v_ned_m_s, m->omega_body_rad_s});
      reply(control_fd_, from, from_len, out, p::encode_ack(out, h->seq, 0));
      return;
    }
    case p::Type::kCreateObject:
    case p::Type::kDeleteObject:
    case p::Type::kLoadWorld:
    case p::Type::kSetSensors: {
      const auto t = p::decode_text(d, n);
      if (!t) {
        ++stats_.rejected;
        return;
      }
      try {
        apply_text_request(h->type, h->vehicle, t->text);
      } catch (const std::exception& e) {
        send_error(from, from_len, h->seq, 5, std::string(p::type_name(h->type)) + ": " + e.what());
        return;
      }
      reply(control_fd_, from, from_len, out, p::encode_ack(out, h->seq, h->vehicle));
      return;
    }
    default:
      ++stats_.rejected;  // channel messages do not belong here
  }
}

void WorldServer::apply_text_request(world::proto::Type type, std::uint16_t vehicle, const std::string& text) {
  namespace p = world::proto;
  const std::string base = std::filesystem::current_path().string();
  const world::WorldConfig before = options_.world;
  auto rebuild_or_restore = [&] {
    try {
      rebuild();
    } catch (...) {
      options_.world = before;
      rebuild();
      throw;
    }
  };
  switch (type) {
    case p::Type::kCreateObject: {
      const world::ObjectSpec o = world::read_object_spec(ConfigNode::load_string(text, "CREATE_OBJECT"), base);
      for (const world::ObjectSpec& x : options_.world.objects)
        if (x.name == o.name) throw std::runtime_error("an object named '" + o.name + "' exists");
      options_.world.objects.push_back(o);
      rebuild_or_restore();
      log("object '%s' (%s) created", o.name.c_str(), world::object_shape_name(o.shape));
      return;
    }
    case p::Type::kDeleteObject: {
      auto& objs = options_.world.objects;
      const auto it =
          std::find_if(objs.begin(), objs.end(), [&](const world::ObjectSpec& x) { return x.name == text; });
      if (it == objs.end()) throw std::runtime_error("no object named '" + text + "'");
      for (const world::SoundSpec& s : options_.world.sounds)
        if (s.attached_to == text) throw std::runtime_error("sound '" + s.name + "' is attached to '" + text + "'");
      objs.erase(it);
      rebuild_or_restore();
      log("object '%s' deleted", text.c_str());
      return;
    }
    case p::Type::kLoadWorld: {
      const world::WorldConfig c = world::read_world_config(ConfigNode::load_string(text, "LOAD_WORLD"), base);
      if (!c.address.empty()) throw std::runtime_error("a served world cannot point at another server");
      options_.world = c;
      rebuild_or_restore();
      log("world loaded: %s", c.file.empty() ? "flat floor" : c.file.c_str());
      return;
    }
    case p::Type::kSetSensors: {
      if (vehicle >= vehicles_.size()) throw std::runtime_error("no vehicle " + std::to_string(vehicle));
      Vehicle& v = *vehicles_[vehicle];
      v.sensors_config = text.empty() ? world::WorldSensorsConfig{}
                                      : world::read_world_sensors_config(ConfigNode::load_string(text, "SET_SENSORS"),
                                                                         options_.sim_rate_hz);
      v.sensors = std::make_unique<world::WorldSensors>(v.sensors_config, options_.sim_rate_hz, *world_);
      log("vehicle %u '%s': world sensors %s", vehicle, v.name.c_str(), v.sensors->any() ? "set" : "stopped");
      return;
    }
    default:
      throw std::runtime_error("not a text request");
  }
}

void WorldServer::on_channel(Vehicle& v, const std::uint8_t* d, std::size_t n, const void* from, unsigned from_len) {
  namespace p = world::proto;
  const auto h = p::decode_header(d, n);
  const auto pose = h && h->type == p::Type::kPose ? p::decode_pose(d, n) : std::nullopt;
  if (!pose) {
    ++stats_.rejected;
    return;
  }
  // one client per channel: the first to send a pose
  if (!v.has_peer) {
    std::memcpy(v.peer, from, std::min<std::size_t>(sizeof v.peer, from_len));
    v.has_peer = true;
  } else if (std::memcmp(v.peer, from, std::min<std::size_t>(sizeof v.peer, from_len)) != 0) {
    ++stats_.foreign_peers;
    return;
  }
  if (v.any_pose && h->seq <= v.last_seq) {
    ++stats_.out_of_order;
    return;
  }
  v.any_pose = true;
  v.last_seq = h->seq;
  ++stats_.poses;
  const TimeNs t0 = io::monotonic_now_ns();
  const sim::RigidBodyState x{pose->p_ned_m, pose->v_ned_m_s, pose->q_ned_body, pose->omega_body_rad_s};
  // as the in-process world: objects at the pose's time, contacts, reaction
  v.view->set_time(pose->sim_time_ns);
  v.view->set_vehicle_state(pose->sim_time_ns, x);
  const int contacts = v.view->collide();
  const sim::ExternalWrench w = v.reaction->evaluate(pose->sim_time_ns, v.view->contacts(), contacts, x);
  p::Reaction r;
  r.sim_time_ns = pose->sim_time_ns;
  r.force_ned_n = w.force_ned_n;
  r.torque_body_n_m = w.torque_body_n_m;
  const double ground = v.view->ground_z_below_ned_m(x.p_ned_m);
  r.ground_z_below_ned_m = ground;
  r.contacts = static_cast<std::uint16_t>(contacts);
  r.events = static_cast<std::uint16_t>(v.reaction->event_count());
  std::uint8_t out[p::kMaxDatagram];
  const std::uint16_t id = h->vehicle;
  // events and sensors first: when the reaction arrives, all news of this pose is in
  for (int i = 0; i < v.reaction->event_count(); ++i) {
    const world::CollisionEvent& ev = v.reaction->events()[i];
    p::Event e;
    e.sim_time_ns = ev.sim_time_ns;
    e.begin = ev.begin;
    e.obstacle = world_->geom_name(ev.obstacle_geom);
    e.normal_ned = ev.normal_ned;
    e.approach_speed_m_s = ev.approach_speed_m_s;
    e.impulse_n_s = ev.impulse_n_s;
    reply(v.fd, v.peer, from_len, out, p::encode(out, h->seq, id, e));
  }
  if (v.sensors->any()) {
    const auto step = static_cast<std::uint64_t>(std::llround(ns_to_s(pose->sim_time_ns) * options_.sim_rate_hz));
    const world::WorldSensorOutputs& o = v.sensors->update(step, pose->sim_time_ns, x, *v.view);
    bool fired = o.lidar_updated || o.microphone_updated || o.areas_updated || o.detector_updated;
    for (const auto& rr : o.ranges) fired = fired || rr.updated;
    if (fired)
      reply(v.fd, v.peer, from_len, out,
            p::encode_sensors(out, h->seq, id, v.sensors_config, world_->config().sounds.size(),
                              world_->config().areas.size(), o));
  }
  r.server_ns = static_cast<std::uint32_t>(std::min<TimeNs>(io::monotonic_now_ns() - t0, 0xFFFFFFFF));
  reply(v.fd, v.peer, from_len, out, p::encode(out, h->seq, id, r));
}

void WorldServer::run_once(int timeout_ms) {
  std::vector<pollfd> fds;
  fds.push_back({control_fd_, POLLIN, 0});
  for (auto& v : vehicles_) fds.push_back({v->fd, static_cast<short>(v->fd >= 0 ? POLLIN : 0), 0});
  if (poll(fds.data(), fds.size(), timeout_ms) <= 0) return;
  std::uint8_t buf[world::proto::kMaxDatagram + 1];
  sockaddr_in from{};
  socklen_t from_len = sizeof from;
  for (std::size_t k = 0; k < fds.size(); ++k) {
    if (!(fds[k].revents & POLLIN)) continue;
    for (;;) {
      from_len = sizeof from;
      const ssize_t n = recvfrom(fds[k].fd, buf, sizeof buf, 0, reinterpret_cast<sockaddr*>(&from), &from_len);
      if (n < 0) break;
      ++stats_.datagrams;
      if (static_cast<std::size_t>(n) > world::proto::kMaxDatagram) {
        ++stats_.rejected;  // oversized
        continue;
      }
      if (k == 0)
        on_control(buf, static_cast<std::size_t>(n), &from, from_len);
      else if (k - 1 < vehicles_.size())
        on_channel(*vehicles_[k - 1], buf, static_cast<std::size_t>(n), &from, from_len);
      // a control request may have rebuilt the world: poll again
      if (k == 0) break;
    }
  }
}

void WorldServer::run() {
  while (!stop_.load()) run_once(50);
}

}  // namespace hilsim::runtime
