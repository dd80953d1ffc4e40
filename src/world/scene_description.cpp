#include "world/scene_description.h"

#include <mujoco/mujoco.h>

#include <map>

namespace hilsim::world {
namespace {

SceneGeom::Type geom_type(int t) {
  switch (t) {
    case mjGEOM_PLANE:
      return SceneGeom::Type::kPlane;
    case mjGEOM_HFIELD:
      return SceneGeom::Type::kHfield;
    case mjGEOM_SPHERE:
      return SceneGeom::Type::kSphere;
    case mjGEOM_CAPSULE:
      return SceneGeom::Type::kCapsule;
    case mjGEOM_ELLIPSOID:
      return SceneGeom::Type::kEllipsoid;
    case mjGEOM_CYLINDER:
      return SceneGeom::Type::kCylinder;
    case mjGEOM_MESH:
      return SceneGeom::Type::kMesh;
    default:
      return SceneGeom::Type::kBox;
  }
}

}  // namespace

const char* to_string(SceneGeom::Type t) {
  switch (t) {
    case SceneGeom::Type::kPlane:
      return "plane";
    case SceneGeom::Type::kHfield:
      return "hfield";
    case SceneGeom::Type::kSphere:
      return "sphere";
    case SceneGeom::Type::kCapsule:
      return "capsule";
    case SceneGeom::Type::kEllipsoid:
      return "ellipsoid";
    case SceneGeom::Type::kCylinder:
      return "cylinder";
    case SceneGeom::Type::kMesh:
      return "mesh";
    case SceneGeom::Type::kBox:
      return "box";
  }
  return "box";
}

SceneDescription describe(const World& world) {
  const mjModel* m = world.model();
  SceneDescription d;
  // the static geometry posed once, as World's own base data
  mjData* data = mj_makeData(m);
  if (!data) throw WorldError("world: MuJoCo could not allocate data to describe the scene");
  mj_kinematics(m, data);
  std::vector<int> object_of_body(static_cast<std::size_t>(m->nbody), -1);
  for (std::size_t i = 0; i < world.object_count(); ++i)
    object_of_body[static_cast<std::size_t>(world.body_of_object(i))] = static_cast<int>(i);
  std::vector<bool> vehicle_body(static_cast<std::size_t>(m->nbody), false);
  for (std::size_t i = 0; i < world.vehicle_count(); ++i)
    vehicle_body[static_cast<std::size_t>(world.vehicle_body(i))] = true;
  std::map<int, int> textures, meshes, hfields;  // MuJoCo id -> index in d

  for (int g = 0; g < m->ngeom; ++g) {
    const int body = m->geom_bodyid[g];
    if (vehicle_body[static_cast<std::size_t>(body)]) continue;  // viewers draw vehicles their own way
    SceneGeom s;
    s.name = world.geom_label(g);
    s.type = geom_type(m->geom_type[g]);
    for (int k = 0; k < 3; ++k) s.size[k] = m->geom_size[3 * g + k];
    s.object = object_of_body[static_cast<std::size_t>(body)];
    if (s.object >= 0) {
      for (int k = 0; k < 3; ++k) s.pos[k] = m->geom_pos[3 * g + k];
      for (int k = 0; k < 4; ++k) s.quat[k] = m->geom_quat[4 * g + k];
    } else {
      for (int k = 0; k < 3; ++k) s.pos[k] = data->geom_xpos[3 * g + k];
      mjtNum q[4];
      mju_mat2Quat(q, data->geom_xmat + 9 * g);
      for (int k = 0; k < 4; ++k) s.quat[k] = q[k];
    }
    for (int k = 0; k < 4; ++k) s.rgba[k] = m->geom_rgba[4 * g + k];
    s.collides = (m->geom_contype[g] & 1) != 0 || (m->geom_conaffinity[g] & 1) != 0;
    const int mat = m->geom_matid[g];
    if (mat >= 0) {
      for (int k = 0; k < 4; ++k) s.rgba[k] = m->mat_rgba[4 * mat + k];
      s.texrepeat = {m->mat_texrepeat[2 * mat], m->mat_texrepeat[2 * mat + 1]};
      s.texuniform = m->mat_texuniform[mat] != 0;
      const int tex = m->mat_texid[mat];
      if (tex >= 0 && m->tex_type[tex] == mjTEXTURE_2D) {
        auto [it, fresh] = textures.emplace(tex, static_cast<int>(d.textures.size()));
        if (fresh) {
          SceneTexture t;
          t.width = m->tex_width[tex];
          t.height = m->tex_height[tex];
          const mjtByte* rgb = m->tex_rgb + m->tex_adr[tex];
          t.rgb.assign(rgb, rgb + static_cast<std::size_t>(t.width) * static_cast<std::size_t>(t.height) * 3);
          d.textures.push_back(std::move(t));
        }
        s.texture = it->second;
      }
    }
    const int data_id = m->geom_dataid[g];
    if (s.type == SceneGeom::Type::kMesh && data_id >= 0) {
      auto [it, fresh] = meshes.emplace(data_id, static_cast<int>(d.meshes.size()));
      if (fresh) {
        SceneMesh mesh;
        const float* v = m->mesh_vert + 3 * m->mesh_vertadr[data_id];
        mesh.vertices.assign(v, v + 3 * m->mesh_vertnum[data_id]);
        const int* f = m->mesh_face + 3 * m->mesh_faceadr[data_id];
        mesh.faces.assign(f, f + 3 * m->mesh_facenum[data_id]);
        d.meshes.push_back(std::move(mesh));
      }
      s.mesh = it->second;
    }
    if (s.type == SceneGeom::Type::kHfield && data_id >= 0) {
      auto [it, fresh] = hfields.emplace(data_id, static_cast<int>(d.hfields.size()));
      if (fresh) {
        SceneHfield h;
        h.nrow = m->hfield_nrow[data_id];
        h.ncol = m->hfield_ncol[data_id];
        for (int k = 0; k < 4; ++k) h.size[k] = m->hfield_size[4 * data_id + k];
        const float* z = m->hfield_data + m->hfield_adr[data_id];
        h.heights.assign(z, z + static_cast<std::size_t>(h.nrow) * static_cast<std::size_t>(h.ncol));
        d.hfields.push_back(std::move(h));
      }
      s.hfield = it->second;
    }
    d.geoms.push_back(std::move(s));
  }
  mj_deleteData(data);
  return d;
}

}  // namespace hilsim::world
