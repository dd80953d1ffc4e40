#include "world/world.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <filesystem>
#include <sstream>

#include "math/rotation.h"

namespace hilsim::world {
namespace {

namespace fs = std::filesystem;

// NED -> ENU: swap north/east, flip down (a proper rotation)
const Mat3& ned_to_enu() {
  static const Mat3 t = (Mat3() << 0, 1, 0, 1, 0, 0, 0, 0, -1).finished();
  return t;
}
// an object's frame is its FLU frame (meshes are drawn z up)
const Mat3& flu_to_frd() {
  static const Mat3 f = Vec3(1, -1, -1).asDiagonal();
  return f;
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}
std::string vec_text(const Vec3& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }
std::string quat_text(const Mat3& r) {
  Quat q(r);
  q.normalize();
  return num(q.w()) + " " + num(q.x()) + " " + num(q.y()) + " " + num(q.z());
}
std::string xml_escape_path(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '&')
      out += "&amp;";
    else if (c == '"')
      out += "&quot;";
    else if (c == '<')
      out += "&lt;";
    else
      out += c;
  }
  return out;
}

Mat3 object_rotation_enu(const Vec3& rpy_deg) {
  const Mat3 r_ned =
      quat_from_euler({rpy_deg.x() * kDegToRad, rpy_deg.y() * kDegToRad, rpy_deg.z() * kDegToRad}).toRotationMatrix();
  return ned_to_enu() * r_ned * flu_to_frd();
}

std::string geom_xml(const sim::CollisionGeom& g) {
  std::string type = sim::collision_geom_type_name(g.type);
  std::string size;
  switch (g.type) {
    case sim::CollisionGeom::Type::kBox:
      size = vec_text(g.size_m);
      break;
    case sim::CollisionGeom::Type::kSphere:
      size = num(g.size_m.x());
      break;
    default:
      size = num(g.size_m.x()) + " " + num(g.size_m.y());
  }
  return "<geom type=\"" + type + "\" size=\"" + size + "\" pos=\"" + vec_text(g.position_frd_m) + "\" quat=\"" +
         quat_text(g.q_body_geom.toRotationMatrix()) +
         "\" group=\"5\" contype=\"1\" conaffinity=\"1\" rgba=\"0.15 0.15 0.18 1\"/>";
}

}  // namespace

Vec3 enu_from_ned(const Vec3& v) { return Vec3(v.y(), v.x(), -v.z()); }
Vec3 ned_from_enu(const Vec3& v) { return Vec3(v.y(), v.x(), -v.z()); }
Mat3 enu_rotation_from_ned(const Mat3& R_ned_body) { return ned_to_enu() * R_ned_body; }

