#include "sim/sensor_noise.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace hilsim::sim {

NoiseChannel::NoiseChannel(const NoiseModelConfig& config, double constant_bias, double sample_rate_hz, Rng& rng) {
  if (!(sample_rate_hz > 0.0)) throw std::invalid_argument("NoiseChannel: sample rate must be positive");
  if (config.noise_density < 0.0 || config.bias_random_walk < 0.0 || config.bias_correlation_time_s < 0.0 ||
      config.turn_on_bias_stddev < 0.0)
    throw std::invalid_argument("NoiseChannel: noise parameters must be non-negative");
  // the drift is stepped every drift_every_ samples (at most kMaxDriftRateHz), exactly over that interval
  drift_every_ = std::max(1, static_cast<int>(std::floor(sample_rate_hz / kMaxDriftRateHz)));
  const double dt = drift_every_ / sample_rate_hz;
  white_sigma_ = config.noise_density * std::sqrt(sample_rate_hz);
  if (config.bias_correlation_time_s > 0.0) {
    const double tau = config.bias_correlation_time_s;
    drift_phi_ = std::exp(-dt / tau);
    drift_sigma_ = config.bias_random_walk * std::sqrt(0.5 * tau * (1.0 - drift_phi_ * drift_phi_));
  } else {
    drift_phi_ = 1.0;
    drift_sigma_ = config.bias_random_walk * std::sqrt(dt);
  }
  constant_bias_ = constant_bias + (config.turn_on_bias_stddev > 0.0 ? rng.gaussian(config.turn_on_bias_stddev) : 0.0);
}

double NoiseChannel::apply(double truth, Rng& rng) {
  const double out =
      truth + constant_bias_ + drift_ + (white_sigma_ > 0.0 ? white_scale_ * white_sigma_ * rng.gaussian() : 0.0);
  if (drift_sigma_ > 0.0 && ++drift_count_ >= drift_every_) {
    drift_count_ = 0;
    drift_ = drift_phi_ * drift_ + drift_sigma_ * rng.gaussian();
  }
  return out;
}

NoiseChannel3::NoiseChannel3(const NoiseModelConfig& config, const Vec3& constant_bias, double sample_rate_hz,
                             Rng& rng) {
  for (int i = 0; i < 3; ++i) c_[i] = NoiseChannel(config, constant_bias[i], sample_rate_hz, rng);
}

Vec3 NoiseChannel3::apply(const Vec3& truth, Rng& rng) {
  return Vec3(c_[0].apply(truth.x(), rng), c_[1].apply(truth.y(), rng), c_[2].apply(truth.z(), rng));
}

std::uint32_t sensor_rate_divisor(const std::string& sensor_name, double rate_hz, double sim_rate_hz) {
  std::ostringstream msg;
  if (!(sim_rate_hz > 0.0) || !std::isfinite(sim_rate_hz)) {
    msg << sensor_name << ": simulation rate must be positive, got " << sim_rate_hz << " Hz";
    throw std::invalid_argument(msg.str());
  }
  if (!(rate_hz > 0.0) || rate_hz > sim_rate_hz) {
    msg << sensor_name << ": rate " << rate_hz << " Hz must be in (0, " << sim_rate_hz << "] Hz (the simulation rate)";
    throw std::invalid_argument(msg.str());
  }
  const double ratio = sim_rate_hz / rate_hz;
  const double divisor = std::round(ratio);
  if (std::abs(ratio - divisor) > 1e-9 * ratio) {
    msg << sensor_name << ": rate " << rate_hz << " Hz does not divide the simulation rate " << sim_rate_hz
        << " Hz (ratio " << ratio << "); pick a rate sim_rate / N for an integer N, e.g. "
        << sim_rate_hz / std::floor(ratio) << " or " << sim_rate_hz / std::ceil(ratio) << " Hz";
    throw std::invalid_argument(msg.str());
  }
  return static_cast<std::uint32_t>(divisor);
}

}  // namespace hilsim::sim
