#include "sim/environment.h"

#include <gtest/gtest.h>

#include <cmath>

namespace hilsim::sim {
namespace {

// Somigliana's closed form with WGS-84's published constants
double somigliana(double lat_deg) {
  const double s2 = std::pow(std::sin(lat_deg * kDegToRad), 2);
  return 9.7803253359 * (1.0 + 0.00193185265241 * s2) / std::sqrt(1.0 - 0.00669437999013 * s2);
}

EnvironmentConfig at(double lat, double lon, double alt) {
  EnvironmentConfig c;
  c.origin = {lat, lon, alt};
  return c;
}

TEST(Environment, ConstantGravityByDefault) {
  Environment env(EnvironmentConfig{});
  const EnvironmentSample s = env.sample(Vec3(0, 0, -100), 0);
  EXPECT_EQ(s.gravity_ned_m_s2, Vec3(0, 0, kStandardGravity));
}

TEST(Environment, Wgs84NormalGravity) {
  for (double lat : {0.0, 45.0, 47.397742, 90.0}) {
    EnvironmentConfig c = at(lat, 0.0, 0.0);
    c.gravity = EnvironmentConfig::GravityModel::kWgs84;
    const Environment env(c);
    EXPECT_NEAR(env.gravity_ned_m_s2(Vec3::Zero()).z(), somigliana(lat), 1e-8) << lat;
  }
  EXPECT_NEAR(somigliana(0.0), 9.7803253359, 1e-10);
  EXPECT_NEAR(somigliana(90.0), 9.8321849378, 1e-9);
  // free-air gradient about -3.086e-6 s^-2 per metre up
  EnvironmentConfig c = at(47.397742, 8.545594, 488.0);
  c.gravity = EnvironmentConfig::GravityModel::kWgs84;
  const Environment env(c);
  const double g0 = env.gravity_ned_m_s2(Vec3::Zero()).z();
  const double g1000 = env.gravity_ned_m_s2(Vec3(0, 0, -1000)).z();
  EXPECT_NEAR((g1000 - g0) / 1000.0, -3.086e-6, 0.03e-6);
  EXPECT_LT(g0, somigliana(47.397742));  // 488 m up
}

TEST(Environment, SampleCarriesAtmosphereAndGround) {
  Environment env(EnvironmentConfig{});  // origin 488 m
  const EnvironmentSample s = env.sample(Vec3(10, 20, -12), 0);
  EXPECT_NEAR(s.air_density_kg_m3, isa_at_geometric(500.0).density_kg_m3, 1e-12);
  EXPECT_EQ(s.ground_z_ned_m, 0.0);
  EXPECT_DOUBLE_EQ(env.altitude_msl_m(Vec3(0, 0, -12)), 500.0);
  const FlatGround raised(-5.0);
  Environment env2(EnvironmentConfig{}, &raised);
  EXPECT_EQ(env2.sample(Vec3::Zero(), 0).ground_z_ned_m, -5.0);
  EXPECT_EQ(&env2.world(), &raised);
}

TEST(Environment, MagneticFieldFromWmmOrFixed) {
  const Environment wmm(EnvironmentConfig{});
  const Vec3 jmavsim(0.215, 0.010, 0.430);
  EXPECT_LT((wmm.magnetic_field_ned_gauss() - jmavsim).norm() / jmavsim.norm(), 0.03);
  EnvironmentConfig c;
  c.magnetic.source = MagneticFieldConfig::Source::kFixed;
  c.magnetic.fixed_ned_gauss = Vec3(0.2, -0.05, 0.4);
  const Environment fixed(c);
  EXPECT_EQ(fixed.magnetic_field_ned_gauss(Vec3(100, 0, 0)), Vec3(0.2, -0.05, 0.4));
  c.magnetic.source = MagneticFieldConfig::Source::kWorldMagneticModel;
  c.magnetic.cof_path = HILSIM_SOURCE_DIR "/src/geo/data/WMM.COF";
  const Environment from_file(c);
  EXPECT_EQ(from_file.magnetic_field_ned_gauss(), wmm.magnetic_field_ned_gauss());
}

TEST(Environment, WindAdvancesOnlyWhenTimeDoes) {
  EnvironmentConfig c;
  c.wind.mean_ned_m_s = Vec3(4, 0, 0);
  c.wind.turbulence.enabled = true;
  Environment env(c);
  const Vec3 p(0, 0, -20);
  const Vec3 w0 = env.sample(p, 0).wind_ned_m_s;
  EXPECT_EQ(env.sample(p, 0).wind_ned_m_s, w0);
  const Vec3 w1 = env.sample(p, 4 * kNsPerMs).wind_ned_m_s;
  EXPECT_NE(w1, w0);
  EXPECT_EQ(env.wind_ned_m_s(), w1);
  // the same seed replays the same wind
  Environment again(c);
  again.sample(p, 0);
  EXPECT_EQ(again.sample(p, 4 * kNsPerMs).wind_ned_m_s, w1);
}

TEST(Environment, GeodesyUsesTheOrigin) {
  const Environment env(at(-35.363261, 149.165230, 584.0));
  EXPECT_DOUBLE_EQ(env.geodesy().origin().lat_deg, -35.363261);
  EXPECT_NEAR(env.geodesy().geodetic_from_ned(Vec3::Zero()).alt_m, 584.0, 1e-6);
}

}  // namespace
}  // namespace hilsim::sim
