#pragma once
// The environment one vehicle flies in: scenario origin and WGS-84 geodesy,
// gravity, the ISA atmosphere, the Earth's magnetic field and the wind, plus
// the ground height from a WorldQuery (a FlatGround at z = 0 by default).
//
// sample(p, t) is what a dynamics model reads each step. It advances the wind
// model when t is later than the last sampled time (turbulence and gusts are
// stepped by the elapsed time, at the height above ground of this call's
// position); a repeated or earlier t returns the same wind. Give each vehicle
// its own Environment (seeded per vehicle) so each sees its own turbulence.
//
// Conventions: positions p_ned_m are in the local NED frame at the origin;
// altitude above mean sea level = origin altitude - p_ned_m.z (flat world).
// The magnetic field is evaluated once, at the origin, and taken as uniform
// over the scenario area (it changes by a few nT per km).
//
// Thread safety: sample() mutates the wind state; const methods are
// thread-safe when nothing calls sample() concurrently.

#include <cstdint>
#include <string>

#include "common/time.h"
#include "math/types.h"
#include "sim/atmosphere.h"
#include "geo/geodesy.h"
#include "geo/magnetic_field.h"
#include "sim/vehicle_state.h"
#include "sim/wind.h"
#include "sim/world_query.h"

namespace hilsim::sim {

// How the environment picks its field.
struct MagneticFieldConfig {
  enum class Source { kWorldMagneticModel, kFixed };
  Source source = Source::kWorldMagneticModel;
  // used when source == kFixed: jMAVSim's field at its default origin (Zurich)
  Vec3 fixed_ned_gauss = Vec3(0.215, 0.010, 0.430);
  // epoch at which the WMM is evaluated (no wall clock in the core)
  double decimal_year = 2026.0;
  // a .COF file; empty uses the built-in WMM2025
  std::string cof_path;
};

struct EnvironmentConfig {
  // PX4's default SITL home (Zurich), as jMAVSim and Gazebo use it
  geo::GeodeticPosition origin{47.397742, 8.545594, 488.0};
  enum class GravityModel {
    kConstant,  // kStandardGravity, straight down
    kWgs84,  // WGS-84 normal gravity at the origin latitude, with its height gradient
  };
  GravityModel gravity = GravityModel::kConstant;
  MagneticFieldConfig magnetic;
  WindConfig wind;
  std::uint64_t seed = 1;
};

class Environment {
 public:
  // `world` (optional, not owned) must outlive the Environment; null uses a FlatGround at z = 0
  explicit Environment(const EnvironmentConfig& config, const WorldQuery* world = nullptr);

  EnvironmentSample sample(const Vec3& p_ned_m, TimeNs t_ns);

  const geo::Geodesy& geodesy() const { return geodesy_; }
  const WorldQuery& world() const { return world_ ? *world_ : flat_ground_; }
  const EnvironmentConfig& config() const { return config_; }

  double altitude_msl_m(const Vec3& p_ned_m) const { return config_.origin.alt_m - p_ned_m.z(); }
  AtmosphereSample atmosphere(const Vec3& p_ned_m) const { return isa_at_geometric(altitude_msl_m(p_ned_m)); }
  Vec3 gravity_ned_m_s2(const Vec3& p_ned_m) const;
  // uniform over the area: the value at the origin
  Vec3 magnetic_field_ned_gauss(const Vec3& p_ned_m = Vec3::Zero()) const;
  // the wind at the last sampled time
  Vec3 wind_ned_m_s() const { return wind_.wind_ned_m_s(); }
  const WindModel& wind() const { return wind_; }
  // fault injection: see WindModel::set_wind_shift
  void set_wind_shift(const Vec3& shift_ned_m_s) { wind_.set_wind_shift(shift_ned_m_s); }
  // fault injection and scripts: see WindModel::command_gust
  void command_gust(TimeNs start_ns, const Vec3& peak_ned_m_s, double duration_s) {
    wind_.command_gust(start_ns, peak_ned_m_s, duration_s);
  }

 private:
  EnvironmentConfig config_;
  geo::Geodesy geodesy_;
  const WorldQuery* world_;
  FlatGround flat_ground_;
  WindModel wind_;
  Vec3 field_ned_gauss_;
  double gravity_origin_m_s2_ = kStandardGravity;
  double gravity_gradient_s2_ = 0.0;  // d|g|/d(altitude), 1/s^2
};

}  // namespace hilsim::sim
