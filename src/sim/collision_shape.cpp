#include "sim/collision_shape.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "math/rotation.h"
#include "sim/model_preset.h"

namespace hilsim::sim {
namespace {

Vec3 to_vec3(const std::vector<double>& v) { return Vec3(v[0], v[1], v[2]); }

// rotation taking the geom's z axis onto `axis` (unit)
Quat z_onto(const Vec3& axis) { return Quat::FromTwoVectors(Vec3::UnitZ(), axis.normalized()); }

// lowest point of a geom in body z (FRD: larger is lower)
double lowest_z(const CollisionGeom& g) {
  const Mat3 r = g.q_body_geom.toRotationMatrix();
  switch (g.type) {
    case CollisionGeom::Type::kSphere:
      return g.position_frd_m.z() + g.size_m.x();
    case CollisionGeom::Type::kBox:
      return g.position_frd_m.z() + (r.row(2).cwiseAbs() * g.size_m).value();
    case CollisionGeom::Type::kCylinder:
    case CollisionGeom::Type::kCapsule: {
      const double axis_z = std::abs(r(2, 2)) * g.size_m.y();
      const double radial =
          g.size_m.x() *
          (g.type == CollisionGeom::Type::kCapsule ? 1.0 : std::sqrt(std::max(0.0, 1.0 - r(2, 2) * r(2, 2))));
      return g.position_frd_m.z() + axis_z + radial;
    }
  }
  return g.position_frd_m.z();
}

double geom_reach(const CollisionGeom& g) {
  const double extent =
      g.type == CollisionGeom::Type::kBox ? g.size_m.norm()
      : g.type == CollisionGeom::Type::kSphere
          ? g.size_m.x()
          : std::hypot(g.size_m.x(), g.size_m.y()) + (g.type == CollisionGeom::Type::kCapsule ? g.size_m.x() : 0.0);
  return g.position_frd_m.norm() + extent;
}

std::vector<Vec3> contact_points(const ConfigNode& root) {
  std::vector<Vec3> pts;
  const ConfigNode gc = root["ground_contact"];
  if (!gc.defined() || !gc.has("points_m")) return pts;
  const ConfigNode list = gc["points_m"];
  for (std::size_t i = 0; i < list.size(); ++i) {
    const ConfigNode p = list[i];
    pts.emplace_back(p[0].as<double>(), p[1].as<double>(), p[2].as<double>());
  }
  return pts;
}

// body box + arm + rotor disc per rotor, sized from the rotor layout
void derive_multirotor(const MultirotorParams& p, double rotor_radius_m, CollisionShape& s) {
  double r_min = std::numeric_limits<double>::infinity(), spacing = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.rotors.size(); ++i) {
    const Vec3& a = p.rotors[i].position_body_m;
    r_min = std::min(r_min, Vec3(a.x(), a.y(), 0).norm());
    for (std::size_t j = i + 1; j < p.rotors.size(); ++j)
      spacing = std::min(spacing, (a - p.rotors[j].position_body_m).norm());
  }
  if (!std::isfinite(spacing)) spacing = 2.0 * r_min;
  const double disc = rotor_radius_m > 0 ? rotor_radius_m : 0.35 * spacing;
  const double half = std::max(0.03, 0.4 * r_min);
  CollisionGeom body;
  body.type = CollisionGeom::Type::kBox;
  body.size_m = Vec3(half, half, std::min(0.05, 0.25 * half + 0.02));
  body.label = "body";
  s.geoms.push_back(body);
  s.rotor_of_geom.push_back(-1);
  for (std::size_t i = 0; i < p.rotors.size(); ++i) {
    const Vec3& a = p.rotors[i].position_body_m;
    CollisionGeom arm;
    arm.type = CollisionGeom::Type::kCapsule;
    const Vec3 along(a.x(), a.y(), a.z());
    arm.size_m = Vec3(0.012, 0.5 * along.norm(), 0);
    arm.position_frd_m = 0.5 * along;
    arm.q_body_geom = z_onto(along.norm() > 1e-6 ? along : Vec3::UnitX());
    arm.label = "arm " + std::to_string(i + 1);
    s.geoms.push_back(arm);
    s.rotor_of_geom.push_back(-1);
    CollisionGeom rotor;
    rotor.type = CollisionGeom::Type::kCylinder;
    rotor.size_m = Vec3(disc, 0.01, 0);
    // the disc sits just above the motor, its axis along the thrust axis
    rotor.position_frd_m = a - 0.03 * p.rotors[i].axis_body.normalized();
    rotor.q_body_geom = z_onto(p.rotors[i].axis_body);
    rotor.label = "rotor " + std::to_string(i + 1);
    s.geoms.push_back(rotor);
    s.rotor_of_geom.push_back(static_cast<int>(i));
  }
}

CollisionGeom read_geom(const ConfigNode& g) {
  g.expect_keys({"type", "size_m", "position_m", "rpy_deg", "label", "rotor"});
  CollisionGeom out;
  const std::string type = g.get_choice("type", "", {"box", "sphere", "cylinder", "capsule"});
  if (type.empty()) g.fail("missing required key 'type' (box, sphere, cylinder or capsule)");
  out.type = type == "box"        ? CollisionGeom::Type::kBox
             : type == "sphere"   ? CollisionGeom::Type::kSphere
             : type == "cylinder" ? CollisionGeom::Type::kCylinder
                                  : CollisionGeom::Type::kCapsule;
  const std::size_t n = out.type == CollisionGeom::Type::kBox ? 3 : out.type == CollisionGeom::Type::kSphere ? 1 : 2;
  if (!g.has("size_m")) g.fail("missing required key 'size_m'");
  const std::vector<double> size = g.get_vector("size_m", n, {});
  for (std::size_t i = 0; i < n; ++i) {
    if (!(size[i] > 0.0) || size[i] > 100.0) g["size_m"][i].fail("expected a size in (0, 100] m");
    out.size_m[static_cast<Eigen::Index>(i)] = size[i];
  }
  out.position_frd_m = to_vec3(g.get_vector("position_m", 3, {0, 0, 0}));
  const Vec3 rpy = to_vec3(g.get_vector("rpy_deg", 3, {0, 0, 0})) * kDegToRad;
  out.q_body_geom = quat_from_euler({rpy.x(), rpy.y(), rpy.z()});
  out.label = g.get_string("label", type);
  return out;
}

}  // namespace

