#pragma once
// CModel: a DynamicsModel backed by a model compiled from C and loaded from a
// shared library that implements the ABI in sim/model_plugin.h (the shape
// Simulink Embedded Coder gives a reusable-function model).
//
// Construction dlopen()s the library, checks its ABI version, struct sizes
// and required symbols, creates one instance, applies the given parameters
// and initialises it at rest at the origin. Several CModels may load the same
// library; each has its own instance.
// step(dt) calls the library's step dt / sample_time_s() times with the
// inputs held; a dt that is not a whole multiple of the sample time throws
// std::invalid_argument (check it once up front with substeps_for()).
//
// Errors: CModelError (a std::runtime_error) whose message names the library
// path and what was wrong (missing file, missing symbol, ABI mismatch, a
// failing create / initialize / step, an unknown parameter).
// Thread safety: none; one owner thread per CModel.

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "sim/dynamics_model.h"
#include "sim/model_plugin.h"

namespace hilsim::sim {

class CModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class CModel final : public DynamicsModel {
 public:
  // parameters are passed to hilsim_model_set_parameter before initialize
  explicit CModel(const std::string& library_path, const std::vector<std::pair<std::string, double>>& parameters = {});
  ~CModel() override;
  CModel(const CModel&) = delete;
  CModel& operator=(const CModel&) = delete;

  void reset(const RigidBodyState& initial) override;
  void step(const ActuatorInput& input, const EnvironmentSample& env, const ExternalWrench& external,
            double dt_s) override;
  const KinematicSample& sample() const override { return sample_; }
  std::string_view name() const override { return name_; }
  int actuator_count() const override { return actuator_count_; }
  double sample_time_s() const override { return sample_time_s_; }
  double ground_clearance_m() const override { return ground_clearance_m_; }

  // library steps per host step of dt_s; throws std::invalid_argument when
  // dt_s is not a positive whole multiple of sample_time_s()
  int substeps_for(double dt_s) const;
  const std::string& library_path() const { return path_; }

 private:
  void close();

  std::string path_;
  std::string name_;
  void* handle_ = nullptr;
  HilsimModelInstance* instance_ = nullptr;
  HilsimModelInitializeFn initialize_ = nullptr;
  HilsimModelStepFn step_ = nullptr;
  HilsimModelTerminateFn terminate_ = nullptr;
  int actuator_count_ = 0;
  double sample_time_s_ = 0.0;
  double ground_clearance_m_ = 0.0;
  KinematicSample sample_;
  HilsimModelInputs inputs_{};
  HilsimModelOutputs outputs_{};
  double cached_dt_s_ = -1.0;
  int cached_substeps_ = 0;
};

}  // namespace hilsim::sim
