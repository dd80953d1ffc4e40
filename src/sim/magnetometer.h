#pragma once
// Simulated 3-axis magnetometer in the body frame (FRD), gauss:
// B_body = R_body_ned B_ned, with scale factor, bias (constant + turn-on +
// drift: hard iron) and white noise (sensor_noise.h), delayed by
// delay_samples outputs and clipped to +-range. Called only at its output
// steps (due()). Defaults follow PX4's Gazebo SITL magnetometer plugin.
//
// Thread safety: none; one per vehicle.

#include <cstdint>

#include "common/time.h"
#include "math/random.h"
#include "math/types.h"
#include "sim/sensor_noise.h"

namespace hilsim::sim {

struct MagnetometerConfig {
  bool enabled = true;
  double rate_hz = 50.0;
  int delay_samples = 0;
  NoiseModelConfig noise{0.0004, 6.4e-06, 600.0, 0.0};  // gauss
  Vec3 constant_bias_gauss = Vec3::Zero();
  Vec3 scale = Vec3::Ones();
  double range_gauss = 4.0;
};

struct MagSample {
  TimeNs t_ns = 0;
  Vec3 field_frd_gauss = Vec3::Zero();
};

class Magnetometer {
 public:
  Magnetometer(const MagnetometerConfig& config, double sim_rate_hz, std::uint64_t seed);

  std::uint32_t divisor() const { return divisor_; }
  bool due(std::uint64_t step_index) const { return step_index % divisor_ == 0; }

  // one output from the attitude and the Earth field (NED, gauss)
  const MagSample& measure(TimeNs t_ns, const Quat& q_ned_body, const Vec3& field_ned_gauss);
  const MagSample& sample() const { return sample_; }
  Vec3 bias() const { return noise_.bias(); }
  // fault injection: white noise times `scale`
  void set_noise_scale(double scale) { noise_.set_white_scale(scale); }

 private:
  MagnetometerConfig config_;
  std::uint32_t divisor_;
  Rng rng_;
  NoiseChannel3 noise_;
  DelayLine<Vec3> delay_;
  MagSample sample_;
};

}  // namespace hilsim::sim
