#include "sim/gps.h"

#include <cmath>
#include <stdexcept>

namespace hilsim::sim {

Gps::Gps(const GpsConfig& config, double sim_rate_hz, std::uint64_t seed)
    : config_(config),
      divisor_(sensor_rate_divisor("gps", config.rate_hz, sim_rate_hz)),
      rng_(seed),
      delay_(static_cast<std::size_t>(config.delay_samples < 0 ? 0 : config.delay_samples)) {
  if (config.delay_samples < 0) throw std::invalid_argument("gps: delay_samples must be >= 0");
  if (config.horizontal_gm_stddev_m < 0 || config.vertical_gm_stddev_m < 0 || config.horizontal_noise_stddev_m < 0 ||
      config.vertical_noise_stddev_m < 0 || config.horizontal_velocity_noise_stddev_m_s < 0 ||
      config.vertical_velocity_noise_stddev_m_s < 0 || !(config.gm_correlation_time_s > 0))
    throw std::invalid_argument("gps: noise sigmas must be >= 0 and the correlation time > 0");
  // exact first-order Gauss-Markov step at the output rate
  gm_phi_ = std::exp(-1.0 / (config.rate_hz * config.gm_correlation_time_s));
  const double gain = std::sqrt(1.0 - gm_phi_ * gm_phi_);
  gm_gain_h_ = config.horizontal_gm_stddev_m * gain;
  gm_gain_v_ = config.vertical_gm_stddev_m * gain;
  gm_error_ned_m_ =
      Vec3(config.horizontal_gm_stddev_m * rng_.gaussian(), config.horizontal_gm_stddev_m * rng_.gaussian(),
           config.vertical_gm_stddev_m * rng_.gaussian());
  const double sigma_h = std::hypot(config.horizontal_gm_stddev_m, config.horizontal_noise_stddev_m);
  const double sigma_v = std::hypot(config.vertical_gm_stddev_m, config.vertical_noise_stddev_m);
  eph_m_ = config.reported_eph_m > 0.0 ? config.reported_eph_m : std::sqrt(2.0) * sigma_h;
  epv_m_ = config.reported_epv_m > 0.0 ? config.reported_epv_m : sigma_v;
}

const GpsSample& Gps::measure(TimeNs t_ns, const Vec3& p_ned_m, const Vec3& v_ned_m_s, const geo::Geodesy& geodesy) {
  const GpsConfig& c = config_;
  // position: wandering error plus white noise
  gm_error_ned_m_ = Vec3(gm_phi_ * gm_error_ned_m_.x() + gm_gain_h_ * rng_.gaussian(),
                         gm_phi_ * gm_error_ned_m_.y() + gm_gain_h_ * rng_.gaussian(),
                         gm_phi_ * gm_error_ned_m_.z() + gm_gain_v_ * rng_.gaussian());
  const double k = noise_scale_;
  const Vec3 white(k * c.horizontal_noise_stddev_m * rng_.gaussian(), k * c.horizontal_noise_stddev_m * rng_.gaussian(),
                   k * c.vertical_noise_stddev_m * rng_.gaussian());
  const geo::GeodeticPosition g = geodesy.geodetic_from_ned(p_ned_m + gm_error_ned_m_ + white);

  GpsSample m;
  m.t_ns = t_ns;
  m.truth_t_ns = t_ns;
  m.lat_deg = g.lat_deg;
  m.lon_deg = g.lon_deg;
  m.alt_msl_m = g.alt_m;
  m.v_ned_m_s = v_ned_m_s + k * Vec3(c.horizontal_velocity_noise_stddev_m_s * rng_.gaussian(),
                                     c.horizontal_velocity_noise_stddev_m_s * rng_.gaussian(),
                                     c.vertical_velocity_noise_stddev_m_s * rng_.gaussian());
  m.ground_speed_m_s = std::hypot(m.v_ned_m_s.x(), m.v_ned_m_s.y());
  double course = std::atan2(m.v_ned_m_s.y(), m.v_ned_m_s.x()) * kRadToDeg;
  if (course < 0.0) course += 360.0;
  m.course_deg = course >= 360.0 ? 0.0 : course;
  m.fix_type = c.fix_type;
  m.eph_m = eph_m_;
  m.epv_m = epv_m_;
  m.satellites_visible = c.satellites_visible;

  sample_ = delay_.push(m);
  sample_.t_ns = t_ns;
  return sample_;
}

}  // namespace hilsim::sim
