#include "sim/airspeed.h"

#include <gtest/gtest.h>

#include <cmath>

#include "math/rotation.h"

namespace hilsim::sim {
namespace {

AirspeedConfig noiseless() {
  AirspeedConfig c;
  c.enabled = true;
  c.noise = {};
  return c;
}

TEST(Airspeed, DynamicPressureAlongBodyX) {
  AirspeedSensor s(noiseless(), 250.0, 1);
  // 20 m/s forward in still air at sea-level density: 1/2 1.225 400 = 245 Pa
  EXPECT_NEAR(s.measure(0, Quat::Identity(), Vec3(20, 0, 0), Vec3::Zero(), 1.225, 288.15).diff_pressure_hpa, 2.45,
              1e-12);
  // 15 m/s into a 5 m/s headwind is the same airspeed
  EXPECT_NEAR(s.measure(0, Quat::Identity(), Vec3(15, 0, 0), Vec3(-5, 0, 0), 1.225, 288.15).diff_pressure_hpa, 2.45,
              1e-12);
  // facing east while moving north: no flow into the pitot
  EXPECT_NEAR(
      s.measure(0, quat_from_euler({0, 0, kPi / 2}), Vec3(20, 0, 0), Vec3::Zero(), 1.225, 288.15).diff_pressure_hpa,
      0.0, 1e-12);
  // flying backwards reads negative
  EXPECT_LT(s.measure(0, Quat::Identity(), Vec3(-10, 0, 0), Vec3::Zero(), 1.225, 288.15).diff_pressure_hpa, 0.0);
  EXPECT_NEAR(s.sample().temperature_c, 15.0, 1e-12);
}

TEST(Airspeed, Noise) {
  AirspeedConfig c = noiseless();
  c.noise.noise_density = 0.1;
  AirspeedSensor s(c, 250.0, 4);
  const int n = 50000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double dp = s.measure(i, Quat::Identity(), Vec3::Zero(), Vec3::Zero(), 1.2, 288.0).diff_pressure_hpa * 100.0;
    sum += dp;
    sum2 += dp * dp;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(sd, 0.1 * std::sqrt(50.0), 0.04 * 0.1 * std::sqrt(50.0));
}

}  // namespace
}  // namespace hilsim::sim