std::string World::build_mjcf(const std::vector<VehicleEntry>& vehicles) const {
  std::ostringstream x;
  x << "<mujoco model=\"hilsim\">\n";
  // relative: MuJoCo resolves includes against the generated file's folder, the world's
  if (!config_.file.empty())
    x << "  <include file=\"" << xml_escape_path(fs::path(config_.file).filename().string()) << "\"/>\n";
  x << "  <asset>\n";
  for (const ObjectSpec& o : config_.objects)
    if (o.shape == ObjectSpec::Shape::kMesh)
      x << "    <mesh name=\"hilsim_mesh_" << o.name << "\" file=\"" << xml_escape_path(o.mesh_file) << "\" scale=\""
        << num(o.mesh_scale) << " " << num(o.mesh_scale) << " " << num(o.mesh_scale) << "\"/>\n";
  const TerrainSpec& t = config_.terrain;
  if (!t.heightmap.empty())
    x << "    <hfield name=\"hilsim_terrain\" file=\"" << xml_escape_path(t.heightmap) << "\" size=\""
      << num(0.5 * t.size_y_m) << " " << num(0.5 * t.size_x_m) << " " << num(t.height_m) << " "
      << num(std::max(0.1, 0.05 * t.height_m)) << "\"/>\n";
  x << "  </asset>\n  <worldbody>\n";
  if (config_.file.empty())
    x << "    <geom name=\"floor\" type=\"plane\" size=\"500 500 0.1\" rgba=\"0.55 0.6 0.5 1\"/>\n";
  if (!t.heightmap.empty())
    x << "    <geom name=\"terrain\" type=\"hfield\" hfield=\"hilsim_terrain\" pos=\""
      << vec_text(enu_from_ned(t.position_ned_m)) << "\" rgba=\"0.45 0.55 0.35 1\"/>\n";
  for (const VehicleEntry& v : vehicles) {
    const Mat3 r = enu_rotation_from_ned(v.initial.q_ned_body.normalized().toRotationMatrix());
    x << "    <body name=\"vehicle:" << v.name << "\" mocap=\"true\" pos=\""
      << vec_text(enu_from_ned(v.initial.p_ned_m)) << "\" quat=\"" << quat_text(r) << "\">\n";
    for (const sim::CollisionGeom& g : v.shape.geoms) x << "      " << geom_xml(g) << "\n";
    // its landing light, off: the cameras' renderer turns it on at night (render/renderer.h)
    x << "      <light name=\"vehicle_light:" << v.name
      << "\" active=\"false\" directional=\"false\" castshadow=\"false\" pos=\"0 0 -0.08\" dir=\"0 0 -1\""
         " cutoff=\"55\" exponent=\"4\" attenuation=\"1 0 0.004\" diffuse=\"0.9 0.9 0.85\" specular=\"0.1 0.1 "
         "0.1\"/>\n";
    x << "    </body>\n";
  }
  for (const ObjectSpec& o : config_.objects) {
    const Mat3 r = object_rotation_enu(o.rpy_deg);
    x << "    <body name=\"object:" << o.name << "\" mocap=\"true\" pos=\"" << vec_text(enu_from_ned(o.position_ned_m))
      << "\" quat=\"" << quat_text(r) << "\">\n      <geom name=\"" << o.name << "\" ";
    Vec3 offset = Vec3::Zero();
    switch (o.shape) {
      case ObjectSpec::Shape::kBox:
        x << "type=\"box\" size=\"" << vec_text(0.5 * o.size_m) << "\"";
        offset.x() = o.motion.type == ObjectMotion::Type::kSwing ? 0.5 * o.size_m.x() : 0.0;
        break;
      case ObjectSpec::Shape::kSphere:
        x << "type=\"sphere\" size=\"" << num(o.size_m.x()) << "\"";
        break;
      case ObjectSpec::Shape::kCylinder:
      case ObjectSpec::Shape::kCapsule:
        x << "type=\"" << object_shape_name(o.shape) << "\" size=\"" << num(o.size_m.x()) << " "
          << num(0.5 * o.size_m.z()) << "\"";
        break;
      case ObjectSpec::Shape::kMesh:
        x << "type=\"mesh\" mesh=\"hilsim_mesh_" << o.name << "\"";
        break;
    }
    x << " pos=\"" << vec_text(offset) << "\" rgba=\"" << num(o.rgba[0]) << " " << num(o.rgba[1]) << " "
      << num(o.rgba[2]) << " " << num(o.rgba[3]) << "\"";
    if (!o.collide) x << " contype=\"0\" conaffinity=\"0\"";
    x << "/>\n    </body>\n";
  }
  x << "  </worldbody>\n</mujoco>\n";
  return x.str();
}

