#include "sim/sensor_config.h"

#include <gtest/gtest.h>

#include <string>

namespace hilsim::sim {
namespace {

std::string error_of(const std::string& yaml, double sim_rate_hz = 1000.0) {
  try {
    read_sensor_suite_config(ConfigNode::load_string(yaml, "vehicle.yaml"), sim_rate_hz);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(SensorConfig, MissingSectionGivesDefaults) {
  const SensorSuiteConfig c = read_sensor_suite_config(ConfigNode(), 250.0);
  EXPECT_EQ(c.sim_rate_hz, 250.0);
  EXPECT_EQ(c.imu.rate_hz, ImuConfig{}.rate_hz);
  EXPECT_EQ(c.gps.enabled, true);
  EXPECT_EQ(c.airspeed.enabled, false);
}

TEST(SensorConfig, ReadsEveryGroup) {
  const char* yaml = R"(
seed: 42
imu:
  rate_hz: 500
  average_substeps: false
  delay_samples: 2
  accel: {noise_density: 0.002, bias_random_walk: 0.001, bias_correlation_time_s: 100,
          turn_on_bias_stddev: 0.05, constant_bias: [0.1, 0, 0], scale: [1.01, 1, 1], range_m_s2: 78.5}
  gyro: {noise_density: 0.0002, range_deg_s: 1000}
magnetometer: {rate_hz: 100, noise_density: 0.001, constant_bias: [0.01, 0.02, 0.03], range_gauss: 8}
barometer: {rate_hz: 50, delay_s: 0.04, pressure: {noise_density: 0.5, constant_bias_pa: 12}, temperature: {offset_k: 3}}
gps: {rate_hz: 20, delay_s: 0.2, horizontal_gm_stddev_m: 1.0, satellites_visible: 9}
airspeed: {enabled: true, rate_hz: 50, noise_density: 0.2}
rangefinder: {enabled: true, min_distance_m: 0.2, max_distance_m: 12, position_frd_m: [0, 0, 0.05]}
optical_flow: {enabled: true, flow: {noise_density: 0.01}, good_quality: 200}
)";
  const SensorSuiteConfig c = read_sensor_suite_config(ConfigNode::load_string(yaml, "vehicle.yaml"), 1000.0);
  EXPECT_EQ(c.seed, 42u);
  EXPECT_EQ(c.imu.rate_hz, 500.0);
  EXPECT_FALSE(c.imu.average_substeps);
  EXPECT_EQ(c.imu.delay_samples, 2);
  EXPECT_EQ(c.imu.accel_noise.noise_density, 0.002);
  EXPECT_EQ(c.imu.accel_noise.bias_correlation_time_s, 100.0);
  EXPECT_EQ(c.imu.accel_noise.turn_on_bias_stddev, 0.05);
  EXPECT_EQ(c.imu.accel_constant_bias_m_s2, Vec3(0.1, 0, 0));
  EXPECT_EQ(c.imu.accel_scale.x(), 1.01);
  EXPECT_EQ(c.imu.accel_range_m_s2, 78.5);
  EXPECT_EQ(c.imu.gyro_noise.noise_density, 0.0002);
  EXPECT_EQ(c.imu.gyro_noise.bias_random_walk, ImuConfig{}.gyro_noise.bias_random_walk);  // kept default
  EXPECT_NEAR(c.imu.gyro_range_rad_s, 1000.0 * kDegToRad, 1e-12);
  EXPECT_EQ(c.magnetometer.rate_hz, 100.0);
  EXPECT_EQ(c.magnetometer.constant_bias_gauss, Vec3(0.01, 0.02, 0.03));
  EXPECT_EQ(c.magnetometer.range_gauss, 8.0);
  EXPECT_EQ(c.barometer.delay_samples, 2);
  EXPECT_EQ(c.barometer.pressure_constant_bias_pa, 12.0);
  EXPECT_EQ(c.barometer.temperature_offset_k, 3.0);
  EXPECT_EQ(c.gps.delay_samples, 4);
  EXPECT_EQ(c.gps.horizontal_gm_stddev_m, 1.0);
  EXPECT_EQ(c.gps.satellites_visible, 9);
  EXPECT_TRUE(c.airspeed.enabled);
  EXPECT_EQ(c.airspeed.noise.noise_density, 0.2);
  EXPECT_EQ(c.rangefinder.max_distance_m, 12.0);
  EXPECT_EQ(c.rangefinder.position_frd_m, Vec3(0, 0, 0.05));
  EXPECT_EQ(c.optical_flow.flow_noise.noise_density, 0.01);
  EXPECT_EQ(c.optical_flow.good_quality, 200);
  // and the suite builds from it
  EXPECT_NO_THROW(SensorSuite{c});
}

TEST(SensorConfig, RateMustDivideTheSimRate) {
  const std::string e = error_of("imu:\n  rate_hz: 300\n");
  EXPECT_NE(e.find("vehicle.yaml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("imu.rate_hz"), std::string::npos) << e;
  EXPECT_NE(e.find("300"), std::string::npos) << e;
  EXPECT_NE(e.find("1000"), std::string::npos) << e;
  EXPECT_NE(error_of("gps: {rate_hz: 2000}").find("above the simulation rate"), std::string::npos);
}

TEST(SensorConfig, RangesAndKeysAreChecked) {
  const std::string negative = error_of("magnetometer:\n  noise_density: -1\n");
  EXPECT_NE(negative.find("magnetometer.noise_density"), std::string::npos) << negative;
  EXPECT_NE(negative.find("expected a number in [0"), std::string::npos) << negative;
  const std::string typo = error_of("barometer:\n  rate_hx: 50\n");
  EXPECT_NE(typo.find("rate_hx"), std::string::npos) << typo;
  EXPECT_NE(error_of("foo: 1").find("foo"), std::string::npos);
  EXPECT_NE(error_of("rangefinder: {min_distance_m: 5, max_distance_m: 2}").find("must exceed"), std::string::npos);
  EXPECT_NE(error_of("imu: {accel: {constant_bias: [1, 2]}}").find("imu.accel.constant_bias"), std::string::npos);
}

TEST(SensorConfig, DelayInSecondsMustBeWholePeriods) {
  const std::string e = error_of("gps: {rate_hz: 10, delay_s: 0.25}");
  EXPECT_NE(e.find("gps.delay_s"), std::string::npos) << e;
  EXPECT_NE(e.find("whole number"), std::string::npos) << e;
  EXPECT_NE(error_of("gps: {delay_s: 0.2, delay_samples: 2}").find("not both"), std::string::npos);
}

TEST(EnvironmentConfigReader, ReadsOriginGravityMagneticAndWind) {
  const char* yaml = R"(
origin: {lat_deg: -35.363261, lon_deg: 149.16523, alt_m: 584}
gravity: wgs84
magnetic: {source: fixed, field_ned_gauss: [0.25, 0.05, -0.5], decimal_year: 2027.25}
wind:
  mean_ned_m_s: [2, -1, 0]
  gust: {enabled: true, amplitude_m_s: 5, duration_s: 3, mean_interval_s: 30, vertical_fraction: 0.2}
  turbulence: {enabled: true, wind_speed_20ft_m_s: 6}
seed: 9
)";
  const EnvironmentConfig c = read_environment_config(ConfigNode::load_string(yaml, "scenario.yaml"));
  EXPECT_EQ(c.origin.lat_deg, -35.363261);
  EXPECT_EQ(c.origin.alt_m, 584.0);
  EXPECT_EQ(c.gravity, EnvironmentConfig::GravityModel::kWgs84);
  EXPECT_EQ(c.magnetic.source, MagneticFieldConfig::Source::kFixed);
  EXPECT_EQ(c.magnetic.fixed_ned_gauss, Vec3(0.25, 0.05, -0.5));
  EXPECT_EQ(c.magnetic.decimal_year, 2027.25);
  EXPECT_EQ(c.wind.mean_ned_m_s, Vec3(2, -1, 0));
  EXPECT_TRUE(c.wind.gust.enabled);
  EXPECT_EQ(c.wind.gust.duration_s, 3.0);
  EXPECT_EQ(c.wind.gust.vertical_fraction, 0.2);
  EXPECT_TRUE(c.wind.turbulence.enabled);
  EXPECT_EQ(c.wind.turbulence.wind_speed_20ft_m_s, 6.0);
  EXPECT_EQ(c.seed, 9u);
  EXPECT_NO_THROW(Environment{c});
}

TEST(EnvironmentConfigReader, ErrorsNameTheKey) {
  auto error = [](const std::string& yaml) {
    try {
      read_environment_config(ConfigNode::load_string(yaml, "scenario.yaml"));
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("origin: {lat_deg: 95}").find("origin.lat_deg"), std::string::npos);
  EXPECT_NE(error("gravity: moon").find("gravity"), std::string::npos);
  EXPECT_NE(error("magnetic: {source: igrf}").find("magnetic.source"), std::string::npos);
  EXPECT_NE(error("magnetic: {cof_file: missing.COF}").find("file not found"), std::string::npos);
  EXPECT_NE(error("wind: {gust: {duration_s: 0}}").find("wind.gust.duration_s"), std::string::npos);
}

TEST(EnvironmentConfigReader, CofFileIsRelativeToTheYamlFile) {
  const std::string fake_file = HILSIM_SOURCE_DIR "/src/geo/data/scenario.yaml";
  const EnvironmentConfig c =
      read_environment_config(ConfigNode::load_string("magnetic: {cof_file: WMM.COF}", fake_file));
  EXPECT_EQ(c.magnetic.cof_path, HILSIM_SOURCE_DIR "/src/geo/data/WMM.COF");
}

}  // namespace
}  // namespace hilsim::sim
