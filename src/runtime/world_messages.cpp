#include "runtime/world_messages.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "mavlink/encoder.h"
#include "mavlink/messages.h"

namespace hilsim::runtime {
namespace {

std::uint16_t cm(double m) { return static_cast<std::uint16_t>(std::clamp(std::lround(m * 100.0), 0L, 65534L)); }

template <std::size_t N>
void copy_name(std::array<char, N>& out, const std::string& name) {
  out.fill(0);
  std::memcpy(out.data(), name.data(), std::min(N, name.size()));
}

}  // namespace

std::uint8_t sensor_orientation(const Vec3& d) {
  const Vec3 u = d.normalized();
  struct Axis {
    Vec3 v;
    std::uint8_t id;
  };
  // MAV_SENSOR_ROTATION_NONE, YAW_90, YAW_180, YAW_270, PITCH_90 (up), PITCH_270 (down)
  static const Axis axes[] = {{Vec3(1, 0, 0), 0},  {Vec3(0, 1, 0), 2},   {Vec3(-1, 0, 0), 4},
                              {Vec3(0, -1, 0), 6}, {Vec3(0, 0, -1), 24}, {Vec3(0, 0, 1), 25}};
  for (const Axis& a : axes)
    if (u.dot(a.v) > 0.9999) return a.id;
  return 100;  // MAV_SENSOR_ROTATION_CUSTOM: the quaternion field says how
}

mavlink::Frame WorldMessages::range(int index, const world::RangeBeamConfig& beam,
                                    const world::WorldSensorOutputs::Range& r, std::uint64_t time_usec) {
  mavlink::DistanceSensor m;
  m.time_boot_ms = static_cast<std::uint32_t>(time_usec / 1000);
  m.min_distance = cm(beam.min_m);
  m.max_distance = cm(beam.max_m);
  m.current_distance = cm(r.valid ? r.distance_m : beam.max_m + 0.01);
  m.type = beam.ultrasound ? 1 : 0;  // MAV_DISTANCE_SENSOR_ULTRASOUND : LASER
  m.id = static_cast<std::uint8_t>(index + 1);
  m.orientation = sensor_orientation(beam.direction_frd);
  m.covariance = static_cast<std::uint8_t>(std::clamp(std::lround(beam.noise_m * beam.noise_m * 1e4), 0L, 254L));
  const double fov = std::max(beam.cone_deg, 1.0) * kDegToRad;
  m.horizontal_fov = static_cast<float>(fov);
  m.vertical_fov = static_cast<float>(fov);
  if (m.orientation == 100) {
    const Quat q = Quat::FromTwoVectors(Vec3::UnitX(), beam.direction_frd);
    m.quaternion = {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()),
                    static_cast<float>(q.z())};
  }
  m.signal_quality = r.valid ? 100 : 1;
  return mavlink::pack(m, sysid_, kComponent, next_seq());
}

mavlink::Frame WorldMessages::obstacle_distance(const world::LidarConfig& l, const world::WorldSensorOutputs& o,
                                                std::uint64_t time_usec) {
  mavlink::ObstacleDistance m;
  m.time_usec = time_usec;
  m.sensor_type = 0;  // MAV_DISTANCE_SENSOR_LASER
  m.distances.fill(65535);  // unused sectors
  for (int k = 0; k < l.beams; ++k) {
    const double d = o.lidar_m[static_cast<std::size_t>(k)];
    m.distances[static_cast<std::size_t>(k)] = d < 0 ? static_cast<std::uint16_t>(cm(l.max_m) + 1) : cm(d);
  }
  const double width = l.fov_deg / l.beams;
  m.increment = static_cast<std::uint8_t>(std::clamp(std::lround(width), 0L, 255L));
  m.increment_f = static_cast<float>(width);
  m.min_distance = cm(l.min_m);
  m.max_distance = cm(l.max_m);
  m.angle_offset = static_cast<float>(-0.5 * l.fov_deg + 0.5 * width);
  m.frame = 12;  // MAV_FRAME_BODY_FRD
  return mavlink::pack(m, sysid_, kComponent, next_seq());
}

mavlink::Frame WorldMessages::named_float(const std::string& name, double value, std::uint64_t time_usec) {
  mavlink::NamedValueFloat m;
  m.time_boot_ms = static_cast<std::uint32_t>(time_usec / 1000);
  copy_name(m.name, name);
  m.value = static_cast<float>(value);
  return mavlink::pack(m, sysid_, kComponent, next_seq());
}

mavlink::Frame WorldMessages::named_int(const std::string& name, std::int32_t value, std::uint64_t time_usec) {
  mavlink::NamedValueInt m;
  m.time_boot_ms = static_cast<std::uint32_t>(time_usec / 1000);
  copy_name(m.name, name);
  m.value = value;
  return mavlink::pack(m, sysid_, kComponent, next_seq());
}

mavlink::Frame WorldMessages::status_text(std::uint8_t severity, const char* text) {
  mavlink::Statustext m;
  m.severity = severity;
  m.text.fill(0);
  // NUL-terminated only when shorter than the field
  std::memcpy(m.text.data(), text, std::min(m.text.size(), std::strlen(text)));
  return mavlink::pack(m, sysid_, kComponent, next_seq());
}

}  // namespace hilsim::runtime
