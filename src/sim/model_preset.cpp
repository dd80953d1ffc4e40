#include "sim/model_preset.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "common/data_dirs.h"
#include "sim/c_model.h"

namespace hilsim::sim {
namespace {

namespace fs = std::filesystem;

std::string range_text(double min, double max) {
  std::ostringstream out;
  out << "[" << min << ", " << max << "]";
  return out.str();
}

// a list of three numbers, each in [min, max]
Vec3 read_vec3(const ConfigNode& node, double min, double max) {
  if (!node.is_sequence() || node.size() != 3) node.fail("expected a list of 3 numbers");
  Vec3 v;
  for (std::size_t i = 0; i < 3; ++i) {
    const double x = node[i].as<double>();
    if (!std::isfinite(x) || x < min || x > max) {
      std::ostringstream got;
      got << x;
      node[i].fail("expected a number in " + range_text(min, max) + ", got " + got.str());
    }
    v[static_cast<Eigen::Index>(i)] = x;
  }
  return v;
}

Vec3 get_vec3(const ConfigNode& parent, const std::string& key, const Vec3& fallback, double min, double max) {
  if (!parent.has(key)) return fallback;
  return read_vec3(parent[key], min, max);
}

Integrator read_integrator(const ConfigNode& root) {
  const std::string s = root.get_choice("integrator", "rk4", {"rk4", "semi_implicit_euler"});
  return s == "rk4" ? Integrator::kRk4 : Integrator::kSemiImplicitEuler;
}

// a constructor's invariant check, reported against the preset file
template <typename Make>
auto construct(const ConfigNode& root, Make&& make) {
  try {
    return make();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(root.file() + ": " + e.what());
  }
}

bool looks_like_path(const std::string& s) {
  auto ends_with = [&](const std::string& suffix) {
    return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  return s.find('/') != std::string::npos || ends_with(".yaml") || ends_with(".yml");
}

}  // namespace

std::vector<std::string> default_model_search_path() { return search_path("HILSIM_MODEL_PATH", "presets"); }

std::string find_model_preset(const std::string& name_or_path, const std::vector<std::string>& search_dirs) {
  if (name_or_path.empty()) throw ConfigError("model preset: empty name");
  std::error_code ec;
  if (fs::is_regular_file(name_or_path, ec)) return name_or_path;
  if (looks_like_path(name_or_path)) throw ConfigError(name_or_path + ": model preset file not found");
  std::string searched;
  for (const std::string& dir : search_dirs) {
    const fs::path candidate = fs::path(dir) / (name_or_path + ".yaml");
    if (fs::is_regular_file(candidate, ec)) return candidate.string();
    searched += (searched.empty() ? "" : ", ") + dir;
  }
  throw ConfigError("model preset '" + name_or_path + "' not found; searched {" + searched +
                    "} (add directories with HILSIM_MODEL_PATH, or pass a path to a .yaml file)");
}

MultirotorParams read_multirotor_params(const ConfigNode& root) {
  root.expect_keys({"type", "name", "description", "integrator", "mass_kg", "inertia_kg_m2", "inertia_products_kg_m2",
                    "reference_density_kg_m3", "motor", "rotors", "drag", "ground_contact", "battery", "collision"});
  MultirotorParams p;
  p.name = root.get_string("name", p.name);
  p.integrator = read_integrator(root);

  // rigid body: diagonal and products of inertia (Ixy, Ixz, Iyz)
  p.body.mass_kg = root.require_double("mass_kg", 1e-3, 1e4);
  const Vec3 diag = read_vec3(root.required("inertia_kg_m2"), 1e-7, 1e4);
  const Vec3 prod = get_vec3(root, "inertia_products_kg_m2", Vec3::Zero(), -1e4, 1e4);
  p.body.inertia_body_kg_m2 << diag.x(), prod.x(), prod.y(), prod.x(), diag.y(), prod.z(), prod.y(), prod.z(), diag.z();
  p.reference_density_kg_m3 = root.get_double("reference_density_kg_m3", p.reference_density_kg_m3, 0.01, 10.0);

  // motor constants shared by all rotors
  const ConfigNode motor = root.required("motor");
  motor.expect_keys({"thrust_coefficient_n_s2", "moment_coefficient_m", "omega_min_rad_s", "omega_max_rad_s",
                     "time_constant_up_s", "time_constant_down_s", "rotor_drag_coefficient", "thrust_model_factor"});
  MotorParams& m = p.motor;
  m.thrust_coefficient_n_s2 = motor.require_double("thrust_coefficient_n_s2", 1e-12, 1.0);
  m.moment_coefficient_m = motor.get_double("moment_coefficient_m", m.moment_coefficient_m, 0.0, 1.0);
  m.omega_min_rad_s = motor.get_double("omega_min_rad_s", m.omega_min_rad_s, 0.0, 1e5);
  m.omega_max_rad_s = motor.require_double("omega_max_rad_s", 1.0, 1e5);
  if (m.omega_max_rad_s <= m.omega_min_rad_s) {
    std::ostringstream msg;
    msg << "must exceed omega_min_rad_s (" << m.omega_min_rad_s << "), got " << m.omega_max_rad_s;
    motor["omega_max_rad_s"].fail(msg.str());
  }
  m.time_constant_up_s = motor.get_double("time_constant_up_s", m.time_constant_up_s, 1e-4, 10.0);
  m.time_constant_down_s = motor.get_double("time_constant_down_s", m.time_constant_down_s, 1e-4, 10.0);
  m.rotor_drag_coefficient = motor.get_double("rotor_drag_coefficient", m.rotor_drag_coefficient, 0.0, 1.0);
  if (motor.has("thrust_model_factor")) {
    m.thrust_model_factor = motor.get_double("thrust_model_factor", 0.0, 0.0, 1.0);
  }

  // rotors in actuator channel order
  const ConfigNode rotors = root.required("rotors");
  if (!rotors.is_sequence() || rotors.size() < 1 ||
      rotors.size() > static_cast<std::size_t>(MultirotorParams::kMaxRotors)) {
    rotors.fail("expected a list of 1 to " + std::to_string(MultirotorParams::kMaxRotors) + " rotors");
  }
  for (std::size_t i = 0; i < rotors.size(); ++i) {
    const ConfigNode r = rotors[i];
    r.expect_keys({"position_m", "axis", "spin", "label"});
    RotorParams rp;
    rp.position_body_m = read_vec3(r.required("position_m"), -100.0, 100.0);
    rp.axis_body = get_vec3(r, "axis", rp.axis_body, -1.0, 1.0);
    if (rp.axis_body.norm() < 0.5) r["axis"].fail("expected a unit vector");
    if (!r.has("spin")) r.fail("missing required key 'spin' (ccw or cw, seen from above)");
    rp.spin = r.get_choice("spin", "", {"ccw", "cw"}) == "ccw" ? RotorParams::kSpinCcw : RotorParams::kSpinCw;
    p.rotors.push_back(rp);
  }

  // body drag
  const ConfigNode drag = root["drag"];
  drag.expect_keys({"linear_n_s_m", "quadratic_n_s2_m2", "angular_n_m_s_rad"});
  p.drag.linear_n_s_m = get_vec3(drag, "linear_n_s_m", p.drag.linear_n_s_m, 0.0, 1e3);
  p.drag.quadratic_n_s2_m2 = get_vec3(drag, "quadratic_n_s2_m2", p.drag.quadratic_n_s2_m2, 0.0, 1e3);
  p.drag.angular_n_m_s_rad = get_vec3(drag, "angular_n_m_s_rad", p.drag.angular_n_m_s_rad, 0.0, 1e3);

  // ground contact points
  const ConfigNode gc = root["ground_contact"];
  gc.expect_keys({"points_m", "stiffness_n_m", "damping_n_s_m", "friction_coefficient", "viscous_friction_n_s_m",
                  "slip_velocity_m_s"});
  GroundContactParams& g = p.ground_contact;
  if (gc.has("points_m")) {
    const ConfigNode pts = gc["points_m"];
    if (!pts.is_sequence() || pts.size() > static_cast<std::size_t>(GroundContactParams::kMaxPoints)) {
      pts.fail("expected a list of at most " + std::to_string(GroundContactParams::kMaxPoints) + " points");
    }
    for (std::size_t i = 0; i < pts.size(); ++i) g.points_body_m.push_back(read_vec3(pts[i], -100.0, 100.0));
  }
  g.stiffness_n_m = gc.get_double("stiffness_n_m", g.stiffness_n_m, 1.0, 1e8);
  g.damping_n_s_m = gc.get_double("damping_n_s_m", g.damping_n_s_m, 0.0, 1e6);
  g.friction_coefficient = gc.get_double("friction_coefficient", g.friction_coefficient, 0.0, 5.0);
  g.viscous_friction_n_s_m = gc.get_double("viscous_friction_n_s_m", g.viscous_friction_n_s_m, 0.0, 1e5);
  g.slip_velocity_m_s = gc.get_double("slip_velocity_m_s", g.slip_velocity_m_s, 1e-4, 10.0);

  // battery (optional)
  const ConfigNode bat = root["battery"];
  bat.expect_keys({"enabled", "voltage_full_v", "voltage_nominal_v", "voltage_empty_v", "voltage_drop_v_per_ah",
                   "internal_resistance_ohm", "efficiency", "idle_current_a"});
  BatteryParams& b = p.battery;
  b.enabled = bat.get_bool("enabled", b.enabled);
  b.voltage_full_v = bat.get_double("voltage_full_v", b.voltage_full_v, 0.1, 1000.0);
  b.voltage_nominal_v = bat.get_double("voltage_nominal_v", b.voltage_nominal_v, 0.1, 1000.0);
  b.voltage_empty_v = bat.get_double("voltage_empty_v", b.voltage_empty_v, 0.1, b.voltage_full_v);
  b.voltage_drop_v_per_ah = bat.get_double("voltage_drop_v_per_ah", b.voltage_drop_v_per_ah, 0.0, 100.0);
  b.internal_resistance_ohm = bat.get_double("internal_resistance_ohm", b.internal_resistance_ohm, 0.0, 10.0);
  b.efficiency = bat.get_double("efficiency", b.efficiency, 0.01, 1.0);
  b.idle_current_a = bat.get_double("idle_current_a", b.idle_current_a, 0.0, 1000.0);
  return p;
}

RoverParams read_rover_params(const ConfigNode& root) {
  root.expect_keys({"type", "name", "description", "track_width_m", "wheel_radius_m", "max_speed_m_s",
                    "motor_time_constant_s", "ride_height_m", "collision"});
  RoverParams p;
  p.name = root.get_string("name", p.name);
  p.track_width_m = root.require_double("track_width_m", 0.01, 100.0);
  p.wheel_radius_m = root.require_double("wheel_radius_m", 0.001, 10.0);
  p.max_speed_m_s = root.require_double("max_speed_m_s", 0.01, 100.0);
  p.motor_time_constant_s = root.get_double("motor_time_constant_s", p.motor_time_constant_s, 1e-4, 10.0);
  p.ride_height_m = root.get_double("ride_height_m", p.ride_height_m, 0.0, 10.0);
  return p;
}

CModelConfig read_c_model_config(const ConfigNode& root, const std::string& base_dir) {
  root.expect_keys({"type", "name", "description", "library", "parameters", "collision"});
  CModelConfig c;
  const std::string lib = root.required("library").as<std::string>();
  if (lib.empty()) root["library"].fail("expected a path to a shared library");
  const fs::path p(lib);
  c.library_path = p.is_absolute() || base_dir.empty() ? p.string() : (fs::path(base_dir) / p).string();
  const ConfigNode params = root["parameters"];
  if (params.defined()) {
    if (!params.is_map()) params.fail("expected a map of parameter names to numbers");
    for (const std::string& key : params.keys()) {
      const double v = params[key].as<double>();
      if (!std::isfinite(v)) params[key].fail("expected a finite number");
      c.parameters.emplace_back(key, v);
    }
  }
  return c;
}

std::unique_ptr<DynamicsModel> make_model(const ConfigNode& root, const std::string& base_dir,
                                          const std::string& default_name) {
  if (!root.is_map()) root.fail("expected a map describing a vehicle model");
  const std::string type = root.get_choice("type", "", {"multirotor", "rover", "c_model"});
  if (type.empty()) root.fail("missing required key 'type' (multirotor, rover or c_model)");
  if (type == "multirotor") {
    MultirotorParams p = read_multirotor_params(root);
    if (!root.has("name")) p.name = default_name;
    return construct(root, [&] { return std::make_unique<Multirotor>(std::move(p)); });
  }
  if (type == "rover") {
    RoverParams p = read_rover_params(root);
    if (!root.has("name")) p.name = default_name;
    return construct(root, [&] { return std::make_unique<Rover>(std::move(p)); });
  }
  const CModelConfig c = read_c_model_config(root, base_dir);
  // a plug-in is code run inside hilsim: only from the directories meant for it
  const std::vector<std::string> allowed = plugin_dirs();
  std::error_code ec;
  const fs::path lib = fs::weakly_canonical(c.library_path, ec);
  const bool inside = std::any_of(allowed.begin(), allowed.end(), [&](const std::string& d) {
    const std::string dir = d.back() == '/' ? d : d + "/";
    return !ec && lib.string().compare(0, dir.size(), dir) == 0;
  });
  if (!inside) {
    std::string list;
    for (const std::string& d : allowed) list += (list.empty() ? "" : ", ") + d;
    root["library"].fail("'" + c.library_path + "' is not in a plug-in directory (" + (list.empty() ? "none" : list) +
                         "): a plug-in is code run inside hilsim; put it there or add its directory to "
                         "HILSIM_PLUGIN_PATH");
  }
  try {
    return std::make_unique<CModel>(c.library_path, c.parameters);
  } catch (const CModelError& e) {
    throw ConfigError(root["library"].where() + ": " + e.what());
  }
}

std::unique_ptr<DynamicsModel> load_model(const std::string& preset_name_or_path) {
  return load_model(preset_name_or_path, default_model_search_path());
}

std::unique_ptr<DynamicsModel> load_model(const std::string& preset_name_or_path,
                                          const std::vector<std::string>& search_dirs) {
  const std::string path = find_model_preset(preset_name_or_path, search_dirs);
  const ConfigNode root = ConfigNode::load_file(path);
  const fs::path fp(path);
  return make_model(root, fp.parent_path().string(), fp.stem().string());
}

}  // namespace hilsim::sim
