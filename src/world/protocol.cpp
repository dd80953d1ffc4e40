#include "world/protocol.h"

#include <bit>
#include <cmath>
#include <cstring>

namespace hilsim::world::proto {
namespace {

// little-endian writer into a kMaxDatagram buffer; a write past the end sets `overflow`
struct Writer {
  std::uint8_t* p;
  std::size_t n = 0;
  bool overflow = false;
  void u8(std::uint8_t v) {
    if (n + 1 > kMaxDatagram) {
      overflow = true;
      return;
    }
    p[n++] = v;
  }
  void u16(std::uint16_t v) {
    u8(static_cast<std::uint8_t>(v));
    u8(static_cast<std::uint8_t>(v >> 8));
  }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) u8(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) u8(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }
  void f32(float v) { u32(std::bit_cast<std::uint32_t>(v)); }
  void vec(const Vec3& v) {
    f64(v.x());
    f64(v.y());
    f64(v.z());
  }
  void quat(const Quat& q) {
    f64(q.w());
    f64(q.x());
    f64(q.y());
    f64(q.z());
  }
  // fixed-size text field, NUL padded (cut to size - 1)
  void text(const std::string& s, std::size_t size) {
    for (std::size_t i = 0; i < size; ++i) u8(i + 1 < size && i < s.size() ? static_cast<std::uint8_t>(s[i]) : 0);
  }
  // the rest of the datagram, length-prefixed
  void blob(const std::string& s) {
    u16(static_cast<std::uint16_t>(std::min<std::size_t>(s.size(), 0xFFFF)));
    for (char c : s) u8(static_cast<std::uint8_t>(c));
  }
};

struct Reader {
  const std::uint8_t* p;
  std::size_t len;
  std::size_t n = kHeaderSize;
  bool bad = false;
  bool take(std::size_t k) {
    if (bad || n + k > len) {
      bad = true;
      return false;
    }
    return true;
  }
  std::uint8_t u8() {
    if (!take(1)) return 0;
    return p[n++];
  }
  std::uint16_t u16() {
    const std::uint16_t a = u8();
    return static_cast<std::uint16_t>(a | (u8() << 8));
  }
  std::uint32_t u32() {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(u8()) << (8 * i);
    return v;
  }
  std::uint64_t u64() {
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(u8()) << (8 * i);
    return v;
  }
  double f64() {
    const double v = std::bit_cast<double>(u64());
    if (!std::isfinite(v)) bad = true;  // a world message never carries NaN or infinity
    return v;
  }
  float f32() {
    const float v = std::bit_cast<float>(u32());
    if (!std::isfinite(v)) bad = true;
    return v;
  }
  Vec3 vec() {
    const double x = f64(), y = f64();
    return Vec3(x, y, f64());
  }
  Quat quat() {
    const double w = f64(), x = f64(), y = f64();
    Quat q(w, x, y, f64());
    if (!bad && std::abs(q.norm() - 1.0) > 1e-3) bad = true;  // not a rotation
    return q;
  }
  std::string text(std::size_t size) {
    if (!take(size)) return {};
    std::size_t k = 0;
    while (k < size && p[n + k] != 0) ++k;
    std::string s(reinterpret_cast<const char*>(p + n), k);
    n += size;
    return s;
  }
  std::string blob() {
    const std::uint16_t k = u16();
    if (!take(k)) return {};
    std::string s(reinterpret_cast<const char*>(p + n), k);
    n += k;
    return s;
  }
  // everything read and nothing left over
  bool done() const { return !bad && n == len; }
};

Writer start(std::uint8_t* out, Type type, std::uint16_t vehicle, std::uint32_t seq) {
  Writer w{out};
  w.u32(kMagic);
  w.u8(kVersion);
  w.u8(static_cast<std::uint8_t>(type));
  w.u16(vehicle);
  w.u32(seq);
  w.u16(0);  // payload length, patched by finish()
  w.u16(0);
  return w;
}

std::size_t finish(Writer& w) {
  if (w.overflow) return 0;
  const std::size_t payload = w.n - kHeaderSize;
  w.p[12] = static_cast<std::uint8_t>(payload);
  w.p[13] = static_cast<std::uint8_t>(payload >> 8);
  return w.n;
}

bool known(std::uint8_t t) { return (t >= 1 && t <= 12) || (t >= 16 && t <= 19); }

}  // namespace

