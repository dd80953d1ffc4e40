#pragma once
// Simulated downward rangefinder (DISTANCE_SENSOR, orientation PITCH_270):
// casts a ray from the sensor position along the body down axis through the
// WorldQuery and reports the distance along that axis (on flat ground
// height / (cos roll cos pitch)) with white noise, delayed by delay_samples
// outputs.
//
// Out of range: when nothing is hit within max_distance_m the reading is
// invalid and distance_m = max_distance_m + 1 (outside the valid interval,
// so a consumer that only looks at the number also rejects it); when the hit
// is closer than min_distance_m the reading is invalid and carries the
// (noisy) measured distance.
//
// Thread safety: none; one per vehicle.

#include <cstdint>
#include <optional>

#include "common/time.h"
#include "math/random.h"
#include "math/types.h"
#include "sim/sensor_noise.h"
#include "sim/vehicle_state.h"
#include "sim/world_query.h"

namespace hilsim::sim {

struct RangefinderConfig {
  bool enabled = false;
  double rate_hz = 50.0;
  int delay_samples = 0;
  double min_distance_m = 0.1;
  double max_distance_m = 40.0;
  NoiseModelConfig noise{0.003, 0.0, 0.0, 0.0};  // m: sigma about 2 cm at 50 Hz
  Vec3 position_frd_m = Vec3::Zero();  // mount point on the body
};

struct RangeSample {
  TimeNs t_ns = 0;
  double distance_m = 0.0;
  bool valid = false;
  double min_distance_m = 0.0;
  double max_distance_m = 0.0;
};

class Rangefinder {
 public:
  Rangefinder(const RangefinderConfig& config, double sim_rate_hz, std::uint64_t seed);

  std::uint32_t divisor() const { return divisor_; }
  bool due(std::uint64_t step_index) const { return step_index % divisor_ == 0; }

  const RangeSample& measure(TimeNs t_ns, const RigidBodyState& state, const WorldQuery& world);
  const RangeSample& sample() const { return sample_; }

 private:
  RangefinderConfig config_;
  std::uint32_t divisor_;
  Rng rng_;
  NoiseChannel noise_;
  DelayLine<RangeSample> delay_;
  RangeSample sample_;
};

// distance along the body down axis from `state` (plus a body offset) to the world, if within max_m
std::optional<double> body_down_raycast(const RigidBodyState& state, const Vec3& offset_frd_m, const WorldQuery& world,
                                        double max_m);

}  // namespace hilsim::sim