World::World(const WorldConfig& config, const std::vector<VehicleEntry>& vehicles) : config_(config) {
  mjcf_ = build_mjcf(vehicles);
  // the generated file "lives" in the world file's folder, so the world's
  // relative includes, meshes and textures resolve as they do for MuJoCo
  const std::string dir =
      config_.file.empty() ? fs::current_path().string() : fs::path(config_.file).parent_path().string();
  const std::string name = "hilsim_generated_world.xml";
  // on the heap: an mjVFS is about 2 MB (its name table), too much for a
  // thread's stack (and valgrind takes it for a stack switch)
  const auto free_vfs = [](mjVFS* v) {
    mj_deleteVFS(v);
    delete v;
  };
  const std::unique_ptr<mjVFS, decltype(free_vfs)> vfs(new mjVFS, free_vfs);
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), name.c_str(), static_cast<int>(mjcf_.size())) != 0)
    throw WorldError("world: cannot hold the generated model in MuJoCo's virtual file system");
  const int slot = mj_findFileVFS(vfs.get(), name.c_str());
  std::memcpy(vfs->filedata[slot], mjcf_.data(), mjcf_.size());
  char error[1024] = {0};
  model_ = mj_loadXML((fs::path(dir) / name).c_str(), vfs.get(), error, sizeof error);
  if (!model_) {
    const std::string what = config_.file.empty() ? std::string("the scenario's world") : config_.file;
    throw WorldError(what + ": MuJoCo cannot load the world: " + error);
  }
  // MuJoCo is never stepped here: a small stack is all collision needs
  model_->nstack = std::min(model_->nstack, 200000);
  base_ = mj_makeData(model_);
  if (!base_) throw WorldError("world: MuJoCo could not allocate the world's data");
  mj_kinematics(model_, base_);

  vehicle_of_geom_.assign(static_cast<std::size_t>(model_->ngeom), -1);
  object_of_geom_.assign(static_cast<std::size_t>(model_->ngeom), -1);
  for (std::size_t i = 0; i < vehicles.size(); ++i) {
    VehicleInfo v;
    v.name = vehicles[i].name;
    v.shape = vehicles[i].shape;
    v.bounding_radius_m = v.shape.bounding_radius_m();
    v.body = mj_name2id(model_, mjOBJ_BODY, ("vehicle:" + v.name).c_str());
    if (v.body < 0) throw WorldError("world: vehicle body '" + v.name + "' missing from the generated model");
    v.geom_begin = model_->body_geomadr[v.body];
    v.geom_end = v.geom_begin + model_->body_geomnum[v.body];
    for (int g = v.geom_begin; g < v.geom_end; ++g) vehicle_of_geom_[static_cast<std::size_t>(g)] = static_cast<int>(i);
    vehicles_.push_back(std::move(v));
  }
  for (const ObjectSpec& spec : config_.objects) {
    ObjectInfo o;
    o.spec = spec;
    o.body = mj_name2id(model_, mjOBJ_BODY, ("object:" + spec.name).c_str());
    o.geom = o.body >= 0 ? model_->body_geomadr[o.body] : -1;
    if (o.geom < 0) throw WorldError(spec.where + ": object '" + spec.name + "' missing from the generated model");
    object_of_geom_[static_cast<std::size_t>(o.geom)] = static_cast<int>(objects_.size());
    if (spec.motion.type == ObjectMotion::Type::kPath) {
      const auto& w = spec.motion.waypoints_ned_m;
      o.path_s.push_back(0);
      for (std::size_t k = 1; k < w.size(); ++k) o.path_s.push_back(o.path_s.back() + (w[k] - w[k - 1]).norm());
      if (spec.motion.loop) o.path_s.push_back(o.path_s.back() + (w.front() - w.back()).norm());
      o.path_length_m = o.path_s.back();
      if (!(o.path_length_m > 0)) throw WorldError(spec.where + ": object '" + spec.name + "': the path has no length");
    }
    objects_.push_back(std::move(o));
  }
  for (int g = 0; g < model_->ngeom; ++g) {
    if (vehicle_of_geom_[static_cast<std::size_t>(g)] >= 0) continue;
    // the vehicles' geoms have contype = conaffinity = 1: MuJoCo's filter
    if ((model_->geom_contype[g] & 1) == 0 && (model_->geom_conaffinity[g] & 1) == 0) continue;
    obstacles_.push_back(g);
  }
  for (int g = 0; g < model_->ngeom; ++g) geom_names_.push_back(geom_label(g));
  geom_names_.push_back("nothing");
  // the tallest static or moving thing, plus room for what moves or is driven
  double top_up = 0.0;
  for (int g = 0; g < model_->ngeom; ++g) {
    if (model_->geom_type[g] == mjGEOM_PLANE || vehicle_of_geom_[static_cast<std::size_t>(g)] >= 0) continue;
    top_up = std::max(top_up, base_->geom_xpos[3 * g + 2] + model_->geom_rbound[g]);
  }
  for (const ObjectInfo& o : objects_) {
    for (const Vec3& w : o.spec.motion.waypoints_ned_m) top_up = std::max(top_up, -w.z() + 10.0);
    if (o.spec.driven || o.spec.motion.type == ObjectMotion::Type::kOscillate) top_up += 100.0;
  }
  top_z_ned_m_ = -(top_up + 10.0);
  driven_ = std::make_unique<SeqLock<PoseStamp>[]>(std::max<std::size_t>(1, objects_.size()));
  board_ = std::make_unique<SeqLock<PoseStamp>[]>(std::max<std::size_t>(1, vehicles_.size()));
  for (std::size_t i = 0; i < vehicles.size(); ++i) {
    PoseStamp p;
    p.p_ned_m = vehicles[i].initial.p_ned_m;
    p.q_ned_body = vehicles[i].initial.q_ned_body;
    board_[i].write(p);
  }
  for (std::size_t i = 0; i < objects_.size(); ++i) {
    PoseStamp p;
    p.p_ned_m = objects_[i].spec.position_ned_m;
    p.q_ned_body = quat_from_euler({objects_[i].spec.rpy_deg.x() * kDegToRad, objects_[i].spec.rpy_deg.y() * kDegToRad,
                                    objects_[i].spec.rpy_deg.z() * kDegToRad});
    driven_[i].write(p);
  }
}