const char* type_name(Type t) {
  switch (t) {
    case Type::kHello:
      return "HELLO";
    case Type::kWorldInfo:
      return "WORLD_INFO";
    case Type::kCreateVehicle:
      return "CREATE_VEHICLE";
    case Type::kVehicleCreated:
      return "VEHICLE_CREATED";
    case Type::kDeleteVehicle:
      return "DELETE_VEHICLE";
    case Type::kAck:
      return "ACK";
    case Type::kError:
      return "ERROR";
    case Type::kDriveObject:
      return "DRIVE_OBJECT";
    case Type::kCreateObject:
      return "CREATE_OBJECT";
    case Type::kDeleteObject:
      return "DELETE_OBJECT";
    case Type::kLoadWorld:
      return "LOAD_WORLD";
    case Type::kSetSensors:
      return "SET_SENSORS";
    case Type::kPose:
      return "POSE";
    case Type::kReaction:
      return "REACTION";
    case Type::kEvent:
      return "EVENT";
    case Type::kSensors:
      return "SENSORS";
  }
  return "?";
}

const char* rejection_name(Rejection r) {
  switch (r) {
    case Rejection::kNone:
      return "none";
    case Rejection::kTooShort:
      return "too short";
    case Rejection::kBadMagic:
      return "bad magic";
    case Rejection::kBadVersion:
      return "unsupported version";
    case Rejection::kBadLength:
      return "length mismatch";
    case Rejection::kUnknownType:
      return "unknown type";
    case Rejection::kBadPayload:
      return "bad payload";
  }
  return "?";
}

std::optional<Header> decode_header(const std::uint8_t* d, std::size_t len, Rejection* why) {
  auto reject = [&](Rejection r) -> std::optional<Header> {
    if (why) *why = r;
    return std::nullopt;
  };
  if (len < kHeaderSize) return reject(Rejection::kTooShort);
  if (len > kMaxDatagram) return reject(Rejection::kBadLength);
  Reader r{d, len, 0};
  if (r.u32() != kMagic) return reject(Rejection::kBadMagic);
  if (r.u8() != kVersion) return reject(Rejection::kBadVersion);
  const std::uint8_t type = r.u8();
  Header h;
  h.vehicle = r.u16();
  h.seq = r.u32();
  h.payload_len = r.u16();
  if (r.u16() != 0 || h.payload_len != len - kHeaderSize) return reject(Rejection::kBadLength);
  if (!known(type)) return reject(Rejection::kUnknownType);
  h.type = static_cast<Type>(type);
  if (why) *why = Rejection::kNone;
  return h;
}

std::size_t encode_hello(std::uint8_t* out, std::uint32_t seq) {
  Writer w = start(out, Type::kHello, 0, seq);
  return finish(w);
}
std::size_t encode(std::uint8_t* out, std::uint32_t seq, const WorldInfo& m) {
  Writer w = start(out, Type::kWorldInfo, 0, seq);
  w.text(m.name, 64);
  w.u16(m.vehicles);
  w.u16(m.objects);
  w.u32(m.obstacle_geoms);
  return finish(w);
}
std::size_t encode(std::uint8_t* out, std::uint32_t seq, const CreateVehicle& m) {
  Writer w = start(out, Type::kCreateVehicle, 0, seq);
  w.text(m.name, 32);
  w.text(m.model, 256);
  w.vec(m.p_ned_m);
  w.quat(m.q_ned_body);
  w.blob(m.world_sensors_yaml);
  return finish(w);
}
std::size_t encode(std::uint8_t* out, std::uint32_t seq, std::uint16_t vehicle, const VehicleCreated& m) {
  Writer w = start(out, Type::kVehicleCreated, vehicle, seq);
  w.u16(m.channel_port);
  return finish(w);
}
std::size_t encode_delete(std::uint8_t* out, std::uint32_t seq, std::uint16_t vehicle) {
  Writer w = start(out, Type::kDeleteVehicle, vehicle, seq);
  return finish(w);
}
std::size_t encode_ack(std::uint8_t* out, std::uint32_t seq, std::uint16_t vehicle) {
  Writer w = start(out, Type::kAck, vehicle, seq);
  return finish(w);
}
std::size_t encode(std::uint8_t* out, std::uint32_t seq, const Error& m) {
  Writer w = start(out, Type::kError, 0, seq);
  w.u16(m.code);
  w.blob(m.text.substr(0, 1024));
  return finish(w);
}
std::size_t encode(std::uint8_t* out, std::uint32_t seq, const DriveObject& m) {
  Writer w = start(out, Type::kDriveObject, 0, seq);
  w.text(m.name, 32);
  w.u64(static_cast<std::uint64_t>(m.sim_time_ns));
  w.vec(m.p_ned_m);
  w.quat(m.q_ned_body);
  w.vec(m.v_ned_m_s);
  w.vec(m.omega_body_rad_s);
  return finish(w);
}
std::size_t encode_text(std::uint8_t* out, Type type, std::uint32_t seq, std::uint16_t vehicle,
                        const std::string& text) {
  if (text.size() > kMaxDatagram - kHeaderSize - 2) return 0;
  Writer w = start(out, type, vehicle, seq);
  w.blob(text);
  return finish(w);
}
std::optional<TextRequest> decode_text(const std::uint8_t* d, std::size_t len) {
  Reader r{d, len};
  TextRequest m;
  m.text = r.blob();
  if (!r.done()) return std::nullopt;
  return m;
}
std::size_t encode(std::uint8_t* out, std::uint32_t seq, std::uint16_t vehicle, const Pose& m) {
  Writer w = start(out, Type::kPose, vehicle, seq);
  w.u64(static_cast<std::uint64_t>(m.sim_time_ns));
  w.vec(m.p_ned_m);
  w.vec(m.v_ned_m_s);
  w.quat(m.q_ned_body);
  w.vec(m.omega_body_rad_s);
  return finish(w);
}
std::size_t encode(std::uint8_t* out, std::uint32_t seq, std::uint16_t vehicle, const Reaction& m) {
  Writer w = start(out, Type::kReaction, vehicle, seq);
  w.u64(static_cast<std::uint64_t>(m.sim_time_ns));
  w.vec(m.force_ned_n);
  w.vec(m.torque_body_n_m);
  w.f64(m.ground_z_below_ned_m);
  w.u16(m.contacts);
  w.u16(m.events);
  w.u32(m.server_ns);
  return finish(w);
}
std::size_t encode(std::uint8_t* out, std::uint32_t seq, std::uint16_t vehicle, const Event& m) {
  Writer w = start(out, Type::kEvent, vehicle, seq);
  w.u64(static_cast<std::uint64_t>(m.sim_time_ns));
  w.u8(m.begin ? 1 : 0);
  w.text(m.obstacle, 32);
  w.vec(m.normal_ned);
  w.f64(m.approach_speed_m_s);
  w.f64(m.impulse_n_s);
  return finish(w);
}

