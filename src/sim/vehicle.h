#pragma once
// Vehicle: one simulated vehicle as the framework core sees it (paper
// Fig. 5) — a dynamics model of any kind (built-in C++, C plug-in) behind
// DynamicsModel, its environment (atmosphere, gravity, magnetic field,
// wind) and its sensors, stepped together at a fixed simulation rate.
//
//   step(u, ext):  env = environment.sample(p, t)
//                  model.step(u, env, ext, dt)     t += dt, k += 1
//                  sensors.update(k, t, model.sample(), env)
//
// Sensor outputs are decoupled from the simulation rate by sub-stepping:
// each sensor fires on the steps where k % (sim_rate / sensor_rate) == 0.
// Time is the step count times the period (integer nanoseconds): no clock
// is read; the same seed and inputs give the same run, bit for bit.
//
// Thread safety: none; a Vehicle belongs to the one thread that steps it.

#include <cstdint>
#include <memory>
#include <string>

#include "common/time.h"
#include "sim/dynamics_model.h"
#include "sim/environment.h"
#include "sim/sensor_suite.h"

namespace hilsim::sim {

struct VehicleSetup {
  std::string name = "vehicle";
  double sim_rate_hz = 250.0;
  RigidBodyState initial;  // where it starts; put on the ground if start_on_ground
  bool start_on_ground = true;  // z from the ground and the model's clearance
  EnvironmentConfig environment;
  SensorSuiteConfig sensors;  // sensors.sim_rate_hz is set from sim_rate_hz
};

class Vehicle {
 public:
  // throws std::invalid_argument for a bad rate (sensor rates must divide it)
  Vehicle(std::unique_ptr<DynamicsModel> model, VehicleSetup setup, const WorldQuery* world = nullptr);

  // one simulation step with the actuators and external wrench held over it
  void step(const ActuatorInput& input, const ExternalWrench& external = {});
  // back to the initial state at t = 0 (the sensors keep their random streams)
  void reset();
  // fault injection (DynamicsModel::set_actuator_failed); false when the model has none
  bool set_actuator_failed(int channel, bool failed) { return model_->set_actuator_failed(channel, failed); }
  // fault injection (DynamicsModel::set_actuator_efficiency); false when the model has none
  bool set_actuator_efficiency(int channel, double thrust_scale) {
    return model_->set_actuator_efficiency(channel, thrust_scale);
  }
  // fault injection: SensorSuite::set_faults, Environment::set_wind_shift
  void set_sensor_faults(const SensorFaults& faults) { sensors_.set_faults(faults); }
  void set_wind_shift(const Vec3& shift_ned_m_s) { environment_.set_wind_shift(shift_ned_m_s); }
  // fault injection: SensorSuite::set_noise_scale, Environment::command_gust
  void set_sensor_noise_scale(double scale) { sensors_.set_noise_scale(scale); }
  void command_gust(TimeNs start_ns, const Vec3& peak_ned_m_s, double duration_s) {
    environment_.command_gust(start_ns, peak_ned_m_s, duration_s);
  }

  const std::string& name() const { return setup_.name; }
  std::uint64_t step_index() const { return step_; }
  TimeNs time_ns() const { return static_cast<TimeNs>(step_) * period_ns_; }
  TimeNs period_ns() const { return period_ns_; }
  double sim_rate_hz() const { return setup_.sim_rate_hz; }

  const KinematicSample& truth() const { return model_->sample(); }
  const SensorOutputs& sensors() const { return sensors_.outputs(); }
  const EnvironmentSample& environment_sample() const { return env_sample_; }
  const Environment& environment() const { return environment_; }
  const DynamicsModel& model() const { return *model_; }
  const SensorSuite& sensor_suite() const { return sensors_; }

 private:
  std::unique_ptr<DynamicsModel> model_;
  VehicleSetup setup_;
  Environment environment_;
  SensorSuite sensors_;
  TimeNs period_ns_;
  double dt_s_;
  std::uint64_t step_ = 0;
  EnvironmentSample env_sample_;
  RigidBodyState start_;
};

}  // namespace hilsim::sim
