#include "autopilot/airframe.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "common/config.h"
#include "common/data_dirs.h"

namespace hilsim::autopilot {

namespace fs = std::filesystem;

double Airframe::rotor_thrust_min_n() const { return thrust_from_command(0.0); }

double Airframe::command_from_thrust(double thrust_n) const {
  const double t = std::max(thrust_n, 0.0) / rotor_max_thrust_n;
  if (thrust_model_factor >= 0.0) {
    // (1 - f) u + f u^2 = t
    const double f = thrust_model_factor;
    const double u = f < 1e-9 ? t : (-(1.0 - f) + std::sqrt((1.0 - f) * (1.0 - f) + 4.0 * f * t)) / (2.0 * f);
    return std::clamp(u, 0.0, 1.0);
  }
  return std::clamp((std::sqrt(t) - idle_speed_ratio) / (1.0 - idle_speed_ratio), 0.0, 1.0);
}

double Airframe::thrust_from_command(double u) const {
  u = std::clamp(u, 0.0, 1.0);
  if (thrust_model_factor >= 0.0) {
    const double f = thrust_model_factor;
    return rotor_max_thrust_n * std::max((1.0 - f) * u + f * u * u, idle_speed_ratio * idle_speed_ratio);
  }
  const double speed = idle_speed_ratio + (1.0 - idle_speed_ratio) * u;
  return rotor_max_thrust_n * speed * speed;
}

double Airframe::max_collective_thrust_n() const {
  double up = 0.0;
  for (const RotorGeometry& r : rotors) up += -r.axis_body.z();
  return up * rotor_max_thrust_n;
}

double Airframe::command_for_normalised_thrust(double t) const {
  return command_from_thrust(std::clamp(t, 0.0, 1.0) * rotor_max_thrust_n);
}

void Airframe::validate() const {
  auto bad = [&](const std::string& what) {
    throw std::invalid_argument("airframe '" + name + "'" + (source.empty() ? "" : " (" + source + ")") + ": " + what);
  };
  if (rotors.size() < 4 || rotors.size() > static_cast<std::size_t>(kMaxRotors)) {
    bad("needs 4 to 12 rotors, has " + std::to_string(rotors.size()));
  }
  for (std::size_t i = 0; i < rotors.size(); ++i) {
    const RotorGeometry& r = rotors[i];
    if (std::abs(r.axis_body.norm() - 1.0) > 1e-6) bad("rotor " + std::to_string(i + 1) + " axis is not a unit vector");
    if (r.axis_body.z() > -0.5) bad("rotor " + std::to_string(i + 1) + " does not thrust upwards");
    if (r.spin != 1 && r.spin != -1) bad("rotor " + std::to_string(i + 1) + " spin must be +1 or -1");
  }
  if (!(rotor_max_thrust_n > 0.0)) bad("motors.max_thrust_n must be > 0");
  if (!(idle_speed_ratio >= 0.0 && idle_speed_ratio < 0.9)) bad("motors.idle_speed_ratio must be in [0, 0.9)");
  if (!(rate_loop_inertia_kg_m2.minCoeff() > 0.0)) bad("rate_loop_inertia_kg_m2 must be > 0 on every axis");
  if (!(hover_thrust > 0.05 && hover_thrust < 0.95)) bad("MPC_THR_HOVER must be in (0.05, 0.95)");
}

Airframe Airframe::quad_x(double arm_m) {
  Airframe a;
  a.id = 4001;
  a.name = "quad_x";
  const double c = arm_m / std::sqrt(2.0);
  // PX4 quad-X: 1 front-right CCW, 2 rear-left CCW, 3 front-left CW, 4 rear-right CW
  a.rotors = {{Vec3(c, c, 0), Vec3(0, 0, -1), 1},
              {Vec3(-c, -c, 0), Vec3(0, 0, -1), 1},
              {Vec3(c, -c, 0), Vec3(0, 0, -1), -1},
              {Vec3(-c, c, 0), Vec3(0, 0, -1), -1}};
  return a;
}

Airframe Airframe::hexa_x(double arm_m) {
  Airframe a;
  a.id = 6001;
  a.name = "hexa_x";
  a.rate_loop_inertia_kg_m2 = Vec3(0.04, 0.04, 0.07);
  a.hover_thrust = 0.48;
  // PX4 hex-X: 1 right CW, 2 left CCW, 3 front-left CW, 4 rear-right CCW, 5 front-right CCW, 6 rear-left CW
  auto at = [&](double bearing_deg) {
    const double b = bearing_deg * kDegToRad;
    return Vec3(arm_m * std::cos(b), arm_m * std::sin(b), 0.0);
  };
  a.rotors = {{at(90), Vec3(0, 0, -1), -1}, {at(-90), Vec3(0, 0, -1), 1}, {at(-30), Vec3(0, 0, -1), -1},
              {at(150), Vec3(0, 0, -1), 1}, {at(30), Vec3(0, 0, -1), 1},  {at(-150), Vec3(0, 0, -1), -1}};
  return a;
}

namespace {

Vec3 vec3(const ConfigNode& node, double min, double max) {
  if (!node.is_sequence() || node.size() != 3) node.fail("expected a list of 3 numbers");
  Vec3 v;
  for (std::size_t i = 0; i < 3; ++i) {
    const double x = node[i].as<double>();
    if (!(x >= min && x <= max)) {
      node[i].fail("expected a number in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
    }
    v(static_cast<int>(i)) = x;
  }
  return v;
}

Airframe read_airframe(const ConfigNode& root) {
  root.expect_keys({"airframe", "parameters"});
  const ConfigNode af = root.required("airframe");
  af.expect_keys({"id", "name", "description", "rotors", "motors", "rate_loop_inertia_kg_m2"});
  Airframe a;
  a.source = root.file();
  a.id = static_cast<int>(af.get_int("id", 0, 1, 999999));
  a.name = af.required("name").as<std::string>();
  const ConfigNode rotors = af.required("rotors");
  if (!rotors.is_sequence()) rotors.fail("expected a list of rotors");
  for (std::size_t i = 0; i < rotors.size(); ++i) {
    const ConfigNode r = rotors[i];
    r.expect_keys({"position_m", "axis", "spin"});
    RotorGeometry g;
    g.position_body_m = vec3(r.required("position_m"), -10.0, 10.0);
    if (r.has("axis")) {
      const Vec3 axis = vec3(r["axis"], -1.0, 1.0);
      if (axis.norm() < 1e-6) r["axis"].fail("must not be zero");
      g.axis_body = axis.normalized();
    }
    g.spin = r.get_choice("spin", "ccw", {"ccw", "cw"}) == "ccw" ? 1 : -1;
    a.rotors.push_back(g);
  }
  const ConfigNode motors = af.required("motors");
  motors.expect_keys(
      {"max_thrust_n", "idle_speed_ratio", "thrust_model_factor", "moment_coefficient_m", "time_constant_s"});
  a.rotor_max_thrust_n = motors.require_double("max_thrust_n", 0.01, 1e4);
  a.idle_speed_ratio = motors.get_double("idle_speed_ratio", a.idle_speed_ratio, 0.0, 0.89);
  if (motors.has("thrust_model_factor"))
    a.thrust_model_factor = motors.get_double("thrust_model_factor", 0.0, 0.0, 1.0);
  a.moment_coefficient_m = motors.get_double("moment_coefficient_m", a.moment_coefficient_m, 0.0, 1.0);
  a.motor_time_constant_s = motors.get_double("time_constant_s", a.motor_time_constant_s, 0.0, 1.0);
  a.rate_loop_inertia_kg_m2 = vec3(af.required("rate_loop_inertia_kg_m2"), 1e-6, 1e3);
  const ConfigNode params = root["parameters"];
  if (params.defined()) {
    if (!params.is_map()) params.fail("expected a map of PX4 parameter names to values");
    for (const std::string& key : params.keys()) {
      const double value = params[key].as<double>();
      if (key == "MPC_THR_HOVER") {
        if (!(value > 0.05 && value < 0.95)) params[key].fail("expected a hover thrust in (0.05, 0.95)");
        a.hover_thrust = value;
      }
      a.parameters.emplace_back(key, value);
    }
  }
  try {
    a.validate();
  } catch (const std::invalid_argument& e) {
    af.fail(e.what());
  }
  return a;
}

bool looks_like_path(const std::string& s) {
  return s.find('/') != std::string::npos || (s.size() > 5 && s.substr(s.size() - 5) == ".yaml");
}

}  // namespace

std::vector<std::string> default_airframe_search_path() { return search_path("HILSIM_AIRFRAME_PATH", "airframes"); }

Airframe load_airframe(const std::string& key, const std::vector<std::string>& search_dirs) {
  if (key.empty()) throw ConfigError("airframe: empty name");
  std::error_code ec;
  if (looks_like_path(key)) {
    if (!fs::is_regular_file(key, ec)) throw ConfigError(key + ": airframe file not found");
    return read_airframe(ConfigNode::load_file(key));
  }
  // files are <id>_<name>.yaml: match the stem, the id or the name
  std::string searched;
  for (const std::string& dir : search_dirs) {
    searched += (searched.empty() ? "" : ", ") + dir;
    if (!fs::is_directory(dir, ec)) continue;
    std::vector<fs::path> files;
    for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
      if (e.path().extension() == ".yaml") files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    for (const fs::path& f : files) {
      const std::string stem = f.stem().string();
      const std::size_t underscore = stem.find('_');
      const std::string id = underscore == std::string::npos ? "" : stem.substr(0, underscore);
      const std::string name = underscore == std::string::npos ? stem : stem.substr(underscore + 1);
      if (stem == key || id == key || name == key) return read_airframe(ConfigNode::load_file(f.string()));
    }
  }
  throw ConfigError("airframe '" + key + "' not found; searched {" + searched +
                    "} (files <SYS_AUTOSTART>_<name>.yaml; add directories with HILSIM_AIRFRAME_PATH, or pass a path)");
}

}  // namespace hilsim::autopilot