const char* collision_geom_type_name(CollisionGeom::Type type) {
  switch (type) {
    case CollisionGeom::Type::kBox:
      return "box";
    case CollisionGeom::Type::kSphere:
      return "sphere";
    case CollisionGeom::Type::kCylinder:
      return "cylinder";
    case CollisionGeom::Type::kCapsule:
      return "capsule";
  }
  return "?";
}

double CollisionShape::bounding_radius_m() const {
  double r = 0.0;
  for (const CollisionGeom& g : geoms) r = std::max(r, geom_reach(g));
  return r;
}

CollisionShape read_collision_shape(const ConfigNode& root) {
  CollisionShape s;
  const std::string type = root.get_string("type", "");
  const ConfigNode c = root["collision"];
  c.expect_keys({"geoms", "rotor_radius_m", "stiffness_n_m", "damping_n_s_m", "friction_coefficient",
                 "tangential_damping_n_s_m", "rotor_strike_breaks_rotor"});
  CollisionReactionParams& r = s.reaction;
  r.stiffness_n_m = c.get_double("stiffness_n_m", r.stiffness_n_m, 1.0, 1e8);
  r.damping_n_s_m = c.get_double("damping_n_s_m", r.damping_n_s_m, 0.0, 1e6);
  r.friction_coefficient = c.get_double("friction_coefficient", r.friction_coefficient, 0.0, 5.0);
  r.tangential_damping_n_s_m = c.get_double("tangential_damping_n_s_m", r.tangential_damping_n_s_m, 0.0, 1e6);
  r.rotor_strike_breaks_rotor = c.get_bool("rotor_strike_breaks_rotor", r.rotor_strike_breaks_rotor);

  const std::vector<Vec3> feet = contact_points(root);
  for (const Vec3& p : feet) s.clearance_m = std::max(s.clearance_m, p.z());

  if (type == "multirotor") {
    const MultirotorParams mp = read_multirotor_params(root);
    s.mass_kg = mp.body.mass_kg;
    s.inertia_body_kg_m2 = mp.body.inertia_body_kg_m2;
  }
  if (c.has("geoms")) {
    const ConfigNode list = c["geoms"];
    if (!list.is_sequence() || list.size() == 0 || list.size() > 64) list.fail("expected a list of 1 to 64 geoms");
    for (std::size_t i = 0; i < list.size(); ++i) {
      s.geoms.push_back(read_geom(list[i]));
      s.rotor_of_geom.push_back(static_cast<int>(list[i].get_int("rotor", 0, 0, 12)) - 1);
    }
  } else if (type == "multirotor") {
    const double rotor_radius = c.get_double("rotor_radius_m", 0.0, 0.0, 10.0);
    derive_multirotor(read_multirotor_params(root), rotor_radius, s);
  } else if (type == "rover") {
    const RoverParams p = read_rover_params(root);
    CollisionGeom body;
    body.size_m = Vec3(0.6 * p.track_width_m, 0.5 * p.track_width_m + 0.03, 0.05);
    body.position_frd_m = Vec3(0, 0, -0.06);
    body.label = "body";
    s.geoms.push_back(body);
    s.rotor_of_geom.push_back(-1);
    s.clearance_m = std::max(s.clearance_m, p.ride_height_m);
  } else {
    double reach = 0.3;
    for (const Vec3& p : feet) reach = std::max(reach, p.norm());
    CollisionGeom ball;
    ball.type = CollisionGeom::Type::kSphere;
    ball.size_m = Vec3(0.8 * reach, 0, 0);
    ball.position_frd_m = Vec3(0, 0, -0.2 * reach);
    ball.label = "body";
    s.geoms.push_back(ball);
    s.rotor_of_geom.push_back(-1);
  }

  // the landing gear carries a standing vehicle; no geom may reach below it
  if (!feet.empty()) {
    for (std::size_t i = 0; i < s.geoms.size(); ++i) {
      const double low = lowest_z(s.geoms[i]);
      if (low > s.clearance_m - 0.01) {
        const std::string where = c.has("geoms") ? c["geoms"][i].where() : root.where();
        throw ConfigError(where + ": collision geom '" + s.geoms[i].label + "' reaches body z " + std::to_string(low) +
                          " m, below the landing gear's lowest point less 1 cm (" +
                          std::to_string(s.clearance_m - 0.01) + " m)");
      }
    }
  }
  return s;
}

CollisionShape load_collision_shape(const std::string& preset_name_or_path) {
  const std::string path = find_model_preset(preset_name_or_path, default_model_search_path());
  return read_collision_shape(ConfigNode::load_file(path));
}

}  // namespace hilsim::sim
