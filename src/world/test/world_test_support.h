#pragma once
// What the world's tests share: the shipped worlds' paths and an x500 entry.
#include <string>

#include "world/world.h"

namespace hilsim::world::test_support {

inline std::string world_file(const std::string& name) { return std::string(HILSIM_SOURCE_DIR) + "/worlds/" + name; }

inline VehicleEntry x500_at(const std::string& name, const Vec3& p_ned) {
  VehicleEntry v;
  v.name = name;
  v.shape = sim::load_collision_shape("x500");
  v.initial.p_ned_m = p_ned;
  return v;
}

}  // namespace hilsim::world::test_support
