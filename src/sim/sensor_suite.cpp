#include "sim/sensor_suite.h"

namespace hilsim::sim {
namespace {

// fixed stream numbers: adding a sensor later does not change the others' noise
enum Stream : std::uint64_t { kImu = 1, kMag = 2, kBaro = 3, kGps = 4, kAirspeed = 5, kRange = 6, kFlow = 7 };

}  // namespace

SensorSuite::SensorSuite(const SensorSuiteConfig& config) : config_(config) {
  const double rate = config.sim_rate_hz;
  const std::uint64_t seed = config.seed;
  if (config.imu.enabled) imu_.emplace(config.imu, rate, Rng::derive_seed(seed, kImu));
  if (config.magnetometer.enabled) mag_.emplace(config.magnetometer, rate, Rng::derive_seed(seed, kMag));
  if (config.barometer.enabled) baro_.emplace(config.barometer, rate, Rng::derive_seed(seed, kBaro));
  if (config.gps.enabled) gps_.emplace(config.gps, rate, Rng::derive_seed(seed, kGps));
  if (config.airspeed.enabled) airspeed_.emplace(config.airspeed, rate, Rng::derive_seed(seed, kAirspeed));
  if (config.rangefinder.enabled) range_.emplace(config.rangefinder, rate, Rng::derive_seed(seed, kRange));
  if (config.optical_flow.enabled) flow_.emplace(config.optical_flow, rate, Rng::derive_seed(seed, kFlow));
}

void SensorSuite::update(std::uint64_t step_index, TimeNs t_ns, const KinematicSample& kin, const Environment& env,
                         const EnvironmentSample& env_sample, const WorldQuery& world) {
  namespace f = sensor_updated;
  const RigidBodyState& s = kin.state;
  out_.t_ns = t_ns;
  out_.updated = 0;
  out_.gps_updated = false;
  out_.range_updated = false;
  out_.optical_flow_updated = false;

  if (imu_ &&
      imu_->update(step_index, t_ns, specific_force_frd_m_s2(kin, env_sample.gravity_ned_m_s2), s.omega_body_rad_s)) {
    out_.imu = imu_->sample();
    out_.updated |= f::kImu;
  }
  if (mag_ && mag_->due(step_index)) {
    out_.mag = mag_->measure(t_ns, s.q_ned_body, env.magnetic_field_ned_gauss(s.p_ned_m));
    out_.updated |= f::kMag;
  }
  if (baro_ && baro_->due(step_index)) {
    out_.baro = baro_->measure(t_ns, env.altitude_msl_m(s.p_ned_m));
    out_.updated |= f::kBaro;
  }
  if (airspeed_ && airspeed_->due(step_index)) {
    const AtmosphereSample air = env.atmosphere(s.p_ned_m);
    out_.airspeed = airspeed_->measure(t_ns, s.q_ned_body, s.v_ned_m_s, env_sample.wind_ned_m_s, air.density_kg_m3,
                                       air.temperature_k);
    out_.updated |= f::kAirspeed;
  }
  if (gps_ && gps_->due(step_index)) {
    out_.gps = gps_->measure(t_ns, s.p_ned_m, s.v_ned_m_s, env.geodesy());
    out_.gps_updated = true;
  }
  if (range_ && range_->due(step_index)) {
    out_.range = range_->measure(t_ns, s, world);
    out_.range_updated = true;
  }
  if (flow_ && flow_->due(step_index)) {
    out_.optical_flow = flow_->measure(t_ns, s, world);
    out_.optical_flow_updated = true;
  }
}

void SensorSuite::set_noise_scale(double scale) {
  if (imu_) imu_->set_noise_scale(scale);
  if (mag_) mag_->set_noise_scale(scale);
  if (baro_) baro_->set_noise_scale(scale);
  if (gps_) gps_->set_noise_scale(scale);
}

}  // namespace hilsim::sim
