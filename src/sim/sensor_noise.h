#pragma once
// Building blocks every simulated sensor uses: the error model of one
// measured quantity (white noise, drifting bias, turn-on bias), a fixed
// delay line, and the check that a sensor rate divides the simulation rate.
//
// Error model of one channel sampled at rate f (period dt = 1/f):
//   measured = truth + constant_bias + turn_on_bias + drift_k + sigma_w * n_k
//   sigma_w  = noise_density * sqrt(f)          (white noise density -> per-sample sigma)
//   drift_{k+1} = drift_k + bias_random_walk * sqrt(dt) * n'_k         (tau = 0: random walk)
//   drift_{k+1} = phi * drift_k + sigma_d * n'_k, phi = exp(-dt / tau),
//                 sigma_d = bias_random_walk * sqrt(tau / 2 * (1 - phi^2))   (tau > 0: Gauss-Markov,
//                 the bias-instability form PX4's Gazebo IMU plugin uses; stationary sigma
//                 bias_random_walk * sqrt(tau / 2))
// Units: noise_density [unit/sqrt(Hz)], bias_random_walk [unit/s/sqrt(Hz)] = [unit/sqrt(s)].
// The drift is stepped at most kMaxDriftRateHz (every floor(f / 50) samples,
// discretised exactly over that interval): a bias that wanders over hundreds
// of seconds does not move visibly in 20 ms, and the IMU saves half its
// Gaussian draws.
//
// Thread safety: none; each sensor owns its channels and generator.

#include <cstdint>
#include <string>
#include <vector>

#include "math/random.h"
#include "math/types.h"

namespace hilsim::sim {

inline constexpr double kMaxDriftRateHz = 50.0;

struct NoiseModelConfig {
  double noise_density = 0.0;
  double bias_random_walk = 0.0;
  double bias_correlation_time_s = 0.0;  // 0: pure random walk
  double turn_on_bias_stddev = 0.0;  // drawn once when the sensor is built
};

// One scalar channel's state. The generator is passed in so that a sensor's
// channels share its one seeded stream.
class NoiseChannel {
 public:
  NoiseChannel() = default;
  NoiseChannel(const NoiseModelConfig& config, double constant_bias, double sample_rate_hz, Rng& rng);

  // truth + bias + white noise; then advances the bias by one sample period
  double apply(double truth, Rng& rng);
  // the present total bias (constant + turn-on + drift)
  double bias() const { return constant_bias_ + drift_; }
  double white_sigma() const { return white_sigma_; }
  // fault injection: the white noise times `scale` (1: as configured); bias unchanged
  void set_white_scale(double scale) { white_scale_ = scale; }

 private:
  double constant_bias_ = 0.0;  // configured constant plus the turn-on draw
  double drift_ = 0.0;
  double white_sigma_ = 0.0;
  double white_scale_ = 1.0;
  double drift_phi_ = 1.0;
  double drift_sigma_ = 0.0;
  int drift_every_ = 1;
  int drift_count_ = 0;
};

// Three channels with one configuration, per-axis constant bias.
class NoiseChannel3 {
 public:
  NoiseChannel3() = default;
  NoiseChannel3(const NoiseModelConfig& config, const Vec3& constant_bias, double sample_rate_hz, Rng& rng);
  Vec3 apply(const Vec3& truth, Rng& rng);
  Vec3 bias() const { return Vec3(c_[0].bias(), c_[1].bias(), c_[2].bias()); }
  void set_white_scale(double scale) {
    for (NoiseChannel& c : c_) c.set_white_scale(scale);
  }

 private:
  NoiseChannel c_[3];
};

// A fixed delay of D samples in a ring buffer allocated once (D + 1 slots).
// push() stores the newest sample and returns the one pushed D calls ago;
// until D samples have passed it returns the first sample pushed.
template <typename T>
class DelayLine {
 public:
  explicit DelayLine(std::size_t delay_samples = 0) : slots_(delay_samples + 1) {}

  const T& push(const T& sample) {
    if (!primed_) {
      for (T& s : slots_) s = sample;
      primed_ = true;
    }
    slots_[write_] = sample;
    write_ = (write_ + 1) % slots_.size();
    return slots_[write_];
  }
  std::size_t delay_samples() const { return slots_.size() - 1; }

 private:
  std::vector<T> slots_;
  std::size_t write_ = 0;
  bool primed_ = false;
};

// sim_rate / rate as an integer; throws std::invalid_argument naming the
// sensor when the rate is not positive, above the sim rate, or not a divisor.
std::uint32_t sensor_rate_divisor(const std::string& sensor_name, double rate_hz, double sim_rate_hz);

// clamp each component to [-limit, limit]
inline Vec3 clip_symmetric(const Vec3& v, double limit) {
  return v.cwiseMax(Vec3::Constant(-limit)).cwiseMin(Vec3::Constant(limit));
}

}  // namespace hilsim::sim
