#pragma once
// MAVLink for what the world's sensors and contacts report (docs/world.md):
//   range beam i   DISTANCE_SENSOR, id i + 1, orientation from its direction
//   lidar          OBSTACLE_DISTANCE, body FRD sectors centred on the nose
//   microphone     NAMED_VALUE_FLOAT "snd_NAME" (W/m^2, name cut to 10 chars)
//   detector       NAMED_VALUE_FLOAT "det_dist" (m) and "det_str" (0..1)
//   area change    NAMED_VALUE_INT "area_NAME" (1 inside, 0 outside) and a STATUSTEXT
//   collision      STATUSTEXT (warning) "collision: hit 'NAME' at 4.5 m/s"
// sent from the vehicle's system id, component 158 (MAV_COMP_ID_PERIPHERAL).
//
// Thread safety: none; one per vehicle, on its sim thread.

#include <cstdint>
#include <string>

#include "mavlink/frame.h"
#include "world/world_sensors.h"

namespace hilsim::runtime {

// MAV_SENSOR_ORIENTATION for a body direction: the six axes, else 100 (custom)
std::uint8_t sensor_orientation(const Vec3& direction_frd);

class WorldMessages {
 public:
  static constexpr std::uint8_t kComponent = 158;
  explicit WorldMessages(std::uint8_t sysid) : sysid_(sysid) {}

  mavlink::Frame range(int index, const world::RangeBeamConfig& beam, const world::WorldSensorOutputs::Range& r,
                       std::uint64_t time_usec);
  mavlink::Frame obstacle_distance(const world::LidarConfig& lidar, const world::WorldSensorOutputs& o,
                                   std::uint64_t time_usec);
  mavlink::Frame named_float(const std::string& name, double value, std::uint64_t time_usec);
  mavlink::Frame named_int(const std::string& name, std::int32_t value, std::uint64_t time_usec);
  mavlink::Frame status_text(std::uint8_t severity, const char* text);

 private:
  std::uint8_t next_seq() { return seq_++; }
  std::uint8_t sysid_;
  std::uint8_t seq_ = 0;
};

}  // namespace hilsim::runtime
