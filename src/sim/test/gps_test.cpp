#include "sim/gps.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace hilsim::sim {
namespace {

GpsConfig noiseless() {
  GpsConfig c;
  c.horizontal_gm_stddev_m = c.vertical_gm_stddev_m = 0.0;
  c.horizontal_noise_stddev_m = c.vertical_noise_stddev_m = 0.0;
  c.horizontal_velocity_noise_stddev_m_s = c.vertical_velocity_noise_stddev_m_s = 0.0;
  return c;
}

const geo::GeodeticPosition kOrigin{47.397742, 8.545594, 488.0};

TEST(Gps, ReportsTheGeodesyOfTheTruePosition) {
  const geo::Geodesy geo(kOrigin);
  Gps gps(noiseless(), 250.0, 1);
  EXPECT_EQ(gps.divisor(), 25u);
  const Vec3 p(1234.0, -567.0, -30.0);
  const GpsSample& s = gps.measure(0, p, Vec3(3.0, 4.0, -1.0), geo);
  const geo::GeodeticPosition g = geo.geodetic_from_ned(p);
  EXPECT_DOUBLE_EQ(s.lat_deg, g.lat_deg);
  EXPECT_DOUBLE_EQ(s.lon_deg, g.lon_deg);
  EXPECT_DOUBLE_EQ(s.alt_msl_m, g.alt_m);
  EXPECT_NEAR(s.alt_msl_m, 518.0, 0.2);
  EXPECT_DOUBLE_EQ(s.ground_speed_m_s, 5.0);
  EXPECT_NEAR(s.course_deg, std::atan2(4.0, 3.0) * kRadToDeg, 1e-12);
  EXPECT_EQ(s.v_ned_m_s, Vec3(3.0, 4.0, -1.0));
  EXPECT_EQ(s.fix_type, 3);
  EXPECT_EQ(s.satellites_visible, 12);
}

TEST(Gps, CourseIsClockwiseFromNorthInZeroTo360) {
  const geo::Geodesy geo(kOrigin);
  Gps gps(noiseless(), 250.0, 1);
  EXPECT_NEAR(gps.measure(0, Vec3::Zero(), Vec3(0, -1, 0), geo).course_deg, 270.0, 1e-12);
  EXPECT_NEAR(gps.measure(0, Vec3::Zero(), Vec3(-1, 0, 0), geo).course_deg, 180.0, 1e-12);
  EXPECT_NEAR(gps.measure(0, Vec3::Zero(), Vec3(0, 2, 0), geo).course_deg, 90.0, 1e-12);
}

TEST(Gps, DelayReportsTheTruthFromNOutputsEarlier) {
  const geo::Geodesy geo(kOrigin);
  GpsConfig c = noiseless();
  c.rate_hz = 20.0;
  c.delay_samples = 4;  // 200 ms, as jMAVSim
  Gps gps(c, 1000.0, 1);
  const TimeNs period = 50 * kNsPerMs;
  for (int k = 0; k < 20; ++k) {
    const GpsSample& s = gps.measure(k * period, Vec3(10.0 * k, 0, 0), Vec3(200, 0, 0), geo);
    const int source = std::max(0, k - 4);
    EXPECT_DOUBLE_EQ(s.lat_deg, geo.geodetic_from_ned(Vec3(10.0 * source, 0, 0)).lat_deg) << k;
    EXPECT_EQ(s.t_ns, k * period);
    EXPECT_EQ(s.truth_t_ns, source * period);
  }
}

TEST(Gps, PositionErrorHasTheConfiguredSigma) {
  // across receivers the Gauss-Markov error starts stationary: sigma^2 = gm^2 + white^2
  const geo::Geodesy geo(kOrigin);
  GpsConfig c;
  std::vector<double> north, down;
  for (int k = 0; k < 3000; ++k) {
    Gps gps(c, 250.0, Rng::derive_seed(21, k));
    const GpsSample& s = gps.measure(0, Vec3::Zero(), Vec3::Zero(), geo);
    const Vec3 e = geo.ned_from_geodetic({s.lat_deg, s.lon_deg, s.alt_msl_m});
    north.push_back(e.x());
    down.push_back(e.z());
  }
  auto sd = [](const std::vector<double>& v) {
    double s = 0, s2 = 0;
    for (double x : v) s += x, s2 += x * x;
    const double m = s / static_cast<double>(v.size());
    return std::sqrt(s2 / static_cast<double>(v.size()) - m * m);
  };
  EXPECT_NEAR(sd(north), std::hypot(0.2, 0.05), 0.05 * std::hypot(0.2, 0.05));
  EXPECT_NEAR(sd(down), std::hypot(0.3, 0.1), 0.05 * std::hypot(0.3, 0.1));
  Gps gps(c, 250.0, 1);
  const GpsSample& s = gps.measure(0, Vec3::Zero(), Vec3::Zero(), geo);
  EXPECT_NEAR(s.eph_m, std::sqrt(2.0) * std::hypot(0.2, 0.05), 1e-12);
  EXPECT_NEAR(s.epv_m, std::hypot(0.3, 0.1), 1e-12);
}

TEST(Gps, ErrorWandersSlowly) {
  // one receiver: consecutive outputs 0.1 s apart differ far less than the error itself
  const geo::Geodesy geo(kOrigin);
  GpsConfig c;
  c.horizontal_noise_stddev_m = 0.0;
  Gps gps(c, 250.0, 5);
  double max_step = 0.0;
  double previous = gps.measure(0, Vec3::Zero(), Vec3::Zero(), geo).lat_deg;
  for (int k = 1; k < 100; ++k) {
    const double lat = gps.measure(k, Vec3::Zero(), Vec3::Zero(), geo).lat_deg;
    max_step = std::max(max_step, std::abs(lat - previous) * 111000.0);
    previous = lat;
  }
  EXPECT_LT(max_step, 0.1);  // per-step sigma 0.4 * sqrt(1 - phi^2) = 0.023 m
  EXPECT_GT(max_step, 0.0);
}

}  // namespace
}  // namespace hilsim::sim
