#include "sim/sensor_suite.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "math/rotation.h"

namespace hilsim::sim {
namespace {

namespace f = sensor_updated;

SensorSuiteConfig all_sensors(double sim_rate_hz, std::uint64_t seed) {
  SensorSuiteConfig c;
  c.sim_rate_hz = sim_rate_hz;
  c.seed = seed;
  c.airspeed.enabled = true;
  c.rangefinder.enabled = true;
  c.optical_flow.enabled = true;
  return c;
}

// a gently moving vehicle so that every sensor sees changing truth
KinematicSample moving(int step, double dt_s) {
  const double t = step * dt_s;
  KinematicSample k;
  k.state.p_ned_m = Vec3(2.0 * t, std::sin(t), -10.0 - 0.5 * std::sin(0.3 * t));
  k.state.v_ned_m_s = Vec3(2.0, std::cos(t), -0.15 * std::cos(0.3 * t));
  k.state.q_ned_body = quat_from_euler({0.1 * std::sin(t), 0.05 * std::cos(t), 0.2 * t});
  k.state.omega_body_rad_s = Vec3(0.1 * std::cos(t), -0.05 * std::sin(t), 0.2);
  k.a_ned_m_s2 = Vec3(0.0, -std::sin(t), 0.045 * std::sin(0.3 * t));
  return k;
}

template <typename T>
void append(std::vector<unsigned char>& out, const T& v) {
  const auto* p = reinterpret_cast<const unsigned char*>(&v);
  out.insert(out.end(), p, p + sizeof(T));
}
void append_vec(std::vector<unsigned char>& out, const Vec3& v) {
  for (int i = 0; i < 3; ++i) append(out, v[i]);
}

// every output field as bytes (not the struct itself, whose padding is unspecified)
void serialise(std::vector<unsigned char>& out, const SensorOutputs& o) {
  append(out, o.updated);
  append(out, o.gps_updated);
  append_vec(out, o.imu.accel_frd_m_s2);
  append_vec(out, o.imu.gyro_frd_rad_s);
  append_vec(out, o.mag.field_frd_gauss);
  append(out, o.baro.pressure_hpa);
  append(out, o.baro.temperature_c);
  append(out, o.baro.pressure_altitude_m);
  append(out, o.airspeed.diff_pressure_hpa);
  append(out, o.gps.lat_deg);
  append(out, o.gps.lon_deg);
  append(out, o.gps.alt_msl_m);
  append_vec(out, o.gps.v_ned_m_s);
  append(out, o.range.distance_m);
  append(out, o.optical_flow.integrated_x_rad);
  append(out, o.optical_flow.integrated_y_rad);
  append(out, o.optical_flow.integrated_xgyro_rad);
}

std::vector<unsigned char> run(std::uint64_t sensor_seed, std::uint64_t env_seed, int steps) {
  const double rate = 250.0;
  EnvironmentConfig ec;
  ec.seed = env_seed;
  ec.wind.mean_ned_m_s = Vec3(3, 1, 0);
  ec.wind.turbulence.enabled = true;
  ec.wind.gust.enabled = true;
  Environment env(ec);
  SensorSuite suite(all_sensors(rate, sensor_seed));
  std::vector<unsigned char> bytes;
  bytes.reserve(static_cast<std::size_t>(steps) * 200);
  for (int i = 0; i < steps; ++i) {
    const TimeNs t = i * 4 * kNsPerMs;
    const KinematicSample k = moving(i, 1.0 / rate);
    const EnvironmentSample es = env.sample(k.state.p_ned_m, t);
    suite.update(i, t, k, env, es);
    serialise(bytes, suite.outputs());
  }
  return bytes;
}

TEST(SensorSuite, SameSeedGivesBitIdenticalStreams) {
  const std::vector<unsigned char> a = run(7, 1, 10000);
  const std::vector<unsigned char> b = run(7, 1, 10000);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size()), 0);
  const std::vector<unsigned char> c = run(8, 1, 10000);
  ASSERT_EQ(a.size(), c.size());
  EXPECT_NE(std::memcmp(a.data(), c.data(), a.size()), 0);
}

