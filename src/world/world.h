#pragma once
// The Synthetic Environment's geometry on MuJoCo (paper §3.3, §5): the world
// file, the scenario's objects and terrain, and one body per vehicle with
// the geoms of its collision shape, compiled into one MuJoCo model.
//
// MuJoCo is used as a geometry engine, never stepped: the vehicles' motion
// comes from the Simulation Engine. Each vehicle's sim thread owns a
// VehicleWorld view (its own mjData over the shared, read-only mjModel):
// it poses the vehicle and the moving objects at the sim time of each
// step, finds the vehicle's contacts with the world (MuJoCo's narrow-phase
// collision functions, called per geom pair after a bounding-sphere test)
// and answers ray queries (mj_ray) for the ground below, rangefinders,
// optical flow and sound occlusion. So collisions are found every sim step,
// on the thread that steps the vehicle, and nothing waits for anything.
//
// Frames: MuJoCo's world is ENU (x east, y north, z up), as world files are
// written; the simulator's is NED. A vehicle body's MuJoCo frame is its FRD
// body frame, so its geoms are listed in FRD. Units: metres, seconds.
//
// Generated model: the world file is included as is (its relative paths keep
// working), then a <worldbody> with "vehicle:NAME" and "object:NAME" bodies
// (mocap, so a renderer can pose them), the terrain's height field and the
// objects' meshes. Vehicle geoms are in geom group 5 and use MuJoCo's
// contype/conaffinity filter, so visual-only world geoms (contype=0
// conaffinity=0) are never touched.
//
// Thread safety: World is immutable after construction except the driven
// objects' poses and the vehicles' pose board (sequence locks: one writer
// each, any readers). A VehicleWorld belongs to one thread.

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/seqlock.h"
#include "common/time.h"
#include "sim/collision_shape.h"
#include "sim/vehicle_state.h"
#include "sim/world_query.h"
#include "world/world_config.h"

struct mjModel_;
struct mjData_;

namespace hilsim::world {

class WorldError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// NED <-> MuJoCo ENU
Vec3 enu_from_ned(const Vec3& v_ned);
Vec3 ned_from_enu(const Vec3& v_enu);
// rotation of a body given as q_ned_body, as MuJoCo's world-from-body rotation
Mat3 enu_rotation_from_ned(const Mat3& R_ned_body);

struct VehicleEntry {
  std::string name;
  sim::CollisionShape shape;
  sim::RigidBodyState initial;  // where it is drawn before its first pose
};

// a pose and velocity on sim time (driven objects, the vehicles' board)
struct PoseStamp {
  TimeNs sim_time_ns = -1;  // < 0: never written
  Vec3 p_ned_m = Vec3::Zero();
  Quat q_ned_body = Quat::Identity();
  Vec3 v_ned_m_s = Vec3::Zero();
  Vec3 omega_body_rad_s = Vec3::Zero();
};

class VehicleWorld;

class World {
 public:
  // throws WorldError naming the file (MuJoCo's own parser message included)
  World(const WorldConfig& config, const std::vector<VehicleEntry>& vehicles);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // the view for vehicle `index` (its sim thread's own)
  std::unique_ptr<VehicleWorld> make_view(std::size_t index) const;

  const WorldConfig& config() const { return config_; }
  const mjModel_* model() const { return model_; }
  const std::string& generated_mjcf() const { return mjcf_; }
  std::size_t vehicle_count() const { return vehicles_.size(); }
  const std::string& vehicle_name(std::size_t i) const { return vehicles_[i].name; }
  int vehicle_body(std::size_t i) const { return vehicles_[i].body; }
  std::size_t object_count() const { return objects_.size(); }
  const ObjectSpec& object(std::size_t i) const { return objects_[i].spec; }
  int object_index(const std::string& name) const;  // -1 when none
  int body_of_object(std::size_t i) const { return objects_[i].body; }
  // obstacles (every geom not on a vehicle) that collide with vehicles
  std::size_t obstacle_count() const { return obstacles_.size(); }
  // a name for a geom: the object, the geom's or its body's name, or "geom N"
  std::string geom_label(int geom) const;
  // the same, precomputed (no allocation; for real-time threads)
  const std::string& geom_name(int geom) const;

  // pose of object `i` at sim time t, in NED (motion, driven pose or static)
  PoseStamp object_pose(std::size_t i, TimeNs t_ns) const;
  // driven objects: the newest commanded pose (one writer thread)
  void drive_object(std::size_t i, const PoseStamp& pose);
  // the vehicles' newest poses, for vehicle-vehicle contacts and renderers
  void publish_vehicle_pose(std::size_t i, const PoseStamp& pose) const;
  PoseStamp vehicle_pose(std::size_t i) const;