// sensors: a presence bitmask, then each part that fired
//   bit 0 ranges: u8 n, n x (u8 updated|valid<<1, f64 distance)
//   bit 1 lidar: u8 n, n x f32 (< 0: nothing)
//   bit 2 microphone: u8 n, n x f64
//   bit 3 areas: u32 inside, u32 entered, u32 left
//   bit 4 detector: u8 detected, f64 distance, f64 strength
std::size_t encode_sensors(std::uint8_t* out, std::uint32_t seq, std::uint16_t vehicle, const WorldSensorsConfig& c,
                           std::size_t sounds, std::size_t areas, const WorldSensorOutputs& o) {
  (void)areas;
  Writer w = start(out, Type::kSensors, vehicle, seq);
  w.u64(static_cast<std::uint64_t>(o.t_ns));
  bool any_range = false;
  for (std::size_t i = 0; i < c.ranges.size(); ++i) any_range = any_range || o.ranges[i].updated;
  const std::uint8_t mask =
      static_cast<std::uint8_t>((any_range ? 1 : 0) | (o.lidar_updated ? 2 : 0) | (o.microphone_updated ? 4 : 0) |
                                (o.areas_updated ? 8 : 0) | (o.detector_updated ? 16 : 0));
  w.u8(mask);
  if (mask & 1) {
    w.u8(static_cast<std::uint8_t>(c.ranges.size()));
    for (std::size_t i = 0; i < c.ranges.size(); ++i) {
      w.u8(static_cast<std::uint8_t>((o.ranges[i].updated ? 1 : 0) | (o.ranges[i].valid ? 2 : 0)));
      w.f64(o.ranges[i].distance_m);
    }
  }
  if (mask & 2) {
    w.u8(static_cast<std::uint8_t>(c.lidar.beams));
    for (int k = 0; k < c.lidar.beams; ++k) w.f32(static_cast<float>(o.lidar_m[static_cast<std::size_t>(k)]));
  }
  if (mask & 4) {
    w.u8(static_cast<std::uint8_t>(sounds));
    for (std::size_t i = 0; i < sounds; ++i) w.f64(o.sound_w_m2[i]);
  }
  if (mask & 8) {
    w.u32(o.inside);
    w.u32(o.entered);
    w.u32(o.left);
  }
  if (mask & 16) {
    w.u8(o.detected ? 1 : 0);
    w.f64(o.detector_distance_m);
    w.f64(o.detector_strength);
  }
  return finish(w);
}

