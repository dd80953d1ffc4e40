#include "sim/c_model.h"

#include <dlfcn.h>

#include <cmath>
#include <sstream>

namespace hilsim::sim {
namespace {

template <typename Fn>
Fn find_symbol(void* handle, const std::string& path, const char* symbol, bool required) {
  dlerror();
  void* p = dlsym(handle, symbol);
  if (p == nullptr && required) {
    const char* err = dlerror();
    throw CModelError("C model '" + path + "': missing required symbol '" + symbol + "'" +
                      (err ? std::string(" (") + err + ")" : std::string()));
  }
  return reinterpret_cast<Fn>(p);
}

void copy3(double* dst, const Vec3& v) {
  dst[0] = v.x();
  dst[1] = v.y();
  dst[2] = v.z();
}

Vec3 vec3(const double* s) { return Vec3(s[0], s[1], s[2]); }

}  // namespace

CModel::CModel(const std::string& library_path, const std::vector<std::pair<std::string, double>>& parameters)
    : path_(library_path) {
  handle_ = dlopen(library_path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle_ == nullptr) {
    const char* err = dlerror();
    throw CModelError("C model '" + path_ + "': cannot load library: " + (err ? err : "unknown error"));
  }
  try {
    // symbols first, so a wrong library fails before anything runs
    const auto info_fn = find_symbol<HilsimModelInfoFn>(handle_, path_, "hilsim_model_info", true);
    const auto create_fn = find_symbol<HilsimModelCreateFn>(handle_, path_, "hilsim_model_create", true);
    initialize_ = find_symbol<HilsimModelInitializeFn>(handle_, path_, "hilsim_model_initialize", true);
    step_ = find_symbol<HilsimModelStepFn>(handle_, path_, "hilsim_model_step", true);
    terminate_ = find_symbol<HilsimModelTerminateFn>(handle_, path_, "hilsim_model_terminate", true);
    const auto set_param_fn =
        find_symbol<HilsimModelSetParameterFn>(handle_, path_, "hilsim_model_set_parameter", false);

    // the description: ABI version, struct layout, sample time
    const HilsimModelInfo* info = info_fn();
    if (info == nullptr) throw CModelError("C model '" + path_ + "': hilsim_model_info() returned NULL");
    if (info->abi_version != HILSIM_MODEL_ABI_VERSION) {
      throw CModelError("C model '" + path_ + "': ABI version " + std::to_string(info->abi_version) +
                        ", this host supports version " + std::to_string(HILSIM_MODEL_ABI_VERSION) +
                        " (rebuild the model against this sim/model_plugin.h)");
    }
    if (info->inputs_size != sizeof(HilsimModelInputs) || info->outputs_size != sizeof(HilsimModelOutputs)) {
      std::ostringstream msg;
      msg << "C model '" << path_ << "': struct sizes differ from the host's (inputs " << info->inputs_size << " vs "
          << sizeof(HilsimModelInputs) << ", outputs " << info->outputs_size << " vs " << sizeof(HilsimModelOutputs)
          << " bytes)";
      throw CModelError(msg.str());
    }
    if (!(info->sample_time_s > 0.0) || !std::isfinite(info->sample_time_s)) {
      throw CModelError("C model '" + path_ + "': sample_time_s must be positive, got " +
                        std::to_string(info->sample_time_s));
    }
    if (info->actuator_count < 1 || info->actuator_count > HILSIM_MODEL_MAX_ACTUATORS) {
      throw CModelError("C model '" + path_ + "': actuator_count must be in [1, 16], got " +
                        std::to_string(info->actuator_count));
    }
    name_ = info->name ? info->name : "c_model";
    actuator_count_ = info->actuator_count;
    sample_time_s_ = info->sample_time_s;
    ground_clearance_m_ = std::isfinite(info->ground_clearance_m) ? info->ground_clearance_m : 0.0;

    instance_ = create_fn();
    if (instance_ == nullptr) throw CModelError("C model '" + path_ + "': hilsim_model_create() returned NULL");

    // tunable parameters, before the first initialize
    for (const auto& [key, value] : parameters) {
      if (set_param_fn == nullptr) {
        throw CModelError("C model '" + path_ + "': parameter '" + key +
                          "' given but the library exports no hilsim_model_set_parameter");
      }
      if (set_param_fn(instance_, key.c_str(), value) != 0) {
        throw CModelError("C model '" + path_ + "': parameter '" + key + "' = " + std::to_string(value) +
                          " rejected (unknown name or value out of range)");
      }
    }
    reset(RigidBodyState{});
  } catch (...) {
    close();
    throw;
  }
}

CModel::~CModel() { close(); }

void CModel::close() {
  if (instance_ != nullptr && terminate_ != nullptr) terminate_(instance_);
  instance_ = nullptr;
  if (handle_ != nullptr) dlclose(handle_);
  handle_ = nullptr;
}

void CModel::reset(const RigidBodyState& initial) {
  HilsimModelState s{};
  copy3(s.position_ned_m, initial.p_ned_m);
  copy3(s.velocity_ned_m_s, initial.v_ned_m_s);
  const Quat q = initial.q_ned_body.normalized();
  s.q_ned_body[0] = q.w();
  s.q_ned_body[1] = q.x();
  s.q_ned_body[2] = q.y();
  s.q_ned_body[3] = q.z();
  copy3(s.omega_body_rad_s, initial.omega_body_rad_s);
  if (initialize_(instance_, &s) != 0) {
    throw CModelError("C model '" + path_ + "': hilsim_model_initialize() failed");
  }
  sample_ = KinematicSample{};
  sample_.state.p_ned_m = initial.p_ned_m;
  sample_.state.v_ned_m_s = initial.v_ned_m_s;
  sample_.state.q_ned_body = q;
  sample_.state.omega_body_rad_s = initial.omega_body_rad_s;
}

int CModel::substeps_for(double dt_s) const {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    throw std::invalid_argument("C model '" + name_ + "': step dt must be positive and finite");
  }
  const double ratio = dt_s / sample_time_s_;
  const double n = std::round(ratio);
  if (n < 1.0 || std::abs(ratio - n) > 1e-6) {
    throw std::invalid_argument("C model '" + name_ + "': sim step " + std::to_string(dt_s) +
                                " s is not a whole multiple of the model's sample time " +
                                std::to_string(sample_time_s_) + " s");
  }
  return static_cast<int>(n);
}

