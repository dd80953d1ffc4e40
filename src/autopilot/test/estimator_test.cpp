#include "autopilot/estimator.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <functional>

#include "math/random.h"
#include "math/rotation.h"
#include "geo/geodesy.h"
#include "geo/magnetic_field.h"

namespace hilsim::autopilot {
namespace {

// Synthetic sensors for a known trajectory: exact kinematics plus white
// noise, the same origin and World Magnetic Model the estimator uses.
struct Truth {
  Vec3 p = Vec3::Zero(), v = Vec3::Zero(), a = Vec3::Zero();
  Quat q = Quat::Identity();
  Vec3 omega = Vec3::Zero();
};

class SyntheticSensors {
 public:
  explicit SyntheticSensors(std::uint64_t seed = 3) : rng_(seed), geodesy_({47.397742, 8.545594, 488.0}) {
    field_ned_ = geo::WorldMagneticModel::builtin().field_ned_gauss(47.397742, 8.545594, 488.0, 2026.0);
  }
  Vec3 gyro_bias = Vec3::Zero();
  Vec3 gps_offset_ned_m = Vec3::Zero();  // a jump in the receiver's position
  double gps_delay_s = 0.0;
  int gps_fix = 3;

  // runs `seconds` of the trajectory at 250 Hz (IMU), 50 Hz (mag, baro), 10 Hz (GPS)
  void run(Estimator& est, double seconds, const std::function<Truth(double)>& trajectory) {
    const int steps = static_cast<int>(std::lround(seconds * 250.0));
    for (int i = 0; i < steps; ++i) {
      ++k_;
      const double t = static_cast<double>(k_) * 0.004;
      const std::uint64_t t_us = static_cast<std::uint64_t>(k_) * 4000;
      const Truth x = trajectory(t);
      last_ = x;
      const Vec3 f = x.q.conjugate() * (x.a - Vec3(0, 0, kStandardGravity));
      est.on_imu({t_us, f + noise(0.03), x.omega + gyro_bias + noise(0.003)});
      if (k_ % 5 == 0) {
        est.on_mag({t_us, x.q.conjugate() * field_ned_ + noise(0.003)});
        est.on_baro({t_us, 1013.25, 15.0, 488.0 - x.p.z() + rng_.gaussian(0.15)});
      }
      if (k_ % 25 == 0) {
        // the receiver reports the state of gps_delay_s ago
        const Truth old = trajectory(std::max(t - gps_delay_s, 0.0));
        const geo::GeodeticPosition g = geodesy_.geodetic_from_ned(old.p + gps_offset_ned_m + noise(0.05));
        GpsInput gps;
        gps.t_us = t_us;
        gps.lat_deg = g.lat_deg;
        gps.lon_deg = g.lon_deg;
        gps.alt_msl_m = g.alt_m;
        gps.v_ned_m_s = old.v + noise(0.05);
        gps.fix_type = gps_fix;
        gps.eph_m = 0.6;
        gps.epv_m = 0.9;
        gps.satellites = 12;
        est.on_gps(gps);
      }
    }
  }
  const Truth& last() const { return last_; }
  // the estimator's local frame starts where the first GPS fix was: compare displacements
  const geo::Geodesy& geodesy() const { return geodesy_; }