TEST(SensorSuite, SensorsFireAtTheirOwnRates) {
  // sim 250 Hz: IMU every step, mag and baro every 5th, GPS every 25th, airspeed every 5th
  Environment env(EnvironmentConfig{});
  SensorSuite suite(all_sensors(250.0, 1));
  int imu = 0, mag = 0, baro = 0, gps = 0, diff = 0, range = 0, flow = 0;
  for (int i = 0; i < 250; ++i) {
    const KinematicSample k = moving(i, 0.004);
    suite.update(i, i * 4 * kNsPerMs, k, env, env.sample(k.state.p_ned_m, i * 4 * kNsPerMs));
    const SensorOutputs& o = suite.outputs();
    const std::uint32_t bits = o.updated;
    EXPECT_EQ(bits & ~f::kAll, 0u);
    if (i == 0) {
      EXPECT_EQ(bits, f::kAll);
    }
    if (i == 1) {
      EXPECT_EQ(bits, f::kImu);
    }
    imu += o.imu_updated();
    mag += o.mag_updated();
    baro += o.baro_updated();
    diff += o.airspeed_updated();
    gps += o.gps_updated;
    range += o.range_updated;
    flow += o.optical_flow_updated;
    EXPECT_EQ(o.gps_updated, i % 25 == 0);
  }
  EXPECT_EQ(imu, 250);
  EXPECT_EQ(mag, 50);
  EXPECT_EQ(baro, 50);
  EXPECT_EQ(diff, 50);
  EXPECT_EQ(gps, 10);
  EXPECT_EQ(range, 50);
  EXPECT_EQ(flow, 50);
}

TEST(SensorSuite, RejectsARateThatDoesNotDivideTheSimRate) {
  SensorSuiteConfig c;
  c.sim_rate_hz = 1000.0;
  c.imu.rate_hz = 300.0;
  try {
    SensorSuite suite(c);
    FAIL() << "expected a rate error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("imu"), std::string::npos) << e.what();
  }
  c.imu.rate_hz = 250.0;
  c.gps.rate_hz = 30.0;  // 1000 / 30 is not whole
  EXPECT_THROW(SensorSuite{c}, std::invalid_argument);
}

TEST(SensorSuite, AtRestOnTheGround) {
  Environment env(EnvironmentConfig{});
  SensorSuiteConfig c;
  c.gps.horizontal_gm_stddev_m = c.gps.vertical_gm_stddev_m = 0.0;
  c.gps.horizontal_noise_stddev_m = c.gps.vertical_noise_stddev_m = 0.0;
  SensorSuite suite(c);
  KinematicSample k;
  k.on_ground = true;
  Vec3 accel_sum = Vec3::Zero();
  const int n = 2500;
  for (int i = 0; i < n; ++i) {
    suite.update(i, i * 4 * kNsPerMs, k, env, env.sample(k.state.p_ned_m, i * 4 * kNsPerMs));
    accel_sum += suite.outputs().imu.accel_frd_m_s2;
  }
  const SensorOutputs& o = suite.outputs();
  // accel z about -g (noise 0.03 m/s^2 per sample, bias drift a few mm/s^2 over 10 s)
  EXPECT_NEAR(accel_sum.z() / n, -kStandardGravity, 0.02);
  EXPECT_NEAR(o.imu.accel_frd_m_s2.z(), -kStandardGravity, 0.15);
  // mag is the environment's field (identity attitude), baro the ISA at the origin
  EXPECT_LT((o.mag.field_frd_gauss - env.magnetic_field_ned_gauss()).norm(), 0.02);
  EXPECT_NEAR(o.baro.pressure_hpa, isa_at_geometric(488.0).pressure_pa / 100.0, 0.1);
  EXPECT_NEAR(o.baro.temperature_c, isa_at_geometric(488.0).temperature_k - 273.15, 0.1);
  EXPECT_NEAR(o.gps.lat_deg, 47.397742, 1e-9);
  EXPECT_NEAR(o.gps.lon_deg, 8.545594, 1e-9);
  EXPECT_NEAR(o.gps.alt_msl_m, 488.0, 1e-6);
}

