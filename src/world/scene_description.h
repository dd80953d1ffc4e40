#pragma once
// SceneDescription: the world's geometry as a viewer draws it — every geom
// that is not part of a vehicle, with its shape, size, pose, colour and
// texture, the meshes, height fields and 2D textures they use — read once
// from the compiled MuJoCo model (so it is what the contacts and cameras
// see, world file and scenario objects alike).
//
// Frames: MuJoCo's ENU world (x east, y north, z up), as the world file.
// Static geoms carry their world pose; an object's geoms carry their pose in
// the object's body frame (the object moves: a viewer poses the body with
// World::object_pose, which is NED). Sizes are MuJoCo's geom_size (half
// extents for boxes, radius and half length for cylinders and capsules).
//
// Thread safety: describe() reads the immutable model; call from any thread.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "world/world.h"

namespace hilsim::world {

struct SceneGeom {
  enum class Type { kPlane, kHfield, kSphere, kCapsule, kEllipsoid, kCylinder, kBox, kMesh };
  std::string name;  // World::geom_label
  Type type = Type::kBox;
  std::array<double, 3> size{};
  std::array<double, 3> pos{};  // ENU: world, or in the object's body frame
  std::array<double, 4> quat{1, 0, 0, 0};  // w x y z, same frame as pos
  std::array<float, 4> rgba{0.5f, 0.5f, 0.5f, 1.0f};
  int texture = -1;  // index into SceneDescription::textures
  std::array<float, 2> texrepeat{1, 1};
  bool texuniform = false;  // repeat per metre rather than per geom
  int object = -1;  // World object index, or -1: static
  int mesh = -1;  // index into meshes (kMesh)
  int hfield = -1;  // index into hfields (kHfield)
  bool collides = true;  // false: visual only
};

struct SceneMesh {
  std::vector<float> vertices;  // x y z, in the geom's frame
  std::vector<int> faces;  // triangles, vertex indices
};

struct SceneHfield {
  int nrow = 0, ncol = 0;
  std::array<double, 4> size{};  // radius x, radius y, elevation z, base z
  std::vector<float> heights;  // nrow * ncol, 0..1, row-major from -y to +y
};

struct SceneTexture {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // width * height * 3, first row first
};

struct SceneDescription {
  std::vector<SceneGeom> geoms;
  std::vector<SceneMesh> meshes;
  std::vector<SceneHfield> hfields;
  std::vector<SceneTexture> textures;
};

SceneDescription describe(const World& world);

const char* to_string(SceneGeom::Type);

}  // namespace hilsim::world
