#pragma once
// DynamicsModel: the one interface every vehicle model implements (paper
// Fig. 5: one Vehicle class wraps many dynamic models). Built-in C++ models
// (Multirotor, Rover) and models loaded from a C shared library (CModel) all
// look the same to the Vehicle that owns them.
//
// Contract:
//   reset(state)   puts the vehicle at `state` with its actuators at rest
//                  (rotors stopped, wheels still) and fills sample(); until
//                  the first step, sample()'s accelerations and on_ground are
//                  those of a standard environment (ground at z = 0, no wind).
//   step(u, env, ext, dt)
//                  advances the model by dt seconds holding the actuator
//                  input `u`, the environment `env` and the external wrench
//                  `ext` constant over the step. Allocates nothing, takes no
//                  lock, never reads a clock. Throws std::invalid_argument
//                  only for a dt that is not positive and finite, or (for
//                  fixed-step models) not a whole multiple of sample_time_s().
//   sample()       the state at the end of the last step, with the true
//                  acceleration dv/dt in NED (gravity's effect included; the
//                  accelerometer reads R_body_ned * (a_ned - g_ned)), the body
//                  angular acceleration and whether the vehicle touches the
//                  ground, all evaluated at the end of the step.
//
// Frames and units: see vehicle_state.h (NED world, FRD body, SI units).
// Thread safety: none; a model belongs to the one sim thread that steps it.

#include <string_view>

#include "sim/vehicle_state.h"

namespace hilsim::sim {

class DynamicsModel {
 public:
  virtual ~DynamicsModel() = default;

  virtual void reset(const RigidBodyState& initial) = 0;
  virtual void step(const ActuatorInput& input, const EnvironmentSample& env, const ExternalWrench& external,
                    double dt_s) = 0;
  virtual const KinematicSample& sample() const = 0;

  // short model name, e.g. "x500" (the preset name or the C model's name)
  virtual std::string_view name() const = 0;
  // how many ActuatorInput channels the model reads, from controls[0]
  virtual int actuator_count() const = 0;

  // fixed sample time the model must be stepped at (dt a whole multiple of
  // it), or 0 when any positive dt is accepted
  virtual double sample_time_s() const { return 0.0; }
  // fault injection: actuator `channel` stops for good (a broken rotor, a
  // dead motor) until reset() or until cleared; false when the model has no
  // such fault (the default)
  virtual bool set_actuator_failed(int channel, bool failed) {
    (void)channel, (void)failed;
    return false;
  }
  // fault injection: actuator `channel` gives `thrust_scale` (0..1) of its
  // thrust from now on (a chipped prop, a weak motor; 1: healthy); false when
  // the model has no such fault (the default)
  virtual bool set_actuator_efficiency(int channel, double thrust_scale) {
    (void)channel, (void)thrust_scale;
    return false;
  }
  // distance from the body origin down to the lowest ground contact point
  // with the vehicle level: spawn at z = ground_z - ground_clearance_m() to
  // start resting on the ground
  virtual double ground_clearance_m() const { return 0.0; }

 protected:
  DynamicsModel() = default;
  DynamicsModel(const DynamicsModel&) = default;
  DynamicsModel& operator=(const DynamicsModel&) = default;
};

}  // namespace hilsim::sim