void CModel::step(const ActuatorInput& input, const EnvironmentSample& env, const ExternalWrench& external,
                  double dt_s) {
  if (dt_s != cached_dt_s_) {
    cached_substeps_ = substeps_for(dt_s);
    cached_dt_s_ = dt_s;
  }

  // inputs held over all sub-steps
  for (int i = 0; i < HILSIM_MODEL_MAX_ACTUATORS; ++i) {
    inputs_.actuator_controls[i] = input.controls[static_cast<std::size_t>(i)];
  }
  inputs_.armed = input.armed ? 1 : 0;
  copy3(inputs_.wind_ned_m_s, env.wind_ned_m_s);
  inputs_.air_density_kg_m3 = env.air_density_kg_m3;
  copy3(inputs_.gravity_ned_m_s2, env.gravity_ned_m_s2);
  inputs_.ground_z_ned_m = env.ground_z_ned_m;
  copy3(inputs_.external_force_ned_n, external.force_ned_n);
  copy3(inputs_.external_torque_body_n_m, external.torque_body_n_m);
  inputs_.dt_s = sample_time_s_;

  for (int k = 0; k < cached_substeps_; ++k) {
    if (step_(instance_, &inputs_, &outputs_) != 0) {
      throw CModelError("C model '" + path_ + "': hilsim_model_step() failed");
    }
  }

  sample_.state.p_ned_m = vec3(outputs_.position_ned_m);
  sample_.state.v_ned_m_s = vec3(outputs_.velocity_ned_m_s);
  sample_.state.q_ned_body =
      Quat(outputs_.q_ned_body[0], outputs_.q_ned_body[1], outputs_.q_ned_body[2], outputs_.q_ned_body[3]).normalized();
  sample_.state.omega_body_rad_s = vec3(outputs_.omega_body_rad_s);
  sample_.a_ned_m_s2 = vec3(outputs_.accel_ned_m_s2);
  sample_.angular_accel_body_rad_s2 = vec3(outputs_.angular_accel_body_rad_s2);
  sample_.on_ground = outputs_.on_ground != 0;
}

}  // namespace hilsim::sim