TEST(SensorSuite, DisabledSensorsStaySilent) {
  SensorSuiteConfig c;
  c.magnetometer.enabled = false;
  c.gps.enabled = false;
  SensorSuite suite(c);
  EXPECT_EQ(suite.magnetometer(), nullptr);
  EXPECT_EQ(suite.gps(), nullptr);
  ASSERT_NE(suite.imu(), nullptr);
  Environment env(EnvironmentConfig{});
  KinematicSample k;
  suite.update(0, 0, k, env, env.sample(k.state.p_ned_m, 0));
  EXPECT_EQ(suite.outputs().updated, f::kImu | f::kBaro);
  EXPECT_FALSE(suite.outputs().gps_updated);
}

// fault injection: "sensor noise x10" makes the white noise ten times larger
TEST(SensorSuite, NoiseScaleMultipliesTheWhiteNoise) {
  auto gyro_and_baro_std = [](double scale) {
    Environment env(EnvironmentConfig{});
    SensorSuite suite(all_sensors(250.0, 3));
    suite.set_noise_scale(scale);
    KinematicSample still;  // at rest: the readings vary by their noise only
    double s1 = 0, s2 = 0, b1 = 0, b2 = 0;
    int n = 0, nb = 0;
    for (int i = 0; i < 5000; ++i) {
      suite.update(i, i * 4 * kNsPerMs, still, env, env.sample(still.state.p_ned_m, i * 4 * kNsPerMs));
      const double g = suite.outputs().imu.gyro_frd_rad_s.x();
      s1 += g;
      s2 += g * g;
      ++n;
      if (suite.outputs().baro_updated()) {
        const double p = suite.outputs().baro.pressure_hpa;
        b1 += p;
        b2 += p * p;
        ++nb;
      }
    }
    return std::pair(std::sqrt(s2 / n - (s1 / n) * (s1 / n)), std::sqrt(b2 / nb - (b1 / nb) * (b1 / nb)));
  };
  const auto [g1, p1] = gyro_and_baro_std(1.0);
  const auto [g10, p10] = gyro_and_baro_std(10.0);
  EXPECT_GT(g1, 0.0);
  EXPECT_NEAR(g10 / g1, 10.0, 1.0);
  // the baro's bias drifts too (unscaled), so its ratio is a little under 10
  EXPECT_GT(p10 / p1, 6.0);
}

// A faulty sensor, step by step against a healthy twin with the same seed.
struct Twins {
  Environment env{EnvironmentConfig{}};
  SensorSuite healthy{all_sensors(250.0, 9)};
  SensorSuite faulty{all_sensors(250.0, 9)};
  int step = 0;
  void run(int steps) {
    for (int i = 0; i < steps; ++i, ++step) {
      const KinematicSample k = moving(step, 0.004);
      const TimeNs t = step * 4 * kNsPerMs;
      const EnvironmentSample es = env.sample(k.state.p_ned_m, t);
      healthy.update(step, t, k, env, es);
      faulty.update(step, t, k, env, es);
    }
  }
};

