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
  if (out_.updated & f::kImu) {
    out_.imu.accel_frd_m_s2 += faults_.accel_bias_frd_m_s2;
    out_.imu.gyro_frd_rad_s += faults_.gyro_bias_frd_rad_s;
  }
  if (mag_ && mag_->due(step_index)) {
    // a stuck sensor still reports, at its rate, the same value
    if (faults_.mag_stuck)
      out_.mag.t_ns = t_ns;
    else
      out_.mag = mag_->measure(t_ns, s.q_ned_body, env.magnetic_field_ned_gauss(s.p_ned_m));
    out_.updated |= f::kMag;
  }
  if (baro_ && baro_->due(step_index)) {
    if (faults_.baro_drift_m_s != 0.0) {
      if (baro_drift_from_ns_ < 0) baro_drift_from_ns_ = t_ns;
      baro_offset_m_ = baro_base_m_ + faults_.baro_drift_m_s * ns_to_s(t_ns - baro_drift_from_ns_);
    }
    if (faults_.baro_stuck)
      out_.baro.t_ns = t_ns;
    else
      out_.baro = baro_->measure(t_ns, env.altitude_msl_m(s.p_ned_m) + baro_offset_m_);
    out_.updated |= f::kBaro;
  }
  if (airspeed_ && airspeed_->due(step_index)) {
    const AtmosphereSample air = env.atmosphere(s.p_ned_m);
    out_.airspeed = airspeed_->measure(t_ns, s.q_ned_body, s.v_ned_m_s, env_sample.wind_ned_m_s, air.density_kg_m3,
                                       air.temperature_k);
    out_.updated |= f::kAirspeed;
  }
  if (gps_ && gps_->due(step_index)) {
    out_.gps = gps_->measure(t_ns, s.p_ned_m + faults_.gps_offset_ned_m, s.v_ned_m_s, env.geodesy());
    if (faults_.gps_jamming) {
      out_.gps.fix_type = 1;
      out_.gps.satellites_visible = 2;
      out_.gps.eph_m = 100.0;
      out_.gps.epv_m = 100.0;
    }
    out_.gps_updated = true;
  }
  if (range_ && range_->due(step_index)) {
    out_.range = range_->measure(t_ns, s, world);
    if (faults_.range_dropout) out_.range.valid = false;
    out_.range_updated = true;
  }
  if (flow_ && flow_->due(step_index)) {
    out_.optical_flow = flow_->measure(t_ns, s, world);
    if (faults_.flow_dropout) out_.optical_flow.quality = 0;
    out_.optical_flow_updated = true;
  }
}

void SensorSuite::set_noise_scale(double scale) {
  if (imu_) imu_->set_noise_scale(scale);
  if (mag_) mag_->set_noise_scale(scale);
  if (baro_) baro_->set_noise_scale(scale);
  gps_noise_scale_ = scale;
  if (gps_) gps_->set_noise_scale(faults_.gps_jamming ? 100.0 * scale : scale);
}

void SensorSuite::set_faults(const SensorFaults& faults) {
  if (faults.baro_drift_m_s != faults_.baro_drift_m_s) {
    // a new rate walks on from where the old one left the offset; none: back to the truth
    if (faults.baro_drift_m_s == 0.0) baro_offset_m_ = 0.0;
    baro_base_m_ = baro_offset_m_;
    baro_drift_from_ns_ = -1;
  }
  faults_ = faults;
  if (gps_) gps_->set_noise_scale(faults_.gps_jamming ? 100.0 * gps_noise_scale_ : gps_noise_scale_);
}

}  // namespace hilsim::sim
