#pragma once
// What a scenario's `world:` section says: the MJCF world file, a height
// field terrain, objects placed without editing MJCF (static, moving on sim
// time, or driven from outside), sound sources and named areas.
//
//   world:
//     file: obstacles.xml            # MJCF; next to the scenario or in share/hilsim/worlds
//     vehicle_collisions: false      # vehicles also collide with each other
//     terrain: {heightmap: hills.png, size_m: [200, 200], height_m: 8, position_ned_m: [0, 0, 0]}
//     objects:
//       - {name: crate, shape: box, size_m: [1, 1, 1], position_ned_m: [6, 0, -0.5]}
//       - {name: car, shape: box, size_m: [4, 1.8, 1.5], position_ned_m: [0, 0, -0.75],
//          motion: {type: path, waypoints_ned_m: [[0, 0, -0.75], [20, 0, -0.75]], speed_m_s: 3, loop: true}}
//     sounds: [{name: siren, position_ned_m: [10, 0, -1], power_w: 0.01}]
//     areas: [{name: pad, center_ned_m: [0, 0, -1], size_m: [4, 4, 2]}]
//     lighting: noon                 # how cameras see it: as-is (the world file's lights) | noon |
//                                    # morning | dusk | overcast | fog | night (render/lighting.h)
//
// Frames and units: positions in the scenario's local NED frame, metres;
// sizes are full extents (box edges, cylinder height), radii are radii.
// Thread safety: plain values; the reader is reentrant.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/config.h"
#include "math/types.h"

namespace hilsim::world {

// motion on sim time, so lockstep runs stay deterministic
struct ObjectMotion {
  enum class Type { kNone, kPath, kOscillate, kSwing };
  Type type = Type::kNone;
  // path: along the waypoints at a constant speed, heading along the leg
  std::vector<Vec3> waypoints_ned_m;
  double speed_m_s = 1.0;
  bool loop = true;  // back to the first waypoint; false: there and back
  // oscillate: p = p0 + amplitude sin(2 pi t / period) axis
  Vec3 axis_ned = Vec3::UnitX();
  double amplitude_m = 1.0;
  // swing: yaw = yaw0 + amplitude sin(2 pi t / period), about the object's
  // origin, the geometry hanging off it along +x like a door on its hinge
  double amplitude_deg = 45.0;
  double period_s = 4.0;
  double phase_s = 0.0;  // time offset
};

struct ObjectSpec {
  enum class Shape { kBox, kSphere, kCylinder, kCapsule, kMesh };
  std::string name;
  Shape shape = Shape::kBox;
  Vec3 size_m = Vec3(1, 1, 1);  // box: edges; sphere: x = radius; cylinder/capsule: x = radius, z = height
  std::string mesh_file;  // OBJ or STL, absolute after reading
  double mesh_scale = 1.0;
  Vec3 position_ned_m = Vec3::Zero();
  Vec3 rpy_deg = Vec3::Zero();  // roll, pitch, yaw of the object in NED
  std::array<double, 4> rgba{0.6, 0.6, 0.6, 1.0};
  std::string tag;  // for proximity detectors, e.g. "mine"
  bool collide = true;
  bool driven = false;  // posed by an external program (world protocol)
  ObjectMotion motion;
  std::string where;  // file:line of the entry, for later errors
};

struct TerrainSpec {
  std::string heightmap;  // PNG (grey levels) — empty: no terrain
  double size_x_m = 100.0;  // along north
  double size_y_m = 100.0;  // along east
  double height_m = 5.0;  // grey 255 is this high above the terrain's position
  Vec3 position_ned_m = Vec3::Zero();  // centre of the field at grey 0
};

struct SoundSpec {
  std::string name;
  Vec3 position_ned_m = Vec3::Zero();
  std::string attached_to;  // object name: moves with it
  double power_w = 0.01;  // acoustic power, W
  double occlusion_factor = 0.1;  // intensity kept behind an obstacle
};

struct AreaSpec {
  std::string name;
  Vec3 center_ned_m = Vec3::Zero();
  Vec3 size_m = Vec3(1, 1, 1);  // box edges along N, E, D
};

// the cameras' view of named geoms changed per run, seeded (vision
// robustness): `randomize: {seed: 7, geoms: [pad, "crate_*"], colour: 0.3,
// materials: true}` — each listed geom (a trailing * matches a prefix) gets
// its colour scaled per channel by a factor in [1 - colour, 1 + colour] and,
// with materials, a material (texture) drawn from the world's own
struct RandomizeSpec {
  std::uint64_t seed = 0;
  std::vector<std::string> geoms;
  double colour = 0.0;
  bool materials = false;
  bool any() const { return !geoms.empty() && (colour > 0 || materials); }
};

struct WorldConfig {
  // a world served by hilsim-world ("host:port" of its control port); then
  // nothing else may be given: the world is the server's
  std::string address;
  std::string file;  // absolute MJCF path; empty = a flat floor only
  bool vehicle_collisions = false;
  TerrainSpec terrain;
  std::vector<ObjectSpec> objects;
  std::vector<SoundSpec> sounds;
  std::vector<AreaSpec> areas;
  std::string lighting = "as-is";  // a lighting preset for the cameras (render/lighting.h)
  // or the sun from the time of day: `time_of_day: "17:30"` (local solar time),
  // `date: "06-21"` (month-day), at the scenario origin's latitude
  std::optional<double> solar_hours;
  int day_of_year = 172;
  double latitude_deg = 47.397742;  // the scenario sets it from its origin
  RandomizeSpec randomize;  // for the cameras (render/renderer.h)
  std::string where;  // file:line of the section
};

// the lighting presets' names, for the reader's check and the renderer
inline constexpr const char* kLightingPresets[] = {"as-is", "noon", "morning", "dusk", "overcast", "fog", "night"};

const char* object_shape_name(ObjectSpec::Shape shape);

// the scenario's `world:` map; relative paths resolve against `base_dir`
// (the scenario's folder), then the shipped share/hilsim/worlds. Throws
// ConfigError naming file, line and key.
WorldConfig read_world_config(const ConfigNode& node, const std::string& base_dir);

// a [x, y, z] list of finite numbers under `key`, or `fallback` when absent
// (ConfigError naming the key otherwise); shared by the world's and the
// cameras' readers
Vec3 config_vec3(const ConfigNode& parent, const std::string& key, const Vec3& fallback);

// one entry of `objects:` (as read_world_config reads it)
ObjectSpec read_object_spec(const ConfigNode& node, const std::string& base_dir);

// a world file by name or path, as read_world_config resolves `file`
std::string find_world_file(const std::string& name_or_path, const std::string& base_dir);

}  // namespace hilsim::world
