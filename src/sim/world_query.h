#pragma once
// The small interface through which sensors and contact models ask the world
// about geometry. The default is a flat ground plane at NED z = 0; the
// synthetic world (src/world, on MuJoCo) answers from its geometry.
//
// Thread safety: implementations must be safe to call from the sim thread
// that owns the vehicle; FlatGround is immutable and thread-safe.

#include <optional>

#include "math/types.h"

namespace hilsim::sim {

class WorldQuery {
 public:
  virtual ~WorldQuery() = default;
  // NED z of the ground below (north, east); larger z is lower
  virtual double ground_z_ned_m(double north_m, double east_m) const = 0;
  // NED z of the first surface below a point (a box top under the vehicle,
  // not the floor under the box); the default is the ground at (north, east)
  virtual double ground_z_below_ned_m(const Vec3& p_ned_m) const { return ground_z_ned_m(p_ned_m.x(), p_ned_m.y()); }
  // distance along a unit ray from origin to the first surface, if within max_range_m
  virtual std::optional<double> raycast(const Vec3& origin_ned_m, const Vec3& dir_ned_unit,
                                        double max_range_m) const = 0;
};

class FlatGround final : public WorldQuery {
 public:
  explicit FlatGround(double ground_z_ned_m = 0.0) : z_(ground_z_ned_m) {}
  double ground_z_ned_m(double, double) const override { return z_; }
  std::optional<double> raycast(const Vec3& origin, const Vec3& dir, double max_range_m) const override {
    // ray hits the plane z = z_ only when pointing towards it from above
    if (dir.z() <= 1e-9 || origin.z() > z_) return std::nullopt;
    const double d = (z_ - origin.z()) / dir.z();
    if (d > max_range_m) return std::nullopt;
    return d;
  }

 private:
  double z_;
};

}  // namespace hilsim::sim
