#pragma once
// Simulated barometer: static pressure and temperature of the ISA at the
// vehicle's altitude (origin altitude - p_ned.z), with a drifting pressure
// bias and white noise on both, delayed by delay_samples outputs. Reports
// pressure (hPa), temperature (deg C) and the pressure altitude (m, ISA
// inverse of the measured pressure) as HIL_SENSOR carries them. PX4 declares
// a perfectly constant barometer stale, so the default noise is non-zero.
//
// Thread safety: none; one per vehicle.

#include <cstdint>

#include "common/time.h"
#include "math/random.h"
#include "sim/sensor_noise.h"

namespace hilsim::sim {

struct BarometerConfig {
  bool enabled = true;
  double rate_hz = 50.0;
  int delay_samples = 0;
  // pressure errors (Pa): sigma 2.1 Pa (about 0.18 m) at 50 Hz; drift bounded near 3 Pa
  NoiseModelConfig pressure_noise{0.3, 0.1, 1800.0, 0.0};
  double pressure_constant_bias_pa = 0.0;
  // temperature errors (K)
  NoiseModelConfig temperature_noise{0.01, 0.0, 0.0, 0.0};
  double temperature_offset_k = 0.0;  // e.g. board self-heating
};

struct BaroSample {
  TimeNs t_ns = 0;
  double pressure_hpa = 1013.25;
  double temperature_c = 15.0;
  double pressure_altitude_m = 0.0;
};

class Barometer {
 public:
  Barometer(const BarometerConfig& config, double sim_rate_hz, std::uint64_t seed);

  std::uint32_t divisor() const { return divisor_; }
  bool due(std::uint64_t step_index) const { return step_index % divisor_ == 0; }

  // one output at a geometric altitude above mean sea level
  const BaroSample& measure(TimeNs t_ns, double altitude_msl_m);
  const BaroSample& sample() const { return sample_; }
  double pressure_bias_pa() const { return pressure_noise_.bias(); }
  // fault injection: white noise times `scale`
  void set_noise_scale(double scale) {
    pressure_noise_.set_white_scale(scale);
    temperature_noise_.set_white_scale(scale);
  }

 private:
  BarometerConfig config_;
  std::uint32_t divisor_;
  Rng rng_;
  NoiseChannel pressure_noise_, temperature_noise_;
  DelayLine<BaroSample> delay_;
  BaroSample sample_;
};

}  // namespace hilsim::sim