TEST(SensorSuite, FaultsChangeOnlyTheFailingSensor) {
  Twins w;
  w.run(250);
  SensorFaults f;
  f.accel_bias_frd_m_s2 = Vec3(0.5, 0, 0);
  f.gyro_bias_frd_rad_s = Vec3(0, 0, 0.02);
  f.range_dropout = true;
  f.flow_dropout = true;
  w.faulty.set_faults(f);
  EXPECT_TRUE(w.faulty.faults().any());
  w.run(250);  // 1 s
  const SensorOutputs& a = w.healthy.outputs();
  const SensorOutputs& b = w.faulty.outputs();
  EXPECT_NEAR((b.imu.accel_frd_m_s2 - a.imu.accel_frd_m_s2).x(), 0.5, 1e-9);
  EXPECT_NEAR((b.imu.gyro_frd_rad_s - a.imu.gyro_frd_rad_s).z(), 0.02, 1e-9);
  EXPECT_TRUE(a.range.valid);
  EXPECT_FALSE(b.range.valid);
  EXPECT_GT(a.optical_flow.quality, 0);
  EXPECT_EQ(b.optical_flow.quality, 0);
  // the others untouched
  EXPECT_EQ(a.baro.pressure_hpa, b.baro.pressure_hpa);
  EXPECT_EQ(a.gps.lat_deg, b.gps.lat_deg);
  EXPECT_EQ(a.mag.field_frd_gauss, b.mag.field_frd_gauss);
  // cleared: back to the twin's readings
  w.faulty.set_faults({});
  w.run(25);
  EXPECT_EQ(w.healthy.outputs().imu.accel_frd_m_s2, w.faulty.outputs().imu.accel_frd_m_s2);
  EXPECT_TRUE(w.faulty.outputs().range.valid);
}

TEST(SensorSuite, StuckSensorsRepeatTheirLastReadingAtTheirRate) {
  Twins w;
  w.run(250);
  SensorFaults f;
  f.baro_stuck = true;
  f.mag_stuck = true;
  w.faulty.set_faults(f);
  const double p0 = w.faulty.outputs().baro.pressure_hpa;
  const Vec3 m0 = w.faulty.outputs().mag.field_frd_gauss;
  int baro_updates = 0;
  for (int i = 0; i < 500; ++i) {
    w.run(1);
    if (w.faulty.outputs().baro_updated()) {
      ++baro_updates;
      EXPECT_EQ(w.faulty.outputs().baro.pressure_hpa, p0);
    }
  }
  EXPECT_EQ(w.faulty.outputs().mag.field_frd_gauss, m0);
  EXPECT_NE(w.healthy.outputs().mag.field_frd_gauss, m0) << "the vehicle turned: a live magnetometer changes";
  EXPECT_GT(baro_updates, 50) << "a stuck sensor still reports";
}

TEST(SensorSuite, BaroDriftWalksAtItsRateAndGpsJumpsByItsOffset) {
  Twins w;
  w.run(250);
  SensorFaults f;
  f.baro_drift_m_s = 0.5;
  f.gps_offset_ned_m = Vec3(0, 0, -20);  // 20 m up
  w.faulty.set_faults(f);
  w.run(2500);  // 10 s
  const double drift = w.faulty.outputs().baro.pressure_altitude_m - w.healthy.outputs().baro.pressure_altitude_m;
  EXPECT_NEAR(drift, 5.0, 0.1);
  EXPECT_NEAR(w.faulty.outputs().gps.alt_msl_m - w.healthy.outputs().gps.alt_msl_m, 20.0, 1e-6);
  EXPECT_EQ(w.faulty.outputs().gps.fix_type, w.healthy.outputs().gps.fix_type);
  // the drift stops: the offset goes back to zero
  w.faulty.set_faults({});
  w.run(250);
  EXPECT_NEAR(w.faulty.outputs().baro.pressure_altitude_m, w.healthy.outputs().baro.pressure_altitude_m, 1e-9);
}

TEST(SensorSuite, JammingLosesTheFixAndAddsNoise) {
  Twins w;
  w.run(250);
  SensorFaults f;
  f.gps_jamming = true;
  w.faulty.set_faults(f);
  double worst_m = 0;
  for (int i = 0; i < 10; ++i) {
    w.run(25);
    const GpsSample& a = w.healthy.outputs().gps;
    const GpsSample& b = w.faulty.outputs().gps;
    EXPECT_LT(b.fix_type, 3);
    EXPECT_GE(b.eph_m, 50.0);
    worst_m = std::max(worst_m, std::abs(b.alt_msl_m - a.alt_msl_m));
  }
  EXPECT_GT(worst_m, 1.0) << "jamming: position noise times 100";
  EXPECT_EQ(w.healthy.outputs().gps.fix_type, 3);
}

}  // namespace
}  // namespace hilsim::sim
