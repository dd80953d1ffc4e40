#pragma once
// Vehicle model presets: YAML files that describe a built-in model
// (multirotor, rover) or a C model plug-in, and the loader that turns one
// into a DynamicsModel. Shipped presets live in models/presets/ (x500, iris,
// hexa, rover); the YAML keys are documented there and mirror the fields of
// MultirotorParams / RoverParams (units in the key names).
//
// Finding a preset: an argument that names an existing file, or that
// contains '/' or ends in ".yaml" / ".yml", is a path. Otherwise it is a
// name looked up as NAME.yaml in the search path: the directories of the
// environment variable HILSIM_MODEL_PATH (':'-separated, searched first),
// then the shipped presets, data_dirs("presets") (common/data_dirs.h: the
// install prefix's share/hilsim/presets, or the build tree's link to
// models/presets).
//
// Errors: hilsim::ConfigError with "file:line:col: key 'a.b': expected ..."
// naming the file, the key and the allowed range; a missing preset names the
// directories searched.
// Thread safety: the functions are reentrant; load_model reads the
// environment and the file system (call it at set-up, not from a hot path).

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "common/config.h"
#include "sim/dynamics_model.h"
#include "sim/multirotor.h"
#include "sim/rover.h"

namespace hilsim::sim {

// a model loaded from a C shared library (type: c_model)
struct CModelConfig {
  std::string library_path;  // absolute, or relative to the preset file
  std::vector<std::pair<std::string, double>> parameters;  // passed to hilsim_model_set_parameter
};

// HILSIM_MODEL_PATH directories, then the built-in preset directory
std::vector<std::string> default_model_search_path();
// path of the preset file; throws ConfigError listing what was searched
std::string find_model_preset(const std::string& name_or_path, const std::vector<std::string>& search_dirs);

// readers of one preset (the root map of its YAML); they validate every key
MultirotorParams read_multirotor_params(const ConfigNode& root);
RoverParams read_rover_params(const ConfigNode& root);
// `base_dir` resolves a relative library path
CModelConfig read_c_model_config(const ConfigNode& root, const std::string& base_dir);

// a model from a parsed preset; `type` picks multirotor | rover | c_model;
// `default_name` is used when the preset has no `name`
std::unique_ptr<DynamicsModel> make_model(const ConfigNode& root, const std::string& base_dir,
                                          const std::string& default_name);

// find, read, validate and construct
std::unique_ptr<DynamicsModel> load_model(const std::string& preset_name_or_path);
std::unique_ptr<DynamicsModel> load_model(const std::string& preset_name_or_path,
                                          const std::vector<std::string>& search_dirs);

}  // namespace hilsim::sim