std::optional<WorldInfo> decode_world_info(const std::uint8_t* d, std::size_t len) {
  Reader r{d, len};
  WorldInfo m;
  m.name = r.text(64);
  m.vehicles = r.u16();
  m.objects = r.u16();
  m.obstacle_geoms = r.u32();
  if (!r.done()) return std::nullopt;
  return m;
}
std::optional<CreateVehicle> decode_create_vehicle(const std::uint8_t* d, std::size_t len) {
  Reader r{d, len};
  CreateVehicle m;
  m.name = r.text(32);
  m.model = r.text(256);
  m.p_ned_m = r.vec();
  m.q_ned_body = r.quat();
  m.world_sensors_yaml = r.blob();
  if (!r.done() || m.name.empty() || m.model.empty()) return std::nullopt;
  return m;
}
std::optional<VehicleCreated> decode_vehicle_created(const std::uint8_t* d, std::size_t len) {
  Reader r{d, len};
  VehicleCreated m;
  m.channel_port = r.u16();
  if (!r.done() || m.channel_port == 0) return std::nullopt;
  return m;
}
std::optional<Error> decode_error(const std::uint8_t* d, std::size_t len) {
  Reader r{d, len};
  Error m;
  m.code = r.u16();
  m.text = r.blob();
  if (!r.done()) return std::nullopt;
  return m;
}
std::optional<DriveObject> decode_drive_object(const std::uint8_t* d, std::size_t len) {
  Reader r{d, len};
  DriveObject m;
  m.name = r.text(32);
  m.sim_time_ns = static_cast<TimeNs>(r.u64());
  m.p_ned_m = r.vec();
  m.q_ned_body = r.quat();
  m.v_ned_m_s = r.vec();
  m.omega_body_rad_s = r.vec();
  if (!r.done() || m.name.empty()) return std::nullopt;
  return m;
}
std::optional<Pose> decode_pose(const std::uint8_t* d, std::size_t len) {
  Reader r{d, len};
  Pose m;
  m.sim_time_ns = static_cast<TimeNs>(r.u64());
  m.p_ned_m = r.vec();
  m.v_ned_m_s = r.vec();
  m.q_ned_body = r.quat();
  m.omega_body_rad_s = r.vec();
  if (!r.done() || m.sim_time_ns < 0) return std::nullopt;
  return m;
}
std::optional<Reaction> decode_reaction(const std::uint8_t* d, std::size_t len) {
  Reader r{d, len};
  Reaction m;
  m.sim_time_ns = static_cast<TimeNs>(r.u64());
  m.force_ned_n = r.vec();
  m.torque_body_n_m = r.vec();
  m.ground_z_below_ned_m = r.f64();
  m.contacts = r.u16();
  m.events = r.u16();
  m.server_ns = r.u32();
  if (!r.done()) return std::nullopt;
  return m;
}
std::optional<Event> decode_event(const std::uint8_t* d, std::size_t len) {
  Reader r{d, len};
  Event m;
  m.sim_time_ns = static_cast<TimeNs>(r.u64());
  const std::uint8_t b = r.u8();
  m.begin = b == 1;
  m.obstacle = r.text(32);
  m.normal_ned = r.vec();
  m.approach_speed_m_s = r.f64();
  m.impulse_n_s = r.f64();
  if (!r.done() || b > 1) return std::nullopt;
  return m;
}
bool decode_sensors(const std::uint8_t* d, std::size_t len, WorldSensorOutputs& o, std::size_t* ranges,
                    std::size_t* lidar_beams, std::size_t* sounds) {
  Reader r{d, len};
  WorldSensorOutputs v = o;
  v.t_ns = static_cast<TimeNs>(r.u64());
  const std::uint8_t mask = r.u8();
  if (mask & ~31u) return false;
  for (auto& x : v.ranges) x.updated = false;
  v.lidar_updated = v.microphone_updated = v.areas_updated = v.detector_updated = false;
  v.entered = v.left = 0;
  if (mask & 1) {
    const std::size_t n = r.u8();
    if (n > v.ranges.size()) return false;
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint8_t f = r.u8();
      v.ranges[i].updated = (f & 1) != 0;
      v.ranges[i].valid = (f & 2) != 0;
      v.ranges[i].distance_m = r.f64();
    }
    if (ranges) *ranges = n;
  }
  if (mask & 2) {
    const std::size_t n = r.u8();
    if (n > v.lidar_m.size()) return false;
    for (std::size_t k = 0; k < n; ++k) v.lidar_m[k] = r.f32();
    v.lidar_updated = true;
    if (lidar_beams) *lidar_beams = n;
  }
  if (mask & 4) {
    const std::size_t n = r.u8();
    if (n > v.sound_w_m2.size()) return false;
    for (std::size_t i = 0; i < n; ++i) v.sound_w_m2[i] = r.f64();
    v.microphone_updated = true;
    if (sounds) *sounds = n;
  }
  if (mask & 8) {
    v.inside = r.u32();
    v.entered = r.u32();
    v.left = r.u32();
    v.areas_updated = true;
  }
  if (mask & 16) {
    v.detected = r.u8() != 0;
    v.detector_distance_m = r.f64();
    v.detector_strength = r.f64();
    v.detector_updated = true;
  }
  if (!r.done()) return false;
  o = v;
  return true;
}

}  // namespace hilsim::world::proto
