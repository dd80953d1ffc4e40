#pragma once
// Reading sensor and environment settings from YAML through ConfigNode, in
// one place. Every key is optional (the struct defaults stand), unknown keys
// are rejected, and each value is range-checked; errors are ConfigError
// naming file, line, key and the allowed range. Sensor rates must divide the
// simulation rate; a delay is given as delay_samples (output periods) or
// delay_s (must be a whole number of output periods).
//
// sensors:                       # read_sensor_suite_config
//   seed: 7
//   imu: {rate_hz: 250, average_substeps: true, delay_samples: 0,
//         accel: {noise_density: 0.00186, bias_random_walk: 0.0004, bias_correlation_time_s: 300,
//                 turn_on_bias_stddev: 0, constant_bias: [0, 0, 0], scale: [1, 1, 1], range_m_s2: 156.9},
//         gyro:  {... the same noise keys ..., range_deg_s: 2000}}
//   magnetometer: {enabled, rate_hz, delay_samples|delay_s, <noise keys>, constant_bias: [..], scale: [..], range_gauss}
//   barometer: {enabled, rate_hz, delay_*, pressure: {<noise keys>, constant_bias_pa},
//               temperature: {<noise keys>, offset_k}}
//   gps: {enabled, rate_hz, delay_*, horizontal_gm_stddev_m, vertical_gm_stddev_m, gm_correlation_time_s,
//         horizontal_noise_stddev_m, vertical_noise_stddev_m, horizontal_velocity_noise_stddev_m_s,
//         vertical_velocity_noise_stddev_m_s, fix_type, satellites_visible, reported_eph_m, reported_epv_m}
//   airspeed: {enabled, rate_hz, delay_*, <noise keys>, constant_bias_pa}
//   rangefinder: {enabled, rate_hz, delay_*, min_distance_m, max_distance_m, <noise keys>, position_frd_m: [..]}
//   optical_flow: {enabled, rate_hz, delay_*, min_distance_m, max_distance_m, flow: {<noise keys>},
//                  gyro: {<noise keys>}, good_quality}
// environment:                   # read_environment_config
//   origin: {lat_deg: 47.397742, lon_deg: 8.545594, alt_m: 488}
//   gravity: constant | wgs84
//   magnetic: {source: wmm | fixed, decimal_year: 2026.0, field_ned_gauss: [0.215, 0.01, 0.43],
//              cof_file: WMM.COF}   # relative to the YAML file's folder
//   wind: {mean_ned_m_s: [0, 0, 0],
//          gust: {enabled, amplitude_m_s, duration_s, mean_interval_s, vertical_fraction},
//          turbulence: {enabled, wind_speed_20ft_m_s, min_reference_speed_m_s}}
//   seed: 1
// <noise keys> = noise_density, bias_random_walk, bias_correlation_time_s, turn_on_bias_stddev

#include "common/config.h"
#include "sim/environment.h"
#include "sim/sensor_suite.h"

namespace hilsim::sim {

SensorSuiteConfig read_sensor_suite_config(const ConfigNode& node, double sim_rate_hz);
EnvironmentConfig read_environment_config(const ConfigNode& node);

ImuConfig read_imu_config(const ConfigNode& node, double sim_rate_hz);
MagnetometerConfig read_magnetometer_config(const ConfigNode& node, double sim_rate_hz);
BarometerConfig read_barometer_config(const ConfigNode& node, double sim_rate_hz);
GpsConfig read_gps_config(const ConfigNode& node, double sim_rate_hz);
AirspeedConfig read_airspeed_config(const ConfigNode& node, double sim_rate_hz);
RangefinderConfig read_rangefinder_config(const ConfigNode& node, double sim_rate_hz);
OpticalFlowConfig read_optical_flow_config(const ConfigNode& node, double sim_rate_hz);
WindConfig read_wind_config(const ConfigNode& node);

}  // namespace hilsim::sim