 private:
  friend class VehicleWorld;
  struct VehicleInfo {
    std::string name;
    int body = -1;
    int geom_begin = 0, geom_end = 0;  // geom ids [begin, end)
    sim::CollisionShape shape;
    double bounding_radius_m = 0;
  };
  struct ObjectInfo {
    ObjectSpec spec;
    int body = -1;
    int geom = -1;
    Vec3 pivot_ned_m = Vec3::Zero();  // swing: the hinge
    std::vector<double> path_s;  // cumulative length at each waypoint (path motion)
    double path_length_m = 0;
  };
  std::string build_mjcf(const std::vector<VehicleEntry>& vehicles) const;
  PoseStamp motion_pose(const ObjectInfo& o, TimeNs t_ns) const;

  WorldConfig config_;
  std::string mjcf_;
  mjModel_* model_ = nullptr;
  mjData_* base_ = nullptr;  // static geometry posed once; views start from a copy
  std::vector<VehicleInfo> vehicles_;
  std::vector<ObjectInfo> objects_;
  std::vector<int> obstacles_;  // geom ids
  std::vector<int> object_of_geom_;  // per geom: object index or -1
  std::vector<int> vehicle_of_geom_;  // per geom: vehicle index or -1
  std::vector<std::string> geom_names_;  // per geom, then "nothing"
  double top_z_ned_m_ = -100.0;  // above everything: where downward rays for the ground start
  std::unique_ptr<SeqLock<PoseStamp>[]> driven_;
  std::unique_ptr<SeqLock<PoseStamp>[]> board_;
};

// one contact of the vehicle with the world, at the pose it was found for
struct WorldContact {
  Vec3 point_ned_m = Vec3::Zero();
  Vec3 normal_ned = Vec3(0, 0, -1);  // unit, from the obstacle towards the vehicle
  double depth_m = 0;  // penetration, > 0
  Vec3 obstacle_velocity_ned_m_s = Vec3::Zero();  // of the obstacle's surface at the point
  int vehicle_geom = 0;  // index into the vehicle's CollisionShape::geoms
  int obstacle_geom = -1;  // MuJoCo geom id
  int pair = 0;  // contacts of one geom pair share a pair number
};

class VehicleWorld final : public sim::WorldQuery {
 public:
  static constexpr int kMaxContacts = 64;
  ~VehicleWorld() override;
  VehicleWorld(const VehicleWorld&) = delete;
  VehicleWorld& operator=(const VehicleWorld&) = delete;

  // moving objects (and, with vehicle_collisions, the other vehicles) to sim time t
  void set_time(TimeNs t_ns);
  // this vehicle at `x`; publishes it to the world's pose board
  void set_vehicle_state(TimeNs t_ns, const sim::RigidBodyState& x);
  // contacts of the vehicle, as posed, with the world; returns the count
  int collide();
  const WorldContact* contacts() const { return contacts_; }
  int contact_count() const { return contact_count_; }
  // pairs whose contacts were dropped because kMaxContacts was reached
  std::uint64_t dropped_contacts() const { return dropped_contacts_; }

  // WorldQuery (rays skip this vehicle; other vehicles only with vehicle_collisions)
  double ground_z_ned_m(double north_m, double east_m) const override;
  double ground_z_below_ned_m(const Vec3& p_ned_m) const override;
  std::optional<double> raycast(const Vec3& origin_ned_m, const Vec3& dir_ned_unit, double max_range_m) const override;
  // the geom the last raycast hit (-1: none)
  int last_hit_geom() const { return last_hit_geom_; }

  // sound intensity (W/m^2) of source `i` at point p: P / (4 pi r^2),
  // times its occlusion factor when a geom is in the way
  double sound_intensity_w_m2(std::size_t i, const Vec3& p_ned_m) const;
  // whether p is inside area `i`
  bool inside_area(std::size_t i, const Vec3& p_ned_m) const;
  // nearest object tagged `tag` from p: distance (m), or nullopt when none
  std::optional<double> nearest_tagged_m(const std::string& tag, const Vec3& p_ned_m) const;

  const World& world() const { return world_; }
  std::size_t index() const { return index_; }
  TimeNs time_ns() const { return t_ns_; }

  // ground below when nothing is there (no floor)
  static constexpr double kNoGroundZ = 1e6;

 private:
  friend class World;
  VehicleWorld(const World& world, std::size_t index);
  void pose_body_geoms(int body, const Vec3& p_ned, const Mat3& R_ned_body, int geom_begin, int geom_end);
  double ray(const Vec3& origin_ned, const Vec3& dir_ned, double max_range_m) const;

  const World& world_;
  std::size_t index_;
  mjData_* data_ = nullptr;
  TimeNs t_ns_ = 0;
  sim::RigidBodyState state_;
  WorldContact contacts_[kMaxContacts];
  int contact_count_ = 0;
  std::uint64_t dropped_contacts_ = 0;
  unsigned char ray_groups_[6] = {1, 1, 1, 1, 1, 0};
  mutable int last_hit_geom_ = -1;
};

}  // namespace hilsim::world