World::~World() {
  if (base_) mj_deleteData(base_);
  if (model_) mj_deleteModel(model_);
}

int World::object_index(const std::string& name) const {
  for (std::size_t i = 0; i < objects_.size(); ++i)
    if (objects_[i].spec.name == name) return static_cast<int>(i);
  return -1;
}

const std::string& World::geom_name(int geom) const {
  if (geom < 0 || geom >= model_->ngeom) return geom_names_.back();
  return geom_names_[static_cast<std::size_t>(geom)];
}

std::string World::geom_label(int geom) const {
  if (geom < 0 || geom >= model_->ngeom) return "nothing";
  const int obj = object_of_geom_[static_cast<std::size_t>(geom)];
  if (obj >= 0) return objects_[static_cast<std::size_t>(obj)].spec.name;
  const int veh = vehicle_of_geom_[static_cast<std::size_t>(geom)];
  if (veh >= 0) return "vehicle " + vehicles_[static_cast<std::size_t>(veh)].name;
  if (const char* n = mj_id2name(model_, mjOBJ_GEOM, geom)) return n;
  const int body = model_->geom_bodyid[geom];
  if (body > 0)
    if (const char* n = mj_id2name(model_, mjOBJ_BODY, body)) return n;
  return "geom " + std::to_string(geom);
}

PoseStamp World::motion_pose(const ObjectInfo& o, TimeNs t_ns) const {
  const ObjectSpec& s = o.spec;
  const ObjectMotion& m = s.motion;
  const double t = ns_to_s(t_ns) + m.phase_s;
  PoseStamp p;
  p.sim_time_ns = t_ns;
  p.p_ned_m = s.position_ned_m;
  Vec3 rpy = s.rpy_deg * kDegToRad;
  const double w = 2.0 * kPi / m.period_s;
  switch (m.type) {
    case ObjectMotion::Type::kNone:
      break;
    case ObjectMotion::Type::kOscillate:
      p.p_ned_m += m.amplitude_m * std::sin(w * t) * m.axis_ned;
      p.v_ned_m_s = m.amplitude_m * w * std::cos(w * t) * m.axis_ned;
      break;
    case ObjectMotion::Type::kSwing: {
      const double a = m.amplitude_deg * kDegToRad;
      rpy.z() += a * std::sin(w * t);
      p.omega_body_rad_s = Vec3(0, 0, a * w * std::cos(w * t));  // yaw rate (body z = down, tilt aside)
      break;
    }
    case ObjectMotion::Type::kPath: {
      const auto& wp = m.waypoints_ned_m;
      double s_m = m.speed_m_s * std::max(0.0, t);
      double dir = 1.0;
      if (m.loop) {
        s_m = std::fmod(s_m, o.path_length_m);
      } else {
        // there and back
        s_m = std::fmod(s_m, 2.0 * o.path_length_m);
        if (s_m > o.path_length_m) {
          s_m = 2.0 * o.path_length_m - s_m;
          dir = -1.0;
        }
      }
      std::size_t k = 0;
      while (k + 2 < o.path_s.size() && s_m > o.path_s[k + 1]) ++k;
      const Vec3& a = wp[k];
      const Vec3& b = wp[(k + 1) % wp.size()];
      const double len = o.path_s[k + 1] - o.path_s[k];
      const double f = len > 0 ? (s_m - o.path_s[k]) / len : 0.0;
      p.p_ned_m = a + f * (b - a);
      const Vec3 d = len > 0 ? Vec3((b - a) / len) : Vec3(Vec3::UnitX());
      p.v_ned_m_s = dir * m.speed_m_s * d;
      rpy.z() += std::atan2(dir * d.y(), dir * d.x());
      break;
    }
  }
  p.q_ned_body = quat_from_euler({rpy.x(), rpy.y(), rpy.z()});
  return p;
}

