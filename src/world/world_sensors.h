#pragma once
// Sensors that read the world (paper §5: distance, sound and area sensors),
// sampled on sim steps like the Simulation Engine's sensors (a sensor at
// rate r fires on the steps where k % (sim_rate / r) == 0), with seeded
// noise, so lockstep runs repeat bit for bit.
//
//   ranges      rangefinders / ultrasound in any direction: the shortest of
//               `rays` rays (the axis and the rest spread evenly over the cone)
//   lidar       a scan of `beams` x `layers` rays over `fov_deg` (level with
//               the horizon, turning with the heading) and `vertical_fov_deg`,
//               reported in sectors as OBSTACLE_DISTANCE does (72 at most):
//               each sector's nearest return over its layers
//   microphone  intensity (W/m^2) of every sound source at the vehicle
//   areas       inside/outside each of the world's areas, with enter/exit events
//   detector    distance to the nearest object tagged `tag` within range_m,
//               and a strength 1 - d / range_m (a "metal detector")
//
// Scenario keys, per vehicle (`world_sensors:`):
//   ranges: [{name: front, direction_frd: [1, 0, 0], position_frd_m: [0.1, 0, 0],
//             min_m: 0.2, max_m: 20, cone_deg: 0, rays: 1, rate_hz: 20, noise_m: 0.01,
//             type: laser | ultrasound}]
//   lidar: {beams: 72, fov_deg: 360, layers: 1, vertical_fov_deg: 0, rate_hz: 10, min_m: 0.2, max_m: 30,
//           noise_m: 0.02}
//   microphone: {rate_hz: 10, noise_fraction: 0.02}
//   areas: {rate_hz: 10}
//   detector: {tag: mine, range_m: 3, rate_hz: 10}
//
// Frames and units: directions and mounts in body FRD, metres.
// Thread safety: none; one per vehicle, on its sim thread.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "common/config.h"
#include "common/time.h"
#include "math/random.h"
#include "sim/vehicle_state.h"
#include "world/world.h"

namespace hilsim::world {

struct RangeBeamConfig {
  std::string name = "range";
  Vec3 position_frd_m = Vec3::Zero();
  Vec3 direction_frd = Vec3::UnitX();
  double min_m = 0.2, max_m = 20.0;
  double cone_deg = 0.0;  // full beam angle
  int rays = 1;
  double rate_hz = 20.0;
  double noise_m = 0.01;
  bool ultrasound = false;
};

struct LidarConfig {
  bool enabled = false;
  int beams = 72;  // sectors reported (<= 72)
  double fov_deg = 360.0;  // centred on the nose
  int layers = 1;  // a 3D lidar: layers spread over vertical_fov_deg; a sector reports its nearest return
  double vertical_fov_deg = 0.0;  // centred on the horizon
  double rate_hz = 10.0;
  double min_m = 0.2, max_m = 30.0;
  double noise_m = 0.02;
  Vec3 position_frd_m = Vec3::Zero();
};

struct MicrophoneConfig {
  bool enabled = false;
  double rate_hz = 10.0;
  double noise_fraction = 0.02;  // relative white noise
};

struct AreaSensorConfig {
  bool enabled = false;
  double rate_hz = 10.0;
};

struct DetectorConfig {
  bool enabled = false;
  std::string tag;
  double range_m = 3.0;
  double rate_hz = 10.0;
};

struct WorldSensorsConfig {
  static constexpr int kMaxRanges = 8;
  std::vector<RangeBeamConfig> ranges;
  LidarConfig lidar;
  MicrophoneConfig microphone;
  AreaSensorConfig areas;
  DetectorConfig detector;
  std::uint64_t seed = 1;
};

// throws ConfigError naming file, line and key; rates must divide sim_rate_hz
WorldSensorsConfig read_world_sensors_config(const ConfigNode& node, double sim_rate_hz);

struct WorldSensorOutputs {
  static constexpr int kMaxSounds = 8;
  static constexpr int kMaxAreas = 32;
  static constexpr int kMaxSectors = 72;
  struct Range {
    bool updated = false;
    bool valid = false;  // something within [min, max]
    double distance_m = 0;
  };
  std::array<Range, WorldSensorsConfig::kMaxRanges> ranges{};
  bool lidar_updated = false;
  std::array<double, kMaxSectors> lidar_m{};  // < 0: nothing within max
  bool microphone_updated = false;
  std::array<double, kMaxSounds> sound_w_m2{};
  bool areas_updated = false;
  std::uint32_t inside = 0;  // bit i: inside area i
  std::uint32_t entered = 0, left = 0;  // changes at this update
  bool detector_updated = false;
  bool detected = false;
  double detector_distance_m = 0, detector_strength = 0;
  TimeNs t_ns = 0;
};

class WorldSensors {
 public:
  WorldSensors(const WorldSensorsConfig& config, double sim_rate_hz, const World& world);
  const WorldSensorsConfig& config() const { return config_; }
  bool any() const { return any_; }

  // after step k (state x at time t): sensors due at this step sample the world
  const WorldSensorOutputs& update(std::uint64_t step, TimeNs t_ns, const sim::RigidBodyState& x,
                                   const VehicleWorld& view);
  const WorldSensorOutputs& outputs() const { return out_; }

 private:
  bool due(std::uint64_t step, double rate_hz) const;

  WorldSensorsConfig config_;
  double sim_rate_hz_;
  std::size_t sounds_ = 0, areas_ = 0;
  bool any_ = false;
  Rng rng_;
  WorldSensorOutputs out_;
  // the cone's rays per beam, body FRD
  std::vector<std::vector<Vec3>> beam_rays_;
};

}  // namespace hilsim::world
