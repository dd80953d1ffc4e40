#include "sim/wind.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace hilsim::sim {
namespace {

constexpr double kFt = 0.3048;

struct Stats {
  Vec3 mean = Vec3::Zero();
  Vec3 stddev = Vec3::Zero();
};

Stats stats(const std::vector<Vec3>& v) {
  Stats s;
  for (const Vec3& x : v) s.mean += x;
  s.mean /= static_cast<double>(v.size());
  Vec3 var = Vec3::Zero();
  for (const Vec3& x : v) var += (x - s.mean).cwiseAbs2();
  s.stddev = (var / static_cast<double>(v.size() - 1)).cwiseSqrt();
  return s;
}

WindConfig turbulent(const Vec3& mean) {
  WindConfig c;
  c.mean_ned_m_s = mean;
  c.turbulence.enabled = true;
  c.turbulence.wind_speed_20ft_m_s = 10.0;
  return c;
}

TEST(Wind, CalmAndMeanWind) {
  WindModel calm(WindConfig{}, 1);
  calm.advance(0, 10.0);
  calm.advance(kNsPerS, 10.0);
  EXPECT_EQ(calm.wind_ned_m_s(), Vec3::Zero());
  WindConfig c;
  c.mean_ned_m_s = Vec3(3.0, -4.0, 0.5);
  WindModel steady(c, 1);
  steady.advance(0, 10.0);
  steady.advance(kNsPerS, 10.0);
  EXPECT_EQ(steady.wind_ned_m_s(), Vec3(3.0, -4.0, 0.5));
}

TEST(Wind, DrydenLowAltitudeScalesFollowMilF8785C) {
  // at 50 m (164.04 ft) with W20 = 10 m/s
  const double h_ft = 50.0 / kFt;
  const double k = 0.177 + 0.000823 * h_ft;
  const DrydenParameters p = dryden_low_altitude(50.0, 10.0);
  EXPECT_NEAR(p.sigma_w_m_s, 1.0, 1e-12);
  EXPECT_NEAR(p.sigma_u_m_s, 1.0 / std::pow(k, 0.4), 1e-12);
  EXPECT_NEAR(p.sigma_v_m_s, p.sigma_u_m_s, 1e-12);
  EXPECT_NEAR(p.length_w_m, 50.0, 1e-9);
  EXPECT_NEAR(p.length_u_m, h_ft / std::pow(k, 1.2) * kFt, 1e-9);
  // clamped below 10 ft and above 1000 ft
  EXPECT_NEAR(dryden_low_altitude(0.0, 10.0).length_w_m, 10.0 * kFt, 1e-9);
  EXPECT_NEAR(dryden_low_altitude(5000.0, 10.0).length_w_m, 1000.0 * kFt, 1e-9);
}

TEST(Wind, SameSeedSameSequenceDifferentSeedDifferent) {
  WindConfig c = turbulent(Vec3(5, 0, 0));
  c.gust.enabled = true;
  c.gust.mean_interval_s = 2.0;
  WindModel a(c, 42), b(c, 42), other(c, 43);
  bool differs = false;
  for (int i = 0; i < 5000; ++i) {
    const TimeNs t = i * 4 * kNsPerMs;
    a.advance(t, 20.0);
    b.advance(t, 20.0);
    other.advance(t, 20.0);
    ASSERT_EQ(a.wind_ned_m_s(), b.wind_ned_m_s()) << i;
    differs = differs || other.wind_ned_m_s() != a.wind_ned_m_s();
  }
  EXPECT_TRUE(differs);
}

TEST(Wind, RepeatedOrEarlierTimeChangesNothing) {
  WindModel w(turbulent(Vec3(5, 0, 0)), 3);
  w.advance(0, 20.0);
  w.advance(10 * kNsPerMs, 20.0);
  const Vec3 v = w.wind_ned_m_s();
  w.advance(10 * kNsPerMs, 20.0);
  EXPECT_EQ(w.wind_ned_m_s(), v);
  w.advance(5 * kNsPerMs, 20.0);
  EXPECT_EQ(w.wind_ned_m_s(), v);
  w.advance(14 * kNsPerMs, 20.0);
  EXPECT_NE(w.wind_ned_m_s(), v);
}

TEST(Wind, TurbulenceStatisticsMatchTheConfiguredIntensities) {
  // 5 m above ground, 10 m/s mean wind to the east: u is east, v is south, w down
  const Vec3 mean(0.0, 10.0, 0.0);
  WindModel w(turbulent(mean), 7);
  const double dt_s = 0.05;
  const int n = 400000;  // 20000 s, thousands of correlation times
  std::vector<Vec3> uvw, ned;
  uvw.reserve(n);
  ned.reserve(n);
  for (int i = 0; i < n; ++i) {
    w.advance(s_to_ns(i * dt_s), 5.0);
    uvw.push_back(w.turbulence_uvw_m_s());
    ned.push_back(w.wind_ned_m_s());
  }
  const DrydenParameters p = dryden_low_altitude(5.0, 10.0);
  const Stats s = stats(uvw);
  EXPECT_NEAR(s.stddev.x(), p.sigma_u_m_s, 0.05 * p.sigma_u_m_s);
  EXPECT_NEAR(s.stddev.y(), p.sigma_v_m_s, 0.05 * p.sigma_v_m_s);
  EXPECT_NEAR(s.stddev.z(), p.sigma_w_m_s, 0.05 * p.sigma_w_m_s);
  EXPECT_NEAR(s.mean.x(), 0.0, 0.05 * p.sigma_u_m_s);
  // in NED: mean is the mean wind, u (the larger sigma) lies along east
  const Stats sn = stats(ned);
  EXPECT_NEAR(sn.mean.y(), 10.0, 0.05 * p.sigma_u_m_s);
  EXPECT_NEAR(sn.mean.x(), 0.0, 0.05 * p.sigma_v_m_s);
  EXPECT_NEAR(sn.stddev.y(), p.sigma_u_m_s, 0.05 * p.sigma_u_m_s);
  EXPECT_NEAR(sn.stddev.x(), p.sigma_v_m_s, 0.05 * p.sigma_v_m_s);
  // u decorrelates over T = L_u / V: autocorrelation at lag T is 1/e
  const int lag = static_cast<int>(std::round(p.length_u_m / 10.0 / dt_s));
  double acc = 0.0;
  for (int i = 0; i + lag < n; ++i) acc += (uvw[i].x() - s.mean.x()) * (uvw[i + lag].x() - s.mean.x());
  const double rho = acc / (n - lag) / (s.stddev.x() * s.stddev.x());
  EXPECT_NEAR(rho, std::exp(-1.0), 0.05);
}

TEST(Wind, GustsAreOneMinusCosinePulses) {
  WindConfig c;
  c.gust.enabled = true;
  c.gust.amplitude_m_s = 4.0;
  c.gust.duration_s = 2.0;
  c.gust.mean_interval_s = 8.0;
  WindModel w(c, 11);
  double peak = 0.0;
  int starts = 0;
  bool was_calm = true;
  const double dt_s = 0.01;
  for (int i = 0; i < 200000; ++i) {  // 2000 s
    w.advance(s_to_ns(i * dt_s), 10.0);
    const double speed = w.gust_ned_m_s().norm();
    EXPECT_LE(speed, 4.0 + 1e-9);
    EXPECT_NEAR(w.gust_ned_m_s().z(), 0.0, 1e-12);
    peak = std::max(peak, speed);
    const bool calm = speed == 0.0;
    if (was_calm && !calm) ++starts;
    was_calm = calm;
  }
  EXPECT_NEAR(peak, 4.0, 0.01);
  // a new gust starts on average every duration + mean interval = 10 s
  EXPECT_NEAR(starts, 200, 30);
}

// a gust on request: 1-cosine from its start, the given peak at mid-gust, then calm
TEST(Wind, CommandedGustRisesToItsPeakAndEnds) {
  WindConfig c;
  c.mean_ned_m_s = Vec3(1.0, 0.0, 0.0);
  WindModel w(c, 5);
  w.advance(0, 10.0);
  w.command_gust(s_to_ns(1.0), Vec3(0.0, 6.0, 0.0), 2.0);
  double peak = 0, peak_t = 0;
  for (int i = 1; i <= 500; ++i) {  // 5 s at 100 Hz
    const double t = i * 0.01;
    w.advance(s_to_ns(t), 10.0);
    const Vec3 g = w.wind_ned_m_s() - c.mean_ned_m_s;
    EXPECT_NEAR(g.x(), 0.0, 1e-12);
    if (t < 1.0 || t >= 3.0) {
      EXPECT_NEAR(g.y(), 0.0, 1e-12) << "t = " << t;
    }
    if (g.y() > peak) {
      peak = g.y();
      peak_t = t;
    }
  }
  EXPECT_NEAR(peak, 6.0, 1e-9);
  EXPECT_NEAR(peak_t, 2.0, 1e-9);
  EXPECT_THROW(w.command_gust(0, Vec3(1, 0, 0), 0.0), std::invalid_argument);
}

TEST(Wind, AShiftStepsTheSteadyWind) {
  WindConfig c;
  c.mean_ned_m_s = Vec3(1, 0, 0);
  WindModel w(c, 1);
  w.advance(s_to_ns(1.0), 10);
  EXPECT_NEAR((w.wind_ned_m_s() - Vec3(1, 0, 0)).norm(), 0.0, 1e-12);
  w.set_wind_shift(Vec3(0, 6, 0));
  w.advance(s_to_ns(1.004), 10);
  EXPECT_NEAR((w.wind_ned_m_s() - Vec3(1, 6, 0)).norm(), 0.0, 1e-12);
  w.set_wind_shift(Vec3::Zero());
  EXPECT_NEAR((w.wind_ned_m_s() - Vec3(1, 0, 0)).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace hilsim::sim
