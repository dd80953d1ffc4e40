#pragma once
// One vehicle's sensors together, stepped with the simulation.
//
// update() is called once per simulation step with the step index; each
// sensor produces an output only on the steps where step_index % divisor == 0
// (divisor = sim rate / sensor rate), so sensor rates are decoupled from the
// simulation rate. The IMU also sees every step in between when it averages.
// SensorOutputs holds the latest value of every sensor and, for this step
// only, which of them were updated (sensor_updated bits).
//
// Seeds: each sensor's generator is seeded from config.seed through
// Rng::derive_seed with a fixed stream number per sensor, so one seed gives
// the same run and sensors stay independent of each other.
//
// Hot path: update() allocates nothing (delay lines are preallocated) and
// calls GeographicLib only at the GPS rate.
// Thread safety: none; one suite per vehicle on the sim thread.

#include <cstdint>
#include <optional>

#include "common/time.h"
#include "sim/airspeed.h"
#include "sim/barometer.h"
#include "sim/environment.h"
#include "sim/gps.h"
#include "sim/imu.h"
#include "sim/magnetometer.h"
#include "sim/optical_flow.h"
#include "sim/rangefinder.h"
#include "sim/sensor_faults.h"
#include "sim/vehicle_state.h"
#include "sim/world_query.h"

namespace hilsim::sim {

// Which of the suite's IMU-rate sensors a step updated (SensorOutputs::updated).
// The simulator's own flags: a publisher maps them to its protocol's bits
// (runtime/hil_messages.h does, to HIL_SENSOR's fields_updated).
namespace sensor_updated {
inline constexpr std::uint32_t kImu = 1u << 0;  // accelerometer and gyro
inline constexpr std::uint32_t kMag = 1u << 1;
inline constexpr std::uint32_t kBaro = 1u << 2;  // pressure, pressure altitude, temperature
inline constexpr std::uint32_t kAirspeed = 1u << 3;  // differential pressure
inline constexpr std::uint32_t kAll = kImu | kMag | kBaro | kAirspeed;
}  // namespace sensor_updated

struct SensorSuiteConfig {
  double sim_rate_hz = 250.0;
  std::uint64_t seed = 1;
  ImuConfig imu;
  MagnetometerConfig magnetometer;
  BarometerConfig barometer;
  GpsConfig gps;
  AirspeedConfig airspeed;
  RangefinderConfig rangefinder;
  OpticalFlowConfig optical_flow;
};

struct SensorOutputs {
  TimeNs t_ns = 0;  // time of the last update()
  // latest values (valid once the matching flag has been set at least once)
  ImuSample imu;
  MagSample mag;
  BaroSample baro;
  AirspeedSample airspeed;
  GpsSample gps;
  RangeSample range;
  OpticalFlowSample optical_flow;
  // what this step updated
  std::uint32_t updated = 0;  // sensor_updated bits
  bool gps_updated = false;
  bool range_updated = false;
  bool optical_flow_updated = false;

  bool imu_updated() const { return (updated & sensor_updated::kImu) != 0; }
  bool mag_updated() const { return (updated & sensor_updated::kMag) != 0; }
  bool baro_updated() const { return (updated & sensor_updated::kBaro) != 0; }
  bool airspeed_updated() const { return (updated & sensor_updated::kAirspeed) != 0; }
};

class SensorSuite {
 public:
  // throws std::invalid_argument naming the sensor when a rate does not divide the sim rate
  explicit SensorSuite(const SensorSuiteConfig& config);

  // one simulation step: `kin` is the state after the step at t_ns, `env_sample`
  // what the environment gave for it (gravity, wind, density)
  void update(std::uint64_t step_index, TimeNs t_ns, const KinematicSample& kin, const Environment& env,
              const EnvironmentSample& env_sample, const WorldQuery& world);
  // same, with the environment's own world
  void update(std::uint64_t step_index, TimeNs t_ns, const KinematicSample& kin, const Environment& env,
              const EnvironmentSample& env_sample) {
    update(step_index, t_ns, kin, env, env_sample, env.world());
  }

  const SensorOutputs& outputs() const { return out_; }
  const SensorSuiteConfig& config() const { return config_; }

  // the sensors, for inspection (null when disabled)
  const Imu* imu() const { return imu_ ? &*imu_ : nullptr; }
  const Magnetometer* magnetometer() const { return mag_ ? &*mag_ : nullptr; }
  const Barometer* barometer() const { return baro_ ? &*baro_ : nullptr; }
  const Gps* gps() const { return gps_ ? &*gps_ : nullptr; }
  const AirspeedSensor* airspeed() const { return airspeed_ ? &*airspeed_ : nullptr; }
  const Rangefinder* rangefinder() const { return range_ ? &*range_ : nullptr; }
  const OpticalFlow* optical_flow() const { return flow_ ? &*flow_ : nullptr; }

  // fault injection: the white noise of the IMU, magnetometer, barometer and
  // GPS times `scale` (1: as configured; biases and the GPS wander unchanged)
  void set_noise_scale(double scale);
  // fault injection: what the failing sensors do from the next update on
  // (sim/sensor_faults.h); a baro drift counts from the update after it is set
  void set_faults(const SensorFaults& faults);
  const SensorFaults& faults() const { return faults_; }

 private:
  SensorSuiteConfig config_;
  std::optional<Imu> imu_;
  std::optional<Magnetometer> mag_;
  std::optional<Barometer> baro_;
  std::optional<Gps> gps_;
  std::optional<AirspeedSensor> airspeed_;
  std::optional<Rangefinder> range_;
  std::optional<OpticalFlow> flow_;
  SensorOutputs out_;
  SensorFaults faults_;
  double baro_offset_m_ = 0.0;  // the drift so far
  double baro_base_m_ = 0.0;  // the offset when the current rate was set
  TimeNs baro_drift_from_ns_ = -1;  // -1: from the next baro update
  double gps_noise_scale_ = 1.0;  // set_noise_scale's, before jamming
};

}  // namespace hilsim::sim
