#include "sim/environment.h"

#include <cmath>

namespace hilsim::sim {

Environment::Environment(const EnvironmentConfig& config, const WorldQuery* world)
    : config_(config),
      geodesy_(config.origin),
      world_(world),
      flat_ground_(0.0),
      wind_(config.wind, Rng::derive_seed(config.seed, 0x57494e44)) {
  // magnetic field at the origin
  const MagneticFieldConfig& m = config_.magnetic;
  if (m.source == MagneticFieldConfig::Source::kFixed) {
    field_ned_gauss_ = m.fixed_ned_gauss;
  } else {
    const geo::WorldMagneticModel wmm = m.cof_path.empty()
                                            ? geo::WorldMagneticModel::builtin()
                                            : geo::WorldMagneticModel(geo::load_wmm_cof_file(m.cof_path));
    field_ned_gauss_ =
        wmm.field_ned_gauss(config_.origin.lat_deg, config_.origin.lon_deg, config_.origin.alt_m, m.decimal_year);
  }
  // gravity: normal gravity at the origin and its vertical gradient (central difference over +-100 m)
  if (config_.gravity == EnvironmentConfig::GravityModel::kWgs84) {
    const double lat = config_.origin.lat_deg, h = config_.origin.alt_m;
    gravity_origin_m_s2_ = geo::normal_gravity_m_s2(lat, h);
    gravity_gradient_s2_ =
        (geo::normal_gravity_m_s2(lat, h + 100.0) - geo::normal_gravity_m_s2(lat, h - 100.0)) / 200.0;
  }
}

Vec3 Environment::gravity_ned_m_s2(const Vec3& p_ned_m) const {
  // altitude above the origin is -z
  return Vec3(0.0, 0.0, gravity_origin_m_s2_ - gravity_gradient_s2_ * p_ned_m.z());
}

Vec3 Environment::magnetic_field_ned_gauss(const Vec3&) const { return field_ned_gauss_; }

EnvironmentSample Environment::sample(const Vec3& p_ned_m, TimeNs t_ns) {
  EnvironmentSample s;
  s.ground_z_ned_m = world().ground_z_below_ned_m(p_ned_m);
  wind_.advance(t_ns, s.ground_z_ned_m - p_ned_m.z());
  s.wind_ned_m_s = wind_.wind_ned_m_s();
  s.gravity_ned_m_s2 = gravity_ned_m_s2(p_ned_m);
  s.air_density_kg_m3 = atmosphere(p_ned_m).density_kg_m3;
  return s;
}

}  // namespace hilsim::sim