 private:
  Vec3 noise(double sigma) { return Vec3(rng_.gaussian(sigma), rng_.gaussian(sigma), rng_.gaussian(sigma)); }
  Rng rng_;
  geo::Geodesy geodesy_;
  Vec3 field_ned_;
  long k_ = 0;
  Truth last_;
};

double angle_between(const Quat& a, const Quat& b) { return a.angularDistance(b); }

Truth at_rest(double yaw_rad) {
  Truth x;
  x.q = quat_from_euler({0.02, -0.03, yaw_rad});
  return x;
}

TEST(EstimatorTest, ConvergesAtRest) {
  Estimator est;
  SyntheticSensors s;
  EXPECT_FALSE(est.aligned());
  s.run(est, 0.3, [](double) { return at_rest(1.0); });
  EXPECT_FALSE(est.aligned());  // still averaging
  s.run(est, 5.0, [](double) { return at_rest(1.0); });
  ASSERT_TRUE(est.aligned());
  EXPECT_TRUE(est.attitude_valid());
  EXPECT_TRUE(est.origin_valid());
  EXPECT_TRUE(est.position_valid());
  EXPECT_TRUE(est.converged());
  EXPECT_LT(angle_between(est.q_ned_body(), at_rest(1.0).q), 1.0 * kDegToRad);
  EXPECT_LT(est.v_ned_m_s().norm(), 0.05);
  EXPECT_LT(est.p_ned_m().norm(), 0.3);
  EXPECT_LT(est.eph_m(), 1.0);
  // the declination at Zurich is a few degrees east; the heading is true, not magnetic
  EXPECT_GT(est.declination_rad(), 1.0 * kDegToRad);
  EXPECT_LT(est.declination_rad(), 6.0 * kDegToRad);
}

TEST(EstimatorTest, NoOriginWithoutAFix) {
  Estimator est;
  SyntheticSensors s;
  s.gps_fix = 1;
  s.run(est, 5.0, [](double) { return at_rest(0.0); });
  EXPECT_TRUE(est.aligned());
  EXPECT_FALSE(est.origin_valid());
  EXPECT_FALSE(est.position_valid());
  EXPECT_FALSE(est.converged());
  // the fake position keeps it in place
  EXPECT_LT(est.p_ned_m().head<2>().norm(), 0.2);
  EXPECT_LT(est.v_ned_m_s().norm(), 0.1);
}

TEST(EstimatorTest, TracksAClimb) {
  Estimator est;
  SyntheticSensors s;
  s.run(est, 4.0, [](double) { return at_rest(0.0); });
  const Vec3 p0 = est.p_ned_m();
  // from t0: 1 m/s^2 up for 2 s, then 2 m/s up for 8 s
  const double t0 = 4.0;
  auto climb = [t0](double t) {
    Truth x = at_rest(0.0);
    const double tau = std::max(t - t0, 0.0);
    if (tau < 2.0) {
      x.a = Vec3(0, 0, -1.0);
      x.v = Vec3(0, 0, -tau);
      x.p = Vec3(0, 0, -0.5 * tau * tau);
    } else {
      x.v = Vec3(0, 0, -2.0);
      x.p = Vec3(0, 0, -2.0 - 2.0 * (tau - 2.0));
    }
    return x;
  };
  double max_dz = 0.0, max_dvz = 0.0;
  for (int i = 0; i < 100; ++i) {
    s.run(est, 0.1, climb);
    max_dz = std::max(max_dz, std::abs(est.p_ned_m().z() - p0.z() - s.last().p.z()));
    max_dvz = std::max(max_dvz, std::abs(est.v_ned_m_s().z() - s.last().v.z()));
  }
  EXPECT_NEAR(s.last().p.z(), -18.0, 1e-9);
  EXPECT_LT(max_dz, 0.3);
  EXPECT_LT(max_dvz, 0.15);
  EXPECT_LT(angle_between(est.q_ned_body(), s.last().q), 1.0 * kDegToRad);
}

TEST(EstimatorTest, LearnsTheGyroBias) {
  Estimator est;
  SyntheticSensors s;
  s.gyro_bias = Vec3(0.01, -0.008, 0.006);
  s.run(est, 60.0, [](double) { return at_rest(0.5); });
  EXPECT_LT((est.gyro_bias_rad_s() - s.gyro_bias).norm(), 0.002);
  EXPECT_LT(angle_between(est.q_ned_body(), at_rest(0.5).q), 1.5 * kDegToRad);
}

// a horizontal weave from rest: 2 m amplitude, 6 s period, level (a
// consistent trajectory: position, velocity and acceleration agree)
Truth weave(double t) {
  Truth x = at_rest(0.0);
  const double w = 2.0 * kPi / 6.0, t1 = std::max(t - 4.0, 0.0);
  x.p = Vec3(2.0 * (1.0 - std::cos(w * t1)), 0, 0);
  x.v = Vec3(2.0 * w * std::sin(w * t1), 0, 0);
  x.a = t < 4.0 ? Vec3::Zero() : Vec3(2.0 * w * w * std::cos(w * t1), 0, 0);
  return x;
}

double weave_error(double delay_param_s) {
  EstimatorParams p;
  p.gps_delay_s = delay_param_s;
  Estimator est(p);
  SyntheticSensors s;
  s.gps_delay_s = 0.2;
  s.run(est, 4.0, weave);
  const Vec3 p0 = est.p_ned_m() - s.last().p;
  double max_error = 0.0;
  for (int i = 0; i < 150; ++i) {
    s.run(est, 0.1, weave);
    max_error = std::max(max_error, std::abs(est.p_ned_m().x() - p0.x() - s.last().p.x()));
  }
  return max_error;
}

TEST(EstimatorTest, FusesDelayedGpsAtItsTime) {
  const double compensated = weave_error(0.2);
  const double ignored = weave_error(0.0);
  // 200 ms of GPS delay at up to 2 m/s: fused at its time the error stays centimetres
  EXPECT_LT(compensated, 0.1);
  EXPECT_GT(ignored, 3.0 * compensated);
}

TEST(EstimatorTest, PastStatesComeFromTheBuffer) {
  Estimator est;
  SyntheticSensors s;
  s.run(est, 4.0, [](double) { return at_rest(0.0); });
  const std::uint64_t now = est.last_imu_us();
  s.run(est, 2.0, [](double t) {
    Truth x = at_rest(0.0);
    x.v = Vec3(0, 1.0, 0);
    x.p = Vec3(0, t - 4.0, 0);
    x.a.setZero();
    return x;
  });
  // velocity jumps at t = 4 s; the filter catches up; half a second ago it was about 0.5 m behind
  Vec3 p_past;
  Quat q_past;
  est.past_state(est.last_imu_us() - 500000, &p_past, &q_past);
  EXPECT_NEAR(est.p_ned_m().y() - p_past.y(), 0.5, 0.1);
  (void)now;
}

// A healthy GPS whose every sample is rejected (here a 30 m jump that stays)
// is not ignored until the position times out: after EKF2_GPS_RST_T the
// estimate is reset to it and the position stays valid throughout.
TEST(EstimatorTest, ResetsToAPersistentlyRejectedGps) {
  Estimator est;
  SyntheticSensors sensors;
  auto still = [](double) { return Truth{}; };
  sensors.run(est, 5.0, still);
  ASSERT_TRUE(est.position_valid());
  const Vec3 before = est.p_ned_m();
  sensors.gps_offset_ned_m = Vec3(30.0, 0.0, 0.0);
  bool always_valid = true;
  for (int i = 0; i < 30; ++i) {
    sensors.run(est, 0.1, still);
    always_valid = always_valid && est.position_valid();
  }
  EXPECT_TRUE(always_valid);
  EXPECT_EQ(est.counters().gps_resets, 1u);
  EXPECT_NEAR(est.p_ned_m().x() - before.x(), 30.0, 0.5);
  // and from then on it fuses again: no further resets while the GPS holds still
  sensors.run(est, 5.0, still);
  EXPECT_EQ(est.counters().gps_resets, 1u);
  EXPECT_TRUE(est.converged());
}

// The covariance stays a covariance (symmetric, no negative eigenvalue)
// through hours of bounded bias variances.
TEST(EstimatorTest, CovarianceStaysPositiveSemidefinite) {
  Estimator est;
  SyntheticSensors sensors;
  sensors.gyro_bias = Vec3(0.01, -0.02, 0.005);
  sensors.run(est, 120.0, [](double t) {
    Truth x;
    x.p = Vec3(3.0 * std::sin(0.2 * t), 0.0, 0.0);
    x.v = Vec3(0.6 * std::cos(0.2 * t), 0.0, 0.0);
    x.a = Vec3(-0.12 * std::sin(0.2 * t), 0.0, 0.0);
    return x;
  });
  const Estimator::Cov& p = est.covariance();
  EXPECT_LT((p - p.transpose()).cwiseAbs().maxCoeff(), 1e-12);
  const Eigen::SelfAdjointEigenSolver<Estimator::Cov> eig(p);
  EXPECT_GT(eig.eigenvalues().minCoeff(), -1e-12);
  EXPECT_TRUE(est.position_valid());
}

}  // namespace
}  // namespace hilsim::autopilot
