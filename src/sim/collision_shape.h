#pragma once
// A vehicle's collision shape: the solid geometry the synthetic world tests
// against obstacles (the landing gear stays with GroundContact), and the
// spring-damper parameters that turn the world's contacts into a reaction.
//
// A preset may list its geoms under `collision: geoms:`; without them a
// multirotor gets a body box, one capsule arm per rotor and a rotor disc
// (cylinder) per rotor, a rover a body box and anything else a sphere
// bounding its ground contact points. Every geom must stay above the ground
// contact points (body z < clearance - 1 cm): a vehicle standing on its feet
// is carried by GroundContact alone, never by both.
//
// Reaction (per geom pair in contact, shared by that pair's contact points):
//   F_n = max(0, k d - c v_n)            d: penetration, v_n: normal speed (< 0 approaching)
//   F_t = -min(mu F_n, c_t |v_t|) v_t/|v_t|
// `stiffness_n_m` and `damping_n_s_m` are per pair.
//
// Frames and units: body FRD about the centre of mass, metres; sizes follow
// MuJoCo: box half-extents, sphere radius, cylinder/capsule radius and
// half-length along the geom's z axis.
// Thread safety: plain values; the readers are reentrant.

#include <string>
#include <vector>

#include "common/config.h"
#include "math/types.h"

namespace hilsim::sim {

struct CollisionGeom {
  enum class Type { kBox, kSphere, kCylinder, kCapsule };
  Type type = Type::kBox;
  Vec3 size_m = Vec3(0.1, 0.1, 0.05);
  Vec3 position_frd_m = Vec3::Zero();
  Quat q_body_geom = Quat::Identity();  // geom axes in body axes
  std::string label;
};

struct CollisionReactionParams {
  double stiffness_n_m = 20000.0;  // per geom pair in contact
  double damping_n_s_m = 60.0;  // per geom pair, on the normal speed
  double friction_coefficient = 0.5;  // Coulomb mu against obstacles
  double tangential_damping_n_s_m = 40.0;  // c_t: caps friction at low sliding speed
  bool rotor_strike_breaks_rotor = false;  // a rotor disc that hits an obstacle stops for good
};

struct CollisionShape {
  std::vector<CollisionGeom> geoms;
  CollisionReactionParams reaction;
  // lowest point of the landing gear, body z (the geoms must stay above it)
  double clearance_m = 0.0;
  // geoms[i] is the disc of rotor rotor_of_geom[i], or -1
  std::vector<int> rotor_of_geom;
  // the preset's mass and inertia, for the reaction's stability bound (0: unknown)
  double mass_kg = 0.0;
  Mat3 inertia_body_kg_m2 = Mat3::Zero();

  // radius of a sphere about the centre of mass holding every geom
  double bounding_radius_m() const;
};

const char* collision_geom_type_name(CollisionGeom::Type type);

// the `collision:` section of a parsed preset (root map), with the derived
// geoms where none are listed; throws ConfigError naming file, line and key
CollisionShape read_collision_shape(const ConfigNode& preset_root);
// find and read a preset by name or path (as load_model does)
CollisionShape load_collision_shape(const std::string& preset_name_or_path);

}  // namespace hilsim::sim
