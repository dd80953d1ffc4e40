#include "autopilot/hover_thrust_estimator.h"

#include <gtest/gtest.h>

#include <cmath>

#include "math/random.h"

namespace hilsim::autopilot {
namespace {

constexpr double kG = 9.80665;

// a vehicle whose true hover thrust is h_true: commanding T gives a_z = g (1 - T / h_true) + noise
double run(HoverThrustEstimator& hte, double h_true, double seconds, double noise_m_s2, std::uint64_t seed = 1) {
  Rng rng(seed);
  const double dt = 0.004;
  for (int i = 0; i < static_cast<int>(seconds / dt); ++i) {
    // the position loop asks for roughly what it believes, plus small corrections
    const double thrust = hte.hover_thrust() + 0.03 * std::sin(0.7 * i * dt);
    const double a = kG * (1.0 - thrust / h_true) + rng.gaussian(noise_m_s2);
    hte.update(thrust, a, 0.0, 0.0, dt, kG);
  }
  return hte.hover_thrust();
}

TEST(HoverThrustEstimatorTest, ConvergesToTheTrueHoverThrust) {
  HoverThrustEstimatorParams p;
  p.hover_thrust = 0.5;
  for (double h_true : {0.40, 0.59, 0.69}) {
    HoverThrustEstimator hte(p);
    const double h = run(hte, h_true, 20.0, 0.5);
    EXPECT_NEAR(h, h_true, 0.01) << "true " << h_true;
    EXPECT_TRUE(hte.valid());
    // the learnt noise is the noise that was there
    EXPECT_NEAR(hte.accel_noise_m_s2(), 0.5, 0.15);
  }
}

TEST(HoverThrustEstimatorTest, StaysWithinTheRangeAroundTheParameter) {
  HoverThrustEstimatorParams p;
  p.hover_thrust = 0.5;
  p.range = 0.2;
  HoverThrustEstimator hte(p);
  EXPECT_LE(run(hte, 0.85, 30.0, 0.3), 0.7 + 1e-12);
}

TEST(HoverThrustEstimatorTest, RejectsOutliersAndNoUpdateWhenFast) {
  HoverThrustEstimatorParams p;
  p.hover_thrust = 0.5;
  HoverThrustEstimator hte(p);
  run(hte, 0.5, 10.0, 0.3);
  const double h = hte.hover_thrust();
  const int rejected_before = hte.rejected();
  // a 30 m/s^2 spike (a bump) is rejected
  EXPECT_FALSE(hte.update(0.5, 30.0, 0.0, 0.0, 0.004, kG));
  EXPECT_EQ(hte.rejected(), rejected_before + 1);
  EXPECT_DOUBLE_EQ(hte.hover_thrust(), h);
  // climbing at 3 m/s (above HTE_VZ_THR): no update
  EXPECT_FALSE(hte.update(0.6, 0.0, -3.0, 0.0, 0.004, kG));
  EXPECT_DOUBLE_EQ(hte.hover_thrust(), h);
}

TEST(HoverThrustEstimatorTest, ANewParameterRestartsTheEstimate) {
  HoverThrustEstimatorParams p;
  p.hover_thrust = 0.5;
  HoverThrustEstimator hte(p);
  run(hte, 0.6, 10.0, 0.3);
  p.range = 0.25;  // same MPC_THR_HOVER: keeps the estimate
  hte.set_params(p);
  EXPECT_NEAR(hte.hover_thrust(), 0.6, 0.02);
  p.hover_thrust = 0.45;
  hte.set_params(p);
  EXPECT_DOUBLE_EQ(hte.hover_thrust(), 0.45);
  EXPECT_FALSE(hte.valid());
}

}  // namespace
}  // namespace hilsim::autopilot
