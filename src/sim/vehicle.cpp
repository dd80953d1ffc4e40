#include "sim/vehicle.h"

#include <cmath>
#include <stdexcept>

namespace hilsim::sim {
namespace {

SensorSuiteConfig with_rate(SensorSuiteConfig c, double rate_hz) {
  c.sim_rate_hz = rate_hz;
  return c;
}

}  // namespace

Vehicle::Vehicle(std::unique_ptr<DynamicsModel> model, VehicleSetup setup, const WorldQuery* world)
    : model_(std::move(model)),
      setup_(std::move(setup)),
      environment_(setup_.environment, world),
      sensors_(with_rate(setup_.sensors, setup_.sim_rate_hz)),
      period_ns_(hilsim::period_ns(setup_.sim_rate_hz)),
      dt_s_(1.0 / setup_.sim_rate_hz) {
  if (!model_) throw std::invalid_argument("vehicle '" + setup_.name + "': no dynamics model");
  if (!(setup_.sim_rate_hz > 0) || !std::isfinite(setup_.sim_rate_hz))
    throw std::invalid_argument("vehicle '" + setup_.name + "': simulation rate must be positive");
  const double st = model_->sample_time_s();
  if (st > 0) {
    const double ratio = dt_s_ / st;
    if (std::abs(ratio - std::round(ratio)) > 1e-9 || std::round(ratio) < 1)
      throw std::invalid_argument("vehicle '" + setup_.name + "': the simulation step " + std::to_string(dt_s_) +
                                  " s is not a whole multiple of the model's sample time " + std::to_string(st) + " s");
  }
  start_ = setup_.initial;
  if (setup_.start_on_ground) {
    const double ground = environment_.world().ground_z_ned_m(start_.p_ned_m.x(), start_.p_ned_m.y());
    start_.p_ned_m.z() = ground - model_->ground_clearance_m();
  }
  reset();
}

void Vehicle::reset() {
  step_ = 0;
  model_->reset(start_);
  env_sample_ = environment_.sample(start_.p_ned_m, 0);
}

void Vehicle::step(const ActuatorInput& input, const ExternalWrench& external) {
  env_sample_ = environment_.sample(model_->sample().state.p_ned_m, time_ns());
  model_->step(input, env_sample_, external, dt_s_);
  ++step_;
  sensors_.update(step_, time_ns(), model_->sample(), environment_, env_sample_);
}

}  // namespace hilsim::sim