PoseStamp World::object_pose(std::size_t i, TimeNs t_ns) const {
  const ObjectInfo& o = objects_[i];
  if (o.spec.driven) return driven_[i].read();
  return motion_pose(o, t_ns);
}

void World::drive_object(std::size_t i, const PoseStamp& pose) { driven_[i].write(pose); }
void World::publish_vehicle_pose(std::size_t i, const PoseStamp& pose) const { board_[i].write(pose); }
PoseStamp World::vehicle_pose(std::size_t i) const { return board_[i].read(); }

std::unique_ptr<VehicleWorld> World::make_view(std::size_t index) const {
  if (index >= vehicles_.size()) throw WorldError("world: no vehicle " + std::to_string(index));
  return std::unique_ptr<VehicleWorld>(new VehicleWorld(*this, index));
}

// ---------------------------------------------------------------- VehicleWorld

VehicleWorld::VehicleWorld(const World& world, std::size_t index) : world_(world), index_(index) {
  data_ = mj_makeData(world_.model_);
  if (!data_) throw WorldError("world: MuJoCo could not allocate a vehicle's view");
  mj_copyData(data_, world_.model_, world_.base_);
  if (world_.config_.vehicle_collisions) ray_groups_[5] = 1;
  set_time(0);
}

VehicleWorld::~VehicleWorld() {
  if (data_) mj_deleteData(data_);
}

void VehicleWorld::pose_body_geoms(int body, const Vec3& p_ned, const Mat3& R_enu_body, int geom_begin, int geom_end) {
  const mjModel* m = world_.model_;
  const Vec3 p_enu = enu_from_ned(p_ned);
  Eigen::Map<Vec3>(data_->xpos + 3 * body) = p_enu;
  for (int g = geom_begin; g < geom_end; ++g) {
    const Eigen::Map<const Vec3> local(m->geom_pos + 3 * g);
    const Quat q_geom(m->geom_quat[4 * g], m->geom_quat[4 * g + 1], m->geom_quat[4 * g + 2], m->geom_quat[4 * g + 3]);
    Eigen::Map<Vec3>(data_->geom_xpos + 3 * g) = p_enu + R_enu_body * local;
    // MuJoCo stores xmat row-major
    Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(data_->geom_xmat + 9 * g) =
        R_enu_body * q_geom.toRotationMatrix();
  }
}

void VehicleWorld::set_time(TimeNs t_ns) {
  t_ns_ = t_ns;
  for (std::size_t i = 0; i < world_.objects_.size(); ++i) {
    const World::ObjectInfo& o = world_.objects_[i];
    if (o.spec.motion.type == ObjectMotion::Type::kNone && !o.spec.driven) continue;
    const PoseStamp p = world_.object_pose(i, t_ns);
    const Mat3 r_ned = p.q_ned_body.normalized().toRotationMatrix();
    pose_body_geoms(o.body, p.p_ned_m, ned_to_enu() * r_ned * flu_to_frd(), o.geom, o.geom + 1);
  }
  if (world_.config_.vehicle_collisions) {
    for (std::size_t i = 0; i < world_.vehicles_.size(); ++i) {
      if (i == index_) continue;
      const World::VehicleInfo& v = world_.vehicles_[i];
      const PoseStamp p = world_.board_[i].read();
      pose_body_geoms(v.body, p.p_ned_m, enu_rotation_from_ned(p.q_ned_body.normalized().toRotationMatrix()),
                      v.geom_begin, v.geom_end);
    }
  }
}

