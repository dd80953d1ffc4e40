#include "sim/sensor_config.h"

#include <climits>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

namespace hilsim::sim {
namespace {

constexpr double kMaxRateHz = 100000.0;
constexpr long long kMaxDelaySamples = 10000;
constexpr double kBig = 1e9;

std::string number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

Vec3 read_vec3(const ConfigNode& node, const std::string& key, const Vec3& fallback, double min, double max) {
  const std::vector<double> v = node.get_vector(key, 3, {fallback.x(), fallback.y(), fallback.z()});
  for (double x : v)
    if (!std::isfinite(x) || x < min || x > max)
      node[key].fail("expected three numbers in [" + number(min) + ", " + number(max) + "]");
  return Vec3(v[0], v[1], v[2]);
}

// rate_hz: positive, at most the sim rate, and a divisor of it
double read_rate(const ConfigNode& node, double fallback, double sim_rate_hz) {
  const double rate = node.get_double("rate_hz", fallback, 1e-3, kMaxRateHz);
  if (rate > sim_rate_hz)
    node["rate_hz"].fail("rate " + number(rate) + " Hz is above the simulation rate " + number(sim_rate_hz) + " Hz");
  try {
    sensor_rate_divisor("sensor", rate, sim_rate_hz);
  } catch (const std::invalid_argument&) {
    const ConfigNode at = node.has("rate_hz") ? node["rate_hz"] : node;
    at.fail("rate " + number(rate) + " Hz does not divide the simulation rate " + number(sim_rate_hz) +
            " Hz; use sim_rate / N for an integer N");
  }
  return rate;
}

// delay_samples or delay_s (a whole number of output periods)
int read_delay(const ConfigNode& node, int fallback, double rate_hz) {
  if (node.has("delay_samples") && node.has("delay_s")) node.fail("give delay_samples or delay_s, not both");
  if (node.has("delay_s")) {
    const double delay_s = node.require_double("delay_s", 0.0, 100.0);
    const double periods = delay_s * rate_hz;
    const double whole = std::round(periods);
    if (std::abs(periods - whole) > 1e-6 || whole > kMaxDelaySamples)
      node["delay_s"].fail("delay " + number(delay_s) + " s is not a whole number of output periods (1 / " +
                           number(rate_hz) + " Hz = " + number(1.0 / rate_hz) + " s) up to " +
                           std::to_string(kMaxDelaySamples));
    return static_cast<int>(whole);
  }
  return static_cast<int>(node.get_int("delay_samples", fallback, 0, kMaxDelaySamples));
}

NoiseModelConfig read_noise(const ConfigNode& node, const NoiseModelConfig& fallback) {
  NoiseModelConfig c;
  c.noise_density = node.get_double("noise_density", fallback.noise_density, 0.0, kBig);
  c.bias_random_walk = node.get_double("bias_random_walk", fallback.bias_random_walk, 0.0, kBig);
  c.bias_correlation_time_s = node.get_double("bias_correlation_time_s", fallback.bias_correlation_time_s, 0.0, 1e9);
  c.turn_on_bias_stddev = node.get_double("turn_on_bias_stddev", fallback.turn_on_bias_stddev, 0.0, kBig);
  return c;
}

const std::vector<std::string> kNoiseKeys = {"noise_density", "bias_random_walk", "bias_correlation_time_s",
                                             "turn_on_bias_stddev"};

std::vector<std::string> with_noise_keys(std::vector<std::string> keys) {
  keys.insert(keys.end(), kNoiseKeys.begin(), kNoiseKeys.end());
  return keys;
}

}  // namespace

ImuConfig read_imu_config(const ConfigNode& node, double sim_rate_hz) {
  ImuConfig c;
  if (!node.defined()) return c;
  node.expect_keys({"enabled", "rate_hz", "average_substeps", "delay_samples", "delay_s", "accel", "gyro"});
  c.enabled = node.get_bool("enabled", c.enabled);
  c.rate_hz = read_rate(node, c.rate_hz, sim_rate_hz);
  c.average_substeps = node.get_bool("average_substeps", c.average_substeps);
  c.delay_samples = read_delay(node, c.delay_samples, c.rate_hz);
  if (const ConfigNode a = node["accel"]; a.defined()) {
    a.expect_keys(with_noise_keys({"constant_bias", "scale", "range_m_s2"}));
    c.accel_noise = read_noise(a, c.accel_noise);
    c.accel_constant_bias_m_s2 = read_vec3(a, "constant_bias", c.accel_constant_bias_m_s2, -100.0, 100.0);
    c.accel_scale = read_vec3(a, "scale", c.accel_scale, 0.5, 2.0);
    c.accel_range_m_s2 = a.get_double("range_m_s2", c.accel_range_m_s2, 1.0, 10000.0);
  }
  if (const ConfigNode g = node["gyro"]; g.defined()) {
    g.expect_keys(with_noise_keys({"constant_bias", "scale", "range_deg_s"}));
    c.gyro_noise = read_noise(g, c.gyro_noise);
    c.gyro_constant_bias_rad_s = read_vec3(g, "constant_bias", c.gyro_constant_bias_rad_s, -10.0, 10.0);
    c.gyro_scale = read_vec3(g, "scale", c.gyro_scale, 0.5, 2.0);
    c.gyro_range_rad_s = g.get_double("range_deg_s", c.gyro_range_rad_s * kRadToDeg, 1.0, 100000.0) * kDegToRad;
  }
  return c;
}

MagnetometerConfig read_magnetometer_config(const ConfigNode& node, double sim_rate_hz) {
  MagnetometerConfig c;
  if (!node.defined()) return c;
  node.expect_keys(
      with_noise_keys({"enabled", "rate_hz", "delay_samples", "delay_s", "constant_bias", "scale", "range_gauss"}));
  c.enabled = node.get_bool("enabled", c.enabled);
  c.rate_hz = read_rate(node, c.rate_hz, sim_rate_hz);
  c.delay_samples = read_delay(node, c.delay_samples, c.rate_hz);
  c.noise = read_noise(node, c.noise);
  c.constant_bias_gauss = read_vec3(node, "constant_bias", c.constant_bias_gauss, -10.0, 10.0);
  c.scale = read_vec3(node, "scale", c.scale, 0.5, 2.0);
  c.range_gauss = node.get_double("range_gauss", c.range_gauss, 0.1, 100.0);
  return c;
}

BarometerConfig read_barometer_config(const ConfigNode& node, double sim_rate_hz) {
  BarometerConfig c;
  if (!node.defined()) return c;
  node.expect_keys({"enabled", "rate_hz", "delay_samples", "delay_s", "pressure", "temperature"});
  c.enabled = node.get_bool("enabled", c.enabled);
  c.rate_hz = read_rate(node, c.rate_hz, sim_rate_hz);
  c.delay_samples = read_delay(node, c.delay_samples, c.rate_hz);
  if (const ConfigNode p = node["pressure"]; p.defined()) {
    p.expect_keys(with_noise_keys({"constant_bias_pa"}));
    c.pressure_noise = read_noise(p, c.pressure_noise);
    c.pressure_constant_bias_pa = p.get_double("constant_bias_pa", c.pressure_constant_bias_pa, -10000.0, 10000.0);
  }
  if (const ConfigNode t = node["temperature"]; t.defined()) {
    t.expect_keys(with_noise_keys({"offset_k"}));
    c.temperature_noise = read_noise(t, c.temperature_noise);
    c.temperature_offset_k = t.get_double("offset_k", c.temperature_offset_k, -100.0, 100.0);
  }
  return c;
}

GpsConfig read_gps_config(const ConfigNode& node, double sim_rate_hz) {
  GpsConfig c;
  if (!node.defined()) return c;
  node.expect_keys({"enabled", "rate_hz", "delay_samples", "delay_s", "horizontal_gm_stddev_m", "vertical_gm_stddev_m",
                    "gm_correlation_time_s", "horizontal_noise_stddev_m", "vertical_noise_stddev_m",
                    "horizontal_velocity_noise_stddev_m_s", "vertical_velocity_noise_stddev_m_s", "fix_type",
                    "satellites_visible", "reported_eph_m", "reported_epv_m"});
  c.enabled = node.get_bool("enabled", c.enabled);
  c.rate_hz = read_rate(node, c.rate_hz, sim_rate_hz);
  if (c.rate_hz < 1.0 || c.rate_hz > 100.0) node["rate_hz"].fail("expected a GPS rate in [1, 100] Hz");
  c.delay_samples = read_delay(node, c.delay_samples, c.rate_hz);
  c.horizontal_gm_stddev_m = node.get_double("horizontal_gm_stddev_m", c.horizontal_gm_stddev_m, 0.0, 1000.0);
  c.vertical_gm_stddev_m = node.get_double("vertical_gm_stddev_m", c.vertical_gm_stddev_m, 0.0, 1000.0);
  c.gm_correlation_time_s = node.get_double("gm_correlation_time_s", c.gm_correlation_time_s, 0.01, 1e6);
  c.horizontal_noise_stddev_m = node.get_double("horizontal_noise_stddev_m", c.horizontal_noise_stddev_m, 0.0, 1000.0);
  c.vertical_noise_stddev_m = node.get_double("vertical_noise_stddev_m", c.vertical_noise_stddev_m, 0.0, 1000.0);
  c.horizontal_velocity_noise_stddev_m_s =
      node.get_double("horizontal_velocity_noise_stddev_m_s", c.horizontal_velocity_noise_stddev_m_s, 0.0, 100.0);
  c.vertical_velocity_noise_stddev_m_s =
      node.get_double("vertical_velocity_noise_stddev_m_s", c.vertical_velocity_noise_stddev_m_s, 0.0, 100.0);
  c.fix_type = static_cast<int>(node.get_int("fix_type", c.fix_type, 0, 8));
  c.satellites_visible = static_cast<int>(node.get_int("satellites_visible", c.satellites_visible, 0, 254));
  c.reported_eph_m = node.get_double("reported_eph_m", c.reported_eph_m, 0.0, 1000.0);
  c.reported_epv_m = node.get_double("reported_epv_m", c.reported_epv_m, 0.0, 1000.0);
  return c;
}

AirspeedConfig read_airspeed_config(const ConfigNode& node, double sim_rate_hz) {
  AirspeedConfig c;
  if (!node.defined()) return c;
  node.expect_keys(with_noise_keys({"enabled", "rate_hz", "delay_samples", "delay_s", "constant_bias_pa"}));
  c.enabled = node.get_bool("enabled", c.enabled);
  c.rate_hz = read_rate(node, c.rate_hz, sim_rate_hz);
  c.delay_samples = read_delay(node, c.delay_samples, c.rate_hz);
  c.noise = read_noise(node, c.noise);
  c.constant_bias_pa = node.get_double("constant_bias_pa", c.constant_bias_pa, -1000.0, 1000.0);
  return c;
}

RangefinderConfig read_rangefinder_config(const ConfigNode& node, double sim_rate_hz) {
  RangefinderConfig c;
  if (!node.defined()) return c;
  node.expect_keys(with_noise_keys(
      {"enabled", "rate_hz", "delay_samples", "delay_s", "min_distance_m", "max_distance_m", "position_frd_m"}));
  c.enabled = node.get_bool("enabled", c.enabled);
  c.rate_hz = read_rate(node, c.rate_hz, sim_rate_hz);
  c.delay_samples = read_delay(node, c.delay_samples, c.rate_hz);
  c.min_distance_m = node.get_double("min_distance_m", c.min_distance_m, 0.0, 1000.0);
  c.max_distance_m = node.get_double("max_distance_m", c.max_distance_m, 0.01, 10000.0);
  if (c.max_distance_m <= c.min_distance_m)
    node.fail("max_distance_m (" + number(c.max_distance_m) + ") must exceed min_distance_m (" +
              number(c.min_distance_m) + ")");
  c.noise = read_noise(node, c.noise);
  c.position_frd_m = read_vec3(node, "position_frd_m", c.position_frd_m, -100.0, 100.0);
  return c;
}

OpticalFlowConfig read_optical_flow_config(const ConfigNode& node, double sim_rate_hz) {
  OpticalFlowConfig c;
  if (!node.defined()) return c;
  node.expect_keys({"enabled", "rate_hz", "delay_samples", "delay_s", "min_distance_m", "max_distance_m", "flow",
                    "gyro", "good_quality"});
  c.enabled = node.get_bool("enabled", c.enabled);
  c.rate_hz = read_rate(node, c.rate_hz, sim_rate_hz);
  c.delay_samples = read_delay(node, c.delay_samples, c.rate_hz);
  c.min_distance_m = node.get_double("min_distance_m", c.min_distance_m, 0.0, 1000.0);
  c.max_distance_m = node.get_double("max_distance_m", c.max_distance_m, 0.01, 10000.0);
  if (c.max_distance_m <= c.min_distance_m)
    node.fail("max_distance_m (" + number(c.max_distance_m) + ") must exceed min_distance_m (" +
              number(c.min_distance_m) + ")");
  if (const ConfigNode fl = node["flow"]; fl.defined()) {
    fl.expect_keys(kNoiseKeys);
    c.flow_noise = read_noise(fl, c.flow_noise);
  }
  if (const ConfigNode g = node["gyro"]; g.defined()) {
    g.expect_keys(kNoiseKeys);
    c.gyro_noise = read_noise(g, c.gyro_noise);
  }
  c.good_quality = static_cast<int>(node.get_int("good_quality", c.good_quality, 1, 255));
  return c;
}

SensorSuiteConfig read_sensor_suite_config(const ConfigNode& node, double sim_rate_hz) {
  if (!(sim_rate_hz > 0.0)) throw ConfigError(node.where() + ": simulation rate must be positive");
  SensorSuiteConfig c;
  c.sim_rate_hz = sim_rate_hz;
  if (!node.defined()) return c;
  node.expect_keys({"seed", "imu", "magnetometer", "barometer", "gps", "airspeed", "rangefinder", "optical_flow"});
  c.seed = static_cast<std::uint64_t>(node.get_int("seed", static_cast<long long>(c.seed), 0, LLONG_MAX));
  c.imu = read_imu_config(node["imu"], sim_rate_hz);
  c.magnetometer = read_magnetometer_config(node["magnetometer"], sim_rate_hz);
  c.barometer = read_barometer_config(node["barometer"], sim_rate_hz);
  c.gps = read_gps_config(node["gps"], sim_rate_hz);
  c.airspeed = read_airspeed_config(node["airspeed"], sim_rate_hz);
  c.rangefinder = read_rangefinder_config(node["rangefinder"], sim_rate_hz);
  c.optical_flow = read_optical_flow_config(node["optical_flow"], sim_rate_hz);
  return c;
}

WindConfig read_wind_config(const ConfigNode& node) {
  WindConfig c;
  if (!node.defined()) return c;
  node.expect_keys({"mean_ned_m_s", "gust", "turbulence"});
  c.mean_ned_m_s = read_vec3(node, "mean_ned_m_s", c.mean_ned_m_s, -100.0, 100.0);
  if (const ConfigNode g = node["gust"]; g.defined()) {
    g.expect_keys({"enabled", "amplitude_m_s", "duration_s", "mean_interval_s", "vertical_fraction"});
    c.gust.enabled = g.get_bool("enabled", c.gust.enabled);
    c.gust.amplitude_m_s = g.get_double("amplitude_m_s", c.gust.amplitude_m_s, 0.0, 100.0);
    c.gust.duration_s = g.get_double("duration_s", c.gust.duration_s, 0.01, 1000.0);
    c.gust.mean_interval_s = g.get_double("mean_interval_s", c.gust.mean_interval_s, 0.01, 1e6);
    c.gust.vertical_fraction = g.get_double("vertical_fraction", c.gust.vertical_fraction, 0.0, 1.0);
  }
  if (const ConfigNode t = node["turbulence"]; t.defined()) {
    t.expect_keys({"enabled", "wind_speed_20ft_m_s", "min_reference_speed_m_s"});
    c.turbulence.enabled = t.get_bool("enabled", c.turbulence.enabled);
    c.turbulence.wind_speed_20ft_m_s =
        t.get_double("wind_speed_20ft_m_s", c.turbulence.wind_speed_20ft_m_s, -1.0, 100.0);
    c.turbulence.min_reference_speed_m_s =
        t.get_double("min_reference_speed_m_s", c.turbulence.min_reference_speed_m_s, 0.01, 100.0);
  }
  return c;
}

EnvironmentConfig read_environment_config(const ConfigNode& node) {
  EnvironmentConfig c;
  if (!node.defined()) return c;
  node.expect_keys({"origin", "gravity", "magnetic", "wind", "seed"});
  if (const ConfigNode o = node["origin"]; o.defined()) {
    o.expect_keys({"lat_deg", "lon_deg", "alt_m"});
    c.origin.lat_deg = o.get_double("lat_deg", c.origin.lat_deg, -90.0, 90.0);
    c.origin.lon_deg = o.get_double("lon_deg", c.origin.lon_deg, -180.0, 180.0);
    c.origin.alt_m = o.get_double("alt_m", c.origin.alt_m, -1000.0, 20000.0);
  }
  const std::string gravity = node.get_choice("gravity", "constant", {"constant", "wgs84"});
  c.gravity = gravity == "wgs84" ? EnvironmentConfig::GravityModel::kWgs84 : EnvironmentConfig::GravityModel::kConstant;
  if (const ConfigNode m = node["magnetic"]; m.defined()) {
    m.expect_keys({"source", "decimal_year", "field_ned_gauss", "cof_file"});
    const std::string source = m.get_choice("source", "wmm", {"wmm", "fixed"});
    c.magnetic.source =
        source == "fixed" ? MagneticFieldConfig::Source::kFixed : MagneticFieldConfig::Source::kWorldMagneticModel;
    c.magnetic.decimal_year = m.get_double("decimal_year", c.magnetic.decimal_year, 1900.0, 2100.0);
    c.magnetic.fixed_ned_gauss = read_vec3(m, "field_ned_gauss", c.magnetic.fixed_ned_gauss, -2.0, 2.0);
    if (m.has("cof_file")) {
      // relative paths are relative to the YAML file's folder
      std::filesystem::path p = m.get_string("cof_file", "");
      if (p.is_relative() && std::filesystem::exists(std::filesystem::path(m.file()).parent_path()))
        p = std::filesystem::path(m.file()).parent_path() / p;
      if (!std::filesystem::exists(p)) m["cof_file"].fail("file not found: " + p.string());
      c.magnetic.cof_path = p.string();
    }
  }
  c.wind = read_wind_config(node["wind"]);
  c.seed = static_cast<std::uint64_t>(node.get_int("seed", static_cast<long long>(c.seed), 0, LLONG_MAX));
  return c;
}

}  // namespace hilsim::sim