void VehicleWorld::set_vehicle_state(TimeNs t_ns, const sim::RigidBodyState& x) {
  state_ = x;
  const World::VehicleInfo& v = world_.vehicles_[index_];
  pose_body_geoms(v.body, x.p_ned_m, enu_rotation_from_ned(x.q_ned_body.normalized().toRotationMatrix()), v.geom_begin,
                  v.geom_end);
  PoseStamp p;
  p.sim_time_ns = t_ns;
  p.p_ned_m = x.p_ned_m;
  p.q_ned_body = x.q_ned_body;
  p.v_ned_m_s = x.v_ned_m_s;
  p.omega_body_rad_s = x.omega_body_rad_s;
  world_.board_[index_].write(p);
}

int VehicleWorld::collide() {
  const mjModel* m = world_.model_;
  const World::VehicleInfo& v = world_.vehicles_[index_];
  const Eigen::Map<const Vec3> centre(data_->xpos + 3 * v.body);
  contact_count_ = 0;
  int pair = 0;
  mjContact con[mjMAXCONPAIR];
  auto test = [&](int obstacle) {
    const Eigen::Map<const Vec3> oc(data_->geom_xpos + 3 * obstacle);
    const int ot = m->geom_type[obstacle];
    auto near = [&](const Vec3& c, double r) {
      if (ot == mjGEOM_PLANE) {
        const Vec3 n(data_->geom_xmat[9 * obstacle + 2], data_->geom_xmat[9 * obstacle + 5],
                     data_->geom_xmat[9 * obstacle + 8]);
        return (c - oc).dot(n) <= r;
      }
      return (c - oc).norm() <= r + m->geom_rbound[obstacle];
    };
    if (!near(centre, v.bounding_radius_m)) return;
    for (int g = v.geom_begin; g < v.geom_end; ++g) {
      const Eigen::Map<const Vec3> gc(data_->geom_xpos + 3 * g);
      if (!near(gc, m->geom_rbound[g])) continue;
      const int gt = m->geom_type[g];
      const bool obstacle_first = ot <= gt;
      const int g1 = obstacle_first ? obstacle : g, g2 = obstacle_first ? g : obstacle;
      mjfCollision fn = mjCOLLISIONFUNC[m->geom_type[g1]][m->geom_type[g2]];
      if (!fn) continue;
      const int n = fn(m, data_, con, g1, g2, 0.0);
      bool any = false;
      for (int k = 0; k < n; ++k) {
        if (!(con[k].dist < 0)) continue;
        if (contact_count_ >= kMaxContacts) {
          ++dropped_contacts_;
          break;
        }
        WorldContact& c = contacts_[contact_count_++];
        const Vec3 n_enu(con[k].frame[0], con[k].frame[1], con[k].frame[2]);
        // MuJoCo's normal points from geom1 to geom2; ours from the obstacle to the vehicle
        c.normal_ned = ned_from_enu(obstacle_first ? n_enu : Vec3(-n_enu));
        c.point_ned_m = ned_from_enu(Vec3(con[k].pos[0], con[k].pos[1], con[k].pos[2]));
        c.depth_m = -con[k].dist;
        c.vehicle_geom = g - v.geom_begin;
        c.obstacle_geom = obstacle;
        c.pair = pair;
        c.obstacle_velocity_ned_m_s = Vec3::Zero();
        const int obj = world_.object_of_geom_[static_cast<std::size_t>(obstacle)];
        const int veh = world_.vehicle_of_geom_[static_cast<std::size_t>(obstacle)];
        if (obj >= 0 || veh >= 0) {
          const PoseStamp p = obj >= 0 ? world_.object_pose(static_cast<std::size_t>(obj), t_ns_)
                                       : world_.board_[static_cast<std::size_t>(veh)].read();
          const Vec3 omega_ned = p.q_ned_body.normalized() * p.omega_body_rad_s;
          c.obstacle_velocity_ned_m_s = p.v_ned_m_s + omega_ned.cross(c.point_ned_m - p.p_ned_m);
        }
        any = true;
      }
      if (any) ++pair;
    }
  };
  for (int obstacle : world_.obstacles_) {
    const int veh = world_.vehicle_of_geom_[static_cast<std::size_t>(obstacle)];
    if (veh >= 0 && (!world_.config_.vehicle_collisions || static_cast<std::size_t>(veh) == index_)) continue;
    test(obstacle);
  }
  if (world_.config_.vehicle_collisions) {
    for (std::size_t i = 0; i < world_.vehicles_.size(); ++i) {
      if (i == index_) continue;
      const World::VehicleInfo& o = world_.vehicles_[i];
      // whole vehicles first: most are far away
      const Eigen::Map<const Vec3> other(data_->xpos + 3 * o.body);
      if ((other - centre).squaredNorm() > std::pow(o.bounding_radius_m + v.bounding_radius_m, 2)) continue;
      for (int g = o.geom_begin; g < o.geom_end; ++g) test(g);
    }
  }
  return contact_count_;
}

double VehicleWorld::ray(const Vec3& origin_ned, const Vec3& dir_ned, double max_range_m) const {
  // nudged off exact grid lines: MuJoCo 2.2.2's height-field test misses rays
  // that run exactly along a cell edge (a vertical ray at a whole metre)
  const Vec3 o = enu_from_ned(origin_ned) + Vec3(1.3e-7, 0.7e-7, 0.0), d = enu_from_ned(dir_ned);
  int geom = -1;
  const double r =
      mj_ray(world_.model_, data_, o.data(), d.data(), ray_groups_, 1, world_.vehicles_[index_].body, &geom);
  last_hit_geom_ = r >= 0 && r <= max_range_m ? geom : -1;
  return r >= 0 && r <= max_range_m ? r : -1.0;
}

double VehicleWorld::ground_z_ned_m(double north_m, double east_m) const {
  // from just above the tallest thing: MuJoCo's height-field ray test misses
  // now and then for rays that start kilometres away
  const double top = world_.top_z_ned_m_;
  const double r = ray(Vec3(north_m, east_m, top), Vec3(0, 0, 1), 2e4);
  return r >= 0 ? top + r : kNoGroundZ;
}

double VehicleWorld::ground_z_below_ned_m(const Vec3& p) const {
  const double r = ray(p, Vec3(0, 0, 1), 1e4);
  return r >= 0 ? p.z() + r : kNoGroundZ;
}

std::optional<double> VehicleWorld::raycast(const Vec3& origin, const Vec3& dir, double max_range_m) const {
  const double r = ray(origin, dir, max_range_m);
  if (r < 0) return std::nullopt;
  return r;
}

double VehicleWorld::sound_intensity_w_m2(std::size_t i, const Vec3& p) const {
  const SoundSpec& s = world_.config_.sounds[i];
  Vec3 src = s.position_ned_m;
  int attached = -1;
  if (!s.attached_to.empty()) {
    attached = world_.object_index(s.attached_to);
    if (attached >= 0) src += world_.object_pose(static_cast<std::size_t>(attached), t_ns_).p_ned_m;
  }
  const Vec3 d = src - p;
  const double r = std::max(d.norm(), 0.05);  // a source is never a point closer than 5 cm
  double intensity = s.power_w / (4.0 * kPi * r * r);
  const double hit = ray(p, d / r, r);
  if (hit >= 0 && hit < r - 1e-3) {
    const int obj = last_hit_geom_ >= 0 ? world_.object_of_geom_[static_cast<std::size_t>(last_hit_geom_)] : -1;
    if (attached < 0 || obj != attached) intensity *= s.occlusion_factor;
  }
  return intensity;
}

bool VehicleWorld::inside_area(std::size_t i, const Vec3& p) const {
  const AreaSpec& a = world_.config_.areas[i];
  return ((p - a.center_ned_m).cwiseAbs().array() <= 0.5 * a.size_m.array()).all();
}

std::optional<double> VehicleWorld::nearest_tagged_m(const std::string& tag, const Vec3& p) const {
  std::optional<double> best;
  for (std::size_t i = 0; i < world_.objects_.size(); ++i) {
    if (world_.objects_[i].spec.tag != tag) continue;
    const double d = (world_.object_pose(i, t_ns_).p_ned_m - p).norm();
    if (!best || d < *best) best = d;
  }
  return best;
}

}  // namespace hilsim::world
